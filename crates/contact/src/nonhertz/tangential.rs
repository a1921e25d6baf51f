//! FASTSIM on a non-elliptic patch, strip by strip (see [`crate::nonhertz`]).

use super::normal::NormalPatch;
use crate::error::{finite, poisson, positive, ContactError, Result};
use crate::fastsim::{CreepForces, Problem, Strip, TractionBound};
use crate::kalker::coefficients_for_ratio;
use std::f64::consts::PI;

/// The rolling of one patch: creepages at its reference point and the materials.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PatchRolling {
    /// Longitudinal creepage ξ.
    pub xi: f64,
    /// Lateral creepage η.
    pub eta: f64,
    /// Spin creepage φ, rad/m.
    pub phi: f64,
    /// Coefficient of friction μ.
    pub mu: f64,
    /// Combined shear modulus G, Pa.
    pub shear_modulus: f64,
    /// Combined Poisson's ratio ν (selects Kalker's coefficients).
    pub poisson: f64,
}

/// The ellipse of the same area and lateral extent as `patch`: (a, b), m. Its Kalker
/// coefficients give the patch's flexibilities.
pub fn flexibility_ellipse(patch: &NormalPatch) -> (f64, f64) {
    let b = 0.5 * patch.width;
    (patch.area / (PI * b), b)
}

/// Creep forces on the wheel (body 1) of one non-elliptic patch by FASTSIM, `nx` cells per
/// strip, in the patch frame: x rolling, y along the patch's lateral coordinate s,
/// moments about its reference point (`patch.centre`).
///
/// The flexibilities L1, L2, L3 are those of [`flexibility_ellipse`]; the traction bound
/// is μ times the patch's pressure, normalised on the grid to integrate to μN.
pub fn patch_creep_forces(
    patch: &NormalPatch,
    rolling: &PatchRolling,
    nx: usize,
) -> Result<CreepForces> {
    let p = problem(patch, rolling)?;
    if !(2..=crate::fastsim::MAX_GRID).contains(&nx) {
        return Err(ContactError::InvalidArgument {
            name: "nx",
            value: nx as f64,
            reason: "cells per strip must be 2 to 10000",
        });
    }
    let bound = bound_scale(nx) * rolling.mu;
    let strip = |j: usize| Strip {
        y: patch.s[j] - patch.centre,
        half_length: patch.half_length[j],
        width: patch.ds,
        bound_peak: bound * patch.peak_pressure[j],
    };
    p.sweep_strips(patch.s.len(), nx, strip, |_, _| {})
        .checked()
}

/// Ratio of a strip's pressure integral to its sum over `nx` cell centres (the elliptic
/// shape along x), so that the discrete bound integrates to μN.
fn bound_scale(nx: usize) -> f64 {
    let sum: f64 = (0..nx)
        .map(|i| {
            let u = 1.0 - (2 * i + 1) as f64 / nx as f64;
            (1.0 - u * u).sqrt()
        })
        .sum();
    0.5 * PI / (2.0 / nx as f64 * sum)
}

fn problem(patch: &NormalPatch, rolling: &PatchRolling) -> Result<Problem> {
    let n = positive("normal_force", patch.normal_force)?;
    let xi = finite("xi", rolling.xi)?;
    let eta = finite("eta", rolling.eta)?;
    let phi = finite("phi", rolling.phi)?;
    let mu = positive("friction", rolling.mu)?;
    let g = positive("shear_modulus", rolling.shear_modulus)?;
    let nu = poisson("poisson", rolling.poisson)?;
    let (a, b) = flexibility_ellipse(patch);
    let c = coefficients_for_ratio(a / b, nu);
    Ok(Problem::from_coefficients(
        a,
        b,
        n,
        [xi, eta, phi],
        mu,
        g,
        [c.c11, c.c22, c.c23],
        TractionBound::Elliptic,
    ))
}
