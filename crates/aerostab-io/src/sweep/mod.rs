//! The sweep engine: one simulation per case over a grid (or zip)
//! of values of configuration keys, run in parallel, one row per case streamed
//! to `cases.csv` and `cases.parquet` in an output folder.
//!
//! - [`Axis::parse`] reads `--vary KEY=SPEC`; [`Plan`] combines axes and
//!   computes case `i` from its index ([`Plan::values`]), nothing is stored.
//! - [`run_sweep`] runs the cases in chunks of [`CHUNK_CASES`] on a dedicated
//!   rayon pool, collects each chunk in case order and appends it to both
//!   files, so the files are byte-identical for any thread count. Parquet row
//!   groups hold [`ROW_GROUP_ROWS`] rows counted from case 0.
//! - While running, the files are `cases.csv.partial` and
//!   `cases.parquet.partial` next to `study.json` (a [`Manifest`]); they are
//!   renamed on completion. A partial study is resumed from its CSV (the
//!   Parquet file is rebuilt from it), giving the same bytes as an
//!   uninterrupted run.
//! - Row layout: `case` (u64), one column per axis named by its key, the
//!   runner's columns, `status` (`ok` | `failed`), `error` (empty when ok).
//!   CSV floats use Rust's `{}` format (shortest round trip), absent values are
//!   empty fields; Parquet has `case` UInt64, the inputs Float64, the runner
//!   columns nullable Float64, `status` and `error` Utf8 (SNAPPY compressed).
//!   Error messages are written on one line (line breaks become `\n`).
//!
//! This module depends on nothing else in its crate.

mod batch;
mod manifest;
mod plan;
mod resume;
mod run;
mod sink;
mod spec;
#[cfg(test)]
mod tests;

use std::path::PathBuf;

pub use batch::{StudyWriter, read_rows_parquet, rows_parquet, write_study};
pub use manifest::{MANIFEST_FORMAT, Manifest, ManifestAxis, read_manifest};
pub use plan::{Combine, Plan};
pub use run::{Progress, SweepOptions, SweepSummary, run_range, run_sweep, worker_threads};
pub use sink::{CaseStatus, CsvTable, Row, read_csv_rows, read_study};
pub use spec::{Axis, Bounds, parse_values};

/// Cases run in parallel between two appends to the files. A constant, so the
/// files do not depend on the thread count.
pub const CHUNK_CASES: usize = 256;
/// Rows per Parquet row group, counted from case 0.
pub const ROW_GROUP_ROWS: usize = 8192;
/// The most values one axis may have.
pub const MAX_AXIS_VALUES: usize = 10_000_000;
/// The manifest's file name.
pub const MANIFEST_FILE: &str = "study.json";
/// The finished CSV file's name.
pub const CSV_FILE: &str = "cases.csv";
/// The finished Parquet file's name.
pub const PARQUET_FILE: &str = "cases.parquet";
/// Appended to the file names while the study runs.
pub const PARTIAL_SUFFIX: &str = ".partial";

/// Runs one case of a study; implemented by the caller. Called from several
/// threads at once.
pub trait CaseRunner: Sync {
    /// Output columns after the input columns (e.g. every metric and derived
    /// quantity), fixed for the study.
    fn columns(&self) -> Vec<String>;
    /// One case: the values of the varied keys, in axis order. Ok(values, one
    /// per column, None = absent) or Err(why), recorded by its `Display`. A
    /// panic is caught and recorded as the failure `panicked: <message>`.
    fn run(&self, index: usize, inputs: &[f64]) -> Result<Vec<Option<f64>>, CaseFailure>;
}

/// Why a case failed: any error, recorded in the row by its message.
pub type CaseFailure = Box<dyn std::error::Error + Send + Sync>;

/// Everything that can go wrong in a study.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// A `--vary` (or `--locus`, `--boundary`, `--bounds`) argument is
    /// malformed; says what is allowed.
    #[error("invalid {flag} `{arg}`: {msg}")]
    Vary {
        flag: String,
        arg: String,
        msg: String,
    },
    /// The axes do not make a study (none, duplicates, zip lengths, size).
    #[error("invalid study: {0}")]
    Plan(String),
    /// The runner's column names clash or are empty.
    #[error("invalid runner columns: {0}")]
    Columns(String),
    /// The folder holds a study and resume was not asked for.
    #[error(
        "{} already holds a {state} study; resume it (--resume, or resume=True from Python), or choose another folder",
        .dir.display()
    )]
    Exists { dir: PathBuf, state: &'static str },
    /// Resume asked for, but the study in the folder is another one.
    #[error(
        "cannot resume the study in {}: {}; use the same configuration, or another folder",
        .dir.display(),
        .differences.join("; ")
    )]
    Mismatch {
        dir: PathBuf,
        differences: Vec<String>,
    },
    /// A file of the study is not what it should be.
    #[error("{}: {msg}", .path.display())]
    Format { path: PathBuf, msg: String },
    #[error("{action} {}: {source}", .path.display())]
    Io {
        action: &'static str,
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("CSV {}: {source}", .path.display())]
    Csv { path: PathBuf, source: csv::Error },
    #[error("Parquet {}: {source}", .path.display())]
    Parquet {
        path: PathBuf,
        source: parquet::errors::ParquetError,
    },
    /// The worker threads could not be started.
    #[error("cannot start the worker threads: {0}")]
    Pool(String),
}
