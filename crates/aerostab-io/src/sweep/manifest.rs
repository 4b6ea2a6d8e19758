//! `study.json`: what a study folder holds, checked before resuming.

use std::fs;
use std::io::{BufReader, BufWriter, Write};
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::{Combine, MANIFEST_FILE, Plan, ROW_GROUP_ROWS, SweepError};

/// The format tag written into every manifest.
pub const MANIFEST_FORMAT: &str = "aerostab-study/1";

/// One axis as recorded in the manifest. Values are written as the text of
/// Rust's `{}` format (shortest round trip), so reading them back is exact.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ManifestAxis {
    pub key: String,
    /// The SPEC as given; informational only.
    pub spec: String,
    #[serde(with = "shortest_text")]
    pub values: Vec<f64>,
}

/// Numbers written as JSON strings in their shortest round-trip text, and
/// read back one at a time: a study of 10⁶ cases holds its values once, as
/// numbers, not as a million strings.
mod shortest_text {
    use std::fmt;

    use serde::de::{Error, SeqAccess, Visitor};
    use serde::{Deserializer, Serializer};

    pub fn serialize<S: Serializer>(values: &[f64], s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(values.iter().map(f64::to_string))
    }

    struct Texts;

    impl<'de> Visitor<'de> for Texts {
        type Value = Vec<f64>;

        fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
            f.write_str("a list of numbers written as strings")
        }

        fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Vec<f64>, A::Error> {
            let mut out = Vec::with_capacity(seq.size_hint().unwrap_or(0));
            while let Some(text) = seq.next_element::<std::borrow::Cow<'de, str>>()? {
                out.push(
                    text.parse()
                        .map_err(|_| A::Error::custom(format!("`{text}` is not a number")))?,
                );
            }
            Ok(out)
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
        d.deserialize_seq(Texts)
    }
}

/// The content of `study.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    pub format: String,
    pub combine: Combine,
    pub axes: Vec<ManifestAxis>,
    /// The runner's output columns.
    pub columns: Vec<String>,
    /// Caller-supplied identity of the configuration (e.g. a hash).
    pub fingerprint: String,
    pub cases: usize,
    pub row_group_rows: usize,
}

impl Manifest {
    /// The manifest of a study of `plan` with the runner's `columns`.
    pub fn new(plan: &Plan, columns: &[String], fingerprint: &str) -> Manifest {
        Manifest {
            format: MANIFEST_FORMAT.to_string(),
            combine: plan.combine(),
            axes: plan
                .axes()
                .iter()
                .map(|a| ManifestAxis {
                    key: a.key().to_string(),
                    spec: a.spec().to_string(),
                    values: a.values().to_vec(),
                })
                .collect(),
            columns: columns.to_vec(),
            fingerprint: fingerprint.to_string(),
            cases: plan.len(),
            row_group_rows: ROW_GROUP_ROWS,
        }
    }

    /// The varied keys, in axis order.
    pub fn keys(&self) -> Vec<String> {
        self.axes.iter().map(|a| a.key.clone()).collect()
    }

    /// What differs between the manifest on disk (`self`) and the one of this
    /// run (`now`), one human-readable item each; empty when they match.
    /// The SPEC text is not compared, only the values.
    pub fn differences(&self, now: &Manifest) -> Vec<String> {
        let mut out = Vec::new();
        if self.format != now.format {
            out.push(format!(
                "format differs (study.json: {}, now: {})",
                self.format, now.format
            ));
        }
        if self.row_group_rows != now.row_group_rows {
            out.push(format!(
                "parquet row-group size differs (study.json: {}, now: {})",
                self.row_group_rows, now.row_group_rows
            ));
        }
        if self.combine != now.combine {
            out.push(format!(
                "combine mode differs (study.json: {}, now: {})",
                self.combine, now.combine
            ));
        }
        if self.keys() != now.keys() {
            out.push(format!(
                "varied keys differ (study.json: {}; now: {})",
                self.keys().join(", "),
                now.keys().join(", ")
            ));
        } else {
            for (old, new) in self.axes.iter().zip(&now.axes) {
                let bits =
                    |a: &ManifestAxis| a.values.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
                if bits(old) != bits(new) {
                    out.push(format!(
                        "values of `{}` differ (study.json: `{}`, {} values; now: `{}`, {} values)",
                        old.key,
                        old.spec,
                        old.values.len(),
                        new.spec,
                        new.values.len()
                    ));
                }
            }
        }
        if self.columns != now.columns {
            out.push(format!(
                "runner columns differ (study.json: {}; now: {})",
                self.columns.join(", "),
                now.columns.join(", ")
            ));
        }
        if self.fingerprint != now.fingerprint {
            out.push(format!(
                "configuration fingerprint differs (study.json: `{}`, now: `{}`)",
                self.fingerprint, now.fingerprint
            ));
        }
        if out.is_empty() && self.cases != now.cases {
            out.push(format!(
                "case count differs (study.json: {}, now: {})",
                self.cases, now.cases
            ));
        }
        out
    }

    /// Writes `dir/study.json` atomically (temporary file, then rename).
    pub fn write(&self, dir: &Path) -> Result<(), SweepError> {
        let path = dir.join(MANIFEST_FILE);
        let io = |action: &'static str| {
            let path = path.clone();
            move |source| SweepError::Io {
                action,
                path,
                source,
            }
        };
        let mut tmp = tempfile::Builder::new()
            .prefix(".study.json.")
            .tempfile_in(dir)
            .map_err(io("creating a temporary file for"))?;
        // Streamed: the text of a large study's values is never held whole.
        let mut out = BufWriter::new(tmp.as_file_mut());
        serde_json::to_writer_pretty(&mut out, self)
            .map_err(std::io::Error::from)
            .map_err(io("writing"))?;
        out.write_all(b"\n").map_err(io("writing"))?;
        out.flush().map_err(io("writing"))?;
        drop(out);
        tmp.as_file().sync_all().map_err(io("syncing"))?;
        tmp.persist(&path)
            .map_err(|e| e.error)
            .map_err(io("renaming into"))?;
        Ok(())
    }
}

/// Reads `dir/study.json`.
pub fn read_manifest(dir: &Path) -> Result<Manifest, SweepError> {
    let path = dir.join(MANIFEST_FILE);
    let file = fs::File::open(&path).map_err(|source| SweepError::Io {
        action: "reading",
        path: path.clone(),
        source,
    })?;
    serde_json::from_reader(BufReader::new(file)).map_err(|e| SweepError::Format {
        path,
        msg: format!("not a study manifest: {e}"),
    })
}
