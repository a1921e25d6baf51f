//! Conversions shared by the bindings.

use crate::errors::argument_error;
use numpy::PyReadonlyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use railwear_contact::{Mounting, TractionBound};

/// A contiguous float64 numpy array as a slice (the Python layer passes contiguous copies).
pub fn slice<'a>(
    py: Python<'_>,
    name: &'static str,
    a: &'a PyReadonlyArray1<'_, f64>,
) -> PyResult<&'a [f64]> {
    a.as_slice().map_err(|_| {
        argument_error(
            py,
            name,
            format!("`{name}` must be a contiguous float64 array"),
        )
    })
}

/// The entry `key` of a parameter dict, or a KeyError naming it and what the dict is.
pub fn dict_item<'py, T: FromPyObjectOwned<'py>>(
    d: &Bound<'py, PyDict>,
    key: &str,
    what: &str,
) -> PyResult<T> {
    match d.get_item(key)? {
        Some(v) => v.extract().map_err(Into::into),
        None => Err(pyo3::exceptions::PyKeyError::new_err(format!(
            "{what} lacks `{key}`"
        ))),
    }
}

/// The traction bound named `name` ("parabolic" or "elliptic").
pub fn bound_from(py: Python<'_>, name: &str) -> PyResult<TractionBound> {
    match name {
        "parabolic" => Ok(TractionBound::Parabolic),
        "elliptic" => Ok(TractionBound::Elliptic),
        other => Err(argument_error(
            py,
            "traction_bound",
            format!("traction_bound must be 'parabolic' or 'elliptic', not {other:?}"),
        )),
    }
}

/// Wheel and rail profile points (y, z) of a geometry call as slices, in that order.
pub fn profile_slices<'a>(
    py: Python<'_>,
    wheel: (&'a PyReadonlyArray1<'_, f64>, &'a PyReadonlyArray1<'_, f64>),
    rail: (&'a PyReadonlyArray1<'_, f64>, &'a PyReadonlyArray1<'_, f64>),
) -> PyResult<[&'a [f64]; 4]> {
    Ok([
        slice(py, "wheel_y", wheel.0)?,
        slice(py, "wheel_z", wheel.1)?,
        slice(py, "rail_y", rail.0)?,
        slice(py, "rail_z", rail.1)?,
    ])
}

/// A wheelset mounting from the geometry calls' arguments.
pub fn mounting(
    nominal_radius: f64,
    flange_back: f64,
    taping_line_offset: f64,
    gauge: f64,
    gauge_depth: f64,
    inclination: f64,
) -> Mounting {
    Mounting {
        nominal_radius,
        flange_back,
        taping_line_offset,
        gauge,
        gauge_depth,
        inclination,
    }
}
