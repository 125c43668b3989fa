//! Results streamed to CSV while the run goes, as an observer of the run.
//!
//! The file looks like fmpy's: a header of quoted names, `"time","plant.zs",...`, then one row
//! per recorded communication point, time first. Reals are written with `ryu`, the shortest text
//! that reads back to the same f64, booleans as 0/1. Rows go through a `BufWriter`, so memory
//! stays bounded whatever the run length, and the writer is flushed when the run finishes, also
//! after a failure, so the file holds every point up to the last good one.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use crate::algorithm::{Column, Layout, Observer, ObserverError, RunInfo, Values, Wanted};
use crate::participant::PortType;

/// A CSV writer of selected outputs every `interval` base steps.
pub struct CsvWriter<W: Write> {
    out: BufWriter<W>,
    /// Requested `instance.variable` names; empty means every output.
    selection: Vec<String>,
    columns: Vec<Column>,
    interval: u64,
    /// What is written to, for error messages.
    target: String,
    numbers: ryu::Buffer,
    /// One row, reused so writing allocates nothing after the first row.
    row: Vec<u8>,
}

impl CsvWriter<File> {
    /// Creates (truncates) the file at `path`.
    pub fn create(
        path: &Path,
        selection: Vec<String>,
        interval: u64,
    ) -> Result<Self, ObserverError> {
        let file = File::create(path).map_err(|source| ObserverError::Io {
            context: format!("cannot create {}", path.display()),
            source,
        })?;
        Ok(Self::new(
            file,
            path.display().to_string(),
            selection,
            interval,
        ))
    }
}

impl<W: Write> CsvWriter<W> {
    /// `interval` is the output interval in base steps (0 is taken as 1).
    pub fn new(writer: W, target: String, selection: Vec<String>, interval: u64) -> Self {
        Self {
            out: BufWriter::new(writer),
            selection,
            columns: Vec::new(),
            interval: interval.max(1),
            target,
            numbers: ryu::Buffer::new(),
            row: Vec::new(),
        }
    }

    /// The underlying writer, flushed.
    pub fn into_inner(self) -> Result<W, ObserverError> {
        let target = self.target;
        self.out.into_inner().map_err(|e| ObserverError::Io {
            context: format!("cannot write {target}"),
            source: e.into_error(),
        })
    }

    fn io(&self, source: std::io::Error) -> ObserverError {
        ObserverError::Io {
            context: format!("cannot write {}", self.target),
            source,
        }
    }

    fn select(&self, layout: &Layout) -> Result<Vec<Column>, ObserverError> {
        if self.selection.is_empty() {
            return Ok(layout.columns.clone());
        }
        self.selection
            .iter()
            .map(|name| {
                layout.find(name).cloned().ok_or_else(|| {
                    ObserverError::Other(format!("cannot record `{name}`: no such output"))
                })
            })
            .collect()
    }

    fn write_header(&mut self) -> std::io::Result<()> {
        self.out.write_all(b"\"time\"")?;
        for column in &self.columns {
            self.out.write_all(b",\"")?;
            self.out
                .write_all(column.name.replace('"', "\"\"").as_bytes())?;
            self.out.write_all(b"\"")?;
        }
        self.out.write_all(b"\n")
    }

    /// Builds the row in a reused buffer, then hands it to the `BufWriter` in one call.
    fn write_row(&mut self, time: f64, values: &Values) -> std::io::Result<()> {
        let row = &mut self.row;
        row.clear();
        row.extend_from_slice(self.numbers.format(time).as_bytes());
        for column in &self.columns {
            row.push(b',');
            match column.kind {
                PortType::Real => {
                    let text = self.numbers.format(values.reals[column.slot]);
                    row.extend_from_slice(text.as_bytes());
                }
                PortType::Integer => write!(row, "{}", values.integers[column.slot])?,
                PortType::Boolean => row.push(if values.booleans[column.slot] {
                    b'1'
                } else {
                    b'0'
                }),
            }
        }
        row.push(b'\n');
        self.out.write_all(row)
    }
}

impl<W: Write> Observer for CsvWriter<W> {
    fn wants(&self) -> Wanted {
        if self.selection.is_empty() {
            Wanted::Everything
        } else {
            Wanted::Only(self.selection.clone())
        }
    }

    fn started(&mut self, layout: &Layout, _info: &RunInfo) -> Result<(), ObserverError> {
        self.columns = self.select(layout)?;
        self.write_header().map_err(|e| self.io(e))
    }

    fn observed(&mut self, step: u64, time: f64, values: &Values) -> Result<(), ObserverError> {
        if !step.is_multiple_of(self.interval) {
            return Ok(());
        }
        self.write_row(time, values).map_err(|e| self.io(e))
    }

    fn finished(&mut self) -> Result<(), ObserverError> {
        self.out.flush().map_err(|e| self.io(e))
    }
}
