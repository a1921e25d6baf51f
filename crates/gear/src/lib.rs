//! The traction transmission of a motor car: ISO 6336 helical gear pair, traction
//! motor, speed controller and flexible coupling.
//!
//! * [`GearPair`]: validated geometry (pressure angles, diameters, centre distance,
//!   contact and overlap ratios), ISO 6336-1 method B mesh stiffness and the
//!   ISO 6336-2 nominal contact stress.
//! * [`MeshParams`] and [`mesh_force`]: the allocation-free mesh force element used in
//!   the time loop (time-varying stiffness by slices across the face with the
//!   single-pair stiffness varying along the path of contact, backlash dead zone,
//!   viscous damping, Coulomb tooth friction), its dynamic transmission error with the
//!   gearbox housing, contact state and contact stresses.
//! * [`TractionMotor`], [`SpeedController`], [`Coupling`]: the torque–speed envelope,
//!   the PI speed control with anti-windup and the torsional coupling to the pinion.
//!
//! Units are SI (m, rad, N, Pa) everywhere except the ISO stiffness values, which keep
//! the standard's N/(mm µm); [`GearPair::mesh_stiffness`] converts to N/m.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod geometry;
mod mesh;
mod stiffness;
mod stress;
mod traction;

pub use geometry::{GearPair, GearSpec};
pub use mesh::{
    mesh_force, mesh_force_with, mesh_forces, Flank, MeshForce, MeshParams, MeshPattern,
};
pub use stress::HelixFactorEdition;
pub use traction::{ControlOutput, Coupling, SpeedController, TractionMotor};

/// Errors of the gear crate. Every variant names the offending argument or quantity.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GearError {
    /// An input argument is out of its admissible range (or not finite).
    #[error("invalid argument `{name}` = {value}: {reason}")]
    InvalidArgument {
        /// Name of the argument as in the API.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// What the argument must satisfy.
        reason: &'static str,
    },
    /// An entry of an array argument is not finite.
    #[error("invalid argument `{name}`[{index}] = {value}: {reason}")]
    InvalidEntry {
        /// Name of the array.
        name: &'static str,
        /// Index of the first offending entry.
        index: usize,
        /// The value found there.
        value: f64,
        /// What the entries must satisfy.
        reason: &'static str,
    },
    /// Arrays passed together differ in length.
    #[error("arrays differ in length: `{name}` has {found} entries, expected {expected}")]
    LengthMismatch {
        /// The array with the wrong length.
        name: &'static str,
        /// Its length.
        found: usize,
        /// The common length.
        expected: usize,
    },
    /// The arguments are individually valid but give an unusable gear pair.
    #[error("invalid gear geometry: `{quantity}` = {value}: {reason}")]
    Geometry {
        /// Name of the derived quantity that failed.
        quantity: &'static str,
        /// Its value.
        value: f64,
        /// Why the pair is rejected.
        reason: &'static str,
    },
}

/// Returns `Ok(value)` when `value` is finite and strictly positive.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, GearError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(GearError::InvalidArgument {
            name,
            value,
            reason: "must be finite and > 0",
        })
    }
}

/// Every entry of `values` finite (and non-negative when `non_negative`), else an error
/// naming the first offending one.
pub(crate) fn check_entries(
    name: &'static str,
    values: &[f64],
    non_negative: bool,
) -> Result<(), GearError> {
    let bad = |v: &f64| !v.is_finite() || (non_negative && *v < 0.0);
    match values.iter().position(bad) {
        Some(index) => Err(GearError::InvalidEntry {
            name,
            index,
            value: values[index],
            reason: if non_negative {
                "must be finite and >= 0"
            } else {
                "must be finite"
            },
        }),
        None => Ok(()),
    }
}

/// Returns `Ok(value)` when `value` is finite and non-negative.
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<f64, GearError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(GearError::InvalidArgument {
            name,
            value,
            reason: "must be finite and >= 0",
        })
    }
}
