//! Bindings of `railwear-gear`: the gear pair is passed as its spec (a dict) on every call.

use crate::convert::{dict_item, slice};
use crate::errors::gear_error;
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use railwear_gear::{mesh_forces, GearPair, GearSpec, HelixFactorEdition, MeshForce, MeshParams};

type Arr1<'py> = Bound<'py, PyArray1<f64>>;

fn get<'py, T: FromPyObjectOwned<'py>>(d: &Bound<'py, PyDict>, key: &str) -> PyResult<T> {
    dict_item(d, key, "gear spec")
}

/// The validated pair from a spec dict (keys as `GearSpec`'s fields).
pub(crate) fn pair(py: Python<'_>, spec: &Bound<'_, PyDict>) -> PyResult<GearPair> {
    let s = GearSpec {
        z1: get(spec, "z1")?,
        z2: get(spec, "z2")?,
        mn: get(spec, "mn")?,
        alpha_n: get(spec, "alpha_n")?,
        beta: get(spec, "beta")?,
        b: get(spec, "b")?,
        x1: get(spec, "x1")?,
        x2: get(spec, "x2")?,
        hfp: get(spec, "hfp")?,
        youngs_modulus: get(spec, "youngs_modulus")?,
        poisson: get(spec, "poisson")?,
    };
    GearPair::new(s).map_err(|e| gear_error(py, e))
}

/// A gear spec as the dict the Python layer passes back.
pub(crate) fn spec_dict<'py>(py: Python<'py>, s: &GearSpec) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("z1", s.z1)?;
    d.set_item("z2", s.z2)?;
    d.set_item("mn", s.mn)?;
    d.set_item("alpha_n", s.alpha_n)?;
    d.set_item("beta", s.beta)?;
    d.set_item("b", s.b)?;
    d.set_item("x1", s.x1)?;
    d.set_item("x2", s.x2)?;
    d.set_item("hfp", s.hfp)?;
    d.set_item("youngs_modulus", s.youngs_modulus)?;
    d.set_item("poisson", s.poisson)?;
    Ok(d)
}

/// The spec of the built-in 300 km/h traction gear preset.
#[pyfunction]
fn gear_preset_traction_300kmh(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let g = GearPair::traction_300kmh().map_err(|e| gear_error(py, e))?;
    spec_dict(py, g.spec())
}

/// Derived geometry and ISO 6336 stiffness of a gear pair.
#[pyfunction]
fn gear_properties<'py>(
    py: Python<'py>,
    spec: &Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyDict>> {
    let g = pair(py, spec)?;
    let d = PyDict::new(py);
    let (rb1, rb2) = g.base_radii();
    let (d1, d2) = g.reference_diameters();
    d.set_item("ratio", g.ratio())?;
    d.set_item("centre_distance", g.centre_distance())?;
    d.set_item("reference_diameter_pinion", d1)?;
    d.set_item("reference_diameter_gear", d2)?;
    d.set_item("base_radius_pinion", rb1)?;
    d.set_item("base_radius_gear", rb2)?;
    d.set_item("base_pitch", g.base_pitch())?;
    d.set_item("eps_alpha", g.eps_alpha())?;
    d.set_item("eps_beta", g.eps_beta())?;
    d.set_item("single_stiffness", g.single_stiffness())?;
    d.set_item("mesh_stiffness", g.mesh_stiffness())?;
    Ok(d)
}

/// Time-varying mesh stiffness (N/m) at mesh phases (in mesh periods).
#[pyfunction]
fn gear_mesh_stiffness<'py>(
    py: Python<'py>,
    spec: &Bound<'py, PyDict>,
    phase: PyReadonlyArray1<'py, f64>,
) -> PyResult<Arr1<'py>> {
    let g = pair(py, spec)?;
    let ph = slice(py, "phase", &phase)?;
    let k = g.mesh_stiffness_many(ph).map_err(|e| gear_error(py, e))?;
    Ok(PyArray1::from_vec(py, k))
}

/// Equivalent mass of the pair on the line of action (kg) from the inertias (kg m²).
#[pyfunction]
fn gear_equivalent_mass(
    py: Python<'_>,
    spec: &Bound<'_, PyDict>,
    inertia_pinion: f64,
    inertia_gear: f64,
) -> PyResult<f64> {
    let g = pair(py, spec)?;
    MeshParams::equivalent_mass(&g, inertia_pinion, inertia_gear).map_err(|e| gear_error(py, e))
}

/// Names of the columns returned by [`gear_mesh_force`], in order.
const MESH_COLUMNS: [&str; 11] = [
    "normal_force",
    "friction_force",
    "stiffness",
    "stiffness_slope",
    "torque_pinion",
    "torque_gear",
    "torque_housing",
    "energy",
    "stress_nominal",
    "stress_hertz",
    "contact_state",
];

/// Mesh force element over arrays: a dict of the [`MESH_COLUMNS`] arrays.
#[pyfunction]
#[pyo3(signature = (spec, delta, delta_dot, phase, backlash_half_gap, damping_ratio, equivalent_mass, mu))]
#[allow(clippy::too_many_arguments)]
fn gear_mesh_force<'py>(
    py: Python<'py>,
    spec: &Bound<'py, PyDict>,
    delta: PyReadonlyArray1<'py, f64>,
    delta_dot: PyReadonlyArray1<'py, f64>,
    phase: PyReadonlyArray1<'py, f64>,
    backlash_half_gap: f64,
    damping_ratio: f64,
    equivalent_mass: f64,
    mu: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let g = pair(py, spec)?;
    let params = MeshParams::new(&g, backlash_half_gap, damping_ratio, equivalent_mass, mu)
        .map_err(|e| gear_error(py, e))?;
    let (d, dd, ph) = (
        slice(py, "delta", &delta)?,
        slice(py, "delta_dot", &delta_dot)?,
        slice(py, "phase", &phase)?,
    );
    let forces = py
        .detach(|| mesh_forces(&params, d, dd, ph))
        .map_err(|e| gear_error(py, e))?;
    let column = |f: fn(&MeshForce) -> f64| forces.iter().map(f).collect::<Vec<f64>>();
    let columns: [Vec<f64>; 11] = [
        column(|f| f.normal),
        column(|f| f.friction),
        column(|f| f.stiffness),
        column(|f| f.stiffness_slope),
        column(|f| f.torque_pinion),
        column(|f| f.torque_gear),
        column(|f| f.torque_housing),
        column(|f| f.energy),
        column(|f| f.stress_nominal),
        column(|f| f.stress_hertz),
        column(|f| f.flank.code()),
    ];
    let out = PyDict::new(py);
    for (name, values) in MESH_COLUMNS.iter().zip(columns) {
        out.set_item(name, PyArray1::from_vec(py, values))?;
    }
    Ok(out)
}

/// Dynamic transmission error (m) from pinion, gear and housing rotations (rad).
#[pyfunction]
fn gear_transmission_error<'py>(
    py: Python<'py>,
    spec: &Bound<'py, PyDict>,
    theta_pinion: PyReadonlyArray1<'py, f64>,
    theta_gear: PyReadonlyArray1<'py, f64>,
    theta_housing: PyReadonlyArray1<'py, f64>,
) -> PyResult<Arr1<'py>> {
    let g = pair(py, spec)?;
    // Kinematics only: damping, mass and friction do not enter.
    let params = MeshParams::new(&g, 0.0, 0.0, 1.0, 0.0).map_err(|e| gear_error(py, e))?;
    let (tp, tg, th) = (
        slice(py, "theta_pinion", &theta_pinion)?,
        slice(py, "theta_gear", &theta_gear)?,
        slice(py, "theta_housing", &theta_housing)?,
    );
    let dte = params
        .transmission_errors(tp, tg, th)
        .map_err(|e| gear_error(py, e))?;
    Ok(PyArray1::from_vec(py, dte))
}

/// ISO 6336-2 nominal contact stress sigma_H0 (Pa) for mesh normal forces (N).
#[pyfunction]
fn gear_contact_stress<'py>(
    py: Python<'py>,
    spec: &Bound<'py, PyDict>,
    normal_force: PyReadonlyArray1<'py, f64>,
) -> PyResult<Arr1<'py>> {
    let g = pair(py, spec)?;
    let f = slice(py, "normal_force", &normal_force)?;
    let stress = g
        .nominal_contact_stress_many(f, HelixFactorEdition::Iso2019)
        .map_err(|e| gear_error(py, e))?;
    Ok(PyArray1::from_vec(py, stress))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(gear_preset_traction_300kmh, m)?)?;
    m.add_function(wrap_pyfunction!(gear_properties, m)?)?;
    m.add_function(wrap_pyfunction!(gear_mesh_stiffness, m)?)?;
    m.add_function(wrap_pyfunction!(gear_mesh_force, m)?)?;
    m.add_function(wrap_pyfunction!(gear_transmission_error, m)?)?;
    m.add_function(wrap_pyfunction!(gear_equivalent_mass, m)?)?;
    m.add_function(wrap_pyfunction!(gear_contact_stress, m)?)?;
    Ok(())
}
