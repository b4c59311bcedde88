"""The command line driven as a user would, in a separate process: a run with --time-limit that
would take about a minute returns at the limit with a partial plan; Ctrl-C stops a plan at once
(exit 130) and leaves no file behind. Wall-time bounds are generous: behaviour, not benchmarks."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import multigoal.data

ARENA = str(multigoal.data.path("arena.map"))
#: A plan that takes about a minute without a limit (2000 goals on the 49x49 arena).
LONG_PLAN = ["plan", ARENA, "--random-goals", "2000", "--seed", "1"]

pytestmark = pytest.mark.skipif(os.name != "posix", reason="sends SIGINT")


def _multigoal(*argv: str) -> list[str]:
    return [sys.executable, "-m", "multigoal.cli", *argv]


def _default_sigint() -> None:
    """A child started from a shell job that ignores SIGINT would inherit that; undo it, so
    Python turns SIGINT into KeyboardInterrupt as in a terminal."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def test_a_time_limit_returns_the_ordered_plan_in_time(tmp_path: Path) -> None:
    # the GA alone takes about a minute here: under the limit it hands over its best order at
    # half the limit and the segments, quick on this map, are all planned
    started = time.monotonic()
    done = subprocess.run(_multigoal(*LONG_PLAN, "--time-limit", "1", "--out", str(tmp_path)),
                          capture_output=True, text=True, timeout=120, preexec_fn=_default_sigint)
    elapsed = time.monotonic() - started
    assert elapsed < 15, f"took {elapsed:.1f} s with --time-limit 1"
    assert done.returncode == 0, done.stderr
    plan = json.loads((tmp_path / "plan.json").read_text())
    assert plan["status"] == "ok" and plan["settings"]["time_limit"] == 1.0 and "stopped" not in plan
    assert sorted(p.name for p in tmp_path.iterdir()) == ["plan.json"]


def test_a_time_limit_returns_a_partial_plan_in_time(tmp_path: Path) -> None:
    # exact paths on a large cluttered map: far more than one second of segments (ordered by
    # nearest neighbour, so that the second goes to the segments whatever the machine's load)
    rng = np.random.default_rng(1)
    np.save(tmp_path / "big.npy", rng.random((300, 300)) < 0.25)
    out = tmp_path / "out"
    started = time.monotonic()
    done = subprocess.run(_multigoal("plan", str(tmp_path / "big.npy"), "--random-goals", "2000", "--seed", "1",
                                     "--order", "nearest", "--planner", "exact", "--time-limit", "1", "--out",
                                     str(out)),
                          capture_output=True, text=True, timeout=300, preexec_fn=_default_sigint)
    elapsed = time.monotonic() - started
    assert elapsed < 15, f"took {elapsed:.1f} s with --time-limit 1"
    assert done.returncode == 1, done.stderr
    assert "status partial" in done.stdout
    plan = json.loads((out / "plan.json").read_text())
    assert plan["status"] == "partial" and plan["stopped"] == "time_limit"
    segments = plan["robots"][0]["segments"]
    failed = [s for s in segments if s["status"] == "failed"]
    assert failed and all(s["reason"] == "time_limit" for s in failed)
    assert len(failed) < len(segments)
    assert sorted(p.name for p in out.iterdir()) == ["plan.json"]


def test_ctrl_c_stops_a_plan_at_once_and_leaves_no_file(tmp_path: Path) -> None:
    out = tmp_path / "out"
    # preexec_fn only resets a signal handler before exec
    proc = subprocess.Popen(_multigoal(*LONG_PLAN, "--out", str(out)), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True,
                            preexec_fn=_default_sigint)  # noqa: PLW1509
    try:
        time.sleep(2.0)
        assert proc.poll() is None, "the plan ended before it could be interrupted"
        proc.send_signal(signal.SIGINT)
        sent = time.monotonic()
        try:
            _, err = proc.communicate(timeout=5)
        except subprocess.TimeoutExpired:
            pytest.fail("still running 5 s after SIGINT")
        elapsed = time.monotonic() - sent
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    assert proc.returncode == 130, err
    assert err == "multigoal: interrupted\n" and elapsed < 5
    assert not out.exists() or list(out.iterdir()) == []
