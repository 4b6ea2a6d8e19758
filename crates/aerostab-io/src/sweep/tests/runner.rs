//! Running cases: values, failures, panics, determinism across thread counts.

use std::sync::Mutex;

use crate::sweep::{
    CSV_FILE, CaseFailure, CaseRunner, CaseStatus, PARQUET_FILE, Progress, SweepError, read_study,
    run_sweep,
};

use super::{Toy, big_plan, opts, plan, read, run, small_plan};

/// Every row of the toy study has the right inputs and values; the failing
/// case and the panicking case are recorded, not fatal, and all others are ok.
#[test]
fn toy_rows_failures_and_panics() {
    let dir = tempfile::tempdir().unwrap();
    let p = small_plan();
    let s = run(&p, &Toy::new(), &opts(dir.path(), 2)).unwrap();
    assert_eq!((s.total, s.ran, s.skipped, s.failed), (12, 12, 0, 2));
    assert!(!s.interrupted);
    assert_eq!(s.csv_path, dir.path().join(CSV_FILE));
    assert_eq!(s.parquet_path, dir.path().join(PARQUET_FILE));
    let t = read_study(dir.path()).unwrap();
    assert_eq!(t.keys, ["x", "y"]);
    assert_eq!(t.columns, ["f", "sqrt_y", "inv_x"]);
    assert_eq!(t.rows.len(), 12);
    for (i, row) in t.rows.iter().enumerate() {
        assert_eq!(row.case, i as u64);
        assert_eq!(row.inputs, p.values(i));
        let (x, y) = (row.inputs[0], row.inputs[1]);
        match (x, y) {
            (3.0, 20.0) => {
                assert_eq!(row.status, CaseStatus::Failed);
                assert_eq!(row.error, "x is 3 and y is 20");
                assert_eq!(row.values, [None, None, None]);
            }
            (4.0, 30.0) => {
                assert_eq!(row.status, CaseStatus::Failed);
                assert_eq!(row.error, format!("panicked: boom at case {i}"));
            }
            _ => {
                assert_eq!(row.status, CaseStatus::Ok, "case {i}");
                assert_eq!(row.error, "");
                let want = [Some(x * x + y), Some(y.sqrt()), Some(1.0 / x)];
                assert_eq!(row.values, want, "case {i}");
            }
        }
    }
}

/// The CSV text itself: header, `{}` floats, empty fields for absent values
/// and failures, and `inf`.
#[test]
fn csv_text_layout() {
    let dir = tempfile::tempdir().unwrap();
    let p = plan(&["x=0,3", "y=-0.5,20"]);
    run(&p, &Toy::new(), &opts(dir.path(), 1)).unwrap();
    let text = String::from_utf8(read(&dir.path().join(CSV_FILE))).unwrap();
    let want = "case,x,y,f,sqrt_y,inv_x,status,error\n\
                0,0,-0.5,-0.5,,inf,ok,\n\
                1,0,20,20,4.47213595499958,inf,ok,\n\
                2,3,-0.5,8.5,,0.3333333333333333,ok,\n\
                3,3,20,,,,failed,x is 3 and y is 20\n";
    assert_eq!(text, want);
}

struct Odd;

impl CaseRunner for Odd {
    fn columns(&self) -> Vec<String> {
        vec!["a".into(), "b".into()]
    }
    fn run(&self, index: usize, _: &[f64]) -> Result<Vec<Option<f64>>, CaseFailure> {
        match index {
            0 => Ok(vec![Some(1.0)]),
            1 => Err("line one\nline two, \"quoted\"\r\nthree".into()),
            2 => std::panic::panic_any(42_u32),
            _ => Ok(vec![Some(f64::NAN), Some(-0.0)]),
        }
    }
}

/// A wrong value count is a failure; multi-line messages stay on one line;
/// a non-text panic is still recorded; NaN and -0 round-trip.
#[test]
fn odd_runner_outcomes() {
    let dir = tempfile::tempdir().unwrap();
    let p = plan(&["x=1,2,3,4"]);
    let s = run(&p, &Odd, &opts(dir.path(), 2)).unwrap();
    assert_eq!(s.failed, 3);
    let t = read_study(dir.path()).unwrap();
    assert_eq!(t.rows[0].error, "runner returned 1 values for 2 columns");
    assert_eq!(t.rows[1].error, "line one\\nline two, \"quoted\"\\nthree");
    assert_eq!(t.rows[2].error, "panicked: non-text panic payload");
    let v = &t.rows[3].values;
    assert!(v[0].unwrap().is_nan());
    assert_eq!(v[1].unwrap().to_bits(), (-0.0f64).to_bits());
    let text = String::from_utf8(read(&dir.path().join(CSV_FILE))).unwrap();
    assert_eq!(text.lines().count(), 5, "one line per row:\n{text}");
}

struct Named(Vec<&'static str>);

impl CaseRunner for Named {
    fn columns(&self) -> Vec<String> {
        self.0.iter().map(|s| s.to_string()).collect()
    }
    fn run(&self, _: usize, _: &[f64]) -> Result<Vec<Option<f64>>, CaseFailure> {
        Ok(vec![None; self.0.len()])
    }
}

/// Column names that would make the header ambiguous are refused up front.
#[test]
fn clashing_columns_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let p = plan(&["x=1"]);
    for (cols, needle) in [
        (vec!["a", "a"], "twice"),
        (vec!["x"], "varied key"),
        (vec!["status"], "reserved"),
        (vec![""], "empty"),
    ] {
        let e = run(&p, &Named(cols), &opts(dir.path(), 1)).unwrap_err();
        assert!(
            matches!(&e, SweepError::Columns(m) if m.contains(needle)),
            "{e}"
        );
    }
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

/// 1 and 2 threads give byte-identical CSV and Parquet files even though the
/// case run times vary, so completion order differs.
#[test]
fn thread_count_does_not_change_the_files() {
    let p = big_plan(50, 40);
    assert_eq!(p.len(), 2000);
    let mut files = Vec::new();
    for threads in [1, 2] {
        let dir = tempfile::tempdir().unwrap();
        let toy = Toy {
            jitter: true,
            ..Toy::new()
        };
        let s = run(&p, &toy, &opts(dir.path(), threads)).unwrap();
        assert_eq!(s.ran, 2000);
        files.push((
            read(&dir.path().join(CSV_FILE)),
            read(&dir.path().join(PARQUET_FILE)),
        ));
    }
    assert!(
        files[0].0 == files[1].0,
        "CSV differs between 1 and 2 threads"
    );
    assert!(
        files[0].1 == files[1].1,
        "Parquet differs between 1 and 2 threads"
    );
}

/// Progress comes before the first chunk and after each chunk, monotonic,
/// ending at the total with the failure count.
#[test]
fn progress_is_reported_per_chunk() {
    let dir = tempfile::tempdir().unwrap();
    let p = big_plan(10, 60);
    let seen = Mutex::new(Vec::new());
    let record = |pr: Progress| seen.lock().unwrap().push(pr);
    run_sweep(&p, &Toy::new(), &opts(dir.path(), 2), &record).unwrap();
    let seen = seen.into_inner().unwrap();
    let done: Vec<usize> = seen.iter().map(|p| p.done).collect();
    assert_eq!(done, [0, 256, 512, 600]);
    assert!(seen.iter().all(|p| p.total == 600 && p.skipped == 0));
    assert_eq!(seen.last().unwrap().failed, 0);
}
