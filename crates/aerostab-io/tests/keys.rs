//! The typed setter agrees with `--set`: every number of the preset set
//! either way gives the same configuration, and a bad key or value is
//! named the way `--set` names it.

use aerostab_io::{KeyPath, Value, load, preset};

/// Every numeric leaf of a TOML value, as a dotted key with indices.
fn numeric_keys(prefix: &str, value: &toml::Value, out: &mut Vec<(String, f64)>) {
    match value {
        toml::Value::Table(t) => {
            for (k, v) in t {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                numeric_keys(&key, v, out);
            }
        }
        toml::Value::Array(a) => {
            for (i, v) in a.iter().enumerate() {
                numeric_keys(&format!("{prefix}[{i}]"), v, out);
            }
        }
        toml::Value::Float(x) => out.push((prefix.to_owned(), *x)),
        toml::Value::Integer(i) => out.push((prefix.to_owned(), *i as f64)),
        _ => {}
    }
}

#[test]
fn every_number_of_the_preset_sets_as_with_set() {
    let base = load("preset paper", preset::PAPER, &[]).unwrap();
    let tree = toml::Value::try_from(&base.config).unwrap();
    let mut keys = Vec::new();
    numeric_keys("", &tree, &mut keys);
    // The preset has well over a hundred numbers (coefficients, positions, inertia).
    assert!(keys.len() > 60, "{} numeric keys", keys.len());
    for (key, v) in keys {
        // A value no default equals, so that a setter writing nowhere would show.
        let new = 1.5 * v + 0.25;
        let text_way = load("preset paper", preset::PAPER, &[format!("{key}={new}")])
            .unwrap()
            .config;
        let mut typed = base.clone();
        typed
            .set(
                "--vary",
                &key.parse::<KeyPath>().unwrap(),
                &Value::Number(new),
            )
            .unwrap_or_else(|e| panic!("{key}: {e}"));
        assert_eq!(typed.config, text_way, "{key}");
        assert_ne!(typed.config, base.config, "{key} was not set");
    }
}

#[test]
fn an_optional_table_is_created_as_set_creates_it() {
    // `run.max_step_s` is absent in the preset: --set writes it; so does the setter.
    let base = load("preset paper", preset::PAPER, &[]).unwrap();
    let text_way = load(
        "preset paper",
        preset::PAPER,
        &["run.max_step_s=0.5".into()],
    )
    .unwrap()
    .config;
    let mut typed = base.clone();
    typed
        .set(
            "--vary",
            &"run.max_step_s".parse().unwrap(),
            &Value::Number(0.5),
        )
        .unwrap();
    assert_eq!(typed.config, text_way);
}

#[test]
fn bad_keys_and_values_are_located_at_their_option() {
    let base = load("preset paper", preset::PAPER, &[]).unwrap();
    let err = |key: &str, value: Value| {
        let mut c = base.clone();
        c.set("--vary", &key.parse().unwrap(), &value)
            .unwrap_err()
            .to_string()
    };
    let e = err("payload.mas_kg", Value::Number(1.0));
    assert_eq!(
        e,
        "--vary payload.mas_kg=1: key `payload.mas_kg`: unknown key; allowed here: `mass_kg` or `position_m`"
    );
    let e = err("run.method", Value::Number(3.0));
    assert!(
        e.starts_with("--vary run.method=3: key `run.method`: expected a word in quotes"),
        "{e}"
    );
    let e = err("payload.position_m[3]", Value::Number(1.0));
    assert!(
        e.ends_with("`payload.position_m` has 3 elements; index 3 is out of range"),
        "{e}"
    );
    let e = err("payload.mass_kg.x", Value::Number(1.0));
    assert!(
        e.contains("`payload.mass_kg` is a value, not a table"),
        "{e}"
    );

    // A value the schema takes but the model refuses is named at the option, as with --set.
    let mut c = base.clone();
    c.set(
        "--vary",
        &"payload.mass_kg".parse().unwrap(),
        &Value::Number(-5.0),
    )
    .unwrap();
    let e = c.inputs().unwrap_err().to_string();
    assert!(
        e.starts_with("--vary payload.mass_kg=-5: key `payload.mass_kg`:"),
        "{e}"
    );
}
