//! Units: the symbols a car file may use, their factors to SI and their dimensions.

use super::*;
use std::f64::consts::PI;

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
#[cfg(test)]
mod tests {
    use super::*;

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
}
