//! Synthetic flight records: the model driven by a measured-like wind, its
//! attitude sampled like a logger with sensor noise, for tests, examples and
//! trying validation and identification on a record whose truth is known.
//!
//! The wind is a [`GustyWind`] (a mean speed plus gusts of RMS `gust_m_s`; a
//! heading wandering by `wander_deg` about the run's initial wind heading).
//! Samples come every `interval_s` with the [`sensor`](crate::sensor)'s
//! jitter of ±30 % of it; yaw and roll carry its Gaussian noise. The wind
//! that drives the model is the record's own samples, linearly interpolated
//! (a [`WindSeries`]), so that validation of a noise-free record reproduces
//! it exactly.
//!
//! Randomness: ChaCha8 (`rand_chacha`) seeded with `seed` through
//! `SeedableRng::seed_from_u64`, Gaussian noise from `rand_distr::Normal`;
//! the draws are made in a fixed order (times, gusts, wander, then noise for
//! every sample, yaw before roll), so one seed gives one wind whatever the
//! noise level, and one record on every platform.
//!
//! A record's size is bounded before anything is drawn or allocated: at most
//! [`MAX_DURATION_S`] long and [`MAX_ROWS`] rows.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use thiserror::Error;

use crate::dynamics::Model;
use crate::sensor::{NoisySensor, SensorError, jittered_times};
use crate::simulation::{RunSpec, SimulationError, simulate_model};
use crate::validation::{MeasuredFlight, flight_run};
use crate::wind::{GustyWind, WindError, WindSeries};

/// The longest synthetic record, s: one day (86 400 s).
///
/// A flight record that spans more than a day is one validation and
/// identification refuse to read (`aerostab_io::record::MAX_SPAN_S`: they
/// integrate the model over the whole record), so a longer synthetic record
/// could not be used.
///
/// Within a day the simulation may still reach the integrator's limit of
/// [`MAX_STEPS`](crate::integrator::MAX_STEPS) (2^20) steps and fail with
/// that error, after a few seconds: a gusty wind, linearly interpolated
/// between samples, takes the adaptive integrator about 8–40 steps a
/// simulated second at the default tolerances (measured on the paper
/// preset, 1.5–5 m/s gusts, intervals 0.1–10 s), so that records of more
/// than several hours (measured: 7 h at 0.1 s, 15 h at 0.5 s) need looser
/// tolerances (`run.rtol`).
pub const MAX_DURATION_S: f64 = 86_400.0;

/// The most rows of a synthetic record: 400 000, so the interval must be
/// more than duration / 400 000 (the record has ⌊duration / interval⌋ + 1
/// rows at most).
///
/// The bound is the simulation's: the model is never stepped over a sample
/// of the wind that drives it, and jittered samples (±30 %) may be as close
/// as 0.4 × interval, so a record forces up to 2.5 steps a row — at this
/// limit 10^6, within the integrator's limit of
/// [`MAX_STEPS`](crate::integrator::MAX_STEPS) = 2^20 = 1 048 576 steps and
/// the flight-record reader's bound on the steps a record may force (the
/// same number), so that such a record can be simulated and read back.
///
/// A record at the limit (400 000 rows over 10 000 s, 0.025 s apart) takes
/// about 15 s in a release build (2.5 min in a debug build) and peaks at
/// 250 MB: mostly the trajectory (176 B a step, ~10^6 steps), then the
/// record's five columns and the driving wind's copies (8 B a number, about
/// 3 MB a column); its CSV is 38 MB.
pub const MAX_ROWS: usize = 400_000;

// Consecutive samples are more than (1 − 2 × JITTER) × interval apart and a
// record spans less than duration < MAX_ROWS × interval: it forces fewer than
// MAX_ROWS / (1 − 2 × JITTER) steps, which must be within the integrator's limit.
const _: () = assert!(
    MAX_ROWS as f64 / (1.0 - 2.0 * crate::sensor::JITTER) <= crate::integrator::MAX_STEPS as f64
);

/// The settings of a synthetic record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SynthSettings {
    pub duration_s: f64,
    /// Mean sample spacing, s.
    pub interval_s: f64,
    /// Standard deviation of the yaw and roll sensor noise, deg.
    pub noise_deg: f64,
    pub mean_speed_m_s: f64,
    /// RMS of the gusts, m/s.
    pub gust_m_s: f64,
    /// Amplitude of the heading's wander, deg.
    pub wander_deg: f64,
    pub seed: u64,
}

#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SynthError {
    /// A setting out of its range: `field` names the [`SynthSettings`]
    /// field (`"duration_s"`, `"interval_s"`, …), `allowed` completes "it …".
    #[error("{field} = {value} is not allowed: it {allowed}")]
    Setting {
        field: &'static str,
        value: f64,
        allowed: String,
    },
    #[error(transparent)]
    Sensor(#[from] SensorError),
    #[error(transparent)]
    Wind(#[from] WindError),
    #[error(transparent)]
    Simulation(#[from] SimulationError),
}

/// A synthetic record: sample times from 0, the wind, and the attitude
/// with noise (deg).
#[derive(Debug, Clone, PartialEq)]
pub struct SynthRecord {
    pub times_s: Vec<f64>,
    pub wind_speed_m_s: Vec<f64>,
    pub wind_direction_deg: Vec<f64>,
    pub yaw_deg: Vec<f64>,
    pub roll_deg: Vec<f64>,
}

/// The settings' allowed values:
///
/// | setting | allowed |
/// |---|---|
/// | `duration_s` | finite, > 0, at most [`MAX_DURATION_S`] |
/// | `interval_s` | finite, in (duration / [`MAX_ROWS`], duration / 4]: at most [`MAX_ROWS`] rows, at least 4 |
/// | `noise_deg`, `mean_speed_m_s`, `gust_m_s`, `wander_deg` | finite, ≥ 0 |
///
/// # Errors
/// The first setting out of its range, as [`SynthError::Setting`].
pub fn check(settings: &SynthSettings) -> Result<(), SynthError> {
    let bad = |field, value, allowed: String| {
        Err(SynthError::Setting {
            field,
            value,
            allowed,
        })
    };
    let s = settings;
    let d = s.duration_s;
    if !(d.is_finite() && d > 0.0 && d <= MAX_DURATION_S) {
        return bad(
            "duration_s",
            d,
            format!(
                "must be greater than 0 and at most {MAX_DURATION_S} s (one day, \
                 aerostab::synthetic_flight::MAX_DURATION_S)"
            ),
        );
    }
    let i = s.interval_s;
    if !(i.is_finite() && i > 0.0 && i * 4.0 <= d && d / i < MAX_ROWS as f64) {
        return bad(
            "interval_s",
            i,
            format!(
                "must be greater than {lo} s and at most {hi} s for a duration of {d} s: more \
                 than the duration / {MAX_ROWS} (a record has at most {MAX_ROWS} rows, \
                 aerostab::synthetic_flight::MAX_ROWS) and at most a quarter of it",
                lo = d / MAX_ROWS as f64,
                hi = d / 4.0,
            ),
        );
    }
    for (field, value) in [
        ("noise_deg", s.noise_deg),
        ("mean_speed_m_s", s.mean_speed_m_s),
        ("gust_m_s", s.gust_m_s),
        ("wander_deg", s.wander_deg),
    ] {
        if !(value.is_finite() && value >= 0.0) {
            return bad(field, value, "must be a finite number >= 0".to_owned());
        }
    }
    Ok(())
}

/// Simulates `model` under `base` (its initial β0, roll, rates, pitch and
/// tolerances) in a synthetic wind and samples the record.
///
/// # Errors
/// A bad setting ([`check`]), a simulation that fails.
pub fn synthesize(
    model: &Model,
    base: &RunSpec,
    settings: &SynthSettings,
) -> Result<SynthRecord, SynthError> {
    check(settings)?;
    let sensor = NoisySensor::new(settings.noise_deg)?;
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
    let times_s = jittered_times(&mut rng, settings.duration_s, settings.interval_s);
    let heading0 = base.wind.at(0.0).heading_rad.to_degrees();
    let gusty = GustyWind::draw(
        &mut rng,
        settings.mean_speed_m_s,
        settings.gust_m_s,
        heading0,
        settings.wander_deg,
    );
    let wind_speed_m_s: Vec<f64> = times_s.iter().map(|&t| gusty.speed_m_s(t)).collect();
    let wind_direction_deg: Vec<f64> = times_s.iter().map(|&t| gusty.heading_deg(t)).collect();
    let headings_rad: Vec<f64> = wind_direction_deg.iter().map(|d| d.to_radians()).collect();
    let wind = WindSeries::new(
        times_s.clone(),
        wind_speed_m_s.clone(),
        headings_rad.clone(),
    )?;
    // The run starts at the configuration's β0 and φ0: a flight record whose
    // first sample has exactly that attitude.
    let start = MeasuredFlight {
        t0_s: 0.0,
        times_s: times_s.clone(),
        wind,
        yaw_rad: vec![base.beta0_rad + headings_rad[0]],
        roll_rad: vec![base.phi0_rad],
        wind_heading_rad: headings_rad,
    };
    let run = flight_run(base, &start);
    let sim = simulate_model(model, &run)?;
    let (mut yaw_deg, mut roll_deg) = (Vec::new(), Vec::new());
    for &t in &times_s {
        let y = sim.trajectory.at(t);
        yaw_deg.push(sensor.read(&mut rng, y[0].to_degrees()));
        roll_deg.push(sensor.read(&mut rng, y[2].to_degrees()));
    }
    Ok(SynthRecord {
        times_s,
        wind_speed_m_s,
        wind_direction_deg,
        yaw_deg,
        roll_deg,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settings() -> SynthSettings {
        SynthSettings {
            duration_s: 120.0,
            interval_s: 0.5,
            noise_deg: 0.0,
            mean_speed_m_s: 10.0,
            gust_m_s: 1.5,
            wander_deg: 10.0,
            seed: 1,
        }
    }

    fn field_of(s: SynthSettings) -> &'static str {
        match check(&s) {
            Err(SynthError::Setting { field, .. }) => field,
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn durations_and_intervals_are_bounded_before_anything_is_drawn() {
        assert_eq!(check(&settings()), Ok(()));
        for d in [
            0.0,
            -1.0,
            f64::NAN,
            f64::INFINITY,
            1e9,
            MAX_DURATION_S * 1.000_001,
        ] {
            let s = SynthSettings {
                duration_s: d,
                ..settings()
            };
            assert_eq!(field_of(s), "duration_s", "{d}");
        }
        for i in [0.0, -0.5, f64::NAN, f64::INFINITY, 1e-7, 5e-324, 30.000_001] {
            let s = SynthSettings {
                interval_s: i,
                ..settings()
            };
            assert_eq!(field_of(s), "interval_s", "{i}");
        }
        // The range's upper end is allowed, its lower end just above it.
        for i in [120.0 / MAX_ROWS as f64 * (1.0 + 1e-9), 30.0] {
            let s = SynthSettings {
                interval_s: i,
                ..settings()
            };
            assert_eq!(check(&s), Ok(()), "{i}");
        }
        let s = SynthSettings {
            duration_s: MAX_DURATION_S,
            interval_s: MAX_DURATION_S / MAX_ROWS as f64 * (1.0 + 1e-9),
            ..settings()
        };
        assert_eq!(check(&s), Ok(()));
    }

    #[test]
    fn the_interval_message_gives_the_allowed_range() {
        let s = SynthSettings {
            interval_s: 1e-7,
            ..settings()
        };
        let message = check(&s).unwrap_err().to_string();
        assert!(
            message.starts_with(
                "interval_s = 0.0000001 is not allowed: it must be greater than 0.0003 s and at \
                 most 30 s for a duration of 120 s"
            ),
            "{message}"
        );
        assert!(message.contains("400000"), "{message}");
    }

    #[test]
    fn other_settings_must_be_finite_and_ge_0() {
        for field in ["noise_deg", "mean_speed_m_s", "gust_m_s", "wander_deg"] {
            for v in [-1.0, f64::NAN, f64::INFINITY] {
                let mut s = settings();
                match field {
                    "noise_deg" => s.noise_deg = v,
                    "mean_speed_m_s" => s.mean_speed_m_s = v,
                    "gust_m_s" => s.gust_m_s = v,
                    _ => s.wander_deg = v,
                }
                assert_eq!(field_of(s), field, "{v}");
            }
        }
    }
}
