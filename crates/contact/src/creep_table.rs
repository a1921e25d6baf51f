//! A fast creep-force law for time integration: a precomputed table of normalised FASTSIM
//! solutions, interpolated multilinearly.
//!
//! FASTSIM's forces divided by μN depend only on the normalised creepages
//! ξ* = G a b C11 ξ / (3μN), η* = G a b C22 η / (3μN), φ* = G (ab)^1.5 C23 φ / (3μN) and the
//! axis ratio b/a (not on N, μ, G or ν separately: those only enter through the
//! flexibilities, which the normalisation absorbs). In these variables the linear limit is
//! Fx/(μN) = -3ξ*, Fy/(μN) = -3η* - 3φ*, and Mz/(μN a) depends on the same four numbers.
//!
//! The table covers ξ* >= 0, η* >= 0 and all φ*, using the two exact symmetries of the
//! problem: F(-ξ, -η, -φ) = -F(ξ, η, φ) and the mirror y -> -y, (ξ, η, φ) -> (ξ, -η, -φ)
//! with (Fx, Fy, Mz) -> (Fx, -Fy, -Mz). Each creepage axis is uniform in u = c/(s + |c|) up
//! to a largest normalised creepage c_max far past saturation (full sliding sets in near
//! 1), which spends the nodes where the force curve bends. Beyond c_max the whole creepage
//! vector is scaled back onto the table, keeping its direction: deep in sliding the force
//! depends on the direction of the creepage only. The ratio axis is uniform in ln(b/a)
//! over Kalker's table range [0.1, 10]; beyond it [`CreepTable::creep_forces`] runs FASTSIM
//! itself on the table's grid (exact, a few microseconds per contact).
//!
//! [`CreepTable::creep_forces`] answers from the table while every normalised creepage is
//! at most [`PARTIAL_SLIP_RANGE`] and runs FASTSIM beyond (deep sliding is rare in running
//! and is where the table is coarsest). Accuracy against FASTSIM on the same grid is
//! measured by the tests and by [`CreepTable::max_error`] and stated as
//! [`DEFAULT_TOLERANCE`].

use crate::error::{finite, poisson, positive, Result};
use crate::fastsim::{CreepForces, Grid, Problem, TractionBound};
use crate::kalker::{coefficients_for_ratio, KalkerCoefficients};
use rayon::prelude::*;
use std::sync::OnceLock;

/// Stated accuracy of [`CreepTable::creep_forces`] with the default table: max
/// |F - F_fastsim| / (μN) against FASTSIM on the table's grid, for every input (measured max
/// about 0.035, rms 0.004: see BENCHMARKS.md).
pub const DEFAULT_TOLERANCE: f64 = 0.05;
/// Largest normalised creepage the table answers in [`CreepTable::creep_forces`]: partial
/// slip and the onset of full sliding (creepages up to about 2 % at tread loads). Beyond it
/// the contact slides deeply, the force depends mostly on the creepage's direction, which
/// a multilinear table resolves coarsely, and FASTSIM itself is run instead.
pub const PARTIAL_SLIP_RANGE: f64 = 3.0;

/// Layout of a creep-force table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableSpec {
    /// FASTSIM grid used to compute each node.
    pub grid: Grid,
    /// Traction bound of the FASTSIM solutions.
    pub bound: TractionBound,
    /// Nodes along ln(b/a).
    pub n_ratio: usize,
    /// Nodes along ξ* >= 0.
    pub n_xi: usize,
    /// Nodes along η* >= 0.
    pub n_eta: usize,
    /// Nodes along φ* (both signs).
    pub n_phi: usize,
    /// Scale s of the axis map u = c/(s + |c|).
    pub scale: f64,
    /// Largest normalised creepage on each axis.
    pub max_creepage: f64,
}

impl Default for TableSpec {
    /// The default: 25 x 25 FASTSIM, parabolic bound; node counts chosen by measuring the
    /// interpolation error (see the crate tests and BENCHMARKS.md).
    fn default() -> Self {
        Self {
            grid: Grid { nx: 25, ny: 25 },
            bound: TractionBound::Parabolic,
            n_ratio: 13,
            n_xi: 25,
            n_eta: 25,
            n_phi: 41,
            scale: 0.6,
            max_creepage: 4.0,
        }
    }
}

impl TableSpec {
    /// u of the largest creepage on each axis.
    fn u_max(&self) -> f64 {
        self.max_creepage / (self.scale + self.max_creepage)
    }
}

/// A normalised FASTSIM table.
#[derive(Debug, Clone)]
pub struct CreepTable {
    spec: TableSpec,
    /// Per node: Fx/(μN), Fy/(μN), Mz/(μN a).
    data: Vec<[f64; 3]>,
}

const LN_RATIO_MIN: f64 = -std::f64::consts::LN_10;
const LN_RATIO_MAX: f64 = std::f64::consts::LN_10;

/// Position of creepage `c` on an axis of `n` nodes uniform in u = c/(s + |c|) over
/// [lo, 1] u_max (lo = 0 or -1): (cell, weight). The weight is linear in the creepage
/// itself, not in u, so that the interpolation is exact where the force is linear.
#[inline]
fn locate(c: f64, s: f64, u_max: f64, lo: f64, n: usize) -> (usize, f64) {
    let u = c / (s + c.abs());
    let span = (1.0 - lo) * u_max;
    let pos = ((u - lo * u_max) / span * (n - 1) as f64).clamp(0.0, (n - 1) as f64);
    let i = (pos as usize).min(n - 2);
    let u0 = lo * u_max + span * i as f64 / (n - 1) as f64;
    let u1 = lo * u_max + span * (i + 1) as f64 / (n - 1) as f64;
    let (c0, c1) = (creep_at(u0, s), creep_at(u1, s));
    (i, ((c - c0) / (c1 - c0)).clamp(0.0, 1.0))
}

/// Position on the ratio axis (uniform in t in [0, 1]): (cell, weight).
#[inline]
fn locate_uniform(t: f64, n: usize) -> (usize, f64) {
    let pos = (t * (n - 1) as f64).clamp(0.0, (n - 1) as f64);
    let i = (pos as usize).min(n - 2);
    (i, pos - i as f64)
}

/// Creepage at u (|u| < 1) on the axis map.
fn creep_at(u: f64, s: f64) -> f64 {
    s * u / (1.0 - u.abs())
}

impl CreepTable {
    /// Compute the table (in parallel).
    pub fn build(spec: TableSpec) -> Result<Self> {
        let grid = Grid::new(spec.grid.nx, spec.grid.ny)?;
        positive("scale", spec.scale)?;
        positive("max_creepage", spec.max_creepage)?;
        for (name, n) in [
            ("n_ratio", spec.n_ratio),
            ("n_xi", spec.n_xi),
            ("n_eta", spec.n_eta),
            ("n_phi", spec.n_phi),
        ] {
            if !(2..=1000).contains(&n) {
                return Err(crate::ContactError::InvalidArgument {
                    name,
                    value: n as f64,
                    reason: "table axis needs 2..=1000 nodes",
                });
            }
        }
        let total = spec.n_ratio * spec.n_xi * spec.n_eta * spec.n_phi;
        let u_max = spec.u_max();
        let mut data = vec![[0.0; 3]; total];
        data.par_iter_mut().enumerate().for_each(|(k, out)| {
            let ip = k % spec.n_phi;
            let ie = (k / spec.n_phi) % spec.n_eta;
            let ix = (k / (spec.n_phi * spec.n_eta)) % spec.n_xi;
            let ir = k / (spec.n_phi * spec.n_eta * spec.n_xi);
            let lr = LN_RATIO_MIN
                + (LN_RATIO_MAX - LN_RATIO_MIN) * ir as f64 / (spec.n_ratio - 1) as f64;
            let xs = creep_at(u_max * ix as f64 / (spec.n_xi - 1) as f64, spec.scale);
            let es = creep_at(u_max * ie as f64 / (spec.n_eta - 1) as f64, spec.scale);
            let ps = creep_at(
                u_max * (-1.0 + 2.0 * ip as f64 / (spec.n_phi - 1) as f64),
                spec.scale,
            );
            let f = normalised_fastsim(lr.exp(), [xs, es, ps], spec.bound, grid);
            let base = spin_free(xs, es, spec.bound);
            *out = [f[0] - base[0], f[1] - base[1], f[2]];
        });
        Ok(Self { spec, data })
    }

    /// The default table, built once per process on first use.
    pub fn global() -> &'static CreepTable {
        static TABLE: OnceLock<CreepTable> = OnceLock::new();
        TABLE.get_or_init(|| {
            // The default spec is valid by construction.
            match Self::build(TableSpec::default()) {
                Ok(t) => t,
                Err(_) => unreachable!("default creep table spec is valid"),
            }
        })
    }

    /// The table's layout.
    pub fn spec(&self) -> &TableSpec {
        &self.spec
    }

    /// Normalised forces [Fx/(μN), Fy/(μN), Mz/(μN a)] at normalised creepages and b/a.
    #[inline]
    pub fn normalised(&self, creep: [f64; 3], b_over_a: f64) -> [f64; 3] {
        let [mut xs, mut es, mut ps] = creep;
        let mut sign_all = 1.0;
        if xs < 0.0 {
            xs = -xs;
            es = -es;
            ps = -ps;
            sign_all = -1.0;
        }
        let mut sign_y = 1.0;
        if es < 0.0 {
            es = -es;
            ps = -ps;
            sign_y = -1.0;
        }
        let s = &self.spec;
        // Deep in sliding only the direction matters: scale back onto the table.
        let largest = xs.max(es).max(ps.abs());
        if largest > s.max_creepage {
            let k = s.max_creepage / largest;
            xs *= k;
            es *= k;
            ps *= k;
        }
        let u_max = s.u_max();
        let lr = b_over_a.ln().clamp(LN_RATIO_MIN, LN_RATIO_MAX);
        let (ir, wr) = locate_uniform(
            (lr - LN_RATIO_MIN) / (LN_RATIO_MAX - LN_RATIO_MIN),
            s.n_ratio,
        );
        let (ix, wx) = locate(xs, s.scale, u_max, 0.0, s.n_xi);
        let (ie, we) = locate(es, s.scale, u_max, 0.0, s.n_eta);
        let (ip, wp) = locate(ps, s.scale, u_max, -1.0, s.n_phi);
        let mut acc = [0.0; 3];
        for dr in 0..2 {
            let fr = if dr == 0 { 1.0 - wr } else { wr };
            for dx in 0..2 {
                let fx = fr * if dx == 0 { 1.0 - wx } else { wx };
                for de in 0..2 {
                    let fe = fx * if de == 0 { 1.0 - we } else { we };
                    let base = (((ir + dr) * s.n_xi + ix + dx) * s.n_eta + ie + de) * s.n_phi + ip;
                    let (v0, v1) = (&self.data[base], &self.data[base + 1]);
                    let (w0, w1) = (fe * (1.0 - wp), fe * wp);
                    for c in 0..3 {
                        acc[c] += w0 * v0[c] + w1 * v1[c];
                    }
                }
            }
        }
        let base = spin_free(xs, es, s.bound);
        [
            sign_all * (base[0] + acc[0]),
            sign_all * sign_y * (base[1] + acc[1]),
            sign_all * sign_y * acc[2],
        ]
    }

    /// Creep forces for one contact (physical units), as FASTSIM would give them.
    #[allow(clippy::too_many_arguments)]
    pub fn creep_forces(
        &self,
        a: f64,
        b: f64,
        normal_force: f64,
        creep: [f64; 3],
        mu: f64,
        shear_modulus: f64,
        poisson_ratio: f64,
    ) -> Result<CreepForces> {
        positive("a", a)?;
        positive("b", b)?;
        poisson("poisson", poisson_ratio)?;
        let c = coefficients_for_ratio(a / b, poisson_ratio);
        self.creep_forces_with(a, b, normal_force, creep, mu, shear_modulus, &c)
    }

    /// [`Self::creep_forces`] with Kalker's coefficients given (the time loop tabulates
    /// them per contact-table entry: they depend on b/a and ν only).
    #[allow(clippy::too_many_arguments)]
    pub fn creep_forces_with(
        &self,
        a: f64,
        b: f64,
        normal_force: f64,
        creep: [f64; 3],
        mu: f64,
        shear_modulus: f64,
        c: &KalkerCoefficients,
    ) -> Result<CreepForces> {
        positive("a", a)?;
        positive("b", b)?;
        positive("normal_force", normal_force)?;
        positive("friction", mu)?;
        positive("shear_modulus", shear_modulus)?;
        for (name, v) in [("xi", creep[0]), ("eta", creep[1]), ("phi", creep[2])] {
            finite(name, v)?;
        }
        let mun = mu * normal_force;
        let k = shear_modulus * a * b / (3.0 * mun);
        let n = [
            k * c.c11 * creep[0],
            k * c.c22 * creep[1],
            k * (a * b).sqrt() * c.c23 * creep[2],
        ];
        // (creepages are validated finite above, so the comparison is total)
        let deep = n.iter().any(|v| v.abs() > PARTIAL_SLIP_RANGE);
        let ln_ratio = (b / a).ln();
        if deep || !(LN_RATIO_MIN..=LN_RATIO_MAX).contains(&ln_ratio) {
            // Deep sliding, or beyond the table's ratio range: FASTSIM itself, on the
            // table's grid.
            let p = Problem::from_coefficients(
                a,
                b,
                normal_force,
                creep,
                mu,
                shear_modulus,
                [c.c11, c.c22, c.c23],
                self.spec.bound,
            );
            return p.sweep(self.spec.grid, |_, _| {}).checked();
        }
        let f = self.normalised(n, b / a);
        CreepForces {
            fx: mun * f[0],
            fy: mun * f[1],
            mz: mun * a * f[2],
        }
        .checked()
    }

    /// Largest |F_table - F_fastsim| / (μN) over a set of normalised creepages and ratios.
    pub fn max_error(&self, samples: &[([f64; 3], f64)]) -> f64 {
        let grid = self.spec.grid;
        samples
            .par_iter()
            .map(|&(creep, ratio)| {
                let t = self.normalised(creep, ratio);
                let r = normalised_fastsim(ratio, creep, self.spec.bound, grid);
                (t[0] - r[0]).hypot(t[1] - r[1])
            })
            .reduce(|| 0.0, f64::max)
    }
}

/// The closed-form strip solution without spin, F/(μN) for normalised (ξ*, η*).
///
/// With each creepage normalised by its own Kalker coefficient, FASTSIM without spin is
/// isotropic: the traction keeps the creepage's direction along every strip and the slip
/// zone starts at the same relative position in every strip, so that (parabolic bound)
/// |F|/(μN) = 1 - (1 - κ)³ for κ = |(ξ*, η*)| <= 1 and 1 beyond. The table stores only
/// FASTSIM's departure from this (spin coupling and discretisation), which is small and
/// smooth where the bulk of the force is. The elliptic bound has no such closed form here;
/// its table stores the whole force.
fn spin_free(xs: f64, es: f64, bound: TractionBound) -> [f64; 2] {
    // The table's domain (normalised creepages up to PARTIAL_SLIP_RANGE) is far from
    // overflow: no need for the slower overflow-safe hypot in the time loop.
    let k = (xs * xs + es * es).sqrt();
    if bound != TractionBound::Parabolic || k == 0.0 {
        return [0.0, 0.0];
    }
    // (1 - (1 - k)^3) / k, written without its cancellation at small k.
    let f = if k < 1.0 {
        3.0 - 3.0 * k + k * k
    } else {
        1.0 / k
    };
    [-xs * f, -es * f]
}

/// FASTSIM in normalised variables (a = 1, b = b/a, μN = 1).
pub fn normalised_fastsim(
    b_over_a: f64,
    creep: [f64; 3],
    bound: TractionBound,
    grid: Grid,
) -> [f64; 3] {
    let (a, b) = (1.0, b_over_a);
    // With unit Kalker coefficients and G = 1, the creepages that give the requested
    // normalised values; the flexibilities then cancel the coefficients exactly.
    let k = a * b / 3.0;
    let creep = [creep[0] / k, creep[1] / k, creep[2] / (k * (a * b).sqrt())];
    let p = Problem::from_coefficients(a, b, 1.0, creep, 1.0, 1.0, [1.0; 3], bound);
    let f = p.sweep(grid, |_, _| {});
    [f.fx, f.fy, f.mz]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fastsim::{fastsim, FastsimInput};

    #[test]
    fn linear_limit_and_symmetry() {
        let t = CreepTable::global();
        // Small creepage: linear between the origin and the first node, within 2 % of the
        // force (a few 1e-6 μN in absolute terms).
        let f = t.normalised([1e-4, 0.0, 0.0], 1.0);
        let r = normalised_fastsim(1.0, [1e-4, 0.0, 0.0], t.spec().bound, t.spec().grid);
        assert!((f[0] - r[0]).abs() < 0.02 * r[0].abs(), "{f:?} {r:?}");
        let p = t.normalised([0.02, 0.05, -0.3], 0.6);
        let m = t.normalised([-0.02, -0.05, 0.3], 0.6);
        for c in 0..3 {
            assert!((p[c] + m[c]).abs() < 1e-15);
        }
        let r = t.normalised([0.02, -0.05, 0.3], 0.6);
        assert_eq!(r[0], p[0]);
        assert_eq!(r[1], -p[1]);
    }

    #[test]
    fn agrees_with_fastsim_in_physical_units() {
        let t = CreepTable::global();
        let mut worst: f64 = 0.0;
        for &(a, b) in &[(6e-3, 4e-3), (3e-3, 8e-3), (7e-3, 2e-3)] {
            for &xi in &[-3e-3, -5e-4, 0.0, 2e-4, 1e-3, 8e-3] {
                for &eta in &[-2e-3, 0.0, 3e-4, 4e-3] {
                    for &phi in &[-1.0, -0.1, 0.0, 0.3, 2.0] {
                        let inp = FastsimInput {
                            a,
                            b,
                            normal_force: 7e4,
                            xi,
                            eta,
                            phi,
                            mu: 0.35,
                            shear_modulus: 8.1e10,
                            poisson: 0.28,
                            bound: TractionBound::Parabolic,
                        };
                        let r = fastsim(&inp, t.spec().grid).unwrap();
                        let f = t
                            .creep_forces(a, b, 7e4, [xi, eta, phi], 0.35, 8.1e10, 0.28)
                            .unwrap();
                        let e = (f.fx - r.fx).hypot(f.fy - r.fy) / (0.35 * 7e4);
                        worst = worst.max(e);
                    }
                }
            }
        }
        assert!(worst < DEFAULT_TOLERANCE, "worst {worst}");
    }
}
