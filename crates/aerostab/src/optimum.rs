//! The bounded minimum of a design objective (the paper's choice of the
//! payload station, Section 3.4, made a search): a coarse scan to find the
//! basin, then argmin's Brent minimiser for one variable or Nelder–Mead for
//! several, kept inside the bounds.
//!
//! Objectives built from response metrics are not smooth everywhere (a
//! metric can jump when the roll peak moves from stage I to stage II), so the
//! scan guards against converging into a far local minimum; the optimum is
//! the best point seen by either.

use argmin::core::{CostFunction, Error as ArgminError, Executor, State};
use argmin::solver::brent::BrentOpt;
use argmin::solver::neldermead::NelderMead;
use thiserror::Error;

#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum OptimumError {
    #[error("no variables to optimise over")]
    NoVariables,
    #[error("variable {index}: bounds [{lo}, {hi}] must be finite with lo < hi")]
    BadBounds { index: usize, lo: f64, hi: f64 },
    #[error("the objective is not finite anywhere on the {points}-point scan of the bounds")]
    NowhereFinite { points: usize },
    #[error(
        "a scan of {per_axis} points per variable over {variables} variable(s) is not allowed: \
         it takes {MIN_SCAN_PER_AXIS} or more points per variable and at most {MAX_SCAN_POINTS} points in all"
    )]
    Scan { per_axis: usize, variables: usize },
}

/// The fewest scan points per variable: the ends and the middle.
pub const MIN_SCAN_PER_AXIS: usize = 3;
/// The most points a scan may evaluate (one simulation each): about a minute
/// of single-thread work on the preset, far more than a search needs.
pub const MAX_SCAN_POINTS: usize = 100_000;

/// The result of a search.
#[derive(Debug, Clone, PartialEq)]
pub struct Optimum {
    pub x: Vec<f64>,
    pub value: f64,
    pub evaluations: usize,
    /// Every scan point and its value, for plots of the objective.
    pub scan: Vec<(Vec<f64>, f64)>,
}

struct Wrapped<'a> {
    f: &'a (dyn Fn(&[f64]) -> f64 + Sync),
    bounds: &'a [(f64, f64)],
}

impl Wrapped<'_> {
    /// Outside the box the objective is that of the nearest point plus a
    /// steep penalty, so Nelder–Mead is pushed back in.
    fn value(&self, x: &[f64]) -> f64 {
        let mut penalty = 0.0;
        let clamped: Vec<f64> = x
            .iter()
            .zip(self.bounds)
            .map(|(&v, &(lo, hi))| {
                let c = v.clamp(lo, hi);
                penalty += ((v - c) / (hi - lo)).abs();
                c
            })
            .collect();
        let v = (self.f)(&clamped);
        let v = if v.is_finite() { v } else { 1e300 };
        v + 1e6 * penalty * (1.0 + v.abs())
    }
}

struct OneD<'a>(&'a Wrapped<'a>);

impl CostFunction for OneD<'_> {
    type Param = f64;
    type Output = f64;
    fn cost(&self, x: &f64) -> Result<f64, ArgminError> {
        Ok(self.0.value(&[*x]))
    }
}

struct ManyD<'a>(&'a Wrapped<'a>);

impl CostFunction for ManyD<'_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, x: &Vec<f64>) -> Result<f64, ArgminError> {
        Ok(self.0.value(x))
    }
}

/// Points of the coarse scan: `per_axis` per variable (a full grid up to
/// three variables, then the axes through the box centre).
fn scan_points(bounds: &[(f64, f64)], per_axis: usize) -> Vec<Vec<f64>> {
    let axis = |&(lo, hi): &(f64, f64)| -> Vec<f64> {
        (0..per_axis)
            .map(|i| lo + (hi - lo) * i as f64 / (per_axis - 1) as f64)
            .collect()
    };
    if bounds.len() <= 3 {
        let mut points = vec![Vec::new()];
        for b in bounds {
            points = points
                .into_iter()
                .flat_map(|p| {
                    axis(b).into_iter().map(move |v| {
                        let mut q = p.clone();
                        q.push(v);
                        q
                    })
                })
                .collect();
        }
        points
    } else {
        let centre: Vec<f64> = bounds.iter().map(|(lo, hi)| 0.5 * (lo + hi)).collect();
        let mut points = vec![centre.clone()];
        for (k, b) in bounds.iter().enumerate() {
            for v in axis(b) {
                let mut q = centre.clone();
                q[k] = v;
                points.push(q);
            }
        }
        points
    }
}

/// Minimises `f` over the box `bounds`.
///
/// # Errors
/// No variables, bad bounds, or an objective that is nowhere finite on the scan.
pub fn minimize(
    f: &(dyn Fn(&[f64]) -> f64 + Sync),
    bounds: &[(f64, f64)],
    scan_per_axis: usize,
    max_iterations: u64,
) -> Result<Optimum, OptimumError> {
    if bounds.is_empty() {
        return Err(OptimumError::NoVariables);
    }
    for (index, &(lo, hi)) in bounds.iter().enumerate() {
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(OptimumError::BadBounds { index, lo, hi });
        }
    }
    let total = u32::try_from(bounds.len())
        .ok()
        .and_then(|n| scan_per_axis.checked_pow(n));
    if scan_per_axis < MIN_SCAN_PER_AXIS || total.is_none_or(|t| t > MAX_SCAN_POINTS) {
        return Err(OptimumError::Scan {
            per_axis: scan_per_axis,
            variables: bounds.len(),
        });
    }
    let per_axis = scan_per_axis;
    let scan: Vec<(Vec<f64>, f64)> = scan_points(bounds, per_axis)
        .into_iter()
        .map(|x| {
            let v = f(&x);
            (x, v)
        })
        .collect();
    let mut evaluations = scan.len();
    let best = scan
        .iter()
        .filter(|(_, v)| v.is_finite())
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .cloned()
        .ok_or(OptimumError::NowhereFinite { points: scan.len() })?;
    let wrapped = Wrapped { f, bounds };
    let refined: Option<(Vec<f64>, f64, u64)> = if bounds.len() == 1 {
        // Brent within the scan cell around the best point.
        let (lo, hi) = bounds[0];
        let h = (hi - lo) / (per_axis - 1) as f64;
        let (a, b) = ((best.0[0] - h).max(lo), (best.0[0] + h).min(hi));
        let solver = BrentOpt::new(a, b).set_tolerance(1e-8, 1e-10);
        Executor::new(OneD(&wrapped), solver)
            .configure(|s| s.max_iters(max_iterations))
            .run()
            .ok()
            .and_then(|r| {
                let s = r.state();
                s.get_best_param()
                    .map(|x| (vec![*x], s.get_best_cost(), s.get_iter()))
            })
    } else {
        let mut simplex = vec![best.0.clone()];
        for (k, &(lo, hi)) in bounds.iter().enumerate() {
            let mut p = best.0.clone();
            let step = 0.1 * (hi - lo);
            p[k] = if p[k] + step <= hi {
                p[k] + step
            } else {
                p[k] - step
            };
            simplex.push(p);
        }
        NelderMead::new(simplex)
            .with_sd_tolerance(1e-10)
            .ok()
            .and_then(|solver| {
                Executor::new(ManyD(&wrapped), solver)
                    .configure(|s| s.max_iters(max_iterations))
                    .run()
                    .ok()
            })
            .and_then(|r| {
                let s = r.state();
                s.get_best_param()
                    .map(|x| (x.clone(), s.get_best_cost(), s.get_iter()))
            })
    };
    let (x, value) = match refined {
        Some((x, _, iterations)) => {
            evaluations += iterations as usize;
            let x: Vec<f64> = x
                .iter()
                .zip(bounds)
                .map(|(v, &(lo, hi))| v.clamp(lo, hi))
                .collect();
            let value = f(&x);
            evaluations += 1;
            if value.is_finite() && value <= best.1 {
                (x, value)
            } else {
                best.clone()
            }
        }
        None => best.clone(),
    };
    Ok(Optimum {
        x,
        value,
        evaluations,
        scan,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_variable_minimum_of_a_parabola() {
        // (x − 1.3)² + 2 on [−5, 5]: the minimum is at 1.3 with value 2.
        let f = |x: &[f64]| (x[0] - 1.3).powi(2) + 2.0;
        let o = minimize(&f, &[(-5.0, 5.0)], 11, 100).unwrap();
        assert!((o.x[0] - 1.3).abs() < 1e-6, "{:?}", o.x);
        assert!((o.value - 2.0).abs() < 1e-10);
    }

    #[test]
    fn rosenbrock_minimum_in_two_variables() {
        // Rosenbrock's valley has its minimum 0 at (1, 1).
        let f = |x: &[f64]| (1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2);
        let o = minimize(&f, &[(-2.0, 2.0), (-1.0, 3.0)], 9, 2000).unwrap();
        assert!(
            (o.x[0] - 1.0).abs() < 1e-3 && (o.x[1] - 1.0).abs() < 2e-3,
            "{:?}",
            o.x
        );
        assert!(o.value < 1e-6);
    }

    #[test]
    fn a_minimum_on_the_bound_stays_inside() {
        // x on [0, 2] for f = x: the minimum is the lower bound.
        let f = |x: &[f64]| x[0] + x[1];
        let o = minimize(&f, &[(0.0, 2.0), (1.0, 3.0)], 5, 500).unwrap();
        assert!(o.x[0] >= 0.0 && o.x[1] >= 1.0);
        assert!(o.value < 1.0 + 1e-6, "{}", o.value);
    }

    #[test]
    fn a_scan_finds_the_deeper_of_two_basins() {
        // Two wells, at −2 (depth −1) and +2 (depth −2): the global one wins.
        let f = |x: &[f64]| {
            -(-(x[0] + 2.0).powi(2) * 4.0).exp() - 2.0 * (-(x[0] - 2.0).powi(2) * 4.0).exp()
        };
        let o = minimize(&f, &[(-4.0, 4.0)], 17, 100).unwrap();
        assert!((o.x[0] - 2.0).abs() < 1e-4, "{:?}", o.x);
    }
}
