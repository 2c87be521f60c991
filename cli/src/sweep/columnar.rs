//! `sweep.parquet`: the columns of `sweep.csv` in Apache Parquet, typed (integers, doubles,
//! booleans, UTF-8 labels; an empty CSV cell is a null), in row groups of [`ROW_GROUP`] runs.

use super::record::{csv_header, Record, REST_COLUMNS};
use anyhow::{Context, Result};
use esc_core::simulate::DivergenceReason;
use parquet::basic::{Compression, LogicalType, Repetition, Type as Physical};
use parquet::column::writer::ColumnWriter;
use parquet::data_type::ByteArray;
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;
use std::path::Path;
use std::sync::Arc;

pub const SWEEP_PARQUET: &str = "sweep.parquet";

/// Runs per row group: a reader holds one group at a time.
const ROW_GROUP: usize = 8192;

/// One column's values for a slice of runs.
enum Values {
    Int(Vec<i64>),
    Double(Vec<Option<f64>>),
    Bool(Vec<bool>),
    Text(Vec<Option<String>>),
}

/// The columns of `sweep.csv` for `records` (whose indices start at `first`), in its order.
fn columns(first: usize, labels: usize, records: &[Record]) -> Vec<Values> {
    let doubles = |f: &dyn Fn(&Record) -> Option<f64>| Values::Double(records.iter().map(f).collect());
    let mut out = vec![Values::Int(
        (first..first + records.len()).map(|i| i as i64).collect(),
    )];
    for l in 0..labels {
        out.push(Values::Text(
            records.iter().map(|r| Some(r.labels[l].clone())).collect(),
        ));
    }
    out.extend([
        doubles(&|r| Some(r.x0)),
        doubles(&|r| Some(r.y0)),
        Values::Bool(records.iter().map(|r| r.summary.diverged).collect()),
        Values::Text(
            records
                .iter()
                .map(|r| {
                    r.summary.divergence.map(|d| match d.reason {
                        DivergenceReason::NonFinite => "non_finite".to_string(),
                        DivergenceReason::TooFar => "too_far".to_string(),
                    })
                })
                .collect(),
        ),
        doubles(&|r| r.summary.divergence.map(|d| d.time)),
        doubles(&|r| Some(r.summary.final_time)),
        doubles(&|r| Some(r.summary.final_x)),
        doubles(&|r| Some(r.summary.final_y)),
        doubles(&|r| Some(r.summary.final_distance)),
        doubles(&|r| r.summary.time_to_tolerance),
        doubles(&|r| Some(r.summary.max_abs_v)),
        Values::Int(records.iter().map(|r| r.summary.steps as i64).collect()),
        doubles(&|r| r.measured_rate),
        doubles(&|r| r.averaged_rate),
        doubles(&|r| r.theorem1_rate),
        doubles(&|r| Some(r.summary.final_distance_instantaneous)),
        doubles(&|r| r.summary.time_to_tolerance_instantaneous),
    ]);
    out.extend(REST_COLUMNS.map(|(_, value)| doubles(&|r| value(&r.summary))));
    out
}

fn field(name: &str, values: &Values) -> Result<Arc<Type>> {
    let (physical, repetition, logical) = match values {
        Values::Int(_) => (Physical::INT64, Repetition::REQUIRED, None),
        Values::Double(_) => (Physical::DOUBLE, Repetition::OPTIONAL, None),
        Values::Bool(_) => (Physical::BOOLEAN, Repetition::REQUIRED, None),
        Values::Text(_) => (
            Physical::BYTE_ARRAY,
            Repetition::OPTIONAL,
            Some(LogicalType::String),
        ),
    };
    Ok(Arc::new(
        Type::primitive_type_builder(name, physical)
            .with_repetition(repetition)
            .with_logical_type(logical)
            .build()?,
    ))
}

/// The values of an optional column and their definition levels (0: null).
fn present<T: Clone>(values: &[Option<T>]) -> (Vec<T>, Vec<i16>) {
    let levels = values.iter().map(|v| i16::from(v.is_some())).collect();
    (values.iter().flatten().cloned().collect(), levels)
}

fn write_column(writer: &mut ColumnWriter<'_>, values: &Values) -> Result<()> {
    match (writer, values) {
        (ColumnWriter::Int64ColumnWriter(w), Values::Int(v)) => w.write_batch(v, None, None)?,
        (ColumnWriter::BoolColumnWriter(w), Values::Bool(v)) => w.write_batch(v, None, None)?,
        (ColumnWriter::DoubleColumnWriter(w), Values::Double(v)) => {
            let (data, levels) = present(v);
            w.write_batch(&data, Some(&levels), None)?
        }
        (ColumnWriter::ByteArrayColumnWriter(w), Values::Text(v)) => {
            let (data, levels) = present(v);
            let bytes: Vec<ByteArray> = data
                .into_iter()
                .map(|s| ByteArray::from(s.into_bytes()))
                .collect();
            w.write_batch(&bytes, Some(&levels), None)?
        }
        _ => unreachable!("the schema is made from the same values"),
    };
    Ok(())
}

/// `sweep.parquet` written as the runs come (runs 0, 1, ... in order), a row group at a time.
pub struct ParquetSink {
    writer: SerializedFileWriter<std::fs::File>,
    labels: usize,
    written: usize,
    buffer: Vec<Record>,
    path: std::path::PathBuf,
}

impl ParquetSink {
    /// Creates `path` for a sweep with these label columns.
    pub fn create(path: &Path, columns_of_labels: &[String]) -> Result<Self> {
        let names: Vec<String> = csv_header(columns_of_labels)
            .trim_end()
            .split(',')
            .map(str::to_string)
            .collect();
        let fields = columns(0, columns_of_labels.len(), &[])
            .iter()
            .zip(&names)
            .map(|(values, name)| field(name, values))
            .collect::<Result<Vec<_>>>()?;
        let schema = Arc::new(Type::group_type_builder("sweep").with_fields(fields).build()?);
        let file = std::fs::File::create(path).with_context(|| format!("creating {}", path.display()))?;
        let properties = Arc::new(
            WriterProperties::builder()
                .set_compression(Compression::SNAPPY)
                .build(),
        );
        Ok(Self {
            writer: SerializedFileWriter::new(file, schema, properties)?,
            labels: columns_of_labels.len(),
            written: 0,
            buffer: Vec::with_capacity(ROW_GROUP),
            path: path.to_path_buf(),
        })
    }

    /// Adds the next run's record.
    pub fn push(&mut self, record: Record) -> Result<()> {
        self.buffer.push(record);
        if self.buffer.len() == ROW_GROUP {
            self.flush()?;
        }
        Ok(())
    }

    fn flush(&mut self) -> Result<()> {
        if self.buffer.is_empty() {
            return Ok(());
        }
        let mut row_group = self.writer.next_row_group()?;
        let mut values = columns(self.written, self.labels, &self.buffer).into_iter();
        while let Some(mut column) = row_group.next_column()? {
            write_column(column.untyped(), &values.next().expect("one per field"))?;
            column.close()?;
        }
        row_group.close()?;
        self.written += self.buffer.len();
        self.buffer.clear();
        Ok(())
    }

    /// Writes the last row group and the footer.
    pub fn finish(mut self) -> Result<()> {
        self.flush()?;
        self.writer
            .close()
            .with_context(|| format!("writing {}", self.path.display()))?;
        Ok(())
    }
}
