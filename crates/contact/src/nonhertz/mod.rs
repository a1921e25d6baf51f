//! Non-Hertzian wheel–rail contact: patches of any shape from the profiles' overlap, after
//! Kik and Piotrowski, with FASTSIM strip by strip for the tangential problem.
//!
//! # Why
//! Hertz needs constant relative curvatures across the patch. On worn, conformal profiles
//! the lateral curvature changes within one patch, tends to zero or changes sign; a Hertz
//! ellipse then misplaces the pressure and the slip, and with them the wear.
//!
//! # The normal problem ([`normal_patch`]; Piotrowski & Kik, Vehicle System Dynamics 46
//! (2008) 27)
//! For one contact region the rigid overlap h(s) of the undeformed surfaces is sampled
//! across it, in the tangent plane at its deepest point (depth δ), with the longitudinal
//! relative curvature A(s). The elastic patch is smaller than the overlap: it is taken as
//! the region where the overlap exceeds (1 - ε) δ (the virtual penetration), each strip s
//! of half-length x_l(s) = sqrt(h_v(s) / A(s)), h_v = h - (1 - ε) δ, and semi-elliptic
//! pressure along it. Kik and Piotrowski took ε = 0.55 everywhere; Hertz's own value
//! depends on the ellipse's shape and differs between its centre (A a²/δ) and its lateral
//! ends (B b²/δ). Here ε varies across the patch between those two values of the
//! equivalent Hertz problem (the longitudinal curvature at the deepest point, the lateral
//! curvature of the parabola with the region's depth and width), parabolically in s: a
//! Hertzian gap then gives the Hertz ellipse exactly. (This ellipticity correction is
//! the idea of Vollebregt's KPEC variant in CONTACT; the formulation and code here are
//! railwear's own.)
//!
//! The pressure on strip s is p0 q(s) sqrt(1 - x²/x_l²) with q = sqrt(h_v A) / its
//! maximum: the peak of a plane strip of half-length x_l is proportional to x_l A, and in
//! the Hertz limit this is p0 sqrt(1 - x²/a² - y²/b²). The elastic condition fixes p0:
//! at the deepest point of the virtual patch the two surfaces' displacements (Boussinesq,
//! the influence of each strip integrated in closed form along x, by Gauss–Legendre
//! across it with the logarithmic singularity removed) add up to the overlap there. This
//! uses the real overlap, not the virtual one; in the Hertz limit it is Hertz's
//! force–approach law (the approach correction that the original method lacked).
//!
//! # The tangential problem ([`patch_creep_forces`])
//! FASTSIM's recursion runs along each strip (the same sweep as the Hertz FASTSIM), with
//! the traction bound μ p(x, s) and the flexibilities of the ellipse of the patch's area
//! and lateral extent, as Kik and Piotrowski use their equivalent ellipse.
//!
//! # Limits of the model
//! The patch is planar (one tangent plane per region) and the regions of one wheel do not
//! act on each other elastically. Both are the usual assumptions of fast non-Hertzian
//! methods; CONTACT's exact solution is the check (VALIDATION.md).

mod normal;
mod tangential;

pub use normal::{hump_ends, normal_patch, EquivalentEllipse, Interpenetration, NormalPatch};
pub use tangential::{flexibility_ellipse, patch_creep_forces, PatchRolling};

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fastsim::{fastsim, FastsimInput, Grid, TractionBound};
    use crate::hertz::{Elastic, HertzShape};

    fn section<'a>(
        s0: f64,
        ds: f64,
        depth: &'a [f64],
        curvature: &'a [f64],
    ) -> Interpenetration<'a> {
        Interpenetration {
            s0,
            ds,
            depth,
            curvature,
        }
    }

    /// The overlap of a Hertzian gap A x² + B s² at approach δ, sampled with `n` points
    /// over 1.5 times the overlap's width.
    fn hertzian(a_curv: f64, b_curv: f64, delta: f64, n: usize) -> (f64, f64, Vec<f64>, Vec<f64>) {
        let half = 1.5 * (delta / b_curv).sqrt();
        let ds = 2.0 * half / (n - 1) as f64;
        let depth = (0..n)
            .map(|k| {
                let s = -half + k as f64 * ds;
                delta - b_curv * s * s
            })
            .collect();
        (-half, ds, depth, vec![a_curv; n])
    }

    #[test]
    fn hertzian_gap_gives_the_hertz_solution() {
        let elastic = Elastic::default();
        // A wheel of 0.46 m on a 0.3 m crown (B > A), a flange-like B < A, and a circle.
        for (a_curv, b_curv) in [(1.087, 1.667), (1.087, 0.25), (1.0, 1.0), (1.087, 8.0)] {
            let shape = HertzShape::new(a_curv, b_curv, &elastic).unwrap();
            let n_ref: f64 = 80e3;
            let hz = shape.at_force(n_ref).unwrap();
            let (s0, ds, depth, curvature) = hertzian(a_curv, b_curv, hz.approach, 801);
            let region = section(s0, ds, &depth, &curvature);
            let p = normal_patch(&region, &elastic).unwrap().remove(0);
            let rel = |x: f64, y: f64| (x - y).abs() / y;
            // Claimed: force and pressure maximum within 0.5 %, extents within 1 % on 800
            // samples across 1.5 overlap widths (the strips' edges sit on the samples).
            assert!(
                rel(p.normal_force, n_ref) < 5e-3,
                "N {} {a_curv} {b_curv}",
                p.normal_force
            );
            assert!(
                rel(p.max_pressure, hz.p0) < 5e-3,
                "p0 {} {}",
                p.max_pressure,
                hz.p0
            );
            let a_max = p.half_length.iter().cloned().fold(0.0, f64::max);
            assert!(rel(a_max, hz.a) < 1e-2, "a {a_max} {}", hz.a);
            assert!(
                rel(0.5 * p.width, hz.b) < 1e-2,
                "b {} {}",
                0.5 * p.width,
                hz.b
            );
            assert!(rel(p.area, std::f64::consts::PI * hz.a * hz.b) < 1e-2);
            assert!(p.centre.abs() < 1e-3 * hz.b);
        }
    }

    #[test]
    fn no_overlap_no_patch() {
        let depth = vec![-1e-6; 11];
        let curvature = vec![1.0; 11];
        let region = section(0.0, 1e-4, &depth, &curvature);
        assert!(normal_patch(&region, &Elastic::default())
            .unwrap()
            .is_empty());
    }

    #[test]
    fn open_region_is_refused() {
        let depth = vec![1e-6; 11];
        let curvature = vec![1.0; 11];
        let region = section(0.0, 1e-4, &depth, &curvature);
        assert!(normal_patch(&region, &Elastic::default()).is_err());
    }

    #[test]
    fn hertzian_patch_gives_fastsim_on_the_ellipse() {
        let elastic = Elastic::default();
        let (a_curv, b_curv) = (1.087, 1.667);
        let shape = HertzShape::new(a_curv, b_curv, &elastic).unwrap();
        let hz = shape.at_force(80e3).unwrap();
        let (s0, ds, depth, curvature) = hertzian(a_curv, b_curv, hz.approach, 801);
        let region = section(s0, ds, &depth, &curvature);
        let p = normal_patch(&region, &elastic).unwrap().remove(0);
        for creep in [
            [1e-3, 0.0, 0.0],
            [0.0, 1e-3, 0.0],
            [0.0, 0.0, 0.3],
            [2e-3, -1e-3, 0.5],
        ] {
            let rolling = PatchRolling {
                xi: creep[0],
                eta: creep[1],
                phi: creep[2],
                mu: 0.3,
                shear_modulus: 8.2e10,
                poisson: 0.28,
            };
            let f = patch_creep_forces(&p, &rolling, 100).unwrap();
            let e = fastsim(
                &FastsimInput {
                    a: hz.a,
                    b: hz.b,
                    normal_force: 80e3,
                    xi: creep[0],
                    eta: creep[1],
                    phi: creep[2],
                    mu: 0.3,
                    shear_modulus: 8.2e10,
                    poisson: 0.28,
                    bound: TractionBound::Elliptic,
                },
                Grid::new(100, 400).unwrap(),
            )
            .unwrap();
            let scale = 0.3 * 80e3;
            // Claimed: within 1 % of μN on the Hertz ellipse.
            assert!((f.fx - e.fx).abs() < 1e-2 * scale, "{creep:?} {f:?} {e:?}");
            assert!((f.fy - e.fy).abs() < 1e-2 * scale, "{creep:?} {f:?} {e:?}");
        }
    }
}
