//! The normal problem of one non-elliptic patch (see the module documentation of
//! [`crate::nonhertz`]).

use crate::elliptic::complete;
use crate::error::{finite, positive, ContactError, Result};
use crate::hertz::{Elastic, HertzShape};
use std::f64::consts::PI;

/// Rigid interpenetration of one contact region, sampled across it in its tangent plane.
#[derive(Debug, Clone, Copy)]
pub struct Interpenetration<'a> {
    /// Lateral coordinate of the first sample in the tangent plane, m.
    pub s0: f64,
    /// Sample spacing, m.
    pub ds: f64,
    /// Overlap h(s) of the undeformed surfaces along the patch normal, m: positive where
    /// they overlap. The region is the connected range of positive h around its maximum;
    /// both ends of the samples must be outside it.
    pub depth: &'a [f64],
    /// Longitudinal relative curvature A(s), 1/m: the gap grows as A x² along the rolling
    /// direction at lateral position s.
    pub curvature: &'a [f64],
}

/// The Hertz ellipse equivalent to a region, from which the virtual penetration is set.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EquivalentEllipse {
    /// Longitudinal and lateral relative curvatures of the equivalent Hertz problem, 1/m.
    pub curvature_a: f64,
    pub curvature_b: f64,
    /// Its semi-axes at the region's interpenetration (rolling, lateral), m.
    pub a: f64,
    pub b: f64,
    /// Lateral centre of the rigid overlap, m (tangent-plane coordinate).
    pub centre: f64,
}

/// The normal solution of one non-elliptic patch, strip by strip.
///
/// Strip `j` lies at lateral position `s[j]` (tangent-plane coordinate), has width `ds`,
/// extends from x = -`half_length[j]` to +`half_length[j]` and carries the pressure
/// `peak_pressure[j] sqrt(1 - x² / half_length[j]²)`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct NormalPatch {
    pub s: Vec<f64>,
    pub ds: f64,
    pub half_length: Vec<f64>,
    pub peak_pressure: Vec<f64>,
    /// Normal force, N.
    pub normal_force: f64,
    /// Largest pressure, Pa.
    pub max_pressure: f64,
    /// Contact area, m².
    pub area: f64,
    /// Largest rigid interpenetration of the region (the approach at its deepest point), m.
    pub approach: f64,
    /// Pressure-weighted lateral centre, m: the patch's reference point.
    pub centre: f64,
    /// Lateral extent of the patch, m: from `left` to `left + width`, the virtual
    /// overlap's outermost zero crossings (or a hump's valley end).
    pub width: f64,
    /// Lower lateral edge of the patch, m (tangent-plane coordinate).
    pub left: f64,
    /// The equivalent Hertz problem of the region.
    pub equivalent: EquivalentEllipse,
}

/// Rule of the lateral integration of the elastic influence over a strip (Gauss–Legendre,
/// 4 points on [-1, 1]).
const GAUSS: [(f64, f64); 4] = [
    (-0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
    (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
];

/// Influence of a strip of unit peak pressure, half-length `xl`, at lateral distance `d`
/// from the point, integrated along x: ∫ sqrt(1 - x²/xl²) / sqrt(x² + d²) dx over the strip
/// = 2 xl D(m) / sqrt(xl² + d²), with D = (K - E)/m the complete elliptic integral of the
/// parameter m = xl² / (xl² + d²) (logarithmic as d -> 0).
fn strip_line_influence(xl: f64, d: f64) -> f64 {
    let r2 = xl * xl + d * d;
    let kp2 = (d * d / r2).max(1e-300);
    2.0 * xl * complete(kp2).d / r2.sqrt()
}

/// ∫ over d in [lo, hi] of the strip's line influence. Where the interval contains d = 0
/// the logarithmic singularity, 2 (ln(4 xl / |d|) - 1), is integrated in closed form and
/// only the smooth rest by Gauss–Legendre.
fn strip_influence(xl: f64, lo: f64, hi: f64) -> f64 {
    let gauss = |lo: f64, hi: f64, f: &dyn Fn(f64) -> f64| {
        let (m, h) = (0.5 * (lo + hi), 0.5 * (hi - lo));
        GAUSS.iter().map(|&(t, w)| w * f(m + h * t)).sum::<f64>() * h
    };
    if lo >= 0.0 || hi <= 0.0 {
        return gauss(lo, hi, &|d| strip_line_influence(xl, d));
    }
    let log_part = |d: f64| 2.0 * ((4.0 * xl / d.abs()).ln() - 1.0);
    let rest = |d: f64| strip_line_influence(xl, d) - log_part(d);
    // ∫_0^c 2 (ln(4 xl / d) - 1) dd = 2 c ln(4 xl / c).
    let closed = |c: f64| 2.0 * c * (4.0 * xl / c).ln();
    closed(-lo) + closed(hi) + gauss(lo, 0.0, &rest) + gauss(0.0, hi, &rest)
}

/// Where the overlap falls to zero between samples `i` (inside) and `k` (outside),
/// interpolated linearly.
fn crossing(s: impl Fn(usize) -> f64, h: &[f64], i: usize, k: usize) -> f64 {
    let t = h[i] / (h[i] - h[k]);
    s(i) + t * (s(k) - s(i))
}

impl Interpenetration<'_> {
    fn validate(&self) -> Result<()> {
        finite("s0", self.s0)?;
        positive("ds", self.ds)?;
        if self.depth.len() != self.curvature.len() {
            return Err(ContactError::LengthMismatch {
                name: "curvature",
                found: self.curvature.len(),
                expected: self.depth.len(),
            });
        }
        if self.depth.len() < 3 {
            return Err(ContactError::InvalidArgument {
                name: "depth",
                value: self.depth.len() as f64,
                reason: "needs at least 3 samples across the region",
            });
        }
        for (k, (&h, &a)) in self.depth.iter().zip(self.curvature).enumerate() {
            if !h.is_finite() {
                return Err(crate::error::at_index(
                    ContactError::InvalidArgument {
                        name: "depth",
                        value: h,
                        reason: "must be finite",
                    },
                    k,
                ));
            }
            if !(a.is_finite() && a > 0.0) {
                return Err(crate::error::at_index(
                    ContactError::InvalidArgument {
                        name: "curvature",
                        value: a,
                        reason: "the longitudinal curvature must be positive and finite",
                    },
                    k,
                ));
            }
        }
        Ok(())
    }

    /// The humps of the rigid overlap's connected range around its deepest sample.
    fn humps(&self) -> Result<Vec<Hump>> {
        let h = self.depth;
        let (m, &hm) = h
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .unwrap_or((0, &0.0));
        if hm <= 0.0 {
            return Ok(Vec::new());
        }
        let open = || ContactError::OutOfRange {
            what: "non-Hertzian contact",
            reason: "the overlap reaches the end of the sampled section: sample a wider one",
        };
        let lo = (0..m).rev().find(|&k| h[k] <= 0.0).ok_or_else(open)?;
        let hi = (m + 1..h.len()).find(|&k| h[k] <= 0.0).ok_or_else(open)?;
        let s = |k: usize| self.s0 + k as f64 * self.ds;
        let whole = Hump {
            first: lo + 1,
            last: hi - 1,
            s_lo: crossing(s, h, lo + 1, lo),
            s_hi: crossing(s, h, hi - 1, hi),
        };
        let mut out = Vec::new();
        split_at_valleys(h, &s, whole, &mut out);
        Ok(out)
    }
}

/// Samples `first..=last` of a region (all overlapping) that form one patch, and its
/// lateral ends: the overlap's zero crossings, or the valley where it meets the next hump.
#[derive(Debug, Clone, Copy)]
struct Hump {
    first: usize,
    last: usize,
    s_lo: f64,
    s_hi: f64,
}

/// A valley between two humps separates them where it lies below this share of the
/// lower hump's depth: about where their virtual patches (ε ≈ 0.5) part. Above it they
/// count as one patch. (The method solves separate patches on their own, so the carried
/// load changes where the valley crosses the share.)
const VALLEY_SHARE: f64 = 0.5;

/// Split `hump` at its deepest significant valley, recursively, into `out` (in order).
fn split_at_valleys(h: &[f64], s: &impl Fn(usize) -> f64, hump: Hump, out: &mut Vec<Hump>) {
    let mut best: Option<(usize, f64)> = None;
    for v in hump.first + 1..hump.last {
        if !(h[v] <= h[v - 1] && h[v] < h[v + 1]) {
            continue;
        }
        let left = h[hump.first..v].iter().cloned().fold(f64::MIN, f64::max);
        let right = h[v + 1..=hump.last]
            .iter()
            .cloned()
            .fold(f64::MIN, f64::max);
        let lower = left.min(right);
        if h[v] < VALLEY_SHARE * lower && best.is_none_or(|(_, d)| h[v] / lower < d) {
            best = Some((v, h[v] / lower));
        }
    }
    match best {
        None => out.push(hump),
        Some((v, _)) => {
            let left = Hump {
                last: v,
                s_hi: s(v),
                ..hump
            };
            let right = Hump {
                first: v,
                s_lo: s(v),
                ..hump
            };
            split_at_valleys(h, s, left, out);
            split_at_valleys(h, s, right, out);
        }
    }
}

/// The humps of a region's overlap around its deepest point: the lateral ends of each (the
/// overlap's zero crossings, or the valley it shares with the next hump).
pub fn hump_ends(region: &Interpenetration) -> Result<Vec<[f64; 2]>> {
    region.validate()?;
    Ok(region
        .humps()?
        .into_iter()
        .map(|h| [h.s_lo, h.s_hi])
        .collect())
}

/// Solve the normal problem of one region at its sampled interpenetration: its patches
/// (strips of the virtual overlap of each hump of the overlap), their pressures and
/// forces; none where the surfaces do not overlap.
pub fn normal_patch(region: &Interpenetration, elastic: &Elastic) -> Result<Vec<NormalPatch>> {
    region.validate()?;
    let e_star = elastic.contact_modulus()?;
    region
        .humps()?
        .into_iter()
        .map(|hump| hump_patch(region, hump, elastic, e_star))
        .collect()
}

/// The patch of one hump.
fn hump_patch(
    region: &Interpenetration,
    hump: Hump,
    elastic: &Elastic,
    e_star: f64,
) -> Result<NormalPatch> {
    let (h, ds) = (region.depth, region.ds);
    let s = |k: usize| region.s0 + k as f64 * ds;
    let range = hump.first..=hump.last;
    let m = range
        .clone()
        .max_by(|&i, &j| h[i].total_cmp(&h[j]))
        .unwrap_or(hump.first);
    let delta = h[m];
    // The equivalent Hertz problem: the longitudinal curvature at the deepest point, and
    // the lateral curvature of the parabola with the hump's depth and overlap width.
    let width = hump.s_hi - hump.s_lo;
    let centre = 0.5 * (hump.s_lo + hump.s_hi);
    let curvature_a = region.curvature[m];
    let curvature_b = 4.0 * delta / (width * width);
    let shape = HertzShape::new(curvature_a, curvature_b, elastic)?;
    let n_hertz = (delta / shape.approach_coef).powf(1.5);
    let (a_h, b_h) = (shape.a_coef * n_hertz.cbrt(), shape.b_coef * n_hertz.cbrt());
    // Share of the depth that the contact keeps (the virtual penetration): Hertz's own
    // A a²/δ at the centre and B b²/δ at the lateral ends, in between a parabola, so that
    // a Hertzian gap gives the Hertz ellipse exactly (the ellipticity correction of the
    // Kik–Piotrowski method).
    let eps_x = curvature_a * a_h * a_h / delta;
    let eps_y = curvature_b * b_h * b_h / delta;
    let mut strips = NormalPatch {
        ds,
        approach: delta,
        equivalent: EquivalentEllipse {
            curvature_a,
            curvature_b,
            a: a_h,
            b: b_h,
            centre,
        },
        ..NormalPatch::default()
    };
    // Pressure shape per strip: sqrt of the virtual overlap times the curvature, which is
    // x_l A (the peak of a plane strip of half-length x_l) and, for a constant A, makes the
    // pressure sqrt(virtual overlap); in the Hertz limit p0 sqrt(1 - x²/a² - y²/b²).
    let virtual_depth = |k: usize| {
        let t = (s(k) - centre) / b_h;
        let eps = (eps_x - (eps_x - eps_y) * t * t).clamp(0.0, 1.0);
        h[k] - (1.0 - eps) * delta
    };
    // Over the whole section: the strips take the hump's samples, the edges may cross
    // into the neighbouring samples.
    let vd: Vec<f64> = (0..h.len()).map(virtual_depth).collect();
    let mut shape_peak = Vec::new();
    let mut inside = Vec::new();
    for k in range.clone() {
        let hv = vd[k];
        if hv <= 0.0 {
            continue;
        }
        let ak = region.curvature[k];
        inside.push(k);
        strips.s.push(s(k));
        strips.half_length.push((hv / ak).sqrt());
        shape_peak.push((hv * ak).sqrt());
    }
    if strips.s.is_empty() {
        // A hump narrower than a sample: too coarse a section.
        return Err(ContactError::OutOfRange {
            what: "non-Hertzian contact",
            reason: "the contact patch is narrower than the section's sample spacing",
        });
    }
    // The point of the elastic condition: the deepest virtual overlap.
    let (jc, _) = shape_peak
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .unwrap_or((0, &0.0));
    let sc = strips.s[jc];
    let depth_c = h[inside[jc]];
    // Surface displacement there, per unit shape peak: ∑ over strips.
    let mut displacement = 0.0;
    for (j, (&sj, &xl)) in strips.s.iter().zip(&strips.half_length).enumerate() {
        let (lo, hi) = (sj - 0.5 * ds - sc, sj + 0.5 * ds - sc);
        displacement += shape_peak[j] * strip_influence(xl, lo, hi);
    }
    displacement /= PI * e_star;
    // The surfaces close the overlap at that point: their displacements add to its depth.
    let scale = depth_c / displacement;
    let (mut force, mut moment, mut area) = (0.0, 0.0, 0.0);
    for (j, &sj) in strips.s.iter().enumerate() {
        let p = scale * shape_peak[j];
        let xl = strips.half_length[j];
        let f = 0.5 * PI * p * xl * ds;
        force += f;
        moment += f * sj;
        area += 2.0 * xl * ds;
        strips.peak_pressure.push(p);
        strips.max_pressure = strips.max_pressure.max(p);
    }
    // The lateral extent between the virtual overlap's outermost zero crossings (or the
    // hump's valley end, where the virtual overlap reaches it).
    let (first, last) = (inside[0], inside[inside.len() - 1]);
    let left = if first > hump.first {
        crossing(s, &vd, first, first - 1)
    } else {
        hump.s_lo.max(s(first) - 0.5 * ds)
    };
    let right = if last < hump.last {
        crossing(s, &vd, last, last + 1)
    } else {
        hump.s_hi.min(s(last) + 0.5 * ds)
    };
    strips.normal_force = force;
    strips.area = area;
    strips.centre = moment / force;
    strips.width = right - left;
    strips.left = left;
    Ok(strips)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ∫ sqrt(1 - x²/xl²)/sqrt(x² + d²) dx by brute force.
    fn brute(xl: f64, d: f64) -> f64 {
        let n = 200_000;
        (0..n)
            .map(|i| {
                let x = -xl + (i as f64 + 0.5) * 2.0 * xl / n as f64;
                (1.0 - x * x / (xl * xl)).max(0.0).sqrt() / (x * x + d * d).sqrt()
            })
            .sum::<f64>()
            * 2.0
            * xl
            / n as f64
    }

    #[test]
    fn line_influence_is_the_integral() {
        for (xl, d) in [(6e-3, 1e-3), (6e-3, 6e-3), (2e-3, 2e-2)] {
            let (a, b) = (strip_line_influence(xl, d), brute(xl, d));
            assert!((a - b).abs() < 1e-6 * b, "{a} {b}");
        }
        // Far away: the strip's load over the distance, π xl / (2 d).
        let (xl, d) = (1e-3, 1.0);
        let far = strip_line_influence(xl, d);
        assert!((far - PI * xl / (2.0 * d)).abs() < 1e-6 * far);
    }

    #[test]
    fn singular_strip_integral_converges() {
        // ∫_{-h}^{h} of the line influence against a fine midpoint sum that skips d = 0.
        let (xl, h) = (5e-3, 2e-4);
        let n = 20_000;
        let sum: f64 = (0..n)
            .map(|i| strip_line_influence(xl, -h + (i as f64 + 0.5) * 2.0 * h / n as f64))
            .sum::<f64>()
            * 2.0
            * h
            / n as f64;
        let q = strip_influence(xl, -h, h);
        assert!((q - sum).abs() < 1e-4 * sum, "{q} {sum}");
    }
}
