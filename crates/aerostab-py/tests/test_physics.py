"""Closed-form cases through the Python API: the same ones the Rust tests
check (crates/aerostab/tests/dynamics.rs, crates/aerostab-cli/tests/cli.rs)."""

import math

import numpy as np
import pytest

import aerostab


def linear_yaw(minimal, zeta_coefficient):
    return minimal.with_values(
        {
            "run.wind_speed_m_s": 10.0,
            "run.beta0_deg": 30.0,
            "run.duration_s": 60.0,
            "run.rtol": 1e-12,
            "run.atol": 1e-14,
            "run.output_interval_s": 0.1,
            "aero.yaw_damping.coefficients": [0.0, zeta_coefficient],
        }
    )


def oscillator(psi0, omega, zeta, t):
    """ψ̈ + 2ζω ψ̇ + ω² ψ = 0 from ψ0 at rest."""
    if zeta < 1.0:
        wd = omega * math.sqrt(1.0 - zeta * zeta)
        return psi0 * np.exp(-zeta * omega * t) * (
            np.cos(wd * t) + zeta * omega / wd * np.sin(wd * t)
        )
    s = math.sqrt(zeta * zeta - 1.0)
    r1, r2 = -omega * (zeta - s), -omega * (zeta + s)
    return psi0 * (r1 * np.exp(r2 * t) - r2 * np.exp(r1 * t)) / (r1 - r2)


@pytest.mark.parametrize("damping_per_deg_s", [-0.02, -0.15])
def test_linear_yaw_is_the_damped_oscillator(minimal, damping_per_deg_s):
    # I ψ̈ = q V (a_n β + a_d ψ̇) with C_n = −0.02/deg and C_dψ linear (per
    # deg/s), V = 1500 m³, at the reference speed 10 m/s: ω² = −qV a_n / I,
    # 2ζω = −qV a_d / I, with I and q from inspect(). −0.02 gives ζ = 0.42
    # (underdamped), −0.15 ζ = 3.18 (overdamped). Dormand–Prince at rtol
    # 1e-12 follows the closed form to 1e-8 of ψ0 over 60 s.
    config = linear_yaw(minimal, damping_per_deg_s)
    info = config.inspect()
    inertia = info["derived"]["yaw_inertia_total_kg_m2"]
    qv = info["dynamic_pressure_pa"] * 1500.0
    a_n = -0.02 * 180.0 / math.pi
    a_d = damping_per_deg_s * 180.0 / math.pi
    omega = math.sqrt(-qv * a_n / inertia)
    zeta = -qv * a_d / inertia / (2.0 * omega)
    assert (zeta < 1.0) == (damping_per_deg_s == -0.02)
    r = aerostab.simulate(config)
    psi0 = math.radians(30.0)
    expected = oscillator(psi0, omega, zeta, r.t)
    worst = np.max(np.abs(np.radians(r.beta) - expected)) / psi0
    assert worst < 1e-8, worst
    # Nothing drives the roll: no roll aerodynamics, coupling or product of inertia.
    assert np.max(np.abs(r.roll)) == 0.0


def test_underdamped_yaw_metrics_match_the_closed_form(minimal):
    # The first extremum after the zero crossing is at ω_d t = π, with
    # |ψ| = ψ0 e^{−ζωπ/ω_d} (the classic overshoot).
    config = linear_yaw(minimal, -0.02)
    info = config.inspect()
    inertia = info["derived"]["yaw_inertia_total_kg_m2"]
    qv = info["dynamic_pressure_pa"] * 1500.0
    omega = math.sqrt(qv * 0.02 * 180.0 / math.pi / inertia)
    zeta = qv * 0.02 * 180.0 / math.pi / inertia / (2.0 * omega)
    wd = omega * math.sqrt(1.0 - zeta * zeta)
    m = aerostab.simulate(config).metrics
    tp = math.pi / wd
    assert m["t_psi_p_s"] == pytest.approx(tp, abs=1e-6)
    assert m["psi_o_deg"] == pytest.approx(30.0 * math.exp(-zeta * omega * tp), abs=1e-7)


def test_wind_off_is_the_free_roll_pendulum(paper):
    # With no wind only the restoring moment acts, and the yaw is free, so
    # the product of inertia lowers the roll inertia to I_φ − I_xy²/I_ψ: from
    # φ0 = 2° the roll swings at √(k_φ/(I_φ − I_xy²/I_ψ)), up to the amplitude
    # correction φ0²/16 ≈ 8e-5; undamped, its peak is the start.
    r = aerostab.simulate(paper.with_values({"run.phi0_deg": 2.0}), wind=0.0)
    d = r.derived
    effective = d["roll_inertia_total_kg_m2"] - d["i_xy_kg_m2"] ** 2 / d["yaw_inertia_total_kg_m2"]
    natural = math.sqrt(d["roll_stiffness_n_m_per_rad"] / effective)
    assert r.metrics["omega_a_rad_s"] / natural == pytest.approx(1.0, abs=2e-4)
    assert r.metrics["phi_o_deg"] == pytest.approx(2.0, abs=1e-6)
    # No yaw moment: β never settles, so that metric is absent (None).
    assert r.metrics["t_psi_s_s"] is None


def test_free_roll_conserves_energy(minimal):
    # At zero wind the roll is the conservative pendulum I φ̈ = L_r(φ); with
    # every mass and force in the plane of symmetry (z = 0, as in
    # minimal.toml) L_r = −k sin φ, so ½ I φ̇² + k(1 − cos φ) is constant.
    # Tight Dormand–Prince keeps it to 1e-9 over 20 periods from φ0 = 20°.
    config = minimal.with_values(
        {"run.phi0_deg": 20.0, "run.rtol": 1e-12, "run.atol": 1e-14, "run.duration_s": 200.0}
    )
    r = aerostab.simulate(config, wind=0.0)
    d = r.derived
    k, inertia = d["roll_stiffness_n_m_per_rad"], d["roll_inertia_total_kg_m2"]
    assert 200.0 * d["roll_natural_frequency_rad_s"] / (2 * math.pi) > 20
    phi, rate = np.radians(r.roll), np.radians(r.roll_rate)
    energy = 0.5 * inertia * rate**2 + k * (1.0 - np.cos(phi))
    assert np.max(np.abs(energy / energy[0] - 1.0)) < 1e-9
    # No wind, no yaw moment: the yaw stays where it started.
    assert np.max(np.abs(r.yaw - r.yaw[0])) < 1e-12


def test_the_roll_mode_is_the_pendulum(paper):
    # The stability analysis's roll mode frequency is the pendulum's of
    # Eq. 26–27 within the few per mille the yaw stiffness and damping move it.
    a = aerostab.stability(paper)["analysis"]
    pendulum = paper.inspect()["derived"]["coupled_roll_natural_frequency_rad_s"]
    roll = next(m for m in a["modes"] if m["name"] == "roll")
    assert roll["natural_frequency_rad_s"] / pendulum == pytest.approx(1.0, abs=0.005)
    assert a["verdict"] == "stable"
    # No wind: no yaw stiffness and no roll damping, so neutral.
    assert aerostab.stability(paper.with_values({"run.wind_speed_m_s": 0.0}))["analysis"][
        "verdict"
    ] == "neutral"
