//! Results streamed to CSV while the run goes, as an observer of the run.
//!
//! The file looks like fmpy's: a header of quoted names, `"time","plant.zs",...`, then one row
//! per recorded communication point, time first. Reals are the shortest text that reads back to
//! the same f64, booleans 0/1 (the format of [`csv`], which `qcar simulate` writes too). Rows go
//! through a 64 KiB block, so memory stays bounded whatever the run length, and the writer is
//! flushed when the run finishes, also after a failure, so the file holds every point up to the
//! last good one.

pub mod csv;

use std::fs::File;
use std::io::Write;
use std::path::Path;

use crate::algorithm::{Layout, Observer, ObserverError, RunInfo, Values, Wanted};
use csv::{Cell, CsvFile};

/// A CSV writer of selected outputs every `interval` base steps, and at the last point.
pub struct CsvWriter<W: Write> {
    out: CsvFile<W>,
    /// Requested `instance.variable` names; empty means every output.
    selection: Vec<String>,
    interval: u64,
    /// The index of the last point, known once the run starts.
    last: u64,
    /// Header names without the instance (`zs`, not `plant.zs`), for runs of one FMU.
    plain_names: bool,
    rows: u64,
    /// What is written to, for error messages.
    target: String,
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
            out: CsvFile::new(writer),
            selection,
            interval: interval.max(1),
            last: 0,
            plain_names: false,
            rows: 0,
            target,
        }
    }

    /// Names the columns by variable alone, as fmpy does for one FMU.
    pub fn with_plain_names(mut self) -> Self {
        self.plain_names = true;
        self
    }

    /// Rows written so far.
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// The underlying writer, flushed.
    pub fn into_inner(self) -> Result<W, ObserverError> {
        let target = self.target;
        self.out.into_inner().map_err(|source| ObserverError::Io {
            context: format!("cannot write {target}"),
            source,
        })
    }

    fn io(&self, source: std::io::Error) -> ObserverError {
        ObserverError::Io {
            context: format!("cannot write {}", self.target),
            source,
        }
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

    fn started(&mut self, layout: &Layout, info: &RunInfo) -> Result<(), ObserverError> {
        self.last = info.steps;
        let selected = layout.select(&self.selection)?;
        let plain = self.plain_names;
        let columns = selected.iter().map(|column| {
            let cell = Cell {
                kind: column.kind,
                slot: column.slot,
            };
            let name = match column.name.split_once('.') {
                Some((_, variable)) if plain => variable,
                _ => column.name.as_str(),
            };
            (name, cell)
        });
        let written = self.out.header(columns);
        written.map_err(|e| self.io(e))
    }

    fn samples(&self, step: u64) -> bool {
        step.is_multiple_of(self.interval) || step == self.last
    }

    fn observed(&mut self, step: u64, time: f64, values: &Values) -> Result<(), ObserverError> {
        if !self.samples(step) {
            return Ok(());
        }
        self.rows += 1;
        let written = self.out.row(time, values);
        written.map_err(|e| self.io(e))
    }

    fn finished(&mut self) -> Result<(), ObserverError> {
        self.out.flush().map_err(|e| self.io(e))
    }
}
