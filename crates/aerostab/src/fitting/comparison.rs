//! The difference of two coefficient curves over a range: the paper's
//! Figure 5 (roll 6° against roll 0°) and its caveat where the baseline
//! crosses zero.

use super::FitError;
use crate::coefficients::{Coefficient, RangePolicy};

/// Where |baseline| is below this share of its largest |value| on the grid, a
/// relative difference is marked unreliable (the paper's caveat to Figure 5).
pub const NEAR_ZERO_FRACTION: f64 = 0.05;
/// The most grid points a comparison takes. A curve comparison is drawn on a
/// figure (a thousand pixels wide) or tabulated, and 100 000 points resolve
/// any smooth coefficient curve far below either; each point costs about
/// 64 bytes, so the limit keeps a run within ~6 MB of memory (and its JSON
/// output within ~20 MB), where 10⁹ points would ask for 64 GB and abort.
pub const MAX_COMPARE_POINTS: usize = 100_000;

/// One grid point of a [`Comparison`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComparisonPoint {
    /// The variable, in the curves' unit.
    pub x: f64,
    /// The baseline C_a(x).
    pub baseline: f64,
    /// The other curve C_b(x).
    pub other: f64,
    /// C_b − C_a.
    pub absolute: f64,
    /// (C_b − C_a) / |C_a|.
    pub relative: f64,
    /// False where |C_a| < [`NEAR_ZERO_FRACTION`] · max |C_a| on the grid:
    /// there the relative difference is not the measure.
    pub relative_reliable: bool,
}

/// The difference of two coefficient curves over a range (paper Figure 5).
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// The grid, ascending.
    pub points: Vec<ComparisonPoint>,
    /// |C_a| below this marks the relative difference unreliable.
    pub near_zero_threshold: f64,
    /// The largest |C_b − C_a| and its x.
    pub max_absolute: (f64, f64),
    /// The largest |relative| over the reliable points and its x (None if none is).
    pub max_relative: Option<(f64, f64)>,
    /// RMS of C_b − C_a over the grid.
    pub rms_absolute: f64,
}

/// Compare `b` against the baseline `a` on `n` evenly spaced points of
/// [`lo`, `hi`] (in their unit; both evaluated as they are, even outside
/// their fit ranges — the caller checks those).
///
/// # Errors
/// Different units, a bad range, fewer than 2 points or more than
/// [`MAX_COMPARE_POINTS`].
pub fn compare(
    a: &Coefficient,
    b: &Coefficient,
    lo: f64,
    hi: f64,
    n: usize,
) -> Result<Comparison, FitError> {
    if a.unit() != b.unit() {
        return Err(FitError::UnitMismatch {
            a: a.unit().symbol(),
            b: b.unit().symbol(),
        });
    }
    if !(lo.is_finite() && hi.is_finite() && lo < hi && n >= 2) {
        return Err(FitError::BadGrid { lo, hi, n });
    }
    if n > MAX_COMPARE_POINTS {
        return Err(FitError::GridTooLarge {
            n,
            max: MAX_COMPARE_POINTS,
        });
    }
    let xs: Vec<f64> = (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect();
    let policy = RangePolicy::Extrapolate;
    let base: Vec<f64> = xs.iter().map(|&x| a.eval(x, policy)).collect();
    let largest = base.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let near_zero_threshold = NEAR_ZERO_FRACTION * largest;
    let points: Vec<ComparisonPoint> = xs
        .iter()
        .zip(&base)
        .map(|(&x, &baseline)| {
            let other = b.eval(x, policy);
            let absolute = other - baseline;
            ComparisonPoint {
                x,
                baseline,
                other,
                absolute,
                relative: absolute / baseline.abs(),
                relative_reliable: baseline.abs() >= near_zero_threshold && baseline != 0.0,
            }
        })
        .collect();
    let max_absolute = points
        .iter()
        .map(|p| (p.absolute.abs(), p.x))
        .fold((-1.0, lo), |m, v| if v.0 > m.0 { v } else { m });
    let max_relative = points
        .iter()
        .filter(|p| p.relative_reliable)
        .map(|p| (p.relative.abs(), p.x))
        .fold(None, |m: Option<(f64, f64)>, v| match m {
            Some(m) if m.0 >= v.0 => Some(m),
            _ => Some(v),
        });
    let rms_absolute = (points.iter().map(|p| p.absolute.powi(2)).sum::<f64>() / n as f64).sqrt();
    Ok(Comparison {
        points,
        near_zero_threshold,
        max_absolute,
        max_relative,
        rms_absolute,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::coefficients::VariableUnit;

    #[test]
    fn compare_marks_relative_differences_near_zero() {
        // Baseline C = −0.02 x, other = −0.022 x: 10 % relative everywhere
        // the baseline is not near 0, 0.002 · 50 = 0.1 absolute at the ends.
        let unit = VariableUnit::Deg;
        let a = Coefficient::polynomial(vec![0.0, -0.02], unit, (-50.0, 50.0)).unwrap();
        let b = Coefficient::polynomial(vec![0.0, -0.022], unit, (-50.0, 50.0)).unwrap();
        let c = compare(&a, &b, -50.0, 50.0, 101).unwrap();
        assert!((c.max_absolute.0 - 0.1).abs() < 1e-12);
        let (rel, _) = c.max_relative.unwrap();
        assert!((rel - 0.1).abs() < 1e-12);
        // |x| < 2.5 (5 % of the largest |C_a|) is marked: x = −2 … 2 and 0.
        let marked: Vec<f64> = c
            .points
            .iter()
            .filter(|p| !p.relative_reliable)
            .map(|p| p.x)
            .collect();
        assert_eq!(marked.len(), 5, "{marked:?}");
        let rad = Coefficient::polynomial(vec![0.0], VariableUnit::Rad, (-1.0, 1.0)).unwrap();
        assert!(matches!(
            compare(&a, &rad, -1.0, 1.0, 3),
            Err(FitError::UnitMismatch { .. })
        ));
    }

    #[test]
    fn a_grid_beyond_the_limit_is_refused_before_it_is_allocated() {
        // 10⁹ points would need ~64 GB; the limit answers before any vector
        // is made, and the limit itself is a grid like any other.
        let unit = VariableUnit::Deg;
        let a = Coefficient::polynomial(vec![0.0, -0.02], unit, (-50.0, 50.0)).unwrap();
        let err = compare(&a, &a, -50.0, 50.0, 1_000_000_000).unwrap_err();
        assert_eq!(
            err,
            FitError::GridTooLarge {
                n: 1_000_000_000,
                max: MAX_COMPARE_POINTS
            }
        );
        let c = compare(&a, &a, -50.0, 50.0, MAX_COMPARE_POINTS).unwrap();
        assert_eq!(c.points.len(), MAX_COMPARE_POINTS);
        assert_eq!(c.points[MAX_COMPARE_POINTS - 1].x, 50.0);
    }
}
