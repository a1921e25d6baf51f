//! Accuracy, stability and error-path tests of the integrators.

use railwear_vehicle::{
    AdaptiveOptions, DormandPrince, IntegrationStats, Integrator, Rk4, System, VehicleError,
};

/// x'' = -w² x as (x, v).
struct Oscillator {
    w: f64,
}

impl System for Oscillator {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<(), VehicleError> {
        dxdt[0] = x[1];
        dxdt[1] = -self.w * self.w * x[0];
        Ok(())
    }
}

/// Prothero–Robinson-type stiff-ish decay: x' = -lambda (x - cos t) - sin t,
/// exact x = cos t + (x0 - 1) exp(-lambda t).
struct StiffDecay {
    lambda: f64,
}

impl System for StiffDecay {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<(), VehicleError> {
        dxdt[0] = -self.lambda * (x[0] - t.cos()) - t.sin();
        Ok(())
    }
}

/// x' = x², x(0) = 1: blows up at t = 1.
struct BlowUp;

impl System for BlowUp {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, _t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<(), VehicleError> {
        dxdt[0] = x[0] * x[0];
        Ok(())
    }
}

fn rk4_error(dt: f64, t_end: f64) -> Result<f64, VehicleError> {
    let w = 2.0;
    let mut sys = Oscillator { w };
    let mut rk = Rk4::new(2)?;
    let mut x = [1.0, 0.0];
    let n = (t_end / dt).round() as usize;
    let t = rk.integrate(&mut sys, 0.0, &mut x, dt, n, |_, _| {})?;
    Ok(((x[0] - (w * t).cos()).powi(2) + (x[1] + w * (w * t).sin()).powi(2)).sqrt())
}

#[test]
fn rk4_matches_analytic_oscillator() -> Result<(), VehicleError> {
    let e = rk4_error(1e-3, 10.0)?;
    assert!(e < 1e-10, "error {e}");
    Ok(())
}

#[test]
fn rk4_is_fourth_order() -> Result<(), VehicleError> {
    let e1 = rk4_error(0.04, 10.0)?;
    let e2 = rk4_error(0.02, 10.0)?;
    let ratio = e1 / e2;
    assert!((12.0..20.0).contains(&ratio), "ratio {ratio}");
    Ok(())
}

#[test]
fn rk4_energy_drift_is_bounded() -> Result<(), VehicleError> {
    let w = 1.0;
    let mut sys = Oscillator { w };
    let mut rk = Rk4::new(2)?;
    let mut x = [1.0, 0.0];
    let e0 = 0.5 * (x[1] * x[1] + w * w * x[0] * x[0]);
    let mut worst: f64 = 0.0;
    rk.integrate(&mut sys, 0.0, &mut x, 0.01, 100_000, |_, s| {
        let e = 0.5 * (s[1] * s[1] + w * w * s[0] * s[0]);
        worst = worst.max((e / e0 - 1.0).abs());
    })?;
    // RK4 loses about dt^6/72 of relative energy per unit-frequency step: ~1.4e-9 here.
    assert!(worst < 1e-8, "relative energy drift {worst}");
    Ok(())
}

#[test]
fn observer_sees_every_step() -> Result<(), VehicleError> {
    let mut sys = Oscillator { w: 1.0 };
    let mut rk = Rk4::new(2)?;
    let mut x = [1.0, 0.0];
    let mut times = Vec::new();
    let t = rk.integrate(&mut sys, 1.0, &mut x, 0.1, 10, |t, _| times.push(t))?;
    assert_eq!(times.len(), 11);
    assert_eq!(times[0], 1.0);
    assert!((t - 2.0).abs() < 1e-15);
    Ok(())
}

#[test]
fn adaptive_meets_tolerance_on_oscillator() -> Result<(), VehicleError> {
    let w = 2.0;
    for tol in [1e-6, 1e-9] {
        let opts = AdaptiveOptions {
            rtol: tol,
            atol: tol,
            ..AdaptiveOptions::default()
        };
        let mut dp = DormandPrince::new(2, opts)?;
        let mut sys = Oscillator { w };
        let mut x = [1.0, 0.0];
        let mut worst: f64 = 0.0;
        let stats = dp.integrate(&mut sys, 0.0, 10.0, &mut x, |t, s| {
            worst = worst.max((s[0] - (w * t).cos()).abs());
        })?;
        // Global error over ~3 periods stays within a small multiple of the local tolerance.
        assert!(worst < 20.0 * tol, "tol {tol}: error {worst}, {stats:?}");
        assert!(stats.accepted > 10);
        assert!((x[0] - (w * 10.0f64).cos()).abs() < 20.0 * tol);
    }
    Ok(())
}

#[test]
fn adaptive_handles_stiff_decay() -> Result<(), VehicleError> {
    let lambda = 1000.0;
    let tol = 1e-7;
    let opts = AdaptiveOptions {
        rtol: tol,
        atol: tol,
        ..AdaptiveOptions::default()
    };
    let mut dp = DormandPrince::new(1, opts)?;
    let mut sys = StiffDecay { lambda };
    let mut x = [3.0];
    let mut worst: f64 = 0.0;
    let stats = dp.integrate(&mut sys, 0.0, 2.0, &mut x, |t, s| {
        let exact = t.cos() + 2.0 * (-lambda * t).exp();
        worst = worst.max((s[0] - exact).abs());
    })?;
    assert!(worst < 20.0 * tol, "error {worst}, {stats:?}");
    // Explicit method: step limited by stability ~3.3/lambda, not by accuracy.
    assert!(stats.accepted < 5000, "{stats:?}");
    Ok(())
}

#[test]
fn rk4_blow_up_returns_unstable() -> Result<(), VehicleError> {
    let mut rk = Rk4::new(1)?;
    let mut x = [1.0];
    let r = rk.integrate(&mut BlowUp, 0.0, &mut x, 0.01, 200, |_, _| {});
    match r {
        Err(VehicleError::Unstable { t, index }) => {
            assert_eq!(index, 0);
            assert!(t > 0.9 && t <= 2.0, "t = {t}");
            // The state is left at the last finite value.
            assert!(x[0].is_finite());
        }
        other => panic!("expected Unstable, got {other:?}"),
    }
    Ok(())
}

#[test]
fn adaptive_blow_up_is_an_error_not_nan() -> Result<(), VehicleError> {
    let mut dp = DormandPrince::new(1, AdaptiveOptions::default())?;
    let mut x = [1.0];
    let r = dp.integrate(&mut BlowUp, 0.0, 2.0, &mut x, |_, _| {});
    match r {
        Err(VehicleError::Unstable { .. })
        | Err(VehicleError::StepSizeTooSmall { .. })
        | Err(VehicleError::MaxStepsExceeded { .. }) => {}
        other => panic!("expected an error, got {other:?}"),
    }
    assert!(x[0].is_finite());
    Ok(())
}

#[test]
fn dimension_mismatch_is_an_error() -> Result<(), VehicleError> {
    let mut rk = Rk4::new(3)?;
    let mut sys = Oscillator { w: 1.0 };
    let mut x = [1.0, 0.0];
    assert!(matches!(
        rk.step(&mut sys, 0.0, &mut x, 0.1),
        Err(VehicleError::DimensionMismatch {
            name: "sys.dim()",
            ..
        })
    ));
    let mut rk = Rk4::new(2)?;
    let mut x3 = [1.0, 0.0, 0.0];
    assert!(matches!(
        rk.step(&mut sys, 0.0, &mut x3, 0.1),
        Err(VehicleError::DimensionMismatch { name: "x", .. })
    ));
    let mut dp = DormandPrince::new(2, AdaptiveOptions::default())?;
    assert!(matches!(
        dp.integrate(&mut sys, 0.0, 1.0, &mut x3, |_, _| {}),
        Err(VehicleError::DimensionMismatch { name: "x", .. })
    ));
    Ok(())
}

#[test]
fn invalid_arguments_are_named() -> Result<(), VehicleError> {
    let mut sys = Oscillator { w: 1.0 };
    let mut rk = Rk4::new(2)?;
    let mut x = [1.0, 0.0];
    for (dt, name) in [(0.0, "dt"), (f64::NAN, "dt"), (-1.0, "dt")] {
        match rk.step(&mut sys, 0.0, &mut x, dt) {
            Err(VehicleError::InvalidArgument { name: n, .. }) => assert_eq!(n, name),
            other => panic!("{other:?}"),
        }
    }
    assert!(matches!(
        rk.step(&mut sys, f64::NAN, &mut x, 0.1),
        Err(VehicleError::InvalidArgument { name: "t", .. })
    ));
    let mut bad = [f64::NAN, 0.0];
    assert!(matches!(
        rk.integrate(&mut sys, 0.0, &mut bad, 0.1, 1, |_, _| {}),
        Err(VehicleError::InvalidArgument { name: "x", .. })
    ));
    assert!(matches!(
        Rk4::new(0),
        Err(VehicleError::InvalidArgument { name: "dim", .. })
    ));
    let opts = AdaptiveOptions {
        rtol: -1.0,
        ..AdaptiveOptions::default()
    };
    assert!(matches!(
        DormandPrince::new(2, opts),
        Err(VehicleError::InvalidArgument { name: "rtol", .. })
    ));
    let mut dp = DormandPrince::new(2, AdaptiveOptions::default())?;
    assert!(matches!(
        dp.integrate(&mut sys, 1.0, 1.0, &mut x, |_, _| {}),
        Err(VehicleError::InvalidArgument { name: "t_end", .. })
    ));
    Ok(())
}

#[test]
fn model_errors_propagate() -> Result<(), VehicleError> {
    struct Failing;
    impl System for Failing {
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&mut self, t: f64, _x: &[f64], _d: &mut [f64]) -> Result<(), VehicleError> {
            Err(VehicleError::Model {
                t,
                message: "wheel left the contact table".into(),
            })
        }
    }
    let mut rk = Rk4::new(1)?;
    let mut x = [0.0];
    assert!(matches!(
        rk.step(&mut Failing, 0.0, &mut x, 0.1),
        Err(VehicleError::Model { .. })
    ));
    Ok(())
}

// ---------------------------------------------------------------------------------------
// The `Integrator` interface: dense output, output grid, observer errors, genericity.
// ---------------------------------------------------------------------------------------

/// Exact state (x, v) of the oscillator with x(0) = 1, v(0) = 0.
fn exact(w: f64, t: f64) -> [f64; 2] {
    [(w * t).cos(), -w * (w * t).sin()]
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(p, q)| (p - q) * (p - q))
        .sum::<f64>()
        .sqrt()
}

/// One simulation, generic over the integrator: the oscillator from its exact state at
/// `t0` to `t_end`, recording every output. Returns the outputs, the final state and the
/// counters.
type Outputs = Vec<(f64, [f64; 2])>;
fn run<I: Integrator>(
    integ: &mut I,
    w: f64,
    t0: f64,
    t_end: f64,
    output_dt: f64,
) -> Result<(Outputs, [f64; 2], IntegrationStats), VehicleError> {
    let mut sys = Oscillator { w };
    let mut x = exact(w, t0);
    let mut out = Vec::new();
    let stats = integ.integrate_to(&mut sys, t0, &mut x, t_end, output_dt, |t, s| {
        out.push((t, [s[0], s[1]]));
        Ok(())
    })?;
    Ok((out, x, stats))
}

/// DOPRI5 held at the fixed step `h`: h_init = h_max = h and tolerances so loose that no
/// step is rejected or shortened by the controller.
fn dopri_fixed(h: f64) -> Result<DormandPrince, VehicleError> {
    DormandPrince::new(
        2,
        AdaptiveOptions {
            rtol: 1e10,
            atol: 1e10,
            h_init: Some(h),
            h_max: h,
            h_min: 0.0,
            ..AdaptiveOptions::default()
        },
    )
}

fn dopri_tol(tol: f64) -> Result<DormandPrince, VehicleError> {
    DormandPrince::new(
        2,
        AdaptiveOptions {
            rtol: tol,
            atol: tol,
            ..AdaptiveOptions::default()
        },
    )
}

/// Global error at t = 10 of DOPRI5 at the fixed step h on x'' = -4 x.
fn dopri_fixed_error(h: f64) -> Result<f64, VehicleError> {
    let w = 2.0;
    let (t_end, n) = (10.0, (10.0 / h).round() as usize);
    let mut dp = dopri_fixed(h)?;
    let (_, x, stats) = run(&mut dp, w, 0.0, t_end, t_end)?;
    assert_eq!(stats.rejected, 0, "{stats:?}");
    assert_eq!(stats.steps, n, "{stats:?}");
    Ok(dist(&x, &exact(w, t_end)))
}

#[test]
fn dopri_is_fifth_order_at_fixed_step() -> Result<(), VehicleError> {
    let (e1, e2) = (dopri_fixed_error(0.1)?, dopri_fixed_error(0.05)?);
    let ratio = e1 / e2;
    println!("DOPRI5 fixed step: e(0.1) = {e1:.3e}, e(0.05) = {e2:.3e}, ratio {ratio:.2}");
    assert!((25.0..40.0).contains(&ratio), "ratio {ratio} ({e1}, {e2})");
    Ok(())
}

/// Errors of one fixed DOPRI5 step of size h from the exact state at t0 = 0.3: the
/// largest dense-output error at the interior outputs t0 + j h / 8 (j = 1..7) and the
/// step-end error.
fn one_step_errors(h: f64) -> Result<(f64, f64), VehicleError> {
    let (w, t0) = (2.0, 0.3);
    let mut dp = dopri_fixed(h)?;
    let (out, x, stats) = run(&mut dp, w, t0, t0 + h, h / 8.0)?;
    assert_eq!(stats.steps, 1, "{stats:?}");
    assert_eq!(out.len(), 9);
    let dense = out[1..8]
        .iter()
        .map(|(t, s)| dist(s, &exact(w, *t)))
        .fold(0.0, f64::max);
    Ok((dense, dist(&x, &exact(w, t0 + h))))
}

#[test]
fn dense_output_is_fourth_order() -> Result<(), VehicleError> {
    // A continuous extension of order 4 has a local error O(h^5) (ratio 32 on halving h)
    // against O(h^6) (ratio 64) of the 5th-order step end; neither accumulates over the
    // run beyond the global O(h^5) error.
    let (d1, s1) = one_step_errors(0.1)?;
    let (d2, s2) = one_step_errors(0.05)?;
    let (dense_ratio, end_ratio) = (d1 / d2, s1 / s2);
    println!(
        "dense local error {d1:.3e} -> {d2:.3e} (ratio {dense_ratio:.2}); \
         step end {s1:.3e} -> {s2:.3e} (ratio {end_ratio:.2})"
    );
    assert!(
        (25.0..40.0).contains(&dense_ratio),
        "dense ratio {dense_ratio}"
    );
    assert!(end_ratio > 45.0, "step-end ratio {end_ratio}");
    Ok(())
}

#[test]
fn dense_output_meets_tolerance() -> Result<(), VehicleError> {
    let (w, tol, t_end) = (2.0, 1e-8, 10.0);
    // Step-end errors of the same adaptive run.
    let mut dp = dopri_tol(tol)?;
    let mut sys = Oscillator { w };
    let mut x = exact(w, 0.0);
    let mut end_err: f64 = 0.0;
    let ends = dp.integrate(&mut sys, 0.0, t_end, &mut x, |t, s| {
        end_err = end_err.max(dist(s, &exact(w, t)));
    })?;
    // Dense outputs: many per step (mean step ~ 10 / ends.accepted).
    let mut dp = dopri_tol(tol)?;
    let (out, _, stats) = run(&mut dp, w, 0.0, t_end, 1e-3)?;
    assert_eq!(out.len(), 10_001);
    assert!(stats.steps * 10 < out.len(), "{stats:?}");
    assert_eq!(
        stats.steps, ends.accepted,
        "the outputs do not change the steps"
    );
    let dense_err = out
        .iter()
        .map(|(t, s)| dist(s, &exact(w, *t)))
        .fold(0.0, f64::max);
    println!(
        "rtol = atol = {tol:e}: dense max error {dense_err:.3e}, step-end max error \
         {end_err:.3e}, {} steps",
        stats.steps
    );
    assert!(dense_err < 1e-6, "dense error {dense_err}");
    assert!(
        dense_err < 3.0 * end_err,
        "dense {dense_err} vs step end {end_err}"
    );
    Ok(())
}

#[test]
fn output_times_do_not_change_adaptive_steps() -> Result<(), VehicleError> {
    let (w, t_end) = (2.0, 10.0);
    let mut dp = dopri_tol(1e-9)?;
    let mut sys = Oscillator { w };
    let mut x_ref = exact(w, 0.0);
    let reference = dp.integrate(&mut sys, 0.0, t_end, &mut x_ref, |_, _| {})?;
    for output_dt in [1e-3, 0.37, 10.0] {
        let mut dp = dopri_tol(1e-9)?;
        let (_, x, stats) = run(&mut dp, w, 0.0, t_end, output_dt)?;
        assert_eq!(stats.steps, reference.accepted, "output_dt {output_dt}");
        assert_eq!(stats.rejected, reference.rejected);
        assert_eq!(stats.rhs_evals, reference.rhs_evals);
        assert_eq!(x, x_ref, "output_dt {output_dt}");
    }
    Ok(())
}

/// Checks the output grid t0 + k dt (k = 0..=K, clamped to t_end) and the final state.
fn check_grid(
    name: &str,
    (out, x, _): &(Outputs, [f64; 2], IntegrationStats),
    w: f64,
    (t0, t_end, output_dt): (f64, f64, f64),
    tol: f64,
) {
    let k_last = ((t_end - t0) / output_dt + 1e-9).floor() as usize;
    assert_eq!(out.len(), k_last + 1, "{name}: number of outputs");
    for (k, (t, s)) in out.iter().enumerate() {
        assert_eq!(*t, (t0 + k as f64 * output_dt).min(t_end), "{name}: t_{k}");
        let e = dist(s, &exact(w, *t));
        assert!(e < tol, "{name}: error {e} at t_{k} = {t}");
    }
    let e = dist(x, &exact(w, t_end));
    assert!(e < tol, "{name}: error {e} at t_end");
}

#[test]
fn integrate_to_reports_on_the_output_grid() -> Result<(), VehicleError> {
    let w = 2.0;
    // (t0, t_end, output_dt): t_end off the grid and on a step (1.0 + 205 dt), off the
    // step grid (a shortened last RK4 step), and t_K = 0.30000000000000004 > t_end = 0.3.
    for span in [(1.0, 3.05, 0.1), (1.0, 3.055, 0.1), (0.0, 0.3, 0.1)] {
        let (t0, t_end, output_dt) = span;
        let mut rk = Rk4::with_step(2, 0.01)?;
        let r = run(&mut rk, w, t0, t_end, output_dt)?;
        // RK4 global error at dt = 0.01 over 2 s: about 1e-8.
        check_grid("rk4", &r, w, span, 3e-8);
        let steps = ((t_end - t0) / 0.01 - 1e-9).ceil() as usize;
        assert_eq!(r.2.steps, steps, "{span:?}");
        assert_eq!(r.2.rhs_evals, 4 * steps);
        assert_eq!(r.2.rejected, 0);

        let mut dp = dopri_tol(1e-10)?;
        let r = run(&mut dp, w, t0, t_end, output_dt)?;
        check_grid("dopri", &r, w, span, 1e-8);
    }
    // The last output sits on t_end and is the final state itself.
    let mut rk = Rk4::with_step(2, 0.01)?;
    let (out, x, _) = run(&mut rk, w, 0.0, 0.3, 0.1)?;
    assert_eq!(out.last().map(|o| o.1), Some(x));
    let mut dp = dopri_tol(1e-10)?;
    let (out, x, _) = run(&mut dp, w, 0.0, 0.3, 0.1)?;
    assert_eq!(out.last().map(|o| o.1), Some(x));
    Ok(())
}

#[test]
fn both_integrators_agree_through_the_generic_helper() -> Result<(), VehicleError> {
    let w = 3.0;
    let (a, xa, _) = run(&mut Rk4::with_step(2, 1e-3)?, w, 0.0, 5.0, 0.05)?;
    let (b, xb, _) = run(&mut dopri_tol(1e-11)?, w, 0.0, 5.0, 0.05)?;
    assert_eq!(a.len(), 101);
    assert_eq!(a.len(), b.len());
    for ((ta, sa), (tb, sb)) in a.iter().zip(&b) {
        assert_eq!(ta, tb);
        assert!(dist(sa, sb) < 1e-8, "t = {ta}: {sa:?} vs {sb:?}");
    }
    assert!(dist(&xa, &xb) < 1e-8);
    Ok(())
}

/// Stops the oscillator once x falls below 0 (a "derailment" criterion); returns the
/// error, the observed times and states, and the state left in `x`.
fn stop_when_negative<I: Integrator>(
    integ: &mut I,
) -> (Result<IntegrationStats, VehicleError>, Outputs, [f64; 2]) {
    let w = 1.0;
    let mut sys = Oscillator { w };
    let mut x = exact(w, 0.0);
    let mut seen = Vec::new();
    let r = integ.integrate_to(&mut sys, 0.0, &mut x, 10.0, 0.1, |t, s| {
        seen.push((t, [s[0], s[1]]));
        if s[0] < 0.0 {
            return Err(VehicleError::Model {
                t,
                message: "derailed".into(),
            });
        }
        Ok(())
    });
    (r, seen, x)
}

#[test]
fn observer_error_stops_integration() -> Result<(), VehicleError> {
    // cos t < 0 first at the output t = 1.6 (k = 16).
    let mut rk = Rk4::with_step(2, 0.01)?;
    let mut dp = dopri_tol(1e-9)?;
    for (name, (r, seen, x)) in [
        ("rk4", stop_when_negative(&mut rk)),
        ("dopri", stop_when_negative(&mut dp)),
    ] {
        match r {
            Err(VehicleError::Model { t, message }) => {
                assert_eq!(message, "derailed");
                assert_eq!(t, 16.0 * 0.1, "{name}");
            }
            other => panic!("{name}: expected the observer's error, got {other:?}"),
        }
        assert_eq!(seen.len(), 17, "{name}: no output after the error");
        // x is left at the state the observer refused.
        assert_eq!(seen.last().map(|o| o.1), Some(x), "{name}");
        assert!((x[0] - 1.6f64.cos()).abs() < 1e-8, "{name}: {x:?}");
    }
    Ok(())
}

#[test]
fn observer_error_at_t0_stops_before_any_step() -> Result<(), VehicleError> {
    let mut sys = Oscillator { w: 1.0 };
    let mut x = [1.0, 0.0];
    let mut rk = Rk4::with_step(2, 0.1)?;
    let fail = |t: f64, _: &[f64]| {
        Err(VehicleError::Model {
            t,
            message: "refused".into(),
        })
    };
    assert!(matches!(
        rk.integrate_to(&mut sys, 0.0, &mut x, 1.0, 0.1, fail),
        Err(VehicleError::Model { t, .. }) if t == 0.0
    ));
    let mut dp = dopri_tol(1e-6)?;
    assert!(matches!(
        dp.integrate_to(&mut sys, 0.0, &mut x, 1.0, 0.1, fail),
        Err(VehicleError::Model { t, .. }) if t == 0.0
    ));
    assert_eq!(x, [1.0, 0.0]);
    Ok(())
}

#[test]
fn rk4_refuses_output_dt_off_its_step_grid() -> Result<(), VehicleError> {
    let mut calls = 0;
    let mut sys = Oscillator { w: 1.0 };
    let mut rk = Rk4::with_step(2, 0.01)?;
    assert_eq!(rk.step_size(), Some(0.01));
    for bad in [0.015, 0.005, 0.0100001] {
        let mut x = [1.0, 0.0];
        let r = rk.integrate_to(&mut sys, 0.0, &mut x, 1.0, bad, |_, _| {
            calls += 1;
            Ok(())
        });
        assert!(
            matches!(r, Err(VehicleError::InvalidArgument { name: "output_dt", value, .. }) if value == bad),
            "output_dt {bad}: {r:?}"
        );
    }
    assert_eq!(calls, 0);
    // Within 1e-9 relative of a multiple is accepted.
    let (out, _, _) = run(&mut rk, 1.0, 0.0, 1.0, 0.05 * (1.0 + 1e-12))?;
    assert_eq!(out.len(), 21);
    // No step set.
    let mut rk = Rk4::new(2)?;
    let mut x = [1.0, 0.0];
    assert!(matches!(
        rk.integrate_to(&mut sys, 0.0, &mut x, 1.0, 0.1, |_, _| Ok(())),
        Err(VehicleError::InvalidArgument { name: "dt", .. })
    ));
    rk.set_step(0.1)?;
    assert_eq!(run(&mut rk, 1.0, 0.0, 1.0, 0.1)?.0.len(), 11);
    for dt in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            Rk4::with_step(2, dt),
            Err(VehicleError::InvalidArgument { name: "dt", .. })
        ));
    }
    Ok(())
}

fn integrate_to_argument_errors<I: Integrator>(integ: &mut I) {
    let mut sys = Oscillator { w: 1.0 };
    let ok = |_: f64, _: &[f64]| Ok(());
    let named = |r: Result<IntegrationStats, VehicleError>| match r {
        Err(VehicleError::InvalidArgument { name, .. }) => name,
        Err(VehicleError::DimensionMismatch { name, .. }) => name,
        other => panic!("expected an argument error, got {other:?}"),
    };
    let mut x = [1.0, 0.0];
    assert_eq!(
        named(integ.integrate_to(&mut sys, 1.0, &mut x, 1.0, 0.1, ok)),
        "t_end"
    );
    assert_eq!(
        named(integ.integrate_to(&mut sys, 1.0, &mut x, 0.5, 0.1, ok)),
        "t_end"
    );
    assert_eq!(
        named(integ.integrate_to(&mut sys, f64::NAN, &mut x, 1.0, 0.1, ok)),
        "t0"
    );
    assert_eq!(
        named(integ.integrate_to(&mut sys, 0.0, &mut x, f64::INFINITY, 0.1, ok)),
        "t_end"
    );
    for bad in [0.0, -0.1, f64::NAN] {
        assert_eq!(
            named(integ.integrate_to(&mut sys, 0.0, &mut x, 1.0, bad, ok)),
            "output_dt"
        );
    }
    let mut nan = [f64::NAN, 0.0];
    assert_eq!(
        named(integ.integrate_to(&mut sys, 0.0, &mut nan, 1.0, 0.1, ok)),
        "x"
    );
    let mut x3 = [1.0, 0.0, 0.0];
    assert_eq!(
        named(integ.integrate_to(&mut sys, 0.0, &mut x3, 1.0, 0.1, ok)),
        "x"
    );
    assert_eq!(integ.dim(), 2);
}

#[test]
fn integrate_to_checks_arguments() -> Result<(), VehicleError> {
    integrate_to_argument_errors(&mut Rk4::with_step(2, 0.01)?);
    integrate_to_argument_errors(&mut dopri_tol(1e-6)?);
    Ok(())
}

#[test]
fn integrate_to_reports_blow_up() -> Result<(), VehicleError> {
    let mut rk = Rk4::with_step(1, 0.01)?;
    let mut x = [1.0];
    let r = rk.integrate_to(&mut BlowUp, 0.0, &mut x, 2.0, 0.1, |_, _| Ok(()));
    assert!(
        matches!(r, Err(VehicleError::Unstable { index: 0, t }) if t > 0.9 && t <= 2.0),
        "{r:?}"
    );
    assert!(x[0].is_finite());
    let mut dp = DormandPrince::new(1, AdaptiveOptions::default())?;
    let mut x = [1.0];
    let mut last_t = 0.0;
    let r = dp.integrate_to(&mut BlowUp, 0.0, &mut x, 2.0, 0.01, |t, s| {
        assert!(s[0].is_finite());
        last_t = t;
        Ok(())
    });
    assert!(
        matches!(
            r,
            Err(VehicleError::Unstable { .. })
                | Err(VehicleError::StepSizeTooSmall { .. })
                | Err(VehicleError::MaxStepsExceeded { .. })
        ),
        "{r:?}"
    );
    assert!(x[0].is_finite());
    // It may step just across the pole at t = 1 before failing, but no further.
    assert!(last_t < 1.005, "output at {last_t} past the singularity");
    Ok(())
}
