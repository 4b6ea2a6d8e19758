//! `aerostab synth` refuses bad input up front, exit 2, writing nothing: a
//! duration or interval out of range (too many rows, longer than a day) and
//! an `--out` that already exists.

mod common;

use std::path::Path;

use common::aerostab;

/// Runs `synth` with `args` and `--out out`, expecting a refusal: exit 2,
/// nothing on stdout, one `error:` line on stderr, which it returns.
fn refused(args: &[&str], out: &Path) -> String {
    let mut all = vec!["synth"];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--out", out.to_str().unwrap()]);
    let run = aerostab(&all);
    let stderr = String::from_utf8_lossy(&run.stderr).into_owned();
    assert_eq!(run.status.code(), Some(2), "{all:?}: {stderr}");
    assert!(run.stdout.is_empty(), "{all:?}");
    assert!(stderr.starts_with("error: "), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    stderr
}

/// The names in `dir`: a refused run leaves no file, not even a temporary one.
fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn an_interval_making_too_many_rows_is_refused_with_its_range() {
    // Before, 4 s at 1e-6 s (4e6 rows) failed (exit 1) in the simulation,
    // advising run.max_step_s; --interval 1e-7 ran for minutes (1.2e9
    // sample times for the default 120 s) with no output. The quick case
    // comes first, so that the old behaviour fails the test quickly.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("flight.csv");
    for (args, value, range) in [
        (
            &["--duration", "4", "--interval", "0.000001"][..],
            "0.000001",
            "greater than 0.00001 s and at most 1 s for a duration of 4 s",
        ),
        (
            &["--interval", "1e-7"][..],
            "0.0000001",
            "greater than 0.0003 s and at most 30 s for a duration of 120 s",
        ),
    ] {
        let err = refused(args, &out);
        assert!(
            err.starts_with(&format!(
                "error: --interval {value} is not allowed: it must be {range}"
            )),
            "{err}"
        );
        assert!(err.contains("at most 400000 rows"), "{err}");
    }
    assert!(entries(dir.path()).is_empty(), "{:?}", entries(dir.path()));
}

#[test]
fn a_duration_beyond_a_day_is_refused_with_its_range() {
    // Before, 100 000 s at 100 s (1001 rows) was written after a long run,
    // a record `validate` refuses (it spans more than a day); --duration 1e9
    // ran for minutes (2e9 sample times) with no output. Just beyond the
    // limit is refused too.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("flight.csv");
    for (args, value) in [
        (&["--duration", "100000", "--interval", "100"][..], "100000"),
        (&["--duration", "1e9"][..], "1000000000"),
    ] {
        let err = refused(args, &out);
        assert!(
            err.starts_with(&format!(
                "error: --duration {value} is not allowed: it must be greater than 0 and at most \
                 86400 s"
            )),
            "{err}"
        );
    }
    let err = refused(&["--duration", "86400.001", "--interval", "100"], &out);
    assert!(
        err.starts_with("error: --duration 86400.001 is not allowed"),
        "{err}"
    );
    // Not finite or not positive, as before, with the same range.
    for value in ["0", "NaN", "inf"] {
        let err = refused(&["--duration", value], &out);
        assert!(err.contains("at most 86400 s"), "{err}");
    }
    for value in ["0", "NaN", "inf"] {
        let err = refused(&["--interval", value], &out);
        assert!(
            err.starts_with(&format!("error: --interval {value} is not allowed")),
            "{err}"
        );
    }
    assert!(entries(dir.path()).is_empty(), "{:?}", entries(dir.path()));
}

#[test]
fn an_existing_out_is_refused_and_left_as_it_was() {
    // Before, synth replaced the file without a word.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("flight.csv");
    std::fs::write(&out, "keep me\n").unwrap();
    let err = refused(&["--duration", "10"], &out);
    assert_eq!(
        err.trim_end(),
        format!(
            "error: {} already exists; synth does not overwrite it: remove it, or choose \
             another file with --out",
            out.display()
        )
    );
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "keep me\n");
    assert_eq!(entries(dir.path()), ["flight.csv"]);

    // A folder in its place is refused the same way (before: exit 1 after
    // the whole simulation, failing to rename onto it).
    let folder = dir.path().join("records");
    std::fs::create_dir(&folder).unwrap();
    let err = refused(&["--duration", "10"], &folder);
    assert!(
        err.starts_with(&format!("error: {} already exists", folder.display())),
        "{err}"
    );
    assert!(entries(&folder).is_empty());
    assert_eq!(entries(dir.path()), ["flight.csv", "records"]);
}

#[test]
fn a_new_out_is_written() {
    // The refusals above are not refusals of everything.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("flight.csv");
    let run = aerostab(&["synth", "--duration", "10", "--out", out.to_str().unwrap()]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.starts_with("# SYNTHETIC flight record"), "{text}");
    assert_eq!(entries(dir.path()), ["flight.csv"]);
}
