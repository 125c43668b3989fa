//! A road given as samples, by time or by distance driven at a constant speed, interpolated
//! linearly and held level before the first and after the last sample.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::RoadError;

/// What the first column of a table is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TableAxis {
    /// Time in s.
    Time,
    /// Distance in m, driven at `speed` m/s from distance 0 at time 0.
    Distance { speed: f64 },
}

/// Road samples (axis, height in m), the axis strictly increasing. In a file (`kind = "csv"`):
/// `file` (a CSV of two columns), `by` (`"time"`, or `"distance"` with a `speed` in m/s); the
/// experiment reader makes `file` absolute before the table is read.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(try_from = "TableFile")]
pub struct Table {
    axis: TableAxis,
    x: Vec<f64>,
    z: Vec<f64>,
}

/// The keys of a road table in a file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TableFile {
    file: PathBuf,
    by: String,
    speed: Option<f64>,
}

impl TryFrom<TableFile> for Table {
    type Error = RoadError;

    fn try_from(keys: TableFile) -> Result<Self, RoadError> {
        let parameter = |message: &str| Err(RoadError::Parameter(message.to_owned()));
        let axis = match (keys.by.as_str(), keys.speed) {
            ("time", None) => TableAxis::Time,
            ("distance", Some(speed)) => TableAxis::Distance { speed },
            ("distance", None) => return parameter("a CSV road by distance needs a speed (m/s)"),
            ("time", Some(_)) => return parameter("a CSV road by time takes no speed"),
            (other, _) => {
                let message = format!("by = \"{other}\": expected \"time\" or \"distance\"");
                return parameter(&message);
            }
        };
        Self::read(&keys.file, axis)
    }
}

impl Table {
    pub fn new(axis: TableAxis, x: Vec<f64>, z: Vec<f64>) -> Result<Self, RoadError> {
        if let TableAxis::Distance { speed } = axis
            && !(speed.is_finite() && speed > 0.0)
        {
            return Err(RoadError::Parameter(format!(
                "the speed must be positive, not {speed} m/s"
            )));
        }
        if x.len() != z.len() || x.len() < 2 {
            return Err(RoadError::Parameter(format!(
                "a road table needs at least 2 samples of (axis, height), not {}",
                x.len().min(z.len())
            )));
        }
        if let Some(i) = (1..x.len()).find(|&i| x[i] <= x[i - 1] || x[i].is_nan()) {
            return Err(RoadError::Parameter(format!(
                "the road table's first column must increase strictly: sample {} ({}) after {}",
                i + 1,
                x[i],
                x[i - 1]
            )));
        }
        if x.iter().chain(&z).any(|v| !v.is_finite()) {
            return Err(RoadError::Parameter(
                "the road table has a non-finite value".into(),
            ));
        }
        Ok(Self { axis, x, z })
    }

    /// Reads a CSV file of two columns (axis, height in m); a first line that is not numeric is
    /// a header, `#` starts a comment, blank lines are skipped.
    pub fn read(path: &Path, axis: TableAxis) -> Result<Self, RoadError> {
        let csv_error = |line: usize, message: String| RoadError::Csv {
            path: path.display().to_string(),
            line,
            message,
        };
        let text = std::fs::read_to_string(path).map_err(|e| csv_error(0, e.to_string()))?;
        let (mut x, mut z) = (Vec::new(), Vec::new());
        for (index, raw) in text.lines().enumerate() {
            let line = raw.split('#').next().unwrap_or("").trim();
            if line.is_empty() {
                continue;
            }
            let fields: Vec<&str> = line.split([',', ';', '\t']).map(str::trim).collect();
            let numbers: Result<Vec<f64>, _> = fields.iter().map(|f| f.parse::<f64>()).collect();
            match numbers {
                Ok(numbers) if numbers.len() >= 2 => {
                    x.push(numbers[0]);
                    z.push(numbers[1]);
                }
                Ok(_) => return Err(csv_error(index + 1, "expected 2 columns".into())),
                Err(_) if x.is_empty() && index == first_data_line(&text) => {}
                Err(e) => return Err(csv_error(index + 1, format!("not a number: {e}"))),
            }
        }
        Self::new(axis, x, z).map_err(|e| csv_error(0, e.to_string()))
    }

    fn position(&self, time: f64) -> f64 {
        match self.axis {
            TableAxis::Time => time,
            TableAxis::Distance { speed } => speed * time,
        }
    }

    /// The raw sample interpolation at axis value `x`.
    fn at(&self, x: f64) -> f64 {
        let (i, s) = self.segment(x);
        self.z[i] + s * (self.z[i + 1] - self.z[i])
    }

    /// The segment index and the fraction within it, clamped to the table.
    fn segment(&self, x: f64) -> (usize, f64) {
        let last = self.x.len() - 2;
        let i = self
            .x
            .partition_point(|&xi| xi <= x)
            .saturating_sub(1)
            .min(last);
        let s = (x - self.x[i]) / (self.x[i + 1] - self.x[i]);
        (i, s.clamp(0.0, 1.0))
    }

    pub fn height(&self, time: f64) -> f64 {
        self.at(self.position(time))
    }

    pub fn rate(&self, time: f64) -> f64 {
        let x = self.position(time);
        if x < self.x[0] || x >= self.x[self.x.len() - 1] {
            return 0.0;
        }
        let (i, _) = self.segment(x);
        let slope = (self.z[i + 1] - self.z[i]) / (self.x[i + 1] - self.x[i]);
        match self.axis {
            TableAxis::Time => slope,
            TableAxis::Distance { speed } => slope * speed,
        }
    }
}

/// Index of the first line with content (the only one that may be a header).
fn first_data_line(text: &str) -> usize {
    text.lines()
        .position(|l| !l.split('#').next().unwrap_or("").trim().is_empty())
        .unwrap_or(0)
}
