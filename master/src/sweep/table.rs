//! The study's table, `runs.csv`: one row per run, written as the run ends and flushed, so a
//! study of any size holds one row in memory and a killed study loses at most the row being
//! written. A rerun reads which runs are there and skips them.
//!
//! Columns: `run` (its number in the design), the varied variables by name
//! (`controller.kb`), the metrics with their units, `seed` (the random road's, empty without
//! one), `experiment_hash` and `error` (empty for a run that finished; the metrics are empty
//! for one that did not). A row is one line: an error's line breaks become spaces.
//!
//! Rows arrive in the order the runs end; [`write_sorted`] rewrites the table in run order at
//! the end (from the byte offsets of the rows, not the rows, so memory stays flat), which is
//! also how shards are merged.

use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, BufWriter, Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use thiserror::Error;

use super::spec::Value;

/// One finished (or failed) run.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub run: usize,
    pub values: Vec<Value>,
    /// The metrics, or why the run has none.
    pub outcome: Result<Vec<f64>, String>,
    pub seed: Option<i64>,
}

/// The kind of a column, as `runs.parquet` types it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// The run number: always there.
    Run,
    Number,
    Text,
    /// An integer that may be missing (the seed).
    Integer,
}

/// The table's columns.
#[derive(Debug, Clone, PartialEq)]
pub struct Schema {
    /// Name and kind, in the order of the table.
    pub columns: Vec<(String, Kind)>,
    /// The `experiment_hash` of every row.
    pub hash: String,
}

/// Why the table cannot be written or read.
#[derive(Debug, Error)]
pub enum TableError {
    #[error("{path}: {message}")]
    Io { path: String, message: String },
    #[error("{path}, line {line}: {message}")]
    Bad {
        path: String,
        line: usize,
        message: String,
    },
    #[error("{path} has other columns than this study ({found}); use another --output")]
    OtherColumns { path: String, found: String },
    #[error("run {run} is in {first} and in {second}: the shards overlap")]
    Twice {
        run: usize,
        first: String,
        second: String,
    },
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> TableError + '_ {
    move |e| TableError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

impl Schema {
    /// The columns of a study of these axes (name, numeric?) and metrics.
    pub fn new(axes: &[(String, bool)], metrics: &[&str], hash: &str) -> Self {
        let mut columns = vec![("run".to_owned(), Kind::Run)];
        for (name, numeric) in axes {
            let kind = if *numeric { Kind::Number } else { Kind::Text };
            columns.push((name.clone(), kind));
        }
        for metric in metrics {
            columns.push(((*metric).to_owned(), Kind::Number));
        }
        columns.push(("seed".to_owned(), Kind::Integer));
        columns.push(("experiment_hash".to_owned(), Kind::Text));
        columns.push(("error".to_owned(), Kind::Text));
        Self {
            columns,
            hash: hash.to_owned(),
        }
    }

    /// The header line, with its line break.
    pub fn header(&self) -> String {
        let names: Vec<&str> = self.columns.iter().map(|(n, _)| n.as_str()).collect();
        line(&names)
    }

    /// The line of `row`, with its line break.
    pub fn line(&self, row: &Row) -> String {
        let mut fields: Vec<String> = vec![row.run.to_string()];
        fields.extend(row.values.iter().map(Value::to_string));
        let metrics = self.columns.len() - fields.len() - 3;
        match &row.outcome {
            Ok(values) => fields.extend(values.iter().map(|v| v.to_string())),
            Err(_) => fields.extend(std::iter::repeat_n(String::new(), metrics)),
        }
        fields.push(row.seed.map(|s| s.to_string()).unwrap_or_default());
        fields.push(self.hash.clone());
        fields.push(match &row.outcome {
            Ok(_) => String::new(),
            Err(e) => e.replace(['\r', '\n'], " "),
        });
        let refs: Vec<&str> = fields.iter().map(String::as_str).collect();
        line(&refs)
    }
}

/// A CSV line of `fields`, quoting only what needs it.
fn line(fields: &[&str]) -> String {
    let mut writer = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    let _ = writer.write_record(fields);
    let bytes = writer.into_inner().unwrap_or_default();
    String::from_utf8_lossy(&bytes).into_owned()
}

/// Appends rows to `runs.csv`, one flushed line each.
pub struct RowWriter {
    file: BufWriter<File>,
    path: PathBuf,
    schema: Schema,
}

impl RowWriter {
    /// Opens `path` for appending (writing the header into a new file).
    pub fn open(path: &Path, schema: Schema) -> Result<Self, TableError> {
        let fresh = !path.exists() || std::fs::metadata(path).map_err(io(path))?.len() == 0;
        let file = OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .map_err(io(path))?;
        let mut writer = Self {
            file: BufWriter::new(file),
            path: path.to_path_buf(),
            schema,
        };
        if fresh {
            let header = writer.schema.header();
            writer.write_line(&header)?;
        }
        Ok(writer)
    }

    pub fn write(&mut self, row: &Row) -> Result<(), TableError> {
        let text = self.schema.line(row);
        self.write_line(&text)
    }

    fn write_line(&mut self, text: &str) -> Result<(), TableError> {
        self.file
            .write_all(text.as_bytes())
            .and_then(|()| self.file.flush())
            .map_err(io(&self.path))
    }
}

/// Where one row is: its run, its file (index into the sources) and its bytes there.
#[derive(Debug, Clone, Copy)]
struct Located {
    run: usize,
    source: usize,
    start: u64,
    len: usize,
}

/// The runs in the table at `path` (none if there is no file), after checking its header is
/// `schema`'s. A last line cut off by a killed study is removed from the file first.
pub fn done_runs(path: &Path, schema: &Schema) -> Result<Vec<usize>, TableError> {
    if !path.exists() {
        return Ok(Vec::new());
    }
    drop_partial_line(path)?;
    Ok(locate(path, 0, schema)?.iter().map(|l| l.run).collect())
}

/// Cuts the file after its last line break.
fn drop_partial_line(path: &Path) -> Result<(), TableError> {
    let bytes = std::fs::read(path).map_err(io(path))?;
    let keep = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
    if keep < bytes.len() {
        let file = OpenOptions::new()
            .write(true)
            .open(path)
            .map_err(io(path))?;
        file.set_len(keep as u64).map_err(io(path))?;
    }
    Ok(())
}

/// Every row of `path` (the source numbered `source`): run number and byte range.
fn locate(path: &Path, source: usize, schema: &Schema) -> Result<Vec<Located>, TableError> {
    let mut reader = BufReader::new(File::open(path).map_err(io(path))?);
    let mut line = Vec::new();
    reader.read_until(b'\n', &mut line).map_err(io(path))?;
    let header = String::from_utf8_lossy(&line).into_owned();
    if header != schema.header() {
        return Err(TableError::OtherColumns {
            path: path.display().to_string(),
            found: header.trim_end().to_owned(),
        });
    }
    let mut offset = line.len() as u64;
    let mut rows = Vec::new();
    for number in 2.. {
        line.clear();
        let len = reader.read_until(b'\n', &mut line).map_err(io(path))?;
        if len == 0 {
            break;
        }
        let first = line.split(|&b| b == b',').next().unwrap_or_default();
        let run = std::str::from_utf8(first)
            .ok()
            .and_then(|s| s.trim().parse::<usize>().ok())
            .ok_or_else(|| TableError::Bad {
                path: path.display().to_string(),
                line: number,
                message: "the first field is no run number".to_owned(),
            })?;
        rows.push(Located {
            run,
            source,
            start: offset,
            len,
        });
        offset += len as u64;
    }
    Ok(rows)
}

/// Writes the rows of every table in `sources` into `out` in run order, with the header of
/// `schema`; a run in two sources is an error. Returns the number of rows. `out` is written
/// beside itself and renamed, so it may be one of the sources.
pub fn write_sorted(sources: &[PathBuf], out: &Path, schema: &Schema) -> Result<usize, TableError> {
    let mut rows = Vec::new();
    for (i, source) in sources.iter().enumerate() {
        rows.extend(locate(source, i, schema)?);
    }
    rows.sort_by_key(|r| r.run);
    if let Some(pair) = rows.windows(2).find(|w| w[0].run == w[1].run) {
        return Err(TableError::Twice {
            run: pair[0].run,
            first: sources[pair[0].source].display().to_string(),
            second: sources[pair[1].source].display().to_string(),
        });
    }
    let temporary = out.with_extension("csv.partial");
    let mut writer = BufWriter::new(File::create(&temporary).map_err(io(&temporary))?);
    writer
        .write_all(schema.header().as_bytes())
        .map_err(io(&temporary))?;
    let mut files = sources
        .iter()
        .map(|s| File::open(s).map_err(io(s)))
        .collect::<Result<Vec<_>, _>>()?;
    let mut buffer = Vec::new();
    for row in &rows {
        let (file, path) = (&mut files[row.source], &sources[row.source]);
        buffer.resize(row.len, 0);
        file.seek(SeekFrom::Start(row.start)).map_err(io(path))?;
        file.read_exact(&mut buffer).map_err(io(path))?;
        writer.write_all(&buffer).map_err(io(&temporary))?;
    }
    writer.flush().map_err(io(&temporary))?;
    drop(writer);
    std::fs::rename(&temporary, out).map_err(io(out))?;
    Ok(rows.len())
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    fn schema() -> Schema {
        Schema::new(
            &[("controller.kb".into(), true), ("road.class".into(), false)],
            &["wk_rms_m_s2"],
            "0123456789abcdef",
        )
    }

    #[test]
    fn a_row_is_one_line_and_a_failed_run_keeps_its_error() {
        let s = schema();
        assert_eq!(
            s.header(),
            "run,controller.kb,road.class,wk_rms_m_s2,seed,experiment_hash,error\n"
        );
        let ok = Row {
            run: 3,
            values: vec![Value::Number(-1500.0), Value::Text("C".into())],
            outcome: Ok(vec![0.25]),
            seed: Some(7),
        };
        assert_eq!(s.line(&ok), "3,-1500,C,0.25,7,0123456789abcdef,\n");
        let failed = Row {
            outcome: Err("plant: \"bad\",\nstep".into()),
            seed: None,
            ..ok
        };
        assert_eq!(
            s.line(&failed),
            "3,-1500,C,,,0123456789abcdef,\"plant: \"\"bad\"\", step\"\n"
        );
    }

    #[test]
    fn rows_are_sorted_and_a_cut_last_line_is_dropped() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("runs.csv");
        let s = schema();
        let mut writer = RowWriter::open(&path, s.clone()).unwrap();
        for run in [2, 0, 1] {
            let row = Row {
                run,
                values: vec![Value::Number(run as f64), Value::Text("A".into())],
                outcome: Ok(vec![1.0]),
                seed: None,
            };
            writer.write(&row).unwrap();
        }
        drop(writer);
        let mut file = OpenOptions::new().append(true).open(&path).unwrap();
        file.write_all(b"3,3,A,1").unwrap();
        assert_eq!(done_runs(&path, &s).unwrap(), [2, 0, 1]);
        assert_eq!(
            write_sorted(std::slice::from_ref(&path), &path, &s).unwrap(),
            3
        );
        let text = std::fs::read_to_string(&path).unwrap();
        let runs: Vec<&str> = text.lines().skip(1).map(|l| &l[..1]).collect();
        assert_eq!(runs, ["0", "1", "2"]);
    }
}
