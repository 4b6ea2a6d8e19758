//! Studies: a sweep or a Monte Carlo study run in this process with the
//! sweep engine, or in batches (`run_batch`) whose rows `finish_study`
//! writes into the same files. A study travels as the JSON of
//! [`StudySpec`], so a Dask worker rebuilds it from text.

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use aerostab_io::data_commands::CommandError;
use aerostab_io::montecarlo::{McReport, write_report};
use aerostab_io::output::write_atomic;
use aerostab_io::study::{Study, StudySpec, StudyWriter, read_rows_parquet, rows_parquet};
use aerostab_io::sweep::{CSV_FILE, CaseStatus, PARQUET_FILE, SweepSummary, read_study};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use pythonize::pythonize;
use serde_json::Value;

use crate::data::command_error;
use crate::{config_error, detached, run_error};

/// The study last prepared in this process, by its spec's JSON: the batches
/// of one study on one worker reuse its plan and its built aerostats.
static PREPARED: Mutex<Option<(String, Arc<Study>)>> = Mutex::new(None);

fn prepare(spec_json: &str) -> PyResult<Arc<Study>> {
    let mut last = PREPARED.lock().unwrap_or_else(|p| p.into_inner());
    if let Some((json, study)) = last.as_ref()
        && json == spec_json
    {
        return Ok(study.clone());
    }
    let spec: StudySpec =
        serde_json::from_str(spec_json).map_err(|e| config_error(format!("not a study: {e}")))?;
    let study = Arc::new(spec.prepare().map_err(command_error)?);
    *last = Some((spec_json.to_owned(), study.clone()));
    Ok(study)
}

/// The shape of a study: its number of cases, input keys, output columns
/// and fingerprint. Checks the spec as running it would.
#[pyfunction]
pub fn study_plan<'py>(py: Python<'py>, spec: &str) -> PyResult<Bound<'py, PyDict>> {
    let study = prepare(spec)?;
    let out = PyDict::new(py);
    out.set_item("cases", study.plan.len())?;
    out.set_item("keys", study.plan.keys())?;
    out.set_item("columns", study.columns())?;
    out.set_item("fingerprint", &study.fingerprint)?;
    Ok(out)
}

/// What a finished (or stopped) study reports, with the Monte Carlo summary.
fn outcome<'py>(
    py: Python<'py>,
    summary: &SweepSummary,
    report: Option<&McReport>,
) -> PyResult<Bound<'py, PyDict>> {
    let mut value = summary.to_json();
    value["report"] = report.map_or(Value::Null, McReport::to_json);
    pythonize(py, &value)
        .map_err(|e| run_error(e.to_string()))?
        .cast_into::<PyDict>()
        .map_err(Into::into)
}

/// A finished study's Monte Carlo summary, written next to its rows.
fn report(study: &Study, dir: &Path) -> Result<Option<McReport>, CommandError> {
    if study.montecarlo.is_none() {
        return Ok(None);
    }
    let table = read_study(dir).map_err(|e| CommandError::Run(e.to_string()))?;
    let report = study.summarise(&table)?;
    if let Some(r) = &report {
        write_report(r, dir).map_err(|e| CommandError::Run(e.to_string()))?;
    }
    Ok(report)
}

/// Runs the whole study in `out_dir` on `threads` threads (all cores by
/// default), resuming a partial one when `resume`. Ctrl-C stops it between
/// cases, leaving a study that `resume=True` continues.
#[pyfunction]
#[pyo3(signature = (spec, out_dir, threads = None, resume = false))]
pub fn run_study<'py>(
    py: Python<'py>,
    spec: &str,
    out_dir: PathBuf,
    threads: Option<usize>,
    resume: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let study = prepare(spec)?;
    let (summary, report) = detached(py, |cancel| {
        let summary = study.run(&out_dir, threads, resume, Some(cancel), &|_| {})?;
        let report = if summary.interrupted {
            None
        } else {
            report(&study, &out_dir)?
        };
        Ok::<_, CommandError>((summary, report))
    })?
    .map_err(command_error)?;
    outcome(py, &summary, report.as_ref())
}

/// Runs the cases `start..end` of the study and returns their rows as the
/// bytes of a Parquet file in the schema of `cases.parquet`; with `path`,
/// writes them there instead (atomically) and returns None.
#[pyfunction]
#[pyo3(signature = (spec, start, end, threads = None, path = None))]
pub fn run_batch<'py>(
    py: Python<'py>,
    spec: &str,
    start: usize,
    end: usize,
    threads: Option<usize>,
    path: Option<PathBuf>,
) -> PyResult<Option<Bound<'py, PyBytes>>> {
    let study = prepare(spec)?;
    let bytes = detached(py, |cancel| {
        let rows = study.run_range(start..end, threads, Some(cancel))?;
        // A cancelled batch is reported by the interrupt `detached` returns.
        let rows = rows.unwrap_or_default();
        rows_parquet(&study.plan.keys(), &study.columns(), &rows)
            .map_err(|e| CommandError::Run(e.to_string()))
    })?
    .map_err(command_error)?;
    match path {
        Some(path) => {
            write_atomic(&path, &bytes)
                .map_err(|e| run_error(format!("cannot write {}: {e}", path.display())))?;
            Ok(None)
        }
        None => Ok(Some(PyBytes::new(py, &bytes))),
    }
}

/// The rows of the batches `parts` (Parquet bytes, or paths of Parquet
/// files), in case order, written as the finished study in `out_dir`: the
/// same `study.json`, `cases.csv` and `cases.parquet` as `run_study`, and
/// the Monte Carlo summary.
#[pyfunction]
pub fn finish_study<'py>(
    py: Python<'py>,
    spec: &str,
    out_dir: PathBuf,
    parts: Vec<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let study = prepare(spec)?;
    enum Part {
        Bytes(Py<PyBytes>),
        File(PathBuf),
    }
    let mut sources: Vec<(String, Part)> = Vec::with_capacity(parts.len());
    for (i, part) in parts.iter().enumerate() {
        if let Ok(b) = part.cast::<PyBytes>() {
            sources.push((format!("batch {i}"), Part::Bytes(b.clone().unbind())));
        } else if let Ok(p) = part.extract::<PathBuf>() {
            sources.push((p.display().to_string(), Part::File(p)));
        } else {
            return Err(PyTypeError::new_err(
                "a batch is the bytes run_batch returned, or the path it wrote",
            ));
        }
    }
    let n_inputs = study.plan.keys().len();
    let (summary, report) = detached(py, |_| {
        let run = |e: &dyn std::fmt::Display| CommandError::Run(e.to_string());
        let columns = study.columns();
        let mut writer = StudyWriter::new(&out_dir, &study.plan, &columns, &study.fingerprint)
            .map_err(|e| run(&e))?;
        let mut failed = 0;
        // One part in memory at a time, besides the caller's bytes.
        for (name, part) in sources {
            let bytes = match part {
                Part::Bytes(b) => Python::attach(|py| b.bind(py).as_bytes().to_vec()),
                Part::File(p) => std::fs::read(&p)
                    .map_err(|e| run(&format!("cannot read {}: {e}", p.display())))?,
            };
            let table = read_rows_parquet(bytes, n_inputs, &name).map_err(|e| run(&e))?;
            for row in &table.rows {
                writer.push(row).map_err(|e| run(&e))?;
                failed += usize::from(row.status == CaseStatus::Failed);
            }
        }
        writer.finish().map_err(|e| run(&e))?;
        let summary = SweepSummary {
            total: study.plan.len(),
            ran: study.plan.len(),
            skipped: 0,
            failed,
            interrupted: false,
            csv_path: out_dir.join(CSV_FILE),
            parquet_path: out_dir.join(PARQUET_FILE),
        };
        Ok::<_, CommandError>((summary, report(&study, &out_dir)?))
    })?
    .map_err(command_error)?;
    outcome(py, &summary, report.as_ref())
}
