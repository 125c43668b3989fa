//! `--vary NAME=SPEC`: which variable a study varies and over which values.
//!
//! `NAME` is `instance.variable`: a start value of an FMU (`controller.kb`) or a key of another
//! participant's table (`road.class`, `road.speed`). `SPEC` is a list (`A,B,C` or
//! `-15000,-7000`), a range with a count (`-15000:-1000:57`, both ends included) or a log
//! range (`1e3..1e5:log:20`). A grid takes the listed or counted values; a Latin hypercube or
//! random design samples a range as the interval it spans (the count may then be left out:
//! `-15000:-1000`) and a list as its levels.

use std::fmt;

use thiserror::Error;

/// One value of a varied variable.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Number(f64),
    /// A word that is no number (a road class `C`, an enumeration item).
    Text(String),
}

impl fmt::Display for Value {
    /// Numbers in the shortest decimal that reads back to the same `f64`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Number(v) => write!(f, "{v}"),
            Self::Text(t) => f.write_str(t),
        }
    }
}

impl Value {
    /// A number if the word reads as a finite one, else the word.
    pub fn parse(word: &str) -> Self {
        match word.parse::<f64>() {
            Ok(v) if v.is_finite() => Self::Number(v),
            _ => Self::Text(word.to_owned()),
        }
    }

    pub fn as_number(&self) -> Option<f64> {
        match self {
            Self::Number(v) => Some(*v),
            Self::Text(_) => None,
        }
    }
}

/// The values a SPEC stands for.
#[derive(Debug, Clone, PartialEq)]
pub enum Levels {
    /// Listed values, taken as they are.
    List(Vec<Value>),
    /// From `low` to `high` (either order); `count` evenly spaced values in a grid.
    Linear {
        low: f64,
        high: f64,
        count: Option<usize>,
    },
    /// From `low` to `high` evenly spaced in log scale (same sign, nonzero).
    Log {
        low: f64,
        high: f64,
        count: Option<usize>,
    },
}

/// One `--vary` argument.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// The instance (`controller`).
    pub instance: String,
    /// Its variable or key (`kb`).
    pub variable: String,
    pub levels: Levels,
    /// The argument as given, which identifies the study.
    pub written: String,
}

/// Why a `--vary` argument is not understood.
#[derive(Debug, Error, PartialEq)]
pub enum SpecError {
    #[error("--vary `{0}`: expected NAME=SPEC, e.g. controller.kb=-15000:-1000:57")]
    NoEquals(String),
    #[error("--vary `{0}`: NAME must be instance.variable, e.g. controller.kb or road.class")]
    BadName(String),
    #[error("--vary `{arg}`: `{word}` is not a number")]
    NotANumber { arg: String, word: String },
    #[error("--vary `{arg}`: the count `{word}` is not a whole number of at least 1")]
    BadCount { arg: String, word: String },
    #[error("--vary `{0}`: a log range needs two nonzero ends of the same sign")]
    BadLogRange(String),
    #[error("--vary `{0}`: the list has an empty value")]
    EmptyValue(String),
    #[error("--vary `{0}`: a grid needs the count of the range (LOW:HIGH:COUNT)")]
    GridNeedsCount(String),
}

impl Axis {
    /// Reads `NAME=SPEC`.
    pub fn parse(arg: &str) -> Result<Self, SpecError> {
        let (name, spec) = arg
            .split_once('=')
            .ok_or_else(|| SpecError::NoEquals(arg.to_owned()))?;
        let (instance, variable) = name
            .trim()
            .split_once('.')
            .filter(|(i, v)| !i.is_empty() && !v.is_empty())
            .ok_or_else(|| SpecError::BadName(arg.to_owned()))?;
        Ok(Self {
            instance: instance.to_owned(),
            variable: variable.to_owned(),
            levels: levels(arg, spec.trim())?,
            written: arg.to_owned(),
        })
    }

    /// `instance.variable`, the column of the table.
    pub fn name(&self) -> String {
        format!("{}.{}", self.instance, self.variable)
    }

    /// Every value of a grid along this axis.
    pub fn grid_values(&self) -> Result<Vec<Value>, SpecError> {
        let missing = || SpecError::GridNeedsCount(self.written.clone());
        Ok(match &self.levels {
            Levels::List(values) => values.clone(),
            Levels::Linear { low, high, count } => {
                let n = count.ok_or_else(missing)?;
                (0..n)
                    .map(|i| Value::Number(lerp(*low, *high, fraction(i, n))))
                    .collect()
            }
            Levels::Log { low, high, count } => {
                let n = count.ok_or_else(missing)?;
                (0..n)
                    .map(|i| Value::Number(log_lerp(*low, *high, fraction(i, n))))
                    .collect()
            }
        })
    }

    /// The value at `u` in [0, 1) of this axis: a point of the interval of a range, a level of
    /// a list (each level an equal share of [0, 1)).
    pub fn at(&self, u: f64) -> Value {
        match &self.levels {
            Levels::List(values) => {
                let index = ((u * values.len() as f64) as usize).min(values.len() - 1);
                values[index].clone()
            }
            Levels::Linear { low, high, .. } => Value::Number(lerp(*low, *high, u)),
            Levels::Log { low, high, .. } => Value::Number(log_lerp(*low, *high, u)),
        }
    }

    /// Whether every value is a number (the column's type in the table).
    pub fn is_numeric(&self) -> bool {
        match &self.levels {
            Levels::List(values) => values.iter().all(|v| v.as_number().is_some()),
            Levels::Linear { .. } | Levels::Log { .. } => true,
        }
    }
}

/// i of n evenly spaced fractions from 0 to 1, both included (0 for n = 1).
fn fraction(i: usize, n: usize) -> f64 {
    if n <= 1 {
        0.0
    } else {
        i as f64 / (n - 1) as f64
    }
}

/// From `a` at 0 to `b` at 1, exactly `b` at 1.
fn lerp(a: f64, b: f64, u: f64) -> f64 {
    if u >= 1.0 { b } else { a + (b - a) * u }
}

/// From `a` at 0 to `b` at 1 in log scale (same sign), exactly `b` at 1.
fn log_lerp(a: f64, b: f64, u: f64) -> f64 {
    if u >= 1.0 {
        return b;
    }
    let sign = a.signum();
    sign * (lerp(a.abs().ln(), b.abs().ln(), u)).exp()
}

fn levels(arg: &str, spec: &str) -> Result<Levels, SpecError> {
    let number = |word: &str| -> Result<f64, SpecError> {
        word.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| SpecError::NotANumber {
                arg: arg.to_owned(),
                word: word.trim().to_owned(),
            })
    };
    let count = |word: &str| -> Result<usize, SpecError> {
        word.trim()
            .parse::<usize>()
            .ok()
            .filter(|&n| n >= 1)
            .ok_or_else(|| SpecError::BadCount {
                arg: arg.to_owned(),
                word: word.trim().to_owned(),
            })
    };
    if let Some((low, rest)) = spec.split_once("..") {
        let mut parts = rest.split(':');
        let high = number(parts.next().unwrap_or(""))?;
        let low = number(low)?;
        if parts.next().map(str::trim) != Some("log") {
            return Err(SpecError::BadLogRange(arg.to_owned()));
        }
        let count = parts.next().map(count).transpose()?;
        if low == 0.0 || high == 0.0 || low.signum() != high.signum() {
            return Err(SpecError::BadLogRange(arg.to_owned()));
        }
        return Ok(Levels::Log { low, high, count });
    }
    if spec.contains(':') && !spec.contains(',') {
        let parts: Vec<&str> = spec.split(':').collect();
        return match parts.as_slice() {
            [low, high] => Ok(Levels::Linear {
                low: number(low)?,
                high: number(high)?,
                count: None,
            }),
            [low, high, n] => Ok(Levels::Linear {
                low: number(low)?,
                high: number(high)?,
                count: Some(count(n)?),
            }),
            _ => Err(SpecError::NotANumber {
                arg: arg.to_owned(),
                word: spec.to_owned(),
            }),
        };
    }
    let values: Vec<Value> = spec.split(',').map(|w| Value::parse(w.trim())).collect();
    if values
        .iter()
        .any(|v| matches!(v, Value::Text(t) if t.is_empty()))
    {
        return Err(SpecError::EmptyValue(arg.to_owned()));
    }
    Ok(Levels::List(values))
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    fn numbers(values: &[Value]) -> Vec<f64> {
        values.iter().map(|v| v.as_number().unwrap()).collect()
    }

    #[test]
    fn a_negative_range_with_a_count_includes_both_ends_evenly() {
        let axis = Axis::parse("controller.kb=-15000:-1000:57").unwrap();
        assert_eq!(
            (axis.instance.as_str(), axis.variable.as_str()),
            ("controller", "kb")
        );
        let v = numbers(&axis.grid_values().unwrap());
        assert_eq!(v.len(), 57);
        assert_eq!((v[0], v[56]), (-15000.0, -1000.0));
        // 14000 N s/m over 56 intervals: 250 N s/m apart.
        assert!(v.windows(2).all(|w| (w[1] - w[0] - 250.0).abs() < 1e-9));
    }

    #[test]
    fn a_log_range_has_a_constant_ratio() {
        let axis = Axis::parse("plant.ks=1e3..1e5:log:3").unwrap();
        let v = numbers(&axis.grid_values().unwrap());
        assert!((v[0] - 1e3).abs() < 1e-9 && (v[1] - 1e4).abs() < 1e-9 && v[2] == 1e5);
    }

    #[test]
    fn lists_keep_words_and_numbers() {
        let axis = Axis::parse("road.class=A,B,C").unwrap();
        assert!(!axis.is_numeric());
        let kb = Axis::parse("controller.kb=-1.5e3,-1000").unwrap();
        assert_eq!(numbers(&kb.grid_values().unwrap()), [-1500.0, -1000.0]);
    }

    #[test]
    fn bad_arguments_say_what_is_wrong() {
        assert_eq!(
            Axis::parse("kb=-1:1:3"),
            Err(SpecError::BadName("kb=-1:1:3".into()))
        );
        assert!(matches!(
            Axis::parse("c.kb=-1:x:3"),
            Err(SpecError::NotANumber { .. })
        ));
        assert!(matches!(
            Axis::parse("c.kb=-1:1:0"),
            Err(SpecError::BadCount { .. })
        ));
        assert!(matches!(
            Axis::parse("c.kb=-1..1:log:3"),
            Err(SpecError::BadLogRange(_))
        ));
        assert!(matches!(
            Axis::parse("c.kb=-1:1").unwrap().grid_values(),
            Err(SpecError::GridNeedsCount(_))
        ));
    }
}
