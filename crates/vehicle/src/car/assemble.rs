//! Assembling the model of a car: the spec checked, the degrees of freedom counted, each
//! element's points resolved to their carriers and frames.

use super::*;

/// An element axis: 0 x, 1 y, 2 z.
fn axis_ok(axis: usize) -> Result<(), VehicleError> {
    if axis <= 2 {
        Ok(())
    } else {
        Err(invalid(
            "element axis",
            axis as f64,
            "must be 0 (x), 1 (y) or 2 (z)",
        ))
    }
}

fn invalid(name: &'static str, value: f64, reason: &'static str) -> VehicleError {
    VehicleError::InvalidArgument {
        name,
        value,
        reason,
    }
}

impl CarModel {
    /// Builds the model of `spec` running at `speed` (m/s) on `track` from the car
    /// centre's arc length `s_start` (m), with the wheel–rail contact `table` and `law`.
    pub fn new(
        spec: CarSpec,
        table: ContactTable,
        law: ContactLaw,
        track: Track,
        speed: f64,
        s_start: f64,
    ) -> Result<Self, VehicleError> {
        crate::positive("speed", speed)?;
        crate::finite("s_start", s_start)?;
        crate::positive("track mass", spec.track.mass)?;
        crate::positive("track stiffness", spec.track.stiffness)?;
        crate::non_negative("track damping", spec.track.damping)?;
        crate::positive("friction", law.mu)?;
        crate::positive("shear_modulus", law.shear_modulus)?;
        let mut dof_start = Vec::with_capacity(spec.bodies.len());
        let mut n_dof = 0;
        let mut wheelsets = Vec::new();
        for (i, b) in spec.bodies.iter().enumerate() {
            dof_start.push(n_dof);
            match b.kind {
                BodyKind::Rigid | BodyKind::Wheelset => {
                    crate::positive("body mass", b.mass)?;
                    n_dof += 6;
                    if b.kind == BodyKind::Wheelset {
                        wheelsets.push(i);
                    }
                }
                BodyKind::Spin { ratio } => {
                    crate::positive("spin ratio", ratio)?;
                    n_dof += 1;
                }
                BodyKind::AxleBox { wheelset, .. } => {
                    if spec.bodies.get(wheelset).map(|w| w.kind) != Some(BodyKind::Wheelset) {
                        return Err(invalid(
                            "axle box wheelset",
                            wheelset as f64,
                            "must be the index of a wheelset",
                        ));
                    }
                    n_dof += 1;
                }
            }
            for v in b.inertia {
                crate::positive("body inertia", v)?;
            }
        }
        let mut model = Self {
            dof_start,
            n_dof,
            n_aux: 0,
            prepared: Vec::new(),
            frame_pairs: Vec::new(),
            frame_cache: Vec::new(),
            wheelsets,
            table,
            creep: CreepTable::global(),
            law,
            track,
            speed,
            s_start,
            q_force: vec![0.0; n_dof],
            body_track: Vec::new(),
            body_loads: Vec::new(),
            wheel_rails: Vec::new(),
            frames_at: f64::NAN,
            contacts: Vec::new(),
            controller_state: None,
            gear: Vec::new(),
            split: None,
            gear_stats: Vec::new(),
            stats_at: None,
            spec,
        };
        let elements = model.spec.elements.clone();
        for e in &elements {
            let p = match e {
                Element::Bushing {
                    a,
                    b,
                    k,
                    c,
                    preload,
                    k_rot,
                    ..
                } => Prepared::Bushing {
                    a: model.resolve(a, b)?,
                    b: model.resolve(b, a)?,
                    k: *k,
                    c: *c,
                    preload: *preload,
                    k_rot: *k_rot,
                },
                Element::SeriesDamper {
                    a,
                    b,
                    axis,
                    curve,
                    k_series,
                    ..
                } => {
                    crate::positive("damper c1", curve.c1)?;
                    crate::positive("damper c2", curve.c2)?;
                    crate::non_negative("damper knee", curve.knee)?;
                    axis_ok(*axis)?;
                    crate::positive("damper series stiffness", *k_series)?;
                    let state = model.n_aux;
                    model.n_aux += 1;
                    Prepared::Series {
                        a: model.resolve(a, b)?,
                        b: model.resolve(b, a)?,
                        axis: *axis,
                        curve: *curve,
                        k_series: *k_series,
                        state,
                    }
                }
                Element::BumpStop {
                    a, b, axis, curve, ..
                } => {
                    if curve.deflection.len() < 2 || curve.deflection.len() != curve.force.len() {
                        return Err(invalid(
                            "bump stop curve",
                            curve.deflection.len() as f64,
                            "needs two or more (deflection, force) points",
                        ));
                    }
                    Prepared::Stop {
                        a: model.resolve(a, b)?,
                        b: model.resolve(b, a)?,
                        axis: *axis,
                        curve: curve.clone(),
                    }
                }
            };
            model.prepared.push(p);
        }
        if let Some(tr) = &model.spec.traction {
            for d in &tr.drives {
                let kind = |i: usize| model.spec.bodies.get(i).map(|b| b.kind);
                let ok = kind(d.wheelset) == Some(BodyKind::Wheelset)
                    && matches!(kind(d.rotor), Some(BodyKind::Spin { .. }))
                    && matches!(kind(d.pinion), Some(BodyKind::Spin { .. }))
                    && matches!(kind(d.gearbox), Some(BodyKind::AxleBox { wheelset, .. }) if wheelset == d.wheelset)
                    && kind(d.motor_housing) == Some(BodyKind::Rigid);
                if !ok {
                    return Err(invalid(
                        "drive",
                        d.wheelset as f64,
                        "wheelset, rotor, pinion, gearbox housing or motor housing of the wrong kind",
                    ));
                }
                // The nominal rotations must cancel in the DTE and the coupling twist.
                let (rb1, rb2) = d.mesh.base_radii();
                for b in [d.rotor, d.pinion] {
                    if let BodyKind::Spin { ratio } = model.spec.bodies[b].kind {
                        if (ratio * rb1 / rb2 - 1.0).abs() > 1e-9 {
                            return Err(invalid(
                                "spin ratio",
                                ratio,
                                "rotor and pinion must turn at the gear ratio z2/z1",
                            ));
                        }
                    }
                }
            }
            for (i, &r) in tr.resistance.iter().enumerate() {
                if !(r.is_finite() && r >= 0.0) {
                    return Err(invalid("resistance", i as f64, "coefficients must be >= 0"));
                }
            }
            model.controller_state = Some(model.n_aux);
            model.n_aux += 1;
            model.gear = vec![GearSample::default(); tr.drives.len()];
            model.gear_stats = vec![GearStats::default(); tr.drives.len()];
        }
        model.frame_cache = vec![FrameOffset::default(); model.frame_pairs.len()];
        model.body_track = vec![TrackPoint::default(); model.spec.bodies.len()];
        model.body_loads = vec![[0.0; 3]; model.spec.bodies.len()];
        model.wheel_rails = vec![RailOffsets::default(); model.wheelsets.len()];
        model.contacts = vec![[ContactState::default(); 2]; 2 * model.wheelsets.len()];
        Ok(model)
    }

    /// Longitudinal place of a point's carrier and the point.
    fn place(&self, p: &Point) -> f64 {
        if p.body == GROUND {
            return 0.0;
        }
        let b = &self.spec.bodies[p.body];
        match b.kind {
            BodyKind::AxleBox { wheelset, .. } => {
                self.spec.bodies[wheelset].longitudinal + p.offset[0]
            }
            _ => b.longitudinal + p.offset[0],
        }
    }

    /// Resolves `p` of an element whose other end is `other`: the element sits at the
    /// longitudinal place of the lower-indexed end's point (carbody ends are placed
    /// over the bogie or axle they connect to).
    fn resolve(&mut self, p: &Point, other: &Point) -> Result<Resolved, VehicleError> {
        if p.body == GROUND {
            return Ok(Resolved {
                carrier: GROUND,
                axle_box: None,
                offset: p.offset,
                box_offset: [0.0; 3],
                frame: None,
            });
        }
        let nb = self.spec.bodies.len();
        if p.body >= nb || (other.body != GROUND && other.body >= nb) {
            return Err(invalid(
                "element body",
                p.body.max(other.body) as f64,
                "must be the index of a body",
            ));
        }
        if matches!(self.spec.bodies[p.body].kind, BodyKind::Spin { .. }) {
            return Err(invalid(
                "element body",
                p.body as f64,
                "a rotor or pinion takes no force element (the drive connects it)",
            ));
        }
        let place = 0.5 * (self.place(p) + self.place(other));
        let (carrier, axle_box, offset, box_offset) = match self.spec.bodies[p.body].kind {
            BodyKind::AxleBox { wheelset, lateral } => (
                wheelset,
                Some(p.body),
                [p.offset[0], lateral + p.offset[1], p.offset[2]],
                p.offset,
            ),
            _ => (p.body, None, p.offset, [0.0; 3]),
        };
        let l_carrier = self.spec.bodies[carrier].longitudinal;
        let delta = place - l_carrier;
        // The frame offsets are those of the element's place: both ends must sit there.
        if (offset[0] - delta).abs() > 1e-9 {
            return Err(invalid(
                "element point",
                offset[0],
                "both ends of an element must sit at the same longitudinal place",
            ));
        }
        let frame = if delta.abs() > 1e-9 {
            let key = (carrier, delta);
            let idx = match self
                .frame_pairs
                .iter()
                .position(|&(b, d)| b == key.0 && (d - key.1).abs() < 1e-9)
            {
                Some(i) => i,
                None => {
                    self.frame_pairs.push(key);
                    self.frame_pairs.len() - 1
                }
            };
            Some(idx)
        } else {
            None
        };
        Ok(Resolved {
            carrier,
            axle_box,
            offset,
            box_offset,
            frame,
        })
    }
}
