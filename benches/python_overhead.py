#!/usr/bin/env python3
"""The per-call overhead of the Python API, against the same work in Rust.

1. `aerostab.simulate(config)` on the `paper` preset (100 s, 2001 samples)
   and on the preset with `run.duration_s = 1.0` (21 samples), timed with
   timeit over many calls (min and median per call), and the Config
   creation `preset("paper").with_values({"run.duration_s": 1.0})`.
2. The same Rust work, by criterion: `cargo bench -p aerostab-io --bench
   python_equivalent -- --noplot` (crates/aerostab-io/benches/
   python_equivalent.rs: the copies of the parsed Config, model, simulate,
   the 18 columns — what the binding does per call, without the conversion
   to Python). Its
   medians are read from target/criterion/.../new/estimates.json, its
   fastest samples from sample.json.
3. The overhead per call, for each case: Python − Rust, of the fastest
   batch (Python: the best of 200 timeit batches of several calls; Rust:
   criterion's fastest of its 100 samples, each a mean over many
   iterations) and of the medians. On a busy machine the medians carry
   other processes' time; the minima are the steadier comparison.
4. `aerostab.sweep` against the CLI's `aerostab sweep` (target/release/
   aerostab, built if missing) on the same 2,000-case β0 sweep as
   benches/million.py (`run.beta0_deg=linspace(1,60,2000)`, rtol 1e-8, atol
   1e-10), on 1 and 2 threads, both writing their files to a folder: wall
   time per case (best of 3), and whether the two cases.parquet and
   cases.csv are byte-identical.

Run it with the Python that has aerostab installed, from anywhere:

    target/python-venv/bin/python benches/python_overhead.py [--skip-cargo] [--sweep-cases N]

`--skip-cargo` reuses the estimates of the last `cargo bench` run instead
of running it (about 40 s). Speed is measured here, never in tests; run it
on a quiet machine.
"""

from __future__ import annotations

import argparse
import filecmp
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
import timeit

import aerostab

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BENCH = "python_equivalent"
GROUP = "simulate_from_config"


def per_call(fn, batches: int, number: int, warmup: int = 20) -> tuple[float, float]:
    """(min, median) seconds per call of `fn`: `batches` timings of `number`
    calls each, each divided by `number` (as criterion's samples are)."""
    for _ in range(warmup):
        fn()
    times = [t / number for t in timeit.repeat(fn, number=number, repeat=batches)]
    return min(times), statistics.median(times)


def load() -> str:
    one, five, _ = os.getloadavg()
    return f"load average {one:.2f} (1 min), {five:.2f} (5 min) on {os.cpu_count()} cores"


def target_dir() -> str:
    meta = subprocess.run(
        ["cargo", "metadata", "--format-version", "1", "--no-deps"],
        cwd=ROOT, check=True, capture_output=True, text=True,
    )
    return json.loads(meta.stdout)["target_directory"]


def rust_estimates(skip_cargo: bool) -> dict[str, dict[str, float]]:
    """criterion's median and its fastest sample (seconds per iteration) of
    each benchmark of the group."""
    if not skip_cargo:
        print(f"running cargo bench -p aerostab-io --bench {BENCH} (criterion, ~40 s); "
              f"{load()}", flush=True)
        proc = subprocess.run(
            ["cargo", "bench", "-q", "-p", "aerostab-io", "--bench", BENCH, "--", "--noplot"],
            cwd=ROOT, capture_output=True, text=True,
        )
        if proc.returncode != 0:
            sys.exit(f"cargo bench failed ({proc.returncode}):\n{proc.stderr[-3000:]}")
    base = os.path.join(target_dir(), "criterion", GROUP)
    out = {}
    for name in ("paper_100s", "paper_1s", "config_check", "config_load"):
        path = os.path.join(base, name, "new", "estimates.json")
        if not os.path.exists(path):
            sys.exit(f"no {path}: run without --skip-cargo")
        with open(path, encoding="utf-8") as f:
            e = json.load(f)
        with open(os.path.join(base, name, "new", "sample.json"), encoding="utf-8") as f:
            sample = json.load(f)
        out[name] = {
            "median": e["median"]["point_estimate"] * 1e-9,
            "min": min(t / n for t, n in zip(sample["times"], sample["iters"])) * 1e-9,
        }
    return out


def us(seconds: float) -> str:
    return f"{seconds * 1e6:8.1f} µs"


def overhead_table(rust: dict[str, dict[str, float]]) -> None:
    paper = aerostab.preset("paper")
    short = paper.with_values({"run.duration_s": 1.0})
    assert len(aerostab.simulate(paper)) == 2001 and len(aerostab.simulate(short)) == 21
    cases = [
        ("simulate, paper 100 s", lambda: aerostab.simulate(paper), 5, "paper_100s"),
        ("simulate, paper 1 s", lambda: aerostab.simulate(short), 20, "paper_1s"),
        ("Config.with_values", lambda: paper.with_values({"run.duration_s": 1.0}), 20,
         "config_check"),
    ]
    batches = 200
    print()
    print(f"per call (Python: {batches} timeit batches; Rust: criterion's 100 samples; "
          f"{load()})")
    print("                             Python min    Rust min   overhead │ Python median"
          "  Rust median   overhead")
    for label, fn, number, bench in cases:
        lo, med = per_call(fn, batches, number)
        r_lo, r_med = rust[bench]["min"], rust[bench]["median"]
        print(f"  {label:<24}{us(lo)} {us(r_lo)} {us(lo - r_lo)} │ {us(med)} {us(r_med)} "
              f"{us(med - r_med)}   [{batches} x {number} calls]")
    print(f"  (of the Config check, {rust['config_check']['median'] * 1e6:.0f} µs in Rust, "
          f"loading the TOML and --set takes {rust['config_load']['median'] * 1e6:.0f} µs; "
          "a Config pays it once, when it is made, not per simulate)")


def cli_binary() -> str:
    binary = os.environ.get("AEROSTAB_CLI", os.path.join(ROOT, "target", "release", "aerostab"))
    if not os.path.exists(binary):
        print("building target/release/aerostab…", flush=True)
        subprocess.run(["cargo", "build", "--release", "-q", "-p", "aerostab-cli"],
                       cwd=ROOT, check=True)
    return binary


def sweep_comparison(cases: int, repeats: int = 3) -> None:
    binary = cli_binary()
    config = aerostab.preset("paper").with_values({"run.rtol": 1e-8, "run.atol": 1e-10})
    spec = f"linspace(1,60,{cases})"
    print()
    print(f"{cases}-case β0 sweep (run.beta0_deg={spec}, rtol 1e-8, atol 1e-10), "
          f"files written, best of {repeats}:")
    tmp = tempfile.mkdtemp(prefix="aerostab-overhead-")
    try:
        for threads in (1, 2):
            py_best = cli_best = float("inf")
            for rep in range(repeats):
                py_out = os.path.join(tmp, f"py-{threads}-{rep}")
                start = time.perf_counter()
                table = aerostab.sweep(config, {"run.beta0_deg": spec}, threads=threads,
                                       out=py_out)
                py_best = min(py_best, time.perf_counter() - start)
                assert table.num_rows == cases

                cli_out = os.path.join(tmp, f"cli-{threads}-{rep}")
                args = [binary, "sweep", "--out", cli_out, "--threads", str(threads),
                        "--vary", f"run.beta0_deg={spec}",
                        "--set", "run.rtol=1e-8", "--set", "run.atol=1e-10"]
                start = time.perf_counter()
                subprocess.run(args, check=True, stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL)
                cli_best = min(cli_best, time.perf_counter() - start)
            same = {
                name: filecmp.cmp(os.path.join(py_out, name), os.path.join(cli_out, name),
                                  shallow=False)
                for name in ("cases.parquet", "cases.csv", "study.json")
            }
            print(f"  {threads} thread(s): aerostab.sweep {py_best:6.3f} s "
                  f"({py_best / cases * 1e6:6.1f} µs/case), CLI {cli_best:6.3f} s "
                  f"({cli_best / cases * 1e6:6.1f} µs/case); difference "
                  f"{(py_best - cli_best) * 1e3:+7.1f} ms per study, "
                  f"{(py_best - cli_best) / cases * 1e6:+6.1f} µs/case")
            print("     " + ", ".join(f"{n} {'byte-identical' if s else 'DIFFERENT'}"
                                      for n, s in same.items()))
            for rep in range(repeats):
                shutil.rmtree(os.path.join(tmp, f"py-{threads}-{rep}"), ignore_errors=True)
                shutil.rmtree(os.path.join(tmp, f"cli-{threads}-{rep}"), ignore_errors=True)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--skip-cargo", action="store_true",
                        help="reuse the last cargo bench estimates")
    parser.add_argument("--sweep-cases", type=int, default=2000)
    args = parser.parse_args()
    print(f"aerostab {aerostab.__version__} on Python {sys.version.split()[0]}, "
          f"{os.cpu_count()} cores")
    rust = rust_estimates(args.skip_cargo)
    overhead_table(rust)
    sweep_comparison(args.sweep_cases)


if __name__ == "__main__":
    main()
