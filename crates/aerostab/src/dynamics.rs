//! The coupled yaw–roll equations of motion (paper Eq. 17–19, 20, 25; docs/model.md §2).
//!
//! ```text
//! (J_ψ + λ55) ψ̈ = q V_b [C_n(β) + C_dψ(ψ̇)] + N_c        (yaw, about the tether point)
//! (J_φ + λ44) φ̈ = q V_b [C_l(β) + C_dφ(φ̇)] + L_r(φ) + L_c (roll, about x_b)
//! N_c = N_φ φ + N_φ̇ φ̇ + I_xy φ̈,   L_c = L_ψ̇ ψ̇ + I_xy ψ̈
//! ```
//! With I_xy ≠ 0 the two equations share the 2 × 2 mass matrix
//! `[[J_ψ + λ55, −I_xy], [−I_xy, J_φ + λ44]]` and are solved together.
//! The state is `[ψ, ψ̇, φ, φ̇]` in rad and rad/s; pitch is held at θ.

use serde::Serialize;
use thiserror::Error;

use crate::added_mass::{
    AddedMassError, FinAddedInertia, FinSet, LambCoefficients, VerticalAxis, YawAxis, hull_k_table,
    hull_lamb,
};
use crate::aerodynamics::{AeroMoments, Aerodynamics, DampingScaling, RollDampingRate};
use crate::aerostat::{Aerostat, HullAddedMass, InvalidValue};
use crate::atmosphere::{AltitudeKind, Atmosphere, AtmosphereError};
use crate::forces::{ForcesError, StaticForces, StaticInputs};
use crate::gas::GasError;
use crate::wind::{Wind, WindState};

/// The state vector `[ψ, ψ̇, φ, φ̇]`, rad and rad/s.
pub type State = [f64; 4];

#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ModelError {
    #[error(transparent)]
    Invalid(#[from] InvalidValue),
    #[error("atmosphere: {0}")]
    Atmosphere(#[from] AtmosphereError),
    #[error("lifting gas: {0}")]
    Gas(#[from] GasError),
    #[error(transparent)]
    Forces(#[from] ForcesError),
    #[error("added mass: {0}")]
    AddedMass(#[from] AddedMassError),
    #[error("pitch {pitch_deg}° is not allowed: it must be finite and within (−90°, 90°)")]
    BadPitch { pitch_deg: f64 },
}

/// Everything the model derives from the inputs before integrating: what
/// `aerostab inspect` shows. Keys carry their units.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Derived {
    pub altitude_kind: &'static str,
    pub geometric_altitude_m: f64,
    pub geopotential_altitude_m: f64,
    pub temperature_k: f64,
    pub pressure_pa: f64,
    pub air_density_kg_m3: f64,
    pub gas_density_kg_m3: f64,
    pub buoyancy_n: f64,
    pub gas_weight_n: f64,
    pub envelope_weight_n: f64,
    pub payload_weight_n: f64,
    pub net_lift_n: f64,
    pub net_lift_kg: f64,
    pub tether_tension_n: f64,
    pub fineness_ratio: f64,
    /// Lamb's coefficients of the spheroid with the envelope's length and
    /// volume, whichever method is used (absent for a hull too fat to be a prolate spheroid).
    pub lamb_k1: Option<f64>,
    pub lamb_k2: Option<f64>,
    pub lamb_k_prime: Option<f64>,
    /// The vertical axis λ55 is about: `tether_point` or `envelope_centre`.
    pub yaw_axis: &'static str,
    pub hull_lambda44_kg_m2: f64,
    /// λ55B about the hull's own centre (Table 2 or Lamb).
    pub hull_lambda55_own_kg_m2: f64,
    /// k2 ρ V, the hull's sway added mass used for the transfer (0 without one), kg.
    pub hull_sway_added_mass_kg: f64,
    /// The hull's λ55 about the yaw axis: about the tether point's vertical,
    /// λ55B cos² θ + λ44B sin² θ plus the added masses moved at the centre of buoyancy.
    pub hull_lambda55_kg_m2: f64,
    /// The fins' root radius, the hull radius at their station, m.
    pub fin_root_radius_m: Option<f64>,
    /// s, the fin tips' distance from the axis, m.
    pub fin_tip_radius_m: Option<f64>,
    pub fin_roll_layout_factor: Option<f64>,
    pub fin_yaw_layout_factor: Option<f64>,
    pub fin_lambda22_kg: f64,
    pub fin_lambda44_kg_m2: f64,
    pub fin_lambda55_kg_m2: f64,
    pub lambda44_kg_m2: f64,
    pub lambda55_kg_m2: f64,
    pub j_psi_kg_m2: f64,
    pub j_phi_kg_m2: f64,
    /// The calibration factor on J_ψ (1 for a physical aerostat).
    pub j_psi_scale: f64,
    /// j_psi_scale · J_ψ + λ55.
    pub yaw_inertia_total_kg_m2: f64,
    /// J_φ + λ44.
    pub roll_inertia_total_kg_m2: f64,
    pub i_xy_kg_m2: f64,
    /// k_φ = −dL_r/dφ at φ = 0, N·m/rad (positive: the roll is restored).
    pub roll_stiffness_n_m_per_rad: f64,
    /// Small-angle natural frequency of the roll pendulum with the yaw held,
    /// √(k_φ / (J_φ + λ44)), rad/s (absent when k_φ ≤ 0).
    pub roll_natural_frequency_rad_s: Option<f64>,
    /// The same with the yaw free, as in a run without wind: the product of
    /// inertia turns the yaw with the roll (ψ̈ = I_xy φ̈ / J_y), so
    /// √(k_φ / (J_r − I_xy² / J_y)), J_y and J_r the total yaw and roll inertias, rad/s.
    pub coupled_roll_natural_frequency_rad_s: Option<f64>,
    /// The pitch moment of the static forces at φ = 0 (Eq. 30); zero when trimmed, N·m.
    pub trim_pitch_moment_n_m: f64,
    pub pitch_deg: f64,
    /// The strip-theory factor on the yaw damping (1 without a pivot transfer).
    pub yaw_damping_pivot_scale: f64,
}

/// The moment terms of Eq. 19 at one instant, N·m.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct MomentBreakdown {
    pub aero_yaw_n_m: f64,
    pub yaw_damping_n_m: f64,
    pub yaw_coupling_n_m: f64,
    pub aero_roll_n_m: f64,
    pub roll_damping_n_m: f64,
    pub restoring_n_m: f64,
    pub roll_coupling_n_m: f64,
}

/// The right-hand side at one instant, with its parts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluation {
    pub wind: WindState,
    /// β = ψ − ψ_w, rad.
    pub beta_rad: f64,
    pub derivative: State,
    pub moments: MomentBreakdown,
}

/// One aerostat ready to integrate: the inputs turned into the coefficients of Eq. 19.
#[derive(Debug, Clone)]
pub struct Model {
    derived: Derived,
    forces: StaticForces,
    aero: Aerodynamics,
    pitch_rad: f64,
    /// cos θ, for the restoring moment of every evaluation.
    cos_pitch: f64,
    air_density_kg_m3: f64,
    yaw_inertia: f64,
    roll_inertia: f64,
    i_xy: f64,
    /// ∂p/∂ψ̇ of the rate the roll damping sees: sin θ for the body roll rate
    /// p = φ̇ + ψ̇ sin θ, 0 for φ̇ alone.
    roll_rate_per_yaw_rate: f64,
    n_phi: f64,
    n_phi_rate: f64,
    l_psi_rate: f64,
}

impl Model {
    /// Builds the model at pitch θ.
    ///
    /// # Errors
    /// Any invalid input (named by its key), an altitude outside the
    /// standard, a bad gas, net lift ≤ 0, an impossible added-mass geometry.
    pub fn new(aerostat: &Aerostat, pitch_rad: f64) -> Result<Self, ModelError> {
        aerostat.validate()?;
        if !(pitch_rad.is_finite() && pitch_rad.abs() < std::f64::consts::FRAC_PI_2) {
            return Err(ModelError::BadPitch {
                pitch_deg: pitch_rad.to_degrees(),
            });
        }
        let env = &aerostat.environment;
        let atmosphere = Atmosphere::us_standard_1976(
            env.altitude_m,
            env.altitude_kind,
            env.temperature_offset_k,
        )?;
        let rho = atmosphere.density_kg_m3;
        let gas_density = aerostat.gas.density_kg_m3(&atmosphere)?;
        let envelope = &aerostat.envelope;
        let forces = StaticForces::new(&StaticInputs {
            gravity_m_s2: env.gravity_m_s2,
            air_density_kg_m3: rho,
            gas_density_kg_m3: gas_density,
            volume_m3: envelope.volume_m3,
            envelope_mass_kg: envelope.mass_kg,
            cg_body_m: envelope.cg_m,
            cb_body_m: envelope.cb_m,
            payload_mass_kg: aerostat.payload.mass_kg,
            payload_body_m: aerostat.payload.position_m,
            tether_point_body_m: aerostat.tether.point_m,
        })?;

        let (lamb_hull, lamb) = hull_lamb(rho, envelope.volume_m3, envelope.length_m)
            .map_or((None, None), |(h, k)| (Some(h), Some(k)));
        let hull = match aerostat.added_mass.hull {
            HullAddedMass::KTable { k44, k55 } => hull_k_table(k44, k55, rho, envelope.volume_m3)?,
            // Re-run to surface the geometry error if the envelope is not prolate.
            HullAddedMass::Lamb => match lamb_hull {
                Some(h) => h,
                None => hull_lamb(rho, envelope.volume_m3, envelope.length_m)?.0,
            },
            HullAddedMass::None => crate::added_mass::HullAddedInertia {
                lambda44_kg_m2: 0.0,
                lambda55_kg_m2: 0.0,
            },
        };
        // docs/model.md §4.3: λ55 about the axis of J_ψ (the vertical through
        // the tether point at pitch θ) or, the paper's reading, about the
        // envelope centre.
        let axis = match aerostat.added_mass.yaw_axis {
            YawAxis::TetherPoint => Some(VerticalAxis {
                point_m: aerostat.tether.point_m,
                pitch_rad,
            }),
            YawAxis::EnvelopeCentre => None,
        };
        // The fins were checked, by key, in `aerostat.validate()`.
        let fins = match &aerostat.added_mass.fins {
            Some(fins) => fins.added_inertia(rho, axis.as_ref()),
            None => FinAddedInertia::default(),
        };
        // About the tilted axis the hull turns with ω = (sin θ, cos θ, 0) ψ̇,
        // and its centre (the volume centroid, the centre of buoyancy) moves
        // with u × (R_B − R_T) ψ̇, carrying the axial and sway added masses
        // k1 ρ V and k2 ρ V (Lamb's, for the spheroid of length and volume).
        let transfer = match (&aerostat.added_mass.hull, axis) {
            (HullAddedMass::None, _) | (_, None) => None,
            (_, Some(axis)) => {
                let k = match lamb {
                    Some(k) => k,
                    None => hull_lamb(rho, envelope.volume_m3, envelope.length_m)?.1,
                };
                let mass = rho * envelope.volume_m3;
                let w = axis.velocity_per_rate(envelope.cb_m);
                let u = axis.direction();
                let own = u[0] * u[0] * hull.lambda44_kg_m2 + u[1] * u[1] * hull.lambda55_kg_m2;
                let translation = mass * (k.k1 * w[0] * w[0] + k.k2 * (w[1] * w[1] + w[2] * w[2]));
                Some((k.k2 * mass, own + translation))
            }
        };
        let (hull_sway, hull_lambda55) = transfer.unwrap_or((0.0, hull.lambda55_kg_m2));
        let lambda44 = hull.lambda44_kg_m2 + fins.lambda44_kg_m2;
        let lambda55 = hull_lambda55 + fins.lambda55_kg_m2;
        let inertia = &aerostat.inertia;
        let yaw_inertia = inertia.j_psi_scale * inertia.j_psi_kg_m2 + lambda55;
        let roll_inertia = inertia.j_phi_kg_m2 + lambda44;
        let k_phi = forces.roll_stiffness_n_m_per_rad(pitch_rad);
        let aero = Aerodynamics::new(
            aerostat.aero.clone(),
            envelope.volume_m3,
            aerostat.tether.point_m[0],
        );
        let derived = Derived {
            altitude_kind: match env.altitude_kind {
                AltitudeKind::Geometric => "geometric",
                AltitudeKind::Geopotential => "geopotential",
            },
            geometric_altitude_m: atmosphere.geometric_altitude_m,
            geopotential_altitude_m: atmosphere.geopotential_altitude_m,
            temperature_k: atmosphere.temperature_k,
            pressure_pa: atmosphere.pressure_pa,
            air_density_kg_m3: rho,
            gas_density_kg_m3: gas_density,
            buoyancy_n: forces.buoyancy_n(),
            gas_weight_n: forces.gas_weight_n(),
            envelope_weight_n: forces.envelope_weight_n(),
            payload_weight_n: forces.payload_weight_n(),
            net_lift_n: forces.net_lift_n(),
            net_lift_kg: forces.net_lift_kg(),
            tether_tension_n: forces.tether_tension_n(),
            fineness_ratio: envelope.length_m / envelope.max_diameter_m,
            lamb_k1: lamb.map(|k: LambCoefficients| k.k1),
            lamb_k2: lamb.map(|k| k.k2),
            lamb_k_prime: lamb.map(|k| k.k_prime),
            yaw_axis: match aerostat.added_mass.yaw_axis {
                YawAxis::TetherPoint => "tether_point",
                YawAxis::EnvelopeCentre => "envelope_centre",
            },
            hull_lambda44_kg_m2: hull.lambda44_kg_m2,
            hull_lambda55_own_kg_m2: hull.lambda55_kg_m2,
            hull_sway_added_mass_kg: hull_sway,
            hull_lambda55_kg_m2: hull_lambda55,
            fin_root_radius_m: aerostat.added_mass.fins.as_ref().map(|f| f.root_radius_m),
            fin_tip_radius_m: aerostat.added_mass.fins.as_ref().map(FinSet::tip_radius_m),
            fin_roll_layout_factor: aerostat
                .added_mass
                .fins
                .as_ref()
                .map(FinSet::roll_layout_factor),
            fin_yaw_layout_factor: aerostat
                .added_mass
                .fins
                .as_ref()
                .map(FinSet::yaw_layout_factor),
            fin_lambda22_kg: fins.lambda22_kg,
            fin_lambda44_kg_m2: fins.lambda44_kg_m2,
            fin_lambda55_kg_m2: fins.lambda55_kg_m2,
            lambda44_kg_m2: lambda44,
            lambda55_kg_m2: lambda55,
            j_psi_kg_m2: inertia.j_psi_kg_m2,
            j_phi_kg_m2: inertia.j_phi_kg_m2,
            j_psi_scale: inertia.j_psi_scale,
            yaw_inertia_total_kg_m2: yaw_inertia,
            roll_inertia_total_kg_m2: roll_inertia,
            i_xy_kg_m2: inertia.i_xy_kg_m2,
            roll_stiffness_n_m_per_rad: k_phi,
            roll_natural_frequency_rad_s: (k_phi > 0.0).then(|| (k_phi / roll_inertia).sqrt()),
            coupled_roll_natural_frequency_rad_s: (k_phi > 0.0).then(|| {
                let reduced = roll_inertia - inertia.i_xy_kg_m2.powi(2) / yaw_inertia;
                (k_phi / reduced).sqrt()
            }),
            trim_pitch_moment_n_m: forces.pitch_moment_n_m(pitch_rad),
            pitch_deg: pitch_rad.to_degrees(),
            yaw_damping_pivot_scale: aero.yaw_damping_scale(),
        };
        let c = &aerostat.coupling;
        Ok(Self {
            derived,
            forces,
            aero,
            pitch_rad,
            cos_pitch: pitch_rad.cos(),
            air_density_kg_m3: rho,
            yaw_inertia,
            roll_inertia,
            i_xy: inertia.i_xy_kg_m2,
            roll_rate_per_yaw_rate: match aerostat.aero.roll_damping_rate {
                RollDampingRate::Body => pitch_rad.sin(),
                RollDampingRate::Euler => 0.0,
            },
            n_phi: c.n_phi_n_m_per_rad,
            n_phi_rate: c.n_phi_rate_n_m_s_per_rad,
            l_psi_rate: c.l_psi_rate_n_m_s_per_rad,
        })
    }

    pub fn derived(&self) -> &Derived {
        &self.derived
    }

    pub fn forces(&self) -> &StaticForces {
        &self.forces
    }

    pub fn aerodynamics(&self) -> &Aerodynamics {
        &self.aero
    }

    pub fn pitch_rad(&self) -> f64 {
        self.pitch_rad
    }

    /// Dynamic pressure q = ½ ρ_a v², Pa.
    pub fn dynamic_pressure_pa(&self, wind_speed_m_s: f64) -> f64 {
        0.5 * self.air_density_kg_m3 * wind_speed_m_s * wind_speed_m_s
    }

    /// The roll rate the roll damping is evaluated at (docs/model.md §2): the
    /// body rate about x_b, p = φ̇ + ψ̇ sin θ, or φ̇ alone, rad/s.
    pub fn damped_roll_rate(&self, y: &State) -> f64 {
        y[3] + self.roll_rate_per_yaw_rate * y[1]
    }

    /// The aerodynamic moments at state y under the given wind.
    pub fn aero_moments(&self, wind: &WindState, y: &State) -> AeroMoments {
        self.aero.moments(
            self.air_density_kg_m3,
            wind.speed_m_s,
            y[0] - wind.heading_rad,
            y[1] - wind.yaw_gust_rad_s,
            self.damped_roll_rate(y),
        )
    }

    /// The coefficient variables (each in its unit) at state y, in the order of
    /// [`crate::aerodynamics::CoefficientId::ALL`].
    pub fn coefficient_arguments(&self, wind: &WindState, y: &State) -> [f64; 5] {
        self.aero.arguments(
            wind.speed_m_s,
            y[0] - wind.heading_rad,
            y[1] - wind.yaw_gust_rad_s,
            self.damped_roll_rate(y),
        )
    }

    /// Eq. 19 at time t and state y.
    pub fn evaluate(&self, t_s: f64, y: &State, wind: &Wind) -> Evaluation {
        self.evaluate_in(wind.at(t_s), y)
    }

    /// Eq. 19 at state y in the wind `wind`, whatever history it came from.
    pub fn evaluate_in(&self, wind: WindState, y: &State) -> Evaluation {
        let aero = self.aero_moments(&wind, y);
        let restoring = self
            .forces
            .restoring_roll_moment_at_cos(self.cos_pitch, y[2]);
        let (n_phi, n_phi_rate, l_psi_rate) = self.coupling_at(wind.speed_m_s);
        // Right-hand sides without the I_xy acceleration terms.
        let yaw_rhs = aero.yaw_n_m + aero.yaw_damping_n_m + n_phi * y[2] + n_phi_rate * y[3];
        let roll_rhs = aero.roll_n_m + aero.roll_damping_n_m + restoring + l_psi_rate * y[1];
        let det = self.yaw_inertia * self.roll_inertia - self.i_xy * self.i_xy;
        let yaw_acc = (self.roll_inertia * yaw_rhs + self.i_xy * roll_rhs) / det;
        let roll_acc = (self.i_xy * yaw_rhs + self.yaw_inertia * roll_rhs) / det;
        Evaluation {
            wind,
            beta_rad: y[0] - wind.heading_rad,
            derivative: [y[1], yaw_acc, y[3], roll_acc],
            moments: MomentBreakdown {
                aero_yaw_n_m: aero.yaw_n_m,
                yaw_damping_n_m: aero.yaw_damping_n_m,
                yaw_coupling_n_m: n_phi * y[2] + n_phi_rate * y[3] + self.i_xy * roll_acc,
                aero_roll_n_m: aero.roll_n_m,
                roll_damping_n_m: aero.roll_damping_n_m,
                restoring_n_m: restoring,
                roll_coupling_n_m: l_psi_rate * y[1] + self.i_xy * yaw_acc,
            },
        }
    }

    /// The analytic state matrix ∂ẏ/∂y of Eq. 19 at state y under a steady
    /// wind, row-major: the coefficient slopes at y, the slope of the exact
    /// restoring moment, the cross-derivatives and the mass matrix.
    pub fn state_matrix(&self, wind: &WindState, y: &State) -> [[f64; 4]; 4] {
        let v = wind.speed_m_s;
        let s = self.aero.moment_slopes(
            self.air_density_kg_m3,
            v,
            y[0] - wind.heading_rad,
            y[1],
            self.damped_roll_rate(y),
        );
        let (n_phi, n_phi_rate, l_psi_rate) = self.coupling_at(v);
        // ∂(yaw_rhs, roll_rhs)/∂(ψ, ψ̇, φ, φ̇) of `evaluate`.
        let yaw = [s.yaw_per_beta, s.yaw_damping_per_rate, n_phi, n_phi_rate];
        let roll = [
            s.roll_per_beta,
            l_psi_rate + self.roll_rate_per_yaw_rate * s.roll_damping_per_rate,
            self.forces.restoring_roll_slope(self.pitch_rad, y[2]),
            s.roll_damping_per_rate,
        ];
        let det = self.yaw_inertia * self.roll_inertia - self.i_xy * self.i_xy;
        let mut a = [[0.0; 4]; 4];
        a[0][1] = 1.0;
        a[2][3] = 1.0;
        for j in 0..4 {
            a[1][j] = (self.roll_inertia * yaw[j] + self.i_xy * roll[j]) / det;
            a[3][j] = (self.i_xy * yaw[j] + self.yaw_inertia * roll[j]) / det;
        }
        a
    }

    /// The aerodynamic cross-derivatives (N_φ, N_φ̇, L_ψ̇) at a wind speed
    /// (docs/model.md §2): given at `aero.reference_speed_m_s`, the static N_φ
    /// scales with the dynamic pressure, (v/v_ref)², and the rate derivatives
    /// as the damping does: (v/v_ref)² under `paper`, v/v_ref under
    /// `reduced_rate` (a rotary derivative). All vanish with the wind.
    pub fn coupling_at(&self, wind_speed_m_s: f64) -> (f64, f64, f64) {
        let spec = self.aero.spec();
        let ratio = wind_speed_m_s / spec.reference_speed_m_s;
        let rate = match spec.damping_scaling {
            DampingScaling::Paper => ratio * ratio,
            DampingScaling::ReducedRate => ratio,
        };
        (
            ratio * ratio * self.n_phi,
            rate * self.n_phi_rate,
            rate * self.l_psi_rate,
        )
    }

    /// The quasi-static roll of Eq. 28 (stage II): the small-angle roll at which
    /// the restoring moment balances the aerodynamic roll moment and the yaw
    /// motion's roll moments — the yaw-rate coupling and the roll damping of
    /// the body rate ψ̇ sin θ the yaw brings with φ̇ = 0 —
    /// `(L_Λ + L_d(ψ̇ sin θ) + L_ψ̇ ψ̇) / k_φ`, rad. None when k_φ ≤ 0.
    pub fn quasi_static_roll_rad(&self, wind: &WindState, y: &State) -> Option<f64> {
        let k = self.derived.roll_stiffness_n_m_per_rad;
        let (_, _, l_psi_rate) = self.coupling_at(wind.speed_m_s);
        let steady = self.aero_moments(wind, &[y[0], y[1], y[2], 0.0]);
        (k > 0.0).then(|| (steady.roll_n_m + steady.roll_damping_n_m + l_psi_rate * y[1]) / k)
    }
}
