//! Behaviour of the standalone drive train at 300 km/h: steady traction, static
//! transmission error, the mesh-frequency content of the mesh force, back-flank contact.

use railwear_gear::{GearPair, SpeedController};
use railwear_vehicle::drivetrain::{
    simulate_drivetrain, Drivetrain, DrivetrainHistory, DrivetrainParams, MotorDrive,
};
use railwear_vehicle::VehicleError;

const V300: f64 = 300.0 / 3.6;

fn preset() -> DrivetrainParams {
    DrivetrainParams::crh380a().expect("preset is valid")
}

fn run(
    p: DrivetrainParams,
    duration: f64,
    dt: f64,
) -> Result<(Drivetrain, DrivetrainHistory), VehicleError> {
    let mut sys = Drivetrain::new(p)?;
    let mut x = sys.steady_state(V300)?;
    let h = simulate_drivetrain(&mut sys, &mut x, duration, dt, 1)?;
    Ok((sys, h))
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

/// Amplitude of the Fourier component of `v` (sampled at `dt`) at `f` (Hz).
fn amplitude(v: &[f64], dt: f64, f: f64) -> f64 {
    let m = mean(v);
    let (mut re, mut im) = (0.0, 0.0);
    for (k, x) in v.iter().enumerate() {
        let ph = 2.0 * std::f64::consts::PI * f * k as f64 * dt;
        re += (x - m) * ph.cos();
        im += (x - m) * ph.sin();
    }
    2.0 * (re * re + im * im).sqrt() / v.len() as f64
}

#[test]
fn holds_the_set_speed_with_the_resistance_on_the_creep_forces() -> Result<(), VehicleError> {
    let (sys, h) = run(preset(), 0.5, 1e-5)?;
    let n = h.time.len();
    let tail = n / 2..n;
    // Mean creep force per wheel balances half the axle's resistance (3.3 kN, the
    // paper's figure the preset is calibrated to).
    let fx = mean(&h.creep_force[tail.clone()]);
    let r = sys.resistance(V300) / 2.0;
    assert!((fx / r - 1.0).abs() < 0.02, "creep force {fx} vs {r}");
    assert!((fx - 3.3e3).abs() < 0.05e3);
    // Speed held, driven wheel slightly faster than the train (negative creepage).
    let v = mean(&h.speed[tail.clone()]);
    assert!((v - V300).abs() < 5e-3, "{v}"); // within 0.02 km/h
    let xi = mean(&h.creepage[tail.clone()]);
    assert!(xi < 0.0 && xi > -1e-3, "creepage {xi}");
    // Drive flank throughout, mesh force near the static value T / rb1.
    assert!(h.contact_state[tail.clone()].iter().all(|&c| c == 1.0));
    let (rb1, _) = sys.mesh().base_radii();
    let f_static = mean(&h.motor_torque[tail.clone()]) / rb1;
    let f_mesh = mean(&h.mesh_force[tail]);
    assert!(
        (f_mesh / f_static - 1.0).abs() < 0.01,
        "{f_mesh} vs {f_static}"
    );
    Ok(())
}

#[test]
fn static_transmission_error_is_force_over_mean_stiffness() -> Result<(), VehicleError> {
    // Constant stiffness (overlap ratio exactly 1): the quasi-static DTE is F / k exactly.
    let mut p = preset();
    let mut spec = *p.gear.spec();
    spec.b = std::f64::consts::PI * spec.mn / spec.beta.sin();
    p.gear = GearPair::new(spec).map_err(|e| VehicleError::Model {
        t: 0.0,
        message: e.to_string(),
    })?;
    let (sys, h) = run(p, 0.3, 1e-5)?;
    let n = h.time.len();
    let tail = n / 2..n;
    let k = sys.mesh().mean_stiffness();
    let gap = sys.mesh().gap();
    let te = mean(&h.dte[tail.clone()]) - gap;
    let f = mean(&h.mesh_force[tail]);
    assert!((te * k / f - 1.0).abs() < 1e-3, "{te} vs {}", f / k);

    // The preset's varying stiffness: F / k_mean within the spread of 1/k.
    let (sys, h) = run(preset(), 0.3, 1e-5)?;
    let n = h.time.len();
    let tail = n / 2..n;
    let te = mean(&h.dte[tail.clone()]) - sys.mesh().gap();
    let f = mean(&h.mesh_force[tail]);
    let k = sys.mesh().mean_stiffness();
    assert!((te * k / f - 1.0).abs() < 0.02, "{te} vs {}", f / k);
    Ok(())
}

#[test]
fn mesh_force_spectrum_peaks_at_the_mesh_frequency() -> Result<(), VehicleError> {
    let dt = 1e-5;
    let (sys, h) = run(preset(), 0.2, dt)?;
    let n = h.time.len();
    let tail = &h.mesh_force[n / 4..];
    let omega = mean(&h.omega_wheel[n / 4..]);
    let z2 = f64::from(sys.params().gear.spec().z2);
    let f_mesh = z2 * omega / (2.0 * std::f64::consts::PI);
    // Scan 50 Hz .. 8 kHz in 5 Hz steps: the largest component is the mesh frequency.
    let (mut best_f, mut best_a) = (0.0, 0.0);
    let mut f = 50.0;
    while f < 8000.0 {
        let a = amplitude(tail, dt, f);
        if a > best_a {
            best_a = a;
            best_f = f;
        }
        f += 5.0;
    }
    assert!(
        (best_f - f_mesh).abs() < 10.0,
        "peak at {best_f} Hz, mesh {f_mesh} Hz"
    );
    // Its second harmonic is present, and smaller.
    let a2 = amplitude(tail, dt, 2.0 * f_mesh);
    assert!(a2 > 0.0 && a2 < best_a);
    Ok(())
}

#[test]
fn braking_torque_loads_the_back_flank() -> Result<(), VehicleError> {
    let mut p = preset();
    p.drive = MotorDrive::Torque(-600.0);
    let (_, h) = run(p, 0.1, 1e-5)?;
    let n = h.time.len();
    assert!(h.contact_state[n / 2..].iter().all(|&c| c == -1.0));
    assert!(h.mesh_force[n / 2..].iter().all(|&f| f < 0.0));
    // Braking wheel: positive creepage, backward creep force.
    assert!(mean(&h.creep_force[n / 2..]) < 0.0);
    Ok(())
}

#[test]
fn controller_saturation_accelerates_at_the_envelope() -> Result<(), VehicleError> {
    // A set speed far above the current one: torque at the envelope, integrator bounded.
    let mut p = preset();
    p.drive = MotorDrive::SetSpeed(V300 + 20.0);
    p.controller = SpeedController::new(1000.0, 200.0, 0.2).expect("valid gains");
    let motor = p.motor;
    let (_, h) = run(p, 0.2, 1e-5)?;
    let n = h.time.len();
    for k in n / 2..n {
        let limit = motor.available_torque(h.omega_motor[k]);
        assert!((h.motor_torque[k] - limit).abs() < 1e-9 * limit);
    }
    assert!(h.speed[n - 1] > h.speed[0]);
    Ok(())
}

/// The preset reads the motor car file; these are the numbers it had as constants before
/// (each sourced in `DrivetrainParams::crh380a`'s documentation), typed in again so that
/// an edit of motor.toml that moves the drive train, or the gear crate's own presets
/// drifting from the file, fails here.
#[test]
fn preset_read_from_the_motor_car_file_keeps_its_former_numbers() {
    use railwear_gear::{Coupling, TractionMotor};
    let r300 = 6.6e3;
    let car_mass = 43_862.5 + 2.0 * 2400.0 + 4.0 * 1850.0;
    let former = DrivetrainParams {
        gear: GearPair::traction_300kmh().expect("gear preset"),
        backlash_half_gap: 1e-4,
        mesh_damping_ratio: 0.05,
        tooth_friction: 0.05,
        motor: TractionMotor::crh380a().expect("motor preset"),
        controller: SpeedController::new(1000.0, 200.0, 1.0).expect("controller"),
        coupling: Coupling::crh380a().expect("coupling preset"),
        pinion_inertia: 0.1,
        wheelset_inertia: 123.0 + 5.0,
        housing_inertia: 30.0,
        housing_stiffness: 1.8e6,
        housing_damping: 2e3,
        wheel_radius: 0.43,
        wheel_load: car_mass * 9.81 / 8.0,
        rail_friction: 0.3,
        contact_curvatures: (0.5 / 0.43, 0.5 / 0.3),
        axle_mass: car_mass / 4.0,
        resistance: [0.10 * r300, 0.15 * r300 / V300, 0.75 * r300 / (V300 * V300)],
        drive: MotorDrive::SetSpeed(V300),
        rail_contact: true,
    };
    assert_eq!(preset(), former);
}
