//! The linear modes checked against the nonlinear model of Eq. 19: each
//! oscillatory mode excited alone ([`nonlinear_check`]), the plain step from
//! rest ([`step_check`]), and how a response's frequency and decay are
//! measured ([`measure_oscillation`]).

use serde::Serialize;

use super::StabilityError;
use super::equilibrium::steady;
use super::linear::Analysis;
use crate::dynamics::{Model, State};

/// The frequency and decay rate of a sampled oscillation about 0, as a
/// reader of a response would measure them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MeasuredOscillation {
    /// π over the mean spacing of zero crossings, rad/s.
    pub frequency_rad_s: Option<f64>,
    /// ln(|x_k| / |x_k+1|) / (t_k+1 − t_k) over successive extrema, 1/s.
    pub decay_rate_1_s: Option<f64>,
    pub crossings: usize,
    pub extrema: usize,
}

/// Zero crossings by linear interpolation, extrema by a parabola through
/// the three samples about each local maximum of |x|.
pub fn measure_oscillation(t: &[f64], x: &[f64]) -> MeasuredOscillation {
    let n = t.len().min(x.len());
    let mut crossings = Vec::new();
    for i in 1..n {
        if x[i - 1] != 0.0 && x[i - 1].signum() != x[i].signum() {
            crossings.push(t[i - 1] + (t[i] - t[i - 1]) * x[i - 1] / (x[i - 1] - x[i]));
        }
    }
    let mut extrema = Vec::new();
    for i in 1..n.saturating_sub(1) {
        let (a, b, c) = (x[i - 1], x[i], x[i + 1]);
        if (b > a && b >= c) || (b < a && b <= c) {
            let h = t[i + 1] - t[i];
            let denom = a - 2.0 * b + c;
            let d = if denom != 0.0 {
                0.5 * (a - c) / denom
            } else {
                0.0
            };
            extrema.push((t[i] + d * h, (b - 0.25 * (a - c) * d).abs()));
        }
    }
    // Below 1e-6 of the first extremum the integrator's error, not the mode,
    // sets the peaks.
    if let Some(&(_, first)) = extrema.first() {
        extrema.retain(|e| e.1 > 1e-6 * first);
    }
    let frequency = (crossings.len() >= 2).then(|| {
        let span = crossings[crossings.len() - 1] - crossings[0];
        std::f64::consts::PI * (crossings.len() - 1) as f64 / span
    });
    let decay = (extrema.len() >= 2).then(|| {
        let rates: Vec<f64> = extrema
            .windows(2)
            .map(|w| (w[0].1 / w[1].1).ln() / (w[1].0 - w[0].0))
            .collect();
        rates.iter().sum::<f64>() / rates.len() as f64
    });
    MeasuredOscillation {
        frequency_rad_s: frequency,
        decay_rate_1_s: decay,
        crossings: crossings.len(),
        extrema: extrema.len(),
    }
}

/// One oscillatory mode excited alone in the nonlinear model and measured.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeCheck {
    pub mode: String,
    /// "yaw" or "roll": the angle measured (the mode's larger one).
    pub measured_angle: &'static str,
    pub amplitude_deg: f64,
    pub duration_s: f64,
    pub predicted_damped_frequency_rad_s: f64,
    pub predicted_decay_rate_1_s: f64,
    pub measured: MeasuredOscillation,
}

/// Each oscillatory mode of `an` checked against the nonlinear model: the
/// run starts at y_eq + a·Re(v) (v the mode shape, its larger angle
/// component 1, so a is that angle's amplitude), which a linear system
/// follows as that mode alone, and runs for six periods (or until its
/// envelope falls to 1e-6) sampled 400 times a period; the larger angle is measured with [`measure_oscillation`].
///
/// # Errors
/// [`StabilityError::Nonlinear`] when the integration fails.
pub fn nonlinear_check(
    model: &Model,
    base: &crate::simulation::RunSpec,
    an: &Analysis,
    amplitude_rad: f64,
) -> Result<Vec<ModeCheck>, StabilityError> {
    let w = steady(&base.wind)?;
    let mut out = Vec::new();
    for m in an.modes.iter().filter(|m| m.oscillatory) {
        let period = m.period_s.unwrap_or(1.0);
        let y0: State =
            std::array::from_fn(|i| an.equilibrium.state[i] + amplitude_rad * m.shape_re[i]);
        let mut run = base.clone();
        run.beta0_rad = y0[0] - w.heading_rad;
        run.yaw_rate0_rad_s = y0[1];
        run.phi0_rad = y0[2];
        run.roll_rate0_rad_s = y0[3];
        // Six periods, but no longer than the envelope takes to fall to 1e-6
        // (ln 1e6 ≈ 13.8 time constants): below that the integrator's error,
        // not the mode, makes the zero crossings.
        let fade = if m.eigenvalue_re_1_s < 0.0 {
            13.8 / -m.eigenvalue_re_1_s
        } else {
            f64::INFINITY
        };
        run.duration_s = (6.0 * period).min(fade);
        run.output_interval_s = period / 400.0;
        let sim = crate::simulation::simulate_model(model, &run).map_err(|e| {
            StabilityError::Nonlinear {
                message: e.to_string(),
            }
        })?;
        let yaw = m.yaw_participation >= 0.5;
        let t: Vec<f64> = sim.samples.iter().map(|s| s.t_s).collect();
        let x: Vec<f64> = sim
            .samples
            .iter()
            .map(|s| {
                if yaw {
                    s.beta_deg - an.equilibrium.beta_deg
                } else {
                    s.roll_deg - an.equilibrium.roll_deg
                }
            })
            .collect();
        out.push(ModeCheck {
            mode: m.name.clone(),
            measured_angle: if yaw { "yaw" } else { "roll" },
            amplitude_deg: amplitude_rad.to_degrees(),
            duration_s: run.duration_s,
            predicted_damped_frequency_rad_s: m.damped_frequency_rad_s,
            predicted_decay_rate_1_s: -m.eigenvalue_re_1_s,
            measured: measure_oscillation(&t, &x),
        });
    }
    Ok(out)
}

/// The plain small step from rest, away from the equilibrium: its yaw and
/// roll mix the modes, so it is what a flight test would see, beside the
/// single-mode checks of [`nonlinear_check`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StepCheck {
    pub beta_step_deg: f64,
    pub roll_step_deg: f64,
    pub duration_s: f64,
    pub yaw: MeasuredOscillation,
    pub roll: MeasuredOscillation,
}

/// The step β_eq + 1°, φ_eq + 0.5° from rest, 120 s sampled every 0.01 s
/// (about 100 samples per period of the fastest mode of the preset), each
/// angle's deviation from the equilibrium measured with [`measure_oscillation`].
///
/// # Errors
/// [`StabilityError::Nonlinear`] when the integration fails.
pub fn step_check(
    model: &Model,
    base: &crate::simulation::RunSpec,
    an: &Analysis,
) -> Result<StepCheck, StabilityError> {
    const BETA_STEP_DEG: f64 = 1.0;
    const ROLL_STEP_DEG: f64 = 0.5;
    const DURATION_S: f64 = 120.0;
    let e = &an.equilibrium;
    let mut run = base.clone();
    run.beta0_rad = (e.beta_deg + BETA_STEP_DEG).to_radians();
    run.phi0_rad = (e.roll_deg + ROLL_STEP_DEG).to_radians();
    run.yaw_rate0_rad_s = 0.0;
    run.roll_rate0_rad_s = 0.0;
    run.duration_s = DURATION_S;
    run.output_interval_s = 0.01;
    let sim =
        crate::simulation::simulate_model(model, &run).map_err(|e| StabilityError::Nonlinear {
            message: e.to_string(),
        })?;
    let t: Vec<f64> = sim.samples.iter().map(|s| s.t_s).collect();
    let yaw: Vec<f64> = sim
        .samples
        .iter()
        .map(|s| s.beta_deg - e.beta_deg)
        .collect();
    let roll: Vec<f64> = sim
        .samples
        .iter()
        .map(|s| s.roll_deg - e.roll_deg)
        .collect();
    Ok(StepCheck {
        beta_step_deg: BETA_STEP_DEG,
        roll_step_deg: ROLL_STEP_DEG,
        duration_s: DURATION_S,
        yaw: measure_oscillation(&t, &yaw),
        roll: measure_oscillation(&t, &roll),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simulation::simulate_model;
    use crate::stability::analyse;
    use crate::stability::fixtures::{coupled, pitch, wind};
    use crate::test_models::{linear_yaw, run};

    #[test]
    fn small_step_response_has_the_eigenvalue_frequency_and_decay() {
        // A 1° yaw step on the linear yaw oscillator: the response is
        // e^{σt} cos(ω_d t + ·), so its zero crossings are π/ω_d apart and
        // successive extrema shrink by e^{σπ/ω_d}. Sampled at 0.01 s
        // (~600 samples a period) and integrated to 1e-12, 1 % is generous.
        let model = Model::new(&linear_yaw(-0.02, -0.005), pitch()).unwrap();
        let an = analyse(&model, &wind(10.0)).unwrap();
        let yaw = an.modes.iter().find(|m| m.name == "yaw").unwrap();
        let mut spec = run(10.0, 1f64.to_radians(), 150.0);
        spec.output_interval_s = 0.01;
        let sim = simulate_model(&model, &spec).unwrap();
        let t: Vec<f64> = sim.samples.iter().map(|s| s.t_s).collect();
        let x: Vec<f64> = sim.samples.iter().map(|s| s.beta_deg).collect();
        let m = measure_oscillation(&t, &x);
        let f = m.frequency_rad_s.unwrap();
        let d = m.decay_rate_1_s.unwrap();
        assert!(m.crossings >= 8, "{m:?}");
        assert!(
            (f / yaw.damped_frequency_rad_s - 1.0).abs() < 0.01,
            "{f} vs {yaw:?}"
        );
        assert!(
            (d / -yaw.eigenvalue_re_1_s - 1.0).abs() < 0.01,
            "{d} vs {yaw:?}"
        );
    }

    #[test]
    fn each_coupled_mode_excited_alone_rings_at_its_eigenvalue() {
        // The coupled, nonlinear aerostat started at y_eq + 0.2°·Re(v): to first
        // order it follows that mode alone; the cubic terms shift the frequency
        // by O(a²) ≈ 1e-5 relative, far inside the 1 % asked of the check.
        let model = Model::new(&coupled(), pitch()).unwrap();
        let w = wind(10.0);
        let an = analyse(&model, &w).unwrap();
        let base = run(10.0, 0.0, 1.0);
        let checks = nonlinear_check(&model, &base, &an, 0.2f64.to_radians()).unwrap();
        assert_eq!(checks.len(), 2, "{checks:?}");
        for c in &checks {
            let f = c.measured.frequency_rad_s.unwrap();
            let d = c.measured.decay_rate_1_s.unwrap();
            assert!(
                (f / c.predicted_damped_frequency_rad_s - 1.0).abs() < 0.01,
                "{c:?}"
            );
            assert!((d / c.predicted_decay_rate_1_s - 1.0).abs() < 0.01, "{c:?}");
        }
    }
}
