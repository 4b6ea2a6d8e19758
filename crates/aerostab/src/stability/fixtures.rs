//! Models and winds shared by the stability tests.

use crate::aerostat::Aerostat;
use crate::coefficients::{Coefficient, VariableUnit};
use crate::test_models::linear_yaw;
use crate::wind::Wind;

pub(super) fn wind(speed_m_s: f64) -> Wind {
    Wind::Steady {
        speed_m_s,
        heading_rad: 0.0,
    }
}

pub(super) fn pitch() -> f64 {
    5f64.to_radians()
}

/// Asymmetric, nonlinear, coupled: C_n and C_l offset (β_eq ≠ 0), cubic
/// C_n, roll damping, I_xy and the cross-derivatives all non-zero.
pub(super) fn coupled() -> Aerostat {
    let mut a = linear_yaw(-0.02, -0.005);
    let wide = (-1e6, 1e6);
    a.aero.yaw_moment =
        Coefficient::polynomial(vec![0.002, -0.02, 0.0, -0.05], VariableUnit::Rad, wide).unwrap();
    a.aero.roll_moment =
        Coefficient::polynomial(vec![0.001, 0.01, 0.004], VariableUnit::Rad, wide).unwrap();
    a.aero.roll_damping =
        Coefficient::polynomial(vec![0.0, -0.002, 0.0, -0.01], VariableUnit::RadS, wide).unwrap();
    a.inertia.i_xy_kg_m2 = 3.0e3;
    a.coupling.n_phi_n_m_per_rad = 500.0;
    a.coupling.n_phi_rate_n_m_s_per_rad = 200.0;
    a.coupling.l_psi_rate_n_m_s_per_rad = -300.0;
    a
}
