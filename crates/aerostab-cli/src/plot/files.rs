//! Figures written to files: each SVG with its PNG beside it, and the
//! figures of a one-parameter study.

use std::path::Path;

use aerostab::metrics::{METRICS, Metrics};
use aerostab_io::case::{CaseError, CaseOutcome};
use aerostab_io::output::write_atomic;

use super::{MetricSeries, ResponseCurve, metrics_svg, responses_svg, svg_to_png};
use crate::Failure;

/// Writes an SVG and its PNG next to it.
pub fn write_figure(dir: &Path, stem: &str, svg: &str) -> Result<(), Failure> {
    let io = |e: std::io::Error| Failure::run(format!("cannot write {stem}: {e}"));
    write_atomic(&dir.join(format!("{stem}.svg")), svg.as_bytes()).map_err(io)?;
    let png = svg_to_png(svg).map_err(|e| Failure::run(e.to_string()))?;
    write_atomic(&dir.join(format!("{stem}.png")), &png).map_err(io)
}

/// The figures of a 1-D study: responses overlaid and every metric against the parameter.
pub fn study_figures(
    dir: &Path,
    title: &str,
    parameter_label: &str,
    values: &[f64],
    outcomes: &[Result<CaseOutcome, CaseError>],
    yaw_band_deg: Option<f64>,
) -> Result<(), Failure> {
    let labels: Vec<String> = values
        .iter()
        .map(|v| format!("{parameter_label} = {v}"))
        .collect();
    let series: Vec<(Vec<f64>, Vec<f64>, Vec<f64>)> = outcomes
        .iter()
        .map(|o| match o {
            Ok(o) => (
                o.simulation.samples.iter().map(|s| s.t_s).collect(),
                o.simulation.samples.iter().map(|s| s.beta_deg).collect(),
                o.simulation.samples.iter().map(|s| s.roll_deg).collect(),
            ),
            Err(_) => (Vec::new(), Vec::new(), Vec::new()),
        })
        .collect();
    let curves: Vec<ResponseCurve> = series
        .iter()
        .zip(&labels)
        .filter(|(s, _)| !s.0.is_empty())
        .map(|(s, label)| ResponseCurve {
            label,
            t_s: &s.0,
            yaw_deg: &s.1,
            roll_deg: &s.2,
        })
        .collect();
    let svg =
        responses_svg(title, &curves, yaw_band_deg).map_err(|e| Failure::run(e.to_string()))?;
    write_figure(dir, "responses", &svg)?;
    let columns: Vec<Vec<Option<f64>>> = (0..Metrics::COUNT)
        .map(|k| {
            outcomes
                .iter()
                .map(|o| {
                    o.as_ref()
                        .ok()
                        .and_then(|o| o.simulation.metrics.values()[k])
                })
                .collect()
        })
        .collect();
    let panels: Vec<MetricSeries> = METRICS
        .iter()
        .zip(&columns)
        .map(|(m, values)| MetricSeries {
            label: m.label,
            values,
        })
        .collect();
    let svg = metrics_svg(title, parameter_label, values, &panels)
        .map_err(|e| Failure::run(e.to_string()))?;
    write_figure(dir, "metrics", &svg)
}
