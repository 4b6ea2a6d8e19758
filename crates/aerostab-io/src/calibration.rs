//! The documented, rerunnable procedure that chooses the `paper` preset's
//! unpublished values (docs/calibration.md).
//!
//! Stage 1 fits the mass layout to the paper's Table 8: the payload mass, the
//! fin mass and how far the payload hangs below the hull, so that the trimmed
//! tether station and the inertia J_φ of the seven payload stations come as
//! close as the model allows (relative least squares, Nelder–Mead).
//!
//! Stage 2 fits the dynamics to the payload study's statements: the
//! yaw-inertia factor, the yaw-damping factor on Table 6, the roll moment
//! and roll damping slopes and the yaw-rate-to-roll coupling, scored by the
//! verdicts of the payload study, searched on a grid. The wind-direction and
//! wind-speed studies are not used: they are the model's prediction.

use aerostab::metrics::Metrics;
use aerostab::optimum::{OptimumError, minimize};
use aerostab::paper_studies::{
    PAYLOAD_PEAK_TIMES_S, PAYLOAD_STATIONS_M, TABLE_8, judge_payload_study, yaw_band_deg,
};
use rayon::prelude::*;
use thiserror::Error;

use crate::case::{CaseSetup, key_paths};
use crate::keys::{KeyPath, KeyPathError, Value};
use crate::objective::Objective;
use crate::preset::{PAPER, TABLE6_YAW_DAMPING};
use crate::source::{ConfigError, LoadedConfig, load};

/// Where the calibration's values come from in messages.
const ORIGIN: &str = "calibrate";
/// The payload station key, varied over Table 8's stations.
pub const PAYLOAD_KEY: &str = "payload.position_m[0]";

/// Stage-1 parameters and their search box.
pub const STAGE1: [(&str, f64, f64); 3] = [
    ("payload.mass_kg", 300.0, 1100.0),
    ("inertia.point_masses[0].mass_kg", 1.0, 400.0),
    ("trim.payload_below_contour_m", 0.0, 3.0),
];
/// Stage-1 scan points per parameter and refinement iterations.
const STAGE1_SCAN: usize = 5;
const STAGE1_ITERATIONS: u64 = 300;

/// Stage-2 keys, in the order of a grid point.
pub const STAGE2_KEYS: [&str; 5] = [
    "inertia.j_psi_scale",
    "aero.yaw_damping.coefficients",
    "aero.roll_moment.coefficients",
    "aero.roll_damping.coefficients",
    "coupling.l_psi_rate_n_m_s_per_rad",
];

/// The calibration's result.
#[derive(Debug, Clone, PartialEq)]
pub struct Calibration {
    /// Stage 1: the values of [`STAGE1`]'s keys.
    pub stage1: Vec<f64>,
    /// √ of the mean squared relative deviation from Table 8.
    pub stage1_rms_relative: f64,
    pub stage1_evaluations: usize,
    pub stage2_grid_points: usize,
    /// The chosen grid point: J_ψ factor, yaw-damping factor, C_l slope
    /// (per deg), C_dφ slope (per deg/s), L_ψ̇ (N·m·s/rad).
    pub stage2: [f64; 5],
    pub statements_met: usize,
    pub statements: usize,
    /// Σ (t_ψp / target − 1)² over the stations, the tie-break.
    pub peak_time_misfit: f64,
    /// Every chosen value as a `--set KEY=VALUE` assignment, stage 1 first.
    pub overrides: Vec<String>,
}

#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum CalibrationError {
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// A key of the procedure that is not written as a key (names it).
    #[error("calibrate: {0}")]
    Key(#[from] KeyPathError),
    #[error("stage 1: {0}")]
    Search(#[from] OptimumError),
}

/// The Table-8 misfit of a mass layout: the mean squared relative deviation
/// of the tether station and of J_φ over the seven stations. J_ψ is reported
/// but not fitted: a uniform 611.64 kg shell alone has about 8.6e4 kg m²
/// about its own centre, more than Table 8's J_ψ about the tether point at
/// −1 m, so no mass layout of the paper's envelope reaches that column.
fn table8_misfit(base: &LoadedConfig, keys: &[KeyPath], payload: &KeyPath, x: &[f64]) -> f64 {
    let mut sum = 0.0;
    for (px, _jpsi, jphi, tx) in TABLE_8 {
        let mut loaded = base.clone();
        let resolved = loaded
            .set_numbers(ORIGIN, keys, x)
            .and_then(|()| loaded.set(ORIGIN, payload, &Value::Number(px)))
            .and_then(|()| loaded.resolved());
        let Ok((resolved, _)) = resolved else {
            return f64::INFINITY;
        };
        let a = &resolved.aerostat;
        let rel = |got: f64, want: f64| (got / want - 1.0).powi(2);
        sum += rel(a.tether.point_m[0], tx) + rel(a.inertia.j_phi_kg_m2, jphi * 1e4);
    }
    sum / (2 * TABLE_8.len()) as f64
}

/// Stage-2 grid: J_ψ factor, yaw-damping factor on Table 6, C_l slope
/// (per deg), C_dφ slope (per deg/s), yaw-rate-to-roll coupling L_ψ̇ (N·m·s/rad).
fn stage2_grid() -> Vec<[f64; 5]> {
    let mut g = Vec::new();
    for kappa in [5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 40.0, 50.0, 60.0] {
        for damping in [1.0, 1.25, 1.5] {
            for cl in [-4e-4, -8e-4] {
                for cd in [-2e-3, -5e-3] {
                    for lpsi in [-4e4, -2e4, 0.0, 2e4, 4e4] {
                        g.push([kappa, damping, cl, cd, lpsi]);
                    }
                }
            }
        }
    }
    g
}

/// A stage-2 grid point as the values of [`STAGE2_KEYS`]. The damping
/// coefficients are rounded to 7 significant figures, as written in the preset.
fn stage2_values(p: &[f64; 5]) -> [Value; 5] {
    let round = |a: f64| format!("{a:.6e}").parse::<f64>().unwrap_or(a);
    [
        Value::Number(p[0]),
        Value::Numbers(TABLE6_YAW_DAMPING.map(|a| round(a * p[1])).to_vec()),
        Value::Numbers(vec![0.0, p[2]]),
        Value::Numbers(vec![0.0, p[3]]),
        Value::Number(p[4]),
    ]
}

/// Runs both stages on the uncalibrated `paper` preset.
///
/// # Errors
/// A key of the procedure the preset does not have; a stage-1 search that
/// finds no finite misfit.
pub fn calibrate() -> Result<Calibration, CalibrationError> {
    let base = load("preset paper", PAPER, &[])?;
    let payload: KeyPath = PAYLOAD_KEY.parse()?;
    let names: Vec<&str> = STAGE1.iter().map(|(k, _, _)| *k).collect();
    let keys = key_paths(&names)?;
    let bounds: Vec<(f64, f64)> = STAGE1.iter().map(|(_, lo, hi)| (*lo, *hi)).collect();
    let f = |x: &[f64]| table8_misfit(&base, &keys, &payload, x);
    let stage1 = minimize(&f, &bounds, STAGE1_SCAN, STAGE1_ITERATIONS)?;
    // The stage-1 values as written to the preset, to 4 decimals.
    let fixed: Vec<f64> = stage1
        .x
        .iter()
        .map(|v| format!("{v:.4}").parse().unwrap_or(*v))
        .collect();
    let mut stage1_config = base.clone();
    stage1_config.set_numbers(ORIGIN, &keys, &fixed)?;
    let stage2_keys = key_paths(&STAGE2_KEYS)?;

    let objective = Objective::paper();
    let band = yaw_band_deg();
    let grid = stage2_grid();
    let scored: Vec<([f64; 5], usize, usize, f64)> = grid
        .par_iter()
        .map(|p| {
            let mut config = stage1_config.clone();
            for (key, value) in stage2_keys.iter().zip(stage2_values(p)) {
                config.set(ORIGIN, key, &value)?;
            }
            let setup = CaseSetup::from_loaded(config, PAPER, &[]);
            let metrics: Vec<Metrics> = PAYLOAD_STATIONS_M
                .iter()
                .map(|x| {
                    setup
                        .run(std::slice::from_ref(&payload), &[*x])
                        .map(|o| o.simulation.metrics)
                        .unwrap_or_default()
                })
                .collect();
            let best = objective.best(&metrics);
            let verdicts = judge_payload_study(&metrics, best, band);
            let met = verdicts.iter().filter(|v| v.reproduced).count();
            let (first, rest) = PAYLOAD_PEAK_TIMES_S;
            let tp: f64 = metrics
                .iter()
                .enumerate()
                .map(|(i, m)| {
                    let want = if i == 0 { first } else { rest };
                    m.t_psi_p_s.map_or(1.0, |t| (t / want - 1.0).powi(2))
                })
                .sum();
            Ok((*p, met, verdicts.len(), tp))
        })
        .collect::<Result<_, ConfigError>>()?;
    let best = scored
        .iter()
        .max_by(|a, b| a.1.cmp(&b.1).then(b.3.total_cmp(&a.3)))
        .copied()
        .unwrap_or(([0.0; 5], 0, 0, f64::NAN));
    let mut overrides: Vec<String> = names
        .iter()
        .zip(&fixed)
        .map(|(k, v)| format!("{k}={v:.4}"))
        .collect();
    overrides.extend(
        STAGE2_KEYS
            .iter()
            .zip(stage2_values(&best.0))
            .map(|(k, v)| format!("{k}={}", shown(&v))),
    );
    Ok(Calibration {
        stage1: fixed,
        stage1_rms_relative: stage1.value.sqrt(),
        stage1_evaluations: stage1.evaluations,
        stage2_grid_points: grid.len(),
        stage2: best.0,
        statements_met: best.1,
        statements: best.2,
        peak_time_misfit: best.3,
        overrides,
    })
}

/// A value as the preset writes it (exponent form for the small slopes).
fn shown(v: &Value) -> String {
    let number = |x: f64| {
        if x == 0.0 {
            "0.0".to_owned()
        } else {
            format!("{x:e}")
        }
    };
    match v {
        Value::Number(x) => format!("{x}"),
        Value::Numbers(xs) => format!(
            "[{}]",
            xs.iter().map(|x| number(*x)).collect::<Vec<_>>().join(", ")
        ),
        other => other.to_string(),
    }
}
