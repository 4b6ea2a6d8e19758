//! Input a new user might give: each gets one clear message that names what
//! is wrong (and where), exit code 2 (bad input) or 1 (a run that cannot be
//! made), nothing on stdout and no output files — never a panic (exit 101),
//! an abort (134), a hang or an allocation that exhausts memory. Each case
//! failed in one of those ways before it was handled.

mod common;

use common::aerostab;

/// Runs `args` and checks the failure: exit `code`, every `needle` in the
/// message, no panic, nothing printed as a result.
fn fails(args: &[&str], code: i32, needles: &[&str]) {
    let out = aerostab(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(code), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    assert!(out.stdout.is_empty(), "{args:?} printed a result");
    for n in needles {
        assert!(err.contains(n), "{args:?}: `{n}` not in: {err}");
    }
}

#[test]
fn output_sizes_are_bounded_before_anything_is_allocated() {
    // 1e11 samples at 1 ns used to abort with a failed allocation; 1e-320 panicked.
    for v in ["1e-9", "1e-320"] {
        let set = format!("run.output_interval_s={v}");
        fails(
            &["simulate", "--set", &set],
            1,
            &["run.output_interval_s", "MAX_OUTPUT_SAMPLES"],
        );
    }
    // 1e14 steps of 1e-12 s used to run for minutes.
    fails(
        &["simulate", "--set", "run.max_step_s=1e-12"],
        1,
        &["run.max_step_s", "MAX_STEPS"],
    );
}

#[test]
fn physical_and_numerical_ranges_are_checked_up_front() {
    for (set, key) in [
        ("run.wind_speed_m_s=1e6", "run.wind_speed_m_s"),
        ("run.rtol=10", "run.rtol"),
        ("run.beta0_deg=1e6", "run.beta0_deg"),
        ("run.duration_s=nan", "run.duration_s"),
    ] {
        fails(&["simulate", "--set", set], 2, &[key, "not allowed"]);
        // inspect checks [run] as simulate does.
        fails(&["inspect", "--set", set], 2, &[key]);
    }
}

#[test]
fn errors_name_the_key_that_caused_them() {
    for (set, key) in [
        (
            "environment.temperature_offset_k=-300",
            "environment.temperature_offset_k",
        ),
        ("gas.superpressure_pa=-1e6", "gas.superpressure_pa"),
        ("gas.superheat_k=-1000", "gas.superheat_k"),
        ("envelope.volume_m3=1e300", "envelope.volume_m3"),
        ("envelope.max_diameter_m=50", "envelope.max_diameter_m"),
    ] {
        let out = aerostab(&["simulate", "--set", set]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{set}: {err}");
        assert!(err.contains(&format!("key `{key}`")), "{set}: {err}");
        assert!(
            !err.contains("key `inertia`") && !err.contains("hull.profile"),
            "{err}"
        );
    }
}

#[test]
fn a_start_outside_the_fit_range_with_the_error_policy_is_an_error_not_a_panic() {
    // Panicked with an index out of bounds in the trajectory before.
    for extra in ["run.beta0_deg=50.0001", "run.yaw_rate0_deg_s=20"] {
        fails(
            &[
                "simulate",
                "--set",
                "aero.out_of_range=\"error\"",
                "--set",
                extra,
            ],
            1,
            &["fit range", "out_of_range"],
        );
    }
}

#[test]
fn rk4_runs_past_ten_thousand_steps() {
    // 10,100 steps: a valid configuration that used to stop at "step limit was reached".
    let out = aerostab(&[
        "simulate",
        "--json",
        "--set",
        "run.method=\"rk4\"",
        "--set",
        "run.output_interval_s=1",
        "--duration",
        "101",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn study_options_are_checked_with_the_option_named() {
    // A bad --vary key was reported as a --set, a string key as "wanted string or table".
    fails(
        &[
            "sweep",
            "--vary",
            "payload.mas_kg=1,2",
            "--out",
            "/nonexistent/never",
        ],
        2,
        &["--vary payload.mas_kg=1", "unknown key"],
    );
    fails(
        &[
            "sweep",
            "--vary",
            "run.method=1,2",
            "--out",
            "/nonexistent/never",
        ],
        2,
        &["--vary run.method=1", "expected a word"],
    );
    // MIN ≥ MAX was accepted by --boundary and exited 0.
    fails(
        &["stability", "--boundary", "run.wind_speed_m_s=5:1"],
        2,
        &["--boundary", "MIN 5 is not below MAX 1"],
    );
    fails(&["stability", "--zeta", "nan"], 2, &["--zeta"]);
    fails(
        &["stability", "--out", "/nonexistent/never"],
        2,
        &["--locus"],
    );
    fails(
        &[
            "stability",
            "--locus",
            "run.wind_speed_m_s=linspace(5,15,1000000)",
        ],
        2,
        &["--locus", "10000"],
    );
    fails(
        &[
            "optimize",
            "--vary",
            "payload.position_m[0]=-7:-1",
            "--scan",
            "0",
        ],
        2,
        &["scan"],
    );
    fails(
        &[
            "optimize",
            "--vary",
            "payload.position_m[0]=-7:-1",
            "--scan",
            "1000000000",
        ],
        2,
        &["scan", "100000"],
    );
}

#[test]
fn a_deeply_nested_objective_is_refused_not_a_stack_overflow() {
    let deep = format!("{}t_psi_s_s{}", "(".repeat(500), ")".repeat(500));
    let out = aerostab(&[
        "optimize",
        "--vary",
        "payload.position_m[0]=-7:-1",
        "--objective",
        &deep,
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    // 500 pairs of parentheses, 2 levels each, are far past the limit of 64.
    assert!(err.contains("levels deep; at most 64 are allowed"), "{err}");
}

#[test]
fn reproduce_does_not_write_over_an_earlier_run() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("keep.txt"), "an earlier result").unwrap();
    let out_dir = dir.path().to_str().unwrap();
    fails(
        &["reproduce", "--out", out_dir],
        2,
        &["already holds files"],
    );
    assert_eq!(
        std::fs::read_to_string(dir.path().join("keep.txt")).unwrap(),
        "an earlier result"
    );
}

#[test]
fn thread_counts_beyond_the_cores_are_capped_not_a_hang() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().join("s");
    let out = aerostab(&[
        "sweep",
        "--vary",
        "run.beta0_deg=10,20",
        "--threads",
        "100000",
        "--set",
        "run.duration_s=5",
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(out_dir.join("cases.csv")).unwrap();
    // Header and two cases.
    assert_eq!(csv.lines().count(), 3, "{csv}");
}

#[test]
fn identify_free_keys_are_checked_and_named() {
    let record = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/synthetic_flight.csv"
    );
    // The same key twice made a singular problem with NaN correlations.
    fails(
        &[
            "identify",
            "--record",
            record,
            "--free",
            "inertia.j_psi_scale,inertia.j_psi_scale",
        ],
        2,
        &["--free inertia.j_psi_scale", "given twice"],
    );
    // An unknown key is named at --free, not as "parameter 0" or a --set.
    fails(
        &[
            "identify",
            "--record",
            record,
            "--free",
            "inertia.j_psi_scal",
        ],
        2,
        &["--free inertia.j_psi_scal", "unknown key"],
    );
    // Bounds take the one KEY=MIN:MAX parser.
    fails(
        &[
            "identify",
            "--record",
            record,
            "--free",
            "inertia.j_psi_scale",
            "--bounds",
            "inertia.j_psi_scale=50:10",
        ],
        2,
        &["--bounds", "MIN 50 is not below MAX 10"],
    );
}

#[cfg(unix)]
#[test]
fn ctrl_c_while_writing_leaves_no_hidden_temporary_file() {
    use std::process::{Command, Stdio};
    use std::time::{Duration, Instant};
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    // 10⁶ samples: a time series of about 150 MB, written for long enough
    // to be interrupted in the middle.
    let mut child = Command::new(env!("CARGO_BIN_EXE_aerostab"))
        .args(["simulate", "--set", "run.output_interval_s=0.0001", "--out"])
        .arg(&out)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let temporary = |d: &std::path::Path| {
        std::fs::read_dir(d)
            .into_iter()
            .flatten()
            .flatten()
            .any(|e| e.file_name().to_string_lossy().starts_with(".tmp"))
    };
    let start = Instant::now();
    while !temporary(&out) && start.elapsed() < Duration::from_secs(120) {
        if child.try_wait().unwrap().is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    assert!(temporary(&out), "the write was not caught in progress");
    let pid = child.id().to_string();
    assert!(
        Command::new("kill")
            .args(["-INT", &pid])
            .status()
            .unwrap()
            .success()
    );
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130), "{status:?}");
    assert!(!temporary(&out), "a temporary file was left behind");
}
