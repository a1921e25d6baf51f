//! Car files: the presets, a round trip through the writer, overrides, and errors that
//! name the file, the entry and the field.

use railwear_vehicle::car::{BodyKind, GRAVITY};
use railwear_vehicle::car_file::{CarFile, CarFileError};
use railwear_vehicle::preset;

fn parse(text: &str) -> CarFile {
    CarFile::parse(text, "test.toml").expect("parses")
}

fn build_err(text: &str) -> CarFileError {
    match CarFile::parse(text, "my-car.toml").and_then(|f| f.build(&[])) {
        Ok(_) => panic!("expected an error"),
        Err(e) => e,
    }
}

#[test]
fn presets_have_their_bodies_and_degrees_of_freedom() {
    let u = preset::unpowered_crh380a();
    assert_eq!((u.bodies.len(), u.dof(), u.elements.len()), (15, 50, 40));
    let m = preset::motor_crh380a();
    assert_eq!((m.bodies.len(), m.dof(), m.elements.len()), (31, 86, 48));
    assert_eq!(m.traction.as_ref().map(|t| t.drives.len()), Some(4));
    assert!(u.coupler.is_some() && m.coupler.is_none());
    // Spin bodies take the gear ratio of their drive.
    for b in &m.bodies {
        if let BodyKind::Spin { ratio } = b.kind {
            assert_eq!(ratio, 81.0 / 29.0);
        }
    }
}

#[test]
fn written_file_reads_back_to_the_same_car() {
    for text in [preset::UNPOWERED, preset::MOTOR] {
        let f = parse(text);
        let overrides = vec![("primary_kz".to_string(), 1.3e6), ("h_frame".into(), 0.52)];
        let built = f.build(&overrides).expect("builds");
        let again = parse(&f.render(&overrides).expect("renders"));
        assert_eq!(again.build(&[]).expect("builds").spec, built.spec);
        // And without overrides the text's entries come back as written.
        assert_eq!(parse(&f.render(&[]).expect("renders")).bodies, f.bodies);
    }
}

#[test]
fn an_override_changes_every_entry_using_the_parameter() {
    let f = parse(preset::MOTOR);
    let base = f.build(&[]).expect("builds").spec;
    let heavier = f
        .build(&[("carbody_mass".into(), 45_862.5)])
        .expect("builds")
        .spec;
    let extra = 2000.0 * GRAVITY / 8.0;
    let d = heavier.static_wheel_load() - base.static_wheel_load();
    assert!((d - extra).abs() < 1e-9 * extra, "{d}");
    // The preloads follow the weight (air springs a quarter, primaries an eighth each).
    let preload = |spec: &railwear_vehicle::car::CarSpec, name: &str| -> f64 {
        spec.elements
            .iter()
            .find_map(|e| match e {
                railwear_vehicle::car::Element::Bushing {
                    name: n, preload, ..
                } if n == name => Some(preload[2]),
                _ => None,
            })
            .expect("element")
    };
    let da = preload(&heavier, "air spring 1 left") - preload(&base, "air spring 1 left");
    assert!((da + 2000.0 * GRAVITY / 4.0).abs() < 1e-6);
    let e = f.build(&[("carbody_mas".into(), 1.0)]).unwrap_err();
    assert!(e.to_string().contains("carbody_mas") && e.message.contains("unknown parameter"));
    let e = f.build(&[("wheel_radius".into(), -0.4)]).unwrap_err();
    assert_eq!(e.field.as_deref(), Some("value"));
    assert!(e.entry.contains("wheel_radius"), "{e}");
}

const SMALL: &str = r#"
format = 1
name = "test rig"
wheel_radius = "460 mm"
[parameters]
m = { value = 2.0, unit = "t", range = "positive", source = "test" }
[track]
mass = 150
stiffness = "84 MN/m"
damping = "100 kN s/m"
[coupler]
k = "5 MN/m"
c = 1e5
[[bodies]]
name = "frame"
kind = "rigid"
mass = "m"
inertia = [1000, 1000, 1000]
x = 0
height = 0.6
[[bodies]]
name = "wheelset 1"
kind = "wheelset"
mass = 1800
inertia = [1100, 110, 1100]
x = 1.25
height = 0.46
[[bodies]]
name = "wheelset 2"
kind = "wheelset"
mass = 1800
inertia = [1100, 110, 1100]
x = -1.25
height = 0.46
[[elements]]
name = "spring 1 left"
type = "spring"
a = { body = "wheelset 1", at = [0, 1.0, 0] }
b = { body = "frame", at = [1.25, 1.0, -0.14] }
k = ["30 MN/m", "4 MN/m", "1.2 MN/m"]
preload = [0, 0, "-m * g / 4"]
[[elements]]
name = "spring 1 right"
type = "spring"
a = { body = "wheelset 1", at = [0, -1.0, 0] }
b = { body = "frame", at = [1.25, -1.0, -0.14] }
k = ["30 MN/m", "4 MN/m", "1.2 MN/m"]
preload = [0, 0, "-m * g / 4"]
[[elements]]
name = "spring 2 left"
type = "spring"
a = { body = "wheelset 2", at = [0, 1.0, 0] }
b = { body = "frame", at = [-1.25, 1.0, -0.14] }
k = ["30 MN/m", "4 MN/m", "1.2 MN/m"]
preload = [0, 0, "-m * g / 4"]
[[elements]]
name = "spring 2 right"
type = "spring"
a = { body = "wheelset 2", at = [0, -1.0, 0] }
b = { body = "frame", at = [-1.25, -1.0, -0.14] }
k = ["30 MN/m", "4 MN/m", "1.2 MN/m"]
preload = [0, 0, "-m * g / 4"]
"#;

#[test]
fn a_small_car_of_another_topology_builds_with_units() {
    let car = parse(SMALL).build(&[]).expect("builds");
    assert_eq!(car.spec.dof(), 18);
    assert_eq!(car.spec.wheel_radius, 0.46);
    assert_eq!(car.spec.bodies[0].mass, 2000.0);
    assert_eq!(car.parameters[0].value, 2000.0);
}

#[test]
fn bad_files_are_refused_naming_file_entry_and_field() {
    let cases: [(&str, &str, &str, Option<&str>, &str); 12] = [
        ("mass = 1800\n", "mass = 1800\nmasss = 3\n", "body \"wheelset 1\"", Some("masss"), "unknown field"),
        ("stiffness = \"84 MN/m\"", "stiffness = \"84 MN/furlong\"", "track", Some("stiffness"), "not a unit"),
        ("mass = \"m\"", "mass = -5", "body \"frame\"", Some("mass"), "must be > 0"),
        ("k = [\"30 MN/m\", \"4 MN/m\", \"1.2 MN/m\"]\npreload = [0, 0, \"-m * g / 4\"]\n[[elements]]\nname = \"spring 1 right\"", "k = [\"30 MN/m\", \"4 MN/m\", \"1.2 kg\"]\npreload = [0, 0, \"-m * g / 4\"]\n[[elements]]\nname = \"spring 1 right\"", "element \"spring 1 left\"", Some("k[2]"), "the field takes N/m"),
        ("b = { body = \"frame\", at = [1.25, 1.0, -0.14] }", "b = { body = \"fram\", at = [1.25, 1.0, -0.14] }", "element \"spring 1 left\"", Some("b.body"), "no body `fram`"),
        ("b = { body = \"frame\", at = [1.25, 1.0, -0.14] }", "b = { body = \"frame\", at = [1.0, 1.0, -0.14] }", "element \"spring 1 left\"", Some("b.at[0]"), "one longitudinal place"),
        ("preload = [0, 0, \"-m * g / 4\"]", "preload = [0, 0, \"-mass * g / 4\"]", "element \"spring 1 left\"", Some("preload[2]"), "`mass` is not a parameter"),
        ("m = { value = 2.0,", "m = { value = \"2 * m\",", "parameter \"m\"", Some("value"), "depends on itself"),
        ("x = 1.25\n", "x = -2.25\n", "body \"wheelset 2\"", Some("x"), "front to rear"),
        ("format = 1", "format = 2", "document", Some("format"), "format 1"),
        ("name = \"test rig\"", "name = \"test rig\"\nwheels = 4", "document", Some("wheels"), "unknown field"),
        ("height = 0.6\n", "height = 0.6\n[[bodies]]\nname = \"loose\"\nkind = \"rigid\"\nmass = 10\ninertia = [1, 1, 1]\nx = 0\nheight = 1\n", "body \"loose\"", None, "connects it"),
    ];
    for (from, to, entry, field, message) in cases {
        assert!(SMALL.contains(from), "{from}");
        let e = build_err(&SMALL.replacen(from, to, 1));
        assert_eq!(e.file, "my-car.toml");
        assert_eq!(e.entry, entry, "{e}");
        assert_eq!(e.field.as_deref(), field, "{e}");
        assert!(e.message.contains(message), "{e}");
    }
    // A body held in some directions only: the frame on vertical springs alone drifts.
    let e = build_err(&SMALL.replace(
        "k = [\"30 MN/m\", \"4 MN/m\", \"1.2 MN/m\"]",
        "k = [0, 0, \"1.2 MN/m\"]",
    ));
    assert_eq!(e.entry, "body \"frame\"");
    assert!(e.message.contains("no stiffness in y"), "{e}");
    // Springs all through one line leave a rotation free.
    let one_line = SMALL
        .replace("at = [0, 1.0, 0] }", "at = [0, 0.0, 0] }")
        .replace("at = [0, -1.0, 0] }", "at = [0, 0.0, 0] }")
        .replace("1.0, -0.14]", "0.0, -0.14]")
        .replace("-1.0, -0.14]", "0.0, -0.14]");
    let e = build_err(&one_line);
    assert!(
        e.message.contains("roll") || e.message.contains("combination"),
        "{e}"
    );
    // Not TOML at all.
    let e = build_err("format = 1\nname = \"x\n");
    assert_eq!(e.entry, "document");
    assert!(e.message.contains("not valid TOML"), "{e}");
}

#[test]
fn a_drive_on_an_axle_that_does_not_exist_is_refused() {
    let text = preset::MOTOR.replacen(
        "wheelset = \"wheelset 4\"\nrotor",
        "wheelset = \"wheelset 5\"\nrotor",
        1,
    );
    let e = build_err(&text);
    assert_eq!(e.entry, "traction.drives[3]");
    assert_eq!(e.field.as_deref(), Some("wheelset"));
    assert!(e.message.contains("no body `wheelset 5`"), "{e}");
    let text = preset::MOTOR.replacen(
        "gearbox = \"gearbox housing 2\"",
        "gearbox = \"gearbox housing 3\"",
        1,
    );
    let e = build_err(&text);
    assert_eq!(e.field.as_deref(), Some("gearbox"), "{e}");
}
