//! The two result files: CSV (written and read back) and Parquet (written).

use std::borrow::Cow;
use std::fmt::Write as _;
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use arrow_array::builder::{Float64Builder, StringBuilder, UInt64Builder};
use arrow_array::{ArrayRef, RecordBatch};
use arrow_schema::{DataType, Field, Schema, SchemaRef};
use parquet::arrow::ArrowWriter;
use parquet::basic::Compression;
use parquet::file::properties::WriterProperties;

use super::{CSV_FILE, ROW_GROUP_ROWS, SweepError, read_manifest};

/// The result of one case: one value per runner column, or an error message.
pub(super) type Outcome = Result<Vec<Option<f64>>, String>;

/// Whether a case ran.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CaseStatus {
    Ok,
    Failed,
}

impl CaseStatus {
    /// The text in the `status` column.
    pub fn as_str(self) -> &'static str {
        match self {
            CaseStatus::Ok => "ok",
            CaseStatus::Failed => "failed",
        }
    }
}

/// One row of a study's results.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub case: u64,
    /// The values of the varied keys, in axis order.
    pub inputs: Vec<f64>,
    /// One per runner column; all `None` when the case failed.
    pub values: Vec<Option<f64>>,
    pub status: CaseStatus,
    /// Empty when the case ran.
    pub error: String,
}

impl Row {
    /// The row of case `case` with the values of its keys and its outcome
    /// of `n_values` values, as it reads back from the files.
    pub(super) fn new(case: u64, inputs: Vec<f64>, outcome: Outcome, n_values: usize) -> Row {
        match outcome {
            Ok(values) => Row {
                case,
                inputs,
                values,
                status: CaseStatus::Ok,
                error: String::new(),
            },
            Err(error) => Row {
                case,
                inputs,
                values: vec![None; n_values],
                status: CaseStatus::Failed,
                error: one_line(&error).into_owned(),
            },
        }
    }

    pub(super) fn outcome(&self) -> Outcome {
        match self.status {
            CaseStatus::Ok => Ok(self.values.clone()),
            CaseStatus::Failed => Err(self.error.clone()),
        }
    }
}

/// A results table read back from a CSV file.
#[derive(Debug, Clone, PartialEq)]
pub struct CsvTable {
    /// The input columns (varied keys).
    pub keys: Vec<String>,
    /// The runner's output columns.
    pub columns: Vec<String>,
    pub rows: Vec<Row>,
}

/// The header of both files: `case`, keys, runner columns, `status`, `error`.
pub(super) fn header(keys: &[String], columns: &[String]) -> Vec<String> {
    let mut h = Vec::with_capacity(keys.len() + columns.len() + 3);
    h.push("case".to_string());
    h.extend(keys.iter().cloned());
    h.extend(columns.iter().cloned());
    h.push("status".to_string());
    h.push("error".to_string());
    h
}

/// Error messages are kept to one line (line breaks become the two characters
/// `\n`), so that every CSV record is exactly one line and a torn last line is
/// recognisable.
pub(super) fn one_line(msg: &str) -> Cow<'_, str> {
    if msg.contains(['\n', '\r']) {
        Cow::Owned(msg.replace("\r\n", "\\n").replace(['\n', '\r'], "\\n"))
    } else {
        Cow::Borrowed(msg)
    }
}

/// Appends CSV rows; floats in Rust's `{}` format (shortest round trip).
pub(super) struct CsvSink {
    w: csv::Writer<File>,
    path: PathBuf,
    field: String,
}

impl CsvSink {
    pub(super) fn new(file: File, path: &Path) -> CsvSink {
        let w = csv::WriterBuilder::new()
            .terminator(csv::Terminator::Any(b'\n'))
            .buffer_capacity(1 << 16)
            .from_writer(file);
        CsvSink {
            w,
            path: path.to_path_buf(),
            field: String::new(),
        }
    }

    fn csv_err(&self, source: csv::Error) -> SweepError {
        SweepError::Csv {
            path: self.path.clone(),
            source,
        }
    }

    pub(super) fn write_header(&mut self, header: &[String]) -> Result<(), SweepError> {
        self.w.write_record(header).map_err(|e| self.csv_err(e))
    }

    fn float(&mut self, v: Option<f64>) -> Result<(), SweepError> {
        self.field.clear();
        if let Some(v) = v {
            write!(self.field, "{v}").expect("formatting into a String");
        }
        let r = self.w.write_field(&self.field);
        r.map_err(|e| self.csv_err(e))
    }

    fn text(&mut self, s: &str) -> Result<(), SweepError> {
        self.w.write_field(s).map_err(|e| self.csv_err(e))
    }

    pub(super) fn write_row(
        &mut self,
        case: usize,
        inputs: &[f64],
        outcome: &Outcome,
        n_values: usize,
    ) -> Result<(), SweepError> {
        self.field.clear();
        write!(self.field, "{case}").expect("formatting into a String");
        let r = self.w.write_field(&self.field);
        r.map_err(|e| self.csv_err(e))?;
        for &v in inputs {
            self.float(Some(v))?;
        }
        match outcome {
            Ok(values) => {
                for &v in values {
                    self.float(v)?;
                }
                self.text("ok")?;
                self.text("")?;
            }
            Err(msg) => {
                for _ in 0..n_values {
                    self.float(None)?;
                }
                self.text("failed")?;
                self.text(&one_line(msg))?;
            }
        }
        self.w
            .write_record(None::<&[u8]>)
            .map_err(|e| self.csv_err(e))
    }

    pub(super) fn flush(&mut self) -> Result<(), SweepError> {
        self.w.flush().map_err(|source| SweepError::Io {
            action: "writing",
            path: self.path.clone(),
            source,
        })
    }

    /// Flushes and syncs the file to disk.
    pub(super) fn finish(mut self) -> Result<(), SweepError> {
        self.flush()?;
        let path = self.path.clone();
        let file = self.w.into_inner().map_err(|e| SweepError::Io {
            action: "writing",
            path: path.clone(),
            source: e.into_error(),
        })?;
        file.sync_all().map_err(|source| SweepError::Io {
            action: "syncing",
            path,
            source,
        })
    }
}

/// Appends Parquet rows, buffering exactly one row group of [`ROW_GROUP_ROWS`]
/// rows and handing it to the writer as a single batch, so that the bytes do
/// not depend on how rows arrived (threads, chunks, resume).
pub(super) struct ParquetSink<W: Write + Send = File> {
    writer: ArrowWriter<W>,
    path: PathBuf,
    schema: SchemaRef,
    case: UInt64Builder,
    inputs: Vec<Float64Builder>,
    values: Vec<Float64Builder>,
    status: StringBuilder,
    error: StringBuilder,
    buffered: usize,
}

impl<W: Write + Send> ParquetSink<W> {
    /// A sink writing to `file`; `path` names it in messages.
    pub(super) fn new(
        file: W,
        path: &Path,
        keys: &[String],
        columns: &[String],
    ) -> Result<ParquetSink<W>, SweepError> {
        let mut fields = vec![Field::new("case", DataType::UInt64, false)];
        fields.extend(keys.iter().map(|k| Field::new(k, DataType::Float64, false)));
        fields.extend(
            columns
                .iter()
                .map(|c| Field::new(c, DataType::Float64, true)),
        );
        fields.push(Field::new("status", DataType::Utf8, false));
        fields.push(Field::new("error", DataType::Utf8, false));
        let schema = Arc::new(Schema::new(fields));
        let props = WriterProperties::builder()
            .set_compression(Compression::SNAPPY)
            .set_max_row_group_row_count(Some(ROW_GROUP_ROWS))
            .set_max_row_group_bytes(None)
            .build();
        let writer = ArrowWriter::try_new(file, schema.clone(), Some(props)).map_err(|source| {
            SweepError::Parquet {
                path: path.to_path_buf(),
                source,
            }
        })?;
        let floats = |n: usize| (0..n).map(|_| Float64Builder::new()).collect();
        Ok(ParquetSink {
            writer,
            path: path.to_path_buf(),
            schema,
            case: UInt64Builder::new(),
            inputs: floats(keys.len()),
            values: floats(columns.len()),
            status: StringBuilder::new(),
            error: StringBuilder::new(),
            buffered: 0,
        })
    }

    fn parquet_err(&self, source: parquet::errors::ParquetError) -> SweepError {
        SweepError::Parquet {
            path: self.path.clone(),
            source,
        }
    }

    pub(super) fn push(
        &mut self,
        case: usize,
        inputs: &[f64],
        outcome: &Outcome,
    ) -> Result<(), SweepError> {
        self.case.append_value(case as u64);
        for (b, &v) in self.inputs.iter_mut().zip(inputs) {
            b.append_value(v);
        }
        match outcome {
            Ok(values) => {
                for (b, &v) in self.values.iter_mut().zip(values) {
                    b.append_option(v);
                }
                self.status.append_value("ok");
                self.error.append_value("");
            }
            Err(msg) => {
                for b in &mut self.values {
                    b.append_null();
                }
                self.status.append_value("failed");
                self.error.append_value(one_line(msg));
            }
        }
        self.buffered += 1;
        if self.buffered == ROW_GROUP_ROWS {
            self.flush_group()?;
        }
        Ok(())
    }

    fn flush_group(&mut self) -> Result<(), SweepError> {
        if self.buffered == 0 {
            return Ok(());
        }
        let mut arrays: Vec<ArrayRef> = vec![Arc::new(self.case.finish())];
        arrays.extend(
            self.inputs
                .iter_mut()
                .chain(&mut self.values)
                .map(|b| Arc::new(b.finish()) as ArrayRef),
        );
        arrays.push(Arc::new(self.status.finish()));
        arrays.push(Arc::new(self.error.finish()));
        let batch =
            RecordBatch::try_new(self.schema.clone(), arrays).map_err(|e| SweepError::Format {
                path: self.path.clone(),
                msg: format!("building a row group: {e}"),
            })?;
        self.buffered = 0;
        self.writer.write(&batch).map_err(|e| self.parquet_err(e))?;
        self.writer.flush().map_err(|e| self.parquet_err(e))
    }

    /// Writes the last row group and the footer; returns the writer.
    pub(super) fn into_inner(mut self) -> Result<W, SweepError> {
        self.flush_group()?;
        let path = self.path.clone();
        self.writer
            .into_inner()
            .map_err(|source| SweepError::Parquet { path, source })
    }
}

impl ParquetSink<File> {
    /// Writes the last row group and the footer, and syncs the file to disk.
    pub(super) fn finish(self) -> Result<(), SweepError> {
        let path = self.path.clone();
        let file = self.into_inner()?;
        file.sync_all().map_err(|source| SweepError::Io {
            action: "syncing",
            path,
            source,
        })
    }
}

fn parse_f64(field: &str, name: &str) -> Result<f64, String> {
    field
        .parse::<f64>()
        .map_err(|_| format!("column `{name}`: `{field}` is not a number"))
}

/// Parses one CSV record of a study with `header` (see [`header`]) and
/// `n_inputs` input columns, checking that it is consistent.
pub(super) fn parse_record(
    rec: &csv::ByteRecord,
    header: &[String],
    n_inputs: usize,
) -> Result<Row, String> {
    if rec.len() != header.len() {
        return Err(format!(
            "{} fields where the header has {}",
            rec.len(),
            header.len()
        ));
    }
    let field = |i: usize| {
        std::str::from_utf8(&rec[i]).map_err(|_| format!("column `{}` is not UTF-8", header[i]))
    };
    let case_text = field(0)?;
    let case = case_text
        .parse::<u64>()
        .map_err(|_| format!("case `{case_text}` is not a case number"))?;
    let n = header.len();
    let mut inputs = Vec::with_capacity(n_inputs);
    let mut values = Vec::with_capacity(n - 3 - n_inputs);
    for (i, name) in header.iter().enumerate().take(n - 2).skip(1) {
        let f = field(i)?;
        if i <= n_inputs {
            inputs.push(parse_f64(f, name)?);
        } else if f.is_empty() {
            values.push(None);
        } else {
            values.push(Some(parse_f64(f, name)?));
        }
    }
    let error = field(n - 1)?.to_string();
    let status = match field(n - 2)? {
        "ok" if error.is_empty() => CaseStatus::Ok,
        "ok" => return Err("status ok with an error message".to_string()),
        "failed" if values.iter().all(Option::is_none) => CaseStatus::Failed,
        "failed" => return Err("status failed with values".to_string()),
        other => return Err(format!("status `{other}` is neither `ok` nor `failed`")),
    };
    Ok(Row {
        case,
        inputs,
        values,
        status,
        error,
    })
}

/// Reads a study's CSV file (finished or partial) with `n_inputs` input
/// columns after `case`. A partial file's torn last line is an error here.
pub fn read_csv_rows(path: &Path, n_inputs: usize) -> Result<CsvTable, SweepError> {
    let format = |msg: String| SweepError::Format {
        path: path.to_path_buf(),
        msg,
    };
    let csv_err = |source| SweepError::Csv {
        path: path.to_path_buf(),
        source,
    };
    let file = File::open(path).map_err(|source| SweepError::Io {
        action: "opening",
        path: path.to_path_buf(),
        source,
    })?;
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(false)
        .buffer_capacity(1 << 16)
        .from_reader(file);
    let mut rec = csv::StringRecord::new();
    if !rdr.read_record(&mut rec).map_err(csv_err)? {
        return Err(format("empty file, no header".to_string()));
    }
    let header: Vec<String> = rec.iter().map(str::to_string).collect();
    let n = header.len();
    if n < n_inputs + 3
        || header[0] != "case"
        || header[n - 2] != "status"
        || header[n - 1] != "error"
    {
        return Err(format(format!(
            "header is not `case`, {n_inputs} inputs, columns, `status`, `error`"
        )));
    }
    let mut rows = Vec::new();
    let mut rec = csv::ByteRecord::new();
    while rdr.read_byte_record(&mut rec).map_err(csv_err)? {
        let row = parse_record(&rec, &header, n_inputs)
            .map_err(|msg| format(format!("line {}: {msg}", rows.len() + 2)))?;
        rows.push(row);
    }
    Ok(CsvTable {
        keys: header[1..=n_inputs].to_vec(),
        columns: header[n_inputs + 1..n - 2].to_vec(),
        rows,
    })
}

/// Reads a finished study in `dir` (its `study.json` and `cases.csv`).
pub fn read_study(dir: &Path) -> Result<CsvTable, SweepError> {
    let manifest = read_manifest(dir)?;
    let path = dir.join(CSV_FILE);
    let table = read_csv_rows(&path, manifest.axes.len())?;
    if table.keys != manifest.keys() || table.columns != manifest.columns {
        return Err(SweepError::Format {
            path,
            msg: "header does not match study.json".to_string(),
        });
    }
    Ok(table)
}
