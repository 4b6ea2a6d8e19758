"""fit, validate and identify through Python: the checks of the Rust tests
(crates/aerostab-cli/tests/fit.rs, crates/aerostab-io/tests/flight.rs)
on data whose answer is known independently."""

import math
import pathlib
import warnings

import numpy as np
import pytest

import aerostab
from aerostab._data import fit, identify, validate

from conftest import run_beside_a_ticking_thread

ROOT = pathlib.Path(__file__).resolve().parents[3]
CN_CFD = ROOT / "examples" / "cn_cfd.csv"
SHIPPED_RECORD = ROOT / "examples" / "synthetic_flight.csv"
OPENFOAM = ROOT / "crates" / "aerostab-io" / "tests" / "fixtures" / "openfoam"

# Table 6's C_n(β), β in degrees: the polynomial examples/cn_cfd.csv is made from.
TABLE6_CN = [1.417e-16, -0.0214, 1.0466e-6, 1.0099e-7]
RECORD_HEADER = "time_s,wind_speed_m_s,wind_direction_deg,yaw_deg,roll_deg\n"
J = "inertia.j_psi_scale"
J_TRUE = 40.0  # the paper preset's calibrated value


def write_csv(path, header, *columns):
    """Columns of floats as CSV, each at full precision (repr round-trips)."""
    with open(path, "w") as f:
        f.write(header)
        for row in zip(*columns):
            f.write(",".join(repr(float(v)) for v in row) + "\n")
    return path


# ------------------------------------------------------------------- fit


def test_fit_of_an_exact_cubic_recovers_its_coefficients_to_round_off(tmp_path):
    # y is the cubic itself at 41 points: the least-squares solution is the
    # cubic, and what is left is round-off. Each term's error, at the edge
    # of the range |x| = 50 where it weighs most, is below 1e-12 of |y| ~ 1
    # (the library solves by SVD with x scaled to [−1, 1], a well-conditioned
    # problem: a few ulps).
    a = [0.0125, -0.0214, 1.0466e-6, 1.0099e-7]
    x = np.arange(-50.0, 50.0 + 1e-9, 2.5)
    y = np.polynomial.polynomial.polyval(x, a)
    path = write_csv(tmp_path / "cubic.csv", "beta_deg,cn\n", x, y)
    r = fit(path, x="beta_deg", y="cn")
    assert r["order"] == 3 and r["statistics"]["n"] == 41
    for k, (got, want) in enumerate(zip(r["coefficients"], a)):
        assert abs(got - want) * 50.0**k < 1e-12, (k, got, want)
    s = r["statistics"]
    assert s["rmse"] < 1e-14 and s["max_abs_error"] < 1e-14
    assert s["r_squared"] == pytest.approx(1.0, abs=1e-14)
    assert r["fit_range"] == [-50.0, 50.0]
    np.testing.assert_array_equal(r["data"]["x"], x)
    assert r["data"]["weights"] is None


def test_weights_and_moment_conversion_keep_an_exact_fit_exact(tmp_path):
    # Weights change nothing when every residual is zero; moments M = C q V
    # divided back by q V are C to an ulp, so the same cubic comes back.
    a = [0.0, -0.0214, 0.0, 1.0099e-7]
    q, volume = 61.0, 3184.605
    x = np.arange(-20.0, 20.0 + 1e-9, 1.0)
    c = np.polynomial.polynomial.polyval(x, a)
    w = 1.0 + np.abs(x) / 10.0
    weighted = fit(
        write_csv(tmp_path / "w.csv", "beta_deg,cn,w\n", x, c, w),
        x="beta_deg",
        y="cn",
        weights="w",
    )
    assert weighted["weighted"]
    np.testing.assert_array_equal(weighted["data"]["weights"], w)
    moments = fit(
        write_csv(tmp_path / "m.csv", "beta_deg,n_m\n", x, c * q * volume),
        x="beta_deg",
        y="n_m",
        moment=True,
        dynamic_pressure_pa=q,
        volume_m3=volume,
        odd=True,
    )
    np.testing.assert_allclose(moments["data"]["y"], c, rtol=1e-15, atol=1e-17)
    # Odd terms only: a0 and a2 are not fitted, exactly 0.
    assert moments["coefficients"][0] == 0.0 and moments["coefficients"][2] == 0.0
    for r in (weighted, moments):
        for k, (got, want) in enumerate(zip(r["coefficients"], a)):
            assert abs(got - want) * 20.0**k < 1e-12, (k, got, want)


def test_the_noisy_example_is_table6_within_its_standard_errors_and_loads():
    # examples/cn_cfd.csv is Table 6 plus uniform noise of amplitude 0.004:
    # each fitted term lies within 3 standard errors of Table 6 (a 99.7 %
    # event each, fixed by the deterministic noise), and the RMSE estimates
    # the noise σ = 0.004/√3 (41 points, 4 terms: within 15 %).
    r = fit(CN_CFD, x="beta_deg", y="cn")
    for k in range(4):
        a, se = r["coefficients"][k], r["standard_errors"][k]
        assert abs(a - TABLE6_CN[k]) < 3.0 * se, (k, a, se)
    assert r["statistics"]["rmse"] / (0.004 / math.sqrt(3.0)) == pytest.approx(1.0, abs=0.15)
    # The snippet replaces the preset's [aero.yaw_moment] table and loads.
    text = aerostab.preset().text
    start = text.index("[aero.yaw_moment]")
    end = start + 1 + text[start + 1 :].index("\n[")
    config = aerostab.Config.from_text(text[:start] + text[end:] + "\n" + r["toml"])
    assert config.get("aero.yaw_moment.coefficients[1]") == r["coefficients"][1]


def test_order_auto_picks_the_cubic():
    # Odd orders 1, 3, 5, 7 are tried; the cubic term (a3 β³ = 0.0126 at
    # 50°) stands 3 × above the noise, so order 1 is far outside one
    # standard error of the best, and orders above 3 fit only noise.
    r = fit(CN_CFD, x="beta_deg", y="cn", order="auto", odd=True)
    cv = r["cross_validation"]
    assert [row["order"] for row in cv["rows"]] == [1, 3, 5, 7]
    assert r["order"] == cv["chosen_order"] == 3


def test_openfoam_moments_become_coefficients():
    # Four synthetic cases at −10 … 20°; over that span Table 6's C_n is
    # nearly linear, with slope a1 + a3·(mean β² of the line fit) ≈ −0.02138.
    r = fit(
        openfoam=OPENFOAM / "parenthesised",
        pattern="beta_{x}",
        column="moment:total_z",
        last=4,
        moment=True,
        dynamic_pressure_pa=61.0,
        volume_m3=3184.605,
        order=1,
    )
    assert len(r["cases"]) == 4
    assert r["coefficients"][1] == pytest.approx(-0.0214, abs=1e-4)
    assert r["fit_range"] == [-10.0, 20.0]


def test_fit_refusals_are_the_cli_messages(tmp_path):
    with pytest.raises(aerostab.ConfigError, match="no column `beta`; the columns are beta_deg"):
        fit(CN_CFD, x="beta", y="cn")
    with pytest.raises(aerostab.ConfigError, match="--moment needs --dynamic-pressure-pa Q"):
        fit(CN_CFD, x="beta_deg", y="cn", moment=True)
    with pytest.raises(aerostab.ConfigError, match="--order 0: expected a whole number"):
        fit(CN_CFD, x="beta_deg", y="cn", order=0)
    with pytest.raises(aerostab.ConfigError, match="--key aero.yaw: expected one of"):
        fit(CN_CFD, x="beta_deg", y="cn", key="aero.yaw")
    # A constant y has no R² (SS_tot = 0).
    flat = tmp_path / "flat.csv"
    flat.write_text("beta_deg,cn\n-10,0\n0,0\n10,0\n20,0\n")
    with pytest.raises(aerostab.ConfigError, match="every y is 0: R² is undefined"):
        fit(flat, x="beta_deg", y="cn", order=1)
    with pytest.raises(aerostab.ConfigError, match="truncated.*moment.dat:11:"):
        fit(
            openfoam=OPENFOAM / "truncated",
            pattern="beta_{x}",
            column="moment:total_z",
            last=2,
        )


# ------------------------------------------------------- flight records


@pytest.fixture(scope="module")
def model():
    """The paper preset started 30° off the wind; rtol 1e-8 keeps the
    integration error (~1e-6°) far below every noise level used here."""
    return aerostab.preset().with_values({"run.beta0_deg": 30.0, "run.rtol": 1e-8})


@pytest.fixture(scope="module")
def flight(model):
    """A noise-free record of the model, made by `simulate` (not by the code
    under test) in a gusty, veering measured wind: 60 s at 2 Hz."""
    t = np.arange(0.0, 60.0 + 1e-9, 0.5)
    speed = 10.0 + 1.5 * np.sin(2 * np.pi * t / 7.0) + 0.8 * np.sin(2 * np.pi * t / 2.3)
    heading = 10.0 * np.sin(2 * np.pi * t / 40.0)
    config = model.with_values({"run.duration_s": 60.0, "run.output_interval_s": 0.5})
    r = aerostab.simulate(config, wind={"t_s": t, "speed_m_s": speed, "heading_deg": heading})
    np.testing.assert_allclose(r.t, t, atol=1e-12)
    return {"t": t, "speed": speed, "heading": heading, "yaw": r.yaw, "roll": r.roll}


@pytest.fixture(scope="module")
def records(tmp_path_factory, flight):
    """The flight as records: exact, and with Gaussian noise σ = 0.05° on
    yaw and roll (fixed seed)."""
    d = tmp_path_factory.mktemp("records")
    f = flight
    wind = (f["t"], f["speed"], f["heading"])
    exact = write_csv(d / "exact.csv", RECORD_HEADER, *wind, f["yaw"], f["roll"])
    rng = np.random.default_rng(5)
    n = len(f["t"])
    noisy = write_csv(
        d / "noisy.csv",
        RECORD_HEADER,
        *wind,
        f["yaw"] + rng.normal(0.0, 0.05, n),
        f["roll"] + rng.normal(0.0, 0.05, n),
    )
    return {"dir": d, "exact": exact, "noisy": noisy, "sigma_deg": 0.05}


def test_validate_reproduces_a_record_of_the_model(model, flight, records):
    # The same model, the same wind samples (linearly interpolated by both),
    # the same start: only the CSV round trip (exact at repr precision) and
    # deg↔rad conversions (1e-14°) could differ, and the integration at
    # rtol 1e-8 (~1e-6°); the attitude swings over 36° of yaw meanwhile.
    v = validate(model, records["exact"])
    for channel in ("yaw", "roll"):
        assert v[channel]["samples"] == 121
        assert v[channel]["rmse_deg"] <= 1e-6, v[channel]
    assert v["yaw"]["measured_range_deg"] > 30.0
    s = v["series"]
    np.testing.assert_array_equal(s["time_s"], flight["t"])
    np.testing.assert_allclose(s["simulated_yaw_deg"], flight["yaw"], atol=1e-6)
    np.testing.assert_allclose(s["simulated_roll_deg"], s["measured_roll_deg"], atol=1e-6)
    np.testing.assert_allclose(
        s["yaw_deviation_deg"], s["simulated_yaw_deg"] - s["measured_yaw_deg"], rtol=0, atol=0
    )
    assert v["record_summary"]["rows"] == 121


def test_validate_measures_the_sensor_noise(paper):
    # examples/synthetic_flight.csv is the model with Gaussian noise σ = 0.3°
    # on yaw and roll (its header says so): with the model exact, the
    # deviation is the noise. RMSE estimates σ with a relative spread of
    # 1/√(2n) ≈ 3.7 % for n = 361, inside 10 %; RMSE/MAE of Gaussian noise
    # is √(π/2) ≈ 1.2533.
    v = validate(paper, SHIPPED_RECORD)
    for channel in ("yaw", "roll"):
        c = v[channel]
        assert c["samples"] == 361
        assert c["rmse_deg"] / 0.3 == pytest.approx(1.0, abs=0.10), c
        assert c["rmse_over_mae"] == pytest.approx(math.sqrt(math.pi / 2), abs=0.12), c
    summary = v["record_summary"]
    assert summary["wind_direction"] == "from"
    assert summary["wind_direction_declared_by"] == "file"


def test_the_map_reads_other_columns_units_and_conventions(model, flight, records):
    # The same flight with time in ms, yaw in rad and the heading the wind
    # blows toward (+180°): mapped back, it is the same record, so the model
    # reproduces it as well as the plain one (to the integration tolerance,
    # since d + 180 − 180 may differ from d by an ulp).
    f = flight
    path = write_csv(
        records["dir"] / "renamed.csv",
        "ms,v,toward_deg,psi_rad,phi\n",
        f["t"] * 1000.0,
        f["speed"],
        f["heading"] + 180.0,
        np.radians(f["yaw"]),
        f["roll"],
    )
    mapping = {
        "time": "ms:ms",
        "wind_speed": "v",
        "wind_direction": "toward_deg:deg:toward",
        "yaw": "psi_rad:rad",
        "roll": "phi",
    }
    v = validate(model, path, map=mapping)
    for channel in ("yaw", "roll"):
        assert v[channel]["rmse_deg"] <= 1e-6, v[channel]
    assert v["record_summary"]["wind_direction_converted"]
    assert v["record_summary"]["wind_direction_declared_by"] == "map"
    # The same map as the CLI's strings.
    items = [f"{k}={c}" for k, c in mapping.items()]
    assert validate(model, path, map=items)["yaw"] == v["yaw"]


def test_identify_recovers_the_yaw_inertia_scale(model, records):
    # The record was made at j_psi_scale = 40; start 30 % low. With σ =
    # 0.05° the estimate is limited by the noise: an unbiased estimate lies
    # within 2 standard errors (its 95 % interval) with 95 % probability,
    # and the seed is fixed, so this is one such draw. The residual σ
    # estimates the noise: 242 residuals, relative spread 1/√(2·242) ≈ 4.5 %,
    # inside 15 %.
    start = model.with_values({J: 28.0})
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a well-posed problem warns of nothing
        r = identify(start, records["noisy"], free=[J], bounds={J: (1, 100)})
    e = r["estimates"][0]
    assert e["key"] == J and e["start"] == 28.0
    assert abs(e["estimate"] - J_TRUE) < 2.0 * e["standard_error"], e
    lo, hi = e["interval_95"]
    assert lo < J_TRUE < hi
    assert e["standard_error"] < 0.01 * J_TRUE  # identified to better than 1 %
    assert [x["key"] for x in r["estimates"][1:]] == [
        "initial_yaw_offset_deg",
        "initial_roll_offset_deg",
    ]
    assert r["converged"] and r["warnings"] == []
    assert r["residual_sigma_deg"] / records["sigma_deg"] == pytest.approx(1.0, abs=0.15)
    # 28 is far off: the fit takes the yaw RMSE from ~1° down to the noise.
    assert r["before"]["yaw"]["rmse_deg"] > 10 * r["after"]["yaw"]["rmse_deg"]
    assert r["after"]["yaw"]["rmse_deg"] < 1.5 * records["sigma_deg"]
    assert len(r["series"]["simulated_yaw_deg"]) == 121
    # The updated configuration (the CLI's identified.toml) carries the
    # estimate, and keeps the preset's comments.
    updated = r["config"]
    assert isinstance(updated, aerostab.Config)
    assert updated.get(J) == pytest.approx(e["estimate"], rel=1e-15)
    assert "# [calibrated] a departure from the computed J_psi" in updated.text


def test_identify_at_higher_noise_is_within_two_standard_errors_without_the_gil(paper):
    # examples/synthetic_flight.csv: the paper preset (j_psi_scale 40, roll
    # damping slope −5e-3) with σ = 0.3° of noise over 180 s. Started 25 %
    # low, both estimates lie within 2 standard errors of the truth (each a
    # 95 % event; the record is fixed, so this is one such draw).
    # Meanwhile a Python thread counts: with the GIL held through the ~0.5 s
    # of model runs it could not run until the call returned.
    r, ticks, elapsed = run_beside_a_ticking_thread(
        lambda: identify(
            paper.with_values({J: 30.0}),
            SHIPPED_RECORD,
            free=[J, "aero.roll_damping.coefficients[1]"],
        )
    )
    for e, truth in zip(r["estimates"], [J_TRUE, -5.0e-3]):
        assert abs(e["estimate"] - truth) < 2.0 * e["standard_error"], e
    assert r["residual_sigma_deg"] / 0.3 == pytest.approx(1.0, abs=0.15)
    # The thread ran throughout: at least a tenth of the ticks it could.
    assert ticks > 0.1 * elapsed / 0.001, (ticks, elapsed)


def test_yaw_inertia_scale_and_added_inertia_cannot_be_told_apart(model, records):
    # The yaw equation sees only j_psi_scale·J_ψ + K55 ρ V^(5/3) (Eq. 20–21),
    # and neither enters anything else: their sensitivities are proportional,
    # so their correlation is −1, and identify says so (as a warning too).
    with pytest.warns(UserWarning, match="not separately identifiable"):
        r = identify(model, records["noisy"], free=f"{J},added_mass.k55")
    assert len(r["not_identifiable"]) == 1
    assert r["correlation"][0][1] < -0.95


def test_bad_input_raises_config_error_naming_the_key(model, records):
    with pytest.raises(aerostab.ConfigError, match="--free inertia.j_psi_scal: .*unknown") as e:
        identify(model, records["exact"], free=["inertia.j_psi_scal"])
    assert isinstance(e.value, ValueError)
    with pytest.raises(aerostab.ConfigError, match="--free inertia.j_psi_scale: given twice"):
        identify(model, records["exact"], free=[J, J])
    with pytest.raises(aerostab.ConfigError, match="MIN 50 is not below MAX 10"):
        identify(model, records["exact"], free=[J], bounds={J: (50, 10)})
    with pytest.raises(aerostab.ConfigError, match=r"start 40 lies outside its bounds \[50, 60\]"):
        identify(model, records["exact"], free=[J], bounds={J: "50:60"})
    with pytest.raises(aerostab.ConfigError, match="--bounds payload.mass_kg: not a --free key"):
        identify(model, records["exact"], free=[J], bounds={"payload.mass_kg": (1, 2)})
    # The run's duration is set by the record: the attitude cannot depend on it.
    with pytest.raises(aerostab.ConfigError, match="--free run.duration_s: the record's attitude"):
        identify(model, records["exact"], free=["run.duration_s"])
    with pytest.raises(aerostab.ConfigError, match="--map yaw=heading: no such column"):
        validate(model, records["exact"], map={"yaw": "heading"})
    with pytest.raises(aerostab.ConfigError, match="cannot read"):
        validate(model, records["dir"] / "missing.csv")
