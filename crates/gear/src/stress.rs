//! ISO 6336-2 nominal contact stress sigma_H0 and its factors.

use crate::geometry::GearPair;
use std::f64::consts::PI;

/// Which edition's helix angle factor Z_beta to use.
///
/// ISO 6336-2:2006 (and DIN 3990) use Z_beta = sqrt(cos beta) (< 1). ISO 6336-2:2019
/// changed it to Z_beta = 1 / sqrt(cos beta) (> 1); the worked example ISO/TR
/// 6336-30:2017 no. 1 gives Z_beta = 1.0194 at beta = 15.8 deg, which is the 2019 form.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum HelixFactorEdition {
    /// Z_beta = sqrt(cos beta), ISO 6336-2:2006 clause 9, for comparison with older results.
    Iso2006,
    /// Z_beta = 1 / sqrt(cos beta), ISO 6336-2:2019, the current edition (the default).
    #[default]
    Iso2019,
}

impl GearPair {
    /// Zone factor Z_H = sqrt(2 cos(beta_b) cos(alpha_wt) / (cos²(alpha_t) sin(alpha_wt)))
    /// (ISO 6336-2 clause 6).
    pub fn zone_factor(&self) -> f64 {
        let ct = self.alpha_t().cos();
        (2.0 * self.beta_b().cos() * self.alpha_wt().cos() / (ct * ct * self.alpha_wt().sin()))
            .sqrt()
    }

    /// Elasticity factor Z_E = sqrt(1 / (pi 2 (1 - nu²) / E)) in sqrt(Pa), same material
    /// for both gears (ISO 6336-2 clause 7). 189.8 sqrt(N/mm²) for steel.
    pub fn elasticity_factor(&self) -> f64 {
        let s = self.spec();
        (1.0 / (PI * 2.0 * (1.0 - s.poisson * s.poisson) / s.youngs_modulus)).sqrt()
    }

    /// Contact ratio factor Z_eps (ISO 6336-2 clause 8): sqrt(1/eps_alpha) for
    /// eps_beta >= 1, otherwise sqrt((4 - eps_alpha)/3 (1 - eps_beta) + eps_beta/eps_alpha).
    pub fn contact_ratio_factor(&self) -> f64 {
        let (ea, eb) = (self.eps_alpha(), self.eps_beta());
        if eb >= 1.0 {
            (1.0 / ea).sqrt()
        } else {
            ((4.0 - ea) / 3.0 * (1.0 - eb) + eb / ea).sqrt()
        }
    }

    /// Helix angle factor Z_beta for the chosen ISO 6336-2 edition.
    pub fn helix_angle_factor(&self, edition: HelixFactorEdition) -> f64 {
        let c = self.spec().beta.cos();
        match edition {
            HelixFactorEdition::Iso2006 => c.sqrt(),
            HelixFactorEdition::Iso2019 => 1.0 / c.sqrt(),
        }
    }

    /// Nominal contact stress sigma_H0 = Z_H Z_E Z_eps Z_beta sqrt(Ft/(d1 b) (u+1)/u)
    /// (Pa) from the transverse tangential load `ft` at the reference circle (N).
    /// The sign of `ft` is ignored (either flank); a NaN load gives NaN.
    pub fn nominal_contact_stress_from_tangential(
        &self,
        ft: f64,
        edition: HelixFactorEdition,
    ) -> f64 {
        let (d1, _) = self.reference_diameters();
        let u = self.ratio();
        self.zone_factor()
            * self.elasticity_factor()
            * self.contact_ratio_factor()
            * self.helix_angle_factor(edition)
            * (ft.abs() / (d1 * self.spec().b) * (u + 1.0) / u).sqrt()
    }

    /// Nominal contact stress (Pa) from the mesh force `normal_force` of
    /// [`crate::mesh_force`] (N, along the transverse line of action at the base circles).
    ///
    /// The pinion torque is F rb1 = Ft d1/2, so Ft = F cos(alpha_t).
    pub fn nominal_contact_stress(&self, normal_force: f64, edition: HelixFactorEdition) -> f64 {
        self.nominal_contact_stress_from_tangential(normal_force * self.alpha_t().cos(), edition)
    }

    /// [`Self::nominal_contact_stress`] for every normal force of `normal_force` (checked
    /// finite and non-negative).
    pub fn nominal_contact_stress_many(
        &self,
        normal_force: &[f64],
        edition: HelixFactorEdition,
    ) -> Result<Vec<f64>, crate::GearError> {
        crate::check_entries("normal_force", normal_force, true)?;
        Ok(normal_force
            .iter()
            .map(|&f| self.nominal_contact_stress(f, edition))
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{GearError, GearSpec};

    fn tr_example() -> Result<GearPair, GearError> {
        GearPair::new(GearSpec {
            z1: 17,
            z2: 103,
            mn: 8e-3,
            alpha_n: 20f64.to_radians(),
            beta: 15.8f64.to_radians(),
            b: 100e-3,
            x1: 0.145,
            x2: 0.0,
            hfp: 1.4 * 8e-3,
            youngs_modulus: 206e9,
            poisson: 0.3,
        })
    }

    #[test]
    fn factors_match_iso_tr_6336_30_example_1() -> Result<(), GearError> {
        let g = tr_example()?;
        // Z_E = 189.8117 sqrt(N/mm²) = 189.8117e3 sqrt(Pa).
        assert!((g.elasticity_factor() / 189.8117e3 - 1.0).abs() < 1e-6);
        assert!((g.helix_angle_factor(HelixFactorEdition::Iso2019) - 1.0194).abs() < 1e-4);
        // eps_beta = 100 sin(15.8 deg) / (8 pi) > 1, so Z_eps = sqrt(1/eps_alpha).
        assert!(g.eps_beta() > 1.0);
        assert!((g.contact_ratio_factor() - 0.803).abs() < 5e-3);
        // TR works at a_w = 500 mm instead of the involute-derived ~499.9 mm.
        assert!((g.zone_factor() / 2.3953 - 1.0).abs() < 5e-3);
        // sigma_H0 = 1206.58 N/mm² at Ft = 127352 N (TR, 2019 helix factor).
        let s = g.nominal_contact_stress_from_tangential(127_352.0, HelixFactorEdition::Iso2019);
        assert!((s / 1206.58e6 - 1.0).abs() < 1e-2, "{s}");
        Ok(())
    }

    #[test]
    fn stress_from_mesh_force_and_sign() -> Result<(), GearError> {
        let g = GearPair::traction_300kmh()?;
        let f = 20e3;
        let e = HelixFactorEdition::Iso2006;
        let a = g.nominal_contact_stress(f, e);
        let b = g.nominal_contact_stress(-f, e);
        assert_eq!(a, b);
        let c = g.nominal_contact_stress_from_tangential(f * g.alpha_t().cos(), e);
        assert!((a - c).abs() < 1e-9 * a);
        // sqrt law in the load.
        let d = g.nominal_contact_stress(4.0 * f, e);
        assert!((d / a - 2.0).abs() < 1e-12);
        Ok(())
    }

    #[test]
    fn spur_contact_ratio_factor_general_formula() -> Result<(), GearError> {
        let g = GearPair::new(GearSpec {
            z1: 20,
            z2: 20,
            mn: 1e-3,
            alpha_n: 20f64.to_radians(),
            beta: 0.0,
            b: 10e-3,
            x1: 0.0,
            x2: 0.0,
            hfp: 1.25e-3,
            youngs_modulus: 206e9,
            poisson: 0.3,
        })?;
        let ea = g.eps_alpha();
        assert!((g.contact_ratio_factor() - ((4.0 - ea) / 3.0).sqrt()).abs() < 1e-15);
        assert_eq!(g.helix_angle_factor(HelixFactorEdition::Iso2006), 1.0);
        // Spur x = 0: Z_H = sqrt(2 / (cos a sin a)) = 2.495 at 20 deg.
        assert!((g.zone_factor() - 2.4946).abs() < 1e-3);
        Ok(())
    }
}
