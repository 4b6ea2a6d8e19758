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
2. `aerostab.sweep(config, vary, threads=2, out=...)` in a fresh process of
   its own (spawned, so that its peak memory is its own).

For each it prints the wall time (the call, not the cluster's start-up, which
is printed apart), cases per second and µs per case; the peak resident
memory (ru_maxrss) of each Dask worker, sampled with `client.run` at the
end, of the client process, and of the in-process study's process; and
whether the two studies' cases.parquet (and cases.csv, study.json) are
byte-identical. The study folders are deleted at the end. Compare with the
README's million-case figures (`aerostab sweep` on 2 threads: 127 s,
7,867 cases/s, 37.9 MiB).

Usage, with the Python that has aerostab and dask[distributed]:

    /tmp/pyenv/bin/python benches/dask_million.py [CASES] [BATCH_SIZE]

CASES defaults to 1,000,000; BATCH_SIZE to about eight batches per worker
in multiples of 256, at most 65,536 (the library's default). Needs a few GB
of free disk under the temporary folder for 10^6 cases.
"""

from __future__ import annotations

import filecmp
import multiprocessing
import os
import queue as queue_module
import resource
import shutil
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


def in_process(cases: int, out: str, queue) -> None:
    """The in-process study, in a spawned process: (seconds, rows, peak MiB)."""
    import aerostab

    config, vary = study(cases)
    start = time.perf_counter()
    table = aerostab.sweep(config, vary, threads=2, out=out)
    elapsed = time.perf_counter() - start
    failed = sum(s != "ok" for s in table.column("status").to_pylist())
    queue.put((elapsed, table.num_rows, failed, peak_rss_mib()))


def report(label: str, cases: int, seconds: float) -> None:
    print(f"  {label}: {seconds:8.1f} s, {cases / seconds:8.0f} cases/s, "
          f"{seconds / cases * 1e6:6.1f} µs per case", flush=True)


def main() -> None:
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

        ctx = multiprocessing.get_context("spawn")
        queue = ctx.Queue()
        proc = ctx.Process(target=in_process, args=(cases, local_dir, queue))
        proc.start()
        while True:
            try:
                local_seconds, local_rows, local_failed, local_rss = queue.get(timeout=5)
                break
            except queue_module.Empty:
                if not proc.is_alive():
                    sys.exit(f"the in-process study failed (exit code {proc.exitcode})")
        proc.join()
        report("aerostab.sweep, threads=2        ", cases, local_seconds)
        print(f"    {local_rows} rows, {local_failed} failed; its process: peak memory "
              f"{local_rss:.1f} MiB", flush=True)
        print(f"  Dask / in-process wall time: {dask_seconds / local_seconds:.2f}x")

        for name in FILES:
            same = filecmp.cmp(os.path.join(dask_dir, name), os.path.join(local_dir, name),
                               shallow=False)
            size = os.path.getsize(os.path.join(local_dir, name)) / 2**20
            print(f"  {name} ({size:.1f} MiB): "
                  f"{'byte-identical' if same else 'DIFFERENT'} from Dask and in process")
    finally:
        shutil.rmtree(root, ignore_errors=True)


if __name__ == "__main__":
    main()
