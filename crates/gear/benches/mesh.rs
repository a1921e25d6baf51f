//! Cost of one mesh force evaluation and one stiffness evaluation (time-loop kernels).

use criterion::{criterion_group, criterion_main, Criterion};
use railwear_gear::{mesh_force, GearError, GearPair, MeshParams};
use std::hint::black_box;

fn setup() -> Result<(GearPair, MeshParams), GearError> {
    let gear = GearPair::traction_300kmh()?;
    // assumption: pinion 0.05 kg m², gear wheel 3 kg m² (bench only).
    let me = MeshParams::equivalent_mass(&gear, 0.05, 3.0)?;
    // assumption: 50 µm half backlash, zeta 0.07, mu 0.05 (bench only).
    let params = MeshParams::new(&gear, 50e-6, 0.07, me, 0.05)?;
    Ok((gear, params))
}

fn bench_mesh(c: &mut Criterion) {
    let (gear, params) = match setup() {
        Ok(v) => v,
        Err(e) => {
            eprintln!("bench setup failed: {e}");
            return;
        }
    };
    let mut phase = 0.0;
    c.bench_function("mesh_force", |b| {
        b.iter(|| {
            phase += 0.0137;
            mesh_force(black_box(80e-6), black_box(1e-3), black_box(phase), &params)
        })
    });
    let mut phase = 0.0;
    c.bench_function("mesh_pattern_table", |b| {
        b.iter(|| {
            phase += 0.0137;
            params.pattern(black_box(phase))
        })
    });
    let mut phase = 0.0;
    c.bench_function("mesh_params_stiffness", |b| {
        b.iter(|| {
            phase += 0.0137;
            params.stiffness(black_box(phase))
        })
    });
    let mut phase = 0.0;
    c.bench_function("gear_pair_mesh_stiffness_at", |b| {
        b.iter(|| {
            phase += 0.0137;
            gear.mesh_stiffness_at(black_box(phase))
        })
    });
}

fn bench_traction(c: &mut Criterion) {
    let (Ok(motor), Ok(ctrl)) = (
        railwear_gear::TractionMotor::crh380a(),
        railwear_gear::SpeedController::new(1000.0, 200.0, 1.0),
    ) else {
        eprintln!("traction preset failed");
        return;
    };
    let mut w = 500.0;
    c.bench_function("speed_controller_with_envelope", |b| {
        b.iter(|| {
            w += 1e-3;
            ctrl.evaluate(&motor, black_box(0.01), black_box(900.0), black_box(w))
        })
    });
}

criterion_group!(benches, bench_mesh, bench_traction);
criterion_main!(benches);
