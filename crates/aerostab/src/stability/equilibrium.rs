//! The equilibrium of Eq. 19 in a steady wind (docs/model.md §2): rates and
//! accelerations zero, found by Newton's method in (β, φ).

use serde::Serialize;

use super::StabilityError;
use crate::aerodynamics::CoefficientId;
use crate::dynamics::{Model, State};
use crate::wind::{Wind, WindState};

/// The equilibrium of Eq. 19 in a steady wind: rates 0, accelerations 0.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Equilibrium {
    pub wind_speed_m_s: f64,
    pub wind_heading_deg: f64,
    pub beta_deg: f64,
    pub roll_deg: f64,
    /// max |ẏ| at the solution, rad/s².
    pub residual_rad_s2: f64,
    pub newton_iterations: usize,
    #[serde(skip)]
    pub state: State,
}

/// The speed and heading of a steady wind.
pub fn steady(wind: &Wind) -> Result<WindState, StabilityError> {
    match wind {
        Wind::Steady {
            speed_m_s,
            heading_rad,
        } => Ok(WindState {
            speed_m_s: *speed_m_s,
            heading_rad: *heading_rad,
            heading_rate_rad_s: 0.0,
            yaw_gust_rad_s: 0.0,
        }),
        Wind::Series(_) | Wind::Composed(_) => Err(StabilityError::NotSteady),
    }
}

/// The β box for the equilibrium: the intersection of the fit ranges of the
/// coefficients that depend on β, and (−90°, 90°), rad.
fn beta_bracket(model: &Model) -> (f64, f64) {
    let aero = model.aerodynamics();
    let half = std::f64::consts::FRAC_PI_2;
    [
        CoefficientId::YawMoment,
        CoefficientId::RollMoment,
        CoefficientId::SideForce,
    ]
    .iter()
    .fold((-half, half), |(lo, hi), &id| {
        let c = aero.coefficient(id);
        let (a, b) = c.fit_range();
        (lo.max(c.unit().to_si(a)), hi.min(c.unit().to_si(b)))
    })
}

/// The equilibrium (β_eq, φ_eq) by Newton's method with a finite-difference
/// Jacobian, from β = φ = 0, each step clipped to the bracket.
///
/// # Errors
/// [`StabilityError::NoEquilibrium`] when Newton does not converge in the bracket.
pub fn equilibrium(model: &Model, wind: &Wind) -> Result<Equilibrium, StabilityError> {
    let w = steady(wind)?;
    let (b_lo, b_hi) = beta_bracket(model);
    let half = std::f64::consts::FRAC_PI_2;
    let acc = |beta: f64, phi: f64| {
        let y = [beta + w.heading_rad, 0.0, phi, 0.0];
        let d = model.evaluate(0.0, &y, wind).derivative;
        [d[1], d[3]]
    };
    let norm = |f: [f64; 2]| f[0].abs().max(f[1].abs());
    let (mut beta, mut phi) = (0.0_f64.clamp(b_lo, b_hi), 0.0);
    let mut f = acc(beta, phi);
    let mut iterations = 0;
    let h = 1e-6;
    for _ in 0..60 {
        if norm(f) < 1e-13 {
            break;
        }
        iterations += 1;
        let (fb_p, fb_m) = (acc(beta + h, phi), acc(beta - h, phi));
        let (fp_p, fp_m) = (acc(beta, phi + h), acc(beta, phi - h));
        let j = [
            [
                (fb_p[0] - fb_m[0]) / (2.0 * h),
                (fp_p[0] - fp_m[0]) / (2.0 * h),
            ],
            [
                (fb_p[1] - fb_m[1]) / (2.0 * h),
                (fp_p[1] - fp_m[1]) / (2.0 * h),
            ],
        ];
        let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        let scale = j.iter().flatten().map(|x| x * x).sum::<f64>();
        let (db, dp) = if det.abs() > 1e-12 * scale && det != 0.0 {
            (
                -(j[1][1] * f[0] - j[0][1] * f[1]) / det,
                -(-j[1][0] * f[0] + j[0][0] * f[1]) / det,
            )
        } else {
            // No β dependence (no wind): every heading is an equilibrium; hold
            // β and solve the roll alone by least squares.
            let c = j[0][1] * j[0][1] + j[1][1] * j[1][1];
            if c == 0.0 {
                break;
            }
            (0.0, -(j[0][1] * f[0] + j[1][1] * f[1]) / c)
        };
        let (nb, np) = ((beta + db).clamp(b_lo, b_hi), (phi + dp).clamp(-half, half));
        let step = (nb - beta).abs().max((np - phi).abs());
        beta = nb;
        phi = np;
        f = acc(beta, phi);
        if step < 1e-14 {
            break;
        }
    }
    let residual = norm(f);
    if residual.is_nan() || residual >= 1e-9 || phi.abs() >= half {
        return Err(StabilityError::NoEquilibrium {
            beta_min_deg: b_lo.to_degrees(),
            beta_max_deg: b_hi.to_degrees(),
            beta_deg: beta.to_degrees(),
            phi_deg: phi.to_degrees(),
            residual_rad_s2: residual,
        });
    }
    Ok(Equilibrium {
        wind_speed_m_s: w.speed_m_s,
        wind_heading_deg: w.heading_rad.to_degrees(),
        beta_deg: beta.to_degrees(),
        roll_deg: phi.to_degrees(),
        residual_rad_s2: residual,
        newton_iterations: iterations,
        state: [beta + w.heading_rad, 0.0, phi, 0.0],
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::coefficients::{Coefficient, VariableUnit};
    use crate::stability::fixtures::{pitch, wind};
    use crate::test_models::linear_yaw;

    #[test]
    fn no_equilibrium_in_the_fit_range_is_an_error() {
        // C_n = 0.5 + 0·β never vanishes: the yaw moment cannot balance.
        let mut a = linear_yaw(-0.02, -0.005);
        a.aero.yaw_moment =
            Coefficient::polynomial(vec![0.5], VariableUnit::Rad, (-0.5, 0.5)).unwrap();
        let model = Model::new(&a, pitch()).unwrap();
        let e = equilibrium(&model, &wind(10.0)).unwrap_err();
        assert!(matches!(e, StabilityError::NoEquilibrium { .. }), "{e}");
    }
}
