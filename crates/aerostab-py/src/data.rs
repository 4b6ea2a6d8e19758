//! `fit`, `validate` and `identify`: coefficients from data and models
//! against flight records, by the CLI's own logic
//! ([`aerostab_io::data_commands`]), so that the results and the messages
//! are those of `aerostab fit`, `validate` and `identify`.

use std::path::PathBuf;

use aerostab::validation::{MeasuredFlight, Validation};
use aerostab_io::data_commands::{
    self, COMPARISON_COLUMNS, CommandError, FitRequest, comparison_columns, free_keys, read_record,
    validation_summary,
};
use aerostab_io::identify::Setup;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use pythonize::pythonize;

use crate::config::Config;
use crate::{abandonable, config_error, detached, run_error};

/// The package's exception for a refusal (`ConfigError`) or a failed run (`RunError`).
pub(crate) fn command_error(e: CommandError) -> PyErr {
    match e {
        CommandError::Run(m) => run_error(m),
        other => config_error(other.to_string()),
    }
}

/// A summary (serde JSON) as a dict.
fn summary_dict<'py>(py: Python<'py>, value: &serde_json::Value) -> PyResult<Bound<'py, PyDict>> {
    let any = pythonize(py, value).map_err(|e| run_error(e.to_string()))?;
    Ok(any.cast_into::<PyDict>()?)
}

/// The columns of comparison.csv as numpy arrays.
fn series<'py>(
    py: Python<'py>,
    flight: &MeasuredFlight,
    v: &Validation,
) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    for (name, values) in COMPARISON_COLUMNS.iter().zip(comparison_columns(flight, v)) {
        out.set_item(*name, PyArray1::from_vec(py, values))?;
    }
    Ok(out)
}

/// `aerostab fit`: the `--json` summary, and the points fitted as numpy
/// arrays under `data` (`x`, `y`, `weights` or None).
#[pyfunction]
#[pyo3(signature = (
    data = None, x = None, y = None, order = "3".to_owned(), odd = false,
    through_origin = false, weights = None, unit = "deg".to_owned(),
    key = "aero.yaw_moment".to_owned(), moment = false, dynamic_pressure_pa = None,
    volume_m3 = None, openfoam = None, map = None, pattern = None, column = None, last = None,
))]
#[allow(clippy::too_many_arguments)]
pub fn fit<'py>(
    py: Python<'py>,
    data: Option<PathBuf>,
    x: Option<String>,
    y: Option<String>,
    order: String,
    odd: bool,
    through_origin: bool,
    weights: Option<String>,
    unit: String,
    key: String,
    moment: bool,
    dynamic_pressure_pa: Option<f64>,
    volume_m3: Option<f64>,
    openfoam: Option<PathBuf>,
    map: Option<PathBuf>,
    pattern: Option<String>,
    column: Option<String>,
    last: Option<i64>,
) -> PyResult<Bound<'py, PyDict>> {
    let last = last
        .map(|n| {
            usize::try_from(n).map_err(|_| {
                config_error(format!("--last {n}: expected a whole number of rows ≥ 1"))
            })
        })
        .transpose()?;
    let request = FitRequest {
        data: data.as_deref(),
        x: x.as_deref(),
        y: y.as_deref(),
        weights: weights.as_deref(),
        order: &order,
        odd,
        through_origin,
        unit: &unit,
        key: &key,
        moment,
        dynamic_pressure_pa,
        volume_m3,
        openfoam: openfoam.as_deref(),
        map: map.as_deref(),
        pattern: pattern.as_deref(),
        column: column.as_deref(),
        last,
    };
    let fitted = detached(py, |_| data_commands::fit(&request))?.map_err(command_error)?;
    let out = summary_dict(py, &fitted.summary)?;
    let points = PyDict::new(py);
    let d = fitted.data;
    points.set_item("x", PyArray1::from_vec(py, d.x))?;
    points.set_item("y", PyArray1::from_vec(py, d.y))?;
    match d.weights {
        Some(w) => points.set_item("weights", PyArray1::from_vec(py, w))?,
        None => points.set_item("weights", py.None())?,
    }
    out.set_item("data", points)?;
    Ok(out)
}

/// `aerostab validate`: the `--json` summary, and comparison.csv's columns
/// as numpy arrays under `series`.
#[pyfunction]
#[pyo3(signature = (config, record, map = Vec::new()))]
pub fn validate<'py>(
    py: Python<'py>,
    config: &Config,
    record: PathBuf,
    map: Vec<String>,
) -> PyResult<Bound<'py, PyDict>> {
    let loaded = config.loaded();
    let (for_run, path) = (loaded.clone(), record.clone());
    let (flight, v) = abandonable(py, move || {
        let flight = read_record(&path, &map)?;
        let v = data_commands::validate(&for_run, &flight)?;
        Ok::<_, CommandError>((flight, v))
    })?
    .map_err(command_error)?;
    let summary = validation_summary(loaded.name(), &record.display().to_string(), &flight, &v);
    let out = summary_dict(py, &summary)?;
    out.set_item("series", series(py, &flight.flight, &v)?)?;
    Ok(out)
}

/// `aerostab identify`: the `--json` summary, comparison.csv's columns
/// after the fit under `series`, and the configuration with the estimates
/// written in (identified.toml) as a `Config` under `config`.
#[pyfunction]
#[pyo3(signature = (config, record, free, bounds = Vec::new(), map = Vec::new()))]
pub fn identify<'py>(
    py: Python<'py>,
    config: &Config,
    record: PathBuf,
    free: Vec<String>,
    bounds: Vec<String>,
    map: Vec<String>,
) -> PyResult<Bound<'py, PyDict>> {
    let loaded = config.loaded();
    let (for_run, path) = (loaded.clone(), record.clone());
    let (text, sets) = (config.text.clone(), config.sets.clone());
    // Levenberg–Marquardt cannot stop part-way: Ctrl-C leaves it to finish alone.
    let (flight, identification) = abandonable(py, move || {
        let flight = read_record(&path, &map)?;
        let free = free_keys(&free, &bounds)?;
        let setup = Setup {
            loaded: &for_run,
            text: &text,
            sets: &sets,
        };
        let identification = data_commands::identify(&setup, &free, &flight.flight)?;
        Ok::<_, CommandError>((flight, identification))
    })?
    .map_err(command_error)?;
    let record_name = record.display().to_string();
    let summary = identification.summary(loaded.name(), &record_name, &flight);
    let out = summary_dict(py, &summary)?;
    let id = identification.identified;
    out.set_item("series", series(py, &flight.flight, &id.after)?)?;
    let updated = Config::new(
        format!("{} identified against {record_name}", loaded.name()),
        id.updated_config,
        Vec::new(),
    )?;
    out.set_item("config", updated)?;
    Ok(out)
}

/// Adds this module's functions to `_core`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(fit, m)?)?;
    m.add_function(wrap_pyfunction!(validate, m)?)?;
    m.add_function(wrap_pyfunction!(identify, m)?)?;
    Ok(())
}
