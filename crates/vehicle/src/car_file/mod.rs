//! Car files: a car's bodies, force elements, wheelsets and drives as a TOML document a
//! user writes, with named parameters (value, unit, source) that the entries use in
//! expressions. [`CarFile::parse`] reads and checks the document's form,
//! [`CarFile::build`] evaluates it into a [`CarSpec`] (with parameter overrides) and
//! checks the model (names, dimensions, ranges, that every body is held),
//! [`CarFile::render`] writes it back. Every error names the file, the entry and the
//! field.
//!
//! The format (`format = 1`), in brief (the README's "Your own car and line" has a
//! worked example):
//!
//! ```toml
//! format = 1
//! name = "my coach"
//! wheel_radius = "0.46 m"
//! [parameters]
//! carbody_mass = { value = 32000, unit = "kg", range = "positive", source = "..." }
//! [track]                        # vertical rail support under each wheel
//! mass = 150
//! stiffness = "84 MN/m"
//! damping = "100 kN s/m"
//! [coupler]                      # optional: draw gear pulling the carbody
//! k = "5 MN/m"
//! c = 1e5
//! [[bodies]]                     # the first body is the carbody
//! name = "carbody"
//! kind = "rigid"                 # rigid | wheelset | axle_box | spin
//! mass = "carbody_mass"
//! inertia = [56800, "1970 t m2", 1970e3]
//! x = 0                          # forward of the car centre
//! height = "1.8 m"               # above the rail tops
//! [[elements]]
//! name = "secondary spring left"
//! type = "spring"                # spring | damper | bump_stop
//! a = { body = "bogie frame 1", at = [0, 1.0, 0.3] }
//! b = { body = "carbody", at = [9.5, 1.0, -1.1] }
//! k = ["160 kN/m", "160 kN/m", "430 kN/m"]
//! ```
//!
//! Values are numbers in SI units, `"<number> <unit>"` strings, or expressions over the
//! parameters ([`crate::quantity`]); each field's dimension is checked.

use crate::car::{BodyKind, CarSpec, Point};
use crate::quantity::{self, Dim};

mod build;
mod held;
mod parse;
mod render;
mod scope;
mod traction;

pub use build::BuiltCar;

/// Version of the car-file format this crate reads and writes.
pub const FORMAT: i64 = 1;

/// An error in a car file: which file, which entry, which field, and what is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}: {entry}{}: {message}", field_text(.field))]
pub struct CarFileError {
    /// The file (or the name it was given under).
    pub file: String,
    /// The entry: `element "air spring 1 left"`, `body "carbody"`, `parameter
    /// "carbody_mass"`, `traction.motor`, or `document`.
    pub entry: String,
    /// The field, e.g. `k[2]`, when one is to blame.
    pub field: Option<String>,
    /// What is wrong.
    pub message: String,
}

fn field_text(field: &Option<String>) -> String {
    field
        .as_ref()
        .map(|f| format!(", field `{f}`"))
        .unwrap_or_default()
}

/// A value as written: a number (SI) or a text (`"20 mm"` or an expression).
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A plain number, in SI units.
    Number(f64),
    /// A number with its unit, or an expression over the parameters.
    Text(String),
}

/// Allowed range of a parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Range {
    /// Any finite value.
    Any,
    /// Finite and > 0.
    Positive,
    /// Finite and >= 0.
    NonNegative,
}

impl Range {
    fn name(self) -> &'static str {
        match self {
            Range::Any => "any",
            Range::Positive => "positive",
            Range::NonNegative => "non-negative",
        }
    }
}

/// A named parameter of a car file.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// Name, as the expressions use it.
    pub name: String,
    /// Value: a number in `unit`, or a text.
    pub value: Value,
    /// Unit of `value` (and its dimension).
    pub unit: String,
    /// Allowed range.
    pub range: Range,
    /// Where the number comes from (a reference, or "Assumption: ...").
    pub source: String,
}

/// A parameter's value after evaluation (and overrides).
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterValue {
    /// Name.
    pub name: String,
    /// Value in SI units.
    pub value: f64,
    /// Unit as written in the file.
    pub unit: String,
    /// Allowed range.
    pub range: Range,
    /// Source.
    pub source: String,
}

/// Kind of a body entry.
#[derive(Debug, Clone, PartialEq)]
pub enum BodyKindEntry {
    /// 6 DOF.
    Rigid,
    /// 6 DOF on the rails.
    Wheelset,
    /// One rotation about the axle of `wheelset`, at `lateral`.
    AxleBox {
        /// Name of the wheelset.
        wheelset: String,
        /// Lateral place on the axle.
        lateral: Value,
    },
    /// A rotor or pinion of a drive (1 DOF; its ratio is the drive's gear ratio).
    Spin,
}

/// A body as written.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyEntry {
    /// Name.
    pub name: String,
    /// Kind.
    pub kind: BodyKindEntry,
    /// Mass (0 for axle boxes and spin bodies, whose mass their wheelset carries).
    pub mass: Value,
    /// Roll, pitch, yaw inertia; one value (about the axle) for 1-DOF bodies.
    pub inertia: Vec<Value>,
    /// Longitudinal position of the centre of mass from the car centre.
    pub x: Value,
    /// Height of the centre of mass above the rail tops.
    pub height: Value,
    /// Optional note of where the numbers come from.
    pub source: Option<String>,
}

/// A point on a body as written.
#[derive(Debug, Clone, PartialEq)]
pub struct PointEntry {
    /// Body name.
    pub body: String,
    /// Offset from the body's centre (an axle box: from the box centre), body axes.
    pub at: [Value; 3],
}

/// What an element is.
#[derive(Debug, Clone, PartialEq)]
pub enum ElementKind {
    /// Linear spring–damper per axis, preload, torsional springs.
    Spring {
        /// Stiffness per axis.
        k: [Value; 3],
        /// Damping per axis.
        c: [Value; 3],
        /// Static force on `a`.
        preload: [Value; 3],
        /// Torsional stiffness on the relative rotations.
        k_rot: [Value; 3],
    },
    /// Damper with blow-off along one axis with a series stiffness.
    Damper {
        /// 0 x, 1 y, 2 z.
        axis: usize,
        /// Damping below the knee.
        c1: Value,
        /// Knee speed.
        knee: Value,
        /// Damping above the knee.
        c2: Value,
        /// Series stiffness.
        k_series: Value,
    },
    /// Stop along one axis beyond its clearance (the first deflection).
    BumpStop {
        /// Axis.
        axis: usize,
        /// Deflections of the characteristic.
        deflection: Vec<Value>,
        /// Forces of the characteristic.
        force: Vec<Value>,
    },
}

/// A force element as written.
#[derive(Debug, Clone, PartialEq)]
pub struct ElementEntry {
    /// Name.
    pub name: String,
    /// First point.
    pub a: PointEntry,
    /// Second point.
    pub b: PointEntry,
    /// Law.
    pub kind: ElementKind,
    /// Optional source note.
    pub source: Option<String>,
}

/// One motored axle as written: the names of its bodies.
#[derive(Debug, Clone, PartialEq)]
pub struct DriveEntry {
    /// Wheelset driven.
    pub wheelset: String,
    /// Motor rotor (spin body).
    pub rotor: String,
    /// Pinion (spin body).
    pub pinion: String,
    /// Gearbox housing (axle box of the wheelset).
    pub gearbox: String,
    /// Motor housing (rigid body).
    pub motor_housing: String,
}

/// The traction of a motor car as written: one transmission type for all its drives.
#[derive(Debug, Clone, PartialEq)]
pub struct TractionEntry {
    /// Running resistance r0, r1, r2 of R(v) = r0 + r1 v + r2 v².
    pub resistance: [Value; 3],
    /// Speed controller kp, ki, t_track.
    pub controller: [Value; 3],
    /// Motor max_torque, rated_power, max_speed (its rotor inertia is the rotor body's).
    pub motor: [Value; 3],
    /// Coupling stiffness, damping.
    pub coupling: [Value; 2],
    /// Gear: z1, z2.
    pub teeth: [i32; 2],
    /// Gear: mn, alpha_n, beta, b, x1, x2, hfp, youngs_modulus, poisson.
    pub gear: [Value; 9],
    /// Mesh: backlash_half_gap, damping_ratio, tooth_friction.
    pub mesh: [Value; 3],
    /// The drives.
    pub drives: Vec<DriveEntry>,
    /// Optional source note.
    pub source: Option<String>,
}

/// A car file as written.
#[derive(Debug, Clone, PartialEq)]
pub struct CarFile {
    /// The file's name, for messages.
    pub file: String,
    /// Name of the car type.
    pub name: String,
    /// Optional description.
    pub description: Option<String>,
    /// Nominal rolling radius.
    pub wheel_radius: Value,
    /// Parameters, in the file's order.
    pub parameters: Vec<Parameter>,
    /// Rail support under each wheel: mass, stiffness, damping.
    pub track: [Value; 3],
    /// Draw gear k, c, if any.
    pub coupler: Option<[Value; 2]>,
    /// Bodies; the first is the carbody.
    pub bodies: Vec<BodyEntry>,
    /// Force elements.
    pub elements: Vec<ElementEntry>,
    /// Traction, for a motor car.
    pub traction: Option<TractionEntry>,
}

const GEAR_FIELDS: [(&str, Dim); 9] = [
    ("mn", quantity::LENGTH),
    ("alpha_n", quantity::ONE),
    ("beta", quantity::ONE),
    ("b", quantity::LENGTH),
    ("x1", quantity::ONE),
    ("x2", quantity::ONE),
    ("hfp", quantity::LENGTH),
    ("youngs_modulus", quantity::PRESSURE),
    ("poisson", quantity::ONE),
];
const MESH_FIELDS: [(&str, Dim); 3] = [
    ("backlash_half_gap", quantity::LENGTH),
    ("damping_ratio", quantity::ONE),
    ("tooth_friction", quantity::ONE),
];
const MOTOR_FIELDS: [(&str, Dim); 3] = [
    ("max_torque", quantity::TORQUE),
    ("rated_power", quantity::POWER),
    ("max_speed", quantity::ANGULAR_SPEED),
];
const CONTROLLER_FIELDS: [(&str, Dim); 3] = [
    ("kp", quantity::TORQUE_PER_SPEED),
    ("ki", quantity::TORQUE_PER_DISTANCE),
    ("t_track", quantity::TIME),
];
const COUPLING_FIELDS: [(&str, Dim); 2] = [
    ("stiffness", quantity::TORQUE),
    ("damping", quantity::TORSIONAL_DAMPING),
];
const RESISTANCE_DIMS: [Dim; 3] = [
    quantity::FORCE,
    quantity::RESISTANCE_LINEAR,
    quantity::RESISTANCE_QUADRATIC,
];
const AXES: [&str; 3] = ["x", "y", "z"];

/// Nominal position of a point in the car (x forward of the car centre, y left, z above
/// the rail tops), m.
pub fn point_position(spec: &CarSpec, p: &Point) -> [f64; 3] {
    let b = &spec.bodies[p.body];
    let (x, y, z) = match b.kind {
        BodyKind::AxleBox { wheelset, lateral } => {
            (spec.bodies[wheelset].longitudinal, lateral, b.height)
        }
        _ => (b.longitudinal, 0.0, b.height),
    };
    [x + p.offset[0], y + p.offset[1], z + p.offset[2]]
}
