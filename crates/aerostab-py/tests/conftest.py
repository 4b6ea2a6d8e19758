"""Shared fixtures of the Python tests."""

import os
import pathlib

import pytest

import aerostab

ROOT = pathlib.Path(__file__).resolve().parents[3]


@pytest.fixture
def paper():
    return aerostab.preset("paper")


@pytest.fixture
def minimal():
    """examples/minimal.toml: linear yaw coefficients, no roll aerodynamics
    and no coupling, so that from φ0 = 0 the yaw alone moves."""
    return aerostab.Config.from_toml(ROOT / "examples" / "minimal.toml")


@pytest.fixture
def cli():
    """The CLI binary scripts/test built (`cargo test` builds target/debug/aerostab)."""
    path = os.environ.get("AEROSTAB_CLI", str(ROOT / "target" / "debug" / "aerostab"))
    if not os.path.exists(path):
        pytest.fail(f"no CLI binary at {path}: build it with `cargo build -p aerostab-cli`")
    return path


def run_beside_a_ticking_thread(call):
    """Runs `call()` while a Python thread ticks every millisecond; returns
    (call's result, ticks, the call's seconds). With the GIL held through
    the call the thread could not tick until it returned."""
    import threading
    import time

    ticks = []
    stop = threading.Event()

    def tick():
        n = 0
        while not stop.is_set():
            n += 1
            time.sleep(0.001)
        ticks.append(n)

    thread = threading.Thread(target=tick)
    thread.start()
    start = time.perf_counter()
    try:
        result = call()
    finally:
        elapsed = time.perf_counter() - start
        stop.set()
        thread.join()
    return result, ticks[0], elapsed
