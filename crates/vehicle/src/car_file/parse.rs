//! Reading a car file's TOML into its entries, refusing unknown keys and wrong types.

use super::render::quoted;
use super::*;

/// Reads the keys of one TOML table, refusing unknown ones.
struct Fields<'a> {
    file: &'a str,
    entry: String,
    table: &'a toml::Table,
    allowed: Vec<&'static str>,
}

impl<'a> Fields<'a> {
    fn new(file: &'a str, entry: String, table: &'a toml::Table) -> Self {
        Self {
            file,
            entry,
            table,
            allowed: Vec::new(),
        }
    }

    fn error(&self, field: Option<&str>, message: impl Into<String>) -> CarFileError {
        CarFileError {
            file: self.file.to_string(),
            entry: self.entry.clone(),
            field: field.map(str::to_string),
            message: message.into(),
        }
    }

    fn get(&mut self, key: &'static str) -> Option<&'a toml::Value> {
        self.allowed.push(key);
        self.table.get(key)
    }

    fn required(&mut self, key: &'static str) -> Result<&'a toml::Value, CarFileError> {
        self.get(key)
            .ok_or_else(|| self.error(Some(key), "missing (required)"))
    }

    fn string(&mut self, key: &'static str) -> Result<String, CarFileError> {
        let v = self.required(key)?;
        v.as_str()
            .map(str::to_string)
            .ok_or_else(|| self.error(Some(key), format!("must be a string, not {}", kind(v))))
    }

    fn optional_string(&mut self, key: &'static str) -> Result<Option<String>, CarFileError> {
        match self.get(key) {
            None => Ok(None),
            Some(v) => v
                .as_str()
                .map(|s| Some(s.to_string()))
                .ok_or_else(|| self.error(Some(key), format!("must be a string, not {}", kind(v)))),
        }
    }

    fn value(&mut self, key: &'static str) -> Result<Value, CarFileError> {
        let v = self.required(key)?;
        to_value(v).map_err(|m| self.error(Some(key), m))
    }

    fn value_or(&mut self, key: &'static str, default: f64) -> Result<Value, CarFileError> {
        match self.get(key) {
            None => Ok(Value::Number(default)),
            Some(v) => to_value(v).map_err(|m| self.error(Some(key), m)),
        }
    }

    fn values(&mut self, key: &'static str, n: Option<usize>) -> Result<Vec<Value>, CarFileError> {
        let v = self.required(key)?;
        let arr = v
            .as_array()
            .ok_or_else(|| self.error(Some(key), format!("must be an array, not {}", kind(v))))?;
        if let Some(n) = n {
            if arr.len() != n {
                return Err(self.error(
                    Some(key),
                    format!("must have {n} entries, has {}", arr.len()),
                ));
            }
        }
        arr.iter()
            .enumerate()
            .map(|(i, x)| to_value(x).map_err(|m| self.error(Some(&format!("{key}[{i}]")), m)))
            .collect()
    }

    fn triple(
        &mut self,
        key: &'static str,
        default: Option<f64>,
    ) -> Result<[Value; 3], CarFileError> {
        if self.table.get(key).is_none() {
            if let Some(d) = default {
                self.allowed.push(key);
                return Ok([Value::Number(d), Value::Number(d), Value::Number(d)]);
            }
        }
        let v = self.values(key, Some(3))?;
        Ok([v[0].clone(), v[1].clone(), v[2].clone()])
    }

    fn table(&mut self, key: &'static str) -> Result<Option<&'a toml::Table>, CarFileError> {
        match self.get(key) {
            None => Ok(None),
            Some(toml::Value::Table(t)) => Ok(Some(t)),
            Some(v) => Err(self.error(Some(key), format!("must be a table, not {}", kind(v)))),
        }
    }

    fn finish(self) -> Result<(), CarFileError> {
        for key in self.table.keys() {
            if !self.allowed.contains(&key.as_str()) {
                return Err(self.error(
                    Some(key),
                    format!("unknown field (known: {})", self.allowed.join(", ")),
                ));
            }
        }
        Ok(())
    }
}

fn kind(v: &toml::Value) -> &'static str {
    match v {
        toml::Value::String(_) => "a string",
        toml::Value::Integer(_) => "an integer",
        toml::Value::Float(_) => "a number",
        toml::Value::Boolean(_) => "a boolean",
        toml::Value::Datetime(_) => "a date",
        toml::Value::Array(_) => "an array",
        toml::Value::Table(_) => "a table",
    }
}

fn describe(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => quoted(s),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Float(f) => f.to_string(),
        other => kind(other).to_string(),
    }
}

fn to_value(v: &toml::Value) -> Result<Value, String> {
    match v {
        toml::Value::Integer(i) => Ok(Value::Number(*i as f64)),
        toml::Value::Float(f) if f.is_finite() => Ok(Value::Number(*f)),
        toml::Value::Float(f) => Err(format!("{f} is not finite")),
        toml::Value::String(s) => Ok(Value::Text(s.clone())),
        other => Err(format!(
            "must be a number or a text (\"20 mm\", an expression), not {}",
            kind(other)
        )),
    }
}

fn entry_name(what: &str, t: &toml::Table, i: usize) -> String {
    match t.get("name").and_then(|v| v.as_str()) {
        Some(n) => format!("{what} \"{n}\""),
        None => format!("{what} [{i}]"),
    }
}

fn tables<'a>(
    file: &str,
    v: Option<&'a toml::Value>,
    key: &str,
) -> Result<Vec<&'a toml::Table>, CarFileError> {
    let Some(v) = v else {
        return Ok(Vec::new());
    };
    let arr = v.as_array().ok_or_else(|| CarFileError {
        file: file.to_string(),
        entry: "document".into(),
        field: Some(key.to_string()),
        message: format!("must be an array of tables ([[{key}]]), not {}", kind(v)),
    })?;
    arr.iter()
        .enumerate()
        .map(|(i, x)| {
            x.as_table().ok_or_else(|| CarFileError {
                file: file.to_string(),
                entry: format!("{key}[{i}]"),
                field: None,
                message: format!("must be a table, not {}", kind(x)),
            })
        })
        .collect()
}

fn point(f: &mut Fields<'_>, key: &'static str) -> Result<PointEntry, CarFileError> {
    let v = f.required(key)?;
    let t = v.as_table().ok_or_else(|| {
        f.error(
            Some(key),
            format!(
                "must be a table {{ body = \"...\", at = [x, y, z] }}, not {}",
                kind(v)
            ),
        )
    })?;
    let mut p = Fields::new(f.file, f.entry.clone(), t);
    let body = p.string("body").map_err(|e| prefix_field(e, key))?;
    let at = p
        .triple("at", Some(0.0))
        .map_err(|e| prefix_field(e, key))?;
    p.finish().map_err(|e| prefix_field(e, key))?;
    Ok(PointEntry { body, at })
}

fn prefix_field(mut e: CarFileError, key: &str) -> CarFileError {
    e.field = Some(match e.field {
        Some(f) => format!("{key}.{f}"),
        None => key.to_string(),
    });
    e
}

fn axis(f: &mut Fields<'_>) -> Result<usize, CarFileError> {
    let s = f.string("axis")?;
    AXES.iter().position(|a| *a == s).ok_or_else(|| {
        f.error(
            Some("axis"),
            format!("`{s}`: must be \"x\", \"y\" or \"z\""),
        )
    })
}

fn named_values<const N: usize>(
    f: &mut Fields<'_>,
    names: &[(&'static str, Dim); N],
) -> Result<[Value; N], CarFileError> {
    let mut out: [Value; N] = std::array::from_fn(|_| Value::Number(0.0));
    for (slot, (name, _)) in out.iter_mut().zip(names) {
        *slot = f.value(name)?;
    }
    Ok(out)
}

impl CarFile {
    /// Reads a car file's `text`; `file` names it in errors. Checks the document's form
    /// (known keys, types); [`Self::build`] checks the model.
    pub fn parse(text: &str, file: &str) -> Result<Self, CarFileError> {
        let doc: toml::Table = text.parse().map_err(|e: toml::de::Error| CarFileError {
            file: file.to_string(),
            entry: "document".into(),
            field: None,
            message: format!("not valid TOML: {}", e.to_string().trim_end()),
        })?;
        let mut top = Fields::new(file, "document".into(), &doc);
        match top.get("format") {
            Some(toml::Value::Integer(FORMAT)) => {}
            Some(v) => {
                return Err(top.error(
                    Some("format"),
                    format!(
                        "{}: this railwear reads car files of format {FORMAT}",
                        describe(v)
                    ),
                ))
            }
            None => {
                return Err(top.error(Some("format"), format!("missing: write format = {FORMAT}")))
            }
        }
        let name = top.string("name")?;
        let description = top.optional_string("description")?;
        let wheel_radius = top.value("wheel_radius")?;
        let mut parameters = Vec::new();
        if let Some(t) = top.table("parameters")? {
            for (key, v) in t {
                parameters.push(parameter(file, key, v)?);
            }
        }
        let track = {
            let t = top.table("track")?.ok_or_else(|| {
                top.error(
                    Some("track"),
                    "missing: the rail support [track] mass, stiffness, damping",
                )
            })?;
            let mut f = Fields::new(file, "track".into(), t);
            let v = [f.value("mass")?, f.value("stiffness")?, f.value("damping")?];
            f.finish()?;
            v
        };
        let coupler = match top.table("coupler")? {
            None => None,
            Some(t) => {
                let mut f = Fields::new(file, "coupler".into(), t);
                let v = [f.value("k")?, f.value("c")?];
                f.finish()?;
                Some(v)
            }
        };
        let mut bodies = Vec::new();
        for (i, t) in tables(file, top.get("bodies"), "bodies")?
            .into_iter()
            .enumerate()
        {
            bodies.push(body(file, t, i)?);
        }
        let mut elements = Vec::new();
        for (i, t) in tables(file, top.get("elements"), "elements")?
            .into_iter()
            .enumerate()
        {
            elements.push(element(file, t, i)?);
        }
        let traction = match top.table("traction")? {
            None => None,
            Some(t) => Some(traction(file, t)?),
        };
        top.finish()?;
        Ok(Self {
            file: file.to_string(),
            name,
            description,
            wheel_radius,
            parameters,
            track,
            coupler,
            bodies,
            elements,
            traction,
        })
    }
}

fn parameter(file: &str, key: &str, v: &toml::Value) -> Result<Parameter, CarFileError> {
    let entry = format!("parameter \"{key}\"");
    let t = v.as_table().ok_or_else(|| CarFileError {
        file: file.to_string(),
        entry: entry.clone(),
        field: None,
        message: format!(
            "must be a table {{ value = ..., unit = \"...\", source = \"...\" }}, not {}",
            kind(v)
        ),
    })?;
    if !key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        || key.starts_with(|c: char| c.is_ascii_digit())
        || matches!(key, "pi" | "g")
    {
        return Err(CarFileError {
            file: file.to_string(),
            entry,
            field: None,
            message: "a parameter name is letters, digits and `_`, not starting with a digit, \
                      and not `pi` or `g`"
                .into(),
        });
    }
    let mut f = Fields::new(file, entry, t);
    let value = f.value("value")?;
    let unit = f.optional_string("unit")?.unwrap_or_default();
    if let Err(m) = quantity::parse_unit(&unit) {
        return Err(f.error(Some("unit"), m));
    }
    let range = match f.optional_string("range")?.as_deref() {
        None | Some("any") => Range::Any,
        Some("positive") => Range::Positive,
        Some("non-negative") => Range::NonNegative,
        Some(other) => {
            return Err(f.error(
                Some("range"),
                format!("`{other}`: must be \"any\", \"positive\" or \"non-negative\""),
            ))
        }
    };
    let source = f.string("source")?;
    f.finish()?;
    Ok(Parameter {
        name: key.to_string(),
        value,
        unit,
        range,
        source,
    })
}

fn body(file: &str, t: &toml::Table, i: usize) -> Result<BodyEntry, CarFileError> {
    let mut f = Fields::new(file, entry_name("body", t, i), t);
    let name = f.string("name")?;
    let kind_text = f.string("kind")?;
    let kind = match kind_text.as_str() {
        "rigid" => BodyKindEntry::Rigid,
        "wheelset" => BodyKindEntry::Wheelset,
        "axle_box" => BodyKindEntry::AxleBox {
            wheelset: f.string("wheelset")?,
            lateral: f.value("lateral")?,
        },
        "spin" => BodyKindEntry::Spin,
        other => {
            return Err(f.error(
                Some("kind"),
                format!("`{other}`: must be \"rigid\", \"wheelset\", \"axle_box\" or \"spin\""),
            ))
        }
    };
    let one_dof = matches!(kind, BodyKindEntry::AxleBox { .. } | BodyKindEntry::Spin);
    let mass = if one_dof {
        f.value_or("mass", 0.0)?
    } else {
        f.value("mass")?
    };
    let inertia = if one_dof {
        match f.required("inertia")? {
            toml::Value::Array(_) => {
                return Err(f.error(
                    Some("inertia"),
                    "a 1-DOF body takes one inertia, about the axle",
                ))
            }
            v => vec![to_value(v).map_err(|m| f.error(Some("inertia"), m))?],
        }
    } else {
        f.values("inertia", Some(3))?
    };
    let x = f.value("x")?;
    let height = f.value("height")?;
    let source = f.optional_string("source")?;
    f.finish()?;
    Ok(BodyEntry {
        name,
        kind,
        mass,
        inertia,
        x,
        height,
        source,
    })
}

fn element(file: &str, t: &toml::Table, i: usize) -> Result<ElementEntry, CarFileError> {
    let mut f = Fields::new(file, entry_name("element", t, i), t);
    let name = f.string("name")?;
    let kind_text = f.string("type")?;
    let a = point(&mut f, "a")?;
    let b = point(&mut f, "b")?;
    let kind = match kind_text.as_str() {
        "spring" => ElementKind::Spring {
            k: f.triple("k", Some(0.0))?,
            c: f.triple("c", Some(0.0))?,
            preload: f.triple("preload", Some(0.0))?,
            k_rot: f.triple("k_rot", Some(0.0))?,
        },
        "damper" => ElementKind::Damper {
            axis: axis(&mut f)?,
            c1: f.value("c1")?,
            knee: f.value("knee")?,
            c2: f.value("c2")?,
            k_series: f.value("k_series")?,
        },
        "bump_stop" => ElementKind::BumpStop {
            axis: axis(&mut f)?,
            deflection: f.values("deflection", None)?,
            force: f.values("force", None)?,
        },
        other => {
            return Err(f.error(
                Some("type"),
                format!("`{other}`: must be \"spring\", \"damper\" or \"bump_stop\""),
            ))
        }
    };
    let source = f.optional_string("source")?;
    f.finish()?;
    Ok(ElementEntry {
        name,
        a,
        b,
        kind,
        source,
    })
}

fn traction(file: &str, t: &toml::Table) -> Result<TractionEntry, CarFileError> {
    let mut top = Fields::new(file, "traction".into(), t);
    let resistance = {
        let v = top.values("resistance", Some(3))?;
        [v[0].clone(), v[1].clone(), v[2].clone()]
    };
    let sub = |top: &mut Fields<'_>, key: &'static str| -> Result<toml::Table, CarFileError> {
        top.table(key)?
            .cloned()
            .ok_or_else(|| top.error(Some(key), format!("missing: [traction.{key}]")))
    };
    let (ct, mt, kt, gt, st) = (
        sub(&mut top, "controller")?,
        sub(&mut top, "motor")?,
        sub(&mut top, "coupling")?,
        sub(&mut top, "gear")?,
        sub(&mut top, "mesh")?,
    );
    fn read<'a>(file: &'a str, name: &str, t: &'a toml::Table) -> Fields<'a> {
        Fields::new(file, format!("traction.{name}"), t)
    }
    let mut f = read(file, "controller", &ct);
    let controller = named_values(&mut f, &CONTROLLER_FIELDS)?;
    f.finish()?;
    let mut f = read(file, "motor", &mt);
    let motor = named_values(&mut f, &MOTOR_FIELDS)?;
    f.finish()?;
    let mut f = read(file, "coupling", &kt);
    let coupling = named_values(&mut f, &COUPLING_FIELDS)?;
    f.finish()?;
    let mut f = read(file, "gear", &gt);
    let mut teeth = [0i32; 2];
    for (slot, key) in teeth.iter_mut().zip(["z1", "z2"]) {
        let v = f.required(key)?;
        *slot = v
            .as_integer()
            .and_then(|z| i32::try_from(z).ok())
            .filter(|z| *z > 0)
            .ok_or_else(|| {
                f.error(
                    Some(key),
                    format!(
                        "must be a positive whole number of teeth, not {}",
                        describe(v)
                    ),
                )
            })?;
    }
    let gear = named_values(&mut f, &GEAR_FIELDS)?;
    f.finish()?;
    let mut f = read(file, "mesh", &st);
    let mesh = named_values(&mut f, &MESH_FIELDS)?;
    f.finish()?;
    let mut drives = Vec::new();
    for (i, d) in tables(file, top.get("drives"), "traction.drives")?
        .into_iter()
        .enumerate()
    {
        let mut f = Fields::new(file, format!("traction.drives[{i}]"), d);
        drives.push(DriveEntry {
            wheelset: f.string("wheelset")?,
            rotor: f.string("rotor")?,
            pinion: f.string("pinion")?,
            gearbox: f.string("gearbox")?,
            motor_housing: f.string("motor_housing")?,
        });
        f.finish()?;
    }
    if drives.is_empty() {
        return Err(top.error(
            Some("drives"),
            "a traction needs at least one [[traction.drives]]",
        ));
    }
    let source = top.optional_string("source")?;
    top.finish()?;
    Ok(TractionEntry {
        resistance,
        controller,
        motor,
        coupling,
        teeth,
        gear,
        mesh,
        drives,
        source,
    })
}
