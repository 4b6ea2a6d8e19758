#!/usr/bin/env python3
"""A 10^6-case study on 1 and on 2 threads.

The issue's β0 sweep (`run.beta0_deg` from 1 to 60 deg, rtol 1e-8, atol
1e-10, the `paper` preset, each case a 100 s run with every metric) with
CASES cases, run with `--threads 2` and then `--threads 1`. Prints the wall
time, cases per second and peak resident memory of each, the speed-up, and
whether the two studies' files (cases.csv, cases.parquet, study.json) are
byte-identical. Usage: python3 benches/million.py [CASES]
"""
import filecmp
import os
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FILES = ("cases.csv", "cases.parquet", "study.json")


def run(binary, cases, threads, out):
    args = [
        binary, "sweep", "--out", out, "--threads", str(threads),
        "--vary", f"run.beta0_deg=linspace(1,60,{cases})",
        "--set", "run.rtol=1e-8", "--set", "run.atol=1e-10",
    ]
    start = time.perf_counter()
    proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(proc.pid, 0)
    elapsed = time.perf_counter() - start
    if status != 0:
        sys.exit(f"the sweep on {threads} thread(s) failed with status {status}")
    rate = cases / elapsed
    # ru_maxrss is in kilobytes on Linux.
    print(f"  {threads} thread(s): {elapsed:7.1f} s, {rate:8.0f} cases/s, "
          f"{1e6 / rate:6.1f} us per case, peak memory {usage.ru_maxrss / 1024:.1f} MiB",
          flush=True)
    return rate


def main():
    cases = int(sys.argv[1]) if len(sys.argv) > 1 else 1_000_000
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "aerostab-cli"], cwd=ROOT, check=True)
    binary = os.path.join(ROOT, "target", "release", "aerostab")
    print(f"{cases}-case β0 sweep of the paper preset on {os.cpu_count()} cores", flush=True)
    two, one = tempfile.mkdtemp(prefix="aerostab-2t-"), tempfile.mkdtemp(prefix="aerostab-1t-")
    try:
        rate2 = run(binary, cases, 2, two)
        rate1 = run(binary, cases, 1, one)
        print(f"  speed-up on 2 threads: {rate2 / rate1:.2f}x")
        for name in FILES:
            same = filecmp.cmp(os.path.join(one, name), os.path.join(two, name), shallow=False)
            print(f"  {name}: {'byte-identical' if same else 'DIFFERENT'} on 1 and 2 threads")
    finally:
        shutil.rmtree(two, ignore_errors=True)
        shutil.rmtree(one, ignore_errors=True)


if __name__ == "__main__":
    main()
