//! Wheel wear: the wear in one contact patch from its creep forces and slip field, and its
//! accumulation on the wheel profile over many recorded contact samples.
//!
//! # The model (Wang et al., "Wheel wear analysis of motor and unpowered car of a
//! high-speed train", Eqs. 1, 2 and 4; Jendel, Wear 253 (2002) 89)
//!
//! - Archard (Eq. 1): V_w = K N D / H, with the dimensionless wear coefficient K from
//!   Jendel's wear map ([`JendelMap`]). Locally (Eq. 2) the depth removed from the
//!   material crossing a length dx of the patch is
//!   `dz = K(p, |v_s|) p |v_s| dx / (H V) = K p |s| dx / H`, with `|v_s| = V |s|` the slip
//!   velocity (m/s), `s` the dimensionless slip, `V` the rolling speed and
//!   `p = 3N/(2πab) sqrt(1 - x²/a² - y²/b²)` the Hertz pressure. Summing `dz` along a strip
//!   gives the depth removed from the tread by one passage through the patch, at the
//!   strip's lateral position `y_j`. Where the surfaces slip the traction is `μ p`, so
//!   `p |s| dx` is the frictional work over μ: the wear is K times the frictional work done
//!   in each region of the map, over μ H.
//! - Which slip ([`SlipModel`]): by default each strip's frictional work from FASTSIM's
//!   creep forces, done at the slip velocities of the strip's exact 2-D solution
//!   ([`SlipModel::Carter`], [`carter_strip`]); checked against Kalker's exact theory
//!   (VALIDATION.md). FASTSIM's own slip field, read three ways, stays for comparison.
//! - USFD T-gamma ([`WearLaw::TGamma`], Lewis & Dwyer-Joyce 2004, Braghin et al. 2006):
//!   the wear rate of the whole patch from its frictional power per unit area, distributed
//!   over the strips by their frictional work (see [`usfd_wear_rate`]).
//! - Contact patch energy (Eq. 4): `E = |Fx ξ| + |Fy η| + |Mz φ|`, N.
//!
//! # Units
//! SI throughout (m, N, Pa, m/s, s); depths are in m per passage, volumes in m³. The one
//! exception is the USFD function, tabulated in µg/(m mm²) against N/mm²: the conversions
//! are spelled out where it is used.
//!
//! # Discretisation of the models on FASTSIM's slip field
//! FASTSIM's grid ([`Grid`]): `ny` strips of width `dy = 2b/ny`, each with `nx` nodes at
//! spacing `2 a_j / nx`, `a_j = a sqrt(1 - y_j²/b²)`. Each node carries the slip
//! displacement of the interval before it (exact in FASTSIM); Eq. 2 is applied to that
//! displacement with the Hertz pressure averaged over the part of the interval that slides
//! (with a closed-form correction where the traction follows a steep bound; see
//! `Quadrature`), and FASTSIM's recursion is continued from the last node to the trailing
//! edge, where the remaining traction is released by slip. Sampling the pressure at the
//! cell centres instead (the literal reading of Eq. 2 on the grid) converges slowly in
//! partial slip: the slip zone hugs the trailing edge, where the pressure falls like a
//! square root, and ξ = 1e-3 on the typical tread contact came out 26 % low on 20 x 20 and
//! 11 % on 40 x 40; this scheme is within 0.5 % on both (constant K). The pressure is
//! normalised so that it integrates to exactly `N` on the grid, as FASTSIM does with its
//! traction bound: Archard's Eq. 1 holds to round-off for uniform sliding on every grid.
//! Where the slip velocity crosses the map's 0.2 and 0.7 m/s boundaries inside an
//! interval, the interval's work is split at the crossing (linear in the interval).
//!
//! # The modules, in the order of the computation
//! - `law`: Jendel's map for Archard's law, the USFD T-gamma function, the patch energy.
//! - `patch`: the settings and one patch's wear ([`patch_wear`]), by way of
//! - `quadrature`: the Hertz pressure over FASTSIM's intervals, the onset of sliding in
//!   them and the split of their work over the map's regions;
//! - `fastsim_slip`: the models that read FASTSIM's own slip field;
//! - `carter`: the default model, each strip's exact 2-D solution ([`carter_strip`]);
//! - `shape`: the same kernel on a non-elliptic patch's own strips ([`PatchShape`]);
//! - `accumulate`: many samples on the wheel profile ([`wear_accumulate`]).

use crate::error::{at_index, finite, poisson, positive, ContactError, Result};
use crate::fastsim::{CreepForces, FastsimInput, Grid, Problem, TractionBound};
use rayon::prelude::*;
use std::f64::consts::PI;

mod accumulate;
mod carter;
mod fastsim_slip;
mod law;
mod patch;
mod quadrature;
mod shape;

pub use accumulate::{wear_accumulate, ProfileGrid, ShapeSamples, WearAccumulation, WearSamples};
use carter::{carter_into, strip_depth};
pub use carter::{carter_strip, CarterStrip};
use fastsim_slip::fastsim_slip_into;
pub use law::{patch_energy, usfd_wear_rate, JendelMap, WearLaw};
use patch::{finish, patch_into, problem, PatchTotals, Scratch};
pub use patch::{
    patch_wear, PatchSample, PatchWear, SlipModel, WearSettings, CARTER_LATERAL_EXPONENT,
};
use quadrature::{deposit_regions, onset_fraction, Quadrature, TAIL_STEPS};
use shape::{shape_into, shape_problem};
pub use shape::{PatchShape, SHAPE_NODES, SHAPE_ROW};

/// Pascals per Brinell hardness number: HB is a load in kgf per mm² of indentation, and
/// 1 kgf/mm² = 9.80665 N / 1e-6 m² = 9.80665e6 Pa.
pub const PA_PER_BRINELL: f64 = 9.80665e6;

/// Default hardness of the wheel tread, Pa: 300 HB x 9.80665e6 Pa/HB = 2.94 GPa.
///
/// Assumption (the paper does not give H): wheel steels of the ER8/ER9 class (EN 13262)
/// carry 245 to 300 HB at the tread; 300 HB is taken for a high-speed wheel. The Brinell
/// number in kgf/mm² is used as the indentation hardness in Archard's law, the usual
/// convention (H ≈ 3 x yield stress would give about half of it for ER8). Jendel's
/// threshold `p > 0.8 H` uses the same H.
pub const WHEEL_HARDNESS: f64 = 300.0 * PA_PER_BRINELL;

/// Density of wheel steel, kg/m³: the handbook value of carbon steel (assumption; it turns
/// the USFD function's mass into volume).
pub const STEEL_DENSITY: f64 = 7850.0;

/// Largest number of points of a profile grid ([`ProfileGrid`]).
pub const MAX_PROFILE_GRID: usize = 1_000_000;
