//! `runs.parquet`: the table of `runs.csv` with its columns typed, for pandas and polars.
//!
//! Written through parquet's column writers (no arrow), uncompressed, in row groups of
//! [`GROUP`] rows read one at a time from the CSV, so memory stays flat for any number of runs.
//! `run` is a required INT64; the varied numbers and the metrics optional DOUBLEs (null for a
//! failed run); text columns optional UTF-8 strings; `seed` an optional INT64.

use std::fs::File;
use std::path::Path;
use std::sync::Arc;

use parquet::basic::{LogicalType, Repetition, Type as Physical};
use parquet::column::writer::ColumnWriter;
use parquet::data_type::ByteArray;
use parquet::errors::ParquetError;
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;

use super::table::{Kind, Schema, TableError};

/// Rows per row group.
pub const GROUP: usize = 8192;

/// One column's values of the current row group and its definition levels (1 there, 0 null).
enum Buffer {
    Integers(Vec<i64>, Vec<i16>),
    Doubles(Vec<f64>, Vec<i16>),
    Texts(Vec<ByteArray>, Vec<i16>),
}

impl Buffer {
    fn new(kind: Kind) -> Self {
        match kind {
            Kind::Run | Kind::Integer => Self::Integers(Vec::new(), Vec::new()),
            Kind::Number => Self::Doubles(Vec::new(), Vec::new()),
            Kind::Text => Self::Texts(Vec::new(), Vec::new()),
        }
    }

    /// Adds one field; an empty field is null. `Err` says what the field is not.
    fn push(&mut self, field: &str) -> Result<(), &'static str> {
        let present = !field.is_empty();
        match self {
            Self::Integers(values, levels) => {
                if present {
                    values.push(field.parse().map_err(|_| "an integer")?);
                }
                levels.push(i16::from(present));
            }
            Self::Doubles(values, levels) => {
                if present {
                    values.push(field.parse().map_err(|_| "a number")?);
                }
                levels.push(i16::from(present));
            }
            Self::Texts(values, levels) => {
                if present {
                    values.push(ByteArray::from(field));
                }
                levels.push(i16::from(present));
            }
        }
        Ok(())
    }

    fn len(&self) -> usize {
        match self {
            Self::Integers(_, l) | Self::Doubles(_, l) | Self::Texts(_, l) => l.len(),
        }
    }

    /// Writes and empties the buffer; `required`: no definition levels.
    fn write(&mut self, writer: &mut ColumnWriter<'_>, required: bool) -> Result<(), ParquetError> {
        let levels = |l: &Vec<i16>| if required { None } else { Some(l.clone()) };
        match (self, writer) {
            (Self::Integers(v, l), ColumnWriter::Int64ColumnWriter(w)) => {
                w.write_batch(v, levels(l).as_deref(), None)?;
                v.clear();
                l.clear();
            }
            (Self::Doubles(v, l), ColumnWriter::DoubleColumnWriter(w)) => {
                w.write_batch(v, levels(l).as_deref(), None)?;
                v.clear();
                l.clear();
            }
            (Self::Texts(v, l), ColumnWriter::ByteArrayColumnWriter(w)) => {
                w.write_batch(v, levels(l).as_deref(), None)?;
                v.clear();
                l.clear();
            }
            _ => return Err(ParquetError::General("column of another type".to_owned())),
        }
        Ok(())
    }
}

fn field(name: &str, kind: Kind) -> Result<Arc<Type>, ParquetError> {
    let (physical, logical) = match kind {
        Kind::Run | Kind::Integer => (Physical::INT64, None),
        Kind::Number => (Physical::DOUBLE, None),
        Kind::Text => (Physical::BYTE_ARRAY, Some(LogicalType::String)),
    };
    let repetition = if kind == Kind::Run {
        Repetition::REQUIRED
    } else {
        Repetition::OPTIONAL
    };
    Ok(Arc::new(
        Type::primitive_type_builder(name, physical)
            .with_repetition(repetition)
            .with_logical_type(logical)
            .build()?,
    ))
}

/// Writes the table `csv` (with `schema`'s columns) as `out`. Returns the rows written.
pub fn write(csv: &Path, out: &Path, schema: &Schema) -> Result<usize, TableError> {
    let parquet_error = |e: ParquetError| TableError::Io {
        path: out.display().to_string(),
        message: e.to_string(),
    };
    let fields = schema
        .columns
        .iter()
        .map(|(name, kind)| field(name, *kind))
        .collect::<Result<Vec<_>, _>>()
        .map_err(parquet_error)?;
    let root = Type::group_type_builder("runs")
        .with_fields(fields)
        .build()
        .map_err(parquet_error)?;
    let file = File::create(out).map_err(|e| TableError::Io {
        path: out.display().to_string(),
        message: e.to_string(),
    })?;
    let properties = Arc::new(WriterProperties::builder().build());
    let mut writer =
        SerializedFileWriter::new(file, Arc::new(root), properties).map_err(parquet_error)?;
    let mut buffers: Vec<Buffer> = schema
        .columns
        .iter()
        .map(|(_, k)| Buffer::new(*k))
        .collect();
    let mut reader = csv::ReaderBuilder::new()
        .from_path(csv)
        .map_err(|e| bad(csv, 0, &e.to_string()))?;
    let mut rows = 0;
    for (index, record) in reader.records().enumerate() {
        let line = index + 2;
        let record = record.map_err(|e| bad(csv, line, &e.to_string()))?;
        if record.len() != buffers.len() {
            let message = format!("{} fields, the header has {}", record.len(), buffers.len());
            return Err(bad(csv, line, &message));
        }
        for ((buffer, value), (name, _)) in buffers.iter_mut().zip(&record).zip(&schema.columns) {
            buffer
                .push(value)
                .map_err(|what| bad(csv, line, &format!("{name} `{value}` is not {what}")))?;
        }
        rows += 1;
        if buffers[0].len() == GROUP {
            write_group(&mut writer, &mut buffers, schema).map_err(parquet_error)?;
        }
    }
    if buffers[0].len() > 0 || rows == 0 {
        write_group(&mut writer, &mut buffers, schema).map_err(parquet_error)?;
    }
    writer.close().map_err(parquet_error)?;
    Ok(rows)
}

fn write_group(
    writer: &mut SerializedFileWriter<File>,
    buffers: &mut [Buffer],
    schema: &Schema,
) -> Result<(), ParquetError> {
    let mut group = writer.next_row_group()?;
    for (buffer, (_, kind)) in buffers.iter_mut().zip(&schema.columns) {
        let Some(mut column) = group.next_column()? else {
            return Err(ParquetError::General(
                "fewer columns than the schema".to_owned(),
            ));
        };
        buffer.write(column.untyped(), *kind == Kind::Run)?;
        column.close()?;
    }
    group.close()?;
    Ok(())
}

fn bad(path: &Path, line: usize, message: &str) -> TableError {
    TableError::Bad {
        path: path.display().to_string(),
        line,
        message: message.to_owned(),
    }
}
