//! A result in memory: the time column and named signal columns, all as f64 (booleans 0/1).
//!
//! It is filled either from a results CSV written by `qcar run` (so the metrics work on any
//! earlier result) or by [`TraceRecorder`], an observer of a run, so `qcar thesis` needs no
//! second pass over the files it writes.

use std::path::Path;

use super::MetricsError;
use engine::algorithm::{Column, Layout, Observer, ObserverError, RunInfo, Values, Wanted};
use engine::participant::PortType;

/// Time and named columns of equal length.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trace {
    /// s.
    pub time: Vec<f64>,
    pub names: Vec<String>,
    /// One vector per name, each as long as `time`.
    pub columns: Vec<Vec<f64>>,
}

impl Trace {
    /// An empty trace with these column names.
    pub fn with_names(names: Vec<String>) -> Self {
        let columns = vec![Vec::new(); names.len()];
        Self {
            time: Vec::new(),
            names,
            columns,
        }
    }

    /// The column called `name` (`instance.variable`).
    pub fn column(&self, name: &str) -> Result<&[f64], MetricsError> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| self.columns[i].as_slice())
            .ok_or_else(|| MetricsError::MissingColumn(name.to_owned()))
    }

    /// Appends one sample; `values` in the order of `names`.
    pub fn push(&mut self, time: f64, values: &[f64]) {
        self.time.push(time);
        for (column, value) in self.columns.iter_mut().zip(values) {
            column.push(*value);
        }
    }

    /// The samples up to `end` s (inclusive, to 1e-9 s): the part of a run that is measured
    /// when it drives on past it.
    pub fn until(&self, end: f64) -> Trace {
        let keep = self.time.partition_point(|&t| t <= end + 1e-9);
        Trace {
            time: self.time[..keep].to_vec(),
            names: self.names.clone(),
            columns: self.columns.iter().map(|c| c[..keep].to_vec()).collect(),
        }
    }

    /// The sample spacing in s, checked to be uniform (to 1e-6 relative), as filters need.
    pub fn uniform_step(&self) -> Result<f64, MetricsError> {
        let first = match self.time.as_slice() {
            [a, b, ..] => b - a,
            _ => return Err(MetricsError::Empty),
        };
        for pair in self.time.windows(2) {
            let other = pair[1] - pair[0];
            if (other - first).abs() > 1e-6 * first.abs() {
                return Err(MetricsError::UnevenSampling { first, other });
            }
        }
        Ok(first)
    }

    /// Reads a results CSV as `qcar run` (or fmpy) writes it: a header of quoted names with
    /// `time` first, then one row of numbers per sample.
    pub fn read_csv(path: &Path) -> Result<Self, MetricsError> {
        let file = path.display().to_string();
        let error = |line: usize, message: String| MetricsError::Csv {
            file: file.clone(),
            line,
            message,
        };
        let text = std::fs::read_to_string(path).map_err(|e| error(0, e.to_string()))?;
        let mut lines = text.lines();
        let header = lines
            .next()
            .ok_or_else(|| error(1, "no header".to_owned()))?;
        let names: Vec<String> = header
            .split(',')
            .map(|n| n.trim().trim_matches('"').to_owned())
            .collect();
        if names.first().map(String::as_str) != Some("time") {
            return Err(error(1, "the first column is not `time`".to_owned()));
        }
        let mut trace = Trace::with_names(names[1..].to_vec());
        let mut row = Vec::with_capacity(names.len());
        for (index, line) in lines.enumerate().filter(|(_, l)| !l.trim().is_empty()) {
            row.clear();
            for field in line.split(',') {
                let value = field
                    .trim()
                    .parse::<f64>()
                    .map_err(|_| error(index + 2, format!("`{}` is not a number", field.trim())))?;
                row.push(value);
            }
            if row.len() != names.len() {
                let message = format!("{} fields, the header has {}", row.len(), names.len());
                return Err(error(index + 2, message));
            }
            trace.push(row[0], &row[1..]);
        }
        Ok(trace)
    }
}

/// An observer that keeps selected outputs of a run in memory at every `interval` base steps.
pub struct TraceRecorder {
    selection: Vec<String>,
    interval: u64,
    /// The index of the last point, which is always recorded.
    last: u64,
    columns: Vec<Column>,
    trace: Trace,
    row: Vec<f64>,
}

impl TraceRecorder {
    /// `selection`: `instance.variable` names, empty for every output; `interval` in base
    /// steps (0 is taken as 1).
    pub fn new(selection: Vec<String>, interval: u64) -> Self {
        Self {
            selection,
            interval: interval.max(1),
            last: 0,
            columns: Vec::new(),
            trace: Trace::default(),
            row: Vec::new(),
        }
    }

    /// What was recorded.
    pub fn into_trace(self) -> Trace {
        self.trace
    }
}

impl Observer for TraceRecorder {
    fn wants(&self) -> Wanted {
        if self.selection.is_empty() {
            Wanted::Everything
        } else {
            Wanted::Only(self.selection.clone())
        }
    }

    fn started(&mut self, layout: &Layout, info: &RunInfo) -> Result<(), ObserverError> {
        self.last = info.steps;
        self.columns = layout.select(&self.selection)?;
        let names = self.columns.iter().map(|c| c.name.clone()).collect();
        self.trace = Trace::with_names(names);
        Ok(())
    }

    fn samples(&self, step: u64) -> bool {
        step.is_multiple_of(self.interval) || step == self.last
    }

    fn observed(&mut self, step: u64, time: f64, values: &Values) -> Result<(), ObserverError> {
        if !self.samples(step) {
            return Ok(());
        }
        self.row.clear();
        for column in &self.columns {
            self.row.push(match column.kind {
                PortType::Real => values.reals[column.slot],
                PortType::Integer => f64::from(values.integers[column.slot]),
                PortType::Boolean => f64::from(u8::from(values.booleans[column.slot])),
                // A trace holds numbers; text has none.
                PortType::String => f64::NAN,
            });
        }
        self.trace.push(time, &self.row);
        Ok(())
    }
}
