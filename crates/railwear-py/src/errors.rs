//! Rust errors raised as the Python-defined exceptions of `railwear.errors`.

use pyo3::prelude::*;
use pyo3::types::PyDict;
use pyo3::BoundObject;
use railwear_contact::ContactError;
use railwear_gear::GearError;
use railwear_vehicle::car_file::CarFileError;
use railwear_vehicle::VehicleError;

/// Keyword attributes attached to a raised exception.
type Attrs<'py> = Vec<(&'static str, Bound<'py, PyAny>)>;

fn attr<'py, T: IntoPyObject<'py>>(py: Python<'py>, value: T) -> Bound<'py, PyAny> {
    match value.into_pyobject(py) {
        Ok(o) => o.into_any().into_bound(),
        Err(_) => py.None().into_bound(py),
    }
}

/// Instantiate `railwear.errors.<class>(message, **attrs)` and return it as a `PyErr`.
fn raise(py: Python<'_>, class: &str, message: String, attrs: Attrs<'_>) -> PyErr {
    let build = || -> PyResult<PyErr> {
        let cls = py.import("railwear.errors")?.getattr(class)?;
        let kwargs = PyDict::new(py);
        for (k, v) in attrs {
            kwargs.set_item(k, v)?;
        }
        Ok(PyErr::from_value(cls.call((message,), Some(&kwargs))?))
    };
    // If railwear.errors itself cannot be imported, that import error is the message.
    build().unwrap_or_else(|e| e)
}

/// Convert a contact-mechanics error.
pub fn contact_error(py: Python<'_>, err: ContactError) -> PyErr {
    let message = err.to_string();
    let attrs = match err {
        ContactError::InvalidArgument { name, value, .. } => {
            vec![("argument", attr(py, name)), ("value", attr(py, value))]
        }
        ContactError::InvalidBatchEntry {
            name, index, value, ..
        } => vec![
            ("argument", attr(py, name)),
            ("index", attr(py, index)),
            ("value", attr(py, value)),
        ],
        ContactError::LengthMismatch { name, .. } => vec![("argument", attr(py, name))],
        ContactError::OutOfRange { .. } => Vec::new(),
    };
    raise(py, "InvalidArgumentError", message, attrs)
}

/// An argument error raised by the binding layer itself (array layout, option names).
pub fn argument_error(py: Python<'_>, name: &'static str, message: String) -> PyErr {
    raise(
        py,
        "InvalidArgumentError",
        message,
        vec![("argument", attr(py, name))],
    )
}

/// Convert a gear error.
pub fn gear_error(py: Python<'_>, err: GearError) -> PyErr {
    let message = err.to_string();
    let attrs = match err {
        GearError::InvalidArgument { name, value, .. } => {
            vec![("argument", attr(py, name)), ("value", attr(py, value))]
        }
        GearError::InvalidEntry {
            name, index, value, ..
        } => vec![
            ("argument", attr(py, name)),
            ("index", attr(py, index)),
            ("value", attr(py, value)),
        ],
        GearError::LengthMismatch { name, .. } => vec![("argument", attr(py, name))],
        GearError::Geometry { .. } => Vec::new(),
    };
    raise(py, "InvalidArgumentError", message, attrs)
}

/// Convert a vehicle (time-integration) error: bad arguments are `InvalidArgumentError`,
/// failures of the run `SimulationError` with the time (and state index) attached.
pub fn vehicle_error(py: Python<'_>, err: VehicleError) -> PyErr {
    let message = err.to_string();
    match err {
        VehicleError::InvalidArgument { name, value, .. } => raise(
            py,
            "InvalidArgumentError",
            message,
            vec![("argument", attr(py, name)), ("value", attr(py, value))],
        ),
        VehicleError::DimensionMismatch { name, .. } => raise(
            py,
            "InvalidArgumentError",
            message,
            vec![("argument", attr(py, name))],
        ),
        VehicleError::Unstable { t, index } => raise(
            py,
            "SimulationError",
            message,
            vec![("time", attr(py, t)), ("index", attr(py, index))],
        ),
        VehicleError::StepSizeTooSmall { t, .. }
        | VehicleError::MaxStepsExceeded { t, .. }
        | VehicleError::Model { t, .. } => {
            raise(py, "SimulationError", message, vec![("time", attr(py, t))])
        }
    }
}

/// Convert a car-file error: `CarFileError` with the file, entry and field attached.
pub fn car_file_error(py: Python<'_>, err: CarFileError) -> PyErr {
    let message = err.to_string();
    raise(
        py,
        "CarFileError",
        message,
        vec![
            ("file", attr(py, err.file)),
            ("entry", attr(py, err.entry)),
            ("field", attr(py, err.field)),
        ],
    )
}
