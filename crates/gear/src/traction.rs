//! Traction motor, its speed controller and the flexible coupling: the elements of the
//! drive train ahead of the gear mesh.
//!
//! Sign conventions: motor speed and torque positive in the motor's forward (driving)
//! sense; a negative torque is electric (regenerative) braking, bounded by the same
//! envelope.

use crate::{non_negative, positive, GearError};

/// Torque–speed envelope of an inverter-fed traction motor: constant torque up to the
/// base speed, constant power above it up to the maximum speed, then a linear taper to
/// zero over [`TractionMotor::TAPER`] of the maximum speed (keeps the envelope continuous).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TractionMotor {
    max_torque: f64,
    rated_power: f64,
    max_speed: f64,
    rotor_inertia: f64,
}

impl TractionMotor {
    /// Width of the taper above the maximum speed, as a fraction of it.
    pub const TAPER: f64 = 0.05;

    /// A motor of `max_torque` (N m, > 0), `rated_power` (W, > 0), `max_speed` (rad/s,
    /// above the base speed P / T_max) and rotor polar inertia `rotor_inertia` (kg m², > 0).
    pub fn new(
        max_torque: f64,
        rated_power: f64,
        max_speed: f64,
        rotor_inertia: f64,
    ) -> Result<Self, GearError> {
        let max_torque = positive("max_torque", max_torque)?;
        let rated_power = positive("rated_power", rated_power)?;
        let max_speed = positive("max_speed", max_speed)?;
        let rotor_inertia = positive("rotor_inertia", rotor_inertia)?;
        if max_speed <= rated_power / max_torque {
            return Err(GearError::InvalidArgument {
                name: "max_speed",
                value: max_speed,
                reason: "must exceed the base speed rated_power / max_torque",
            });
        }
        Ok(Self {
            max_torque,
            rated_power,
            max_speed,
            rotor_inertia,
        })
    }

    /// Preset motor of a CRH380A-type motor car, one per axle.
    ///
    /// * rated power 600 kW at 4200 rpm, taken here as the base speed (so T_max =
    ///   1364 N m): CSR's TQ-600 permanent-magnet traction motor, built for CRH380A-type
    ///   trains of the Shanghai–Kunming line (Railway Gazette, "Permanent magnet
    ///   motors"). The older Q-365 induction motor of the CRH380A (365 kW) could not
    ///   supply the paper's 3.3 kN per wheel at 300 km/h (550 kW per axle), which the
    ///   vehicle preset is calibrated to; the TQ-600 covers it with 9 % margin.
    /// * maximum speed: assumption, the motor speed at 380 km/h (the CRH380 design speed)
    ///   on wheels worn to 0.40 m with the 81/29 gear, about 737 rad/s (7040 rpm).
    /// * rotor inertia 2.5 kg m²: assumption for the 635 kg TQ-600 (Railway Gazette);
    ///   rotor about half the mass, radius of gyration about 0.09 m.
    pub fn crh380a() -> Result<Self, GearError> {
        let ratio = 81.0 / 29.0; // Toyo Denki 300 km/h drive
        let power = 600e3; // TQ-600: 600 kW
        let base = 4200.0 * 2.0 * std::f64::consts::PI / 60.0; // TQ-600: at 4200 rpm
        Self::new(power / base, power, 380.0 / 3.6 / 0.40 * ratio, 2.5)
    }

    /// Maximum torque (N m).
    pub fn max_torque(&self) -> f64 {
        self.max_torque
    }
    /// Rated power (W).
    pub fn rated_power(&self) -> f64 {
        self.rated_power
    }
    /// Maximum speed (rad/s).
    pub fn max_speed(&self) -> f64 {
        self.max_speed
    }
    /// Base speed P / T_max (rad/s).
    pub fn base_speed(&self) -> f64 {
        self.rated_power / self.max_torque
    }
    /// Rotor polar moment of inertia (kg m²).
    pub fn rotor_inertia(&self) -> f64 {
        self.rotor_inertia
    }

    /// Largest torque magnitude the motor can give at speed `omega` (rad/s, either sign).
    pub fn available_torque(&self, omega: f64) -> f64 {
        let w = omega.abs();
        let envelope = if w <= self.base_speed() {
            self.max_torque
        } else {
            self.rated_power / w
        };
        let end = self.max_speed * (1.0 + Self::TAPER);
        if w <= self.max_speed {
            envelope
        } else if w < end {
            envelope * (end - w) / (end - self.max_speed)
        } else {
            0.0
        }
    }

    /// `demand` clamped to the envelope at `omega`.
    pub fn limit(&self, demand: f64, omega: f64) -> f64 {
        let t = self.available_torque(omega);
        demand.clamp(-t, t)
    }
}

/// PI speed controller with back-calculation anti-windup, written for an ODE state.
///
/// u = kp e + I, T = limit(u); dI/dt = ki e + (T - u) / t_track. With t_track > 0 the
/// integrator is pulled back while the torque is saturated, so it does not wind up;
/// the law is continuous in the state, which keeps a Runge–Kutta integrator at its order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedController {
    kp: f64,
    ki: f64,
    t_track: f64,
}

/// One evaluation of the controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlOutput {
    /// Torque command inside the envelope (N m).
    pub torque: f64,
    /// Rate of the integrator state (N m / s).
    pub integral_rate: f64,
    /// Whether the envelope clipped the demand.
    pub saturated: bool,
}

impl SpeedController {
    /// Gains `kp` (N m per unit of speed error, >= 0), `ki` (N m / s per unit, >= 0) and
    /// the anti-windup tracking time `t_track` (s, > 0). The speed error is in whatever
    /// unit the caller measures (m/s of train speed, or rad/s of rotor speed).
    pub fn new(kp: f64, ki: f64, t_track: f64) -> Result<Self, GearError> {
        Ok(Self {
            kp: non_negative("kp", kp)?,
            ki: non_negative("ki", ki)?,
            t_track: positive("t_track", t_track)?,
        })
    }

    /// Gains (kp, ki, t_track).
    pub fn gains(&self) -> (f64, f64, f64) {
        (self.kp, self.ki, self.t_track)
    }

    /// Torque command and integrator rate for speed `error` = set - actual, integrator
    /// state `integral`, and motor speed `omega` (for the envelope of `motor`).
    pub fn evaluate(
        &self,
        motor: &TractionMotor,
        error: f64,
        integral: f64,
        omega: f64,
    ) -> ControlOutput {
        let u = self.kp * error + integral;
        let torque = motor.limit(u, omega);
        ControlOutput {
            torque,
            integral_rate: self.ki * error + (torque - u) / self.t_track,
            saturated: torque != u,
        }
    }
}

/// Flexible (gear-type or disc) coupling between rotor and pinion as a torsional
/// spring-damper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coupling {
    stiffness: f64,
    damping: f64,
}

impl Coupling {
    /// Torsional `stiffness` (N m/rad, > 0) and `damping` (N m s/rad, >= 0).
    pub fn new(stiffness: f64, damping: f64) -> Result<Self, GearError> {
        Ok(Self {
            stiffness: positive("coupling stiffness", stiffness)?,
            damping: non_negative("coupling damping", damping)?,
        })
    }

    /// Preset: assumption, no published value for a high-speed WN/TD coupling was found.
    /// 1.0e6 N m/rad puts the rotor's torsional mode on the coupling near 100 Hz
    /// (sqrt(k / I_rotor) / 2 pi = 101 Hz with the 2.5 kg m² rotor, the pinion held by the
    /// far stiffer mesh), well below the gear mesh frequency (about 2.5 kHz at
    /// 300 km/h), as intended by a flexible coupling; damping 50 N m s/rad is about 1.6 %
    /// of critical for that mode.
    pub fn crh380a() -> Result<Self, GearError> {
        Self::new(1.0e6, 50.0)
    }

    /// Torsional stiffness (N m/rad).
    pub fn stiffness(&self) -> f64 {
        self.stiffness
    }
    /// Torsional damping (N m s/rad).
    pub fn damping(&self) -> f64 {
        self.damping
    }

    /// Torque transmitted to the pinion (N m) for the twist `theta_rotor - theta_pinion`
    /// (rad) and its rate (rad/s); the rotor receives the opposite.
    pub fn torque(&self, twist: f64, twist_rate: f64) -> f64 {
        self.stiffness * twist + self.damping * twist_rate
    }

    /// Elastic energy of the twist (J).
    pub fn energy(&self, twist: f64) -> f64 {
        0.5 * self.stiffness * twist * twist
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn envelope_is_constant_torque_then_constant_power() -> Result<(), GearError> {
        let m = TractionMotor::crh380a()?;
        let wb = m.base_speed();
        assert!((m.available_torque(0.0) - m.max_torque()).abs() < 1e-12);
        assert!((m.available_torque(-0.5 * wb) - m.max_torque()).abs() < 1e-12);
        for f in [1.0, 1.3, 1.6] {
            let w = f * wb;
            assert!((m.available_torque(w) * w / m.rated_power() - 1.0).abs() < 1e-12);
        }
        // Continuous at the base speed and through the taper, zero beyond.
        let eps = 1e-9 * wb;
        assert!((m.available_torque(wb - eps) - m.available_torque(wb + eps)).abs() < 1e-3);
        let wm = m.max_speed();
        let ends = wm * (1.0 + TractionMotor::TAPER);
        assert!((m.available_torque(wm + 1e-9) - m.rated_power() / wm).abs() < 1e-3);
        assert!(m.available_torque(ends - 1e-9).abs() < 1e-3);
        assert_eq!(m.available_torque(ends * 1.1), 0.0);
        // The preset's torque at 300 km/h covers a share of the running resistance.
        let w300 = 300.0 / 3.6 / 0.43 * 81.0 / 29.0;
        assert!(m.available_torque(w300) > 500.0);
        Ok(())
    }

    #[test]
    fn controller_saturates_without_winding_up() -> Result<(), GearError> {
        let m = TractionMotor::crh380a()?;
        let c = SpeedController::new(5e3, 2e3, 0.1)?;
        // Large error: the torque is clipped and the integrator rate is pulled back.
        let out = c.evaluate(&m, 10.0, 0.0, 100.0);
        assert!(out.saturated);
        assert_eq!(out.torque, m.available_torque(100.0));
        let free = 2e3 * 10.0;
        assert!(out.integral_rate < free);
        // Integrate the integrator alone with a constant error: it settles where the
        // tracking term balances ki e, instead of growing without bound.
        let mut i = 0.0;
        for _ in 0..200_000 {
            i += 1e-4 * c.evaluate(&m, 10.0, i, 100.0).integral_rate;
        }
        let u_star = m.available_torque(100.0) + 0.1 * 2e3 * 10.0;
        assert!((5e3 * 10.0 + i - u_star).abs() < 1e-3 * u_star);
        // Inside the envelope it is a plain PI.
        let lin = c.evaluate(&m, 0.01, 3.0, 100.0);
        assert!(!lin.saturated);
        assert!((lin.torque - (50.0 + 3.0)).abs() < 1e-12);
        assert!((lin.integral_rate - 20.0).abs() < 1e-12);
        Ok(())
    }

    #[test]
    fn coupling_is_a_spring_damper() -> Result<(), GearError> {
        let c = Coupling::new(2e5, 10.0)?;
        assert_eq!(c.torque(1e-3, 0.0), 200.0);
        assert_eq!(c.torque(0.0, 2.0), 20.0);
        assert!((c.energy(1e-3) - 0.1).abs() < 1e-15);
        Ok(())
    }

    #[test]
    fn rejects_bad_parameters() {
        assert!(matches!(
            TractionMotor::new(1000.0, 4e5, 100.0, 2.0),
            Err(GearError::InvalidArgument {
                name: "max_speed",
                ..
            })
        ));
        assert!(TractionMotor::new(-1.0, 4e5, 900.0, 2.0).is_err());
        assert!(TractionMotor::new(1000.0, 4e5, 900.0, f64::NAN).is_err());
        assert!(SpeedController::new(1.0, -1.0, 0.1).is_err());
        assert!(SpeedController::new(1.0, 1.0, 0.0).is_err());
        assert!(matches!(
            Coupling::new(-5.0, 1.0),
            Err(GearError::InvalidArgument {
                name: "coupling stiffness",
                ..
            })
        ));
    }
}
