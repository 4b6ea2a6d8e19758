#!/usr/bin/env python3
"""The paper's payload study (Wei et al. 2026, Section 3.4, Table 8 and
Figures 9–10) through the Python API.

The `paper` preset (β0 = 45°, 10 m/s, 100 s) with the payload moved along
the hull, R_GLx = payload.position_m[0] = −1 … −7 m, the stations of the
CLI's `aerostab reproduce` (aerostab::paper_studies::PAYLOAD_STATIONS_M).
The preset trims the tether station for each payload station (Eq. 30), so
every case is a new aerostat. The script

- runs the seven stations with `aerostab.sweep` and prints their tether
  station after trim (beside Table 8's) and the step-response metrics the
  paper plots against R_GLx: t_ψd, t_ψp, ψ_o, t_ψs (yaw) and φ_o, t_φp,
  ω_a, φ_a (roll);
- runs a finer sweep between the stations (61 positions) for the curves;
- runs three stations with `aerostab.simulate` for their time histories.

It writes into OUT (default out/python/payload):

- metrics.png: each metric against R_GLx (the curve: the fine sweep; the
  dots: the paper's stations; ψ_o with the 2.25° settling band, Figure 10);
- responses.png: the relative yaw β and the roll φ against time at three
  stations (Figure 9);
- stations.csv: the printed table at full precision; config.toml: the
  configuration the study ran (the preset with the script's overrides).

Run it from the repository root with the package installed:

    python examples/python/payload_study.py [OUT] [--quick]

`--quick` runs three stations for 60 s and no fine sweep (a few seconds;
the tests use it); its numbers are not the paper's study.
"""

from __future__ import annotations

import math
import pathlib
import sys

import numpy as np

import aerostab

# The paper's payload stations R_GLx (m), as `aerostab reproduce` runs them.
STATIONS_M = [-1.0, -2.0, -3.0, -4.0, -5.0, -6.0, -7.0]
# Table 8's tether station (m) at each of them (aerostab::paper_studies::TABLE_8).
TABLE8_TETHER_X_M = {-1.0: 2.51, -2.0: 3.53, -3.0: 4.58, -4.0: 5.70,
                     -5.0: 6.82, -6.0: 8.01, -7.0: 9.39}
KEY = "payload.position_m[0]"

# (column, symbol, unit, meaning) in the order of the paper's Figure 10.
METRICS = [
    ("t_psi_d_s", "t_ψd", "s", "yaw decay time"),
    ("t_psi_p_s", "t_ψp", "s", "yaw peak time"),
    ("psi_o_deg", "ψ_o", "deg", "yaw overshoot"),
    ("t_psi_s_s", "t_ψs", "s", "yaw settling time"),
    ("phi_o_deg", "φ_o", "deg", "roll peak"),
    ("t_phi_p_s", "t_φp", "s", "roll peak time"),
    ("omega_a_rad_s", "ω_a", "rad/s", "stage-I roll frequency"),
    ("phi_a_deg", "φ_a", "deg", "stage-I roll amplitude"),
]


def fmt(v, digits: int = 4) -> str:
    """A metric as printed: `digits` decimals, "—" where it is absent."""
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "—"
    return f"{v:.{digits}f}"


def study(quick: bool):
    """The configuration, the stations, the fine positions (None: none) and
    the stations whose time histories are drawn."""
    config = aerostab.preset("paper")
    if quick:
        config = config.with_values({"run.duration_s": 60.0})
        return config, [-1.0, -4.0, -7.0], None, [-1.0, -4.0, -7.0]
    return config, STATIONS_M, np.linspace(-7.0, -1.0, 61), [-1.0, -4.0, -7.0]


def column(table, name: str) -> np.ndarray:
    """A column of a study table as floats, NaN where the metric is absent."""
    return np.array([np.nan if v is None else v for v in table.column(name).to_pylist()],
                    dtype=float)


def print_table(rows: dict[str, np.ndarray], config) -> None:
    band = 0.05 * config.get("run.beta0_deg")
    wind = config.get("run.wind_speed_m_s")
    print(f"payload study: {config.name}, β0 = {config.get('run.beta0_deg'):g}°, "
          f"{wind:g} m/s, {config.get('run.duration_s'):g} s"
          + (f" (overrides {', '.join(config.overrides)})" if config.overrides else ""))
    head = ["R_GLx m", "tether x m", "Table 8"] + [f"{s} {u}" for _, s, u, _ in METRICS]
    print("  " + "".join(f"{h:>11}" for h in head))
    for i, x in enumerate(rows[KEY]):
        cells = [fmt(x, 1), fmt(rows["tether_x_m"][i], 3),
                 fmt(TABLE8_TETHER_X_M.get(float(x)), 2)]
        cells += [fmt(rows[name][i]) for name, *_ in METRICS]
        print("  " + "".join(f"{c:>11}" for c in cells))
    print(f"  (— : absent; the yaw settling band is ±{band:.2f}°, 5 % of β0; tether x is "
          "the trimmed station, Table 8 the paper's)")


def metrics_figure(path, stations: dict, fine: dict | None, band: float) -> None:
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 4, figsize=(13, 6), sharex=True)
    for ax, (name, symbol, unit, meaning) in zip(axes.flat, METRICS):
        if fine is not None:
            ax.plot(fine[KEY], fine[name], color="C0", lw=1.2)
        ax.plot(stations[KEY], stations[name], "o", color="C3", ms=5,
                label="paper's stations")
        if name == "psi_o_deg":
            ax.axhline(band, color="grey", ls="--", lw=1, label=f"band {band:.2f}°")
            ax.legend(loc="best", fontsize=8)
        ax.set_title(f"{meaning}, {symbol}", fontsize=10)
        ax.set_ylabel(unit)
        ax.grid(alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("payload station R_GLx, m")
    # The paper draws the stations from −1 m (nearest the nose side) to −7 m.
    axes[0, 0].invert_xaxis()
    fig.suptitle("Payload study: step-response metrics against the payload station "
                 "(paper Figure 10)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def responses_figure(path, runs: dict, band: float) -> None:
    import matplotlib.pyplot as plt

    fig, (ax_b, ax_r) = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True)
    for i, (x, r) in enumerate(runs.items()):
        ax_b.plot(r.t, r.beta, color=f"C{i}", label=f"R_GLx = {x:g} m")
        ax_r.plot(r.t, r.roll, color=f"C{i}", label=f"R_GLx = {x:g} m")
        m = r.metrics
        if m["phi_o_deg"] is not None:
            # The roll peak φ_o at its time t_φp (it is |φ|: mark the sample's sign).
            k = int(np.argmin(np.abs(r.t - m["t_phi_p_s"])))
            ax_r.plot(m["t_phi_p_s"], math.copysign(m["phi_o_deg"], r.roll[k]),
                      "o", mfc="none", color=f"C{i}", ms=9)
    for sign in (1, -1):
        ax_b.axhline(sign * band, color="grey", ls="--", lw=0.8)
    ax_b.set_ylabel("relative yaw β, deg")
    ax_b.legend(loc="upper right")
    ax_b.grid(alpha=0.3)
    ax_r.set_ylabel("roll φ, deg")
    ax_r.set_xlabel("t, s")
    ax_r.grid(alpha=0.3)
    ax_r.legend(loc="upper right")
    ax_b.set_title("Payload study: responses at three stations (paper Figure 9); "
                   "○ the roll peak φ_o")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv: list[str]) -> int:
    quick = "--quick" in argv
    args = [a for a in argv if a != "--quick"]
    out = pathlib.Path(args[0] if args else "out/python/payload")
    out.mkdir(parents=True, exist_ok=True)

    import matplotlib

    matplotlib.use("Agg")  # files only

    config, stations, fine_positions, drawn = study(quick)
    band = 0.05 * config.get("run.beta0_deg")
    (out / "config.toml").write_text(config.to_toml(), encoding="utf-8")

    # One sweep over the paper's stations: one row per station.
    table = aerostab.sweep(config, {KEY: stations}, threads=2)
    failed = [r for r in table.to_pylist() if r["status"] != "ok"]
    if failed:
        for r in failed:
            print(f"R_GLx = {r[KEY]}: {r['error']}", file=sys.stderr)
        return 1
    names = [KEY, "tether_x_m"] + [name for name, *_ in METRICS]
    rows = {name: column(table, name) for name in names}
    print_table(rows, config)
    import pyarrow.csv as pacsv

    pacsv.write_csv(table.select(names), out / "stations.csv")

    fine = None
    if fine_positions is not None:
        fine_table = aerostab.sweep(config, {KEY: fine_positions}, threads=2)
        fine = {name: column(fine_table, name) for name in names}
        ok = sum(s == "ok" for s in fine_table.column("status").to_pylist())
        print(f"fine sweep: {ok} of {fine_table.num_rows} positions from "
              f"{fine_positions[0]:g} to {fine_positions[-1]:g} m ran")

    # Time histories of a few stations, one simulate each.
    runs = {x: aerostab.simulate(config.with_values({KEY: x})) for x in drawn}

    metrics_figure(out / "metrics.png", rows, fine, band)
    responses_figure(out / "responses.png", runs, band)
    print(f"wrote {out / 'metrics.png'}, {out / 'responses.png'}, "
          f"{out / 'stations.csv'} and {out / 'config.toml'}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
