//! The equations of motion against closed-form solutions and conservation laws.

use aerostab::Model;
use aerostab::integrator::Method;
use aerostab::simulation::simulate;
use aerostab::test_models::{linear_yaw, run, with_fins};

/// The yaw-only oscillator `I ψ̈ = qV (a_n ψ + a_d ψ̇)`, i.e.
/// `ψ̈ + 2ζω ψ̇ + ω² ψ = 0`, from ψ(0) = ψ0, ψ̇(0) = 0: the closed form in each regime.
fn oscillator(psi0: f64, omega: f64, zeta: f64, t: f64) -> f64 {
    if zeta < 1.0 {
        let wd = omega * (1.0 - zeta * zeta).sqrt();
        psi0 * (-zeta * omega * t).exp() * ((wd * t).cos() + zeta * omega / wd * (wd * t).sin())
    } else if zeta == 1.0 {
        psi0 * (-omega * t).exp() * (1.0 + omega * t)
    } else {
        let s = (zeta * zeta - 1.0).sqrt();
        let (r1, r2) = (-omega * (zeta - s), -omega * (zeta + s));
        psi0 * (r1 * (r2 * t).exp() - r2 * (r1 * t).exp()) / (r1 - r2)
    }
}

/// Builds the linear yaw model for a wanted ω and ζ at 10 m/s.
fn yaw_model(omega: f64, zeta: f64) -> (aerostab::Aerostat, f64) {
    let probe = Model::new(&linear_yaw(-1.0, -1.0), 5f64.to_radians()).unwrap();
    let qv = probe.dynamic_pressure_pa(10.0) * 1000.0;
    let inertia = probe.derived().yaw_inertia_total_kg_m2;
    let a_n = -omega * omega * inertia / qv;
    let a_d = -2.0 * zeta * omega * inertia / qv;
    (linear_yaw(a_n, a_d), inertia)
}

#[test]
fn linear_yaw_matches_the_damped_oscillator_in_every_regime() {
    // Dormand–Prince at rtol 1e-12 follows the closed form to well within
    // 1e-8 of the initial yaw over 60 s (about 10 periods at ω = 1 rad/s).
    let psi0 = 30f64.to_radians();
    for zeta in [0.1, 1.0, 3.0] {
        let omega = 1.0;
        let (aerostat, _) = yaw_model(omega, zeta);
        let sim = simulate(&aerostat, &run(10.0, psi0, 60.0)).unwrap();
        let worst = (0..=600)
            .map(|i| {
                let t = i as f64 * 0.1;
                (sim.trajectory.at(t)[0] - oscillator(psi0, omega, zeta, t)).abs() / psi0
            })
            .fold(0.0, f64::max);
        assert!(worst <= 1e-8, "ζ = {zeta}: relative error {worst:e}");
    }
}

#[test]
fn underdamped_yaw_metrics_match_the_closed_form() {
    // ψ = ψ0 e^{−ζωt}(cos ω_d t + ζω/ω_d sin ω_d t) first crosses 0 where
    // tan(ω_d t) = −ω_d/(ζω); its first extremum after that is at ω_d t = π
    // with |ψ| = ψ0 e^{−ζωπ/ω_d} (the classic overshoot).
    let (omega, zeta) = (0.4, 0.3);
    let psi0 = 45f64.to_radians();
    let (aerostat, _) = yaw_model(omega, zeta);
    let sim = simulate(&aerostat, &run(10.0, psi0, 120.0)).unwrap();
    let m = sim.metrics;
    let wd = omega * (1.0f64 - zeta * zeta).sqrt();
    let td = (std::f64::consts::PI - (wd / (zeta * omega)).atan()) / wd;
    assert!(
        (m.t_psi_d_s.unwrap() - td).abs() < 1e-7,
        "{:?} vs {td}",
        m.t_psi_d_s
    );
    let tp = std::f64::consts::PI / wd;
    assert!((m.t_psi_p_s.unwrap() - tp).abs() < 1e-6);
    let overshoot = psi0 * (-zeta * omega * tp).exp();
    assert!((m.psi_o_deg.unwrap() - overshoot.to_degrees()).abs() < 1e-7);
}

/// Global error at t = 10 s of the underdamped oscillator for a fixed step h.
fn global_error(method: Method) -> f64 {
    let (omega, zeta) = (1.0, 0.2);
    let psi0 = 0.5;
    let (aerostat, _) = yaw_model(omega, zeta);
    let mut spec = run(10.0, psi0, 10.0);
    spec.method = method;
    let sim = simulate(&aerostat, &spec).unwrap();
    (sim.trajectory.last()[0] - oscillator(psi0, omega, zeta, 10.0)).abs()
}

/// Least-squares slope of log(error) against log(h).
fn order(hs: &[f64], errors: &[f64]) -> f64 {
    let xs: Vec<f64> = hs.iter().map(|h| h.ln()).collect();
    let ys: Vec<f64> = errors.iter().map(|e| e.ln()).collect();
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let num: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let den: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    num / den
}

#[test]
fn rk4_converges_at_fourth_order() {
    // Halving the step divides the global error by 2⁴ = 16; the fitted slope
    // over four halvings lies within 0.15 of 4.
    let hs = [0.2, 0.1, 0.05, 0.025];
    let errors: Vec<f64> = hs
        .iter()
        .map(|&h| global_error(Method::Rk4 { step_s: h }))
        .collect();
    let p = order(&hs, &errors);
    assert!((p - 4.0).abs() < 0.15, "RK4 order {p}, errors {errors:?}");
}

#[test]
fn dormand_prince_converges_at_fifth_order() {
    // With the step pinned (initial = max = h, tolerances so loose no step is
    // rejected) Dormand–Prince advances its 5th-order solution. The ratio of
    // successive errors falls toward 2⁵ = 32 (42, 38, 33 here) while the
    // smallest stays above round-off (1e-14), so the fitted slope lies
    // within 0.25 of 5.
    let hs = [0.1, 0.05, 0.025, 0.0125];
    let errors: Vec<f64> = hs
        .iter()
        .map(|&h| {
            global_error(Method::DormandPrince {
                rtol: 1e6,
                atol: 1e6,
                max_step_s: Some(h),
                initial_step_s: Some(h),
            })
        })
        .collect();
    let p = order(&hs, &errors);
    assert!(
        (p - 5.0).abs() < 0.25,
        "Dormand–Prince order {p}, errors {errors:?}"
    );
}

/// Roll energy of the free pendulum: ½ I φ̇² + U(φ), with U = −∫ L_r dφ
/// evaluated by the exact L_r (docs/model.md §3).
fn roll_energy(model: &Model, phi: f64, phi_rate: f64) -> f64 {
    let inertia = model.derived().roll_inertia_total_kg_m2;
    // U(φ) = −∫0^φ L_r: with every force in the plane of symmetry (z = 0),
    // L_r = −k sin φ, so U = k (1 − cos φ).
    let k = model.derived().roll_stiffness_n_m_per_rad;
    0.5 * inertia * phi_rate * phi_rate + k * (1.0 - phi.cos())
}

#[test]
fn free_roll_pendulum_conserves_energy_over_100_periods() {
    // Wind 0: no aerodynamic moment, so roll is the conservative pendulum
    // I φ̈ = L_r(φ). Tight Dormand–Prince keeps the energy to 1e-9.
    let aerostat = with_fins(linear_yaw(-0.5, -1.0));
    let model = Model::new(&aerostat, 5f64.to_radians()).unwrap();
    let omega = model.derived().roll_natural_frequency_rad_s.unwrap();
    let period = std::f64::consts::TAU / omega;
    let mut spec = run(0.0, 0.0, 100.0 * period);
    spec.phi0_rad = 20f64.to_radians();
    let sim = simulate(&aerostat, &spec).unwrap();
    let e0 = roll_energy(&model, spec.phi0_rad, 0.0);
    let worst = sim
        .samples
        .iter()
        .map(|s| {
            (roll_energy(
                &model,
                s.roll_deg.to_radians(),
                s.roll_rate_deg_s.to_radians(),
            ) - e0)
                .abs()
                / e0
        })
        .fold(0.0, f64::max);
    assert!(worst < 1e-9, "relative energy drift {worst:e}");
    // No wind, no yaw moment: the yaw stays where it started.
    assert!(sim.samples.iter().all(|s| s.yaw_deg.abs() < 1e-12));
}

#[test]
fn small_roll_period_is_two_pi_root_inertia_over_stiffness() {
    // T = 2π √((J_φ + λ44)/k_φ) with k_φ = cos θ Σ F_i y_i from the forces.
    // At φ0 = 1e-4 rad the amplitude correction φ0²/16 is 6e-10.
    let aerostat = with_fins(linear_yaw(-0.5, -1.0));
    let model = Model::new(&aerostat, 5f64.to_radians()).unwrap();
    let d = model.derived();
    let sum_fy: f64 = model
        .forces()
        .forces()
        .iter()
        .map(|f| f.force_n * f.point_body_m[1])
        .sum();
    let k = 5f64.to_radians().cos() * sum_fy;
    let expected = std::f64::consts::TAU * ((d.j_phi_kg_m2 + d.lambda44_kg_m2) / k).sqrt();
    let mut spec = run(0.0, 0.0, 10.0 * expected);
    spec.phi0_rad = 1e-4;
    let sim = simulate(&aerostat, &spec).unwrap();
    let measured = std::f64::consts::TAU / sim.metrics.omega_a_rad_s.unwrap();
    assert!(
        (measured - expected).abs() < 1e-8 * expected,
        "{measured} vs {expected}"
    );
}

#[test]
fn product_of_inertia_couples_through_the_mass_matrix() {
    // With I_xy ≠ 0 the accelerations must satisfy both rows of Eq. 19:
    // (J_ψ+λ55) ψ̈ − I_xy φ̈ = N and (J_φ+λ44) φ̈ − I_xy ψ̈ = L.
    let mut aerostat = linear_yaw(-0.5, -1.0);
    aerostat.inertia.i_xy_kg_m2 = 3000.0;
    let model = Model::new(&aerostat, 5f64.to_radians()).unwrap();
    let wind = aerostab::wind::Wind::Steady {
        speed_m_s: 10.0,
        heading_rad: 0.0,
    };
    let y = [0.3, 0.05, 0.1, -0.02];
    let e = model.evaluate(0.0, &y, &wind);
    let d = model.derived();
    let m = e.moments;
    let yaw = d.yaw_inertia_total_kg_m2 * e.derivative[1]
        - 3000.0 * e.derivative[3]
        - (m.aero_yaw_n_m + m.yaw_damping_n_m);
    let roll = d.roll_inertia_total_kg_m2 * e.derivative[3]
        - 3000.0 * e.derivative[1]
        - (m.aero_roll_n_m + m.roll_damping_n_m + m.restoring_n_m);
    assert!(
        yaw.abs() < 1e-9 && roll.abs() < 1e-9,
        "residuals {yaw} {roll}"
    );
    // The reported coupling moments are exactly the I_xy terms.
    assert!((m.yaw_coupling_n_m - 3000.0 * e.derivative[3]).abs() < 1e-9);
    assert!((m.roll_coupling_n_m - 3000.0 * e.derivative[1]).abs() < 1e-9);
}

#[test]
fn coupled_free_motion_conserves_kinetic_plus_potential_energy() {
    // Wind 0 and I_xy ≠ 0: T = ½ [I_ψ ψ̇² − 2 I_xy ψ̇ φ̇ + I_φ φ̇²] plus
    // U = k(1 − cos φ) is conserved although yaw and roll exchange motion.
    let mut aerostat = linear_yaw(-0.5, -1.0);
    aerostat.inertia.i_xy_kg_m2 = 4000.0;
    let model = Model::new(&aerostat, 5f64.to_radians()).unwrap();
    let d = model.derived().clone();
    let energy = |psi_rate: f64, phi: f64, phi_rate: f64| {
        0.5 * (d.yaw_inertia_total_kg_m2 * psi_rate * psi_rate - 2.0 * 4000.0 * psi_rate * phi_rate
            + d.roll_inertia_total_kg_m2 * phi_rate * phi_rate)
            + d.roll_stiffness_n_m_per_rad * (1.0 - phi.cos())
    };
    let mut spec = run(0.0, 0.0, 60.0);
    spec.phi0_rad = 0.2;
    let sim = simulate(&aerostat, &spec).unwrap();
    let e0 = energy(0.0, 0.2, 0.0);
    let worst = sim
        .samples
        .iter()
        .map(|s| {
            (energy(
                s.yaw_rate_deg_s.to_radians(),
                s.roll_deg.to_radians(),
                s.roll_rate_deg_s.to_radians(),
            ) - e0)
                .abs()
                / e0
        })
        .fold(0.0, f64::max);
    assert!(worst < 1e-9, "relative drift {worst:e}");
    // The roll swing drives a yaw motion it could not without I_xy.
    assert!(sim.samples.iter().any(|s| s.yaw_rate_deg_s.abs() > 0.1));
}

#[test]
fn free_roll_with_a_product_of_inertia_swings_at_the_reduced_inertia_frequency() {
    // No wind: the yaw row J_y ψ̈ − I_xy φ̈ = 0 gives ψ̈ = (I_xy/J_y) φ̈, so the
    // roll row becomes (J_r − I_xy²/J_y) φ̈ = −k_φ φ: ω = √(k_φ/(J_r − I_xy²/J_y)).
    // With I_xy² = ¼ J_y J_r that is 1/√(3/4) = 1.1547 times the yaw-held
    // √(k_φ/J_r), so the two cannot be confused; at φ0 = 1e-4 rad the
    // amplitude correction is 6e-10, and the measured period holds to 1e-8.
    let mut aerostat = linear_yaw(-0.5, -1.0);
    let (jy, jr) = (aerostat.inertia.j_psi_kg_m2, aerostat.inertia.j_phi_kg_m2);
    aerostat.inertia.i_xy_kg_m2 = 0.5 * (jy * jr).sqrt();
    let model = Model::new(&aerostat, 5f64.to_radians()).unwrap();
    let d = model.derived();
    let k = d.roll_stiffness_n_m_per_rad;
    let coupled = (k / (jr - 0.25 * jr)).sqrt();
    assert!((d.coupled_roll_natural_frequency_rad_s.unwrap() / coupled - 1.0).abs() < 1e-12);
    assert!((d.roll_natural_frequency_rad_s.unwrap() / (k / jr).sqrt() - 1.0).abs() < 1e-12);
    let mut spec = run(0.0, 0.0, 20.0 * std::f64::consts::TAU / coupled);
    spec.phi0_rad = 1e-4;
    let sim = simulate(&aerostat, &spec).unwrap();
    let measured = sim.metrics.omega_a_rad_s.unwrap();
    assert!(
        (measured / coupled - 1.0).abs() < 1e-8,
        "{measured} vs {coupled}"
    );
}

/// Yaw ψ about the vertical y, then pitch θ about the new z, then roll φ
/// about x_b (docs/model.md §1): the body axes as the columns of R.
fn attitude(psi: f64, theta: f64, phi: f64) -> [[f64; 3]; 3] {
    let (sp, cp) = psi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let (sf, cf) = phi.sin_cos();
    let ry = [[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]];
    let rz = [[ct, -st, 0.0], [st, ct, 0.0], [0.0, 0.0, 1.0]];
    let rx = [[1.0, 0.0, 0.0], [0.0, cf, -sf], [0.0, sf, cf]];
    let mul = |a: [[f64; 3]; 3], b: [[f64; 3]; 3]| {
        std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
    };
    mul(mul(ry, rz), rx)
}

#[test]
fn roll_damping_acts_on_the_body_roll_rate() {
    // The body angular velocity is the vee of Rᵀ Ṙ; differentiating the
    // attitude numerically (central difference, error ~1e-10) along a yaw
    // rate ψ̇ = 0.1 and a roll rate φ̇ = −0.03 rad/s at θ = 5° gives the x_b
    // component φ̇ + ψ̇ sin θ: the rate the roll damping must see.
    let (theta, psi_rate, phi_rate) = (5f64.to_radians(), 0.1, -0.03);
    let (psi, phi, h) = (0.4, 0.2, 1e-5);
    let r = attitude(psi, theta, phi);
    let (rp, rm) = (
        attitude(psi + psi_rate * h, theta, phi + phi_rate * h),
        attitude(psi - psi_rate * h, theta, phi - phi_rate * h),
    );
    // (Rᵀ Ṙ)[2][1] = ω_x.
    let omega_x: f64 = (0..3)
        .map(|k| r[k][2] * (rp[k][1] - rm[k][1]) / (2.0 * h))
        .sum();
    let p = phi_rate + psi_rate * theta.sin();
    assert!((omega_x - p).abs() < 1e-9, "{omega_x} vs {p}");

    // The model's roll damping is q V C_dφ(p): with a linear C_dφ = −0.01
    // per rad/s it is q V (−0.01) p, and with the paper's φ̇ alone
    // (`euler`) the yaw rate's share is missing.
    let mut aerostat = linear_yaw(-0.5, -1.0);
    aerostat.aero.roll_damping = aerostab::coefficients::Coefficient::polynomial(
        vec![0.0, -0.01],
        aerostab::coefficients::VariableUnit::RadS,
        (-10.0, 10.0),
    )
    .unwrap();
    let wind = aerostab::wind::Wind::Steady {
        speed_m_s: 10.0,
        heading_rad: 0.0,
    };
    let y = [0.1, psi_rate, 0.05, phi_rate];
    let body = Model::new(&aerostat, theta).unwrap();
    let qv = body.dynamic_pressure_pa(10.0) * 1000.0;
    let damping = body.evaluate(0.0, &y, &wind).moments.roll_damping_n_m;
    assert!((damping - qv * -0.01 * omega_x).abs() < 1e-7 * qv * 0.01 * p.abs());
    aerostat.aero.roll_damping_rate = aerostab::aerodynamics::RollDampingRate::Euler;
    let euler = Model::new(&aerostat, theta).unwrap();
    let damping = euler.evaluate(0.0, &y, &wind).moments.roll_damping_n_m;
    assert!((damping - qv * -0.01 * phi_rate).abs() < 1e-9 * qv);

    // The analytic state matrix carries the new ∂L/∂ψ̇ term: it matches a
    // central difference of the right-hand side (linear model: to rounding).
    let a = body.state_matrix(&wind.at(0.0), &y);
    for j in 0..4 {
        let step = 1e-6;
        let (mut up, mut down) = (y, y);
        up[j] += step;
        down[j] -= step;
        let (fu, fd) = (
            body.evaluate(0.0, &up, &wind).derivative,
            body.evaluate(0.0, &down, &wind).derivative,
        );
        for i in 0..4 {
            let fd_ij = (fu[i] - fd[i]) / (2.0 * step);
            assert!(
                (a[i][j] - fd_ij).abs() <= 1e-6 * (1.0 + fd_ij.abs()),
                "A[{i}][{j}] {} vs {fd_ij}",
                a[i][j]
            );
        }
    }
}

#[test]
fn rate_cross_derivatives_scale_as_the_damping_does() {
    // At twice the reference speed a static derivative (∝ q) is 4 times its
    // reference value; a rotary derivative is q L/v-scaled, so twice under
    // `reduced_rate` and, like the paper's damping, 4 times under `paper`.
    let mut aerostat = linear_yaw(-0.5, -1.0);
    aerostat.coupling.n_phi_n_m_per_rad = 100.0;
    aerostat.coupling.n_phi_rate_n_m_s_per_rad = 10.0;
    aerostat.coupling.l_psi_rate_n_m_s_per_rad = -20.0;
    let paper = Model::new(&aerostat, 0.0).unwrap();
    assert_eq!(paper.coupling_at(20.0), (400.0, 40.0, -80.0));
    aerostat.aero.damping_scaling = aerostab::aerodynamics::DampingScaling::ReducedRate;
    let reduced = Model::new(&aerostat, 0.0).unwrap();
    assert_eq!(reduced.coupling_at(20.0), (400.0, 20.0, -40.0));
    assert_eq!(reduced.coupling_at(0.0), (0.0, 0.0, 0.0));
}

#[test]
fn yaw_added_inertia_is_taken_about_the_tether_point() {
    // Lamb's spheroid of the hull's length and volume has, about its centre,
    // λ55B = k′ ρ V (a² + b²)/5 and a sway added mass k2 ρ V with no coupling
    // to rotation (fore–aft symmetry), so about the vertical through the
    // tether point 3 m forward of the centre of buoyancy the added inertia is
    // λ55B + k2 ρ V · 3². The fins add cos² γ λ22F per fin at their own lever,
    // −10 − 3 = −13 m: Σ cos² γ = 1.5 for 0°, ±120°. (Level: at a pitch the
    // axis tilts, which the fins' own test checks.)
    let mut aerostat = with_fins(linear_yaw(-0.5, -1.0));
    aerostat.added_mass.hull = aerostab::aerostat::HullAddedMass::Lamb;
    let model = Model::new(&aerostat, 0.0).unwrap();
    let d = model.derived();
    let rho = d.air_density_kg_m3;
    let (v, a) = (1000.0, 12.5);
    let b = (3.0 * v / (4.0 * std::f64::consts::PI * a)).sqrt();
    let lamb = aerostab::added_mass::LambCoefficients::prolate_spheroid(a / b).unwrap();
    let own = lamb.k_prime * rho * v * (a * a + b * b) / 5.0;
    let hull = own + lamb.k2 * rho * v * 9.0;
    let fins = 1.5 * d.fin_lambda22_kg * 169.0;
    assert!((d.hull_lambda55_own_kg_m2 / own - 1.0).abs() < 1e-12);
    assert!((d.hull_lambda55_kg_m2 / hull - 1.0).abs() < 1e-12);
    assert!((d.fin_lambda55_kg_m2 / fins - 1.0).abs() < 1e-12);
    assert!((d.lambda55_kg_m2 / (hull + fins) - 1.0).abs() < 1e-12);
    // The paper's reading: the hull about its centre, the fins at 10 m.
    aerostat.added_mass.yaw_axis = aerostab::added_mass::YawAxis::EnvelopeCentre;
    let paper = Model::new(&aerostat, 0.0).unwrap();
    let d = paper.derived();
    assert!((d.hull_lambda55_kg_m2 / own - 1.0).abs() < 1e-12);
    assert!((d.fin_lambda55_kg_m2 / (1.5 * d.fin_lambda22_kg * 100.0) - 1.0).abs() < 1e-12);
}

#[test]
fn a_turning_wind_is_followed_with_the_damping_lag() {
    // ψ̈ + 2ζω ψ̇ + ω² (ψ − ψ_w) = 0 with the wind turning at a steady rate
    // r (a ramp in heading): once the start has decayed the aerostat turns
    // with it, lagging by β = −2ζ r / ω (the yaw damping acts on ψ̇ = r).
    // The turn is a ramp of 5° over 10 s, then a 1-cosine turn back that
    // leaves it at rest: the lag must then vanish.
    use aerostab::wind::Wind;
    use aerostab::wind::composed::{Change, ComposedWind, Shape};
    let (omega, zeta) = (1.0, 0.5);
    let (aerostat, _) = yaw_model(omega, zeta);
    let model = Model::new(&aerostat, 5f64.to_radians()).unwrap();
    let rate = 2f64.to_radians();
    let turn = |start_s: f64, shape: Shape, heading_rad: f64| Change {
        start_s,
        shape,
        speed_m_s: 0.0,
        heading_rad,
    };
    let mut spec = run(10.0, 0.0, 160.0);
    spec.wind = Wind::Composed(ComposedWind {
        mean_speed_m_s: 10.0,
        mean_heading_rad: 0.0,
        changes: vec![
            turn(0.0, Shape::Ramp { duration_s: 80.0 }, 80.0 * rate),
            turn(
                80.0,
                Shape::OneMinusCosine { rise_s: 20.0 },
                -10f64.to_radians(),
            ),
        ],
        turbulence: None,
    });
    let sim = aerostab::simulation::simulate_model(&model, &spec).unwrap();
    let beta = |t: f64| {
        let wind = spec.wind.at(t);
        sim.trajectory.at(t)[0] - wind.heading_rad
    };
    let lag = -2.0 * zeta * rate / omega;
    for t in [60.0, 70.0, 79.0] {
        assert!(
            (beta(t) / lag - 1.0).abs() < 1e-9,
            "t = {t}: {} vs {lag}",
            beta(t)
        );
    }
    // After the turn back the wind holds still: β decays as e^{−ζωt}.
    assert!(
        beta(160.0).abs() < 1e-12 + 1e-6 * lag.abs(),
        "{}",
        beta(160.0)
    );
}

#[test]
fn the_yaw_damping_acts_on_the_rate_relative_to_the_rotary_gust() {
    // A rotary gust r_g turns the local flow along the hull like a yaw of
    // the air: an aerostat yawing with it feels no yaw damping, and one at
    // rest feels the damping of the rate −r_g.
    use aerostab::wind::WindState;
    let (aerostat, _) = yaw_model(1.0, 0.5);
    let model = Model::new(&aerostat, 5f64.to_radians()).unwrap();
    let gust = 0.02;
    let wind = |r: f64| WindState {
        speed_m_s: 10.0,
        heading_rad: 0.0,
        heading_rate_rad_s: 0.0,
        yaw_gust_rad_s: r,
    };
    let with = model.aero_moments(&wind(gust), &[0.0, gust, 0.0, 0.0]);
    assert_eq!(with.yaw_damping_n_m, 0.0);
    let at_rest = model.aero_moments(&wind(gust), &[0.0, 0.0, 0.0, 0.0]);
    let turning = model.aero_moments(&wind(0.0), &[0.0, -gust, 0.0, 0.0]);
    assert_eq!(at_rest.yaw_damping_n_m, turning.yaw_damping_n_m);
    assert!(at_rest.yaw_damping_n_m > 0.0);
}
