//! Running a car model along its track and recording the contact histories.

use crate::car::CarModel;
use crate::wheelrail::ContactState;
use crate::{Rk4, System, VehicleError};

/// Quantities recorded per wheel and contact at every output sample.
pub const CONTACT_FIELDS: [&str; 16] = [
    "normal_force",
    "a",
    "b",
    "xi",
    "eta",
    "phi",
    "fx",
    "fy",
    "mz",
    "wheel_y",
    "radius",
    "angle",
    "track_fx",
    "track_fy",
    "track_fz",
    "table_y",
];

/// Quantities recorded per drive (motor car) at every output sample.
pub const GEAR_FIELDS: [&str; 7] = [
    "mesh_force",
    "dte",
    "stress_nominal",
    "stress_hertz",
    "contact_state",
    "motor_torque",
    "coupling_torque",
];

/// An unstable integration, with the position on the track in its message.
fn located(e: VehicleError, model: &CarModel) -> VehicleError {
    match e {
        VehicleError::Unstable { t, index } => VehicleError::Model {
            t,
            message: format!(
                "integration unstable: state {index} not finite at s = {:.1} m (reduce dt)",
                model.position(t)
            ),
        },
        other => other,
    }
}

/// Names of the per-drive gear statistics in [`CarHistory::gear_statistics`].
pub const GEAR_STATISTICS: [&str; 10] = [
    "mesh_force_mean",
    "mesh_force_std",
    "mesh_force_max",
    "dte_mean",
    "dte_std",
    "stress_hertz_mean",
    "stress_hertz_std",
    "stress_hertz_max",
    "stress_nominal_mean",
    "stress_nominal_std",
];

/// Limits checked on the recorded samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SafetyLimits {
    /// Derailment quotient Y/Q of a wheel, averaged over `quotient_window` of running
    /// (EN 14363: 0.8 over 2 m).
    pub quotient: f64,
    /// Running distance of the Y/Q average (m).
    pub quotient_window: f64,
    /// Running distance a wheel may be off the rail before the run counts as a lift-off
    /// (m): momentary unloading to zero by short-wave irregularities is a load event,
    /// not a derailment.
    pub lift_off_distance: f64,
}

impl Default for SafetyLimits {
    /// EN 14363's flange-climbing limit, (Y/Q) 0.8 as a 2 m sliding mean; a lift-off
    /// over 1 m of running (assumption: about the length of a wheel's contact loss in a
    /// genuine jump, far beyond the millimetres of a short-wave unloading).
    fn default() -> Self {
        Self {
            quotient: 0.8,
            quotient_window: 2.0,
            lift_off_distance: 1.0,
        }
    }
}

/// Recorded histories of a run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CarHistory {
    /// Time of each sample (s).
    pub time: Vec<f64>,
    /// Arc length of the car centre (m).
    pub position: Vec<f64>,
    /// Contact fields, sample-major: [sample][wheel][contact][field] flattened, fields as
    /// [`CONTACT_FIELDS`].
    pub contacts: Vec<f64>,
    /// Generalised positions of every sample (sample-major).
    pub coordinates: Vec<f64>,
    /// Gear fields, sample-major: [sample][drive][field], fields as [`GEAR_FIELDS`].
    pub gear: Vec<f64>,
    /// Drives (0 for the unpowered car).
    pub n_drives: usize,
    /// Gear statistics over every drive step per drive: mean, std and max of the mesh
    /// force; mean and std of the DTE; mean, std and max of the Hertzian contact stress;
    /// mean and std of the nominal stress ([`GEAR_STATISTICS`]).
    pub gear_statistics: Vec<f64>,
    /// Wheels (2 per wheelset).
    pub n_wheels: usize,
    /// Degrees of freedom.
    pub n_dof: usize,
}

fn fields(c: &ContactState) -> [f64; 16] {
    [
        c.normal, c.a, c.b, c.xi, c.eta, c.phi, c.fx, c.fy, c.mz, c.wheel_y, c.radius, c.angle,
        c.force[0], c.force[1], c.force[2], c.table_y,
    ]
}

/// Integrates `model` from state `x` for `duration` (s) with RK4 steps of `dt`, recording
/// every `output_every` steps (and the initial state). Stops with an error naming time and
/// position on a non-finite state, a derailed wheelset, a wheel off the rail (lift-off)
/// or a derailment quotient beyond `limits`.
///
/// How a car run is integrated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Integration {
    /// Fixed-step RK4 of the run's `dt`. With drives (motor car) and `drive_substeps` > 1
    /// the integration is multi-rate: in each step the rotors and pinions are first
    /// advanced in `drive_substeps` steps (resolving the gear mesh), the wheelsets' spin
    /// and the gearbox housings moving linearly meanwhile; then the rest of the car takes
    /// the step with the meshes' mean torques. With `drive_substeps` <= 1 everything
    /// takes the step together.
    Rk4 {
        /// Drive steps per car step.
        drive_substeps: usize,
    },
    /// Adaptive Dormand–Prince 5(4) for everything (single-rate), outputs from its dense
    /// output; gear statistics then come from the output samples.
    Adaptive(crate::AdaptiveOptions),
}

/// Integrates `model` (see [`Integration`]) from state `x` for `duration` (s), recording
/// every `output_every` steps of `dt` (and the initial state). Stops with an error naming
/// time and position on a non-finite state, a derailed wheelset, a wheel off the rail
/// (lift-off) or a derailment quotient beyond `limits`.
#[allow(clippy::too_many_arguments)]
pub fn run_car(
    model: &mut CarModel,
    x: &mut [f64],
    duration: f64,
    dt: f64,
    output_every: usize,
    integration: Integration,
    limits: SafetyLimits,
) -> Result<CarHistory, VehicleError> {
    let n_steps = crate::fixed_steps(duration, dt, output_every)?;
    let dim = model.state_len();
    let n_wheels = 2 * model.wheelsets().len();
    let n_dof = model.dof();
    let n_out = n_steps / output_every + 1;
    let n_drives = model.gear().len();
    let mut h = CarHistory {
        n_wheels,
        n_dof,
        n_drives,
        ..Default::default()
    };
    h.gear.reserve(n_out * n_drives * GEAR_FIELDS.len());
    h.time.reserve(n_out);
    h.position.reserve(n_out);
    h.contacts
        .reserve(n_out * n_wheels * 2 * CONTACT_FIELDS.len());
    h.coordinates.reserve(n_out * n_dof);
    let mut scratch = vec![0.0; dim];
    let adaptive = matches!(integration, Integration::Adaptive(_));
    // Sliding Y/Q means per wheel over the samples of one window.
    crate::positive("quotient limit", limits.quotient)?;
    crate::positive("quotient window", limits.quotient_window)?;
    crate::positive("lift-off distance", limits.lift_off_distance)?;
    let ds_sample = model.speed() * dt * output_every as f64;
    if ds_sample > limits.quotient_window {
        return Err(VehicleError::InvalidArgument {
            name: "output_every",
            value: output_every as f64,
            reason: "output samples further apart than the Y/Q window: record more often",
        });
    }
    let window = ((limits.quotient_window / ds_sample).round() as usize).max(1);
    let mut quotients: Vec<std::collections::VecDeque<f64>> =
        vec![std::collections::VecDeque::with_capacity(window + 1); n_wheels];
    // Position where each wheel lost contact, if it is off the rail.
    let mut off_since: Vec<Option<f64>> = vec![None; n_wheels];
    let mut record = |model: &mut CarModel, t: f64, x: &[f64]| -> Result<(), VehicleError> {
        // Contacts (and meshes) at exactly this state.
        model.coupled();
        if adaptive {
            model.sample_gear_at(t);
        }
        model.rhs(t, x, &mut scratch)?;
        let s = model.position(t);
        h.time.push(t);
        h.position.push(s);
        for (wheel, c) in model.contacts().iter().enumerate() {
            let q: f64 = c.iter().map(|k| k.force[2]).sum();
            if q.is_nan() || q <= 0.0 {
                let since = *off_since[wheel].get_or_insert(s);
                if s - since > limits.lift_off_distance {
                    return Err(VehicleError::Model {
                        t,
                        message: format!(
                            "wheel {} ({}) lifted off the rail from s = {since:.1} m to {s:.1} m",
                            wheel / 2 + 1,
                            if wheel % 2 == 0 { "left" } else { "right" }
                        ),
                    });
                }
                for k in c {
                    h.contacts.extend_from_slice(&fields(k));
                }
                continue;
            }
            off_since[wheel] = None;
            let y: f64 = c.iter().map(|k| k.force[1]).sum();
            let dq = &mut quotients[wheel];
            dq.push_back(y.abs() / q);
            if dq.len() > window {
                dq.pop_front();
            }
            let mean = dq.iter().sum::<f64>() / dq.len() as f64;
            if dq.len() == window && mean > limits.quotient {
                return Err(VehicleError::Model {
                    t,
                    message: format!(
                        "derailment quotient Y/Q = {mean:.2} of wheel {} ({}) beyond {} over {} m at s = {s:.1} m",
                        wheel / 2 + 1,
                        if wheel % 2 == 0 { "left" } else { "right" },
                        limits.quotient,
                        limits.quotient_window
                    ),
                });
            }
            for k in c {
                h.contacts.extend_from_slice(&fields(k));
            }
        }
        for g in model.gear() {
            h.gear.extend_from_slice(&[
                g.mesh_force,
                g.dte,
                g.stress_nominal,
                g.stress_hertz,
                g.contact_state,
                g.motor_torque,
                g.coupling_torque,
            ]);
        }
        h.coordinates.extend_from_slice(&x[..n_dof]);
        Ok(())
    };
    let stats_from = match integration {
        Integration::Adaptive(opts) => {
            // The integrator holds the model; the outputs are evaluated on a copy.
            let mut probe = model.clone();
            let mut dp = crate::DormandPrince::new(dim, opts)?;
            crate::Integrator::integrate_to(
                &mut dp,
                model,
                0.0,
                x,
                duration,
                dt * output_every as f64,
                |t, xs| record(&mut probe, t, xs),
            )
            .map_err(|e| located(e, model))?;
            Some(probe)
        }
        Integration::Rk4 { drive_substeps } => {
            let mut rk = Rk4::new(dim)?;
            record(model, 0.0, x)?;
            let multirate = drive_substeps > 1 && model.has_drives();
            for i in 0..n_steps {
                let t = i as f64 * dt;
                if multirate {
                    model.advance_drives(t, x, dt, drive_substeps);
                } else {
                    model.sample_gear_at(t);
                }
                rk.step(model, t, x, dt).map_err(|e| located(e, model))?;
                if (i + 1) % output_every == 0 {
                    record(model, (i + 1) as f64 * dt, x)?;
                }
            }
            None
        }
    };
    let stats_model = stats_from.as_ref().unwrap_or(model);
    for g in stats_model.gear_stats() {
        let sd = g.std();
        h.gear_statistics.extend_from_slice(&[
            g.mean[0], sd[0], g.max[0], g.mean[1], sd[1], g.mean[2], sd[2], g.max[1], g.mean[3],
            sd[3],
        ]);
    }
    Ok(h)
}
