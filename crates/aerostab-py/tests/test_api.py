"""The package's surface: configurations, results, errors, studies, and
that it does what the CLI does."""

import json
import math
import pickle
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pyarrow.parquet as pq
import pytest

import aerostab

from conftest import ROOT, run_beside_a_ticking_thread


def test_errors_are_value_and_runtime_errors():
    assert issubclass(aerostab.ConfigError, ValueError)
    assert issubclass(aerostab.ConfigError, aerostab.AerostabError)
    assert issubclass(aerostab.RunError, RuntimeError)


def test_an_unknown_preset_lists_the_presets():
    with pytest.raises(aerostab.ConfigError, match="paper, paper-table6, paper-geometry"):
        aerostab.preset("nope")
    assert aerostab.presets() == ["paper", "paper-table6", "paper-geometry"]


def test_a_bad_file_is_located_at_line_and_column(tmp_path):
    # The same message as the CLI's: file, line, column, key, what is allowed.
    text = (ROOT / "examples" / "minimal.toml").read_text()
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace("mass_kg = 300.0", "mass_kg = -300.0", 1))
    with pytest.raises(aerostab.ConfigError) as e:
        aerostab.Config.from_toml(bad)
    msg = str(e.value)
    line = next(i for i, l in enumerate(text.splitlines(), 1) if "mass_kg = 300.0" in l)
    assert f"{bad}:{line}:" in msg and "payload.mass_kg" in msg and "0 or greater" in msg
    with pytest.raises(aerostab.ConfigError, match="cannot read"):
        aerostab.Config.from_toml(tmp_path / "missing.toml")


def test_with_values_is_the_typed_setter(paper):
    c = paper.with_values({"payload.mass_kg": 450, "run.beta0_deg": 30.5})
    assert c.get("payload.mass_kg") == 450.0
    assert c.get("run.beta0_deg") == 30.5
    assert c.overrides == ["payload.mass_kg=450", "run.beta0_deg=30.5"]
    # The original is unchanged: a Config is a value.
    assert paper.get("run.beta0_deg") == 45.0
    with pytest.raises(aerostab.ConfigError, match="unknown key; allowed here: `mass_kg` or `position_m`"):
        paper.with_values({"payload.mas_kg": 1})
    with pytest.raises(aerostab.ConfigError, match="payload.mass_kg"):
        paper.with_values({"payload.mass_kg": "heavy"})
    with pytest.raises(TypeError):
        paper.with_values({"payload.mass_kg": object()})


def test_to_toml_round_trips(paper):
    c = paper.with_values({"payload.position_m": [-3.0, -9.6, 0.0], "run.duration_s": 40})
    again = aerostab.Config.from_toml(c.to_toml())
    a, b = aerostab.simulate(c), aerostab.simulate(again)
    assert np.array_equal(a.roll, b.roll)
    assert again.get("payload.position_m[0]") == -3.0
    assert pickle.loads(pickle.dumps(c)) == c


def test_inspect_is_the_clis(paper, cli):
    out = subprocess.run([cli, "inspect", "--json"], check=True, capture_output=True, text=True)
    assert paper.inspect() == json.loads(out.stdout)


def test_simulate_gives_the_clis_numbers(paper, cli, tmp_path):
    r = aerostab.simulate(paper)
    out = subprocess.run(
        [cli, "simulate", "--json", "--out", str(tmp_path)], check=True, capture_output=True, text=True
    )
    assert r.metrics == json.loads(out.stdout)["metrics"]
    csv = np.genfromtxt(tmp_path / "timeseries.csv", delimiter=",", names=True)
    assert list(r.columns) == list(csv.dtype.names)
    for name in r.columns:
        # The CSV holds the shortest round-trip text of each float.
        assert np.array_equal(r[name], csv[name]), name
    assert len(r) == 2001 and r.t[-1] == 100.0


def test_a_measured_wind_record_is_a_series(paper):
    # A record that is a 10 m/s step from the north is the steady wind.
    record = {"t_s": [0.0, 100.0], "speed_m_s": [10.0, 10.0], "heading_deg": [0.0, 0.0]}
    a = aerostab.simulate(paper, wind=record)
    b = aerostab.simulate(paper, wind=10.0)
    assert np.allclose(a.roll, b.roll, atol=1e-9)
    with pytest.raises(aerostab.ConfigError, match="increase strictly"):
        aerostab.simulate(paper, wind={"t_s": [0.0, 0.0], "speed_m_s": [1, 1], "heading_deg": [0, 0]})
    with pytest.raises(aerostab.ConfigError, match="run.wind_speed_m_s"):
        aerostab.simulate(paper, wind=-1.0)


def test_results_convert(paper, tmp_path):
    r = aerostab.simulate(paper.with_values({"run.duration_s": 10}))
    frame = r.to_pandas()
    assert frame.index.name == "t_s" and frame["roll_deg"].to_numpy().tolist() == r.roll.tolist()
    table = r.to_arrow()
    assert table.column("beta_deg").to_numpy().tolist() == r.beta.tolist()
    fig = r.plot(tmp_path / "r.png")
    assert (tmp_path / "r.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert len(fig.axes) == 2


def test_sweep_writes_the_clis_files(paper, cli, tmp_path):
    vary = {"run.beta0_deg": "5,25,45", "payload.mass_kg": "500,600"}
    table = aerostab.sweep(paper, vary, out=tmp_path / "py", threads=2)
    # Values given as numbers make the same rows (study.json keeps the spec text).
    listed = {"run.beta0_deg": [5, 25, 45], "payload.mass_kg": np.array([500.0, 600.0])}
    aerostab.sweep(paper, listed, out=tmp_path / "listed", threads=1)
    for f in ["cases.csv", "cases.parquet"]:
        assert (tmp_path / "py" / f).read_bytes() == (tmp_path / "listed" / f).read_bytes()
    subprocess.run(
        [cli, "sweep", "--out", str(tmp_path / "cli"), "--vary", "run.beta0_deg=5,25,45",
         "--vary", "payload.mass_kg=500,600"],
        check=True, capture_output=True,
    )
    for f in ["cases.csv", "cases.parquet", "study.json"]:
        assert (tmp_path / "py" / f).read_bytes() == (tmp_path / "cli" / f).read_bytes(), f
    assert table.num_rows == 6
    assert table.column("run.beta0_deg").to_pylist() == [5.0, 5.0, 25.0, 25.0, 45.0, 45.0]
    # Each row is the case run alone.
    one = aerostab.simulate(paper.with_values({"run.beta0_deg": 25.0, "payload.mass_kg": 600.0}))
    assert table.column("phi_o_deg")[3].as_py() == one.metrics["phi_o_deg"]


def test_a_failing_case_is_a_row(paper):
    table = aerostab.sweep(paper, {"payload.mass_kg": [500.0, -1.0]})
    assert table.column("status").to_pylist() == ["ok", "failed"]
    assert "payload.mass_kg" in table.column("error")[1].as_py()
    with pytest.raises(aerostab.ConfigError, match="expected a list"):
        aerostab.sweep(paper, {"run.beta0_deg": "1::"})


def test_montecarlo_exceedance_is_the_gaussian_tail(paper):
    # At zero wind a run released from φ0 at rest never rolls past |φ0|, so
    # with φ0 ~ N(0, 2°), P(max|φ| > 3°) = 2(1 − Φ(1.5)) = 0.13361. 800
    # Latin-hypercube runs: both 95 % intervals contain it.
    config = paper.with_values({"run.wind_speed_m_s": 0.0, "run.duration_s": 20.0})
    mc = aerostab.montecarlo(
        config, runs=800, dist={"run.phi0_deg": "normal(0,2)"}, sampling="lhs", roll_limit=3.0,
        bootstrap=200,
    )
    exact = math.erfc(1.5 / math.sqrt(2.0))
    (e,) = mc.exceedance()
    assert e["runs"] == 800
    for interval in ("wilson", "clopper_pearson"):
        lo, hi = e[interval]
        assert lo <= exact <= hi, (interval, lo, hi)
    cases = mc.cases
    phi0 = np.asarray(cases.column("run.phi0_deg"))
    peak = np.asarray(cases.column("max_abs_roll_deg"))
    assert np.allclose(peak, np.abs(phi0), atol=1e-9)
    assert mc.output("max_abs_roll_deg")["mean"]["value"] == pytest.approx(peak.mean())


def test_bad_study_options_are_config_errors(paper):
    with pytest.raises(aerostab.ConfigError, match="--runs 0"):
        aerostab.montecarlo(paper, runs=0, dist={"run.phi0_deg": "normal(0,2)"})
    with pytest.raises(aerostab.ConfigError, match="--runs -3"):
        aerostab.montecarlo(paper, runs=-3, dist={"run.phi0_deg": "normal(0,2)"})
    with pytest.raises(aerostab.ConfigError, match="--level 2"):
        aerostab.montecarlo(paper, runs=4, dist={"run.phi0_deg": "normal(0,2)"}, level=2.0)
    with pytest.raises(aerostab.ConfigError, match="run.phi0_deg"):
        aerostab.montecarlo(paper, runs=4, dist={"run.phi0_deg": "normal(0,-2)"})


def test_stability_in_turbulence(paper):
    config = paper.with_values({"wind.turbulence.intensity": 0.1})
    t = aerostab.stability(config, turbulence=True)["turbulence"]
    # Parseval: the one-sided PSD integrates to the variance the Lyapunov
    # equation gives (the frequency grid covers the response to 0.5 %).
    f, psd = t["frequency_hz"], t["roll_psd_deg2_per_hz"]
    area = np.sum(0.5 * (psd[1:] + psd[:-1]) * np.diff(f))
    assert math.sqrt(area) == pytest.approx(t["roll_rms_deg"], rel=0.01)
    # Linear: doubling the intensity doubles every RMS.
    t2 = aerostab.stability(paper.with_values({"wind.turbulence.intensity": 0.2}), turbulence=True)
    assert t2["turbulence"]["beta_rms_deg"] == pytest.approx(2 * t["beta_rms_deg"], rel=1e-9)
    with pytest.raises(aerostab.ConfigError, match=r"\[wind.turbulence\]"):
        aerostab.stability(paper, turbulence=True)


def test_the_gil_is_released(paper):
    # A Python thread ticks while a study runs: at least a tenth of the
    # ticks it could, where with the GIL held it would get none.
    _, ticks, elapsed = run_beside_a_ticking_thread(
        lambda: aerostab.sweep(paper, {"run.beta0_deg": "linspace(1,60,400)"}, threads=1)
    )
    assert ticks > 0.1 * elapsed / 0.001, (ticks, elapsed)


def test_ctrl_c_stops_a_study_and_resume_finishes_it(tmp_path):
    # A study of 20,000 cases (minutes) interrupted by SIGINT raises
    # KeyboardInterrupt, leaving a partial study that resume=True finishes
    # with the bytes of an uninterrupted run.
    out = tmp_path / "study"
    script = textwrap.dedent(
        f"""
        import sys, time, aerostab
        print("ready", flush=True)
        try:
            aerostab.sweep(aerostab.preset(), {{"run.beta0_deg": "linspace(1,60,20000)"}},
                           out={str(out)!r}, threads=1)
        except KeyboardInterrupt:
            print("interrupted", time.monotonic(), flush=True)
            sys.exit(3)
        """
    )
    proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "ready"
    time.sleep(1.5)
    sent = time.monotonic()
    proc.send_signal(signal.SIGINT)
    line = proc.stdout.readline().split()
    assert proc.wait(timeout=60) == 3
    assert line[0] == "interrupted"
    # Reported, not asserted (no wall times in tests): the interrupt latency.
    print(f"interrupt latency {float(line[1]) - sent:.3f} s")
    assert (out / "cases.csv.partial").exists() and not (out / "cases.csv").exists()
    done_before = sum(1 for _ in open(out / "cases.csv.partial")) - 1
    assert 0 < done_before < 20000
    # Resumed, the study keeps the rows it had and runs only the rest: the
    # finished CSV begins with the partial one's bytes, and every case is
    # there once, in order.
    partial = (out / "cases.csv.partial").read_bytes()
    vary = {"run.beta0_deg": "linspace(1,60,20000)"}
    result = aerostab.sweep(aerostab.preset(), vary, out=out, resume=True, table=False)
    assert (result.skipped_resumed, result.ran) == (done_before, 20000 - done_before)
    assert (out / "cases.csv").read_bytes().startswith(partial)
    cases = pq.read_table(out / "cases.parquet").column("case").to_pylist()
    assert cases == list(range(20000))


def test_ctrl_c_interrupts_one_long_run():
    # One integration of 5 × 10⁴ s in turbulence sampled every 0.5 s (1.6 s
    # here, near the integrator's 2^20-step limit) cannot stop part-way; the
    # call returns KeyboardInterrupt at once and leaves it to finish alone.
    script = textwrap.dedent(
        """
        import sys, time, aerostab
        config = aerostab.preset().with_values(
            {"run.duration_s": 5e4, "run.output_interval_s": 100.0,
             "wind.turbulence.intensity": 0.1, "wind.turbulence.step_s": 0.5})
        print("ready", flush=True)
        start = time.monotonic()
        try:
            aerostab.simulate(config)
        except KeyboardInterrupt:
            print("interrupted", time.monotonic() - start, flush=True)
            sys.exit(3)
        print("finished", time.monotonic() - start, flush=True)
        """
    )
    proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "ready"
    time.sleep(0.3)
    proc.send_signal(signal.SIGINT)
    line = proc.stdout.readline().split()
    assert proc.wait(timeout=60) == 3, line
    assert line[0] == "interrupted"


def test_resume_gives_the_bytes_of_one_run(paper, tmp_path):
    vary = {"run.beta0_deg": "linspace(1,60,600)"}
    whole = tmp_path / "whole"
    aerostab.sweep(paper, vary, out=whole)
    # A partial study: the first 256-case chunk, as an interrupted run leaves it.
    part = tmp_path / "part"
    lines = (whole / "cases.csv").read_text().splitlines(keepends=True)
    part.mkdir()
    (part / "cases.csv.partial").write_text("".join(lines[:257]))
    (part / "study.json").write_bytes((whole / "study.json").read_bytes())
    table = aerostab.sweep(paper, vary, out=part, resume=True)
    for f in ["cases.csv", "cases.parquet"]:
        assert (part / f).read_bytes() == (whole / f).read_bytes(), f
    assert table.num_rows == 600
    with pytest.raises(aerostab.RunError, match="already holds a finished study"):
        aerostab.sweep(paper, vary, out=part)


def test_a_study_can_stay_on_disk(paper, tmp_path):
    # table=False returns the counts and paths, not the rows.
    vary = {"payload.mass_kg": [500.0, -1.0, 600.0]}
    result = aerostab.sweep(paper, vary, out=tmp_path / "s", table=False)
    assert (result.cases, result.ran, result.failed) == (3, 3, 1)
    assert pq.read_table(result.parquet).num_rows == 3
    with pytest.raises(ValueError, match="give out="):
        aerostab.sweep(paper, vary, table=False)
    # Without out, the paths of the removed temporary folder are not given.
    mc = aerostab.montecarlo(paper.with_values({"run.duration_s": 5.0}), runs=3,
                             dist={"run.phi0_deg": "normal(0,1)"}, bootstrap=10)
    assert mc.study.csv is None and mc.study.parquet is None


def test_a_path_with_brackets_is_a_file(tmp_path):
    folder = tmp_path / "case[1]=a"
    folder.mkdir()
    path = folder / "minimal.toml"
    path.write_text((ROOT / "examples" / "minimal.toml").read_text())
    assert aerostab.Config.from_toml(str(path)).name == str(path)


def test_every_metric_is_described(paper):
    # The library's one table names exactly the keys a run reports.
    info = aerostab.metric_info()
    assert [m["name"] for m in info] == list(aerostab.simulate(paper).metrics)
    assert all(m["unit"] in ("s", "deg", "rad/s") and m["description"] for m in info)


def test_no_time_outside_the_fit_range_is_plus_zero(paper):
    # The preset's run stays inside every fit range: 0 s outside, written
    # `0` (a sum of no excursions is −0 in IEEE arithmetic, written `-0`).
    table = aerostab.sweep(paper, {"run.beta0_deg": [10.0]})
    (value,) = table.column("out_of_range_s").to_pylist()
    assert value == 0.0 and math.copysign(1.0, value) == 1.0
