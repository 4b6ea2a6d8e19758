//! Tests of the study engine; helpers shared by the test files.

mod batch;
mod parquet_file;
mod plan;
mod resume;
mod runner;
mod spec;

use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Duration;

use super::{
    CaseFailure, CaseRunner, Combine, Plan, Progress, SweepError, SweepOptions, SweepSummary,
};

/// f(x, y) = x² + y, plus `sqrt_y` (absent when y < 0) and `inv_x` (= 1/x,
/// infinite at x = 0). Fails with an error when x = 3 and y = 20, panics
/// when x = 4 and y = 30. Optionally sleeps a case-dependent time, and sets
/// a cancel flag once it has seen a number of calls.
pub(super) struct Toy<'a> {
    pub jitter: bool,
    pub cancel_after: Option<(usize, &'a AtomicBool)>,
    pub calls: AtomicUsize,
}

impl<'a> Toy<'a> {
    pub fn new() -> Toy<'a> {
        Toy {
            jitter: false,
            cancel_after: None,
            calls: AtomicUsize::new(0),
        }
    }

    pub fn cancelling(k: usize, flag: &'a AtomicBool) -> Toy<'a> {
        Toy {
            cancel_after: Some((k, flag)),
            ..Toy::new()
        }
    }
}

impl CaseRunner for Toy<'_> {
    fn columns(&self) -> Vec<String> {
        vec!["f".into(), "sqrt_y".into(), "inv_x".into()]
    }

    fn run(&self, index: usize, inputs: &[f64]) -> Result<Vec<Option<f64>>, CaseFailure> {
        let calls = self.calls.fetch_add(1, Ordering::SeqCst) + 1;
        if let Some((_, flag)) = self.cancel_after.filter(|&(k, _)| calls >= k) {
            flag.store(true, Ordering::SeqCst);
        }
        if self.jitter {
            // Up to ~0.3 ms, scrambled by index, so completion order varies.
            let us = (index as u64).wrapping_mul(2_654_435_761) % 300;
            std::thread::sleep(Duration::from_micros(us));
        }
        let (x, y) = (inputs[0], inputs[1]);
        if x == 3.0 && y == 20.0 {
            return Err("x is 3 and y is 20".into());
        }
        if x == 4.0 && y == 30.0 {
            panic!("boom at case {index}");
        }
        Ok(vec![
            Some(x * x + y),
            (y >= 0.0).then(|| y.sqrt()),
            Some(1.0 / x),
        ])
    }
}

pub(super) fn plan(args: &[&str]) -> Plan {
    Plan::from_args(args, Combine::Grid).unwrap()
}

/// The 12-case toy grid with one failing and one panicking case.
pub(super) fn small_plan() -> Plan {
    plan(&["x=1,2,3,4", "y=10,20,30"])
}

/// A larger grid: x = 0…(nx-1), y = -1…1 in `ny` steps.
pub(super) fn big_plan(nx: usize, ny: usize) -> Plan {
    plan(&[
        &format!("x=0:{}:1", nx - 1),
        &format!("y=linspace(-1,1,{ny})"),
    ])
}

pub(super) fn opts<'a>(dir: &'a Path, threads: usize) -> SweepOptions<'a> {
    SweepOptions {
        out_dir: dir,
        threads: Some(threads),
        resume: false,
        fingerprint: "cfg-1".to_string(),
        cancel: None,
    }
}

pub(super) fn quiet(_: Progress) {}

pub(super) fn run(
    plan: &Plan,
    runner: &dyn CaseRunner,
    opts: &SweepOptions,
) -> Result<SweepSummary, SweepError> {
    super::run_sweep(plan, runner, opts, &quiet)
}

pub(super) fn read(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("reading {}: {e}", path.display()))
}
