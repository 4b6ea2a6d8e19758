//! Case enumeration: grid order, zip, and plan errors.

use crate::sweep::{Axis, Combine, Plan, SweepError};

use super::plan;

/// The last axis varies fastest.
#[test]
fn grid_last_axis_fastest() {
    let p = plan(&["x=1,2", "y=10,20,30"]);
    assert_eq!(p.len(), 6);
    let all: Vec<Vec<f64>> = (0..p.len()).map(|i| p.values(i)).collect();
    let want = [
        [1., 10.],
        [1., 20.],
        [1., 30.],
        [2., 10.],
        [2., 20.],
        [2., 30.],
    ];
    assert_eq!(all, want.map(|r| r.to_vec()));
    assert_eq!(p.keys(), ["x", "y"]);
}

/// values(i) for every i of a 3-axis grid equals a nested-loop enumeration
/// (mixed radix with unequal lengths).
#[test]
fn three_axis_grid_matches_nested_loops() {
    let p = plan(&["a=1:3:1", "b.c[0]=linspace(0,1,4)", "d=-5,-6,-7,-8,-9"]);
    let (a, b, d) = (
        p.axes()[0].values(),
        p.axes()[1].values(),
        p.axes()[2].values(),
    );
    let mut expected = Vec::new();
    for &x in a {
        for &y in b {
            for &z in d {
                expected.push(vec![x, y, z]);
            }
        }
    }
    assert_eq!(p.len(), 60);
    let got: Vec<Vec<f64>> = (0..p.len()).map(|i| p.values(i)).collect();
    assert_eq!(got, expected);
}

/// Zip pairs the i-th values; unequal lengths are an error naming them.
#[test]
fn zip_pairs_values_and_checks_lengths() {
    let p = Plan::from_args(&["x=1,2,3", "y=0:20:10"], Combine::Zip).unwrap();
    assert_eq!(p.len(), 3);
    assert_eq!(p.values(2), [3.0, 20.0]);
    let e = Plan::from_args(&["x=1,2", "y=1,2,3"], Combine::Zip).unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("x: 2, y: 3"), "{msg}");
}

/// No axis, a key varied twice, or a grid too large to count are errors.
#[test]
fn plan_errors() {
    assert!(matches!(
        Plan::new(vec![], Combine::Grid),
        Err(SweepError::Plan(_))
    ));
    let e = Plan::from_args(&["x=1", "x=2"], Combine::Grid).unwrap_err();
    assert!(
        e.to_string().contains("`x` is varied more than once"),
        "{e}"
    );
    // 4 axes of 2^16 values: 2^64 cases, more than usize can count.
    let axis = |k: &str| Axis::new(k, (0..65536).map(f64::from).collect()).unwrap();
    let e = Plan::new(
        vec![axis("a"), axis("b"), axis("c"), axis("d")],
        Combine::Grid,
    );
    assert!(matches!(e, Err(SweepError::Plan(m)) if m.contains("too many")));
    assert_eq!("zip".parse::<Combine>().unwrap(), Combine::Zip);
    assert!("cartesian".parse::<Combine>().is_err());
}

/// A 10⁶-case plan is not materialised: len and random access are immediate.
#[test]
fn million_cases_are_cheap() {
    let p = plan(&["a=0:99:1", "b=0:99:1", "c=0:99:1"]);
    assert_eq!(p.len(), 1_000_000);
    assert_eq!(p.values(999_999), [99.0, 99.0, 99.0]);
    assert_eq!(p.values(123_456), [12.0, 34.0, 56.0]);
}

/// An index past the end is a bug in the caller.
#[test]
#[should_panic(expected = "out of range")]
fn index_out_of_range_panics() {
    plan(&["x=1,2"]).values(2);
}
