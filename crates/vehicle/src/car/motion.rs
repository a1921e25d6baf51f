//! The equations of motion: the rest state, and the right-hand side (gravity and the
//! running frame's loads, gyroscopic moments, coupler, suspension, wheel–rail contact with
//! the rail masses, traction, accelerations).

use super::*;

impl CarModel {
    /// Static vertical sinking of the wheelsets into the rails (m) under `wheel_load` (N),
    /// from the table at the centred position.
    pub fn static_sinking(&self, wheel_load: f64) -> Result<f64, VehicleError> {
        let (h, gamma, c) = self.table.centre().ok_or_else(|| VehicleError::Model {
            t: 0.0,
            message: "the contact table does not cover the centred wheelset".to_string(),
        })?;
        Ok(c * wheel_load.powf(2.0 / 3.0) / gamma.cos() - h)
    }

    /// A state at rest relative to the running frame: the rails deflected by
    /// `wheel_load` (N) on their support, every body sunk by that and by the static Hertz
    /// approach, dampers relaxed.
    pub fn initial_state(&self, wheel_load: f64) -> Result<Vec<f64>, VehicleError> {
        crate::positive("wheel_load", wheel_load)?;
        let rail = wheel_load / self.spec.track.stiffness;
        let sink = self.static_sinking(wheel_load)? + rail;
        let mut x = vec![0.0; self.state_len()];
        let r0 = self.rail_start();
        for w in 0..2 * self.wheelsets.len() {
            x[r0 + w] = -rail;
        }
        for (i, b) in self.spec.bodies.iter().enumerate() {
            if matches!(b.kind, BodyKind::Rigid | BodyKind::Wheelset) {
                x[self.dof_start[i] + 2] = -sink;
            }
        }
        // Motor car: the motors' steady torque against the running resistance, couplings
        // twisted and meshes deflected for it, the controller's integrator holding it.
        if let (Some(tr), Some(ci)) = (&self.spec.traction, self.controller_state) {
            let v = self.speed;
            let [r0, r1, r2] = tr.resistance;
            let force = r0 + r1 * v + r2 * v * v;
            let drives = tr.drives.len().max(1) as f64;
            let mut torque = 0.0;
            for d in &tr.drives {
                let ratio = match self.spec.bodies[d.rotor].kind {
                    BodyKind::Spin { ratio } => ratio,
                    _ => 1.0,
                };
                torque = force * self.spec.wheel_radius / (ratio * drives);
                let (rb1, _) = d.mesh.base_radii();
                let mesh = torque / rb1;
                let dte = d.mesh.gap() + mesh / d.mesh.mean_stiffness();
                let ip = self.dof_start[d.pinion];
                x[ip] = dte / rb1;
                x[self.dof_start[d.rotor]] = x[ip] + torque / d.coupling.stiffness();
            }
            x[2 * self.n_dof + ci] = torque;
        }
        Ok(x)
    }

    /// Evaluates the right-hand side; `record` keeps the contacts for output.
    fn evaluate(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<(), VehicleError> {
        let n = self.n_dof;
        self.update_frames(t);
        self.q_force.iter_mut().for_each(|f| *f = 0.0);
        let v = self.speed;
        // Gravity and the running frame's inertial loads on every body.
        for i in 0..self.spec.bodies.len() {
            let b = &self.spec.bodies[i];
            if matches!(b.kind, BodyKind::AxleBox { .. } | BodyKind::Spin { .. }) {
                continue;
            }
            let tp = self.body_track[i];
            let inertia = b.inertia;
            let i0 = self.dof_start[i];
            let [fy, fz, mz] = self.body_loads[i];
            self.q_force[i0 + 1] += fy;
            self.q_force[i0 + 2] += fz;
            self.q_force[i0 + 5] += mz;
            if b.kind == BodyKind::Wheelset {
                // Gyroscopic moments of the spin with the absolute yaw and roll rates.
                let spin = v / self.spec.wheel_radius + x[n + i0 + 4];
                let yaw_rate = x[n + i0 + 5] + v * tp.curvature;
                let roll_rate = x[n + i0 + 3] + v * tp.cant_slope;
                self.q_force[i0 + 3] += inertia[1] * spin * yaw_rate;
                self.q_force[i0 + 5] -= inertia[1] * spin * roll_rate;
            }
        }
        // Coupler of the carbody (body 0) to the running frame.
        if let Some((k, c)) = self.spec.coupler {
            self.q_force[0] -= k * x[0] + c * x[n];
        }
        // Suspension.
        let aux0 = 2 * n;
        // Moved out for the loop (apply needs &mut self), put back below: no allocation.
        let prepared = std::mem::take(&mut self.prepared);
        for p in &prepared {
            match p {
                Prepared::Bushing {
                    a,
                    b,
                    k,
                    c,
                    preload,
                    k_rot,
                } => {
                    let (ra, pa, va) = self.kinematics(a, x);
                    let (rb, pb, vb) = self.kinematics(b, x);
                    let mut f = [0.0; 3];
                    for ax in 0..3 {
                        f[ax] = k[ax] * (pb[ax] - pa[ax]) + c[ax] * (vb[ax] - va[ax]) + preload[ax];
                    }
                    self.apply(a, f);
                    self.apply(b, [-f[0], -f[1], -f[2]]);
                    if k_rot.iter().any(|&kr| kr != 0.0) {
                        let fa = a.frame.map(|i| self.frame_cache[i]).unwrap_or_default();
                        let fb = b.frame.map(|i| self.frame_cache[i]).unwrap_or_default();
                        let d = [
                            (rb[0] + fb.droll) - (ra[0] + fa.droll),
                            rb[1] - ra[1],
                            (rb[2] + fb.dyaw) - (ra[2] + fa.dyaw),
                        ];
                        let m = [k_rot[0] * d[0], k_rot[1] * d[1], k_rot[2] * d[2]];
                        self.apply_moment(a, m);
                        self.apply_moment(b, [-m[0], -m[1], -m[2]]);
                    }
                }
                Prepared::Series {
                    a,
                    b,
                    axis,
                    curve,
                    k_series,
                    state,
                } => {
                    let (_, pa, _) = self.kinematics(a, x);
                    let (_, pb, _) = self.kinematics(b, x);
                    let stroke = x[aux0 + state];
                    let f = k_series * ((pb[*axis] - pa[*axis]) - stroke);
                    dxdt[aux0 + state] = curve.velocity(f);
                    let mut fv = [0.0; 3];
                    fv[*axis] = f;
                    self.apply(a, fv);
                    fv[*axis] = -f;
                    self.apply(b, fv);
                }
                Prepared::Stop { a, b, axis, curve } => {
                    let (_, pa, _) = self.kinematics(a, x);
                    let (_, pb, _) = self.kinematics(b, x);
                    let f = curve.at(pb[*axis] - pa[*axis]);
                    if f != 0.0 {
                        let mut fv = [0.0; 3];
                        fv[*axis] = f;
                        self.apply(a, fv);
                        fv[*axis] = -f;
                        self.apply(b, fv);
                    }
                }
            }
        }
        self.prepared = prepared;
        // Wheel–rail contact.
        let s_car = self.position(t);
        for w in 0..self.wheelsets.len() {
            let body = self.wheelsets[w];
            let i0 = self.dof_start[body];
            let tp = self.body_track[body];
            let s_w = s_car + self.spec.bodies[body].longitudinal;
            if !(x[i0 + 1].is_finite() && x[i0 + 2].is_finite() && x[i0 + 3].is_finite()) {
                // A diverging stage, not a derailment.
                return Err(VehicleError::Unstable { t, index: i0 + 1 });
            }
            let mut rails = self.wheel_rails[w];
            let r0 = self.rail_start();
            let nw = 2 * self.wheelsets.len();
            rails.vertical[0] += x[r0 + 2 * w];
            rails.vertical[1] += x[r0 + 2 * w + 1];
            let tilt = rail_tilt(&rails);
            let kin = WheelsetKinematics {
                pos: [x[i0], x[i0 + 1], x[i0 + 2]],
                vel: [x[n + i0], x[n + i0 + 1], x[n + i0 + 2]],
                roll: x[i0 + 3],
                yaw: x[i0 + 5],
                roll_rate: x[n + i0 + 3] + v * tp.cant_slope,
                yaw_rate: x[n + i0 + 5] + v * tp.curvature,
                spin: v / self.spec.wheel_radius + x[n + i0 + 4],
                speed: v,
                curvature: tp.curvature,
            };
            for side in 0..2 {
                let c =
                    wheel_contacts(&self.table, self.creep, &self.law, side, &kin, &rails, tilt)
                        .map_err(|message| VehicleError::Model { t, message })?;
                let Some(c) = c else {
                    return Err(VehicleError::Model {
                        t,
                        message: format!(
                            "wheelset {} left the contact table (|y| > {:.1} mm) at s = {:.1} m: derailed",
                            w + 1,
                            self.table.y_max() * 1e3,
                            s_w
                        ),
                    });
                };
                let mut on_rail = 0.0;
                for cs in &c {
                    if cs.normal > 0.0 {
                        for k in 0..3 {
                            self.q_force[i0 + k] += cs.force[k];
                            self.q_force[i0 + 3 + k] += cs.moment[k];
                        }
                        on_rail -= cs.force[2];
                    }
                }
                self.contacts[2 * w + side] = c;
                // The rail mass under this wheel: the wheel's reaction, its support.
                let tf = self.spec.track;
                let (iz, iv) = (r0 + 2 * w + side, r0 + nw + 2 * w + side);
                dxdt[iz] = x[iv];
                dxdt[iv] = (on_rail - tf.stiffness * x[iz] - tf.damping * x[iv]) / tf.mass;
            }
        }
        // Traction: motors, couplings, gear meshes (motor car).
        if self.spec.traction.is_some() {
            self.traction(t, x, dxdt);
        }
        // Accelerations.
        dxdt[..n].copy_from_slice(&x[n..2 * n]);
        for (i, b) in self.spec.bodies.iter().enumerate() {
            let i0 = self.dof_start[i];
            match b.kind {
                BodyKind::AxleBox { .. } | BodyKind::Spin { .. } => {
                    dxdt[n + i0] = self.q_force[i0] / b.inertia[1];
                }
                _ => {
                    for k in 0..3 {
                        dxdt[n + i0 + k] = self.q_force[i0 + k] / b.mass;
                        dxdt[n + i0 + 3 + k] = self.q_force[i0 + 3 + k] / b.inertia[k];
                    }
                }
            }
        }
        Ok(())
    }
}
impl crate::System for CarModel {
    fn dim(&self) -> usize {
        self.state_len()
    }
    fn rhs(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<(), VehicleError> {
        self.evaluate(t, x, dxdt)?;
        self.clear_drive_rates(dxdt);
        Ok(())
    }
}
