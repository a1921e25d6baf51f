//! The wear laws: Jendel's map of Archard's coefficient, the USFD T-gamma function, and
//! the contact patch energy of paper Eq. 4.

use super::*;

/// Jendel's wear map (Jendel, Wear 253 (2002) 89; the paper's Fig. 2): the dimensionless Archard wear
/// coefficient in four regions of the plane of contact pressure p and slip velocity |v_s|.
///
/// | region | condition |
/// |---|---|
/// | K1 | p > `pressure_ratio` H (any slip velocity) |
/// | K2 | p <= `pressure_ratio` H, \|v_s\| < `v1` |
/// | K3 | p <= `pressure_ratio` H, `v1` <= \|v_s\| <= `v2` |
/// | K4 | p <= `pressure_ratio` H, \|v_s\| > `v2` |
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JendelMap {
    /// K1..K4, dimensionless.
    pub k: [f64; 4],
    /// Pressure threshold of region K1 as a fraction of the hardness (paper: 0.8).
    pub pressure_ratio: f64,
    /// Slip velocity from which region K3 applies, m/s (paper: 0.2).
    pub v1: f64,
    /// Slip velocity beyond which region K4 applies, m/s (paper: 0.7).
    pub v2: f64,
}

impl JendelMap {
    /// The paper's map: each region's median, K = 350, 5.5, 35, 5.5 x 1e-4 (Wang et al.,
    /// the table of Jendel's map beside their Fig. 2), boundaries 0.8 H, 0.2 and 0.7 m/s.
    pub const fn paper() -> Self {
        Self::with_k([350e-4, 5.5e-4, 35e-4, 5.5e-4])
    }

    /// Lower end of each region's range in the paper: 300, 1, 30, 1 x 1e-4.
    pub const fn lower() -> Self {
        Self::with_k([300e-4, 1e-4, 30e-4, 1e-4])
    }

    /// Upper end of each region's range in the paper: 400, 10, 40, 10 x 1e-4.
    pub const fn upper() -> Self {
        Self::with_k([400e-4, 10e-4, 40e-4, 10e-4])
    }

    /// One coefficient `k` in all four regions (plain Archard), the paper's boundaries.
    pub const fn constant(k: f64) -> Self {
        Self::with_k([k; 4])
    }

    /// The paper's region boundaries with the coefficients `k` (K1..K4).
    pub const fn with_k(k: [f64; 4]) -> Self {
        Self {
            k,
            pressure_ratio: 0.8,
            v1: 0.2,
            v2: 0.7,
        }
    }

    /// Region (0 for K1 .. 3 for K4) of pressure `pressure` (Pa) and slip velocity
    /// `slip_velocity` (m/s, its magnitude is used) for the hardness `hardness` (Pa).
    #[inline]
    pub fn region(&self, pressure: f64, slip_velocity: f64, hardness: f64) -> usize {
        let v = slip_velocity.abs();
        if pressure > self.pressure_ratio * hardness {
            0
        } else {
            // 1 below v1, 2 from v1 to v2, 3 above v2 (branch-free).
            1 + usize::from(v >= self.v1) + usize::from(v > self.v2)
        }
    }

    /// The wear coefficient K (dimensionless) at pressure `pressure` (Pa) and slip
    /// velocity `slip_velocity` (m/s) for the hardness `hardness` (Pa).
    #[inline]
    pub fn coefficient(&self, pressure: f64, slip_velocity: f64, hardness: f64) -> f64 {
        self.k[self.region(pressure, slip_velocity, hardness)]
    }

    /// Check the map: finite coefficients >= 0, a positive finite pressure ratio and
    /// finite velocity boundaries with 0 <= v1 <= v2.
    pub fn validate(&self) -> Result<()> {
        const NAMES: [&str; 4] = ["k1", "k2", "k3", "k4"];
        for (name, &k) in NAMES.iter().zip(&self.k) {
            if !(k.is_finite() && k >= 0.0) {
                return Err(ContactError::InvalidArgument {
                    name,
                    value: k,
                    reason: "wear coefficients must be finite and >= 0",
                });
            }
        }
        positive("pressure_ratio", self.pressure_ratio)?;
        if !(self.v1.is_finite() && self.v1 >= 0.0) {
            return Err(ContactError::InvalidArgument {
                name: "v1",
                value: self.v1,
                reason: "must be finite and >= 0",
            });
        }
        if !(self.v2.is_finite() && self.v2 >= self.v1) {
            return Err(ContactError::InvalidArgument {
                name: "v2",
                value: self.v2,
                reason: "must be finite and >= v1",
            });
        }
        Ok(())
    }
}

impl Default for JendelMap {
    fn default() -> Self {
        Self::paper()
    }
}

/// The wear law of a contact patch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WearLaw {
    /// Archard's law with the coefficient from a wear map, cell by cell (paper Eq. 1, 2).
    Archard(JendelMap),
    /// The USFD T-gamma function ([`usfd_wear_rate`]) of the whole patch, distributed
    /// over the strips in proportion to their frictional work; density [`STEEL_DENSITY`].
    TGamma,
}

impl Default for WearLaw {
    fn default() -> Self {
        Self::Archard(JendelMap::paper())
    }
}

/// The USFD wear function: wear rate in µg per metre rolled per mm² of contact area
/// against the frictional power per unit area `T γ / A` in N/mm².
///
/// `5.3 x` below 10.4; 55.0 from 10.4 to 77.2; `61.9 x - 4778.7` above 77.2 (Lewis &
/// Dwyer-Joyce 2004; Braghin et al. 2006). The published
/// function is discontinuous at 77.2 (55.0 below, 0.0 just above, since
/// 61.9 x 77.2 - 4778.7 = 0); that is kept. Negative input is treated by its magnitude.
#[inline]
pub fn usfd_wear_rate(t_gamma_per_area: f64) -> f64 {
    let x = t_gamma_per_area.abs();
    if x < 10.4 {
        5.3 * x
    } else if x <= 77.2 {
        55.0
    } else {
        61.9 * x - 4778.7
    }
}

/// The contact patch energy of paper Eq. 4, `|Fx ξ| + |Fy η| + |Mz φ|` (N).
///
/// The paper writes `E = Tx γx + Ty γy + Mz γspin`. With Kalker's convention the creep
/// forces oppose the creepages, so the products are negative (dissipation); the magnitude
/// of each term is reported, so that E >= 0 whatever the sign convention of the input.
#[inline]
pub fn patch_energy(forces: &CreepForces, xi: f64, eta: f64, phi: f64) -> f64 {
    (forces.fx * xi).abs() + (forces.fy * eta).abs() + (forces.mz * phi).abs()
}
