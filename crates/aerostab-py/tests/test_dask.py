"""aerostab.dask on a real distributed.LocalCluster: two worker processes
on loopback, the same bytes as the in-process study, a worker killed
mid-study, and resume."""

import os
import signal
import threading
import time

import pytest

distributed = pytest.importorskip("distributed")

import aerostab
import aerostab.dask

FILES = ["study.json", "cases.csv", "cases.parquet"]


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address="127.0.0.1:0",
    ) as cluster:
        yield cluster


@pytest.fixture(scope="module")
def client(cluster):
    with distributed.Client(cluster) as c:
        yield c


def same_files(a, b, names=FILES):
    for name in names:
        assert (a / name).read_bytes() == (b / name).read_bytes(), name


def test_a_sweep_is_the_in_process_study_byte_for_byte(client, paper, tmp_path):
    vary = {"run.beta0_deg": "linspace(1,60,700)", "payload.mass_kg": "520,620"}
    local = aerostab.sweep(paper, vary, out=tmp_path / "local")
    table = aerostab.dask.sweep(client, paper, vary, batch_size=300, path=tmp_path / "dask")
    same_files(tmp_path / "local", tmp_path / "dask")
    assert table.equals(local)
    # Without a path the table is the same; a batch size that is no multiple
    # of anything changes nothing.
    assert aerostab.dask.sweep(client, paper, vary, batch_size=97).equals(local)
    parts = sorted(p.name for p in (tmp_path / "dask" / "parts").iterdir())
    assert parts == ["_study.json"] + [f"part-{i:05d}.parquet" for i in range(5)]


def test_a_monte_carlo_study_is_the_in_process_one(client, paper, tmp_path):
    config = paper.with_values(
        {"wind.turbulence.intensity": 0.1, "run.duration_s": 60.0, "run.rtol": 1e-6}
    )
    kw = dict(runs=24, dist={"payload.mass_kg": "normal(611,20)"}, vary={"payload.position_m[0]": "-5,-1"},
              roll_limit=1.0, bootstrap=100)
    local = aerostab.montecarlo(config, out=tmp_path / "local", **kw)
    dask = aerostab.dask.montecarlo(client, config, batch_size=10, path=tmp_path / "dask", **kw)
    same_files(tmp_path / "local", tmp_path / "dask",
               FILES + ["summary.json", "summary.csv", "exceedance.csv", "convergence.csv"])
    assert dask.summary == local.summary
    assert dask.cases.equals(local.cases)


def test_a_killed_worker_is_survived(client, paper, tmp_path):
    # Two workers; once a few batches are done, one worker process is killed
    # (SIGKILL, as a lost machine). The scheduler reruns its batches on the
    # other (and on the worker its nanny restarts): the study completes with
    # every row, identical to the in-process study.
    vary = {"run.beta0_deg": "linspace(1,60,6000)"}
    pids = client.run(os.getpid)
    assert len(pids) == 2
    victim = sorted(pids.values())[0]
    done = tmp_path / "dask" / "parts"
    killed = []

    def kill_when_started():
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:
            if done.exists() and sum(1 for p in done.iterdir() if p.suffix == ".parquet") >= 2:
                os.kill(victim, signal.SIGKILL)
                killed.append(sum(1 for p in done.iterdir() if p.suffix == ".parquet"))
                return
            time.sleep(0.01)

    killer = threading.Thread(target=kill_when_started)
    killer.start()
    table = aerostab.dask.sweep(client, paper, vary, batch_size=256, path=tmp_path / "dask")
    killer.join()
    assert killed, "the study ended before a worker could be killed"
    parts = sum(1 for p in done.iterdir() if p.suffix == ".parquet")
    assert killed[0] < parts == 24, (killed, parts)
    assert table.num_rows == 6000
    assert table.column("status").to_pylist() == ["ok"] * 6000
    aerostab.sweep(paper, vary, out=tmp_path / "local")
    same_files(tmp_path / "local", tmp_path / "dask")
    client.wait_for_workers(2, timeout=60)


def test_a_study_resumes_from_its_parts(client, paper, tmp_path):
    # A study whose files were never finished (its client lost, say) and one
    # of whose batches is missing: run again, only that batch runs, and the
    # files are those of one uninterrupted run.
    vary = {"run.beta0_deg": "linspace(1,60,900)"}
    path = tmp_path / "dask"
    aerostab.dask.sweep(client, paper, vary, batch_size=300, path=path)
    whole = {name: (path / name).read_bytes() for name in FILES}
    for name in FILES:
        (path / name).unlink()
    (path / "parts" / "part-00001.parquet").unlink()
    kept = {p: (path / "parts" / p).stat().st_mtime_ns for p in ["part-00000.parquet", "part-00002.parquet"]}
    aerostab.dask.sweep(client, paper, vary, batch_size=300, path=path)
    for p, mtime in kept.items():
        assert (path / "parts" / p).stat().st_mtime_ns == mtime, f"{p} was run again"
    for name in FILES:
        assert (path / name).read_bytes() == whole[name], name
    # Another study in the same folder is refused, naming what differs.
    with pytest.raises(aerostab.ConfigError, match="another study"):
        aerostab.dask.sweep(client, paper, {"run.beta0_deg": "1,2"}, batch_size=300, path=path)


def test_a_scheduler_address_or_none(cluster, paper):
    # A scheduler given by its address (as a remote cluster is), and no
    # client at all (a LocalCluster of this machine's own, closed after).
    vary = {"run.beta0_deg": "linspace(5,50,40)"}
    local = aerostab.sweep(paper, vary)
    assert cluster.scheduler_address.startswith("tcp://127.0.0.1:")
    assert aerostab.dask.sweep(cluster.scheduler_address, paper, vary, batch_size=16).equals(local)
    assert aerostab.dask.sweep(None, paper, vary).equals(local)
