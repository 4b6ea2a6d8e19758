"""The Python examples (examples/python/*.py) run, write their figures, and
print numbers that agree with the API and with closed forms."""

import json
import math
import os
import pathlib
import re
import statistics
import subprocess
import sys

import pytest

import aerostab

ROOT = pathlib.Path(__file__).resolve().parents[3]
EXAMPLES = ROOT / "examples" / "python"
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def run_example(name: str, out: pathlib.Path) -> str:
    """Runs examples/python/NAME --quick into `out`; returns its stdout."""
    env = dict(os.environ, MPLBACKEND="Agg")
    proc = subprocess.run(
        [sys.executable, str(EXAMPLES / name), str(out), "--quick"],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, f"{name} failed ({proc.returncode}):\n{proc.stdout}\n{proc.stderr}"
    return proc.stdout


def assert_png(path: pathlib.Path) -> None:
    assert path.is_file(), f"{path} was not written"
    with open(path, "rb") as f:
        assert f.read(8) == PNG_MAGIC, f"{path} is not a PNG"
    assert path.stat().st_size > 1000, f"{path} is nearly empty"


def test_payload_study(tmp_path):
    out = tmp_path / "payload"
    stdout = run_example("payload_study.py", out)
    for figure in ("metrics.png", "responses.png"):
        assert_png(out / figure)

    # The table: R_GLx, tether x, Table 8, then t_ψd t_ψp ψ_o t_ψs φ_o t_φp ω_a φ_a.
    lines = stdout.splitlines()
    header = next(i for i, l in enumerate(lines) if l.split()[:2] == ["R_GLx", "m"])
    rows = {}
    for line in lines[header + 1:]:
        cells = line.split()
        if not cells or not re.fullmatch(r"-?\d+\.\d", cells[0]):
            break
        rows[float(cells[0])] = cells
    assert set(rows) == {-1.0, -4.0, -7.0}, stdout

    # The printed φ_o (and ψ_o) of a station is what `simulate` gives for
    # that station's configuration, to the printed digits: the sweep's row
    # and a single run are the same computation (trim included).
    config = aerostab.Config.from_toml(out / "config.toml")
    for x in (-4.0, -7.0):
        m = aerostab.simulate(config.with_values({"payload.position_m[0]": x})).metrics
        assert rows[x][7] == f"{m['phi_o_deg']:.4f}", (x, rows[x], m)
        assert rows[x][5] == f"{m['psi_o_deg']:.4f}", (x, rows[x], m)

    # The paper's trends (Section 3.4), which the preset reproduces: the
    # trim moves the tether aft with the payload, the yaw overshoot grows
    # with |R_GLx| and passes the 2.25° band only at the far station, and
    # the stage-I roll amplitude φ_a falls.
    tether = [float(rows[x][1]) for x in (-1.0, -4.0, -7.0)]
    psi_o = [float(rows[x][5]) for x in (-1.0, -4.0, -7.0)]
    phi_a = [float(rows[x][10]) for x in (-1.0, -4.0, -7.0)]
    assert tether == sorted(tether) and tether[0] < tether[-1]
    assert psi_o == sorted(psi_o) and psi_o[0] < 2.25 < psi_o[-1]
    assert phi_a == sorted(phi_a, reverse=True)


def test_montecarlo(tmp_path):
    out = tmp_path / "mc"
    stdout = run_example("montecarlo.py", out)
    for figure in ("histogram.png", "exceedance.png"):
        assert_png(out / figure)

    m = re.search(
        r"P\(max\|φ\| > ([\d.]+)°\) = ([\d.]+) \((\d+) of (\d+)\); (\d+)% Wilson "
        r"\[([\d.]+), ([\d.]+)\]",
        stdout,
    )
    assert m, stdout
    limit, p, k, n, level, lo, hi = (float(g) for g in m.groups())
    assert limit == 2.0 and n == 40
    # An estimate lies in its interval, the interval in [0, 1], and the
    # estimate is the count's fraction.
    assert 0.0 <= lo <= p <= hi <= 1.0
    assert f"{k / n:.4f}" == f"{p:.4f}"
    # The Wilson score interval in closed form, to the printed digits.
    z = statistics.NormalDist().inv_cdf(0.5 + level / 200)
    centre = (k / n + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(k / n * (1 - k / n) / n + z * z / (4 * n * n))
    assert (f"{centre - half:.4f}", f"{centre + half:.4f}") == (f"{lo:.4f}", f"{hi:.4f}")

    # RMS φ lies in its interval and below the mean max |φ| (a run's RMS
    # never exceeds its largest |φ|), and near the linearised model's
    # stationary RMS (Lyapunov), within the 25 % a 40-run study allows.
    rms = re.search(r"RMS φ = ([\d.]+) \[([\d.]+), ([\d.]+)\] deg", stdout)
    peak = re.search(r"mean max\|φ\| = ([\d.]+) \[", stdout)
    linear = re.search(r"linearised RMS φ .* = ([\d.]+) deg", stdout)
    assert rms and peak and linear, stdout
    r, r_lo, r_hi = (float(g) for g in rms.groups())
    assert 0.0 < r_lo <= r <= r_hi < float(peak.group(1))
    assert abs(r / float(linear.group(1)) - 1.0) < 0.25

    # The saved summary is the one printed.
    with open(out / "summary.json", encoding="utf-8") as f:
        summary = json.load(f)
    [ex] = summary["points"][0]["exceedance"]
    assert ex["exceeded"] == k and ex["runs"] == n
    assert f"{ex['wilson'][0]:.4f}" == f"{lo:.4f}"


@pytest.mark.parametrize("name", ["payload_study.py", "montecarlo.py"])
def test_examples_say_how_to_run_them(name):
    # A docstring that names the script and the --quick flag.
    text = (EXAMPLES / name).read_text(encoding="utf-8")
    assert text.startswith("#!/usr/bin/env python3\n\"\"\"")
    assert f"examples/python/{name}" in text and "--quick" in text
    assert 'if __name__ == "__main__":' in text
