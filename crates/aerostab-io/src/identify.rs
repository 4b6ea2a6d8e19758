//! Identification of configuration values from a flight record: every trial
//! is the configuration, parsed once, with the free keys set to numbers,
//! validated against the record ([`aerostab::validation`]);
//! [`aerostab::identification::least_squares`] minimises the sum of squares
//! of [`aerostab::identification::attitude_residual`].

use aerostab::Model;
use aerostab::identification::{
    Estimate, IdentificationError, Parameter, Settings, attitude_residual, least_squares,
};
use aerostab::validation::{MeasuredFlight, Validation, validate_from};
use thiserror::Error;

use crate::case::CaseError;
use crate::keys::KeyPath;
use crate::source::{ConfigError, LoadedConfig, with_values};

/// The option that names the free keys, in messages.
const ORIGIN: &str = "--free";

/// A free key and its bounds (infinite when not given).
#[derive(Debug, Clone, PartialEq)]
pub struct FreeKey {
    pub key: KeyPath,
    pub lo: f64,
    pub hi: f64,
}

/// The configuration to identify in.
#[derive(Debug, Clone)]
pub struct Setup<'a> {
    /// The configuration with its `--set` overrides, parsed.
    pub loaded: &'a LoadedConfig,
    /// Its text and the overrides: the updated configuration is written from them.
    pub text: &'a str,
    pub sets: &'a [String],
}

/// Why an identification could not be made.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum IdentifyError {
    /// A free key that cannot be set, or a trial configuration that is refused.
    #[error(transparent)]
    Case(#[from] CaseError),
    #[error("--free {key}: given twice; name each free key once")]
    Duplicate { key: String },
    #[error(
        "--free {key}: {name} has no value for it (it is optional and left out); \
         write it in the configuration, or give its start with --set {key}=VALUE"
    )]
    NoStart { key: String, name: String },
    #[error("--free {key}: start {start} lies outside its bounds [{lo}, {hi}]")]
    StartOutsideBounds {
        key: String,
        start: f64,
        lo: f64,
        hi: f64,
    },
    #[error(
        "--free {key}: the record's attitude does not depend on it (its sensitivity is zero), \
         so it cannot be identified; free keys must act on the motion (run.duration_s, \
         run.output_interval_s and the like are set by the record)"
    )]
    NoEffect { key: String },
    #[error(transparent)]
    Identification(IdentificationError),
    /// The updated configuration cannot be written.
    #[error(transparent)]
    Updated(ConfigError),
}

/// The result of an identification.
#[derive(Debug, Clone)]
pub struct Identified {
    pub keys: Vec<KeyPath>,
    pub start: Vec<f64>,
    /// The keys' estimates come first; the last two are the initial yaw and
    /// roll offsets from the first sample (deg), estimated with them because
    /// the first sample carries the sensor noise.
    pub estimate: Estimate,
    pub before: Validation,
    pub after: Validation,
    /// The input text with the `--set` overrides and the estimates written in.
    pub updated_config: String,
}

fn assignments(keys: &[KeyPath], values: &[f64]) -> Vec<String> {
    keys.iter()
        .zip(values)
        .map(|(k, v)| format!("{k}={v:?}"))
        .collect()
}

/// The validation of `flight` with `keys = values`; when `values` has two
/// more entries than `keys`, they are the offsets of the initial yaw and roll
/// from the first sample, deg.
///
/// # Errors
/// A bad value (located at `--free`), no net lift, an integration failure.
pub fn run_case(
    setup: &Setup,
    keys: &[KeyPath],
    values: &[f64],
    flight: &MeasuredFlight,
) -> Result<Validation, CaseError> {
    let (values, offsets) = values.split_at(keys.len());
    let offset_rad = match offsets {
        [yaw, roll] => (yaw.to_radians(), roll.to_radians()),
        _ => (0.0, 0.0),
    };
    let mut loaded = setup.loaded.clone();
    loaded.set_numbers(ORIGIN, keys, values)?;
    let (aerostat, run) = loaded.inputs()?;
    let model = Model::new(&aerostat, run.pitch_rad)?;
    Ok(validate_from(&model, &run, flight, offset_rad)?)
}

/// Estimates `free` from `flight`, starting from their values in the
/// configuration (after the `--set` overrides, defaults included), together
/// with the initial yaw and roll (offsets within ±10° of the first sample).
///
/// # Errors
/// A key given twice, not in the schema or without a value, a start outside
/// its bounds, a configuration that cannot run at the start, a key the
/// record does not depend on.
pub fn identify(
    setup: &Setup,
    free: &[FreeKey],
    flight: &MeasuredFlight,
    settings: &Settings,
) -> Result<Identified, IdentifyError> {
    let keys: Vec<KeyPath> = free.iter().map(|f| f.key.clone()).collect();
    let mut params = Vec::new();
    for (i, f) in free.iter().enumerate() {
        let key = f.key.as_str().to_owned();
        if keys[..i].contains(&f.key) {
            return Err(IdentifyError::Duplicate { key });
        }
        let start = setup
            .loaded
            .number(ORIGIN, &f.key)
            .map_err(CaseError::from)?
            .ok_or_else(|| IdentifyError::NoStart {
                key: key.clone(),
                name: setup.loaded.name().to_owned(),
            })?;
        if !(start >= f.lo && start <= f.hi) {
            return Err(IdentifyError::StartOutsideBounds {
                key,
                start,
                lo: f.lo,
                hi: f.hi,
            });
        }
        params.push(Parameter {
            start,
            lo: f.lo,
            hi: f.hi,
        });
    }
    for _ in 0..2 {
        params.push(Parameter {
            start: 0.0,
            lo: -10.0,
            hi: 10.0,
        });
    }
    let start: Vec<f64> = params.iter().map(|p| p.start).collect();
    let before = run_case(setup, &keys, &start, flight)?;
    let mut f = |p: &[f64]| {
        run_case(setup, &keys, p, flight)
            .map(|v| attitude_residual(&v, flight))
            .map_err(|e| e.to_string())
    };
    let estimate = least_squares(&mut f, &params, settings).map_err(|e| match e {
        IdentificationError::NoEffect { index } if index < keys.len() => IdentifyError::NoEffect {
            key: keys[index].as_str().to_owned(),
        },
        other => IdentifyError::Identification(other),
    })?;
    let after = run_case(setup, &keys, &estimate.values, flight)?;
    let mut sets = setup.sets.to_vec();
    sets.extend(assignments(&keys, &estimate.values[..keys.len()]));
    let updated_config = with_values(setup.text, &sets).map_err(IdentifyError::Updated)?;
    Ok(Identified {
        keys,
        start,
        estimate,
        before,
        after,
        updated_config,
    })
}
