//! The traction part of a car file: the gear, mesh, motor, coupling and controller, and
//! each drive placed on its wheelset, rotor, pinion and housings.

use super::build::Entry;
use super::*;
use crate::car::{Body, DriveSpec, Traction};
use std::collections::HashMap;

/// Builds `[traction]`: one [`DriveSpec`] per drive, setting its rotor and pinion to
/// turn at the gear ratio.
pub(super) fn build_traction(
    e: &mut Entry<'_, '_>,
    t: &TractionEntry,
    index: &HashMap<&str, usize>,
    bodies: &mut [Body],
) -> Result<Traction, CarFileError> {
    let gear_err = |e: &Entry<'_, '_>, field: &str, err: railwear_gear::GearError| {
        e.error(field, err.to_string())
    };
    e.entry = "traction.gear".into();
    let mut g = [0.0; 9];
    for (k, (name, dim)) in GEAR_FIELDS.iter().enumerate() {
        g[k] = e.num(name, &t.gear[k], *dim)?;
    }
    let gear = railwear_gear::GearPair::new(railwear_gear::GearSpec {
        z1: t.teeth[0],
        z2: t.teeth[1],
        mn: g[0],
        alpha_n: g[1],
        beta: g[2],
        b: g[3],
        x1: g[4],
        x2: g[5],
        hfp: g[6],
        youngs_modulus: g[7],
        poisson: g[8],
    })
    .map_err(|err| gear_err(e, "z1", err))?;
    e.entry = "traction.mesh".into();
    let mut m = [0.0; 3];
    for (k, (name, dim)) in MESH_FIELDS.iter().enumerate() {
        m[k] = e.num(name, &t.mesh[k], *dim)?;
    }
    e.entry = "traction.motor".into();
    let mut mo = [0.0; 3];
    for (k, (name, dim)) in MOTOR_FIELDS.iter().enumerate() {
        mo[k] = e.num(name, &t.motor[k], *dim)?;
    }
    e.entry = "traction.coupling".into();
    let coupling = railwear_gear::Coupling::new(
        e.num("stiffness", &t.coupling[0], COUPLING_FIELDS[0].1)?,
        e.num("damping", &t.coupling[1], COUPLING_FIELDS[1].1)?,
    )
    .map_err(|err| gear_err(e, "stiffness", err))?;
    e.entry = "traction.controller".into();
    let mut c = [0.0; 3];
    for (k, (name, dim)) in CONTROLLER_FIELDS.iter().enumerate() {
        c[k] = e.num(name, &t.controller[k], *dim)?;
    }
    let controller = railwear_gear::SpeedController::new(c[0], c[1], c[2])
        .map_err(|err| gear_err(e, "kp", err))?;
    e.entry = "traction".into();
    let mut resistance = [0.0; 3];
    for (k, dim) in RESISTANCE_DIMS.iter().enumerate() {
        resistance[k] = e.at_least(&format!("resistance[{k}]"), &t.resistance[k], *dim, false)?;
    }
    let ratio = gear.ratio();
    let mut drives = Vec::new();
    let mut driven = Vec::new();
    for (i, d) in t.drives.iter().enumerate() {
        e.entry = format!("traction.drives[{i}]");
        let find = |e: &Entry<'_, '_>, field: &str, name: &str| {
            index
                .get(name)
                .copied()
                .ok_or_else(|| e.error(field, format!("no body `{name}`")))
        };
        let wheelset = find(e, "wheelset", &d.wheelset)?;
        if bodies[wheelset].kind != BodyKind::Wheelset {
            return Err(e.error(
                "wheelset",
                format!(
                    "`{}` is not a wheelset: a drive sits on an axle",
                    d.wheelset
                ),
            ));
        }
        if driven.contains(&wheelset) {
            return Err(e.error("wheelset", format!("`{}` has two drives", d.wheelset)));
        }
        driven.push(wheelset);
        let rotor = find(e, "rotor", &d.rotor)?;
        let pinion = find(e, "pinion", &d.pinion)?;
        for (field, b, name) in [("rotor", rotor, &d.rotor), ("pinion", pinion, &d.pinion)] {
            match bodies[b].kind {
                BodyKind::Spin { ratio: r } if r.is_nan() => {
                    bodies[b].kind = BodyKind::Spin { ratio }
                }
                BodyKind::Spin { .. } => {
                    return Err(e.error(field, format!("`{name}` belongs to another drive")))
                }
                _ => return Err(e.error(field, format!("`{name}` must be a spin body"))),
            }
        }
        let gearbox = find(e, "gearbox", &d.gearbox)?;
        if !matches!(bodies[gearbox].kind, BodyKind::AxleBox { wheelset: w, .. } if w == wheelset) {
            return Err(e.error(
                "gearbox",
                format!("`{}` must be an axle box on `{}`", d.gearbox, d.wheelset),
            ));
        }
        let motor_housing = find(e, "motor_housing", &d.motor_housing)?;
        if bodies[motor_housing].kind != BodyKind::Rigid {
            return Err(e.error(
                "motor_housing",
                format!("`{}` must be a rigid body", d.motor_housing),
            ));
        }
        let pinion_inertia = bodies[pinion].inertia[1];
        let gear_inertia = bodies[wheelset].inertia[1];
        let mesh = railwear_gear::MeshParams::equivalent_mass(&gear, pinion_inertia, gear_inertia)
            .and_then(|me| railwear_gear::MeshParams::new(&gear, m[0], m[1], me, m[2]))
            .map_err(|err| e.error("mesh", err.to_string()))?;
        let motor =
            railwear_gear::TractionMotor::new(mo[0], mo[1], mo[2], bodies[rotor].inertia[1])
                .map_err(|err| e.error("motor", err.to_string()))?;
        drives.push(DriveSpec {
            wheelset,
            rotor,
            pinion,
            gearbox,
            motor_housing,
            mesh,
            coupling,
            motor,
        });
    }
    Ok(Traction {
        drives,
        controller,
        resistance,
        gear,
        mesh_damping_ratio: m[1],
    })
}
