//! The stationary response to turbulence (Dryden, or von Kármán through its
//! rational filters), without simulation: the
//! linearised model driven by the gusts, augmented with the gust filters'
//! states, and its state covariance from the continuous Lyapunov equation
//! (docs/model.md §16–§17).
//!
//! About the equilibrium y_eq in the mean wind, δẏ = A δy + G g with the
//! gusts g = (u_g, v_g, r_g). The columns of G are central differences of
//! the right-hand side in each gust: u_g and v_g change the wind the
//! aerostat sees (speed √((V + u_g)² + v_g²), heading ψ_w + atan2(v_g,
//! V + u_g)) and r_g the rate the yaw damping reads. The gusts are the
//! outputs of the filters ẋ_f = A_f x_f + B_f w, g = C_f x_f, so the joint
//! state z = (δy, x_f) obeys ż = [[A, G C_f], [0, A_f]] z + [0; B_f] w, and
//! its stationary covariance solves Â P + P Âᵀ + π B̂ B̂ᵀ = 0: eight states
//! with Dryden's filters (1 + 3), ten with von Kármán's (2 + 4). The
//! relative yaw is β = ψ − ψ_w − atan2(v_g, V) ≈ δψ − v_g / V.
//!
//! The one-sided power spectral density of an output y = cᵀz follows from
//! the same system ([`response_spectra`]): with the noise intensity π,
//! Φ_y(ω) = Σ_k |cᵀ (iωI − Â)⁻¹ b̂_k|² over the noise columns b̂_k, and
//! ∫₀^∞ Φ_y dω = cᵀ P c, the variance the Lyapunov solution gives (Parseval).

use nalgebra::{Complex, DMatrix, DVector};

use crate::dynamics::{Model, State};
use crate::wind::dryden::{INTENSITY, lyapunov};
use crate::wind::{Spectrum, TurbulenceSpec, WindState};
use serde::Serialize;

/// RMS values of the stationary lateral response.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurbulenceResponse {
    /// RMS of the relative yaw β, rad.
    pub beta_rms_rad: f64,
    /// RMS of the roll φ, rad.
    pub roll_rms_rad: f64,
    /// RMS of the yaw rate ψ̇ and the roll rate φ̇, rad/s.
    pub yaw_rate_rms_rad_s: f64,
    pub roll_rate_rms_rad_s: f64,
}

/// The turbulence and the RMS response to it in degrees, as the CLI's
/// `stability --turbulence --json` and the Python package report them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ResponseSummary {
    /// `dryden` or `von_karman`, as `wind.turbulence.spectrum` names it.
    pub spectrum: &'static str,
    pub sigma_u_m_s: f64,
    pub sigma_v_m_s: f64,
    pub scale_u_m: f64,
    pub scale_v_m: f64,
    pub body_length_m: f64,
    pub beta_rms_deg: f64,
    pub roll_rms_deg: f64,
    pub yaw_rate_rms_deg_s: f64,
    pub roll_rate_rms_deg_s: f64,
}

impl ResponseSummary {
    /// The summary of the response `rms` to the turbulence `spec`.
    pub fn new(spec: &TurbulenceSpec, rms: &TurbulenceResponse) -> ResponseSummary {
        let i = &spec.intensity;
        ResponseSummary {
            spectrum: match spec.spectrum {
                Spectrum::Dryden => "dryden",
                Spectrum::VonKarman => "von_karman",
            },
            sigma_u_m_s: i.sigma_u_m_s,
            sigma_v_m_s: i.sigma_v_m_s,
            scale_u_m: i.scale_u_m,
            scale_v_m: i.scale_v_m,
            body_length_m: spec.body_length_m,
            beta_rms_deg: rms.beta_rms_rad.to_degrees(),
            roll_rms_deg: rms.roll_rms_rad.to_degrees(),
            yaw_rate_rms_deg_s: rms.yaw_rate_rms_rad_s.to_degrees(),
            roll_rate_rms_deg_s: rms.roll_rate_rms_rad_s.to_degrees(),
        }
    }
}

/// The linearised model augmented with the gust filters: ż = Â z + B̂ w,
/// and the outputs β, φ, ψ̇, φ̇ as rows cᵀ of z.
struct Augmented {
    a: DMatrix<f64>,
    /// One column per independent white noise (u filter, lateral filter).
    noise: DMatrix<f64>,
    /// β, φ, ψ̇, φ̇.
    outputs: [DVector<f64>; 4],
}

impl Augmented {
    /// None when the augmented system has an eigenvalue with Re λ ≥ 0:
    /// no stationary response.
    fn new(
        model: &Model,
        mean: WindState,
        y_eq: &State,
        turbulence: &TurbulenceSpec,
    ) -> Option<Self> {
        let v = mean.speed_m_s;
        let a = model.state_matrix(&mean, y_eq);
        // The wind seen with gusts (u, v, r).
        let seen = |g: [f64; 3]| {
            let along = v + g[0];
            WindState {
                speed_m_s: along.hypot(g[1]),
                heading_rad: mean.heading_rad + g[1].atan2(along),
                heading_rate_rad_s: 0.0,
                yaw_gust_rad_s: g[2],
            }
        };
        // G: ∂ẏ/∂g by central differences, a step of 1e-6 of each gust's scale.
        let scales = [v, v, v / turbulence.body_length_m];
        let mut g_cols = [[0.0; 4]; 3];
        for (k, col) in g_cols.iter_mut().enumerate() {
            let h = 1e-6 * scales[k];
            let mut plus = [0.0; 3];
            let mut minus = [0.0; 3];
            plus[k] = h;
            minus[k] = -h;
            let (fp, fm) = (
                model.evaluate_in(seen(plus), y_eq).derivative,
                model.evaluate_in(seen(minus), y_eq).derivative,
            );
            *col = std::array::from_fn(|i| (fp[i] - fm[i]) / (2.0 * h));
        }
        let (u, lat) = turbulence.filters(v);
        // Joint state: δy (4), the u filter's (nu), the lateral filter's (nl).
        let (nu, nl) = (u.a.nrows(), lat.a.nrows());
        let (iu, il) = (4, 4 + nu);
        let n = 4 + nu + nl;
        let mut big = DMatrix::<f64>::zeros(n, n);
        for i in 0..4 {
            for j in 0..4 {
                big[(i, j)] = a[i][j];
            }
        }
        big.view_mut((iu, iu), (nu, nu)).copy_from(&u.a);
        big.view_mut((il, il), (nl, nl)).copy_from(&lat.a);
        // δẏ gets G_u u_g + G_v v_g + G_r r_g, each gust a row of C times its filter's state.
        for i in 0..4 {
            for j in 0..nu {
                big[(i, iu + j)] = g_cols[0][i] * u.c[(0, j)];
            }
            for j in 0..nl {
                big[(i, il + j)] = g_cols[1][i] * lat.c[(0, j)] + g_cols[2][i] * lat.c[(1, j)];
            }
        }
        if big
            .clone()
            .complex_eigenvalues()
            .iter()
            .any(|l| l.re >= 0.0)
        {
            return None;
        }
        // Two independent white noises, into the u filter and the lateral one.
        let mut noise = DMatrix::<f64>::zeros(n, 2);
        noise.view_mut((iu, 0), (nu, 1)).copy_from(&u.b);
        noise.view_mut((il, 1), (nl, 1)).copy_from(&lat.b);
        // β = δψ − v_g / V, with v_g = C_v x_lat.
        let mut beta = DVector::<f64>::zeros(n);
        beta[0] = 1.0;
        for j in 0..nl {
            beta[il + j] = -lat.c[(0, j)] / v;
        }
        let unit = |i: usize| DVector::from_fn(n, |k, _| if k == i { 1.0 } else { 0.0 });
        Some(Self {
            a: big,
            noise,
            outputs: [beta, unit(2), unit(1), unit(3)],
        })
    }
}

/// The stationary RMS response of `model` at the state `y_eq` (an
/// equilibrium in the steady wind `mean`) to `turbulence` carried at the
/// mean speed. None when the linearised system has no stationary
/// covariance (an unstable mode).
pub fn stationary_response(
    model: &Model,
    mean: WindState,
    y_eq: &State,
    turbulence: &TurbulenceSpec,
) -> Option<TurbulenceResponse> {
    let s = Augmented::new(model, mean, y_eq, turbulence)?;
    let p = lyapunov(&s.a, &(&s.noise * s.noise.transpose() * INTENSITY))?;
    let var = |c: &DVector<f64>| (c.transpose() * &p * c)[(0, 0)];
    let [beta, roll, yaw_rate, roll_rate] = s.outputs.each_ref().map(|c| var(c).sqrt());
    Some(TurbulenceResponse {
        beta_rms_rad: beta,
        roll_rms_rad: roll,
        yaw_rate_rms_rad_s: yaw_rate,
        roll_rate_rms_rad_s: roll_rate,
    })
}

/// The one-sided power spectral densities of the stationary response at
/// one angular frequency ω (rad/s): ∫₀^∞ Φ dω is the variance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResponseSpectrum {
    pub omega_rad_s: f64,
    /// Φ_β, rad² per rad/s.
    pub beta: f64,
    /// Φ_φ, rad² per rad/s.
    pub roll: f64,
    /// Φ_ψ̇ and Φ_φ̇, (rad/s)² per rad/s.
    pub yaw_rate: f64,
    pub roll_rate: f64,
}

impl ResponseSpectrum {
    /// The frequency in hertz and the spectra of β, φ, ψ̇ and φ̇ one-sided
    /// per hertz in degrees (deg²/Hz, (deg/s)²/Hz): Φ(f) = 2π Φ(ω).
    pub fn per_hz_deg(&self) -> (f64, [f64; 4]) {
        let scale = std::f64::consts::TAU * (180.0 / std::f64::consts::PI).powi(2);
        (
            self.omega_rad_s / std::f64::consts::TAU,
            [self.beta, self.roll, self.yaw_rate, self.roll_rate].map(|v| v * scale),
        )
    }
}

/// The spectra of β, φ, ψ̇ and φ̇ at each ω of `omegas_rad_s`, from the
/// transfer function of the augmented system (see the module docs); None
/// as for [`stationary_response`], or where iωI − Â is singular.
pub fn response_spectra(
    model: &Model,
    mean: WindState,
    y_eq: &State,
    turbulence: &TurbulenceSpec,
    omegas_rad_s: &[f64],
) -> Option<Vec<ResponseSpectrum>> {
    let s = Augmented::new(model, mean, y_eq, turbulence)?;
    let n = s.a.nrows();
    let a = s.a.map(|x| Complex::new(x, 0.0));
    let noise = s.noise.map(|x| Complex::new(x, 0.0));
    omegas_rad_s
        .iter()
        .map(|&w| {
            let m = DMatrix::from_diagonal_element(n, n, Complex::new(0.0, w)) - &a;
            // X = (iωI − Â)⁻¹ B̂, one column per noise.
            let x = m.lu().solve(&noise)?;
            let psd = |c: &DVector<f64>| {
                (0..x.ncols())
                    .map(|k| {
                        let h: Complex<f64> = (0..n).map(|i| x[(i, k)] * c[i]).sum();
                        h.norm_sqr()
                    })
                    .sum::<f64>()
                    * INTENSITY
                    / std::f64::consts::PI
            };
            let [beta, roll, yaw_rate, roll_rate] = s.outputs.each_ref().map(psd);
            Some(ResponseSpectrum {
                omega_rad_s: w,
                beta,
                roll,
                yaw_rate,
                roll_rate,
            })
        })
        .collect()
}
