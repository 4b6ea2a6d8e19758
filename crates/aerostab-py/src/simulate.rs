//! `simulate`: one run, its time series as numpy arrays and its metrics.

use aerostab::Model;
use aerostab::dynamics::ModelError;
use aerostab::simulation::{SimulationError, simulate_model};
use aerostab::wind::{Wind, WindSeries};
use aerostab_io::LoadedConfig;
use aerostab_io::output::{TIMESERIES_HEADER, run_summary, sample_values};
use numpy::PyArray1;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyFloat, PyInt};
use pythonize::pythonize;

use crate::config::Config;
use crate::{abandonable, config_error, run_error};

/// A model or run refusal, located at its key where it has one.
pub fn located(config: &LoadedConfig, key: &str, value: f64, allowed: &str) -> PyErr {
    config_error(
        config
            .error(key, format!("{value} is not allowed: it {allowed}"))
            .to_string(),
    )
}

pub fn model_error(config: &LoadedConfig, e: &ModelError) -> PyErr {
    match e {
        ModelError::Invalid(v) => located(config, &v.key, v.value, v.allowed),
        other => config_error(format!("{}: {other}", config.name())),
    }
}

/// What `wind=` may be: None (the configuration's wind), a speed in m/s (a
/// steady wind from the configured heading), or a record as a mapping of
/// `t_s`, `speed_m_s` and `heading_deg` sequences.
fn wind_argument(config: &mut LoadedConfig, w: &Bound<'_, PyAny>) -> PyResult<Option<Wind>> {
    if w.is_instance_of::<PyFloat>() || w.is_instance_of::<PyInt>() {
        let speed: f64 = w.extract()?;
        let key = "run.wind_speed_m_s"
            .parse()
            .map_err(|e: aerostab_io::KeyPathError| config_error(e.to_string()))?;
        config
            .set("wind=", &key, &aerostab_io::Value::Number(speed))
            .map_err(|e| config_error(e.to_string()))?;
        return Ok(None);
    }
    let Ok(record) = w.cast::<PyDict>() else {
        return Err(PyTypeError::new_err(
            "wind= is None, a speed in m/s, or a record {\"t_s\": [...], \"speed_m_s\": [...], \
             \"heading_deg\": [...]}",
        ));
    };
    let column = |name: &str| -> PyResult<Vec<f64>> {
        let v = record
            .get_item(name)?
            .ok_or_else(|| config_error(format!("wind record: no `{name}` column")))?;
        if v.hasattr("tolist")? {
            v.call_method0("tolist")?.extract()
        } else {
            v.extract()
        }
    };
    let headings: Vec<f64> = column("heading_deg")?
        .into_iter()
        .map(f64::to_radians)
        .collect();
    WindSeries::new(column("t_s")?, column("speed_m_s")?, headings)
        .map(|s| Some(Wind::Series(s)))
        .map_err(|e| config_error(format!("wind record: {e}")))
}

/// Runs the configuration and returns a dict of its time series (numpy
/// arrays named as the columns of `timeseries.csv`), metrics, derived
/// quantities, coefficient range excursions and integration counts.
#[pyfunction]
#[pyo3(signature = (config, wind = None))]
pub fn simulate<'py>(
    py: Python<'py>,
    config: &Config,
    wind: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let (loaded, (aerostat, run)) = match wind {
        Some(w) if !w.is_none() => {
            let mut loaded = config.loaded();
            let record = wind_argument(&mut loaded, w)?;
            let (aerostat, mut run) = loaded.inputs().map_err(|e| config_error(e.to_string()))?;
            if let Some(w) = record {
                run.wind = w;
            }
            (loaded, (aerostat, run))
        }
        _ => (config.loaded(), config.inputs()),
    };
    let model = Model::new(&aerostat, run.pitch_rad).map_err(|e| model_error(&loaded, &e))?;
    let sim = abandonable(py, move || simulate_model(&model, &run))?.map_err(|e| match e {
        SimulationError::Invalid(v) => located(&loaded, &v.key, v.value, v.allowed),
        SimulationError::Model(m) => model_error(&loaded, &m),
        other => run_error(format!("{}: {other}", loaded.name())),
    })?;
    let n = sim.samples.len();
    let mut columns = vec![Vec::with_capacity(n); TIMESERIES_HEADER.len()];
    for s in &sim.samples {
        for (c, v) in columns.iter_mut().zip(sample_values(s)) {
            c.push(v);
        }
    }
    let arrays = PyDict::new(py);
    for (name, values) in TIMESERIES_HEADER.iter().zip(columns) {
        arrays.set_item(*name, PyArray1::from_vec(py, values))?;
    }
    let out = pythonize(py, &run_summary(loaded.name(), &sim))
        .map_err(|e| run_error(e.to_string()))?
        .cast_into::<PyDict>()?;
    out.set_item("columns", arrays)?;
    Ok(out)
}

/// The metrics of a run, from the library's one table: name, the paper's
/// symbol, unit, what it measures, when it is absent, the figure label.
#[pyfunction]
pub fn metric_info(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    pythonize(py, &aerostab::metrics::METRICS).map_err(|e| run_error(e.to_string()))
}
