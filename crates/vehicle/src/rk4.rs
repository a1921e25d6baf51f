//! Classical fixed-step fourth-order Runge–Kutta.

use crate::integrator::{check_initial_state, IntegrationStats, Integrator, OutputGrid, GRID_TOL};
use crate::{check_dims, finite, first_non_finite, positive, System, VehicleError};

/// Fixed-step RK4 with stage buffers sized once at construction.
///
/// The step is passed per call to [`Rk4::step`] and [`Rk4::integrate`]; the
/// [`Integrator`] interface uses the step stored by [`Rk4::with_step`] or
/// [`Rk4::set_step`].
#[derive(Debug, Clone)]
pub struct Rk4 {
    k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    tmp: Vec<f64>,
    dt: Option<f64>,
}

impl Rk4 {
    /// Creates an integrator for systems of dimension `dim` (> 0).
    pub fn new(dim: usize) -> Result<Self, VehicleError> {
        if dim == 0 {
            return Err(VehicleError::InvalidArgument {
                name: "dim",
                value: 0.0,
                reason: "must be > 0",
            });
        }
        Ok(Self {
            k1: vec![0.0; dim],
            k2: vec![0.0; dim],
            k3: vec![0.0; dim],
            k4: vec![0.0; dim],
            tmp: vec![0.0; dim],
            dt: None,
        })
    }

    /// Creates an integrator for systems of dimension `dim` (> 0) that takes steps of
    /// `dt` (finite, > 0) in [`Integrator::integrate_to`].
    pub fn with_step(dim: usize, dt: f64) -> Result<Self, VehicleError> {
        let mut rk = Self::new(dim)?;
        rk.set_step(dt)?;
        Ok(rk)
    }

    /// Sets the step used by [`Integrator::integrate_to`] (finite, > 0).
    pub fn set_step(&mut self, dt: f64) -> Result<(), VehicleError> {
        self.dt = Some(positive("dt", dt)?);
        Ok(())
    }

    /// The step used by [`Integrator::integrate_to`], if one is set.
    pub fn step_size(&self) -> Option<f64> {
        self.dt
    }

    /// Dimension the integrator was built for.
    pub fn dim(&self) -> usize {
        self.k1.len()
    }

    /// Advances `x` from `t` to `t + dt` in place. No allocation.
    ///
    /// On [`VehicleError::Unstable`] (a non-finite new state) `x` keeps the state at `t`,
    /// so the caller can inspect the last good state.
    pub fn step<S: System>(
        &mut self,
        sys: &mut S,
        t: f64,
        x: &mut [f64],
        dt: f64,
    ) -> Result<(), VehicleError> {
        check_dims(self.dim(), sys, x)?;
        finite("t", t)?;
        positive("dt", dt)?;
        self.step_unchecked(sys, t, x, dt)
    }

    /// The step without argument checks (the caller has validated them).
    fn step_unchecked<S: System>(
        &mut self,
        sys: &mut S,
        t: f64,
        x: &mut [f64],
        dt: f64,
    ) -> Result<(), VehicleError> {
        let h2 = 0.5 * dt;
        sys.rhs(t, x, &mut self.k1)?;
        for ((y, &xi), &k) in self.tmp.iter_mut().zip(x.iter()).zip(&self.k1) {
            *y = xi + h2 * k;
        }
        sys.rhs(t + h2, &self.tmp, &mut self.k2)?;
        for ((y, &xi), &k) in self.tmp.iter_mut().zip(x.iter()).zip(&self.k2) {
            *y = xi + h2 * k;
        }
        sys.rhs(t + h2, &self.tmp, &mut self.k3)?;
        for ((y, &xi), &k) in self.tmp.iter_mut().zip(x.iter()).zip(&self.k3) {
            *y = xi + dt * k;
        }
        sys.rhs(t + dt, &self.tmp, &mut self.k4)?;
        let h6 = dt / 6.0;
        for (i, y) in self.tmp.iter_mut().enumerate() {
            *y = x[i] + h6 * (self.k1[i] + 2.0 * (self.k2[i] + self.k3[i]) + self.k4[i]);
        }
        if let Some(index) = first_non_finite(&self.tmp) {
            return Err(VehicleError::Unstable { t: t + dt, index });
        }
        x.copy_from_slice(&self.tmp);
        Ok(())
    }

    /// Integrates `n_steps` fixed steps of `dt` from `t0`; `x` holds the initial state on
    /// entry and the final state on return. `observer(t, x)` is called at `t0` and after
    /// every step. Returns the final time `t0 + n_steps dt` (accumulated as
    /// t0 + i dt, not by repeated addition, to avoid drift).
    pub fn integrate<S: System, F: FnMut(f64, &[f64])>(
        &mut self,
        sys: &mut S,
        t0: f64,
        x: &mut [f64],
        dt: f64,
        n_steps: usize,
        mut observer: F,
    ) -> Result<f64, VehicleError> {
        check_dims(self.dim(), sys, x)?;
        finite("t0", t0)?;
        positive("dt", dt)?;
        if let Some(index) = first_non_finite(x) {
            return Err(VehicleError::InvalidArgument {
                name: "x",
                value: x[index],
                reason: "initial state must be finite",
            });
        }
        observer(t0, x);
        let mut t = t0;
        for i in 0..n_steps {
            self.step_unchecked(sys, t, x, dt)?;
            t = t0 + (i + 1) as f64 * dt;
            observer(t, x);
        }
        Ok(t)
    }
}

impl Integrator for Rk4 {
    fn dim(&self) -> usize {
        self.k1.len()
    }

    /// Fixed steps of the stored step dt (see [`Rk4::with_step`]).
    ///
    /// `output_dt` must be an integer multiple m of dt within 1e-9 relative, else
    /// [`VehicleError::InvalidArgument`] named `output_dt`; the steps are then taken as
    /// output_dt / m (equal to dt within that tolerance) so that every output time is a
    /// step end. Step i starts at t0 + i · output_dt / m (no accumulated drift). If
    /// t_end − t0 is not a multiple of the step, the last step is shortened to end on
    /// `t_end`; otherwise the last full step ends exactly on `t_end`.
    fn integrate_to<S, F>(
        &mut self,
        sys: &mut S,
        t0: f64,
        x: &mut [f64],
        t_end: f64,
        output_dt: f64,
        mut observer: F,
    ) -> Result<IntegrationStats, VehicleError>
    where
        S: System,
        F: FnMut(f64, &[f64]) -> Result<(), VehicleError>,
    {
        check_dims(self.k1.len(), sys, x)?;
        let grid = OutputGrid::new(t0, t_end, output_dt)?;
        let dt = self.dt.ok_or(VehicleError::InvalidArgument {
            name: "dt",
            value: f64::NAN,
            reason: "no step set: build with Rk4::with_step or call set_step",
        })?;
        let ratio = output_dt / dt;
        let m = ratio.round();
        if !ratio.is_finite() || m < 1.0 || (ratio - m).abs() > GRID_TOL * ratio {
            return Err(VehicleError::InvalidArgument {
                name: "output_dt",
                value: output_dt,
                reason: "must be an integer multiple of the RK4 step dt (within 1e-9 relative)",
            });
        }
        check_initial_state(x)?;
        // The grid bounds the number of outputs; the number of steps (m per output) must
        // be bounded too, so that every step index is exact as an f64.
        let steps_per_output = m as usize;
        let h = output_dt / m;
        let q = (t_end - t0) / h;
        if !q.is_finite() || q >= 9_007_199_254_740_992.0 {
            return Err(VehicleError::InvalidArgument {
                name: "dt",
                value: dt,
                reason: "(t_end - t0) / dt must be below 2^53 steps",
            });
        }
        // Full steps: at least up to the last output (which may exceed t_end by rounding).
        let n_full = ((q + GRID_TOL).floor() as usize).max(grid.last * steps_per_output);
        let remainder = t_end - (t0 + n_full as f64 * h);
        let partial = n_full == 0 || remainder > GRID_TOL * h;
        let n_total = n_full + usize::from(partial);

        observer(grid.time(0), x)?;
        let mut next = 1usize;
        for i in 0..n_total {
            let t = t0 + i as f64 * h;
            let t_next = if i + 1 == n_total {
                t_end
            } else {
                t0 + (i + 1) as f64 * h
            };
            self.step_unchecked(sys, t, x, t_next - t)?;
            if next <= grid.last && i + 1 == next * steps_per_output {
                observer(grid.time(next), x)?;
                next += 1;
            }
        }
        Ok(IntegrationStats {
            steps: n_total,
            rejected: 0,
            rhs_evals: 4 * n_total,
        })
    }
}
