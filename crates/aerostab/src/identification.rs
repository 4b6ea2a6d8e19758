//! System identification (the paper's Section 4.2 names it as the next step):
//! bounded nonlinear least squares of a residual vector over a few parameters.
//!
//! Levenberg–Marquardt from the `levenberg-marquardt` crate (MINPACK's
//! trust-region form), kept in the bounds by projecting every trial point on
//! the box. The parameters are scaled by their start values so that an
//! inertia factor of 40 and a damping slope of 5e-3 are steps of the same
//! size; the Jacobian is by central finite differences with a relative step.
//! The covariance of the estimates is s² (JᵀJ)⁻¹ with s² = SSR / (m − n), the
//! inverse taken by SVD so that a singular JᵀJ (parameters that are not
//! separately identifiable) still gives a correlation of ±1 rather than a failure.

use std::cell::RefCell;

use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{DMatrix, DVector, Dyn, Owned};
use thiserror::Error;

use crate::validation::{MeasuredFlight, Validation};

/// A free parameter: its start value and bounds (either may be infinite).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Parameter {
    pub start: f64,
    pub lo: f64,
    pub hi: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Finite-difference step relative to the (scaled) parameter.
    pub relative_step: f64,
    /// Largest number of LM iterations' worth of residual evaluations (patience).
    pub patience: usize,
    /// |r| above which two parameters are reported as not separately identifiable.
    pub correlation_limit: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            relative_step: 1e-4,
            patience: 30,
            correlation_limit: 0.95,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum IdentificationError {
    #[error("no free parameters")]
    NoParameters,
    #[error("parameter {index}: start {start} lies outside its bounds [{lo}, {hi}]")]
    StartOutsideBounds {
        index: usize,
        start: f64,
        lo: f64,
        hi: f64,
    },
    #[error("the residual cannot be evaluated at the start: {message}")]
    StartFails { message: String },
    #[error("{residuals} residuals cannot determine {parameters} parameters")]
    TooFewResiduals { residuals: usize, parameters: usize },
    /// The residual does not change with the parameter at the estimate: no
    /// data can determine it (its standard error would be infinite).
    #[error("parameter {index} has no effect on the residual")]
    NoEffect { index: usize },
}

/// The residual of a validation against its record: simulated − measured
/// yaw, then roll (deg), at the samples that have a measurement.
pub fn attitude_residual(validation: &Validation, flight: &MeasuredFlight) -> Vec<f64> {
    let yaw = flight
        .yaw_rad
        .iter()
        .zip(&validation.yaw_deg)
        .filter(|(m, _)| m.is_finite())
        .map(|(m, s)| s - m.to_degrees());
    let roll = flight
        .roll_rad
        .iter()
        .zip(&validation.roll_deg)
        .filter(|(m, _)| m.is_finite())
        .map(|(m, s)| s - m.to_degrees());
    yaw.chain(roll).collect()
}

/// The estimates and their uncertainty.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    pub values: Vec<f64>,
    pub standard_errors: Vec<f64>,
    /// 95 % intervals, value ± 1.96 standard errors (the normal quantile;
    /// the residual count is far above the parameter count).
    pub intervals_95: Vec<(f64, f64)>,
    pub correlation: Vec<Vec<f64>>,
    /// Pairs (i, j), i < j, with |r| above the limit.
    pub not_identifiable: Vec<(usize, usize, f64)>,
    /// Which estimates ended on a bound.
    pub at_bound: Vec<bool>,
    /// Sum of squared residuals at the start and at the end.
    pub ssr_start: f64,
    pub ssr_end: f64,
    /// s² = SSR / (m − n).
    pub residual_variance: f64,
    pub residuals: usize,
    pub evaluations: usize,
    /// Why LM stopped, in its words.
    pub termination: String,
    pub converged: bool,
}

type Residual<'a> = dyn FnMut(&[f64]) -> Result<Vec<f64>, String> + 'a;

struct Problem<'a, 'f> {
    f: &'a mut Residual<'f>,
    scale: Vec<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    u: DVector<f64>,
    r: DVector<f64>,
    /// What a failed evaluation returns: large, so LM rejects the step.
    penalty: f64,
    step: f64,
    evaluations: usize,
}

impl Problem<'_, '_> {
    fn physical(&self, u: &DVector<f64>) -> Vec<f64> {
        u.iter().zip(&self.scale).map(|(u, s)| u * s).collect()
    }

    fn eval(&mut self, u: &DVector<f64>) -> DVector<f64> {
        self.evaluations += 1;
        let m = self.r.len();
        let p = self.physical(u);
        match (self.f)(&p) {
            Ok(r) if r.len() == m && r.iter().all(|x| x.is_finite()) => DVector::from_vec(r),
            _ => DVector::from_element(m, self.penalty),
        }
    }

    fn project(&self, u: &DVector<f64>) -> DVector<f64> {
        DVector::from_iterator(
            u.len(),
            u.iter()
                .zip(self.lo.iter().zip(&self.hi))
                .map(|(&v, (&lo, &hi))| v.clamp(lo, hi)),
        )
    }

    fn jacobian_at(&mut self, u: &DVector<f64>) -> DMatrix<f64> {
        let (m, n) = (self.r.len(), u.len());
        let mut j = DMatrix::zeros(m, n);
        for k in 0..n {
            let h = self.step * u[k].abs().max(1.0);
            let mut up = u.clone();
            let mut down = u.clone();
            up[k] = (u[k] + h).min(self.hi[k]);
            down[k] = (u[k] - h).max(self.lo[k]);
            let (rp, rm) = (self.eval(&up), self.eval(&down));
            j.set_column(k, &((rp - rm) / (up[k] - down[k])));
        }
        j
    }

    fn set_params(&mut self, x: &DVector<f64>) {
        self.u = self.project(x);
        let u = self.u.clone();
        self.r = self.eval(&u);
    }
}

/// The trait's `jacobian(&self)` must run the (mutating) residual: the
/// problem sits in a `RefCell`, and the Jacobian is computed only when LM
/// asks for it (at accepted points), not at every trial.
struct Lazy<'a, 'f> {
    inner: RefCell<Problem<'a, 'f>>,
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for Lazy<'_, '_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, x: &DVector<f64>) {
        self.inner.get_mut().set_params(x);
    }

    fn params(&self) -> DVector<f64> {
        self.inner.borrow().u.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        Some(self.inner.borrow().r.clone())
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let mut p = self.inner.borrow_mut();
        let u = p.u.clone();
        Some(p.jacobian_at(&u))
    }
}

/// Minimises Σ r(p)² over `parameters` within their bounds.
///
/// `residual` returns the residual vector (always of the same length) or a
/// message when the model cannot be evaluated at p; a failing trial point is
/// treated as a very poor fit, so LM steps back.
///
/// # Errors
/// No parameters, a start outside its bounds, a residual that fails at the
/// start, fewer residuals than parameters.
pub fn least_squares(
    residual: &mut Residual<'_>,
    parameters: &[Parameter],
    settings: &Settings,
) -> Result<Estimate, IdentificationError> {
    if parameters.is_empty() {
        return Err(IdentificationError::NoParameters);
    }
    for (index, p) in parameters.iter().enumerate() {
        if !(p.start >= p.lo && p.start <= p.hi && p.start.is_finite()) {
            return Err(IdentificationError::StartOutsideBounds {
                index,
                start: p.start,
                lo: p.lo,
                hi: p.hi,
            });
        }
    }
    let start: Vec<f64> = parameters.iter().map(|p| p.start).collect();
    let r0 = residual(&start).map_err(|message| IdentificationError::StartFails { message })?;
    let (m, n) = (r0.len(), parameters.len());
    if m <= n {
        return Err(IdentificationError::TooFewResiduals {
            residuals: m,
            parameters: n,
        });
    }
    let ssr_start: f64 = r0.iter().map(|x| x * x).sum();
    let scale: Vec<f64> = parameters
        .iter()
        .map(|p| if p.start != 0.0 { p.start.abs() } else { 1.0 })
        .collect();
    let lo = parameters
        .iter()
        .zip(&scale)
        .map(|(p, s)| p.lo / s)
        .collect();
    let hi = parameters
        .iter()
        .zip(&scale)
        .map(|(p, s)| p.hi / s)
        .collect();
    let u0 = DVector::from_iterator(n, start.iter().zip(&scale).map(|(p, s)| p / s));
    let penalty = 1e3 * (ssr_start / m as f64).sqrt().max(1.0);
    let mut problem = Lazy {
        inner: RefCell::new(Problem {
            f: residual,
            scale: scale.clone(),
            lo,
            hi,
            u: u0.clone(),
            r: DVector::from_vec(r0),
            penalty,
            step: settings.relative_step,
            evaluations: 1,
        }),
    };
    problem.set_params(&u0);
    let (mut problem, report) = LevenbergMarquardt::new()
        .with_patience(settings.patience)
        .minimize(problem);
    // The estimate, its residual and Jacobian there.
    let u = problem.params();
    problem.set_params(&u);
    let jac = problem.jacobian().unwrap_or_else(|| DMatrix::zeros(m, n));
    if let Some(index) = (0..n).find(|&j| jac.column(j).iter().all(|&x| x == 0.0)) {
        return Err(IdentificationError::NoEffect { index });
    }
    let inner = problem.inner.into_inner();
    let values = inner.physical(&u);
    let ssr_end = inner.r.norm_squared();
    let dof = (m - n) as f64;
    let s2 = ssr_end / dof;
    let jtj = jac.transpose() * &jac;
    let inv = jtj
        .clone()
        .pseudo_inverse(1e-12 * jtj.amax().max(f64::MIN_POSITIVE))
        .unwrap_or_else(|_| DMatrix::from_element(n, n, f64::NAN));
    // The correlation does not depend on s² (nor vanish with it).
    let correlation: Vec<Vec<f64>> = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| inv[(i, j)] / (inv[(i, i)] * inv[(j, j)]).sqrt())
                .collect()
        })
        .collect();
    let cov_u = inv * s2;
    let standard_errors: Vec<f64> = (0..n)
        .map(|i| cov_u[(i, i)].max(0.0).sqrt() * scale[i])
        .collect();
    let mut not_identifiable = Vec::new();
    for (i, row) in correlation.iter().enumerate() {
        for (j, &r) in row.iter().enumerate().skip(i + 1) {
            // A NaN correlation (a parameter with no effect at all) is not identifiable either.
            if r.is_nan() || r.abs() > settings.correlation_limit {
                not_identifiable.push((i, j, r));
            }
        }
    }
    let at_bound = values
        .iter()
        .zip(parameters)
        .map(|(&v, p)| v <= p.lo || v >= p.hi)
        .collect();
    Ok(Estimate {
        intervals_95: values
            .iter()
            .zip(&standard_errors)
            .map(|(v, se)| (v - 1.96 * se, v + 1.96 * se))
            .collect(),
        values,
        standard_errors,
        correlation,
        not_identifiable,
        at_bound,
        ssr_start,
        ssr_end,
        residual_variance: s2,
        residuals: m,
        evaluations: inner.evaluations,
        termination: format!("{:?}", report.termination),
        converged: report.termination.was_successful(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn exponential(p: &[f64]) -> Result<Vec<f64>, String> {
        // Data y = 2 exp(−0.5 t) exactly.
        Ok((0..20)
            .map(|k| {
                let t = 0.25 * k as f64;
                p[0] * (-p[1] * t).exp() - 2.0 * (-0.5 * t).exp()
            })
            .collect())
    }

    #[test]
    fn recovers_an_exponential_from_30_percent_off() {
        let params = [
            Parameter {
                start: 2.6,
                lo: 0.0,
                hi: 10.0,
            },
            Parameter {
                start: 0.35,
                lo: 0.0,
                hi: 10.0,
            },
        ];
        let e = least_squares(&mut exponential, &params, &Settings::default()).unwrap();
        // Exact data: only the finite-difference and LM tolerances remain.
        assert!((e.values[0] - 2.0).abs() < 1e-6, "{e:?}");
        assert!((e.values[1] - 0.5).abs() < 1e-6, "{e:?}");
        assert!(e.ssr_end < 1e-12 && e.not_identifiable.is_empty(), "{e:?}");
    }

    #[test]
    fn a_product_of_two_parameters_is_not_identifiable() {
        // Only a·b matters: the Jacobian's columns are proportional, r = 1.
        let mut f = |p: &[f64]| -> Result<Vec<f64>, String> {
            Ok((0..10)
                .map(|k| p[0] * p[1] * k as f64 - 6.0 * k as f64 + 0.01 * (k % 3) as f64)
                .collect())
        };
        let params = [
            Parameter {
                start: 2.0,
                lo: 0.1,
                hi: 10.0,
            },
            Parameter {
                start: 2.0,
                lo: 0.1,
                hi: 10.0,
            },
        ];
        let e = least_squares(&mut f, &params, &Settings::default()).unwrap();
        assert!((e.values[0] * e.values[1] - 6.0).abs() < 1e-2, "{e:?}");
        assert_eq!(e.not_identifiable.len(), 1);
        assert!(e.correlation[0][1].abs() > 0.999, "{e:?}");
    }
}
