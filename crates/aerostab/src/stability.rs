//! Lateral stability: the equilibrium in a steady wind, the state matrix of
//! Eq. 19 linearised about it, and its eigenmodes (MODEL.md §2).
//!
//! ```text
//! ẏ = f(y),  y = [ψ, ψ̇, φ, φ̇],  f(y_eq) = 0,  δẏ = A δy,  A = ∂f/∂y |y_eq
//! ```
//! A mode with eigenvalue λ = σ ± iω_d has natural frequency ω_n = |λ| and
//! damping ratio ζ = −σ/|λ|; the configuration is stable iff every σ < 0.
//! The linearisation is written against the state-derivative function
//! ([`jacobian_fd`]), so a larger model is linearised by the same code;
//! [`Model::state_matrix`] gives the analytic A of the present model.

use faer::Mat;
use serde::Serialize;
use thiserror::Error;

use crate::aerodynamics::CoefficientId;
use crate::dynamics::{Model, State};
use crate::wind::{Wind, WindState};

#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum StabilityError {
    #[error(
        "no equilibrium with β in [{beta_min_deg:.3}°, {beta_max_deg:.3}°] (the fit ranges of the \
         coefficients) and |φ| < 90°: Newton stopped at β = {beta_deg:.3}°, φ = {phi_deg:.3}° with \
         residual {residual_rad_s2:.3e} rad/s²"
    )]
    NoEquilibrium {
        beta_min_deg: f64,
        beta_max_deg: f64,
        beta_deg: f64,
        phi_deg: f64,
        residual_rad_s2: f64,
    },
    #[error("the state matrix has non-finite entries (at wind {wind_speed_m_s} m/s)")]
    NonFinite { wind_speed_m_s: f64 },
    #[error("the eigenvalue solver failed on the 4 × 4 state matrix")]
    Eigen,
    #[error("stability needs a steady wind; the run has a wind series")]
    NotSteady,
    #[error("the nonlinear check run failed: {message}")]
    Nonlinear { message: String },
}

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
        }),
        Wind::Series(_) => Err(StabilityError::NotSteady),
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

/// The Jacobian ∂f/∂x of any state-derivative function by Richardson-
/// extrapolated central differences, `(4 D(h/2) − D(h)) / 3` with
/// `D(h) = (f(x + h e_j) − f(x − h e_j)) / 2h`: truncation O(h⁴), so
/// h = 1e-3 per unit of state keeps it and the round-off near 1e-12.
pub fn jacobian_fd<const N: usize>(
    f: impl Fn(&[f64; N]) -> [f64; N],
    x: &[f64; N],
    steps: &[f64; N],
) -> [[f64; N]; N] {
    let central = |j: usize, h: f64| {
        let (mut xp, mut xm) = (*x, *x);
        xp[j] += h;
        xm[j] -= h;
        let (fp, fm) = (f(&xp), f(&xm));
        std::array::from_fn::<f64, N, _>(|i| (fp[i] - fm[i]) / (2.0 * h))
    };
    let mut a = [[0.0; N]; N];
    for j in 0..N {
        let (d1, d2) = (central(j, steps[j]), central(j, 0.5 * steps[j]));
        for i in 0..N {
            a[i][j] = (4.0 * d2[i] - d1[i]) / 3.0;
        }
    }
    a
}

/// The state matrix of Eq. 19 about y by [`jacobian_fd`] of
/// [`Model::evaluate`], steps 1e-3 rad and 1e-3 rad/s (scaled by |y| above 1).
pub fn state_matrix_fd(model: &Model, wind: &Wind, y: &State) -> [[f64; 4]; 4] {
    let steps = std::array::from_fn(|i| 1e-3 * y[i].abs().max(1.0));
    jacobian_fd(|x| model.evaluate(0.0, x, wind).derivative, y, &steps)
}

/// One eigenmode (a complex pair is one mode, given by its λ with ω_d > 0).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Mode {
    /// "yaw", "roll" or "coupled" (oscillatory), "yaw subsidence", "roll
    /// divergence", … (real).
    pub name: String,
    pub eigenvalue_re_1_s: f64,
    pub eigenvalue_im_rad_s: f64,
    pub oscillatory: bool,
    pub natural_frequency_rad_s: f64,
    pub damped_frequency_rad_s: f64,
    pub period_s: Option<f64>,
    /// −σ/|λ|: 1 for a real decaying mode, −1 for a real divergence.
    pub damping_ratio: f64,
    /// 1/|σ| of the envelope, s.
    pub time_constant_s: Option<f64>,
    pub time_to_half_s: Option<f64>,
    pub time_to_double_s: Option<f64>,
    /// |v_ψ|² / (|v_ψ|² + |v_φ|²) of the eigenvector's angle components.
    pub yaw_participation: f64,
    pub roll_participation: f64,
    pub stable: bool,
    /// The eigenvector, real and imaginary parts, scaled so that its larger
    /// angle component is exactly 1 (state order ψ, ψ̇, φ, φ̇).
    pub shape_re: [f64; 4],
    pub shape_im: [f64; 4],
}

/// The eigenmodes of a 4 × 4 state matrix, oscillatory modes first, each
/// group by increasing damping ratio.
///
/// # Errors
/// [`StabilityError::Eigen`] if faer's eigen-solver fails.
pub fn modes(a: &[[f64; 4]; 4]) -> Result<Vec<Mode>, StabilityError> {
    let m = Mat::<f64>::from_fn(4, 4, |i, j| a[i][j]);
    let evd = m.eigen().map_err(|_| StabilityError::Eigen)?;
    let s = evd.S().column_vector();
    let u = evd.U();
    let scale = a.iter().flatten().fold(0.0_f64, |m, x| m.max(x.abs()));
    let mut out = Vec::new();
    for k in 0..4 {
        let l = s[k];
        let real = l.im.abs() <= 1e-9 * scale.max(l.norm()).max(1e-300);
        if !real && l.im < 0.0 {
            continue;
        }
        let (re, im) = (l.re, if real { 0.0 } else { l.im });
        let v_psi = u[(0, k)].norm_sqr();
        let v_phi = u[(2, k)].norm_sqr();
        let yaw = if v_psi + v_phi > 0.0 {
            v_psi / (v_psi + v_phi)
        } else {
            0.5
        };
        let axis = if yaw >= 0.8 {
            "yaw"
        } else if yaw <= 0.2 {
            "roll"
        } else {
            "coupled"
        };
        let name = if !real {
            axis.to_string()
        } else if re < 0.0 {
            format!("{axis} subsidence")
        } else if re > 0.0 {
            format!("{axis} divergence")
        } else {
            format!("{axis} neutral")
        };
        let pivot = if v_psi >= v_phi { u[(0, k)] } else { u[(2, k)] };
        let shape: Vec<_> = (0..4).map(|i| u[(i, k)] / pivot).collect();
        let wn = re.hypot(im);
        let ln2 = std::f64::consts::LN_2;
        out.push(Mode {
            name,
            eigenvalue_re_1_s: re,
            eigenvalue_im_rad_s: im,
            oscillatory: !real,
            natural_frequency_rad_s: wn,
            damped_frequency_rad_s: im,
            period_s: (!real).then(|| std::f64::consts::TAU / im),
            damping_ratio: if wn > 0.0 { -re / wn + 0.0 } else { 0.0 },
            time_constant_s: (re != 0.0).then(|| 1.0 / re.abs()),
            time_to_half_s: (re < 0.0).then(|| -ln2 / re),
            time_to_double_s: (re > 0.0).then(|| ln2 / re),
            yaw_participation: yaw,
            roll_participation: 1.0 - yaw,
            stable: re < 0.0,
            shape_re: std::array::from_fn(|i| shape[i].re),
            shape_im: std::array::from_fn(|i| if real { 0.0 } else { shape[i].im }),
        });
    }
    out.sort_by(|a, b| {
        (b.oscillatory, a.damping_ratio)
            .partial_cmp(&(a.oscillatory, b.damping_ratio))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    Ok(out)
}

/// The linear stability of one configuration in one steady wind.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Analysis {
    pub equilibrium: Equilibrium,
    /// The analytic state matrix ([`Model::state_matrix`]), row-major.
    pub state_matrix: [[f64; 4]; 4],
    /// The finite-difference state matrix ([`state_matrix_fd`]).
    pub state_matrix_fd: [[f64; 4]; 4],
    /// max |A − A_fd| over max |A|.
    pub state_matrix_fd_relative_difference: f64,
    pub modes: Vec<Mode>,
    /// All Re λ < 0.
    pub stable: bool,
    /// "stable" (all Re λ < 0), "neutral" (the largest Re λ is 0 to
    /// round-off, as with no wind) or "unstable".
    pub verdict: &'static str,
    /// Index into `modes` of the mode of least damping ratio.
    pub least_damped: usize,
}

impl Analysis {
    pub fn least_damped_mode(&self) -> &Mode {
        &self.modes[self.least_damped]
    }
}

/// Equilibrium, both state matrices and the modes of the analytic one.
///
/// # Errors
/// No equilibrium, a non-steady wind, a non-finite A, or the eigen-solver.
pub fn analyse(model: &Model, wind: &Wind) -> Result<Analysis, StabilityError> {
    let w = steady(wind)?;
    let equilibrium = equilibrium(model, wind)?;
    let a = model.state_matrix(&w, &equilibrium.state);
    let a_fd = state_matrix_fd(model, wind, &equilibrium.state);
    if !a.iter().chain(&a_fd).flatten().all(|x| x.is_finite()) {
        return Err(StabilityError::NonFinite {
            wind_speed_m_s: w.speed_m_s,
        });
    }
    let size = a.iter().flatten().fold(0.0_f64, |m, x| m.max(x.abs()));
    let diff = a
        .iter()
        .flatten()
        .zip(a_fd.iter().flatten())
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
    let modes = modes(&a)?;
    let stable = modes.iter().all(|m| m.stable);
    let max_re = modes
        .iter()
        .map(|m| m.eigenvalue_re_1_s)
        .fold(f64::NEG_INFINITY, f64::max);
    let verdict = if stable && max_re < -1e-12 * size.max(1.0) {
        "stable"
    } else if max_re.abs() <= 1e-12 * size.max(1.0) {
        "neutral"
    } else {
        "unstable"
    };
    let least_damped = (0..modes.len())
        .min_by(|&i, &j| {
            let (a, b) = (&modes[i], &modes[j]);
            (a.damping_ratio, -a.eigenvalue_re_1_s)
                .partial_cmp(&(b.damping_ratio, -b.eigenvalue_re_1_s))
                .unwrap_or(std::cmp::Ordering::Equal)
        })
        .unwrap_or(0);
    Ok(Analysis {
        equilibrium,
        state_matrix: a,
        state_matrix_fd: a_fd,
        state_matrix_fd_relative_difference: if size > 0.0 { diff / size } else { 0.0 },
        modes,
        stable,
        verdict,
        least_damped,
    })
}

/// Where `g(p) = 0` on [lo, hi]: scanned at `scan` equal intervals for the
/// first sign change, then bisected to |Δp| ≤ tol. None when g keeps its
/// sign on every scan point.
///
/// # Errors
/// Whatever `g` returns.
pub fn find_crossing<E>(
    mut g: impl FnMut(f64) -> Result<f64, E>,
    lo: f64,
    hi: f64,
    scan: usize,
    tol: f64,
) -> Result<Option<f64>, E> {
    let scan = scan.max(1);
    let mut a = lo;
    let mut ga = g(a)?;
    if ga == 0.0 {
        return Ok(Some(a));
    }
    for k in 1..=scan {
        let b = lo + (hi - lo) * k as f64 / scan as f64;
        let gb = g(b)?;
        if gb == 0.0 {
            return Ok(Some(b));
        }
        if ga.signum() != gb.signum() {
            let (mut l, mut r, mut gl) = (a, b, ga);
            while (r - l).abs() > tol {
                let m = 0.5 * (l + r);
                let gm = g(m)?;
                if gm.signum() == gl.signum() {
                    l = m;
                    gl = gm;
                } else {
                    r = m;
                }
            }
            return Ok(Some(0.5 * (l + r)));
        }
        a = b;
        ga = gb;
    }
    Ok(None)
}

/// The frequency and decay rate of a sampled oscillation about 0, as a
/// reader of a response would measure them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MeasuredOscillation {
    /// π over the mean spacing of zero crossings, rad/s.
    pub frequency_rad_s: Option<f64>,
    /// ln(|x_k| / |x_k+1|) / (t_k+1 − t_k) over successive extrema, 1/s.
    pub decay_rate_1_s: Option<f64>,
    pub crossings: usize,
    pub extrema: usize,
}

/// Zero crossings by linear interpolation, extrema by a parabola through
/// the three samples about each local maximum of |x|.
pub fn measure_oscillation(t: &[f64], x: &[f64]) -> MeasuredOscillation {
    let n = t.len().min(x.len());
    let mut crossings = Vec::new();
    for i in 1..n {
        if x[i - 1] != 0.0 && x[i - 1].signum() != x[i].signum() {
            crossings.push(t[i - 1] + (t[i] - t[i - 1]) * x[i - 1] / (x[i - 1] - x[i]));
        }
    }
    let mut extrema = Vec::new();
    for i in 1..n.saturating_sub(1) {
        let (a, b, c) = (x[i - 1], x[i], x[i + 1]);
        if (b > a && b >= c) || (b < a && b <= c) {
            let h = t[i + 1] - t[i];
            let denom = a - 2.0 * b + c;
            let d = if denom != 0.0 {
                0.5 * (a - c) / denom
            } else {
                0.0
            };
            extrema.push((t[i] + d * h, (b - 0.25 * (a - c) * d).abs()));
        }
    }
    // Below 1e-6 of the first extremum the integrator's error, not the mode,
    // sets the peaks.
    if let Some(&(_, first)) = extrema.first() {
        extrema.retain(|e| e.1 > 1e-6 * first);
    }
    let frequency = (crossings.len() >= 2).then(|| {
        let span = crossings[crossings.len() - 1] - crossings[0];
        std::f64::consts::PI * (crossings.len() - 1) as f64 / span
    });
    let decay = (extrema.len() >= 2).then(|| {
        let rates: Vec<f64> = extrema
            .windows(2)
            .map(|w| (w[0].1 / w[1].1).ln() / (w[1].0 - w[0].0))
            .collect();
        rates.iter().sum::<f64>() / rates.len() as f64
    });
    MeasuredOscillation {
        frequency_rad_s: frequency,
        decay_rate_1_s: decay,
        crossings: crossings.len(),
        extrema: extrema.len(),
    }
}

/// One oscillatory mode excited alone in the nonlinear model and measured.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeCheck {
    pub mode: String,
    /// "yaw" or "roll": the angle measured (the mode's larger one).
    pub measured_angle: &'static str,
    pub amplitude_deg: f64,
    pub duration_s: f64,
    pub predicted_damped_frequency_rad_s: f64,
    pub predicted_decay_rate_1_s: f64,
    pub measured: MeasuredOscillation,
}

/// Each oscillatory mode of `an` checked against the nonlinear model: the
/// run starts at y_eq + a·Re(v) (v the mode shape, its larger angle
/// component 1, so a is that angle's amplitude), which a linear system
/// follows as that mode alone, and runs for six periods (or until its
/// envelope falls to 1e-6) sampled 400 times a period; the larger angle is measured with [`measure_oscillation`].
///
/// # Errors
/// [`StabilityError::Nonlinear`] when the integration fails.
pub fn nonlinear_check(
    model: &Model,
    base: &crate::simulation::RunSpec,
    an: &Analysis,
    amplitude_rad: f64,
) -> Result<Vec<ModeCheck>, StabilityError> {
    let w = steady(&base.wind)?;
    let mut out = Vec::new();
    for m in an.modes.iter().filter(|m| m.oscillatory) {
        let period = m.period_s.unwrap_or(1.0);
        let y0: State =
            std::array::from_fn(|i| an.equilibrium.state[i] + amplitude_rad * m.shape_re[i]);
        let mut run = base.clone();
        run.beta0_rad = y0[0] - w.heading_rad;
        run.yaw_rate0_rad_s = y0[1];
        run.phi0_rad = y0[2];
        run.roll_rate0_rad_s = y0[3];
        // Six periods, but no longer than the envelope takes to fall to 1e-6
        // (ln 1e6 ≈ 13.8 time constants): below that the integrator's error,
        // not the mode, makes the zero crossings.
        let fade = if m.eigenvalue_re_1_s < 0.0 {
            13.8 / -m.eigenvalue_re_1_s
        } else {
            f64::INFINITY
        };
        run.duration_s = (6.0 * period).min(fade);
        run.output_interval_s = period / 400.0;
        let sim = crate::simulation::simulate_model(model, &run).map_err(|e| {
            StabilityError::Nonlinear {
                message: e.to_string(),
            }
        })?;
        let yaw = m.yaw_participation >= 0.5;
        let t: Vec<f64> = sim.samples.iter().map(|s| s.t_s).collect();
        let x: Vec<f64> = sim
            .samples
            .iter()
            .map(|s| {
                if yaw {
                    s.beta_deg - an.equilibrium.beta_deg
                } else {
                    s.roll_deg - an.equilibrium.roll_deg
                }
            })
            .collect();
        out.push(ModeCheck {
            mode: m.name.clone(),
            measured_angle: if yaw { "yaw" } else { "roll" },
            amplitude_deg: amplitude_rad.to_degrees(),
            duration_s: run.duration_s,
            predicted_damped_frequency_rad_s: m.damped_frequency_rad_s,
            predicted_decay_rate_1_s: -m.eigenvalue_re_1_s,
            measured: measure_oscillation(&t, &x),
        });
    }
    Ok(out)
}

/// The plain small step from rest, away from the equilibrium: its yaw and
/// roll mix the modes, so it is what a flight test would see, beside the
/// single-mode checks of [`nonlinear_check`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StepCheck {
    pub beta_step_deg: f64,
    pub roll_step_deg: f64,
    pub duration_s: f64,
    pub yaw: MeasuredOscillation,
    pub roll: MeasuredOscillation,
}

/// The step β_eq + 1°, φ_eq + 0.5° from rest, 120 s sampled every 0.01 s
/// (about 100 samples per period of the fastest mode of the preset), each
/// angle's deviation from the equilibrium measured with [`measure_oscillation`].
///
/// # Errors
/// [`StabilityError::Nonlinear`] when the integration fails.
pub fn step_check(
    model: &Model,
    base: &crate::simulation::RunSpec,
    an: &Analysis,
) -> Result<StepCheck, StabilityError> {
    const BETA_STEP_DEG: f64 = 1.0;
    const ROLL_STEP_DEG: f64 = 0.5;
    const DURATION_S: f64 = 120.0;
    let e = &an.equilibrium;
    let mut run = base.clone();
    run.beta0_rad = (e.beta_deg + BETA_STEP_DEG).to_radians();
    run.phi0_rad = (e.roll_deg + ROLL_STEP_DEG).to_radians();
    run.yaw_rate0_rad_s = 0.0;
    run.roll_rate0_rad_s = 0.0;
    run.duration_s = DURATION_S;
    run.output_interval_s = 0.01;
    let sim =
        crate::simulation::simulate_model(model, &run).map_err(|e| StabilityError::Nonlinear {
            message: e.to_string(),
        })?;
    let t: Vec<f64> = sim.samples.iter().map(|s| s.t_s).collect();
    let yaw: Vec<f64> = sim
        .samples
        .iter()
        .map(|s| s.beta_deg - e.beta_deg)
        .collect();
    let roll: Vec<f64> = sim
        .samples
        .iter()
        .map(|s| s.roll_deg - e.roll_deg)
        .collect();
    Ok(StepCheck {
        beta_step_deg: BETA_STEP_DEG,
        roll_step_deg: ROLL_STEP_DEG,
        duration_s: DURATION_S,
        yaw: measure_oscillation(&t, &yaw),
        roll: measure_oscillation(&t, &roll),
    })
}

#[cfg(test)]
#[path = "stability_tests.rs"]
mod tests;
