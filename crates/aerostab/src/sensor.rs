//! A flight logger's imperfections, for synthetic flight records
//! ([`crate::synthetic_flight`]): samples taken at jittered times, and
//! Gaussian noise on every attitude reading.
//!
//! - Sampling: the first sample at t = 0, then one near each multiple k·Δt of
//!   the mean interval Δt, displaced by a uniform jitter of ±[`JITTER`]·Δt;
//!   those that fall at or beyond the record's end are dropped. Consecutive
//!   samples are more than (1 − 2·[`JITTER`])·Δt = 0.4 Δt apart, so the
//!   times increase strictly.
//! - Noise: each reading is the true value plus a draw of N(0, σ²).
//!
//! Both take their randomness from the caller's generator, one draw per
//! sample time and one per reading, in the order they are made.

use rand::Rng;
use rand_distr::{Distribution, Normal};
use thiserror::Error;

/// The sampling jitter, a fraction of the mean interval: each sample time is
/// displaced by a uniform draw from [−0.3, 0.3) of the interval.
pub const JITTER: f64 = 0.3;

#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[non_exhaustive]
pub enum SensorError {
    #[error("sensor noise sigma {sigma_deg} deg is not allowed: it must be finite and >= 0")]
    BadNoise { sigma_deg: f64 },
}

/// The sample times of a record of `duration_s` at a mean spacing of
/// `interval_s` with jitter (the module's description): 0 first, then
/// strictly increasing, all below `duration_s`; one uniform draw from `rng`
/// for each k = 1 … ⌊duration / interval⌋, kept sample or not.
///
/// The record has at most ⌊duration / interval⌋ + 1 samples, and this
/// allocates them: a caller bounds the ratio (see
/// [`crate::synthetic_flight::MAX_ROWS`]), and gives a finite duration and a
/// finite interval > 0.
pub fn jittered_times<R: Rng + ?Sized>(rng: &mut R, duration_s: f64, interval_s: f64) -> Vec<f64> {
    let dt = interval_s;
    let n = (duration_s / dt).floor() as usize;
    let mut times_s = vec![0.0];
    for k in 1..=n {
        let t = k as f64 * dt + rng.random_range(-JITTER..JITTER) * dt;
        if t < duration_s {
            times_s.push(t);
        }
    }
    times_s
}

/// An attitude sensor with Gaussian noise of standard deviation σ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoisySensor {
    noise: Normal<f64>,
}

impl NoisySensor {
    /// A sensor of noise σ = `sigma_deg` (0: exact readings, though each
    /// still makes its draw, so that the random stream does not depend on σ).
    ///
    /// # Errors
    /// σ negative or not finite.
    pub fn new(sigma_deg: f64) -> Result<Self, SensorError> {
        if !(sigma_deg.is_finite() && sigma_deg >= 0.0) {
            return Err(SensorError::BadNoise { sigma_deg });
        }
        // σ is finite, so Normal::new cannot fail.
        let noise = Normal::new(0.0, sigma_deg).map_err(|_| SensorError::BadNoise { sigma_deg })?;
        Ok(Self { noise })
    }

    /// The standard deviation of the noise, deg.
    pub fn sigma_deg(&self) -> f64 {
        self.noise.std_dev()
    }

    /// A reading of the true value `value_deg`: it plus one draw of the noise.
    pub fn read<R: Rng + ?Sized>(&self, rng: &mut R, value_deg: f64) -> f64 {
        value_deg + self.noise.sample(rng)
    }
}

#[cfg(test)]
mod tests {
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    use super::*;

    #[test]
    fn sample_times_start_at_0_increase_and_stay_within_the_jitter() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let t = jittered_times(&mut rng, 100.0, 0.5);
        assert_eq!(t[0], 0.0);
        assert!((199..=201).contains(&t.len()), "{}", t.len());
        assert!(t.windows(2).all(|w| w[1] - w[0] > 0.4 * 0.5));
        assert!(t.iter().all(|&x| x < 100.0));
        for (k, &x) in t.iter().enumerate().skip(1) {
            assert!((x - k as f64 * 0.5).abs() <= 0.3 * 0.5 + 1e-12, "{k}: {x}");
        }
    }

    #[test]
    fn noise_has_the_sigma_asked_for_and_zero_noise_still_draws() {
        let sensor = NoisySensor::new(0.5).unwrap();
        assert_eq!(sensor.sigma_deg(), 0.5);
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let n = 20_000;
        let ms: f64 = (0..n)
            .map(|_| (sensor.read(&mut rng, 3.0) - 3.0).powi(2))
            .sum::<f64>()
            / n as f64;
        // The sample σ's relative spread is 1/√(2n) = 0.5 %.
        assert!((ms.sqrt() / 0.5 - 1.0).abs() < 0.03, "{}", ms.sqrt());

        let exact = NoisySensor::new(0.0).unwrap();
        let (mut a, mut b) = (ChaCha8Rng::seed_from_u64(3), ChaCha8Rng::seed_from_u64(3));
        assert_eq!(exact.read(&mut a, 1.25), 1.25);
        sensor.read(&mut b, 1.25);
        assert_eq!(a.random::<u64>(), b.random::<u64>());
    }

    #[test]
    fn a_bad_sigma_is_refused() {
        for s in [-0.1, f64::NAN, f64::INFINITY] {
            assert!(NoisySensor::new(s).is_err(), "{s}");
        }
    }
}
