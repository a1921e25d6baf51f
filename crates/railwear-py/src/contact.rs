//! Bindings of `railwear-contact`. Every function takes and returns numpy arrays in bulk.

use crate::convert::{bound_from, slice};
use crate::errors::contact_error;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use railwear_contact::{
    creep_table_batch, fastsim_batch, fastsim_fields, hertz_batch, hertz_shape_batch, kalker_batch,
    CellFields, ContactBatch, ContactError, CreepForces, CreepTable, Elastic, FastsimInput, Grid,
    HertzContact, HertzShape, KalkerCoefficients,
};

type Arr1<'py> = Bound<'py, PyArray1<f64>>;

fn grid_from(py: Python<'_>, nx: i64, ny: i64) -> PyResult<Grid> {
    let conv = |name: &'static str, n: i64| -> PyResult<usize> {
        usize::try_from(n).map_err(|_| {
            contact_error(
                py,
                ContactError::InvalidArgument {
                    name,
                    value: n as f64,
                    reason: "grid size must lie in 1..=10000",
                },
            )
        })
    };
    Grid::new(conv("nx", nx)?, conv("ny", ny)?).map_err(|e| contact_error(py, e))
}

/// Hertz contact for arrays of curvatures and loads: (a, b, p0, approach, stiffness).
#[pyfunction]
#[pyo3(signature = (a_curv, b_curv, normal_force, young, poisson))]
#[allow(clippy::type_complexity)]
fn hertz<'py>(
    py: Python<'py>,
    a_curv: PyReadonlyArray1<'py, f64>,
    b_curv: PyReadonlyArray1<'py, f64>,
    normal_force: PyReadonlyArray1<'py, f64>,
    young: f64,
    poisson: f64,
) -> PyResult<(Arr1<'py>, Arr1<'py>, Arr1<'py>, Arr1<'py>, Arr1<'py>)> {
    let (ac, bc, nf) = (
        slice(py, "A", &a_curv)?,
        slice(py, "B", &b_curv)?,
        slice(py, "normal_force", &normal_force)?,
    );
    let el = Elastic::same(young, poisson);
    let res = py
        .detach(|| hertz_batch(ac, bc, nf, &el))
        .map_err(|e| contact_error(py, e))?;
    let col = |f: fn(&HertzContact) -> f64| PyArray1::from_vec(py, res.iter().map(f).collect());
    Ok((
        col(|h| h.a),
        col(|h| h.b),
        col(|h| h.p0),
        col(|h| h.approach),
        col(|h| h.stiffness),
    ))
}

/// Load-independent Hertz shape: (a/N^1/3, b/N^1/3, approach/N^2/3, C_H of N = C_H δ^1.5).
#[pyfunction]
#[pyo3(signature = (a_curv, b_curv, young, poisson))]
fn hertz_shape<'py>(
    py: Python<'py>,
    a_curv: PyReadonlyArray1<'py, f64>,
    b_curv: PyReadonlyArray1<'py, f64>,
    young: f64,
    poisson: f64,
) -> PyResult<(Arr1<'py>, Arr1<'py>, Arr1<'py>, Arr1<'py>)> {
    let (ac, bc) = (slice(py, "A", &a_curv)?, slice(py, "B", &b_curv)?);
    let el = Elastic::same(young, poisson);
    let shapes = py
        .detach(|| hertz_shape_batch(ac, bc, &el))
        .map_err(|e| contact_error(py, e))?;
    let col = |f: fn(&HertzShape) -> f64| PyArray1::from_vec(py, shapes.iter().map(f).collect());
    Ok((
        col(|s| s.a_coef),
        col(|s| s.b_coef),
        col(|s| s.approach_coef),
        col(HertzShape::force_coefficient),
    ))
}

/// Kalker's coefficients for arrays of semi-axes: (C11, C22, C23).
#[pyfunction]
#[pyo3(signature = (a, b, poisson))]
fn kalker<'py>(
    py: Python<'py>,
    a: PyReadonlyArray1<'py, f64>,
    b: PyReadonlyArray1<'py, f64>,
    poisson: f64,
) -> PyResult<(Arr1<'py>, Arr1<'py>, Arr1<'py>)> {
    let (av, bv) = (slice(py, "a", &a)?, slice(py, "b", &b)?);
    let c = kalker_batch(av, bv, poisson).map_err(|e| contact_error(py, e))?;
    let col = |f: fn(&KalkerCoefficients) -> f64| PyArray1::from_vec(py, c.iter().map(f).collect());
    Ok((col(|c| c.c11), col(|c| c.c22), col(|c| c.c23)))
}

/// FASTSIM for one contact with the per-cell fields, as a dict of 2-D (ny, nx) arrays.
#[pyfunction]
#[pyo3(signature = (a, b, normal_force, xi, eta, phi, mu, shear_modulus, poisson, nx, ny, traction_bound))]
#[allow(clippy::too_many_arguments)]
fn fastsim<'py>(
    py: Python<'py>,
    a: f64,
    b: f64,
    normal_force: f64,
    xi: f64,
    eta: f64,
    phi: f64,
    mu: f64,
    shear_modulus: f64,
    poisson: f64,
    nx: i64,
    ny: i64,
    traction_bound: &str,
) -> PyResult<(f64, f64, f64, Bound<'py, PyDict>)> {
    let grid = grid_from(py, nx, ny)?;
    let input = FastsimInput {
        a,
        b,
        normal_force,
        xi,
        eta,
        phi,
        mu,
        shear_modulus,
        poisson,
        bound: bound_from(py, traction_bound)?,
    };
    let mut fields = CellFields::new(grid);
    let f: CreepForces = py
        .detach(|| fastsim_fields(&input, grid, &mut fields))
        .map_err(|e| contact_error(py, e))?;
    let dict = PyDict::new(py);
    let shape = [grid.ny, grid.nx];
    let to2d = |v: Vec<f64>| -> PyResult<Bound<'py, PyArray2<f64>>> {
        PyArray1::from_vec(py, v).reshape(shape)
    };
    dict.set_item("x", to2d(fields.x)?)?;
    dict.set_item("y", to2d(fields.y)?)?;
    dict.set_item("area", to2d(fields.area)?)?;
    dict.set_item("px", to2d(fields.px)?)?;
    dict.set_item("py", to2d(fields.py)?)?;
    dict.set_item("sx", to2d(fields.sx)?)?;
    dict.set_item("sy", to2d(fields.sy)?)?;
    let slip: Vec<bool> = fields.slip;
    dict.set_item("slip", PyArray1::from_vec(py, slip).reshape(shape)?)?;
    Ok((f.fx, f.fy, f.mz, dict))
}

/// FASTSIM over arrays of contacts, in parallel without the GIL: (fx, fy, mz).
#[pyfunction]
#[pyo3(signature = (a, b, normal_force, xi, eta, phi, mu, shear_modulus, poisson, nx, ny, traction_bound))]
#[allow(clippy::too_many_arguments)]
fn fastsim_many<'py>(
    py: Python<'py>,
    a: PyReadonlyArray1<'py, f64>,
    b: PyReadonlyArray1<'py, f64>,
    normal_force: PyReadonlyArray1<'py, f64>,
    xi: PyReadonlyArray1<'py, f64>,
    eta: PyReadonlyArray1<'py, f64>,
    phi: PyReadonlyArray1<'py, f64>,
    mu: PyReadonlyArray1<'py, f64>,
    shear_modulus: f64,
    poisson: f64,
    nx: i64,
    ny: i64,
    traction_bound: &str,
) -> PyResult<(Arr1<'py>, Arr1<'py>, Arr1<'py>)> {
    let grid = grid_from(py, nx, ny)?;
    let bound = bound_from(py, traction_bound)?;
    let batch = ContactBatch {
        a: slice(py, "a", &a)?,
        b: slice(py, "b", &b)?,
        normal_force: slice(py, "normal_force", &normal_force)?,
        xi: slice(py, "xi", &xi)?,
        eta: slice(py, "eta", &eta)?,
        phi: slice(py, "phi", &phi)?,
        mu: slice(py, "friction", &mu)?,
    };
    let n = batch.len();
    let (mut fx, mut fy, mut mz) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    py.detach(|| {
        fastsim_batch(
            &batch,
            shear_modulus,
            poisson,
            bound,
            grid,
            &mut fx,
            &mut fy,
            &mut mz,
        )
    })
    .map_err(|e| contact_error(py, e))?;
    Ok((
        PyArray1::from_vec(py, fx),
        PyArray1::from_vec(py, fy),
        PyArray1::from_vec(py, mz),
    ))
}

/// The fast creep-force law (normalised FASTSIM table) over arrays: (fx, fy, mz).
#[pyfunction]
#[pyo3(signature = (a, b, normal_force, xi, eta, phi, mu, shear_modulus, poisson))]
#[allow(clippy::too_many_arguments)]
fn creep_table_many<'py>(
    py: Python<'py>,
    a: PyReadonlyArray1<'py, f64>,
    b: PyReadonlyArray1<'py, f64>,
    normal_force: PyReadonlyArray1<'py, f64>,
    xi: PyReadonlyArray1<'py, f64>,
    eta: PyReadonlyArray1<'py, f64>,
    phi: PyReadonlyArray1<'py, f64>,
    mu: PyReadonlyArray1<'py, f64>,
    shear_modulus: f64,
    poisson: f64,
) -> PyResult<(Arr1<'py>, Arr1<'py>, Arr1<'py>)> {
    let batch = ContactBatch {
        a: slice(py, "a", &a)?,
        b: slice(py, "b", &b)?,
        normal_force: slice(py, "normal_force", &normal_force)?,
        xi: slice(py, "xi", &xi)?,
        eta: slice(py, "eta", &eta)?,
        phi: slice(py, "phi", &phi)?,
        mu: slice(py, "friction", &mu)?,
    };
    let n = batch.len();
    let (mut fx, mut fy, mut mz) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    py.detach(|| {
        creep_table_batch(
            CreepTable::global(),
            &batch,
            shear_modulus,
            poisson,
            &mut fx,
            &mut fy,
            &mut mz,
        )
    })
    .map_err(|e| contact_error(py, e))?;
    Ok((
        PyArray1::from_vec(py, fx),
        PyArray1::from_vec(py, fy),
        PyArray1::from_vec(py, mz),
    ))
}

/// Stated accuracy of the fast creep law: max |ΔF| / (μN) against FASTSIM.
#[pyfunction]
fn creep_table_tolerance() -> f64 {
    railwear_contact::creep_table::DEFAULT_TOLERANCE
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(hertz, m)?)?;
    m.add_function(wrap_pyfunction!(hertz_shape, m)?)?;
    m.add_function(wrap_pyfunction!(kalker, m)?)?;
    m.add_function(wrap_pyfunction!(fastsim, m)?)?;
    m.add_function(wrap_pyfunction!(fastsim_many, m)?)?;
    m.add_function(wrap_pyfunction!(creep_table_many, m)?)?;
    m.add_function(wrap_pyfunction!(creep_table_tolerance, m)?)?;
    Ok(())
}
