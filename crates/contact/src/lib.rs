//! railwear-contact: wheel–rail contact mechanics.
//!
//! - [`hertz`]: Hertz normal contact through complete elliptic integrals, its inverse and
//!   stiffness, and the load-independent [`HertzShape`] for contact tables.
//! - [`kalker`]: Kalker's creepage coefficients C11, C22, C23.
//! - [`fastsim`]: Kalker's FASTSIM with per-cell fields; [`batch`]: FASTSIM over arrays in
//!   parallel.
//! - [`creep_table`]: a normalised FASTSIM table, the fast creep-force law for the
//!   dynamics.
//!
//! Pure Rust; the Python bindings live in `railwear-py`.

pub mod batch;
pub mod creep_table;
pub mod elliptic;
pub mod error;
pub mod fastsim;
pub mod geometry;
pub mod hertz;
pub mod kalker;
pub mod nonhertz;
pub mod roots;
pub mod spline;
pub mod wear;

pub use batch::{
    creep_table_batch, fastsim_batch, hertz_batch, hertz_shape_batch, kalker_batch, ContactBatch,
};
pub use creep_table::{CreepTable, TableSpec};
pub use error::{ContactError, Result};
pub use fastsim::{
    fastsim, fastsim_fields, linear_theory, CellFields, CreepForces, FastsimInput, Grid,
    TractionBound,
};
pub use geometry::{
    ContactGeometry, ContactPoint, Mounting, RegionSection, SectionPatch, WheelsetContact,
};
pub use hertz::{hertz, Elastic, HertzContact, HertzShape};
pub use kalker::{kalker_coefficients, KalkerCoefficients};
pub use wear::{
    patch_wear, wear_accumulate, JendelMap, PatchSample, PatchWear, ProfileGrid, WearAccumulation,
    WearLaw, WearSamples, WearSettings,
};
