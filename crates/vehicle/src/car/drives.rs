//! Traction of a motor car: the drives' torques and the speed controller in the car's
//! right-hand side, or, in multi-rate mode, rotors and pinions advanced in sub-steps of
//! their own; the gear outputs and their running statistics.

use super::*;

/// Running statistics of one drive's gear mesh over every drive step of a run (not the
/// output samples: at output rates near the mesh frequency those alias).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GearStats {
    /// Number of samples.
    pub count: f64,
    /// Means of mesh force (N), DTE (m), Hertzian stress (Pa), nominal stress (Pa).
    pub mean: [f64; 4],
    /// Sums of squared deviations (Welford) of the same.
    m2: [f64; 4],
    /// Largest mesh force (N) and Hertzian contact stress (Pa).
    pub max: [f64; 2],
}

impl GearStats {
    fn push(&mut self, v: [f64; 4]) {
        self.count += 1.0;
        for ((&vk, mean), m2) in v.iter().zip(&mut self.mean).zip(&mut self.m2) {
            let d = vk - *mean;
            *mean += d / self.count;
            *m2 += d * (vk - *mean);
        }
        if self.count == 1.0 {
            self.max = [v[0], v[2]];
        } else {
            self.max = [self.max[0].max(v[0]), self.max[1].max(v[2])];
        }
    }

    /// Standard deviations of mesh force, DTE, Hertzian and nominal stress.
    pub fn std(&self) -> [f64; 4] {
        let n = self.count.max(1.0);
        std::array::from_fn(|k| (self.m2[k] / n).sqrt())
    }
}

/// The transmission of one drive at one evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GearSample {
    /// Mesh force along the line of action (N).
    pub mesh_force: f64,
    /// Dynamic transmission error (m).
    pub dte: f64,
    /// ISO 6336-2 nominal contact stress (Pa).
    pub stress_nominal: f64,
    /// Hertzian contact stress at the pitch point (Pa).
    pub stress_hertz: f64,
    /// Contact state: 1 drive flank, 0 separated, -1 back flank.
    pub contact_state: f64,
    /// Motor torque (N m).
    pub motor_torque: f64,
    /// Coupling torque (N m).
    pub coupling_torque: f64,
}
impl CarModel {
    /// Adds the drives' torques and the controller's rate; records the gear outputs.
    pub(super) fn traction(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) {
        let Some(tr) = self.spec.traction.take() else {
            return;
        };
        let n = self.n_dof;
        let v = self.speed;
        let omega_n = v / self.spec.wheel_radius;
        // Carbody (body 0) speed error and the running resistance on it.
        let v_body = v + x[n];
        let [r0, r1, r2] = tr.resistance;
        self.q_force[0] -= r0 + r1 * v_body + r2 * v_body * v_body;
        let Some(ci) = self.controller_state else {
            self.spec.traction = Some(tr);
            return;
        };
        let integral = x[2 * n + ci];
        let mut rate = 0.0;
        if let Some(means) = &self.split {
            // Multi-rate: the coarse step sees the drives' mean torques; rotor and pinion
            // are advanced separately.
            for (k, d) in tr.drives.iter().enumerate() {
                let [gear, housing, motor] = means[k];
                self.q_force[self.dof_start[d.wheelset] + 4] += gear;
                self.q_force[self.dof_start[d.gearbox]] += housing;
                self.q_force[self.dof_start[d.motor_housing] + 4] += motor;
                let w_rotor = self.spin_ratio(d.rotor) * omega_n + x[n + self.dof_start[d.rotor]];
                rate += tr
                    .controller
                    .evaluate(&d.motor, -x[n], integral, w_rotor)
                    .integral_rate;
            }
            dxdt[2 * n + ci] = rate / tr.drives.len().max(1) as f64;
            self.spec.traction = Some(tr);
            return;
        }
        for (k, d) in tr.drives.iter().enumerate() {
            let (iw, ir, ip, ig, im) = (
                self.dof_start[d.wheelset],
                self.dof_start[d.rotor],
                self.dof_start[d.pinion],
                self.dof_start[d.gearbox],
                self.dof_start[d.motor_housing],
            );
            let w_rotor = self.spin_ratio(d.rotor) * omega_n + x[n + ir];
            let out = tr.controller.evaluate(&d.motor, -x[n], integral, w_rotor);
            rate += out.integral_rate;
            let coupling = d.coupling.torque(x[ir] - x[ip], x[n + ir] - x[n + ip]);
            // Angles relative to the nominal rolling: the nominal parts cancel in the
            // DTE (rb1 z2/z1 = rb2), the phase takes the absolute gear angle.
            let beta = x[iw + 4];
            let dte = d.mesh.transmission_error(x[ip], beta, x[ig]);
            let dte_rate = d
                .mesh
                .transmission_error(x[n + ip], x[n + iw + 4], x[n + ig]);
            let nominal_periods = d.mesh.phase(omega_n * t, 0.0);
            let phase = nominal_periods - nominal_periods.floor() + d.mesh.phase(beta, x[ig]);
            let f = railwear_gear::mesh_force(dte, dte_rate, phase, &d.mesh);
            self.q_force[ir] += out.torque - coupling;
            self.q_force[ip] += coupling + f.torque_pinion;
            self.q_force[iw + 4] += f.torque_gear;
            self.q_force[ig] += f.torque_housing;
            // The stator takes the reaction: the rotor turns against the wheelset's
            // rolling sense, so its reaction is +T about +y.
            self.q_force[im + 4] += out.torque;
            self.gear[k] = GearSample {
                mesh_force: f.normal,
                dte,
                stress_nominal: f.stress_nominal,
                stress_hertz: f.stress_hertz,
                contact_state: f.flank.code(),
                motor_torque: out.torque,
                coupling_torque: coupling,
            };
            if self.stats_at == Some(t) {
                self.gear_stats[k].push([f.normal, dte, f.stress_hertz, f.stress_nominal]);
            }
        }
        if self.stats_at == Some(t) {
            self.stats_at = None;
        }
        // One controller for all motors: the integrator follows the mean demand.
        dxdt[2 * n + ci] = rate / tr.drives.len().max(1) as f64;
        self.spec.traction = Some(tr);
    }
}

impl CarModel {
    /// Nominal speed ratio of a spin body.
    fn spin_ratio(&self, body: usize) -> f64 {
        match self.spec.bodies[body].kind {
            BodyKind::Spin { ratio } => ratio,
            _ => 1.0,
        }
    }

    /// Whether the car has drives.
    pub fn has_drives(&self) -> bool {
        self.spec.traction.is_some()
    }

    /// Leaves the multi-rate mode (the next evaluations integrate the drives with the
    /// rest, as for output samples).
    pub fn coupled(&mut self) {
        self.split = None;
    }

    /// Multi-rate step of the drives over [t, t + h] in `substeps` RK4 steps: rotor and
    /// pinion of every drive are advanced in `x` with the wheelset's spin and the gearbox
    /// housing's rotation moving linearly from their values at t (their rates held) and
    /// the motor torque held; the mean torques of the meshes on wheelsets and housings,
    /// and the motors' reaction, are kept for the coarse step that follows
    /// ([`CarModel::clear_drive_rates`] then freezes rotor and pinion in it).
    pub fn advance_drives(&mut self, t: f64, x: &mut [f64], h: f64, substeps: usize) {
        let Some(tr) = self.spec.traction.take() else {
            return;
        };
        let n = self.n_dof;
        let omega_n = self.speed / self.spec.wheel_radius;
        let integral = self.controller_state.map_or(0.0, |ci| x[2 * n + ci]);
        let m = substeps.max(1);
        let dh = h / m as f64;
        // The previous step's buffer, reused: no allocation per step.
        let mut means = self.split.take().unwrap_or_default();
        means.clear();
        let mut all_stats = std::mem::take(&mut self.gear_stats);
        for (d, stats) in tr.drives.iter().zip(all_stats.iter_mut()) {
            let (iw, ir, ip, ig) = (
                self.dof_start[d.wheelset],
                self.dof_start[d.rotor],
                self.dof_start[d.pinion],
                self.dof_start[d.gearbox],
            );
            let (beta0, beta_rate) = (x[iw + 4], x[n + iw + 4]);
            let (th0, th_rate) = (x[ig], x[n + ig]);
            let w_rotor = self.spin_ratio(d.rotor) * omega_n + x[n + ir];
            let torque = tr
                .controller
                .evaluate(&d.motor, -x[n], integral, w_rotor)
                .torque;
            let (im, ipn) = (
                self.spec.bodies[d.rotor].inertia[1],
                self.spec.bodies[d.pinion].inertia[1],
            );
            // Fast state: rotor angle and rate, pinion angle and rate.
            let mut y = [x[ir], x[n + ir], x[ip], x[n + ip]];
            // The mesh phase depends on time only (the wheelset and housing move linearly
            // over the step): RK4's two middle stages share one, and a step's last stage
            // is the next step's first, so the contact pattern is computed twice a step,
            // not four times. The stresses are needed only where sampled (stage 1).
            let pattern_at = |tau: f64| {
                let dt = tau - t;
                let nominal = d.mesh.phase(omega_n * tau, 0.0);
                let phase = nominal - nominal.floor()
                    + d.mesh.phase(beta0 + beta_rate * dt, th0 + th_rate * dt);
                d.mesh.pattern(phase)
            };
            let rhs = |tau: f64,
                       y: &[f64; 4],
                       pattern: &railwear_gear::MeshPattern,
                       stresses: bool|
             -> ([f64; 4], f64, f64, [f64; 4]) {
                let dt = tau - t;
                let beta = beta0 + beta_rate * dt;
                let th = th0 + th_rate * dt;
                let coupling = d.coupling.torque(y[0] - y[2], y[1] - y[3]);
                let dte = d.mesh.transmission_error(y[2], beta, th);
                let rate = d.mesh.transmission_error(y[3], beta_rate, th_rate);
                let f = railwear_gear::mesh_force_with(dte, rate, pattern, &d.mesh, stresses);
                (
                    [
                        y[1],
                        (torque - coupling) / im,
                        y[3],
                        (coupling + f.torque_pinion) / ipn,
                    ],
                    f.torque_gear,
                    f.torque_housing,
                    [f.normal, dte, f.stress_hertz, f.stress_nominal],
                )
            };
            let (mut gear_sum, mut housing_sum) = (0.0, 0.0);
            let mut start = pattern_at(t);
            for i in 0..m {
                let tau = t + i as f64 * dh;
                let (mid, end) = (pattern_at(tau + 0.5 * dh), pattern_at(tau + dh));
                let (k1, g1, h1, sample) = rhs(tau, &y, &start, true);
                stats.push(sample);
                let y2 = std::array::from_fn(|j| y[j] + 0.5 * dh * k1[j]);
                let (k2, g2, h2, _) = rhs(tau + 0.5 * dh, &y2, &mid, false);
                let y3 = std::array::from_fn(|j| y[j] + 0.5 * dh * k2[j]);
                let (k3, g3, h3, _) = rhs(tau + 0.5 * dh, &y3, &mid, false);
                let y4 = std::array::from_fn(|j| y[j] + dh * k3[j]);
                let (k4, g4, h4, _) = rhs(tau + dh, &y4, &end, false);
                for j in 0..4 {
                    y[j] += dh / 6.0 * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j]);
                }
                // The RK4 weights give the step's mean torque (the impulse over dh).
                gear_sum += (g1 + 2.0 * (g2 + g3) + g4) / 6.0;
                housing_sum += (h1 + 2.0 * (h2 + h3) + h4) / 6.0;
                start = end;
            }
            x[ir] = y[0];
            x[n + ir] = y[1];
            x[ip] = y[2];
            x[n + ip] = y[3];
            means.push([gear_sum / m as f64, housing_sum / m as f64, torque]);
        }
        self.gear_stats = all_stats;
        self.split = Some(means);
        self.spec.traction = Some(tr);
    }

    /// In multi-rate mode, zeroes the coarse integrator's rates of rotors and pinions
    /// (they were advanced by [`CarModel::advance_drives`]).
    pub(super) fn clear_drive_rates(&self, dxdt: &mut [f64]) {
        if self.split.is_none() {
            return;
        }
        if let Some(tr) = &self.spec.traction {
            let n = self.n_dof;
            for d in &tr.drives {
                for b in [d.rotor, d.pinion] {
                    let i = self.dof_start[b];
                    dxdt[i] = 0.0;
                    dxdt[n + i] = 0.0;
                }
            }
        }
    }
}
