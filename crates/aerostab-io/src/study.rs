//! A study as data: the configuration, the `--vary` axes and, for a Monte
//! Carlo study, its options, in one serialisable [`StudySpec`]. `aerostab
//! sweep` and `aerostab montecarlo`, the Python package and its Dask batches
//! all run a study through it, so a study has one fingerprint, one set of
//! checks and one file layout whichever of them runs it.
//!
//! Errors are [`CommandError`]s, input or run, as the data commands'.
//! [`StudySpec::prepare`] checks the spec and builds a [`Study`]: the plan,
//! the case runner and the fingerprint. A study runs in one process
//! ([`Study::run`], the sweep engine in an output folder) or in batches
//! ([`Study::run_range`] of a range of cases, anywhere, whose rows
//! [`write_study`] then writes into the same files, byte for byte).

use std::ops::Range;
use std::path::Path;
use std::sync::atomic::AtomicBool;

use aerostab::excursions::Limits;
use aerostab::statistics::{Bootstrap, Design, Distribution};
use serde::{Deserialize, Serialize};

use crate::case::{CaseSetup, columns, fingerprint_of, key_paths};
use crate::data_commands::CommandError;
use crate::distribution::parse_distribution;
use crate::keys::KeyPath;
use crate::montecarlo::{
    McReport, McRunner, MonteCarlo, RunStatistics, Uncertain, parse_sampling, sampling_name,
    summarise,
};
use crate::sweep::{
    CaseFailure, CaseRunner, Combine, CsvTable, Plan, Progress, Row, SweepError, SweepOptions,
    SweepSummary, run_range, run_sweep,
};

/// A study: the configuration every case starts from, what varies, and the
/// Monte Carlo options when it is one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudySpec {
    /// The configuration's name in messages (a file name, `preset paper`).
    pub name: String,
    /// The configuration's TOML text.
    pub text: String,
    /// `KEY=VALUE` overrides applied to it (`--set`).
    #[serde(default)]
    pub sets: Vec<String>,
    /// `KEY=SPEC` axes (`--vary`).
    #[serde(default)]
    pub vary: Vec<String>,
    /// Zip the axes instead of taking their grid.
    #[serde(default)]
    pub zip: bool,
    /// Present for a Monte Carlo study.
    #[serde(default)]
    pub montecarlo: Option<McOptions>,
}

/// The options of a Monte Carlo study (the CLI's `montecarlo` flags).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct McOptions {
    /// Runs per design point.
    pub runs: usize,
    /// `KEY=SPEC` uncertain parameters (`--dist`).
    #[serde(default)]
    pub dists: Vec<String>,
    pub seed: u64,
    /// `random` or `lhs`.
    pub sampling: String,
    /// The statistics window starts here, s.
    pub after_s: f64,
    pub beta_limit_deg: Option<f64>,
    pub roll_limit_deg: Option<f64>,
    /// Bootstrap resamples of the intervals.
    pub bootstrap: usize,
    /// Confidence level of the intervals.
    pub level: f64,
}

impl Default for McOptions {
    /// The CLI's defaults: 1 run, seed 1, plain random sampling, the whole
    /// run, no limits, 1000 resamples at 95 %.
    fn default() -> Self {
        Self {
            runs: 1,
            dists: Vec::new(),
            seed: 1,
            sampling: "random".to_owned(),
            after_s: 0.0,
            beta_limit_deg: None,
            roll_limit_deg: None,
            bootstrap: 1000,
            level: 0.95,
        }
    }
}

/// `KEY=SPEC` of a `--dist`: the key and its distribution.
///
/// # Errors
/// No `=`, or a specification that is not a distribution.
pub fn uncertain(arg: &str) -> Result<Uncertain, CommandError> {
    let (key, spec) = arg.split_once('=').ok_or_else(|| {
        CommandError::Input(format!(
            "--dist `{arg}`: expected KEY=SPEC, e.g. payload.mass_kg=normal(528,20)"
        ))
    })?;
    let distribution: Distribution = parse_distribution(spec.trim())
        .map_err(|e| CommandError::Input(format!("--dist {}: {e}", key.trim())))?;
    Ok(Uncertain {
        key: key.trim().to_owned(),
        distribution,
        spec: spec.trim().to_owned(),
    })
}

/// The plan of `KEY=SPEC` axes, zipped or as a grid; None without any.
///
/// # Errors
/// An axis that does not parse, or axes that make no study.
pub fn design(vary: &[String], zip: bool) -> Result<Option<Plan>, CommandError> {
    if vary.is_empty() {
        return Ok(None);
    }
    let combine = if zip { Combine::Zip } else { Combine::Grid };
    Plan::from_args(vary, combine)
        .map(Some)
        .map_err(|e| CommandError::Input(e.to_string()))
}

/// The Monte Carlo options checked against the configuration of `setup`.
#[derive(Debug, Clone)]
pub struct CheckedMc {
    pub sampling: Design,
    pub uncertain: Vec<Uncertain>,
    /// The configuration has turbulence: each run gets its own realisation.
    pub turbulence: bool,
    /// (output column, limit in degrees) for each limit given.
    pub limits: Vec<(String, f64)>,
    pub statistics: RunStatistics,
    pub bootstrap: Bootstrap,
}

impl McOptions {
    /// Checks the options against the configuration of `setup`.
    ///
    /// # Errors
    /// A level outside (0, 1), no resamples, an unknown sampling, a bad
    /// `--dist`, a window that starts after the run, a limit ≤ 0.
    pub fn check(&self, setup: &CaseSetup) -> Result<CheckedMc, CommandError> {
        let input = |s: String| CommandError::Input(s);
        if !(self.level > 0.0 && self.level < 1.0) {
            return Err(input(format!(
                "--level {}: a confidence level lies strictly between 0 and 1 (0.95 for 95 %)",
                self.level
            )));
        }
        if self.bootstrap == 0 {
            return Err(input(
                "--bootstrap 0: the intervals need at least 1 resample (1000 is usual)".to_owned(),
            ));
        }
        let sampling =
            parse_sampling(&self.sampling).map_err(|e| input(format!("--sampling: {e}")))?;
        let uncertain: Vec<Uncertain> = self
            .dists
            .iter()
            .map(|d| uncertain(d))
            .collect::<Result<_, _>>()?;
        let loaded = setup.loaded();
        let run = loaded.run().map_err(|e| input(e.to_string()))?;
        if !(self.after_s.is_finite() && self.after_s >= 0.0 && self.after_s < run.duration_s) {
            return Err(input(format!(
                "--after {}: the statistics window must start at a time in [0, {}) s, \
                 before the run ends (run.duration_s)",
                self.after_s, run.duration_s
            )));
        }
        let mut limits: Vec<(String, f64)> = Vec::new();
        for (flag, value, column) in [
            ("--roll-limit", self.roll_limit_deg, "max_abs_roll_deg"),
            ("--beta-limit", self.beta_limit_deg, "max_abs_beta_deg"),
        ] {
            if let Some(v) = value {
                if !(v.is_finite() && v > 0.0) {
                    return Err(input(format!(
                        "{flag} {v}: a limit is an angle > 0 degrees"
                    )));
                }
                limits.push((column.to_owned(), v));
            }
        }
        let turbulence = loaded
            .turbulence_spec()
            .map_err(|e| input(e.to_string()))?
            .is_some();
        Ok(CheckedMc {
            sampling,
            uncertain,
            turbulence,
            limits,
            statistics: RunStatistics {
                after_s: self.after_s,
                limits: Limits {
                    beta_rad: self.beta_limit_deg.map(f64::to_radians),
                    roll_rad: self.roll_limit_deg.map(f64::to_radians),
                },
            },
            bootstrap: Bootstrap {
                resamples: self.bootstrap,
                level: self.level,
                seed: self.seed,
            },
        })
    }

    /// The options that make the study besides the configuration, as they
    /// enter its fingerprint.
    fn fingerprint_text(&self, sampling: Design) -> String {
        format!(
            "montecarlo runs={} seed={} sampling={} after={} beta_limit={:?} roll_limit={:?} \
             dists={:?}",
            self.runs,
            self.seed,
            sampling_name(sampling),
            self.after_s,
            self.beta_limit_deg,
            self.roll_limit_deg,
            self.dists
        )
    }
}

/// Runs a sweep's cases: every metric and derived quantity of each.
#[derive(Debug)]
pub struct SweepRunner {
    pub setup: CaseSetup,
    pub keys: Vec<KeyPath>,
}

impl CaseRunner for SweepRunner {
    fn columns(&self) -> Vec<String> {
        columns()
    }

    fn run(&self, _index: usize, inputs: &[f64]) -> Result<Vec<Option<f64>>, CaseFailure> {
        Ok(self.setup.run_metrics(&self.keys, inputs)?.row())
    }
}

/// The case runner of a study.
#[derive(Debug)]
pub enum StudyRunner {
    Sweep(SweepRunner),
    MonteCarlo(McRunner),
}

impl CaseRunner for StudyRunner {
    fn columns(&self) -> Vec<String> {
        match self {
            StudyRunner::Sweep(r) => r.columns(),
            StudyRunner::MonteCarlo(r) => r.columns(),
        }
    }

    fn run(&self, index: usize, inputs: &[f64]) -> Result<Vec<Option<f64>>, CaseFailure> {
        match self {
            StudyRunner::Sweep(r) => r.run(index, inputs),
            StudyRunner::MonteCarlo(r) => r.run(index, inputs),
        }
    }
}

/// A Monte Carlo study's plan and how its rows are summarised.
#[derive(Debug)]
pub struct McPlan {
    pub study: MonteCarlo,
    pub limits: Vec<(String, f64)>,
    pub bootstrap: Bootstrap,
}

/// A checked study, ready to run.
#[derive(Debug)]
pub struct Study {
    pub plan: Plan,
    pub runner: StudyRunner,
    /// Compared on resume: the configuration and the options.
    pub fingerprint: String,
    pub montecarlo: Option<McPlan>,
}

impl StudySpec {
    /// A sweep of `text` over the `vary` axes.
    pub fn sweep(name: &str, text: &str, vary: Vec<String>, zip: bool) -> StudySpec {
        StudySpec {
            name: name.to_owned(),
            text: text.to_owned(),
            sets: Vec::new(),
            vary,
            zip,
            montecarlo: None,
        }
    }

    /// Checks the spec and builds its plan and runner.
    ///
    /// # Errors
    /// [`CommandError::Input`] for anything the spec gets wrong, with the
    /// message the CLI prints for the same flags.
    pub fn prepare(&self) -> Result<Study, CommandError> {
        let input = |e: &dyn std::fmt::Display| CommandError::Input(e.to_string());
        let setup = CaseSetup::new(&self.name, &self.text, &self.sets).map_err(|e| input(&e))?;
        // Fail early, with the located message, on a configuration no case could run.
        setup.loaded().inputs().map_err(|e| input(&e))?;
        let design = design(&self.vary, self.zip)?;
        let Some(options) = &self.montecarlo else {
            let plan = design.ok_or_else(|| {
                CommandError::Input("a sweep needs at least one --vary KEY=SPEC axis".to_owned())
            })?;
            let keys =
                key_paths(&plan.keys()).map_err(|e| CommandError::Input(format!("--vary: {e}")))?;
            if !plan.is_empty() {
                setup
                    .check_keys(&keys, &plan.values(0))
                    .map_err(|e| input(&e))?;
            }
            return Ok(Study {
                plan,
                fingerprint: setup.fingerprint(),
                runner: StudyRunner::Sweep(SweepRunner { setup, keys }),
                montecarlo: None,
            });
        };
        let c = options.check(&setup)?;
        let study = MonteCarlo {
            design,
            runs: options.runs,
            seed: options.seed,
            uncertain: c.uncertain,
            sampling: c.sampling,
            turbulence: c.turbulence,
        };
        let plan = study.plan().map_err(|e| input(&e))?;
        let keys = key_paths(&plan.keys()).map_err(|e| input(&e))?;
        setup
            .check_keys(&keys, &plan.values(0))
            .map_err(|e| input(&e))?;
        let fingerprint = format!(
            "{}-{}",
            setup.fingerprint(),
            fingerprint_of(&options.fingerprint_text(c.sampling))
        );
        Ok(Study {
            plan,
            fingerprint,
            runner: StudyRunner::MonteCarlo(McRunner {
                setup: setup.with_origin("--dist/--vary"),
                keys,
                runs: options.runs,
                statistics: c.statistics,
            }),
            montecarlo: Some(McPlan {
                study,
                limits: c.limits,
                bootstrap: c.bootstrap,
            }),
        })
    }
}

fn run_error(e: SweepError) -> CommandError {
    CommandError::Run(e.to_string())
}

impl Study {
    /// The output columns after the inputs.
    pub fn columns(&self) -> Vec<String> {
        self.runner.columns()
    }

    /// Runs the study in `out_dir` with the sweep engine (see
    /// [`run_sweep`]); `cancel` stops it between cases, leaving a partial
    /// study that `resume` continues.
    ///
    /// # Errors
    /// The folder holds another study, or a file cannot be written.
    pub fn run(
        &self,
        out_dir: &Path,
        threads: Option<usize>,
        resume: bool,
        cancel: Option<&AtomicBool>,
        progress: &(dyn Fn(Progress) + Sync),
    ) -> Result<SweepSummary, CommandError> {
        std::fs::create_dir_all(out_dir)
            .map_err(|e| CommandError::Run(format!("cannot create {}: {e}", out_dir.display())))?;
        let options = SweepOptions {
            out_dir,
            threads,
            resume,
            fingerprint: self.fingerprint.clone(),
            cancel,
        };
        run_sweep(&self.plan, &self.runner, &options, progress).map_err(run_error)
    }

    /// Runs the cases `range` of the study (a batch), in case order; None
    /// when `cancel` stopped it.
    ///
    /// # Errors
    /// The range is not within the study, or the threads cannot start.
    pub fn run_range(
        &self,
        range: Range<usize>,
        threads: Option<usize>,
        cancel: Option<&AtomicBool>,
    ) -> Result<Option<Vec<Row>>, CommandError> {
        run_range(&self.plan, &self.runner, range, threads, cancel).map_err(run_error)
    }

    /// A Monte Carlo study's summary of its rows (`table`, every case);
    /// None for a sweep.
    ///
    /// # Errors
    /// The table is not this study's.
    pub fn summarise(&self, table: &CsvTable) -> Result<Option<McReport>, CommandError> {
        let Some(mc) = &self.montecarlo else {
            return Ok(None);
        };
        summarise(
            table,
            mc.study.runs,
            &mc.study.design_keys(),
            &mc.limits,
            &mc.bootstrap,
        )
        .map(Some)
        .map_err(run_error)
    }
}

pub use crate::sweep::{StudyWriter, read_rows_parquet, rows_parquet, write_study};
