//! `--vary KEY=SPEC` parsing.

use crate::sweep::{Axis, SweepError, parse_values};

fn values(spec: &str) -> Vec<f64> {
    parse_values(spec).unwrap_or_else(|e| panic!("`{spec}`: {e}"))
}

fn vary_err(arg: &str) -> String {
    match Axis::parse(arg) {
        Err(e @ SweepError::Vary { .. }) => e.to_string(),
        other => panic!("`{arg}`: expected a --vary error, got {other:?}"),
    }
}

/// Lists take any count ≥ 1, negative numbers, exponents and spaces.
#[test]
fn list_of_any_length() {
    assert_eq!(values("-1,-2,-3"), [-1.0, -2.0, -3.0]);
    assert_eq!(values("5"), [5.0]);
    assert_eq!(values(" 1 , 2e-3 ,-0.5"), [1.0, 0.002, -0.5]);
}

/// A negative-step range includes its end exactly and yields exact integers.
#[test]
fn range_with_negative_step_includes_end() {
    assert_eq!(
        values("-1:-7:-1"),
        [-1.0, -2.0, -3.0, -4.0, -5.0, -6.0, -7.0]
    );
    assert_eq!(values("0:10:2"), [0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
}

/// A decimal step whose end is on the grid (to 1e-9·step) ends exactly at b,
/// and intermediate values are the nearest doubles to the decimals.
#[test]
fn range_decimal_step_on_grid() {
    let v = values("0:1:0.1");
    assert_eq!(v.len(), 11);
    assert_eq!(v[3], 0.3);
    assert_eq!(v[7], 0.7);
    assert_eq!(v[10], 1.0);
    assert_eq!(values("0.1:0.5:0.1"), [0.1, 0.2, 0.3, 0.4, 0.5]);
    assert_eq!(values("-0.25:-1:-0.25"), [-0.25, -0.5, -0.75, -1.0]);
    assert_eq!(
        values("1e-1:5e-1:1e-1")[2],
        0.1 + 2.0 * 0.1,
        "exponents: a + i·step"
    );
    // b off the grid by less than 1e-9·|step| still counts as on it, and is included.
    assert_eq!(values("0:1.0000000000001:0.5"), [0.0, 0.5, 1.0000000000001]);
    assert_eq!(values("0:0.999999:0.5"), [0.0, 0.5]);
}

/// An end off the grid is not included; a degenerate range gives one value.
#[test]
fn range_end_off_grid_and_single() {
    assert_eq!(values("0:10:3"), [0.0, 3.0, 6.0, 9.0]);
    assert_eq!(values("0:-10:-4"), [0.0, -4.0, -8.0]);
    assert_eq!(values("2:2:1"), [2.0]);
    assert_eq!(values("2:2:-1"), [2.0]);
}

/// linspace(0,1,5) is exactly 0, .25, .5, .75, 1; n = 1 gives a.
#[test]
fn linspace_values() {
    assert_eq!(values("linspace(0,1,5)"), [0.0, 0.25, 0.5, 0.75, 1.0]);
    assert_eq!(values("linspace( 2 , 7 , 1 )"), [2.0]);
    assert_eq!(values("linspace(1,-1,3)"), [1.0, 0.0, -1.0]);
    let v = values("linspace(0.1,0.7,7)");
    assert_eq!((v[0], v[6]), (0.1, 0.7), "end points are exact");
}

/// Each malformed SPEC is an error that names the argument and says what is allowed.
#[test]
fn spec_errors_name_the_argument_and_what_is_allowed() {
    let cases = [
        ("x=0:1:0", "step 0"),
        ("x=0:5:-1", "positive step"),
        ("x=0:-5:1", "negative step"),
        ("x=linspace(0,1,0)", "n ≥ 1"),
        ("x=linspace(0,1,2.5)", "whole number"),
        ("x=linspace(0,1)", "linspace(a,b,n)"),
        ("x=linspace 0,1,2", "linspace(a,b,n)"),
        ("x=abc", "a range `a:b:step`"),
        ("x=1,,2", "list item 2 is empty"),
        ("x=", "empty SPEC"),
        ("x=1:2", "a:b:step"),
        ("x=1:2:3:4", "a:b:step"),
        ("x=nan", "not a finite number"),
        ("x=1,inf", "not a finite number"),
        ("x=0:1:1e-12", "limit"),
        ("no-equals-sign", "KEY=SPEC"),
    ];
    for (arg, needle) in cases {
        let msg = vary_err(arg);
        assert!(msg.contains(&format!("`{arg}`")), "{msg}");
        assert!(msg.contains(needle), "`{arg}`: `{msg}` lacks `{needle}`");
    }
}

/// Keys are dotted, may carry index suffixes, and are kept as given.
#[test]
fn keys_with_dots_and_indices() {
    let a = Axis::parse("payload.position_m[0]=1,2").unwrap();
    assert_eq!(a.key(), "payload.position_m[0]");
    assert_eq!(a.values(), [1.0, 2.0]);
    assert_eq!(a.spec(), "1,2");
    let a = Axis::parse(" tether.segments[2][1].k-N = linspace(0,1,3)").unwrap();
    assert_eq!(a.key(), "tether.segments[2][1].k-N");
    for bad in [
        "=1", "a..b=1", ".a=1", "a b=1", "x[=1", "x[a]=1", "x[1]y=1", "x[]=1",
    ] {
        let msg = vary_err(bad);
        assert!(msg.contains("invalid key"), "{bad}: {msg}");
    }
}

/// Programmatic axes obey the same rules.
#[test]
fn axis_new_checks_values() {
    assert!(Axis::new("x", vec![]).is_err());
    assert!(Axis::new("x", vec![1.0, f64::NAN]).is_err());
    assert!(Axis::new("", vec![1.0]).is_err());
    let a = Axis::new("x", vec![0.5, -2.0]).unwrap();
    assert_eq!(a.spec(), "0.5,-2");
}
