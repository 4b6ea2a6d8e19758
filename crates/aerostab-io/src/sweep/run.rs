//! Running a study: options, summary, and the chunked parallel loop.

use std::fs::{self, File};
use std::ops::Range;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;

use super::resume::{Paths, State, io_err, recover, scan_rows, state};
use super::sink::{CsvSink, Outcome, ParquetSink, Row, header};
use super::{
    CHUNK_CASES, CSV_FILE, CaseRunner, Manifest, PARQUET_FILE, Plan, SweepError, read_manifest,
};

/// How and where to run a study.
#[derive(Debug, Clone)]
pub struct SweepOptions<'a> {
    /// The output folder (created when missing).
    pub out_dir: &'a Path,
    /// Worker threads; `None` (or `Some(0)`) uses all cores. More threads
    /// than the machine has cores are capped at its core count: they would
    /// only compete for the same cores (the outputs do not depend on it).
    pub threads: Option<usize>,
    /// Continue a partial study in `out_dir` (or start one when there is none).
    pub resume: bool,
    /// Identity of the configuration, compared on resume.
    pub fingerprint: String,
    /// When set, the study stops before its next chunk, leaving partial files.
    pub cancel: Option<&'a AtomicBool>,
}

impl<'a> SweepOptions<'a> {
    /// A fresh study in `out_dir` on all cores, empty fingerprint, no cancel flag.
    pub fn new(out_dir: &'a Path) -> SweepOptions<'a> {
        SweepOptions {
            out_dir,
            threads: None,
            resume: false,
            fingerprint: String::new(),
            cancel: None,
        }
    }
}

/// Reported once before the first chunk and after every chunk.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Progress {
    /// Cases whose rows are written, resumed ones included.
    pub done: usize,
    pub total: usize,
    /// Failed cases among the `done` ones.
    pub failed: usize,
    /// Cases taken over from a partial study (part of `done`).
    pub skipped: usize,
}

/// What a call of [`run_sweep`] did.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SweepSummary {
    pub total: usize,
    /// Cases run by this call.
    pub ran: usize,
    /// Cases taken over from a partial or finished study.
    pub skipped: usize,
    /// Failed cases among the `skipped + ran` rows of the study.
    pub failed: usize,
    /// Stopped by the cancel flag; the files are still the `.partial` ones.
    pub interrupted: bool,
    /// Where the CSV rows are: `cases.csv`, or `cases.csv.partial` when interrupted.
    pub csv_path: PathBuf,
    /// Where the Parquet rows are: `cases.parquet`, or `cases.parquet.partial`
    /// (without a footer, not readable) when interrupted.
    pub parquet_path: PathBuf,
}

impl SweepSummary {
    /// The summary as the CLI's `--json` prints it.
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::json!({
            "cases": self.total,
            "ran": self.ran,
            "skipped_resumed": self.skipped,
            "failed": self.failed,
            "interrupted": self.interrupted,
            "csv": self.csv_path,
            "parquet": self.parquet_path,
        })
    }
}

/// Header names must be unique and not empty; `case`, `status` and `error` are taken.
fn check_columns(keys: &[String], columns: &[String]) -> Result<(), SweepError> {
    for (i, c) in columns.iter().enumerate() {
        let why = if c.is_empty() {
            "is empty"
        } else if ["case", "status", "error"].contains(&c.as_str()) {
            "is a reserved column name"
        } else if keys.contains(c) {
            "is also a varied key"
        } else if columns[..i].contains(c) {
            "appears twice"
        } else {
            continue;
        };
        return Err(SweepError::Columns(format!("column `{c}` {why}")));
    }
    if let Some(k) = keys
        .iter()
        .find(|k| ["case", "status", "error"].contains(&k.as_str()))
    {
        return Err(SweepError::Columns(format!(
            "varied key `{k}` is a reserved column name"
        )));
    }
    Ok(())
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "non-text panic payload".to_string()
    }
}

/// The pool size for a requested thread count: all cores for `None` or 0,
/// never more than the cores there are.
pub fn worker_threads(requested: Option<usize>) -> usize {
    let cores = std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get);
    match requested {
        None | Some(0) => cores,
        Some(n) => n.min(cores),
    }
}

/// Runs case `index`; a panic in the runner becomes a failure.
fn run_case(
    plan: &Plan,
    runner: &dyn CaseRunner,
    index: usize,
    n_values: usize,
) -> (Vec<f64>, Outcome) {
    let inputs = plan.values(index);
    let outcome = match catch_unwind(AssertUnwindSafe(|| runner.run(index, &inputs))) {
        Ok(Ok(values)) if values.len() == n_values => Ok(values),
        Ok(Ok(values)) => Err(format!(
            "runner returned {} values for {n_values} columns",
            values.len()
        )),
        Ok(Err(why)) => Err(why.to_string()),
        Err(payload) => Err(format!("panicked: {}", panic_message(payload.as_ref()))),
    };
    (inputs, outcome)
}

/// Runs the cases `range` in parallel on `pool`, in case order; None when
/// `cancel` was set before every case had started (a running case finishes).
fn run_chunk(
    pool: &rayon::ThreadPool,
    plan: &Plan,
    runner: &dyn CaseRunner,
    range: Range<usize>,
    cancel: Option<&AtomicBool>,
) -> Option<Vec<(Vec<f64>, Outcome)>> {
    let n_values = runner.columns().len();
    let cancelled = || cancel.is_some_and(|c| c.load(Ordering::SeqCst));
    pool.install(|| {
        range
            .into_par_iter()
            .map(|i| (!cancelled()).then(|| run_case(plan, runner, i, n_values)))
            .collect()
    })
}

fn pool(threads: Option<usize>) -> Result<rayon::ThreadPool, SweepError> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(worker_threads(threads))
        .thread_name(|i| format!("study-{i}"))
        .build()
        .map_err(|e| SweepError::Pool(e.to_string()))
}

/// Runs the cases `range` of `plan` (a batch of a study run in pieces) on
/// `threads` threads, and returns their rows in case order, as [`run_sweep`]
/// would write them; None when `cancel` stopped it.
///
/// # Errors
/// The range reaches past the plan, or the threads cannot start.
pub fn run_range(
    plan: &Plan,
    runner: &dyn CaseRunner,
    range: Range<usize>,
    threads: Option<usize>,
    cancel: Option<&AtomicBool>,
) -> Result<Option<Vec<Row>>, SweepError> {
    if range.start > range.end || range.end > plan.len() {
        return Err(SweepError::Plan(format!(
            "cases {}..{} are not within the study's {} cases",
            range.start,
            range.end,
            plan.len()
        )));
    }
    check_columns(&plan.keys(), &runner.columns())?;
    let pool = pool(threads)?;
    let n_values = runner.columns().len();
    let mut rows = Vec::with_capacity(range.len());
    let mut next = range.start;
    while next < range.end {
        let end = (next + CHUNK_CASES).min(range.end);
        let Some(outcomes) = run_chunk(&pool, plan, runner, next..end, cancel) else {
            return Ok(None);
        };
        rows.extend(
            (next..end)
                .zip(outcomes)
                .map(|(case, (inputs, outcome))| Row::new(case as u64, inputs, outcome, n_values)),
        );
        next = end;
    }
    Ok(Some(rows))
}

/// Runs every case of `plan` not yet in `opts.out_dir`, in parallel, writing
/// one row per case to `cases.csv` and `cases.parquet` (see the module docs).
pub fn run_sweep(
    plan: &Plan,
    runner: &dyn CaseRunner,
    opts: &SweepOptions,
    progress: &(dyn Fn(Progress) + Sync),
) -> Result<SweepSummary, SweepError> {
    let keys = plan.keys();
    let columns = runner.columns();
    check_columns(&keys, &columns)?;
    let header = header(&keys, &columns);
    let p = Paths::new(opts.out_dir);
    fs::create_dir_all(&p.dir).map_err(io_err("creating", &p.dir))?;
    let manifest = Manifest::new(plan, &columns, &opts.fingerprint);
    let total = plan.len();
    let state = state(&p)?;
    if state != State::Empty {
        if !opts.resume {
            return Err(SweepError::Exists {
                dir: p.dir,
                state: if state == State::Partial {
                    "partial"
                } else {
                    "finished"
                },
            });
        }
        let differences = read_manifest(&p.dir)?.differences(&manifest);
        if !differences.is_empty() {
            return Err(SweepError::Mismatch {
                dir: p.dir,
                differences,
            });
        }
    }
    let summary = |ran, skipped, failed, interrupted: bool| {
        let (csv_path, parquet_path) = if interrupted {
            (p.csv_partial.clone(), p.parquet_partial.clone())
        } else {
            (p.csv.clone(), p.parquet.clone())
        };
        SweepSummary {
            total,
            ran,
            skipped,
            failed,
            interrupted,
            csv_path,
            parquet_path,
        }
    };
    match state {
        State::Broken => {
            return Err(SweepError::Format {
                path: p.dir.clone(),
                msg: format!(
                    "holds only one of {CSV_FILE} and {PARQUET_FILE}; cannot resume, \
                     use another folder"
                ),
            });
        }
        State::Finished => {
            let limit = fs::metadata(&p.csv)
                .map_err(io_err("reading", &p.csv))?
                .len();
            let scan = scan_rows(&p.csv, limit, &header, plan, &mut |_| Ok(()))?;
            if scan.rows != total {
                return Err(SweepError::Format {
                    path: p.csv.clone(),
                    msg: format!("holds {} good rows of {total}", scan.rows),
                });
            }
            progress(Progress {
                done: total,
                total,
                failed: scan.failed,
                skipped: total,
            });
            return Ok(summary(0, total, scan.failed, false));
        }
        State::Empty | State::Partial => {}
    }
    let pool = pool(opts.threads)?;
    let (mut csv, mut pq, skipped, mut failed) = if state == State::Empty {
        manifest.write(&p.dir)?;
        let file = File::create(&p.csv_partial).map_err(io_err("creating", &p.csv_partial))?;
        let mut csv = CsvSink::new(file, &p.csv_partial);
        csv.write_header(&header)?;
        csv.flush()?;
        let file =
            File::create(&p.parquet_partial).map_err(io_err("creating", &p.parquet_partial))?;
        let pq = ParquetSink::new(file, &p.parquet_partial, &keys, &columns)?;
        (csv, pq, 0, 0)
    } else {
        recover(&p, plan, &header, &columns)?
    };
    let report = |done, failed| {
        progress(Progress {
            done,
            total,
            failed,
            skipped,
        })
    };
    report(skipped, failed);
    let n_values = columns.len();
    let mut next = skipped;
    while next < total {
        if opts.cancel.is_some_and(|c| c.load(Ordering::SeqCst)) {
            csv.flush()?;
            return Ok(summary(next - skipped, skipped, failed, true));
        }
        let end = ((next / CHUNK_CASES + 1) * CHUNK_CASES).min(total);
        let Some(outcomes) = run_chunk(&pool, plan, runner, next..end, opts.cancel) else {
            // Cancelled within the chunk: its rows are dropped, not written
            // as failures, and a resume runs them again.
            csv.flush()?;
            return Ok(summary(next - skipped, skipped, failed, true));
        };
        for (i, (inputs, outcome)) in (next..end).zip(&outcomes) {
            csv.write_row(i, inputs, outcome, n_values)?;
            pq.push(i, inputs, outcome)?;
            failed += usize::from(outcome.is_err());
        }
        csv.flush()?;
        next = end;
        report(next, failed);
    }
    pq.finish()?;
    csv.finish()?;
    fs::rename(&p.parquet_partial, &p.parquet).map_err(io_err("renaming", &p.parquet_partial))?;
    fs::rename(&p.csv_partial, &p.csv).map_err(io_err("renaming", &p.csv_partial))?;
    if let Ok(dir) = File::open(&p.dir) {
        // Makes the renames durable where directories can be synced; best effort.
        let _ = dir.sync_all();
    }
    Ok(summary(total - skipped, skipped, failed, false))
}
