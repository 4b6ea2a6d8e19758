//! `stability`: the equilibrium, state matrix and modes at the mean wind,
//! and with `turbulence=True` the linearised stationary response and its
//! spectra.

use aerostab::Model;
use aerostab::stability::turbulence::{ResponseSummary, response_spectra, stationary_response};
use aerostab::stability::{analyse, steady};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use pythonize::pythonize;

use crate::config::Config;
use crate::simulate::model_error;
use crate::{abandonable, config_error, run_error};

/// The frequencies of the response spectra: 10⁻⁴ to 10 Hz, 50 per decade.
fn frequencies_hz() -> Vec<f64> {
    (0..=250)
        .map(|k| 10f64.powf(-4.0 + f64::from(k) / 50.0))
        .collect()
}

/// The stability analysis of `config` at its mean wind, as a dict.
#[pyfunction]
#[pyo3(signature = (config, turbulence = false))]
pub fn stability<'py>(
    py: Python<'py>,
    config: &Config,
    turbulence: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let loaded = config.loaded();
    let name = loaded.name().to_owned();
    let (aerostat, run) = loaded.inputs().map_err(|e| config_error(e.to_string()))?;
    let wind = run.wind.mean();
    let model = Model::new(&aerostat, run.pitch_rad).map_err(|e| model_error(&loaded, &e))?;
    let spec = if turbulence {
        Some(
            loaded
                .turbulence_spec()
                .map_err(|e| config_error(e.to_string()))?
                .ok_or_else(|| {
                    config_error(format!(
                        "{name}: turbulence=True needs a [wind.turbulence] table (severity, \
                         sigma_m_s or intensity)"
                    ))
                })?,
        )
    } else {
        None
    };
    let hz = frequencies_hz();
    let (omegas, for_work) = (hz.clone(), spec);
    let result = abandonable(py, move || {
        let an = analyse(&model, &wind).map_err(|e| format!("{name}: {e}"))?;
        let Some(spec) = &for_work else {
            return Ok::<_, String>((an, None));
        };
        let unstable = || {
            format!(
                "{name}: the equilibrium has an unstable mode ({}): there is no stationary response",
                an.verdict
            )
        };
        let mean = steady(&wind).map_err(|e| e.to_string())?;
        let y_eq = an.equilibrium.state;
        let rms = stationary_response(&model, mean, &y_eq, spec).ok_or_else(unstable)?;
        let omegas: Vec<f64> = omegas.iter().map(|f| std::f64::consts::TAU * f).collect();
        let spectra =
            response_spectra(&model, mean, &y_eq, spec, &omegas).ok_or_else(unstable)?;
        Ok((an, Some((rms, spectra))))
    })?
    .map_err(run_error)?;
    let (an, response) = result;
    let out = PyDict::new(py);
    out.set_item(
        "analysis",
        pythonize(py, &an).map_err(|e| run_error(e.to_string()))?,
    )?;
    if let (Some((rms, spectra)), Some(spec)) = (response, &spec) {
        let value = ResponseSummary::new(spec, &rms);
        let t = pythonize(py, &value).map_err(|e| run_error(e.to_string()))?;
        let t = t.cast_into::<PyDict>()?;
        let column = |k: usize| {
            PyArray1::from_vec(py, spectra.iter().map(|s| s.per_hz_deg().1[k]).collect())
        };
        t.set_item("frequency_hz", PyArray1::from_vec(py, hz))?;
        t.set_item("beta_psd_deg2_per_hz", column(0))?;
        t.set_item("roll_psd_deg2_per_hz", column(1))?;
        t.set_item("yaw_rate_psd_deg2_s2_per_hz", column(2))?;
        t.set_item("roll_rate_psd_deg2_s2_per_hz", column(3))?;
        out.set_item("turbulence", t)?;
    }
    Ok(out)
}
