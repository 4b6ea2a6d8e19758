//! Event location on a dense solution: the zero crossings of a smooth scalar
//! function of time, bracketed on a scan grid and refined by Brent's method
//! (argmin's `BrentRoot`) on the continuous extension, not taken at the
//! nearest output sample.

use argmin::core::{CostFunction, Error as ArgminError, Executor, State};
use argmin::solver::brent::BrentRoot;

/// A located zero crossing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing {
    pub t_s: f64,
    /// True when the function goes from negative to positive.
    pub rising: bool,
}

struct Scalar<'a>(&'a dyn Fn(f64) -> f64);

impl CostFunction for Scalar<'_> {
    type Param = f64;
    type Output = f64;

    fn cost(&self, t: &f64) -> Result<f64, ArgminError> {
        Ok((self.0)(*t))
    }
}

/// Absolute time tolerance of a located event, s.
pub const EVENT_TOLERANCE_S: f64 = 1e-10;

/// The root of `f` in `[a, b]`, where `f(a)` and `f(b)` have opposite signs,
/// to [`EVENT_TOLERANCE_S`].
pub fn refine_root(f: &dyn Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    root_in(f, a, b, EVENT_TOLERANCE_S)
}

/// The root of `f` in `[a, b]` (a sign change) to the absolute tolerance `tol`,
/// by Brent's method, with bisection as the fallback.
pub fn root_in(f: &dyn Fn(f64) -> f64, a: f64, b: f64, tol: f64) -> f64 {
    let solver = BrentRoot::new(a, b, tol);
    let result = Executor::new(Scalar(f), solver)
        .configure(|state| state.max_iters(200))
        .run();
    match result {
        Ok(r) => r
            .state()
            .get_best_param()
            .copied()
            .filter(|t| (a..=b).contains(t))
            .unwrap_or_else(|| bisect(f, a, b, tol)),
        Err(_) => bisect(f, a, b, tol),
    }
}

/// Plain bisection, the fallback should Brent fail to converge.
fn bisect(f: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64, tol: f64) -> f64 {
    let mut fa = f(a);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        let fm = f(m);
        if fm == 0.0 || b - a < tol {
            return m;
        }
        if (fm < 0.0) == (fa < 0.0) {
            a = m;
            fa = fm;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

/// Every sign change of `f` between consecutive grid points, in time order.
/// A function that starts at exactly zero (a rate at rest, say) does not
/// count the start as a crossing; a zero later on the grid counts once.
pub fn crossings(grid: &[f64], f: &dyn Fn(f64) -> f64) -> Vec<Crossing> {
    Scan::new(grid, |i| f(grid[i]), f).collect()
}

/// As [`crossings`], with `values[i] = f(grid[i])` already evaluated (a
/// scan of several functions of one state evaluates the state once per grid
/// point); `f` is called only to refine a bracketed root. The crossings are
/// those of [`crossings`] bit for bit when the values are `f`'s own.
pub fn crossings_of(grid: &[f64], values: &[f64], f: &dyn Fn(f64) -> f64) -> Vec<Crossing> {
    debug_assert_eq!(grid.len(), values.len());
    Scan::new(grid, |i| values[i], f).collect()
}

/// The crossings of [`crossings`] one at a time, each bracket refined only
/// when it is asked for: a metric that needs the first crossing (after some
/// time) scans and refines no further than that.
pub struct Scan<'a, V: FnMut(usize) -> f64> {
    grid: &'a [f64],
    /// f at grid point i (`f(grid[i])`, or a value already computed).
    value: V,
    f: &'a dyn Fn(f64) -> f64,
    /// The next grid point to look at.
    next: usize,
    prev_t: f64,
    /// The last non-zero value seen (or the last non-finite one).
    prev_f: f64,
}

impl<'a, V: FnMut(usize) -> f64> Scan<'a, V> {
    /// A scan of the whole grid.
    pub fn new(grid: &'a [f64], value: V, f: &'a dyn Fn(f64) -> f64) -> Self {
        Self::from_index(grid, value, f, 0)
    }

    /// A scan that yields the crossings of [`Scan::new`] from the first bracket
    /// ending after `t_s` on, so every crossing later than `t_s` (and perhaps
    /// one just before it: filter by time), without evaluating the grid
    /// before it.
    pub fn after(grid: &'a [f64], value: V, f: &'a dyn Fn(f64) -> f64, t_s: f64) -> Self {
        // The last grid point at or before t_s: the left end of that bracket.
        let start = grid.partition_point(|&g| g <= t_s).saturating_sub(1);
        Self::from_index(grid, value, f, start)
    }

    fn from_index(grid: &'a [f64], mut value: V, f: &'a dyn Fn(f64) -> f64, start: usize) -> Self {
        // A full scan carries the last non-zero value forward: step back over
        // exact zeros to the point whose value a full scan would carry here.
        let mut i = start.min(grid.len().saturating_sub(1));
        let mut v = if grid.is_empty() { 0.0 } else { value(i) };
        while v == 0.0 && i > 0 {
            i -= 1;
            v = value(i);
        }
        Self {
            grid,
            value,
            f,
            next: i + 1,
            prev_t: grid.get(i).copied().unwrap_or(0.0),
            prev_f: v,
        }
    }
}

impl<V: FnMut(usize) -> f64> Iterator for Scan<'_, V> {
    type Item = Crossing;

    fn next(&mut self) -> Option<Crossing> {
        while self.next < self.grid.len() {
            let t = self.grid[self.next];
            let ft = (self.value)(self.next);
            self.next += 1;
            let (prev_t, prev_f) = (self.prev_t, self.prev_f);
            self.prev_t = t;
            if !ft.is_finite() || !prev_f.is_finite() {
                self.prev_f = ft;
                continue;
            }
            // Carry the last non-zero value so that a zero on the grid is seen once.
            if ft != 0.0 {
                self.prev_f = ft;
            }
            if prev_f != 0.0 && ft != 0.0 && (prev_f < 0.0) != (ft < 0.0) {
                return Some(Crossing {
                    t_s: refine_root(self.f, prev_t, t),
                    rising: prev_f < 0.0,
                });
            } else if ft == 0.0 && prev_f != 0.0 {
                return Some(Crossing {
                    t_s: t,
                    rising: prev_f < 0.0,
                });
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locates_the_zeros_of_a_cosine_to_the_tolerance() {
        // cos t has zeros at π/2 + kπ; a coarse grid of 0.7 s brackets each one.
        let grid: Vec<f64> = (0..=20).map(|i| i as f64 * 0.7).collect();
        let found = crossings(&grid, &|t: f64| t.cos());
        let expected: Vec<f64> = (0..4)
            .map(|k| std::f64::consts::FRAC_PI_2 + k as f64 * std::f64::consts::PI)
            .collect();
        assert_eq!(found.len(), expected.len());
        for (c, e) in found.iter().zip(&expected) {
            assert!((c.t_s - e).abs() < 1e-9, "{} vs {e}", c.t_s);
        }
        assert!(!found[0].rising && found[1].rising);
    }

    #[test]
    fn a_start_at_zero_is_not_a_crossing() {
        let grid: Vec<f64> = (0..=10).map(|i| i as f64 * 0.5).collect();
        let found = crossings(&grid, &|t: f64| t.sin());
        // sin t = 0 at t = 0 (ignored) and at π (one crossing in [0, 5]).
        assert_eq!(found.len(), 1);
        assert!((found[0].t_s - std::f64::consts::PI).abs() < 1e-9);
    }

    #[test]
    fn a_scan_after_a_time_yields_the_full_scans_later_crossings() {
        // A function with exact zeros on the grid (one carried over three grid
        // points), a non-finite stretch, and ordinary sign changes: the scan
        // that starts at any time gives the full scan's crossings after it.
        let grid: Vec<f64> = (0..=60).map(|i| i as f64 * 0.25).collect();
        let f = |t: f64| {
            if (5.0..=5.5).contains(&t) {
                0.0
            } else if (9.9..10.1).contains(&t) {
                f64::NAN
            } else {
                (1.3 * t).sin() - 0.2
            }
        };
        let full = crossings(&grid, &f);
        assert!(full.len() >= 5);
        for k in 0..grid.len() {
            for t_s in [grid[k], grid[k] + 0.1] {
                let values = |i: usize| f(grid[i]);
                let later: Vec<Crossing> = Scan::after(&grid, values, &f, t_s)
                    .filter(|c| c.t_s > t_s)
                    .collect();
                let expected: Vec<Crossing> =
                    full.iter().copied().filter(|c| c.t_s > t_s).collect();
                assert_eq!(later, expected, "after {t_s}");
            }
        }
    }
}
