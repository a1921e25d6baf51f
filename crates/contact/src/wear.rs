//! Wheel wear: the wear in one contact patch from its creep forces and slip field, and its
//! accumulation on the wheel profile over many recorded contact samples.
//!
//! # The model (Wang et al., "Wheel wear analysis of motor and unpowered car of a
//! high-speed train", Eqs. 1, 2 and 4; Jendel, Wear 253 (2002) 89)
//!
//! - Archard (Eq. 1): V_w = K N D / H, with the dimensionless wear coefficient K from
//!   Jendel's wear map ([`JendelMap`]). Locally (Eq. 2) the depth removed from the
//!   material crossing a length dx of the patch is
//!   `dz = K(p, |v_s|) p |v_s| dx / (H V) = K p |s| dx / H`, with `|v_s| = V |s|` the slip
//!   velocity (m/s), `s` the dimensionless slip, `V` the rolling speed and
//!   `p = 3N/(2πab) sqrt(1 - x²/a² - y²/b²)` the Hertz pressure. Summing `dz` along a strip
//!   gives the depth removed from the tread by one passage through the patch, at the
//!   strip's lateral position `y_j`. Where the surfaces slip the traction is `μ p`, so
//!   `p |s| dx` is the frictional work over μ: the wear is K times the frictional work done
//!   in each region of the map, over μ H.
//! - Which slip ([`SlipModel`]): by default each strip's frictional work from FASTSIM's
//!   creep forces, done at the slip velocities of the strip's exact 2-D solution
//!   ([`SlipModel::Carter`], [`carter_strip`]); checked against Kalker's exact theory
//!   (VALIDATION.md). FASTSIM's own slip field, read three ways, stays for comparison.
//! - USFD T-gamma ([`WearLaw::TGamma`], Lewis & Dwyer-Joyce 2004, Braghin et al. 2006):
//!   the wear rate of the whole patch from its frictional power per unit area, distributed
//!   over the strips by their frictional work (see [`usfd_wear_rate`]).
//! - Contact patch energy (Eq. 4): `E = |Fx ξ| + |Fy η| + |Mz φ|`, N.
//!
//! # Units
//! SI throughout (m, N, Pa, m/s, s); depths are in m per passage, volumes in m³. The one
//! exception is the USFD function, tabulated in µg/(m mm²) against N/mm²: the conversions
//! are spelled out where it is used.
//!
//! # Discretisation of the models on FASTSIM's slip field
//! FASTSIM's grid ([`Grid`]): `ny` strips of width `dy = 2b/ny`, each with `nx` nodes at
//! spacing `2 a_j / nx`, `a_j = a sqrt(1 - y_j²/b²)`. Each node carries the slip
//! displacement of the interval before it (exact in FASTSIM); Eq. 2 is applied to that
//! displacement with the Hertz pressure averaged over the part of the interval that slides
//! (with a closed-form correction where the traction follows a steep bound; see
//! `Quadrature`), and FASTSIM's recursion is continued from the last node to the trailing
//! edge, where the remaining traction is released by slip. Sampling the pressure at the
//! cell centres instead (the literal reading of Eq. 2 on the grid) converges slowly in
//! partial slip: the slip zone hugs the trailing edge, where the pressure falls like a
//! square root, and ξ = 1e-3 on the typical tread contact came out 26 % low on 20 x 20 and
//! 11 % on 40 x 40; this scheme is within 0.5 % on both (constant K). The pressure is
//! normalised so that it integrates to exactly `N` on the grid, as FASTSIM does with its
//! traction bound: Archard's Eq. 1 holds to round-off for uniform sliding on every grid.
//! Where the slip velocity crosses the map's 0.2 and 0.7 m/s boundaries inside an
//! interval, the interval's work is split at the crossing (linear in the interval).

use crate::error::{at_index, finite, poisson, positive, ContactError, Result};
use crate::fastsim::{CreepForces, FastsimInput, Grid, Problem, TractionBound};
use rayon::prelude::*;
use std::f64::consts::PI;

/// Pascals per Brinell hardness number: HB is a load in kgf per mm² of indentation, and
/// 1 kgf/mm² = 9.80665 N / 1e-6 m² = 9.80665e6 Pa.
pub const PA_PER_BRINELL: f64 = 9.80665e6;

/// Default hardness of the wheel tread, Pa: 300 HB x 9.80665e6 Pa/HB = 2.94 GPa.
///
/// Assumption (the paper does not give H): wheel steels of the ER8/ER9 class (EN 13262)
/// carry 245 to 300 HB at the tread; 300 HB is taken for a high-speed wheel. The Brinell
/// number in kgf/mm² is used as the indentation hardness in Archard's law, the usual
/// convention (H ≈ 3 x yield stress would give about half of it for ER8). Jendel's
/// threshold `p > 0.8 H` uses the same H.
pub const WHEEL_HARDNESS: f64 = 300.0 * PA_PER_BRINELL;

/// Density of wheel steel, kg/m³: the handbook value of carbon steel (assumption; it turns
/// the USFD function's mass into volume).
pub const STEEL_DENSITY: f64 = 7850.0;

/// Largest number of points of a profile grid ([`ProfileGrid`]).
pub const MAX_PROFILE_GRID: usize = 1_000_000;

/// Samples per task of [`wear_accumulate`]; fixed, so that the result does not depend on
/// the number of threads.
const CHUNK: usize = 512;

/// Sub-intervals of the tail of each strip, from its last node to the trailing edge.
const TAIL_STEPS: usize = 8;

/// Jendel's wear map (Jendel, Wear 253 (2002) 89; the paper's Fig. 2): the dimensionless Archard wear
/// coefficient in four regions of the plane of contact pressure p and slip velocity |v_s|.
///
/// | region | condition |
/// |---|---|
/// | K1 | p > `pressure_ratio` H (any slip velocity) |
/// | K2 | p <= `pressure_ratio` H, \|v_s\| < `v1` |
/// | K3 | p <= `pressure_ratio` H, `v1` <= \|v_s\| <= `v2` |
/// | K4 | p <= `pressure_ratio` H, \|v_s\| > `v2` |
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JendelMap {
    /// K1..K4, dimensionless.
    pub k: [f64; 4],
    /// Pressure threshold of region K1 as a fraction of the hardness (paper: 0.8).
    pub pressure_ratio: f64,
    /// Slip velocity from which region K3 applies, m/s (paper: 0.2).
    pub v1: f64,
    /// Slip velocity beyond which region K4 applies, m/s (paper: 0.7).
    pub v2: f64,
}

impl JendelMap {
    /// The paper's map: each region's median, K = 350, 5.5, 35, 5.5 x 1e-4 (Wang et al.,
    /// the table of Jendel's map beside their Fig. 2), boundaries 0.8 H, 0.2 and 0.7 m/s.
    pub const fn paper() -> Self {
        Self::with_k([350e-4, 5.5e-4, 35e-4, 5.5e-4])
    }

    /// Lower end of each region's range in the paper: 300, 1, 30, 1 x 1e-4.
    pub const fn lower() -> Self {
        Self::with_k([300e-4, 1e-4, 30e-4, 1e-4])
    }

    /// Upper end of each region's range in the paper: 400, 10, 40, 10 x 1e-4.
    pub const fn upper() -> Self {
        Self::with_k([400e-4, 10e-4, 40e-4, 10e-4])
    }

    /// One coefficient `k` in all four regions (plain Archard), the paper's boundaries.
    pub const fn constant(k: f64) -> Self {
        Self::with_k([k; 4])
    }

    /// The paper's region boundaries with the coefficients `k` (K1..K4).
    pub const fn with_k(k: [f64; 4]) -> Self {
        Self {
            k,
            pressure_ratio: 0.8,
            v1: 0.2,
            v2: 0.7,
        }
    }

    /// Region (0 for K1 .. 3 for K4) of pressure `pressure` (Pa) and slip velocity
    /// `slip_velocity` (m/s, its magnitude is used) for the hardness `hardness` (Pa).
    #[inline]
    pub fn region(&self, pressure: f64, slip_velocity: f64, hardness: f64) -> usize {
        let v = slip_velocity.abs();
        if pressure > self.pressure_ratio * hardness {
            0
        } else {
            // 1 below v1, 2 from v1 to v2, 3 above v2 (branch-free).
            1 + usize::from(v >= self.v1) + usize::from(v > self.v2)
        }
    }

    /// The wear coefficient K (dimensionless) at pressure `pressure` (Pa) and slip
    /// velocity `slip_velocity` (m/s) for the hardness `hardness` (Pa).
    #[inline]
    pub fn coefficient(&self, pressure: f64, slip_velocity: f64, hardness: f64) -> f64 {
        self.k[self.region(pressure, slip_velocity, hardness)]
    }

    /// Check the map: finite coefficients >= 0, a positive finite pressure ratio and
    /// finite velocity boundaries with 0 <= v1 <= v2.
    pub fn validate(&self) -> Result<()> {
        const NAMES: [&str; 4] = ["k1", "k2", "k3", "k4"];
        for (name, &k) in NAMES.iter().zip(&self.k) {
            if !(k.is_finite() && k >= 0.0) {
                return Err(ContactError::InvalidArgument {
                    name,
                    value: k,
                    reason: "wear coefficients must be finite and >= 0",
                });
            }
        }
        positive("pressure_ratio", self.pressure_ratio)?;
        if !(self.v1.is_finite() && self.v1 >= 0.0) {
            return Err(ContactError::InvalidArgument {
                name: "v1",
                value: self.v1,
                reason: "must be finite and >= 0",
            });
        }
        if !(self.v2.is_finite() && self.v2 >= self.v1) {
            return Err(ContactError::InvalidArgument {
                name: "v2",
                value: self.v2,
                reason: "must be finite and >= v1",
            });
        }
        Ok(())
    }
}

impl Default for JendelMap {
    fn default() -> Self {
        Self::paper()
    }
}

/// The wear law of a contact patch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WearLaw {
    /// Archard's law with the coefficient from a wear map, cell by cell (paper Eq. 1, 2).
    Archard(JendelMap),
    /// The USFD T-gamma function ([`usfd_wear_rate`]) of the whole patch, distributed
    /// over the strips in proportion to their frictional work; density [`STEEL_DENSITY`].
    TGamma,
}

impl Default for WearLaw {
    fn default() -> Self {
        Self::Archard(JendelMap::paper())
    }
}

/// The USFD wear function: wear rate in µg per metre rolled per mm² of contact area
/// against the frictional power per unit area `T γ / A` in N/mm².
///
/// `5.3 x` below 10.4; 55.0 from 10.4 to 77.2; `61.9 x - 4778.7` above 77.2 (Lewis &
/// Dwyer-Joyce 2004; Braghin et al. 2006). The published
/// function is discontinuous at 77.2 (55.0 below, 0.0 just above, since
/// 61.9 x 77.2 - 4778.7 = 0); that is kept. Negative input is treated by its magnitude.
#[inline]
pub fn usfd_wear_rate(t_gamma_per_area: f64) -> f64 {
    let x = t_gamma_per_area.abs();
    if x < 10.4 {
        5.3 * x
    } else if x <= 77.2 {
        55.0
    } else {
        61.9 * x - 4778.7
    }
}

/// The contact patch energy of paper Eq. 4, `|Fx ξ| + |Fy η| + |Mz φ|` (N).
///
/// The paper writes `E = Tx γx + Ty γy + Mz γspin`. With Kalker's convention the creep
/// forces oppose the creepages, so the products are negative (dissipation); the magnitude
/// of each term is reported, so that E >= 0 whatever the sign convention of the input.
#[inline]
pub fn patch_energy(forces: &CreepForces, xi: f64, eta: f64, phi: f64) -> f64 {
    (forces.fx * xi).abs() + (forces.fy * eta).abs() + (forces.mz * phi).abs()
}

/// Model settings shared by all samples: wear law, hardness and FASTSIM's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WearSettings {
    /// The wear law.
    pub law: WearLaw,
    /// Hardness of the wheel, Pa (Archard's H and the K1 threshold of the map).
    pub hardness: f64,
    /// Coefficient of friction.
    pub mu: f64,
    /// Combined shear modulus, Pa.
    pub shear_modulus: f64,
    /// Combined Poisson's ratio.
    pub poisson: f64,
    /// FASTSIM's traction bound (the wear always uses the Hertz pressure).
    pub bound: TractionBound,
    /// FASTSIM's grid.
    pub grid: Grid,
    /// How the slip is read (region of the map and sliding distance).
    pub slip_model: SlipModel,
}

/// How the wear model reads the slip of the patch: the slip velocity that selects the
/// region of Jendel's map and the sliding distance Archard's law takes.
///
/// Checked against Kalker's exact theory (CONTACT, fine grid; VALIDATION.md): only
/// [`SlipModel::Carter`] follows it over the creepages of a running car; the others are
/// kept as labelled alternatives.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SlipModel {
    /// Each strip's slip from the exact 2-D (Carter) solution of the strip, its frictional
    /// work from the 3-D creep forces (see [`carter_strip`]): the slip velocities of the
    /// exact theory, which near the trailing edge are many times the rigid slip and grow
    /// as the square root of the creepage, without FASTSIM's release slip.
    #[default]
    Carter,
    /// FASTSIM's slip for the sliding distance, the rigid slip velocity
    /// `V |(xi - phi y, eta + phi x)|` at the cell (the surfaces' relative velocity) for
    /// the region.
    Rigid,
    /// FASTSIM's local slip velocity `V |s|` for both. FASTSIM's slip in the slip zone
    /// includes the release of the elastic displacement as the traction follows its
    /// falling bound, `L dg/dx`, about `16 mu p0 / (3 C11 G)` (5e-3 at tread loads) near
    /// the trailing edge whatever the creepage: at 300 km/h about 0.4 m/s, in the map's
    /// K3 region even at creepages of 1e-4.
    Local,
    /// The rigid slip for both, over the cells FASTSIM finds sliding (`|w| dx` instead of
    /// FASTSIM's `|s| dx`): without the release slip, which at small creepage dominates
    /// FASTSIM's sliding distance.
    RigidSliding,
}

/// Exponent of the lateral scaling `(a_j / a)^n` of each strip's 2-D slip in
/// [`SlipModel::Carter`]. FITTED: the 2-D solution of a strip puts its largest slip,
/// at the trailing edge, at `2 sqrt(xi xi_sat,j)`, which falls across the patch as
/// `(a_j / a)^(1/2)`; in Kalker's exact 3-D solution it falls as `a_j / a` (CONTACT,
/// a/b = 1.5, xi = 3.7e-4, 40 strips: 0.292 m/s on the centre line, 0.147 m/s at
/// y = 0.83 b, 0.065 m/s at 0.98 b), the short strips near the lateral edges being held
/// by their longer neighbours. The exponent 1/2 makes the one follow the other; it was
/// read off that one lateral distribution of the largest slip, not off any wear figure.
pub const CARTER_LATERAL_EXPONENT: f64 = 0.5;

impl WearSettings {
    /// Check every scalar (the grid is re-validated).
    pub fn validate(&self) -> Result<()> {
        positive("hardness", self.hardness)?;
        positive("friction", self.mu)?;
        positive("shear_modulus", self.shear_modulus)?;
        poisson("poisson", self.poisson)?;
        Grid::new(self.grid.nx, self.grid.ny)?;
        if let WearLaw::Archard(map) = &self.law {
            map.validate()?;
        }
        Ok(())
    }
}

/// One contact sample: Hertz ellipse, normal force, creepages and rolling speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PatchSample {
    /// Semi-axis along the rolling direction, m.
    pub a: f64,
    /// Lateral semi-axis, m.
    pub b: f64,
    /// Normal force, N.
    pub normal_force: f64,
    /// Longitudinal creepage.
    pub xi: f64,
    /// Lateral creepage.
    pub eta: f64,
    /// Spin creepage, rad/m.
    pub phi: f64,
    /// Rolling speed V, m/s (turns FASTSIM's slip into slip velocity for the wear map).
    pub speed: f64,
}

/// The wear of one contact patch.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PatchWear {
    /// Lateral position of each strip centre in the contact frame, m (from -b to +b).
    pub y: Vec<f64>,
    /// Width of every strip, m (`2b / ny`).
    pub dy: f64,
    /// Depth removed from the tread by one passage through the patch, per strip, m.
    pub depth: Vec<f64>,
    /// Wear volume per metre rolled, m³/m: `Σ_j depth_j dy`.
    pub volume_rate: f64,
    /// Wear volume of one passage, m³: the volume removed while the wheel rolls the patch
    /// length 2a, `2a · volume_rate` (for uniform sliding this is Archard's K N D / H with
    /// D = |slip| 2a the sliding distance of a point crossing the patch).
    pub volume: f64,
    /// Contact patch energy (paper Eq. 4, magnitudes), N.
    pub energy: f64,
    /// FASTSIM's creep forces on the wheel.
    pub forces: CreepForces,
}

/// Totals of one patch computed into caller-owned strip buffers.
#[derive(Debug, Clone, Copy)]
struct PatchTotals {
    forces: CreepForces,
    energy: f64,
    volume_rate: f64,
}

/// The FASTSIM problem of a sample (validating it).
fn problem(s: &PatchSample, set: &WearSettings) -> Result<Problem> {
    positive("speed", s.speed)?;
    Problem::new(&FastsimInput {
        a: s.a,
        b: s.b,
        normal_force: s.normal_force,
        xi: s.xi,
        eta: s.eta,
        phi: s.phi,
        mu: set.mu,
        shear_modulus: set.shear_modulus,
        poisson: set.poisson,
        bound: set.bound,
    })
}

/// `∫_0^u sqrt(1 - t²) dt`, the antiderivative of the Hertz pressure shape along x.
#[inline]
fn shape_integral(u: f64) -> f64 {
    let u = u.clamp(-1.0, 1.0);
    0.5 * (u * (1.0 - u * u).max(0.0).sqrt() + u.asin())
}

/// Mean of `sqrt(1 - u²)` over `[lo, hi]` inside the patch, by 3-point Gauss-Legendre
/// (relative error below 1e-4 on any interval between two nodes: they stay at least half
/// a cell clear of the edges, where the square root is singular).
#[inline]
fn shape_mean(lo: f64, hi: f64) -> f64 {
    let f = |u: f64| (1.0 - u * u).max(0.0).sqrt();
    let (m, d) = (0.5 * (lo + hi), 0.5 * (hi - lo) * 0.774_596_669_241_483_4);
    (5.0 * f(m - d) + 8.0 * f(m) + 5.0 * f(m + d)) / 18.0
}

/// Shape G(u) of FASTSIM's traction bound along a strip: `1 - u²` or `sqrt(1 - u²)`.
#[inline]
fn bound_shape(bound: TractionBound, u: f64) -> f64 {
    let q = (1.0 - u * u).max(0.0);
    match bound {
        TractionBound::Parabolic => q,
        TractionBound::Elliptic => q.sqrt(),
    }
}

/// `∫_lo^hi sqrt(1 - u²) G'(u) du`, the pressure shape weighted by the bound's slope
/// (closed forms: `-2u sqrt(1 - u²)` and `-u` integrate exactly).
#[inline]
fn pressure_bound_slope(bound: TractionBound, lo: f64, hi: f64) -> f64 {
    match bound {
        TractionBound::Parabolic => {
            let c = |u: f64| {
                let q = (1.0 - u * u).max(0.0);
                q * q.sqrt()
            };
            2.0 / 3.0 * (c(hi) - c(lo))
        }
        TractionBound::Elliptic => 0.5 * (lo * lo - hi * hi),
    }
}

/// The bound correction of the wear of an interval `[lo, hi]` that slides throughout
/// (its traction following the bound): `mean (G(lo) - G(hi)) + ∫ sqrt(1 - u²) G' du`.
///
/// Where the traction follows the bound g = g_j G, the slip rate along the flow is
/// `L (r - dg/dζ)`: the rigid part `L r` is uniform over the interval, but the release
/// of the bound is not (it concentrates where G is steep). The exact wear of the
/// interval is `P_j (mean |Δs| + L g_j c)` with this `c`; it matters where the bound is
/// steep near the trailing edge, above all for the elliptic bound.
#[inline]
fn bound_correction(bound: TractionBound, lo: f64, hi: f64, mean: f64) -> f64 {
    mean * (bound_shape(bound, lo) - bound_shape(bound, hi)) + pressure_bound_slope(bound, lo, hi)
}

/// Quadrature of the Hertz pressure along the strips for one FASTSIM grid, shared by all
/// samples (read-only).
///
/// FASTSIM's node i of a strip (`u_i = 1 - (2i + 1)/nx` in units of the strip's
/// half-length a_j) carries the slip accumulated over the interval `(u_i, u_{i-1}]`
/// (`u_{-1} = 1`, the leading edge): FASTSIM's slip times the interval length,
/// `s_i (u_{i-1} - u_i) a_j = L (p_i - t_i)`, is exactly the slip displacement of that
/// interval. The pressure that displacement works against is the Hertz pressure averaged
/// over the interval, `mean[i]` (exact, from the antiderivative), with the correction
/// `corr[i]` for the non-uniform slip of a traction following the bound. Sampling the
/// pressure at the node instead puts the slip half a cell too far towards the trailing
/// edge, where in partial slip the slip zone lies and the pressure falls like a square
/// root: the wear then converges slowly (26 % low on 20 x 20 at ξ = 1e-3, 11 % on
/// 40 x 40). The interval from the last node to the trailing edge (`[-1, u_{nx-1}]`) is
/// the "tail", where the remaining traction is released by slip as the material leaves
/// the patch; FASTSIM's recursion is continued there on [`TAIL_STEPS`] sub-intervals.
#[derive(Debug, Clone)]
struct Quadrature {
    nx: usize,
    ny: usize,
    bound: TractionBound,
    /// Node positions u_i.
    u: Vec<f64>,
    /// Interval lengths `u_{i-1} - u_i` (in units of a_j).
    du: Vec<f64>,
    /// Mean of `sqrt(1 - u²)` over each interval.
    mean: Vec<f64>,
    /// Bound correction of each interval ([`bound_correction`]).
    corr: Vec<f64>,
    /// Sub-nodes of the tail (the last is the trailing edge, u = -1).
    tail_u: [f64; TAIL_STEPS],
    /// Lengths of the tail's sub-intervals (units of a_j).
    tail_du: [f64; TAIL_STEPS],
    /// Mean of `sqrt(1 - u²)` over each sub-interval of the tail.
    tail_mean: [f64; TAIL_STEPS],
    /// Bound correction of each sub-interval of the tail.
    tail_corr: [f64; TAIL_STEPS],
    /// Bound shape G at the tail's sub-nodes (0 at the edge).
    tail_bound: [f64; TAIL_STEPS],
    /// Strip centres `v_j = y_j / b`.
    v: Vec<f64>,
    /// `sqrt(1 - v_j²)` per strip (a_j / a).
    sqrt_qy: Vec<f64>,
    /// The Carter strips' slip factor `(a_j / a)^CARTER_LATERAL_EXPONENT` per strip (a
    /// power per strip and patch otherwise).
    lateral_scale: Vec<f64>,
    /// Shape of FASTSIM's bound across the strips: `1 - v²` or `sqrt(1 - v²)`.
    bound_strip: Vec<f64>,
    /// `Σ_j (1 - v_j²)`.
    qy_sum: f64,
    /// Shape sums of FASTSIM's traction bound (its normalisation).
    bound_x: f64,
    bound_y: f64,
}

impl Quadrature {
    fn new(grid: Grid, bound: TractionBound) -> Self {
        let (nx, ny) = (grid.nx, grid.ny);
        let u: Vec<f64> = (0..nx)
            .map(|i| 1.0 - (2 * i + 1) as f64 / nx as f64)
            .collect();
        let mean_of = |lo: f64, hi: f64| (shape_integral(hi) - shape_integral(lo)) / (hi - lo);
        let (mut du, mut mean, mut corr) = (Vec::new(), Vec::new(), Vec::new());
        let mut prev = 1.0;
        for &ui in &u {
            let m = mean_of(ui, prev);
            du.push(prev - ui);
            mean.push(m);
            corr.push(bound_correction(bound, ui, prev, m));
            prev = ui;
        }
        let mut tail_u = [0.0; TAIL_STEPS];
        let mut tail_du = [0.0; TAIL_STEPS];
        let mut tail_mean = [0.0; TAIL_STEPS];
        let mut tail_corr = [0.0; TAIL_STEPS];
        let mut tail_bound = [0.0; TAIL_STEPS];
        // Graded towards the edge (distance ∝ (1 - m/M)²): the elliptic bound falls like
        // a square root there, and its slip zone at small creepage is far shorter than a
        // cell.
        let h = prev + 1.0;
        for m in 0..TAIL_STEPS {
            let r = 1.0 - (m + 1) as f64 / TAIL_STEPS as f64;
            let u = if m + 1 == TAIL_STEPS {
                -1.0
            } else {
                -1.0 + h * r * r
            };
            let up = if m == 0 { prev } else { tail_u[m - 1] };
            tail_u[m] = u;
            tail_du[m] = up - u;
            tail_mean[m] = mean_of(u, up);
            tail_corr[m] = bound_correction(bound, u, up, tail_mean[m]);
            tail_bound[m] = bound_shape(bound, u);
        }
        let v: Vec<f64> = (0..ny)
            .map(|j| -1.0 + (2 * j + 1) as f64 / ny as f64)
            .collect();
        let qy: Vec<f64> = v.iter().map(|v| 1.0 - v * v).collect();
        let qy_sum = qy.iter().sum();
        let sqrt_qy: Vec<f64> = qy.iter().map(|q| q.sqrt()).collect();
        let lateral_scale = sqrt_qy
            .iter()
            .map(|q| q.powf(CARTER_LATERAL_EXPONENT))
            .collect();
        let bound_node: Vec<f64> = u.iter().map(|&u| bound_shape(bound, u)).collect();
        let bound_strip = match bound {
            TractionBound::Parabolic => qy.clone(),
            TractionBound::Elliptic => sqrt_qy.clone(),
        };
        // FASTSIM's normalisation of its bound (fastsim.rs, `bound_peak`).
        let bound_x = bound_node.iter().sum();
        let bound_y = sqrt_qy.iter().zip(&bound_strip).map(|(q, b)| q * b).sum();
        Self {
            nx,
            ny,
            bound,
            u,
            du,
            mean,
            corr,
            tail_u,
            tail_du,
            tail_mean,
            tail_corr,
            tail_bound,
            v,
            sqrt_qy,
            lateral_scale,
            bound_strip,
            qy_sum,
            bound_x,
            bound_y,
        }
    }

    /// Mean pressure shape and bound correction of the sliding part of an interval
    /// `[lo, lo + du]` whose upstream end was in stick, the sliding fraction `sliding` of
    /// it from the downstream end (see [`onset_fraction`]); returned with the fraction.
    #[inline]
    fn onset(&self, lo: f64, du: f64, sliding: f64) -> (f64, f64, f64) {
        if sliding > 1e-9 {
            let hi = lo + sliding * du;
            let mean = shape_mean(lo, hi);
            (mean, bound_correction(self.bound, lo, hi, mean), sliding)
        } else {
            ((1.0 - lo * lo).max(0.0).sqrt(), 0.0, 1e-9)
        }
    }
}

/// Where in the interval `[lo, up]` (units of the strip's half-length `aj`) FASTSIM's
/// trial traction reaches the bound: the sliding fraction of the interval from its
/// downstream end `lo`.
///
/// The node at `up` sticks with traction `t_up`; downstream of it the trial traction
/// grows exactly as FASTSIM integrates it, `t(u) = t_up - ∫_u^up r(u') aj du'` with the
/// stick traction rate `r = (ξ/L1 - φ y/L3, η/L2 + φ x/L3)` (linear in x), against the
/// bound `gj G(u)`. The crossing of `|t| - gj G` is found by the Illinois method (a linear
/// interpolation of the two nodes' excess, as before, is first order in the cell: 4 %
/// on 20 x 20 for spin with the rigid-sliding model).
#[allow(clippy::too_many_arguments)]
fn onset_fraction(
    p: &Problem,
    bound: TractionBound,
    aj: f64,
    y: f64,
    gj: f64,
    lo: f64,
    up: f64,
    t_up: (f64, f64),
) -> f64 {
    let rx = p.xi * p.inv_l1 - p.phi * y * p.inv_l3;
    let excess = |u: f64| {
        let tx = t_up.0 - rx * (up - u) * aj;
        let ty = t_up.1
            - p.eta * p.inv_l2 * (up - u) * aj
            - p.phi * p.inv_l3 * 0.5 * aj * aj * (up * up - u * u);
        (tx * tx + ty * ty).sqrt() - gj * bound_shape(bound, u)
    };
    // Bracket: stick at `up` (excess <= 0), slip at `lo` (> 0).
    let (mut a, mut fa) = (up, excess(up).min(0.0));
    let (mut b, mut fb) = (lo, excess(lo));
    if fb.is_nan() || fb <= 0.0 {
        return 1e-9;
    }
    let mut side = 0;
    for _ in 0..12 {
        let c = (a * fb - b * fa) / (fb - fa);
        let fc = excess(c);
        if fc > 0.0 {
            (b, fb) = (c, fc);
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            (a, fa) = (c, fc);
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        }
        if (a - b).abs() <= 1e-12 * (up - lo) {
            break;
        }
    }
    let root = (a * fb - b * fa) / (fb - fa);
    ((root - lo) / (up - lo)).clamp(1e-9, 1.0)
}

/// The fractions of an interval over which a slip velocity varying linearly from `va`
/// to `vb` lies below `v1`, from `v1` to `v2`, and above `v2` (the map's K2, K3, K4).
#[inline]
fn band_fractions(map: &JendelMap, va: f64, vb: f64) -> [f64; 3] {
    let (lo, hi) = (va.abs().min(vb.abs()), va.abs().max(vb.abs()));
    // Fraction of the interval where the velocity is below v (or at most v).
    let below = |v: f64, inclusive: bool| {
        if hi > lo {
            ((v - lo) / (hi - lo)).clamp(0.0, 1.0)
        } else if lo < v || (inclusive && lo == v) {
            1.0
        } else {
            0.0
        }
    };
    let f1 = below(map.v1, false);
    let f2 = below(map.v2, true);
    [f1, (f2 - f1).max(0.0), 1.0 - f2.max(f1)]
}

/// Add `work` (Pa m) of an interval at mean pressure `pressure` whose slip velocity runs
/// from `va` to `vb` to the strip's regions, split where the velocity crosses the map's
/// boundaries; return its depth (times H) with the map's coefficients.
#[inline]
fn deposit_regions(
    map: &JendelMap,
    pressure: f64,
    va: f64,
    vb: f64,
    hardness: f64,
    work: f64,
    strip_regions: &mut [f64],
) -> f64 {
    if map.region(pressure, 0.0, hardness) == 0 {
        strip_regions[0] += work;
        return map.k[0] * work;
    }
    let mut acc = 0.0;
    for (b, f) in band_fractions(map, va, vb).into_iter().enumerate() {
        if f > 0.0 {
            strip_regions[1 + b] += f * work;
            acc += map.k[1 + b] * f * work;
        }
    }
    acc
}

/// Caller-owned buffers of the kernel, one set per thread or task: allocation-free reuse.
#[derive(Debug, Clone, Default)]
struct Scratch {
    /// Per-strip passage depth (the result).
    depth: Vec<f64>,
    /// FASTSIM's cell fields (index `j nx + i`): traction and slip.
    px: Vec<f64>,
    py: Vec<f64>,
    sx: Vec<f64>,
    sy: Vec<f64>,
    /// Per-strip slip state of the tail recursion.
    tail_slip: Vec<bool>,
    /// Archard: per-strip passage depth per region of the map with K = 1 (index
    /// `4 j + region`), from which any map with the same boundaries follows linearly.
    regions: Vec<f64>,
    /// Per-strip frictional work of FASTSIM's tractions, `-Σ_i (p_i · w_i) dA_i` (J/m).
    work: Vec<f64>,
}

impl Scratch {
    fn new(grid: Grid) -> Self {
        let n = grid.cells();
        Self {
            depth: vec![0.0; grid.ny],
            px: vec![0.0; n],
            py: vec![0.0; n],
            sx: vec![0.0; n],
            sy: vec![0.0; n],
            tail_slip: vec![false; grid.ny],
            regions: vec![0.0; 4 * grid.ny],
            work: vec![0.0; grid.ny],
        }
    }
}

/// The wear kernel: per-strip passage depth into `scratch.depth` (and the region depths
/// into `scratch.regions`). Allocation-free.
fn patch_into(
    p: &Problem,
    speed: f64,
    set: &WearSettings,
    quad: &Quadrature,
    scratch: &mut Scratch,
) -> Result<PatchTotals> {
    let forces = match set.slip_model {
        SlipModel::Carter => carter_into(p, speed, set, quad, scratch)?,
        _ => fastsim_slip_into(p, speed, set, quad, scratch)?,
    };
    finish(p, set, quad, scratch, forces)
}

/// The kernel of the models that read FASTSIM's slip field ([`SlipModel::Rigid`],
/// [`SlipModel::Local`], [`SlipModel::RigidSliding`]).
///
/// Per node, the slip displacement `|Δs| = |s| Δx` (m) of its interval works against the
/// interval's mean Hertz pressure `p̄` (Pa); Eq. 2 summed over the interval gives the
/// depth `K(p̄, V |Δs| / ℓ) p̄ |Δs| / H`, where ℓ is the length of the interval that
/// slides: the whole interval, or, where the stick zone ends inside it, the part after
/// the onset (where FASTSIM's trial traction reaches the bound: [`onset_fraction`]), the
/// map's region split where the slip velocity crosses its boundaries inside the interval.
/// The tail (last node to trailing edge) continues FASTSIM's recursion on sub-intervals
/// down to the bound 0 at the edge, which releases the remaining traction by slip.
fn fastsim_slip_into(
    p: &Problem,
    speed: f64,
    set: &WearSettings,
    quad: &Quadrature,
    scratch: &mut Scratch,
) -> Result<CreepForces> {
    let (nx, ny) = (quad.nx, quad.ny);
    let grid = Grid { nx, ny };
    let Scratch {
        depth,
        px: cpx,
        py: cpy,
        sx: csx,
        sy: csy,
        tail_slip,
        regions,
        ..
    } = scratch;
    let (depth, cpx, cpy) = (&mut depth[..ny], &mut cpx[..nx * ny], &mut cpy[..nx * ny]);
    let (csx, csy) = (&mut csx[..nx * ny], &mut csy[..nx * ny]);
    let dy = 2.0 * p.b / ny as f64;
    let h = set.hardness;
    // Hertz pressure peak normalised so that Σ_j dy a_j P_j (π/2) = N on this grid (the
    // x-quadrature is exact, the strips are midpoint samples in y): P_j = p0 sqrt(qy_j).
    let p0 = p.normal_force / (dy * p.a * 0.5 * PI * quad.qy_sum);
    // FASTSIM's bound peak (fastsim.rs, `bound_peak`), for the onset interpolation and
    // the tails.
    let g0 =
        p.mu * p.normal_force / (4.0 * p.a * p.b / (nx * ny) as f64 * quad.bound_x * quad.bound_y);
    let archard = match set.law {
        WearLaw::Archard(map) => Some(map),
        WearLaw::TGamma => None,
    };
    // Pass 1: FASTSIM, keeping the cell fields.
    let forces = p
        .sweep(grid, |k, c| {
            cpx[k] = c.px;
            cpy[k] = c.py;
            (csx[k], csy[k]) = p.cell_slip(c);
        })
        .checked()?;
    // Pass 2, strip by strip: the wear of each interval.
    let rate_y0 = p.eta * p.inv_l2;
    for (j, depth_j) in depth.iter_mut().enumerate() {
        let sq = quad.sqrt_qy[j];
        let aj = p.a * sq; // strip half-length, m
        let pj = p0 * sq; // Hertz pressure on the strip's centre line, Pa
        let gj = g0 * quad.bound_strip[j]; // FASTSIM's bound on the strip's centre line
        let row = j * nx;
        // Σ K p |Δs| (Archard, Pa m) or Σ |p_t · Δs| (T-gamma, J/m²).
        let mut acc = 0.0;
        let strip_regions = &mut regions[4 * j..4 * j + 4];
        strip_regions.fill(0.0);
        // The leading edge counts as sliding: there the traction and its bound are 0.
        let mut was_slipping = true;
        let y = p.b * quad.v[j];
        let rigid_v = |u: f64| speed * (p.xi - p.phi * y).hypot(p.eta + p.phi * u * aj);
        for i in 0..nx {
            let (sx, sy) = (csx[row + i], csy[row + i]);
            // Stick nodes have exactly zero slip and wear nothing.
            if sx == 0.0 && sy == 0.0 {
                was_slipping = false;
                continue;
            }
            let step = quad.du[i] * aj; // interval length, m
            let l_slip = p.slip_flexibility((quad.u[i] + 0.5 * quad.du[i]) * aj, y);
            let rigid = set.slip_model == SlipModel::RigidSliding;
            let slip = if rigid {
                // The rigid slip at the interval's middle.
                rigid_v(quad.u[i] + 0.5 * quad.du[i]) / speed
            } else {
                (sx * sx + sy * sy).sqrt() // |s|, dimensionless
            };
            let disp = slip * step; // slip displacement of the interval, m
            if let Some(map) = archard {
                let (mean, corr, sliding) = if was_slipping {
                    (quad.mean[i], quad.corr[i], 1.0)
                } else {
                    // Onset inside the interval (i > 0: node i-1 sticks).
                    let t_up = (cpx[row + i - 1], cpy[row + i - 1]);
                    let up = quad.u[i] + quad.du[i];
                    let f = onset_fraction(p, quad.bound, aj, y, gj, quad.u[i], up, t_up);
                    quad.onset(quad.u[i], quad.du[i], f)
                };
                // Mean Hertz pressure (Pa), and the slip velocity at the two ends of the
                // sliding part (m/s), taken as linear between them for the map's regions.
                let pressure = pj * mean;
                // (FASTSIM's local slip is not smooth from node to node: its interval's own.)
                let (va, vb) = match set.slip_model {
                    SlipModel::Local => (speed * slip / sliding, speed * slip / sliding),
                    _ => (
                        rigid_v(quad.u[i] + sliding * quad.du[i]),
                        rigid_v(quad.u[i]),
                    ),
                };
                // Eq. 2 summed over the interval, before the division by H:
                // K p |v_s| (ℓ / V) = K p |Δs| (Pa m), with the bound correction (the
                // release slip, absent from the rigid sliding).
                let work = if rigid {
                    pj * mean * disp * sliding
                } else {
                    pj * (mean * disp + l_slip * gj * corr).max(0.0)
                };
                acc += deposit_regions(&map, pressure, va, vb, h, work, strip_regions);
            } else {
                // Frictional work per unit area of the strip's material per passage.
                acc += (cpx[row + i] * sx + cpy[row + i] * sy).abs() * step;
            }
            was_slipping = true;
        }
        *depth_j = acc;
        tail_slip[j] = was_slipping;
    }
    // The tails, from the last node to the trailing edge: FASTSIM's recursion on
    // TAIL_STEPS sub-intervals, ending with the bound 0 at the edge (the material leaves
    // the patch and its remaining traction is released by slip). The strips are the inner
    // loop: their recursions are independent and overlap in the processor. The last
    // node's traction of strip j is cpx, cpy[j nx + nx - 1]; the recursion runs in place.
    for m in 0..TAIL_STEPS {
        let (u, du) = (quad.tail_u[m], quad.tail_du[m]);
        let u_mid = u + 0.5 * du;
        for (j, depth_j) in depth.iter_mut().enumerate() {
            let k = j * nx + nx - 1;
            let sq = quad.sqrt_qy[j];
            let aj = p.a * sq;
            let step = du * aj;
            let y = p.b * quad.v[j];
            let (tpx, tpy) = (cpx[k], cpy[k]);
            let tx = tpx - (p.xi * p.inv_l1 - p.phi * y * p.inv_l3) * step;
            let ty = tpy - (rate_y0 + p.phi * u_mid * aj * p.inv_l3) * step;
            let t = (tx * tx + ty * ty).sqrt();
            let gj = g0 * quad.bound_strip[j];
            let g = gj * quad.tail_bound[m];
            let slipping = t > g;
            let scale = if slipping { g / t } else { 1.0 };
            cpx[k] = tx * scale;
            cpy[k] = ty * scale;
            let was_slipping = tail_slip[j];
            tail_slip[j] = slipping;
            if !slipping {
                continue;
            }
            let l_slip = p.slip_flexibility(u_mid * aj, y);
            let rigid_v = |u: f64| speed * (p.xi - p.phi * y).hypot(p.eta + p.phi * u * aj);
            let disp = if set.slip_model == SlipModel::RigidSliding {
                // Rigid slip over the sliding part of the sub-interval.
                rigid_v(u_mid) / speed * step
            } else {
                l_slip * (t - g) // slip displacement of the sub-interval, m
            };
            if let Some(map) = archard {
                let (mean, corr, sliding) = if was_slipping {
                    (quad.tail_mean[m], quad.tail_corr[m], 1.0)
                } else {
                    let f = onset_fraction(p, quad.bound, aj, y, gj, u, u + du, (tpx, tpy));
                    quad.onset(u, du, f)
                };
                let pj = p0 * sq;
                let (va, vb) = match set.slip_model {
                    SlipModel::Local => {
                        let v = speed * disp / (sliding * step); // m/s
                        (v, v)
                    }
                    _ => (rigid_v(u + sliding * du), rigid_v(u)),
                };
                let work = if set.slip_model == SlipModel::RigidSliding {
                    pj * mean * disp * sliding
                } else {
                    pj * (mean * disp + l_slip * gj * corr).max(0.0)
                };
                let strip_regions = &mut regions[4 * j..4 * j + 4];
                *depth_j += deposit_regions(&map, pj * mean, va, vb, h, work, strip_regions);
            } else {
                // Mean traction over the sub-interval, times the slip displacement.
                *depth_j += 0.5 * ((tpx * tpx + tpy * tpy).sqrt() + g) * disp;
            }
        }
    }
    Ok(forces)
}

/// The kernel of [`SlipModel::Carter`]: FASTSIM's creep forces give each strip its
/// frictional work, the strip's exact 2-D solution where in the strip and at what slip
/// velocity that work is done (see [`carter_strip`]).
///
/// In steady rolling the frictional power of the patch is `-(Fx ξ + Fy η + Mz φ) V`
/// whatever the tangential solution (the elastic energy does not change), and strip by
/// strip `-∫ p·w dx` is its share, the rigid slip `w = (ξ - φ y, η + φ x)` against the
/// traction. FASTSIM's tractions give this to a few per cent of the exact theory for
/// translation (its frictional power from its own slip, by contrast, is 10 to 80 % of it
/// at small creepage), and to about 17 % low for pure spin (its spin moment).
fn carter_into(
    p: &Problem,
    speed: f64,
    set: &WearSettings,
    quad: &Quadrature,
    scratch: &mut Scratch,
) -> Result<CreepForces> {
    let (nx, ny) = (quad.nx, quad.ny);
    let work = &mut scratch.work[..ny];
    work.fill(0.0);
    let forces = p
        .sweep(Grid { nx, ny }, |_, c| {
            work[c.strip] -= (c.px * (p.xi - p.phi * c.y) + c.py * (p.eta + p.phi * c.x)) * c.area;
        })
        .checked()?;
    let dy = 2.0 * p.b / ny as f64;
    // The Hertz pressure peak normalised on this grid, as for the other models.
    let p0 = p.normal_force / (dy * p.a * 0.5 * PI * quad.qy_sum);
    let depth = &mut scratch.depth[..ny];
    let regions = &mut scratch.regions[..4 * ny];
    regions.fill(0.0);
    for j in 0..ny {
        let strip_regions = &mut regions[4 * j..4 * j + 4];
        // Frictional work per unit area of the strip's material per passage, N/m. Where a
        // creepage feeds energy into the patch a strip's share can be negative: it wears
        // nothing.
        let e = (work[j] / dy).max(0.0);
        let WearLaw::Archard(map) = set.law else {
            depth[j] = e; // T-gamma: spread by frictional work (`finish`)
            continue;
        };
        let sq = quad.sqrt_qy[j];
        let strip = CarterStrip {
            half_length: p.a * sq,
            pressure: p0 * sq,
            creepage: (p.xi - p.phi * p.b * quad.v[j], p.eta),
            slope: (0.0, p.phi),
            lateral_scale: quad.lateral_scale[j],
        };
        // Archard's depth with K = 1 per region: the frictional work e over μ H, shared out
        // as the strip's 2-D solution does its work.
        let shares = carter_strip(
            &strip,
            p.mu,
            set.shear_modulus,
            set.poisson,
            speed,
            &map,
            set.hardness,
        );
        let mut d = 0.0;
        for (r, share) in shares.iter().enumerate() {
            // Pa m: `finish` divides by H.
            strip_regions[r] = e / p.mu * share;
            d += map.k[r] * strip_regions[r];
        }
        depth[j] = d;
    }
    Ok(forces)
}

/// One strip of the patch for [`carter_strip`].
#[derive(Debug, Clone, Copy)]
pub struct CarterStrip {
    /// Half-length a_j along the rolling direction, m.
    pub half_length: f64,
    /// Hertz pressure on the strip's centre line p_j, Pa.
    pub pressure: f64,
    /// The strip's creepage at its centre `x = 0`, `(ξ - φ y_j, η)`.
    pub creepage: (f64, f64),
    /// Its rate along the rolling direction, `(0, φ)`, 1/m (the spin's lateral part).
    pub slope: (f64, f64),
    /// Factor on the strip's slip ([`CARTER_LATERAL_EXPONENT`]).
    pub lateral_scale: f64,
}

/// Gauss-Legendre nodes (8) on [0, 1] mapped through `t = 3u² - 2u³`, with the weights
/// times the map's derivative `6u(1 - u)`: the map flattens the square-root ends of the
/// strip's integrands (the pressure at the trailing edge, the slip at the stick zone).
const PIECE_NODES: [(f64, f64); 8] = {
    const U: [(f64, f64); 8] = [
        (0.019_855_071_751_231_856, 0.050_614_268_145_188_13),
        (0.101_666_761_293_186_63, 0.111_190_517_226_687_24),
        (0.237_233_795_041_835_5, 0.156_853_322_938_943_64),
        (0.408_282_678_752_175, 0.181_341_891_689_181),
        (0.591_717_321_247_825, 0.181_341_891_689_181),
        (0.762_766_204_958_164_5, 0.156_853_322_938_943_64),
        (0.898_333_238_706_813_4, 0.111_190_517_226_687_24),
        (0.980_144_928_248_768_1, 0.050_614_268_145_188_13),
    ];
    let mut out = [(0.0, 0.0); 8];
    let mut k = 0;
    while k < 8 {
        let (u, w) = U[k];
        out[k] = (u * u * (3.0 - 2.0 * u), w * 6.0 * u * (1.0 - u));
        k += 1;
    }
    out
};

/// How the exact 2-D (Carter) solution of a strip shares its frictional work out over the
/// regions of the map: the fraction of `∫ p |s| dx` done in K1..K4.
///
/// The strip, of half-length `a_j` under the Hertz pressure `p_j sqrt(1 - x²/a_j²)`, rolls
/// with the creepage `w(x) = w0 + w1 x`, `w0 = (ξ - φ y_j, η)`, `w1 = (0, φ)`. In 2-D
/// (Johnson, Contact Mechanics, §8.2; Carter's superposition of the full-slip traction
/// `μ p` and a stick-zone ellipse) the part of `w1` along `w0` lowers the saturation
/// creepage: the stick-zone ellipse must also take up the slope, which an elliptic
/// traction does exactly (its surface strain is linear in x), and the part across `w0`
/// is taken up without slip. Along `w0`, with the plane-strain compliance along x and the
/// antiplane one along y combined at its angle α,
/// `ξ' = (2/G) ((1 - ν) cos²α + sin²α) μ p_j - a_j (w1 · ŵ0)`. For `|w0| < ξ'` the stick
/// zone of length `2 a'` touches the leading edge, `d = a_j |w0| / ξ'`, `a' = a_j - d`, and
/// in the slip zone, from the trailing edge to `x = d - a'`,
/// `|s| = |w0| sqrt((x - d)² - a'²) / d`, rising from 0 at the stick zone to
/// `2 sqrt(|w0| ξ')` at the trailing edge; for `|w0| >= ξ'` the strip slides throughout
/// with `|s| = (|w0| - ξ') + ξ' (a_j - x) / a_j`. The elastic part is scaled by
/// `lateral_scale` (the 3-D correction of the short strips, fitted:
/// [`CARTER_LATERAL_EXPONENT`]). The slip velocity `V |s|` and the pressure choose the
/// region; the pieces between the region boundaries (where `V |s|` crosses `v1`, `v2`
/// and `p` crosses `0.8 H`, solved in closed form) are integrated by Gauss-Legendre
/// through a map that flattens their square-root ends.
///
/// With no creepage at the centre (pure spin on the centre line) the strip's work is done
/// at small slip velocity: all of it in the region of zero slip velocity at the strip's
/// centre-line pressure.
pub fn carter_strip(
    strip: &CarterStrip,
    mu: f64,
    shear_modulus: f64,
    poisson: f64,
    speed: f64,
    map: &JendelMap,
    hardness: f64,
) -> [f64; 4] {
    let mut shares = [0.0; 4];
    let (aj, pj) = (strip.half_length, strip.pressure);
    let (wx, wy) = strip.creepage;
    let w = (wx * wx + wy * wy).sqrt();
    if w == 0.0 || aj.is_nan() || aj <= 0.0 {
        shares[map.region(pj, 0.0, hardness)] = 1.0;
        return shares;
    }
    let (cx, cy) = (wx / w, wy / w);
    let saturation = 2.0 / shear_modulus * ((1.0 - poisson) * cx * cx + cy * cy) * mu * pj;
    // A slope that alone saturates the strip leaves it sliding throughout (kept positive).
    let along = strip.slope.0 * cx + strip.slope.1 * cy;
    let xsat = (saturation - aj * along).max(1e-6 * saturation);
    let f = strip.lateral_scale;
    // |s|(x) on [lo, hi], decreasing in x (largest at the trailing edge x = -a_j), and
    // the x where it equals a given slip.
    let partial = w < xsat;
    let (d, ap) = if partial {
        let d = aj * w / xsat;
        (d, aj - d)
    } else {
        (aj, 0.0)
    };
    let amp = f * w / d; // partial slip: |s| = amp sqrt((x - d)² - a'²)
    let slip = |x: f64| -> f64 {
        if partial {
            let q = (x - d) * (x - d) - ap * ap;
            amp * q.max(0.0).sqrt()
        } else {
            (w - xsat) + f * xsat * (aj - x) / aj
        }
    };
    let x_at = |s: f64| -> f64 {
        if partial {
            d - (ap * ap + (s / amp) * (s / amp)).sqrt()
        } else {
            aj - (s - (w - xsat)) * aj / (f * xsat)
        }
    };
    let (lo, hi) = (-aj, if partial { d - ap } else { aj });
    let pressure = |x: f64| pj * (1.0 - (x / aj) * (x / aj)).max(0.0).sqrt();
    // Region boundaries inside the zone.
    let mut cuts = [lo, hi, hi, hi, hi, hi];
    let mut n = 2;
    for v in [map.v1, map.v2] {
        let x = x_at(v / speed);
        if x > lo && x < hi {
            cuts[n] = x;
            n += 1;
        }
    }
    let p_k1 = map.pressure_ratio * hardness;
    if pj > p_k1 {
        let xp = aj * (1.0 - (p_k1 / pj) * (p_k1 / pj)).sqrt();
        for x in [-xp, xp] {
            if x > lo && x < hi {
                cuts[n] = x;
                n += 1;
            }
        }
    }
    let cuts = &mut cuts[..n];
    cuts.sort_unstable_by(f64::total_cmp);
    // p |s| at a node with one square root: the pressure's and the slip's radicands
    // multiplied (both are clamped at 0 first, as `pressure` and `slip` do).
    let (s0, s1) = (w - xsat + f * xsat, f * xsat / aj);
    let inv_aj = 1.0 / aj;
    let mut total = 0.0;
    for k in 0..n - 1 {
        let (c0, c1) = (cuts[k], cuts[k + 1]);
        let len = c1 - c0;
        if len.is_nan() || len <= 0.0 {
            continue;
        }
        let mut sum = 0.0;
        if partial {
            for &(t, wt) in &PIECE_NODES {
                let x = c0 + len * t;
                let r = (1.0 - (x * inv_aj) * (x * inv_aj)).max(0.0);
                let q = ((x - d) * (x - d) - ap * ap).max(0.0);
                sum += wt * (r * q).sqrt();
            }
            sum *= pj * amp;
        } else {
            for &(t, wt) in &PIECE_NODES {
                let x = c0 + len * t;
                let r = (1.0 - (x * inv_aj) * (x * inv_aj)).max(0.0);
                sum += wt * r.sqrt() * (s0 - s1 * x);
            }
            sum *= pj;
        }
        let mid = 0.5 * (c0 + c1);
        let r = map.region(pressure(mid), speed * slip(mid), hardness);
        shares[r] += sum * len;
        total += sum * len;
    }
    if total > 0.0 {
        for x in shares.iter_mut() {
            *x /= total;
        }
    } else {
        shares[map.region(pj, 0.0, hardness)] = 1.0;
    }
    shares
}

/// Depths from Pa m to m (Archard), or the USFD volume spread over the strips (T-gamma);
/// the patch's totals.
fn finish(
    p: &Problem,
    set: &WearSettings,
    quad: &Quadrature,
    scratch: &mut Scratch,
    forces: CreepForces,
) -> Result<PatchTotals> {
    let ny = quad.ny;
    let dy = 2.0 * p.b / ny as f64;
    let (depth, regions) = (&mut scratch.depth[..ny], &mut scratch.regions[..4 * ny]);
    let h = set.hardness;
    let energy = patch_energy(&forces, p.xi, p.eta, p.phi);
    let volume_rate = match set.law {
        WearLaw::Archard(_) => {
            let inv_h = 1.0 / h;
            let mut sum = 0.0;
            for d in depth.iter_mut() {
                *d *= inv_h; // Pa m / Pa = m
                sum += *d;
            }
            for r in regions.iter_mut() {
                *r *= inv_h;
            }
            sum * dy
        }
        WearLaw::TGamma => {
            // Contact area A = πab, m²; in mm² (the USFD function's unit): x 1e6.
            let area_mm2 = PI * p.a * p.b * 1e6;
            // Tγ / A in N/mm²; the rate in µg per metre rolled per mm² of contact.
            let rate = usfd_wear_rate(energy / area_mm2);
            // Mass per metre rolled: µg/m = 1e-9 kg/m; volume per metre rolled (m³/m)
            // dividing by the density (kg/m³).
            let volume_rate = rate * area_mm2 * 1e-9 / STEEL_DENSITY;
            // `depth` holds each strip's frictional work: scale it so that
            // Σ_j depth_j dy = volume_rate.
            let total: f64 = depth.iter().sum::<f64>() * dy;
            if total > 0.0 && volume_rate > 0.0 {
                let scale = volume_rate / total;
                for d in depth.iter_mut() {
                    *d *= scale;
                }
                volume_rate
            } else {
                depth.fill(0.0);
                0.0
            }
        }
    };
    if !(volume_rate.is_finite() && energy.is_finite()) {
        return Err(ContactError::OutOfRange {
            what: "wear",
            reason: "the inputs overflow double precision: check their units and magnitudes",
        });
    }
    Ok(PatchTotals {
        forces,
        energy,
        volume_rate,
    })
}

/// The wear of one contact patch (N > 0): per-strip depth of one passage, wear volume and
/// contact patch energy.
///
/// Errors name the offending argument (`a`, `b`, `normal_force`, `xi`, `eta`, `phi`,
/// `speed`, or a setting).
pub fn patch_wear(sample: &PatchSample, settings: &WearSettings) -> Result<PatchWear> {
    settings.validate()?;
    let p = problem(sample, settings)?;
    let quad = Quadrature::new(settings.grid, settings.bound);
    let ny = settings.grid.ny;
    let mut scratch = Scratch::new(settings.grid);
    let t = patch_into(&p, sample.speed, settings, &quad, &mut scratch)?;
    let dy = 2.0 * p.b / ny as f64;
    let y = (0..ny)
        .map(|j| p.b * (-1.0 + (2 * j + 1) as f64 / ny as f64))
        .collect();
    Ok(PatchWear {
        y,
        dy,
        depth: scratch.depth,
        volume_rate: t.volume_rate,
        volume: t.volume_rate * 2.0 * p.a,
        energy: t.energy,
        forces: t.forces,
    })
}

/// A uniform grid of the wheel-profile lateral coordinate: points `s0 + i ds`,
/// `i = 0..n`, each the centre of a bin of width `ds`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfileGrid {
    /// First point, m.
    pub s0: f64,
    /// Spacing, m.
    pub ds: f64,
    /// Number of points.
    pub n: usize,
}

impl ProfileGrid {
    /// Check: finite `s0`, positive finite `ds`, 1 <= n <= [`MAX_PROFILE_GRID`].
    pub fn validate(&self) -> Result<()> {
        finite("s0", self.s0)?;
        positive("ds", self.ds)?;
        if self.n == 0 || self.n > MAX_PROFILE_GRID {
            return Err(ContactError::InvalidArgument {
                name: "n",
                value: self.n as f64,
                reason: "the profile grid must have 1..=1,000,000 points",
            });
        }
        let end = self.s0 + self.ds * self.n as f64;
        if !end.is_finite() {
            return Err(ContactError::InvalidArgument {
                name: "ds",
                value: self.ds,
                reason: "the profile grid overflows double precision",
            });
        }
        Ok(())
    }
}

/// Arrays of recorded contact samples, one entry per sample; all slices have the same
/// length. Samples with `normal_force == 0` (no contact, as the vehicle records absent
/// second contacts) contribute nothing; their other entries need only be finite.
#[derive(Debug, Clone, Copy)]
pub struct WearSamples<'a> {
    /// Normal forces, N (>= 0).
    pub normal_force: &'a [f64],
    /// Semi-axes along the rolling direction, m.
    pub a: &'a [f64],
    /// Lateral semi-axes, m.
    pub b: &'a [f64],
    /// Longitudinal creepages.
    pub xi: &'a [f64],
    /// Lateral creepages.
    pub eta: &'a [f64],
    /// Spin creepages, rad/m.
    pub phi: &'a [f64],
    /// Rolling speeds V, m/s.
    pub speed: &'a [f64],
    /// Contact position on the wheel profile s_c, m.
    pub position: &'a [f64],
    /// Rolling radii R, m.
    pub radius: &'a [f64],
    /// Duration represented by each sample dt_s, s (>= 0).
    pub duration: &'a [f64],
    /// Orientation of the contact frame's y axis along the profile coordinate: +1 or -1.
    /// Strip j sits at `s_c + lateral_sign * y_j`.
    pub lateral_sign: &'a [f64],
}

impl WearSamples<'_> {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.normal_force.len()
    }

    /// True when there is no sample.
    pub fn is_empty(&self) -> bool {
        self.normal_force.is_empty()
    }

    fn check_lengths(&self) -> Result<()> {
        let n = self.len();
        for (name, found) in [
            ("a", self.a.len()),
            ("b", self.b.len()),
            ("xi", self.xi.len()),
            ("eta", self.eta.len()),
            ("phi", self.phi.len()),
            ("speed", self.speed.len()),
            ("position", self.position.len()),
            ("radius", self.radius.len()),
            ("duration", self.duration.len()),
            ("lateral_sign", self.lateral_sign.len()),
        ] {
            if found != n {
                return Err(ContactError::LengthMismatch {
                    name,
                    found,
                    expected: n,
                });
            }
        }
        Ok(())
    }

    fn sample(&self, k: usize) -> PatchSample {
        PatchSample {
            a: self.a[k],
            b: self.b[k],
            normal_force: self.normal_force[k],
            xi: self.xi[k],
            eta: self.eta[k],
            phi: self.phi[k],
            speed: self.speed[k],
        }
    }

    /// Check entry `k` (argument errors without the index).
    fn check(&self, k: usize, set: &WearSettings) -> Result<()> {
        let n = self.normal_force[k];
        if !(n.is_finite() && n >= 0.0) {
            return Err(ContactError::InvalidArgument {
                name: "normal_force",
                value: n,
                reason: "must be finite and >= 0 (0: no contact)",
            });
        }
        for (name, v) in [
            ("a", self.a[k]),
            ("b", self.b[k]),
            ("xi", self.xi[k]),
            ("eta", self.eta[k]),
            ("phi", self.phi[k]),
            ("speed", self.speed[k]),
            ("position", self.position[k]),
            ("radius", self.radius[k]),
        ] {
            finite(name, v)?;
        }
        let dt = self.duration[k];
        if !(dt.is_finite() && dt >= 0.0) {
            return Err(ContactError::InvalidArgument {
                name: "duration",
                value: dt,
                reason: "must be finite and >= 0",
            });
        }
        let sign = self.lateral_sign[k];
        if sign != 1.0 && sign != -1.0 {
            return Err(ContactError::InvalidArgument {
                name: "lateral_sign",
                value: sign,
                reason: "must be +1 or -1",
            });
        }
        if n > 0.0 {
            problem(&self.sample(k), set)?;
            positive("radius", self.radius[k])?;
        }
        Ok(())
    }
}

/// Wear of many samples accumulated on the wheel profile.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct WearAccumulation {
    /// Circumferentially averaged wear depth at each point of the profile grid, m.
    pub depth: Vec<f64>,
    /// Archard: the same per region of the map (K1 to K4) with K = 1, region-major
    /// (`region_depth[r n + i]`, 4n values; empty for T-gamma). The depth of any map with
    /// the same region boundaries is `Σ_r K_r region_depth_r` (the dynamics and the
    /// contact fields do not depend on K): one pass gives the band of the coefficients.
    pub region_depth: Vec<f64>,
    /// Total wear volume, m³: Σ_k volume_rate_k V_k dt_k (including any part deposited
    /// off the grid).
    pub volume: f64,
    /// Volume of the wear that fell outside the profile grid, m³ (not in `depth`).
    pub off_grid_volume: f64,
    /// Frictional work of the patches, J: Σ_k E_k V_k dt_k (E of Eq. 4 in N is the
    /// frictional power per unit rolling speed).
    pub work: f64,
    /// Time integral of the contact patch energy, N s: Σ_k E_k dt_k.
    pub energy_time: f64,
    /// Time in contact, s: Σ dt_k over the samples with N > 0 (the time-weighted mean
    /// patch energy is `energy_time / contact_time`).
    pub contact_time: f64,
    /// Number of samples in contact (N > 0).
    pub contacts: usize,
}

impl WearAccumulation {
    fn zeroed(n: usize, regions: bool) -> Self {
        Self {
            depth: vec![0.0; n],
            region_depth: vec![0.0; if regions { 4 * n } else { 0 }],
            ..Self::default()
        }
    }

    fn reset(&mut self) {
        self.depth.fill(0.0);
        self.region_depth.fill(0.0);
        self.volume = 0.0;
        self.off_grid_volume = 0.0;
        self.work = 0.0;
        self.energy_time = 0.0;
        self.contact_time = 0.0;
        self.contacts = 0;
    }

    fn add(&mut self, other: &Self) {
        for (d, o) in self.depth.iter_mut().zip(&other.depth) {
            *d += o;
        }
        for (d, o) in self.region_depth.iter_mut().zip(&other.region_depth) {
            *d += o;
        }
        self.volume += other.volume;
        self.off_grid_volume += other.off_grid_volume;
        self.work += other.work;
        self.energy_time += other.energy_time;
        self.contact_time += other.contact_time;
        self.contacts += other.contacts;
    }
}

/// One task's accumulator and scratch.
struct Task {
    acc: WearAccumulation,
    scratch: Scratch,
}

/// Deposit `amount` (depth x width, m²) spread uniformly over `[lo, hi]` onto the bins of
/// `grid` (bin i covers `s0 + (i ± 1/2) ds`) by exact overlap, adding `amount x overlap
/// fraction` to `sums`; returns the part that fell off the grid.
#[inline]
fn deposit(sums: &mut [f64], grid: &ProfileGrid, lo: f64, hi: f64, amount: f64) -> f64 {
    // Positions in bin units, bin i spanning [i, i + 1).
    let t_lo = (lo - grid.s0) / grid.ds + 0.5;
    let t_hi = (hi - grid.s0) / grid.ds + 0.5;
    let n = grid.n as f64;
    let width = t_hi - t_lo;
    let (c_lo, c_hi) = (t_lo.max(0.0), t_hi.min(n));
    if c_hi <= c_lo {
        return amount;
    }
    let density = amount / width;
    let first = c_lo.floor() as usize;
    let last = ((c_hi.ceil() as usize).max(first + 1)).min(grid.n);
    for (i, s) in sums.iter_mut().enumerate().take(last).skip(first) {
        let overlap = (c_hi.min((i + 1) as f64) - c_lo.max(i as f64)).max(0.0);
        *s += density * overlap;
    }
    // The parts beyond either end of the grid (exactly 0 when the strip lies inside).
    density * ((c_lo - t_lo) + (t_hi - c_hi))
}

/// Accumulate the wear of every sample onto the profile grid.
///
/// For sample k, strip j (lateral centre y_j, width dy) sits at
/// `s = s_c[k] + lateral_sign[k] y_j` on the profile. During `dt_s[k]` a length
/// `V dt_s` of tread passes the contact, the fraction `V dt_s / (2πR)` of the
/// circumference: the circumferential mean depth increment is the strip's passage depth
/// times that fraction, spread over the strip's width `[s - dy/2, s + dy/2]` and
/// deposited onto the grid bins by exact overlap (so that `Σ depth ds 2πR` is the wear
/// volume on the grid).
///
/// All entries are validated first; the error names the array and the index of the first
/// bad entry ([`ContactError::InvalidBatchEntry`]). The samples are processed in parallel
/// in fixed chunks whose results are summed in chunk order: the result is bit-identical
/// from run to run and for any number of threads. No allocation per sample.
pub fn wear_accumulate(
    samples: &WearSamples<'_>,
    settings: &WearSettings,
    grid: &ProfileGrid,
) -> Result<WearAccumulation> {
    settings.validate()?;
    grid.validate()?;
    samples.check_lengths()?;
    let n = samples.len();
    if let Some(k) = (0..n)
        .into_par_iter()
        .with_min_len(1024)
        .find_first(|&k| samples.check(k, settings).is_err())
    {
        samples.check(k, settings).map_err(|e| at_index(e, k))?;
    }
    let quad = Quadrature::new(settings.grid, settings.bound);
    let chunks = n.div_ceil(CHUNK);
    let regions = matches!(settings.law, WearLaw::Archard(_));
    // Tasks per wave: the memory for their grids (depth and the four region depths)
    // stays near 32 MB whatever the grid size; the wave size does not change the result
    // (the chunks are summed in order).
    let wave = ((1usize << 22) / (5 * grid.n))
        .clamp(2, 64)
        .min(chunks.max(1));
    let mut tasks: Vec<Task> = (0..wave)
        .map(|_| Task {
            acc: WearAccumulation::zeroed(grid.n, regions),
            scratch: Scratch::new(settings.grid),
        })
        .collect();
    let mut total = WearAccumulation::zeroed(grid.n, regions);
    let mut c0 = 0;
    while c0 < chunks {
        let m = wave.min(chunks - c0);
        tasks[..m]
            .par_iter_mut()
            .enumerate()
            .try_for_each(|(w, task)| {
                let start = (c0 + w) * CHUNK;
                let end = (start + CHUNK).min(n);
                task.acc.reset();
                for k in start..end {
                    accumulate_one(samples, k, settings, &quad, grid, task)?;
                }
                Ok::<(), ContactError>(())
            })?;
        for task in &tasks[..m] {
            total.add(&task.acc);
        }
        c0 += m;
    }
    // The bins hold depth x width (m²): divide by the bin width.
    let inv_ds = 1.0 / grid.ds;
    for d in total.depth.iter_mut().chain(total.region_depth.iter_mut()) {
        *d *= inv_ds;
    }
    Ok(total)
}

/// Add sample `k` to `task` (validated input).
#[inline]
fn accumulate_one(
    samples: &WearSamples<'_>,
    k: usize,
    set: &WearSettings,
    quad: &Quadrature,
    grid: &ProfileGrid,
    task: &mut Task,
) -> Result<()> {
    if samples.normal_force[k] == 0.0 {
        return Ok(());
    }
    let s = samples.sample(k);
    let p = problem(&s, set).map_err(|e| at_index(e, k))?;
    let t = patch_into(&p, s.speed, set, quad, &mut task.scratch)?;
    let dt = samples.duration[k];
    let radius = samples.radius[k];
    let circumference = 2.0 * PI * radius;
    let rolled = s.speed * dt; // tread length passing the contact during dt, m
    let fraction = rolled / circumference; // of the circumference
    let ny = set.grid.ny;
    let dy = 2.0 * p.b / ny as f64;
    let sign = samples.lateral_sign[k];
    let sc = samples.position[k];
    let acc = &mut task.acc;
    let mut off = 0.0;
    for (j, &d) in task.scratch.depth.iter().enumerate().take(ny) {
        let strip = &task.scratch.regions[4 * j..4 * j + 4];
        // A region with K = 0 wears nothing in `depth` but still has its region depth.
        if d == 0.0 && strip.iter().all(|&w| w == 0.0) {
            continue;
        }
        let y = p.b * (-1.0 + (2 * j + 1) as f64 / ny as f64);
        let centre = sc + sign * y;
        // Mean depth increment x strip width, m².
        let amount = d * fraction * dy;
        let (lo, hi) = (centre - 0.5 * dy, centre + 0.5 * dy);
        off += deposit(&mut acc.depth, grid, lo, hi, amount);
        if !acc.region_depth.is_empty() {
            for (r, &dr) in strip.iter().enumerate() {
                if dr != 0.0 {
                    let sums = &mut acc.region_depth[r * grid.n..(r + 1) * grid.n];
                    deposit(sums, grid, lo, hi, dr * fraction * dy);
                }
            }
        }
    }
    acc.off_grid_volume += off * circumference;
    acc.volume += t.volume_rate * rolled;
    acc.work += t.energy * rolled;
    acc.energy_time += t.energy * dt;
    acc.contact_time += dt;
    acc.contacts += 1;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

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
    fn deposit_conserves() {
        let g = ProfileGrid {
            s0: 0.0,
            ds: 1.0,
            n: 10,
        };
        let mut sums = vec![0.0; 10];
        let off = deposit(&mut sums, &g, 2.2, 2.9, 1.0);
        assert_eq!(off, 0.0);
        assert!((sums[2] - 3.0 / 7.0).abs() < 1e-12 && (sums[3] - 4.0 / 7.0).abs() < 1e-12);
        let off = deposit(&mut sums, &g, -1.5, -0.5, 2.0);
        assert!((off - 2.0).abs() < 1e-12);
        let off = deposit(&mut sums, &g, 9.0, 10.0, 1.0);
        assert!((off - 0.5).abs() < 1e-12);
        assert!((sums.iter().sum::<f64>() - 1.5).abs() < 1e-12);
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
}
