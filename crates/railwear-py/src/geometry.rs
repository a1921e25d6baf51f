//! Bindings of the wheelset-track contact geometry of `railwear-contact`.

use crate::convert::{mounting, profile_slices, slice};
use crate::errors::contact_error;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use railwear_contact::{ContactGeometry, ContactPoint, WheelsetContact};

/// Accessor of one contact-point quantity.
type Field = fn(&ContactPoint) -> f64;

/// Wheelset-track contact geometry over lateral displacements `y`: a dict of arrays
/// (per-side arrays have shape (n, 2): column 0 the left, 1 the right wheel).
#[pyfunction]
#[pyo3(signature = (wheel_y, wheel_z, rail_y, rail_z, y, yaw, nominal_radius, flange_back, taping_line_offset, gauge, gauge_depth, inclination))]
#[allow(clippy::too_many_arguments)]
fn contact_table<'py>(
    py: Python<'py>,
    wheel_y: PyReadonlyArray1<'py, f64>,
    wheel_z: PyReadonlyArray1<'py, f64>,
    rail_y: PyReadonlyArray1<'py, f64>,
    rail_z: PyReadonlyArray1<'py, f64>,
    y: PyReadonlyArray1<'py, f64>,
    yaw: f64,
    nominal_radius: f64,
    flange_back: f64,
    taping_line_offset: f64,
    gauge: f64,
    gauge_depth: f64,
    inclination: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let mounting = mounting(
        nominal_radius,
        flange_back,
        taping_line_offset,
        gauge,
        gauge_depth,
        inclination,
    );
    let [wy, wz, ry, rz] = profile_slices(py, (&wheel_y, &wheel_z), (&rail_y, &rail_z))?;
    let ys = slice(py, "y", &y)?;
    let rows = py
        .detach(|| ContactGeometry::new(wy, wz, ry, rz, mounting).and_then(|g| g.table(ys, yaw)))
        .map_err(|e| contact_error(py, e))?;
    let n = rows.len();
    let dict = PyDict::new(py);
    let scalar =
        |f: fn(&WheelsetContact) -> f64| PyArray1::from_vec(py, rows.iter().map(f).collect());
    dict.set_item("y", scalar(|r| r.y))?;
    dict.set_item("roll", scalar(|r| r.roll))?;
    dict.set_item("z", scalar(|r| r.z))?;
    let sides =
        |second: bool, f: fn(&ContactPoint) -> f64| -> PyResult<Bound<'py, PyArray2<f64>>> {
            let mut v = Vec::with_capacity(2 * n);
            for r in &rows {
                for s in 0..2 {
                    let p = if second {
                        r.second[s]
                    } else {
                        Some(r.primary[s])
                    };
                    v.push(p.as_ref().map_or(f64::NAN, f));
                }
            }
            PyArray1::from_vec(py, v).reshape([n, 2])
        };
    let fields: [(&str, Field); 10] = [
        ("wheel_y", |p| p.wheel_y),
        ("rail_y", |p| p.rail_y),
        ("track_x", |p| p.track_x),
        ("track_y", |p| p.track_y),
        ("track_z", |p| p.track_z),
        ("rolling_radius", |p| p.rolling_radius),
        ("contact_angle", |p| p.contact_angle),
        ("curvature_a", |p| p.curvature_a),
        ("curvature_b", |p| p.curvature_b),
        ("gap", |p| p.gap),
    ];
    for (name, f) in fields {
        dict.set_item(name, sides(false, f)?)?;
        dict.set_item(format!("second_{name}"), sides(true, f)?)?;
    }
    Ok(dict)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(contact_table, m)?)?;
    Ok(())
}
