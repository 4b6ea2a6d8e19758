#!/usr/bin/env python3
"""One case of the β0 sweep against its peers, measured in one run.

- aerostab: `aerostab sweep --vary "run.beta0_deg=linspace(1,60,N)" --threads 1
  --set run.rtol=1e-8 --set run.atol=1e-10` on the `paper` preset, the whole
  command (start-up, planning, every metric, CSV and Parquet written), and
  the right-hand-side evaluations per case from `aerostab simulate --json`
  at 20 of the sweep's β0;
- the C reference (benches/reference/dp5_ref.c, built here with gcc -O2): a
  plain Dormand–Prince on a four-state model with Table 6's cubics, no
  dense output, no metrics, no I/O;
- scipy's solve_ivp (RK45) on that model at the same tolerances
  (benches/reference/scipy_model.py), in a virtual environment this script
  creates under target/bench-venv.

Prints the time per case and per evaluation of each and the ratios the
speed targets are stated in. Then two studies whose design changes: a
payload-mass x β0 grid (each payload's hull, trim, mass properties and
model built once for its β0 values) and the same number of cases zipped
(payload and β0 together, so all of that is built anew in every case), both
on one thread at the same tolerances.
Usage: python3 benches/peers.py [N] [SCIPY_CASES]
"""
import json
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REFERENCE = os.path.join(ROOT, "benches", "reference")
VENV = os.path.join(ROOT, "target", "bench-venv")
SETTINGS = ["--set", "run.rtol=1e-8", "--set", "run.atol=1e-10"]


BINARY = os.path.join(ROOT, "target", "release", "aerostab")


def sweep_us_per_case(cases, varies, extra=()):
    """The best of three runs of a one-thread sweep, in us per case."""
    out = tempfile.mkdtemp(prefix="aerostab-peers-")
    args = [BINARY, "sweep", "--out", out, "--threads", "1", *SETTINGS, *extra]
    for vary in varies:
        args += ["--vary", vary]
    try:
        best = float("inf")
        for _ in range(3):
            shutil.rmtree(out, ignore_errors=True)
            start = time.perf_counter()
            subprocess.run(args, check=True, stdout=subprocess.DEVNULL)
            best = min(best, time.perf_counter() - start)
    finally:
        shutil.rmtree(out, ignore_errors=True)
    return best / cases * 1e6


def aerostab(n):
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "aerostab-cli"], cwd=ROOT, check=True)
    binary = BINARY
    per_case = sweep_us_per_case(n, [f"run.beta0_deg=linspace(1,60,{n})"])
    evaluations = []
    for i in range(20):
        beta0 = 1 + 59 * i / 19
        report = subprocess.run([binary, "simulate", "--json", "--beta0-deg", str(beta0), *SETTINGS],
                                check=True, capture_output=True, text=True).stdout
        evaluations.append(json.loads(report)["integration"]["rhs_evaluations"])
    return per_case, sum(evaluations) / len(evaluations)


def c_reference(n):
    binary = os.path.join(ROOT, "target", "dp5_ref")
    subprocess.run(["gcc", "-O2", "-o", binary, os.path.join(REFERENCE, "dp5_ref.c"), "-lm"], check=True)
    best = None
    for _ in range(3):
        words = subprocess.run([binary, str(n)], check=True, capture_output=True, text=True).stdout.split()
        # "<us> us per case (checksum <x>) <evals> rhs evaluations per case"
        us, evals = float(words[0]), float(words[6])
        best = (us, evals) if best is None or us < best[0] else best
    return best


def scipy_peer(cases):
    python = os.path.join(VENV, "bin", "python")
    if not os.path.exists(python):
        subprocess.run([sys.executable, "-m", "venv", VENV], check=True)
        subprocess.run([python, "-m", "pip", "install", "-q", "scipy", "numpy"], check=True)
    script = (
        "import sys, time; sys.path.insert(0, sys.argv[1]); import scipy_model as m\n"
        "n = int(sys.argv[2]); evals = 0; start = time.perf_counter()\n"
        "for i in range(n): evals += m.case(1 + 59 * i / (n - 1))[1]\n"
        "print((time.perf_counter() - start) / n * 1e6, evals / n)\n"
    )
    words = subprocess.run([python, "-c", script, REFERENCE, str(cases)],
                           check=True, capture_output=True, text=True).stdout.split()
    return float(words[0]), float(words[1])


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 3000
    scipy_cases = int(sys.argv[2]) if len(sys.argv) > 2 else 60
    cpu = next((line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo")
                if line.startswith("model name")), platform.processor())
    print(f"β0 sweep, rtol 1e-8, atol 1e-10, 100 s per case; {os.cpu_count()} cores, {cpu}")
    ours, our_evals = aerostab(n)
    c_us, c_evals = c_reference(n)
    py_us, py_evals = scipy_peer(scipy_cases)
    rows = [("aerostab sweep (whole command)", ours, our_evals),
            ("C reference (gcc -O2)", c_us, c_evals),
            ("scipy solve_ivp RK45", py_us, py_evals)]
    print(f"{'':34}{'us/case':>10}{'evals/case':>12}{'ns/eval':>10}")
    for name, us, evals in rows:
        print(f"{name:34}{us:10.1f}{evals:12.0f}{us / evals * 1e3:10.1f}")
    print(f"scipy / aerostab per case:         {py_us / ours:8.1f}x  (target >= 250)")
    print(f"aerostab / C per case:             {ours / c_us:8.2f}x")
    print(f"aerostab / C per evaluation:       {(ours / our_evals) / (c_us / c_evals):8.2f}x  (target <= 1.3)")
    side = 55
    payload = f"payload.mass_kg=linspace(450,650,{side})"
    grid = sweep_us_per_case(side * side, [payload, f"run.beta0_deg=linspace(10,50,{side})"])
    print(f"payload x β0 grid, {side} x {side}:       {grid:8.1f} us per case (target <= 150)")
    cases = side * side
    zipped = sweep_us_per_case(cases, [f"payload.mass_kg=linspace(450,650,{cases})",
                                       f"run.beta0_deg=linspace(10,50,{cases})"], ["--zip"])
    print(f"payload and β0 zipped, {cases} cases: {zipped:8.1f} us per case (a new aerostab in each)")


if __name__ == "__main__":
    main()
