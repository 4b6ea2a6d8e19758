#!/usr/bin/env python3
"""A 10^6-case study on a Dask cluster against the same study in process.

The β0 sweep of benches/million.py (the `paper` preset, `run.beta0_deg =
linspace(1, 60, CASES)`, `run.rtol = 1e-8`, `run.atol = 1e-10`, each case a
100 s run with every metric), run twice:

1. `aerostab.dask.sweep(client, config, vary, batch_size=..., path=...)` on
   a `distributed.LocalCluster` on this machine: 2 worker processes of 1
   thread each on 127.0.0.1, no dashboard (the scheduler runs in this, the
   client's, process). Each batch is written as path/parts/part-NNNNN.parquet
   by its worker; the client then writes the study's files from the parts.
2. `aerostab.sweep(config, vary, threads=2, out=...)` in a fresh Python
   process of its own.
3. The CLI, `aerostab sweep --threads 2` with the same flags, as the peer.

The CLI and the in-process study run first, each under GNU time(1), so that
their peak memory is their own (a child forked from this process would
inherit its peak).

For each it prints the wall time (the call, not the cluster's start-up, which
is printed apart), cases per second and µs per case; the peak resident
memory (ru_maxrss) of each Dask worker, sampled with `client.run` at the
end, of the client process, and of the in-process study's process; and
whether the two studies' cases.parquet (and cases.csv, study.json) are
byte-identical. The study folders are deleted at the end. Compare with the
README's million-case figures (`aerostab sweep` on 2 threads: 127 s,
7,867 cases/s, 37.9 MiB).

Usage, with the Python that has aerostab and dask[distributed]:

    target/python-venv/bin/python benches/dask_million.py [CASES] [BATCH_SIZE]

CASES defaults to 1,000,000; BATCH_SIZE to about eight batches per worker
in multiples of 256, at most 65,536 (the library's default). Needs a few GB
of free disk under the temporary folder for 10^6 cases.
"""

from __future__ import annotations

import filecmp
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time

FILES = ("cases.parquet", "cases.csv", "study.json")
WORKERS = 2


def peak_rss_mib() -> float:
    """This process's peak resident memory, MiB (ru_maxrss is KiB on Linux)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def study(cases: int):
    import aerostab

    config = aerostab.preset("paper").with_values({"run.rtol": 1e-8, "run.atol": 1e-10})
    return config, {"run.beta0_deg": f"linspace(1,60,{cases})"}


def default_batch_size(cases: int, workers: int) -> int:
    # As aerostab.dask's default: ~8 batches per worker, whole 256-case chunks.
    per = -(-cases // (8 * workers))
    return max(256, min(65_536, -(-per // 256) * 256))


def timed(args: list[str]) -> tuple[float, float, str]:
    """Runs `args` under GNU time: (seconds, the process's own peak MiB, its
    stdout). A child forked from this process would inherit its peak in
    ru_maxrss; time(1) is a small process of its own."""
    start = time.perf_counter()
    proc = subprocess.run(["/usr/bin/time", "-f", "%M", *args], capture_output=True, text=True)
    seconds = time.perf_counter() - start
    if proc.returncode != 0:
        sys.exit(f"{args[0]} failed ({proc.returncode}): {proc.stderr[-2000:]}")
    kib = int(proc.stderr.strip().splitlines()[-1])
    return seconds, kib / 1024, proc.stdout


def in_process(cases: int, out: str) -> None:
    """The in-process study (run as `dask_million.py --in-process CASES OUT`):
    prints its rows, failures and wall time."""
    import aerostab

    config, vary = study(cases)
    start = time.perf_counter()
    table = aerostab.sweep(config, vary, threads=2, out=out)
    elapsed = time.perf_counter() - start
    failed = sum(s != "ok" for s in table.column("status").to_pylist())
    print(table.num_rows, failed, elapsed)


def cli(cases: int, out: str) -> tuple[float, float]:
    """The same study by the CLI (target/release/aerostab, built when
    missing): (seconds, peak MiB)."""
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    binary = os.path.join(root, "target", "release", "aerostab")
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "aerostab-cli"], cwd=root,
                   check=True)
    seconds, mib, _ = timed([binary, "sweep", "--out", out, "--threads", "2",
                             "--vary", f"run.beta0_deg=linspace(1,60,{cases})",
                             "--set", "run.rtol=1e-8", "--set", "run.atol=1e-10"])
    return seconds, mib


def report(label: str, cases: int, seconds: float) -> None:
    print(f"  {label}: {seconds:8.1f} s, {cases / seconds:8.0f} cases/s, "
          f"{seconds / cases * 1e6:6.1f} µs per case", flush=True)


def main() -> None:
    if sys.argv[1:2] == ["--in-process"]:
        in_process(int(sys.argv[2]), sys.argv[3])
        return
    cases = int(sys.argv[1]) if len(sys.argv) > 1 else 1_000_000
    batch_size = int(sys.argv[2]) if len(sys.argv) > 2 else default_batch_size(cases, WORKERS)

    import aerostab
    import aerostab.dask
    from distributed import Client, LocalCluster

    config, vary = study(cases)
    n_batches = -(-cases // batch_size)
    print(f"{cases}-case β0 sweep of the paper preset (rtol 1e-8, atol 1e-10) on "
          f"{os.cpu_count()} cores; aerostab {aerostab.__version__}", flush=True)
    root = tempfile.mkdtemp(prefix="aerostab-dask-million-")
    dask_dir, local_dir = os.path.join(root, "dask"), os.path.join(root, "local")
    try:
        # The two single-process runs first, each its own process under time(1).
        cli_dir = os.path.join(root, "cli")
        cli_seconds, cli_rss = cli(cases, cli_dir)
        report("CLI aerostab sweep --threads 2   ", cases, cli_seconds)
        print(f"    its process: peak memory {cli_rss:.1f} MiB", flush=True)

        _, local_rss, out = timed([sys.executable, os.path.abspath(__file__), "--in-process",
                                   str(cases), local_dir])
        local_rows, local_failed, local_seconds = out.split()
        local_seconds = float(local_seconds)
        report("aerostab.sweep, threads=2        ", cases, local_seconds)
        print(f"    {local_rows} rows, {local_failed} failed; its process: peak memory "
              f"{local_rss:.1f} MiB", flush=True)

        start = time.perf_counter()
        with LocalCluster(
            n_workers=WORKERS,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address="127.0.0.1:0",
        ) as cluster, Client(cluster) as client:
            print(f"  LocalCluster of {WORKERS} one-thread workers up in "
                  f"{time.perf_counter() - start:.1f} s; {n_batches} batches of "
                  f"{batch_size} cases", flush=True)
            worker_rss_before = client.run(peak_rss_mib)
            start = time.perf_counter()
            table = aerostab.dask.sweep(client, config, vary, batch_size=batch_size,
                                        path=dask_dir)
            dask_seconds = time.perf_counter() - start
            worker_rss = client.run(peak_rss_mib)
        client_rss = peak_rss_mib()
        rows, failed = table.num_rows, sum(s != "ok" for s in table.column("status").to_pylist())
        del table
        report(f"Dask, {WORKERS} workers x 1 thread  ", cases, dask_seconds)
        print(f"    {rows} rows, {failed} failed", flush=True)
        for i, (address, mib) in enumerate(sorted(worker_rss.items())):
            print(f"    worker {i} ({address}): peak memory {mib:.1f} MiB "
                  f"({worker_rss_before[address]:.1f} MiB before the study)")
        print(f"    client (and scheduler) process: peak memory {client_rss:.1f} MiB")

        print(f"  Dask / in-process wall time: {dask_seconds / local_seconds:.2f}x; "
              f"in-process / CLI: {local_seconds / cli_seconds:.2f}x")

        for name in FILES:
            size = os.path.getsize(os.path.join(local_dir, name)) / 2**20
            for other, label in [(dask_dir, "Dask"), (cli_dir, "the CLI")]:
                same = filecmp.cmp(os.path.join(other, name), os.path.join(local_dir, name),
                                   shallow=False)
                print(f"  {name} ({size:.1f} MiB): "
                      f"{'byte-identical' if same else 'DIFFERENT'} from {label} and in process")
    finally:
        shutil.rmtree(root, ignore_errors=True)


if __name__ == "__main__":
    main()
