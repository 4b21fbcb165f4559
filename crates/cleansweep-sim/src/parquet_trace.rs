//! `trace.parquet`: the trace of `trace.csv` (the same columns, one row per agent per time unit from
//! `t = 0`) as Parquet, for runs too big for text. The recorder streams it: rows gather in column buffers
//! and go out as a record batch every [`BATCH_ROWS`] rows, in row groups of at most [`ROW_GROUP_ROWS`],
//! so a run holds at most a row group of its trace in memory, whatever its length. Snappy-compressed;
//! pandas, polars and DuckDB read it as they read any Parquet file.
//!
//! Columns: `t` and `agent` (uint32), `x`, `y` and `heading` (float64: the engine's own bits, as the CSV's
//! shortest round-trip text gives them), `state` (the state's name, as in the CSV) and `vacuum` (boolean).

use crate::recorder::{Frame, Recorder, RunInfo};
use crate::run::TraceRow;
use arrow_array::{
    Array, ArrayRef, BooleanArray, Float64Array, RecordBatch, StringArray, UInt32Array,
};
use arrow_schema::{DataType, Field, Schema, SchemaRef};
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use parquet::arrow::ArrowWriter;
use parquet::basic::Compression;
use parquet::file::properties::WriterProperties;
use std::io::{self, Write};
use std::path::Path;
use std::sync::Arc;

/// Rows per record batch handed to the writer.
pub const BATCH_ROWS: usize = 1 << 16;
/// Rows per Parquet row group (what a reader can skip to, and what the writer holds at most).
pub const ROW_GROUP_ROWS: usize = 1 << 20;

/// The trace's Arrow schema.
pub fn schema() -> SchemaRef {
    Arc::new(Schema::new(vec![
        Field::new("t", DataType::UInt32, false),
        Field::new("agent", DataType::UInt32, false),
        Field::new("x", DataType::Float64, false),
        Field::new("y", DataType::Float64, false),
        Field::new("heading", DataType::Float64, false),
        Field::new("state", DataType::Utf8, false),
        Field::new("vacuum", DataType::Boolean, false),
    ]))
}

/// The columns of the rows not yet written.
#[derive(Default)]
struct Columns {
    t: Vec<u32>,
    agent: Vec<u32>,
    x: Vec<f64>,
    y: Vec<f64>,
    heading: Vec<f64>,
    state: Vec<u16>,
    vacuum: Vec<bool>,
}

impl Columns {
    fn push(&mut self, r: &TraceRow) {
        self.t.push(r.t);
        self.agent.push(r.agent);
        self.x.push(r.x);
        self.y.push(r.y);
        self.heading.push(r.heading);
        self.state.push(r.state);
        self.vacuum.push(r.vacuum);
    }

    fn len(&self) -> usize {
        self.t.len()
    }

    /// The rows as a record batch (the buffers emptied).
    fn take_batch(&mut self, names: &[String]) -> Result<RecordBatch, arrow_schema::ArrowError> {
        let state = StringArray::from_iter_values(self.state.iter().map(|&s| &names[s as usize]));
        self.state.clear();
        let cols: Vec<ArrayRef> = vec![
            Arc::new(UInt32Array::from(std::mem::take(&mut self.t))),
            Arc::new(UInt32Array::from(std::mem::take(&mut self.agent))),
            Arc::new(Float64Array::from(std::mem::take(&mut self.x))),
            Arc::new(Float64Array::from(std::mem::take(&mut self.y))),
            Arc::new(Float64Array::from(std::mem::take(&mut self.heading))),
            Arc::new(state),
            Arc::new(BooleanArray::from(std::mem::take(&mut self.vacuum))),
        ];
        RecordBatch::try_new(schema(), cols)
    }
}

/// `trace.parquet`, streamed to a writer as the run goes. The first error stops the writing and is kept
/// for [`ParquetTrace::finish`].
pub struct ParquetTrace<W: Write + Send> {
    writer: Option<ArrowWriter<W>>,
    rows: Columns,
    state_names: Vec<String>,
    error: Option<io::Error>,
}

fn io_err(e: impl std::fmt::Display) -> io::Error {
    io::Error::other(format!("trace.parquet: {e}"))
}

impl<W: Write + Send> ParquetTrace<W> {
    pub fn new(out: W) -> io::Result<ParquetTrace<W>> {
        let props = WriterProperties::builder()
            .set_compression(Compression::SNAPPY)
            .set_max_row_group_size(ROW_GROUP_ROWS)
            .set_created_by(format!("cleansweep {}", env!("CARGO_PKG_VERSION")))
            .build();
        let writer = ArrowWriter::try_new(out, schema(), Some(props)).map_err(io_err)?;
        Ok(ParquetTrace {
            writer: Some(writer),
            rows: Columns::default(),
            state_names: Vec::new(),
            error: None,
        })
    }

    fn flush_rows(&mut self) -> io::Result<()> {
        if self.rows.len() == 0 {
            return Ok(());
        }
        let batch = self.rows.take_batch(&self.state_names).map_err(io_err)?;
        let w = self
            .writer
            .as_mut()
            .ok_or_else(|| io_err("already closed"))?;
        w.write(&batch).map_err(io_err)
    }

    /// Write what is left, close the file and hand back the writer, or the first error met.
    pub fn finish(mut self) -> io::Result<W> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        self.flush_rows()?;
        let w = self.writer.take().ok_or_else(|| io_err("already closed"))?;
        w.into_inner().map_err(io_err)
    }

    fn write(&mut self, f: &Frame) -> io::Result<()> {
        for r in f.trace_rows() {
            self.rows.push(&r);
        }
        if self.rows.len() >= BATCH_ROWS {
            self.flush_rows()?;
        }
        Ok(())
    }
}

impl<W: Write + Send> Recorder for ParquetTrace<W> {
    fn start(&mut self, run: &RunInfo, first: &Frame) {
        self.state_names = run.state_names.to_vec();
        self.tick(first);
    }
    fn tick(&mut self, f: &Frame) {
        if self.error.is_none() {
            if let Err(e) = self.write(f) {
                self.error = Some(e);
            }
        }
    }
}

/// A trace read back from `trace.parquet`: its columns, with `state` as indices into `state_names`
/// (`known` first, in their order, then any other names in the order they appear).
#[derive(Debug, Default)]
pub struct TraceColumns {
    pub t: Vec<u32>,
    pub agent: Vec<u32>,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub heading: Vec<f64>,
    pub state: Vec<u16>,
    pub vacuum: Vec<bool>,
    pub state_names: Vec<String>,
}

/// Read `trace.parquet` at `path`; errors say what is wrong with which column or row group.
pub fn read(path: &Path, known: &[String]) -> Result<TraceColumns, String> {
    let shown = path.display();
    let file = std::fs::File::open(path).map_err(|e| format!("{shown}: {e}"))?;
    let reader = ParquetRecordBatchReaderBuilder::try_new(file)
        .and_then(|b| b.with_batch_size(BATCH_ROWS).build())
        .map_err(|e| format!("{shown}: not a readable Parquet file ({e})"))?;
    let mut out = TraceColumns {
        state_names: known.to_vec(),
        ..TraceColumns::default()
    };
    for (k, batch) in reader.enumerate() {
        let batch = batch.map_err(|e| format!("{shown}: batch {k}: {e}"))?;
        read_batch(&batch, &mut out).map_err(|e| format!("{shown}: {e}"))?;
    }
    Ok(out)
}

fn column<'a, T: Array + 'static>(
    b: &'a RecordBatch,
    name: &str,
    ty: &str,
) -> Result<&'a T, String> {
    let c = b.column_by_name(name).ok_or_else(|| {
        format!("missing column `{name}` (expected t, agent, x, y, heading, state, vacuum)")
    })?;
    if c.null_count() > 0 {
        return Err(format!("column `{name}` has empty values"));
    }
    c.as_any()
        .downcast_ref::<T>()
        .ok_or_else(|| format!("column `{name}` is {}, expected {ty}", c.data_type()))
}

fn read_batch(b: &RecordBatch, out: &mut TraceColumns) -> Result<(), String> {
    out.t
        .extend(column::<UInt32Array>(b, "t", "uint32")?.values());
    out.agent
        .extend(column::<UInt32Array>(b, "agent", "uint32")?.values());
    out.x
        .extend(column::<Float64Array>(b, "x", "float64")?.values());
    out.y
        .extend(column::<Float64Array>(b, "y", "float64")?.values());
    out.heading
        .extend(column::<Float64Array>(b, "heading", "float64")?.values());
    for s in column::<StringArray>(b, "state", "a string")?
        .iter()
        .flatten()
    {
        let k = match out.state_names.iter().position(|n| n == s) {
            Some(k) => k,
            None => {
                out.state_names.push(s.to_string());
                out.state_names.len() - 1
            }
        };
        out.state.push(k as u16);
    }
    out.vacuum.extend(
        column::<BooleanArray>(b, "vacuum", "boolean")?
            .iter()
            .flatten(),
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{record, run, RunConfig};

    #[test]
    fn the_parquet_trace_reads_back_to_the_csv_trace_bit_for_bit() {
        let mut cfg = RunConfig::paper(2);
        cfg.agents = 3;
        cfg.max_steps = 700;
        let r = run(&cfg).unwrap();
        let scratch = tempfile::tempdir().unwrap();
        let dir = scratch.path();
        let streamed = record::run_to_dir(&cfg, dir, record::TraceFile::Parquet).unwrap();
        assert_eq!(streamed.summary.to_json(), r.summary.to_json());
        assert!(!dir.join("trace.csv").exists());
        let back = read(&dir.join("trace.parquet"), &r.state_names).unwrap();
        assert_eq!(back.t.len(), r.trace.len());
        assert_eq!(back.state_names, r.state_names);
        for (k, row) in r.trace.iter().enumerate() {
            assert_eq!(
                (back.t[k], back.agent[k], back.state[k], back.vacuum[k]),
                (row.t, row.agent, row.state, row.vacuum)
            );
            assert_eq!(back.x[k].to_bits(), row.x.to_bits());
            assert_eq!(back.y[k].to_bits(), row.y.to_bits());
            assert_eq!(back.heading[k].to_bits(), row.heading.to_bits());
        }
    }

    #[test]
    fn a_file_that_is_not_parquet_is_named_in_the_error() {
        let scratch = tempfile::tempdir().unwrap();
        let p = scratch.path().join("trace.parquet");
        std::fs::write(&p, "t,agent\n1,2\n").unwrap();
        let e = read(&p, &[]).unwrap_err();
        assert!(e.contains("not a readable Parquet file"), "{e}");
        assert!(e.contains(&p.display().to_string()), "{e}");
    }
}
