//! `aerostab fit` and `aerostab fit compare` end to end, on the shipped
//! synthetic example (examples/cn_cfd.csv: Table 6's C_n plus uniform noise
//! of amplitude 0.004) and the synthetic OpenFOAM fixtures.

mod common;

use common::{aerostab, json};

use std::path::{Path, PathBuf};

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn example() -> String {
    workspace()
        .join("examples/cn_cfd.csv")
        .display()
        .to_string()
}

const TABLE6_CN: [f64; 4] = [1.417e-16, -0.0214, 1.0466e-6, 1.0099e-7];

#[test]
fn the_printed_snippet_loads_into_the_preset_and_matches_table6() {
    let out = aerostab(&["fit", &example(), "--x", "beta_deg", "--y", "cn"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let snippet = &text[text.find("[aero.yaw_moment]").expect("a snippet")..];
    // Swap the preset's [aero.yaw_moment] table for the snippet and load it.
    let preset = String::from_utf8(aerostab(&["preset", "paper"]).stdout).unwrap();
    let start = preset.find("[aero.yaw_moment]").unwrap();
    let end = start + 1 + preset[start + 1..].find("\n[").unwrap();
    let config = format!("{}{}\n{snippet}", &preset[..start], &preset[end..]);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("fitted.toml");
    std::fs::write(&path, config).unwrap();
    let inspect = json(&aerostab(&["inspect", path.to_str().unwrap(), "--json"]));
    assert!(inspect.is_object());

    // The data are Table 6 plus noise: each fitted term lies within 3
    // standard errors of Table 6 (a 99.7 % event each, fixed by the
    // deterministic noise), and the RMSE is near the noise σ = 0.004/√3.
    let v = json(&aerostab(&[
        "fit",
        &example(),
        "--x",
        "beta_deg",
        "--y",
        "cn",
        "--json",
    ]));
    let a = v["coefficients"].as_array().unwrap();
    let se = v["standard_errors"].as_array().unwrap();
    for k in 0..4 {
        let (a, se) = (a[k].as_f64().unwrap(), se[k].as_f64().unwrap());
        assert!((a - TABLE6_CN[k]).abs() < 3.0 * se, "a{k} = {a} ± {se}");
    }
    let rmse = v["statistics"]["rmse"].as_f64().unwrap();
    assert!((rmse / (0.004 / 3f64.sqrt()) - 1.0).abs() < 0.15, "{rmse}");
    assert_eq!(v["fit_range"], serde_json::json!([-50.0, 50.0]));
    assert_eq!(v["statistics"]["n"], 41);
}

#[test]
fn order_auto_picks_the_cubic_and_out_writes_the_snippet_and_figure() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().to_str().unwrap();
    let v = json(&aerostab(&[
        "fit",
        &example(),
        "--x",
        "beta_deg",
        "--y",
        "cn",
        "--order",
        "auto",
        "--odd",
        "--out",
        out_dir,
        "--json",
    ]));
    // Odd orders 1, 3, 5, 7 tried; the cubic term (a3 β³ = 0.0126 at 50°)
    // stands 3 × above the noise, so order 1 is well outside one SE of the best.
    let cv = &v["cross_validation"];
    let orders: Vec<u64> = cv["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["order"].as_u64().unwrap())
        .collect();
    assert_eq!(orders, [1, 3, 5, 7]);
    assert_eq!(v["order"], 3);
    assert_eq!(cv["chosen_order"], 3);
    // Odd only: a0 = a2 = 0 exactly.
    assert_eq!(v["coefficients"][0], 0.0);
    assert_eq!(v["coefficients"][2], 0.0);
    for file in ["fit.toml", "fit.svg", "fit.png"] {
        assert!(dir.path().join(file).is_file(), "{file}");
    }
    let toml = std::fs::read_to_string(dir.path().join("fit.toml")).unwrap();
    assert_eq!(toml, v["toml"].as_str().unwrap());
}

#[test]
fn openfoam_moments_become_coefficients() {
    let root = workspace().join("crates/aerostab-io/tests/fixtures/openfoam/parenthesised");
    let v = json(&aerostab(&[
        "fit",
        "--openfoam",
        root.to_str().unwrap(),
        "--pattern",
        "beta_{x}",
        "--column",
        "moment:total_z",
        "--last",
        "4",
        "--moment",
        "--dynamic-pressure-pa",
        "61",
        "--volume-m3",
        "3184.605",
        "--order",
        "1",
        "--json",
    ]));
    // Four cases at −10 … 20°; over that span Table 6's C_n is nearly
    // linear: the slope is a1 + a3·(mean β² of the line fit) ≈ −0.02138.
    assert_eq!(v["cases"].as_array().unwrap().len(), 4);
    let a1 = v["coefficients"][1].as_f64().unwrap();
    assert!((a1 + 0.0214).abs() < 1e-4, "{a1}");
    assert_eq!(v["fit_range"], serde_json::json!([-10.0, 20.0]));
}

#[test]
fn compare_against_the_preset_marks_the_zero_crossing() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().to_str().unwrap();
    json(&aerostab(&[
        "fit",
        &example(),
        "--x",
        "beta_deg",
        "--y",
        "cn",
        "--out",
        out_dir,
        "--json",
    ]));
    let fitted = dir.path().join("fit.toml");
    let v = json(&aerostab(&[
        "fit",
        "compare",
        "preset:paper:aero.yaw_moment",
        fitted.to_str().unwrap(),
        "--json",
    ]));
    // Both fit ranges are [−50, 50]; 101 points 1° apart. C_n ≈ −0.0214 β
    // is below 5 % of its largest |value| (1.06) only for |β| < 2.5°, so
    // β = −2 … 2 have no relative value: 5 points.
    assert_eq!(v["range"], serde_json::json!([-50.0, 50.0]));
    let points = v["points"].as_array().unwrap();
    assert_eq!(points.len(), 101);
    let marked = points.iter().filter(|p| p["rel_reliable"] == false).count();
    assert_eq!(marked, 5);
    assert!(v["caveat"].as_str().unwrap().contains("near zero"));
    // The fit differs from Table 6 by the noise it was fitted through:
    // under 3σ of a 0.0023-RMSE fit anywhere.
    assert!(v["max_abs_difference"].as_f64().unwrap() < 3.0 * 0.0024);
}

#[test]
fn bad_input_names_what_is_wrong() {
    let out = aerostab(&["fit", &example(), "--x", "beta", "--y", "cn"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("no column `beta`; the columns are beta_deg, cn"),
        "{err}"
    );
    let out = aerostab(&[
        "fit",
        &example(),
        "--x",
        "beta_deg",
        "--y",
        "cn",
        "--moment",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let root = workspace().join("crates/aerostab-io/tests/fixtures/openfoam/truncated");
    let out = aerostab(&[
        "fit",
        "--openfoam",
        root.to_str().unwrap(),
        "--pattern",
        "beta_{x}",
        "--column",
        "moment:total_z",
        "--last",
        "2",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("moment.dat:11:"), "{err}");
}

/// Eleven points of a line near 1e307 (finite, as a CSV reader sees them).
fn huge_csv(dir: &Path) -> PathBuf {
    let path = dir.join("huge.csv");
    let rows: String = (0..11)
        .map(|i| {
            let x = -50.0 + 10.0 * f64::from(i);
            let y = 1e307 * (1.0 + 0.01 * x + 0.001 * f64::from(i % 3));
            format!("{x},{y:e}\n")
        })
        .collect();
    std::fs::write(&path, format!("beta_deg,cn\n{rows}")).unwrap();
    path
}

#[test]
fn a_fit_whose_numbers_overflow_fails_and_writes_no_snippet() {
    // |y| ≈ 1e307: the residuals' squares pass f64's 1.8e308, so the
    // standard errors would be inf and R² NaN. The run is bad input (exit 2),
    // names what is not finite, and prints, writes or suggests no snippet.
    let dir = tempfile::tempdir().unwrap();
    let csv = huge_csv(dir.path());
    let out_dir = dir.path().join("out");
    for json in [false, true] {
        let mut args = vec![
            "fit",
            csv.to_str().unwrap(),
            "--x",
            "beta_deg",
            "--y",
            "cn",
            "--out",
            out_dir.to_str().unwrap(),
        ];
        if json {
            args.push("--json");
        }
        let out = aerostab(&args);
        assert_eq!(out.status.code(), Some(2), "--json {json}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("fit cannot be trusted")
                && err.contains("the residual variance σ² is inf, not a finite number"),
            "{err}"
        );
        assert!(
            out.stdout.is_empty(),
            "{}",
            String::from_utf8_lossy(&out.stdout)
        );
        assert!(!out_dir.join("fit.toml").exists());
    }
    // A constant y has no R² (SS_tot = 0): refused, and said so.
    let flat = dir.path().join("flat.csv");
    std::fs::write(&flat, "beta_deg,cn\n-10,0\n0,0\n10,0\n20,0\n").unwrap();
    let out = aerostab(&[
        "fit",
        flat.to_str().unwrap(),
        "--x",
        "beta_deg",
        "--y",
        "cn",
        "--order",
        "1",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("every y is 0: R² is undefined"), "{err}");
    assert!(out.stdout.is_empty());
}

#[test]
fn compare_points_are_bounded_and_the_error_names_the_flag() {
    // 10⁹ points used to abort on a failed allocation (tens of GB); the
    // grid is now 2 ..= 100 000 points, checked before anything is read.
    let preset = "preset:paper:aero.yaw_moment";
    for points in ["1000000000", "100001", "1"] {
        let out = aerostab(&["fit", "compare", preset, preset, "--points", points]);
        assert_eq!(out.status.code(), Some(2), "--points {points}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains(&format!(
                "--points {points}: expected 2 to 100000 grid points"
            )),
            "{err}"
        );
        assert!(out.stdout.is_empty());
    }
    let out = aerostab(&["fit", "compare", preset, preset, "--points", "100000"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("100000 points"));
}
