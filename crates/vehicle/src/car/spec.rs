//! A car's data: its bodies, force elements, track support and traction, as a car file
//! builds them ([`crate::car_file`]).

/// Gravitational acceleration (m/s²), standard gravity.
pub const GRAVITY: f64 = 9.81;

/// What a body is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BodyKind {
    /// Carbody, bogie frame, motor housing: 6 DOF.
    Rigid,
    /// Wheelset: 6 DOF, its pitch the spin relative to the nominal rolling.
    Wheelset,
    /// Axle box on wheelset `wheelset` (body index) at lateral position `lateral` (m):
    /// 1 DOF, the rotation about the axle.
    AxleBox {
        /// Body index of the wheelset.
        wheelset: usize,
        /// Lateral position on the axle (m, positive to the left).
        lateral: f64,
    },
    /// A rotor or pinion: 1 DOF, its rotation relative to the nominal turning at the
    /// running speed (`ratio` V / r0 in its own forward sense). No force element attaches
    /// to it: the drive ([`DriveSpec`]) connects it.
    Spin {
        /// Nominal speed over the wheelset's V / r0 (the gear ratio).
        ratio: f64,
    },
}

/// One motored axle: traction motor, flexible coupling, pinion, gear mesh, gear wheel on
/// the wheelset, gearbox housing.
#[derive(Debug, Clone, PartialEq)]
pub struct DriveSpec {
    /// Body indices: the wheelset, the rotor and pinion ([`BodyKind::Spin`]), the gearbox
    /// housing (an [`BodyKind::AxleBox`] of the wheelset) and the motor housing (rigid).
    pub wheelset: usize,
    /// Rotor.
    pub rotor: usize,
    /// Pinion.
    pub pinion: usize,
    /// Gearbox housing.
    pub gearbox: usize,
    /// Motor housing (stator), which takes the motor's reaction torque.
    pub motor_housing: usize,
    /// The gear mesh element.
    pub mesh: railwear_gear::MeshParams,
    /// Rotor–pinion coupling.
    pub coupling: railwear_gear::Coupling,
    /// The traction motor.
    pub motor: railwear_gear::TractionMotor,
}

/// Traction of a motor car: one speed controller for its motors, holding the carbody at
/// the running speed against the car's running resistance.
#[derive(Debug, Clone, PartialEq)]
pub struct Traction {
    /// The drives.
    pub drives: Vec<DriveSpec>,
    /// Speed controller (error in m/s of carbody speed).
    pub controller: railwear_gear::SpeedController,
    /// Running resistance on the carbody R(v) = r0 + r1 v + r2 v² (N).
    pub resistance: [f64; 3],
    /// The drives' gear pair, as the car file gives it (each drive's mesh is built from
    /// it; the standalone drive train takes it: [`crate::drivetrain::DrivetrainParams`]).
    pub gear: railwear_gear::GearPair,
    /// The drives' mesh damping ratio (each mesh holds the coefficient it gives).
    pub mesh_damping_ratio: f64,
}

/// One body of the car.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// Name, for messages and outputs.
    pub name: String,
    /// Kind.
    pub kind: BodyKind,
    /// Mass (kg); an axle box's mass is carried by its wheelset (0 here).
    pub mass: f64,
    /// Principal moments of inertia about x, y, z (kg m²).
    pub inertia: [f64; 3],
    /// Longitudinal position of the centre of mass from the car centre (m, forward +).
    pub longitudinal: f64,
    /// Height of the centre of mass above the rail tops (m).
    pub height: f64,
}

/// A point on a body: offset from its centre of mass (an axle box: from the box centre on
/// the axle), in the body's axes (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    /// Body index, or [`GROUND`] for the track frame.
    pub body: usize,
    /// Offset (m).
    pub offset: [f64; 3],
}

/// Body index meaning the track frame itself (a point fixed in the running frame).
pub const GROUND: usize = usize::MAX;

/// Force–velocity law of a hydraulic damper: c1 up to the knee speed, c2 beyond (the
/// usual blow-off characteristic), odd.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DamperCurve {
    /// Damping below the knee (N s/m).
    pub c1: f64,
    /// Knee (blow-off) speed (m/s).
    pub knee: f64,
    /// Damping above the knee (N s/m).
    pub c2: f64,
}

impl DamperCurve {
    /// Damper force at velocity `v`.
    pub fn force(&self, v: f64) -> f64 {
        let a = v.abs();
        let f = if a <= self.knee {
            self.c1 * a
        } else {
            self.c1 * self.knee + self.c2 * (a - self.knee)
        };
        f.copysign(v)
    }

    /// Velocity at which the damper gives force `f` (the inverse of [`Self::force`]).
    pub fn velocity(&self, f: f64) -> f64 {
        let a = f.abs();
        let f_knee = self.c1 * self.knee;
        let v = if a <= f_knee {
            a / self.c1
        } else {
            self.knee + (a - f_knee) / self.c2
        };
        v.copysign(f)
    }
}

/// Piecewise-linear force–deflection characteristic of a bump stop beyond its clearance:
/// points (deflection from the rest position, force), deflections increasing, the first
/// force 0 at the clearance; extrapolated with the last slope.
#[derive(Debug, Clone, PartialEq)]
pub struct StopCurve {
    /// Deflections (m).
    pub deflection: Vec<f64>,
    /// Forces (N).
    pub force: Vec<f64>,
}

impl StopCurve {
    pub(super) fn at(&self, u: f64) -> f64 {
        let a = u.abs();
        let d = &self.deflection;
        let f = &self.force;
        if a <= d[0] {
            return 0.0;
        }
        let n = d.len();
        let mut i = 0;
        while i + 2 < n && a > d[i + 1] {
            i += 1;
        }
        let slope = (f[i + 1] - f[i]) / (d[i + 1] - d[i]);
        (f[i] + slope * (a - d[i])).copysign(u)
    }
}

/// Force elements.
#[derive(Debug, Clone, PartialEq)]
pub enum Element {
    /// Linear spring–damper in the three axes between two points, with the static force
    /// `preload` on point `a` (the point `b` gets the opposite), and torsional springs
    /// on the relative rotations. The force on `a` is k (r_b - r_a) + c (v_b - v_a) + preload.
    Bushing {
        /// Name.
        name: String,
        /// First point.
        a: Point,
        /// Second point.
        b: Point,
        /// Stiffness per axis (N/m).
        k: [f64; 3],
        /// Damping per axis (N s/m).
        c: [f64; 3],
        /// Static force on `a` (N).
        preload: [f64; 3],
        /// Torsional stiffness on the relative rotations (N m/rad).
        k_rot: [f64; 3],
    },
    /// A damper along one axis with a spring in series (its rubber mounts): one extra state,
    /// the damper's own stroke.
    SeriesDamper {
        /// Name.
        name: String,
        /// First point.
        a: Point,
        /// Second point.
        b: Point,
        /// Axis (0 x, 1 y, 2 z).
        axis: usize,
        /// Damper law.
        curve: DamperCurve,
        /// Series stiffness (N/m).
        k_series: f64,
    },
    /// A stop along one axis acting beyond its clearance.
    BumpStop {
        /// Name.
        name: String,
        /// First point.
        a: Point,
        /// Second point.
        b: Point,
        /// Axis.
        axis: usize,
        /// Characteristic.
        curve: StopCurve,
    },
}

/// A car: bodies, elements and wheelsets.
#[derive(Debug, Clone, PartialEq)]
pub struct CarSpec {
    /// Name of the car type.
    pub name: String,
    /// Bodies.
    pub bodies: Vec<Body>,
    /// Force elements.
    pub elements: Vec<Element>,
    /// Longitudinal coupler to the running frame on the carbody (stiffness N/m, damping
    /// N s/m): the unpowered car is pulled at the set speed through it.
    pub coupler: Option<(f64, f64)>,
    /// Nominal rolling radius (m).
    pub wheel_radius: f64,
    /// Vertical flexibility of the track under each wheel.
    pub track: TrackFlexibility,
    /// Traction (motor car), or none (unpowered car).
    pub traction: Option<Traction>,
}

/// The track's vertical flexibility under each wheel: a rail mass running with the
/// wheel on a spring and damper to the ground (the point receptance of a rail on its
/// pads and support, in its simplest form). With a rigid track the wheelset's bounce on
/// the Hertz stiffness (about 200 Hz) would be undamped and the short-wave
/// irregularities' wheel loads far too large. The lateral track is rigid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackFlexibility {
    /// Participating rail (and fastening) mass per wheel (kg).
    pub mass: f64,
    /// Support stiffness per wheel (N/m).
    pub stiffness: f64,
    /// Support damping per wheel (N s/m).
    pub damping: f64,
}

impl CarSpec {
    /// Static load of each wheel (N): the car's weight over its wheels.
    pub fn static_wheel_load(&self) -> f64 {
        let mass: f64 = self.bodies.iter().map(|b| b.mass).sum();
        let wheels = self
            .bodies
            .iter()
            .filter(|b| b.kind == BodyKind::Wheelset)
            .count()
            * 2;
        mass * GRAVITY / wheels as f64
    }

    /// Degrees of freedom: 6 per rigid body and wheelset, 1 per axle box.
    pub fn dof(&self) -> usize {
        self.bodies
            .iter()
            .map(|b| match b.kind {
                BodyKind::AxleBox { .. } | BodyKind::Spin { .. } => 1,
                _ => 6,
            })
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn damper_curve_and_its_inverse() {
        let c = DamperCurve {
            c1: 2.4525e6,
            knee: 0.004,
            c2: 49.95e3,
        };
        for v in [-0.3, -0.01, -0.004, -1e-4, 0.0, 2e-3, 0.004, 0.05, 1.0] {
            let f = c.force(v);
            assert!((c.velocity(f) - v).abs() < 1e-12, "{v}");
            assert!(f * v >= 0.0);
        }
        // Continuous at the knee, slopes c1 then c2.
        assert!((c.force(0.004) - 9810.0).abs() < 1e-6);
        assert!((c.force(0.014) - c.force(0.004) - 499.5).abs() < 1e-6);
    }

    #[test]
    fn bump_stop_acts_beyond_its_clearance_only() {
        let s = StopCurve {
            deflection: vec![0.020, 0.026, 0.032],
            force: vec![0.0, 2e3, 5e3],
        };
        assert_eq!(s.at(0.019), 0.0);
        assert_eq!(s.at(-0.015), 0.0);
        assert!((s.at(0.023) - 1e3).abs() < 1e-9);
        assert!((s.at(-0.029) + 3.5e3).abs() < 1e-9);
        // Beyond the table: the last slope.
        assert!((s.at(0.035) - 6.5e3).abs() < 1e-9);
    }

    #[test]
    fn preset_has_fifteen_bodies_and_fifty_dof() {
        let spec = crate::preset::unpowered_crh380a();
        assert_eq!(spec.bodies.len(), 15);
        assert_eq!(spec.dof(), 50);
        // The preloads carry the weight: air springs the carbody, primary springs the
        // carbody and frames.
        let mut air = 0.0;
        let mut primary = 0.0;
        for e in &spec.elements {
            if let Element::Bushing { name, preload, .. } = e {
                if name.starts_with("air spring") {
                    air -= preload[2];
                } else if name.starts_with("primary spring") {
                    primary -= preload[2];
                }
            }
        }
        let m = |name: &str| -> f64 {
            spec.bodies
                .iter()
                .filter(|b| b.name.starts_with(name))
                .map(|b| b.mass)
                .sum()
        };
        assert!((air - m("carbody") * GRAVITY).abs() < 1e-6);
        assert!((primary - (m("carbody") + m("bogie")) * GRAVITY).abs() < 1e-6);
    }
}
