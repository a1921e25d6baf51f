//! The built-in cars: a CRH380A-type unpowered (trailer) car and its motor car, as the
//! car files the Python package ships (`python/railwear/cars/*.toml`), compiled in.
//!
//! Every number of them, with its unit and source, is a parameter of its file; an
//! override of one changes every entry that uses it ([`CarFile::build`]).

use crate::car::CarSpec;
use crate::car_file::{BuiltCar, CarFile, CarFileError};

/// The unpowered car's file: 15 bodies, 50 degrees of freedom.
pub const UNPOWERED: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../python/railwear/cars/unpowered.toml"
));

/// The motor car's file: the unpowered car's 15 bodies plus, per axle, the traction motor
/// housing (6 DOF, hung on the frame), its rotor and the pinion (1 each, spin) and the
/// gearbox housing (1, rotation about the axle, linked to the frame): 31 bodies, 86
/// degrees of freedom.
pub const MOTOR: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../python/railwear/cars/motor.toml"
));

/// The preset `name` ("unpowered" or "motor") as a car file.
pub fn file(name: &str) -> Option<Result<CarFile, CarFileError>> {
    let text = match name {
        "unpowered" => UNPOWERED,
        "motor" => MOTOR,
        _ => return None,
    };
    Some(CarFile::parse(text, &format!("{name}.toml")))
}

/// The preset `name` built, with its parameters' values.
fn built(name: &str) -> BuiltCar {
    match file(name).map(|f| f.and_then(|f| f.build(&[]))) {
        Some(Ok(car)) => car,
        // The files are tested to build (tests/car_files.rs).
        _ => unreachable!("the preset file {name}.toml builds"),
    }
}

/// The CRH380A-type unpowered car.
pub fn unpowered_crh380a() -> CarSpec {
    built("unpowered").spec
}

/// The CRH380A-type motor car.
pub fn motor_crh380a() -> CarSpec {
    built("motor").spec
}

/// The CRH380A-type motor car with its parameters' values (the drive-train preset reads
/// both: [`crate::drivetrain::DrivetrainParams::crh380a`]).
pub fn motor_crh380a_built() -> BuiltCar {
    built("motor")
}
