//! Quantities of the car files: numbers with a unit, and arithmetic expressions over
//! named parameters, checked for their dimension.
//!
//! A value is a plain number (SI units), a number with a unit (`"20 mm"`, `"1.2 MN/m"`,
//! `"20 deg"`) or an expression (`"-(carbody_mass * g / 8 + frame_mass * g / 4)"`) of
//! numbers, parameter names and the constants `pi` and `g` (9.81 m/s²) with `+ - * /`
//! and parentheses, evaluated left to right in the usual precedence (so the operations
//! are those of the same formula in code, bit for bit). Dimensions are exponents of
//! kg, m and s (radians count as 1). A bare number is dimensionless in `*` and `/` and
//! takes the other side's dimension in `+` and `-`, so `h_axle - 0.1` stays a length.

use std::f64::consts::PI;

/// Exponents of kg, m, s.
pub type Dim = [i8; 3];

/// Dimensionless.
pub const ONE: Dim = [0, 0, 0];
/// Mass (kg).
pub const MASS: Dim = [1, 0, 0];
/// Length (m).
pub const LENGTH: Dim = [0, 1, 0];
/// Moment of inertia (kg m²).
pub const INERTIA: Dim = [1, 2, 0];
/// Force (N).
pub const FORCE: Dim = [1, 1, -2];
/// Stiffness (N/m).
pub const STIFFNESS: Dim = [1, 0, -2];
/// Damping (N s/m).
pub const DAMPING: Dim = [1, 0, -1];
/// Speed (m/s).
pub const SPEED: Dim = [0, 1, -1];
/// Torsional stiffness, torque, energy (N m/rad = N m = J).
pub const TORQUE: Dim = [1, 2, -2];
/// Torsional damping (N m s/rad).
pub const TORSIONAL_DAMPING: Dim = [1, 2, -1];
/// Power (W).
pub const POWER: Dim = [1, 2, -3];
/// Angular speed (rad/s).
pub const ANGULAR_SPEED: Dim = [0, 0, -1];
/// Pressure, elastic modulus (Pa).
pub const PRESSURE: Dim = [1, -1, -2];
/// Time (s).
pub const TIME: Dim = [0, 0, 1];
/// Gain of a speed controller, torque per speed (N m per m/s = N s).
pub const TORQUE_PER_SPEED: Dim = [1, 1, -1];
/// Integral gain of a speed controller (N m per m/s per s = N).
pub const TORQUE_PER_DISTANCE: Dim = FORCE;
/// Running-resistance coefficient of v (N s/m).
pub const RESISTANCE_LINEAR: Dim = DAMPING;
/// Running-resistance coefficient of v² (N s²/m², kg/m).
pub const RESISTANCE_QUADRATIC: Dim = [1, -1, 0];

/// Gravitational acceleration of the constant `g` (m/s²), as [`crate::car::GRAVITY`].
const G: f64 = crate::car::GRAVITY;

/// A value with its dimension; `None` for a bare number, whose dimension adapts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quantity {
    /// Value in SI units.
    pub value: f64,
    /// Dimension, or `None` for a bare number.
    pub dim: Option<Dim>,
}

/// The SI name of a dimension, with the usual unit where there is one.
pub fn dim_name(d: Dim) -> String {
    let named: [(Dim, &str); 17] = [
        (ONE, "1 (dimensionless, or rad)"),
        (MASS, "kg"),
        (LENGTH, "m"),
        (INERTIA, "kg m2"),
        (FORCE, "N"),
        (STIFFNESS, "N/m"),
        (DAMPING, "N s/m"),
        (SPEED, "m/s"),
        (TORQUE, "N m (N m/rad, J)"),
        (TORSIONAL_DAMPING, "N m s/rad"),
        (POWER, "W"),
        (ANGULAR_SPEED, "rad/s"),
        (PRESSURE, "Pa"),
        (TIME, "s"),
        (TORQUE_PER_SPEED, "N s (N m per m/s)"),
        (RESISTANCE_QUADRATIC, "kg/m (N s2/m2)"),
        ([0, 1, -2], "m/s2"),
    ];
    if let Some((_, n)) = named.iter().find(|(k, _)| *k == d) {
        return (*n).to_string();
    }
    let mut parts = Vec::new();
    for (e, s) in d.iter().zip(["kg", "m", "s"]) {
        match e {
            0 => {}
            1 => parts.push(s.to_string()),
            _ => parts.push(format!("{s}^{e}")),
        }
    }
    parts.join(" ")
}

/// A unit symbol: factor to SI as `value * mul / div` (so that mm, km/h and deg convert
/// with one rounding each), and its dimension.
struct Symbol {
    name: &'static str,
    mul: f64,
    div: f64,
    dim: Dim,
}

const SYMBOLS: &[Symbol] = &[
    Symbol {
        name: "m",
        mul: 1.0,
        div: 1.0,
        dim: LENGTH,
    },
    Symbol {
        name: "mm",
        mul: 1.0,
        div: 1e3,
        dim: LENGTH,
    },
    Symbol {
        name: "cm",
        mul: 1.0,
        div: 1e2,
        dim: LENGTH,
    },
    Symbol {
        name: "km",
        mul: 1e3,
        div: 1.0,
        dim: LENGTH,
    },
    Symbol {
        name: "kg",
        mul: 1.0,
        div: 1.0,
        dim: MASS,
    },
    Symbol {
        name: "t",
        mul: 1e3,
        div: 1.0,
        dim: MASS,
    },
    Symbol {
        name: "s",
        mul: 1.0,
        div: 1.0,
        dim: TIME,
    },
    Symbol {
        name: "ms",
        mul: 1.0,
        div: 1e3,
        dim: TIME,
    },
    Symbol {
        name: "min",
        mul: 60.0,
        div: 1.0,
        dim: TIME,
    },
    Symbol {
        name: "h",
        mul: 3600.0,
        div: 1.0,
        dim: TIME,
    },
    Symbol {
        name: "N",
        mul: 1.0,
        div: 1.0,
        dim: FORCE,
    },
    Symbol {
        name: "kN",
        mul: 1e3,
        div: 1.0,
        dim: FORCE,
    },
    Symbol {
        name: "MN",
        mul: 1e6,
        div: 1.0,
        dim: FORCE,
    },
    Symbol {
        name: "Pa",
        mul: 1.0,
        div: 1.0,
        dim: PRESSURE,
    },
    Symbol {
        name: "kPa",
        mul: 1e3,
        div: 1.0,
        dim: PRESSURE,
    },
    Symbol {
        name: "MPa",
        mul: 1e6,
        div: 1.0,
        dim: PRESSURE,
    },
    Symbol {
        name: "GPa",
        mul: 1e9,
        div: 1.0,
        dim: PRESSURE,
    },
    Symbol {
        name: "J",
        mul: 1.0,
        div: 1.0,
        dim: TORQUE,
    },
    Symbol {
        name: "W",
        mul: 1.0,
        div: 1.0,
        dim: POWER,
    },
    Symbol {
        name: "kW",
        mul: 1e3,
        div: 1.0,
        dim: POWER,
    },
    Symbol {
        name: "MW",
        mul: 1e6,
        div: 1.0,
        dim: POWER,
    },
    Symbol {
        name: "Hz",
        mul: 1.0,
        div: 1.0,
        dim: ANGULAR_SPEED,
    },
    Symbol {
        name: "rad",
        mul: 1.0,
        div: 1.0,
        dim: ONE,
    },
    Symbol {
        name: "mrad",
        mul: 1.0,
        div: 1e3,
        dim: ONE,
    },
    Symbol {
        name: "deg",
        mul: PI / 180.0,
        div: 1.0,
        dim: ONE,
    },
    Symbol {
        name: "rpm",
        mul: 2.0 * PI,
        div: 60.0,
        dim: ANGULAR_SPEED,
    },
    Symbol {
        name: "1",
        mul: 1.0,
        div: 1.0,
        dim: ONE,
    },
    Symbol {
        name: "-",
        mul: 1.0,
        div: 1.0,
        dim: ONE,
    },
];

/// The symbols a unit may use, for messages.
pub fn unit_symbols() -> String {
    SYMBOLS
        .iter()
        .map(|s| s.name)
        .filter(|n| *n != "-")
        .collect::<Vec<_>>()
        .join(", ")
}

/// A parsed unit: `value * mul / div` is SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    mul: f64,
    div: f64,
    /// Dimension.
    pub dim: Dim,
}

impl Unit {
    /// `value` in this unit, in SI.
    pub fn to_si(&self, value: f64) -> f64 {
        if self.mul == 1.0 && self.div == 1.0 {
            value
        } else {
            value * self.mul / self.div
        }
    }

    /// An SI `value` in this unit.
    pub fn from_si(&self, value: f64) -> f64 {
        if self.mul == 1.0 && self.div == 1.0 {
            value
        } else {
            value * self.div / self.mul
        }
    }
}

/// Parses a unit such as `"N s/m"`, `"kN/mm"`, `"kg m2"`, `"m/s^2"`, `"km/h"`: symbols
/// separated by spaces or `*`, each with an optional integer exponent (`m2`, `m^2`,
/// `s-1`); everything after one `/` is in the denominator. `""`, `"1"` and `"-"` are
/// dimensionless.
pub fn parse_unit(text: &str) -> Result<Unit, String> {
    let t = text.trim();
    let mut unit = Unit {
        mul: 1.0,
        div: 1.0,
        dim: ONE,
    };
    if t.is_empty() {
        return Ok(unit);
    }
    let (num, den) = match t.split_once('/') {
        Some((n, d)) => (n, Some(d)),
        None => (t, None),
    };
    if den.is_some_and(|d| d.contains('/')) {
        return Err(format!("unit `{t}`: at most one `/`"));
    }
    for (part, sign) in [(num, 1i8), (den.unwrap_or(""), -1i8)] {
        for term in part.split([' ', '*', '.']).filter(|s| !s.is_empty()) {
            let (sym, power) = split_power(term).ok_or_else(|| bad_unit(t, term))?;
            let s = SYMBOLS
                .iter()
                .find(|s| s.name == sym)
                .ok_or_else(|| bad_unit(t, term))?;
            let p = power * sign;
            let (m, d) = if p > 0 {
                (s.mul.powi(p.into()), s.div.powi(p.into()))
            } else {
                (s.div.powi((-p).into()), s.mul.powi((-p).into()))
            };
            unit.mul *= m;
            unit.div *= d;
            for k in 0..3 {
                unit.dim[k] += s.dim[k] * p;
            }
        }
    }
    Ok(unit)
}

fn bad_unit(unit: &str, term: &str) -> String {
    format!(
        "unit `{unit}`: `{term}` is not a unit (known: {}; exponents as m2 or m^2)",
        unit_symbols()
    )
}

/// Splits `m2`, `m^2`, `s-1`, `s^-2` into the symbol and its power (1 when none).
fn split_power(term: &str) -> Option<(&str, i8)> {
    let t = term.trim_end_matches(|c: char| c.is_ascii_digit());
    let digits = &term[t.len()..];
    if digits.is_empty() || t == "1" || t.is_empty() {
        return Some((term, 1));
    }
    let (sym, neg) = match t.strip_suffix('-') {
        Some(s) => (s, true),
        None => (t, false),
    };
    let sym = sym.strip_suffix('^').unwrap_or(sym);
    let p: i8 = digits.parse().ok()?;
    if sym.is_empty() || p == 0 {
        return None;
    }
    Some((sym, if neg { -p } else { p }))
}

/// Tokens of an expression.
#[derive(Debug, Clone, PartialEq)]
enum Token {
    Number(f64),
    Name(String),
    Op(char),
}

fn tokenize(text: &str) -> Result<Vec<Token>, String> {
    let mut out = Vec::new();
    let chars: Vec<char> = text.chars().collect();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c.is_whitespace() {
            i += 1;
        } else if "+-*/()".contains(c) {
            out.push(Token::Op(c));
            i += 1;
        } else if c.is_ascii_digit() || c == '.' {
            let start = i;
            while i < chars.len() && (chars[i].is_ascii_digit() || chars[i] == '.') {
                i += 1;
            }
            // An exponent: e or E, an optional sign, digits.
            if i < chars.len() && (chars[i] == 'e' || chars[i] == 'E') {
                let mut j = i + 1;
                if j < chars.len() && (chars[j] == '+' || chars[j] == '-') {
                    j += 1;
                }
                if j < chars.len() && chars[j].is_ascii_digit() {
                    while j < chars.len() && chars[j].is_ascii_digit() {
                        j += 1;
                    }
                    i = j;
                }
            }
            let s: String = chars[start..i].iter().collect();
            let v: f64 = s.parse().map_err(|_| format!("`{s}` is not a number"))?;
            out.push(Token::Number(v));
        } else if c.is_alphabetic() || c == '_' {
            let start = i;
            while i < chars.len() && (chars[i].is_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            out.push(Token::Name(chars[start..i].iter().collect()));
        } else {
            return Err(format!("unexpected `{c}`"));
        }
    }
    Ok(out)
}

/// Evaluates a value written as text: `"<number> <unit>"` or an expression whose names
/// `lookup` resolves (parameters; `pi` and `g` are built in).
pub fn evaluate(
    text: &str,
    lookup: &mut dyn FnMut(&str) -> Result<Quantity, String>,
) -> Result<Quantity, String> {
    if let Some(q) = with_unit(text)? {
        return Ok(q);
    }
    let tokens = tokenize(text)?;
    if tokens.is_empty() {
        return Err("empty value".into());
    }
    let mut p = Parser {
        tokens: &tokens,
        at: 0,
        lookup,
    };
    let q = p.sum()?;
    if p.at != tokens.len() {
        return Err(format!("unexpected {:?} in `{text}`", tokens[p.at]));
    }
    if !q.value.is_finite() {
        return Err(format!("`{text}` is not finite ({})", q.value));
    }
    Ok(q)
}

/// `"20 mm"`-style text as a quantity; `None` when the text is not a number and a unit.
fn with_unit(text: &str) -> Result<Option<Quantity>, String> {
    let t = text.trim();
    let split = t
        .char_indices()
        .find(|&(i, c)| c.is_whitespace() || (c.is_alphabetic() && !is_exponent(t, i)))
        .map_or(t.len(), |(i, _)| i);
    let (num, rest) = t.split_at(split);
    let Ok(v) = num.parse::<f64>() else {
        return Ok(None);
    };
    let rest = rest.trim();
    if rest.is_empty() {
        return Ok(Some(Quantity {
            value: v,
            dim: None,
        }));
    }
    if rest.starts_with(['+', '-', '*', '/', '(', ')']) {
        return Ok(None);
    }
    match parse_unit(rest) {
        Ok(u) => Ok(Some(Quantity {
            value: u.to_si(v),
            dim: Some(u.dim),
        })),
        // A name after a number is an error of its own: `2 half_wheelbase` is neither.
        Err(e) if rest.split_whitespace().count() == 1 && rest.contains('_') => Err(format!(
            "`{t}`: a number followed by `{rest}`; write `*` to multiply ({e})"
        )),
        Err(e) => Err(e),
    }
}

/// Whether the `e`/`E` at byte `i` of `t` is a number's exponent.
fn is_exponent(t: &str, i: usize) -> bool {
    let b = t.as_bytes();
    (b[i] == b'e' || b[i] == b'E')
        && i > 0
        && (b[i - 1].is_ascii_digit() || b[i - 1] == b'.')
        && b.get(i + 1)
            .is_some_and(|&c| c.is_ascii_digit() || c == b'-' || c == b'+')
}

struct Parser<'a, 'b> {
    tokens: &'a [Token],
    at: usize,
    lookup: &'b mut dyn FnMut(&str) -> Result<Quantity, String>,
}

impl Parser<'_, '_> {
    fn peek(&self) -> Option<&Token> {
        self.tokens.get(self.at)
    }

    fn sum(&mut self) -> Result<Quantity, String> {
        let mut acc = self.product()?;
        while let Some(Token::Op(op @ ('+' | '-'))) = self.peek().cloned() {
            self.at += 1;
            let rhs = self.product()?;
            let dim = match (acc.dim, rhs.dim) {
                (None, d) | (d, None) => d,
                (Some(a), Some(b)) if a == b => Some(a),
                (Some(a), Some(b)) => {
                    return Err(format!(
                        "`{op}` of {} and {}: the dimensions differ",
                        dim_name(a),
                        dim_name(b)
                    ))
                }
            };
            let value = if op == '+' {
                acc.value + rhs.value
            } else {
                acc.value - rhs.value
            };
            acc = Quantity { value, dim };
        }
        Ok(acc)
    }

    fn product(&mut self) -> Result<Quantity, String> {
        let mut acc = self.unary()?;
        while let Some(Token::Op(op @ ('*' | '/'))) = self.peek().cloned() {
            self.at += 1;
            let rhs = self.unary()?;
            let sign = if op == '*' { 1 } else { -1 };
            let dim = match (acc.dim, rhs.dim) {
                (None, None) => None,
                (a, b) => {
                    let (a, b) = (a.unwrap_or(ONE), b.unwrap_or(ONE));
                    Some([a[0] + sign * b[0], a[1] + sign * b[1], a[2] + sign * b[2]])
                }
            };
            let value = if op == '*' {
                acc.value * rhs.value
            } else {
                acc.value / rhs.value
            };
            acc = Quantity { value, dim };
        }
        Ok(acc)
    }

    fn unary(&mut self) -> Result<Quantity, String> {
        match self.peek() {
            Some(Token::Op('-')) => {
                self.at += 1;
                let q = self.unary()?;
                Ok(Quantity {
                    value: -q.value,
                    dim: q.dim,
                })
            }
            Some(Token::Op('+')) => {
                self.at += 1;
                self.unary()
            }
            _ => self.primary(),
        }
    }

    fn primary(&mut self) -> Result<Quantity, String> {
        let token = self.peek().cloned();
        self.at += 1;
        match token {
            Some(Token::Number(v)) => Ok(Quantity {
                value: v,
                dim: None,
            }),
            Some(Token::Name(n)) => match n.as_str() {
                "pi" => Ok(Quantity {
                    value: PI,
                    dim: None,
                }),
                "g" => Ok(Quantity {
                    value: G,
                    dim: Some([0, 1, -2]),
                }),
                _ => (self.lookup)(&n),
            },
            Some(Token::Op('(')) => {
                let q = self.sum()?;
                match self.peek() {
                    Some(Token::Op(')')) => {
                        self.at += 1;
                        Ok(q)
                    }
                    _ => Err("missing `)`".into()),
                }
            }
            Some(t) => Err(format!("unexpected {t:?}")),
            None => Err("the expression ends early".into()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eval(text: &str) -> Result<Quantity, String> {
        evaluate(text, &mut |name| match name {
            "a" => Ok(Quantity {
                value: 8.75,
                dim: Some(LENGTH),
            }),
            "m" => Ok(Quantity {
                value: 2.0,
                dim: Some(MASS),
            }),
            _ => Err(format!("unknown `{name}`")),
        })
    }

    #[test]
    fn units_convert_and_carry_dimensions() {
        let u = parse_unit("kN/mm").unwrap();
        assert_eq!(u.dim, STIFFNESS);
        assert_eq!(u.to_si(1.2), 1.2e6);
        assert_eq!(parse_unit("N s/m").unwrap().dim, DAMPING);
        assert_eq!(parse_unit("N m/rad").unwrap().dim, TORQUE);
        assert_eq!(parse_unit("kg m2").unwrap().dim, INERTIA);
        assert_eq!(parse_unit("kg m^2").unwrap().dim, INERTIA);
        assert_eq!(parse_unit("m/s^2").unwrap().dim, [0, 1, -2]);
        assert_eq!(parse_unit("s-1").unwrap().dim, ANGULAR_SPEED);
        let kmh = parse_unit("km/h").unwrap();
        assert_eq!(kmh.dim, SPEED);
        assert!((kmh.to_si(300.0) - 300.0 / 3.6).abs() < 1e-13);
        // deg converts exactly as f64::to_radians does.
        assert_eq!(parse_unit("deg").unwrap().to_si(20.0), 20f64.to_radians());
        assert!(parse_unit("furlong").is_err());
        assert!(parse_unit("m/s/s").is_err());
        let mm = parse_unit("mm").unwrap();
        assert_eq!(mm.from_si(mm.to_si(12.5)), 12.5);
    }

    #[test]
    fn values_with_units_and_expressions() {
        assert_eq!(
            eval("20 mm").unwrap(),
            Quantity {
                value: 0.02,
                dim: Some(LENGTH)
            }
        );
        assert_eq!(eval("1.5e3").unwrap().value, 1500.0);
        assert_eq!(eval("2e-3 m").unwrap().value, 2e-3);
        // Precedence and left-to-right order, as the same formula in code.
        let q = eval("-(m * g / 8 + m * g / 4)").unwrap();
        assert_eq!(q.value, -(2.0 * G / 8.0 + 2.0 * G / 4.0));
        assert_eq!(q.dim, Some(FORCE));
        assert_eq!(eval("a - 1.25").unwrap().dim, Some(LENGTH));
        assert_eq!(eval("a * a").unwrap().dim, Some([0, 2, 0]));
        assert_eq!(eval("2 * (a + 1)").unwrap().value, 2.0 * (8.75 + 1.0));
        assert_eq!(eval("20 * (pi / 180)").unwrap().value, 20f64.to_radians());
        assert!(eval("a + m").unwrap_err().contains("dimensions differ"));
        assert!(eval("a +").is_err());
        assert!(eval("(a").is_err());
        assert!(eval("b").unwrap_err().contains("unknown `b`"));
        assert!(eval("1 / 0").is_err());
        assert!(eval("2 half_wheelbase").unwrap_err().contains("`*`"));
        assert!(eval("a $ 2").is_err());
    }
}
