"""Sweeps on Dask: a scheduler and two workers on 127.0.0.1, one of them killed mid-sweep; and
the ``dask-local`` scheduler. Skipped without dask.distributed (the ``cluster`` extra)."""

from __future__ import annotations

import socket
import sqlite3
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

pytest.importorskip("distributed", reason="dask.distributed is not installed: pip install 'multigoal[cluster]'")

from multigoal.sweep import load_sweep, run_sweep

SWEEP = """
maps: [{bundled: arena}, {random: {width: 30, height: 20, density: 0.1, seed: 5}}]
goals: [5]
robots: [1]
pipelines:
  - {name: paper, order: ga}
  - {name: nearest, order: nearest, planner: astar, enhance: none}
seeds: {start: 0, count: 6}
memory_limit: 4096
"""


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _start(*args: str) -> subprocess.Popen[bytes]:
    return subprocess.Popen([sys.executable, "-m", *args], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def _keys(db: Path) -> list[str]:
    conn = sqlite3.connect(db)
    keys = [r[0] for r in conn.execute("SELECT key FROM sweepRuns")]
    conn.close()
    return keys


@pytest.fixture()
def cluster():
    """A scheduler and two single-threaded workers on 127.0.0.1: (address, workers)."""
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    scheduler = _start("distributed.cli.dask_scheduler", "--host", "127.0.0.1", "--port", str(port),
                       "--dashboard-address", ":0")
    workers = [_start("distributed.cli.dask_worker", address, "--nthreads", "1", "--no-nanny",
                      "--dashboard-address", ":0") for _ in range(2)]
    try:
        from distributed import Client

        with Client(address, timeout="20s") as client:
            client.wait_for_workers(2, timeout=20)
        yield address, workers
    finally:
        for p in [*workers, scheduler]:
            p.kill()
            p.wait()


def test_a_killed_worker_loses_no_run(cluster, tmp_path):
    address, workers = cluster
    (tmp_path / "sweep.yaml").write_text(SWEEP)
    sweep = load_sweep(tmp_path / "sweep.yaml")
    killed = threading.Event()

    def progress(done: int, total: int) -> None:
        if done == 3 and not killed.is_set():  # mid-sweep: the other runs are queued or running
            workers[0].kill()
            killed.set()

    started = time.monotonic()
    report = run_sweep(sweep, tmp_path / "out", scheduler=address, progress=progress)
    assert killed.is_set() and workers[0].wait(5) is not None
    keys = _keys(report.database)
    assert report.ran == len(keys) == 24 == len(set(keys))
    assert time.monotonic() - started < 60
    assert {r["runs"] for r in report.summary} == {12}


def test_dask_local_workers_share_the_cores_out_among_their_thread_pools(monkeypatch):
    import os

    from multigoal.runner import run_tasks

    monkeypatch.delenv("RAYON_NUM_THREADS", raising=False)
    workers = os.cpu_count() or 1
    seen = dict(run_tasks(os.getenv, ["RAYON_NUM_THREADS"] * 2, scheduler="dask-local", workers=workers))
    assert set(seen.values()) == {"1"}


def test_dask_local(tmp_path):
    (tmp_path / "sweep.yaml").write_text(SWEEP.replace("count: 6", "count: 2").replace("memory_limit: 4096\n", ""))
    sweep = load_sweep(tmp_path / "sweep.yaml")
    # Dask's default dashboard port taken (another sweep, a notebook): the local cluster still starts
    with socket.socket() as busy:
        try:
            busy.bind(("127.0.0.1", 8787))
            busy.listen()
        except OSError:
            pass  # already taken by something else: the same situation
        report = run_sweep(sweep, tmp_path / "out", scheduler="dask-local", workers=2)
    none = run_sweep(sweep, tmp_path / "none", scheduler="none")
    assert report.ran == 8 and len(set(_keys(report.database))) == 8
    assert sorted(_keys(report.database)) == sorted(_keys(none.database))
