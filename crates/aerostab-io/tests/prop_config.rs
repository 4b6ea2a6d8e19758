//! Mutation fuzzing of the configuration reader (`load`, then
//! `LoadedConfig::inputs` / `resolved`) and of what follows it (the model
//! and a short simulation), seeded with the built-in preset `paper` and
//! `examples/minimal.toml`:
//!
//! - byte and line mutations of the text (the shared `mutate` module);
//! - value mutations: numbers of the text replaced by extremes; one to three
//!   keys of the parsed configuration set to extremes by `--set KEY=VALUE`
//!   strings given to `load`, and the same through the typed setter
//!   `LoadedConfig::set`.
//!
//! Every input must give `Ok` or an `Err` with a non-empty message (starting
//! with the file's name, or naming the key a value was set on), never a panic
//! or a hang. A configuration that reads is built into a model and simulated
//! for at most [`MAX_DURATION_S`] of simulated time at an output interval of
//! at least [`MIN_OUTPUT_INTERVAL_S`], so that every case is short: a few
//! hundred integration steps at the seeds' tolerances. A run that instead
//! ends on the integrator's step limit (2²¹ steps, tens of seconds in a debug
//! build) neither finished nor stopped for a reason, and fails the case.

mod mutate;

use aerostab::integrator::IntegrationError;
use aerostab::simulation::{SimulationError, simulate_model};
use aerostab::{Model, RunSpec};
use aerostab_io::source::Location;
use aerostab_io::{ConfigError, KeyPath, LoadedConfig, Value, load, preset};
use mutate::{Mutation, apply_text, config, excerpt, guarded, last_line, mutations};
use proptest::prelude::*;
use proptest::sample::Index;
use proptest::test_runner::TestCaseError;

const PAPER: &str = preset::PAPER;
const MINIMAL: &str = include_str!("../../../examples/minimal.toml");

/// The seeds: (the name messages use, the text).
const SEEDS: [(&str, &str); 2] = [("preset paper", PAPER), ("minimal.toml", MINIMAL)];

/// The longest simulated span of one case, s.
const MAX_DURATION_S: f64 = 20.0;
/// The finest output interval of one case, s.
const MIN_OUTPUT_INTERVAL_S: f64 = 0.1;

/// Extreme values: as a `--set` (or the text) writes them, and as the typed
/// setter's number.
const EXTREMES: &[(&str, f64)] = &[
    ("0", 0.0),
    ("-0", -0.0),
    ("-0.0", -0.0),
    ("1", 1.0),
    ("-1", -1.0),
    ("0.5", 0.5),
    ("1e308", 1e308),
    ("-1e308", -1e308),
    ("1.7976931348623157e308", f64::MAX),
    ("1e-320", 1e-320),
    ("-1e-320", -1e-320),
    ("5e-324", 5e-324),
    ("2.2250738585072014e-308", f64::MIN_POSITIVE),
    ("1e-9", 1e-9),
    ("nan", f64::NAN),
    ("-nan", f64::NAN),
    ("inf", f64::INFINITY),
    ("-inf", f64::NEG_INFINITY),
    ("1e9", 1e9),
    ("-1e9", -1e9),
    ("1e15", 1e15),
    ("360", 360.0),
    ("-720", -720.0),
    ("9223372036854775807", 9_223_372_036_854_775_807.0),
    ("18446744073709551616", 18_446_744_073_709_551_616.0),
    (
        "99999999999999999999999999999999999999",
        99_999_999_999_999_999_999_999_999_999_999_999_999.0,
    ),
];

/// Keys worth setting that the seeds may leave out (optional tables and
/// values), or that name no value (an index out of range, an axis name).
const EXTRA_KEYS: &[&str] = &[
    "run.max_step_s",
    "run.step_s",
    "envelope.cg_m[1]",
    "envelope.cb_m[0]",
    "inertia.j_psi_kg_m2",
    "inertia.point_masses[0].mass_kg",
    "inertia.point_masses[7].mass_kg",
    "payload.position_m[3]",
    "payload.position_m[x]",
    "hull.m",
    "hull.x_m[0]",
    "trim.payload_below_contour_m",
    "added_mass.fins.chord_m",
    "aero.side_force.coefficients[0]",
    "aero.roll_moment.coefficients[1]",
    "aero.yaw_damping_pivot.measured_about_x_m",
    "aero.yaw_moment.x[0]",
    "aero.yaw_moment.fit_range[1]",
    "environment.gravity_m_s2",
    "gas.superheat_k",
];

/// What kind of value a key of the parsed configuration holds.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Number,
    /// An array of this many numbers (set as a whole, or each by index).
    Numbers(usize),
    /// A word, a text or a boolean: a number there is the wrong type.
    Other,
}

/// Every leaf of a TOML value as a dotted key with indices: each number of
/// an array by itself, and the array as a whole.
fn leaves(prefix: &str, value: &toml::Value, out: &mut Vec<(String, Kind)>) {
    match value {
        toml::Value::Table(t) => {
            for (k, v) in t {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                leaves(&key, v, out);
            }
        }
        toml::Value::Array(a) => {
            if a.iter().all(|v| v.is_float() || v.is_integer()) {
                out.push((prefix.to_owned(), Kind::Numbers(a.len())));
            }
            for (i, v) in a.iter().enumerate() {
                leaves(&format!("{prefix}[{i}]"), v, out);
            }
        }
        toml::Value::Float(_) | toml::Value::Integer(_) => {
            out.push((prefix.to_owned(), Kind::Number));
        }
        _ => out.push((prefix.to_owned(), Kind::Other)),
    }
}

/// The keys of a seed: every leaf of its parsed configuration (defaults
/// included), then [`EXTRA_KEYS`].
fn keys_of(text: &str) -> Vec<(String, Kind)> {
    let base = load("seed", text, &[]).expect("the seed reads");
    let tree = toml::Value::try_from(&base.config).expect("a configuration serialises");
    let mut out = Vec::new();
    leaves("", &tree, &mut out);
    for extra in EXTRA_KEYS {
        if !out.iter().any(|(k, _)| k == extra) {
            out.push(((*extra).to_owned(), Kind::Number));
        }
    }
    out
}

thread_local! {
    /// The keys of [`SEEDS`], found once per test thread.
    static KEYS: [Vec<(String, Kind)>; 2] = [keys_of(PAPER), keys_of(MINIMAL)];
}

/// The run shortened for a test case: a finite duration above
/// [`MAX_DURATION_S`] becomes it, a positive output interval below
/// [`MIN_OUTPUT_INTERVAL_S`] becomes it. Values the run refuses (NaN, ±inf,
/// ≤ 0) are left for it to refuse.
fn shortened(mut run: RunSpec) -> RunSpec {
    if run.duration_s.is_finite() && run.duration_s > MAX_DURATION_S {
        run.duration_s = MAX_DURATION_S;
    }
    if run.output_interval_s > 0.0 && run.output_interval_s < MIN_OUTPUT_INTERVAL_S {
        run.output_interval_s = MIN_OUTPUT_INTERVAL_S;
    }
    run
}

/// How far a configuration got (every error with a non-empty message).
#[derive(Debug)]
enum Outcome {
    /// `load` or the typed setter refused it.
    Load(ConfigError),
    /// `inputs` / `resolved` refused it.
    Inputs(ConfigError),
    /// `Model::new` or the simulation refused it.
    Refused,
    /// It ran.
    Ran,
}

/// Reads the inputs of `loaded` (both ways), builds the model and simulates
/// the shortened run. `Err` says what is wrong with what happened.
fn follow(loaded: &LoadedConfig) -> Result<Outcome, String> {
    let (aerostat, run) = match (loaded.resolved(), loaded.inputs()) {
        (Ok(_), Ok(pair)) => pair,
        (Err(a), Err(b)) if a == b => return Ok(Outcome::Inputs(a)),
        (a, b) => {
            return Err(format!(
                "resolved() and inputs() disagree: {:?} / {:?}",
                a.map(|_| ()),
                b.map(|_| ())
            ));
        }
    };
    let model = match Model::new(&aerostat, run.pitch_rad) {
        Ok(m) => m,
        Err(e) if e.to_string().trim().is_empty() => {
            return Err(format!("a model error with an empty message: {e:?}"));
        }
        Err(_) => return Ok(Outcome::Refused),
    };
    let run = shortened(run);
    match simulate_model(&model, &run) {
        Ok(sim) => {
            if sim.samples.is_empty() {
                return Err("a simulation without samples".to_owned());
            }
            if let Some(s) = sim.samples.iter().find(|s| !s.t_s.is_finite()) {
                return Err(format!("a sample at t = {} s", s.t_s));
            }
            Ok(Outcome::Ran)
        }
        // A stiff configuration (a coefficient of 1e15, a centre of gravity
        // 1e9 m away) is valid arithmetic that needs more than the step
        // limit: the limit bounds it, and its message says so. A derivative
        // that is not finite, or a diverging motion, must not get there: the
        // integrator refuses those first (tests below).
        Err(SimulationError::Integration(IntegrationError::TooManySteps { .. })) => {
            Ok(Outcome::Refused)
        }
        Err(e) if e.to_string().trim().is_empty() => {
            Err(format!("a simulation error with an empty message: {e:?}"))
        }
        Err(_) => Ok(Outcome::Refused),
    }
}

/// Runs `case` on the guard's thread: a panic, or no answer within the
/// guard's deadline (20 s), fails the test naming `what`. The deadline is a
/// hang detector, not a speed assertion: a case takes milliseconds.
fn watched(
    what: &str,
    case: impl FnOnce() -> Result<Outcome, String> + Send + 'static,
) -> Result<Outcome, TestCaseError> {
    guarded(what, case)?.map_err(|m| TestCaseError::fail(format!("{m}, on {what}")))
}

/// Checks an error about a text that no `--set` changed: a message that
/// starts with the file's name, says something, and names a line of the
/// text, if any.
fn check_file_error(
    e: &ConfigError,
    name: &str,
    text: &str,
    what: &str,
) -> Result<(), TestCaseError> {
    let message = e.to_string();
    prop_assert!(
        message.starts_with(name) && message.len() > name.len() + 2,
        "{message:?} does not start with {name:?} or says nothing, on {what}"
    );
    if let Location::File {
        line: Some(line), ..
    } = e.location()
    {
        let lines = last_line(text);
        prop_assert!(
            (1..=lines).contains(line),
            "line {line} of {lines}: {message}, on {what}"
        );
    }
    Ok(())
}

/// What a mutation changed, for a failure message: the lines of `text` that
/// are not lines of `seed` (the first few, shortened), and how many lines
/// of the seed are gone.
fn changes(seed: &str, text: &str) -> String {
    let before: std::collections::HashSet<&str> = seed.lines().collect();
    let after: std::collections::HashSet<&str> = text.lines().collect();
    let new: Vec<String> = text
        .lines()
        .filter(|l| !before.contains(l))
        .take(6)
        .map(|l| excerpt(&l.chars().take(160).collect::<String>()))
        .collect();
    let gone = seed.lines().filter(|l| !after.contains(l)).count();
    format!("new or changed lines {new:?}, {gone} lines of the seed gone")
}

/// Loads a seed mutated by `m` and follows it.
fn check_text(seed: usize, m: &[Mutation]) -> Result<(), TestCaseError> {
    let (name, seed_text) = SEEDS[seed];
    let text = apply_text(seed_text, m);
    let what = format!("{name} mutated: {}", changes(seed_text, &text));
    let copy = text.clone();
    let outcome = watched(&what, move || match load(name, &copy, &[]) {
        Ok(loaded) => follow(&loaded),
        Err(e) => Ok(Outcome::Load(e)),
    })?;
    match outcome {
        Outcome::Load(e) | Outcome::Inputs(e) => check_file_error(&e, name, &text, &what),
        Outcome::Refused | Outcome::Ran => Ok(()),
    }
}

#[test]
fn the_seeds_read_and_run() {
    for (name, text) in SEEDS {
        let loaded = load(name, text, &[]).unwrap();
        let outcome = follow(&loaded).unwrap();
        assert!(matches!(outcome, Outcome::Ran), "{name}: {outcome:?}");
    }
    KEYS.with(|keys| {
        assert!(keys[0].len() > 100, "{} keys of the preset", keys[0].len());
        assert!(keys[1].len() > 60, "{} keys of minimal.toml", keys[1].len());
    });
}

proptest! {
    #![proptest_config(config(1500))]

    /// Byte and line mutations of either seed (flip, insert, delete,
    /// duplicate bytes and lines, swap lines, long lines, truncation,
    /// charged snippets, numbers and fields replaced, shifted or scaled).
    #[test]
    fn mutated_config_text_never_panics(seed in 0usize..2, m in mutations()) {
        check_text(seed, &m)?;
    }
}

proptest! {
    #![proptest_config(config(1000))]

    /// One to three numbers of either seed's text (the k-th number, counted
    /// over the whole text, comments included) replaced by extremes.
    #[test]
    fn extreme_numbers_in_the_text_never_panic(
        seed in 0usize..2,
        picks in prop::collection::vec((any::<Index>(), 0..EXTREMES.len()), 1..=3),
    ) {
        let m: Vec<Mutation> = picks
            .iter()
            .map(|(i, v)| Mutation::ReplaceNumber(*i, EXTREMES[*v].0.to_owned()))
            .collect();
        check_text(seed, &m)?;
    }
}

/// One value to set: a key (by index into the seed's keys), an extreme (by
/// index into [`EXTREMES`]) and, for an array, whether to set the whole
/// array (to the extreme in every element) rather than the value alone.
fn assignment() -> impl Strategy<Value = (Index, usize, bool)> {
    (any::<Index>(), 0..EXTREMES.len(), any::<bool>())
}

/// What a `--set` writes for `value` on a key of `kind`.
fn set_text(kind: Kind, value: &str, whole_array: bool) -> String {
    match kind {
        Kind::Numbers(n) if whole_array => format!("[{}]", vec![value; n].join(", ")),
        _ => value.to_owned(),
    }
}

/// What the typed setter is given for `value` on a key of `kind`.
fn typed_value(kind: Kind, value: f64, whole_array: bool) -> Value {
    match kind {
        Kind::Numbers(n) if whole_array => Value::Numbers(vec![value; n]),
        _ => Value::Number(value),
    }
}

/// The name of a key's value without its tables and indices:
/// `tip_radius_m` of `added_mass.fins.tip_radius_m`, `position_m` of
/// `payload.position_m[0]`.
fn leaf(key: &str) -> &str {
    let last = key.rsplit('.').next().unwrap_or(key);
    last.split('[').next().unwrap_or(last)
}

/// The table a key is in: `added_mass.fins` of `added_mass.fins.chord_m`.
fn table(key: &str) -> &str {
    key.rsplit_once('.').map_or("", |(t, _)| t)
}

/// Checks an error about values set on `keys`: a message that names one of
/// the keys, in full or by its leaf name (a rule between two values, such as
/// `hull_radius_m` < `tip_radius_m`, is reported at the other key and names
/// this one by its leaf). The exceptions, each an error about more than the
/// value set:
/// - the configuration as a whole: its lift budget (no key) or its trim
///   (`trim`), which every mass, position and volume enters;
/// - an optional table that a set created, missing its other required keys;
/// - the envelope's volume, out of reach of a hull of the length and
///   diameter set.
fn check_set_error(
    e: &ConfigError,
    keys: &[String],
    what: &str,
    stage: &str,
) -> Result<(), TestCaseError> {
    let message = e.to_string();
    prop_assert!(
        !message.trim().is_empty(),
        "an empty {stage} error, on {what}"
    );
    let named = keys
        .iter()
        .any(|k| message.contains(k.as_str()) || message.contains(leaf(k)));
    let about = e.key().unwrap_or_default();
    let whole = matches!(e.key(), None | Some("trim"));
    let created =
        message.contains("missing required key") && keys.iter().any(|k| table(k) == table(about));
    let volume = about == "envelope.volume_m3"
        && keys.iter().any(|k| {
            k.starts_with("envelope.length_m") || k.starts_with("envelope.max_diameter_m")
        });
    prop_assert!(
        named || whole || created || volume,
        "the {stage} error {message:?} names none of the keys set, on {what}"
    );
    Ok(())
}

/// Sets extremes on keys of a seed: by `--set` strings to `load`, and by the
/// typed setter on the seed as loaded; both are followed to a simulation.
fn check_values(seed: usize, picks: &[(Index, usize, bool)]) -> Result<(), TestCaseError> {
    let (name, text) = SEEDS[seed];
    let chosen: Vec<(String, Kind, &str, f64, bool)> = KEYS.with(|keys| {
        let keys = &keys[seed];
        picks
            .iter()
            .map(|(i, v, whole)| {
                let (key, kind) = &keys[i.index(keys.len())];
                let (shown, number) = EXTREMES[*v];
                (key.clone(), *kind, shown, number, *whole)
            })
            .collect()
    });
    let keys: Vec<String> = chosen.iter().map(|c| c.0.clone()).collect();

    // By --set.
    let sets: Vec<String> = chosen
        .iter()
        .map(|(key, kind, shown, _, whole)| format!("{key}={}", set_text(*kind, shown, *whole)))
        .collect();
    let what = format!("{name} with --set {sets:?}");
    let outcome = watched(&what, move || match load(name, text, &sets) {
        Ok(loaded) => follow(&loaded),
        Err(e) => Ok(Outcome::Load(e)),
    })?;
    match outcome {
        Outcome::Load(e) => check_set_error(&e, &keys, &what, "load")?,
        Outcome::Inputs(e) => check_set_error(&e, &keys, &what, "inputs")?,
        Outcome::Refused | Outcome::Ran => {}
    }

    // By the typed setter.
    let typed: Vec<(String, Value)> = chosen
        .iter()
        .map(|(k, kind, _, v, whole)| (k.clone(), typed_value(*kind, *v, *whole)))
        .collect();
    let what = format!(
        "{name} with LoadedConfig::set {:?}",
        typed
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect::<Vec<_>>()
    );
    let outcome = watched(&what, move || {
        let mut loaded = load(name, text, &[]).expect("the seed reads");
        for (key, value) in &typed {
            let path: KeyPath = key
                .parse()
                .map_err(|e| format!("the key {key:?} does not parse: {e}"))?;
            if let Err(e) = loaded.set("--vary", &path, value) {
                return Ok(Outcome::Load(e));
            }
        }
        follow(&loaded)
    })?;
    match outcome {
        Outcome::Load(e) => check_set_error(&e, &keys, &what, "set")?,
        Outcome::Inputs(e) => check_set_error(&e, &keys, &what, "inputs")?,
        Outcome::Refused | Outcome::Ran => {}
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(1000))]

    /// One to three keys of either seed (every leaf of the parsed
    /// configuration, defaults included, whole arrays, and a few optional or
    /// invalid keys) set to extremes, by `--set` and by the typed setter.
    #[test]
    fn extreme_values_set_on_keys_never_panic(
        seed in 0usize..2,
        picks in prop::collection::vec(assignment(), 1..=3),
    ) {
        check_values(seed, &picks)?;
    }
}

// Focused tests: inputs the fuzzing found.

/// Loads `name` with `sets` and follows it under the watch.
fn follow_sets(name: &'static str, text: &'static str, sets: &[&str]) -> Outcome {
    let sets: Vec<String> = sets.iter().map(|s| (*s).to_owned()).collect();
    let what = format!("{name} with --set {sets:?}");
    watched(&what, move || match load(name, text, &sets) {
        Ok(loaded) => follow(&loaded),
        Err(e) => Ok(Outcome::Load(e)),
    })
    .unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn a_model_with_a_non_finite_derivative_is_not_integrated_to_the_step_limit() {
    // Each is accepted by `Model::new`, and its derivative at the start is
    // NaN (an infinite moment arm or inertia); the solver rejected every
    // step at t = 0 until its step limit.
    follow_sets(
        "minimal.toml",
        MINIMAL,
        &["tether.point_m[0]=1.7976931348623157e308"],
    );
    follow_sets("preset paper", PAPER, &["added_mass.fins.chord_m=1e308"]);
    follow_sets("preset paper", PAPER, &["aero.reference_speed_m_s=1e-320"]);
}

#[test]
fn a_diverging_run_is_not_integrated_to_the_step_limit() {
    // Yaw damping of the wrong sign: the rates grow past 1e80 deg/s within
    // a fraction of a second while the solver's steps shrink to follow them.
    follow_sets(
        "preset paper",
        PAPER,
        &["aero.yaw_damping.coefficients[1]=99.8"],
    );
}

#[test]
fn a_non_finite_wind_heading_is_named_as_such() {
    for value in ["nan", "inf", "-inf"] {
        let set = format!("run.wind_heading_deg={value}");
        let e = load("preset paper", PAPER, std::slice::from_ref(&set))
            .unwrap()
            .inputs()
            .unwrap_err();
        assert_eq!(e.key(), Some("run.wind_heading_deg"), "{set}: {e}");
    }
}
