//! Bindings of the non-Hertzian contact of `railwear-contact`: the patches of a wheelset
//! pose, and the creep forces of one patch.

use crate::convert::{mounting, profile_slices, slice};
use crate::errors::contact_error;
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use railwear_contact::nonhertz::{
    normal_patch, patch_creep_forces, Interpenetration, NormalPatch, PatchRolling,
};
use railwear_contact::{ContactGeometry, Elastic, SectionPatch};

/// The non-Hertzian patches of both wheels of a wheelset at lateral displacement `y`
/// (zero yaw), each wheel under its vertical load `vertical_force` (N, left and right) or
/// pressed down by `vertical_approach` (m). Returns a dict: the rigid pose (`roll`, `z`),
/// the vertical approach of each wheel and `patches`, a list of dicts, one per patch.
#[pyfunction]
#[pyo3(signature = (wheel_y, wheel_z, rail_y, rail_z, y, nominal_radius, flange_back, taping_line_offset, gauge, gauge_depth, inclination, vertical_force, vertical_approach, samples, young, poisson))]
#[allow(clippy::too_many_arguments)]
fn nonhertz_patches<'py>(
    py: Python<'py>,
    wheel_y: PyReadonlyArray1<'py, f64>,
    wheel_z: PyReadonlyArray1<'py, f64>,
    rail_y: PyReadonlyArray1<'py, f64>,
    rail_z: PyReadonlyArray1<'py, f64>,
    y: f64,
    nominal_radius: f64,
    flange_back: f64,
    taping_line_offset: f64,
    gauge: f64,
    gauge_depth: f64,
    inclination: f64,
    vertical_force: Option<[f64; 2]>,
    vertical_approach: Option<[f64; 2]>,
    samples: usize,
    young: f64,
    poisson: f64,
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
    let elastic = Elastic::same(young, poisson);
    let solved = py
        .detach(|| {
            let g = ContactGeometry::new(wy, wz, ry, rz, mounting)?;
            let pose = g.solve(y, 0.0)?;
            let mut sides = Vec::with_capacity(2);
            for side in 0..2 {
                sides.push(match (vertical_force, vertical_approach) {
                    (Some(q), _) => g.patches_at_load(&pose, side, q[side], samples, &elastic)?,
                    (None, Some(dz)) => (
                        dz[side],
                        g.patches(&pose, side, dz[side], samples, &elastic)?,
                    ),
                    (None, None) => (0.0, Vec::new()),
                });
            }
            Ok((pose, sides))
        })
        .map_err(|e| contact_error(py, e))?;
    let (pose, sides) = solved;
    let dict = PyDict::new(py);
    dict.set_item("roll", pose.roll)?;
    dict.set_item("z", pose.z)?;
    dict.set_item("vertical_approach", [sides[0].0, sides[1].0])?;
    let list = PyList::empty(py);
    for (side, (_, patches)) in sides.iter().enumerate() {
        for sp in patches {
            list.append(patch_dict(py, side, sp)?)?;
        }
    }
    dict.set_item("patches", list)?;
    Ok(dict)
}

/// The strips and totals of a normal solution as a dict.
fn normal_dict<'py>(py: Python<'py>, p: &NormalPatch) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let arr = |v: &[f64]| PyArray1::from_slice(py, v);
    d.set_item("s", arr(&p.s))?;
    d.set_item("ds", p.ds)?;
    d.set_item("half_length", arr(&p.half_length))?;
    d.set_item("peak_pressure", arr(&p.peak_pressure))?;
    d.set_item("normal_force", p.normal_force)?;
    d.set_item("max_pressure", p.max_pressure)?;
    d.set_item("area", p.area)?;
    d.set_item("approach", p.approach)?;
    d.set_item("centre", p.centre)?;
    d.set_item("width", p.width)?;
    Ok(d)
}

/// The normal solution of one region from its sampled overlap (see
/// `railwear_contact::nonhertz::normal_patch`): one dict per patch, none where nothing
/// overlaps.
#[pyfunction]
#[pyo3(signature = (s0, ds, depth, curvature, young, poisson))]
fn nonhertz_normal<'py>(
    py: Python<'py>,
    s0: f64,
    ds: f64,
    depth: PyReadonlyArray1<'py, f64>,
    curvature: PyReadonlyArray1<'py, f64>,
    young: f64,
    poisson: f64,
) -> PyResult<Bound<'py, PyList>> {
    let region = Interpenetration {
        s0,
        ds,
        depth: slice(py, "depth", &depth)?,
        curvature: slice(py, "curvature", &curvature)?,
    };
    let elastic = Elastic::same(young, poisson);
    let p = py
        .detach(|| normal_patch(&region, &elastic))
        .map_err(|e| contact_error(py, e))?;
    let list = PyList::empty(py);
    for patch in &p {
        list.append(normal_dict(py, patch)?)?;
    }
    Ok(list)
}

fn patch_dict<'py>(
    py: Python<'py>,
    side: usize,
    sp: &SectionPatch,
) -> PyResult<Bound<'py, PyDict>> {
    let (sec, p) = (&sp.section, &sp.patch);
    let d = normal_dict(py, p)?;
    let arr = |v: &[f64]| PyArray1::from_slice(py, v);
    let under = |field: &[f64]| -> Vec<f64> { p.s.iter().map(|&s| sec.at(field, s)).collect() };
    d.set_item("side", side)?;
    d.set_item("wheel_y", arr(&under(&sec.wheel_y)))?;
    d.set_item("rail_y", arr(&under(&sec.rail_y)))?;
    d.set_item("rolling_radius", arr(&under(&sec.rolling_radius)))?;
    d.set_item("contact_angle", sec.contact_angle)?;
    d.set_item("origin", sec.origin)?;
    Ok(d)
}

/// Creep forces (fx, fy, mz) on the wheel of one non-Hertzian patch, given by its strips.
#[pyfunction]
#[pyo3(signature = (s, ds, half_length, peak_pressure, normal_force, area, width, centre, xi, eta, phi, friction, shear_modulus, poisson, nx))]
#[allow(clippy::too_many_arguments)]
fn nonhertz_creep<'py>(
    py: Python<'py>,
    s: PyReadonlyArray1<'py, f64>,
    ds: f64,
    half_length: PyReadonlyArray1<'py, f64>,
    peak_pressure: PyReadonlyArray1<'py, f64>,
    normal_force: f64,
    area: f64,
    width: f64,
    centre: f64,
    xi: f64,
    eta: f64,
    phi: f64,
    friction: f64,
    shear_modulus: f64,
    poisson: f64,
    nx: usize,
) -> PyResult<(f64, f64, f64)> {
    let s = slice(py, "s", &s)?;
    let hl = slice(py, "half_length", &half_length)?;
    let pp = slice(py, "peak_pressure", &peak_pressure)?;
    if hl.len() != s.len() || pp.len() != s.len() {
        return Err(contact_error(
            py,
            railwear_contact::ContactError::LengthMismatch {
                name: "half_length",
                found: hl.len().min(pp.len()),
                expected: s.len(),
            },
        ));
    }
    let patch = NormalPatch {
        s: s.to_vec(),
        ds,
        half_length: hl.to_vec(),
        peak_pressure: pp.to_vec(),
        normal_force,
        area,
        width,
        centre,
        ..NormalPatch::default()
    };
    let rolling = PatchRolling {
        xi,
        eta,
        phi,
        mu: friction,
        shear_modulus,
        poisson,
    };
    let f = py
        .detach(|| patch_creep_forces(&patch, &rolling, nx))
        .map_err(|e| contact_error(py, e))?;
    Ok((f.fx, f.fy, f.mz))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(nonhertz_patches, m)?)?;
    m.add_function(wrap_pyfunction!(nonhertz_creep, m)?)?;
    m.add_function(wrap_pyfunction!(nonhertz_normal, m)?)?;
    Ok(())
}
