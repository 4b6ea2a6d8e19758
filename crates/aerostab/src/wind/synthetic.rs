//! A synthetic gusty wind, for synthetic flight records
//! ([`crate::synthetic_flight`]): a mean speed plus gusts and a heading
//! wandering slowly about its mean.
//!
//! - Gusts: the sum of four sinusoids of random frequency
//!   ([`GUST_FREQUENCY_HZ`], 0.02–0.25 Hz) and phase, of equal amplitude
//!   a = RMS / √2 (four sinusoids of amplitude a have RMS a √2), so that the
//!   gusts' RMS is the one asked for; the speed is held at ≥ 0.
//! - Heading wander: two slow sinusoids of random frequency
//!   ([`WANDER_FREQUENCY_HZ`], 0.003–0.02 Hz) and phase, weighted 0.6 and
//!   0.4 of the wander's amplitude.
//!
//! The model is deterministic once drawn: [`GustyWind::draw`] takes the
//! frequencies and phases from a random number generator, in a fixed order
//! (frequency then phase of each gust, then of each wander term), and
//! [`GustyWind::speed_m_s`] and [`GustyWind::heading_deg`] evaluate it at any
//! time. It is not a turbulence spectrum (Dryden, von Kármán): a few slow
//! sinusoids, enough to exercise validation and identification.

use std::f64::consts::TAU;

use rand::Rng;

/// The range of the gusts' frequencies, Hz (uniform, upper end excluded).
pub const GUST_FREQUENCY_HZ: (f64, f64) = (0.02, 0.25);

/// The range of the heading wander's frequencies, Hz (uniform, upper end excluded).
pub const WANDER_FREQUENCY_HZ: (f64, f64) = (0.003, 0.02);

/// The weights of the two wander sinusoids (they sum to 1: the wander's
/// amplitude bounds it).
const WANDER_WEIGHTS: [f64; 2] = [0.6, 0.4];

/// A gusty, wandering wind: speed and heading as sums of sinusoids whose
/// frequencies and phases were drawn once.
#[derive(Debug, Clone, PartialEq)]
pub struct GustyWind {
    pub mean_speed_m_s: f64,
    /// RMS of the gusts, m/s.
    pub gust_rms_m_s: f64,
    /// The heading the wander is about, deg.
    pub mean_heading_deg: f64,
    /// Amplitude of the heading's wander, deg.
    pub wander_deg: f64,
    /// Frequency (Hz) and phase (rad) of each gust sinusoid.
    gusts: [(f64, f64); 4],
    /// Frequency (Hz) and phase (rad) of each wander sinusoid.
    wander: [(f64, f64); 2],
}

impl GustyWind {
    /// Draws the gusts' and the wander's frequencies and phases from `rng`:
    /// 12 uniform draws, frequency then phase (in [0, 2π)) of each of the
    /// four gusts, then of each of the two wander terms.
    ///
    /// The values are taken as given; a caller checks them (the speed and
    /// its gusts finite and ≥ 0, the heading and wander finite).
    pub fn draw<R: Rng + ?Sized>(
        rng: &mut R,
        mean_speed_m_s: f64,
        gust_rms_m_s: f64,
        mean_heading_deg: f64,
        wander_deg: f64,
    ) -> Self {
        let mut term =
            |(lo, hi): (f64, f64)| (rng.random_range(lo..hi), rng.random_range(0.0..TAU));
        let gusts = std::array::from_fn(|_| term(GUST_FREQUENCY_HZ));
        let wander = std::array::from_fn(|_| term(WANDER_FREQUENCY_HZ));
        Self {
            mean_speed_m_s,
            gust_rms_m_s,
            mean_heading_deg,
            wander_deg,
            gusts,
            wander,
        }
    }

    /// The wind speed at `t_s`, m/s: the mean plus the gusts, at least 0.
    pub fn speed_m_s(&self, t_s: f64) -> f64 {
        // Four sinusoids of amplitude a have RMS a √2: a = RMS / √2.
        let amplitude = self.gust_rms_m_s / 2f64.sqrt();
        let g: f64 = self
            .gusts
            .iter()
            .map(|(f, p)| (TAU * f * t_s + p).sin())
            .sum();
        (self.mean_speed_m_s + amplitude * g).max(0.0)
    }

    /// The heading at `t_s`, deg: the mean plus the wander.
    pub fn heading_deg(&self, t_s: f64) -> f64 {
        let [(f0, p0), (f1, p1)] = self.wander;
        let w = WANDER_WEIGHTS[0] * (TAU * f0 * t_s + p0).sin()
            + WANDER_WEIGHTS[1] * (TAU * f1 * t_s + p1).sin();
        self.mean_heading_deg + self.wander_deg * w
    }
}

#[cfg(test)]
mod tests {
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    use super::*;

    fn wind(seed: u64) -> GustyWind {
        GustyWind::draw(&mut ChaCha8Rng::seed_from_u64(seed), 10.0, 1.5, 30.0, 10.0)
    }

    #[test]
    fn frequencies_and_phases_lie_in_their_ranges_and_one_seed_is_one_wind() {
        let w = wind(5);
        assert_eq!(w, wind(5));
        assert_ne!(w, wind(6));
        for &(f, p) in &w.gusts {
            assert!((GUST_FREQUENCY_HZ.0..GUST_FREQUENCY_HZ.1).contains(&f));
            assert!((0.0..TAU).contains(&p));
        }
        for &(f, p) in &w.wander {
            assert!((WANDER_FREQUENCY_HZ.0..WANDER_FREQUENCY_HZ.1).contains(&f));
            assert!((0.0..TAU).contains(&p));
        }
    }

    #[test]
    fn the_gusts_have_the_rms_asked_for_and_the_wander_its_amplitude() {
        // Over an hour (≥ 72 periods of the slowest gust) the sample RMS of
        // four incommensurate sinusoids is within a few per cent of a √2.
        let w = wind(3);
        let n = 360_000;
        let dt = 0.01;
        let ms: f64 = (0..n)
            .map(|k| (w.speed_m_s(k as f64 * dt) - 10.0).powi(2))
            .sum::<f64>()
            / n as f64;
        assert!((ms.sqrt() / 1.5 - 1.0).abs() < 0.05, "{}", ms.sqrt());
        for k in 0..1000 {
            let h = w.heading_deg(k as f64 * 7.3);
            assert!((h - 30.0).abs() <= 10.0 + 1e-12, "{h}");
        }
    }

    #[test]
    fn a_strong_gust_never_makes_the_speed_negative() {
        let w = GustyWind::draw(&mut ChaCha8Rng::seed_from_u64(1), 1.0, 5.0, 0.0, 0.0);
        assert!((0..10_000).all(|k| w.speed_m_s(k as f64 * 0.1) >= 0.0));
        assert!((0..10_000).any(|k| w.speed_m_s(k as f64 * 0.1) == 0.0));
        assert_eq!(w.heading_deg(12.0), 0.0);
    }
}
