//! Presets of the cars: a CRH380A-type unpowered (trailer) car.
//!
//! Masses, inertias, suspension characteristics and the main geometry come from the
//! shared reference data, "Vehicle (CRH380A-type)" (grade C: a public parameter file said
//! to come from a SIMPACK CRH2A/CRH380A model). Heights of the suspension elements, the
//! axle-box arm, the coupler and the axle-box inertia are not in it: they are marked as
//! assumptions where they are set.

use crate::car::{
    Body, BodyKind, CarSpec, DamperCurve, DriveSpec, Element, Point, StopCurve, TrackFlexibility,
    Traction, GRAVITY,
};

/// Carbody mass (kg), reference data.
const CARBODY_MASS: f64 = 43_862.5;
/// Carbody roll, pitch, yaw inertia (kg m²), reference data.
const CARBODY_INERTIA: [f64; 3] = [1.094e5, 1.654e6, 1.561e6];
/// Bogie frame mass (kg) and inertias (kg m²), reference data.
const FRAME_MASS: f64 = 2400.0;
const FRAME_INERTIA: [f64; 3] = [1944.0, 1314.0, 2400.0];
/// Wheelset mass (kg) and roll, pitch (spin), yaw inertias (kg m²), reference data.
const WHEELSET_MASS: f64 = 1850.0;
const WHEELSET_INERTIA: [f64; 3] = [967.0, 123.0, 967.0];
/// Axle-box inertia about the axle (kg m²). Assumption: a 100 kg box with its arm,
/// radius of gyration about 0.2 m; its mass is carried in the wheelset's.
const AXLE_BOX_INERTIA: f64 = 5.0;
/// Heights above the rail tops (m): carbody, frame and axle centres, reference data.
const H_CARBODY: f64 = 1.52;
const H_FRAME: f64 = 0.51;
const H_AXLE: f64 = 0.43;
/// Half bogie-centre distance and half wheelbase (m), reference data.
const HALF_BOGIE_DISTANCE: f64 = 8.75;
const HALF_WHEELBASE: f64 = 1.25;
/// Half lateral spacings (m) of primary springs, air springs, yaw dampers; reference data.
const Y_PRIMARY: f64 = 1.00;
const Y_SECONDARY: f64 = 1.23;
const Y_YAW_DAMPER: f64 = 1.35;
/// Primary stiffness per axle box (N/m): Kx, Ky at the arm node, Kz of the coil springs;
/// reference data.
const PRIMARY_KX: f64 = 14.68e6;
const PRIMARY_KY: f64 = 6.47e6;
const PRIMARY_KZ: f64 = 1.176e6;
/// Vertical stiffness of the arm node (N/m). Assumption: a stiff rubber node; with the
/// box free to turn about the axle it carries no static load.
const ARM_NODE_KZ: f64 = 20e6;
/// Axle-box arm length from the axle to its node, towards the bogie centre (m).
/// Assumption, typical of swing-arm boxes.
const ARM_LENGTH: f64 = 0.45;
/// Heights (m) of the primary spring seats, the air springs, the lateral and yaw dampers,
/// the bump stop and the traction rod. Assumptions from the usual layout of such bogies.
const H_PRIMARY_SEAT: f64 = 0.60;
const H_AIR_SPRING: f64 = 0.90;
const H_LATERAL_DAMPER: f64 = 0.70;
const H_YAW_DAMPER: f64 = 0.60;
const H_BUMP_STOP: f64 = 0.70;
const H_TRACTION_ROD: f64 = 0.50;

/// Builds the CRH380A-type unpowered car: 15 bodies, 50 degrees of freedom.
pub fn unpowered_crh380a() -> CarSpec {
    build(false)
}

/// Builds the CRH380A-type motor car: the unpowered car's 15 bodies plus, per axle, the
/// traction motor housing (6 DOF, hung on the frame), its rotor and the pinion (1 each,
/// spin) and the gearbox housing (1, rotation about the axle, linked to the frame): 31
/// bodies, 86 degrees of freedom. The transmission is the drive-train preset's
/// ([`crate::drivetrain::DrivetrainParams::crh380a`]).
pub fn motor_crh380a() -> CarSpec {
    build(true)
}

/// Traction motor housing mass (kg): CSR's TQ-600 (Railway Gazette), and inertias
/// (kg m²), assumption for a 0.6 m x 0.7 m cylinder of that mass.
const MOTOR_MASS: f64 = 635.0;
const MOTOR_INERTIA: [f64; 3] = [25.0, 15.0, 25.0];
/// Motor position: 0.6 m from the axle towards the bogie centre, at 0.45 m height
/// (assumption: a frame-hung motor beside its gearbox).
const MOTOR_OFFSET: f64 = 0.6;
const H_MOTOR: f64 = 0.45;
/// Motor mounts on the frame, combined (assumption: rubber mounts): 20 MN/m per axis,
/// 2e4 N s/m, 2 MN m/rad per rotation.
const MOTOR_MOUNT_K: f64 = 20e6;
const MOTOR_MOUNT_C: f64 = 2e4;
const MOTOR_MOUNT_K_ROT: f64 = 2e6;
/// Gearbox housing: lateral place on the axle and its link to the frame, 0.6 m from the
/// axle: 5e6 N/m and 5.6e3 N s/m give the drive-train preset's 1.8e6 N m/rad and
/// 2e3 N m s/rad about the axle (assumptions, see `DrivetrainParams::crh380a`).
const GEARBOX_LATERAL: f64 = 0.45;
/// Gearbox housing mass with the gear wheel (kg), carried on the axle. Assumption: about
/// 400 kg for a single-stage unit of this size (the drive-train preset's 30 kg m² about
/// the axle is 400 kg at 0.27 m); the link to the frame carries none of it statically.
const GEARBOX_MASS: f64 = 400.0;
const GEARBOX_LINK_ARM: f64 = 0.6;
const GEARBOX_LINK_K: f64 = 5e6;
const GEARBOX_LINK_C: f64 = 5.6e3;
/// Running resistance of the motor car at 300 km/h (N): the paper's 3.3 kN mean
/// longitudinal creep force on each of its 8 wheels.
const MOTOR_CAR_RESISTANCE_300: f64 = 8.0 * 3.3e3;

fn build(motor: bool) -> CarSpec {
    let mut bodies = vec![Body {
        name: "carbody".into(),
        kind: BodyKind::Rigid,
        mass: CARBODY_MASS,
        inertia: CARBODY_INERTIA,
        longitudinal: 0.0,
        height: H_CARBODY,
    }];
    let bogie_x = [HALF_BOGIE_DISTANCE, -HALF_BOGIE_DISTANCE];
    for (i, &x) in bogie_x.iter().enumerate() {
        bodies.push(Body {
            name: format!("bogie frame {}", i + 1),
            kind: BodyKind::Rigid,
            mass: FRAME_MASS,
            inertia: FRAME_INERTIA,
            longitudinal: x,
            height: H_FRAME,
        });
    }
    // Wheelsets front to rear: bodies 3..=6.
    let mut axle_x = Vec::new();
    for &xb in &bogie_x {
        for dx in [HALF_WHEELBASE, -HALF_WHEELBASE] {
            axle_x.push((xb, xb + dx));
        }
    }
    for (i, &(_, x)) in axle_x.iter().enumerate() {
        bodies.push(Body {
            name: format!("wheelset {}", i + 1),
            kind: BodyKind::Wheelset,
            mass: WHEELSET_MASS,
            inertia: WHEELSET_INERTIA,
            longitudinal: x,
            height: H_AXLE,
        });
    }
    // Axle boxes: bodies 7..=14, left then right per wheelset.
    for (w, &(_, xa)) in axle_x.iter().enumerate() {
        for (side, lat) in [("left", Y_PRIMARY), ("right", -Y_PRIMARY)] {
            bodies.push(Body {
                name: format!("axle box {} {side}", w + 1),
                kind: BodyKind::AxleBox {
                    wheelset: 3 + w,
                    lateral: lat,
                },
                mass: 0.0,
                inertia: [AXLE_BOX_INERTIA; 3],
                longitudinal: xa,
                height: H_AXLE,
            });
        }
    }

    let w_carbody = CARBODY_MASS * GRAVITY;
    let w_frame = FRAME_MASS * GRAVITY;
    // Two frame-hung motors per bogie add their weight to the frame's.
    let w_motor = if motor { MOTOR_MASS * GRAVITY } else { 0.0 };
    let mut elements = Vec::new();
    let pt = |body: usize, offset: [f64; 3]| Point { body, offset };
    for (i, &xb) in bogie_x.iter().enumerate() {
        let frame = 1 + i;
        let cb = |y: f64, h: f64| pt(0, [xb, y, h - H_CARBODY]);
        let fr = |y: f64, h: f64| pt(frame, [0.0, y, h - H_FRAME]);
        for (side, y) in [("left", Y_SECONDARY), ("right", -Y_SECONDARY)] {
            elements.push(Element::Bushing {
                name: format!("air spring {} {side}", i + 1),
                a: fr(y, H_AIR_SPRING),
                b: cb(y, H_AIR_SPRING),
                // Reference data: Kx, Ky, Kz per air spring and its vertical damping.
                k: [0.16e6, 0.16e6, 0.19e6],
                c: [0.0, 0.0, 40e3],
                // Static: a quarter of the carbody's weight on each.
                preload: [0.0, 0.0, -w_carbody / 4.0],
                k_rot: [0.0; 3],
            });
            elements.push(Element::SeriesDamper {
                name: format!("yaw damper {} {side}", i + 1),
                a: fr(
                    if y > 0.0 { Y_YAW_DAMPER } else { -Y_YAW_DAMPER },
                    H_YAW_DAMPER,
                ),
                b: cb(
                    if y > 0.0 { Y_YAW_DAMPER } else { -Y_YAW_DAMPER },
                    H_YAW_DAMPER,
                ),
                axis: 0,
                // Reference data: 2.4525e6 N s/m below 0.004 m/s, 49.95e3 above, series
                // stiffness 8.82e6 N/m.
                curve: DamperCurve {
                    c1: 2.4525e6,
                    knee: 0.004,
                    c2: 49.95e3,
                },
                k_series: 8.82e6,
            });
        }
        elements.push(Element::SeriesDamper {
            name: format!("secondary lateral damper {}", i + 1),
            a: fr(0.0, H_LATERAL_DAMPER),
            b: cb(0.0, H_LATERAL_DAMPER),
            axis: 1,
            // Reference data: 58.8e3 N s/m below 0.1 m/s, 24.6e3 above, series 17.15e6 N/m.
            curve: DamperCurve {
                c1: 58.8e3,
                knee: 0.1,
                c2: 24.6e3,
            },
            k_series: 17.15e6,
        });
        elements.push(Element::BumpStop {
            name: format!("lateral bump stop {}", i + 1),
            a: fr(0.0, H_BUMP_STOP),
            b: cb(0.0, H_BUMP_STOP),
            axis: 1,
            // Reference data: gap 20 mm; 0, 2, 5, 11, 25.5, 49 kN at 20 to 48 mm.
            curve: StopCurve {
                deflection: vec![0.020, 0.026, 0.032, 0.038, 0.044, 0.048],
                force: vec![0.0, 2e3, 5e3, 11e3, 25.5e3, 49e3],
            },
        });
        elements.push(Element::Bushing {
            name: format!("traction rod {}", i + 1),
            a: fr(0.0, H_TRACTION_ROD),
            b: cb(0.0, H_TRACTION_ROD),
            // Reference data: 7.882e6 N/m.
            k: [7.882e6, 0.0, 0.0],
            c: [0.0; 3],
            preload: [0.0; 3],
            k_rot: [0.0; 3],
        });
        elements.push(Element::Bushing {
            name: format!("anti-roll bar {}", i + 1),
            a: fr(0.0, H_AIR_SPRING),
            b: cb(0.0, H_AIR_SPRING),
            k: [0.0; 3],
            c: [0.0; 3],
            preload: [0.0; 3],
            // Reference data: 1e6 N m/rad.
            k_rot: [1e6, 0.0, 0.0],
        });
    }
    for (w, &(xb, xa)) in axle_x.iter().enumerate() {
        let frame = if xb > 0.0 { 1 } else { 2 };
        let rel = xa - xb;
        // The arm points from the axle towards the bogie centre.
        let arm_x = -ARM_LENGTH * rel.signum();
        for (s, y) in [(0usize, Y_PRIMARY), (1, -Y_PRIMARY)] {
            let bx = 7 + 2 * w + s;
            let side = if s == 0 { "left" } else { "right" };
            let fr = |x: f64, h: f64| pt(frame, [rel + x, y, h - H_FRAME]);
            let boxp = |x: f64, h: f64| pt(bx, [x, 0.0, h - H_AXLE]);
            elements.push(Element::Bushing {
                name: format!("primary spring {} {side}", w + 1),
                a: boxp(0.0, H_PRIMARY_SEAT),
                b: fr(0.0, H_PRIMARY_SEAT),
                k: [0.0, 0.0, PRIMARY_KZ],
                c: [0.0; 3],
                // Static: the frame's share and an eighth of the carbody's weight.
                preload: [0.0, 0.0, -(w_carbody / 8.0 + w_frame / 4.0 + w_motor / 2.0)],
                k_rot: [0.0; 3],
            });
            elements.push(Element::SeriesDamper {
                name: format!("primary vertical damper {} {side}", w + 1),
                a: boxp(0.0, H_PRIMARY_SEAT),
                b: fr(0.0, H_PRIMARY_SEAT),
                axis: 2,
                // Reference data: 19.6e3 N s/m below 0.1 m/s, 14.7e3 above, series 4.9e6.
                curve: DamperCurve {
                    c1: 19.6e3,
                    knee: 0.1,
                    c2: 14.7e3,
                },
                k_series: 4.9e6,
            });
            elements.push(Element::Bushing {
                name: format!("axle-box arm node {} {side}", w + 1),
                a: boxp(arm_x, H_AXLE),
                b: fr(arm_x, H_AXLE),
                k: [PRIMARY_KX, PRIMARY_KY, ARM_NODE_KZ],
                c: [0.0; 3],
                preload: [0.0; 3],
                k_rot: [0.0; 3],
            });
        }
    }
    let traction = if motor {
        Some(add_drives(&mut bodies, &mut elements, &axle_x))
    } else {
        None
    };
    CarSpec {
        name: if motor {
            "CRH380A-type motor car".into()
        } else {
            "CRH380A-type unpowered car".into()
        },
        bodies,
        elements,
        // Assumption: a stiff draw gear, 5e6 N/m and 1e5 N s/m, pulls the unpowered car
        // at the set speed; the motor car is held there by its own traction.
        coupler: if motor { None } else { Some((5e6, 1e5)) },
        wheel_radius: 0.43,
        track: ballastless_track(),
        traction,
    }
}

/// Adds the motor housings, rotors, pinions and gearbox housings with their mounts and
/// links; returns the traction.
fn add_drives(
    bodies: &mut Vec<Body>,
    elements: &mut Vec<Element>,
    axle_x: &[(f64, f64)],
) -> Traction {
    // The transmission of the drive-train preset, whose sources it states.
    let dt = match crate::drivetrain::DrivetrainParams::crh380a() {
        Ok(p) => p,
        Err(_) => unreachable!("the drive-train preset is valid"),
    };
    let ratio = dt.gear.ratio();
    let mut drives = Vec::new();
    for (w, &(xb, xa)) in axle_x.iter().enumerate() {
        let wheelset = 3 + w;
        let frame = if xb > 0.0 { 1 } else { 2 };
        let towards_centre = -(xa - xb).signum();
        // The gear wheel adds to the wheelset's spin inertia (drive-train preset), and the
        // gearbox housing, which rides on the axle, to its mass.
        bodies[wheelset].inertia[1] = dt.wheelset_inertia;
        bodies[wheelset].mass += GEARBOX_MASS;
        let motor_housing = bodies.len();
        bodies.push(Body {
            name: format!("motor housing {}", w + 1),
            kind: BodyKind::Rigid,
            mass: MOTOR_MASS,
            inertia: MOTOR_INERTIA,
            longitudinal: xa + towards_centre * MOTOR_OFFSET,
            height: H_MOTOR,
        });
        let rotor = bodies.len();
        bodies.push(Body {
            name: format!("motor rotor {}", w + 1),
            kind: BodyKind::Spin { ratio },
            mass: 0.0,
            inertia: [dt.motor.rotor_inertia(); 3],
            longitudinal: xa + towards_centre * MOTOR_OFFSET,
            height: H_MOTOR,
        });
        let pinion = bodies.len();
        bodies.push(Body {
            name: format!("pinion {}", w + 1),
            kind: BodyKind::Spin { ratio },
            mass: 0.0,
            inertia: [dt.pinion_inertia; 3],
            longitudinal: xa,
            height: H_AXLE,
        });
        let gearbox = bodies.len();
        bodies.push(Body {
            name: format!("gearbox housing {}", w + 1),
            kind: BodyKind::AxleBox {
                wheelset,
                lateral: GEARBOX_LATERAL,
            },
            mass: 0.0,
            inertia: [dt.housing_inertia; 3],
            longitudinal: xa,
            height: H_AXLE,
        });
        let rel_motor = xa + towards_centre * MOTOR_OFFSET - xb;
        elements.push(Element::Bushing {
            name: format!("motor mount {}", w + 1),
            a: Point {
                body: frame,
                offset: [rel_motor, 0.0, H_MOTOR - H_FRAME],
            },
            b: Point {
                body: motor_housing,
                offset: [0.0; 3],
            },
            k: [MOTOR_MOUNT_K; 3],
            c: [MOTOR_MOUNT_C; 3],
            preload: [0.0, 0.0, -MOTOR_MASS * GRAVITY],
            k_rot: [MOTOR_MOUNT_K_ROT; 3],
        });
        let arm = towards_centre * GEARBOX_LINK_ARM;
        elements.push(Element::Bushing {
            name: format!("gearbox link {}", w + 1),
            a: Point {
                body: gearbox,
                offset: [arm, 0.0, 0.0],
            },
            b: Point {
                body: frame,
                offset: [xa - xb + arm, GEARBOX_LATERAL, H_AXLE - H_FRAME],
            },
            k: [0.0, 0.0, GEARBOX_LINK_K],
            c: [0.0, 0.0, GEARBOX_LINK_C],
            preload: [0.0; 3],
            k_rot: [0.0; 3],
        });
        let me = match railwear_gear::MeshParams::equivalent_mass(
            &dt.gear,
            dt.pinion_inertia,
            dt.wheelset_inertia,
        ) {
            Ok(m) => m,
            Err(_) => unreachable!("preset inertias are positive"),
        };
        let mesh = match railwear_gear::MeshParams::new(
            &dt.gear,
            dt.backlash_half_gap,
            dt.mesh_damping_ratio,
            me,
            dt.tooth_friction,
        ) {
            Ok(m) => m,
            Err(_) => unreachable!("preset mesh parameters are valid"),
        };
        drives.push(DriveSpec {
            wheelset,
            rotor,
            pinion,
            gearbox,
            motor_housing,
            mesh,
            coupling: dt.coupling,
            motor: dt.motor,
        });
    }
    let r = MOTOR_CAR_RESISTANCE_300;
    let v = 300.0 / 3.6;
    Traction {
        drives,
        controller: dt.controller,
        // The drive-train preset's split: 10 % constant, 15 % linear, 75 % quadratic.
        resistance: [0.10 * r, 0.15 * r / v, 0.75 * r / (v * v)],
    }
}

/// Vertical flexibility of a ballastless high-speed track under one wheel.
///
/// Assumptions from the textbook point receptance of a rail on a continuous elastic
/// support (a beam on an elastic foundation): 60E1 rail, EI = 6.4 MN m² (EN 13674-1
/// I_y = 3038 cm⁴ with E = 210 GPa); pads of about 30 kN/mm every 0.65 m, a foundation
/// modulus of about 50 MN/m²; point stiffness 8 EI beta³ = 84 MN/m with
/// beta = (k / 4 EI)^(1/4) = 1.18 1/m; the rail mass over the length 1/beta on each
/// side with the fastenings, about 150 kg; damping 1e5 N s/m (about 20 % of critical),
/// the range measured for pads on slab track.
pub fn ballastless_track() -> TrackFlexibility {
    TrackFlexibility {
        mass: 150.0,
        stiffness: 84e6,
        damping: 1e5,
    }
}

/// Static load of each wheel (N): the car's weight over its wheels.
pub fn static_wheel_load(spec: &CarSpec) -> f64 {
    let mass: f64 = spec.bodies.iter().map(|b| b.mass).sum();
    let wheels = spec
        .bodies
        .iter()
        .filter(|b| b.kind == BodyKind::Wheelset)
        .count()
        * 2;
    mass * GRAVITY / wheels as f64
}
