//! ISO 6336-1 method B tooth stiffness and the time-varying mesh stiffness.
//!
//! The load correction of c' for line loads below 100 N/mm (ISO 6336-1, F_t K_A / b)
//! is not applied: the traction gear runs above it at any useful torque, and the
//! dynamic model needs a load-independent stiffness. The values hold for steel/steel
//! (ISO 6336-1 uses E_st = 206000 N/mm²); no material correction is applied.

use crate::geometry::GearPair;

/// Coefficients C1..C9 of q' (ISO 6336-1 method B, table "constants for the
/// calculation of q'"), as given in the reference README "Gears (ISO 6336)".
const C: [f64; 9] = [
    0.04723, 0.15551, 0.25791, -0.00635, -0.11654, -0.00193, -0.24188, 0.00529, 0.00182,
];

/// Correction factor C_M for the theoretical stiffness (ISO 6336-1 method B: 0.8).
const CM: f64 = 0.8;
/// Gear blank factor C_R for solid disc gears (ISO 6336-1 method B: 1).
const CR: f64 = 1.0;

/// Below this overlap ratio the pair is treated as spur (contact lines parallel to the
/// axis); the helical formula divides by eps_beta.
pub(crate) const SPUR_EPS_BETA: f64 = 1e-9;

impl GearPair {
    /// Minimum flexibility q' (mm µm / N), ISO 6336-1 method B.
    pub fn flexibility_q(&self) -> f64 {
        let (zn1, zn2) = self.virtual_teeth();
        let (x1, x2) = (self.spec().x1, self.spec().x2);
        C[0] + C[1] / zn1
            + C[2] / zn2
            + C[3] * x1
            + C[4] * x1 / zn1
            + C[5] * x2
            + C[6] * x2 / zn2
            + C[7] * x1 * x1
            + C[8] * x2 * x2
    }

    /// Theoretical single stiffness c'_th = 1 / q' (N/(mm µm)), ISO 6336-1 method B.
    pub fn single_stiffness_theoretical(&self) -> f64 {
        1.0 / self.flexibility_q()
    }

    /// Basic rack factor C_B = [1 + 0.5 (1.2 - hfP/mn)] [1 - 0.02 (20 deg - alpha_Pn)]
    /// with alpha_Pn in degrees (ISO 6336-1 method B).
    pub fn basic_rack_factor(&self) -> f64 {
        let s = self.spec();
        (1.0 + 0.5 * (1.2 - s.hfp / s.mn)) * (1.0 - 0.02 * (20.0 - s.alpha_n.to_degrees()))
    }

    /// Single stiffness c' = c'_th C_M C_R C_B cos(beta) (N/(mm µm)), ISO 6336-1 method B.
    pub fn single_stiffness(&self) -> f64 {
        self.single_stiffness_theoretical()
            * CM
            * CR
            * self.basic_rack_factor()
            * self.spec().beta.cos()
    }

    /// Mesh stiffness c_gamma_alpha = c' (0.75 eps_alpha + 0.25) (N/(mm µm)),
    /// ISO 6336-1 method B; used for the dynamic factor and here for the mesh element.
    pub fn mesh_stiffness_alpha(&self) -> f64 {
        self.single_stiffness() * (0.75 * self.eps_alpha() + 0.25)
    }

    /// Mesh stiffness c_gamma_beta = 0.85 c_gamma_alpha (N/(mm µm)), ISO 6336-1 method B
    /// (used by the standard for the face load factor).
    pub fn mesh_stiffness_beta(&self) -> f64 {
        0.85 * self.mesh_stiffness_alpha()
    }

    /// Mean mesh stiffness of the pair along the transverse line of action (N/m):
    /// c_gamma_alpha in N/(mm µm) times b in mm gives N/µm; times 1e6 gives N/m.
    pub fn mesh_stiffness(&self) -> f64 {
        self.mesh_stiffness_alpha() * (self.spec().b * 1e3) * 1e6
    }

    /// Total length of the contact lines in the plane of action at mesh `phase` (m).
    ///
    /// `phase` is measured in mesh periods (one period = one transverse base pitch of
    /// travel along the line of action); phase 0 is the instant a contact line enters
    /// the field of action at the start of contact A on the face end w = 0. Any real
    /// value is accepted (periodic).
    pub fn contact_line_length(&self, phase: f64) -> f64 {
        let pat = MeshCycle::new(self).pattern(phase);
        pat.length * self.spec().b / self.beta_b().cos()
    }

    /// Time-varying mesh stiffness k(phase) (N/m): the sum over the contact lines of the
    /// single-pair stiffness of each face slice (slice method), normalised so that its
    /// mean over a mesh period is [`GearPair::mesh_stiffness`] (see [`MeshCycle`] for the
    /// stiffness shape along the path of contact). Re-evaluates the ISO formulas on every
    /// call; in the time loop use [`crate::MeshParams::stiffness`], which caches them.
    pub fn mesh_stiffness_at(&self, phase: f64) -> f64 {
        self.mesh_stiffness() * MeshCycle::new(self).pattern(phase).stiffness
    }

    /// [`Self::mesh_stiffness_at`] for every phase of `phase` (checked finite).
    pub fn mesh_stiffness_many(&self, phase: &[f64]) -> Result<Vec<f64>, crate::GearError> {
        crate::check_entries("phase", phase, false)?;
        let cycle = MeshCycle::new(self);
        let k = self.mesh_stiffness();
        Ok(phase
            .iter()
            .map(|&p| k * cycle.pattern(p).stiffness)
            .collect())
    }
}

/// Phase reduced to [0, 1). Cheaper than `rem_euclid` (no fmod); the rounding case
/// where `phase - floor(phase)` gives exactly 1 maps to 0.
pub(crate) fn wrap_phase(phase: f64) -> f64 {
    let p = phase - phase.floor();
    if p >= 1.0 {
        0.0
    } else {
        p
    }
}

/// The contact lines of one mesh cycle, in units of the transverse base pitch.
///
/// A contact line at parameter s0 covers transverse positions u in [s0, s0 + eps_beta]
/// across the face (s0 at the face end w = 0); the field of action is u in
/// [0, eps_alpha], the pitch point at u_C. Lines are one pitch apart, s0 = phase - j.
///
/// Single-pair stiffness along the path of contact (per unit length of contact line):
/// w(u) = 1 - c xi², xi = 2 u / eps_alpha - 1, a parabola peaking at 1 mid-path.
/// Assumption, calibrated to ISO 6336-1: c' is the maximum single-pair stiffness and
/// c_gamma_alpha = c' (0.75 eps_alpha + 0.25) the mean mesh stiffness; with
/// c = 0.75 (1 - 1/eps_alpha) the parabola's mean over the path is exactly
/// c_gamma_alpha / (c' eps_alpha). The edge value 0.25 + 0.75/eps_alpha (0.72 at
/// eps_alpha = 1.6) lies in the range found by finite-element and potential-energy
/// studies of tooth-pair stiffness at the tip and root (about 0.5 to 0.8 of the peak).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct MeshCycle {
    pub(crate) eps_alpha: f64,
    pub(crate) eps_beta: f64,
    /// Parabola coefficient c.
    pub(crate) shape: f64,
    /// Mean of w over the path of contact, 1 - c/3.
    pub(crate) mean_w: f64,
    /// Pitch point u_C.
    pub(crate) pitch_point: f64,
    /// T1A (m): pinion-side distance of the start of contact.
    pub(crate) rho_a: f64,
    /// Transverse base pitch (m).
    pub(crate) p_bt: f64,
}

/// Sums over the contact lines at one phase.
#[derive(Debug, Default, Clone, Copy, PartialEq)]
pub(crate) struct Pattern {
    /// Total contact-line length in units of one full line (b / cos beta_b).
    pub(crate) length: f64,
    /// Mesh stiffness relative to its period mean (mean exactly 1).
    pub(crate) stiffness: f64,
    /// d stiffness / d phase (per mesh period), same normalisation.
    pub(crate) slope: f64,
    /// Load-sharing weight: sum of the integrals of w over the lines (spur: of w).
    pub(crate) load: f64,
    /// Same with approach (before the pitch point) negative and recess positive.
    pub(crate) signed: f64,
    /// Same weighted by the pinion-side distance T1 to the contact point (m).
    pub(crate) signed_rho: f64,
}

impl MeshCycle {
    pub(crate) fn new(g: &GearPair) -> Self {
        let ea = g.eps_alpha();
        let shape = 0.75 * (1.0 - 1.0 / ea);
        Self {
            eps_alpha: ea,
            eps_beta: g.eps_beta(),
            shape,
            mean_w: 1.0 - shape / 3.0,
            pitch_point: g.approach_length() / g.base_pitch(),
            rho_a: g.start_of_contact(),
            p_bt: g.base_pitch(),
        }
    }

    /// Single-pair stiffness shape w(u) (peak 1).
    pub(crate) fn w(&self, u: f64) -> f64 {
        let xi = 2.0 * u / self.eps_alpha - 1.0;
        1.0 - self.shape * xi * xi
    }

    /// Antiderivative of w.
    fn w_int(&self, u: f64) -> f64 {
        let xi = 2.0 * u / self.eps_alpha - 1.0;
        u - self.shape * self.eps_alpha / 6.0 * xi * xi * xi
    }

    /// Integral of w(u) rho(u) over [lo, hi] by Simpson's rule, exact for this cubic.
    fn w_rho_int(&self, lo: f64, hi: f64) -> f64 {
        let f = |u: f64| self.w(u) * (self.rho_a + u * self.p_bt);
        (hi - lo) / 6.0 * (f(lo) + 4.0 * f(0.5 * (lo + hi)) + f(hi))
    }

    /// Contact pattern at `phase` (mesh periods). Allocation-free.
    pub(crate) fn pattern(&self, phase: f64) -> Pattern {
        let p = wrap_phase(phase);
        let (ea, eb, uc) = (self.eps_alpha, self.eps_beta, self.pitch_point);
        let mut pat = Pattern::default();
        if eb < SPUR_EPS_BETA {
            // Spur: a line is wholly in contact or not (the half-open interval keeps the
            // period mean exact).
            let j_min = (p - ea).floor() as i64;
            for j in j_min..=(p.floor() as i64) {
                let s0 = p - j as f64;
                if (0.0..ea).contains(&s0) {
                    let w = self.w(s0);
                    let sg = sign(s0 - uc);
                    pat.length += 1.0;
                    pat.load += w;
                    pat.slope += -self.shape * 4.0 / ea * (2.0 * s0 / ea - 1.0);
                    pat.signed += sg * w;
                    pat.signed_rho += sg * w * (self.rho_a + s0 * self.p_bt);
                }
            }
            pat.stiffness = pat.load / (ea * self.mean_w);
            pat.slope /= ea * self.mean_w;
        } else {
            let j_min = (p - ea).ceil() as i64;
            let j_max = (p + eb).floor() as i64;
            for j in j_min..=j_max {
                let s0 = p - j as f64;
                let lo = s0.max(0.0);
                let hi = (s0 + eb).min(ea);
                if hi <= lo {
                    continue;
                }
                pat.length += hi - lo;
                pat.load += self.w_int(hi) - self.w_int(lo);
                // An end moves with the phase unless the field of action clips it.
                if s0 + eb < ea {
                    pat.slope += self.w(hi);
                }
                if s0 > 0.0 {
                    pat.slope -= self.w(lo);
                }
                // Approach part [lo, min(hi, uc)], recess part [max(lo, uc), hi].
                let (a_hi, r_lo) = (hi.min(uc), lo.max(uc));
                if a_hi > lo {
                    pat.signed -= self.w_int(a_hi) - self.w_int(lo);
                    pat.signed_rho -= self.w_rho_int(lo, a_hi);
                }
                if hi > r_lo {
                    pat.signed += self.w_int(hi) - self.w_int(r_lo);
                    pat.signed_rho += self.w_rho_int(r_lo, hi);
                }
            }
            pat.length /= eb;
            pat.stiffness = pat.load / (eb * ea * self.mean_w);
            pat.slope /= eb * ea * self.mean_w;
        }
        pat
    }
}

/// Degree + 1 of the pattern's polynomials between its breakpoints: `w` is quadratic in
/// `u`, so its integrals over the lines are cubic in the phase and the `rho`-weighted ones
/// quartic.
const PATTERN_COEFFS: usize = 5;

/// [`MeshCycle::pattern`] as an exact piecewise polynomial in the phase, for the time loop.
///
/// Within one mesh period the pattern is a polynomial of degree 4 or less between the
/// phases where a contact line's end crosses the start or end of the field of action or
/// the pitch point (a line's parameter `s0` at `-eps_beta`, 0, `eps_alpha - eps_beta`,
/// `eps_alpha`, `u_C - eps_beta` and `u_C`; for spur gears 0, `eps_alpha` and `u_C`). Each
/// piece is interpolated at five Chebyshev points, which reproduces it to rounding; an
/// evaluation is a search among at most seven breakpoints and six Horner sums instead of
/// the sums over the contact lines. At a breakpoint itself the table gives the value just
/// after it.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PatternTable {
    /// Start phase of each piece (the first 0); the last piece ends at 1.
    starts: Vec<f64>,
    /// Per piece, 1 / its length (the local variable is `(p - start) / length`).
    inv_len: Vec<f64>,
    /// Per piece, the monomial coefficients of the six fields (length, stiffness, slope,
    /// load, signed, signed_rho) in the local variable.
    coef: Vec<[[f64; PATTERN_COEFFS]; 6]>,
}

impl PatternTable {
    pub(crate) fn new(cycle: &MeshCycle) -> Self {
        let (ea, eb, uc) = (cycle.eps_alpha, cycle.eps_beta, cycle.pitch_point);
        let ends: &[f64] = if eb < SPUR_EPS_BETA {
            &[0.0, ea, uc]
        } else {
            &[-eb, 0.0, ea - eb, ea, uc - eb, uc]
        };
        let mut starts: Vec<f64> = ends.iter().map(|&e| wrap_phase(e)).collect();
        starts.push(0.0);
        starts.sort_by(f64::total_cmp);
        // Pieces shorter than this are merged into their neighbour (coincident ends).
        starts.dedup_by(|b, a| (*b - *a).abs() < 1e-12);
        let mut inv_len = Vec::with_capacity(starts.len());
        let mut coef = Vec::with_capacity(starts.len());
        for (k, &lo) in starts.iter().enumerate() {
            let hi = starts.get(k + 1).copied().unwrap_or(1.0);
            let len = hi - lo;
            inv_len.push(1.0 / len);
            // Chebyshev points of the first kind on (0, 1): all inside the piece.
            let t: [f64; PATTERN_COEFFS] = std::array::from_fn(|i| {
                let th = std::f64::consts::PI * (2 * i + 1) as f64 / (2 * PATTERN_COEFFS) as f64;
                0.5 - 0.5 * th.cos()
            });
            let values: [[f64; PATTERN_COEFFS]; 6] = {
                let pats: [Pattern; PATTERN_COEFFS] =
                    std::array::from_fn(|i| cycle.pattern(lo + len * t[i]));
                std::array::from_fn(|f| std::array::from_fn(|i| pats[i].field(f)))
            };
            coef.push(std::array::from_fn(|f| monomial_fit(&t, &values[f])));
        }
        Self {
            starts,
            inv_len,
            coef,
        }
    }

    /// The pattern at `phase` (mesh periods, any real value).
    #[inline]
    pub(crate) fn at(&self, phase: f64) -> Pattern {
        let p = wrap_phase(phase);
        let mut k = 0;
        while k + 1 < self.starts.len() && p >= self.starts[k + 1] {
            k += 1;
        }
        let t = (p - self.starts[k]) * self.inv_len[k];
        let c = &self.coef[k];
        let h = |f: usize| {
            let c = &c[f];
            c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * c[4])))
        };
        Pattern {
            length: h(0),
            stiffness: h(1),
            slope: h(2),
            load: h(3),
            signed: h(4),
            signed_rho: h(5),
        }
    }
}

impl Pattern {
    fn field(&self, f: usize) -> f64 {
        [
            self.length,
            self.stiffness,
            self.slope,
            self.load,
            self.signed,
            self.signed_rho,
        ][f]
    }
}

/// Monomial coefficients of the polynomial through `(t_i, v_i)`: Newton's divided
/// differences, then expanded (well conditioned for five points on [0, 1]).
fn monomial_fit(t: &[f64; PATTERN_COEFFS], v: &[f64; PATTERN_COEFFS]) -> [f64; PATTERN_COEFFS] {
    let n = PATTERN_COEFFS;
    let mut d = *v;
    for j in 1..n {
        for i in (j..n).rev() {
            d[i] = (d[i] - d[i - 1]) / (t[i] - t[i - j]);
        }
    }
    // Horner on the Newton form: p = d0 + (x - t0)(d1 + (x - t1)(d2 + ...)).
    let mut c = [0.0; PATTERN_COEFFS];
    c[0] = d[n - 1];
    for i in (0..n - 1).rev() {
        // c <- c (x - t_i) + d_i
        for k in (1..n).rev() {
            c[k] = c[k - 1] - t[i] * c[k];
        }
        c[0] = d[i] - t[i] * c[0];
    }
    c
}

/// Sign with sign(0) = 0, so a line exactly at the pitch point carries no friction.
fn sign(v: f64) -> f64 {
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{GearError, GearSpec};

    fn spur(z1: i32, z2: i32) -> GearSpec {
        GearSpec {
            z1,
            z2,
            mn: 2.0e-3,
            alpha_n: 20f64.to_radians(),
            beta: 0.0,
            b: 20.0e-3,
            x1: 0.0,
            x2: 0.0,
            hfp: 1.25 * 2.0e-3,
            youngs_modulus: 206e9,
            poisson: 0.3,
        }
    }

    fn helical(beta_deg: f64, b: f64) -> GearSpec {
        GearSpec {
            beta: beta_deg.to_radians(),
            b,
            ..spur(23, 61)
        }
    }

    /// Exact period mean of the piecewise-cubic k: split at every breakpoint (a line
    /// entering or leaving the field of action), where Simpson's rule is exact.
    fn exact_mean(g: &GearPair) -> f64 {
        let (ea, eb) = (g.eps_alpha(), g.eps_beta());
        let mut br = vec![0.0, 1.0];
        for v in [ea, -eb, ea - eb] {
            br.push(v.rem_euclid(1.0));
        }
        br.sort_by(f64::total_cmp);
        let mut acc = 0.0;
        for w in br.windows(2) {
            let h = w[1] - w[0];
            if h > 1e-12 {
                let (a, b) = (w[0] + 1e-13, w[1] - 1e-13);
                let k = |p: f64| g.mesh_stiffness_at(p);
                acc += h / 6.0 * (k(a) + 4.0 * k(0.5 * (a + b)) + k(b));
            }
        }
        acc
    }

    #[test]
    fn spur_stiffness_against_hand_value() -> Result<(), GearError> {
        let g = GearPair::new(spur(20, 40))?;
        // Spur: zn = z. Evaluate q' term by term in a different order.
        let q = 0.25791 / 40.0 + 0.15551 / 20.0 + 0.04723;
        let cth = 1.0 / q;
        assert!((g.single_stiffness_theoretical() - cth).abs() < 1e-12 * cth);
        // hfP/mn = 1.25: C_B = 1 + 0.5 * (-0.05) = 0.975; alpha_n = 20 deg.
        let c1 = cth * 0.8 * 0.975;
        assert!((g.single_stiffness() - c1).abs() < 1e-12 * c1);
        let cga = c1 * (0.25 + 0.75 * g.eps_alpha());
        assert!((g.mesh_stiffness_alpha() - cga).abs() < 1e-12 * cga);
        // N/(mm µm) × 20 mm = N/µm, × 1e6 = N/m.
        assert!((g.mesh_stiffness() - cga * 20.0 * 1e6).abs() < 1e-6 * cga);
        assert!((g.mesh_stiffness_beta() / g.mesh_stiffness_alpha() - 0.85).abs() < 1e-15);
        Ok(())
    }

    #[test]
    fn ballpark_c_prime_14_for_standard_spur() -> Result<(), GearError> {
        // ISO 6336-1 quotes c' ≈ 14 N/(mm µm) for standard spur gears (method C).
        let mut s = spur(60, 120);
        s.hfp = 1.2 * s.mn; // C_B = 1
        let g = GearPair::new(s)?;
        let c1 = g.single_stiffness();
        assert!((12.0..18.0).contains(&c1), "c' = {c1}");
        // Infinite zn limit: c' -> 0.8 / C1 = 16.9 from below.
        let lim = 0.8 / 0.04723;
        assert!(c1 < lim && lim - c1 < 2.0, "c' = {c1}");
        Ok(())
    }

    #[test]
    fn iso_tr_6336_30_example_1() -> Result<(), GearError> {
        // ISO/TR 6336-30:2017 example 1 values (as reproduced in gfsReboucas/Drivetrain,
        // MATISO_6336.m): mn 8, z 17/103, beta 15.8 deg, x1 0.145, rack D (hfP 1.4 mn).
        let g = GearPair::new(GearSpec {
            z1: 17,
            z2: 103,
            mn: 8e-3,
            alpha_n: 20f64.to_radians(),
            beta: 15.8f64.to_radians(),
            b: 100e-3,
            x1: 0.145,
            x2: 0.0,
            hfp: 1.4 * 8e-3,
            youngs_modulus: 206e9,
            poisson: 0.3,
        })?;
        let (zn1, zn2) = g.virtual_teeth();
        assert!((zn1 - 18.905).abs() < 1e-3 && (zn2 - 114.543).abs() < 1e-3);
        assert!((g.single_stiffness_theoretical() - 17.8558).abs() < 2e-3);
        assert!((g.single_stiffness() - 12.3705).abs() < 2e-3);
        // The TR uses a_w = 500 mm (not the involute-derived one), so only ~1 %.
        assert!((g.mesh_stiffness_alpha() / 17.4648 - 1.0).abs() < 1e-2);
        Ok(())
    }

    #[test]
    fn mean_k_equals_iso_value() -> Result<(), GearError> {
        for (beta, b) in [(0.0, 20e-3), (15.0, 20e-3), (20.0, 37e-3), (30.0, 11e-3)] {
            let g = GearPair::new(helical(beta, b))?;
            let m = exact_mean(&g);
            let k = g.mesh_stiffness();
            assert!((m / k - 1.0).abs() < 1e-9, "beta {beta}: {m} vs {k}");
            // Independent check by brute-force sampling (tolerance of the quadrature).
            let n = 200_000;
            let s: f64 = (0..n)
                .map(|i| g.mesh_stiffness_at((i as f64 + 0.5) / n as f64))
                .sum::<f64>()
                / n as f64;
            assert!((s / k - 1.0).abs() < 1e-4, "beta {beta}: {s} vs {k}");
        }
        Ok(())
    }

    #[test]
    fn integer_overlap_ratio_gives_constant_stiffness() -> Result<(), GearError> {
        // Choose b so that eps_beta = 2 exactly: b = 2 pi mn / sin(beta).
        let beta = 18f64.to_radians();
        let b = 2.0 * std::f64::consts::PI * 2.0e-3 / beta.sin();
        let g = GearPair::new(helical(18.0, b))?;
        assert!((g.eps_beta() - 2.0).abs() < 1e-12);
        let k = g.mesh_stiffness();
        for i in 0..1000 {
            let ki = g.mesh_stiffness_at(i as f64 / 1000.0);
            assert!((ki / k - 1.0).abs() < 1e-9, "{i}: {ki}");
        }
        // Non-integer overlap: it does vary.
        let g2 = GearPair::new(helical(18.0, 0.7 * b))?;
        let (lo, hi) = (0..1000)
            .map(|i| g2.mesh_stiffness_at(i as f64 / 1000.0))
            .fold((f64::MAX, f64::MIN), |(a, c), v| (a.min(v), c.max(v)));
        assert!(hi / lo > 1.01);
        Ok(())
    }

    #[test]
    fn stiffness_is_periodic() -> Result<(), GearError> {
        let g = GearPair::traction_300kmh()?;
        for i in 0..100 {
            let p = i as f64 * 0.0173;
            let k0 = g.mesh_stiffness_at(p);
            for shift in [-3.0, 1.0, 7.0] {
                let k1 = g.mesh_stiffness_at(p + shift);
                assert!((k1 / k0 - 1.0).abs() < 1e-9);
            }
        }
        Ok(())
    }

    /// The single-pair shape written out independently: peak 1 mid-path, edge value
    /// 0.25 + 0.75 / eps_alpha.
    fn shape(u: f64, ea: f64) -> f64 {
        let edge = 0.25 + 0.75 / ea;
        let xi = 2.0 * u / ea - 1.0;
        1.0 - (1.0 - edge) * xi * xi
    }

    #[test]
    fn spur_single_and_double_contact() -> Result<(), GearError> {
        let g = GearPair::new(spur(20, 20))?;
        let ea = g.eps_alpha();
        let cp = g.single_stiffness() * 20.0 * 1e6; // c' b in N/m
                                                    // Mid-path (single contact, z1 = z2 puts it at the pitch point): exactly c' b,
                                                    // ISO's maximum single-pair stiffness.
        assert!((g.mesh_stiffness_at(0.5 * ea) / cp - 1.0).abs() < 1e-12);
        // Double contact: two pairs at u = p and p + 1, each c' b w(u).
        let p = 0.5 * (ea - 1.0);
        let two = cp * (shape(p, ea) + shape(p + 1.0, ea));
        assert!((g.mesh_stiffness_at(p) / two - 1.0).abs() < 1e-12);
        // Tip/root edge of a single pair.
        let edge = cp * (shape(0.0, ea) + shape(1.0, ea));
        assert!((g.mesh_stiffness_at(1e-12) / edge - 1.0).abs() < 1e-9);
        let l = g.contact_line_length(0.5 * ea);
        assert!((l - 20e-3).abs() < 1e-15);
        Ok(())
    }

    /// The traction pair, a spur pair and two helical pairs (overlap ratios about 1 and 2).
    fn pairs() -> Result<[GearPair; 4], GearError> {
        Ok([
            GearPair::traction_300kmh()?,
            GearPair::new(spur(23, 61))?,
            GearPair::new(helical(27.0, 14e-3))?,
            GearPair::new(helical(12.0, 60e-3))?,
        ])
    }

    #[test]
    fn stiffness_slope_matches_finite_difference() -> Result<(), GearError> {
        for g in pairs()? {
            let cycle = MeshCycle::new(&g);
            let k = g.mesh_stiffness();
            let h = 1e-6;
            for i in 0..997 {
                let p = (i as f64 + 0.31) / 997.0;
                let fd =
                    (cycle.pattern(p + h).stiffness - cycle.pattern(p - h).stiffness) / (2.0 * h);
                let an = cycle.pattern(p).slope;
                // Skip the points next to a kink (or a spur jump).
                let near = cycle.pattern(p + 10.0 * h).slope - cycle.pattern(p - 10.0 * h).slope;
                if near.abs() < 1e-3 {
                    assert!(
                        (fd - an).abs() < 1e-5 * (1.0 + an.abs()),
                        "{p}: {fd} vs {an}"
                    );
                }
            }
            assert!(k > 0.0);
        }
        Ok(())
    }

    #[test]
    fn the_pattern_table_reproduces_the_line_sums() -> Result<(), GearError> {
        for g in pairs()? {
            let cycle = MeshCycle::new(&g);
            let table = PatternTable::new(&cycle);
            let mut worst = 0.0_f64;
            for i in 0..20_011 {
                // Phases over several periods and both signs, none on a breakpoint.
                let p = -2.0 + 5.0 * (i as f64 + 0.377) / 20_011.0;
                let (a, b) = (cycle.pattern(p), table.at(p));
                for f in 0..6 {
                    // Fields are O(1) (stiffness, load) or O(rho_a) (signed_rho, m).
                    let scale = if f == 5 {
                        cycle.rho_a + cycle.p_bt
                    } else {
                        1.0
                    };
                    worst = worst.max((a.field(f) - b.field(f)).abs() / scale);
                }
            }
            assert!(worst < 1e-12, "largest difference {worst:e}");
        }
        Ok(())
    }
}
