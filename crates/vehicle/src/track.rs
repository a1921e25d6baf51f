//! The track as the time loop sees it: design geometry (curvature, cant) and rail
//! irregularities sampled on uniform grids along the arc length, generated in Python
//! (`railwear.track`) and passed in bulk. Lookups are O(1) linear interpolation.

use crate::VehicleError;

/// Uniformly sampled series along the track.
#[derive(Debug, Clone, PartialEq)]
struct Series {
    s0: f64,
    ds: f64,
    values: Vec<f64>,
}

impl Series {
    fn new(name: &'static str, s0: f64, ds: f64, values: Vec<f64>) -> Result<Self, VehicleError> {
        crate::finite("s0", s0)?;
        crate::positive("ds", ds)?;
        if values.len() < 2 {
            return Err(VehicleError::InvalidArgument {
                name,
                value: values.len() as f64,
                reason: "needs at least two samples",
            });
        }
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            return Err(VehicleError::InvalidArgument {
                name,
                value: i as f64,
                reason: "has a non-finite sample at this index",
            });
        }
        Ok(Self { s0, ds, values })
    }

    /// Value and slope at `s`; held constant beyond the ends.
    #[inline]
    fn at(&self, s: f64) -> (f64, f64) {
        let n = self.values.len();
        let t = (s - self.s0) / self.ds;
        if t.is_nan() || t <= 0.0 {
            return (self.values[0], 0.0);
        }
        if t >= (n - 1) as f64 {
            return (self.values[n - 1], 0.0);
        }
        let i = t as usize;
        let f = t - i as f64;
        let (a, b) = (self.values[i], self.values[i + 1]);
        (a + f * (b - a), (b - a) / self.ds)
    }

    fn end(&self) -> f64 {
        self.s0 + self.ds * (self.values.len() - 1) as f64
    }
}

/// Track geometry at one position.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrackPoint {
    /// Curvature (1/m, positive for a left curve).
    pub curvature: f64,
    /// d curvature / ds (1/m²).
    pub curvature_slope: f64,
    /// Cant angle (rad, positive with the left rail higher).
    pub cant: f64,
    /// d cant / ds (rad/m).
    pub cant_slope: f64,
}

/// Design geometry and irregularities of a track.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    curvature: Series,
    cant: Series,
    /// Left lateral, left vertical, right lateral, right vertical (m).
    irregularity: [Series; 4],
}

impl Track {
    /// `curvature` (1/m) and `cant` (rad) sampled at s = s0 + i ds (m); the four rail
    /// irregularities (left lateral, left vertical, right lateral, right vertical, m) at
    /// s = irr_s0 + i irr_ds.
    pub fn new(
        s0: f64,
        ds: f64,
        curvature: Vec<f64>,
        cant: Vec<f64>,
        irr_s0: f64,
        irr_ds: f64,
        irregularity: [Vec<f64>; 4],
    ) -> Result<Self, VehicleError> {
        if curvature.len() != cant.len() {
            return Err(VehicleError::DimensionMismatch {
                name: "cant",
                expected: curvature.len(),
                got: cant.len(),
            });
        }
        let [a, b, c, d] = irregularity;
        let n = a.len();
        for (name, v) in [
            ("left_vertical", &b),
            ("right_lateral", &c),
            ("right_vertical", &d),
        ] {
            if v.len() != n {
                return Err(VehicleError::DimensionMismatch {
                    name,
                    expected: n,
                    got: v.len(),
                });
            }
        }
        Ok(Self {
            curvature: Series::new("curvature", s0, ds, curvature)?,
            cant: Series::new("cant", s0, ds, cant)?,
            irregularity: [
                Series::new("left_lateral", irr_s0, irr_ds, a)?,
                Series::new("left_vertical", irr_s0, irr_ds, b)?,
                Series::new("right_lateral", irr_s0, irr_ds, c)?,
                Series::new("right_vertical", irr_s0, irr_ds, d)?,
            ],
        })
    }

    /// A straight, level, perfect track from 0 to `length` (m).
    pub fn tangent(length: f64) -> Result<Self, VehicleError> {
        crate::positive("length", length)?;
        let z = || vec![0.0, 0.0];
        Self::new(0.0, length, z(), z(), 0.0, length, [z(), z(), z(), z()])
    }

    /// Design geometry at `s`.
    #[inline]
    pub fn point(&self, s: f64) -> TrackPoint {
        let (curvature, curvature_slope) = self.curvature.at(s);
        let (cant, cant_slope) = self.cant.at(s);
        TrackPoint {
            curvature,
            curvature_slope,
            cant,
            cant_slope,
        }
    }

    /// Rail positions at `s`: lateral and vertical of the left and right rail (m).
    #[inline]
    pub fn rails(&self, s: f64) -> crate::wheelrail::RailOffsets {
        let [ll, lv, rl, rv] = &self.irregularity;
        crate::wheelrail::RailOffsets {
            lateral: [ll.at(s).0, rl.at(s).0],
            vertical: [lv.at(s).0, rv.at(s).0],
        }
    }

    /// Last position covered by both the geometry and the irregularities (m).
    pub fn end(&self) -> f64 {
        self.curvature.end().min(self.irregularity[0].end())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_and_holds_ends() -> Result<(), VehicleError> {
        let t = Track::new(
            0.0,
            10.0,
            vec![0.0, 1e-3, 1e-3],
            vec![0.0, 0.1, 0.1],
            0.0,
            1.0,
            [vec![0.0, 1.0], vec![0.0; 2], vec![0.0; 2], vec![2.0, 0.0]],
        )?;
        let p = t.point(5.0);
        assert!((p.curvature - 5e-4).abs() < 1e-15 && (p.curvature_slope - 1e-4).abs() < 1e-15);
        assert!((t.point(15.0).cant - 0.1).abs() < 1e-15);
        assert_eq!(t.point(-3.0).curvature, 0.0);
        assert_eq!(t.point(99.0).curvature, 1e-3);
        let r = t.rails(0.25);
        assert!((r.lateral[0] - 0.25).abs() < 1e-15 && (r.vertical[1] - 1.5).abs() < 1e-15);
        assert!(Track::new(
            0.0,
            1.0,
            vec![0.0, f64::NAN],
            vec![0.0; 2],
            0.0,
            1.0,
            [vec![0.0; 2], vec![0.0; 2], vec![0.0; 2], vec![0.0; 2]]
        )
        .is_err());
        Ok(())
    }
}
