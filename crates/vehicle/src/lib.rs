//! Time integration for the railwear multibody vehicle model.
//!
//! * [`System`]: a first-order ODE x' = f(t, x), dispatched statically (generics, no
//!   trait objects in the hot path).
//! * [`Rk4`]: classical fixed-step Runge–Kutta with buffers allocated once.
//! * [`drivetrain`]: the standalone drive train of one motored axle (motor, coupling,
//!   gear mesh, wheelset on the rail), the first model built on them.
//! * [`DormandPrince`]: adaptive Dormand–Prince 5(4) with error control, FSAL, and
//!   buffers allocated once.
//!
//! Every accepted step checks that all states are finite; a non-finite state is reported
//! as [`VehicleError::Unstable`] with its time and index, never returned silently.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod car;
pub mod car_file;
mod dopri;
pub mod drivetrain;
mod integrator;
pub use integrator::{IntegrationStats, Integrator};
pub mod preset;
pub mod quantity;
mod rk4;
pub mod run;
pub mod track;
pub mod wheelrail;

pub use dopri::{AdaptiveOptions, AdaptiveStats, DormandPrince};
pub use rk4::Rk4;

/// Errors of the vehicle crate.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VehicleError {
    /// An argument is out of range or not finite.
    #[error("invalid argument `{name}` = {value}: {reason}")]
    InvalidArgument {
        /// Argument name as in the API.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// What it must satisfy.
        reason: &'static str,
    },
    /// A slice or system has the wrong dimension.
    #[error("dimension mismatch for `{name}`: expected {expected}, got {got}")]
    DimensionMismatch {
        /// Which argument (e.g. "x", "sys.dim()").
        name: &'static str,
        /// Dimension the integrator was built for.
        expected: usize,
        /// Dimension passed.
        got: usize,
    },
    /// A state became non-finite (NaN or infinite) at the end of a step.
    #[error("integration unstable: state {index} is not finite at t = {t}")]
    Unstable {
        /// Time at the end of the failed step (s).
        t: f64,
        /// Index of the first non-finite state.
        index: usize,
    },
    /// The adaptive step size fell below its minimum (stiffness or a singularity).
    #[error("step size {h} below minimum at t = {t}")]
    StepSizeTooSmall {
        /// Time reached (s).
        t: f64,
        /// Rejected step size (s).
        h: f64,
    },
    /// The adaptive integrator exceeded its step budget.
    #[error("maximum number of steps {steps} exceeded at t = {t}")]
    MaxStepsExceeded {
        /// Time reached (s).
        t: f64,
        /// Steps attempted.
        steps: usize,
    },
    /// An error reported by a model's right-hand side.
    #[error("model error at t = {t}: {message}")]
    Model {
        /// Time of the evaluation (s).
        t: f64,
        /// Description from the model.
        message: String,
    },
}

/// A first-order ODE system x' = f(t, x) of fixed dimension.
///
/// `rhs` takes `&mut self` so models can keep scratch buffers and caches without
/// allocating in the time loop.
pub trait System {
    /// Number of states.
    fn dim(&self) -> usize;
    /// Writes f(t, x) into `dxdt` (both of length [`System::dim`]).
    fn rhs(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<(), VehicleError>;
}

/// Index of the first non-finite entry, if any.
pub(crate) fn first_non_finite(x: &[f64]) -> Option<usize> {
    x.iter().position(|v| !v.is_finite())
}

/// Checks the lengths of the integrator, the system and the state slice.
pub(crate) fn check_dims<S: System>(
    expected: usize,
    sys: &S,
    x: &[f64],
) -> Result<(), VehicleError> {
    if sys.dim() != expected {
        return Err(VehicleError::DimensionMismatch {
            name: "sys.dim()",
            expected,
            got: sys.dim(),
        });
    }
    if x.len() != expected {
        return Err(VehicleError::DimensionMismatch {
            name: "x",
            expected,
            got: x.len(),
        });
    }
    Ok(())
}

/// Returns `Ok(v)` if `v` is finite.
pub(crate) fn finite(name: &'static str, v: f64) -> Result<f64, VehicleError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(VehicleError::InvalidArgument {
            name,
            value: v,
            reason: "must be finite",
        })
    }
}

/// Returns `Ok(v)` if `v` is finite and > 0.
pub(crate) fn positive(name: &'static str, v: f64) -> Result<f64, VehicleError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(VehicleError::InvalidArgument {
            name,
            value: v,
            reason: "must be finite and > 0",
        })
    }
}

/// Returns `Ok(v)` if `v` is finite and >= 0.
pub(crate) fn non_negative(name: &'static str, v: f64) -> Result<f64, VehicleError> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(VehicleError::InvalidArgument {
            name,
            value: v,
            reason: "must be finite and >= 0",
        })
    }
}

/// Number of fixed steps of `dt` in `duration` for a run recording every `output_every`
/// steps, with the arguments checked (both times > 0, at least one and at most 2e9
/// steps, `output_every` >= 1).
pub(crate) fn fixed_steps(
    duration: f64,
    dt: f64,
    output_every: usize,
) -> Result<usize, VehicleError> {
    positive("duration", duration)?;
    positive("dt", dt)?;
    if output_every == 0 {
        return Err(VehicleError::InvalidArgument {
            name: "output_every",
            value: 0.0,
            reason: "must be >= 1",
        });
    }
    let n_steps = (duration / dt).round();
    if !(1.0..=2e9).contains(&n_steps) {
        return Err(VehicleError::InvalidArgument {
            name: "dt",
            value: dt,
            reason: "duration / dt must give between 1 and 2e9 steps",
        });
    }
    Ok(n_steps as usize)
}
