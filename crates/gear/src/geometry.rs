//! Geometry of an external cylindrical involute gear pair (ISO 21771 notation).

use crate::{non_negative, positive, GearError};
use std::f64::consts::PI;

/// Input data of a gear pair. All lengths in metres, angles in radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearSpec {
    /// Number of teeth of the pinion (driving gear, on the motor side).
    pub z1: i32,
    /// Number of teeth of the gear wheel (on the axle).
    pub z2: i32,
    /// Normal module m_n (m).
    pub mn: f64,
    /// Normal pressure angle alpha_n of the basic rack (rad).
    pub alpha_n: f64,
    /// Reference helix angle beta (rad), 0 for spur gears. The hand is irrelevant here.
    pub beta: f64,
    /// Common face width b (m).
    pub b: f64,
    /// Profile shift coefficient of the pinion x1.
    pub x1: f64,
    /// Profile shift coefficient of the gear x2.
    pub x2: f64,
    /// Dedendum of the basic rack h_fP (m).
    pub hfp: f64,
    /// Young's modulus of both gears (Pa).
    pub youngs_modulus: f64,
    /// Poisson's ratio of both gears.
    pub poisson: f64,
}

/// A validated gear pair with its derived geometry (computed once in [`GearPair::new`]).
#[derive(Debug, Clone, PartialEq)]
pub struct GearPair {
    spec: GearSpec,
    alpha_t: f64,
    alpha_wt: f64,
    beta_b: f64,
    d1: f64,
    d2: f64,
    db1: f64,
    db2: f64,
    da1: f64,
    da2: f64,
    a_w: f64,
    p_bt: f64,
    eps_alpha: f64,
    eps_beta: f64,
    approach_length: f64,
}

/// Root fillet radius of the basic rack rho_fP / mn for the undercut check: ISO 53
/// profile A (0.38); assumption for other racks (B 0.30, C 0.25, D 0.39 differ little).
const RHO_FP_OVER_MN: f64 = 0.38;

/// Involute function inv(a) = tan a - a.
pub(crate) fn involute(a: f64) -> f64 {
    a.tan() - a
}

/// Inverse of the involute function on (0, pi/2), by Newton's method.
///
/// The start (3 y)^(1/3) lies right of the root because inv(a) >= a^3/3, and inv is
/// convex, so the iteration decreases monotonically onto the root.
pub(crate) fn inverse_involute(y: f64) -> Result<f64, GearError> {
    if !(y.is_finite() && y > 0.0) {
        return Err(GearError::Geometry {
            quantity: "inv(alpha_wt)",
            value: y,
            reason: "working pressure angle has no solution (sum of profile shifts too negative)",
        });
    }
    let mut a = (3.0 * y).cbrt().min(1.5);
    for _ in 0..60 {
        let t = a.tan();
        let step = (t - a - y) / (t * t);
        a -= step;
        if step.abs() <= 1e-15 * a.abs() {
            break;
        }
    }
    if a.is_finite() && a > 0.0 && a < 0.5 * PI {
        Ok(a)
    } else {
        Err(GearError::Geometry {
            quantity: "alpha_wt",
            value: a,
            reason: "working pressure angle did not converge",
        })
    }
}

impl GearPair {
    /// Validates `spec` and computes the derived geometry.
    ///
    /// Rejected: teeth numbers <= 0, non-finite values, mn/b/hfP/E <= 0, alpha_n outside
    /// (0, 45 deg), beta outside [0, 45 deg), Poisson outside [0, 0.5), tip diameters
    /// with tip-to-base interference, and a transverse contact ratio below 1 (no
    /// continuous transverse contact).
    pub fn new(spec: GearSpec) -> Result<Self, GearError> {
        if spec.z1 <= 0 {
            return Err(GearError::InvalidArgument {
                name: "z1",
                value: f64::from(spec.z1),
                reason: "number of teeth must be > 0",
            });
        }
        if spec.z2 <= 0 {
            return Err(GearError::InvalidArgument {
                name: "z2",
                value: f64::from(spec.z2),
                reason: "number of teeth must be > 0",
            });
        }
        positive("mn", spec.mn)?;
        positive("b", spec.b)?;
        positive("hfp", spec.hfp)?;
        positive("youngs_modulus", spec.youngs_modulus)?;
        if !(spec.alpha_n.is_finite() && spec.alpha_n > 0.0 && spec.alpha_n < 0.25 * PI) {
            return Err(GearError::InvalidArgument {
                name: "alpha_n",
                value: spec.alpha_n,
                reason: "must be finite and in (0, pi/4)",
            });
        }
        non_negative("beta", spec.beta)?;
        if spec.beta >= 0.25 * PI {
            return Err(GearError::InvalidArgument {
                name: "beta",
                value: spec.beta,
                reason: "must be in [0, pi/4)",
            });
        }
        if !spec.x1.is_finite() {
            return Err(GearError::InvalidArgument {
                name: "x1",
                value: spec.x1,
                reason: "must be finite",
            });
        }
        if !spec.x2.is_finite() {
            return Err(GearError::InvalidArgument {
                name: "x2",
                value: spec.x2,
                reason: "must be finite",
            });
        }
        non_negative("poisson", spec.poisson)?;
        if spec.poisson >= 0.5 {
            return Err(GearError::InvalidArgument {
                name: "poisson",
                value: spec.poisson,
                reason: "must be in [0, 0.5)",
            });
        }

        let z1 = f64::from(spec.z1);
        let z2 = f64::from(spec.z2);
        let (sb, cb) = spec.beta.sin_cos();
        let alpha_t = (spec.alpha_n.tan() / cb).atan();
        // sin(beta_b) = sin(beta) cos(alpha_n) (ISO 21771).
        let beta_b = (sb * spec.alpha_n.cos()).asin();
        let mt = spec.mn / cb;
        let d1 = z1 * mt;
        let d2 = z2 * mt;
        let db1 = d1 * alpha_t.cos();
        let db2 = d2 * alpha_t.cos();
        let a_ref = 0.5 * (d1 + d2);
        let x_sum = spec.x1 + spec.x2;
        // Zero total shift: the reference centre distance is exact, no iteration needed.
        let (alpha_wt, a_w) = if x_sum == 0.0 {
            (alpha_t, a_ref)
        } else {
            let inv_wt = involute(alpha_t) + 2.0 * x_sum * spec.alpha_n.tan() / (z1 + z2);
            let awt = inverse_involute(inv_wt)?;
            (awt, a_ref * alpha_t.cos() / awt.cos())
        };
        // Tip diameters as specified for this crate: da = d + 2 mn (1 + x), no tip
        // shortening (assumption: addendum of the basic rack h_aP = mn, ISO 53).
        let da1 = d1 + 2.0 * spec.mn * (1.0 + spec.x1);
        let da2 = d2 + 2.0 * spec.mn * (1.0 + spec.x2);
        let p_bt = PI * mt * alpha_t.cos();
        // Undercut in generation by the basic rack: the straight flank of the tool may
        // reach the base-circle limit only with x >= h / mn - z sin²(alpha_t) / (2 cos beta)
        // (DIN 3960), h = hfP - rho_fP (1 - sin alpha_n) its height above the datum line.
        let h_straight = spec.hfp - RHO_FP_OVER_MN * spec.mn * (1.0 - spec.alpha_n.sin());
        let st2 = alpha_t.sin().powi(2);
        for (name, z, x) in [("x1", z1, spec.x1), ("x2", z2, spec.x2)] {
            let x_min = h_straight / spec.mn - z * st2 / (2.0 * cb);
            if x < x_min - 1e-12 {
                return Err(GearError::Geometry {
                    quantity: name,
                    value: x,
                    reason: "profile shift below the undercut limit for this number of teeth",
                });
            }
        }
        let ra1 = 0.5 * da1;
        let ra2 = 0.5 * da2;
        let rb1 = 0.5 * db1;
        let rb2 = 0.5 * db2;
        if ra1 <= rb1 || ra2 <= rb2 {
            return Err(GearError::Geometry {
                quantity: "da",
                value: if ra1 <= rb1 { da1 } else { da2 },
                reason: "tip diameter must exceed base diameter",
            });
        }
        let g1 = (ra1 * ra1 - rb1 * rb1).sqrt();
        let g2 = (ra2 * ra2 - rb2 * rb2).sqrt();
        let line = a_w * alpha_wt.sin();
        if g1 > line || g2 > line {
            return Err(GearError::Geometry {
                quantity: "path of contact",
                value: g1.max(g2),
                reason: "tip circle reaches past the mating base circle (interference)",
            });
        }
        let eps_alpha = (g1 + g2 - line) / p_bt;
        if !(eps_alpha.is_finite() && eps_alpha >= 1.0) {
            return Err(GearError::Geometry {
                quantity: "eps_alpha",
                value: eps_alpha,
                reason: "transverse contact ratio must be >= 1",
            });
        }
        let eps_beta = spec.b * sb / (PI * spec.mn);
        // Approach path A..C: from the start of contact (gear tip) to the pitch point.
        let approach_length = g2 - rb2 * alpha_wt.tan();
        Ok(Self {
            spec,
            alpha_t,
            alpha_wt,
            beta_b,
            d1,
            d2,
            db1,
            db2,
            da1,
            da2,
            a_w,
            p_bt,
            eps_alpha,
            eps_beta,
            approach_length,
        })
    }

    /// Preset traction gear of a 300 km/h motor car (860 mm wheels).
    ///
    /// Source: gear ratio 81/29 = 2.79 of Toyo Denki's single-stage helical drive for a
    /// 300 km/h Shinkansen (maker's product page, see reference README "Gears (ISO
    /// 6336)"). The page gives neither module, helix angle nor face width, so:
    /// * mn = 6 mm — assumption: with beta = 20 deg the gear-wheel tip diameter is
    ///   about 529 mm and the centre distance about 351 mm, which leaves roughly
    ///   100 mm of rail clearance under the gear case even for wheels worn to about
    ///   790 mm; mn = 8 mm would give a 706 mm gear wheel, too big for an 860 mm wheel.
    /// * beta = 20 deg — assumption: typical helix angle of railway traction gears.
    /// * b = 70 mm — assumption: typical face width for about 300 kW per axle; it gives
    ///   an overlap ratio eps_beta of about 1.27.
    /// * x1 = x2 = 0 — assumption: no profile shift (unknown).
    /// * alpha_n = 20 deg, hfP = 1.25 mn — ISO 53 basic rack profile A.
    /// * E = 206 GPa, nu = 0.3 — ISO 6336-1 reference steel (E_st = 206000 N/mm²),
    ///   giving Z_E = 189.8 sqrt(N/mm²) as in ISO 6336-2.
    pub fn traction_300kmh() -> Result<Self, GearError> {
        Self::new(GearSpec {
            z1: 29,                      // Toyo Denki 300 km/h drive, ratio 81/29
            z2: 81,                      // Toyo Denki 300 km/h drive, ratio 81/29
            mn: 6.0e-3,                  // assumption: see doc comment
            alpha_n: 20f64.to_radians(), // ISO 53 basic rack
            beta: 20f64.to_radians(),    // assumption: see doc comment
            b: 70.0e-3,                  // assumption: see doc comment
            x1: 0.0,                     // assumption: no profile shift
            x2: 0.0,                     // assumption: no profile shift
            hfp: 1.25 * 6.0e-3,          // ISO 53 profile A: hfP = 1.25 mn
            youngs_modulus: 206.0e9,     // ISO 6336-1 E_st for steel
            poisson: 0.3,                // ISO 6336-2 steel (Z_E = 189.8)
        })
    }

    /// The input data.
    pub fn spec(&self) -> &GearSpec {
        &self.spec
    }
    /// Gear ratio u = z2 / z1 (>= 1 when the pinion is the smaller gear).
    pub fn ratio(&self) -> f64 {
        f64::from(self.spec.z2) / f64::from(self.spec.z1)
    }
    /// Transverse pressure angle alpha_t (rad).
    pub fn alpha_t(&self) -> f64 {
        self.alpha_t
    }
    /// Working transverse pressure angle alpha_wt (rad); equals alpha_t for x1 + x2 = 0.
    pub fn alpha_wt(&self) -> f64 {
        self.alpha_wt
    }
    /// Base helix angle beta_b (rad).
    pub fn beta_b(&self) -> f64 {
        self.beta_b
    }
    /// Reference diameters (d1, d2) (m).
    pub fn reference_diameters(&self) -> (f64, f64) {
        (self.d1, self.d2)
    }
    /// Base diameters (db1, db2) (m).
    pub fn base_diameters(&self) -> (f64, f64) {
        (self.db1, self.db2)
    }
    /// Base radii (rb1, rb2) (m): the lever arms of the mesh force.
    pub fn base_radii(&self) -> (f64, f64) {
        (0.5 * self.db1, 0.5 * self.db2)
    }
    /// Tip diameters (da1, da2) = d + 2 mn (1 + x) (m).
    pub fn tip_diameters(&self) -> (f64, f64) {
        (self.da1, self.da2)
    }
    /// Working centre distance a_w (m).
    pub fn centre_distance(&self) -> f64 {
        self.a_w
    }
    /// Transverse base pitch p_bt (m): one mesh period of travel along the line of action.
    pub fn base_pitch(&self) -> f64 {
        self.p_bt
    }
    /// Length T1T2 of the line of action between the base-circle tangency points (m).
    pub fn line_of_action_length(&self) -> f64 {
        self.a_w * self.alpha_wt.sin()
    }
    /// Length g_alpha of the path of contact (m).
    pub fn path_of_contact(&self) -> f64 {
        self.eps_alpha * self.p_bt
    }
    /// Distance T1A from the pinion's tangency point to the start of contact (m).
    pub fn start_of_contact(&self) -> f64 {
        self.line_of_action_length() - (0.25 * (self.da2 * self.da2 - self.db2 * self.db2)).sqrt()
    }
    /// Length of the approach path AC, start of contact to pitch point (m).
    pub fn approach_length(&self) -> f64 {
        self.approach_length
    }
    /// Transverse contact ratio eps_alpha.
    pub fn eps_alpha(&self) -> f64 {
        self.eps_alpha
    }
    /// Overlap ratio eps_beta = b sin(beta) / (pi mn).
    pub fn eps_beta(&self) -> f64 {
        self.eps_beta
    }
    /// Total contact ratio eps_gamma = eps_alpha + eps_beta.
    pub fn eps_gamma(&self) -> f64 {
        self.eps_alpha + self.eps_beta
    }
    /// Virtual numbers of teeth (zn1, zn2) = z / (cos²(beta_b) cos(beta)) (ISO 6336-1).
    pub fn virtual_teeth(&self) -> (f64, f64) {
        let cbb = self.beta_b.cos();
        let f = 1.0 / (cbb * cbb * self.spec.beta.cos());
        (f64::from(self.spec.z1) * f, f64::from(self.spec.z2) * f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) fn spur20() -> GearSpec {
        GearSpec {
            z1: 20,
            z2: 20,
            mn: 1.0e-3,
            alpha_n: 20f64.to_radians(),
            beta: 0.0,
            b: 10.0e-3,
            x1: 0.0,
            x2: 0.0,
            hfp: 1.25e-3,
            youngs_modulus: 206e9,
            poisson: 0.3,
        }
    }

    #[test]
    fn spur_contact_ratio_known_value() -> Result<(), GearError> {
        let g = GearPair::new(spur20())?;
        // Hand value: rb = 10 cos 20 deg mm, ra = 11 mm, a = 20 mm.
        let rb = 10.0 * 20f64.to_radians().cos();
        let ga = 2.0 * (121.0 - rb * rb).sqrt() - 20.0 * 20f64.to_radians().sin();
        let expect = ga / (PI * 20f64.to_radians().cos());
        assert!((g.eps_alpha() - expect).abs() < 1e-12);
        assert!((g.eps_alpha() - 1.557).abs() < 1e-3, "{}", g.eps_alpha());
        assert_eq!(g.eps_beta(), 0.0);
        assert!((g.centre_distance() - 20e-3).abs() < 1e-15);
        Ok(())
    }

    #[test]
    fn inverse_involute_roundtrip() -> Result<(), GearError> {
        for deg in [5.0f64, 14.5, 20.0, 25.0, 35.0, 50.0] {
            let a = deg.to_radians();
            let back = inverse_involute(involute(a))?;
            assert!((back - a).abs() < 1e-12, "{deg}: {back}");
        }
        Ok(())
    }

    #[test]
    fn shifted_centre_distance_increases() -> Result<(), GearError> {
        let mut s = spur20();
        s.x1 = 0.3;
        s.x2 = 0.2;
        let g = GearPair::new(s)?;
        assert!(g.alpha_wt() > g.alpha_t());
        // Working centre distance satisfies a_w cos(alpha_wt) = a cos(alpha_t).
        let lhs = g.centre_distance() * g.alpha_wt().cos();
        let rhs = 20e-3 * g.alpha_t().cos();
        assert!((lhs - rhs).abs() < 1e-15);
        // Centre distance grows by less than the total shift (x1 + x2) mn.
        assert!(g.centre_distance() > 20e-3 && g.centre_distance() < 20.5e-3);
        Ok(())
    }

    #[test]
    fn rejects_bad_inputs() {
        type Edit = fn(&mut GearSpec);
        let cases: [(&str, Edit); 9] = [
            ("z1", |s| s.z1 = 0),
            ("z2", |s| s.z2 = -3),
            ("mn", |s| s.mn = 0.0),
            ("mn", |s| s.mn = f64::NAN),
            ("b", |s| s.b = f64::INFINITY),
            ("alpha_n", |s| s.alpha_n = f64::NAN),
            ("beta", |s| s.beta = -0.1),
            ("x1", |s| s.x1 = f64::NAN),
            ("poisson", |s| s.poisson = 0.5),
        ];
        for (name, edit) in cases {
            let mut s = spur20();
            edit(&mut s);
            match GearPair::new(s) {
                Err(GearError::InvalidArgument { name: n, .. }) => assert_eq!(n, name),
                other => panic!("{name}: expected InvalidArgument, got {other:?}"),
            }
        }
    }

    #[test]
    fn rejects_interference() {
        // A 10-tooth pinion shifted clear of undercut against a 100-tooth gear with a
        // large negative shift: the gear's tip reaches past the pinion's base tangency.
        let mut s = spur20();
        s.z1 = 10;
        s.z2 = 100;
        s.x1 = 0.45;
        s.x2 = -1.0;
        assert!(matches!(
            GearPair::new(s),
            Err(GearError::Geometry {
                quantity: "path of contact",
                ..
            })
        ));
    }

    #[test]
    fn rejects_undercut() -> Result<(), GearError> {
        // 12 teeth unshifted: x_min = 1 - 12 sin²(20 deg) / 2 = 0.298 (straight flank
        // height 1.25 - 0.38 (1 - sin 20 deg) = 1.0 mn).
        let mut s = spur20();
        s.z1 = 12;
        match GearPair::new(s) {
            Err(GearError::Geometry { quantity, .. }) => assert_eq!(quantity, "x1"),
            other => panic!("expected undercut, got {other:?}"),
        }
        s.x1 = 0.31;
        GearPair::new(s)?;
        Ok(())
    }

    #[test]
    fn traction_preset_is_plausible() -> Result<(), GearError> {
        let g = GearPair::traction_300kmh()?;
        assert!((g.ratio() - 81.0 / 29.0).abs() < 1e-15);
        let (_, da2) = g.tip_diameters();
        // Gear-wheel tip well inside an 860 mm wheel worn to 790 mm.
        assert!(da2 < 0.79 - 0.2, "{da2}");
        assert!(g.eps_alpha() > 1.2 && g.eps_beta() > 1.0);
        Ok(())
    }
}
