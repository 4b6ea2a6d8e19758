#!/usr/bin/env python3
"""A Monte Carlo study in turbulence through the Python API: how often does
the aerostat roll past a limit?

The `paper` preset in a 12 m/s mean wind with Dryden turbulence of
intensity 0.15 (σ_u = σ_v = 1.8 m/s, the standard's scale length at the
preset's 6 km), the nose into the mean wind (β0 = 0), 300 s runs with the
first 30 s left out. One parameter is uncertain: the roll damping slope
`aero.roll_damping.coefficients[1]`, uniform within ±50 % of the preset's
−5e-3 (the one parameter `aerostab sensitivity` finds matters for the roll,
README "In turbulence"). Each run meets its own turbulence realisation and
damping draw (`aerostab.montecarlo`, 400 runs, seed 1).

It prints the probability that max |φ| passes the 2° roll limit with its
95 % Wilson interval, the mean max |φ| and RMS φ with their bootstrap
intervals, and the linearised model's RMS φ (`aerostab.stability(...,
turbulence=True)`, Lyapunov, at the nominal damping) beside the Monte
Carlo's. It writes into OUT (default out/python/montecarlo):

- histogram.png: the histogram of max |φ| over the runs, the limit dashed;
- exceedance.png: P(max |φ| > x) against x, the empirical curve with its
  pointwise 95 % Wilson band, and the engine's estimate at the limit;
- cases.parquet, summary.json: the runs and the summary (the engine's
  files, from `out=`).

Run it from the repository root with the package installed:

    python examples/python/montecarlo.py [OUT] [--quick]

`--quick` runs 40 runs of 100 s (10 s left out, 200 bootstrap resamples),
a few seconds; the tests use it. Its numbers are not the study's.
"""

from __future__ import annotations

import json
import math
import pathlib
import shutil
import statistics
import sys

import numpy as np

import aerostab

ROLL_LIMIT_DEG = 2.0
LEVEL = 0.95
DIST = {"aero.roll_damping.coefficients[1]": "uniform(-0.0075,-0.0025)"}


def study(quick: bool) -> tuple[aerostab.Config, dict]:
    """The configuration in turbulence and the Monte Carlo options."""
    config = aerostab.preset("paper").with_values({
        "wind.turbulence.intensity": 0.15,
        "wind.turbulence.seed": 1,
        "run.wind_speed_m_s": 12.0,
        "run.beta0_deg": 0.0,
        "run.duration_s": 100.0 if quick else 300.0,
    })
    options = {
        "runs": 40 if quick else 400,
        "after": 10.0 if quick else 30.0,
        "bootstrap": 200 if quick else 1000,
    }
    return config, options


def wilson(k: np.ndarray, n: int, level: float) -> tuple[np.ndarray, np.ndarray]:
    """The Wilson score interval of k successes in n trials."""
    z = statistics.NormalDist().inv_cdf(0.5 + level / 2)
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return np.clip(centre - half, 0.0, 1.0), np.clip(centre + half, 0.0, 1.0)


def interval(estimate: dict) -> str:
    lo, hi = estimate["interval"]
    return f"{estimate['value']:.4f} [{lo:.4f}, {hi:.4f}]"


def histogram_figure(path, max_roll: np.ndarray, limit: float, title: str) -> None:
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    bins = max(8, min(40, int(round(math.sqrt(len(max_roll))))))
    ax.hist(max_roll, bins=bins, color="C0", alpha=0.8, edgecolor="white")
    ax.axvline(limit, color="C3", ls="--", label=f"roll limit {limit:g}°")
    ax.set_xlabel("max |φ| after the transient, deg")
    ax.set_ylabel("runs")
    ax.set_title(title, fontsize=10)
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def exceedance_figure(path, max_roll: np.ndarray, limit: float, at_limit: dict,
                      title: str) -> None:
    import matplotlib.pyplot as plt

    n = len(max_roll)
    x = np.sort(max_roll)
    # P(max|φ| > x) as a step function: right after the i-th smallest value,
    # n - i - 1 of the n runs lie above.
    grid = np.concatenate(([0.0], x))
    above = np.array([np.count_nonzero(max_roll > g) for g in grid], dtype=float)
    lo, hi = wilson(above, n, LEVEL)
    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    ax.fill_between(grid, lo, hi, step="post", color="C0", alpha=0.2,
                    label=f"{LEVEL:.0%} Wilson band")
    ax.step(grid, above / n, where="post", color="C0", label=f"empirical, {n} runs")
    ax.axvline(limit, color="C3", ls="--", lw=1)
    p = at_limit["probability"]
    w_lo, w_hi = at_limit["wilson"]
    ax.errorbar([limit], [p], yerr=[[p - w_lo], [w_hi - p]], fmt="o", color="C3",
                capsize=4, label=f"P(max|φ| > {limit:g}°) = {p:.3f}")
    ax.set_xlabel("x, deg")
    ax.set_ylabel("P(max |φ| > x)")
    ax.set_ylim(-0.02, 1.02)
    ax.set_xlim(0.0, x[-1] * 1.05)
    ax.set_title(title, fontsize=10)
    ax.legend(loc="upper right")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv: list[str]) -> int:
    quick = "--quick" in argv
    args = [a for a in argv if a != "--quick"]
    out = pathlib.Path(args[0] if args else "out/python/montecarlo")
    out.mkdir(parents=True, exist_ok=True)

    import matplotlib

    matplotlib.use("Agg")  # files only

    config, options = study(quick)
    # The engine refuses to write over an earlier study: start afresh.
    study_dir = out / "study"
    shutil.rmtree(study_dir, ignore_errors=True)
    mc = aerostab.montecarlo(
        config,
        runs=options["runs"],
        dist=DIST,
        seed=1,
        after=options["after"],
        roll_limit=ROLL_LIMIT_DEG,
        bootstrap=options["bootstrap"],
        level=LEVEL,
        threads=2,
        out=study_dir,
    )
    shutil.copy(mc.study.parquet, out / "cases.parquet")
    with open(out / "summary.json", "w", encoding="utf-8") as f:
        json.dump(mc.summary, f, indent=2)
    shutil.rmtree(study_dir, ignore_errors=True)

    speed = config.get("run.wind_speed_m_s")
    duration = config.get("run.duration_s")
    print(f"Monte Carlo: {config.name}, {speed:g} m/s, turbulence intensity 0.15, "
          f"{mc.study.cases} runs of {duration:g} s from {options['after']:g} s, "
          f"{', '.join(f'{k} ~ {v}' for k, v in DIST.items())}")
    print(f"  {mc.study.ran} ran, {mc.study.failed} failed")
    [ex] = [e for e in mc.exceedance() if e["output"] == "max_abs_roll_deg"]
    w_lo, w_hi = ex["wilson"]
    print(f"  P(max|φ| > {ex['limit']:g}°) = {ex['probability']:.4f} "
          f"({ex['exceeded']} of {ex['runs']}); {LEVEL:.0%} Wilson [{w_lo:.4f}, {w_hi:.4f}]")
    max_roll_summary = mc.output("max_abs_roll_deg")
    rms_roll_summary = mc.output("rms_roll_deg")
    print(f"  mean max|φ| = {interval(max_roll_summary['mean'])} deg, "
          f"p95 {interval(max_roll_summary['p95'])} deg")
    print(f"  RMS φ = {interval(rms_roll_summary['mean'])} deg (mean over runs)")
    linear = aerostab.stability(config, turbulence=True)["turbulence"]
    print(f"  linearised RMS φ (Lyapunov, nominal damping) = {linear['roll_rms_deg']:.4f} deg")

    cases = mc.cases.to_pandas()
    ok = cases[cases["status"] == "ok"]
    max_roll = ok["max_abs_roll_deg"].to_numpy(dtype=float)
    # The engine's count and the table's agree: the same runs, the same limit.
    assert int(np.count_nonzero(max_roll > ex["limit"])) == ex["exceeded"], "counts differ"
    title = (f"paper preset, {speed:g} m/s, intensity 0.15, {len(max_roll)} runs of "
             f"{duration:g} s (from {options['after']:g} s)")
    histogram_figure(out / "histogram.png", max_roll, ROLL_LIMIT_DEG, title)
    exceedance_figure(out / "exceedance.png", max_roll, ROLL_LIMIT_DEG, ex, title)
    print(f"wrote {out / 'histogram.png'}, {out / 'exceedance.png'}, "
          f"{out / 'cases.parquet'} and {out / 'summary.json'}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
