//! Multibody model of a railway car in track-following frames.
//!
//! # Formulation
//! Every body is described relative to its own track-following frame: a frame that runs
//! along the track centreline at the speed V, at the body's nominal longitudinal place in
//! the car, carrying the track's curvature and cant there. Rotations relative to that
//! frame are small, so the mass matrix is constant and diagonal. The frame's motion gives
//! each body the centripetal and gravity components of a canted curve, the yaw
//! acceleration V² dκ/ds of the transitions, and the wheelsets (spinning at V/r0 + dβ/dt)
//! the gyroscopic moments of the absolute yaw and roll rates (Resal frame).
//!
//! A force element connects points of two bodies. Both points are expressed in the
//! track frame at the element's nominal longitudinal position: a straight body seen from a
//! frame Δ further along a curve is offset by -κ Δ²/2 and turned by -κ Δ, and the cant
//! there differs by the cant ramp; these offsets and their rates (the frames move along
//! the track at V) enter every deflection. So in a curve the carbody's chord, the bogies'
//! rotation under it (yaw dampers) and the roll of the cant ramps come out of the
//! kinematics.
//!
//! Axle boxes ride on their axle (the axle's translation and roll/yaw move them) and have
//! one rotation about it; the forces on a box go to its wheelset, the moments about the
//! axle to the box.
//!
//! Generalised coordinates per rigid body: x, y, z (m; forward, left, up) and roll, pitch,
//! yaw (rad; right-handed about x, y, z). For a wheelset the pitch coordinate is the spin
//! angle relative to the nominal rolling V t / r0. An axle box has its pitch only.

use crate::track::{Track, TrackPoint};
use crate::wheelrail::{
    rail_tilt, wheel_contacts, ContactLaw, ContactState, ContactTable, RailOffsets,
    WheelsetKinematics,
};
use crate::VehicleError;
use railwear_contact::CreepTable;

/// Gravitational acceleration (m/s²), standard gravity.
pub const GRAVITY: f64 = 9.81;

/// What a body is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BodyKind {
    /// Carbody, bogie frame, motor housing: 6 DOF.
    Rigid,
    /// Wheelset: 6 DOF, its pitch the spin relative to the nominal rolling.
    Wheelset,
    /// Axle box on wheelset `wheelset` (body index) at lateral position `lateral` (m):
    /// 1 DOF, the rotation about the axle.
    AxleBox {
        /// Body index of the wheelset.
        wheelset: usize,
        /// Lateral position on the axle (m, positive to the left).
        lateral: f64,
    },
    /// A rotor or pinion: 1 DOF, its rotation relative to the nominal turning at the
    /// running speed (`ratio` V / r0 in its own forward sense). No force element attaches
    /// to it: the drive ([`DriveSpec`]) connects it.
    Spin {
        /// Nominal speed over the wheelset's V / r0 (the gear ratio).
        ratio: f64,
    },
}

/// One motored axle: traction motor, flexible coupling, pinion, gear mesh, gear wheel on
/// the wheelset, gearbox housing.
#[derive(Debug, Clone, PartialEq)]
pub struct DriveSpec {
    /// Body indices: the wheelset, the rotor and pinion ([`BodyKind::Spin`]), the gearbox
    /// housing (an [`BodyKind::AxleBox`] of the wheelset) and the motor housing (rigid).
    pub wheelset: usize,
    /// Rotor.
    pub rotor: usize,
    /// Pinion.
    pub pinion: usize,
    /// Gearbox housing.
    pub gearbox: usize,
    /// Motor housing (stator), which takes the motor's reaction torque.
    pub motor_housing: usize,
    /// The gear mesh element.
    pub mesh: railwear_gear::MeshParams,
    /// Rotor–pinion coupling.
    pub coupling: railwear_gear::Coupling,
    /// The traction motor.
    pub motor: railwear_gear::TractionMotor,
}

/// Traction of a motor car: one speed controller for its motors, holding the carbody at
/// the running speed against the car's running resistance.
#[derive(Debug, Clone, PartialEq)]
pub struct Traction {
    /// The drives.
    pub drives: Vec<DriveSpec>,
    /// Speed controller (error in m/s of carbody speed).
    pub controller: railwear_gear::SpeedController,
    /// Running resistance on the carbody R(v) = r0 + r1 v + r2 v² (N).
    pub resistance: [f64; 3],
}

/// One body of the car.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// Name, for messages and outputs.
    pub name: String,
    /// Kind.
    pub kind: BodyKind,
    /// Mass (kg); an axle box's mass is carried by its wheelset (0 here).
    pub mass: f64,
    /// Principal moments of inertia about x, y, z (kg m²).
    pub inertia: [f64; 3],
    /// Longitudinal position of the centre of mass from the car centre (m, forward +).
    pub longitudinal: f64,
    /// Height of the centre of mass above the rail tops (m).
    pub height: f64,
}

/// A point on a body: offset from its centre of mass (an axle box: from the box centre on
/// the axle), in the body's axes (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    /// Body index, or [`GROUND`] for the track frame.
    pub body: usize,
    /// Offset (m).
    pub offset: [f64; 3],
}

/// Body index meaning the track frame itself (a point fixed in the running frame).
pub const GROUND: usize = usize::MAX;

/// Force–velocity law of a hydraulic damper: c1 up to the knee speed, c2 beyond (the
/// usual blow-off characteristic), odd.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DamperCurve {
    /// Damping below the knee (N s/m).
    pub c1: f64,
    /// Knee (blow-off) speed (m/s).
    pub knee: f64,
    /// Damping above the knee (N s/m).
    pub c2: f64,
}

impl DamperCurve {
    /// Damper force at velocity `v`.
    pub fn force(&self, v: f64) -> f64 {
        let a = v.abs();
        let f = if a <= self.knee {
            self.c1 * a
        } else {
            self.c1 * self.knee + self.c2 * (a - self.knee)
        };
        f.copysign(v)
    }

    /// Velocity at which the damper gives force `f` (the inverse of [`Self::force`]).
    pub fn velocity(&self, f: f64) -> f64 {
        let a = f.abs();
        let f_knee = self.c1 * self.knee;
        let v = if a <= f_knee {
            a / self.c1
        } else {
            self.knee + (a - f_knee) / self.c2
        };
        v.copysign(f)
    }
}

/// Piecewise-linear force–deflection characteristic of a bump stop beyond its clearance:
/// points (deflection from the rest position, force), deflections increasing, the first
/// force 0 at the clearance; extrapolated with the last slope.
#[derive(Debug, Clone, PartialEq)]
pub struct StopCurve {
    /// Deflections (m).
    pub deflection: Vec<f64>,
    /// Forces (N).
    pub force: Vec<f64>,
}

impl StopCurve {
    fn at(&self, u: f64) -> f64 {
        let a = u.abs();
        let d = &self.deflection;
        let f = &self.force;
        if a <= d[0] {
            return 0.0;
        }
        let n = d.len();
        let mut i = 0;
        while i + 2 < n && a > d[i + 1] {
            i += 1;
        }
        let slope = (f[i + 1] - f[i]) / (d[i + 1] - d[i]);
        (f[i] + slope * (a - d[i])).copysign(u)
    }
}

/// Force elements.
#[derive(Debug, Clone, PartialEq)]
pub enum Element {
    /// Linear spring–damper in the three axes between two points, with the static force
    /// `preload` on point `a` (the point `b` gets the opposite), and torsional springs
    /// on the relative rotations. The force on `a` is k (r_b - r_a) + c (v_b - v_a) + preload.
    Bushing {
        /// Name.
        name: String,
        /// First point.
        a: Point,
        /// Second point.
        b: Point,
        /// Stiffness per axis (N/m).
        k: [f64; 3],
        /// Damping per axis (N s/m).
        c: [f64; 3],
        /// Static force on `a` (N).
        preload: [f64; 3],
        /// Torsional stiffness on the relative rotations (N m/rad).
        k_rot: [f64; 3],
    },
    /// A damper along one axis with a spring in series (its rubber mounts): one extra state,
    /// the damper's own stroke.
    SeriesDamper {
        /// Name.
        name: String,
        /// First point.
        a: Point,
        /// Second point.
        b: Point,
        /// Axis (0 x, 1 y, 2 z).
        axis: usize,
        /// Damper law.
        curve: DamperCurve,
        /// Series stiffness (N/m).
        k_series: f64,
    },
    /// A stop along one axis acting beyond its clearance.
    BumpStop {
        /// Name.
        name: String,
        /// First point.
        a: Point,
        /// Second point.
        b: Point,
        /// Axis.
        axis: usize,
        /// Characteristic.
        curve: StopCurve,
    },
}

/// A car: bodies, elements and wheelsets.
#[derive(Debug, Clone, PartialEq)]
pub struct CarSpec {
    /// Name of the car type.
    pub name: String,
    /// Bodies.
    pub bodies: Vec<Body>,
    /// Force elements.
    pub elements: Vec<Element>,
    /// Longitudinal coupler to the running frame on the carbody (stiffness N/m, damping
    /// N s/m): the unpowered car is pulled at the set speed through it.
    pub coupler: Option<(f64, f64)>,
    /// Nominal rolling radius (m).
    pub wheel_radius: f64,
    /// Vertical flexibility of the track under each wheel.
    pub track: TrackFlexibility,
    /// Traction (motor car), or none (unpowered car).
    pub traction: Option<Traction>,
}

/// The track's vertical flexibility under each wheel: a rail mass running with the
/// wheel on a spring and damper to the ground (the point receptance of a rail on its
/// pads and support, in its simplest form). With a rigid track the wheelset's bounce on
/// the Hertz stiffness (about 200 Hz) would be undamped and the short-wave
/// irregularities' wheel loads far too large. The lateral track is rigid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackFlexibility {
    /// Participating rail (and fastening) mass per wheel (kg).
    pub mass: f64,
    /// Support stiffness per wheel (N/m).
    pub stiffness: f64,
    /// Support damping per wheel (N s/m).
    pub damping: f64,
}

impl CarSpec {
    /// Static load of each wheel (N): the car's weight over its wheels.
    pub fn static_wheel_load(&self) -> f64 {
        let mass: f64 = self.bodies.iter().map(|b| b.mass).sum();
        let wheels = self
            .bodies
            .iter()
            .filter(|b| b.kind == BodyKind::Wheelset)
            .count()
            * 2;
        mass * GRAVITY / wheels as f64
    }

    /// Degrees of freedom: 6 per rigid body and wheelset, 1 per axle box.
    pub fn dof(&self) -> usize {
        self.bodies
            .iter()
            .map(|b| match b.kind {
                BodyKind::AxleBox { .. } | BodyKind::Spin { .. } => 1,
                _ => 6,
            })
            .sum()
    }
}

/// Per-RHS cache of the frame offsets of one (body, element place) pair.
#[derive(Debug, Clone, Copy, Default)]
struct FrameOffset {
    dy: f64,
    dyaw: f64,
    droll: f64,
    dy_rate: f64,
    dyaw_rate: f64,
    droll_rate: f64,
}

/// A point resolved for the time loop.
#[derive(Debug, Clone, Copy)]
struct Resolved {
    /// Body whose coordinates move the point (for an axle box: its wheelset).
    carrier: usize,
    /// Axle box whose pitch also moves it, if any.
    axle_box: Option<usize>,
    /// Offset from the carrier's centre of mass (m).
    offset: [f64; 3],
    /// Offset from the axle box centre (m), for its pitch.
    box_offset: [f64; 3],
    /// Index into the frame-offset cache, if the element sits away from the carrier.
    frame: Option<usize>,
}

#[derive(Debug, Clone)]
enum Prepared {
    Bushing {
        a: Resolved,
        b: Resolved,
        k: [f64; 3],
        c: [f64; 3],
        preload: [f64; 3],
        k_rot: [f64; 3],
    },
    Series {
        a: Resolved,
        b: Resolved,
        axis: usize,
        curve: DamperCurve,
        k_series: f64,
        state: usize,
    },
    Stop {
        a: Resolved,
        b: Resolved,
        axis: usize,
        curve: StopCurve,
    },
}

/// The car on a track as an ODE system.
#[derive(Debug, Clone)]
pub struct CarModel {
    spec: CarSpec,
    /// First generalised coordinate of each body.
    dof_start: Vec<usize>,
    n_dof: usize,
    n_aux: usize,
    prepared: Vec<Prepared>,
    /// (body, longitudinal place) pairs needing frame offsets.
    frame_pairs: Vec<(usize, f64)>,
    frame_cache: Vec<FrameOffset>,
    wheelsets: Vec<usize>,
    table: ContactTable,
    creep: &'static CreepTable,
    law: ContactLaw,
    track: Track,
    speed: f64,
    s_start: f64,
    /// Scratch: generalised forces.
    q_force: Vec<f64>,
    /// Track point at each body.
    body_track: Vec<TrackPoint>,
    /// Gravity and the running frame's inertial loads on each body (lateral, vertical
    /// force, yaw moment; zero for boxes and rotors).
    body_loads: Vec<[f64; 3]>,
    /// Rail positions (irregularities) under each wheelset.
    wheel_rails: Vec<RailOffsets>,
    /// Time of `body_track`, `frame_cache`, `body_loads` and `wheel_rails` (NaN before
    /// the first evaluation): they depend on time only, RK4's two middle stages share
    /// one and a step's last stage is the next step's first.
    frames_at: f64,
    /// Last evaluated contacts (filled on every RHS).
    contacts: Vec<[ContactState; 2]>,
    /// Auxiliary state of the speed controller's integrator (motor car).
    controller_state: Option<usize>,
    /// Gear outputs of the last evaluation, per drive.
    gear: Vec<GearSample>,
    /// Multi-rate mode: the drives' mean torques on (wheelset spin, gearbox housing) and
    /// the held motor torque over the current coarse step; rotors and pinions are then
    /// advanced by [`CarModel::advance_drives`], not by the coarse integrator.
    split: Option<Vec<[f64; 3]>>,
    /// Running gear statistics per drive.
    gear_stats: Vec<GearStats>,
    /// Single-rate runs: the step start at which the next evaluation samples the meshes.
    stats_at: Option<f64>,
}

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

    /// Degrees of freedom.
    pub fn dof(&self) -> usize {
        self.n_dof
    }
    /// Length of the state vector: positions, velocities, damper strokes, and the rail
    /// masses' deflections and velocities (2 per wheel).
    pub fn state_len(&self) -> usize {
        2 * self.n_dof + self.n_aux + 4 * self.wheelsets.len()
    }

    /// First state of the rail masses (deflections of the wheels in order, then their
    /// velocities).
    fn rail_start(&self) -> usize {
        2 * self.n_dof + self.n_aux
    }
    /// The car's spec.
    pub fn spec(&self) -> &CarSpec {
        &self.spec
    }
    /// Running speed (m/s).
    pub fn speed(&self) -> f64 {
        self.speed
    }
    /// Body indices of the wheelsets, front to rear.
    pub fn wheelsets(&self) -> &[usize] {
        &self.wheelsets
    }
    /// First coordinate of body `i` in the state.
    pub fn dof_start(&self, i: usize) -> usize {
        self.dof_start[i]
    }
    /// Contacts of the last right-hand-side evaluation, per wheel (wheelset-major, left
    /// then right) and contact.
    pub fn contacts(&self) -> &[[ContactState; 2]] {
        &self.contacts
    }
    /// Arc length of the car centre at time `t` (s).
    pub fn position(&self, t: f64) -> f64 {
        self.s_start + self.speed * t
    }
    /// Gear outputs of the last right-hand-side evaluation, per drive.
    pub fn gear(&self) -> &[GearSample] {
        &self.gear
    }

    /// Running gear statistics of the run so far, per drive.
    pub fn gear_stats(&self) -> &[GearStats] {
        &self.gear_stats
    }

    /// Single-rate runs: the evaluation at `t` (a step start) samples the meshes.
    pub fn sample_gear_at(&mut self, t: f64) {
        self.stats_at = Some(t);
    }

    /// The wheel–rail contact table.
    pub fn table(&self) -> &ContactTable {
        &self.table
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

    /// Position and velocity of a resolved point in its element's frame.
    #[inline]
    fn kinematics(&self, r: &Resolved, x: &[f64]) -> ([f64; 3], [f64; 3], [f64; 3]) {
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
    fn apply(&mut self, r: &Resolved, f: [f64; 3]) {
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
    fn apply_moment(&mut self, r: &Resolved, m: [f64; 3]) {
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
    fn update_frames(&mut self, t: f64) {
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

impl CarModel {
    /// Adds the drives' torques and the controller's rate; records the gear outputs.
    fn traction(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) {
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
    fn clear_drive_rates(&self, dxdt: &mut [f64]) {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn damper_curve_and_its_inverse() {
        let c = DamperCurve {
            c1: 2.4525e6,
            knee: 0.004,
            c2: 49.95e3,
        };
        for v in [-0.3, -0.01, -0.004, -1e-4, 0.0, 2e-3, 0.004, 0.05, 1.0] {
            let f = c.force(v);
            assert!((c.velocity(f) - v).abs() < 1e-12, "{v}");
            assert!(f * v >= 0.0);
        }
        // Continuous at the knee, slopes c1 then c2.
        assert!((c.force(0.004) - 9810.0).abs() < 1e-6);
        assert!((c.force(0.014) - c.force(0.004) - 499.5).abs() < 1e-6);
    }

    #[test]
    fn bump_stop_acts_beyond_its_clearance_only() {
        let s = StopCurve {
            deflection: vec![0.020, 0.026, 0.032],
            force: vec![0.0, 2e3, 5e3],
        };
        assert_eq!(s.at(0.019), 0.0);
        assert_eq!(s.at(-0.015), 0.0);
        assert!((s.at(0.023) - 1e3).abs() < 1e-9);
        assert!((s.at(-0.029) + 3.5e3).abs() < 1e-9);
        // Beyond the table: the last slope.
        assert!((s.at(0.035) - 6.5e3).abs() < 1e-9);
    }

    #[test]
    fn preset_has_fifteen_bodies_and_fifty_dof() {
        let spec = crate::preset::unpowered_crh380a();
        assert_eq!(spec.bodies.len(), 15);
        assert_eq!(spec.dof(), 50);
        // The preloads carry the weight: air springs the carbody, primary springs the
        // carbody and frames.
        let mut air = 0.0;
        let mut primary = 0.0;
        for e in &spec.elements {
            if let Element::Bushing { name, preload, .. } = e {
                if name.starts_with("air spring") {
                    air -= preload[2];
                } else if name.starts_with("primary spring") {
                    primary -= preload[2];
                }
            }
        }
        let m = |name: &str| -> f64 {
            spec.bodies
                .iter()
                .filter(|b| b.name.starts_with(name))
                .map(|b| b.mass)
                .sum()
        };
        assert!((air - m("carbody") * GRAVITY).abs() < 1e-6);
        assert!((primary - (m("carbody") + m("bogie")) * GRAVITY).abs() < 1e-6);
    }
}
