//! A study run in batches: a batch's rows as a Parquet partition (the
//! same schema as `cases.parquet`), read back, and the rows of every batch
//! written as the study's files, byte for byte those of [`run_sweep`].
//!
//! [`run_sweep`]: super::run_sweep

use std::fs::{self, File};
use std::path::Path;

use arrow_array::cast::AsArray;
use arrow_array::types::{Float64Type, UInt64Type};
use arrow_array::{Array, RecordBatch, RecordBatchReader};
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;

use super::resume::{Paths, io_err};
use super::sink::{CaseStatus, CsvSink, CsvTable, ParquetSink, Row, header};
use super::{Manifest, Plan, SweepError, read_manifest};

/// The rows of a batch as a Parquet file's bytes, in the schema of
/// `cases.parquet` (the case numbers are the study's).
///
/// # Errors
/// Only if the writer fails in memory.
pub fn rows_parquet(
    keys: &[String],
    columns: &[String],
    rows: &[Row],
) -> Result<Vec<u8>, SweepError> {
    let path = Path::new("a batch");
    let mut sink = ParquetSink::new(Vec::new(), path, keys, columns)?;
    for row in rows {
        sink.push(row.case as usize, &row.inputs, &row.outcome())?;
    }
    sink.into_inner()
}

/// The rows of a Parquet partition written by [`rows_parquet`] (or a whole
/// `cases.parquet`) with `n_inputs` input columns; `name` names it in
/// messages.
///
/// # Errors
/// The bytes are not such a file.
pub fn read_rows_parquet(
    bytes: Vec<u8>,
    n_inputs: usize,
    name: &str,
) -> Result<CsvTable, SweepError> {
    let format = |msg: String| SweepError::Format {
        path: name.into(),
        msg,
    };
    let parquet = |source| SweepError::Parquet {
        path: name.into(),
        source,
    };
    let reader = ParquetRecordBatchReaderBuilder::try_new(bytes::Bytes::from(bytes))
        .map_err(parquet)?
        .build()
        .map_err(parquet)?;
    let schema = reader.schema();
    let names: Vec<String> = schema.fields().iter().map(|f| f.name().clone()).collect();
    let n = names.len();
    if n < n_inputs + 3 || names[0] != "case" || names[n - 2] != "status" || names[n - 1] != "error"
    {
        return Err(format(format!(
            "columns are not `case`, {n_inputs} inputs, outputs, `status`, `error`"
        )));
    }
    let mut rows = Vec::new();
    for batch in reader {
        let batch: RecordBatch = batch.map_err(|e| format(e.to_string()))?;
        read_batch(&batch, n_inputs, &mut rows).map_err(format)?;
    }
    Ok(CsvTable {
        keys: names[1..=n_inputs].to_vec(),
        columns: names[n_inputs + 1..n - 2].to_vec(),
        rows,
    })
}

fn read_batch(batch: &RecordBatch, n_inputs: usize, rows: &mut Vec<Row>) -> Result<(), String> {
    let n = batch.num_columns();
    let wrong = |i: usize| format!("column {i} has the wrong type");
    let case = batch
        .column(0)
        .as_primitive_opt::<UInt64Type>()
        .ok_or_else(|| wrong(0))?;
    let floats = (1..n - 2)
        .map(|i| {
            batch
                .column(i)
                .as_primitive_opt::<Float64Type>()
                .ok_or_else(|| wrong(i))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let status = batch
        .column(n - 2)
        .as_string_opt::<i32>()
        .ok_or_else(|| wrong(n - 2))?;
    let error = batch
        .column(n - 1)
        .as_string_opt::<i32>()
        .ok_or_else(|| wrong(n - 1))?;
    for r in 0..batch.num_rows() {
        let value = |a: &&arrow_array::Float64Array| (!a.is_null(r)).then(|| a.value(r));
        let status = match status.value(r) {
            "ok" => CaseStatus::Ok,
            "failed" => CaseStatus::Failed,
            other => return Err(format!("status `{other}` is neither `ok` nor `failed`")),
        };
        rows.push(Row {
            case: case.value(r),
            inputs: floats[..n_inputs].iter().map(|a| a.value(r)).collect(),
            values: floats[n_inputs..].iter().map(value).collect(),
            status,
            error: error.value(r).to_owned(),
        });
    }
    Ok(())
}

/// Writes `rows` (every case of `plan`, in case order) as the finished study
/// in `dir`: `study.json`, `cases.csv` and `cases.parquet`, the same bytes as
/// [`run_sweep`](super::run_sweep) writes for the same study. See
/// [`StudyWriter`], which takes the rows a batch at a time.
///
/// # Errors
/// The rows are not the plan's cases 0..n, the folder holds another study,
/// or a file cannot be written.
pub fn write_study(
    dir: &Path,
    plan: &Plan,
    columns: &[String],
    fingerprint: &str,
    rows: &[Row],
) -> Result<(), SweepError> {
    let mut w = StudyWriter::new(dir, plan, columns, fingerprint)?;
    for row in rows {
        w.push(row)?;
    }
    w.finish()
}

/// Writes a finished study from its rows, pushed in case order: the files
/// are written as `.partial` and renamed by [`StudyWriter::finish`] once
/// every case is there, so no reader sees half a study (and a study with a
/// row missing or out of place is never renamed).
pub struct StudyWriter<'a> {
    paths: Paths,
    plan: &'a Plan,
    n_values: usize,
    csv: CsvSink,
    pq: ParquetSink,
    next: usize,
}

impl<'a> StudyWriter<'a> {
    /// Starts the study in `dir` (created when missing).
    ///
    /// # Errors
    /// The folder holds another study, or a file cannot be created.
    pub fn new(
        dir: &Path,
        plan: &'a Plan,
        columns: &[String],
        fingerprint: &str,
    ) -> Result<StudyWriter<'a>, SweepError> {
        let keys = plan.keys();
        let p = Paths::new(dir);
        fs::create_dir_all(&p.dir).map_err(io_err("creating", &p.dir))?;
        let manifest = Manifest::new(plan, columns, fingerprint);
        if p.manifest.exists() {
            let differences = read_manifest(&p.dir)?.differences(&manifest);
            if !differences.is_empty() {
                return Err(SweepError::Mismatch {
                    dir: p.dir,
                    differences,
                });
            }
        }
        manifest.write(&p.dir)?;
        let file = File::create(&p.csv_partial).map_err(io_err("creating", &p.csv_partial))?;
        let mut csv = CsvSink::new(file, &p.csv_partial);
        csv.write_header(&header(&keys, columns))?;
        let file =
            File::create(&p.parquet_partial).map_err(io_err("creating", &p.parquet_partial))?;
        let pq = ParquetSink::new(file, &p.parquet_partial, &keys, columns)?;
        Ok(StudyWriter {
            paths: p,
            plan,
            n_values: columns.len(),
            csv,
            pq,
            next: 0,
        })
    }

    /// Appends the next case's row.
    ///
    /// # Errors
    /// The row is not the next case of the plan, or cannot be written.
    pub fn push(&mut self, row: &Row) -> Result<(), SweepError> {
        let i = self.next;
        if i >= self.plan.len() || row.case != i as u64 || row.inputs != self.plan.values(i) {
            return Err(SweepError::Plan(format!(
                "row {i} is case {} with inputs {:?}, not case {i} of the study's {}",
                row.case,
                row.inputs,
                self.plan.len()
            )));
        }
        let outcome = row.outcome();
        self.csv
            .write_row(i, &row.inputs, &outcome, self.n_values)?;
        self.pq.push(i, &row.inputs, &outcome)?;
        self.next += 1;
        Ok(())
    }

    /// Writes the footers and renames the files to their finished names.
    ///
    /// # Errors
    /// A case is missing, or a file cannot be written or renamed.
    pub fn finish(self) -> Result<(), SweepError> {
        if self.next != self.plan.len() {
            return Err(SweepError::Plan(format!(
                "{} rows for a study of {} cases",
                self.next,
                self.plan.len()
            )));
        }
        let p = self.paths;
        self.pq.finish()?;
        self.csv.finish()?;
        fs::rename(&p.parquet_partial, &p.parquet)
            .map_err(io_err("renaming", &p.parquet_partial))?;
        fs::rename(&p.csv_partial, &p.csv).map_err(io_err("renaming", &p.csv_partial))?;
        Ok(())
    }
}
