//! Building a car file into a [`CarSpec`]: track, coupler, bodies and elements (the
//! traction is `traction.rs`), with the checks of each entry.

use super::held::check_held;
use super::scope::{text, Scope};
use super::traction::build_traction;
use super::*;
use crate::car::{Body, DamperCurve, Element, StopCurve, TrackFlexibility};
use std::collections::HashMap;

/// Builds one entry's fields, attaching the entry to errors.
pub(super) struct Entry<'s, 'a> {
    scope: &'s mut Scope<'a>,
    file: String,
    pub(super) entry: String,
}

impl Entry<'_, '_> {
    pub(super) fn error(&self, field: &str, message: impl Into<String>) -> CarFileError {
        CarFileError {
            file: self.file.clone(),
            entry: self.entry.clone(),
            field: Some(field.to_string()),
            message: message.into(),
        }
    }

    pub(super) fn num(&mut self, field: &str, v: &Value, dim: Dim) -> Result<f64, CarFileError> {
        self.scope.eval(v, dim).map_err(|m| self.error(field, m))
    }

    pub(super) fn at_least(
        &mut self,
        field: &str,
        v: &Value,
        dim: Dim,
        strict: bool,
    ) -> Result<f64, CarFileError> {
        let x = self.num(field, v, dim)?;
        if strict && x <= 0.0 || x < 0.0 {
            let rule = if strict { "> 0" } else { ">= 0" };
            return Err(self.error(field, format!("{x} ({}): must be {rule}", text(v))));
        }
        Ok(x)
    }

    fn three(
        &mut self,
        field: &str,
        v: &[Value; 3],
        dim: Dim,
        sign: Option<bool>,
    ) -> Result<[f64; 3], CarFileError> {
        let mut out = [0.0; 3];
        for (k, (o, x)) in out.iter_mut().zip(v).enumerate() {
            let f = format!("{field}[{k}]");
            *o = match sign {
                None => self.num(&f, x, dim)?,
                Some(strict) => self.at_least(&f, x, dim, strict)?,
            };
        }
        Ok(out)
    }
}

/// A built car: its spec and the evaluated parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct BuiltCar {
    /// The model.
    pub spec: CarSpec,
    /// Every parameter with its value (overrides applied), in the file's order.
    pub parameters: Vec<ParameterValue>,
}

impl CarFile {
    /// Evaluates the file with `overrides` (parameter name, SI value) into a car and checks
    /// it: names resolve, dimensions and ranges hold, both ends of each element sit at one
    /// longitudinal place, every body is held against its neighbours and connected to
    /// the rails, drives sit on wheelsets.
    pub fn build(&self, overrides: &[(String, f64)]) -> Result<BuiltCar, CarFileError> {
        let mut scope = Scope::new(self, overrides)?;
        let file = self.file.clone();
        let doc_error = |field: Option<&str>, message: String| CarFileError {
            file: file.clone(),
            entry: "document".into(),
            field: field.map(str::to_string),
            message,
        };
        // Every parameter, also those no entry uses, so that their errors show.
        let mut parameters = Vec::new();
        for (i, p) in self.parameters.iter().enumerate() {
            let q = scope.parameter(i).map_err(|m| CarFileError {
                file: self.file.clone(),
                entry: format!("parameter \"{}\"", p.name),
                field: Some("value".into()),
                message: m,
            })?;
            parameters.push(ParameterValue {
                name: p.name.clone(),
                value: q.value,
                unit: p.unit.clone(),
                range: p.range,
                source: p.source.clone(),
            });
        }
        let mut e = Entry {
            scope: &mut scope,
            file: self.file.clone(),
            entry: "document".into(),
        };
        let wheel_radius =
            e.at_least("wheel_radius", &self.wheel_radius, quantity::LENGTH, true)?;
        e.entry = "track".into();
        let track = TrackFlexibility {
            mass: e.at_least("mass", &self.track[0], quantity::MASS, true)?,
            stiffness: e.at_least("stiffness", &self.track[1], quantity::STIFFNESS, true)?,
            damping: e.at_least("damping", &self.track[2], quantity::DAMPING, false)?,
        };
        e.entry = "coupler".into();
        let coupler = match &self.coupler {
            None => None,
            Some([k, c]) => Some((
                e.at_least("k", k, quantity::STIFFNESS, true)?,
                e.at_least("c", c, quantity::DAMPING, false)?,
            )),
        };
        // Bodies.
        if self.bodies.is_empty() {
            return Err(doc_error(Some("bodies"), "a car needs [[bodies]]".into()));
        }
        let mut body_index: HashMap<&str, usize> = HashMap::new();
        for (i, b) in self.bodies.iter().enumerate() {
            if b.name == "ground" {
                return Err(CarFileError {
                    file: self.file.clone(),
                    entry: format!("body \"{}\"", b.name),
                    field: Some("name".into()),
                    message: "`ground` is reserved".into(),
                });
            }
            if body_index.insert(b.name.as_str(), i).is_some() {
                return Err(CarFileError {
                    file: self.file.clone(),
                    entry: format!("body \"{}\"", b.name),
                    field: Some("name".into()),
                    message: "two bodies have this name".into(),
                });
            }
        }
        let mut bodies = Vec::new();
        for b in &self.bodies {
            e.entry = format!("body \"{}\"", b.name);
            let one_dof = matches!(b.kind, BodyKindEntry::AxleBox { .. } | BodyKindEntry::Spin);
            let kind = match &b.kind {
                BodyKindEntry::Rigid => BodyKind::Rigid,
                BodyKindEntry::Wheelset => BodyKind::Wheelset,
                BodyKindEntry::Spin => BodyKind::Spin { ratio: f64::NAN },
                BodyKindEntry::AxleBox { wheelset, lateral } => {
                    let w = match body_index.get(wheelset.as_str()) {
                        Some(&w) if self.bodies[w].kind == BodyKindEntry::Wheelset => w,
                        Some(_) => {
                            return Err(
                                e.error("wheelset", format!("`{wheelset}` is not a wheelset"))
                            )
                        }
                        None => return Err(e.error("wheelset", format!("no body `{wheelset}`"))),
                    };
                    BodyKind::AxleBox {
                        wheelset: w,
                        lateral: e.num("lateral", lateral, quantity::LENGTH)?,
                    }
                }
            };
            let mass = if one_dof {
                let m = e.num("mass", &b.mass, quantity::MASS)?;
                if m != 0.0 {
                    return Err(e.error(
                        "mass",
                        format!("{m}: a 1-DOF body's mass is carried by its wheelset or frame: add it there and give 0"),
                    ));
                }
                0.0
            } else {
                e.at_least("mass", &b.mass, quantity::MASS, true)?
            };
            let inertia = if one_dof {
                [e.at_least("inertia", &b.inertia[0], quantity::INERTIA, true)?; 3]
            } else {
                let v = [
                    b.inertia[0].clone(),
                    b.inertia[1].clone(),
                    b.inertia[2].clone(),
                ];
                e.three("inertia", &v, quantity::INERTIA, Some(true))?
            };
            bodies.push(Body {
                name: b.name.clone(),
                kind,
                mass,
                inertia,
                longitudinal: e.num("x", &b.x, quantity::LENGTH)?,
                height: e.num("height", &b.height, quantity::LENGTH)?,
            });
        }
        if bodies[0].kind != BodyKind::Rigid {
            return Err(CarFileError {
                file: self.file.clone(),
                entry: format!("body \"{}\"", bodies[0].name),
                field: Some("kind".into()),
                message: "the first body is the carbody: it must be rigid".into(),
            });
        }
        let wheelsets: Vec<usize> = (0..bodies.len())
            .filter(|&i| bodies[i].kind == BodyKind::Wheelset)
            .collect();
        if wheelsets.is_empty() {
            return Err(doc_error(
                Some("bodies"),
                "a car needs at least one wheelset".into(),
            ));
        }
        for pair in wheelsets.windows(2) {
            if bodies[pair[1]].longitudinal >= bodies[pair[0]].longitudinal {
                return Err(CarFileError {
                    file: self.file.clone(),
                    entry: format!("body \"{}\"", bodies[pair[1]].name),
                    field: Some("x".into()),
                    message: format!(
                        "wheelsets are listed front to rear: it is not behind `{}`",
                        bodies[pair[0]].name
                    ),
                });
            }
        }
        // Elements.
        let mut elements = Vec::new();
        let mut seen: HashMap<&str, ()> = HashMap::new();
        for el in &self.elements {
            e.entry = format!("element \"{}\"", el.name);
            if seen.insert(el.name.as_str(), ()).is_some() {
                return Err(e.error("name", "two elements have this name"));
            }
            let pt = |e: &mut Entry<'_, '_>,
                      key: &str,
                      p: &PointEntry|
             -> Result<Point, CarFileError> {
                let body = match body_index.get(p.body.as_str()) {
                    Some(&i) => i,
                    None if p.body == "ground" => {
                        return Err(e.error(
                            &format!("{key}.body"),
                            "elements connect bodies: the track frame is not one",
                        ))
                    }
                    None => {
                        return Err(e.error(&format!("{key}.body"), format!("no body `{}`", p.body)))
                    }
                };
                if matches!(bodies[body].kind, BodyKind::Spin { .. }) {
                    return Err(e.error(
                        &format!("{key}.body"),
                        format!(
                            "`{}` is a rotor or pinion: its drive connects it, not an element",
                            p.body
                        ),
                    ));
                }
                let offset = e.three(&format!("{key}.at"), &p.at, quantity::LENGTH, None)?;
                // A point off the axle would turn with the wheel's spin.
                if bodies[body].kind == BodyKind::Wheelset && (offset[0] != 0.0 || offset[2] != 0.0)
                {
                    return Err(e.error(
                        &format!("{key}.at"),
                        format!(
                            "a point on the wheelset `{}` must lie on its axle (at = [0, y, 0]); \
                             attach springs away from the axle to an axle box",
                            p.body
                        ),
                    ));
                }
                Ok(Point { body, offset })
            };
            let a = pt(&mut e, "a", &el.a)?;
            let b = pt(&mut e, "b", &el.b)?;
            if a.body == b.body {
                return Err(e.error("b.body", "both ends are on the same body"));
            }
            let (xa, xb) = (place(&bodies, &a), place(&bodies, &b));
            if (xa - xb).abs() > 1e-9 {
                return Err(e.error(
                    "b.at[0]",
                    format!(
                        "the ends sit at x = {xa} m and {xb} m from the car centre: both ends of an \
                         element must sit at one longitudinal place (set `at[0]` so they do)"
                    ),
                ));
            }
            let element = match &el.kind {
                ElementKind::Spring {
                    k,
                    c,
                    preload,
                    k_rot,
                } => Element::Bushing {
                    name: el.name.clone(),
                    a,
                    b,
                    k: e.three("k", k, quantity::STIFFNESS, Some(false))?,
                    c: e.three("c", c, quantity::DAMPING, Some(false))?,
                    preload: e.three("preload", preload, quantity::FORCE, None)?,
                    k_rot: e.three("k_rot", k_rot, quantity::TORQUE, Some(false))?,
                },
                ElementKind::Damper {
                    axis,
                    c1,
                    knee,
                    c2,
                    k_series,
                } => Element::SeriesDamper {
                    name: el.name.clone(),
                    a,
                    b,
                    axis: *axis,
                    curve: DamperCurve {
                        c1: e.at_least("c1", c1, quantity::DAMPING, true)?,
                        knee: e.at_least("knee", knee, quantity::SPEED, true)?,
                        c2: e.at_least("c2", c2, quantity::DAMPING, true)?,
                    },
                    k_series: e.at_least("k_series", k_series, quantity::STIFFNESS, true)?,
                },
                ElementKind::BumpStop {
                    axis,
                    deflection,
                    force,
                } => {
                    if deflection.len() != force.len() || deflection.len() < 2 {
                        return Err(e.error(
                            "force",
                            format!(
                                "the characteristic needs as many forces as deflections, at least 2 (has {} and {})",
                                deflection.len(),
                                force.len()
                            ),
                        ));
                    }
                    let mut d = Vec::new();
                    let mut f = Vec::new();
                    for (i, (dv, fv)) in deflection.iter().zip(force).enumerate() {
                        d.push(e.at_least(
                            &format!("deflection[{i}]"),
                            dv,
                            quantity::LENGTH,
                            false,
                        )?);
                        f.push(e.at_least(&format!("force[{i}]"), fv, quantity::FORCE, false)?);
                        if i > 0 && d[i] <= d[i - 1] {
                            return Err(
                                e.error(&format!("deflection[{i}]"), "deflections must increase")
                            );
                        }
                    }
                    if f[0] != 0.0 {
                        return Err(e.error(
                            "force[0]",
                            "the force at the clearance (the first deflection) must be 0",
                        ));
                    }
                    Element::BumpStop {
                        name: el.name.clone(),
                        a,
                        b,
                        axis: *axis,
                        curve: StopCurve {
                            deflection: d,
                            force: f,
                        },
                    }
                }
            };
            elements.push(element);
        }
        // Traction.
        let traction = match &self.traction {
            None => None,
            Some(t) => Some(build_traction(&mut e, t, &body_index, &mut bodies)?),
        };
        for b in &bodies {
            if matches!(b.kind, BodyKind::Spin { ratio } if ratio.is_nan()) {
                return Err(CarFileError {
                    file: self.file.clone(),
                    entry: format!("body \"{}\"", b.name),
                    field: Some("kind".into()),
                    message:
                        "a spin body (rotor, pinion) must belong to a drive in [[traction.drives]]"
                            .into(),
                });
            }
        }
        let spec = CarSpec {
            name: self.name.clone(),
            bodies,
            elements,
            coupler,
            wheel_radius,
            track,
            traction,
        };
        check_held(&self.file, &spec)?;
        Ok(BuiltCar { spec, parameters })
    }
}

/// Nominal longitudinal place of a point (its carrier's place plus the offset).
fn place(bodies: &[Body], p: &Point) -> f64 {
    match bodies[p.body].kind {
        BodyKind::AxleBox { wheelset, .. } => bodies[wheelset].longitudinal + p.offset[0],
        _ => bodies[p.body].longitudinal + p.offset[0],
    }
}
