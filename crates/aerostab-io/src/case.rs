//! One case of a study: the configuration with some keys set to numbers,
//! simulated, flattened to a row of numbers with fixed column names.

use std::collections::VecDeque;
use std::sync::{Arc, Mutex, OnceLock, PoisonError};

use aerostab::Model;
use aerostab::aerostat::Aerostat;
use aerostab::dynamics::ModelError;
use aerostab::layout::Layout;
use aerostab::metrics::Metrics;
use aerostab::simulation::{Output, Simulation, SimulationError, simulate_model_with};
use aerostab::wind::Wind;
use thiserror::Error;

use crate::keys::{KeyPath, KeyPathError};
use crate::source::{ConfigError, LoadedConfig, load};

/// The columns every case reports after its inputs: every metric, then the
/// derived quantities a designer sweeps for.
pub const DERIVED_COLUMNS: [&str; 11] = [
    "net_lift_n",
    "j_psi_kg_m2",
    "j_phi_kg_m2",
    "yaw_inertia_total_kg_m2",
    "roll_inertia_total_kg_m2",
    "roll_stiffness_n_m_per_rad",
    "payload_x_m",
    "payload_y_m",
    "tether_x_m",
    "tether_y_m",
    "out_of_range_s",
];

/// All output columns of a case, in order.
pub fn columns() -> Vec<String> {
    Metrics::NAMES
        .iter()
        .chain(DERIVED_COLUMNS.iter())
        .map(|s| (*s).to_owned())
        .collect()
}

/// A configuration to run cases of, parsed once.
#[derive(Debug)]
pub struct CaseSetup {
    loaded: LoadedConfig,
    fingerprint: String,
    origin: String,
    /// The aerostats (and models) the latest cases built, by the values of
    /// their keys that are not only the run's: cases that differ only in the
    /// run reuse the hull, trim, mass properties and model.
    built: Mutex<VecDeque<(Vec<u64>, Arc<Built>)>>,
}

impl Clone for CaseSetup {
    fn clone(&self) -> Self {
        Self {
            loaded: self.loaded.clone(),
            fingerprint: self.fingerprint.clone(),
            origin: self.origin.clone(),
            built: Mutex::default(),
        }
    }
}

/// How many aerostats a setup keeps: enough for every thread of a study to
/// be at a design point of its own and one more besides.
const BUILT_KEPT: usize = 16;

/// The part of a case that depends on its aerostat's keys alone.
#[derive(Debug)]
struct Built {
    /// The aerostat and its layout, or the key that refuses them (checked
    /// before the run, as [`LoadedConfig::resolved`] does).
    aerostat: Result<(Aerostat, Layout), ConfigError>,
    /// The trimmed aerostat's model, found after the run is accepted (its
    /// pitch is one of the aerostat's keys here).
    model: OnceLock<Result<ModelParts, CaseError>>,
}

#[derive(Debug, Clone)]
struct ModelParts {
    model: Model,
    payload_m: [f64; 3],
    tether_point_m: [f64; 3],
}

/// True for a key that sets only the run (initial state, wind, integration,
/// metrics), not the aerostat: every `run.*` key but the pitch, at which the
/// aerostat is trimmed, and every `wind.*` key (gusts and turbulence).
fn sets_only_the_run(key: &KeyPath) -> bool {
    let key = key.as_str();
    (key.starts_with("run.") && key != "run.pitch_deg") || key.starts_with("wind.")
}

/// Why a case did not run to the end.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum CaseError {
    /// A value the configuration cannot accept, located.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The model cannot be built (no net lift, no restoring moment, …).
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The integration failed.
    #[error(transparent)]
    Simulation(#[from] SimulationError),
}

/// A case run to the end.
#[derive(Debug, Clone)]
pub struct CaseOutcome {
    pub model: Model,
    pub simulation: Simulation,
    /// The wind the case ran in.
    pub wind: Wind,
    pub payload_m: [f64; 3],
    pub tether_point_m: [f64; 3],
}

impl CaseSetup {
    /// Parses the configuration `text` (called `name` in messages) with the
    /// `--set` overrides every case starts from.
    ///
    /// # Errors
    /// The configuration cannot be read (syntax, unknown key, wrong type).
    pub fn new(name: &str, text: &str, sets: &[String]) -> Result<Self, ConfigError> {
        let loaded = load(name, text, sets)?;
        Ok(Self::from_loaded(loaded, text, sets))
    }

    /// A setup from an already loaded configuration; `text` and `sets` are
    /// what it was loaded from (they make the fingerprint).
    pub fn from_loaded(loaded: LoadedConfig, text: &str, sets: &[String]) -> Self {
        Self {
            loaded,
            fingerprint: fingerprint_of(&format!("{text}{}", sets.join("\n"))),
            origin: "--vary".to_owned(),
            built: Mutex::default(),
        }
    }

    /// Names the option that gives the case values in messages (`--vary` by default).
    #[must_use]
    pub fn with_origin(mut self, origin: &str) -> Self {
        origin.clone_into(&mut self.origin);
        self
    }

    /// The configuration every case starts from.
    pub fn loaded(&self) -> &LoadedConfig {
        &self.loaded
    }

    /// A short fingerprint of the configuration and its overrides (FNV-1a), so
    /// that a resumed study can check it continues the same one.
    pub fn fingerprint(&self) -> String {
        self.fingerprint.clone()
    }

    /// Checks that each key names a number of the schema, by setting it to
    /// its first value (the value itself is judged when a case runs).
    ///
    /// # Errors
    /// The first key that is malformed or names no number, located at the option.
    pub fn check_keys(&self, keys: &[KeyPath], first: &[f64]) -> Result<(), ConfigError> {
        self.configure(keys, first).map(drop)
    }

    /// The configuration of the case `keys[i] = values[i]`.
    ///
    /// # Errors
    /// A key that names no number of the schema.
    pub fn configure(&self, keys: &[KeyPath], values: &[f64]) -> Result<LoadedConfig, ConfigError> {
        let mut loaded = self.loaded.clone();
        loaded.set_numbers(&self.origin, keys, values)?;
        Ok(loaded)
    }

    /// Runs the case with `keys[i] = values[i]`.
    ///
    /// # Errors
    /// A bad value (located), an impossible design (net lift ≤ 0, no trim),
    /// an integration failure.
    pub fn run(&self, keys: &[KeyPath], values: &[f64]) -> Result<CaseOutcome, CaseError> {
        self.run_with(keys, values, Output::Samples)
    }

    /// As [`CaseSetup::run`] without the time series: the same row, the
    /// same metrics, for a study that keeps no case's samples.
    ///
    /// # Errors
    /// As [`CaseSetup::run`].
    pub fn run_metrics(&self, keys: &[KeyPath], values: &[f64]) -> Result<CaseOutcome, CaseError> {
        self.run_with(keys, values, Output::MetricsOnly)
    }

    fn run_with(
        &self,
        keys: &[KeyPath],
        values: &[f64],
        output: Output,
    ) -> Result<CaseOutcome, CaseError> {
        let loaded = self.configure(keys, values)?;
        // The checks of `LoadedConfig::inputs`, in its order: the aerostat's
        // keys, the run's, then the trim, mass properties and model.
        let built = self.built(keys, values, &loaded);
        let (aerostat, layout) = built.aerostat.as_ref().map_err(Clone::clone)?;
        let run = loaded.run()?;
        let parts = built
            .model
            .get_or_init(|| {
                let resolved = loaded.resolve(aerostat, layout, run.pitch_rad)?;
                Ok(ModelParts {
                    model: Model::new(&resolved.aerostat, run.pitch_rad)?,
                    payload_m: resolved.aerostat.payload.position_m,
                    tether_point_m: resolved.aerostat.tether.point_m,
                })
            })
            .as_ref()
            .map_err(Clone::clone)?;
        let simulation = simulate_model_with(&parts.model, &run, output)?;
        Ok(CaseOutcome {
            wind: run.wind,
            payload_m: parts.payload_m,
            tether_point_m: parts.tether_point_m,
            model: parts.model.clone(),
            simulation,
        })
    }

    /// The aerostat of the case `keys = values` (configured as `loaded`):
    /// one a recent case with the same aerostat keys built, or a new one.
    fn built(&self, keys: &[KeyPath], values: &[f64], loaded: &LoadedConfig) -> Arc<Built> {
        let id: Vec<u64> = keys
            .iter()
            .zip(values)
            .filter(|(k, _)| !sets_only_the_run(k))
            .map(|(_, v)| v.to_bits())
            .collect();
        let lock = || self.built.lock().unwrap_or_else(PoisonError::into_inner);
        if let Some((_, b)) = lock().iter().find(|(k, _)| *k == id) {
            return Arc::clone(b);
        }
        let built = Arc::new(Built {
            aerostat: loaded.aerostat_inputs(),
            model: OnceLock::new(),
        });
        let mut kept = lock();
        if kept.len() == BUILT_KEPT {
            kept.pop_front();
        }
        kept.push_back((id, Arc::clone(&built)));
        built
    }
}

/// A short fingerprint of some text (FNV-1a, 16 hex digits): what a resumed
/// study compares to know it continues the same one.
pub fn fingerprint_of(text: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for byte in text.bytes() {
        h ^= u64::from(byte);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// Parses each key of a study.
///
/// # Errors
/// The first malformed key.
pub fn key_paths<S: AsRef<str>>(keys: &[S]) -> Result<Vec<KeyPath>, KeyPathError> {
    keys.iter().map(|k| k.as_ref().parse()).collect()
}

impl CaseOutcome {
    /// The row of [`columns`].
    pub fn row(&self) -> Vec<Option<f64>> {
        let d = &self.simulation.derived;
        let mut row: Vec<Option<f64>> = self.simulation.metrics.values().to_vec();
        row.extend([
            Some(d.net_lift_n),
            Some(d.j_psi_kg_m2),
            Some(d.j_phi_kg_m2),
            Some(d.yaw_inertia_total_kg_m2),
            Some(d.roll_inertia_total_kg_m2),
            Some(d.roll_stiffness_n_m_per_rad),
            Some(self.payload_m[0]),
            Some(self.payload_m[1]),
            Some(self.tether_point_m[0]),
            Some(self.tether_point_m[1]),
            // A fold from +0: `sum` of no excursions is −0, written `-0`.
            Some(
                self.simulation
                    .out_of_range
                    .iter()
                    .fold(0.0, |total, x| total + x.time_outside_s),
            ),
        ]);
        row
    }
}
