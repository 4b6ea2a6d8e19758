//! Resuming a sweep: which files in its folder mean which state, and taking over a
//! partial study (torn last line, Parquet rebuilt from the CSV).

use std::fs::{File, OpenOptions};
use std::io::{Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};

use super::sink::{CsvSink, ParquetSink, Row, parse_record};
use super::{CSV_FILE, CaseStatus, MANIFEST_FILE, PARQUET_FILE, PARTIAL_SUFFIX, Plan, SweepError};

pub(super) struct Paths {
    pub(super) dir: PathBuf,
    pub(super) manifest: PathBuf,
    pub(super) csv: PathBuf,
    pub(super) parquet: PathBuf,
    pub(super) csv_partial: PathBuf,
    pub(super) parquet_partial: PathBuf,
}

impl Paths {
    pub(super) fn new(dir: &Path) -> Paths {
        let partial = |name: &str| dir.join(format!("{name}{PARTIAL_SUFFIX}"));
        Paths {
            dir: dir.to_path_buf(),
            manifest: dir.join(MANIFEST_FILE),
            csv: dir.join(CSV_FILE),
            parquet: dir.join(PARQUET_FILE),
            csv_partial: partial(CSV_FILE),
            parquet_partial: partial(PARQUET_FILE),
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum State {
    Empty,
    Partial,
    Finished,
    /// One of `cases.csv`/`cases.parquet` without the other.
    Broken,
}

pub(super) fn io_err(
    action: &'static str,
    path: &Path,
) -> impl FnOnce(std::io::Error) -> SweepError {
    let path = path.to_path_buf();
    move |source| SweepError::Io {
        action,
        path,
        source,
    }
}

pub(super) fn exists(path: &Path) -> Result<bool, SweepError> {
    path.try_exists().map_err(io_err("checking", path))
}

pub(super) fn state(p: &Paths) -> Result<State, SweepError> {
    if exists(&p.csv_partial)? || exists(&p.parquet_partial)? {
        return Ok(State::Partial);
    }
    match (exists(&p.csv)?, exists(&p.parquet)?) {
        (true, true) => Ok(State::Finished),
        (true, false) | (false, true) => Ok(State::Broken),
        (false, false) if exists(&p.manifest)? => Ok(State::Partial),
        (false, false) => Ok(State::Empty),
    }
}

/// The byte length of the file's prefix that ends with its last `\n`.
pub(super) fn complete_prefix(path: &Path) -> Result<u64, SweepError> {
    let mut f = File::open(path).map_err(io_err("opening", path))?;
    let mut pos = f.metadata().map_err(io_err("reading", path))?.len();
    let mut buf = vec![0u8; 1 << 16];
    while pos > 0 {
        let n = pos.min(buf.len() as u64) as usize;
        pos -= n as u64;
        f.seek(SeekFrom::Start(pos))
            .map_err(io_err("reading", path))?;
        f.read_exact(&mut buf[..n])
            .map_err(io_err("reading", path))?;
        if let Some(i) = buf[..n].iter().rposition(|&b| b == b'\n') {
            return Ok(pos + i as u64 + 1);
        }
    }
    Ok(0)
}

pub(super) struct Scan {
    /// Byte offset after the last good row (0: not even a header).
    pub(super) end: u64,
    pub(super) rows: usize,
    pub(super) failed: usize,
}

/// Reads the good prefix of a study CSV: the header, then rows that parse, are
/// numbered 0, 1, 2, … and hold the plan's inputs. Stops at the first other row.
pub(super) fn scan_rows(
    path: &Path,
    limit: u64,
    header: &[String],
    plan: &Plan,
    visit: &mut dyn FnMut(&Row) -> Result<(), SweepError>,
) -> Result<Scan, SweepError> {
    let file = File::open(path).map_err(io_err("opening", path))?;
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .buffer_capacity(1 << 16)
        .from_reader(file.take(limit));
    let csv_err = |source: csv::Error| match source.kind() {
        csv::ErrorKind::Io(_) => Some(SweepError::Csv {
            path: path.to_path_buf(),
            source,
        }),
        _ => None,
    };
    let mut scan = Scan {
        end: 0,
        rows: 0,
        failed: 0,
    };
    let mut rec = csv::ByteRecord::new();
    match rdr.read_byte_record(&mut rec) {
        Ok(true) => {}
        Ok(false) => return Ok(scan),
        Err(e) => return csv_err(e).map_or(Ok(scan), Err),
    }
    if rec.iter().ne(header.iter().map(|h| h.as_bytes())) {
        return Err(SweepError::Format {
            path: path.to_path_buf(),
            msg: "the header does not match study.json".to_string(),
        });
    }
    scan.end = rdr.position().byte();
    let n_inputs = plan.axes().len();
    loop {
        match rdr.read_byte_record(&mut rec) {
            Ok(true) => {}
            Ok(false) => break,
            Err(e) => match csv_err(e) {
                Some(e) => return Err(e),
                None => break,
            },
        }
        let Ok(row) = parse_record(&rec, header, n_inputs) else {
            break;
        };
        let expected = scan.rows;
        if expected >= plan.len()
            || row.case != expected as u64
            || row
                .inputs
                .iter()
                .zip(plan.values(expected))
                .any(|(a, b)| a.to_bits() != b.to_bits())
        {
            break;
        }
        visit(&row)?;
        scan.rows += 1;
        scan.failed += usize::from(row.status == CaseStatus::Failed);
        scan.end = rdr.position().byte();
    }
    Ok(scan)
}

/// Takes over a partial study: keeps the good complete rows of the CSV,
/// truncating the rest, and rebuilds the Parquet file from them.
pub(super) fn recover(
    p: &Paths,
    plan: &Plan,
    header: &[String],
    columns: &[String],
) -> Result<(CsvSink, ParquetSink, usize, usize), SweepError> {
    let pq_file =
        File::create(&p.parquet_partial).map_err(io_err("creating", &p.parquet_partial))?;
    let mut pq = ParquetSink::new(pq_file, &p.parquet_partial, &plan.keys(), columns)?;
    let scan = if exists(&p.csv_partial)? {
        let limit = complete_prefix(&p.csv_partial)?;
        scan_rows(&p.csv_partial, limit, header, plan, &mut |row| {
            pq.push(row.case as usize, &row.inputs, &row.outcome())
        })?
    } else {
        Scan {
            end: 0,
            rows: 0,
            failed: 0,
        }
    };
    let file = OpenOptions::new()
        .create(true)
        .append(true)
        .open(&p.csv_partial)
        .map_err(io_err("opening", &p.csv_partial))?;
    file.set_len(scan.end)
        .map_err(io_err("truncating", &p.csv_partial))?;
    let mut csv = CsvSink::new(file, &p.csv_partial);
    if scan.end == 0 {
        csv.write_header(header)?;
    }
    Ok((csv, pq, scan.rows, scan.failed))
}
