//! Parsing of `--vary KEY=SPEC` arguments into axes of values.

use super::{MAX_AXIS_VALUES, SweepError};
use crate::keys::KeyPath;

/// What a SPEC may be, quoted in every parse error.
const ALLOWED: &str = "expected a list `v1,v2,...`, a range `a:b:step` or `linspace(a,b,n)`";

/// One varied configuration key and its values, in order.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    key: String,
    spec: String,
    values: Vec<f64>,
}

impl Axis {
    /// Parses one `--vary` argument `KEY=SPEC`, e.g. `tether.length_m=100:500:50`,
    /// `payload.position_m[0]=-1,-2,-3` or `wind.speed_mps=linspace(2,20,10)`.
    pub fn parse(arg: &str) -> Result<Axis, SweepError> {
        Self::parse_as("--vary", arg)
    }

    /// As [`Axis::parse`], for the option `flag` (`--locus`, …) in messages.
    pub fn parse_as(flag: &str, arg: &str) -> Result<Axis, SweepError> {
        let err = |msg: String| SweepError::Vary {
            flag: flag.to_owned(),
            arg: arg.to_string(),
            msg,
        };
        let Some((key, spec)) = arg.split_once('=') else {
            return Err(err(format!(
                "expected KEY=SPEC, e.g. `tether.length_m=100:500:50`; SPEC: {ALLOWED}"
            )));
        };
        let key = key.trim();
        check_key(key).map_err(err)?;
        let values = parse_values(spec).map_err(err)?;
        Ok(Axis {
            key: key.to_string(),
            spec: spec.trim().to_string(),
            values,
        })
    }

    /// An axis from explicit values (at least one, all finite).
    pub fn new(key: &str, values: Vec<f64>) -> Result<Axis, SweepError> {
        let spec = values
            .iter()
            .map(|v| format!("{v}"))
            .collect::<Vec<_>>()
            .join(",");
        let err = |msg: String| SweepError::Vary {
            flag: "--vary".to_owned(),
            arg: format!("{key}={spec}"),
            msg,
        };
        check_key(key).map_err(err)?;
        if values.is_empty() {
            return Err(err(format!("no values; {ALLOWED}")));
        }
        if values.len() > MAX_AXIS_VALUES {
            return Err(err(too_many(values.len() as f64)));
        }
        if let Some(v) = values.iter().find(|v| !v.is_finite()) {
            return Err(err(format!("value {v} is not finite")));
        }
        Ok(Axis {
            key: key.to_string(),
            spec,
            values,
        })
    }

    /// The configuration key, e.g. `payload.position_m[0]`.
    pub fn key(&self) -> &str {
        &self.key
    }

    /// The SPEC as given (informational; two specs with equal values are the same axis).
    pub fn spec(&self) -> &str {
        &self.spec
    }

    /// The values, at least one, all finite.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The number of values.
    pub fn len(&self) -> usize {
        self.values.len()
    }

    /// Always false: an axis has at least one value.
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }
}

/// A configuration key and the closed interval it may take: `KEY=MIN:MAX`,
/// with finite MIN < MAX (`optimize --vary`, `identify --bounds`,
/// `stability --boundary`).
#[derive(Debug, Clone, PartialEq)]
pub struct Bounds {
    pub key: String,
    pub lo: f64,
    pub hi: f64,
}

impl Bounds {
    /// Parses `KEY=MIN:MAX` given to the option `flag`.
    ///
    /// # Errors
    /// No `=` or `:`, a malformed key, a bound that is not a finite number,
    /// MIN ≥ MAX: each says what is allowed.
    pub fn parse(flag: &str, arg: &str) -> Result<Bounds, SweepError> {
        let err = |msg: String| SweepError::Vary {
            flag: flag.to_owned(),
            arg: arg.to_string(),
            msg,
        };
        const FORM: &str = "expected KEY=MIN:MAX with finite numbers MIN < MAX, e.g. `payload.position_m[0]=-7:-1`";
        let (key, range) = arg.split_once('=').ok_or_else(|| err(FORM.to_owned()))?;
        let key = key.trim();
        check_key(key).map_err(err)?;
        let (lo, hi) = range.split_once(':').ok_or_else(|| err(FORM.to_owned()))?;
        let bound = |text: &str, what: &str| match text.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(err(format!(
                "{what} `{}` is not a finite number; {FORM}",
                text.trim()
            ))),
        };
        let (lo, hi) = (bound(lo, "MIN")?, bound(hi, "MAX")?);
        if lo >= hi {
            return Err(err(format!("MIN {lo} is not below MAX {hi}; {FORM}")));
        }
        Ok(Bounds {
            key: key.to_owned(),
            lo,
            hi,
        })
    }
}

/// Checks a dotted key: segments of `A-Za-z0-9_-`, each optionally followed by
/// index suffixes `[N]`, joined by `.`.
fn check_key(key: &str) -> Result<(), String> {
    // The one set of key checks: the typed key path's.
    key.parse::<KeyPath>().map(drop).map_err(|e| {
        format!(
            "invalid key `{key}` ({e}); expected a dotted key like `tether.length_m` \
             or `payload.position_m[0]`"
        )
    })
}

fn too_many(n: f64) -> String {
    format!("{n:.0} values, more than the limit of {MAX_AXIS_VALUES} per axis")
}

fn number(text: &str, what: &str) -> Result<f64, String> {
    let t = text.trim();
    if t.is_empty() {
        return Err(format!("{what} is empty; {ALLOWED}"));
    }
    match t.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(format!("{what} `{t}` is not a finite number")),
        Err(_) => Err(format!("{what} `{t}` is not a number; {ALLOWED}")),
    }
}

/// Parses a SPEC (the part after `=`) into its values.
///
/// - list `v1,v2,...` (one or more numbers);
/// - range `a:b:step`: `a + i·step` for i = 0, 1, …, inclusive of `b` when `b`
///   lies on the grid within `1e-9·|step|` (the last value is then exactly `b`);
///   `step` may be negative but must point from `a` to `b`. When `a` and
///   `step` are plain decimals, `a + i·step` is computed in decimal, so each
///   value is the double nearest to the decimal number;
/// - `linspace(a,b,n)`: `n ≥ 1` evenly spaced values from `a` to exactly `b`
///   (`n = 1` gives `a`).
///
/// Errors say what was wrong and what is allowed.
pub fn parse_values(spec: &str) -> Result<Vec<f64>, String> {
    let s = spec.trim();
    if s.is_empty() {
        return Err(format!("empty SPEC; {ALLOWED}"));
    }
    if let Some(rest) = s.strip_prefix("linspace") {
        let inner = rest
            .trim()
            .strip_prefix('(')
            .and_then(|r| r.strip_suffix(')'))
            .ok_or_else(|| format!("malformed `{s}`; expected `linspace(a,b,n)`"))?;
        return linspace(inner);
    }
    if s.contains(':') {
        return range(s);
    }
    let values = s
        .split(',')
        .enumerate()
        .map(|(i, item)| number(item, &format!("list item {}", i + 1)))
        .collect::<Result<Vec<_>, _>>()?;
    if values.len() > MAX_AXIS_VALUES {
        return Err(too_many(values.len() as f64));
    }
    Ok(values)
}

fn range(s: &str) -> Result<Vec<f64>, String> {
    let parts: Vec<&str> = s.split(':').collect();
    if parts.len() != 3 {
        return Err(format!(
            "range `{s}` has {} parts; expected `a:b:step`, e.g. `0:10:2`",
            parts.len()
        ));
    }
    let a = number(parts[0], "range start")?;
    let b = number(parts[1], "range end")?;
    let step = number(parts[2], "range step")?;
    if step == 0.0 {
        return Err(format!("range `{s}` has step 0; the step must be non-zero"));
    }
    let q = (b - a) / step;
    if !q.is_finite() {
        return Err(format!("range `{s}` is too large"));
    }
    let r = q.round();
    let on_grid = (q - r).abs() <= 1e-9;
    if q < 0.0 && !(on_grid && r == 0.0) {
        return Err(format!(
            "range `{s}`: step {step} goes away from the end {b}; use a {} step",
            if step > 0.0 { "negative" } else { "positive" }
        ));
    }
    let last = if on_grid { r } else { q.floor() };
    if last >= MAX_AXIS_VALUES as f64 {
        return Err(too_many(last + 1.0));
    }
    let last = last as usize;
    let decimal = decimal_grid(parts[0], parts[2], a, step, last);
    let values = (0..=last)
        .map(|i| match decimal {
            _ if on_grid && i == last => b,
            Some((a, step, scale)) => (a + i as f64 * step) / scale,
            None => a + i as f64 * step,
        })
        .collect();
    Ok(values)
}

/// Digits after the decimal point of a plain decimal number (no exponent).
fn decimals(text: &str) -> Option<u32> {
    let t = text.trim().trim_start_matches(['+', '-']);
    let (int, frac) = t.split_once('.').unwrap_or((t, ""));
    let digits = |s: &str| s.chars().all(|c| c.is_ascii_digit());
    (digits(int) && digits(frac)).then_some(frac.len() as u32)
}

/// When `a` and `step` are plain decimals with at most 15 decimals, the range
/// values can be computed exactly as integers `A + i·S` over `10^d`, so that
/// each value is the double nearest to the decimal (`0:1:0.1` gives `0.3`, not
/// `0.30000000000000004`). Returns `(A, S, 10^d)` as exact doubles.
fn decimal_grid(
    a_text: &str,
    step_text: &str,
    a: f64,
    step: f64,
    last: usize,
) -> Option<(f64, f64, f64)> {
    let d = decimals(a_text)?.max(decimals(step_text)?);
    if d > 15 {
        return None;
    }
    let scale = 10f64.powi(d as i32);
    let (ai, si) = ((a * scale).round(), (step * scale).round());
    let exact = 2f64.powi(53);
    let fits = ai.abs() + last as f64 * si.abs() < exact;
    (fits && ai / scale == a && si / scale == step).then_some((ai, si, scale))
}

fn linspace(inner: &str) -> Result<Vec<f64>, String> {
    let parts: Vec<&str> = inner.split(',').collect();
    if parts.len() != 3 {
        return Err(format!(
            "linspace has {} arguments; expected `linspace(a,b,n)`, e.g. `linspace(0,1,5)`",
            parts.len()
        ));
    }
    let a = number(parts[0], "linspace start")?;
    let b = number(parts[1], "linspace end")?;
    let n_text = parts[2].trim();
    let n: usize = n_text
        .parse()
        .map_err(|_| format!("linspace count `{n_text}` is not a whole number; expected n ≥ 1"))?;
    if !(b - a).is_finite() {
        return Err(format!(
            "linspace from {a} to {b}: the span b − a is too large to be a number"
        ));
    }
    match n {
        0 => Err("linspace count is 0; expected n ≥ 1".to_string()),
        1 => Ok(vec![a]),
        n if n > MAX_AXIS_VALUES => Err(too_many(n as f64)),
        n => {
            let last = n - 1;
            let at = |i: usize, fraction_first: bool| {
                if i == last {
                    b
                } else if fraction_first {
                    a + (b - a) * (i as f64 / last as f64)
                } else {
                    a + (b - a) * i as f64 / last as f64
                }
            };
            let values: Vec<f64> = (0..n).map(|i| at(i, false)).collect();
            if values.iter().all(|v| v.is_finite()) {
                return Ok(values);
            }
            // (b − a)·i overflows near the ends of the doubles: take the
            // fraction first (the values stay between a and b).
            Ok((0..n).map(|i| at(i, true)).collect())
        }
    }
}
