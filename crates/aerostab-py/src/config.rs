//! `Config`: a configuration's TOML text and its `--set` overrides.

use std::path::PathBuf;

use aerostab::{Aerostat, Model, RunSpec};
use aerostab_io::preset as presets;
use aerostab_io::{KeyPath, LoadedConfig, load, with_values};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use pythonize::pythonize;
use serde_json::json;

use crate::{config_error, run_error};

/// A configuration: its name in messages, its TOML text and the `KEY=VALUE`
/// overrides applied to it, in order. Immutable: `with_values` returns a new
/// one. Loaded (and so checked) whenever it is made.
#[pyclass(module = "aerostab._core", frozen)]
#[derive(Clone)]
pub struct Config {
    pub name: String,
    pub text: String,
    pub sets: Vec<String>,
    /// The text parsed with the overrides, and the aerostat and run it
    /// gives: made once, so a run does not parse the text again.
    parsed: LoadedConfig,
    inputs: (Aerostat, RunSpec),
}

impl Config {
    /// Parses and checks the configuration as a run would: syntax, keys,
    /// types and values.
    pub fn new(name: String, text: String, sets: Vec<String>) -> PyResult<Config> {
        let parsed = load(&name, &text, &sets).map_err(|e| config_error(e.to_string()))?;
        let inputs = parsed.inputs().map_err(|e| config_error(e.to_string()))?;
        Ok(Config {
            name,
            text,
            sets,
            parsed,
            inputs,
        })
    }

    /// The configuration parsed, overrides applied.
    pub fn loaded(&self) -> LoadedConfig {
        self.parsed.clone()
    }

    /// The aerostat and the run of the configuration.
    pub fn inputs(&self) -> (Aerostat, RunSpec) {
        self.inputs.clone()
    }
}

/// A Python value as the right-hand side of `--set KEY=VALUE`: numbers and
/// booleans as TOML writes them, strings quoted, sequences as arrays.
fn toml_value(key: &str, v: &Bound<'_, PyAny>) -> PyResult<String> {
    if v.is_instance_of::<PyBool>() {
        return Ok(if v.extract::<bool>()? {
            "true"
        } else {
            "false"
        }
        .to_owned());
    }
    if v.is_instance_of::<PyInt>() {
        return Ok(v.extract::<i64>()?.to_string());
    }
    if v.is_instance_of::<PyFloat>() || v.hasattr("__float__")? && !v.is_instance_of::<PyString>() {
        let x: f64 = v.extract()?;
        return Ok(if x.is_nan() {
            "nan".to_owned()
        } else if x.is_infinite() {
            if x > 0.0 { "inf" } else { "-inf" }.to_owned()
        } else {
            // Rust's `{:?}` is the shortest text that reads back as `x`, and
            // always has a decimal point or exponent, so TOML reads a float.
            format!("{x:?}")
        });
    }
    if v.is_instance_of::<PyString>() {
        let s: String = v.extract()?;
        return Ok(serde_json::to_string(&s).unwrap_or_default());
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() || v.hasattr("tolist")? {
        let items: Vec<Bound<'_, PyAny>> = if v.hasattr("tolist")? {
            v.call_method0("tolist")?.extract()?
        } else {
            v.extract()?
        };
        let parts = items
            .iter()
            .map(|item| toml_value(key, item))
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(format!("[{}]", parts.join(", ")));
    }
    Err(PyTypeError::new_err(format!(
        "{key}: a value is a number, a bool, a string or a list of them, not {}",
        v.get_type().name()?
    )))
}

/// `KEY=VALUE` assignments from a mapping of keys to Python values.
pub fn assignments(values: &Bound<'_, PyDict>) -> PyResult<Vec<String>> {
    values
        .iter()
        .map(|(k, v)| {
            let key: String = k.extract().map_err(|_| {
                PyTypeError::new_err("a key is a string such as \"payload.mass_kg\"")
            })?;
            Ok(format!("{key}={}", toml_value(&key, &v)?))
        })
        .collect()
}

#[pymethods]
impl Config {
    /// A configuration from TOML text; `name` names it in messages.
    #[staticmethod]
    #[pyo3(signature = (text, name = "the configuration".to_owned()))]
    fn from_text(text: String, name: String) -> PyResult<Config> {
        Config::new(name, text, Vec::new())
    }

    /// A configuration from a TOML file (a path, or a string naming a
    /// file that exists) or from TOML text (any other string with a line
    /// break, `=` or `[` in it).
    #[staticmethod]
    fn from_toml(source: &Bound<'_, PyAny>) -> PyResult<Config> {
        if let Ok(s) = source.cast::<PyString>() {
            let s = s.to_str()?;
            if s.contains(['\n', '=', '[']) && !std::path::Path::new(s).is_file() {
                return Config::from_text(s.to_owned(), "the configuration".to_owned());
            }
        }
        let path: PathBuf = source.extract().map_err(|_| {
            PyTypeError::new_err("from_toml takes a path (str or os.PathLike) or TOML text")
        })?;
        let text = std::fs::read_to_string(&path)
            .map_err(|e| config_error(format!("cannot read {}: {e}", path.display())))?;
        Config::from_text(text, path.display().to_string())
    }

    /// A new configuration with `values` (`{"payload.mass_kg": 450}`) set,
    /// by the same typed setter as the CLI's `--set`.
    fn with_values(&self, values: &Bound<'_, PyDict>) -> PyResult<Config> {
        let mut sets = self.sets.clone();
        sets.extend(assignments(values)?);
        Config::new(self.name.clone(), self.text.clone(), sets)
    }

    /// The TOML text with every override written into it.
    fn to_toml(&self) -> PyResult<String> {
        with_values(&self.text, &self.sets).map_err(|e| config_error(e.to_string()))
    }

    /// The number at `key` (None where the configuration leaves it out).
    fn get(&self, key: &str) -> PyResult<Option<f64>> {
        let key: KeyPath = key
            .parse()
            .map_err(|e: aerostab_io::KeyPathError| config_error(format!("{key}: {e}")))?;
        self.parsed
            .number("get", &key)
            .map_err(|e| config_error(e.to_string()))
    }

    /// The derived quantities (`aerostab inspect --json`): masses, inertias,
    /// added masses, the layout and the dynamic pressure at the run's wind.
    fn inspect<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let config = &self.parsed;
        let (resolved, run) = config.resolved().map_err(|e| config_error(e.to_string()))?;
        let model = Model::new(&resolved.aerostat, run.pitch_rad)
            .map_err(|e| config_error(format!("{}: {e}", config.name())))?;
        let wind_speed = run.wind.at(0.0).speed_m_s;
        let value = json!({
            "source": config.name(),
            "derived": model.derived(),
            "layout": {
                "payload_m": resolved.aerostat.payload.position_m,
                "tether_point_m": resolved.aerostat.tether.point_m,
                "cg_m": resolved.aerostat.envelope.cg_m,
                "cb_m": resolved.aerostat.envelope.cb_m,
                "trim_residual_n_m": resolved.trim.map(|t| t.residual_n_m),
                "total_mass_kg": resolved.mass.as_ref().map(|m| m.mass_kg),
            },
            "wind_speed_m_s": wind_speed,
            "dynamic_pressure_pa": model.dynamic_pressure_pa(wind_speed),
        });
        pythonize(py, &value).map_err(|e| run_error(e.to_string()))
    }

    /// The name messages call the configuration by.
    #[getter]
    fn name(&self) -> &str {
        &self.name
    }

    /// The overrides, `KEY=VALUE`, in the order they apply.
    #[getter]
    fn overrides(&self) -> Vec<String> {
        self.sets.clone()
    }

    /// The TOML text the configuration was made from (without overrides).
    #[getter]
    fn text(&self) -> &str {
        &self.text
    }

    fn __repr__(&self) -> String {
        if self.sets.is_empty() {
            format!("Config({:?})", self.name)
        } else {
            format!("Config({:?}, overrides={:?})", self.name, self.sets)
        }
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<Config>().is_ok_and(|o| {
            let o = o.get();
            o.text == self.text && o.sets == self.sets
        })
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        // Pickled as (text, name) and its overrides, for Dask and multiprocessing.
        let rebuild = py
            .import("aerostab._core")?
            .getattr("Config")?
            .getattr("_rebuild")?;
        PyTuple::new(
            py,
            [
                rebuild,
                PyTuple::new(
                    py,
                    [
                        self.text.clone().into_pyobject(py)?.into_any(),
                        self.name.clone().into_pyobject(py)?.into_any(),
                        self.sets.clone().into_pyobject(py)?.into_any(),
                    ],
                )?
                .into_any(),
            ],
        )
    }

    #[staticmethod]
    fn _rebuild(text: String, name: String, sets: Vec<String>) -> PyResult<Config> {
        Config::new(name, text, sets)
    }
}

/// A built-in preset by name (`paper`, `paper-table6`, `paper-geometry`).
#[pyfunction]
#[pyo3(signature = (name = "paper"))]
pub fn preset(name: &str) -> PyResult<Config> {
    let text = presets::text(name).ok_or_else(|| {
        config_error(format!(
            "no preset `{name}`; the presets are {}",
            presets::NAMES.join(", ")
        ))
    })?;
    Config::new(format!("preset {name}"), text.into_owned(), Vec::new())
}

/// The names of the built-in presets.
#[pyfunction]
pub fn preset_names() -> Vec<&'static str> {
    presets::NAMES.to_vec()
}
