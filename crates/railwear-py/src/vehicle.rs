//! Bindings of `railwear-vehicle`: the standalone drive train. Parameters cross as one
//! flat dict (the gear as its spec dict); results come back as a dict of numpy arrays.

use crate::convert::{dict_item, slice};
use crate::errors::{car_file_error, gear_error, vehicle_error};
use crate::gear::{pair, spec_dict};
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use railwear_contact::hertz::{STEEL_POISSON, STEEL_YOUNG};
use railwear_contact::wear::SHAPE_ROW;
use railwear_contact::Mounting;
use railwear_gear::{Coupling, SpeedController, TractionMotor};
use railwear_vehicle::car::{BodyKind, CarModel, Element, Point};
use railwear_vehicle::car_file::{point_position, BuiltCar, CarFile, Range};
use railwear_vehicle::drivetrain::{
    simulate_drivetrain, Drivetrain, DrivetrainHistory, DrivetrainParams, MotorDrive,
};
use railwear_vehicle::run::{
    run_car, CarHistory, Integration, SafetyLimits, CONTACT_FIELDS, GEAR_FIELDS, GEAR_STATISTICS,
};
use railwear_vehicle::track::Track;
use railwear_vehicle::wheelrail::{ContactLaw, ContactModel, ContactTable};
use railwear_vehicle::AdaptiveOptions;
use railwear_vehicle::VehicleError;

fn get<'py, T: FromPyObjectOwned<'py>>(d: &Bound<'py, PyDict>, key: &str) -> PyResult<T> {
    dict_item(d, key, "drive-train parameters")
}

/// The preset's parameters as the flat dict `drivetrain_simulate` takes.
#[pyfunction]
fn drivetrain_preset_crh380a(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let p = DrivetrainParams::crh380a().map_err(|e| gear_error(py, e))?;
    let d = PyDict::new(py);
    d.set_item("gear", spec_dict(py, p.gear.spec())?)?;
    d.set_item("backlash_half_gap", p.backlash_half_gap)?;
    d.set_item("mesh_damping_ratio", p.mesh_damping_ratio)?;
    d.set_item("tooth_friction", p.tooth_friction)?;
    d.set_item("motor_max_torque", p.motor.max_torque())?;
    d.set_item("motor_rated_power", p.motor.rated_power())?;
    d.set_item("motor_max_speed", p.motor.max_speed())?;
    d.set_item("rotor_inertia", p.motor.rotor_inertia())?;
    let (kp, ki, tt) = p.controller.gains();
    d.set_item("controller_kp", kp)?;
    d.set_item("controller_ki", ki)?;
    d.set_item("controller_t_track", tt)?;
    d.set_item("coupling_stiffness", p.coupling.stiffness())?;
    d.set_item("coupling_damping", p.coupling.damping())?;
    d.set_item("pinion_inertia", p.pinion_inertia)?;
    d.set_item("wheelset_inertia", p.wheelset_inertia)?;
    d.set_item("housing_inertia", p.housing_inertia)?;
    d.set_item("housing_stiffness", p.housing_stiffness)?;
    d.set_item("housing_damping", p.housing_damping)?;
    d.set_item("wheel_radius", p.wheel_radius)?;
    d.set_item("wheel_load", p.wheel_load)?;
    d.set_item("rail_friction", p.rail_friction)?;
    d.set_item("contact_curvature_a", p.contact_curvatures.0)?;
    d.set_item("contact_curvature_b", p.contact_curvatures.1)?;
    d.set_item("axle_mass", p.axle_mass)?;
    d.set_item("resistance", p.resistance.to_vec())?;
    match p.drive {
        MotorDrive::SetSpeed(v) => d.set_item("set_speed", v)?,
        MotorDrive::Torque(t) => d.set_item("torque", t)?,
    }
    d.set_item("rail_contact", p.rail_contact)?;
    Ok(d)
}

/// Builds the Rust parameters from the flat dict.
fn params(py: Python<'_>, d: &Bound<'_, PyDict>) -> PyResult<DrivetrainParams> {
    let gear_spec = d.get_item("gear")?.ok_or_else(|| {
        pyo3::exceptions::PyKeyError::new_err("drive-train parameters lack `gear`")
    })?;
    let gear = pair(py, gear_spec.cast::<PyDict>()?)?;
    let ge = |e| gear_error(py, e);
    let motor = TractionMotor::new(
        get(d, "motor_max_torque")?,
        get(d, "motor_rated_power")?,
        get(d, "motor_max_speed")?,
        get(d, "rotor_inertia")?,
    )
    .map_err(ge)?;
    let controller = SpeedController::new(
        get(d, "controller_kp")?,
        get(d, "controller_ki")?,
        get(d, "controller_t_track")?,
    )
    .map_err(ge)?;
    let coupling =
        Coupling::new(get(d, "coupling_stiffness")?, get(d, "coupling_damping")?).map_err(ge)?;
    // Present keys must convert; a badly typed value is an error, not an absent key.
    let set_speed: Option<f64> = match d.get_item("set_speed")? {
        Some(_) => Some(get(d, "set_speed")?),
        None => None,
    };
    let torque: Option<f64> = match d.get_item("torque")? {
        Some(_) => Some(get(d, "torque")?),
        None => None,
    };
    let drive = match (set_speed, torque) {
        (Some(v), None) => MotorDrive::SetSpeed(v),
        (None, Some(t)) => MotorDrive::Torque(t),
        _ => {
            return Err(crate::errors::argument_error(
                py,
                "drive",
                "give exactly one of `set_speed` and `torque`".to_string(),
            ))
        }
    };
    let r: Vec<f64> = get(d, "resistance")?;
    let resistance: [f64; 3] = r.try_into().map_err(|_| {
        crate::errors::argument_error(
            py,
            "resistance",
            "`resistance` must have three coefficients (r0, r1, r2)".to_string(),
        )
    })?;
    Ok(DrivetrainParams {
        gear,
        backlash_half_gap: get(d, "backlash_half_gap")?,
        mesh_damping_ratio: get(d, "mesh_damping_ratio")?,
        tooth_friction: get(d, "tooth_friction")?,
        motor,
        controller,
        coupling,
        pinion_inertia: get(d, "pinion_inertia")?,
        wheelset_inertia: get(d, "wheelset_inertia")?,
        housing_inertia: get(d, "housing_inertia")?,
        housing_stiffness: get(d, "housing_stiffness")?,
        housing_damping: get(d, "housing_damping")?,
        wheel_radius: get(d, "wheel_radius")?,
        wheel_load: get(d, "wheel_load")?,
        rail_friction: get(d, "rail_friction")?,
        contact_curvatures: (
            get(d, "contact_curvature_a")?,
            get(d, "contact_curvature_b")?,
        ),
        axle_mass: get(d, "axle_mass")?,
        resistance,
        drive,
        rail_contact: get(d, "rail_contact")?,
    })
}

/// Runs the drive train from its steady state at `speed` (m/s) for `duration` (s) with
/// RK4 steps of `dt`, recording every `output_every` steps. The GIL is released.
#[pyfunction]
fn drivetrain_simulate<'py>(
    py: Python<'py>,
    params_dict: &Bound<'py, PyDict>,
    speed: f64,
    duration: f64,
    dt: f64,
    output_every: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let p = params(py, params_dict)?;
    let hist = py
        .detach(|| -> Result<(DrivetrainHistory, (f64, f64)), _> {
            let mut sys = Drivetrain::new(p)?;
            let mut x = sys.steady_state(speed)?;
            let h = simulate_drivetrain(&mut sys, &mut x, duration, dt, output_every)?;
            Ok((h, sys.contact_ellipse()))
        })
        .map_err(|e| vehicle_error(py, e))?;
    let (h, (a, b)) = hist;
    let out = PyDict::new(py);
    let columns: [(&str, Vec<f64>); 18] = [
        ("time", h.time),
        ("speed", h.speed),
        ("omega_motor", h.omega_motor),
        ("omega_pinion", h.omega_pinion),
        ("omega_wheel", h.omega_wheel),
        ("housing_angle", h.housing_angle),
        ("motor_torque", h.motor_torque),
        ("coupling_torque", h.coupling_torque),
        ("mesh_force", h.mesh_force),
        ("friction_force", h.friction_force),
        ("mesh_stiffness", h.mesh_stiffness),
        ("dte", h.dte),
        ("contact_state", h.contact_state),
        ("stress_nominal", h.stress_nominal),
        ("stress_hertz", h.stress_hertz),
        ("creepage", h.creepage),
        ("creep_force", h.creep_force),
        ("energy", h.energy),
    ];
    for (name, values) in columns {
        out.set_item(name, PyArray1::from_vec(py, values))?;
    }
    out.set_item("contact_a", a)?;
    out.set_item("contact_b", b)?;
    Ok(out)
}

/// Parameter overrides (name -> SI value) from a dict.
fn overrides_from(parameters: &Bound<'_, PyDict>) -> PyResult<Vec<(String, f64)>> {
    let py = parameters.py();
    let mut out = Vec::new();
    for (key, value) in parameters.iter() {
        let name: String = key.extract().map_err(|_| {
            crate::errors::argument_error(
                py,
                "parameters",
                "parameter names must be strings".into(),
            )
        })?;
        let v: f64 = value.extract().map_err(|_| {
            crate::errors::argument_error(
                py,
                "parameters",
                format!("parameter `{name}` must be a number"),
            )
        })?;
        out.push((name, v));
    }
    Ok(out)
}

/// The car of the car file `text` (named `file` in errors) with `parameters` overriding
/// its parameters.
fn built_car(text: &str, file: &str, parameters: &Bound<'_, PyDict>) -> PyResult<BuiltCar> {
    let py = parameters.py();
    let overrides = overrides_from(parameters)?;
    CarFile::parse(text, file)
        .and_then(|f| f.build(&overrides))
        .map_err(|e| car_file_error(py, e))
}

fn element_name(e: &Element) -> (&str, &'static str, &Point, &Point) {
    match e {
        Element::Bushing { name, a, b, .. } => (name, "spring", a, b),
        Element::SeriesDamper { name, a, b, .. } => (name, "damper", a, b),
        Element::BumpStop { name, a, b, .. } => (name, "bump_stop", a, b),
    }
}

/// A car file read and built: its summary (name, DOF, bodies with kinds and nominal
/// positions, elements with types and end points, wheel load, drives, parameters).
#[pyfunction]
fn car_build<'py>(
    py: Python<'py>,
    text: &str,
    file: &str,
    parameters: &Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyDict>> {
    let overrides = overrides_from(parameters)?;
    let parsed = CarFile::parse(text, file).map_err(|e| car_file_error(py, e))?;
    let car = parsed
        .build(&overrides)
        .map_err(|e| car_file_error(py, e))?;
    let spec = &car.spec;
    let d = PyDict::new(py);
    d.set_item("name", spec.name.clone())?;
    d.set_item("description", parsed.description.clone())?;
    d.set_item("dof", spec.dof())?;
    let mut names = Vec::new();
    let mut kinds = Vec::new();
    let mut positions = Vec::new();
    for b in &spec.bodies {
        names.push(b.name.clone());
        let (kind, y, x) = match b.kind {
            BodyKind::Rigid => ("rigid", 0.0, b.longitudinal),
            BodyKind::Wheelset => ("wheelset", 0.0, b.longitudinal),
            BodyKind::AxleBox { wheelset, lateral } => {
                ("axle_box", lateral, spec.bodies[wheelset].longitudinal)
            }
            BodyKind::Spin { .. } => ("spin", 0.0, b.longitudinal),
        };
        kinds.push(kind);
        positions.extend([x, y, b.height]);
    }
    d.set_item("bodies", names)?;
    d.set_item("body_kinds", kinds)?;
    d.set_item(
        "body_positions",
        PyArray1::from_vec(py, positions).reshape([spec.bodies.len(), 3])?,
    )?;
    d.set_item(
        "body_masses",
        spec.bodies.iter().map(|b| b.mass).collect::<Vec<_>>(),
    )?;
    let mut el_names = Vec::new();
    let mut el_types = Vec::new();
    let mut ends = Vec::new();
    let mut connects = Vec::new();
    for e in &spec.elements {
        let (name, ty, a, b) = element_name(e);
        el_names.push(name.to_string());
        el_types.push(ty);
        connects.push((a.body, b.body));
        ends.extend(point_position(spec, a));
        ends.extend(point_position(spec, b));
    }
    d.set_item("elements", el_names)?;
    d.set_item("element_bodies", connects)?;
    d.set_item("element_types", el_types)?;
    d.set_item(
        "element_ends",
        PyArray1::from_vec(py, ends).reshape([spec.elements.len(), 2, 3])?,
    )?;
    d.set_item("static_wheel_load", spec.static_wheel_load())?;
    d.set_item("wheel_radius", spec.wheel_radius)?;
    d.set_item(
        "drives",
        spec.traction.as_ref().map_or(0, |t| t.drives.len()),
    )?;
    d.set_item("coupler", spec.coupler.is_some())?;
    let rows: Vec<(String, f64, String, &'static str, String)> = car
        .parameters
        .iter()
        .map(|p| {
            let range = match p.range {
                Range::Any => "any",
                Range::Positive => "positive",
                Range::NonNegative => "non-negative",
            };
            (
                p.name.clone(),
                p.value,
                p.unit.clone(),
                range,
                p.source.clone(),
            )
        })
        .collect();
    d.set_item("parameters", rows)?;
    Ok(d)
}

/// The car file `text` written back as TOML with `parameters` overriding its
/// parameters (in their units).
#[pyfunction]
fn car_render(text: &str, file: &str, parameters: &Bound<'_, PyDict>) -> PyResult<String> {
    let py = parameters.py();
    let overrides = overrides_from(parameters)?;
    CarFile::parse(text, file)
        .and_then(|f| f.render(&overrides))
        .map_err(|e| car_file_error(py, e))
}

/// A run's history, degrees of freedom, contact-table rows (first y, step, count) and
/// flattened patch shapes.
type RunOutput = (CarHistory, usize, (f64, f64, usize), Vec<f64>);

/// Runs the car of the car file `text` on a track; returns a dict of arrays (contacts
/// shaped (samples, wheels, 2, fields), coordinates (samples, dof)).
#[pyfunction]
#[pyo3(signature = (text, file, parameters, wheel_y, wheel_z, rail_y, rail_z, mounting, track_s0, track_ds, curvature, cant, irr_s0, irr_ds, irregularity, speed, s_start, duration, dt, output_every, mu, table_y_max, table_dy, quotient_limit, initial_lateral, drive_substeps, integrator, rtol, atol, contact_model="hertz"))]
#[allow(clippy::too_many_arguments)]
fn car_simulate<'py>(
    py: Python<'py>,
    text: &str,
    file: &str,
    parameters: &Bound<'py, PyDict>,
    wheel_y: PyReadonlyArray1<'py, f64>,
    wheel_z: PyReadonlyArray1<'py, f64>,
    rail_y: PyReadonlyArray1<'py, f64>,
    rail_z: PyReadonlyArray1<'py, f64>,
    mounting: &Bound<'py, PyDict>,
    track_s0: f64,
    track_ds: f64,
    curvature: PyReadonlyArray1<'py, f64>,
    cant: PyReadonlyArray1<'py, f64>,
    irr_s0: f64,
    irr_ds: f64,
    irregularity: [PyReadonlyArray1<'py, f64>; 4],
    speed: f64,
    s_start: f64,
    duration: f64,
    dt: f64,
    output_every: usize,
    mu: f64,
    table_y_max: f64,
    table_dy: f64,
    quotient_limit: f64,
    initial_lateral: f64,
    drive_substeps: usize,
    integrator: &str,
    rtol: f64,
    atol: f64,
    contact_model: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let spec = built_car(text, file, parameters)?.spec;
    let wheel_load = spec.static_wheel_load();
    let contact_model = match contact_model {
        "hertz" => ContactModel::Hertz,
        "kik-piotrowski" => ContactModel::KikPiotrowski {
            reference_load: wheel_load,
        },
        other => {
            return Err(crate::errors::argument_error(
                py,
                "contact_model",
                format!("unknown contact model `{other}`: \"hertz\" or \"kik-piotrowski\""),
            ))
        }
    };
    let integration = match integrator {
        "rk4" => Integration::Rk4 { drive_substeps },
        "dopri5" => Integration::Adaptive(AdaptiveOptions {
            rtol,
            atol,
            h_init: Some(dt),
            ..AdaptiveOptions::default()
        }),
        other => {
            return Err(crate::errors::argument_error(
                py,
                "integrator",
                format!("unknown integrator `{other}`: \"rk4\" or \"dopri5\""),
            ))
        }
    };
    let m = Mounting {
        nominal_radius: dict_item(mounting, "nominal_radius", "mounting")?,
        flange_back: dict_item(mounting, "flange_back", "mounting")?,
        taping_line_offset: dict_item(mounting, "taping_line_offset", "mounting")?,
        gauge: dict_item(mounting, "gauge", "mounting")?,
        gauge_depth: dict_item(mounting, "gauge_depth", "mounting")?,
        inclination: dict_item(mounting, "inclination", "mounting")?,
    };
    let (wy, wz) = (
        slice(py, "wheel_y", &wheel_y)?,
        slice(py, "wheel_z", &wheel_z)?,
    );
    let (ry, rz) = (slice(py, "rail_y", &rail_y)?, slice(py, "rail_z", &rail_z)?);
    let kappa = slice(py, "curvature", &curvature)?.to_vec();
    let phi = slice(py, "cant", &cant)?.to_vec();
    let names = [
        "left_lateral",
        "left_vertical",
        "right_lateral",
        "right_vertical",
    ];
    let mut irr: [Vec<f64>; 4] = Default::default();
    for (k, a) in irregularity.iter().enumerate() {
        irr[k] = slice(py, names[k], a)?.to_vec();
    }
    let hist = py
        .detach(|| -> Result<RunOutput, VehicleError> {
            let table = ContactTable::build(
                (wy, wz),
                (ry, rz),
                m,
                table_y_max,
                table_dy,
                STEEL_POISSON,
                contact_model,
            )?;
            let rows = table.rows();
            let shapes: Vec<f64> = table.shapes().iter().flat_map(|s| s.to_row()).collect();
            let track = Track::new(track_s0, track_ds, kappa, phi, irr_s0, irr_ds, irr)?;
            let law = ContactLaw {
                mu,
                shear_modulus: STEEL_YOUNG / (2.0 * (1.0 + STEEL_POISSON)),
            };
            let mut model = CarModel::new(spec, table, law, track, speed, s_start)?;
            let mut x = model.initial_state(wheel_load)?;
            // A lateral offset of the wheelsets, for stability runs.
            for &w in model.wheelsets() {
                x[model.dof_start(w) + 1] = initial_lateral;
            }
            let limits = SafetyLimits {
                quotient: quotient_limit,
                ..SafetyLimits::default()
            };
            let h = run_car(
                &mut model,
                &mut x,
                duration,
                dt,
                output_every,
                integration,
                limits,
            )?;
            Ok((h, model.dof(), rows, shapes))
        })
        .map_err(|e| vehicle_error(py, e))?;
    let (h, dof, rows, shapes) = hist;
    let n = h.time.len();
    let out = PyDict::new(py);
    out.set_item("time", PyArray1::from_vec(py, h.time))?;
    out.set_item("position", PyArray1::from_vec(py, h.position))?;
    let contacts =
        PyArray1::from_vec(py, h.contacts).reshape([n, h.n_wheels, 2, CONTACT_FIELDS.len()])?;
    out.set_item("contacts", contacts)?;
    let stats = PyDict::new(py);
    for (k, name) in GEAR_STATISTICS.iter().enumerate() {
        let col: Vec<f64> = (0..h.n_drives)
            .map(|d| h.gear_statistics[d * GEAR_STATISTICS.len() + k])
            .collect();
        stats.set_item(name, PyArray1::from_vec(py, col))?;
    }
    out.set_item("gear_statistics", stats)?;
    out.set_item(
        "gear",
        PyArray1::from_vec(py, h.gear).reshape([n, h.n_drives, GEAR_FIELDS.len()])?,
    )?;
    out.set_item(
        "coordinates",
        PyArray1::from_vec(py, h.coordinates).reshape([n, dof])?,
    )?;
    // The contact table's rows and (non-Hertzian) patch shapes, [row][side][contact].
    out.set_item("table_rows", (rows.0, rows.1, rows.2))?;
    let n_shapes = shapes.len() / SHAPE_ROW;
    out.set_item(
        "shapes",
        PyArray1::from_vec(py, shapes).reshape([n_shapes, SHAPE_ROW])?,
    )?;
    Ok(out)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("CONTACT_FIELDS", CONTACT_FIELDS.to_vec())?;
    m.add("GEAR_FIELDS", GEAR_FIELDS.to_vec())?;
    m.add_function(wrap_pyfunction!(car_build, m)?)?;
    m.add_function(wrap_pyfunction!(car_render, m)?)?;
    m.add_function(wrap_pyfunction!(car_simulate, m)?)?;
    m.add_function(wrap_pyfunction!(drivetrain_preset_crh380a, m)?)?;
    m.add_function(wrap_pyfunction!(drivetrain_simulate, m)?)?;
    Ok(())
}
