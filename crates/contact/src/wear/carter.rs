//! The default slip model, [`SlipModel::Carter`]: each strip's frictional work from
//! FASTSIM's creep forces, done at the slip velocities of the strip's exact 2-D solution.

use super::*;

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
pub(super) fn carter_into(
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
        let sq = quad.sqrt_qy[j];
        let strip = CarterStrip {
            half_length: p.a * sq,
            pressure: p0 * sq,
            creepage: (p.xi - p.phi * p.b * quad.v[j], p.eta),
            slope: (0.0, p.phi),
            lateral_scale: quad.lateral_scale[j],
        };
        depth[j] = strip_depth(&strip, e, p.mu, speed, set, strip_regions);
    }
    Ok(forces)
}

/// One strip's passage depth times H (Pa m; `finish` divides by H) from its frictional
/// work per unit area `e` (N/m), with Archard's depth per region of the map with K = 1
/// into `regions` (left untouched for T-gamma, whose depth is `e` itself, spread by
/// frictional work in `finish`).
pub(super) fn strip_depth(
    strip: &CarterStrip,
    e: f64,
    mu: f64,
    speed: f64,
    set: &WearSettings,
    regions: &mut [f64],
) -> f64 {
    let WearLaw::Archard(map) = set.law else {
        return e;
    };
    // Archard's depth with K = 1 per region: the frictional work e over μ H, shared out
    // as the strip's 2-D solution does its work.
    let shares = carter_strip(
        strip,
        mu,
        set.shear_modulus,
        set.poisson,
        speed,
        &map,
        set.hardness,
    );
    let mut d = 0.0;
    for (r, share) in shares.iter().enumerate() {
        regions[r] = e / mu * share;
        d += map.k[r] * regions[r];
    }
    d
}

/// One strip of the patch for [`carter_strip`].
#[derive(Debug, Clone, Copy)]
pub struct CarterStrip {
    /// Half-length a_j along the rolling direction, m.
    pub half_length: f64,
    /// Peak pressure of the strip (on its centre line x = 0) p_j, Pa: the Hertz
    /// ellipse's or a non-elliptic patch's own.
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
