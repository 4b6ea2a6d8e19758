//! Fuzzing of `Objective::parse` (and `eval` of what it accepts): random
//! strings, soups of evalexpr tokens, mutated valid objectives and deeply
//! nested ones must give `Ok` or an `Err` — never a panic, a stack overflow
//! (which aborts the process) or a hang. Parsing runs on a thread with the
//! default 2 MiB stack, as a worker thread has.

mod mutate;

use aerostab::metrics::Metrics;
use aerostab_io::objective::{
    MAX_DEPTH, MAX_LENGTH, Objective, ObjectiveError, PAPER_OBJECTIVE, nesting_depth,
};
use mutate::{apply_text, excerpt, guarded, mutations};
use proptest::prelude::*;

const VALID: &[&str] = &[
    PAPER_OBJECTIVE,
    "t_psi_s_s + 2*phi_o_deg",
    "min(t_psi_d_s, t_psi_p_s) / (1 + phi_o_deg^2)",
    "if(phi_o_deg > 6, 1e3, t_psi_s_s) - math::ln(1 + stage_a_s)",
    "(t_psi_s_s / 30)^2 + (psi_o_deg / 2.25)^2 + max(phi_a_deg, omega_a_rad_s * 1e-3)",
    "stage_b_s - stage_c_s + stage_d_s * -1.5e-2 + t_phi_p_s % 7",
];

const TOKENS: &[&str] = &[
    "t_psi_d_s",
    "t_psi_s_s",
    "phi_o_deg",
    "x",
    "1",
    "0",
    "2.5",
    "1e-3",
    "1e308",
    "NaN",
    "inf",
    "9223372036854775807",
    "-9223372036854775808",
    "(",
    ")",
    "+",
    "-",
    "*",
    "/",
    "%",
    "^",
    "!",
    "==",
    "!=",
    "<",
    ">",
    "<=",
    ">=",
    "&&",
    "||",
    "=",
    "+=",
    "-=",
    "*=",
    "/=",
    "%=",
    "^=",
    "&&=",
    "||=",
    ",",
    ";",
    "min",
    "max",
    "if",
    "floor",
    "round",
    "math::sqrt",
    "math::pow",
    "str::from",
    "len",
    "typeof",
    "true",
    "false",
    "\"s\"",
    "\"",
    "\\",
    " ",
    "//",
    "/*",
    "*/",
    "\n",
    "()",
    "é",
];

/// Deeply nested shapes, repeated up to past the length limit.
const DEEP: &[(&str, &str)] = &[
    ("(", ")"),
    ("-", ""),
    ("!", ""),
    ("-(", ")"),
    ("min(", ")"),
    ("t_psi_d_s ", ""),
    ("t_psi_d_s^", ""),
    ("t_psi_d_s+", ""),
    ("t_psi_d_s,", ""),
    ("(t_psi_d_s,", ")"),
    ("if(t_psi_d_s>1,", ",0)"),
];

fn expression() -> impl Strategy<Value = String> {
    prop_oneof![
        2 => "\\PC{0,300}",
        3 => prop::collection::vec(prop::sample::select(TOKENS), 0..80)
            .prop_map(|t| t.concat()),
        3 => (prop::sample::select(VALID), mutations())
            .prop_map(|(seed, m)| apply_text(seed, &m)),
        2 => (prop::sample::select(DEEP), 1usize..2500, any::<bool>()).prop_map(
            |((open, close), n, closed)| {
                let close = if closed { close.repeat(n) } else { String::new() };
                format!("{}t_psi_d_s{close}", open.repeat(n))
            }
        ),
    ]
}

fn metric() -> impl Strategy<Value = Option<f64>> {
    prop_oneof![
        Just(None),
        prop::sample::select(
            &[
                0.0,
                -0.0,
                1.0,
                -1.0,
                1e308,
                -1e308,
                1e-320,
                f64::NAN,
                f64::INFINITY,
                f64::NEG_INFINITY
            ][..]
        )
        .prop_map(Some),
        any::<f64>().prop_map(Some),
    ]
}

fn metrics() -> impl Strategy<Value = Metrics> {
    prop::collection::vec(metric(), 12).prop_map(|v| Metrics {
        t_psi_d_s: v[0],
        t_psi_p_s: v[1],
        psi_o_deg: v[2],
        t_psi_s_s: v[3],
        phi_o_deg: v[4],
        t_phi_p_s: v[5],
        omega_a_rad_s: v[6],
        phi_a_deg: v[7],
        stage_a_s: v[8],
        stage_b_s: v[9],
        stage_c_s: v[10],
        stage_d_s: v[11],
    })
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 5000,
        failure_persistence: None,
        max_shrink_time: 60_000,
        ..ProptestConfig::default()
    })]

    #[test]
    fn parse_and_eval_never_panic(text in expression(), cases in prop::collection::vec(metrics(), 1..4)) {
        let what = excerpt(&text);
        let source = text.clone();
        let outcome = guarded(&what, move || {
            Objective::parse(&text).map(|o| {
                let values: Vec<f64> = cases.iter().map(|m| o.eval(m)).collect();
                (o.best(&cases), values)
            })
        })?;
        match outcome {
            Ok((best, _)) => {
                prop_assert!(source.chars().count() <= MAX_LENGTH);
                prop_assert!(nesting_depth(&source) <= MAX_DEPTH);
                let _ = best;
            }
            Err(e) => {
                let message = e.to_string();
                prop_assert!(message.starts_with("objective `"), "{message}");
                if matches!(e, ObjectiveError::TooLong { .. } | ObjectiveError::TooDeep { .. }) {
                    prop_assert!(message.len() < 400, "{message}");
                }
            }
        }
    }
}

#[test]
fn the_valid_seeds_parse() {
    for v in VALID {
        Objective::parse(v).unwrap();
    }
}
