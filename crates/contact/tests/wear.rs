//! The wear models against their closed forms and each other: Archard in full sliding,
//! the frictional work of the creep forces, convergence with the grid, T-gamma, and the
//! accumulation on the profile.

use railwear_contact::wear::*;
use railwear_contact::{ContactError, Grid, TractionBound};
use std::f64::consts::PI;

fn settings(law: WearLaw, nx: usize, ny: usize) -> WearSettings {
    WearSettings {
        law,
        hardness: WHEEL_HARDNESS,
        mu: 0.3,
        shear_modulus: 8.2e10,
        poisson: 0.28,
        bound: TractionBound::Parabolic,
        grid: Grid { nx, ny },
        slip_model: SlipModel::Rigid,
    }
}

fn sample(xi: f64) -> PatchSample {
    PatchSample {
        a: 6e-3,
        b: 4e-3,
        normal_force: 7e4,
        xi,
        eta: 0.0,
        phi: 0.0,
        speed: 83.3,
    }
}

#[test]
fn map_regions() {
    let m = JendelMap::paper();
    let h = WHEEL_HARDNESS;
    assert_eq!(m.coefficient(0.81 * h, 0.0, h), 350e-4);
    assert_eq!(m.coefficient(0.8 * h, 0.1, h), 5.5e-4);
    assert_eq!(m.coefficient(0.5 * h, 0.2, h), 35e-4);
    assert_eq!(m.coefficient(0.5 * h, 0.7, h), 35e-4);
    assert_eq!(m.coefficient(0.5 * h, -0.71, h), 5.5e-4);
    assert!(JendelMap::lower().k.iter().zip(&m.k).all(|(l, p)| l <= p));
    assert!(JendelMap::upper().k.iter().zip(&m.k).all(|(u, p)| u >= p));
}

#[test]
fn archard_in_full_sliding() {
    let k = 1e-3;
    let set = settings(WearLaw::Archard(JendelMap::constant(k)), 40, 40);
    let s = sample(0.1);
    let w = patch_wear(&s, &set).unwrap();
    let expect = k * s.normal_force * s.xi * 2.0 * s.a / set.hardness;
    assert!(
        (w.volume / expect - 1.0).abs() < 0.01,
        "{} {}",
        w.volume,
        expect
    );
    let sum: f64 = w.depth.iter().sum::<f64>() * w.dy;
    assert!((sum - w.volume_rate).abs() <= 1e-12 * sum);
}

#[test]
fn carter_in_full_sliding_is_archard() {
    // Full sliding: the frictional work is μ N |w| per metre, Archard's K N |w| / H.
    let k = 1e-3;
    // For combined creepages FASTSIM's traction leans off the slip by its two
    // flexibilities (L1 != L2), and does 6e-4 less work here: 1e-3.
    for (s, tol) in [
        (sample(0.1), 1e-9),
        (
            PatchSample {
                eta: -0.05,
                ..sample(0.08)
            },
            1e-3,
        ),
    ] {
        let set = WearSettings {
            slip_model: SlipModel::Carter,
            ..settings(WearLaw::Archard(JendelMap::constant(k)), 20, 20)
        };
        let w = patch_wear(&s, &set).unwrap();
        let expect = k * s.normal_force * s.xi.hypot(s.eta) / set.hardness;
        assert!(
            (w.volume_rate / expect - 1.0).abs() < tol,
            "{} {expect}",
            w.volume_rate
        );
    }
}

#[test]
fn carter_wears_the_frictional_work_of_the_creep_forces() {
    // With one K, the Carter model's wear per metre is K E / (μ H), E the frictional
    // work per metre of FASTSIM's forces, -(Fx ξ + Fy η + Mz φ): the energy of steady
    // rolling, whatever the slip field. Zero creepage, zero wear.
    let k = 5.5e-4;
    let set = WearSettings {
        slip_model: SlipModel::Carter,
        ..settings(WearLaw::Archard(JendelMap::constant(k)), 20, 20)
    };
    // Where a creepage feeds energy into the patch (here the lateral force works with
    // eta), a strip's share can turn negative; it wears nothing, which adds 0.2 %.
    for (xi, eta, phi, tol) in [
        (3e-4, 0.0, 0.0, 1e-9),
        (0.0, 5e-4, 0.0, 1e-9),
        (2e-4, 1e-4, 0.3, 1e-9),
        (2e-4, -1e-4, 0.3, 3e-3),
    ] {
        let s = PatchSample {
            xi,
            eta,
            phi,
            ..sample(0.0)
        };
        let w = patch_wear(&s, &set).unwrap();
        let e = -(w.forces.fx * xi + w.forces.fy * eta + w.forces.mz * phi);
        assert!(e > 0.0);
        let expect = k * e / (set.mu * set.hardness);
        assert!(
            (w.volume_rate / expect - 1.0).abs() < tol,
            "{xi} {eta} {phi}: {}",
            w.volume_rate / expect
        );
    }
    let zero = patch_wear(&sample(0.0), &set).unwrap();
    assert_eq!(zero.volume_rate, 0.0);
}

#[test]
fn carter_strip_integrates_its_slip_field() {
    // The closed-form pieces and their Gauss-Legendre sums against a brute-force
    // midpoint sum of p |s| over 200,000 points, for partial slip below, across and
    // above the map's boundaries, full sliding, and a pressure above 0.8 H.
    let map = JendelMap::paper();
    let (g, nu, mu, v) = (8.2e10, 0.28, 0.3, 83.3);
    let h = WHEEL_HARDNESS;
    // With a slope (spin) along the creepage: a lower saturation.
    for (w, pj, f, phi) in [
        ((1e-4, 0.0), 1.4e9, 1.0, 0.0),
        ((3.7e-4, 0.0), 1.4e9, 0.8, 0.0),
        ((2e-3, 1e-3), 1.2e9, 0.6, 0.0),
        ((3e-3, 0.0), 1.4e9, 1.0, 0.0),
        ((2e-2, -5e-3), 1.0e9, 0.9, 0.0),
        ((1e-3, 0.0), 2.6e9, 1.0, 0.0),
        ((2e-4, 5e-4), 1.4e9, 0.9, 0.4),
        ((0.0, 2e-3), 1.4e9, 1.0, -0.5),
    ] {
        let strip = CarterStrip {
            half_length: 5e-3,
            pressure: pj,
            creepage: w,
            slope: (0.0, phi),
            lateral_scale: f,
        };
        let shares = carter_strip(&strip, mu, g, nu, v, &map, h);
        // Brute force.
        let (aj, wn) = (strip.half_length, w.0.hypot(w.1));
        let c = 2.0 / g * ((1.0 - nu) * (w.0 / wn).powi(2) + (w.1 / wn).powi(2));
        let xs = c * mu * pj - aj * phi * w.1 / wn;
        let n = 200_000;
        let mut sums = [0.0; 4];
        for i in 0..n {
            let x = -aj + (i as f64 + 0.5) * 2.0 * aj / n as f64;
            let s = if wn < xs {
                let d = aj * wn / xs;
                let ap = aj - d;
                let q = (x - d).powi(2) - ap * ap;
                if x < d - ap {
                    f * wn / d * q.max(0.0).sqrt()
                } else {
                    0.0
                }
            } else {
                (wn - xs) + f * xs * (aj - x) / aj
            };
            let p = pj * (1.0 - (x / aj).powi(2)).max(0.0).sqrt();
            sums[map.region(p, v * s, h)] += p * s;
        }
        let total: f64 = sums.iter().sum();
        for r in 0..4 {
            assert!(
                (shares[r] - sums[r] / total).abs() < 2e-3,
                "{w:?} {r}: {shares:?}"
            );
        }
        assert!((shares.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    }
}

#[test]
fn every_slip_model_converges_with_the_grid() {
    // Jendel's map, 20 x 20 against 160 x 160, creepages from 5e-5 to 1e-2, pure and
    // combined: within 2 %, except FASTSIM's local slip, whose velocity crosses the
    // map's 0.7 m/s boundary cell by cell in deep sliding (measured 2.7 %): 3 %.
    let cases = [
        (5e-5, 0.0, 0.0),
        (1e-4, 0.0, 0.0),
        (3e-4, 0.0, 0.0),
        (1e-3, 0.0, 0.0),
        (3e-3, 0.0, 0.0),
        (1e-2, 0.0, 0.0),
        (0.0, 1e-4, 0.0),
        (0.0, 5e-4, 0.0),
        (0.0, 2e-3, 0.0),
        (0.0, 0.0, 0.2),
        (3e-4, 3e-4, 0.0),
        (1e-3, -5e-4, 0.1),
        (3.7e-4, 0.0, 0.2),
        (-3e-3, 1e-3, 0.3),
        (1e-4, 0.0, 0.5),
        (2e-3, 2e-3, 0.05),
    ];
    for (model, tol) in [
        (SlipModel::Carter, 0.02),
        (SlipModel::Rigid, 0.02),
        (SlipModel::RigidSliding, 0.02),
        (SlipModel::Local, 0.03),
    ] {
        for (xi, eta, phi) in cases {
            let s = PatchSample {
                xi,
                eta,
                phi,
                ..sample(0.0)
            };
            let vol = |g: usize| {
                let set = WearSettings {
                    slip_model: model,
                    ..settings(WearLaw::Archard(JendelMap::paper()), g, g)
                };
                patch_wear(&s, &set).unwrap().volume
            };
            let (v20, v160) = (vol(20), vol(160));
            assert!(
                (v20 / v160 - 1.0).abs() < tol,
                "{model:?} ({xi}, {eta}, {phi}): {v20} {v160}"
            );
        }
    }
}

#[test]
fn partial_slip_converges_with_the_grid() {
    // The typical tread contact in partial slip, constant K: 20 x 20 within 1 % of
    // 160 x 160, for both traction bounds.
    let law = WearLaw::Archard(JendelMap::constant(5.5e-4));
    for bound in [TractionBound::Parabolic, TractionBound::Elliptic] {
        for s in [sample(3e-4), sample(1e-3), sample(3e-3)] {
            let vol = |g: usize| {
                let set = WearSettings {
                    bound,
                    ..settings(law, g, g)
                };
                patch_wear(&s, &set).unwrap().volume
            };
            let (v20, v160) = (vol(20), vol(160));
            assert!(
                (v20 / v160 - 1.0).abs() < 0.01,
                "{bound:?} {} {v20} {v160}",
                s.xi
            );
        }
    }
}

#[test]
fn t_gamma_volume() {
    let set = settings(WearLaw::TGamma, 20, 20);
    let s = sample(0.1);
    let w = patch_wear(&s, &set).unwrap();
    let area = PI * s.a * s.b * 1e6;
    let expect = usfd_wear_rate(w.energy / area) * area * 1e-9 / STEEL_DENSITY;
    assert!((w.volume_rate / expect - 1.0).abs() < 1e-12);
    let sum: f64 = w.depth.iter().sum::<f64>() * w.dy;
    assert!((sum / w.volume_rate - 1.0).abs() < 1e-12);
    let zero = patch_wear(&sample(0.0), &set).unwrap();
    assert_eq!(zero.volume, 0.0);
}

#[test]
fn accumulate_conserves_and_names_bad_entries() {
    let n = 3000;
    let nf: Vec<f64> = (0..n).map(|k| if k % 7 == 0 { 0.0 } else { 7e4 }).collect();
    let a: Vec<f64> = (0..n)
        .map(|k| if k % 7 == 0 { 0.0 } else { 6e-3 })
        .collect();
    let b = a.iter().map(|x| x * 2.0 / 3.0).collect::<Vec<_>>();
    let xi: Vec<f64> = (0..n).map(|k| 1e-3 * (k % 5) as f64).collect();
    let z = vec![0.0; n];
    let v = vec![83.3; n];
    let pos: Vec<f64> = (0..n).map(|k| 1e-3 * (k % 11) as f64 - 5e-3).collect();
    let r = vec![0.43; n];
    let dt = vec![2e-3; n];
    let sign = vec![1.0; n];
    let samples = WearSamples {
        normal_force: &nf,
        a: &a,
        b: &b,
        xi: &xi,
        eta: &z,
        phi: &z,
        speed: &v,
        position: &pos,
        radius: &r,
        duration: &dt,
        lateral_sign: &sign,
        shapes: None,
    };
    let set = settings(WearLaw::default(), 20, 20);
    let g = ProfileGrid {
        s0: -0.03,
        ds: 5e-4,
        n: 121,
    };
    let acc = wear_accumulate(&samples, &set, &g).unwrap();
    let deposited: f64 = acc.depth.iter().sum::<f64>() * g.ds * 2.0 * PI * 0.43;
    assert!(acc.volume > 0.0 && acc.off_grid_volume == 0.0);
    assert!((deposited / acc.volume - 1.0).abs() < 1e-9);
    assert_eq!(acc.contacts, n - n.div_ceil(7));
    let again = wear_accumulate(&samples, &set, &g).unwrap();
    assert_eq!(acc, again);

    // The region depths rebuild this map's depth and give any map with the same
    // boundaries without another pass.
    let combine = |map: &JendelMap, i: usize| -> f64 {
        (0..4)
            .map(|r| map.k[r] * acc.region_depth[r * g.n + i])
            .sum()
    };
    let used = (0..4)
        .filter(|r| {
            acc.region_depth[r * g.n..(r + 1) * g.n]
                .iter()
                .any(|&d| d > 0.0)
        })
        .count();
    assert!(used >= 2, "the samples should reach K2 and K3");
    let lower = wear_accumulate(
        &samples,
        &settings(WearLaw::Archard(JendelMap::lower()), 20, 20),
        &g,
    )
    .unwrap();
    let scale = acc.depth.iter().cloned().fold(0.0, f64::max);
    for i in 0..g.n {
        assert!((combine(&JendelMap::paper(), i) - acc.depth[i]).abs() <= 1e-12 * scale);
        assert!((combine(&JendelMap::lower(), i) - lower.depth[i]).abs() <= 1e-12 * scale);
    }
    let tg = wear_accumulate(&samples, &settings(WearLaw::TGamma, 20, 20), &g).unwrap();
    assert!(tg.region_depth.is_empty());

    let mut bad = xi.clone();
    bad[1234] = f64::NAN;
    let err = wear_accumulate(
        &WearSamples {
            xi: &bad,
            ..samples
        },
        &set,
        &g,
    )
    .unwrap_err();
    assert!(matches!(
        err,
        ContactError::InvalidBatchEntry {
            name: "xi",
            index: 1234,
            ..
        }
    ));
    let mut bad = a.clone();
    bad[8] = 0.0; // in contact (8 % 7 != 0) but no patch
    let err = wear_accumulate(&WearSamples { a: &bad, ..samples }, &set, &g).unwrap_err();
    assert!(matches!(
        err,
        ContactError::InvalidBatchEntry {
            name: "a",
            index: 8,
            ..
        }
    ));
    let err = wear_accumulate(
        &WearSamples {
            radius: &r[..10],
            ..samples
        },
        &set,
        &g,
    )
    .unwrap_err();
    assert!(matches!(
        err,
        ContactError::LengthMismatch { name: "radius", .. }
    ));
}
