//! Bindings of `railwear_contact::wear`: the wear of one contact patch, its accumulation
//! on the wheel profile over many samples, Jendel's map and the USFD function.

use crate::convert::{bound_from, slice};
use crate::errors::{argument_error, contact_error};
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use railwear_contact::wear::{
    patch_wear, usfd_wear_rate as usfd, wear_accumulate as accumulate, JendelMap, PatchSample,
    PatchShape, ProfileGrid, ShapeSamples, SlipModel, WearLaw, WearSamples, WearSettings,
    SHAPE_NODES, SHAPE_ROW, STEEL_DENSITY, WHEEL_HARDNESS,
};
use railwear_contact::{error::at_index, ContactError, Grid};

type Arr1<'py> = Bound<'py, PyArray1<f64>>;

fn size(py: Python<'_>, name: &'static str, n: i64, reason: &'static str) -> PyResult<usize> {
    usize::try_from(n).map_err(|_| {
        contact_error(
            py,
            ContactError::InvalidArgument {
                name,
                value: n as f64,
                reason,
            },
        )
    })
}

fn law_from(
    py: Python<'_>,
    law: &str,
    k: [f64; 4],
    pressure_ratio: f64,
    v1: f64,
    v2: f64,
) -> PyResult<WearLaw> {
    match law {
        "archard" => Ok(WearLaw::Archard(JendelMap {
            k,
            pressure_ratio,
            v1,
            v2,
        })),
        "t-gamma" => Ok(WearLaw::TGamma),
        other => Err(argument_error(
            py,
            "law",
            format!("law must be 'archard' or 't-gamma', not {other:?}"),
        )),
    }
}

#[allow(clippy::too_many_arguments)]
fn settings_from(
    py: Python<'_>,
    mu: f64,
    shear_modulus: f64,
    poisson: f64,
    nx: i64,
    ny: i64,
    traction_bound: &str,
    hardness: f64,
    slip_model: &str,
    law: WearLaw,
) -> PyResult<WearSettings> {
    const GRID: &str = "grid size must lie in 1..=10000";
    let grid = Grid::new(size(py, "nx", nx, GRID)?, size(py, "ny", ny, GRID)?)
        .map_err(|e| contact_error(py, e))?;
    let s = WearSettings {
        law,
        hardness,
        mu,
        shear_modulus,
        poisson,
        bound: bound_from(py, traction_bound)?,
        grid,
        slip_model: match slip_model {
            "carter" => SlipModel::Carter,
            "rigid" => SlipModel::Rigid,
            "local" => SlipModel::Local,
            "rigid-sliding" => SlipModel::RigidSliding,
            other => {
                return Err(argument_error(
                    py,
                    "slip_model",
                    format!(
                        "slip_model must be 'carter', 'rigid', 'local' or 'rigid-sliding', not \
                         {other:?}"
                    ),
                ))
            }
        },
    };
    s.validate().map_err(|e| contact_error(py, e))?;
    Ok(s)
}

/// Wear of one contact patch: (y, depth, volume, volume_rate, energy, fx, fy, mz).
#[pyfunction]
#[pyo3(signature = (a, b, normal_force, xi, eta, phi, speed, mu, shear_modulus, poisson, nx, ny,
    traction_bound, hardness, slip_model, law, k, pressure_ratio, v1, v2))]
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
fn wear_patch<'py>(
    py: Python<'py>,
    a: f64,
    b: f64,
    normal_force: f64,
    xi: f64,
    eta: f64,
    phi: f64,
    speed: f64,
    mu: f64,
    shear_modulus: f64,
    poisson: f64,
    nx: i64,
    ny: i64,
    traction_bound: &str,
    hardness: f64,
    slip_model: &str,
    law: &str,
    k: [f64; 4],
    pressure_ratio: f64,
    v1: f64,
    v2: f64,
) -> PyResult<(Arr1<'py>, Arr1<'py>, f64, f64, f64, f64, f64, f64)> {
    let law = law_from(py, law, k, pressure_ratio, v1, v2)?;
    let set = settings_from(
        py,
        mu,
        shear_modulus,
        poisson,
        nx,
        ny,
        traction_bound,
        hardness,
        slip_model,
        law,
    )?;
    let sample = PatchSample {
        a,
        b,
        normal_force,
        xi,
        eta,
        phi,
        speed,
    };
    let w = py
        .detach(|| patch_wear(&sample, &set))
        .map_err(|e| contact_error(py, e))?;
    Ok((
        PyArray1::from_vec(py, w.y),
        PyArray1::from_vec(py, w.depth),
        w.volume,
        w.volume_rate,
        w.energy,
        w.forces.fx,
        w.forces.fy,
        w.forces.mz,
    ))
}

/// Wear of many samples accumulated on a profile grid, in parallel without the GIL:
/// (depth, totals dict).
#[pyfunction]
#[pyo3(signature = (normal_force, a, b, xi, eta, phi, speed, position, radius, duration,
    lateral_sign, mu, shear_modulus, poisson, nx, ny, traction_bound, hardness, slip_model, law, k,
    pressure_ratio, v1, v2, s0, ds, n, shapes=None, shape_index=None))]
#[allow(clippy::too_many_arguments)]
fn wear_accumulate<'py>(
    py: Python<'py>,
    normal_force: PyReadonlyArray1<'py, f64>,
    a: PyReadonlyArray1<'py, f64>,
    b: PyReadonlyArray1<'py, f64>,
    xi: PyReadonlyArray1<'py, f64>,
    eta: PyReadonlyArray1<'py, f64>,
    phi: PyReadonlyArray1<'py, f64>,
    speed: PyReadonlyArray1<'py, f64>,
    position: PyReadonlyArray1<'py, f64>,
    radius: PyReadonlyArray1<'py, f64>,
    duration: PyReadonlyArray1<'py, f64>,
    lateral_sign: PyReadonlyArray1<'py, f64>,
    mu: f64,
    shear_modulus: f64,
    poisson: f64,
    nx: i64,
    ny: i64,
    traction_bound: &str,
    hardness: f64,
    slip_model: &str,
    law: &str,
    k: [f64; 4],
    pressure_ratio: f64,
    v1: f64,
    v2: f64,
    s0: f64,
    ds: f64,
    n: i64,
    shapes: Option<PyReadonlyArray1<'py, f64>>,
    shape_index: Option<PyReadonlyArray1<'py, i64>>,
) -> PyResult<(Arr1<'py>, Bound<'py, PyDict>)> {
    let law = law_from(py, law, k, pressure_ratio, v1, v2)?;
    // The shape table: rows of SHAPE_ROW values, flattened; each row checked.
    let table: Vec<PatchShape> = match &shapes {
        None => Vec::new(),
        Some(a) => {
            let flat = slice(py, "shapes", a)?;
            if flat.len() % SHAPE_ROW != 0 {
                return Err(argument_error(
                    py,
                    "shapes",
                    format!("`shapes` must hold rows of {SHAPE_ROW} values"),
                ));
            }
            flat.chunks(SHAPE_ROW)
                .enumerate()
                .map(|(i, row)| PatchShape::from_row(row).map_err(|e| at_index(e, i)))
                .collect::<Result<_, _>>()
                .map_err(|e| contact_error(py, e))?
        }
    };
    let index = match &shape_index {
        None if shapes.is_some() => {
            return Err(argument_error(
                py,
                "shape_index",
                "`shapes` needs `shape_index`".to_string(),
            ))
        }
        None => None,
        Some(a) => Some(a.as_slice().map_err(|_| {
            argument_error(
                py,
                "shape_index",
                "`shape_index` must be a contiguous int64 array".to_string(),
            )
        })?),
    };
    let set = settings_from(
        py,
        mu,
        shear_modulus,
        poisson,
        nx,
        ny,
        traction_bound,
        hardness,
        slip_model,
        law,
    )?;
    let grid = ProfileGrid {
        s0,
        ds,
        n: size(
            py,
            "n",
            n,
            "the profile grid must have 1..=1,000,000 points",
        )?,
    };
    let samples = WearSamples {
        normal_force: slice(py, "normal_force", &normal_force)?,
        a: slice(py, "a", &a)?,
        b: slice(py, "b", &b)?,
        xi: slice(py, "xi", &xi)?,
        eta: slice(py, "eta", &eta)?,
        phi: slice(py, "phi", &phi)?,
        speed: slice(py, "speed", &speed)?,
        position: slice(py, "position", &position)?,
        radius: slice(py, "radius", &radius)?,
        duration: slice(py, "duration", &duration)?,
        lateral_sign: slice(py, "lateral_sign", &lateral_sign)?,
        shapes: index.map(|index| ShapeSamples {
            table: &table,
            index,
        }),
    };
    let acc = py
        .detach(|| accumulate(&samples, &set, &grid))
        .map_err(|e| contact_error(py, e))?;
    let d = PyDict::new(py);
    d.set_item("volume", acc.volume)?;
    d.set_item("off_grid_volume", acc.off_grid_volume)?;
    d.set_item("work", acc.work)?;
    d.set_item("energy_time", acc.energy_time)?;
    d.set_item("contact_time", acc.contact_time)?;
    d.set_item("contacts", acc.contacts)?;
    // Region-major, 4 n values (Archard) or none (T-gamma).
    d.set_item("region_depth", PyArray1::from_vec(py, acc.region_depth))?;
    Ok((PyArray1::from_vec(py, acc.depth), d))
}

/// Jendel's wear coefficient K at arrays of pressure (Pa) and slip velocity (m/s).
#[pyfunction]
#[pyo3(signature = (pressure, slip_velocity, hardness, k, pressure_ratio, v1, v2))]
#[allow(clippy::too_many_arguments)]
fn wear_coefficient<'py>(
    py: Python<'py>,
    pressure: PyReadonlyArray1<'py, f64>,
    slip_velocity: PyReadonlyArray1<'py, f64>,
    hardness: f64,
    k: [f64; 4],
    pressure_ratio: f64,
    v1: f64,
    v2: f64,
) -> PyResult<Arr1<'py>> {
    let (p, v) = (
        slice(py, "pressure", &pressure)?,
        slice(py, "slip_velocity", &slip_velocity)?,
    );
    let map = JendelMap {
        k,
        pressure_ratio,
        v1,
        v2,
    };
    let check = || -> Result<Vec<f64>, ContactError> {
        map.validate()?;
        let h = positive("hardness", hardness)?;
        if p.len() != v.len() {
            return Err(ContactError::LengthMismatch {
                name: "slip_velocity",
                found: v.len(),
                expected: p.len(),
            });
        }
        p.iter()
            .zip(v)
            .enumerate()
            .map(|(i, (&pi, &vi))| {
                finite_entry("pressure", pi, i)?;
                finite_entry("slip_velocity", vi, i)?;
                Ok(map.coefficient(pi, vi, h))
            })
            .collect()
    };
    let out = check().map_err(|e| contact_error(py, e))?;
    Ok(PyArray1::from_vec(py, out))
}

fn positive(name: &'static str, value: f64) -> Result<f64, ContactError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ContactError::InvalidArgument {
            name,
            value,
            reason: "must be positive and finite",
        })
    }
}

fn finite_entry(name: &'static str, value: f64, index: usize) -> Result<(), ContactError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(at_index(
            ContactError::InvalidArgument {
                name,
                value,
                reason: "must be finite",
            },
            index,
        ))
    }
}

/// The USFD wear function at arrays of T gamma / A (N/mm²): µg/(m mm²).
#[pyfunction]
fn usfd_wear_rate<'py>(
    py: Python<'py>,
    t_gamma_per_area: PyReadonlyArray1<'py, f64>,
) -> PyResult<Arr1<'py>> {
    let x = slice(py, "t_gamma_per_area", &t_gamma_per_area)?;
    let out = x
        .iter()
        .enumerate()
        .map(|(i, &v)| finite_entry("t_gamma_per_area", v, i).map(|()| usfd(v)))
        .collect::<Result<Vec<f64>, ContactError>>()
        .map_err(|e| contact_error(py, e))?;
    Ok(PyArray1::from_vec(py, out))
}

/// A preset of Jendel's map ("paper", "lower", "upper"): (k, pressure_ratio, v1, v2).
#[pyfunction]
fn wear_map_preset(py: Python<'_>, name: &str) -> PyResult<([f64; 4], f64, f64, f64)> {
    let m = match name {
        "paper" => JendelMap::paper(),
        "lower" => JendelMap::lower(),
        "upper" => JendelMap::upper(),
        other => {
            return Err(argument_error(
                py,
                "name",
                format!("wear map preset must be 'paper', 'lower' or 'upper', not {other:?}"),
            ))
        }
    };
    Ok((m.k, m.pressure_ratio, m.v1, m.v2))
}

/// Add the wear functions and constants to `railwear._core`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("WHEEL_HARDNESS", WHEEL_HARDNESS)?;
    m.add("STEEL_DENSITY", STEEL_DENSITY)?;
    m.add("SHAPE_NODES", SHAPE_NODES)?;
    m.add_function(wrap_pyfunction!(wear_patch, m)?)?;
    m.add_function(wrap_pyfunction!(wear_accumulate, m)?)?;
    m.add_function(wrap_pyfunction!(wear_coefficient, m)?)?;
    m.add_function(wrap_pyfunction!(usfd_wear_rate, m)?)?;
    m.add_function(wrap_pyfunction!(wear_map_preset, m)?)?;
    Ok(())
}
