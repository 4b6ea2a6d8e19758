//! The wind that drives the lateral motion (docs/model.md §2, "Wind input").
//!
//! The wind is horizontal, of speed v_w(t) and heading ψ_w(t), the heading
//! measured in the same sense as the yaw ψ; the relative yaw (sideslip) is
//! β = ψ − ψ_w. A run is driven by a [`Wind`]:
//!
//! - steady ([`Wind::steady`], here): a step, full speed from t = 0 at a
//!   fixed heading — the paper's cases;
//! - a sampled series ([`measured`]: [`WindSeries`]), linearly
//!   interpolated — a measured flight's wind, for validation runs.
//!
//! Models that make a wind history rather than read one live here too:
//! [`synthetic`] ([`GustyWind`]), the gusts and heading wander of synthetic
//! flight records; a model is sampled into a [`WindSeries`] to drive a run.
//! [`dryden`] holds the Dryden turbulence of MIL-F-8785C (u, v and the
//! rotary yaw gust r_g) as exactly sampled shaping filters, and
//! [`composed`] ([`ComposedWind`]) a mean wind with steps, ramps, 1-cosine
//! gusts and a turbulence record added.

pub mod composed;
pub mod dryden;
pub mod measured;
pub mod synthetic;

use thiserror::Error;

pub use composed::ComposedWind;
pub use measured::WindSeries;
pub use synthetic::GustyWind;

/// Wind speed and heading at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindState {
    pub speed_m_s: f64,
    pub heading_rad: f64,
    pub heading_rate_rad_s: f64,
    /// The rotary yaw gust r_g: the rate at which the lateral gust's
    /// gradient along the hull turns the local flow, rad/s (0 but in
    /// turbulence). The yaw damping acts on ψ̇ − r_g (docs/model.md §17).
    pub yaw_gust_rad_s: f64,
}

#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum WindError {
    #[error("wind speed {speed_m_s} m/s is not allowed: it must be finite and >= 0")]
    BadSpeed { speed_m_s: f64 },
    #[error("wind heading {heading_rad} rad is not finite")]
    BadHeading { heading_rad: f64 },
    #[error("a wind series needs at least 2 samples, it has {len}")]
    TooShort { len: usize },
    #[error(
        "wind series columns differ in length: {times} times, {speeds} speeds, {headings} headings"
    )]
    LengthMismatch {
        times: usize,
        speeds: usize,
        headings: usize,
    },
    #[error(
        "wind series times must increase strictly: sample {index} at {t_s} s follows {previous_s} s"
    )]
    NotIncreasing {
        index: usize,
        t_s: f64,
        previous_s: f64,
    },
}

/// A wind history.
#[derive(Debug, Clone, PartialEq)]
pub enum Wind {
    /// A step: constant speed and heading from t = 0 (the paper's cases).
    Steady { speed_m_s: f64, heading_rad: f64 },
    /// A sampled record, linearly interpolated, held constant beyond its ends.
    Series(WindSeries),
    /// A mean wind with steps, ramps, gusts and turbulence added.
    Composed(ComposedWind),
}

impl Wind {
    /// A step wind of the given speed and heading.
    ///
    /// # Errors
    /// A negative or non-finite speed, or a non-finite heading.
    pub fn steady(speed_m_s: f64, heading_rad: f64) -> Result<Self, WindError> {
        check_speed(speed_m_s)?;
        if !heading_rad.is_finite() {
            return Err(WindError::BadHeading { heading_rad });
        }
        Ok(Self::Steady {
            speed_m_s,
            heading_rad,
        })
    }

    pub fn at(&self, t_s: f64) -> WindState {
        match self {
            Self::Steady {
                speed_m_s,
                heading_rad,
            } => WindState {
                speed_m_s: *speed_m_s,
                heading_rad: *heading_rad,
                heading_rate_rad_s: 0.0,
                yaw_gust_rad_s: 0.0,
            },
            Self::Series(series) => series.at(t_s),
            Self::Composed(wind) => wind.at(t_s),
        }
    }

    /// The turbulence at t: zero but for a composed wind with turbulence.
    pub fn gusts(&self, t_s: f64) -> composed::Gusts {
        match self {
            Self::Composed(wind) => wind.gusts(t_s),
            Self::Steady { .. } | Self::Series(_) => composed::Gusts::default(),
        }
    }

    /// The largest time step that does not jump over a sample of the record, if any.
    pub fn sample_spacing_s(&self) -> Option<f64> {
        match self {
            Self::Steady { .. } => None,
            Self::Series(s) => s.closest_spacing_s(),
            Self::Composed(w) => w.sample_spacing_s(),
        }
    }
}

/// A wind speed is finite and ≥ 0.
fn check_speed(speed_m_s: f64) -> Result<(), WindError> {
    if speed_m_s.is_finite() && speed_m_s >= 0.0 {
        Ok(())
    } else {
        Err(WindError::BadSpeed { speed_m_s })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_steady_wind_needs_a_speed_ge_0_and_a_finite_heading() {
        assert!(Wind::steady(-1.0, 0.0).is_err());
        assert!(Wind::steady(f64::NAN, 0.0).is_err());
        assert!(Wind::steady(5.0, f64::INFINITY).is_err());
        let w = Wind::steady(5.0, 0.5).unwrap();
        assert_eq!(
            w.at(123.0),
            WindState {
                speed_m_s: 5.0,
                heading_rad: 0.5,
                heading_rate_rad_s: 0.0,
                yaw_gust_rad_s: 0.0,
            }
        );
        assert_eq!(w.sample_spacing_s(), None);
    }
}
