//! The track-following frames: their offsets at each element's place, the kinematics of
//! an element's points in them and the generalised forces of the element's forces.

use super::*;

impl CarModel {
    /// Position and velocity of a resolved point in its element's frame.
    #[inline]
    pub(super) fn kinematics(&self, r: &Resolved, x: &[f64]) -> ([f64; 3], [f64; 3], [f64; 3]) {
        if r.carrier == GROUND {
            return ([0.0; 3], [0.0; 3], [0.0; 3]);
        }
        let n = self.n_dof;
        let i0 = self.dof_start[r.carrier];
        let q = &x[i0..i0 + 6];
        let v = &x[n + i0..n + i0 + 6];
        let fo = r.frame.map(|f| self.frame_cache[f]).unwrap_or_default();
        let is_box = r.axle_box.is_some();
        // A box point does not follow the wheelset's spin.
        let (pitch, pitch_rate) = if is_box { (0.0, 0.0) } else { (q[4], v[4]) };
        let roll = q[3] + fo.droll;
        let yaw = q[5] + fo.dyaw;
        let roll_rate = v[3] + fo.droll_rate;
        let yaw_rate = v[5] + fo.dyaw_rate;
        let [px, py, pz] = r.offset;
        let mut pos = [
            q[0] - yaw * py + pitch * pz,
            q[1] + fo.dy + q[5] * px - roll * pz,
            q[2] + roll * py - pitch * px,
        ];
        let mut vel = [
            v[0] - yaw_rate * py + pitch_rate * pz,
            v[1] + fo.dy_rate + v[5] * px - roll_rate * pz,
            v[2] + roll_rate * py - pitch_rate * px,
        ];
        if let Some(bx) = r.axle_box {
            let j = self.dof_start[bx];
            let (th, thd) = (x[j], x[n + j]);
            let [bx_, _, bz] = r.box_offset;
            pos[0] += th * bz;
            pos[2] -= th * bx_;
            vel[0] += thd * bz;
            vel[2] -= thd * bx_;
        }
        ([q[3], q[4], q[5]], pos, vel)
    }

    /// Adds force `f` (element axes) at resolved point `r` to the generalised forces.
    #[inline]
    pub(super) fn apply(&mut self, r: &Resolved, f: [f64; 3]) {
        if r.carrier == GROUND {
            return;
        }
        let i0 = self.dof_start[r.carrier];
        let [px, py, pz] = r.offset;
        let qf = &mut self.q_force;
        qf[i0] += f[0];
        qf[i0 + 1] += f[1];
        qf[i0 + 2] += f[2];
        qf[i0 + 3] += py * f[2] - pz * f[1];
        qf[i0 + 5] += px * f[1] - py * f[0];
        match r.axle_box {
            // The box takes the moment about the axle; the wheelset none (bearing).
            Some(bx) => {
                let [bx_, _, bz] = r.box_offset;
                qf[self.dof_start[bx]] += bz * f[0] - bx_ * f[2];
            }
            None => qf[i0 + 4] += pz * f[0] - px * f[2],
        }
    }

    /// Adds a moment (element axes) on the rotations of `r`'s carrier.
    #[inline]
    pub(super) fn apply_moment(&mut self, r: &Resolved, m: [f64; 3]) {
        if r.carrier == GROUND {
            return;
        }
        let i0 = self.dof_start[r.carrier];
        self.q_force[i0 + 3] += m[0];
        if r.axle_box.is_none() {
            self.q_force[i0 + 4] += m[1];
        }
        self.q_force[i0 + 5] += m[2];
    }

    /// Updates the track points of the bodies and the frame-offset cache at time `t`.
    pub(super) fn update_frames(&mut self, t: f64) {
        if t == self.frames_at {
            return;
        }
        self.frames_at = t;
        let s_car = self.position(t);
        for (i, b) in self.spec.bodies.iter().enumerate() {
            let l = match b.kind {
                BodyKind::AxleBox { wheelset, .. } => self.spec.bodies[wheelset].longitudinal,
                _ => b.longitudinal,
            };
            self.body_track[i] = self.track.point(s_car + l);
        }
        let v = self.speed;
        for (i, b) in self.spec.bodies.iter().enumerate() {
            if matches!(b.kind, BodyKind::AxleBox { .. } | BodyKind::Spin { .. }) {
                continue;
            }
            let tp = self.body_track[i];
            let (sc, cc) = tp.cant.sin_cos();
            let ac = v * v * tp.curvature;
            self.body_loads[i] = [
                b.mass * (-GRAVITY * sc - ac * cc),
                b.mass * (-GRAVITY * cc + ac * sc),
                -b.inertia[2] * v * v * tp.curvature_slope,
            ];
        }
        for (w, &body) in self.wheelsets.iter().enumerate() {
            self.wheel_rails[w] = self
                .track
                .rails(s_car + self.spec.bodies[body].longitudinal);
        }
        for (k, &(body, delta)) in self.frame_pairs.iter().enumerate() {
            let s_b = s_car + self.spec.bodies[body].longitudinal;
            let p3 = self.track.point(s_b + delta / 3.0);
            let p2 = self.track.point(s_b + 0.5 * delta);
            let pr = self.track.point(s_b + delta);
            let pb = self.body_track[body];
            self.frame_cache[k] = FrameOffset {
                dy: -p3.curvature * 0.5 * delta * delta,
                dyaw: -p2.curvature * delta,
                droll: -(pr.cant - pb.cant),
                dy_rate: -v * p3.curvature_slope * 0.5 * delta * delta,
                dyaw_rate: -v * p2.curvature_slope * delta,
                droll_rate: -v * (pr.cant_slope - pb.cant_slope),
            };
        }
    }
}
