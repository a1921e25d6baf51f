//! One RK4 step of the standalone drive train (11 states: motor, coupling, pinion, mesh,
//! wheelset with the fast creep law, housing, controller, axle mass) at 300 km/h, and the
//! real-time factor at the default step of 1e-5 s.

use criterion::{criterion_group, criterion_main, Criterion};
use railwear_vehicle::drivetrain::{Drivetrain, DrivetrainParams};
use railwear_vehicle::Rk4;
use std::hint::black_box;

fn bench_drivetrain(c: &mut Criterion) {
    let Ok(params) = DrivetrainParams::crh380a() else {
        eprintln!("preset failed");
        return;
    };
    let Ok(mut sys) = Drivetrain::new(params) else {
        eprintln!("drive train failed");
        return;
    };
    let Ok(mut x) = sys.steady_state(300.0 / 3.6) else {
        eprintln!("steady state failed");
        return;
    };
    let Ok(mut rk) = Rk4::new(x.len()) else {
        return;
    };
    let dt = 1e-5;
    let mut t = 0.0;
    c.bench_function("drivetrain_rk4_step_1e-5", |b| {
        b.iter(|| {
            if rk.step(&mut sys, t, black_box(&mut x), dt).is_err() {
                eprintln!("step failed at t = {t}");
            }
            t += dt;
        })
    });
}

criterion_group!(benches, bench_drivetrain);
criterion_main!(benches);
