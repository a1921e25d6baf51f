//! Expressions over the parameters: tokens, precedence, dimensions; a number with a unit
//! is read as one value.

use super::*;
use std::f64::consts::PI;

/// Gravitational acceleration of the constant `g` (m/s²), as [`crate::car::GRAVITY`].
const G: f64 = crate::car::GRAVITY;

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
