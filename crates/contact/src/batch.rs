//! FASTSIM over arrays of contacts, in parallel (rayon), for the wear model's millions of
//! recorded contact samples.

use crate::creep_table::CreepTable;
use crate::error::{at_index, ContactError, Result};
use crate::fastsim::{CreepForces, FastsimInput, Grid, Problem, TractionBound};
use crate::hertz::{Elastic, HertzContact, HertzShape};
use crate::kalker::{kalker_coefficients, KalkerCoefficients};
use rayon::prelude::*;

/// Arrays of contacts, one entry per contact; all slices have the same length.
#[derive(Debug, Clone, Copy)]
pub struct ContactBatch<'a> {
    /// Semi-axes along the rolling direction, m.
    pub a: &'a [f64],
    /// Lateral semi-axes, m.
    pub b: &'a [f64],
    /// Normal forces, N.
    pub normal_force: &'a [f64],
    /// Longitudinal creepages.
    pub xi: &'a [f64],
    /// Lateral creepages.
    pub eta: &'a [f64],
    /// Spin creepages, rad/m.
    pub phi: &'a [f64],
    /// Coefficients of friction.
    pub mu: &'a [f64],
}

impl ContactBatch<'_> {
    /// Number of contacts.
    pub fn len(&self) -> usize {
        self.a.len()
    }

    /// True when the batch holds no contact.
    pub fn is_empty(&self) -> bool {
        self.a.is_empty()
    }

    fn check_lengths(&self, outputs: &[(&'static str, usize)]) -> Result<()> {
        let n = self.len();
        let inputs = [
            ("b", self.b.len()),
            ("normal_force", self.normal_force.len()),
            ("xi", self.xi.len()),
            ("eta", self.eta.len()),
            ("phi", self.phi.len()),
            ("friction", self.mu.len()),
        ];
        same_length(n, inputs.iter().chain(outputs))
    }

    /// Check lengths and every entry, naming the first bad one.
    fn validate(&self, shear_modulus: f64, poisson: f64, out: [usize; 3]) -> Result<()> {
        // The scalars first, so that an empty batch still refuses them.
        crate::error::positive("shear_modulus", shear_modulus)?;
        crate::error::poisson("poisson", poisson)?;
        self.check_lengths(&[("fx", out[0]), ("fy", out[1]), ("mz", out[2])])?;
        for k in 0..self.len() {
            Problem::new(&self.input(k, shear_modulus, poisson, TractionBound::Parabolic))
                .map_err(|e| at_index(e, k))?;
        }
        Ok(())
    }

    fn input(
        &self,
        k: usize,
        shear_modulus: f64,
        poisson: f64,
        bound: TractionBound,
    ) -> FastsimInput {
        FastsimInput {
            a: self.a[k],
            b: self.b[k],
            normal_force: self.normal_force[k],
            xi: self.xi[k],
            eta: self.eta[k],
            phi: self.phi[k],
            mu: self.mu[k],
            shear_modulus,
            poisson,
            bound,
        }
    }
}

/// FASTSIM for every contact of `batch`, writing the forces into `fx`, `fy`, `mz`.
///
/// All entries are validated before any work starts; the error names the first bad
/// entry. The sweep itself runs on rayon's pool with no allocation per contact.
#[allow(clippy::too_many_arguments)]
pub fn fastsim_batch(
    batch: &ContactBatch<'_>,
    shear_modulus: f64,
    poisson: f64,
    bound: TractionBound,
    grid: Grid,
    fx: &mut [f64],
    fy: &mut [f64],
    mz: &mut [f64],
) -> Result<()> {
    let grid = Grid::new(grid.nx, grid.ny)?;
    batch.validate(shear_modulus, poisson, [fx.len(), fy.len(), mz.len()])?;
    for_each_contact(fx, fy, mz, 64, |k| {
        let p = Problem::new(&batch.input(k, shear_modulus, poisson, bound))?;
        p.sweep(grid, |_, _| {}).checked()
    })
}

/// The fast creep law of `table` for every contact of `batch`, in parallel.
pub fn creep_table_batch(
    table: &CreepTable,
    batch: &ContactBatch<'_>,
    shear_modulus: f64,
    poisson: f64,
    fx: &mut [f64],
    fy: &mut [f64],
    mz: &mut [f64],
) -> Result<()> {
    batch.validate(shear_modulus, poisson, [fx.len(), fy.len(), mz.len()])?;
    for_each_contact(fx, fy, mz, 1024, |k| {
        table.creep_forces(
            batch.a[k],
            batch.b[k],
            batch.normal_force[k],
            [batch.xi[k], batch.eta[k], batch.phi[k]],
            batch.mu[k],
            shear_modulus,
            poisson,
        )
    })
}

/// Evaluate `force(k)` for every contact on rayon's pool, `min_len` contacts per task at
/// least, writing into the output slices (of equal, already checked, length).
fn for_each_contact<F>(
    fx: &mut [f64],
    fy: &mut [f64],
    mz: &mut [f64],
    min_len: usize,
    force: F,
) -> Result<()>
where
    F: Fn(usize) -> Result<CreepForces> + Sync,
{
    fx.par_iter_mut()
        .zip(fy.par_iter_mut())
        .zip(mz.par_iter_mut())
        .enumerate()
        .with_min_len(min_len)
        .try_for_each(|(k, ((fx, fy), mz))| {
            let f = force(k)?;
            *fx = f.fx;
            *fy = f.fy;
            *mz = f.mz;
            Ok(())
        })
}

/// An error naming the first array whose length differs from `n`.
fn same_length<'a>(
    n: usize,
    arrays: impl IntoIterator<Item = &'a (&'static str, usize)>,
) -> Result<()> {
    for &(name, found) in arrays {
        if found != n {
            return Err(ContactError::LengthMismatch {
                name,
                found,
                expected: n,
            });
        }
    }
    Ok(())
}

/// Hertz shapes for arrays of curvatures, in parallel; the error names the first bad entry.
pub fn hertz_shape_batch(
    a_curv: &[f64],
    b_curv: &[f64],
    elastic: &Elastic,
) -> Result<Vec<HertzShape>> {
    same_length(a_curv.len(), &[("B", b_curv.len())])?;
    elastic.contact_modulus()?;
    // Entries are independent; collecting into Result keeps the first error by index.
    (0..a_curv.len())
        .into_par_iter()
        .with_min_len(256)
        .map(|k| HertzShape::new(a_curv[k], b_curv[k], elastic).map_err(|e| at_index(e, k)))
        .collect()
}

/// Hertz contacts for arrays of curvatures and loads, in parallel.
///
/// Returns one [`HertzContact`] per entry; the error names the first bad entry.
pub fn hertz_batch(
    a_curv: &[f64],
    b_curv: &[f64],
    normal_force: &[f64],
    elastic: &Elastic,
) -> Result<Vec<HertzContact>> {
    same_length(a_curv.len(), &[("normal_force", normal_force.len())])?;
    let shapes = hertz_shape_batch(a_curv, b_curv, elastic)?;
    shapes
        .par_iter()
        .zip(normal_force.par_iter())
        .enumerate()
        .with_min_len(256)
        .map(|(k, (s, &n))| s.at_force(n).map_err(|e| at_index(e, k)))
        .collect()
}

/// Kalker's coefficients for arrays of semi-axes; the error names the first bad entry.
pub fn kalker_batch(a: &[f64], b: &[f64], poisson: f64) -> Result<Vec<KalkerCoefficients>> {
    same_length(a.len(), &[("b", b.len())])?;
    crate::error::poisson("poisson", poisson)?;
    a.iter()
        .zip(b)
        .enumerate()
        .map(|(k, (&ak, &bk))| kalker_coefficients(ak, bk, poisson).map_err(|e| at_index(e, k)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fastsim::fastsim;

    #[test]
    fn batch_equals_single_calls_and_names_bad_entry() {
        let n = 1000;
        let a: Vec<f64> = (0..n).map(|k| 3e-3 + 1e-6 * k as f64).collect();
        let b = vec![5e-3; n];
        let nf = vec![6e4; n];
        let xi: Vec<f64> = (0..n).map(|k| 1e-5 * k as f64 - 4e-3).collect();
        let eta = vec![1e-3; n];
        let phi = vec![0.2; n];
        let mu = vec![0.3; n];
        let batch = ContactBatch {
            a: &a,
            b: &b,
            normal_force: &nf,
            xi: &xi,
            eta: &eta,
            phi: &phi,
            mu: &mu,
        };
        let (mut fx, mut fy, mut mz) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let g = Grid::new(20, 20).unwrap();
        fastsim_batch(
            &batch,
            8e10,
            0.28,
            TractionBound::Parabolic,
            g,
            &mut fx,
            &mut fy,
            &mut mz,
        )
        .unwrap();
        for k in [0, 1, 500, 999] {
            let f = fastsim(&batch.input(k, 8e10, 0.28, TractionBound::Parabolic), g).unwrap();
            assert_eq!(f.fx, fx[k]);
            assert_eq!(f.mz, mz[k]);
        }
        let mut nf_bad = nf.clone();
        nf_bad[321] = f64::NAN;
        let batch = ContactBatch {
            normal_force: &nf_bad,
            ..batch
        };
        let err = fastsim_batch(
            &batch,
            8e10,
            0.28,
            TractionBound::Parabolic,
            g,
            &mut fx,
            &mut fy,
            &mut mz,
        )
        .unwrap_err();
        assert!(matches!(
            err,
            ContactError::InvalidBatchEntry {
                name: "normal_force",
                index: 321,
                ..
            }
        ));
        let err = fastsim_batch(
            &batch,
            8e10,
            0.28,
            TractionBound::Parabolic,
            g,
            &mut fx[..10],
            &mut fy,
            &mut mz,
        )
        .unwrap_err();
        assert!(matches!(
            err,
            ContactError::LengthMismatch { name: "fx", .. }
        ));
    }
}
