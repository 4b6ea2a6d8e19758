//! The elastic catenary: a line hanging from two points with no ground contact
//! (docs/model.md §22; Irvine, *Cable Structures*, 1981, §2.2).
//!
//! For the horizontal tension H and the vertical tension at the top V (so
//! V_b = V − wL at the bottom), the point at unstretched arc length s from the
//! lower end lies at
//!
//! ```text
//! x(s) = (H/w) [asinh(V(s)/H) − asinh(V_b/H)] + H s / EA
//! z(s) = (1/w) [T(s) − T(0)]                 + (V_b s + w s²/2) / EA
//! ```
//!
//! with V(s) = V_b + w s and T(s) = √(H² + V(s)²); at s = L these are the
//! span equations of docs/model.md §22. The first terms are the inextensible
//! catenary, the second Hooke's law integrated along the line, since a line
//! element ds stretches to (1 + T/EA) ds along its tangent (H, V(s))/T.
//!
//! ## Numerics
//!
//! Everything is evaluated on the line scaled to unit length and unit weight
//! (h = H/wL, v = V/wL, ξ = x/L, ζ = z/L, ε = wL/EA), in forms that do not
//! cancel. When V and V_b have the same sign (no low point inside the span),
//! asinh(v/h) − asinh(v_b/h) and T(L) − T(0) are differences of nearly equal
//! numbers for a light or near-vertical line; the identities
//!
//! ```text
//! sinh(asinh a − asinh b) = (a² − b²) / (a √(1+b²) + b √(1+a²)),
//! √(h²+v²) − √(h²+v_b²)   = (v² − v_b²) / (√(h²+v²) + √(h²+v_b²))
//! ```
//!
//! (v² − v_b² = v + v_b on the unit line) remove the difference. With a low
//! point inside the span the two asinh terms have opposite signs and add.
//!
//! [`Catenary::from_spans`] solves the two span equations for (H, V) by
//! Newton's method with the analytic Jacobian, the line's flexibility. The
//! spans are the gradient of the strictly convex
//! Φ(H, V) = ∫₀ᴸ (T + T²/2EA) ds (differentiate under the integral:
//! ∂T/∂H = H/T, ∂T/∂V = V(s)/T), so the flexibility is symmetric and positive
//! definite and the solution, the minimum of Φ − H x − V z, is unique. The
//! line search backtracks on that function (Armijo), keeps H positive and
//! falls back to the span residual only where rounding hides its decrease. It
//! starts from Peyrot & Goulois's guess (Computers & Structures 10, 1979), as
//! FAST and MoorPy do, or from the straight line under Hooke's law when that
//! is tauter.

use super::{TetherError, TetherLine};

/// A solved line: its properties and its end tensions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Catenary {
    line: TetherLine,
    horizontal_tension_n: f64,
    top_vertical_tension_n: f64,
}

/// Newton iterations before the solve gives up (random lines over fourteen
/// decades of H/wL and EA/wL take at most about 50).
const MAX_ITERATIONS: usize = 200;
/// Step halvings of one line search.
const MAX_HALVINGS: usize = 60;
/// Converged when the span residual is below this times the spans' scale
/// max(1, x/L, |z|/L): about 20 units in the last place.
const SPAN_TOLERANCE: f64 = 4e-15;
/// The rounding level of the span equations, about 90 units in the last
/// place: below it, with the merit function's slope lost in rounding, the
/// iteration takes at most [`MAX_POLISHING`] more steps.
const SPAN_ROUNDING_LEVEL: f64 = 2e-14;
const MAX_POLISHING: usize = 8;
/// A solve that stops above the tolerance is still accepted below this: the
/// most ill-conditioned lines (near-vertical, nearly inextensible and nearly
/// straight, whose spans barely depend on V) end between 4e-15 and 2e-14.
const SPAN_ROUNDING_FLOOR: f64 = 1e-12;

impl Catenary {
    /// The line pulled at its top by the horizontal tension H = `h_n` and the
    /// vertical tension V_top = `v_top_n` (the aerostat's pull; docs/model.md
    /// §22, the inverse problem). Closed form: [`Catenary::spans_m`] then
    /// gives where the lower end lies.
    ///
    /// H = 0 is the vertical line; it hangs straight only if V_top ≥ wL.
    ///
    /// # Errors
    /// An invalid line; H or V_top not finite; H < 0; H = 0 with V_top < wL
    /// ([`TetherError::FoldedVertical`]).
    pub fn from_end_tensions(
        line: TetherLine,
        h_n: f64,
        v_top_n: f64,
    ) -> Result<Self, TetherError> {
        line.validate()?;
        finite("horizontal tension h_n", h_n)?;
        finite("vertical tension v_top_n", v_top_n)?;
        if h_n < 0.0 {
            return Err(TetherError::NegativeHorizontalTension { h_n });
        }
        if h_n == 0.0 && v_top_n < line.weight_n() {
            return Err(TetherError::FoldedVertical {
                v_top_n,
                weight_n: line.weight_n(),
            });
        }
        Ok(Self {
            line,
            horizontal_tension_n: h_n,
            top_vertical_tension_n: v_top_n,
        })
    }

    /// The line whose upper end lies `x_m` horizontally and `z_m` vertically
    /// from its lower end: solves the span equations of docs/model.md §22 for
    /// H and V_top.
    ///
    /// Every span with x > 0 is reachable by an elastic line (Hooke's law
    /// stretches it as far as needed: check [`Catenary::max_tension_n`]
    /// against the line's strength), and every chord shorter than L by an
    /// inextensible one. z may be negative (the "upper" end below the lower).
    /// x = 0 is the vertical line, solved in closed form when it hangs
    /// straight.
    ///
    /// # Errors
    /// An invalid line; a span not finite; x < 0; an inextensible line whose
    /// chord is not shorter than L ([`TetherError::SpanBeyondLength`]); x = 0
    /// with the upper end too low for a straight line
    /// ([`TetherError::VerticalSlack`]); [`TetherError::NoConvergence`].
    pub fn from_spans(line: TetherLine, x_m: f64, z_m: f64) -> Result<Self, TetherError> {
        line.validate()?;
        finite("horizontal span x_m", x_m)?;
        finite("vertical span z_m", z_m)?;
        if x_m < 0.0 {
            return Err(TetherError::NegativeHorizontalSpan { x_m });
        }
        let (l, ea) = (line.length_m, line.ea_n);
        let chord_m = x_m.hypot(z_m);
        if line.is_inextensible() && chord_m >= l {
            return Err(TetherError::SpanBeyondLength {
                chord_m,
                length_m: l,
            });
        }
        let wl = line.weight_n();
        if x_m == 0.0 {
            // The straight vertical line: z = L + (V − wL/2) L / EA, bottom
            // tension V − wL ≥ 0. (The inextensible case ends above: z < L.)
            let z_min_m = l + wl * l / (2.0 * ea);
            if !line.is_inextensible() && z_m >= z_min_m {
                let v_top_n = (0.5 * wl + ea * (z_m / l - 1.0)).max(wl);
                return Self::from_end_tensions(line, 0.0, v_top_n);
            }
            return Err(TetherError::VerticalSlack { z_m, z_min_m });
        }
        let eps = wl / ea;
        let target = [x_m / l, z_m / l];
        match solve_unit(target, eps) {
            Ok([h, v]) => Self::from_end_tensions(line, h * wl, v * wl),
            Err(stall) => Err(TetherError::NoConvergence {
                x_m,
                z_m,
                iterations: stall.iterations,
                residual_m: stall.residual * l,
                h_n: stall.at[0] * wl,
                v_top_n: stall.at[1] * wl,
            }),
        }
    }

    /// The line's properties.
    pub fn line(&self) -> &TetherLine {
        &self.line
    }

    /// H, N: the same at every point of the line.
    pub fn horizontal_tension_n(&self) -> f64 {
        self.horizontal_tension_n
    }

    /// V_top, N: the vertical tension at the upper end (up positive).
    pub fn top_vertical_tension_n(&self) -> f64 {
        self.top_vertical_tension_n
    }

    /// V_bottom = V_top − wL, N: the vertical tension at the lower end, up
    /// positive; negative when the lowest point lies inside the span.
    pub fn bottom_vertical_tension_n(&self) -> f64 {
        self.top_vertical_tension_n - self.line.weight_n()
    }

    /// The tension at the upper end, √(H² + V_top²), N.
    pub fn top_tension_n(&self) -> f64 {
        self.horizontal_tension_n.hypot(self.top_vertical_tension_n)
    }

    /// The tension at the lower end, √(H² + V_bottom²), N.
    pub fn bottom_tension_n(&self) -> f64 {
        self.horizontal_tension_n
            .hypot(self.bottom_vertical_tension_n())
    }

    /// The largest tension along the line, N: at one of its ends, since T(s)
    /// has a single minimum (at the low point, where V(s) = 0).
    pub fn max_tension_n(&self) -> f64 {
        self.top_tension_n().max(self.bottom_tension_n())
    }

    /// The force of the line on its upper end (the aerostat), [horizontal,
    /// vertical] in the line's plane, N: (−H, −V_top).
    pub fn force_on_top_n(&self) -> [f64; 2] {
        [-self.horizontal_tension_n, -self.top_vertical_tension_n]
    }

    /// The force of the line on its lower end (the anchor), N: (H, V_bottom).
    pub fn force_on_bottom_n(&self) -> [f64; 2] {
        [self.horizontal_tension_n, self.bottom_vertical_tension_n()]
    }

    /// The spans [x, z] from the lower to the upper end, m: the span
    /// equations of docs/model.md §22 (the point at s = L).
    pub fn spans_m(&self) -> [f64; 2] {
        self.point_m(self.line.length_m)
    }

    /// The point [x, z] of the line at unstretched arc length `s_m` from the
    /// lower end, m.
    ///
    /// # Errors
    /// `s_m` not finite or outside [0, L].
    pub fn position_m(&self, s_m: f64) -> Result<[f64; 2], TetherError> {
        self.check_arc(s_m)?;
        Ok(self.point_m(s_m))
    }

    /// [`Catenary::position_m`] at each of `s_m`, e.g. a lumped-mass line's nodes.
    ///
    /// # Errors
    /// The first arc length not finite or outside [0, L].
    pub fn positions_m(&self, s_m: &[f64]) -> Result<Vec<[f64; 2]>, TetherError> {
        s_m.iter().map(|&s| self.position_m(s)).collect()
    }

    /// The tension T(s) = √(H² + (V_bottom + w s)²) at arc length `s_m`, N.
    ///
    /// # Errors
    /// `s_m` not finite or outside [0, L].
    pub fn tension_n(&self, s_m: f64) -> Result<f64, TetherError> {
        self.check_arc(s_m)?;
        Ok(self
            .horizontal_tension_n
            .hypot(self.vertical_tension_at(s_m)))
    }

    /// The line's inclination above the horizontal at arc length `s_m`,
    /// atan2(V(s), H), rad: its slope dz/dx is V(s)/H, the stretch does not
    /// turn the tangent.
    ///
    /// # Errors
    /// `s_m` not finite or outside [0, L].
    pub fn inclination_rad(&self, s_m: f64) -> Result<f64, TetherError> {
        self.check_arc(s_m)?;
        Ok(self
            .vertical_tension_at(s_m)
            .atan2(self.horizontal_tension_n))
    }

    /// The lowest point of the line: its arc length and position [s, x, z], m.
    /// Inside the span where V(s) = 0, s = −V_bottom/w, when V_bottom < 0 <
    /// V_top; otherwise the lower end, or the upper end when V_top ≤ 0.
    pub fn lowest_point_m(&self) -> [f64; 3] {
        let l = self.line.length_m;
        let s = (-self.bottom_vertical_tension_n() / self.line.weight_n_per_m).clamp(0.0, l);
        let [x, z] = self.point_m(s);
        [s, x, z]
    }

    /// The elastic stretch, ∫₀ᴸ T ds / EA, m (closed form): the stretched
    /// length is L plus this. Zero for an inextensible line.
    pub fn stretch_m(&self) -> f64 {
        let (l, wl) = (self.line.length_m, self.line.weight_n());
        let eps = wl / self.line.ea_n;
        let (h, v) = (
            self.horizontal_tension_n / wl,
            self.top_vertical_tension_n / wl,
        );
        // ∫₀¹ √(h² + (v_b + σ)²) dσ = [u √(h²+u²) + h² asinh(u/h)]_{v_b}^{v} / 2
        let integral = if h == 0.0 {
            v - 0.5
        } else {
            let u = Unit::new(h, v);
            0.5 * (u.f_difference() + h * h * u.asinh_difference)
        };
        l * eps * integral
    }

    /// The flexibility [[∂x/∂H, ∂x/∂V_top], [∂z/∂H, ∂z/∂V_top]] at fixed
    /// length, m/N: how far the upper end moves (anchor fixed) per newton of
    /// change in its pull. Symmetric (Maxwell–Betti reciprocity). ∂x/∂H is
    /// infinite for a vertical line slack at its bottom (V_bottom = 0).
    pub fn flexibility_m_per_n(&self) -> [[f64; 2]; 2] {
        let (wl, w) = (self.line.weight_n(), self.line.weight_n_per_m);
        let eps = wl / self.line.ea_n;
        let (h, v) = (
            self.horizontal_tension_n / wl,
            self.top_vertical_tension_n / wl,
        );
        // x = L ξ(H/wL, V/wL): ∂x/∂H = (1/w) ∂ξ/∂h.
        let j = unit_flexibility(h, v, eps);
        [[j[0][0] / w, j[0][1] / w], [j[1][0] / w, j[1][1] / w]]
    }

    /// The stiffness, the inverse of [`Catenary::flexibility_m_per_n`]: the
    /// change of the pull (H, V_top) per metre the upper end moves, N/m.
    /// Infinite vertically for an inextensible vertical line.
    pub fn stiffness_n_per_m(&self) -> [[f64; 2]; 2] {
        let f = self.flexibility_m_per_n();
        if self.horizontal_tension_n == 0.0 {
            // Vertical: the flexibility is diagonal, possibly with ∞ or 0 on it.
            return [[1.0 / f[0][0], 0.0], [0.0, 1.0 / f[1][1]]];
        }
        let det = f[0][0] * f[1][1] - f[0][1] * f[1][0];
        [
            [f[1][1] / det, -f[0][1] / det],
            [-f[1][0] / det, f[0][0] / det],
        ]
    }

    fn vertical_tension_at(&self, s_m: f64) -> f64 {
        self.bottom_vertical_tension_n() + self.line.weight_n_per_m * s_m
    }

    fn check_arc(&self, s_m: f64) -> Result<(), TetherError> {
        finite("arc length s_m", s_m)?;
        if !(0.0..=self.line.length_m).contains(&s_m) {
            return Err(TetherError::ArcLengthOutside {
                s_m,
                length_m: self.line.length_m,
            });
        }
        Ok(())
    }

    /// The point at arc length s ∈ [0, L]: the part of the line below s is a
    /// line of length s, the same w and EA, the same H and top vertical
    /// tension V(s), so its spans are the unit spans scaled by s.
    fn point_m(&self, s_m: f64) -> [f64; 2] {
        if s_m == 0.0 {
            return [0.0, 0.0];
        }
        let ws = self.line.weight_n_per_m * s_m;
        let [xi, zeta] = unit_spans(
            self.horizontal_tension_n / ws,
            self.vertical_tension_at(s_m) / ws,
            ws / self.line.ea_n,
        );
        [s_m * xi, s_m * zeta]
    }
}

fn finite(what: &'static str, value: f64) -> Result<(), TetherError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(TetherError::NonFinite { what, value })
    }
}

/// The terms of the unit line (L = 1, wL = 1) at h > 0 and top vertical tension v,
/// in forms free of cancellation (module docs).
struct Unit {
    h: f64,
    v: f64,
    vb: f64,
    /// √(h² + v²), the top tension.
    t_top: f64,
    /// √(h² + v_b²), the bottom tension.
    t_bottom: f64,
    /// asinh(v/h) − asinh(v_b/h) ≥ 0.
    asinh_difference: f64,
    /// v t_b − v_b t_t = h² sinh(asinh_difference) ≥ 0.
    cross: f64,
}

impl Unit {
    fn new(h: f64, v: f64) -> Self {
        let vb = v - 1.0;
        let (t_top, t_bottom) = (h.hypot(v), h.hypot(vb));
        let (asinh_difference, cross) = if v * vb > 0.0 {
            // No low point inside: sinh of the difference without cancelling.
            let sinh = (v + vb) / (v * t_bottom + vb * t_top);
            (sinh.asinh(), h * h * sinh)
        } else {
            // The asinh terms have opposite signs (or one is zero) and add.
            (
                (v / h).asinh() - (vb / h).asinh(),
                v * t_bottom - vb * t_top,
            )
        };
        Self {
            h,
            v,
            vb,
            t_top,
            t_bottom,
            asinh_difference,
            cross,
        }
    }

    /// T(1) − T(0) = (v² − v_b²)/(t_t + t_b) = (v + v_b)/(t_t + t_b).
    fn tension_difference(&self) -> f64 {
        (self.v + self.vb) / (self.t_top + self.t_bottom)
    }

    /// v t_t − v_b t_b, the first term of ∫ T dσ, without cancelling.
    fn f_difference(&self) -> f64 {
        let (v, vb) = (self.v, self.vb);
        if v * vb > 0.0 {
            // v² t_t² − v_b² t_b² = (v² − v_b²)(h² + v² + v_b²).
            (v + vb) * (self.h * self.h + v * v + vb * vb) / (v * self.t_top + vb * self.t_bottom)
        } else {
            v * self.t_top - vb * self.t_bottom
        }
    }
}

/// The spans [ξ, ζ] = [x/L, z/L] of the unit line at h = H/wL ≥ 0, v = V_top/wL,
/// ε = wL/EA (docs/model.md §22).
fn unit_spans(h: f64, v: f64, eps: f64) -> [f64; 2] {
    if h == 0.0 {
        // Straight vertical line (v ≥ 1 is checked on construction).
        return [0.0, 1.0 + (v - 0.5) * eps];
    }
    let u = Unit::new(h, v);
    [
        h * u.asinh_difference + h * eps,
        u.tension_difference() + (v - 0.5) * eps,
    ]
}

/// The Jacobian ∂(ξ, ζ)/∂(h, v) of [`unit_spans`]:
///
/// ```text
/// ∂ξ/∂h = asinh(v/h) − asinh(v_b/h) − (v/t_t − v_b/t_b) + ε
/// ∂ξ/∂v = ∂ζ/∂h = h (1/t_t − 1/t_b) = −h (v + v_b) / ((t_t + t_b) t_t t_b)
/// ∂ζ/∂v = v/t_t − v_b/t_b + ε,        v/t_t − v_b/t_b = (v t_b − v_b t_t)/(t_t t_b)
/// ```
fn unit_flexibility(h: f64, v: f64, eps: f64) -> [[f64; 2]; 2] {
    if h == 0.0 {
        // ∂x/∂H = ∫ ds/T + L/EA = ln(V/V_b)/w + L/EA; the straight line is
        // rigid sideways to first order in V and has only Hooke's stretch.
        let vb = v - 1.0;
        return [[(v / vb).ln() + eps, 0.0], [0.0, eps]];
    }
    let u = Unit::new(h, v);
    let (tt, tb) = (u.t_top, u.t_bottom);
    let slope_difference = u.cross / (tt * tb);
    let off = -h * (u.v + u.vb) / ((tt + tb) * tt * tb);
    [
        [u.asinh_difference - slope_difference + eps, off],
        [off, slope_difference + eps],
    ]
}

/// Where a failed solve stopped, on the unit line.
struct Stall {
    iterations: usize,
    residual: f64,
    at: [f64; 2],
}

/// The starting point: Peyrot & Goulois's (their λ is the catenary
/// parameter of a parabola of the same length) or, when tauter, the straight
/// line under Hooke's law.
fn initial_guess(target: [f64; 2], eps: f64) -> [f64; 2] {
    let [xi, zeta] = target;
    let chord = xi.hypot(zeta);
    let lambda = if chord >= 1.0 {
        0.2
    } else {
        (3.0 * ((1.0 - zeta * zeta) / (xi * xi) - 1.0)).sqrt()
    };
    let mut h = (0.5 * xi / lambda).max(f64::MIN_POSITIVE);
    let mut v = 0.5 * (zeta / lambda.tanh() + 1.0);
    if chord > 1.0 && eps > 0.0 {
        let t = (chord - 1.0) / eps;
        let h_straight = t * xi / chord;
        if h_straight > h {
            h = h_straight;
            v = t * zeta / chord + 0.5;
        }
    }
    [h, v]
}

/// Newton's method on the unit line's span equations, h kept positive.
///
/// The spans are the gradient of the strictly convex Φ (module docs), so the
/// solution minimises Ψ(p) = Φ(p) − p · (ξ, ζ) and the Newton step descends
/// Ψ; the line search backtracks on Ψ (Armijo). The residual |r| would be a
/// poor merit function: near a vertical line z depends on H quadratically and
/// |r| has a curved valley in which its backtracking crawls. Ψ itself is not
/// evaluated — its differences would drown in rounding — but integrated
/// along the step from its gradient, ΔΨ(α) = ∫₀^α r(p + τ Δp) · Δp dτ
/// (4-point Gauss–Legendre, exact to the rounding of r for these analytic
/// spans). Where even that is noise, the search backtracks on |r|.
fn solve_unit(target: [f64; 2], eps: f64) -> Result<[f64; 2], Stall> {
    // 4-point Gauss–Legendre on [0, 1].
    const NODES: [f64; 4] = [
        0.069_431_844_202_973_71,
        0.330_009_478_207_571_87,
        0.669_990_521_792_428_1,
        0.930_568_155_797_026_3,
    ];
    const WEIGHTS: [f64; 4] = [
        0.173_927_422_568_726_93,
        0.326_072_577_431_273_07,
        0.326_072_577_431_273_07,
        0.173_927_422_568_726_93,
    ];
    let scale = 1f64.max(target[0].abs()).max(target[1].abs());
    let residual = |p: [f64; 2]| {
        let s = unit_spans(p[0], p[1], eps);
        [s[0] - target[0], s[1] - target[1]]
    };
    let norm = |r: [f64; 2]| r[0].hypot(r[1]);
    let mut p = initial_guess(target, eps);
    let mut r = residual(p);
    let mut n = norm(r);
    let (mut iterations, mut polishing) = (0, 0);
    while iterations < MAX_ITERATIONS && n.is_finite() && n > SPAN_TOLERANCE * scale {
        iterations += 1;
        let j = unit_flexibility(p[0], p[1], eps);
        let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        let step = [
            -(j[1][1] * r[0] - j[0][1] * r[1]) / det,
            -(j[0][0] * r[1] - j[1][0] * r[0]) / det,
        ];
        if !(step[0].is_finite() && step[1].is_finite()) {
            break;
        }
        // Ψ's slope along the step, −rᵀ J⁻¹ r < 0, and the rounding of r · Δp.
        let slope = r[0] * step[0] + r[1] * step[1];
        let noise = 64.0 * f64::EPSILON * scale * (step[0].abs() + step[1].abs());
        if -slope <= noise && n <= SPAN_ROUNDING_LEVEL * scale {
            // Ψ's slope is lost in rounding and |r| nearly so: a few more
            // steps on |r|, then stop.
            polishing += 1;
            if polishing > MAX_POLISHING {
                break;
            }
        }
        let delta_psi = |alpha: f64| {
            let along = |tau: f64| {
                let rt = residual([p[0] + tau * step[0], p[1] + tau * step[1]]);
                rt[0] * step[0] + rt[1] * step[1]
            };
            alpha
                * (0..4)
                    .map(|i| WEIGHTS[i] * along(alpha * NODES[i]))
                    .sum::<f64>()
        };
        // Never let h fall below a tenth of itself in one step.
        let mut alpha = if p[0] + step[0] < 0.1 * p[0] {
            0.9 * p[0] / -step[0]
        } else {
            1.0
        };
        let mut accepted = None;
        for _ in 0..MAX_HALVINGS {
            let trial = [p[0] + alpha * step[0], p[1] + alpha * step[1]];
            let rt = residual(trial);
            let nt = norm(rt);
            let decreases = if -slope > noise {
                delta_psi(alpha) <= 1e-4 * alpha * slope
            } else {
                nt <= (1.0 - 1e-4 * alpha) * n
            };
            if trial[0] > 0.0 && nt.is_finite() && decreases {
                accepted = Some((trial, rt, nt));
                break;
            }
            alpha *= 0.5;
        }
        match accepted {
            Some((trial, rt, nt)) => (p, r, n) = (trial, rt, nt),
            None => break,
        }
    }
    if n.is_finite() && n <= SPAN_ROUNDING_FLOOR * scale {
        Ok(p)
    } else {
        Err(Stall {
            iterations,
            residual: n,
            at: p,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The span equations as written in docs/model.md §22, term for term.
    fn textbook_spans(h: f64, v: f64, w: f64, l: f64, ea: f64) -> [f64; 2] {
        let vb = v - w * l;
        let x = h / w * ((v / h).asinh() - (vb / h).asinh()) + h * l / ea;
        let z = h / w * ((1.0 + (v / h).powi(2)).sqrt() - (1.0 + (vb / h).powi(2)).sqrt())
            + (v * l - 0.5 * w * l * l) / ea;
        [x, z]
    }

    #[test]
    fn the_cancellation_free_forms_are_the_textbook_spans() {
        // Where the textbook forms are well conditioned (a low point inside, a
        // moderately slack line, a near-vertical line) the two agree to rounding.
        for &(h, v) in &[
            (300.0, 450.0),
            (50.0, 1200.0),
            (2000.0, 1500.0),
            (1.0, 1001.0),
        ] {
            let line = TetherLine::new(100.0, 10.0, 2e6).unwrap();
            let c = Catenary::from_end_tensions(line, h, v).unwrap();
            let [x, z] = c.spans_m();
            let [xt, zt] = textbook_spans(h, v, 10.0, 100.0, 2e6);
            assert!(
                (x - xt).abs() < 1e-12 * 100.0,
                "x {x} vs {xt} at H = {h}, V = {v}"
            );
            assert!(
                (z - zt).abs() < 1e-12 * 100.0,
                "z {z} vs {zt} at H = {h}, V = {v}"
            );
        }
    }

    #[test]
    fn a_weightless_limit_stays_accurate() {
        // w = 1e-9 N/m under 1 kN: the line is straight to wL/T = 1e-10 and,
        // with V_top = T sin 30° + wL/2, tilted at 30° at mid-length, so
        // x = (L + TL/EA) cos 30° with an error of order (wL/T)² L = 1e-18 m.
        // The textbook forms keep seven digits here (7e-8 of L): H/w = 9e11
        // times an asinh difference of 1e-10 at arguments near 0.6.
        let (t, w, l) = (1000.0, 1e-9, 100.0);
        let line = TetherLine::new(l, w, 1e7).unwrap();
        let (c30, s30) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
        let c = Catenary::from_end_tensions(line, t * c30, t * s30 + 0.5 * w * l).unwrap();
        let stretched = l * (1.0 + t / 1e7);
        let [x, z] = c.spans_m();
        assert!((x - stretched * c30).abs() < 1e-13 * l, "{x}");
        assert!((z - stretched * s30).abs() < 1e-13 * l, "{z}");
        let [xt, _] = textbook_spans(t * c30, t * s30 + 0.5 * w * l, w, l, 1e7);
        assert!(
            (xt - stretched * c30).abs() > 1e-9 * l,
            "the textbook form was exact: {xt}"
        );
    }

    #[test]
    fn the_jacobian_is_the_derivative_of_the_spans() {
        // Central differences, step 1e-6 of the tension scale: truncation
        // ~1e-12 relative, rounding ~1e-10; 1e-7 is far from both.
        let line = TetherLine::new(250.0, 4.0, 5e6).unwrap();
        for &(h, v) in &[(400.0, 300.0), (2500.0, 1200.0), (30.0, 1100.0)] {
            let c = Catenary::from_end_tensions(line, h, v).unwrap();
            let f = c.flexibility_m_per_n();
            let d = 1e-6 * h.hypot(v);
            let at = |h, v| Catenary::from_end_tensions(line, h, v).unwrap().spans_m();
            let (xp, xm) = (at(h + d, v), at(h - d, v));
            let (yp, ym) = (at(h, v + d), at(h, v - d));
            for i in 0..2 {
                let dh = (xp[i] - xm[i]) / (2.0 * d);
                let dv = (yp[i] - ym[i]) / (2.0 * d);
                let tol = 1e-7 * f[0][0].abs().max(f[1][1].abs());
                assert!((f[i][0] - dh).abs() < tol, "∂{i}/∂H {} vs {dh}", f[i][0]);
                assert!((f[i][1] - dv).abs() < tol, "∂{i}/∂V {} vs {dv}", f[i][1]);
            }
            // The stiffness inverts it.
            let k = c.stiffness_n_per_m();
            let id00 = k[0][0] * f[0][0] + k[0][1] * f[1][0];
            let id01 = k[0][0] * f[0][1] + k[0][1] * f[1][1];
            assert!((id00 - 1.0).abs() < 1e-12 && id01.abs() < 1e-12);
        }
    }

    #[test]
    fn a_near_vertical_stiff_line_converges() {
        // A 1 m line at 4e-4 rad from the vertical, ε = wL/EA = 2e-10: its
        // chord falls short of L by h²/(2 v v_b) = 3.5e-8, so z depends on H
        // quadratically and the span residual has a curved valley that
        // backtracking on |r| crawled along for 200 iterations (a proptest
        // find). Backtracking on Φ − H x − V z takes full Newton steps.
        let line = TetherLine::new(1.0, 0.01, 10f64.powf(9.742_050_199_655_11) * 0.01).unwrap();
        let (h, v) = (
            10f64.powf(-3.383_691_200_709_704) * 0.01,
            0.021_271_491_068_291_69,
        );
        let [x, z] = Catenary::from_end_tensions(line, h, v).unwrap().spans_m();
        let eps = 0.01 / line.ea_n;
        let p = solve_unit([x, z], eps).unwrap_or_else(|s| panic!("stalled: {}", s.residual));
        let [xi, zeta] = unit_spans(p[0], p[1], eps);
        assert!((xi - x).hypot(zeta - z) <= SPAN_TOLERANCE);
        // V is fixed by that 3.5e-8 shortening alone: ∂ζ/∂v = 4e-8, so the
        // tolerance of 4e-15 on ζ leaves 1e-7 on v, and H follows V through
        // ξ ≈ h ln(v/v_b).
        assert!((p[0] * 0.01 / h - 1.0).abs() < 1e-7, "h {}", p[0]);
        assert!((p[1] * 0.01 / v - 1.0).abs() < 1e-7, "v {}", p[1]);
    }

    #[test]
    fn the_starting_guess_is_positive_and_finite() {
        for &(xi, zeta) in &[
            (0.5, 0.5),
            (1e-9, 0.9),
            (0.999, 0.0),
            (2.0, 1.0),
            (0.3, -0.9),
        ] {
            let [h, v] = initial_guess([xi, zeta], 1e-3);
            assert!(
                h > 0.0 && h.is_finite() && v.is_finite(),
                "{xi} {zeta}: {h} {v}"
            );
        }
    }
}
