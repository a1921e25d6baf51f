//! Quantities of the car files: numbers with a unit, and arithmetic expressions over
//! named parameters, checked for their dimension.
//!
//! A value is a plain number (SI units), a number with a unit (`"20 mm"`, `"1.2 MN/m"`,
//! `"20 deg"`) or an expression (`"-(carbody_mass * g / 8 + frame_mass * g / 4)"`) of
//! numbers, parameter names and the constants `pi` and `g` (9.81 m/s²) with `+ - * /`
//! and parentheses, evaluated left to right in the usual precedence (so the operations
//! are those of the same formula in code, bit for bit). Dimensions are exponents of
//! kg, m and s (radians count as 1). A bare number is dimensionless in `*` and `/` and
//! takes the other side's dimension in `+` and `-`, so `h_axle - 0.1` stays a length.
//!
//! Units are in `unit`, expressions in `expression`.

mod expression;
mod unit;

pub use expression::evaluate;
pub use unit::{parse_unit, unit_symbols, Unit};

/// Exponents of kg, m, s.
pub type Dim = [i8; 3];

/// Dimensionless.
pub const ONE: Dim = [0, 0, 0];
/// Mass (kg).
pub const MASS: Dim = [1, 0, 0];
/// Length (m).
pub const LENGTH: Dim = [0, 1, 0];
/// Moment of inertia (kg m²).
pub const INERTIA: Dim = [1, 2, 0];
/// Force (N).
pub const FORCE: Dim = [1, 1, -2];
/// Stiffness (N/m).
pub const STIFFNESS: Dim = [1, 0, -2];
/// Damping (N s/m).
pub const DAMPING: Dim = [1, 0, -1];
/// Speed (m/s).
pub const SPEED: Dim = [0, 1, -1];
/// Torsional stiffness, torque, energy (N m/rad = N m = J).
pub const TORQUE: Dim = [1, 2, -2];
/// Torsional damping (N m s/rad).
pub const TORSIONAL_DAMPING: Dim = [1, 2, -1];
/// Power (W).
pub const POWER: Dim = [1, 2, -3];
/// Angular speed (rad/s).
pub const ANGULAR_SPEED: Dim = [0, 0, -1];
/// Pressure, elastic modulus (Pa).
pub const PRESSURE: Dim = [1, -1, -2];
/// Time (s).
pub const TIME: Dim = [0, 0, 1];
/// Gain of a speed controller, torque per speed (N m per m/s = N s).
pub const TORQUE_PER_SPEED: Dim = [1, 1, -1];
/// Integral gain of a speed controller (N m per m/s per s = N).
pub const TORQUE_PER_DISTANCE: Dim = FORCE;
/// Running-resistance coefficient of v (N s/m).
pub const RESISTANCE_LINEAR: Dim = DAMPING;
/// Running-resistance coefficient of v² (N s²/m², kg/m).
pub const RESISTANCE_QUADRATIC: Dim = [1, -1, 0];

/// A value with its dimension; `None` for a bare number, whose dimension adapts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quantity {
    /// Value in SI units.
    pub value: f64,
    /// Dimension, or `None` for a bare number.
    pub dim: Option<Dim>,
}

/// The SI name of a dimension, with the usual unit where there is one.
pub fn dim_name(d: Dim) -> String {
    let named: [(Dim, &str); 17] = [
        (ONE, "1 (dimensionless, or rad)"),
        (MASS, "kg"),
        (LENGTH, "m"),
        (INERTIA, "kg m2"),
        (FORCE, "N"),
        (STIFFNESS, "N/m"),
        (DAMPING, "N s/m"),
        (SPEED, "m/s"),
        (TORQUE, "N m (N m/rad, J)"),
        (TORSIONAL_DAMPING, "N m s/rad"),
        (POWER, "W"),
        (ANGULAR_SPEED, "rad/s"),
        (PRESSURE, "Pa"),
        (TIME, "s"),
        (TORQUE_PER_SPEED, "N s (N m per m/s)"),
        (RESISTANCE_QUADRATIC, "kg/m (N s2/m2)"),
        ([0, 1, -2], "m/s2"),
    ];
    if let Some((_, n)) = named.iter().find(|(k, _)| *k == d) {
        return (*n).to_string();
    }
    let mut parts = Vec::new();
    for (e, s) in d.iter().zip(["kg", "m", "s"]) {
        match e {
            0 => {}
            1 => parts.push(s.to_string()),
            _ => parts.push(format!("{s}^{e}")),
        }
    }
    parts.join(" ")
}
