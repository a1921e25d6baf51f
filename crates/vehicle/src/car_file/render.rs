//! Writing a car file back as TOML.

use super::scope::Scope;
use super::*;
use std::fmt::Write as _;

/// TOML text of a string.
pub(super) fn quoted(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            c if c.is_control() => {
                let _ = write!(out, "\\u{:04X}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// TOML text of a value: the shortest number that reads back to the same f64, or the
/// text as written.
fn render_value(v: &Value) -> String {
    match v {
        Value::Number(x) => format!("{x:?}"),
        Value::Text(t) => quoted(t),
    }
}

fn render_list(v: &[Value]) -> String {
    let items: Vec<String> = v.iter().map(render_value).collect();
    format!("[{}]", items.join(", "))
}

fn render_point(p: &PointEntry) -> String {
    format!(
        "{{ body = {}, at = {} }}",
        quoted(&p.body),
        render_list(&p.at)
    )
}

impl CarFile {
    /// This file as TOML text, with `overrides` (parameter name, SI value) written into
    /// the parameters (in their units); [`Self::parse`] of it gives the same car.
    pub fn render(&self, overrides: &[(String, f64)]) -> Result<String, CarFileError> {
        // Checks the overrides' names and ranges.
        Scope::new(self, overrides)?;
        let mut s = String::new();
        let w = &mut s;
        let _ = writeln!(
            w,
            "# railwear car file: bodies, force elements, wheelsets and drives."
        );
        let _ = writeln!(
            w,
            "# Values are SI numbers, \"<number> <unit>\" texts or expressions over [parameters]."
        );
        let _ = writeln!(w, "format = {FORMAT}");
        let _ = writeln!(w, "name = {}", quoted(&self.name));
        if let Some(d) = &self.description {
            let _ = writeln!(w, "description = {}", quoted(d));
        }
        let _ = writeln!(w, "wheel_radius = {}", render_value(&self.wheel_radius));
        let _ = writeln!(w, "\n[parameters]");
        for p in &self.parameters {
            let value = match overrides.iter().rev().find(|(n, _)| *n == p.name) {
                Some((_, v)) => {
                    let unit = quantity::parse_unit(&p.unit).map_err(|m| CarFileError {
                        file: self.file.clone(),
                        entry: format!("parameter \"{}\"", p.name),
                        field: Some("unit".into()),
                        message: m,
                    })?;
                    Value::Number(unit.from_si(*v))
                }
                None => p.value.clone(),
            };
            let mut line = format!("{} = {{ value = {}", p.name, render_value(&value));
            if !p.unit.is_empty() {
                let _ = write!(line, ", unit = {}", quoted(&p.unit));
            }
            if p.range != Range::Any {
                let _ = write!(line, ", range = {}", quoted(p.range.name()));
            }
            let _ = writeln!(w, "{line}, source = {} }}", quoted(&p.source));
        }
        let _ = writeln!(w, "\n[track]");
        for (k, v) in ["mass", "stiffness", "damping"].iter().zip(&self.track) {
            let _ = writeln!(w, "{k} = {}", render_value(v));
        }
        if let Some([k, c]) = &self.coupler {
            let _ = writeln!(
                w,
                "\n[coupler]\nk = {}\nc = {}",
                render_value(k),
                render_value(c)
            );
        }
        for b in &self.bodies {
            let _ = writeln!(w, "\n[[bodies]]\nname = {}", quoted(&b.name));
            match &b.kind {
                BodyKindEntry::Rigid => {
                    let _ = writeln!(w, "kind = \"rigid\"");
                }
                BodyKindEntry::Wheelset => {
                    let _ = writeln!(w, "kind = \"wheelset\"");
                }
                BodyKindEntry::Spin => {
                    let _ = writeln!(w, "kind = \"spin\"");
                }
                BodyKindEntry::AxleBox { wheelset, lateral } => {
                    let _ = writeln!(
                        w,
                        "kind = \"axle_box\"\nwheelset = {}\nlateral = {}",
                        quoted(wheelset),
                        render_value(lateral)
                    );
                }
            }
            if matches!(b.kind, BodyKindEntry::Rigid | BodyKindEntry::Wheelset) {
                let _ = writeln!(
                    w,
                    "mass = {}\ninertia = {}",
                    render_value(&b.mass),
                    render_list(&b.inertia)
                );
            } else {
                let _ = writeln!(w, "inertia = {}", render_value(&b.inertia[0]));
            }
            let _ = writeln!(
                w,
                "x = {}\nheight = {}",
                render_value(&b.x),
                render_value(&b.height)
            );
            if let Some(src) = &b.source {
                let _ = writeln!(w, "source = {}", quoted(src));
            }
        }
        for e in &self.elements {
            let _ = writeln!(w, "\n[[elements]]\nname = {}", quoted(&e.name));
            let ty = match e.kind {
                ElementKind::Spring { .. } => "spring",
                ElementKind::Damper { .. } => "damper",
                ElementKind::BumpStop { .. } => "bump_stop",
            };
            let _ = writeln!(
                w,
                "type = \"{ty}\"\na = {}\nb = {}",
                render_point(&e.a),
                render_point(&e.b)
            );
            match &e.kind {
                ElementKind::Spring {
                    k,
                    c,
                    preload,
                    k_rot,
                } => {
                    for (key, v) in [("k", k), ("c", c), ("preload", preload), ("k_rot", k_rot)] {
                        if v.iter().any(|x| *x != Value::Number(0.0)) {
                            let _ = writeln!(w, "{key} = {}", render_list(v));
                        }
                    }
                }
                ElementKind::Damper {
                    axis,
                    c1,
                    knee,
                    c2,
                    k_series,
                } => {
                    let _ = writeln!(
                        w,
                        "axis = \"{}\"\nc1 = {}\nknee = {}\nc2 = {}\nk_series = {}",
                        AXES[*axis],
                        render_value(c1),
                        render_value(knee),
                        render_value(c2),
                        render_value(k_series)
                    );
                }
                ElementKind::BumpStop {
                    axis,
                    deflection,
                    force,
                } => {
                    let _ = writeln!(
                        w,
                        "axis = \"{}\"\ndeflection = {}\nforce = {}",
                        AXES[*axis],
                        render_list(deflection),
                        render_list(force)
                    );
                }
            }
            if let Some(src) = &e.source {
                let _ = writeln!(w, "source = {}", quoted(src));
            }
        }
        if let Some(t) = &self.traction {
            let _ = writeln!(
                w,
                "\n[traction]\nresistance = {}",
                render_list(&t.resistance)
            );
            if let Some(src) = &t.source {
                let _ = writeln!(w, "source = {}", quoted(src));
            }
            let table = |w: &mut String, name: &str, fields: &[&str], values: &[Value]| {
                let _ = writeln!(w, "\n[traction.{name}]");
                for (f, v) in fields.iter().zip(values) {
                    let _ = writeln!(w, "{f} = {}", render_value(v));
                }
            };
            table(
                w,
                "controller",
                &CONTROLLER_FIELDS.map(|f| f.0),
                &t.controller,
            );
            table(w, "motor", &MOTOR_FIELDS.map(|f| f.0), &t.motor);
            table(w, "coupling", &COUPLING_FIELDS.map(|f| f.0), &t.coupling);
            let _ = writeln!(
                w,
                "\n[traction.gear]\nz1 = {}\nz2 = {}",
                t.teeth[0], t.teeth[1]
            );
            for (f, v) in GEAR_FIELDS.iter().zip(&t.gear) {
                let _ = writeln!(w, "{} = {}", f.0, render_value(v));
            }
            table(w, "mesh", &MESH_FIELDS.map(|f| f.0), &t.mesh);
            for d in &t.drives {
                let _ = writeln!(
                    w,
                    "\n[[traction.drives]]\nwheelset = {}\nrotor = {}\npinion = {}\ngearbox = {}\nmotor_housing = {}",
                    quoted(&d.wheelset),
                    quoted(&d.rotor),
                    quoted(&d.pinion),
                    quoted(&d.gearbox),
                    quoted(&d.motor_housing)
                );
            }
        }
        Ok(s)
    }
}
