//! The cars' time-loop costs: one right-hand side and one step of the unpowered car
//! (RK4, the cycle's 2e-3/3 s), one multi-rate step of the motor car (drives in 20 steps of 2e-5 s, or
//! in the cycle's 10 of 4e-5 s, then the car's RK4 step), on S1002 wheels and 60E1 rails
//! at 1:40 with the German low-interference irregularities replaced by a fixed 2 m sine
//! (the kernels do not depend on the series).

use criterion::{criterion_group, criterion_main, Criterion};
use railwear_contact::Mounting;
use railwear_vehicle::car::CarModel;
use railwear_vehicle::track::Track;
use railwear_vehicle::wheelrail::{ContactLaw, ContactModel, ContactTable};
use railwear_vehicle::{preset, Rk4, System};
use std::hint::black_box;

fn profile(name: &str) -> Option<(Vec<f64>, Vec<f64>)> {
    let path = format!("{}/benches/data/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(path).ok()?;
    let (mut y, mut z) = (Vec::new(), Vec::new());
    for line in text.lines().filter(|l| !l.starts_with('#')) {
        let mut it = line.split(',').map(|v| v.trim().parse::<f64>());
        y.push(it.next()?.ok()?);
        z.push(it.next()?.ok()?);
    }
    Some((y, z))
}

fn model(motor: bool) -> Option<(CarModel, Vec<f64>)> {
    let (wy, wz) = profile("s1002.csv")?;
    let (ry, rz) = profile("60e1.csv")?;
    // The railwear.geometry defaults: CRH380A flange back, standard gauge, 1:40.
    let mounting = Mounting {
        nominal_radius: 0.43,
        flange_back: 1.353,
        taping_line_offset: 0.070,
        gauge: 1.435,
        gauge_depth: 0.014,
        inclination: (1.0f64 / 40.0).atan(),
    };
    let poisson = railwear_contact::hertz::STEEL_POISSON;
    let table = ContactTable::build(
        (&wy, &wz),
        (&ry, &rz),
        mounting,
        0.014,
        5e-5,
        poisson,
        ContactModel::Hertz,
    )
    .ok()?;
    let n = 20_001;
    let s: Vec<f64> = (0..n).map(|i| i as f64 * 0.05).collect();
    let wave = |a: f64| {
        s.iter()
            .map(|&x| a * (x * std::f64::consts::PI).sin())
            .collect()
    };
    let track = Track::new(
        -100.0,
        2000.0,
        vec![0.0; 2],
        vec![0.0; 2],
        0.0,
        0.05,
        [wave(1e-4), wave(2e-4), wave(1e-4), wave(-2e-4)],
    )
    .ok()?;
    let law = ContactLaw {
        mu: 0.3,
        shear_modulus: railwear_contact::hertz::STEEL_YOUNG / (2.0 * (1.0 + poisson)),
    };
    let spec = if motor {
        preset::motor_crh380a()
    } else {
        preset::unpowered_crh380a()
    };
    let load = spec.static_wheel_load();
    let m = CarModel::new(spec, table, law, track, 300.0 / 3.6, 50.0).ok()?;
    let x = m.initial_state(load).ok()?;
    Some((m, x))
}

fn bench_cars(c: &mut Criterion) {
    let Some((mut car, mut x)) = model(false) else {
        eprintln!("bench setup failed (profiles in benches/data?)");
        return;
    };
    let mut dxdt = vec![0.0; x.len()];
    c.bench_function("unpowered_car_rhs", |b| {
        b.iter(|| car.rhs(black_box(0.1), &x, &mut dxdt))
    });
    let Ok(mut rk) = Rk4::new(x.len()) else {
        return;
    };
    // The unpowered car's step as the cycle takes it (vehicle.DEFAULT_DT, 2e-3 / 3 s).
    let du = 2e-3 / 3.0;
    let mut t = 0.0;
    c.bench_function("unpowered_car_rk4_step_6.7e-4", |b| {
        b.iter(|| {
            if rk.step(&mut car, t, black_box(&mut x), du).is_err() {
                eprintln!("step failed at t = {t}");
            }
            t += du;
        })
    });
    let dt = 4e-4;
    let Some((mut motor, mut xm)) = model(true) else {
        return;
    };
    let Ok(mut rkm) = Rk4::new(xm.len()) else {
        return;
    };
    let mut tm = 0.0;
    // 20 drive steps of 2e-5 s, and the cycle's 10 of 4e-5 s.
    for (name, substeps) in [
        ("motor_car_multirate_step_4e-4", 20),
        ("motor_car_multirate_step_4e-4_drives_4e-5", 10),
    ] {
        c.bench_function(name, |b| {
            b.iter(|| {
                motor.advance_drives(tm, black_box(&mut xm), dt, substeps);
                if rkm.step(&mut motor, tm, &mut xm, dt).is_err() {
                    eprintln!("step failed at t = {tm}");
                }
                tm += dt;
            })
        });
    }
}

criterion_group!(benches, bench_cars);
criterion_main!(benches);
