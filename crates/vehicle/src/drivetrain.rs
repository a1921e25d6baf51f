//! Standalone drive train of one motored axle: motor rotor – flexible coupling – pinion –
//! helical gear mesh – gear wheel on the wheelset – creep forces against the rail, with
//! the gearbox housing rotating about the axle on its suspension link, and the axle's
//! share of the car's mass and running resistance.
//!
//! States (11): rotor angle and speed, pinion angle and speed, wheelset (gear) angle and
//! speed, housing angle and speed, speed-controller integrator, train position and speed.
//! Angles of rotor and pinion in the motor's forward sense, wheelset and housing in the
//! wheelset's forward rolling sense (see [`railwear_gear::MeshParams::transmission_error`]).
//!
//! Creepage of each wheel: xi = (v - omega r) / v (Kalker's sign: the wheel's contact
//! point relative to the rail, over the rolling speed); the fast creep law returns the
//! force on the wheel, -G a b C11 xi in the linear limit, so a driven wheel (omega r > v)
//! pushes the train forward. Both wheels of the axle are taken as equal (straight track,
//! no lateral creepage or spin).

use crate::{non_negative, positive, VehicleError};
use railwear_contact::hertz::{STEEL_POISSON, STEEL_YOUNG};
use railwear_contact::{CreepTable, Elastic, HertzShape};
use railwear_gear::{
    mesh_force, Coupling, GearError, GearPair, MeshForce, MeshParams, SpeedController,
    TractionMotor,
};

/// Number of states of [`Drivetrain`].
pub const DRIVETRAIN_DIM: usize = 11;

/// State indices.
mod ix {
    pub const TH_M: usize = 0;
    pub const W_M: usize = 1;
    pub const TH_P: usize = 2;
    pub const W_P: usize = 3;
    pub const TH_G: usize = 4;
    pub const W_G: usize = 5;
    pub const TH_H: usize = 6;
    pub const W_H: usize = 7;
    pub const INT: usize = 8;
    pub const X: usize = 9;
    pub const V: usize = 10;
}

/// How the motor torque is set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MotorDrive {
    /// PI control of the train speed to this set speed (m/s), inside the envelope.
    SetSpeed(f64),
    /// A constant torque command (N m), clipped to the envelope.
    Torque(f64),
}

/// Parameters of the drive train. All SI.
#[derive(Debug, Clone, PartialEq)]
pub struct DrivetrainParams {
    /// Gear pair.
    pub gear: GearPair,
    /// Half the backlash along the line of action (m).
    pub backlash_half_gap: f64,
    /// Mesh damping ratio.
    pub mesh_damping_ratio: f64,
    /// Tooth friction coefficient.
    pub tooth_friction: f64,
    /// Traction motor (envelope and rotor inertia).
    pub motor: TractionMotor,
    /// Speed controller.
    pub controller: SpeedController,
    /// Flexible coupling rotor – pinion.
    pub coupling: Coupling,
    /// Pinion polar inertia with the coupling's pinion half (kg m²).
    pub pinion_inertia: f64,
    /// Wheelset polar inertia about the axle with the gear wheel (kg m²).
    pub wheelset_inertia: f64,
    /// Gearbox housing inertia about the axle (kg m²).
    pub housing_inertia: f64,
    /// Torsional stiffness of the housing's suspension link about the axle (N m/rad).
    pub housing_stiffness: f64,
    /// Torsional damping of the link (N m s/rad).
    pub housing_damping: f64,
    /// Rolling radius (m).
    pub wheel_radius: f64,
    /// Static normal load per wheel (N).
    pub wheel_load: f64,
    /// Wheel–rail friction coefficient.
    pub rail_friction: f64,
    /// Relative curvatures (A along the rail, B across) of the wheel–rail contact (1/m).
    pub contact_curvatures: (f64, f64),
    /// Translational mass carried by the axle (kg): its share of the car.
    pub axle_mass: f64,
    /// Running resistance on the axle R(v) = r0 + r1 v + r2 v² (N, v in m/s).
    pub resistance: [f64; 3],
    /// Motor torque command.
    pub drive: MotorDrive,
    /// With `false` the wheels do not touch the rail (a free drive train, for checks).
    pub rail_contact: bool,
}

/// Speed of the preset, 300 km/h.
const V300: f64 = 300.0 / 3.6;

impl DrivetrainParams {
    /// Preset: one motored axle of a CRH380A-type motor car at 300 km/h, its numbers read
    /// off the motor car's file ([`crate::preset::MOTOR`], where each has its source): the
    /// gear pair and mesh, motor, speed controller and coupling of its first drive; the
    /// inertias of that drive's pinion, wheelset (with its gear wheel) and gearbox
    /// housing; the housing link's torsional stiffness, `gearbox_link_k` times
    /// `gearbox_link_arm` squared; the wheel radius; the car's running resistance shared
    /// by its motored axles. Not taken from the file:
    ///
    /// * the link's damping, 2e3 N m s/rad (assumption): the file's `gearbox_link_c` at
    ///   the arm gives 2016 N m s/rad; 2e3 is kept so that the preset's results stay.
    /// * the mass per axle and the static wheel load from the file's carbody, 2 frames and
    ///   the wheelsets without their gearbox (`wheelset_mass`), as the preset had them;
    ///   the motor car's motors and gearboxes are not in them.
    /// * wheel–rail (not car data): mu 0.3 (assumption, dry rail); curvatures of the wheel
    ///   on the 60E1 crown radius 300 mm (EN 13674-1), the S1002 tread taken flat across.
    /// * set speed 300 km/h.
    pub fn crh380a() -> Result<Self, GearError> {
        let car = crate::preset::motor_crh380a_built();
        let param = |name: &str| match car.parameters.iter().find(|p| p.name == name) {
            Some(p) => p.value,
            // The motor car file is tested to build with these (tests/car_files.rs).
            None => unreachable!("motor.toml has the parameter `{name}`"),
        };
        let spec = &car.spec;
        let Some(tr) = &spec.traction else {
            unreachable!("motor.toml has traction")
        };
        let r0 = spec.wheel_radius;
        let Some(d) = tr.drives.first() else {
            unreachable!("motor.toml has drives")
        };
        let inertia = |body: usize| spec.bodies[body].inertia[1];
        let axles = tr.drives.len() as f64;
        let car_mass =
            param("carbody_mass") + 2.0 * param("frame_mass") + axles * param("wheelset_mass");
        let arm = param("gearbox_link_arm");
        Ok(Self {
            gear: tr.gear.clone(),
            backlash_half_gap: d.mesh.gap(),
            mesh_damping_ratio: tr.mesh_damping_ratio,
            tooth_friction: d.mesh.mu(),
            motor: d.motor,
            controller: tr.controller,
            coupling: d.coupling,
            pinion_inertia: inertia(d.pinion),
            wheelset_inertia: inertia(d.wheelset),
            housing_inertia: inertia(d.gearbox),
            housing_stiffness: param("gearbox_link_k") * arm * arm,
            housing_damping: 2e3,
            wheel_radius: r0,
            wheel_load: car_mass * crate::car::GRAVITY / (2.0 * axles),
            rail_friction: 0.3,
            contact_curvatures: (0.5 / r0, 0.5 / 0.3),
            axle_mass: car_mass / axles,
            resistance: tr.resistance.map(|r| r / axles),
            drive: MotorDrive::SetSpeed(V300),
            rail_contact: true,
        })
    }
}

/// Everything the drive train computes at one state (recorded on output samples).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrivetrainForces {
    /// Motor air-gap torque (N m).
    pub motor_torque: f64,
    /// Coupling torque on the pinion (N m).
    pub coupling_torque: f64,
    /// Gear mesh element output.
    pub mesh: MeshForce,
    /// Dynamic transmission error (m).
    pub dte: f64,
    /// Mesh phase (periods).
    pub phase: f64,
    /// Longitudinal creepage of each wheel.
    pub creepage: f64,
    /// Longitudinal creep force on each wheel, forward positive (N).
    pub creep_force: f64,
    /// Running resistance of the axle (N).
    pub resistance: f64,
    /// Controller integrator rate.
    pub integral_rate: f64,
}

/// The drive train as an ODE system.
#[derive(Debug, Clone)]
pub struct Drivetrain {
    p: DrivetrainParams,
    mesh: MeshParams,
    table: &'static CreepTable,
    a: f64,
    b: f64,
    shear_modulus: f64,
    poisson: f64,
}

/// Gear errors at construction are parameter errors of the drive train.
fn from_gear(e: GearError) -> VehicleError {
    match e {
        GearError::InvalidArgument {
            name,
            value,
            reason,
        } => VehicleError::InvalidArgument {
            name,
            value,
            reason,
        },
        other => VehicleError::Model {
            t: 0.0,
            message: other.to_string(),
        },
    }
}

impl Drivetrain {
    /// Validates `params` and precomputes the mesh element and the Hertz ellipse.
    pub fn new(params: DrivetrainParams) -> Result<Self, VehicleError> {
        positive("pinion_inertia", params.pinion_inertia)?;
        positive("wheelset_inertia", params.wheelset_inertia)?;
        positive("housing_inertia", params.housing_inertia)?;
        non_negative("housing_stiffness", params.housing_stiffness)?;
        non_negative("housing_damping", params.housing_damping)?;
        positive("wheel_radius", params.wheel_radius)?;
        positive("wheel_load", params.wheel_load)?;
        positive("rail_friction", params.rail_friction)?;
        positive("axle_mass", params.axle_mass)?;
        for (name, v) in [
            ("resistance[0]", params.resistance[0]),
            ("resistance[1]", params.resistance[1]),
            ("resistance[2]", params.resistance[2]),
        ] {
            non_negative(name, v)?;
        }
        match params.drive {
            MotorDrive::SetSpeed(v) => {
                positive("set_speed", v)?;
            }
            MotorDrive::Torque(t) => {
                crate::finite("torque", t)?;
            }
        }
        let me = MeshParams::equivalent_mass(
            &params.gear,
            params.pinion_inertia,
            params.wheelset_inertia,
        )
        .map_err(from_gear)?;
        let mesh = MeshParams::new(
            &params.gear,
            params.backlash_half_gap,
            params.mesh_damping_ratio,
            me,
            params.tooth_friction,
        )
        .map_err(from_gear)?;
        // Wheel and rail steel: the contact crate's constants (E 210 GPa, nu 0.28).
        let elastic = Elastic::default();
        let (ca, cb) = params.contact_curvatures;
        let shape = HertzShape::new(ca, cb, &elastic).map_err(|e| VehicleError::Model {
            t: 0.0,
            message: format!("contact_curvatures: {e}"),
        })?;
        let n13 = params.wheel_load.cbrt();
        Ok(Self {
            mesh,
            table: CreepTable::global(),
            a: shape.a_coef * n13,
            b: shape.b_coef * n13,
            shear_modulus: STEEL_YOUNG / (2.0 * (1.0 + STEEL_POISSON)),
            poisson: STEEL_POISSON,
            p: params,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &DrivetrainParams {
        &self.p
    }
    /// The mesh element.
    pub fn mesh(&self) -> &MeshParams {
        &self.mesh
    }
    /// Contact ellipse semi-axes (a, b) at the static wheel load (m).
    pub fn contact_ellipse(&self) -> (f64, f64) {
        (self.a, self.b)
    }

    /// Gear ratio z2 / z1.
    pub fn ratio(&self) -> f64 {
        self.p.gear.ratio()
    }

    /// Running resistance of the axle at speed `v` (N), opposing the motion.
    pub fn resistance(&self, v: f64) -> f64 {
        let [r0, r1, r2] = self.p.resistance;
        (r0 + r1 * v.abs() + r2 * v * v) * v.signum()
    }

    /// A steady initial state at train speed `v` (m/s): every speed synchronous, the
    /// motor torque (and controller integrator) balancing the resistance, the coupling
    /// twisted and the mesh deflected statically for that torque.
    pub fn steady_state(&self, v: f64) -> Result<[f64; DRIVETRAIN_DIM], VehicleError> {
        positive("v", v)?;
        let r = self.p.wheel_radius;
        let i = self.ratio();
        let w_g = v / r;
        let w_p = w_g * i;
        let torque = match self.p.drive {
            MotorDrive::SetSpeed(_) => self.resistance(v) * r / i,
            MotorDrive::Torque(t) => self.p.motor.limit(t, w_p),
        };
        let (rb1, _) = self.mesh.base_radii();
        let force = torque / rb1;
        let overlap = force / self.mesh.mean_stiffness();
        let dte = if force >= 0.0 {
            self.mesh.gap() + overlap
        } else {
            -self.mesh.gap() + overlap
        };
        let th_h = if self.p.housing_stiffness > 0.0 {
            -force * (rb1 + self.mesh.base_radii().1) / self.p.housing_stiffness
        } else {
            0.0
        };
        // Pinion angle giving the DTE with the gear and housing angles fixed.
        let th_p = (dte - self.mesh.transmission_error(0.0, 0.0, th_h)) / rb1;
        let mut x = [0.0; DRIVETRAIN_DIM];
        x[ix::TH_P] = th_p;
        x[ix::TH_M] = th_p + torque / self.p.coupling.stiffness();
        x[ix::W_M] = w_p;
        x[ix::W_P] = w_p;
        x[ix::W_G] = w_g;
        x[ix::TH_H] = th_h;
        x[ix::INT] = torque;
        x[ix::V] = v;
        Ok(x)
    }

    /// All forces at time `t` and state `x` (length [`DRIVETRAIN_DIM`]).
    pub fn forces(&self, t: f64, x: &[f64]) -> Result<DrivetrainForces, VehicleError> {
        let p = &self.p;
        let (w_m, w_p) = (x[ix::W_M], x[ix::W_P]);
        let v = x[ix::V];
        let (motor_torque, integral_rate) = match p.drive {
            MotorDrive::SetSpeed(set) => {
                let out = p.controller.evaluate(&p.motor, set - v, x[ix::INT], w_m);
                (out.torque, out.integral_rate)
            }
            MotorDrive::Torque(tq) => (p.motor.limit(tq, w_m), 0.0),
        };
        let coupling_torque = p.coupling.torque(x[ix::TH_M] - x[ix::TH_P], w_m - w_p);
        let dte = self
            .mesh
            .transmission_error(x[ix::TH_P], x[ix::TH_G], x[ix::TH_H]);
        let dte_rate = self.mesh.transmission_error(w_p, x[ix::W_G], x[ix::W_H]);
        let phase = self.mesh.phase(x[ix::TH_G], x[ix::TH_H]);
        let mesh = mesh_force(dte, dte_rate, phase, &self.mesh);
        let (creepage, creep_force) = if p.rail_contact {
            if v <= 0.0 {
                return Err(VehicleError::Model {
                    t,
                    message: format!("train speed {v} m/s is not positive: creepage undefined"),
                });
            }
            let xi = (v - x[ix::W_G] * p.wheel_radius) / v;
            let f = self
                .table
                .creep_forces(
                    self.a,
                    self.b,
                    p.wheel_load,
                    [xi, 0.0, 0.0],
                    p.rail_friction,
                    self.shear_modulus,
                    self.poisson,
                )
                .map_err(|e| VehicleError::Model {
                    t,
                    message: format!("creep force: {e}"),
                })?;
            (xi, f.fx)
        } else {
            (0.0, 0.0)
        };
        Ok(DrivetrainForces {
            motor_torque,
            coupling_torque,
            mesh,
            dte,
            phase,
            creepage,
            creep_force,
            resistance: self.resistance(v),
            integral_rate,
        })
    }

    /// Mechanical energy (J): kinetic energy of the rotating parts and of the axle's
    /// mass, and the elastic energy of coupling, mesh and housing link.
    pub fn energy(&self, x: &[f64]) -> f64 {
        let p = &self.p;
        let sq = |w: f64| w * w;
        let kinetic = 0.5
            * (p.motor.rotor_inertia() * sq(x[ix::W_M])
                + p.pinion_inertia * sq(x[ix::W_P])
                + p.wheelset_inertia * sq(x[ix::W_G])
                + p.housing_inertia * sq(x[ix::W_H])
                + p.axle_mass * sq(x[ix::V]));
        let dte = self
            .mesh
            .transmission_error(x[ix::TH_P], x[ix::TH_G], x[ix::TH_H]);
        let mesh = mesh_force(
            dte,
            0.0,
            self.mesh.phase(x[ix::TH_G], x[ix::TH_H]),
            &self.mesh,
        );
        kinetic
            + p.coupling.energy(x[ix::TH_M] - x[ix::TH_P])
            + mesh.energy
            + 0.5 * p.housing_stiffness * sq(x[ix::TH_H])
    }
}

impl crate::System for Drivetrain {
    fn dim(&self) -> usize {
        DRIVETRAIN_DIM
    }

    fn rhs(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<(), VehicleError> {
        let f = self.forces(t, x)?;
        let p = &self.p;
        let r = p.wheel_radius;
        dxdt[ix::TH_M] = x[ix::W_M];
        dxdt[ix::W_M] = (f.motor_torque - f.coupling_torque) / p.motor.rotor_inertia();
        dxdt[ix::TH_P] = x[ix::W_P];
        dxdt[ix::W_P] = (f.coupling_torque + f.mesh.torque_pinion) / p.pinion_inertia;
        dxdt[ix::TH_G] = x[ix::W_G];
        // A forward creep force at the contact, r below the axle, brakes the rolling.
        dxdt[ix::W_G] = (f.mesh.torque_gear - 2.0 * f.creep_force * r) / p.wheelset_inertia;
        dxdt[ix::TH_H] = x[ix::W_H];
        dxdt[ix::W_H] = (f.mesh.torque_housing
            - p.housing_stiffness * x[ix::TH_H]
            - p.housing_damping * x[ix::W_H])
            / p.housing_inertia;
        dxdt[ix::INT] = f.integral_rate;
        dxdt[ix::X] = x[ix::V];
        dxdt[ix::V] = (2.0 * f.creep_force - f.resistance) / p.axle_mass;
        Ok(())
    }
}

/// Recorded time series of a drive-train run, one entry per output sample.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DrivetrainHistory {
    /// Time (s).
    pub time: Vec<f64>,
    /// Train speed (m/s).
    pub speed: Vec<f64>,
    /// Rotor speed (rad/s).
    pub omega_motor: Vec<f64>,
    /// Pinion speed (rad/s).
    pub omega_pinion: Vec<f64>,
    /// Wheelset speed (rad/s).
    pub omega_wheel: Vec<f64>,
    /// Housing rotation (rad).
    pub housing_angle: Vec<f64>,
    /// Motor torque (N m).
    pub motor_torque: Vec<f64>,
    /// Coupling torque (N m).
    pub coupling_torque: Vec<f64>,
    /// Mesh force along the line of action (N).
    pub mesh_force: Vec<f64>,
    /// Tooth friction force (N).
    pub friction_force: Vec<f64>,
    /// Mesh stiffness (N/m).
    pub mesh_stiffness: Vec<f64>,
    /// Dynamic transmission error (m).
    pub dte: Vec<f64>,
    /// Contact state (1 drive flank, 0 separated, -1 back flank).
    pub contact_state: Vec<f64>,
    /// ISO 6336-2 nominal contact stress (Pa).
    pub stress_nominal: Vec<f64>,
    /// Hertzian contact stress at the pitch point (Pa).
    pub stress_hertz: Vec<f64>,
    /// Longitudinal creepage of each wheel.
    pub creepage: Vec<f64>,
    /// Longitudinal creep force per wheel (N).
    pub creep_force: Vec<f64>,
    /// Mechanical energy (J), see [`Drivetrain::energy`].
    pub energy: Vec<f64>,
}

impl DrivetrainHistory {
    fn with_capacity(n: usize) -> Self {
        let v = || Vec::with_capacity(n);
        Self {
            time: v(),
            speed: v(),
            omega_motor: v(),
            omega_pinion: v(),
            omega_wheel: v(),
            housing_angle: v(),
            motor_torque: v(),
            coupling_torque: v(),
            mesh_force: v(),
            friction_force: v(),
            mesh_stiffness: v(),
            dte: v(),
            contact_state: v(),
            stress_nominal: v(),
            stress_hertz: v(),
            creepage: v(),
            creep_force: v(),
            energy: v(),
        }
    }

    fn push(&mut self, sys: &Drivetrain, t: f64, x: &[f64]) -> Result<(), VehicleError> {
        let f = sys.forces(t, x)?;
        self.time.push(t);
        self.speed.push(x[ix::V]);
        self.omega_motor.push(x[ix::W_M]);
        self.omega_pinion.push(x[ix::W_P]);
        self.omega_wheel.push(x[ix::W_G]);
        self.housing_angle.push(x[ix::TH_H]);
        self.motor_torque.push(f.motor_torque);
        self.coupling_torque.push(f.coupling_torque);
        self.mesh_force.push(f.mesh.normal);
        self.friction_force.push(f.mesh.friction);
        self.mesh_stiffness.push(f.mesh.stiffness);
        self.dte.push(f.dte);
        self.contact_state.push(f.mesh.flank.code());
        self.stress_nominal.push(f.mesh.stress_nominal);
        self.stress_hertz.push(f.mesh.stress_hertz);
        self.creepage.push(f.creepage);
        self.creep_force.push(f.creep_force);
        self.energy.push(sys.energy(x));
        Ok(())
    }
}

/// Integrates the drive train from `x0` with fixed-step RK4 of `dt` (s) for `duration`
/// (s), recording every `output_every` steps (and the initial state). The state at the
/// end is written back into `x0`.
pub fn simulate_drivetrain(
    sys: &mut Drivetrain,
    x0: &mut [f64; DRIVETRAIN_DIM],
    duration: f64,
    dt: f64,
    output_every: usize,
) -> Result<DrivetrainHistory, VehicleError> {
    let n_steps = crate::fixed_steps(duration, dt, output_every)?;
    let mut rk = crate::Rk4::new(DRIVETRAIN_DIM)?;
    let mut hist = DrivetrainHistory::with_capacity(n_steps / output_every + 1);
    hist.push(sys, 0.0, x0)?;
    for i in 0..n_steps {
        let t = i as f64 * dt;
        rk.step(sys, t, x0, dt)?;
        if (i + 1) % output_every == 0 {
            hist.push(sys, (i + 1) as f64 * dt, x0)?;
        }
    }
    Ok(hist)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn free_conservative(gear: GearPair) -> Result<Drivetrain, VehicleError> {
        let mut p = DrivetrainParams::crh380a().map_err(from_gear)?;
        p.gear = gear;
        p.mesh_damping_ratio = 0.0;
        p.tooth_friction = 0.0;
        p.coupling = Coupling::new(1.0e6, 0.0).map_err(from_gear)?;
        p.housing_damping = 0.0;
        p.backlash_half_gap = 0.0;
        p.drive = MotorDrive::Torque(0.0);
        p.rail_contact = false;
        p.resistance = [0.0; 3];
        Drivetrain::new(p)
    }

    /// Largest energy error and the swing of the elastic energy over 1 s at 300 km/h.
    fn energy_drift(mut sys: Drivetrain, dt: f64) -> Result<(f64, f64, f64), VehicleError> {
        let mut x = sys.steady_state(V300)?;
        x[ix::V] = 0.0; // decoupled without the rail: keep its energy out of the total
        x[ix::TH_M] += 2e-2; // twisted coupling: about 200 J of vibration
        x[ix::W_H] = 0.5;
        let e0 = sys.energy(&x);
        let elastic = |sys: &Drivetrain, x: &[f64]| {
            let p = sys.params();
            let m = sys.mesh();
            let dte = m.transmission_error(x[ix::TH_P], x[ix::TH_G], x[ix::TH_H]);
            let ph = m.phase(x[ix::TH_G], x[ix::TH_H]);
            p.coupling.energy(x[ix::TH_M] - x[ix::TH_P])
                + mesh_force(dte, 0.0, ph, m).energy
                + 0.5 * p.housing_stiffness * x[ix::TH_H] * x[ix::TH_H]
        };
        let mut rk = crate::Rk4::new(DRIVETRAIN_DIM)?;
        let (mut drift, mut lo, mut hi) = (0.0f64, f64::MAX, f64::MIN);
        for i in 0..(1.0 / dt).round() as usize {
            rk.step(&mut sys, i as f64 * dt, &mut x, dt)?;
            drift = drift.max((sys.energy(&x) - e0).abs());
            let el = elastic(&sys, &x);
            lo = lo.min(el);
            hi = hi.max(el);
        }
        Ok((drift, hi - lo, e0))
    }

    #[test]
    fn conserves_energy_without_damping_friction_and_rail() -> Result<(), VehicleError> {
        // The preset gear: its stiffness has kinks where contact lines enter and leave
        // the field of action, and the stiffness-variation torque jumps there; a fixed
        // step integrator makes an O(dt^1/2) energy error at those breakpoints.
        let sys = free_conservative(GearPair::traction_300kmh().map_err(from_gear)?)?;
        let (drift, swing, e0) = energy_drift(sys, 5e-6)?;
        assert!(drift / e0 < 1e-6, "relative drift {}", drift / e0);
        assert!(drift < 0.02 * swing, "drift {drift} J vs swing {swing} J");
        Ok(())
    }

    #[test]
    fn conserves_energy_to_integrator_accuracy_with_smooth_stiffness() -> Result<(), VehicleError> {
        // Face width for an overlap ratio of exactly 1: the mesh stiffness is constant,
        // the model smooth, and RK4 conserves the energy to its truncation error.
        let mut spec = *GearPair::traction_300kmh().map_err(from_gear)?.spec();
        spec.b = std::f64::consts::PI * spec.mn / spec.beta.sin();
        let sys = free_conservative(GearPair::new(spec).map_err(from_gear)?)?;
        let (drift, swing, e0) = energy_drift(sys, 5e-6)?;
        assert!(drift / e0 < 1e-9, "relative drift {}", drift / e0);
        assert!(drift < 1e-5 * swing, "drift {drift} J vs swing {swing} J");
        Ok(())
    }

    #[test]
    fn rejects_bad_parameters() -> Result<(), VehicleError> {
        let mut p = DrivetrainParams::crh380a().map_err(from_gear)?;
        p.wheel_load = -1.0;
        assert!(matches!(
            Drivetrain::new(p),
            Err(VehicleError::InvalidArgument {
                name: "wheel_load",
                ..
            })
        ));
        let mut p = DrivetrainParams::crh380a().map_err(from_gear)?;
        p.backlash_half_gap = f64::NAN;
        assert!(matches!(
            Drivetrain::new(p),
            Err(VehicleError::InvalidArgument {
                name: "backlash_half_gap",
                ..
            })
        ));
        Ok(())
    }
}
