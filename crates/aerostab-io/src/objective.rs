//! Design objectives over the response metrics: an expression such as
//! `t_psi_s_s + 2*phi_o_deg`, or the default that weighs what the paper
//! weighs when it picks R_GLx = −3 m (Section 3.4): a short yaw settling time,
//! a small yaw overshoot, a low roll peak and an early roll peak.

use aerostab::metrics::Metrics;
use evalexpr::{
    ContextWithMutableVariables, DefaultNumericTypes, EvalexprError, HashMapContext, Node,
    Operator, Value, build_operator_tree,
};

/// The default objective: each term divided by the paper's scale for it —
/// 30 s of yaw settling (its Figure 10), the 2.25° settling band for the
/// overshoot, the 6° roll the paper treats as the operating limit, 10 s of
/// roll peak time.
pub const PAPER_OBJECTIVE: &str =
    "t_psi_s_s / 30 + psi_o_deg / 2.25 + phi_o_deg / 6 + t_phi_p_s / 10";

/// Metrics whose absence means "none of it", counted as 0: no overshoot past
/// zero has no overshoot size or time.
const ABSENT_IS_ZERO: [&str; 2] = ["psi_o_deg", "t_psi_p_s"];

/// The longest objective accepted, in characters.
pub const MAX_LENGTH: usize = 4096;

/// The deepest objective accepted, as [`nesting_depth`] counts. evalexpr
/// parses, evaluates and drops an expression by recursion as deep as its
/// tree, so a deep one (`((((…))))` a few hundred times) overflows the stack
/// and aborts the process; 64 is far more than any objective over twelve
/// metrics needs (the paper's is 9) and far from the stack's limit.
pub const MAX_DEPTH: usize = 64;

/// Expressions are shortened to this many characters in the messages of
/// [`ObjectiveError::TooLong`] and [`ObjectiveError::TooDeep`].
const EXCERPT_CHARS: usize = 40;

/// Why an objective is refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ObjectiveError {
    /// Longer than [`MAX_LENGTH`] characters.
    #[error(
        "objective `{}` is {length} characters long; at most {max} are allowed",
        excerpt(.expression)
    )]
    TooLong {
        expression: String,
        length: usize,
        max: usize,
    },
    /// Nested deeper than [`MAX_DEPTH`] (refused before it is parsed).
    #[error(
        "objective `{}` nests {depth} levels deep; at most {max} are allowed (each pair of parentheses counts 2, each operator and each function applied 1)",
        excerpt(.expression)
    )]
    TooDeep {
        expression: String,
        /// As [`nesting_depth`] counts.
        depth: usize,
        max: usize,
    },
    /// Not an expression; `message` is evalexpr's.
    #[error("objective `{expression}`: {message}")]
    Syntax { expression: String, message: String },
    /// A name that is not a metric.
    #[error("objective `{expression}`: `{name}` is not a metric; allowed: {}", .allowed.join(", "))]
    UnknownMetric {
        expression: String,
        name: String,
        /// The metric names ([`Metrics::NAMES`]).
        allowed: &'static [&'static str],
    },
    /// No metric at all: a constant.
    #[error("objective `{expression}` uses no metric")]
    NoMetric { expression: String },
    /// An expression that does not give a number when every metric is 1:
    /// a boolean or a string, an unknown function, arguments of the wrong type.
    #[error("objective `{expression}` is not a number: {reason}")]
    NotANumber { expression: String, reason: String },
}

/// The message, for callers that report errors as text.
impl From<ObjectiveError> for String {
    fn from(error: ObjectiveError) -> Self {
        error.to_string()
    }
}

fn excerpt(text: &str) -> String {
    match text.char_indices().nth(EXCERPT_CHARS) {
        None => text.to_owned(),
        Some((end, _)) => format!("{}…", &text[..end]),
    }
}

/// Characters that end a word (a name or a number) in evalexpr's syntax.
const SPECIAL: &str = "+-*/%^()=!<>&|,;\"";

fn is_word_char(c: char) -> bool {
    !c.is_whitespace() && !SPECIAL.contains(c)
}

/// How deep `expression` nests, counted from its characters alone, before
/// it is parsed — an upper bound of the depth of evalexpr's tree for it.
/// Each parenthesised group (the whole expression, a parenthesis, the
/// arguments of a function) counts 2, plus 1 for each operator character at
/// its own level (`+ - * / % ^ = ! < > & |`; `,` and `;` count 2; the sign
/// of an exponent, `1e-3`, does not count), plus 1 for each name applied to
/// what follows it (a function call), plus the count of its deepest inner
/// group. A string literal counts as a value. `t_psi_s_s + 2*phi_o_deg` is
/// 4, [`PAPER_OBJECTIVE`] 9, `((t_psi_d_s))` 6.
pub fn nesting_depth(expression: &str) -> usize {
    let chars: Vec<char> = expression.chars().collect();
    let n = chars.len();
    let group = |(operators, inner): (usize, usize)| 2 + operators + inner;
    // Per open group: its operators so far, the count of its deepest inner group.
    let mut stack: Vec<(usize, usize)> = vec![(0, 0)];
    let close = |stack: &mut Vec<(usize, usize)>| {
        if let Some(g) = stack.pop()
            && let Some(top) = stack.last_mut()
        {
            top.1 = top.1.max(group(g));
        }
    };
    // The word that ends right before `i`, if any: a mantissa `1e` takes
    // the sign after it into the number.
    let mut word_before: Option<(usize, usize)> = None;
    let mut i = 0;
    while i < n {
        let c = chars[i];
        let previous_word = word_before.take();
        let top = stack.len() - 1;
        match c {
            '"' => {
                // A string literal, with backslash escapes, to its closing quote.
                i += 1;
                while i < n && chars[i] != '"' {
                    i += usize::from(chars[i] == '\\') + 1;
                }
            }
            '(' => stack.push((0, 0)),
            ')' => {
                if stack.len() > 1 {
                    close(&mut stack);
                }
            }
            ',' | ';' => stack[top].0 += 2,
            '+' | '-' => {
                let exponent_sign = previous_word.is_some_and(|(start, end)| {
                    let next: String = chars[i + 1..]
                        .iter()
                        .take_while(|c| is_word_char(**c))
                        .collect();
                    !next.is_empty()
                        && format!("{}{c}{next}", chars[start..end].iter().collect::<String>())
                            .parse::<f64>()
                            .is_ok()
                });
                if !exponent_sign {
                    stack[top].0 += 1;
                }
            }
            '*' | '/' | '%' | '^' | '=' | '!' | '<' | '>' | '&' | '|' => stack[top].0 += 1,
            c if c.is_whitespace() => {}
            _ => {
                let start = i;
                while i + 1 < n && is_word_char(chars[i + 1]) {
                    i += 1;
                }
                word_before = Some((start, i + 1));
                let next = chars[i + 1..].iter().find(|c| !c.is_whitespace());
                if next.is_some_and(|&c| is_word_char(c) || c == '"' || c == '(') {
                    stack[top].0 += 1;
                }
            }
        }
        i += 1;
    }
    while stack.len() > 1 {
        close(&mut stack);
    }
    group(stack[0])
}

/// An operator of `tree` without all its operands (`t_psi_s_s +`), as
/// evalexpr's message: evalexpr builds a tree for it and reports it only when
/// evaluating. Iterative, not recursive.
fn missing_operand(tree: &Node<DefaultNumericTypes>) -> Option<String> {
    let mut stack = vec![tree];
    while let Some(node) = stack.pop() {
        use Operator::*;
        let needed = match node.operator() {
            Add | Sub | Mul | Div | Mod | Exp | Eq | Neq | Gt | Lt | Geq | Leq | And | Or
            | Assign | AddAssign | SubAssign | MulAssign | DivAssign | ModAssign | ExpAssign
            | AndAssign | OrAssign => 2,
            Neg | Not | FunctionIdentifier { .. } => 1,
            _ => 0,
        };
        let actual = node.children().len();
        if actual < needed {
            let e = EvalexprError::<DefaultNumericTypes>::wrong_operator_argument_amount(
                actual, needed,
            );
            return Some(format!("`{}`: {e}", node.operator().to_string().trim()));
        }
        stack.extend(node.children());
    }
    None
}

/// A parsed objective.
#[derive(Debug, Clone)]
pub struct Objective {
    source: String,
    tree: Node<DefaultNumericTypes>,
    variables: Vec<String>,
}

impl Objective {
    /// Parses an expression over the metric names, and evaluates it once
    /// with every metric at 1 to check that it gives a number, so that a
    /// mistake shows here and not as an objective that is never finite.
    ///
    /// # Errors
    /// Longer than [`MAX_LENGTH`] characters or deeper than [`MAX_DEPTH`]
    /// (both before parsing), a syntax error, a name that is not a metric
    /// (the message lists the allowed ones), no metric, not a number.
    pub fn parse(expression: &str) -> Result<Self, ObjectiveError> {
        let length = expression.chars().count();
        if length > MAX_LENGTH {
            return Err(ObjectiveError::TooLong {
                expression: expression.to_owned(),
                length,
                max: MAX_LENGTH,
            });
        }
        let depth = nesting_depth(expression);
        if depth > MAX_DEPTH {
            return Err(ObjectiveError::TooDeep {
                expression: expression.to_owned(),
                depth,
                max: MAX_DEPTH,
            });
        }
        let syntax = |message: String| ObjectiveError::Syntax {
            expression: expression.to_owned(),
            message,
        };
        let tree = build_operator_tree::<DefaultNumericTypes>(expression)
            .map_err(|e| syntax(e.to_string()))?;
        if let Some(message) = missing_operand(&tree) {
            return Err(syntax(message));
        }
        let mut variables: Vec<String> = tree
            .iter_read_variable_identifiers()
            .map(str::to_owned)
            .collect();
        variables.sort();
        variables.dedup();
        if let Some(bad) = variables
            .iter()
            .find(|v| !Metrics::NAMES.contains(&v.as_str()))
        {
            return Err(ObjectiveError::UnknownMetric {
                expression: expression.to_owned(),
                name: bad.clone(),
                allowed: &Metrics::NAMES,
            });
        }
        if variables.is_empty() {
            return Err(ObjectiveError::NoMetric {
                expression: expression.to_owned(),
            });
        }
        let mut ones = HashMapContext::<DefaultNumericTypes>::new();
        for name in Metrics::NAMES {
            // A float into a fresh context with no types fixed cannot fail.
            let _ = ones.set_value(name.to_owned(), Value::Float(1.0));
        }
        let not_a_number = |reason: String| ObjectiveError::NotANumber {
            expression: expression.to_owned(),
            reason,
        };
        match tree.eval_with_context(&ones) {
            Ok(Value::Float(_) | Value::Int(_)) => {}
            Ok(Value::Boolean(b)) => {
                return Err(not_a_number(format!(
                    "with every metric at 1 it is the boolean {b}"
                )));
            }
            Ok(Value::String(text)) => {
                return Err(not_a_number(format!(
                    "with every metric at 1 it is the string \"{}\"",
                    excerpt(&text)
                )));
            }
            Ok(Value::Tuple(_)) => {
                return Err(not_a_number(
                    "with every metric at 1 it is a tuple".to_owned(),
                ));
            }
            Ok(Value::Empty) => {
                return Err(not_a_number(
                    "with every metric at 1 it is empty".to_owned(),
                ));
            }
            Err(e @ EvalexprError::WrongOperatorArgumentAmount { .. }) => {
                return Err(syntax(e.to_string()));
            }
            Err(e) => {
                return Err(not_a_number(format!(
                    "with every metric at 1 it cannot be evaluated: {e}"
                )));
            }
        }
        Ok(Self {
            source: expression.to_owned(),
            tree,
            variables,
        })
    }

    pub fn paper() -> Self {
        Self::parse(PAPER_OBJECTIVE).expect("the default objective parses")
    }

    pub fn source(&self) -> &str {
        &self.source
    }

    /// The objective's value. An absent overshoot (size or time) counts as 0;
    /// any other absent metric it uses makes the case infeasible (+∞), e.g.
    /// a yaw that never settles. An expression that does not give a number
    /// for these metrics (where [`Objective::parse`] found one with every
    /// metric at 1, e.g. `if(t_psi_s_s > 2, true, 1)`) is NaN.
    pub fn eval(&self, metrics: &Metrics) -> f64 {
        let mut context = HashMapContext::<DefaultNumericTypes>::new();
        for name in &self.variables {
            let value = match metrics.get(name).flatten() {
                Some(v) => v,
                None if ABSENT_IS_ZERO.contains(&name.as_str()) => 0.0,
                None => return f64::INFINITY,
            };
            if context
                .set_value(name.clone(), Value::Float(value))
                .is_err()
            {
                return f64::NAN;
            }
        }
        self.tree
            .eval_number_with_context(&context)
            .unwrap_or(f64::NAN)
    }
}

impl Objective {
    /// The index of the case with the lowest finite objective, if any.
    pub fn best(&self, cases: &[Metrics]) -> Option<usize> {
        cases
            .iter()
            .enumerate()
            .map(|(i, m)| (i, self.eval(m)))
            .filter(|(_, v)| v.is_finite())
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(i, _)| i)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn evaluates_over_metrics_and_treats_absence() {
        let m = Metrics {
            t_psi_s_s: Some(30.0),
            phi_o_deg: Some(3.0),
            t_phi_p_s: Some(2.0),
            ..Metrics::default()
        };
        // 30/30 + 0 (no overshoot) + 3/6 + 2/10 = 1.7
        assert!((Objective::paper().eval(&m) - 1.7).abs() < 1e-12);
        let o = Objective::parse("t_psi_s_s + 2*phi_o_deg").unwrap();
        assert!((o.eval(&m) - 36.0).abs() < 1e-12);
        // A yaw that never settles is infeasible.
        let unsettled = Metrics {
            t_psi_s_s: None,
            ..m
        };
        assert_eq!(o.eval(&unsettled), f64::INFINITY);
    }

    #[test]
    fn unknown_names_are_refused_with_the_allowed_ones() {
        let e = Objective::parse("t_psi_s + 1").unwrap_err();
        assert!(
            matches!(&e, ObjectiveError::UnknownMetric { name, .. } if name == "t_psi_s"),
            "{e:?}"
        );
        let e = e.to_string();
        assert!(
            e.contains("`t_psi_s` is not a metric") && e.contains("t_psi_s_s"),
            "{e}"
        );
        assert_eq!(
            Objective::parse("2 + 3").unwrap_err().to_string(),
            "objective `2 + 3` uses no metric"
        );
    }

    #[test]
    fn a_syntax_error_is_not_a_value_that_is_never_finite() {
        // evalexpr builds a tree for a missing operand and refuses it only
        // when evaluating: before, an optimisation reported it as "not
        // finite anywhere on the scan".
        for (expression, message) in [
            (
                "t_psi_s_s +",
                "`+`: An operator expected 2 arguments, but got 1.",
            ),
            (
                "1 + (t_psi_s_s *)",
                "`*`: An operator expected 2 arguments, but got 1.",
            ),
            (
                "t_psi_s_s + -",
                "`-`: An operator expected 1 arguments, but got 0.",
            ),
        ] {
            let e = Objective::parse(expression).unwrap_err();
            assert!(matches!(e, ObjectiveError::Syntax { .. }), "{e:?}");
            assert_eq!(
                e.to_string(),
                format!("objective `{expression}`: {message}")
            );
        }
        let e = Objective::parse("(t_psi_s_s").unwrap_err();
        assert!(matches!(e, ObjectiveError::Syntax { .. }), "{e:?}");
        // Parsed, but not a number: each refused at parse with why.
        for (expression, why) in [
            ("t_psi_s_s > 2", "it is the boolean false"),
            ("foo(t_psi_s_s)", "it cannot be evaluated"),
            ("t_psi_s_s + \"s\"", "it cannot be evaluated"),
            ("t_psi_s_s + (phi_o_deg = 2)", "it cannot be evaluated"),
            ("t_psi_s_s, 2", "it is a tuple"),
        ] {
            let e = Objective::parse(expression).unwrap_err();
            assert!(matches!(e, ObjectiveError::NotANumber { .. }), "{e:?}");
            let msg = e.to_string();
            assert!(
                msg.starts_with(&format!(
                    "objective `{expression}` is not a number: with every metric at 1 {why}"
                )),
                "{msg}"
            );
        }
        // A number at the probe point, if not finite there, is an objective.
        let o = Objective::parse("1 / (t_psi_s_s - 1)").unwrap();
        let m = Metrics {
            t_psi_s_s: Some(3.0),
            ..Metrics::default()
        };
        assert!((o.eval(&m) - 0.5).abs() < 1e-15);
    }

    #[test]
    fn deep_nesting_is_refused_before_it_is_parsed() {
        // Without the limit this aborts the process with a stack overflow.
        let deep = format!("{}t_psi_d_s{}", "(".repeat(500), ")".repeat(500));
        let e = Objective::parse(&deep).unwrap_err();
        assert_eq!(
            e,
            ObjectiveError::TooDeep {
                expression: deep.clone(),
                depth: 1002,
                max: MAX_DEPTH
            }
        );
        assert_eq!(
            e.to_string(),
            format!(
                "objective `{}…` nests 1002 levels deep; at most 64 are allowed (each pair of parentheses counts 2, each operator and each function applied 1)",
                "(".repeat(40)
            )
        );
        // Nesting without parentheses too: signs, powers, function application.
        for deep in [
            format!("{}t_psi_d_s", "-".repeat(4000)),
            format!("{}t_psi_d_s", "!".repeat(4000)),
            format!("t_psi_d_s{}", "^2".repeat(2000)),
            format!("{}t_psi_d_s", "t_psi_d_s ".repeat(400)),
            format!("{}t_psi_d_s{}", "min(".repeat(800), ")".repeat(800)),
        ] {
            let e = Objective::parse(&deep).unwrap_err();
            assert!(matches!(e, ObjectiveError::TooDeep { .. }), "{e:?}");
        }
        // 31 parentheses are 64 levels: allowed.
        let ok = format!("{}t_psi_d_s{}", "(".repeat(31), ")".repeat(31));
        assert_eq!(nesting_depth(&ok), 64);
        Objective::parse(&ok).unwrap();
        assert_eq!(nesting_depth(PAPER_OBJECTIVE), 9);
        assert_eq!(nesting_depth("t_psi_s_s + 2*phi_o_deg"), 4);
        assert_eq!(nesting_depth("((t_psi_d_s))"), 6);
        // The sign of an exponent is part of the number.
        assert_eq!(nesting_depth("t_psi_d_s * 1e-3"), 3);
        assert_eq!(nesting_depth("t_psi_d_s * 1e -3"), 4);
    }

    #[test]
    fn too_long_is_refused_with_an_excerpt() {
        let long = format!("t_psi_d_s{}", " + 0".repeat(2000));
        let e = Objective::parse(&long).unwrap_err();
        assert!(
            matches!(
                e,
                ObjectiveError::TooLong {
                    length: 8009,
                    max: 4096,
                    ..
                }
            ),
            "{e:?}"
        );
        assert_eq!(
            e.to_string(),
            "objective `t_psi_d_s + 0 + 0 + 0 + 0 + 0 + 0 + 0 + …` is 8009 characters long; at most 4096 are allowed"
        );
        // The message converts to the String the CLI reports.
        let text: String = e.into();
        assert!(text.ends_with("at most 4096 are allowed"));
    }

    /// The depth of evalexpr's tree, without recursion.
    fn tree_depth(node: &Node<DefaultNumericTypes>) -> usize {
        let mut deepest = 0;
        let mut stack = vec![(node, 1)];
        while let Some((n, d)) = stack.pop() {
            deepest = deepest.max(d);
            stack.extend(n.children().iter().map(|c| (c, d + 1)));
        }
        deepest
    }

    const TOKENS: &[&str] = &[
        "t_psi_d_s",
        "phi_o_deg",
        "x",
        "1",
        "2.5",
        "1e-3",
        "1e",
        "-",
        "3",
        "(",
        ")",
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
        ">=",
        "&&",
        "||",
        "=",
        "+=",
        ",",
        ";",
        "min",
        "max",
        "if",
        "math::sqrt",
        "floor",
        "true",
        "\"s\"",
        " ",
        " ",
        "//",
        "/*",
        "*/",
        "\n",
    ];

    /// Expressions built by the grammar: names, numbers, binary and unary
    /// operators with and without parentheses, function calls, tuples, chains.
    fn well_formed() -> impl proptest::strategy::Strategy<Value = String> {
        use proptest::prelude::*;
        let leaf = proptest::sample::select(
            &[
                "t_psi_d_s",
                "phi_o_deg",
                "1",
                "2.5",
                "1e-3",
                "3E+2",
                "true",
                "\"s\"",
                "x1e",
            ][..],
        )
        .prop_map(str::to_owned);
        leaf.prop_recursive(6, 60, 4, |inner| {
            let op = proptest::sample::select(
                &[
                    "+", "-", "*", "/", "%", "^", "==", "<", ">=", "&&", "||", "=", "+=",
                ][..],
            );
            prop_oneof![
                (inner.clone(), op.clone(), inner.clone())
                    .prop_map(|(a, o, b)| format!("{a}{o}{b}")),
                (inner.clone(), op, inner.clone()).prop_map(|(a, o, b)| format!("({a} {o} {b})")),
                (
                    proptest::sample::select(&["-", "!", "- "][..]),
                    inner.clone()
                )
                    .prop_map(|(u, a)| format!("{u}{a}")),
                (
                    proptest::sample::select(&["min", "max", "f", "math::sqrt"][..]),
                    proptest::collection::vec(inner.clone(), 1..4)
                )
                    .prop_map(|(f, args)| format!("{f}({})", args.join(", "))),
                (proptest::sample::select(&["f", "g"][..]), inner.clone())
                    .prop_map(|(f, a)| format!("{f} {a}")),
                proptest::collection::vec(inner.clone(), 2..4).prop_map(|v| v.join(", ")),
                proptest::collection::vec(inner, 2..4).prop_map(|v| format!("({})", v.join("; "))),
            ]
        })
    }

    proptest::proptest! {
        #![proptest_config(proptest::test_runner::Config {
            cases: 3000,
            failure_persistence: None,
            ..proptest::test_runner::Config::default()
        })]

        /// `nesting_depth` bounds the depth of the tree evalexpr builds, so
        /// the limit holds for what evalexpr recurses over.
        #[test]
        fn nesting_depth_bounds_the_tree_depth(
            tokens in proptest::collection::vec(proptest::sample::select(TOKENS), 0..60),
            spaced in proptest::bool::ANY,
        ) {
            let expression = tokens.join(if spaced { " " } else { "" });
            // 60 tokens nest at most ~200 levels: safe to parse for the comparison.
            if let Ok(tree) = build_operator_tree::<DefaultNumericTypes>(&expression) {
                let depth = tree_depth(&tree);
                let bound = nesting_depth(&expression);
                proptest::prop_assert!(depth <= bound, "{expression:?}: tree {depth} > {bound}");
            }
        }

        /// The same over well-formed expressions (those evalexpr parses:
        /// it refuses some, e.g. `(a, b; c)`).
        #[test]
        fn nesting_depth_bounds_the_tree_depth_of_expressions(expression in well_formed()) {
            let tree = build_operator_tree::<DefaultNumericTypes>(&expression);
            proptest::prop_assume!(tree.is_ok());
            if let Ok(tree) = tree {
                let depth = tree_depth(&tree);
                let bound = nesting_depth(&expression);
                proptest::prop_assert!(depth <= bound, "{expression:?}: tree {depth} > {bound}");
            }
        }
    }
}
