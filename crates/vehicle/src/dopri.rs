//! Adaptive Dormand–Prince 5(4) (DOPRI5) with step-size control.
//!
//! Coefficients, error norm and step controller follow Hairer, Nørsett & Wanner,
//! "Solving Ordinary Differential Equations I", 2nd ed., sec. II.4–II.5 (DOPRI5).

use crate::integrator::{check_initial_state, IntegrationStats, Integrator, OutputGrid};
use crate::{check_dims, finite, first_non_finite, positive, System, VehicleError};

// Butcher tableau of Dormand & Prince (1980).
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
// Fifth-order weights (also the last stage row: FSAL).
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Error weights b - b* (fifth minus embedded fourth order).
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Dense output: weights d_i of the last term of the order-4 continuous extension of
// Dormand & Prince, as in Hairer's dopri5.f (HNW I, sec. II.6); d2 = 0.
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Options of [`DormandPrince`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdaptiveOptions {
    /// Relative tolerance (> 0).
    pub rtol: f64,
    /// Absolute tolerance (> 0).
    pub atol: f64,
    /// Initial step (s); `None` selects it automatically (Hairer's starting-step
    /// heuristic).
    pub h_init: Option<f64>,
    /// Largest step (s); infinity for no limit. The step that lands on the end time may
    /// be up to 1 % longer, rather than leaving a sliver step (as in Hairer's DOPRI5).
    pub h_max: f64,
    /// Smallest step (s) before [`VehicleError::StepSizeTooSmall`]; 0 means only the
    /// floating-point floor 16 eps |t|.
    pub h_min: f64,
    /// Budget of attempted steps per `integrate` or `integrate_to` call.
    pub max_steps: usize,
}

impl Default for AdaptiveOptions {
    /// rtol = atol = 1e-6 (assumption: engineering accuracy for vehicle dynamics),
    /// automatic first step, no step limits, 10^7 steps (assumption: ~100 s of
    /// simulated time at the 1e-5 s gear time scale).
    fn default() -> Self {
        Self {
            rtol: 1e-6,
            atol: 1e-6,
            h_init: None,
            h_max: f64::INFINITY,
            h_min: 0.0,
            max_steps: 10_000_000,
        }
    }
}

/// Counters of an adaptive integration.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AdaptiveStats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Right-hand-side evaluations.
    pub rhs_evals: usize,
    /// Step size proposed for the next step (s).
    pub last_h: f64,
}

/// Adaptive Dormand–Prince 5(4) integrator with buffers sized once at construction.
///
/// Through [`Integrator::integrate_to`] it reports states at arbitrary output times by
/// its dense output, so the output grid never constrains the step size.
#[derive(Debug, Clone)]
pub struct DormandPrince {
    opts: AdaptiveOptions,
    k: [Vec<f64>; 7],
    y_stage: Vec<f64>,
    y_new: Vec<f64>,
    dense: Dense,
}

/// An accepted step as seen by the step loop's callback, before the state advances.
struct AcceptedStep<'a> {
    /// Start of the step (s).
    t: f64,
    /// Step size (s).
    h: f64,
    /// End of the step (s), exactly `t_end` for the last step.
    t_new: f64,
    /// State at `t_new`.
    y1: &'a [f64],
    /// Stages; `k[0]` = f(t, y0), `k[6]` = f(t_new, y1).
    k: &'a [Vec<f64>; 7],
}

/// Buffers of the dense output: the interpolation coefficients of one step and the
/// interpolated state.
#[derive(Debug, Clone)]
struct Dense {
    /// Hairer's CONT(2..5) of `CONTD5`: y1 − y0, h k1 − (y1 − y0),
    /// (y1 − y0) − h k7 − `cont[1]`, h Σ d_i k_i (CONT(1) = y0 is the state itself).
    cont: [Vec<f64>; 4],
    /// Interpolated state.
    y_out: Vec<f64>,
}

impl Dense {
    fn new(dim: usize) -> Self {
        Self {
            cont: std::array::from_fn(|_| vec![0.0; dim]),
            y_out: vec![0.0; dim],
        }
    }

    /// Computes the interpolation coefficients of `step` from its start state `y0`.
    fn prepare(&mut self, step: &AcceptedStep<'_>, y0: &[f64]) {
        let h = step.h;
        let [k1, _, k3, k4, k5, k6, k7] = step.k;
        let [c1, c2, c3, c4] = &mut self.cont;
        for i in 0..y0.len() {
            let ydiff = step.y1[i] - y0[i];
            let bspl = h * k1[i] - ydiff;
            c1[i] = ydiff;
            c2[i] = bspl;
            c3[i] = ydiff - h * k7[i] - bspl;
            c4[i] =
                h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
        }
    }

    /// Writes the interpolated state at `t_out` (in the prepared step) into `y_out`
    /// (Hairer's `CONTD5`); a non-finite entry is [`VehicleError::Unstable`].
    fn eval(
        &mut self,
        step: &AcceptedStep<'_>,
        y0: &[f64],
        t_out: f64,
    ) -> Result<(), VehicleError> {
        let s = (t_out - step.t) / step.h;
        let s1 = 1.0 - s;
        let [c1, c2, c3, c4] = &self.cont;
        for (i, y) in self.y_out.iter_mut().enumerate() {
            *y = y0[i] + s * (c1[i] + s1 * (c2[i] + s * (c3[i] + s1 * c4[i])));
        }
        match first_non_finite(&self.y_out) {
            Some(index) => Err(VehicleError::Unstable { t: t_out, index }),
            None => Ok(()),
        }
    }
}

// Safety factor and step-ratio bounds of the controller (Hairer's DOPRI5 defaults).
const SAFETY: f64 = 0.9;
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 10.0;
// The last step may be this much longer than proposed to land on t_end (Hairer: 1.01).
const LAST_STRETCH: f64 = 1.01;

impl DormandPrince {
    /// Creates an integrator for systems of dimension `dim` (> 0) with options `opts`.
    pub fn new(dim: usize, opts: AdaptiveOptions) -> Result<Self, VehicleError> {
        if dim == 0 {
            return Err(VehicleError::InvalidArgument {
                name: "dim",
                value: 0.0,
                reason: "must be > 0",
            });
        }
        positive("rtol", opts.rtol)?;
        positive("atol", opts.atol)?;
        if let Some(h) = opts.h_init {
            positive("h_init", h)?;
        }
        if opts.h_max.is_nan() || opts.h_max <= 0.0 {
            return Err(VehicleError::InvalidArgument {
                name: "h_max",
                value: opts.h_max,
                reason: "must be > 0 (infinity allowed)",
            });
        }
        if !(opts.h_min.is_finite() && opts.h_min >= 0.0) {
            return Err(VehicleError::InvalidArgument {
                name: "h_min",
                value: opts.h_min,
                reason: "must be finite and >= 0",
            });
        }
        if opts.max_steps == 0 {
            return Err(VehicleError::InvalidArgument {
                name: "max_steps",
                value: 0.0,
                reason: "must be > 0",
            });
        }
        Ok(Self {
            opts,
            k: std::array::from_fn(|_| vec![0.0; dim]),
            y_stage: vec![0.0; dim],
            y_new: vec![0.0; dim],
            dense: Dense::new(dim),
        })
    }

    /// Dimension the integrator was built for.
    pub fn dim(&self) -> usize {
        self.y_new.len()
    }

    /// The options.
    pub fn options(&self) -> &AdaptiveOptions {
        &self.opts
    }

    /// Integrates from `t0` to `t_end` (> t0); `x` holds the initial state on entry and
    /// the state at `t_end` on return. `observer(t, x)` is called at `t0` and after every
    /// accepted step (the last one lands exactly on `t_end`). No allocation.
    ///
    /// Steps whose error estimate is not finite are rejected and retried smaller; an
    /// accepted state that is not finite gives [`VehicleError::Unstable`].
    pub fn integrate<S: System, F: FnMut(f64, &[f64])>(
        &mut self,
        sys: &mut S,
        t0: f64,
        t_end: f64,
        x: &mut [f64],
        mut observer: F,
    ) -> Result<AdaptiveStats, VehicleError> {
        check_dims(self.dim(), sys, x)?;
        finite("t0", t0)?;
        finite("t_end", t_end)?;
        if t_end <= t0 {
            return Err(VehicleError::InvalidArgument {
                name: "t_end",
                value: t_end,
                reason: "must be > t0 (forward integration only)",
            });
        }
        check_initial_state(x)?;
        observer(t0, x);
        self.drive(sys, t0, t_end, x, |step, _x, _dense| {
            observer(step.t_new, step.y1);
            Ok(())
        })
    }

    /// The step loop shared by [`DormandPrince::integrate`] and
    /// [`Integrator::integrate_to`] (arguments already validated, the observer already
    /// called at `t0`). `on_accept(step, x, dense)` runs after each accepted step while
    /// `x` still holds the state at the step's start; an error from it stops the loop.
    fn drive<S, F>(
        &mut self,
        sys: &mut S,
        t0: f64,
        t_end: f64,
        x: &mut [f64],
        mut on_accept: F,
    ) -> Result<AdaptiveStats, VehicleError>
    where
        S: System,
        F: FnMut(&AcceptedStep<'_>, &mut [f64], &mut Dense) -> Result<(), VehicleError>,
    {
        let mut stats = AdaptiveStats::default();
        sys.rhs(t0, x, &mut self.k[0])?;
        stats.rhs_evals += 1;
        let mut h = match self.opts.h_init {
            Some(h) => h,
            None => self.initial_step(sys, t0, x, &mut stats)?,
        }
        .min(self.opts.h_max)
        .min(t_end - t0);
        let mut t = t0;
        let mut last_rejected = false;
        let mut steps = 0usize;
        while t < t_end {
            if steps >= self.opts.max_steps {
                return Err(VehicleError::MaxStepsExceeded { t, steps });
            }
            steps += 1;
            let floor = self.opts.h_min.max(16.0 * f64::EPSILON * t.abs());
            if h < floor {
                return Err(VehicleError::StepSizeTooSmall { t, h });
            }
            // Land exactly on t_end; stretch the step by up to 1 % rather than leave a
            // sliver step behind (Hairer's DOPRI5 rule).
            let last = t + LAST_STRETCH * h >= t_end;
            let h_try = if last { t_end - t } else { h };
            let err = self.attempt(sys, t, x, h_try)?;
            stats.rhs_evals += 6;
            if err <= 1.0 {
                let t_new = if last { t_end } else { t + h_try };
                if let Some(index) = first_non_finite(&self.y_new) {
                    return Err(VehicleError::Unstable { t: t_new, index });
                }
                stats.accepted += 1;
                let step = AcceptedStep {
                    t,
                    h: h_try,
                    t_new,
                    y1: &self.y_new,
                    k: &self.k,
                };
                on_accept(&step, x, &mut self.dense)?;
                x.copy_from_slice(&self.y_new);
                // FSAL: the last stage is f(t_new, x_new).
                self.k.swap(0, 6);
                t = t_new;
                let mut fac = SAFETY * err.max(1e-10).powf(-0.2);
                fac = fac.clamp(FAC_MIN, if last_rejected { 1.0 } else { FAC_MAX });
                h = (h_try * fac).min(self.opts.h_max);
                last_rejected = false;
            } else {
                stats.rejected += 1;
                // A non-finite error estimate (overflow inside the stages) is a rejection.
                let fac = if err.is_finite() {
                    (SAFETY * err.powf(-0.2)).max(FAC_MIN)
                } else {
                    FAC_MIN
                };
                h = h_try * fac;
                last_rejected = true;
            }
        }
        stats.last_h = h;
        Ok(stats)
    }

    /// One trial step of size `h` from (t, x) with `k[0]` = f(t, x). Writes the 5th-order
    /// result into `y_new`, the last stage into `k[6]`, and returns the scaled RMS error
    /// (infinity if not finite).
    fn attempt<S: System>(
        &mut self,
        sys: &mut S,
        t: f64,
        x: &[f64],
        h: f64,
    ) -> Result<f64, VehicleError> {
        let n = x.len();
        let [k1, k2, k3, k4, k5, k6, k7] = &mut self.k;
        let ys = &mut self.y_stage;
        for i in 0..n {
            ys[i] = x[i] + h * A21 * k1[i];
        }
        sys.rhs(t + C2 * h, ys, k2)?;
        for i in 0..n {
            ys[i] = x[i] + h * (A31 * k1[i] + A32 * k2[i]);
        }
        sys.rhs(t + C3 * h, ys, k3)?;
        for i in 0..n {
            ys[i] = x[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
        }
        sys.rhs(t + C4 * h, ys, k4)?;
        for i in 0..n {
            ys[i] = x[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
        }
        sys.rhs(t + C5 * h, ys, k5)?;
        for i in 0..n {
            ys[i] =
                x[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
        }
        sys.rhs(t + h, ys, k6)?;
        let yn = &mut self.y_new;
        for i in 0..n {
            yn[i] = x[i] + h * (B1 * k1[i] + B3 * k3[i] + B4 * k4[i] + B5 * k5[i] + B6 * k6[i]);
        }
        sys.rhs(t + h, yn, k7)?;
        let (rtol, atol) = (self.opts.rtol, self.opts.atol);
        let mut acc = 0.0;
        for i in 0..n {
            let e =
                h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
            let sc = atol + rtol * x[i].abs().max(yn[i].abs());
            acc += (e / sc) * (e / sc);
        }
        let err = (acc / n as f64).sqrt();
        Ok(if err.is_finite() { err } else { f64::INFINITY })
    }

    /// Hairer's starting step (HNW I, sec. II.4): uses `k[0]` = f(t0, x0); `k[1]`, `k[2]` as
    /// scratch.
    fn initial_step<S: System>(
        &mut self,
        sys: &mut S,
        t0: f64,
        x: &[f64],
        stats: &mut AdaptiveStats,
    ) -> Result<f64, VehicleError> {
        let n = x.len() as f64;
        let (rtol, atol) = (self.opts.rtol, self.opts.atol);
        let (mut d0, mut d1) = (0.0, 0.0);
        for (xi, fi) in x.iter().zip(&self.k[0]) {
            let sc = atol + rtol * xi.abs();
            d0 += (xi / sc) * (xi / sc);
            d1 += (fi / sc) * (fi / sc);
        }
        let (d0, d1) = ((d0 / n).sqrt(), (d1 / n).sqrt());
        let h0 = if d0 < 1e-5 || d1 < 1e-5 || !d1.is_finite() {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        let [k1, k2, k3, ..] = &mut self.k;
        for ((y, xi), fi) in k2.iter_mut().zip(x).zip(k1.iter()) {
            *y = xi + h0 * fi;
        }
        sys.rhs(t0 + h0, k2, k3)?;
        stats.rhs_evals += 1;
        let mut d2 = 0.0;
        for ((xi, f0), f1) in x.iter().zip(k1.iter()).zip(k3.iter()) {
            let sc = atol + rtol * xi.abs();
            let v = (f1 - f0) / sc;
            d2 += v * v;
        }
        let d2 = (d2 / n).sqrt() / h0;
        let m = d1.max(d2);
        let h1 = if !m.is_finite() {
            h0
        } else if m <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / m).powf(0.2)
        };
        Ok((100.0 * h0).min(h1))
    }
}

impl Integrator for DormandPrince {
    fn dim(&self) -> usize {
        self.y_new.len()
    }

    /// Adaptive steps as in [`DormandPrince::integrate`]; the observer gets the states
    /// at the output times from the 4th-order continuous extension of Dormand & Prince
    /// (Hairer's dopri5.f `CONTD5`), or the step's own 5th-order state when an output
    /// time coincides with a step end (always for `t_end`). The output times do not
    /// affect the step sizes. No allocation.
    ///
    /// `stats.steps` counts accepted steps; `stats.rejected` rejected attempts.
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
        check_dims(self.dim(), sys, x)?;
        let grid = OutputGrid::new(t0, t_end, output_dt)?;
        check_initial_state(x)?;
        observer(grid.time(0), x)?;
        let mut next = 1usize;
        let stats = self.drive(sys, t0, t_end, x, |step, x, dense| {
            let mut prepared = false;
            // Every output time is <= t_end, so the last step emits all that remain.
            while next <= grid.last {
                let t_out = grid.time(next);
                if t_out > step.t_new {
                    break;
                }
                if t_out == step.t_new {
                    if let Err(e) = observer(t_out, step.y1) {
                        x.copy_from_slice(step.y1);
                        return Err(e);
                    }
                } else {
                    if !prepared {
                        dense.prepare(step, x);
                        prepared = true;
                    }
                    dense.eval(step, x, t_out)?;
                    if let Err(e) = observer(t_out, &dense.y_out) {
                        x.copy_from_slice(&dense.y_out);
                        return Err(e);
                    }
                }
                next += 1;
            }
            Ok(())
        })?;
        Ok(IntegrationStats {
            steps: stats.accepted,
            rejected: stats.rejected,
            rhs_evals: stats.rhs_evals,
        })
    }
}
