//! Output files: written whole to a temporary file in the destination folder
//! and renamed into place, so that a reader never sees half a result.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use aerostab::simulation::{Sample, Simulation};

/// Temporary files being written now, so that an interrupted process can
/// remove them ([`remove_unfinished`]) instead of leaving hidden files.
static UNFINISHED: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn unfinished() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    UNFINISHED
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// Removes the temporary files of writes still in progress: what a Ctrl-C
/// handler calls before the process exits, so no half-written file stays.
pub fn remove_unfinished() {
    for path in unfinished().drain(..) {
        let _ = std::fs::remove_file(path);
    }
}

/// Writes `bytes` to `path` atomically (temp file + rename in the same folder).
///
/// # Errors
/// Any I/O failure, with the path in the message.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let with_path =
        |e: std::io::Error| std::io::Error::new(e.kind(), format!("{}: {e}", path.display()));
    let mut tmp = tempfile::NamedTempFile::new_in(dir).map_err(with_path)?;
    let tmp_path = tmp.path().to_path_buf();
    unfinished().push(tmp_path.clone());
    let result = write_synced(&mut tmp, bytes, &with_path)
        .and_then(|()| tmp.persist(path).map(drop).map_err(|e| with_path(e.error)));
    unfinished().retain(|p| *p != tmp_path);
    result
}

fn write_synced(
    tmp: &mut tempfile::NamedTempFile,
    bytes: &[u8],
    with_path: &dyn Fn(std::io::Error) -> std::io::Error,
) -> std::io::Result<()> {
    tmp.write_all(bytes).map_err(with_path)?;
    tmp.as_file().sync_all().map_err(with_path)?;
    // A temp file is private (0600); a result file is for everyone to read.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        tmp.as_file()
            .set_permissions(std::fs::Permissions::from_mode(0o644))
            .map_err(with_path)?;
    }
    Ok(())
}

/// The header of `timeseries.csv`: time, attitude, rates, every moment term
/// (N·m), and the wind the aerostat saw with the turbulence in it.
pub const TIMESERIES_HEADER: [&str; 18] = [
    "t_s",
    "yaw_deg",
    "beta_deg",
    "roll_deg",
    "yaw_rate_deg_s",
    "roll_rate_deg_s",
    "aero_yaw_n_m",
    "yaw_damping_n_m",
    "yaw_coupling_n_m",
    "aero_roll_n_m",
    "roll_damping_n_m",
    "restoring_n_m",
    "roll_coupling_n_m",
    "wind_speed_m_s",
    "wind_heading_deg",
    "gust_u_m_s",
    "gust_v_m_s",
    "gust_r_deg_s",
];

/// One sample's values in the order of [`TIMESERIES_HEADER`].
pub fn sample_values(s: &Sample) -> [f64; TIMESERIES_HEADER.len()] {
    let m = &s.moments;
    [
        s.t_s,
        s.yaw_deg,
        s.beta_deg,
        s.roll_deg,
        s.yaw_rate_deg_s,
        s.roll_rate_deg_s,
        m.aero_yaw_n_m,
        m.yaw_damping_n_m,
        m.yaw_coupling_n_m,
        m.aero_roll_n_m,
        m.roll_damping_n_m,
        m.restoring_n_m,
        m.roll_coupling_n_m,
        s.wind_speed_m_s,
        s.wind_heading_deg,
        s.gust_u_m_s,
        s.gust_v_m_s,
        s.gust_r_deg_s,
    ]
}

/// The samples of a run as CSV text.
///
/// # Errors
/// Only if the CSV writer fails in memory.
pub fn timeseries_csv(samples: &[Sample]) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(TIMESERIES_HEADER)?;
    for s in samples {
        w.write_record(sample_values(s).iter().map(|v| format!("{v}")))?;
    }
    w.into_inner().map_err(|e| csv::Error::from(e.into_error()))
}

/// What `simulate --json` prints of a run: its source, metrics, derived
/// quantities, coefficient range excursions and integration counts.
pub fn run_summary(source: &str, sim: &Simulation) -> serde_json::Value {
    serde_json::json!({
        "source": source,
        "metrics": sim.metrics,
        "derived": sim.derived,
        "out_of_range": sim.out_of_range,
        "integration": {
            "accepted_steps": sim.stats.accepted_steps,
            "rejected_steps": sim.stats.rejected_steps,
            "rhs_evaluations": sim.stats.rhs_evaluations,
        },
    })
}
