//! The profiles' overlap at a solved pose, region by region, sampled in each region's
//! tangent plane: the input of the non-Hertzian contact ([`crate::nonhertz`]).
//!
//! At zero yaw the lowest line of the wheel (the bottom of each of its circles) lies in
//! the plane of the axle, so the overlap of a wheel and its rail is that of two curves in
//! the cross-section. Pressing the wheelset down by a vertical approach makes the wheel
//! curve cut into the rail's: each connected range of lateral positions where it lies
//! below is one region, a lens between the curves' two crossings. The region's tangent
//! plane lies at its deepest point, at the mean of the two surfaces' slope angles there;
//! its overlap h(s) is measured along the normal of that plane, at points s along it. A
//! lens with humps is one region per hump, each in the plane of its own deepest point.

use super::*;
use crate::hertz::{Elastic, HertzShape};
use crate::nonhertz::{hump_ends, normal_patch, Interpenetration, NormalPatch};

/// The overlap of one region, sampled across its tangent plane.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RegionSection {
    /// Lateral coordinate of the first sample along the tangent (m), from the plane's
    /// origin, positive towards the field side; and the spacing.
    pub s0: f64,
    pub ds: f64,
    /// Overlap along the normal, m (positive inside the lens).
    pub depth: Vec<f64>,
    /// Longitudinal relative curvature, 1/m: the wheel circle's, seen along the normal.
    pub curvature: Vec<f64>,
    /// Wheel- and rail-profile positions (their own y_w, y_r) under each sample, m.
    pub wheel_y: Vec<f64>,
    pub rail_y: Vec<f64>,
    /// Rolling radius of the wheel under each sample, m.
    pub rolling_radius: Vec<f64>,
    /// The plane's origin in the track frame, (Y, Z), m: midway between the wheel and
    /// the rail at the region's deepest point.
    pub origin: [f64; 2],
    /// Angle of the tangent plane, rad: the contact angle, positive towards the flange.
    pub contact_angle: f64,
}

impl RegionSection {
    /// The overlap as the non-Hertzian solver reads it.
    pub fn interpenetration(&self) -> Interpenetration<'_> {
        Interpenetration {
            s0: self.s0,
            ds: self.ds,
            depth: &self.depth,
            curvature: &self.curvature,
        }
    }

    /// Track-frame point (Y, Z) at tangent-plane coordinate `s` of wheel `side` (0 left,
    /// 1 right), m.
    pub fn track_point(&self, s: f64, side: usize) -> [f64; 2] {
        let sign = if side == 0 { 1.0 } else { -1.0 };
        let (sg, cg) = self.contact_angle.sin_cos();
        [self.origin[0] + sign * s * cg, self.origin[1] + s * sg]
    }

    /// Interpolated value of `field` (one of this section's per-sample vectors) at `s`.
    pub fn at(&self, field: &[f64], s: f64) -> f64 {
        let t = ((s - self.s0) / self.ds).clamp(0.0, (field.len() - 1) as f64);
        let i = (t as usize).min(field.len() - 2);
        let f = t - i as f64;
        field[i] + f * (field[i + 1] - field[i])
    }
}

/// One non-Hertzian patch of a wheel: its section and its normal solution.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionPatch {
    pub section: RegionSection,
    pub patch: NormalPatch,
}

/// Relative accuracy of the load that [`ContactGeometry::patches_at_load`] carries.
pub const LOAD_TOLERANCE: f64 = 1e-7;

/// A tangent plane in a side frame: its origin and unit tangent (Y, Z).
#[derive(Debug, Clone, Copy)]
struct Frame {
    origin: [f64; 2],
    t: [f64; 2],
}

impl Frame {
    /// Coordinate of point `p` along the tangent.
    fn along(&self, p: [f64; 2]) -> f64 {
        (p[0] - self.origin[0]) * self.t[0] + (p[1] - self.origin[1]) * self.t[1]
    }
}

/// Share of the lens's width sampled beyond each of its ends, so that the sampled
/// overlap is closed.
const END_MARGIN: f64 = 0.15;

/// Wheel-side data of the cross-section of side `side` (+1 left, -1 right) at a pose.
struct Section<'a> {
    g: &'a ContactGeometry,
    /// +1 left, -1 right.
    sign: f64,
    y: f64,
    cr: f64,
    sr: f64,
    zc: f64,
}

impl Section<'_> {
    /// Wheel point (Y, Z) of profile position y_w in the side frame, its derivative, the
    /// rolling radius and the downward radial direction (Y, Z).
    fn wheel(&self, yw: f64) -> ([f64; 2], [f64; 2], f64, [f64; 2]) {
        let [f, df, _] = self.g.wheel.eval(yw);
        let r = self.g.m.nominal_radius + f;
        let lat = self.g.taping_y + yw;
        let p = [
            self.y + lat * self.cr + r * self.sr,
            self.zc + lat * self.sr - r * self.cr,
        ];
        let d = [self.cr + df * self.sr, self.sr - df * self.cr];
        (p, d, r, [self.sr, -self.cr])
    }

    /// Height of the rail above the wheel point of profile position y_w (m; positive
    /// where they overlap), on the splines.
    fn vertical_overlap(&self, yw: f64) -> f64 {
        let (p, ..) = self.wheel(yw);
        let u = self.rail_under(p[0]);
        let rail = self.rail(u).0;
        if (rail[0] - p[0]).abs() > 1e-9 {
            return f64::NEG_INFINITY; // beside the rail head
        }
        rail[1] - p[1]
    }

    /// Rail parameter of the rail point at lateral position `y` (side frame).
    fn rail_under(&self, y: f64) -> f64 {
        let g = self.g;
        let (ca, sa) = (g.m.inclination.cos(), g.m.inclination.sin());
        let local = y - g.rail_shift_y;
        invert_rail(&g.rail, g.rail_range, ca, sa, local, g.lookup_u(local))
    }

    /// Rail point (Y, Z) of rail parameter u in the side frame and its derivative.
    fn rail(&self, u: f64) -> ([f64; 2], [f64; 2]) {
        let (ca, sa) = (self.g.m.inclination.cos(), self.g.m.inclination.sin());
        let [f, df, _] = self.g.rail.eval(u);
        (
            [
                self.g.rail_shift_y + u * ca - f * sa,
                self.g.rail_shift_z + u * sa + f * ca,
            ],
            [ca - df * sa, sa + df * ca],
        )
    }
}

/// Parameter t near `start` in `range` at which `point(t)` projects to `target` on the
/// unit vector `dir` from `origin` (Newton, the projection increasing with t).
fn project(
    point: impl Fn(f64) -> ([f64; 2], [f64; 2]),
    origin: [f64; 2],
    dir: [f64; 2],
    target: f64,
    start: f64,
    range: (f64, f64),
) -> Option<f64> {
    let mut t = start;
    for _ in 0..60 {
        let (p, d) = point(t);
        let f = (p[0] - origin[0]) * dir[0] + (p[1] - origin[1]) * dir[1] - target;
        let df = d[0] * dir[0] + d[1] * dir[1];
        if df <= 0.0 {
            return None;
        }
        let step = f / df;
        t = (t - step).clamp(range.0, range.1);
        if step.abs() < 1e-14 {
            return Some(t);
        }
    }
    None
}

impl ContactGeometry {
    /// The overlap regions of wheel `side` (0 left, 1 right) when the wheelset of the
    /// solved pose `pose` (zero yaw) is pressed down by `vertical_approach` (m), each
    /// sampled with `samples` points across its lens.
    pub fn overlap_regions(
        &self,
        pose: &WheelsetContact,
        side: usize,
        vertical_approach: f64,
        samples: usize,
    ) -> Result<Vec<RegionSection>> {
        if side > 1 {
            return Err(ContactError::InvalidArgument {
                name: "side",
                value: side as f64,
                reason: "must be 0 (left) or 1 (right)",
            });
        }
        finite("vertical_approach", vertical_approach)?;
        if pose.yaw != 0.0 {
            return Err(ContactError::InvalidArgument {
                name: "yaw",
                value: pose.yaw,
                reason: "the overlap sections are for poses at zero yaw",
            });
        }
        if !(8..=100_000).contains(&samples) {
            return Err(ContactError::InvalidArgument {
                name: "samples",
                value: samples as f64,
                reason: "must be 8 to 100000 samples across a region",
            });
        }
        let sign = if side == 0 { 1.0 } else { -1.0 };
        let roll = sign * pose.roll;
        let sec = Section {
            g: self,
            sign,
            y: sign * pose.y,
            cr: roll.cos(),
            sr: roll.sin(),
            zc: self.m.nominal_radius + pose.z - vertical_approach,
        };
        // Vertical overlap over the wheel's samples; its runs are the regions.
        let n = self.samples.len();
        let overlap: Vec<(f64, f64)> = self
            .samples
            .iter()
            .map(|&(yw, _, _)| {
                let (p, ..) = sec.wheel(yw);
                (yw, self.lookup.height(p[0]) - p[1])
            })
            .collect();
        let mut regions = Vec::new();
        let mut k = 0;
        while k < n {
            if overlap[k].1.is_nan() || overlap[k].1 <= 0.0 {
                k += 1;
                continue;
            }
            let start = k;
            while k < n && overlap[k].1 > 0.0 {
                k += 1;
            }
            if start == 0 || k == n {
                return Err(ContactError::OutOfRange {
                    what: "overlap regions",
                    reason: "the wheel overlaps the rail up to the end of its profile",
                });
            }
            // The crossings, between the last sample outside and the first inside, on the
            // splines (the coarse lookup only finds them).
            let cut = |out: usize, inside: usize| {
                let (mut lo, mut hi) = (overlap[out].0, overlap[inside].0);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    if sec.vertical_overlap(mid) > 0.0 {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                0.5 * (lo + hi)
            };
            let (yw_a, yw_b) = (cut(start - 1, start), cut(k, k - 1));
            let deepest = (start..k)
                .max_by(|&i, &j| overlap[i].1.total_cmp(&overlap[j].1))
                .map_or(0.5 * (yw_a + yw_b), |i| overlap[i].0);
            let margin = END_MARGIN;
            let region = self.region(&sec, (yw_a, yw_b), deepest, samples, margin)?;
            // A lens with humps (a valley deeper than half the lower one) is as many
            // patches, each sampled in the tangent plane of its own ends, its valley ends
            // closed: where two lenses merge, each keeps its own plane.
            let humps = hump_ends(&region.interpenetration())?;
            if humps.len() <= 1 {
                regions.push(region);
                continue;
            }
            for ends in humps {
                let at = |f: &[f64], s: f64| region.at(f, s);
                // The hump's deepest sample sets its plane.
                let k0 = ((ends[0] - region.s0) / region.ds).ceil().max(0.0) as usize;
                let k1 = (((ends[1] - region.s0) / region.ds).floor() as usize)
                    .min(region.depth.len() - 1);
                let km = (k0..=k1.max(k0))
                    .max_by(|&i, &j| region.depth[i].total_cmp(&region.depth[j]))
                    .unwrap_or(k0);
                let (frame, _) = self.frame_at(&sec, region.wheel_y[km]);
                let u = [at(&region.rail_y, ends[0]), at(&region.rail_y, ends[1])];
                let range = (frame.along(sec.rail(u[0]).0), frame.along(sec.rail(u[1]).0));
                let start = (at(&region.wheel_y, ends[0]), u[0]);
                regions.push(self.sample_between(&sec, &frame, range, start, samples, margin)?);
            }
        }
        Ok(regions)
    }

    /// One region between the wheel positions of its crossings.
    fn region(
        &self,
        sec: &Section,
        (yw_a, yw_b): (f64, f64),
        yw_deepest: f64,
        samples: usize,
        margin: f64,
    ) -> Result<RegionSection> {
        let (frame, _) = self.frame_at(sec, yw_deepest);
        let (pa, pb) = (sec.wheel(yw_a).0, sec.wheel(yw_b).0);
        let u_a = sec.rail_under(pa[0]);
        let range = (frame.along(pa), frame.along(pb));
        self.sample_between(sec, &frame, range, (yw_a, u_a), samples, margin)
    }

    /// The tangent plane at wheel position `yw`: through the middle of the wheel point and
    /// the rail point under it, at the mean of their slope angles (the surfaces are
    /// parallel where a lens first closes, and nearly so at its deepest point). Also the
    /// rail parameter there.
    fn frame_at(&self, sec: &Section, yw: f64) -> (Frame, f64) {
        let (pw, dw, ..) = sec.wheel(yw);
        let u = sec.rail_under(pw[0]);
        let (pr, dr) = sec.rail(u);
        let angle = 0.5 * (dw[1].atan2(dw[0]) + dr[1].atan2(dr[0]));
        let frame = Frame {
            origin: [0.5 * (pw[0] + pr[0]), 0.5 * (pw[1] + pr[1])],
            t: [angle.cos(), angle.sin()],
        };
        (frame, u)
    }

    /// The overlap sampled in `frame` from `range.0` to `range.1` along it (the lens's
    /// ends) and a share `margin` of that beyond each end, the Newton searches starting
    /// from wheel position and rail parameter `start`.
    fn sample_between(
        &self,
        sec: &Section,
        frame: &Frame,
        range: (f64, f64),
        start: (f64, f64),
        samples: usize,
        margin: f64,
    ) -> Result<RegionSection> {
        let (sign, wheel_range) = (sec.sign, self.wheel.range());
        let (t, origin) = (frame.t, frame.origin);
        // Normal from the rail into the wheel (upwards).
        let nrm = [-t[1], t[0]];
        let len = (range.1 - range.0).abs().max(1e-12);
        let count = samples + 2 * ((samples as f64 * margin).ceil() as usize);
        let ds = len * (1.0 + 2.0 * margin) / (count - 1) as f64;
        let s0 = 0.5 * (range.0 + range.1) - 0.5 * (count - 1) as f64 * ds;
        let mut out = RegionSection {
            s0,
            ds,
            origin: [sign * origin[0], origin[1]],
            contact_angle: t[1].atan2(t[0]),
            ..RegionSection::default()
        };
        let lost = || ContactError::OutOfRange {
            what: "overlap regions",
            reason: "a profile turns back on itself across a contact region",
        };
        let (mut yw, mut u) = start;
        for k in 0..count {
            let s = s0 + k as f64 * ds;
            yw = project(
                |w| {
                    let (p, d, ..) = sec.wheel(w);
                    (p, d)
                },
                origin,
                t,
                s,
                yw,
                wheel_range,
            )
            .ok_or_else(lost)?;
            u = project(|v| sec.rail(v), origin, t, s, u, self.rail_range).ok_or_else(lost)?;
            let (pw, _, r, down) = sec.wheel(yw);
            let (pr, _) = sec.rail(u);
            let height = |p: [f64; 2]| (p[0] - origin[0]) * nrm[0] + (p[1] - origin[1]) * nrm[1];
            out.depth.push(height(pr) - height(pw));
            // Along the rolling direction the wheel surface rises towards the axle by
            // x²/(2r), against its downward radial direction.
            let rise = -(down[0] * nrm[0] + down[1] * nrm[1]);
            out.curvature.push(rise / (2.0 * r));
            out.wheel_y.push(yw);
            out.rail_y.push(u);
            out.rolling_radius.push(r);
        }
        // Outside its ends the region does not overlap: a neighbouring lens (or hump)
        // that the margin reaches belongs to its own section.
        let (lo, hi) = (range.0.min(range.1), range.0.max(range.1));
        for (k, h) in out.depth.iter_mut().enumerate() {
            let s = s0 + k as f64 * ds;
            if s < lo || s > hi {
                *h = h.min(-f64::MIN_POSITIVE);
            }
        }
        Ok(out)
    }

    /// The non-Hertzian patches of wheel `side` at vertical approach `vertical_approach`
    /// (see [`ContactGeometry::overlap_regions`]), with their normal solutions.
    pub fn patches(
        &self,
        pose: &WheelsetContact,
        side: usize,
        vertical_approach: f64,
        samples: usize,
        elastic: &Elastic,
    ) -> Result<Vec<SectionPatch>> {
        let mut out = Vec::new();
        for section in self.overlap_regions(pose, side, vertical_approach, samples)? {
            for patch in normal_patch(&section.interpenetration(), elastic)? {
                out.push(SectionPatch {
                    section: section.clone(),
                    patch,
                });
            }
        }
        Ok(out)
    }

    /// The patches of wheel `side` under the vertical load `vertical_force` (N): the
    /// vertical approach at which the patches' normal forces carry it (their vertical
    /// components; the creep forces' are left out) to [`LOAD_TOLERANCE`], and the patches
    /// there. Where two regions merge as the wheel is pressed in, the load the patches
    /// carry jumps (the method solves each region on its own); a load inside the jump
    /// gets the nearer side of it.
    pub fn patches_at_load(
        &self,
        pose: &WheelsetContact,
        side: usize,
        vertical_force: f64,
        samples: usize,
        elastic: &Elastic,
    ) -> Result<(f64, Vec<SectionPatch>)> {
        positive("vertical_force", vertical_force)?;
        let carried = |p: &[SectionPatch]| -> f64 {
            p.iter()
                .map(|sp| sp.patch.normal_force * sp.section.contact_angle.cos())
                .sum()
        };
        // The load grows about as dz^1.5 (its slope jumps where a patch appears), so
        // Q^(2/3) is nearly proportional to dz: each step rescales dz by the ratio of the
        // target to Q^(2/3), kept inside the bracket found so far (bisecting where it
        // would leave it). The start is the Hertz approach at the rigid contact.
        let p0 = pose.primary[side];
        let start = HertzShape::new(p0.curvature_a, p0.curvature_b.max(1e-3), elastic)
            .map(|h| h.approach_coef * vertical_force.powf(2.0 / 3.0) / p0.contact_angle.cos())
            .unwrap_or(5e-5);
        let target = vertical_force.powf(2.0 / 3.0);
        let (mut lo, mut hi) = (0.0, f64::INFINITY);
        // The solutions at the bracket's ends: where two regions merge, the load jumps
        // (the merged region's virtual penetration differs), and the bracket closes on
        // the jump; the end nearer the load is the answer.
        let mut below: Option<(f64, f64, Vec<SectionPatch>)> = None;
        let mut above: Option<(f64, f64, Vec<SectionPatch>)> = None;
        let mut dz = start;
        for k in 0..200 {
            let patches = self.patches(pose, side, dz, samples, elastic)?;
            let q = carried(&patches);
            if (q - vertical_force).abs() <= LOAD_TOLERANCE * vertical_force {
                return Ok((dz, patches));
            }
            let next = if q > 0.0 {
                dz * target / q.powf(2.0 / 3.0)
            } else {
                2.0 * dz
            };
            if q < vertical_force {
                lo = dz;
                below = Some((dz, q, patches));
            } else {
                hi = dz;
                above = Some((dz, q, patches));
            }
            if hi.is_finite() && hi - lo <= 1e-12 * hi {
                break;
            }
            // Every third step bisects, so that a slowly closing bracket still closes.
            dz = if next > lo && next < hi && k % 3 != 2 {
                next
            } else if hi.is_finite() {
                0.5 * (lo + hi)
            } else {
                2.0 * lo.max(dz)
            };
        }
        let nearer = match (below, above) {
            (Some(b), Some(a)) => Some(if vertical_force - b.1 <= a.1 - vertical_force {
                b
            } else {
                a
            }),
            (b, a) => a.or(b),
        };
        if let Some((dz, q, patches)) = nearer {
            if q > 0.0 && (q - vertical_force).abs() <= 0.5 * vertical_force {
                return Ok((dz, patches));
            }
        }
        Err(ContactError::OutOfRange {
            what: "non-Hertzian contact",
            reason: "no vertical approach carries this load",
        })
    }
}
