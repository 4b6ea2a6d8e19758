//! The data commands, `fit`, `validate` and `identify`, short of printing
//! and drawing: what the command-line tool and the Python package share.
//!
//! Each function takes its options as the CLI names them, reads the files,
//! calls the library and returns the result with the summary `--json`
//! prints. A refusal is a [`CommandError`] worded as the CLI words it, with
//! the flag (`--order 0: …`, `--free …`, `--map …`), so that both callers
//! say the same thing about the same input.

use std::path::Path;

use aerostab::Model;
use aerostab::coefficients::{Coefficient, VariableUnit};
use aerostab::fitting::{self, Fit, FitOptions, Order};
use aerostab::identification::Settings;
use aerostab::validation::{ChannelStats, MeasuredFlight, Validation, validate as run_validation};
use serde_json::{Value, json};
use thiserror::Error;

use crate::aero_data::{self, AeroData, CaseMap, CsvColumns, FoamCase, FoamSelection};
use crate::case::CaseError;
use crate::coefficient_toml::{AERO_KEYS, polynomial_snippet};
use crate::identify::{FreeKey, Identified, IdentifyError, Setup, identify as run_identify};
use crate::keys::KeyPathError;
use crate::record::{ColumnMap, Record, read};
use crate::source::LoadedConfig;
use crate::sweep::Bounds;

/// Why a data command stopped, worded for the user.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[non_exhaustive]
pub enum CommandError {
    /// Input refused: the CLI's exit code 2, Python's `ConfigError`.
    #[error("{0}")]
    Input(String),
    /// A run that failed on valid input: exit code 1, Python's `RunError`.
    #[error("{0}")]
    Run(String),
}

fn input(message: impl Into<String>) -> CommandError {
    CommandError::Input(message.into())
}

impl From<CaseError> for CommandError {
    /// A refused value or model is input; a failed integration is a run.
    fn from(e: CaseError) -> Self {
        match e {
            CaseError::Config(_) | CaseError::Model(_) => input(e.to_string()),
            _ => CommandError::Run(e.to_string()),
        }
    }
}

// ---------------------------------------------------------------- fit

/// The rule `order auto` follows, as printed and in the summary.
pub const CV_RULE: &str =
    "the smallest order whose CV RMSE is within one standard error of the lowest";

/// The options of `aerostab fit`, by their flags.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitRequest<'a> {
    /// A CSV file with a header row (or `openfoam`).
    pub data: Option<&'a Path>,
    /// The columns of the variable and the coefficient (or moment).
    pub x: Option<&'a str>,
    pub y: Option<&'a str>,
    /// A column of weights (> 0), CSV only.
    pub weights: Option<&'a str>,
    /// A whole number ≥ 1, or `auto` (cross-validation).
    pub order: &'a str,
    pub odd: bool,
    pub through_origin: bool,
    /// `deg`, `rad`, `deg_s` or `rad_s`.
    pub unit: &'a str,
    /// One of [`AERO_KEYS`].
    pub key: &'a str,
    /// The y values are moments, N·m: divided by q V.
    pub moment: bool,
    pub dynamic_pressure_pa: Option<f64>,
    pub volume_m3: Option<f64>,
    /// A folder of OpenFOAM cases (instead of `data`), mapped by a file or a pattern.
    pub openfoam: Option<&'a Path>,
    pub map: Option<&'a Path>,
    pub pattern: Option<&'a str>,
    pub column: Option<&'a str>,
    pub last: Option<usize>,
}

/// A fit and what it was made from.
#[derive(Debug, Clone)]
pub struct Fitted {
    /// The file or folder the data came from, as messages name it.
    pub source: String,
    /// The points fitted (coefficients, after a moment conversion).
    pub data: AeroData,
    /// The OpenFOAM cases, in order of x (none for CSV data).
    pub cases: Vec<FoamCase>,
    pub fit: Fit,
    pub unit: VariableUnit,
    pub x_name: String,
    pub y_name: String,
    /// Which terms were fitted: `odd terms`, `no a0` or `all terms`.
    pub terms: &'static str,
    /// The TOML table to paste into `[aero]`.
    pub snippet: String,
    /// What `aerostab fit --json` prints.
    pub summary: Value,
}

/// The unit of `--unit`.
///
/// # Errors
/// Anything but `deg`, `rad`, `deg_s` and `rad_s`.
pub fn parse_unit(s: &str) -> Result<VariableUnit, CommandError> {
    match s {
        "deg" => Ok(VariableUnit::Deg),
        "rad" => Ok(VariableUnit::Rad),
        "deg_s" => Ok(VariableUnit::DegS),
        "rad_s" => Ok(VariableUnit::RadS),
        _ => Err(input(format!(
            "--unit {s}: expected deg, rad, deg_s or rad_s"
        ))),
    }
}

/// The order of `--order`.
///
/// # Errors
/// Anything but a whole number ≥ 1 and `auto`.
pub fn parse_order(s: &str) -> Result<Order, CommandError> {
    if s == "auto" {
        return Ok(Order::Auto);
    }
    s.parse::<usize>()
        .ok()
        .filter(|&n| n >= 1)
        .map(Order::Fixed)
        .ok_or_else(|| input(format!("--order {s}: expected a whole number ≥ 1 or auto")))
}

/// The data to fit, and the OpenFOAM cases it came from (if any).
fn read_data(r: &FitRequest) -> Result<(String, AeroData, Vec<FoamCase>), CommandError> {
    let refused = |e: aero_data::AeroDataError| input(e.to_string());
    let (source, mut data, cases) = match (r.data, r.openfoam) {
        (Some(_), Some(_)) => {
            return Err(input("give either a CSV file or --openfoam DIR, not both"));
        }
        (None, None) => {
            return Err(input(
                "no data: give a CSV file (with --x and --y) or --openfoam DIR",
            ));
        }
        (Some(path), None) => {
            let (Some(x), Some(y)) = (r.x, r.y) else {
                return Err(input("a CSV file needs --x COLUMN and --y COLUMN"));
            };
            let columns = CsvColumns {
                x,
                y,
                weights: r.weights,
            };
            let data = aero_data::read_csv(path, &columns).map_err(refused)?;
            (path.display().to_string(), data, Vec::new())
        }
        (None, Some(root)) => {
            let map = match (r.map, r.pattern) {
                (Some(file), None) => CaseMap::File(file.to_path_buf()),
                (None, Some(pattern)) => CaseMap::Pattern(pattern.to_owned()),
                _ => {
                    return Err(input(
                        "--openfoam needs one of --map FILE (case,x) or --pattern PAT (e.g. beta_{x})",
                    ));
                }
            };
            let column = r.column.ok_or_else(|| {
                input("--openfoam needs --column NAME (e.g. CmYaw or moment:total_z)")
            })?;
            let last = r.last.ok_or_else(|| {
                input("--openfoam needs --last N: the rows averaged at the end of each case")
            })?;
            if r.weights.is_some() {
                return Err(input("--weights is for CSV data"));
            }
            let selection = FoamSelection { column, last };
            let (data, cases) =
                aero_data::read_openfoam(root, &map, &selection).map_err(refused)?;
            (root.display().to_string(), data, cases)
        }
    };
    match (r.moment, r.dynamic_pressure_pa, r.volume_m3) {
        (true, Some(q), Some(v)) => data.moments_to_coefficients(q, v).map_err(refused)?,
        (true, _, _) => {
            return Err(input(
                "--moment needs --dynamic-pressure-pa Q and --volume-m3 V (C = M / (q V))",
            ));
        }
        (false, None, None) => {}
        (false, _, _) => {
            return Err(input(
                "--dynamic-pressure-pa and --volume-m3 convert moments: add --moment",
            ));
        }
    }
    Ok((source, data, cases))
}

/// `aerostab fit`: the polynomial through the data, its snippet and summary.
///
/// # Errors
/// Input: an option out of its values, missing or conflicting options, data
/// that cannot be read or fitted. Run: a fit the coefficient model refuses.
pub fn fit(r: &FitRequest) -> Result<Fitted, CommandError> {
    let unit = parse_unit(r.unit)?;
    let order = parse_order(r.order)?;
    if !AERO_KEYS.contains(&r.key) {
        return Err(input(format!(
            "--key {}: expected one of {}",
            r.key,
            AERO_KEYS.join(", ")
        )));
    }
    let (source, data, cases) = read_data(r)?;
    let options = FitOptions {
        order,
        odd_only: r.odd,
        through_origin: r.through_origin,
    };
    let f = fitting::fit(&data.x, &data.y, data.weights.as_deref(), &options)
        .map_err(|e| input(format!("{source}: {e}")))?;

    let x_name = r.x.unwrap_or("x").to_owned();
    let y_name = r.y.or(r.column).unwrap_or("C").to_owned();
    let terms = match (r.odd, r.through_origin) {
        (true, _) => "odd terms",
        (false, true) => "no a0",
        (false, false) => "all terms",
    };
    let s = &f.statistics;
    let comment = vec![
        format!(
            "aerostab fit: {y_name} against {x_name} from {source}, {} points",
            s.n
        ),
        format!(
            "order {} ({terms}); MAE {:.4e}, RMSE {:.4e}, R² {:.6}",
            f.order, s.mae, s.rmse, s.r_squared
        ),
    ];
    let snippet = polynomial_snippet(r.key, &f.coefficients, unit, f.fit_range, &comment);
    // A fit the coefficient model would refuse (non-finite terms) is a failed run.
    Coefficient::polynomial(f.coefficients.clone(), unit, f.fit_range)
        .map_err(|e| CommandError::Run(format!("the fitted coefficient is not usable: {e}")))?;

    let cv_json = f.cross_validation.as_ref().map(|cv| {
        json!({
            "folds": cv.folds,
            "rule": CV_RULE,
            "best_order": cv.best_order,
            "chosen_order": cv.chosen_order,
            "rows": cv.rows.iter().map(|r| json!({
                "order": r.order,
                "cv_rmse": r.cv_rmse,
                "cv_rmse_se": r.cv_rmse_se,
                "training_rmse": r.training_rmse,
            })).collect::<Vec<_>>(),
        })
    });
    let summary = json!({
        "source": source,
        "x_column": x_name,
        "y_column": y_name,
        "variable_unit": unit.symbol(),
        "key": r.key,
        "order": f.order,
        "odd_only": r.odd,
        "through_origin": r.through_origin,
        "weighted": data.weights.is_some(),
        "coefficients": f.coefficients,
        "standard_errors": f.standard_errors,
        "fit_range": [f.fit_range.0, f.fit_range.1],
        "statistics": {
            "n": s.n,
            "mae": s.mae,
            "rmse": s.rmse,
            "r_squared": s.r_squared,
            "max_abs_error": s.max_abs_error,
            "max_error_at_x": s.max_error_x,
        },
        "cross_validation": cv_json,
        "cases": cases.iter().map(|c| json!({
            "case": c.case.display().to_string(),
            "x": c.x,
            "y": c.y,
            "file": c.file.display().to_string(),
        })).collect::<Vec<_>>(),
        "toml": snippet,
    });
    Ok(Fitted {
        source,
        data,
        cases,
        fit: f,
        unit,
        x_name,
        y_name,
        terms,
        snippet,
        summary,
    })
}

// ---------------------------------------------------------------- validate

/// Reads the flight record at `path` with the `--map` items `map`.
///
/// # Errors
/// A bad map item, a file that cannot be read, or any refusal of
/// [`crate::record::read`] (with line and column).
pub fn read_record(path: &Path, map: &[String]) -> Result<Record, CommandError> {
    let map = ColumnMap::parse(map).map_err(|e| input(e.to_string()))?;
    let text = std::fs::read_to_string(path)
        .map_err(|e| input(format!("cannot read {}: {e}", path.display())))?;
    read(&path.display().to_string(), &text, &map).map_err(|e| input(e.to_string()))
}

/// `aerostab validate`: `config` driven by the record's wind from its first
/// attitude, compared with the measured attitude (Figure 6).
///
/// # Errors
/// Input: a configuration or model that is refused. Run: the integration fails.
pub fn validate(config: &LoadedConfig, record: &Record) -> Result<Validation, CommandError> {
    let name = config.name();
    let (aerostat, run) = config.inputs().map_err(|e| input(e.to_string()))?;
    let model = Model::new(&aerostat, run.pitch_rad).map_err(|e| input(format!("{name}: {e}")))?;
    run_validation(&model, &run, &record.flight)
        .map_err(|e| CommandError::Run(format!("{name}: {e}")))
}

/// One channel's statistics as in the summaries.
pub fn channel_json(c: &ChannelStats) -> Value {
    serde_json::to_value(c).unwrap_or_default()
}

/// What `aerostab validate --json` prints (and writes as validation.json).
pub fn validation_summary(
    source: &str,
    record_name: &str,
    record: &Record,
    v: &Validation,
) -> Value {
    json!({
        "source": source,
        "record": record_name,
        "record_summary": record.summary,
        "yaw": channel_json(&v.yaw),
        "roll": channel_json(&v.roll),
    })
}

/// The columns of comparison.csv, in order.
pub const COMPARISON_COLUMNS: [&str; 7] = [
    "time_s",
    "measured_yaw_deg",
    "simulated_yaw_deg",
    "yaw_deviation_deg",
    "measured_roll_deg",
    "simulated_roll_deg",
    "roll_deviation_deg",
];

/// The measured and simulated attitude at the record's samples, by
/// [`COMPARISON_COLUMNS`]: times in the record's clock, angles in degrees,
/// deviations simulated − measured (NaN where a sample is missing).
pub fn comparison_columns(flight: &MeasuredFlight, v: &Validation) -> [Vec<f64>; 7] {
    let t: Vec<f64> = flight.times_s.iter().map(|t| t + flight.t0_s).collect();
    let deg = |v: &[f64]| v.iter().map(|x| x.to_degrees()).collect::<Vec<_>>();
    let (my, mr) = (deg(&flight.yaw_rad), deg(&flight.roll_rad));
    let minus = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(a, b)| a - b).collect::<Vec<_>>();
    let yaw_deviation = minus(&v.yaw_deg, &my);
    let roll_deviation = minus(&v.roll_deg, &mr);
    [
        t,
        my,
        v.yaw_deg.clone(),
        yaw_deviation,
        mr,
        v.roll_deg.clone(),
        roll_deviation,
    ]
}

// ---------------------------------------------------------------- identify

/// The free keys of `--free` (comma-separated items, trimmed) with their
/// `--bounds` (`KEY=MIN:MAX`; unbounded when not given).
///
/// # Errors
/// A malformed bound, a bound on a key that is not free, a malformed key.
pub fn free_keys(free: &[String], bounds: &[String]) -> Result<Vec<FreeKey>, CommandError> {
    let bounds: Vec<Bounds> = bounds
        .iter()
        .map(|b| Bounds::parse("--bounds", b).map_err(|e| input(e.to_string())))
        .collect::<Result<_, _>>()?;
    let keys: Vec<String> = free
        .iter()
        .flat_map(|k| k.split(','))
        .map(|k| k.trim().to_owned())
        .filter(|k| !k.is_empty())
        .collect();
    for Bounds { key, .. } in &bounds {
        if !keys.contains(key) {
            return Err(input(format!(
                "--bounds {key}: not a --free key (the free keys are {})",
                keys.join(", ")
            )));
        }
    }
    keys.iter()
        .map(|k| {
            let (lo, hi) = bounds
                .iter()
                .find(|b| &b.key == k)
                .map_or((f64::NEG_INFINITY, f64::INFINITY), |b| (b.lo, b.hi));
            Ok(FreeKey {
                key: k
                    .parse()
                    .map_err(|e: KeyPathError| input(format!("--free {k}: {e}")))?,
                lo,
                hi,
            })
        })
        .collect()
}

/// An identification with the names of its parameters and its warnings.
#[derive(Debug, Clone)]
pub struct Identification {
    pub identified: Identified,
    /// The free keys, then `initial_yaw_offset_deg` and
    /// `initial_roll_offset_deg` (estimated with them: the first sample is noisy).
    pub names: Vec<String>,
    /// Parameters that cannot be told apart, estimates on their bounds, no
    /// convergence: each a sentence.
    pub warnings: Vec<String>,
}

/// `aerostab identify`: `free` estimated from `flight` by bounded
/// Levenberg–Marquardt, with the default settings.
///
/// # Errors
/// Input: a key given twice, unknown or without a start, a start outside
/// its bounds, a key the record does not depend on, a configuration that is
/// refused. Run: an integration that fails.
pub fn identify(
    setup: &Setup,
    free: &[FreeKey],
    flight: &MeasuredFlight,
) -> Result<Identification, CommandError> {
    let identified =
        run_identify(setup, free, flight, &Settings::default()).map_err(|e| match e {
            IdentifyError::Case(c) => CommandError::from(c),
            other => input(other.to_string()),
        })?;
    let e = &identified.estimate;
    let names: Vec<String> = identified
        .keys
        .iter()
        .map(ToString::to_string)
        .chain([
            "initial_yaw_offset_deg".to_owned(),
            "initial_roll_offset_deg".to_owned(),
        ])
        .collect();
    let warnings: Vec<String> = e
        .not_identifiable
        .iter()
        .map(|&(i, j, r)| {
            format!(
                "`{}` and `{}` are not separately identifiable from this record (correlation {r:.4}); \
                 their standard errors and intervals do not mean much — free one of them only",
                names[i], names[j]
            )
        })
        .chain(
            e.at_bound
                .iter()
                .enumerate()
                .filter(|(i, b)| **b && *i < identified.keys.len())
                .map(|(i, _)| format!("`{}` ended on its bound", names[i])),
        )
        .chain((!e.converged).then(|| {
            format!("Levenberg–Marquardt stopped without converging: {}", e.termination)
        }))
        .collect();
    Ok(Identification {
        identified,
        names,
        warnings,
    })
}

impl Identification {
    /// What `aerostab identify --json` prints (and writes as identification.json).
    pub fn summary(&self, source: &str, record_name: &str, record: &Record) -> Value {
        let (id, names) = (&self.identified, &self.names);
        let e = &id.estimate;
        let estimates: Vec<Value> = names
            .iter()
            .enumerate()
            .map(|(i, k)| {
                json!({
                    "key": k,
                    "start": id.start[i],
                    "estimate": e.values[i],
                    "standard_error": e.standard_errors[i],
                    "interval_95": [e.intervals_95[i].0, e.intervals_95[i].1],
                    "at_bound": e.at_bound[i],
                })
            })
            .collect();
        let fit = |v: &Validation, ssr: f64| json!({"yaw": channel_json(&v.yaw), "roll": channel_json(&v.roll), "ssr_deg2": ssr});
        json!({
            "source": source,
            "record": record_name,
            "record_summary": record.summary,
            "estimates": estimates,
            "correlation": e.correlation,
            "not_identifiable": e.not_identifiable.iter().map(|&(i, j, r)| json!({"a": names[i], "b": names[j], "correlation": r})).collect::<Vec<_>>(),
            "residual_sigma_deg": e.residual_variance.sqrt(),
            "residuals": e.residuals,
            "evaluations": e.evaluations,
            "termination": e.termination,
            "converged": e.converged,
            "before": fit(&id.before, e.ssr_start),
            "after": fit(&id.after, e.ssr_end),
            "warnings": self.warnings,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn strings(items: &[&str]) -> Vec<String> {
        items.iter().map(|s| (*s).to_owned()).collect()
    }

    #[test]
    fn free_keys_split_on_commas_and_take_their_bounds() {
        let free = free_keys(
            &strings(&["inertia.j_psi_scale, added_mass.k55", ""]),
            &strings(&["added_mass.k55=0.1:2"]),
        )
        .unwrap();
        let keys: Vec<&str> = free.iter().map(|f| f.key.as_str()).collect();
        assert_eq!(keys, ["inertia.j_psi_scale", "added_mass.k55"]);
        assert_eq!((free[0].lo, free[0].hi), (f64::NEG_INFINITY, f64::INFINITY));
        assert_eq!((free[1].lo, free[1].hi), (0.1, 2.0));
        let err = free_keys(
            &strings(&["added_mass.k55"]),
            &strings(&["payload.mass_kg=1:2"]),
        );
        assert_eq!(
            err.unwrap_err(),
            input("--bounds payload.mass_kg: not a --free key (the free keys are added_mass.k55)")
        );
    }

    #[test]
    fn order_and_unit_name_their_flag() {
        assert_eq!(parse_order("auto"), Ok(Order::Auto));
        assert_eq!(parse_order("5"), Ok(Order::Fixed(5)));
        for bad in ["0", "-1", "2.5", "cubic"] {
            assert_eq!(
                parse_order(bad),
                Err(input(format!(
                    "--order {bad}: expected a whole number ≥ 1 or auto"
                )))
            );
        }
        assert_eq!(parse_unit("rad_s"), Ok(VariableUnit::RadS));
        assert!(
            parse_unit("grad")
                .unwrap_err()
                .to_string()
                .starts_with("--unit grad:")
        );
    }
}
