//! Partial studies: kill and resume, refusal to overwrite, manifest checks.

use std::fs;
use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::AtomicBool;

use crate::sweep::{
    CHUNK_CASES, CSV_FILE, CaseFailure, Combine, MANIFEST_FILE, PARQUET_FILE, Plan, Progress,
    SweepError, run_sweep,
};

use super::{Toy, big_plan, opts, plan, read, run, small_plan};

const CSV_PARTIAL: &str = "cases.csv.partial";
const PARQUET_PARTIAL: &str = "cases.parquet.partial";

/// Cuts the file in the middle of its last line, as a kill during a write
/// can; returns how many complete data rows are left.
fn tear_last_line(path: &Path) -> usize {
    let bytes = read(path);
    assert_eq!(bytes.last(), Some(&b'\n'));
    let start = bytes[..bytes.len() - 1]
        .iter()
        .rposition(|&b| b == b'\n')
        .unwrap()
        + 1;
    let cut = start + (bytes.len() - start) / 2;
    fs::write(path, &bytes[..cut]).unwrap();
    bytes[..cut].iter().filter(|&&b| b == b'\n').count() - 1
}

/// Both finished files of an uninterrupted run in a fresh folder.
fn reference(p: &Plan) -> (Vec<u8>, Vec<u8>) {
    let dir = tempfile::tempdir().unwrap();
    run(p, &Toy::new(), &opts(dir.path(), 2)).unwrap();
    (
        read(&dir.path().join(CSV_FILE)),
        read(&dir.path().join(PARQUET_FILE)),
    )
}

fn assert_same_as(dir: &Path, want: &(Vec<u8>, Vec<u8>)) {
    assert!(!dir.join(CSV_PARTIAL).exists() && !dir.join(PARQUET_PARTIAL).exists());
    assert!(read(&dir.join(CSV_FILE)) == want.0, "CSV differs");
    assert!(read(&dir.join(PARQUET_FILE)) == want.1, "Parquet differs");
}

/// Killed twice (once with a torn last line inside the first Parquet row
/// group, once cleanly in the second), resumed each time (with 1, then 2
/// threads): the finished CSV and Parquet files are byte-identical to an
/// uninterrupted run.
#[test]
fn kill_and_resume_gives_identical_files() {
    let p = big_plan(200, 100);
    assert_eq!(p.len(), 20_000);
    let want = reference(&p);
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();

    let flag = AtomicBool::new(false);
    let first = super::super::SweepOptions {
        cancel: Some(&flag),
        ..opts(dir, 2)
    };
    let s = run(&p, &Toy::cancelling(3000, &flag), &first).unwrap();
    assert!(s.interrupted);
    // The flag rises at the 3000th case, in the chunk 2816..3072: the cases
    // of that chunk not yet started are skipped, and the chunk is dropped
    // (not written as failures), so the study stops after 11 whole chunks.
    assert_eq!(s.ran, 11 * CHUNK_CASES, "{s:?}");
    assert_eq!(s.csv_path, dir.join(CSV_PARTIAL));
    assert!(!dir.join(CSV_FILE).exists() && !dir.join(PARQUET_FILE).exists());
    assert!(dir.join(PARQUET_PARTIAL).exists() && dir.join(MANIFEST_FILE).exists());
    let kept = tear_last_line(&dir.join(CSV_PARTIAL));
    assert_eq!(kept, s.ran - 1);

    let flag = AtomicBool::new(false);
    let second = super::super::SweepOptions {
        resume: true,
        cancel: Some(&flag),
        ..opts(dir, 1)
    };
    let s = run(&p, &Toy::cancelling(9000, &flag), &second).unwrap();
    assert!(s.interrupted);
    assert_eq!(s.skipped, kept);
    let kept = s.skipped + s.ran;
    assert!(
        kept > 8192 && kept < 20_000,
        "second stop in row group 2: {kept}"
    );

    let resume = super::super::SweepOptions {
        resume: true,
        ..opts(dir, 2)
    };
    let seen = Mutex::new(Vec::new());
    let record = |pr: Progress| seen.lock().unwrap().push(pr);
    let s = run_sweep(&p, &Toy::new(), &resume, &record).unwrap();
    assert!(!s.interrupted);
    assert_eq!((s.skipped, s.ran, s.total), (kept, 20_000 - kept, 20_000));
    let seen = seen.into_inner().unwrap();
    assert_eq!(seen[0].done, kept);
    assert!(seen.iter().all(|pr| pr.skipped == kept));
    assert_eq!(seen.last().unwrap().done, 20_000);
    assert_same_as(dir, &want);
}

/// A header torn in the middle, or partial files gone (a kill right after the
/// manifest was written), restart the study from case 0 with the same result.
#[test]
fn resume_from_torn_header_or_missing_partials() {
    let p = small_plan();
    let want = reference(&p);
    for damage in ["torn header", "no partial files"] {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path();
        let stop = AtomicBool::new(true);
        let s = run(
            &p,
            &Toy::new(),
            &super::super::SweepOptions {
                cancel: Some(&stop),
                ..opts(dir, 1)
            },
        )
        .unwrap();
        assert!(s.interrupted && s.ran == 0, "{damage}");
        if damage == "torn header" {
            fs::write(dir.join(CSV_PARTIAL), "case,x,").unwrap();
        } else {
            fs::remove_file(dir.join(CSV_PARTIAL)).unwrap();
            fs::remove_file(dir.join(PARQUET_PARTIAL)).unwrap();
        }
        let s = run(
            &p,
            &Toy::new(),
            &super::super::SweepOptions {
                resume: true,
                ..opts(dir, 2)
            },
        )
        .unwrap();
        assert_eq!((s.skipped, s.ran), (0, 12), "{damage}");
        assert_same_as(dir, &want);
    }
}

/// Resuming a finished study runs nothing and leaves the files as they are;
/// resume on an empty folder simply starts the study.
#[test]
fn resume_finished_is_a_no_op() {
    let p = small_plan();
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("new");
    let resume = super::super::SweepOptions {
        resume: true,
        ..opts(&dir, 2)
    };
    let s = run(&p, &Toy::new(), &resume).unwrap();
    assert_eq!((s.ran, s.skipped, s.failed), (12, 0, 2));
    let before = (read(&dir.join(CSV_FILE)), read(&dir.join(PARQUET_FILE)));
    let toy = Toy::new();
    let s = run(&p, &toy, &resume).unwrap();
    assert_eq!(
        (s.ran, s.skipped, s.failed, s.interrupted),
        (0, 12, 2, false)
    );
    assert_eq!(toy.calls.into_inner(), 0);
    assert_same_as(&dir, &before);
}

/// Without resume, a folder holding a finished or a partial study is refused,
/// naming --resume, and nothing in it changes.
#[test]
fn refuses_to_overwrite_without_resume() {
    let p = small_plan();
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    run(&p, &Toy::new(), &opts(dir, 1)).unwrap();
    let before = (read(&dir.join(CSV_FILE)), read(&dir.join(PARQUET_FILE)));
    let e = run(&p, &Toy::new(), &opts(dir, 1)).unwrap_err();
    assert!(
        matches!(
            e,
            SweepError::Exists {
                state: "finished",
                ..
            }
        ),
        "{e}"
    );
    let msg = e.to_string();
    assert!(
        msg.contains("--resume") && msg.contains("another folder"),
        "{msg}"
    );
    assert_same_as(dir, &before);

    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let stop = AtomicBool::new(true);
    run(
        &p,
        &Toy::new(),
        &super::super::SweepOptions {
            cancel: Some(&stop),
            ..opts(dir, 1)
        },
    )
    .unwrap();
    let partial = read(&dir.join(CSV_PARTIAL));
    let e = run(&p, &Toy::new(), &opts(dir, 1)).unwrap_err();
    assert!(
        e.to_string().contains("partial study; resume it (--resume"),
        "{e}"
    );
    assert_eq!(read(&dir.join(CSV_PARTIAL)), partial);
}

/// Resuming with another fingerprint, other axis values, other keys, another
/// combine mode or other runner columns is an error naming what differs.
#[test]
fn manifest_mismatch_names_the_difference() {
    let p = plan(&["x=1,2,3", "y=10,20,30"]);
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let stop = AtomicBool::new(true);
    run(
        &p,
        &Toy::new(),
        &super::super::SweepOptions {
            cancel: Some(&stop),
            ..opts(dir, 1)
        },
    )
    .unwrap();
    let resume = |fp: &str| super::super::SweepOptions {
        resume: true,
        fingerprint: fp.to_string(),
        ..opts(dir, 1)
    };
    let err = |p: &Plan, fp: &str| run(p, &Toy::new(), &resume(fp)).unwrap_err().to_string();

    let msg = err(&p, "cfg-2");
    assert!(
        msg.contains("fingerprint differs") && msg.contains("`cfg-1`"),
        "{msg}"
    );
    let msg = err(&plan(&["x=1,2,4", "y=10,20,30"]), "cfg-1");
    assert!(msg.contains("values of `x` differ"), "{msg}");
    assert!(!msg.contains("`y`"), "{msg}");
    let msg = err(&plan(&["x=1,2,3", "z=10,20,30"]), "cfg-1");
    assert!(
        msg.contains("varied keys differ (study.json: x, y; now: x, z)"),
        "{msg}"
    );
    let zip = Plan::from_args(&["x=1,2,3", "y=10,20,30"], Combine::Zip).unwrap();
    let msg = err(&zip, "cfg-1");
    assert!(
        msg.contains("combine mode differs (study.json: grid, now: zip)"),
        "{msg}"
    );

    struct Other;
    impl crate::sweep::CaseRunner for Other {
        fn columns(&self) -> Vec<String> {
            vec!["f".into()]
        }
        fn run(&self, _: usize, _: &[f64]) -> Result<Vec<Option<f64>>, CaseFailure> {
            Ok(vec![None])
        }
    }
    let e = run(&p, &Other, &resume("cfg-1")).unwrap_err();
    assert!(e.to_string().contains("runner columns differ"), "{e}");
    assert!(e.to_string().contains("--resume") || e.to_string().contains("same configuration"));

    // The same values given by another SPEC are the same study.
    let same = plan(&["x=1:3:1", "y=linspace(10,30,3)"]);
    let s = run(&same, &Toy::new(), &resume("cfg-1")).unwrap();
    assert_eq!(s.ran, 9);
}

/// A tear inside the last field (the error message) still leaves a record
/// with the right number of fields; it must be dropped all the same, since it
/// lacks its line end. Also: a partial CSV without any Parquet file resumes.
#[test]
fn tear_inside_the_error_message_is_dropped() {
    let p = small_plan();
    let want = reference(&p);
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    run(&p, &Toy::new(), &opts(dir, 1)).unwrap();
    fs::remove_file(dir.join(PARQUET_FILE)).unwrap();
    let text = String::from_utf8(read(&dir.join(CSV_FILE))).unwrap();
    assert!(text.ends_with(",failed,panicked: boom at case 11\n"));
    let cut = text.len() - "om at case 11\n".len();
    fs::write(dir.join(CSV_PARTIAL), &text[..cut]).unwrap();
    fs::remove_file(dir.join(CSV_FILE)).unwrap();
    let toy = Toy::new();
    let s = run(
        &p,
        &toy,
        &super::super::SweepOptions {
            resume: true,
            ..opts(dir, 2)
        },
    )
    .unwrap();
    assert_eq!((s.skipped, s.ran, s.failed), (11, 1, 2));
    assert_same_as(dir, &want);
}

/// The manifest writes each axis value as the text of its shortest round
/// trip (the format of every study folder so far) and reads back the same
/// bits, so a resumed study compares its values exactly.
#[test]
fn manifest_values_are_shortest_round_trip_text() {
    let p = Plan::from_args(&["x=linspace(0.1,0.3,3)"], Combine::Grid).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let manifest = crate::sweep::Manifest::new(&p, &["c".to_owned()], "f");
    manifest.write(tmp.path()).unwrap();
    let text = read(&tmp.path().join(crate::sweep::MANIFEST_FILE));
    let json: serde_json::Value = serde_json::from_slice(&text).unwrap();
    let written: Vec<&str> = json["axes"][0]["values"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    let expected: Vec<String> = p.axes()[0]
        .values()
        .iter()
        .map(|v| format!("{v}"))
        .collect();
    assert_eq!(written, expected);
    assert_eq!(written[1], "0.2");
    let back = crate::sweep::read_manifest(tmp.path()).unwrap();
    assert!(back.differences(&manifest).is_empty());
    let bits: Vec<u64> = back.axes[0].values.iter().map(|v| v.to_bits()).collect();
    let original: Vec<u64> = p.axes()[0].values().iter().map(|v| v.to_bits()).collect();
    assert_eq!(bits, original);
}
