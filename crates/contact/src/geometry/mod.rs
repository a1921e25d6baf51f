//! Rigid wheelset–track contact geometry: for each lateral displacement of the wheelset,
//! the roll angle, vertical position and contact points that put both wheels on both rails.
//!
//! # Frames and conventions
//! - Track frame: X along the track, Y lateral **positive to the left**, Z **up**; the
//!   rail tops (crown, after inclination) at Z = 0; the track centreline at Y = 0.
//! - Wheelset pose: lateral displacement `y` (positive to the left), roll `roll` (positive
//!   raises the left wheel: a right-handed rotation about X) and vertical displacement
//!   `z` of the axle centre from its nominal height r0 above the rail tops.
//! - Wheel profile (own coordinates): y_w from the taping line, positive to the field side,
//!   z_w the radial height above the taping-line radius (rolling radius r0 + z_w). Rail
//!   profile: y_r from the head's centreline, positive to the field side, z_r up, not
//!   inclined. The same profiles serve both sides: the right side is the mirror image.
//! - Mounting: each wheel's taping line sits `flange_back / 2 + taping_line_offset` from
//!   the wheelset centre. Each rail is inclined toward the track centre by `inclination`
//!   (the field side of the head rises), its highest point at Z = 0 and its gauge face,
//!   `gauge_depth` below that point, at |Y| = gauge / 2.
//! - Contact angle δ: the slope angle of the contact tangent in the track frame, positive
//!   on both sides when the contact moves towards the flange.
//!
//! - Yaw: a right-handed rotation about Z (the left end of the axle moves backwards for a
//!   positive yaw), applied before the roll. Without yaw every contact lies in the plane of
//!   the axle; with yaw it leads or lags (`track_x`), most in flange contact, where the
//!   lead is about r tan(δ) yaw. The Hertz curvatures A, B keep their no-yaw expressions
//!   (principal directions turn by the yaw angle, a second-order change).
//!
//! # Method
//! For a trial roll angle the vertical clearance of each wheel above its rail is the
//! minimum over the wheel's surface of the vertical gap (the coarse search takes the
//! lowest point of each circle of the wheel; the refinement also moves round the circle).
//! The roll angle that makes both clearances equal (found by the Illinois method; the
//! difference is monotone in the roll) puts the wheelset on both rails. The coarse search
//! uses sampled profiles; every contact is then refined by Newton's method on the splines
//! until the gap is stationary (the two surfaces have parallel normals there), and the roll
//! and height are polished with the refined gaps, so that both gaps vanish to round-off.
//! Positions where a wheel rides on (or past) its flange tip are refused as derailed.
//!
//! This module prepares a profile pair on its mounting ([`ContactGeometry::new`]);
//! `search` finds the contacts of a pose ([`ContactGeometry::solve`]).

use crate::error::{finite, positive, ContactError, Result};
use crate::roots::illinois;
use crate::spline::CubicSpline;
use rayon::prelude::*;

mod search;
mod sections;

pub use sections::{RegionSection, SectionPatch};

/// Mounting of a wheelset on a track.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mounting {
    /// Nominal rolling radius r0 at the taping line, m.
    pub nominal_radius: f64,
    /// Flange-back spacing, m.
    pub flange_back: f64,
    /// Lateral distance from the flange back to the taping line, m.
    pub taping_line_offset: f64,
    /// Track gauge, m.
    pub gauge: f64,
    /// Depth below the rail top at which the gauge is measured, m.
    pub gauge_depth: f64,
    /// Rail inclination angle, rad.
    pub inclination: f64,
}

impl Mounting {
    fn validate(&self) -> Result<()> {
        let pos = |name: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(ContactError::InvalidArgument {
                    name,
                    value: v,
                    reason: "must be positive and finite",
                })
            }
        };
        pos("nominal_radius", self.nominal_radius)?;
        pos("flange_back", self.flange_back)?;
        pos("gauge", self.gauge)?;
        pos("gauge_depth", self.gauge_depth)?;
        if !(self.taping_line_offset.is_finite() && self.taping_line_offset >= 0.0) {
            return Err(ContactError::InvalidArgument {
                name: "taping_line_offset",
                value: self.taping_line_offset,
                reason: "must be finite and non-negative",
            });
        }
        if self.gauge <= self.flange_back {
            return Err(ContactError::InvalidArgument {
                name: "gauge",
                value: self.gauge,
                reason: "the gauge must exceed the flange-back spacing",
            });
        }
        if !(self.inclination.is_finite() && self.inclination.abs() < 0.2) {
            return Err(ContactError::InvalidArgument {
                name: "inclination",
                value: self.inclination,
                reason: "must be finite and below 0.2 rad",
            });
        }
        Ok(())
    }
}

/// One wheel–rail contact point.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactPoint {
    /// Position on the wheel profile (its own y_w), m.
    pub wheel_y: f64,
    /// Position on the rail profile (its own y_r), m.
    pub rail_y: f64,
    /// Track-frame longitudinal position relative to the wheelset centre, m (zero without
    /// yaw; with yaw the wheel centre moves and the contact leads or lags it).
    pub track_x: f64,
    /// Track-frame lateral position, m (positive to the left).
    pub track_y: f64,
    /// Track-frame height, m.
    pub track_z: f64,
    /// Rolling radius, m.
    pub rolling_radius: f64,
    /// Contact angle δ, rad (positive towards the flange on both sides).
    pub contact_angle: f64,
    /// Relative curvature A along the rolling direction, 1/m (for Hertz).
    pub curvature_a: f64,
    /// Relative curvature B across the profile, 1/m (for Hertz).
    pub curvature_b: f64,
    /// Vertical gap at the solved pose, m: zero for the primary contact, the clearance of a
    /// second contact.
    pub gap: f64,
}

/// Contact geometry of the wheelset at one lateral displacement.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelsetContact {
    /// Lateral displacement, m.
    pub y: f64,
    /// Yaw angle, rad.
    pub yaw: f64,
    /// Roll angle, rad.
    pub roll: f64,
    /// Vertical displacement of the axle from its nominal height, m.
    pub z: f64,
    /// Left and right primary contacts.
    pub primary: [ContactPoint; 2],
    /// Left and right second contacts (a second local minimum of the gap at least
    /// [`SECOND_CONTACT_SEPARATION`] from the first on the wheel), if any.
    pub second: [Option<ContactPoint>; 2],
}

/// Least distance along the wheel profile between the two contacts of one wheel for the
/// second to count as distinct (a two-point contact is tread plus flange, centimetres apart).
pub const SECOND_CONTACT_SEPARATION: f64 = 3e-3;

/// Spacing of the wheel samples of the coarse search, m.
const WHEEL_SAMPLE: f64 = 2.5e-4;
/// Spacing of the rail lookup grid of the coarse search, m.
const RAIL_GRID: f64 = 5e-5;
/// Least rate dY/du of the inclined rail's lateral coordinate along its profile: beyond it
/// (a surface steeper than 50:1) the rail side counts as vertical, out of reach of a wheel.
const MIN_LATERAL_RATE: f64 = 0.02;
/// A contact this close to the flange tip (m) means the wheel rides on its tip: derailed.
const FLANGE_TIP_ZONE: f64 = 5e-4;
/// Largest lateral extent of a profile, m: larger ones are in the wrong unit.
const MAX_PROFILE_WIDTH: f64 = 0.3;

/// A positioned rail (left side) that answers Z(Y) quickly for the coarse search.
#[derive(Debug, Clone)]
struct RailLookup {
    y0: f64,
    z: Vec<f64>,
}

impl RailLookup {
    #[inline]
    fn height(&self, yy: f64) -> f64 {
        let t = (yy - self.y0) / RAIL_GRID;
        if t < 0.0 || t >= (self.z.len() - 1) as f64 {
            return f64::NEG_INFINITY;
        }
        let i = t as usize;
        let f = t - i as f64;
        self.z[i] + f * (self.z[i + 1] - self.z[i])
    }
}

/// Prepared geometry of one profile pair on one mounting.
#[derive(Debug, Clone)]
pub struct ContactGeometry {
    wheel: CubicSpline,
    rail: CubicSpline,
    m: Mounting,
    /// Taping-line distance from the wheelset centre.
    taping_y: f64,
    /// Rail placement: Y = rail_shift_y + (rotated y_r), Z = rail_shift_z + (rotated z_r).
    rail_shift_y: f64,
    rail_shift_z: f64,
    lookup: RailLookup,
    /// The rail's parameter range that is a function of Y once inclined.
    rail_range: (f64, f64),
    /// Wheel samples in the wheelset frame (left wheel): (y_w, Yw, Zw).
    samples: Vec<(f64, f64, f64)>,
    /// Wheel-profile position of the flange tip (largest radius): a contact beyond it means
    /// the wheel has climbed the rail.
    flange_tip: f64,
}

impl ContactGeometry {
    /// Prepare the geometry for wheel and rail profiles given as points.
    pub fn new(
        wheel_y: &[f64],
        wheel_z: &[f64],
        rail_y: &[f64],
        rail_z: &[f64],
        mounting: Mounting,
    ) -> Result<Self> {
        mounting.validate()?;
        let wheel = CubicSpline::new("wheel", wheel_y, wheel_z)?;
        let rail = CubicSpline::new("rail", rail_y, rail_z)?;
        for (name, spline) in [("wheel", &wheel), ("rail", &rail)] {
            let (a, b) = spline.range();
            if b - a > MAX_PROFILE_WIDTH
                || a.abs() > MAX_PROFILE_WIDTH
                || b.abs() > MAX_PROFILE_WIDTH
            {
                return Err(ContactError::InvalidArgument {
                    name,
                    value: b - a,
                    reason: "profile wider than 0.3 m: lengths must be in metres",
                });
            }
        }
        let (ca, sa) = (mounting.inclination.cos(), mounting.inclination.sin());
        // Inclined rail (left side: rotate towards the track centre, field side up).
        let (r0, r1) = rail.range();
        let n_fine = (((r1 - r0) / 1e-5).ceil() as usize).max(2);
        let rot = |u: f64| {
            let z = rail.eval(u)[0];
            (u * ca - z * sa, u * sa + z * ca)
        };
        let mut top = f64::NEG_INFINITY;
        let mut top_u = r0;
        for k in 0..=n_fine {
            let u = r0 + (r1 - r0) * k as f64 / n_fine as f64;
            let (_, zz) = rot(u);
            if zz > top {
                top = zz;
                top_u = u;
            }
        }
        // The part of the inclined rail that is a function of Y: from the top outwards until
        // the surface turns (nearly) vertical, which a 1:20 side does at 1:20 inclination.
        let steep = |u: f64| ca - rail.eval(u)[1] * sa <= MIN_LATERAL_RATE;
        let step = (r1 - r0) / n_fine as f64;
        let mut u_lo = top_u;
        while u_lo - step >= r0 && !steep(u_lo - step) {
            u_lo -= step;
        }
        let mut u_hi = top_u;
        while u_hi + step <= r1 && !steep(u_hi + step) {
            u_hi += step;
        }
        // Gauge point: on the gauge side (towards smaller y_r) gauge_depth below the top.
        let target = top - mounting.gauge_depth;
        let mut gauge_u = None;
        let mut prev = top_u;
        let n_side = (((top_u - u_lo) / step).ceil() as usize).max(1);
        for k in 1..=n_side {
            let u = (top_u - step * k as f64).max(u_lo);
            if rot(u).1 <= target {
                // Bisect between prev and u.
                let (mut lo, mut hi) = (u, prev);
                for _ in 0..100 {
                    let mid = 0.5 * (lo + hi);
                    if rot(mid).1 <= target {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                gauge_u = Some(0.5 * (lo + hi));
                break;
            }
            prev = u;
        }
        let gauge_u = gauge_u.ok_or(ContactError::InvalidArgument {
            name: "rail",
            value: mounting.gauge_depth,
            reason: "the rail profile, inclined, does not reach gauge_depth below its top on the \
                     gauge side before its side turns vertical",
        })?;
        let rail_shift_y = mounting.gauge / 2.0 - rot(gauge_u).0;
        let rail_shift_z = -top;
        // Lookup grid of the positioned rail, Z(Y), over that part.
        let y_start = rail_shift_y + rot(u_lo).0;
        let y_end = rail_shift_y + rot(u_hi).0;
        if y_end.partial_cmp(&y_start) != Some(std::cmp::Ordering::Greater) {
            return Err(ContactError::InvalidArgument {
                name: "rail",
                value: y_end - y_start,
                reason: "inclined rail profile has no lateral extent",
            });
        }
        let n_grid = ((y_end - y_start) / RAIL_GRID).floor() as usize + 1;
        let mut z = Vec::with_capacity(n_grid);
        let mut u = u_lo;
        for k in 0..n_grid {
            let yy = y_start + k as f64 * RAIL_GRID;
            u = invert_rail(&rail, (u_lo, u_hi), ca, sa, yy - rail_shift_y, u);
            z.push(rail_shift_z + u * sa + rail.eval(u)[0] * ca);
        }
        let lookup = RailLookup { y0: y_start, z };
        let taping_y = mounting.flange_back / 2.0 + mounting.taping_line_offset;
        let (w0, w1) = wheel.range();
        let n_w = (((w1 - w0) / WHEEL_SAMPLE).ceil() as usize).max(4);
        let samples: Vec<(f64, f64, f64)> = (0..=n_w)
            .map(|k| {
                let yw = w0 + (w1 - w0) * k as f64 / n_w as f64;
                (
                    yw,
                    taping_y + yw,
                    -(mounting.nominal_radius + wheel.eval(yw)[0]),
                )
            })
            .collect();
        let flange_tip = samples
            .iter()
            .map(|&(yw, _, wz)| (yw, wz))
            .fold((w0, f64::INFINITY), |best, (yw, wz)| {
                if wz < best.1 {
                    (yw, wz)
                } else {
                    best
                }
            })
            .0;
        Ok(Self {
            wheel,
            rail,
            m: mounting,
            taping_y,
            rail_shift_y,
            rail_shift_z,
            lookup,
            rail_range: (u_lo, u_hi),
            samples,
            flange_tip,
        })
    }
}

/// Rail parameter u in `range` with rotated lateral coordinate u cos α - z(u) sin α =
/// `target` (Newton; on `range` the coordinate increases at least at MIN_LATERAL_RATE).
fn invert_rail(
    rail: &CubicSpline,
    range: (f64, f64),
    ca: f64,
    sa: f64,
    target: f64,
    start: f64,
) -> f64 {
    let (r0, r1) = range;
    let mut u = start.clamp(r0, r1);
    for _ in 0..50 {
        let [z, dz, _] = rail.eval(u);
        let f = u * ca - z * sa - target;
        let df = (ca - dz * sa).max(MIN_LATERAL_RATE);
        let step = f / df;
        u = (u - step).clamp(r0, r1);
        if step.abs() < 1e-15 {
            break;
        }
    }
    u
}

#[cfg(test)]
mod tests {
    use super::*;

    /// EN 13715 / S1002-like mounting with 1:40 rails on standard gauge.
    fn mounting(inclination: f64) -> Mounting {
        Mounting {
            nominal_radius: 0.43,
            flange_back: 1.360,
            taping_line_offset: 0.070,
            gauge: 1.435,
            gauge_depth: 0.014,
            inclination,
        }
    }

    /// A cone of slope `gamma` (radius falling to the field side) with a flange-like rise
    /// far on the gauge side, so that the profile spans the usual lateral range.
    fn cone(gamma: f64) -> (Vec<f64>, Vec<f64>) {
        let y: Vec<f64> = (0..=1300).map(|i| -0.070 + 1e-4 * i as f64).collect();
        let z = y.iter().map(|&v| -gamma * v).collect();
        (y, z)
    }

    /// A "knife-edge" rail: a hyperbola of tip radius 2.5 um and flank slope 10.
    fn knife() -> (Vec<f64>, Vec<f64>) {
        let (eps, k) = (2.5e-4, 10.0);
        let y: Vec<f64> = (0..=4000).map(|i| -0.004 + 2e-6 * i as f64).collect();
        let z = y
            .iter()
            .map(|&v| -((eps * eps + (k * v).powi(2)).sqrt() - eps))
            .collect();
        (y, z)
    }

    #[test]
    fn cone_on_knife_edge_matches_closed_form() {
        let gamma = 0.05;
        let (wy, wz) = cone(gamma);
        let (ry, rz) = knife();
        let g = ContactGeometry::new(&wy, &wz, &ry, &rz, mounting(0.0)).unwrap();
        for y in [-0.006, -0.002, 0.0, 0.001, 0.004, 0.008] {
            let c = g.solve(y, 0.0).unwrap();
            let dr = c.primary[0].rolling_radius - c.primary[1].rolling_radius;
            // Exact for a rolled cone on two knife edges at ±e: Δr = 2 e sin(roll) and
            // Δr = 2γ (y cos roll + h sin roll), h the axle height.
            let e = c.primary[0].track_y;
            let h = 0.43 + c.z;
            assert!(
                (dr - 2.0 * e * c.roll.sin()).abs() < 1e-9,
                "{dr} {}",
                c.roll
            );
            let exact = 2.0 * gamma * (y * c.roll.cos() + h * c.roll.sin());
            assert!((dr - exact).abs() < 1e-9, "{dr} {exact}");
            // Textbook limit (no roll coupling): Δr -> 2γy; here within γ r0/e ≈ 3 %.
            if y != 0.0 {
                assert!((dr / (2.0 * gamma * y) - 1.0).abs() < 0.04);
            }
        }
    }

    #[test]
    fn symmetric_in_lateral_displacement() {
        let (wy, wz) = cone(0.025);
        let (ry, rz): (Vec<f64>, Vec<f64>) = {
            let y: Vec<f64> = (0..=720).map(|i| -0.036 + 1e-4 * i as f64).collect();
            // Rail head: R300 crown blended into steep sides (a smooth stand-in for 60E1).
            let z = y
                .iter()
                .map(|&v: &f64| -(v * v) / 0.6 - 18500.0 * v.powi(4))
                .collect();
            (y, z)
        };
        let g = ContactGeometry::new(&wy, &wz, &ry, &rz, mounting((1.0f64 / 40.0).atan())).unwrap();
        for y in [0.0005, 0.003, 0.006] {
            let p = g.solve(y, 0.0).unwrap();
            let m = g.solve(-y, 0.0).unwrap();
            assert!((p.roll + m.roll).abs() < 1e-12);
            assert!((p.z - m.z).abs() < 1e-12);
            for s in 0..2 {
                let (a, b) = (p.primary[s], m.primary[1 - s]);
                assert!((a.rolling_radius - b.rolling_radius).abs() < 1e-12);
                assert!((a.contact_angle - b.contact_angle).abs() < 1e-10);
                assert!((a.track_y + b.track_y).abs() < 1e-12);
            }
        }
        let c = g.solve(0.0, 0.0).unwrap();
        assert!(c.roll.abs() < 1e-14);
        for p in c.primary {
            assert!(p.gap.abs() < 1e-12 && p.curvature_b > 0.0);
        }
    }
}
