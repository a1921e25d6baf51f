//! `railwear._core`: the thin binding layer. It converts numpy arrays to slices and
//! the crates' errors to the exceptions of `railwear.errors`; all physics lives in
//! the pure-Rust crates. Long calls release the GIL.

mod contact;
mod convert;
mod errors;
mod gear;
mod geometry;
mod nonhertz;
mod vehicle;
mod wear;

use pyo3::prelude::*;

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("STEEL_YOUNG", railwear_contact::hertz::STEEL_YOUNG)?;
    m.add("STEEL_POISSON", railwear_contact::hertz::STEEL_POISSON)?;
    contact::register(m)?;
    geometry::register(m)?;
    nonhertz::register(m)?;
    gear::register(m)?;
    vehicle::register(m)?;
    wear::register(m)?;
    Ok(())
}
