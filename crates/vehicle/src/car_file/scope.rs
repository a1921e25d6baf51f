//! Evaluating a car file's values: its parameters (lazily, in any order, with overrides
//! and their ranges) and the expressions of the fields, with a did-you-mean for unknown
//! names.

use super::*;
use crate::quantity::Quantity;
use std::collections::HashMap;

/// Evaluates the parameters of a car file lazily, in any order, with overrides.
pub(super) struct Scope<'a> {
    file: &'a CarFile,
    index: HashMap<&'a str, usize>,
    /// None: not yet evaluated; Some(Err) while being evaluated (a cycle).
    done: Vec<Option<Result<Quantity, ()>>>,
    overrides: HashMap<&'a str, f64>,
}

impl<'a> Scope<'a> {
    pub(super) fn new(
        file: &'a CarFile,
        overrides: &'a [(String, f64)],
    ) -> Result<Self, CarFileError> {
        let mut index = HashMap::new();
        for (i, p) in file.parameters.iter().enumerate() {
            index.insert(p.name.as_str(), i);
        }
        let mut map = HashMap::new();
        for (name, v) in overrides {
            let Some(&i) = index.get(name.as_str()) else {
                return Err(CarFileError {
                    file: file.file.clone(),
                    entry: format!("parameter \"{name}\""),
                    field: None,
                    message: format!("unknown parameter{}", closest(name, file)),
                });
            };
            check_range(&file.parameters[i], *v).map_err(|m| CarFileError {
                file: file.file.clone(),
                entry: format!("parameter \"{name}\""),
                field: Some("value".into()),
                message: format!("override {v}: {m}"),
            })?;
            map.insert(name.as_str(), *v);
        }
        Ok(Self {
            file,
            index,
            done: vec![None; file.parameters.len()],
            overrides: map,
        })
    }

    pub(super) fn parameter(&mut self, i: usize) -> Result<Quantity, String> {
        match self.done[i] {
            Some(Ok(q)) => return Ok(q),
            Some(Err(())) => {
                return Err(format!(
                    "parameter `{}` depends on itself",
                    self.file.parameters[i].name
                ))
            }
            None => {}
        }
        self.done[i] = Some(Err(()));
        let p = &self.file.parameters[i];
        let unit = quantity::parse_unit(&p.unit).map_err(|e| format!("`{}`: {e}", p.name))?;
        let q = if let Some(&v) = self.overrides.get(p.name.as_str()) {
            Quantity {
                value: v,
                dim: Some(unit.dim),
            }
        } else {
            match &p.value {
                Value::Number(v) => Quantity {
                    value: unit.to_si(*v),
                    dim: Some(unit.dim),
                },
                Value::Text(t) => {
                    let q = quantity::evaluate(t, &mut |n| self.lookup(n))
                        .map_err(|e| format!("`{}`: {e}", p.name))?;
                    match q.dim {
                        // A bare number in the parameter's unit.
                        None => Quantity {
                            value: unit.to_si(q.value),
                            dim: Some(unit.dim),
                        },
                        Some(d) if p.unit.is_empty() || d == unit.dim => Quantity {
                            value: q.value,
                            dim: Some(d),
                        },
                        Some(d) => {
                            return Err(format!(
                                "`{}` = {t} is in {}, its unit `{}` is {}",
                                p.name,
                                quantity::dim_name(d),
                                p.unit,
                                quantity::dim_name(unit.dim)
                            ))
                        }
                    }
                }
            }
        };
        check_range(p, q.value).map_err(|m| format!("`{}` = {}: {m}", p.name, q.value))?;
        self.done[i] = Some(Ok(q));
        Ok(q)
    }

    fn lookup(&mut self, name: &str) -> Result<Quantity, String> {
        match self.index.get(name) {
            Some(&i) => self.parameter(i),
            None => Err(format!(
                "`{name}` is not a parameter of this file{}",
                closest(name, self.file)
            )),
        }
    }

    /// Evaluates `v` for a field of dimension `dim`.
    pub(super) fn eval(&mut self, v: &Value, dim: Dim) -> Result<f64, String> {
        let q = match v {
            Value::Number(x) => return Ok(*x),
            Value::Text(t) => quantity::evaluate(t, &mut |n| self.lookup(n))?,
        };
        match q.dim {
            Some(d) if d != dim => Err(format!(
                "`{}` is in {}, the field takes {}",
                text(v),
                quantity::dim_name(d),
                quantity::dim_name(dim)
            )),
            _ => Ok(q.value),
        }
    }
}

pub(super) fn text(v: &Value) -> String {
    match v {
        Value::Number(x) => format!("{x:?}"),
        Value::Text(t) => t.clone(),
    }
}

/// ` (did you mean `x`?)` for the parameter nearest to `name`, if one is near.
fn closest(name: &str, file: &CarFile) -> String {
    let best = file
        .parameters
        .iter()
        .map(|p| (edit_distance(name, &p.name), &p.name))
        .min();
    match best {
        Some((d, n)) if d <= 2.max(name.len() / 4) => format!(" (did you mean `{n}`?)"),
        _ if file.parameters.is_empty() => " (the file has no [parameters])".into(),
        _ => String::new(),
    }
}

/// Levenshtein distance of two names.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != *cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

fn check_range(p: &Parameter, v: f64) -> Result<(), String> {
    let ok = v.is_finite()
        && match p.range {
            Range::Any => true,
            Range::Positive => v > 0.0,
            Range::NonNegative => v >= 0.0,
        };
    if ok {
        Ok(())
    } else {
        let rule = match p.range {
            Range::Any => "finite",
            Range::Positive => "finite and > 0",
            Range::NonNegative => "finite and >= 0",
        };
        Err(format!("must be {rule}"))
    }
}
