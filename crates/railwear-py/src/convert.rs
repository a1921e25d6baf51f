//! Conversions shared by the bindings.

use crate::errors::argument_error;
use numpy::PyReadonlyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use railwear_contact::TractionBound;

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
