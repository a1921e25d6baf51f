//! The wear on a non-elliptic patch: the strips of the patch's own normal solution
//! ([`crate::nonhertz`]) in place of the Hertz ellipse's, run through the same kernel
//! (FASTSIM's sweep for each strip's frictional work, each strip's exact 2-D solution for
//! where and at what slip velocity that work is done).

use super::*;
use crate::fastsim::Strip;
use crate::kalker::coefficients_for_ratio;
use crate::nonhertz::NormalPatch;

/// Nodes of a [`PatchShape`] across its lateral extent, both edges included. Half-lengths
/// and pressures are interpolated between them as squares, which is exact for the
/// ellipse's `1 - y²/b²` up to the nodes' spacing (1/40 of the width; the wear grid's
/// default 20 strips see each strip's values from two or three nodes).
pub const SHAPE_NODES: usize = 41;

/// Values in one row of a flattened shape table ([`PatchShape::to_row`]).
pub const SHAPE_ROW: usize = 4 + 2 * SHAPE_NODES;

/// One non-Hertzian patch as the wear reads it, at the normal force `load`.
///
/// The patch extends laterally from `lo` to `hi` (m), measured along the wheel profile
/// from its pressure centre, positive in the profile coordinate's direction (towards the
/// field side); at [`SHAPE_NODES`] equally spaced points from `lo` to `hi` it has the
/// half-length of its strip along the rolling direction and the strip's peak pressure
/// (the pressure is semi-elliptic along each strip), both 0 at the edges. `area` is the
/// patch's contact area. At another normal force N the patch is scaled as a Hertz patch
/// is: lengths and pressures by (N / load)^(1/3), the area by its square (the contact
/// table's force law and ellipse scale alike; exact for a Hertzian gap, right at `load`
/// for a conformal one).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PatchShape {
    /// Normal force of the shape, N (0: no patch).
    pub load: f64,
    /// Lateral extent from the pressure centre, m (`lo < 0 < hi`).
    pub lo: f64,
    pub hi: f64,
    /// Contact area, m².
    pub area: f64,
    /// Strip half-lengths at the nodes, m.
    pub half_length: [f64; SHAPE_NODES],
    /// Peak pressures at the nodes, Pa.
    pub pressure: [f64; SHAPE_NODES],
}

impl Default for PatchShape {
    fn default() -> Self {
        Self {
            load: 0.0,
            lo: 0.0,
            hi: 0.0,
            area: 0.0,
            half_length: [0.0; SHAPE_NODES],
            pressure: [0.0; SHAPE_NODES],
        }
    }
}

impl PatchShape {
    /// The shape of a normal solution. `direction` is +1 where the wheel-profile
    /// coordinate grows with the patch's lateral coordinate `s`, -1 where it falls.
    pub fn from_patch(patch: &NormalPatch, direction: f64) -> Result<Self> {
        positive("normal_force", patch.normal_force)?;
        positive("width", patch.width)?;
        positive("area", patch.area)?;
        if direction != 1.0 && direction != -1.0 {
            return Err(ContactError::InvalidArgument {
                name: "direction",
                value: direction,
                reason: "must be +1 or -1",
            });
        }
        let (left, right) = (patch.left, patch.left + patch.width);
        // The strips' squared values at their centres, with 0 at both edges, on a
        // polyline in s (strips that the virtual overlap leaves out inside the patch
        // count as 0: the patch's interior gaps stay open).
        let mut pts: Vec<(f64, f64, f64)> = Vec::with_capacity(patch.s.len() + 2);
        pts.push((left, 0.0, 0.0));
        let mut prev = left;
        for (j, &s) in patch.s.iter().enumerate() {
            if s - prev > 1.5 * patch.ds && j > 0 {
                pts.push((prev + 0.5 * patch.ds, 0.0, 0.0));
                pts.push((s - 0.5 * patch.ds, 0.0, 0.0));
            }
            let (a, p) = (patch.half_length[j], patch.peak_pressure[j]);
            pts.push((s.clamp(left, right), a * a, p * p));
            prev = s;
        }
        pts.push((right, 0.0, 0.0));
        let mut shape = Self {
            load: patch.normal_force,
            lo: left - patch.centre,
            hi: right - patch.centre,
            area: patch.area,
            ..Self::default()
        };
        let mut seg = 0;
        for k in 0..SHAPE_NODES {
            let s = left + patch.width * k as f64 / (SHAPE_NODES - 1) as f64;
            while seg + 2 < pts.len() && pts[seg + 1].0 <= s {
                seg += 1;
            }
            let (s0, a0, p0) = pts[seg];
            let (s1, a1, p1) = pts[seg + 1];
            let f = if s1 > s0 {
                ((s - s0) / (s1 - s0)).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let edge = k == 0 || k == SHAPE_NODES - 1;
            if !edge {
                shape.half_length[k] = (a0 + f * (a1 - a0)).max(0.0).sqrt();
                shape.pressure[k] = (p0 + f * (p1 - p0)).max(0.0).sqrt();
            }
        }
        if direction < 0.0 {
            (shape.lo, shape.hi) = (-shape.hi, -shape.lo);
            shape.half_length.reverse();
            shape.pressure.reverse();
        }
        shape.validate()?;
        Ok(shape)
    }

    /// The shape as one row of a table: load, lo, hi, area, the half-lengths, the
    /// pressures ([`SHAPE_ROW`] values).
    pub fn to_row(&self) -> [f64; SHAPE_ROW] {
        let mut row = [0.0; SHAPE_ROW];
        row[..4].copy_from_slice(&[self.load, self.lo, self.hi, self.area]);
        row[4..4 + SHAPE_NODES].copy_from_slice(&self.half_length);
        row[4 + SHAPE_NODES..].copy_from_slice(&self.pressure);
        row
    }

    /// The shape of a row written by [`PatchShape::to_row`], checked (errors name the
    /// field; `row` must hold [`SHAPE_ROW`] values).
    pub fn from_row(row: &[f64]) -> Result<Self> {
        if row.len() != SHAPE_ROW {
            return Err(ContactError::LengthMismatch {
                name: "shape row",
                found: row.len(),
                expected: SHAPE_ROW,
            });
        }
        let mut s = Self {
            load: row[0],
            lo: row[1],
            hi: row[2],
            area: row[3],
            ..Self::default()
        };
        s.half_length.copy_from_slice(&row[4..4 + SHAPE_NODES]);
        s.pressure.copy_from_slice(&row[4 + SHAPE_NODES..]);
        s.validate()?;
        Ok(s)
    }

    /// Check: a load >= 0; with a load, `lo < 0 < hi`, a positive area, and node values
    /// finite, >= 0 and not all 0.
    pub fn validate(&self) -> Result<()> {
        if !(self.load.is_finite() && self.load >= 0.0) {
            return Err(ContactError::InvalidArgument {
                name: "shape load",
                value: self.load,
                reason: "must be finite and >= 0 (0: no patch)",
            });
        }
        if self.load == 0.0 {
            return Ok(());
        }
        finite("shape lo", self.lo)?;
        finite("shape hi", self.hi)?;
        if !(self.lo < 0.0 && self.hi > 0.0) {
            return Err(ContactError::InvalidArgument {
                name: "shape lo",
                value: self.lo,
                reason: "the pressure centre must lie inside the patch (lo < 0 < hi)",
            });
        }
        positive("shape area", self.area)?;
        for (name, v) in [
            ("shape half_length", &self.half_length),
            ("shape pressure", &self.pressure),
        ] {
            if let Some(&bad) = v.iter().find(|x| !(x.is_finite() && **x >= 0.0)) {
                return Err(ContactError::InvalidArgument {
                    name,
                    value: bad,
                    reason: "must be finite and >= 0",
                });
            }
            if v.iter().all(|&x| x == 0.0) {
                return Err(ContactError::InvalidArgument {
                    name,
                    value: 0.0,
                    reason: "a patch needs a strip of positive length and pressure",
                });
            }
        }
        Ok(())
    }

    /// Value of `nodes` at fraction `t` of the extent, interpolated as a square.
    #[inline]
    fn at(nodes: &[f64; SHAPE_NODES], t: f64) -> f64 {
        let x = t * (SHAPE_NODES - 1) as f64;
        let i = (x as usize).min(SHAPE_NODES - 2);
        let f = x - i as f64;
        let (a, b) = (nodes[i] * nodes[i], nodes[i + 1] * nodes[i + 1]);
        (a + f * (b - a)).max(0.0).sqrt()
    }
}

/// The patch of one sample: the shape at the sample's normal force, resampled into the
/// wear grid's `ny` strips of equal width (into `scratch`), and its FASTSIM problem with
/// the flexibilities of the ellipse of the patch's area and width. Returns the problem
/// and the strip width. Allocation-free.
pub(super) fn shape_problem(
    shape: &PatchShape,
    s: &PatchSample,
    lateral_sign: f64,
    set: &WearSettings,
    scratch: &mut Scratch,
) -> Result<(Problem, f64)> {
    positive("speed", s.speed)?;
    let n = positive("normal_force", s.normal_force)?;
    let creep = [
        finite("xi", s.xi)?,
        finite("eta", s.eta)?,
        finite("phi", s.phi)?,
    ];
    let scale = (n / shape.load).cbrt();
    let (lo, hi) = (shape.lo * scale, shape.hi * scale);
    let ny = set.grid.ny;
    let width = (hi - lo) / ny as f64;
    let mut load = 0.0;
    for j in 0..ny {
        let t = (j as f64 + 0.5) / ny as f64;
        let a = scale * PatchShape::at(&shape.half_length, t);
        let p = scale * PatchShape::at(&shape.pressure, t);
        let offset = lo + t * (hi - lo);
        scratch.offset[j] = offset;
        scratch.strips[j] = Strip {
            y: lateral_sign * offset,
            half_length: a,
            width,
            bound_peak: p, // the pressure peak until normalised below
        };
        load += 0.5 * PI * a * p * width;
    }
    if load.is_nan() || load <= 0.0 {
        return Err(ContactError::OutOfRange {
            what: "patch shape",
            reason: "no strip of the resampled patch carries load: too few strips",
        });
    }
    // The pressure integrates to exactly N on the strips, as on the ellipse's grid.
    let norm = n / load;
    for st in &mut scratch.strips[..ny] {
        st.bound_peak *= norm;
    }
    let b = 0.5 * (hi - lo);
    let a = shape.area * scale * scale / (PI * b);
    let c = coefficients_for_ratio(a / b, poisson("poisson", set.poisson)?);
    let p = Problem::from_coefficients(
        a,
        b,
        n,
        creep,
        positive("friction", set.mu)?,
        positive("shear_modulus", set.shear_modulus)?,
        [c.c11, c.c22, c.c23],
        set.bound,
    );
    Ok((p, width))
}

/// The wear kernel on the strips [`shape_problem`] left in `scratch` (the
/// [`SlipModel::Carter`] slip): per-strip passage depth into `scratch.depth`, region
/// depths into `scratch.regions`. Allocation-free.
pub(super) fn shape_into(
    p: &Problem,
    width: f64,
    speed: f64,
    set: &WearSettings,
    quad: &Quadrature,
    scratch: &mut Scratch,
) -> Result<PatchTotals> {
    // (Only the carter slip model: `WearSamples::check` refuses the others.)
    let (nx, ny) = (quad.nx, quad.ny);
    // FASTSIM's bound along each strip: the shape G(u) of `set.bound`, the whole carrying
    // μN. Elliptic: μ p itself. Parabolic: its peak on strip j proportional to a_j p_j,
    // which for a Kik–Piotrowski strip is its virtual penetration (the pressure of
    // Kalker's simplified theory); on an ellipse this is Kalker's own
    // g0 (1 - x²/a² - y²/b²).
    let g_sum = quad.bound_x; // Σ_i G(u_i) over a strip's cells
    let mut a_max: f64 = 0.0;
    let mut a2p = 0.0;
    for j in 0..ny {
        let st = scratch.strips[j];
        scratch.pressure[j] = st.bound_peak;
        a_max = a_max.max(st.half_length);
        a2p += st.half_length * st.half_length * st.bound_peak;
    }
    let to_bound = match set.bound {
        TractionBound::Elliptic => p.mu * 0.5 * PI * nx as f64 / (2.0 * g_sum),
        TractionBound::Parabolic => {
            let c = p.mu * p.normal_force * nx as f64 / (2.0 * g_sum * width * a2p);
            for st in &mut scratch.strips[..ny] {
                st.bound_peak *= st.half_length;
            }
            c
        }
    };
    let strips = &scratch.strips;
    let work = &mut scratch.work[..ny];
    work.fill(0.0);
    let forces = p
        .sweep_strips(
            ny,
            nx,
            |j| Strip {
                bound_peak: to_bound * strips[j].bound_peak,
                ..strips[j]
            },
            |_, c| {
                work[c.strip] -=
                    (c.px * (p.xi - p.phi * c.y) + c.py * (p.eta + p.phi * c.x)) * c.area;
            },
        )
        .checked()?;
    scratch.regions[..4 * ny].fill(0.0);
    for j in 0..ny {
        let st = scratch.strips[j];
        let strip = CarterStrip {
            half_length: st.half_length,
            pressure: scratch.pressure[j],
            creepage: (p.xi - p.phi * st.y, p.eta),
            slope: (0.0, p.phi),
            lateral_scale: (st.half_length / a_max).powf(CARTER_LATERAL_EXPONENT),
        };
        let e = (scratch.work[j] / width).max(0.0);
        let regions = &mut scratch.regions[4 * j..4 * j + 4];
        scratch.depth[j] = strip_depth(&strip, e, p.mu, speed, set, regions);
    }
    finish(p, set, quad, scratch, forces)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hertz::{Elastic, HertzShape};
    use crate::nonhertz::{normal_patch, Interpenetration};

    /// The non-Hertzian normal solution of the Hertzian gap A x² + B s² under `load`,
    /// sampled with 801 points over 1.5 overlap widths; and the Hertz ellipse (a, b).
    fn hertzian_patch(a_curv: f64, b_curv: f64, load: f64) -> (NormalPatch, f64, f64) {
        let elastic = Elastic::default();
        let hz = HertzShape::new(a_curv, b_curv, &elastic)
            .unwrap()
            .at_force(load)
            .unwrap();
        let n = 801;
        let half = 1.5 * (hz.approach / b_curv).sqrt();
        let ds = 2.0 * half / (n - 1) as f64;
        let depth: Vec<f64> = (0..n)
            .map(|k| {
                let s = -half + k as f64 * ds;
                hz.approach - b_curv * s * s
            })
            .collect();
        let curvature = vec![a_curv; n];
        let region = Interpenetration {
            s0: -half,
            ds,
            depth: &depth,
            curvature: &curvature,
        };
        let p = normal_patch(&region, &elastic).unwrap().remove(0);
        (p, hz.a, hz.b)
    }

    fn settings(bound: TractionBound, law: WearLaw) -> WearSettings {
        WearSettings {
            law,
            hardness: WHEEL_HARDNESS,
            mu: 0.3,
            shear_modulus: 8.0e10,
            poisson: 0.28,
            bound,
            grid: Grid { nx: 40, ny: 40 },
            slip_model: SlipModel::Carter,
        }
    }

    /// One sample's wear on a fine profile grid, with or without its shape.
    fn one(
        a: f64,
        b: f64,
        n: f64,
        creep: [f64; 3],
        sign: f64,
        shape: Option<&PatchShape>,
        set: &WearSettings,
    ) -> WearAccumulation {
        let table: Vec<PatchShape> = shape.into_iter().copied().collect();
        let index = [if shape.is_some() { 0 } else { -1 }];
        let samples = WearSamples {
            normal_force: &[n],
            a: &[a],
            b: &[b],
            xi: &[creep[0]],
            eta: &[creep[1]],
            phi: &[creep[2]],
            speed: &[83.3],
            position: &[0.0],
            radius: &[0.43],
            duration: &[1e-3],
            lateral_sign: &[sign],
            shapes: Some(ShapeSamples {
                table: &table,
                index: &index,
            }),
        };
        let grid = ProfileGrid {
            s0: -0.02,
            ds: 2e-4,
            n: 201,
        };
        wear_accumulate(&samples, set, &grid).unwrap()
    }

    #[test]
    fn hertzian_shape_wears_as_the_ellipse() {
        // A tread contact (b > a) and a flange-like one (b < a), each at its reference
        // load and at 1.7 times it (the shape scaled as N^(1/3)).
        for (a_curv, b_curv) in [(1.087, 1.667), (1.087, 0.25)] {
            let load = 80e3;
            let (patch, a0, b0) = hertzian_patch(a_curv, b_curv, load);
            let shape = PatchShape::from_patch(&patch, 1.0).unwrap();
            for n in [load, 1.7 * load] {
                let k = (n / load).cbrt();
                let (a, b) = (a0 * k, b0 * k);
                for creep in [[1e-3, 0.0, 0.0], [0.0, -8e-4, 0.0], [5e-4, 2e-4, 0.4]] {
                    for (sign, bound) in [
                        (1.0, TractionBound::Elliptic),
                        (-1.0, TractionBound::Elliptic),
                        (1.0, TractionBound::Parabolic),
                        (-1.0, TractionBound::Parabolic),
                    ] {
                        let set = settings(bound, WearLaw::Archard(JendelMap::paper()));
                        let e = one(a, b, n, creep, sign, None, &set);
                        let s = one(a, b, n, creep, sign, Some(&shape), &set);
                        // Claimed: the volume within 0.5 % and the depth profile and each
                        // region's volume within 1 % of the peak and the total (measured
                        // at most 0.1 % and 0.16 %).
                        let rel = (s.volume - e.volume).abs() / e.volume;
                        assert!(rel < 5e-3, "{a_curv} {creep:?} {sign} volume {rel}");
                        let peak = e.depth.iter().cloned().fold(0.0, f64::max);
                        let worst = e
                            .depth
                            .iter()
                            .zip(&s.depth)
                            .map(|(x, y)| (x - y).abs())
                            .fold(0.0, f64::max);
                        assert!(
                            worst < 1e-2 * peak,
                            "{a_curv} {creep:?} {sign} depth {}",
                            worst / peak
                        );
                        // The map's regions see the same slip: each region's volume alike.
                        for r in 0..4 {
                            let sum = |w: &WearAccumulation| -> f64 {
                                w.region_depth[r * 201..(r + 1) * 201].iter().sum()
                            };
                            let total: f64 = (0..4)
                                .map(|q| e.region_depth[q * 201..(q + 1) * 201].iter().sum::<f64>())
                                .sum();
                            assert!((sum(&s) - sum(&e)).abs() < 1e-2 * total, "region {r}");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn full_sliding_is_archard_on_any_shape() {
        // Two humps of different widths in one patch (a conformal, non-elliptic shape):
        // in full sliding the frictional work is μN|w| whatever the shape, and a constant
        // K wears the volume K N |w| / H per metre rolled (Archard) to round-off.
        let mut shape = PatchShape {
            load: 60e3,
            lo: -6e-3,
            hi: 9e-3,
            area: 1.2e-4,
            ..PatchShape::default()
        };
        for k in 1..SHAPE_NODES - 1 {
            let t = k as f64 / (SHAPE_NODES - 1) as f64;
            let bump = (std::f64::consts::PI * t).sin() * (1.0 + 0.6 * (5.0 * t).sin());
            shape.half_length[k] = 5e-3 * bump.abs().sqrt();
            shape.pressure[k] = 9e8 * bump.abs().sqrt();
        }
        shape.validate().unwrap();
        let k = 1e-3;
        let set = settings(
            TractionBound::Parabolic,
            WearLaw::Archard(JendelMap::constant(k)),
        );
        // Pure creepages exactly; combined ones within 0.5 %: where L1 != L2 the
        // traction of the first, saturating cells points along the stick rate, not
        // quite along the slip (FASTSIM's own behaviour; measured 0.3 % low).
        for (creep, tol) in [
            ([0.2f64, 0.0, 0.0], 1e-9),
            ([0.0, 0.3, 0.0], 1e-9),
            ([-0.15, 0.1, 0.0], 5e-3),
        ] {
            let w = (creep[0] * creep[0] + creep[1] * creep[1]).sqrt();
            let r = one(1e-3, 1e-3, 45e3, creep, 1.0, Some(&shape), &set);
            let rolled = 83.3 * 1e-3;
            let expected = k * 45e3 * w / WHEEL_HARDNESS * rolled;
            let rel = (r.volume - expected).abs() / expected;
            assert!(rel < tol, "{creep:?} {rel}");
            // All of it on the grid, where the strips are: within the scaled extent.
            let scale = (45e3f64 / 60e3).cbrt();
            let (lo, hi) = (shape.lo * scale, shape.hi * scale);
            for (i, &d) in r.depth.iter().enumerate() {
                let s = -0.02 + i as f64 * 2e-4;
                if s < lo - 2e-4 || s > hi + 2e-4 {
                    assert_eq!(d, 0.0, "wear outside the patch at {s}");
                }
            }
        }
    }

    #[test]
    fn mirrored_shape_mirrors_the_wear() {
        // The patch mirrored along the profile with the contact frame's y flipped: the
        // same contact seen from the other wheel. The wear is the mirror image.
        let (patch, a, b) = hertzian_patch(1.087, 0.6, 70e3);
        let mut p = patch.clone();
        // Make it asymmetric: thin the strips on one side.
        for (j, s) in p.s.iter().enumerate() {
            if *s > p.centre {
                p.half_length[j] *= 0.7;
            }
        }
        let right = PatchShape::from_patch(&p, 1.0).unwrap();
        let left = PatchShape::from_patch(&p, -1.0).unwrap();
        let set = settings(
            TractionBound::Parabolic,
            WearLaw::Archard(JendelMap::paper()),
        );
        let creep = [6e-4, 3e-4, 0.5];
        let r = one(a, b, 70e3, creep, 1.0, Some(&right), &set);
        let l = one(a, b, 70e3, creep, -1.0, Some(&left), &set);
        let n = r.depth.len();
        for i in 0..n {
            let (x, y) = (r.depth[i], l.depth[n - 1 - i]);
            assert!((x - y).abs() <= 1e-12 * r.depth.iter().cloned().fold(0.0, f64::max));
        }
        assert!((r.volume - l.volume).abs() < 1e-12 * r.volume);
    }

    #[test]
    fn bad_shapes_are_refused() {
        let (patch, _, _) = hertzian_patch(1.087, 1.667, 80e3);
        let good = PatchShape::from_patch(&patch, 1.0).unwrap();
        assert!(PatchShape::from_row(&good.to_row()).is_ok());
        let mut row = good.to_row();
        row[1] = 1e-3; // the centre outside the patch
        assert!(PatchShape::from_row(&row).is_err());
        let mut row = good.to_row();
        row[10] = f64::NAN;
        assert!(PatchShape::from_row(&row).is_err());
        assert!(PatchShape::from_row(&row[..10]).is_err());
        assert!(PatchShape::from_patch(&patch, 0.0).is_err());
    }
}
