//! The input CSV of `qcar simulate --input-file`, read as fmpy reads it.
//!
//! The first column is time, the others are named by the header (names optionally in double
//! quotes). Real inputs are interpolated linearly in time; Integer and Boolean inputs, and Real
//! inputs of discrete variability ([`InputTable::hold`]), hold the value of the last row at or
//! before the time. Two rows with the same time are a jump: a step starting at that time sees
//! the value after the jump. Before the first row the first values hold, after the last row the
//! last values hold.

use std::fs;
use std::path::Path;

use thiserror::Error;

use crate::participant::PortType;

mod source;

pub use source::TableSource;

/// Times closer than this (relative to their magnitude, at least absolute 1) count as the same
/// time when looking up a row, so a step computed as `start + n*h` that lands a rounding error
/// before a jump still sees the jump.
const TIME_EPSILON: f64 = 1e-12;

#[derive(Debug, Error)]
pub enum InputError {
    #[error("{file}: {source}")]
    Io {
        file: String,
        #[source]
        source: std::io::Error,
    },
    #[error("{file}, line {line}, column {column}: {message}")]
    At {
        file: String,
        line: usize,
        column: usize,
        message: String,
    },
    #[error("{file}: {message}")]
    File { file: String, message: String },
}

/// One input signal: a column of the file with the type of the variable it drives.
#[derive(Debug, Clone, PartialEq)]
pub struct Signal {
    pub name: String,
    pub kind: PortType,
    /// Held at the last sample at or before t, not interpolated (Integers, Booleans, and Reals
    /// that drive discrete inputs).
    pub held: bool,
    values: Vec<f64>,
}

/// The whole table, ready to be sampled at any time.
#[derive(Debug, Clone, PartialEq)]
pub struct InputTable {
    times: Vec<f64>,
    signals: Vec<Signal>,
}

impl InputTable {
    /// Reads `path`; `kind_of` gives the type of the variable a column drives, or `None` if the
    /// FMU has no such input.
    pub fn read(
        path: &Path,
        kind_of: impl Fn(&str) -> Option<PortType>,
    ) -> Result<Self, InputError> {
        let file = path.display().to_string();
        let text = fs::read_to_string(path).map_err(|source| InputError::Io {
            file: file.clone(),
            source,
        })?;
        Self::parse(&text, &file, kind_of)
    }

    /// Parses CSV `text`; `file` names it in errors.
    pub fn parse(
        text: &str,
        file: &str,
        kind_of: impl Fn(&str) -> Option<PortType>,
    ) -> Result<Self, InputError> {
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let Some((header_index, header)) = lines.next() else {
            return Err(InputError::File {
                file: file.to_owned(),
                message: "the file is empty".into(),
            });
        };
        let at = |line: usize, column: usize, message: String| InputError::At {
            file: file.to_owned(),
            line: line + 1,
            column,
            message,
        };
        let names = split_header(header).map_err(|(column, m)| at(header_index, column, m))?;
        if names.is_empty() {
            return Err(at(header_index, 1, "the header has no time column".into()));
        }
        let mut signals = Vec::with_capacity(names.len() - 1);
        for (column, name) in names.iter().enumerate().skip(1) {
            let kind = kind_of(name).ok_or_else(|| {
                at(
                    header_index,
                    column + 1,
                    format!("the FMU has no input named {name:?}"),
                )
            })?;
            signals.push(Signal {
                name: name.clone(),
                kind,
                held: kind != PortType::Real,
                values: Vec::new(),
            });
        }
        let mut times = Vec::new();
        for (index, line) in lines {
            let fields: Vec<&str> = line.split(',').collect();
            if fields.len() != names.len() {
                let message = format!(
                    "{} fields, but the header has {}",
                    fields.len(),
                    names.len()
                );
                return Err(at(index, fields.len().min(names.len()) + 1, message));
            }
            let time = parse_number(fields[0]).map_err(|m| at(index, 1, m))?;
            if let Some(&previous) = times.last()
                && time < previous
            {
                let message = format!("time {time} s is before the previous row's {previous} s");
                return Err(at(index, 1, message));
            }
            times.push(time);
            for (column, (signal, field)) in signals.iter_mut().zip(&fields[1..]).enumerate() {
                let value =
                    parse_value(field, signal.kind).map_err(|m| at(index, column + 2, m))?;
                signal.values.push(value);
            }
        }
        if times.is_empty() {
            return Err(InputError::File {
                file: file.to_owned(),
                message: "no data rows".into(),
            });
        }
        Ok(Self { times, signals })
    }

    /// Holds the Real signals for which `discrete` is true at their last sample instead of
    /// interpolating them, as fmpy and the FMI cross-check rules feed discrete inputs.
    pub fn hold(&mut self, discrete: impl Fn(&str) -> bool) {
        for signal in &mut self.signals {
            signal.held |= discrete(&signal.name);
        }
    }

    pub fn signals(&self) -> &[Signal] {
        &self.signals
    }

    /// The signals `rename` gives a new name, under that name (the others left out): an SSP's
    /// sampled system inputs `road.zr` become the signal `zr` of a participant `road`.
    pub fn renamed(&self, rename: impl Fn(&str) -> Option<String>) -> Self {
        let signals = self
            .signals
            .iter()
            .filter_map(|s| rename(&s.name).map(|name| Signal { name, ..s.clone() }))
            .collect();
        Self {
            times: self.times.clone(),
            signals,
        }
    }

    /// The value of signal `index` at time `t`.
    pub fn value(&self, index: usize, t: f64) -> f64 {
        let Some(signal) = self.signals.get(index) else {
            return f64::NAN;
        };
        let row = self.row_at(t);
        let here = signal.values[row];
        if signal.held || row + 1 == self.times.len() {
            return here;
        }
        let (t0, t1) = (self.times[row], self.times[row + 1]);
        let fraction = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
        let next = signal.values[row + 1];
        let rise = next - here;
        if rise.is_finite() {
            here + fraction * rise
        } else {
            // Values of opposite sign near the largest f64 (the difference overflows): the
            // weighted mean cannot overflow, and is exact at both ends.
            (1.0 - fraction) * here + fraction * next
        }
    }

    /// The last row whose time is at or before `t` (the row after a jump at `t`), or the first
    /// row if `t` is before the table.
    fn row_at(&self, t: f64) -> usize {
        let limit = t + TIME_EPSILON * t.abs().max(1.0);
        self.times
            .partition_point(|&time| time <= limit)
            .saturating_sub(1)
    }
}

/// The header's names; each may be quoted, with `""` for a quote inside.
fn split_header(header: &str) -> Result<Vec<String>, (usize, String)> {
    let mut names = Vec::new();
    let mut chars = header.trim().chars().peekable();
    loop {
        let column = names.len() + 1;
        while chars.next_if(|c| *c == ' ' || *c == '\t').is_some() {}
        let mut name = String::new();
        if chars.next_if_eq(&'"').is_some() {
            loop {
                match chars.next() {
                    Some('"') if chars.next_if_eq(&'"').is_some() => name.push('"'),
                    Some('"') => break,
                    Some(c) => name.push(c),
                    None => return Err((column, "unterminated quoted name".into())),
                }
            }
            while chars.next_if(|c| *c == ' ' || *c == '\t').is_some() {}
            if !matches!(chars.peek(), None | Some(',')) {
                return Err((column, "text after a quoted name".into()));
            }
        } else {
            while let Some(c) = chars.next_if(|c| *c != ',') {
                name.push(c);
            }
            name = name.trim().to_owned();
        }
        if name.is_empty() {
            return Err((column, "empty column name".into()));
        }
        names.push(name);
        if chars.next().is_none() {
            return Ok(names);
        }
    }
}

fn parse_number(field: &str) -> Result<f64, String> {
    let field = field.trim();
    let value: f64 = field
        .parse()
        .map_err(|_| format!("{field:?} is not a number"))?;
    if value.is_finite() {
        Ok(value)
    } else {
        Err(format!("{field:?} is not a finite number"))
    }
}

/// A value for a variable of `kind`: Integers must be whole, Booleans 0/1 or true/false.
fn parse_value(field: &str, kind: PortType) -> Result<f64, String> {
    let field = field.trim();
    match kind {
        PortType::Real => parse_number(field),
        PortType::Integer => {
            let value = parse_number(field)?;
            let whole = value.fract() == 0.0
                && value >= f64::from(i32::MIN)
                && value <= f64::from(i32::MAX);
            if whole {
                Ok(value)
            } else {
                Err(format!("{field:?} is not a 32-bit integer"))
            }
        }
        PortType::Boolean => match field {
            "1" | "true" | "True" => Ok(1.0),
            "0" | "false" | "False" => Ok(0.0),
            _ => Err(format!("{field:?} is not a Boolean (0, 1, true or false)")),
        },
        PortType::String => Err("String inputs cannot be read from an input file".to_owned()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(name: &str) -> Option<PortType> {
        match name {
            "u" | "a b" => Some(PortType::Real),
            "n" => Some(PortType::Integer),
            "on" => Some(PortType::Boolean),
            _ => None,
        }
    }

    #[test]
    fn reals_interpolate_and_jumps_take_the_value_after() {
        let text = "\"time\",\"u\"\n0,0\n1,10\n1,-5\n3,-1\n";
        let table = InputTable::parse(text, "in.csv", kinds).unwrap();
        assert_eq!(table.value(0, -1.0), 0.0);
        assert_eq!(table.value(0, 0.25), 2.5);
        assert!((table.value(0, 1.0 - 1e-9) - 10.0).abs() < 1e-7);
        assert_eq!(table.value(0, 1.0), -5.0);
        assert_eq!(table.value(0, 2.0), -3.0);
        assert_eq!(table.value(0, 9.0), -1.0);
        // 0.1 * 10 computed as a step time: a jump at 1 s is seen even a rounding error early.
        assert_eq!(table.value(0, (0..10).map(|_| 0.1).sum::<f64>()), -5.0);
    }

    #[test]
    fn a_held_real_keeps_its_last_sample() {
        // The Reference FMUs' Feedthrough: a discrete Real input is 1 between samples 1 and 1.5.
        let text = "time,u\n0,1\n1,1.5\n1,3\n2,3\n";
        let mut table = InputTable::parse(text, "in.csv", kinds).unwrap();
        assert_eq!(table.value(0, 0.6), 1.3);
        table.hold(|name| name == "u");
        assert_eq!(table.value(0, 0.6), 1.0);
        assert_eq!(table.value(0, 1.0), 3.0);
        assert_eq!(table.value(0, 0.99), 1.0);
    }

    #[test]
    fn integers_and_booleans_hold_the_previous_row() {
        let text = "time, n, on\n0, 1, 0\n2, 5, true\n";
        let table = InputTable::parse(text, "in.csv", kinds).unwrap();
        assert_eq!(table.value(0, 1.999), 1.0);
        assert_eq!(table.value(1, 1.999), 0.0);
        assert_eq!(table.value(0, 2.0), 5.0);
        assert_eq!(table.value(1, 2.0), 1.0);
    }

    #[test]
    fn quoted_names_may_hold_commas_spaces_and_quotes() {
        assert_eq!(
            split_header(r#""time", "a b" ,"x,""y""",z"#).unwrap(),
            ["time", "a b", "x,\"y\"", "z"]
        );
    }

    #[test]
    fn errors_name_file_line_and_column() {
        let error = InputTable::parse("time,u\n0,1\n2,x\n", "in.csv", kinds).unwrap_err();
        assert_eq!(
            error.to_string(),
            "in.csv, line 3, column 2: \"x\" is not a number"
        );
        let error = InputTable::parse("time,u\n\n0,1\n2,1\n1,1\n", "in.csv", kinds).unwrap_err();
        assert_eq!(
            error.to_string(),
            "in.csv, line 5, column 1: time 1 s is before the previous row's 2 s"
        );
        let error = InputTable::parse("time,v\n0,1\n", "in.csv", kinds).unwrap_err();
        assert_eq!(
            error.to_string(),
            "in.csv, line 1, column 2: the FMU has no input named \"v\""
        );
        let error = InputTable::parse("time,n\n0,1.5\n", "in.csv", kinds).unwrap_err();
        assert!(
            error.to_string().starts_with("in.csv, line 2, column 2:"),
            "{error}"
        );
        let error = InputTable::parse("time,u\n0,1,2\n", "in.csv", kinds).unwrap_err();
        assert!(error.to_string().contains("line 2"), "{error}");
    }
}
