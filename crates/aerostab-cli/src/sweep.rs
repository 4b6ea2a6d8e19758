//! `aerostab sweep` and `aerostab optimize`: studies over configuration keys.

use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::Mutex;

use aerostab::optimum::OptimumError;
use aerostab_io::case::{CaseError, CaseOutcome, CaseSetup, columns};
use aerostab_io::objective::Objective;
use aerostab_io::optimize::{OptimizeError, optimize as optimize_keys};
use aerostab_io::study::{StudyRunner, StudySpec};
use aerostab_io::sweep::{Bounds, CaseFailure, CaseRunner, Progress, SweepOptions, run_sweep};
use aerostab_io::{ConfigError, KeyPath};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde_json::json;

use crate::plot::{objective_svg, study_figures, write_figure};
use crate::{ConfigArgs, Failure, OptimizeArgs, SweepArgs, read_source};

/// Runs cases of one configuration for the study engine; keeps each case's
/// outcome when asked, for the figures of a small study (so no case runs twice).
pub struct Runner {
    pub setup: CaseSetup,
    pub keys: Vec<KeyPath>,
    kept: Option<Mutex<BTreeMap<usize, Result<CaseOutcome, CaseError>>>>,
}

impl Runner {
    pub fn new(setup: CaseSetup, keys: Vec<KeyPath>, keep: bool) -> Self {
        Self {
            setup,
            keys,
            kept: keep.then(|| Mutex::new(BTreeMap::new())),
        }
    }

    /// The kept outcomes in case order (empty unless kept).
    pub fn into_outcomes(self) -> Vec<Result<CaseOutcome, CaseError>> {
        self.kept
            .map(|m| m.into_inner().unwrap_or_else(|p| p.into_inner()))
            .map(|m| m.into_values().collect())
            .unwrap_or_default()
    }
}

impl CaseRunner for Runner {
    fn columns(&self) -> Vec<String> {
        columns()
    }

    fn run(&self, index: usize, inputs: &[f64]) -> Result<Vec<Option<f64>>, CaseFailure> {
        let Some(kept) = &self.kept else {
            return Ok(self.setup.run_metrics(&self.keys, inputs)?.row());
        };
        let outcome = self.setup.run(&self.keys, inputs);
        let row = outcome.as_ref().map(CaseOutcome::row).map_err(Clone::clone);
        kept.lock()
            .unwrap_or_else(|p| p.into_inner())
            .insert(index, outcome);
        Ok(row?)
    }
}

impl From<CaseError> for Failure {
    fn from(e: CaseError) -> Self {
        match e {
            CaseError::Config(_) | CaseError::Model(_) => Failure::input(e.to_string()),
            _ => Failure::run(e.to_string()),
        }
    }
}

impl From<ConfigError> for Failure {
    fn from(e: ConfigError) -> Self {
        Failure::input(e.to_string())
    }
}

/// The most cases of a one-parameter sweep drawn as figures.
const FIGURE_CASES: usize = 24;

/// The configuration named by `args`, parsed once and checked.
pub fn setup(args: &ConfigArgs) -> Result<CaseSetup, Failure> {
    let (name, text) = read_source(args)?;
    let setup = CaseSetup::new(&name, &text, &args.sets)?;
    // Fail early, with the located message, on a configuration no case could run.
    setup.loaded().inputs()?;
    Ok(setup)
}

pub fn progress_bar(total: u64) -> ProgressBar {
    let bar = ProgressBar::new(total);
    if std::io::stderr().is_terminal() {
        bar.set_style(
            ProgressStyle::with_template("{bar:40} {pos}/{len} cases  {per_sec}  ETA {eta}")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
    } else {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    bar
}

pub fn sweep(args: &SweepArgs) -> Result<(), Failure> {
    let (name, text) = read_source(&args.config)?;
    let study = StudySpec {
        name,
        text,
        sets: args.config.sets.clone(),
        vary: args.vary.clone(),
        zip: args.zip,
        montecarlo: None,
    }
    .prepare()?;
    let StudyRunner::Sweep(cases) = &study.runner else {
        return Err(Failure::run("a sweep prepared as another study"));
    };
    let (plan, keys, names) = (&study.plan, &cases.keys, study.plan.keys());
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out/sweep"));
    std::fs::create_dir_all(&out)
        .map_err(|e| Failure::run(format!("cannot create {}: {e}", out.display())))?;
    // Figures for a one-parameter study of a readable size.
    let figures = keys.len() == 1 && plan.len() <= FIGURE_CASES;
    let runner = Runner::new(cases.setup.clone(), keys.clone(), figures);
    let bar = progress_bar(plan.len() as u64);
    let options = SweepOptions {
        out_dir: &out,
        threads: args.threads,
        resume: args.resume,
        fingerprint: study.fingerprint.clone(),
        cancel: None,
    };
    let summary = run_sweep(plan, &runner, &options, &|p: Progress| {
        bar.set_position((p.done + p.skipped) as u64)
    })
    .map_err(|e| Failure::run(e.to_string()))?;
    bar.finish_and_clear();
    let outcomes = runner.into_outcomes();
    // A resumed study ran only some cases: the figures need them all.
    if figures && !summary.interrupted && outcomes.len() == plan.len() {
        let values: Vec<f64> = (0..plan.len()).map(|i| plan.values(i)[0]).collect();
        study_figures(
            &out,
            &format!("sweep of {}", names[0]),
            &names[0],
            &values,
            &outcomes,
            None,
        )?;
    }
    let report = summary.to_json();
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report).unwrap_or_default()
        );
    } else {
        println!(
            "{} cases: {} run, {} already done, {} failed\nwrote {} and {}",
            summary.total,
            summary.ran,
            summary.skipped,
            summary.failed,
            summary.csv_path.display(),
            summary.parquet_path.display()
        );
    }
    Ok(())
}

pub fn optimize(args: &OptimizeArgs) -> Result<(), Failure> {
    let setup = setup(&args.config)?;
    let bounds: Vec<Bounds> = args
        .vary
        .iter()
        .map(|v| Bounds::parse("--vary", v).map_err(|e| Failure::input(e.to_string())))
        .collect::<Result<_, _>>()?;
    let objective = match &args.objective {
        Some(e) => Objective::parse(e).map_err(|e| Failure::input(e.to_string()))?,
        None => Objective::paper(),
    };
    let result = optimize_keys(&setup, &bounds, &objective, args.scan).map_err(|e| match e {
        OptimizeError::Config(c) => Failure::from(c),
        OptimizeError::Search(OptimumError::NowhereFinite { .. }) => Failure::run(e.to_string()),
        other => Failure::input(other.to_string()),
    })?;
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir)
            .map_err(|e| Failure::run(format!("cannot create {}: {e}", dir.display())))?;
        for (k, slice) in result.slices.iter().enumerate() {
            let finite: Vec<(f64, f64)> =
                slice.iter().copied().filter(|p| p.1.is_finite()).collect();
            let svg = objective_svg(
                &format!("objective {} along {}", objective.source(), result.keys[k]),
                &result.keys[k],
                &finite,
                Some((result.x[k], result.value)),
            )
            .map_err(|e| Failure::run(e.to_string()))?;
            write_figure(dir, &format!("objective_{k}"), &svg)?;
        }
    }
    let metrics = result.outcome.as_ref().map(|o| o.simulation.metrics);
    let report = json!({
        "objective": objective.source(),
        "optimum": result.keys.iter().zip(&result.x).map(|(k, x)| json!({"key": k, "value": x})).collect::<Vec<_>>(),
        "objective_value": result.value,
        "evaluations": result.evaluations,
        "metrics": metrics,
    });
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report).unwrap_or_default()
        );
    } else {
        println!("objective: {}", objective.source());
        for (k, x) in result.keys.iter().zip(&result.x) {
            println!("  optimum {k} = {x:.6}");
        }
        println!(
            "  objective value {:.6} after {} evaluations",
            result.value, result.evaluations
        );
        if let Some(dir) = &args.out {
            println!("wrote {}/objective_*.svg, .png", dir.display());
        }
    }
    Ok(())
}
