//! Fuzzing of the option parsers: `Axis::parse` (`--vary KEY=SPEC`: lists
//! `1,2,3`, ranges `a:b:step`, `linspace(a,b,n)`), `Bounds::parse`
//! (`KEY=MIN:MAX`), `KeyPath` and `load` with `--set KEY=VALUE` strings.
//! Inputs are random strings, soups of the grammar's tokens and mutations
//! of valid arguments (huge counts and ranges, nested brackets, unicode,
//! empty parts, deep nesting). Each must give `Ok` or an `Err` with a
//! message, never a panic, a hang or an allocation beyond what it
//! describes: an axis holds at most `MAX_AXIS_VALUES` values, all finite,
//! and bounds are finite with MIN < MAX.

mod mutate;

use aerostab_io::source::Location;
use aerostab_io::sweep::{Axis, Bounds, MAX_AXIS_VALUES, parse_values};
use aerostab_io::{KeyPath, load, preset};
use mutate::{apply_text, config, excerpt, guarded, mutations};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

/// Keys as the options take them, and keys that are not quite keys.
const KEYS: &[&str] = &[
    "tether.length_m",
    "payload.mass_kg",
    "payload.position_m[0]",
    "payload.position_m[2]",
    "payload.position_m[x]",
    "inertia.point_masses[0].mass_kg",
    "inertia.point_masses[0].position_m[1]",
    "run.wind_speed_m_s",
    "a",
    "a-b_c.d9",
    "a[0][1][2]",
    "a[[0]]",
    "a[0]]",
    "a]0[",
    "a[",
    "a[]",
    "a[ 0 ]",
    "a[+1]",
    "a[-1]",
    "a[0x1]",
    "a[99999999999999999999999]",
    "a[18446744073709551615]",
    "a[18446744073709551616]",
    "a[٣]",
    "a[１]",
    "é",
    "ψ.φ",
    "a.",
    ".a",
    "a..b",
    "",
    " ",
    " a ",
    "a b",
    "a\u{0}",
    "[0]",
    "a.[0]",
    "a[0]b",
    "a[0].b",
    "a=b",
];

/// Numbers, near-numbers and non-numbers for the parts of a SPEC.
const NUMBERS: &[&str] = &[
    "0",
    "1",
    "-1",
    "2.5",
    "0.1",
    "-0",
    "+3",
    ".5",
    "5.",
    "1e300",
    "-1e300",
    "1e-300",
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "1e309",
    "5e-324",
    "1e-320",
    "nan",
    "NaN",
    "inf",
    "-inf",
    "infinity",
    "1_000",
    "0x10",
    "1e",
    "--1",
    "+",
    "-",
    ".",
    "",
    " ",
    " 7 ",
    "\t2",
    "٣",
    "１",
    "−1",
    "1.0000000000000002",
    "0.30000000000000004",
    "123456789.123456789",
    "9007199254740993",
    "9999999",
    "10000000",
    "10000001",
    "4294967296",
    "100000000000",
    "18446744073709551615",
    "18446744073709551616",
    "99999999999999999999999999999999999999",
];

/// Counts for `linspace`: small ones mostly, the limit and past it.
const COUNTS: &[&str] = &[
    "0",
    "1",
    "2",
    "3",
    "10",
    "1000",
    "-1",
    "+5",
    "1.5",
    "1e3",
    "",
    " 4 ",
    "10000001",
    "100000000000",
    "18446744073709551615",
    "18446744073709551616",
    "99999999999999999999999999999999999999",
];

/// Pieces of the SPEC grammar and things around it.
const SPEC_TOKENS: &[&str] = &[
    "linspace",
    "linspace(",
    "(",
    ")",
    "((",
    "))",
    ",",
    ",,",
    ":",
    "::",
    "=",
    "[",
    "]",
    "{",
    "}",
    " ",
    "\t",
    "\n",
    "0",
    "1",
    "-1",
    "1e300",
    "1e-300",
    "nan",
    "inf",
    "e",
    ".",
    "-",
    "+",
    "é",
    "\u{feff}",
    "\u{0}",
    "\"",
    "#",
    "LINSPACE",
    "linspace (",
];

/// Valid `--vary` arguments, the seeds of the mutations.
const VALID_AXES: &[&str] = &[
    "tether.length_m=100:500:50",
    "payload.position_m[0]=-1,-2,-3",
    "run.wind_speed_m_s=linspace(2,20,10)",
    "a=0:1:0.1",
    "a.b[2]=10:-10:-2.5",
    "x=linspace(0,1,100000)",
    "x=1e300,-1e300,5e-324",
    "x=0:1:0.3",
];

/// Valid `KEY=MIN:MAX` arguments.
const VALID_BOUNDS: &[&str] = &[
    "payload.position_m[0]=-7:-1",
    "payload.mass_kg=100:400",
    "aero.yaw_damping.coefficients[1]=-1e-3:1e-3",
    "a=-1e308:1e308",
];

/// Deeply nested or repeated shapes.
const DEEP: &[(&str, &str)] = &[
    ("[", "]"),
    ("(", ")"),
    ("linspace(", ")"),
    ("{a=", "}"),
    ("[[", "]]"),
    ("a.", ""),
    ("[0]", ""),
    ("0,", "0"),
    ("0:", "0"),
];

fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        6 => prop::sample::select(NUMBERS).prop_map(str::to_owned),
        1 => any::<f64>().prop_map(|v| v.to_string()),
        1 => any::<i64>().prop_map(|v| v.to_string()),
        1 => (1usize..400).prop_map(|n| "9".repeat(n)),
    ]
}

fn key() -> impl Strategy<Value = String> {
    prop_oneof![
        6 => prop::sample::select(KEYS).prop_map(str::to_owned),
        1 => "[a-z_\\-\\[\\]0-9xyz.]{0,24}",
        1 => "\\PC{0,16}",
    ]
}

/// A SPEC: a list, a range, a `linspace`, a soup of tokens, or random text.
fn spec() -> impl Strategy<Value = String> {
    prop_oneof![
        3 => prop::collection::vec(number(), 0..6).prop_map(|v| v.join(",")),
        3 => prop::collection::vec(number(), 1..5).prop_map(|v| v.join(":")),
        3 => (number(), number(), prop::sample::select(COUNTS), any::<bool>(), any::<bool>())
            .prop_map(|(a, b, n, open, close)| format!(
                "{}{a},{b},{n}{}",
                if open { "linspace(" } else { "linspace (" },
                if close { ")" } else { "" },
            )),
        2 => prop::collection::vec(prop::sample::select(SPEC_TOKENS), 0..24)
            .prop_map(|t| t.concat()),
        1 => "\\PC{0,40}",
    ]
}

/// A deeply nested shape, up to `levels` levels.
fn deep(levels: usize) -> impl Strategy<Value = String> {
    (prop::sample::select(DEEP), 1..levels, any::<bool>()).prop_map(|((open, close), n, closed)| {
        let close = if closed {
            close.repeat(n)
        } else {
            String::new()
        };
        format!("{}0{close}", open.repeat(n))
    })
}

/// A `--vary` argument.
fn axis_arg() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => (key(), spec()).prop_map(|(k, s)| format!("{k}={s}")),
        3 => (prop::sample::select(VALID_AXES), mutations())
            .prop_map(|(seed, m)| apply_text(seed, &m)),
        1 => deep(3000).prop_map(|s| format!("a={s}")),
        1 => "\\PC{0,60}",
    ]
}

/// Checks what `Axis::parse(arg)` gives.
fn check_axis(arg: String) -> Result<(), TestCaseError> {
    let what = excerpt(&arg);
    let (outcome, values) = {
        let arg = arg.clone();
        guarded(&what, move || {
            let spec = arg.split_once('=').map(|(_, s)| s.to_owned());
            (Axis::parse(&arg), spec.map(|s| parse_values(&s)))
        })?
    };
    match outcome {
        Ok(axis) => {
            prop_assert!(
                !axis.is_empty() && axis.len() <= MAX_AXIS_VALUES,
                "an axis of {} values from {what}",
                axis.len()
            );
            if let Some(v) = axis.values().iter().find(|v| !v.is_finite()) {
                prop_assert!(
                    false,
                    "the value {v} (of {}) is not finite, from {what}",
                    axis.len()
                );
            }
            let (key, spec) = arg.split_once('=').expect("an axis has a `=`");
            prop_assert_eq!(axis.key(), key.trim(), "the key of {}", what);
            prop_assert_eq!(axis.spec(), spec.trim(), "the SPEC of {}", what);
            prop_assert_eq!(
                values.map(|v| v.map(|v| v.len())),
                Some(Ok(axis.len())),
                "parse_values disagrees on {}",
                what
            );
        }
        Err(e) => {
            let message = e.to_string();
            prop_assert!(
                message.starts_with("invalid --vary `"),
                "{message:?} on {what}"
            );
            prop_assert!(
                message.len() > "invalid --vary ``: ".len() + arg.len(),
                "{message:?} says nothing, on {what}"
            );
        }
    }
    Ok(())
}

/// A `KEY=MIN:MAX` argument.
fn bounds_arg() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => (key(), number(), number()).prop_map(|(k, a, b)| format!("{k}={a}:{b}")),
        2 => (key(), spec()).prop_map(|(k, s)| format!("{k}={s}")),
        3 => (prop::sample::select(VALID_BOUNDS), mutations())
            .prop_map(|(seed, m)| apply_text(seed, &m)),
        1 => "\\PC{0,60}",
    ]
}

fn check_bounds(flag: &'static str, arg: String) -> Result<(), TestCaseError> {
    let what = excerpt(&arg);
    let outcome = {
        let arg = arg.clone();
        guarded(&what, move || Bounds::parse(flag, &arg))?
    };
    match outcome {
        Ok(b) => {
            prop_assert!(
                b.lo.is_finite() && b.hi.is_finite() && b.lo < b.hi,
                "bounds {} .. {} from {}",
                b.lo,
                b.hi,
                what
            );
            let (key, _) = arg.split_once('=').expect("bounds have a `=`");
            prop_assert_eq!(b.key.as_str(), key.trim(), "the key of {}", what);
        }
        Err(e) => {
            let message = e.to_string();
            prop_assert!(
                message.starts_with(&format!("invalid {flag} `")),
                "{message:?} on {what}"
            );
            prop_assert!(
                message.len() > flag.len() + arg.len() + 14,
                "{message:?} says nothing, on {what}"
            );
        }
    }
    Ok(())
}

/// A text to parse as a key path.
fn key_path_text() -> impl Strategy<Value = String> {
    prop_oneof![
        3 => key(),
        2 => prop::collection::vec(key(), 1..4).prop_map(|k| k.join(".")),
        2 => (prop::sample::select(KEYS), mutations()).prop_map(|(seed, m)| apply_text(seed, &m)),
        1 => deep(3000),
        1 => "\\PC{0,40}",
    ]
}

fn check_key_path(text: String) -> Result<(), TestCaseError> {
    let what = excerpt(&text);
    let outcome = {
        let text = text.clone();
        guarded(&what, move || text.parse::<KeyPath>())?
    };
    match outcome {
        Ok(path) => {
            prop_assert_eq!(path.as_str(), text.as_str());
            prop_assert_eq!(path.to_string(), text.clone());
            let segments = path.segments();
            prop_assert!(
                matches!(segments.first(), Some(aerostab_io::keys::Segment::Key(_))),
                "{segments:?} from {what}"
            );
            for s in segments {
                if let aerostab_io::keys::Segment::Key(k) = s {
                    prop_assert!(
                        !k.is_empty()
                            && k.chars()
                                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-'),
                        "segment {k:?} from {what}"
                    );
                }
            }
            // The segments written out again read as the same segments.
            let mut again = String::new();
            for s in segments {
                match s {
                    aerostab_io::keys::Segment::Key(k) if again.is_empty() => again.push_str(k),
                    aerostab_io::keys::Segment::Key(k) => {
                        again.push('.');
                        again.push_str(k);
                    }
                    aerostab_io::keys::Segment::Index(i) => again.push_str(&format!("[{i}]")),
                }
            }
            let reparsed = again.parse::<KeyPath>();
            prop_assert!(
                reparsed.as_ref().is_ok_and(|p| p.segments() == segments),
                "{again:?} (from {what}) reads as {reparsed:?}"
            );
        }
        Err(e) => {
            let message = e.to_string();
            prop_assert!(!message.trim().is_empty(), "an empty message on {what}");
        }
    }
    Ok(())
}

/// Values a `--set` may give.
const SET_VALUES: &[&str] = &[
    "1",
    "-0",
    "250",
    "1e308",
    "-1e308",
    "1e309",
    "nan",
    "inf",
    "-inf",
    "1e-320",
    "99999999999999999999999",
    "true",
    "\"rk4\"",
    "rk4",
    "'x'",
    "\"\"",
    "\"",
    "'''",
    "\"\"\"",
    "[1, 2, 3]",
    "[1, 2]",
    "[]",
    "[[1]]",
    "[\"a\"]",
    "{}",
    "{a = 1}",
    "{mass_kg = 1}",
    "1979-05-27T07:32:00Z",
    "00:00:00",
    "1 # comment",
    "1\n[x]",
    "1\nb = 2",
    "# only",
    "",
    " ",
    "=",
    "==",
    "é",
    "\u{0}",
    "\u{feff}1",
];

/// Valid `--set` assignments, the seeds of the mutations.
const VALID_SETS: &[&str] = &[
    "payload.mass_kg=250",
    "payload.position_m[0]=-3",
    "payload.position_m=[-1, -5, 0]",
    "inertia.point_masses[0].mass_kg=5",
    "inertia.point_masses[0].position_m[2]=0.5",
    "run.method=\"rk4\"",
    "run.max_step_s=0.5",
    "aero.yaw_moment.coefficients[1]=-0.02",
    "aero.out_of_range=\"clamp\"",
    "environment.altitude_m=1000",
    "hull.profile=\"ellipsoid\"",
];

/// A `--set` string.
fn set_arg() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => (key(), prop::sample::select(SET_VALUES)).prop_map(|(k, v)| format!("{k}={v}")),
        2 => (prop::sample::select(KEYS), number()).prop_map(|(k, v)| format!("{k}={v}")),
        3 => (prop::sample::select(VALID_SETS), mutations())
            .prop_map(|(seed, m)| apply_text(seed, &m)),
        1 => deep(3000).prop_map(|s| format!("payload.mass_kg={s}")),
        // Up to a few hundred levels: a dotted key of n parts costs O(n²)
        // (see `a_long_dotted_set_key_does_not_grow_the_text_quadratically`).
        1 => deep(300).prop_map(|s| format!("{s}=1")),
        1 => "\\PC{0,60}",
    ]
}

/// Loads the preset with `sets` (and reads its inputs when it loads).
fn check_sets(sets: Vec<String>) -> Result<(), TestCaseError> {
    let what = format!(
        "--set {}",
        sets.iter()
            .map(|s| excerpt(s))
            .collect::<Vec<_>>()
            .join(" --set ")
    );
    let outcome = {
        let sets = sets.clone();
        guarded(&what, move || {
            load("preset paper", preset::PAPER, &sets).map(|loaded| loaded.inputs().map(|_| ()))
        })?
    };
    let error = match outcome {
        Ok(Ok(())) => return Ok(()),
        Ok(Err(e)) | Err(e) => e,
    };
    let message = error.to_string();
    prop_assert!(!message.trim().is_empty(), "an empty message on {what}");
    match error.location() {
        Location::Set { assignment } => {
            // Located at a --set: one of those given (as given, or its key
            // and value as read).
            let key = assignment.split('=').next().unwrap_or_default();
            prop_assert!(
                sets.iter()
                    .any(|s| s == assignment
                        || s.split_once('=').is_some_and(|(k, _)| k.trim() == key)),
                "{message:?} is located at a --set not given, on {what}"
            );
        }
        Location::File { name, .. } => {
            prop_assert_eq!(name.as_str(), "preset paper", "{} on {}", message, what);
        }
        Location::Override { .. } => {
            prop_assert!(false, "{message:?} is located at an override, on {what}");
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(3000))]

    /// `Axis::parse` of generated, mutated, nested and random arguments.
    #[test]
    fn axis_parse_never_panics_and_stays_bounded(arg in axis_arg()) {
        check_axis(arg)?;
    }
}

proptest! {
    #![proptest_config(config(3000))]

    /// `Bounds::parse`: every `Ok` is finite with MIN < MAX.
    #[test]
    fn bounds_parse_never_panics_and_is_an_interval(
        flag in prop::sample::select(&["--vary", "--bounds", "--boundary"][..]),
        arg in bounds_arg(),
    ) {
        check_bounds(flag, arg)?;
    }
}

proptest! {
    #![proptest_config(config(3000))]

    /// `KeyPath` parsing: an `Ok` keeps its text and reads back the same.
    #[test]
    fn key_path_parse_never_panics(text in key_path_text()) {
        check_key_path(text)?;
    }
}

proptest! {
    #![proptest_config(config(3000))]

    /// `load` of the preset with one to three `--set` strings.
    #[test]
    fn load_with_arbitrary_sets_never_panics(sets in prop::collection::vec(set_arg(), 1..=3)) {
        check_sets(sets)?;
    }
}

// Focused tests at the limits.

#[test]
fn the_valid_seeds_parse() {
    for arg in VALID_AXES {
        Axis::parse(arg).unwrap_or_else(|e| panic!("{arg}: {e}"));
    }
    for arg in VALID_BOUNDS {
        Bounds::parse("--bounds", arg).unwrap_or_else(|e| panic!("{arg}: {e}"));
    }
    for key in &KEYS[..8] {
        key.parse::<KeyPath>()
            .unwrap_or_else(|e| panic!("{key}: {e}"));
    }
    for set in VALID_SETS {
        load("preset paper", preset::PAPER, &[(*set).to_owned()])
            .unwrap_or_else(|e| panic!("{set}: {e}"));
    }
}

#[test]
fn huge_counts_and_ranges_are_refused_before_anything_is_allocated() {
    for arg in [
        "x=linspace(0,1,100000000000)",
        "x=linspace(0,1,18446744073709551615)",
        "x=linspace(0,1,10000001)",
        "x=0:1e300:1e-300",
        "x=0:10000000:1",
        "x=-1e308:1e308:1",
        "x=0:1e308:5e-324",
    ] {
        let message = guarded(arg, move || Axis::parse(arg))
            .unwrap()
            .expect_err(arg)
            .to_string();
        assert!(
            message.contains("more than the limit") || message.contains("too large"),
            "{arg}: {message}"
        );
    }
}

#[test]
fn a_range_of_more_values_than_a_usize_counts_is_refused() {
    // (b - a) / step is finite but at least 2^64: the count of values does
    // not fit a usize.
    for arg in ["x=0:1:1e-300", "x=-1e300:0:1", "x=0:1e20:1"] {
        let message = guarded(arg, move || Axis::parse(arg))
            .unwrap_or_else(|e| panic!("{e}"))
            .expect_err(arg)
            .to_string();
        assert!(message.contains("more than the limit"), "{arg}: {message}");
    }
}

#[test]
fn an_axis_at_the_limit_is_taken() {
    let last = (MAX_AXIS_VALUES - 1) as f64;
    for (arg, end) in [
        (format!("x=linspace(0,1,{MAX_AXIS_VALUES})"), 1.0),
        (format!("x=0:{last}:1"), last),
    ] {
        let axis = Axis::parse(&arg).unwrap();
        assert_eq!(axis.len(), MAX_AXIS_VALUES, "{arg}");
        assert_eq!(axis.values()[MAX_AXIS_VALUES - 1], end, "{arg}");
    }
}

#[test]
fn linspace_over_the_whole_range_of_doubles_stays_finite() {
    // b - a overflows to infinity: the values must still be finite doubles
    // from a to b (as `Axis::values` promises), not NaN (inf · 0) or ±inf.
    for arg in [
        "x=linspace(-1e308,1e308,3)",
        "x=linspace(1e308,-1e308,5)",
        "x=linspace(-1.7976931348623157e308,1.7976931348623157e308,2)",
    ] {
        match Axis::parse(arg) {
            Ok(axis) => assert!(
                axis.values().iter().all(|v| v.is_finite()),
                "{arg}: {:?}",
                axis.values()
            ),
            Err(e) => assert!(!e.to_string().is_empty()),
        }
    }
}

/// A `--set` of a dotted key of `n` parts `a.a.…=1`.
fn dotted(n: usize) -> String {
    format!("{}=1", vec!["a"; n].join("."))
}

#[test]
fn a_long_dotted_set_key_does_not_grow_the_text_quadratically() {
    // Each part is a new table, written with its full header: n parts give
    // about n²/2 parts of headers (1 MB of TOML from a 2 kB key; 36 MB and
    // 1.8 GB of memory in `load` from a 12 kB one, far below the 128 KiB an
    // argument may have). `with_values` writes the text `load` parses.
    let set = dotted(1000);
    let text = aerostab_io::with_values(preset::PAPER, std::slice::from_ref(&set));
    if let Ok(text) = text {
        let given = preset::PAPER.len() + set.len();
        assert!(
            text.len() < 10 * given,
            "{} bytes of TOML from {given} bytes of text and --set",
            text.len()
        );
    }
}

#[test]
fn a_set_nested_past_the_toml_depth_limit_is_located_at_the_set() {
    // The merged text is too deep for the TOML parser; its error is about
    // the --set, not about a line of the preset (the preset has 192 lines,
    // it was put at line 193).
    let set = dotted(200);
    let e = load("preset paper", preset::PAPER, std::slice::from_ref(&set)).unwrap_err();
    assert!(
        matches!(e.location(), Location::Set { .. }),
        "{}",
        excerpt(&e.to_string())
    );
}
