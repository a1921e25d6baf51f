//! The contact search of a wheelset pose: the coarse clearance over the wheel's samples,
//! the roll that puts both wheels on their rails, the refinement of each contact to a
//! stationary gap, and a second contact of each wheel.

use super::*;

impl ContactGeometry {
    /// Coarse clearance of one side at `pose` (z ignored: measured from z = 0): (min gap,
    /// index of its sample), over the lowest points of the wheel's circles.
    fn coarse_clearance(&self, pose: &Pose) -> (f64, usize) {
        let c = Coarse::new(pose);
        let mut best = (f64::INFINITY, usize::MAX);
        for k in 0..self.samples.len() {
            let g = self.coarse_gap(&c, k);
            if g < best.0 {
                best = (g, k);
            }
        }
        best
    }

    /// Coarse gap of wheel sample `k` (the bottom of its circle), from z = 0.
    #[inline]
    fn coarse_gap(&self, c: &Coarse, k: usize) -> f64 {
        let (_, wy, wz) = self.samples[k];
        let ty = c.y + c.cos_yaw * (wy * c.cos_roll - wz * c.sin_roll);
        let tz = self.m.nominal_radius + wy * c.sin_roll + wz * c.cos_roll;
        tz - self.lookup.height(ty)
    }

    /// Coarse clearance smoothed by a parabola through the discrete minimum, so that the
    /// roll search sees a continuous function.
    fn smooth_clearance(&self, pose: &Pose) -> f64 {
        let (g0, k) = self.coarse_clearance(pose);
        if k == 0 || k + 1 >= self.samples.len() || !g0.is_finite() {
            return g0;
        }
        let c = Coarse::new(pose);
        let (gm, gp) = (self.coarse_gap(&c, k - 1), self.coarse_gap(&c, k + 1));
        let den = gm - 2.0 * g0 + gp;
        if den > 0.0 && gm.is_finite() && gp.is_finite() {
            g0 - 0.125 * (gp - gm) * (gp - gm) / den
        } else {
            g0
        }
    }

    /// The spline gap at wheel point (y_w, φ) — φ the angle round the axle from the
    /// wheelset's downward direction — for a side-frame `pose`, with its gradient and
    /// Hessian in (y_w, φ), the roll sensitivity and the contact quantities. `ur` carries
    /// the rail parameter between calls (Newton start).
    fn gap_at(&self, pose: &Pose, yw: f64, phi: f64, ur: &mut f64) -> GapPoint {
        let (cr, sr) = (pose.roll.cos(), pose.roll.sin());
        let (cy, sy) = (pose.yaw.cos(), pose.yaw.sin());
        let (ca, sa) = (self.m.inclination.cos(), self.m.inclination.sin());
        // Wheelset axes in the track frame: axle a, rolling direction bx, up bz.
        let ax = [-sy * cr, cy * cr, sr];
        let bx = [cy, sy, 0.0];
        let bz = [sy * sr, -cy * sr, cr];
        let (cp, sp) = (phi.cos(), phi.sin());
        let e: [f64; 3] = std::array::from_fn(|i| sp * bx[i] - cp * bz[i]);
        let ep: [f64; 3] = std::array::from_fn(|i| cp * bx[i] + sp * bz[i]);
        let [fw, dfw, d2fw] = self.wheel.eval(yw);
        let r = self.m.nominal_radius + fw;
        let lat = self.taping_y + yw;
        let zc = self.m.nominal_radius + pose.z;
        // P = C + lat a + r e and its derivatives (u = y_w).
        let p: [f64; 3] = std::array::from_fn(|i| lat * ax[i] + r * e[i]);
        let (py, pz) = (pose.y + p[1], zc + p[2]);
        let pu: [f64; 3] = std::array::from_fn(|i| ax[i] + dfw * e[i]);
        let puu: [f64; 3] = std::array::from_fn(|i| d2fw * e[i]);
        let pf: [f64; 3] = std::array::from_fn(|i| r * ep[i]);
        let pff: [f64; 3] = std::array::from_fn(|i| -r * e[i]);
        let puf: [f64; 3] = std::array::from_fn(|i| dfw * ep[i]);
        // Rail height and its Y-derivatives under the point.
        let local = py - self.rail_shift_y;
        let start = if ur.is_nan() {
            self.lookup_u(local)
        } else {
            *ur
        };
        *ur = invert_rail(&self.rail, self.rail_range, ca, sa, local, start);
        let [fr, dfr, d2fr] = self.rail.eval(*ur);
        let (ry_u, rz_u) = (ca - dfr * sa, sa + dfr * ca);
        let (ry_uu, rz_uu) = (-d2fr * sa, d2fr * ca);
        let zr = self.rail_shift_z + *ur * sa + fr * ca;
        let f1 = rz_u / ry_u;
        let f2 = (rz_uu * ry_u - rz_u * ry_uu) / (ry_u * ry_u * ry_u);
        let grad = [pu[2] - f1 * pu[1], pf[2] - f1 * pf[1]];
        let huu = puu[2] - f2 * pu[1] * pu[1] - f1 * puu[1];
        let hff = pff[2] - f2 * pf[1] * pf[1] - f1 * pff[1];
        let huf = puf[2] - f2 * pu[1] * pf[1] - f1 * puf[1];
        // Rolling about bx moves P by bx × (P - C): its gap changes by this per radian.
        let roll_arm = (bx[0] * p[1] - bx[1] * p[0]) - f1 * (bx[2] * p[0] - bx[0] * p[2]);
        // Hertz curvatures: the wheel's circumferential curvature (surface of revolution)
        // and both profiles' transverse curvatures, positive where convex to the other.
        let kw = -d2fw / (1.0 + dfw * dfw).powf(1.5);
        let kr = -d2fr / (1.0 + dfr * dfr).powf(1.5);
        GapPoint {
            grad,
            hess: [huu, huf, hff],
            roll_arm,
            cp: ContactPoint {
                wheel_y: yw,
                rail_y: *ur,
                track_x: p[0],
                track_y: py,
                track_z: zr,
                rolling_radius: r,
                contact_angle: f1.atan(),
                curvature_a: 0.5 * dfw.atan().cos() / r,
                curvature_b: 0.5 * (kw + kr),
                gap: pz - zr,
            },
        }
    }

    /// φ that makes the gap stationary round the circle at y_w (Newton; the gap is convex
    /// there, its second derivative about the rolling radius).
    fn stationary_phi(&self, pose: &Pose, yw: f64, phi: &mut f64, ur: &mut f64) -> GapPoint {
        let mut g = self.gap_at(pose, yw, *phi, ur);
        for _ in 0..30 {
            let step = -g.grad[1] / g.hess[2];
            // Without yaw the gap is stationary at φ = 0 from the start: no extra work.
            if !step.is_finite() || step.abs() < 1e-15 {
                break;
            }
            *phi += step.clamp(-0.1, 0.1);
            g = self.gap_at(pose, yw, *phi, ur);
        }
        g
    }

    /// Exact contact near wheel position `start_yw` at a side-frame `pose`: the stationary
    /// point of the spline gap over (y_w, φ). Along y_w, Newton's method on the gap reduced
    /// over φ, safeguarded by bisection on a bracket of its slope (the coarse minimum lies
    /// within one sample of it).
    fn refine(&self, pose: &Pose, start_yw: f64) -> Option<GapPoint> {
        let (w0, w1) = self.wheel.range();
        let mut ur = f64::NAN;
        let mut phi = 0.0;
        let mut slope = |yw: f64| self.stationary_phi(pose, yw, &mut phi, &mut ur).grad[0];
        let (mut lo, mut hi) = (
            (start_yw - WHEEL_SAMPLE).max(w0),
            (start_yw + WHEEL_SAMPLE).min(w1),
        );
        let mut widen = 0;
        while !(slope(lo) < 0.0 && slope(hi) > 0.0) {
            if widen >= 4 {
                return None;
            }
            lo = (lo - WHEEL_SAMPLE).max(w0);
            hi = (hi + WHEEL_SAMPLE).min(w1);
            widen += 1;
        }
        let mut yw = 0.5 * (lo + hi);
        for _ in 0..200 {
            let g = self.stationary_phi(pose, yw, &mut phi, &mut ur);
            let g1 = g.grad[0];
            if g1 < 0.0 {
                lo = yw;
            } else {
                hi = yw;
            }
            // Second derivative of the gap reduced over φ.
            let g2 = g.hess[0] - g.hess[1] * g.hess[1] / g.hess[2];
            let newton = yw - g1 / g2;
            let next = if g2 > 0.0 && newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
            if (next - yw).abs() < 1e-14 || hi - lo < 1e-14 {
                return Some(g);
            }
            yw = next;
        }
        None
    }

    /// Starting value of the rail parameter for lateral position `local` (rail frame).
    pub(super) fn lookup_u(&self, local: f64) -> f64 {
        local.clamp(self.rail_range.0, self.rail_range.1)
    }

    /// Solve the contact geometry at lateral displacement `y` and yaw angle `yaw` (rad,
    /// positive turning the wheelset's left end backwards: a right-handed rotation about Z).
    pub fn solve(&self, y: f64, yaw: f64) -> Result<WheelsetContact> {
        for (name, v) in [("y", y), ("yaw", yaw)] {
            if !v.is_finite() {
                return Err(ContactError::InvalidArgument {
                    name,
                    value: v,
                    reason: "must be finite",
                });
            }
        }
        if yaw.abs() > 0.1 {
            return Err(ContactError::InvalidArgument {
                name: "yaw",
                value: yaw,
                reason: "yaw beyond 0.1 rad is outside a wheelset's running range",
            });
        }
        let pose = |roll: f64, z: f64| Pose { y, roll, yaw, z };
        let diff = |roll: f64| {
            let p = pose(roll, 0.0);
            self.smooth_clearance(&p.side(1.0)) - self.smooth_clearance(&p.side(-1.0))
        };
        let no_contact = || ContactError::InvalidArgument {
            name: "y",
            value: y,
            reason: "no wheel-rail contact at this lateral displacement (wheel off the rail head)",
        };
        let (mut lo, mut hi) = (-0.02, 0.02);
        let (mut flo, mut fhi) = (diff(lo), diff(hi));
        let mut expand = 0;
        while !(flo <= 0.0 && fhi >= 0.0) {
            if !(flo.is_finite() && fhi.is_finite()) || expand > 6 {
                return Err(no_contact());
            }
            lo *= 2.0;
            hi *= 2.0;
            flo = diff(lo);
            fhi = diff(hi);
            expand += 1;
        }
        let mut roll = illinois(diff, lo, hi, flo, fhi, 1e-12);
        // Polish roll and height on the exact (spline) clearances.
        let start = |side: f64, roll: f64| {
            let (_, k) = self.coarse_clearance(&pose(roll, 0.0).side(side));
            self.samples.get(k).map(|s| s.0)
        };
        let mut yw = [start(1.0, roll), start(-1.0, roll)];
        let mut z = -self.smooth_clearance(&pose(roll, 0.0).side(1.0));
        let mut contacts = [None, None];
        let mut arms = [0.0; 2];
        const POLISH: usize = 30;
        for iter in 0..POLISH {
            let mut g = [0.0; 2];
            for (i, side) in [1.0, -1.0].into_iter().enumerate() {
                let s = yw[i].ok_or_else(no_contact)?;
                let r = self
                    .refine(&pose(roll, z).side(side), s)
                    .ok_or_else(no_contact)?;
                g[i] = r.cp.gap;
                yw[i] = Some(r.cp.wheel_y);
                // The right side's frame is mirrored: its roll is the negative.
                arms[i] = side * r.roll_arm;
                contacts[i] = Some(r.cp.in_track_frame(side));
            }
            if (g[0].abs() < 1e-14 && g[1].abs() < 1e-14) || iter + 1 == POLISH {
                break;
            }
            // Newton step on both gaps in (roll, z): gap_i + dz + arm_i droll = 0.
            let droll = (g[1] - g[0]) / (arms[0] - arms[1]);
            roll += droll;
            z += -g[0] - arms[0] * droll;
        }
        let primary = match (contacts[0], contacts[1]) {
            (Some(l), Some(r)) => [l, r],
            _ => return Err(no_contact()),
        };
        if primary.iter().any(|p| p.gap.abs() > 1e-9) {
            return Err(ContactError::InvalidArgument {
                name: "y",
                value: y,
                reason: "the contact search did not converge at this lateral displacement",
            });
        }
        if primary
            .iter()
            .any(|p| p.wheel_y < self.flange_tip + FLANGE_TIP_ZONE)
        {
            return Err(ContactError::InvalidArgument {
                name: "y",
                value: y,
                reason: "the wheel rides on its flange tip (derailed) at this displacement",
            });
        }
        let mut second = [None, None];
        for (i, side) in [1.0, -1.0].into_iter().enumerate() {
            second[i] = self
                .second_contact(&pose(roll, z).side(side), primary[i].wheel_y)
                .map(|cp| cp.in_track_frame(side));
        }
        Ok(WheelsetContact {
            y,
            yaw,
            roll,
            z,
            primary,
            second,
        })
    }

    /// Solve at every lateral displacement of `ys` at one yaw angle, in parallel (rayon).
    pub fn table(&self, ys: &[f64], yaw: f64) -> Result<Vec<WheelsetContact>> {
        ys.par_iter()
            .with_min_len(8)
            .map(|&y| self.solve(y, yaw))
            .collect()
    }

    /// The second local minimum of the gap on one wheel (side-frame `pose`), away from the
    /// primary contact.
    fn second_contact(&self, pose: &Pose, primary_yw: f64) -> Option<ContactPoint> {
        let c = Coarse::new(pose);
        let gap = |k: usize| self.coarse_gap(&c, k) + pose.z;
        let mut best: Option<(f64, usize)> = None;
        let (mut prev, mut here) = (gap(0), gap(1));
        for k in 1..self.samples.len().saturating_sub(1) {
            let next = gap(k + 1);
            if here.is_finite() && here <= prev && here < next {
                let yw = self.samples[k].0;
                if (yw - primary_yw).abs() >= SECOND_CONTACT_SEPARATION
                    && best.is_none_or(|(bg, _)| here < bg)
                {
                    best = Some((here, k));
                }
            }
            prev = here;
            here = next;
        }
        let (_, k) = best?;
        let g = self.refine(pose, self.samples[k].0)?;
        ((g.cp.wheel_y - primary_yw).abs() >= SECOND_CONTACT_SEPARATION).then_some(g.cp)
    }
}

/// A wheelset pose; for one side's computation, expressed in that side's frame (the right
/// side is the left side of the mirror image: y, roll and yaw change sign).
#[derive(Debug, Clone, Copy)]
struct Pose {
    y: f64,
    roll: f64,
    yaw: f64,
    z: f64,
}

impl Pose {
    /// The pose in the frame of side `side` (+1 left, -1 right).
    fn side(&self, side: f64) -> Self {
        Self {
            y: side * self.y,
            roll: side * self.roll,
            yaw: side * self.yaw,
            z: self.z,
        }
    }
}

/// A side-frame pose's trigonometry for the coarse search, computed once per sweep.
#[derive(Debug, Clone, Copy)]
struct Coarse {
    y: f64,
    cos_roll: f64,
    sin_roll: f64,
    cos_yaw: f64,
}

impl Coarse {
    fn new(pose: &Pose) -> Self {
        Self {
            y: pose.y,
            cos_roll: pose.roll.cos(),
            sin_roll: pose.roll.sin(),
            cos_yaw: pose.yaw.cos(),
        }
    }
}

/// The gap at one wheel point with its derivatives, in a side frame.
#[derive(Debug, Clone, Copy)]
struct GapPoint {
    /// d gap / d(y_w, φ).
    grad: [f64; 2],
    /// Hessian (uu, uφ, φφ).
    hess: [f64; 3],
    /// d gap / d roll (side frame).
    roll_arm: f64,
    /// The contact quantities (side frame).
    cp: ContactPoint,
}

impl ContactPoint {
    /// From a side frame to the track frame.
    fn in_track_frame(self, side: f64) -> Self {
        Self {
            track_y: side * self.track_y,
            ..self
        }
    }
}
