//! Quadrature of the Hertz pressure over FASTSIM's intervals: the mean pressure over the
//! part of an interval that slides, the onset of sliding inside an interval, and the
//! split of an interval's work over the regions of Jendel's map.

use super::*;

/// Sub-intervals of the tail of each strip, from its last node to the trailing edge.
pub(super) const TAIL_STEPS: usize = 8;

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
pub(super) struct Quadrature {
    pub(super) nx: usize,
    pub(super) ny: usize,
    pub(super) bound: TractionBound,
    /// Node positions u_i.
    pub(super) u: Vec<f64>,
    /// Interval lengths `u_{i-1} - u_i` (in units of a_j).
    pub(super) du: Vec<f64>,
    /// Mean of `sqrt(1 - u²)` over each interval.
    pub(super) mean: Vec<f64>,
    /// Bound correction of each interval ([`bound_correction`]).
    pub(super) corr: Vec<f64>,
    /// Sub-nodes of the tail (the last is the trailing edge, u = -1).
    pub(super) tail_u: [f64; TAIL_STEPS],
    /// Lengths of the tail's sub-intervals (units of a_j).
    pub(super) tail_du: [f64; TAIL_STEPS],
    /// Mean of `sqrt(1 - u²)` over each sub-interval of the tail.
    pub(super) tail_mean: [f64; TAIL_STEPS],
    /// Bound correction of each sub-interval of the tail.
    pub(super) tail_corr: [f64; TAIL_STEPS],
    /// Bound shape G at the tail's sub-nodes (0 at the edge).
    pub(super) tail_bound: [f64; TAIL_STEPS],
    /// Strip centres `v_j = y_j / b`.
    pub(super) v: Vec<f64>,
    /// `sqrt(1 - v_j²)` per strip (a_j / a).
    pub(super) sqrt_qy: Vec<f64>,
    /// The Carter strips' slip factor `(a_j / a)^CARTER_LATERAL_EXPONENT` per strip (a
    /// power per strip and patch otherwise).
    pub(super) lateral_scale: Vec<f64>,
    /// Shape of FASTSIM's bound across the strips: `1 - v²` or `sqrt(1 - v²)`.
    pub(super) bound_strip: Vec<f64>,
    /// `Σ_j (1 - v_j²)`.
    pub(super) qy_sum: f64,
    /// Shape sums of FASTSIM's traction bound (its normalisation).
    pub(super) bound_x: f64,
    pub(super) bound_y: f64,
}

impl Quadrature {
    pub(super) fn new(grid: Grid, bound: TractionBound) -> Self {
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
    pub(super) fn onset(&self, lo: f64, du: f64, sliding: f64) -> (f64, f64, f64) {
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
pub(super) fn onset_fraction(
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
pub(super) fn deposit_regions(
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
