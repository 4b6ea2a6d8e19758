//! Mutation fuzzing of the aerodynamic-data readers: the coefficient CSV
//! (`parse_csv`, seeds `examples/cn_cfd.csv` and a weighted table), the
//! OpenFOAM `.dat` tables (`parse_foam_table` and `mean_of_last`, seeds the
//! fixtures' parenthesised `force.dat`/`moment.dat`, plain `forces.dat` and
//! `forceCoeffs` `coefficient.dat`) and the case-mapping file of
//! `read_openfoam`. Each must give `Ok` with finite values or an `Err` that
//! names the file (and a line of it where it has one) — never a panic or a
//! hang. Then focused tests of what the readers refuse.

mod mutate;

use std::path::{Path, PathBuf};

use aerostab_io::aero_data::{
    AeroData, AeroDataError, CaseMap, CsvColumns, FoamSelection, FoamTable, map_cases, parse_csv,
    parse_foam_table, read_csv, read_openfoam,
};
use mutate::{apply_text, config, excerpt, guarded, last_line, mutations};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

const CN_CFD: &str = include_str!("../../../examples/cn_cfd.csv");

fn weighted_seed() -> String {
    let mut text = String::from("# synthetic\nangle,Mz,w\n");
    for i in -10i32..=10 {
        text.push_str(&format!(
            "{},{},{}\n",
            i * 5,
            -0.02 * f64::from(i),
            1 + i.rem_euclid(3)
        ));
        if i == 0 {
            text.push_str("# a comment between rows\n");
        }
    }
    text
}

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/openfoam")
}

fn fixture(path: &str) -> String {
    std::fs::read_to_string(fixtures().join(path)).unwrap()
}

const FOAM_SEEDS: [&str; 4] = [
    "parenthesised/beta_10/postProcessing/forces1/0/moment.dat",
    "parenthesised/beta_m10/postProcessing/forces1/0/force.dat",
    "plain/beta_20/postProcessing/forces/0/forces.dat",
    "coefficients/run_a/postProcessing/forceCoeffs1/0/coefficient.dat",
];

fn line_of(e: &AeroDataError) -> Option<usize> {
    match e {
        AeroDataError::Line { line, .. } => Some(*line),
        _ => None,
    }
}

/// An `Err` names the file first, and a line of the text if any; messages
/// stay short however long the cells.
fn check_error(
    e: &AeroDataError,
    name: &str,
    text_lines: usize,
    what: &str,
) -> Result<(), TestCaseError> {
    let message = e.to_string();
    prop_assert!(
        message.starts_with(name),
        "{message} does not name {name}, on {what}"
    );
    if let Some(line) = line_of(e) {
        prop_assert!(
            (1..=text_lines).contains(&line),
            "line {line} of {text_lines}: {message}, on {what}"
        );
    }
    prop_assert!(
        message.len() < 2_000,
        "a message of {} bytes",
        message.len()
    );
    Ok(())
}

fn check_data(d: &AeroData) -> Result<(), String> {
    let n = d.x.len();
    if n == 0 || d.y.len() != n || d.sources.len() != n {
        return Err(format!(
            "{n} x, {} y, {} sources",
            d.y.len(),
            d.sources.len()
        ));
    }
    if d.x.iter().chain(&d.y).any(|v| !v.is_finite()) {
        return Err("a value is not finite".to_owned());
    }
    if let Some(w) = &d.weights
        && (w.len() != n || w.iter().any(|v| !(v.is_finite() && *v > 0.0)))
    {
        return Err("a weight is not finite and > 0".to_owned());
    }
    Ok(())
}

fn check_csv(text: String, columns: CsvColumns<'static>) -> Result<(), TestCaseError> {
    let what = excerpt(&text);
    let lines = last_line(&text);
    let outcome = guarded(&what, move || {
        parse_csv(Path::new("cn.csv"), &text, &columns)
    })?;
    match outcome {
        Ok(d) => check_data(&d).map_err(|m| TestCaseError::fail(format!("Ok but {m} on {what}"))),
        Err(e) => check_error(&e, "cn.csv", lines, &what),
    }
}

fn check_table(t: &FoamTable, lines: usize) -> Result<(), String> {
    if !t
        .columns
        .first()
        .is_some_and(|c| c.eq_ignore_ascii_case("time"))
    {
        return Err(format!("columns {:?}", t.columns));
    }
    if t.rows.is_empty() || t.rows.windows(2).any(|w| w[1].0 <= w[0].0) {
        return Err("rows empty or out of order".to_owned());
    }
    for (line, row) in &t.rows {
        if !(1..=lines).contains(line) || row.len() != t.columns.len() {
            return Err(format!("line {line}: {} values", row.len()));
        }
        if row.iter().any(|v| !v.is_finite()) {
            return Err(format!("line {line}: a value is not finite"));
        }
    }
    Ok(())
}

fn check_foam(text: String) -> Result<(), TestCaseError> {
    let what = excerpt(&text);
    let lines = last_line(&text);
    let outcome = guarded(&what, move || {
        let path = Path::new("case/force.dat");
        parse_foam_table(path, &text).map(|t| {
            // Every column, averaged over one row, all of them and one too many.
            let n = t.rows.len();
            let means: Vec<Result<f64, AeroDataError>> = t
                .columns
                .iter()
                .flat_map(|c| [1, n, n + 1].map(|k| t.mean_of_last(path, c, k)))
                .collect();
            (t, means)
        })
    })?;
    match outcome {
        Ok((table, means)) => {
            check_table(&table, lines)
                .map_err(|m| TestCaseError::fail(format!("Ok but {m} on {what}")))?;
            for mean in means {
                match mean {
                    Ok(v) => prop_assert!(v.is_finite(), "mean {v} on {what}"),
                    Err(e) => check_error(&e, "case/force.dat", lines, &what)?,
                }
            }
            Ok(())
        }
        Err(e) => check_error(&e, "case/force.dat", lines, &what),
    }
}

const CN: CsvColumns<'static> = CsvColumns {
    x: "beta_deg",
    y: "cn",
    weights: None,
};

const WEIGHTED: CsvColumns<'static> = CsvColumns {
    x: "angle",
    y: "Mz",
    weights: Some("w"),
};

#[test]
fn the_seeds_are_valid() {
    check_data(&parse_csv(Path::new("cn.csv"), CN_CFD, &CN).unwrap()).unwrap();
    check_data(&parse_csv(Path::new("w.csv"), &weighted_seed(), &WEIGHTED).unwrap()).unwrap();
    for seed in FOAM_SEEDS {
        let text = fixture(seed);
        let table = parse_foam_table(Path::new(seed), &text).unwrap();
        check_table(&table, last_line(&text)).unwrap();
    }
}

proptest! {
    #![proptest_config(config(2000))]

    #[test]
    fn mutated_coefficient_csv_never_panics(m in mutations()) {
        check_csv(apply_text(CN_CFD, &m), CN)?;
    }
}

proptest! {
    #![proptest_config(config(1000))]

    #[test]
    fn mutated_weighted_csv_never_panics(m in mutations()) {
        check_csv(apply_text(&weighted_seed(), &m), WEIGHTED)?;
    }
}

proptest! {
    #![proptest_config(config(3000))]

    #[test]
    fn mutated_openfoam_tables_never_panic(
        seed in prop::sample::select(&FOAM_SEEDS[..]),
        m in mutations(),
    ) {
        check_foam(apply_text(&fixture(seed), &m))?;
    }
}

proptest! {
    #![proptest_config(config(300))]

    /// The `case,x` mapping file over the fixtures' forceCoeffs cases.
    #[test]
    fn mutated_case_map_never_panics(m in mutations()) {
        let text = apply_text(&fixture("coefficients/map.csv"), &m);
        let what = excerpt(&text);
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("map.csv");
        std::fs::write(&file, &text).unwrap();
        let map = CaseMap::File(file);
        let outcome = guarded(&what, move || {
            let selection = FoamSelection { column: "CmYaw", last: 4 };
            read_openfoam(&fixtures().join("coefficients"), &map, &selection)
        })?;
        match outcome {
            Ok((data, cases)) => {
                check_data(&data).map_err(|m| TestCaseError::fail(format!("Ok but {m} on {what}")))?;
                prop_assert_eq!(cases.len(), data.x.len());
            }
            Err(e) => prop_assert!(!e.to_string().is_empty()),
        }
        drop(dir);
    }
}

// Focused tests: what the readers refuse, with the file and line.

#[test]
fn a_non_finite_coefficient_is_refused_with_file_line_and_column() {
    for (bad, what) in [
        ("inf", "is not a finite number"),
        ("1e400", "is not a finite number"),
        ("NaN", "is not a finite number"),
        ("x", "is not a number"),
    ] {
        let text = format!("beta_deg,cn\n0,0\n5,{bad}\n10,0.2\n");
        let err = parse_csv(Path::new("cn.csv"), &text, &CN).unwrap_err();
        assert_eq!(
            err.to_string(),
            format!("cn.csv:3: column `cn`: `{bad}` {what}")
        );
    }
}

#[test]
fn a_weight_that_is_not_positive_is_refused_with_its_line() {
    for bad in ["0", "-1"] {
        let text = format!("angle,Mz,w\n0,0,1\n5,0.1,{bad}\n");
        let err = parse_csv(Path::new("w.csv"), &text, &WEIGHTED).unwrap_err();
        assert_eq!(
            err.to_string(),
            format!("w.csv:3: column `w`: weight {bad} is not allowed: a weight must be > 0")
        );
    }
}

#[test]
fn a_csv_row_of_another_length_names_its_line() {
    let text = "# c\nbeta_deg,cn\n0,0\n5,0.1,7\n";
    let err = parse_csv(Path::new("cn.csv"), text, &CN).unwrap_err();
    assert_eq!(err.to_string(), "cn.csv:4: 3 fields where the header has 2");
    // Through the file reader, a file that is not UTF-8 is an I/O error with its name.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.csv");
    std::fs::write(&path, b"beta_deg,cn\n0,\xff\n").unwrap();
    let err = read_csv(&path, &CN).unwrap_err();
    assert!(matches!(err, AeroDataError::Io { .. }), "{err:?}");
    assert!(
        err.to_string().starts_with(&path.display().to_string()),
        "{err}"
    );
}

#[test]
fn a_non_finite_foam_value_is_refused_with_its_line() {
    let text = "# Time a (b c)\n1 2 (3 4)\n2 1e400 (3 4)\n";
    let err = parse_foam_table(Path::new("x.dat"), text).unwrap_err();
    assert_eq!(err.to_string(), "x.dat:3: `1e400` is not a finite number");
    let text = "# Time a\n1 2\n2 -inf\n";
    let err = parse_foam_table(Path::new("x.dat"), text).unwrap_err();
    assert_eq!(err.to_string(), "x.dat:3: `-inf` is not a finite number");
}

#[test]
fn the_mean_of_large_values_does_not_overflow() {
    // The sum of the last two overflows; their mean is 1.7e308.
    let text = "# Time a\n1 0\n2 1.7e308\n3 1.7e308\n";
    let table = parse_foam_table(Path::new("x.dat"), text).unwrap();
    let mean = table.mean_of_last(Path::new("x.dat"), "a", 2).unwrap();
    assert!((mean / 1.7e308 - 1.0).abs() < 1e-15, "{mean}");
}

#[test]
fn a_long_header_is_listed_shortly() {
    let names: Vec<String> = (0..100_000).map(|i| format!("c{i}")).collect();
    let text = format!("# Time {}\n", names.join(" "));
    let row = format!("1 {}\n", vec!["0"; 100_000].join(" "));
    let table = guarded("10^5 columns", move || {
        parse_foam_table(Path::new("x.dat"), &format!("{text}{row}")).unwrap()
    })
    .unwrap();
    let msg = table
        .mean_of_last(Path::new("x.dat"), "CmYaw", 1)
        .unwrap_err()
        .to_string();
    assert!(
        msg.starts_with("x.dat: no column `CmYaw`; the columns are Time, c0, c1,"),
        "{msg}"
    );
    assert!(msg.ends_with("c18 and 99981 more"), "{msg}");
}

#[test]
fn a_foam_line_of_ten_million_characters_is_read_in_linear_time() {
    let text = format!("# Time a\n1 {}x\n", "7".repeat(10_000_000));
    let err = guarded("a 10^7-character line", move || {
        parse_foam_table(Path::new("x.dat"), &text).unwrap_err()
    })
    .unwrap();
    assert_eq!(
        err.to_string(),
        format!("x.dat:2: `{}…` is not a number", "7".repeat(40))
    );
}

#[test]
fn case_values_must_be_finite() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("map.csv");
    std::fs::write(&file, "case,x\nrun_a,-30\nrun_b,NaN\n").unwrap();
    let err = map_cases(dir.path(), &CaseMap::File(file.clone())).unwrap_err();
    assert_eq!(
        err.to_string(),
        format!(
            "{}:3: column `x`: `NaN` is not a finite number",
            file.display()
        )
    );
    std::fs::write(&file, "case,x\nrun_a,-30,1\n").unwrap();
    let err = map_cases(dir.path(), &CaseMap::File(file.clone())).unwrap_err();
    assert_eq!(
        err.to_string(),
        format!("{}:2: 3 fields where the header has 2", file.display())
    );
    // A folder whose value is not finite is not a case of the pattern.
    for name in ["beta_inf", "beta_NaN", "beta_5", "beta_template"] {
        std::fs::create_dir(dir.path().join(name)).unwrap();
    }
    let cases = map_cases(dir.path(), &CaseMap::Pattern("beta_{x}".to_owned())).unwrap();
    assert_eq!(cases.len(), 1);
    assert_eq!(cases[0].1, 5.0);
}
