//! Static vertical forces, net lift and the restoring roll moment
//! (paper Eq. 2–10 and 30; docs/model.md §3).
//!
//! Every static force is vertical in the inertial frame. Seen from the body
//! frame S_b at pitch θ and roll φ, the up direction is
//! `e_up = (sin θ, cos θ cos φ, −cos θ sin φ)` (docs/model.md §1), so a force of
//! signed size F (up positive) at body point r has the moment
//! `r × (F e_up)` about the envelope centre o_b. Yaw does not appear: it is a
//! rotation about the vertical.

use thiserror::Error;

/// A vector in the body frame S_b (x_b to the nose, y_b up, z_b = x_b × y_b), m or N.
pub type Vec3 = [f64; 3];

/// The up unit vector in body axes at pitch θ and roll φ (docs/model.md §1).
pub fn up_unit_body(pitch_rad: f64, roll_rad: f64) -> Vec3 {
    let (st, ct) = pitch_rad.sin_cos();
    let (sp, cp) = roll_rad.sin_cos();
    [st, ct * cp, -ct * sp]
}

fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// One static force: vertical, of signed size `force_n` (up positive), applied at a body point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VerticalForce {
    pub name: &'static str,
    pub force_n: f64,
    pub point_body_m: Vec3,
}

/// What the static balance needs, in SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticInputs {
    pub gravity_m_s2: f64,
    pub air_density_kg_m3: f64,
    pub gas_density_kg_m3: f64,
    pub volume_m3: f64,
    pub envelope_mass_kg: f64,
    pub cg_body_m: Vec3,
    pub cb_body_m: Vec3,
    pub payload_mass_kg: f64,
    pub payload_body_m: Vec3,
    pub tether_point_body_m: Vec3,
}

#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ForcesError {
    /// The aerostat cannot fly: buoyancy does not exceed the weights (docs/model.md §3).
    #[error(
        "net lift is {net_lift_n:.1} N: the aerostat cannot fly here; it is short of \
         {shortfall_n:.1} N ({shortfall_kg:.2} kg of lift) — lighten the payload or \
         envelope, lower the altitude or raise the gas purity"
    )]
    NetLiftNotPositive {
        net_lift_n: f64,
        shortfall_n: f64,
        shortfall_kg: f64,
    },
}

/// The five static forces of docs/model.md §3 and the tether tension that balances them.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticForces {
    forces: [VerticalForce; 5],
    gravity_m_s2: f64,
}

impl StaticForces {
    /// Buoyancy (+ρ_a g V at R_B), gas weight (−ρ_gas g V at R_B), envelope
    /// weight (−m g at R_G), payload weight (−m_l g at R_GL) and tether
    /// tension (−T at R_T, T the net of the others: Eq. 8 with static balance).
    ///
    /// # Errors
    /// [`ForcesError::NetLiftNotPositive`] when T ≤ 0, with the shortfall in newtons and kilograms.
    pub fn new(inputs: &StaticInputs) -> Result<Self, ForcesError> {
        let g = inputs.gravity_m_s2;
        let buoyancy = inputs.air_density_kg_m3 * g * inputs.volume_m3;
        let gas = -inputs.gas_density_kg_m3 * g * inputs.volume_m3;
        let envelope = -inputs.envelope_mass_kg * g;
        let payload = -inputs.payload_mass_kg * g;
        let net_lift = buoyancy + gas + envelope + payload;
        if net_lift.is_nan() || net_lift <= 0.0 {
            return Err(ForcesError::NetLiftNotPositive {
                net_lift_n: net_lift,
                shortfall_n: -net_lift,
                shortfall_kg: -net_lift / g,
            });
        }
        let force = |name, force_n, point_body_m| VerticalForce {
            name,
            force_n,
            point_body_m,
        };
        Ok(Self {
            forces: [
                force("buoyancy", buoyancy, inputs.cb_body_m),
                force("gas weight", gas, inputs.cb_body_m),
                force("envelope weight", envelope, inputs.cg_body_m),
                force("payload weight", payload, inputs.payload_body_m),
                force("tether tension", -net_lift, inputs.tether_point_body_m),
            ],
            gravity_m_s2: g,
        })
    }

    /// The forces, in the order buoyancy, gas weight, envelope weight, payload weight, tether.
    pub fn forces(&self) -> &[VerticalForce; 5] {
        &self.forces
    }

    pub fn buoyancy_n(&self) -> f64 {
        self.forces[0].force_n
    }

    /// Weight of the lifting gas (positive number), N.
    pub fn gas_weight_n(&self) -> f64 {
        -self.forces[1].force_n
    }

    pub fn envelope_weight_n(&self) -> f64 {
        -self.forces[2].force_n
    }

    pub fn payload_weight_n(&self) -> f64 {
        -self.forces[3].force_n
    }

    /// Net lift = buoyancy − all weights = tether tension (docs/model.md §3), N.
    pub fn net_lift_n(&self) -> f64 {
        -self.forces[4].force_n
    }

    /// Tether tension T_d, N (equal to the net lift in static balance).
    pub fn tether_tension_n(&self) -> f64 {
        self.net_lift_n()
    }

    /// Net lift expressed as a mass, kg.
    pub fn net_lift_kg(&self) -> f64 {
        self.net_lift_n() / self.gravity_m_s2
    }

    /// Σ r_i × (F_i e_up): the moment of all static forces about o_b in body axes, N·m.
    pub fn moment_body(&self, pitch_rad: f64, roll_rad: f64) -> Vec3 {
        let up = up_unit_body(pitch_rad, roll_rad);
        self.forces.iter().fold([0.0; 3], |acc, f| {
            let m = cross(f.point_body_m, up.map(|u| f.force_n * u));
            [acc[0] + m[0], acc[1] + m[1], acc[2] + m[2]]
        })
    }

    /// Eq. 10: the restoring roll moment L_r(φ, θ), exact in both angles:
    /// `−Σ F_i cos θ (y_i sin φ + z_i cos φ)`, N·m.
    pub fn restoring_roll_moment(&self, pitch_rad: f64, roll_rad: f64) -> f64 {
        self.restoring_roll_moment_at_cos(pitch_rad.cos(), roll_rad)
    }

    /// [`StaticForces::restoring_roll_moment`] given cos θ (a model at a
    /// fixed pitch computes it once), the same number to the bit.
    pub fn restoring_roll_moment_at_cos(&self, cos_pitch: f64, roll_rad: f64) -> f64 {
        let (sp, cp) = roll_rad.sin_cos();
        -cos_pitch
            * self
                .forces
                .iter()
                .map(|f| f.force_n * (f.point_body_m[1] * sp + f.point_body_m[2] * cp))
                .sum::<f64>()
    }

    /// dL_r/dφ at roll φ: `−cos θ Σ F_i (y_i cos φ − z_i sin φ)`, N·m/rad
    /// (−k_φ at φ = 0), for linearising about a rolled equilibrium.
    pub fn restoring_roll_slope(&self, pitch_rad: f64, roll_rad: f64) -> f64 {
        let (sp, cp) = roll_rad.sin_cos();
        -pitch_rad.cos()
            * self
                .forces
                .iter()
                .map(|f| f.force_n * (f.point_body_m[1] * cp - f.point_body_m[2] * sp))
                .sum::<f64>()
    }

    /// Small-angle roll stiffness k_φ = −dL_r/dφ at φ = 0 = cos θ Σ F_i y_i, N·m/rad.
    /// Positive means a roll is restored (a pendulum); negative, the aerostat is statically unstable in roll.
    pub fn roll_stiffness_n_m_per_rad(&self, pitch_rad: f64) -> f64 {
        pitch_rad.cos()
            * self
                .forces
                .iter()
                .map(|f| f.force_n * f.point_body_m[1])
                .sum::<f64>()
    }

    /// The pitch component of the static moment at φ = 0: `Σ F_i (x_i cos θ − y_i sin θ)`, N·m.
    /// Zero is the trim condition of Eq. 30.
    pub fn pitch_moment_n_m(&self, pitch_rad: f64) -> f64 {
        self.moment_body(pitch_rad, 0.0)[2]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A simple aerostat: CB at the centre, CG slightly aft and low, payload and
    /// tether point on the lower contour.
    fn inputs() -> StaticInputs {
        StaticInputs {
            gravity_m_s2: 9.80665,
            air_density_kg_m3: 0.66011,
            gas_density_kg_m3: 0.0911,
            volume_m3: 3184.605,
            envelope_mass_kg: 611.64,
            cg_body_m: [-1.0, -0.5, 0.0],
            cb_body_m: [0.0, 0.0, 0.0],
            payload_mass_kg: 700.0,
            payload_body_m: [-3.0, -6.4, 0.0],
            tether_point_body_m: [4.58, -6.3, 0.0],
        }
    }

    #[test]
    fn vertical_forces_balance_with_the_tether() {
        // Static balance: the tether takes exactly the net lift, so the forces sum to zero.
        let f = StaticForces::new(&inputs()).unwrap();
        let sum: f64 = f.forces().iter().map(|f| f.force_n).sum();
        assert!(sum.abs() < 1e-9 * f.buoyancy_n(), "sum {sum}");
        let i = inputs();
        let expected = ((i.air_density_kg_m3 - i.gas_density_kg_m3) * i.volume_m3
            - i.envelope_mass_kg
            - i.payload_mass_kg)
            * i.gravity_m_s2;
        assert!((f.net_lift_n() - expected).abs() < 1e-9 * expected);
    }

    #[test]
    fn restoring_slope_at_zero_is_minus_cos_theta_sum_f_y() {
        // docs/model.md §3: dL_r/dφ at φ = 0 equals −cos θ Σ F_i y_i. Central difference
        // with h = 1e-5 rad has truncation error ~h² L''' ≈ 1e-10 relative.
        let f = StaticForces::new(&inputs()).unwrap();
        let theta = 5f64.to_radians();
        let sum_fy: f64 = f
            .forces()
            .iter()
            .map(|f| f.force_n * f.point_body_m[1])
            .sum();
        let h = 1e-5;
        let slope =
            (f.restoring_roll_moment(theta, h) - f.restoring_roll_moment(theta, -h)) / (2.0 * h);
        let expected = -theta.cos() * sum_fy;
        assert!(
            (slope - expected).abs() < 1e-8 * expected.abs(),
            "{slope} vs {expected}"
        );
        assert!((f.roll_stiffness_n_m_per_rad(theta) + expected).abs() < 1e-12 * expected.abs());
        // A payload and tether below the centre make a pendulum: the roll is restored.
        assert!(f.roll_stiffness_n_m_per_rad(theta) > 0.0);
    }

    #[test]
    fn restoring_moment_at_a_large_angle_by_hand() {
        // Two forces only, by hand: +1000 N at (0, 2, 0.5) and −1000 N at (3, −4, −0.2),
        // θ = 10°, φ = 40°. L_r = −cos θ [1000 (2 sin φ + 0.5 cos φ) − 1000 (−4 sin φ − 0.2 cos φ)]
        //                      = −1000 cos θ (6 sin φ + 0.7 cos φ).
        let f = StaticForces {
            forces: [
                VerticalForce {
                    name: "a",
                    force_n: 1000.0,
                    point_body_m: [0.0, 2.0, 0.5],
                },
                VerticalForce {
                    name: "b",
                    force_n: -1000.0,
                    point_body_m: [3.0, -4.0, -0.2],
                },
                VerticalForce {
                    name: "c",
                    force_n: 0.0,
                    point_body_m: [0.0; 3],
                },
                VerticalForce {
                    name: "d",
                    force_n: 0.0,
                    point_body_m: [0.0; 3],
                },
                VerticalForce {
                    name: "e",
                    force_n: 0.0,
                    point_body_m: [0.0; 3],
                },
            ],
            gravity_m_s2: 9.80665,
        };
        let (theta, phi) = (10f64.to_radians(), 40f64.to_radians());
        let hand = -1000.0 * theta.cos() * (6.0 * phi.sin() + 0.7 * phi.cos());
        // cos 10° = 0.984808, sin 40° = 0.642788, cos 40° = 0.766044:
        // −1000 · 0.984808 · (3.856726 + 0.536231) = −4326.22 N·m
        assert!((hand + 4326.22).abs() < 0.01);
        assert!((f.restoring_roll_moment(theta, phi) - hand).abs() < 1e-9);
        // The same number from the full cross product.
        assert!((f.moment_body(theta, phi)[0] - hand).abs() < 1e-9);
    }

    #[test]
    fn net_lift_shortfall_is_reported_in_newtons_and_kilograms() {
        let mut i = inputs();
        i.payload_mass_kg = 2000.0;
        let lift_kg =
            (i.air_density_kg_m3 - i.gas_density_kg_m3) * i.volume_m3 - i.envelope_mass_kg;
        match StaticForces::new(&i) {
            Err(ForcesError::NetLiftNotPositive {
                shortfall_kg,
                shortfall_n,
                ..
            }) => {
                assert!((shortfall_kg - (2000.0 - lift_kg)).abs() < 1e-9);
                assert!((shortfall_n - shortfall_kg * 9.80665).abs() < 1e-6);
            }
            other => panic!("expected a shortfall, got {other:?}"),
        }
    }
}
