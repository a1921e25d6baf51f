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
//!
//! The model in the order a run uses it: `spec` the car's data, `assemble` the model
//! built from it (checks, element points resolved), `frames` the track-following frames
//! and the points' kinematics, `motion` the equations of motion, `drives` the traction
//! (single-rate and multi-rate).

use crate::track::{Track, TrackPoint};
use crate::wheelrail::{
    rail_tilt, wheel_contacts, ContactLaw, ContactState, ContactTable, RailOffsets,
    WheelsetKinematics,
};
use crate::VehicleError;
use railwear_contact::CreepTable;

mod assemble;
mod drives;
mod frames;
mod motion;
mod spec;

pub use drives::{GearSample, GearStats};
pub use spec::{
    Body, BodyKind, CarSpec, DamperCurve, DriveSpec, Element, Point, StopCurve, TrackFlexibility,
    Traction, GRAVITY, GROUND,
};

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

impl CarModel {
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
}
