"""Studies on a Dask cluster: the cases of a sweep or a Monte Carlo study
split into batches, each batch a Dask task that runs the Rust study engine
(with its own threads) inside a worker.

>>> from distributed import Client, LocalCluster
>>> with LocalCluster(n_workers=2, threads_per_worker=1) as cluster, Client(cluster) as client:
...     table = aerostab.dask.sweep(client, config, {"run.beta0_deg": "1:60:1"})

- The rows come back in case order and the files are those of the
  in-process study, byte for byte: ``study.json``, ``cases.csv`` and
  ``cases.parquet`` (and a Monte Carlo study's summary files) are written
  from the batches' rows by the same writer.
- A task whose worker dies is run again elsewhere by the scheduler; a task
  that raises is retried `retries` times.
- With `path`, each batch is written as ``path/parts/part-NNNNN.parquet``
  (a Parquet dataset, readable with ``pyarrow.dataset``) as it finishes,
  and the finished study's files go to `path`. Run again with the same
  arguments, the study skips the batches already written: a study stopped
  by a lost client, a cluster restart or Ctrl-C resumes where it stopped.
- `client` is a ``distributed.Client``, a scheduler address
  (``"tcp://10.0.0.5:8786"``), or None for a ``LocalCluster`` on this
  machine (one worker process per core, one thread each), closed at the end.
"""

from __future__ import annotations

import contextlib
import json
import os
import tempfile
from collections.abc import Iterator, Mapping
from typing import Any

from . import _core
from ._api import (
    PARQUET_FILE,
    MonteCarloResult,
    _mc_options,
    _read_table,
    _spec,
    _study_result,
)
from ._core import Config

__all__ = ["montecarlo", "sweep"]

PARTS = "parts"
# Written before the first batch: which study the parts belong to.
PARTS_MANIFEST = "_study.json"


def _batch(
    spec: str, start: int, end: int, threads: int | None, path: str | None
) -> bytes | str:
    """One batch, run in a worker: the rows' Parquet bytes, or with `path`
    the path they were written to."""
    out = _core.run_batch(spec, start, end, threads, path)
    if out is None:
        assert path is not None
        return path
    return out


@contextlib.contextmanager
def _client(client: Any) -> Iterator[Any]:
    """The client to use: the one given, one for an address, or a
    LocalCluster's, closed on exit."""
    from distributed import Client, LocalCluster

    if client is None:
        with LocalCluster(
            n_workers=os.cpu_count() or 1,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address="127.0.0.1:0",
        ) as cluster, Client(cluster) as c:
            yield c
    elif isinstance(client, str):
        with Client(client) as c:
            yield c
    else:
        yield client


def _ranges(cases: int, batch_size: int) -> list[tuple[int, int]]:
    return [(a, min(a + batch_size, cases)) for a in range(0, cases, batch_size)]


def _default_batch_size(cases: int, workers: int) -> int:
    # About eight batches per worker (so a lost one costs little and the
    # load balances), in whole chunks of the engine's 256 cases, at most 65,536.
    per = -(-cases // max(1, 8 * workers))
    return max(256, min(65_536, -(-per // 256) * 256))


def _parts_manifest(
    parts_dir: str, plan: Mapping[str, Any], spec: str, batch_size: int
) -> None:
    """Writes (or checks) the record of which study the parts belong to."""
    record = {
        "format": "aerostab-dask-parts/1",
        "fingerprint": plan["fingerprint"],
        "cases": plan["cases"],
        "keys": plan["keys"],
        "columns": plan["columns"],
        "batch_size": batch_size,
        "spec": json.loads(spec),
    }
    path = os.path.join(parts_dir, PARTS_MANIFEST)
    if os.path.exists(path):
        with open(path, encoding="utf-8") as f:
            old = json.load(f)
        if old != record:
            from ._errors import ConfigError

            differs = [k for k in record if old.get(k) != record[k]]
            raise ConfigError(
                f"{parts_dir} holds the batches of another study (its "
                f"{', '.join(differs)} differ); use the same study and batch_size "
                "to resume it, or another path"
            )
        return
    os.makedirs(parts_dir, exist_ok=True)
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump(record, f, indent=2)
    os.replace(tmp, path)


def _run(
    client: Any,
    spec: str,
    batch_size: int | None,
    threads_per_batch: int | None,
    path: str | os.PathLike | None,
    retries: int,
):
    """Runs the study's batches on the cluster; returns (table, outcome)."""
    from distributed import as_completed

    plan = _core.study_plan(spec)
    cases = plan["cases"]
    with _client(client) as c:
        workers = max(1, len(c.scheduler_info().get("workers", {})))
        size = batch_size or _default_batch_size(cases, workers)
        if size < 1:
            raise ValueError(f"batch_size {size}: a batch holds at least 1 case")
        ranges = _ranges(cases, size)
        parts_dir = None
        if path is not None:
            path = os.fspath(path)
            parts_dir = os.path.join(path, PARTS)
            _parts_manifest(parts_dir, plan, spec, size)
        results: list[bytes | str | None] = [None] * len(ranges)
        futures = {}
        for i, (a, b) in enumerate(ranges):
            part = None
            if parts_dir is not None:
                part = os.path.join(parts_dir, f"part-{i:05d}.parquet")
                if os.path.exists(part):
                    results[i] = part
                    continue
            future = c.submit(
                _batch,
                spec,
                a,
                b,
                threads_per_batch,
                part,
                key=f"aerostab-batch-{plan['fingerprint']}-{size}-{i}",
                retries=retries,
                pure=False,
            )
            futures[future] = i
        try:
            for future in as_completed(list(futures)):
                results[futures[future]] = future.result()
        finally:
            for future in futures:
                future.release()
    if any(r is None for r in results):
        raise RuntimeError("aerostab.dask: a batch returned no rows")
    parts = [r for r in results if r is not None]
    if path is not None:
        outcome = _core.finish_study(spec, path, parts)
        return _read_table(os.path.join(path, PARQUET_FILE)), outcome
    with tempfile.TemporaryDirectory(prefix="aerostab-") as tmp:
        outcome = _core.finish_study(spec, tmp, parts)
        return _read_table(os.path.join(tmp, PARQUET_FILE)), outcome


def sweep(
    client: Any,
    config: Config,
    vary: Mapping[str, Any],
    zip: bool = False,
    batch_size: int | None = None,
    threads_per_batch: int | None = 1,
    path: str | os.PathLike | None = None,
    retries: int = 3,
):
    """:func:`aerostab.sweep` on a Dask cluster: the same pyarrow Table,
    and with `path` the same files.

    `batch_size` cases make one task (default: about eight tasks per
    worker, in multiples of 256); each task runs on `threads_per_batch`
    threads of its worker (1 suits one-thread workers; None uses all the
    worker machine's cores). `retries` re-runs a task that raised.
    """
    return _run(client, _spec(config, vary, zip), batch_size, threads_per_batch, path, retries)[0]


def montecarlo(
    client: Any,
    config: Config,
    runs: int,
    dist: Mapping[str, str] | None = None,
    vary: Mapping[str, Any] | None = None,
    zip: bool = False,
    seed: int = 1,
    sampling: str = "random",
    after: float = 0.0,
    roll_limit: float | None = None,
    beta_limit: float | None = None,
    bootstrap: int = 1000,
    level: float = 0.95,
    batch_size: int | None = None,
    threads_per_batch: int | None = 1,
    path: str | os.PathLike | None = None,
    retries: int = 3,
) -> MonteCarloResult:
    """:func:`aerostab.montecarlo` on a Dask cluster: the same runs (each
    run's turbulence and parameters depend on the seed and its index only),
    the same summary and, with `path`, the same files. Batching as in
    :func:`sweep`."""
    mc = _mc_options(runs, dist, seed, sampling, after, roll_limit, beta_limit, bootstrap, level)
    table, outcome = _run(
        client, _spec(config, vary, zip, mc), batch_size, threads_per_batch, path, retries
    )
    return MonteCarloResult(
        cases=table, summary=outcome["report"], study=_study_result(outcome, kept=path is not None)
    )
