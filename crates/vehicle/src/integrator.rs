//! The common interface of the fixed-step ([`crate::Rk4`]) and adaptive
//! ([`crate::DormandPrince`]) integrators.
//!
//! A simulation written against [`Integrator`] is generic over the method and
//! dispatched statically: `fn simulate<I: Integrator>(integ: &mut I, ..)`. Both
//! integrators report the state on the same output grid t_k = t0 + k · output_dt, so a
//! caller can switch methods without touching its output handling.

use crate::{finite, first_non_finite, positive, System, VehicleError};

/// Relative tolerance used when comparing times on the output grid (and, for RK4, the
/// step grid): an output time may exceed `t_end` by this fraction of `output_dt`.
pub(crate) const GRID_TOL: f64 = 1e-9;

/// Largest number of grid intervals accepted, so every index is exact as an `f64`.
const MAX_INTERVALS: f64 = 9_007_199_254_740_992.0; // 2^53

/// Counters of one [`Integrator::integrate_to`] run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct IntegrationStats {
    /// Accepted steps (every step for a fixed-step method, including a shortened last
    /// step).
    pub steps: usize,
    /// Rejected step attempts (always 0 for a fixed-step method).
    pub rejected: usize,
    /// Right-hand-side evaluations.
    pub rhs_evals: usize,
}

/// A time integrator that advances a [`System`] and reports its state on a uniform
/// output grid.
///
/// The method is generic (not object safe) so that the system's right-hand side and the
/// observer are inlined into the time loop.
pub trait Integrator {
    /// Dimension the integrator was built for.
    fn dim(&self) -> usize;

    /// Integrates from `t0` to `t_end` (> t0); `x` holds the initial state on entry and
    /// the state at `t_end` on return.
    ///
    /// `observer(t_k, x_k)` is called at t_k = t0 + k · output_dt for k = 0, 1, …, K with
    /// K = floor((t_end − t0) / output_dt + 1e-9); t_K is clamped to `t_end` when it
    /// exceeds it by rounding. Steps and output times are independent for an adaptive
    /// method (states between step ends come from its dense output); a fixed-step
    /// method may require the output grid to lie on its step grid.
    ///
    /// An error returned by the observer (e.g. a derailment criterion) stops the run
    /// and is returned unchanged; `x` then holds the state passed to that observer call.
    /// On [`VehicleError::Unstable`] `x` holds the last finite accepted state.
    fn integrate_to<S, F>(
        &mut self,
        sys: &mut S,
        t0: f64,
        x: &mut [f64],
        t_end: f64,
        output_dt: f64,
        observer: F,
    ) -> Result<IntegrationStats, VehicleError>
    where
        S: System,
        F: FnMut(f64, &[f64]) -> Result<(), VehicleError>;
}

/// The output grid t_k = t0 + k · dt, k = 0..=last, clamped to `t_end`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct OutputGrid {
    t0: f64,
    t_end: f64,
    dt: f64,
    /// Index K of the last output time.
    pub(crate) last: usize,
}

impl OutputGrid {
    /// Validates `t0`, `t_end` (> t0) and `output_dt` (> 0) and counts the outputs.
    pub(crate) fn new(t0: f64, t_end: f64, output_dt: f64) -> Result<Self, VehicleError> {
        finite("t0", t0)?;
        finite("t_end", t_end)?;
        if t_end <= t0 {
            return Err(VehicleError::InvalidArgument {
                name: "t_end",
                value: t_end,
                reason: "must be > t0 (forward integration only)",
            });
        }
        positive("output_dt", output_dt)?;
        let intervals = ((t_end - t0) / output_dt + GRID_TOL).floor();
        if !intervals.is_finite() || intervals >= MAX_INTERVALS {
            return Err(VehicleError::InvalidArgument {
                name: "output_dt",
                value: output_dt,
                reason: "(t_end - t0) / output_dt must be below 2^53",
            });
        }
        Ok(Self {
            t0,
            t_end,
            dt: output_dt,
            last: intervals as usize,
        })
    }

    /// Output time k (k <= last), never beyond `t_end`.
    pub(crate) fn time(&self, k: usize) -> f64 {
        (self.t0 + k as f64 * self.dt).min(self.t_end)
    }
}

/// Refuses a non-finite initial state.
pub(crate) fn check_initial_state(x: &[f64]) -> Result<(), VehicleError> {
    match first_non_finite(x) {
        Some(index) => Err(VehicleError::InvalidArgument {
            name: "x",
            value: x[index],
            reason: "initial state must be finite",
        }),
        None => Ok(()),
    }
}
