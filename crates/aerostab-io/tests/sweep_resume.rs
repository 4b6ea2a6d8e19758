//! A study of the real model killed part-way and resumed ends with the same
//! files as an uninterrupted one.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use aerostab_io::KeyPath;
use aerostab_io::case::{CaseSetup, columns, key_paths};
use aerostab_io::preset;
use aerostab_io::sweep::{Axis, CaseFailure, CaseRunner, Combine, Plan, SweepOptions, run_sweep};

struct Runner<'a> {
    setup: CaseSetup,
    keys: Vec<KeyPath>,
    /// Raised after `stop_after` cases, as a kill would stop the process.
    cancel: Option<(&'a AtomicBool, usize)>,
    calls: AtomicUsize,
}

impl CaseRunner for Runner<'_> {
    fn columns(&self) -> Vec<String> {
        columns()
    }
    fn run(&self, _index: usize, inputs: &[f64]) -> Result<Vec<Option<f64>>, CaseFailure> {
        let n = self.calls.fetch_add(1, Ordering::SeqCst) + 1;
        if let Some((flag, k)) = self.cancel
            && n >= k
        {
            flag.store(true, Ordering::SeqCst);
        }
        Ok(self.setup.run(&self.keys, inputs)?.row())
    }
}

fn plan() -> Plan {
    // 300 cases: more than one of the engine's 256-case chunks.
    let masses: Vec<f64> = (0..75).map(|i| 400.0 + 4.0 * i as f64).collect();
    Plan::new(
        vec![
            Axis::new("payload.mass_kg", masses).unwrap(),
            Axis::new("run.beta0_deg", vec![15.0, 25.0, 35.0, 45.0]).unwrap(),
        ],
        Combine::Grid,
    )
    .unwrap()
}

#[test]
fn killed_and_resumed_study_is_byte_identical() {
    let setup = CaseSetup::new(
        "preset paper",
        preset::PAPER,
        &["run.duration_s=3".into(), "run.output_interval_s=1".into()],
    )
    .unwrap();
    let keys = key_paths(&["payload.mass_kg", "run.beta0_deg"]).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let (whole, parts) = (dir.path().join("whole"), dir.path().join("parts"));
    let runner = |cancel| Runner {
        setup: setup.clone(),
        keys: keys.clone(),
        cancel,
        calls: AtomicUsize::new(0),
    };
    let options = |out, cancel, resume| SweepOptions {
        out_dir: out,
        threads: Some(2),
        resume,
        fingerprint: setup.fingerprint(),
        cancel,
    };
    run_sweep(
        &plan(),
        &runner(None),
        &options(&whole, None, false),
        &|_| {},
    )
    .unwrap();
    // "Kill" during the second chunk (the flag stops the study there and the
    // chunk's rows are dropped, so the first chunk's 256 remain), and tear
    // the last line of the partial CSV as an interrupted write would.
    let flag = AtomicBool::new(false);
    let first = run_sweep(
        &plan(),
        &runner(Some((&flag, 270))),
        &options(&parts, Some(&flag), false),
        &|_| {},
    )
    .unwrap();
    assert!(first.interrupted && first.ran == 256, "{first:?}");
    let partial = parts.join("cases.csv.partial");
    let text = std::fs::read(&partial).unwrap();
    std::fs::write(&partial, &text[..text.len() - 25]).unwrap();
    let resumed = run_sweep(
        &plan(),
        &runner(None),
        &options(&parts, None, true),
        &|_| {},
    )
    .unwrap();
    assert_eq!(resumed.skipped + resumed.ran, 300);
    assert!(resumed.skipped > 0 && resumed.ran < 300);
    for file in ["cases.csv", "cases.parquet"] {
        let a = std::fs::read(whole.join(file)).unwrap();
        let b = std::fs::read(parts.join(file)).unwrap();
        assert_eq!(a, b, "{file} differs after resume");
    }
}
