//! A sampled wind: times, speeds and headings of a record (a measured
//! flight's, or a wind model's samples), linearly interpolated.

use super::{WindError, WindState, check_speed};

/// A measured wind: times, speeds and headings, linearly interpolated.
/// Headings are unwrapped on construction so that a record crossing ±180°
/// does not produce a spurious full turn.
#[derive(Debug, Clone, PartialEq)]
pub struct WindSeries {
    times_s: Vec<f64>,
    speeds_m_s: Vec<f64>,
    headings_rad: Vec<f64>,
}

impl WindSeries {
    /// # Errors
    /// Fewer than two samples, columns of different length, times not strictly
    /// increasing, a negative or non-finite speed, a non-finite heading.
    pub fn new(
        times_s: Vec<f64>,
        speeds_m_s: Vec<f64>,
        headings_rad: Vec<f64>,
    ) -> Result<Self, WindError> {
        if times_s.len() != speeds_m_s.len() || times_s.len() != headings_rad.len() {
            return Err(WindError::LengthMismatch {
                times: times_s.len(),
                speeds: speeds_m_s.len(),
                headings: headings_rad.len(),
            });
        }
        if times_s.len() < 2 {
            return Err(WindError::TooShort { len: times_s.len() });
        }
        for (index, w) in times_s.windows(2).enumerate() {
            if !w[0].is_finite() || !w[1].is_finite() || w[1] <= w[0] {
                return Err(WindError::NotIncreasing {
                    index: index + 1,
                    t_s: w[1],
                    previous_s: w[0],
                });
            }
        }
        for &s in &speeds_m_s {
            check_speed(s)?;
        }
        let mut unwrapped: Vec<f64> = Vec::with_capacity(headings_rad.len());
        for &h in &headings_rad {
            if !h.is_finite() {
                return Err(WindError::BadHeading { heading_rad: h });
            }
            let value = match unwrapped.last() {
                None => h,
                Some(&prev) => {
                    let tau = std::f64::consts::TAU;
                    prev + (h - prev + std::f64::consts::PI).rem_euclid(tau) - std::f64::consts::PI
                }
            };
            unwrapped.push(value);
        }
        Ok(Self {
            times_s,
            speeds_m_s,
            headings_rad: unwrapped,
        })
    }

    /// The closest spacing of two consecutive samples, s: the largest time
    /// step that does not jump over a sample (a series has ≥ 2 samples, so
    /// always `Some`).
    pub fn closest_spacing_s(&self) -> Option<f64> {
        self.times_s
            .windows(2)
            .map(|w| w[1] - w[0])
            .reduce(f64::min)
    }

    pub fn at(&self, t_s: f64) -> WindState {
        let n = self.times_s.len();
        let i = self.times_s.partition_point(|&ti| ti <= t_s);
        if i == 0 || i == n {
            let k = if i == 0 { 0 } else { n - 1 };
            return WindState {
                speed_m_s: self.speeds_m_s[k],
                heading_rad: self.headings_rad[k],
                heading_rate_rad_s: 0.0,
                yaw_gust_rad_s: 0.0,
            };
        }
        let (t0, t1) = (self.times_s[i - 1], self.times_s[i]);
        let s = (t_s - t0) / (t1 - t0);
        let lerp = |v: &[f64]| v[i - 1] + s * (v[i] - v[i - 1]);
        WindState {
            speed_m_s: lerp(&self.speeds_m_s),
            heading_rad: lerp(&self.headings_rad),
            heading_rate_rad_s: (self.headings_rad[i] - self.headings_rad[i - 1]) / (t1 - t0),
            yaw_gust_rad_s: 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_interpolates_linearly_and_unwraps_headings() {
        // 179° then −179° is a 2° turn, not a 358° one.
        let s = WindSeries::new(
            vec![0.0, 10.0],
            vec![4.0, 8.0],
            vec![179f64.to_radians(), (-179f64).to_radians()],
        )
        .unwrap();
        let w = s.at(5.0);
        assert!((w.speed_m_s - 6.0).abs() < 1e-12);
        assert!((w.heading_rad.to_degrees() - 180.0).abs() < 1e-9);
        assert!((w.heading_rate_rad_s.to_degrees() - 0.2).abs() < 1e-9);
        // Held beyond the ends.
        assert_eq!(s.at(-1.0).speed_m_s, 4.0);
        assert_eq!(s.at(20.0).speed_m_s, 8.0);
    }

    #[test]
    fn bad_series_are_rejected_with_the_sample() {
        let err = WindSeries::new(vec![0.0, 2.0, 2.0], vec![1.0; 3], vec![0.0; 3]).unwrap_err();
        assert_eq!(
            err,
            WindError::NotIncreasing {
                index: 2,
                t_s: 2.0,
                previous_s: 2.0
            }
        );
        assert!(WindSeries::new(vec![0.0, 1.0], vec![1.0, -1.0], vec![0.0; 2]).is_err());
    }

    #[test]
    fn the_closest_spacing_is_the_smallest_gap() {
        let s = WindSeries::new(vec![0.0, 1.0, 1.25, 3.0], vec![1.0; 4], vec![0.0; 4]).unwrap();
        assert_eq!(s.closest_spacing_s(), Some(0.25));
    }
}
