//! Mesh force element of the helical gear pair for the time loop.
//!
//! Conventions (drive flank, pinion driving, forward rotation):
//! * `delta` is the dynamic transmission error along the transverse line of action,
//!   DTE = rb1 theta_p - rb2 theta_g (- housing term), positive when the pinion's drive
//!   flank presses on the gear.
//! * The pinion receives the torque `-normal * rb1` and the gear `+normal * rb2`,
//!   each in its own forward sense of rotation.
//! * Friction acts perpendicular to the line of action in the transverse plane;
//!   `friction` is its component on the pinion along the direction from the pinion
//!   centre towards its base-circle tangency point T1 (the gear receives the opposite).
//!
//! Friction approximation: the load is shared over the contact lines in proportion to
//! their length (as the stiffness), and on each line the sliding sign follows from the
//! transverse position relative to the pitch point: approach (before C) and recess
//! (after C) have opposite sliding. The pattern is taken from the phase on the drive
//! flank for both flanks and assumes forward rotation (phase increasing); on the coast
//! flank only |normal| enters, so friction stays dissipative. Friction is zero outside
//! contact and ignores the change of mu with sliding speed and lubrication.

use crate::geometry::GearPair;
use crate::stiffness::{MeshCycle, Pattern, PatternTable, SPUR_EPS_BETA};
use crate::{check_entries, non_negative, positive, GearError, HelixFactorEdition};

/// Which flank pair is in contact.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flank {
    /// Inside the backlash: no contact.
    None,
    /// Drive flank (delta > gap).
    Drive,
    /// Coast (back) flank (delta < -gap).
    Coast,
}

impl Flank {
    /// Contact state as a number for recorded histories: 1 drive flank, 0 separated
    /// (inside the backlash), -1 back (coast) flank.
    pub fn code(self) -> f64 {
        match self {
            Flank::Drive => 1.0,
            Flank::None => 0.0,
            Flank::Coast => -1.0,
        }
    }
}

/// Output of [`mesh_force`].
///
/// The three generalised torques are the mesh element's whole action on the rotations
/// it connects (normal force, tooth friction and the stiffness-variation term), in the
/// senses of [`MeshParams::transmission_error`]: pinion in its forward (driving) sense,
/// gear and gearbox housing in the gear's forward sense.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshForce {
    /// Mesh force along the line of action (N): elastic + damping, signed like delta.
    pub normal: f64,
    /// Tooth friction force on the pinion, perpendicular to the line of action (N).
    pub friction: f64,
    /// Friction torque on the pinion in its forward sense (N m).
    pub friction_torque_pinion: f64,
    /// Friction torque on the gear in its forward sense (N m).
    pub friction_torque_gear: f64,
    /// Total torque on the pinion (N m).
    pub torque_pinion: f64,
    /// Total torque on the gear wheel (N m).
    pub torque_gear: f64,
    /// Total torque on the gearbox housing about the gear axis (N m).
    pub torque_housing: f64,
    /// Instantaneous mesh stiffness k(phase) (N/m), also given out of contact.
    pub stiffness: f64,
    /// dk/dphase (N/m per mesh period).
    pub stiffness_slope: f64,
    /// Elastic energy stored in the mesh, k (|delta| - gap)² / 2 (J).
    pub energy: f64,
    /// ISO 6336-2 nominal contact stress sigma_H0 from |normal| (Pa, Z_beta of 2019).
    pub stress_nominal: f64,
    /// Instantaneous Hertzian line-contact stress at the pitch point (Pa): the local
    /// load intensity there (load shared in proportion to the slice stiffness) on the
    /// normal-plane relative curvature.
    pub stress_hertz: f64,
    /// Flank in contact.
    pub flank: Flank,
}

/// Precomputed parameters of the mesh force element.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshParams {
    cycle: MeshCycle,
    /// The cycle's pattern as an exact piecewise polynomial (the time loop's form).
    table: PatternTable,
    k_mean: f64,
    line_length: f64,
    rb1: f64,
    rb2: f64,
    /// z2 / (2 pi): mesh periods per radian of gear rotation relative to the housing.
    periods_per_rad: f64,
    nominal_coef: f64,
    hertz_coef: f64,
    gap: f64,
    damping: f64,
    mu: f64,
}

impl MeshParams {
    /// Builds the mesh element for `gear`.
    ///
    /// * `backlash_half_gap` (m, >= 0): half the circumferential backlash along the line
    ///   of action; no force for |delta| < gap.
    /// * `damping_ratio` (>= 0): c = 2 zeta sqrt(k_mean m_e), using the mean ISO mesh
    ///   stiffness (assumption: constant damping; values of 0.02-0.1 are common in gear
    ///   dynamics literature).
    /// * `equivalent_mass` (kg, > 0): m_e of the pair on the line of action, see
    ///   [`MeshParams::equivalent_mass`].
    /// * `mu` (>= 0): Coulomb tooth friction coefficient (assumption for oil-lubricated
    ///   case-hardened gears: 0.03-0.08).
    pub fn new(
        gear: &GearPair,
        backlash_half_gap: f64,
        damping_ratio: f64,
        equivalent_mass: f64,
        mu: f64,
    ) -> Result<Self, GearError> {
        let gap = non_negative("backlash_half_gap", backlash_half_gap)?;
        let zeta = non_negative("damping_ratio", damping_ratio)?;
        let me = positive("equivalent_mass", equivalent_mass)?;
        let mu = non_negative("tooth_friction", mu)?;
        let k_mean = gear.mesh_stiffness();
        let cycle = MeshCycle::new(gear);
        let (rb1, rb2) = gear.base_radii();
        let cbb = gear.beta_b().cos();
        // Contact-line length per unit of the load weight (m): a full line b / cos(beta_b)
        // spans eps_beta base pitches of u; a spur line is b long.
        let per_unit = if cycle.eps_beta < SPUR_EPS_BETA {
            gear.spec().b
        } else {
            gear.spec().b / (cbb * cycle.eps_beta)
        };
        let tan_w = gear.alpha_wt().tan();
        let (rho1, rho2) = (rb1 * tan_w, rb2 * tan_w);
        let rho_red_n = rho1 * rho2 / (rho1 + rho2) / cbb;
        let ze = gear.elasticity_factor();
        Ok(Self {
            table: PatternTable::new(&cycle),
            cycle,
            k_mean,
            line_length: gear.line_of_action_length(),
            rb1,
            rb2,
            periods_per_rad: f64::from(gear.spec().z2) / (2.0 * std::f64::consts::PI),
            nominal_coef: gear.nominal_contact_stress(1.0, HelixFactorEdition::Iso2019),
            // sigma² = Z_E² q / rho, q = (|F| / cos beta_b) w(u_C) / (load per_unit).
            hertz_coef: ze * ze * cycle.w(cycle.pitch_point) / (cbb * per_unit * rho_red_n),
            gap,
            damping: 2.0 * zeta * (k_mean * me).sqrt(),
            mu,
        })
    }

    /// Equivalent mass on the line of action, m_e = 1 / (rb1²/I1 + rb2²/I2) (kg), from
    /// the polar moments of inertia of pinion and gear (kg m²).
    pub fn equivalent_mass(
        gear: &GearPair,
        inertia_pinion: f64,
        inertia_gear: f64,
    ) -> Result<f64, GearError> {
        let i1 = positive("inertia_pinion", inertia_pinion)?;
        let i2 = positive("inertia_gear", inertia_gear)?;
        let (rb1, rb2) = gear.base_radii();
        Ok(1.0 / (rb1 * rb1 / i1 + rb2 * rb2 / i2))
    }

    /// Dynamic transmission error (m) from the rotations of pinion, gear and gearbox
    /// housing (rad), the paper's Eq. 3 in the housing frame:
    /// DTE = rb1 (theta_p + theta_h) - rb2 (theta_g - theta_h).
    ///
    /// `theta_pinion` in the pinion's forward (driving) sense; `theta_gear` and
    /// `theta_housing` (rotation of the housing about the gear axis) in the gear's
    /// forward sense. The housing term (rb1 + rb2) theta_h = a_w cos(alpha_wt) theta_h is
    /// the paper's l1 theta_gb, its sign fixed by these senses. The same linear map
    /// gives the rate from the angular speeds.
    pub fn transmission_error(
        &self,
        theta_pinion: f64,
        theta_gear: f64,
        theta_housing: f64,
    ) -> f64 {
        self.rb1 * theta_pinion - self.rb2 * theta_gear + (self.rb1 + self.rb2) * theta_housing
    }

    /// [`Self::transmission_error`] over arrays of equal length (checked finite).
    pub fn transmission_errors(
        &self,
        theta_pinion: &[f64],
        theta_gear: &[f64],
        theta_housing: &[f64],
    ) -> Result<Vec<f64>, GearError> {
        let n = theta_pinion.len();
        for (name, found) in [
            ("theta_gear", theta_gear.len()),
            ("theta_housing", theta_housing.len()),
        ] {
            if found != n {
                return Err(GearError::LengthMismatch {
                    name,
                    found,
                    expected: n,
                });
            }
        }
        for (name, values) in [
            ("theta_pinion", theta_pinion),
            ("theta_gear", theta_gear),
            ("theta_housing", theta_housing),
        ] {
            check_entries(name, values, false)?;
        }
        Ok((0..n)
            .map(|k| self.transmission_error(theta_pinion[k], theta_gear[k], theta_housing[k]))
            .collect())
    }

    /// Mesh phase (periods) of the gear rotated by `theta_gear` relative to a housing
    /// rotated by `theta_housing` (rad, gear's forward sense): z2 (theta_g - theta_h) / 2 pi.
    pub fn phase(&self, theta_gear: f64, theta_housing: f64) -> f64 {
        self.periods_per_rad * (theta_gear - theta_housing)
    }

    /// Mean mesh stiffness (N/m), the ISO 6336-1 value.
    pub fn mean_stiffness(&self) -> f64 {
        self.k_mean
    }
    /// Viscous mesh damping coefficient (N s/m).
    pub fn damping(&self) -> f64 {
        self.damping
    }
    /// Backlash half-gap (m).
    pub fn gap(&self) -> f64 {
        self.gap
    }
    /// Friction coefficient.
    pub fn mu(&self) -> f64 {
        self.mu
    }
    /// Pitch point position in the mesh cycle (base pitches from the start of contact).
    pub fn pitch_point(&self) -> f64 {
        self.cycle.pitch_point
    }
    /// Base radii (rb1, rb2) (m).
    pub fn base_radii(&self) -> (f64, f64) {
        (self.rb1, self.rb2)
    }

    /// Time-varying mesh stiffness k(phase) (N/m); same as [`GearPair::mesh_stiffness_at`].
    pub fn stiffness(&self, phase: f64) -> f64 {
        self.k_mean * self.cycle.pattern(phase).stiffness
    }
}

/// [`mesh_force`] over arrays (for recorded histories and for the Python API), checking
/// every entry: a NaN transmission error would otherwise read as "in the backlash".
pub fn mesh_forces(
    params: &MeshParams,
    delta: &[f64],
    delta_dot: &[f64],
    phase: &[f64],
) -> Result<Vec<MeshForce>, GearError> {
    let n = delta.len();
    for (name, found) in [("delta_dot", delta_dot.len()), ("phase", phase.len())] {
        if found != n {
            return Err(GearError::LengthMismatch {
                name,
                found,
                expected: n,
            });
        }
    }
    for (name, values) in [("delta", delta), ("delta_dot", delta_dot), ("phase", phase)] {
        check_entries(name, values, false)?;
    }
    Ok((0..n)
        .map(|k| mesh_force(delta[k], delta_dot[k], phase[k], params))
        .collect())
}

/// Mesh force at transmission error `delta` (m), its rate `delta_dot` (m/s) and mesh
/// `phase` (mesh periods, see [`GearPair::contact_line_length`]). Allocation-free.
///
/// Backlash dead zone: zero force for |delta| <= gap; outside,
/// normal = k(phase) (delta ∓ gap) + c delta_dot (damping only in contact; the damping
/// term may make the total momentarily tensile, as in the usual linear dead-zone model).
/// The stiffness-variation term -(1/2) k'(phase) overlap² z2 / (2 pi) acts on gear and
/// housing (phase = z2 (theta_g - theta_h) / 2 pi), so that with damping and friction
/// off the element is conservative. Friction: see the module documentation.
pub fn mesh_force(delta: f64, delta_dot: f64, phase: f64, params: &MeshParams) -> MeshForce {
    mesh_force_with(delta, delta_dot, &params.pattern(phase), params, true)
}

/// The contact lines' sums at one mesh phase: what the mesh force needs of the phase.
///
/// A time integrator evaluates the force several times at the same phase (RK4's two
/// middle stages, the last stage and the next step's first); computing the pattern once
/// per phase ([`MeshParams::pattern`]) and the force with [`mesh_force_with`] gives the
/// same numbers as [`mesh_force`] at a fraction of the cost.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MeshPattern(Pattern);

impl MeshParams {
    /// The contact pattern at `phase` (mesh periods), for [`mesh_force_with`].
    pub fn pattern(&self, phase: f64) -> MeshPattern {
        MeshPattern(self.table.at(phase))
    }
}

/// [`mesh_force`] on a pattern computed before; the contact stresses only if `stresses`
/// (they are 0 otherwise: two square roots a time step does not need at every stage).
pub fn mesh_force_with(
    delta: f64,
    delta_dot: f64,
    pattern: &MeshPattern,
    params: &MeshParams,
    stresses: bool,
) -> MeshForce {
    let pat = &pattern.0;
    let stiffness = params.k_mean * pat.stiffness;
    let stiffness_slope = params.k_mean * pat.slope;
    let (flank, overlap) = if delta > params.gap {
        (Flank::Drive, delta - params.gap)
    } else if delta < -params.gap {
        (Flank::Coast, delta + params.gap)
    } else {
        (Flank::None, 0.0)
    };
    if flank == Flank::None {
        return MeshForce {
            normal: 0.0,
            friction: 0.0,
            friction_torque_pinion: 0.0,
            friction_torque_gear: 0.0,
            torque_pinion: 0.0,
            torque_gear: 0.0,
            torque_housing: 0.0,
            stiffness,
            stiffness_slope,
            energy: 0.0,
            stress_nominal: 0.0,
            stress_hertz: 0.0,
            flank,
        };
    }
    let normal = stiffness * overlap + params.damping * delta_dot;
    let (mut friction, mut tp, mut tg) = (0.0, 0.0, 0.0);
    if params.mu > 0.0 && pat.load > 0.0 {
        let f = params.mu * normal.abs() / pat.load;
        friction = f * pat.signed;
        // Pinion: moment arm T1P against its forward sense; gear: arm T2P = T1T2 - T1P.
        tp = -f * pat.signed_rho;
        tg = f * (params.line_length * pat.signed - pat.signed_rho);
    }
    // d energy / d theta_g = (1/2) k' overlap² z2 / (2 pi); the housing gets the opposite.
    let parametric = -0.5 * stiffness_slope * overlap * overlap * params.periods_per_rad;
    let n_abs = normal.abs();
    let (stress_nominal, stress_hertz) = if !stresses {
        (0.0, 0.0)
    } else if pat.load > 0.0 {
        (
            params.nominal_coef * n_abs.sqrt(),
            (params.hertz_coef * n_abs / pat.load).sqrt(),
        )
    } else {
        (params.nominal_coef * n_abs.sqrt(), 0.0)
    };
    MeshForce {
        normal,
        friction,
        friction_torque_pinion: tp,
        friction_torque_gear: tg,
        torque_pinion: -normal * params.rb1 + tp,
        torque_gear: normal * params.rb2 + tg + parametric,
        // The housing carries the pinion bearing: the normal force's moment a_w cos(alpha)
        // and the friction's a_w sin(alpha) = T1T2 about the gear axis.
        torque_housing: -normal * (params.rb1 + params.rb2)
            - params.line_length * friction
            - parametric,
        stiffness,
        stiffness_slope,
        energy: 0.5 * stiffness * overlap * overlap,
        stress_nominal,
        stress_hertz,
        flank,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params(gap: f64, zeta: f64, mu: f64) -> Result<(GearPair, MeshParams), GearError> {
        let g = GearPair::traction_300kmh()?;
        let me = MeshParams::equivalent_mass(&g, 0.05, 3.0)?;
        let p = MeshParams::new(&g, gap, zeta, me, mu)?;
        Ok((g, p))
    }

    #[test]
    fn a_pattern_computed_before_gives_the_same_force() -> Result<(), GearError> {
        let (_, p) = params(20e-6, 0.07, 0.05)?;
        for i in 0..=400 {
            let phase = -1.3 + 0.0137 * i as f64;
            let delta = 40e-6 * (0.9 * i as f64).sin();
            let rate = 0.02 * (0.37 * i as f64).cos();
            let full = mesh_force(delta, rate, phase, &p);
            let pat = p.pattern(phase);
            assert_eq!(mesh_force_with(delta, rate, &pat, &p, true), full);
            let lean = mesh_force_with(delta, rate, &pat, &p, false);
            assert_eq!((lean.stress_hertz, lean.stress_nominal), (0.0, 0.0));
            let same = MeshForce {
                stress_hertz: 0.0,
                stress_nominal: 0.0,
                ..full
            };
            assert_eq!(lean, same);
        }
        Ok(())
    }

    #[test]
    fn dead_zone_is_exactly_zero() -> Result<(), GearError> {
        let gap = 50e-6;
        let (_, p) = params(gap, 0.07, 0.05)?;
        for i in 0..=200 {
            let d = -gap + 2.0 * gap * i as f64 / 200.0;
            let f = mesh_force(d, 0.3, 0.37, &p);
            assert_eq!(f.normal, 0.0);
            assert_eq!(f.friction, 0.0);
            assert_eq!(f.friction_torque_pinion, 0.0);
            assert_eq!(f.friction_torque_gear, 0.0);
            assert_eq!(f.flank, Flank::None);
        }
        Ok(())
    }

    #[test]
    fn odd_in_delta_without_damping_and_friction() -> Result<(), GearError> {
        let (_, p) = params(30e-6, 0.0, 0.0)?;
        for i in 0..100 {
            let d = 1e-6 * i as f64;
            let ph = 0.013 * i as f64;
            let a = mesh_force(d, 0.0, ph, &p).normal;
            let b = mesh_force(-d, 0.0, ph, &p).normal;
            assert_eq!(a, -b);
        }
        Ok(())
    }

    #[test]
    fn monotone_outside_gap() -> Result<(), GearError> {
        let gap = 20e-6;
        let (_, p) = params(gap, 0.05, 0.05)?;
        for ph in [0.0, 0.21, 0.5, 0.77] {
            let mut last = mesh_force(gap, 0.0, ph, &p).normal;
            for i in 1..200 {
                let f = mesh_force(gap + 1e-7 * i as f64, 0.0, ph, &p).normal;
                assert!(f > last);
                last = f;
            }
            let mut last = mesh_force(-gap, 0.0, ph, &p).normal;
            for i in 1..200 {
                let f = mesh_force(-gap - 1e-7 * i as f64, 0.0, ph, &p).normal;
                assert!(f < last);
                last = f;
            }
        }
        Ok(())
    }

    #[test]
    fn stiffness_matches_gear_pair_and_mean() -> Result<(), GearError> {
        let (g, p) = params(0.0, 0.0, 0.0)?;
        let n = 100_000;
        let mut acc = 0.0;
        for i in 0..n {
            let ph = (i as f64 + 0.5) / n as f64;
            let k = p.stiffness(ph);
            assert!((k / g.mesh_stiffness_at(ph) - 1.0).abs() < 1e-12);
            acc += k;
        }
        assert!((acc / n as f64 / g.mesh_stiffness() - 1.0).abs() < 1e-6);
        Ok(())
    }

    #[test]
    fn damping_acts_only_in_contact() -> Result<(), GearError> {
        let gap = 10e-6;
        let (_, p) = params(gap, 0.1, 0.0)?;
        assert!(p.damping() > 0.0);
        assert_eq!(mesh_force(0.0, 5.0, 0.1, &p).normal, 0.0);
        let a = mesh_force(2.0 * gap, 0.0, 0.1, &p).normal;
        let b = mesh_force(2.0 * gap, 0.01, 0.1, &p).normal;
        assert!((b - a - 0.01 * p.damping()).abs() < 1e-9 * a.abs());
        Ok(())
    }

    #[test]
    fn friction_reverses_at_pitch_point_and_dissipates() -> Result<(), GearError> {
        // Spur: a single line in the single-contact zone gives the pure sign law.
        let spur = GearPair::new(crate::GearSpec {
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
        let p = MeshParams::new(&spur, 0.0, 0.0, 0.01, 0.1)?;
        let uc = p.pitch_point();
        let ea = spur.eps_alpha();
        // Single contact zone is [ea - 1, 1); symmetric pair puts C at ea / 2 inside it.
        assert!(uc > ea - 1.0 && uc < 1.0);
        let before = mesh_force(1e-6, 0.0, uc - 0.05, &p);
        let after = mesh_force(1e-6, 0.0, uc + 0.05, &p);
        assert!((before.friction + 0.1 * before.normal).abs() < 1e-12 * before.normal);
        assert!((after.friction - 0.1 * after.normal).abs() < 1e-12 * after.normal);

        // Friction power is never positive for either gear pair and either flank.
        for (g, q) in [(spur.clone(), p), params(0.0, 0.0, 0.06)?] {
            let (rb1, rb2) = g.base_radii();
            let w1 = 100.0;
            let w2 = w1 * rb1 / rb2;
            for i in 0..500 {
                let ph = i as f64 / 500.0;
                for d in [1e-6, -1e-6] {
                    let f = mesh_force(d, 0.0, ph, &q);
                    let power = f.friction_torque_pinion * w1 + f.friction_torque_gear * w2;
                    assert!(power <= 1e-9, "phase {ph}: {power}");
                }
            }
        }
        Ok(())
    }

    #[test]
    fn rejects_bad_mesh_params() -> Result<(), GearError> {
        let g = GearPair::traction_300kmh()?;
        let bad = [
            MeshParams::new(&g, -1e-6, 0.1, 1.0, 0.05),
            MeshParams::new(&g, 1e-6, f64::NAN, 1.0, 0.05),
            MeshParams::new(&g, 1e-6, 0.1, 0.0, 0.05),
            MeshParams::new(&g, 1e-6, 0.1, 1.0, -0.1),
        ];
        let names = [
            "backlash_half_gap",
            "damping_ratio",
            "equivalent_mass",
            "tooth_friction",
        ];
        for (r, n) in bad.into_iter().zip(names) {
            match r {
                Err(GearError::InvalidArgument { name, .. }) => assert_eq!(name, n),
                other => panic!("{n}: {other:?}"),
            }
        }
        assert!(MeshParams::equivalent_mass(&g, 0.0, 1.0).is_err());
        Ok(())
    }

    #[test]
    fn torques_are_the_gradient_of_the_mesh_energy() -> Result<(), GearError> {
        // With damping and friction off the element derives from the potential
        // V(theta_p, theta_g, theta_h) = k(phase) overlap(DTE)² / 2: each torque is -dV/dq.
        let (_, p) = params(20e-6, 0.0, 0.0)?;
        let energy = |q: [f64; 3]| {
            let d = p.transmission_error(q[0], q[1], q[2]);
            mesh_force(d, 0.0, p.phase(q[1], q[2]), &p).energy
        };
        let (rb1, _) = p.base_radii();
        for i in 0..200 {
            let th_g = 0.00173 * i as f64 + 0.0003;
            let th_h = 1e-4 * (i as f64 * 0.7).sin();
            // Pinion angle giving a drive-flank overlap of 10 to 70 µm.
            let over = 40e-6 + 30e-6 * (i as f64 * 0.31).cos();
            let th_p = (20e-6 + over - p.transmission_error(0.0, th_g, th_h)) / rb1;
            let q = [th_p, th_g, th_h];
            let d = p.transmission_error(q[0], q[1], q[2]);
            let f = mesh_force(d, 0.0, p.phase(q[1], q[2]), &p);
            assert_eq!(f.flank, Flank::Drive);
            let torques = [f.torque_pinion, f.torque_gear, f.torque_housing];
            for (k, t) in torques.iter().enumerate() {
                let h = 1e-9;
                let (mut a, mut b) = (q, q);
                a[k] += h;
                b[k] -= h;
                let grad = -(energy(a) - energy(b)) / (2.0 * h);
                assert!(
                    (grad - t).abs() < 1e-5 * t.abs().max(1.0),
                    "{i} {k}: {grad} vs {t}"
                );
            }
        }
        Ok(())
    }

    #[test]
    fn hertz_stress_equals_iso_nominal_for_symmetric_spur() -> Result<(), GearError> {
        // z1 = z2: the pitch point is mid-path, where one pair carries the whole load.
        // Hertz on the pitch-point curvatures is then ISO's sigma_H0 without Z_eps.
        let spur = GearPair::new(crate::GearSpec {
            z1: 24,
            z2: 24,
            mn: 3e-3,
            alpha_n: 20f64.to_radians(),
            beta: 0.0,
            b: 30e-3,
            x1: 0.0,
            x2: 0.0,
            hfp: 3.75e-3,
            youngs_modulus: 206e9,
            poisson: 0.3,
        })?;
        let p = MeshParams::new(&spur, 0.0, 0.0, 0.1, 0.0)?;
        let f = mesh_force(30e-6, 0.0, p.pitch_point(), &p);
        let z_eps = spur.contact_ratio_factor();
        assert!((f.stress_hertz * z_eps / f.stress_nominal - 1.0).abs() < 1e-12);
        // And the nominal stress is the gear pair's ISO value for this load.
        let iso = spur.nominal_contact_stress(f.normal, HelixFactorEdition::Iso2019);
        assert!((f.stress_nominal / iso - 1.0).abs() < 1e-12);
        // Stress scales with sqrt(F).
        let g = mesh_force(120e-6, 0.0, p.pitch_point(), &p);
        assert!((g.stress_hertz / f.stress_hertz - 2.0).abs() < 1e-12);
        Ok(())
    }

    #[test]
    fn flank_codes() {
        assert_eq!(Flank::Drive.code(), 1.0);
        assert_eq!(Flank::None.code(), 0.0);
        assert_eq!(Flank::Coast.code(), -1.0);
    }
}
