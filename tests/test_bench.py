"""``multigoal bench``: every suite in-process on its smallest cells writes its CSV, Markdown and
PNG; a failed check is a row with its reason; missing data and missing peers are reported."""

from __future__ import annotations

import csv
import dataclasses
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from multigoal import bench
from multigoal.bench import core, peers
from multigoal.cli import main

DATA = bench.find_data(None)
ROOT = Path(__file__).resolve().parents[1]
needs_data = pytest.mark.skipif(DATA is None, reason="shared benchmark data (movingai/, tsplib/) not found")


def _run(tmp_path: Path, suite: str, *extra: str) -> list[dict[str, str]]:
    code = main(["bench", suite, "--quick", "--instances", "1", "--scheduler", "none", "--out", str(tmp_path),
                 *extra])
    assert code == 0
    for ext in ("csv", "md", "png"):
        assert (tmp_path / f"{suite}.{ext}").stat().st_size > 0
    with open(tmp_path / f"{suite}.csv", encoding="utf-8") as f:
        return list(csv.DictReader(f))


@pytest.mark.parametrize("suite,rows", [("table1", 2), ("table3", 4)])
def test_paper_suites(tmp_path: Path, suite: str, rows: int, capsys: pytest.CaptureFixture[str]) -> None:
    got = _run(tmp_path, suite)
    assert len(got) == rows
    assert {"suite", "goals", "robots", "seconds", "seed", "check", "reason"} <= set(got[0])
    assert all(r["check"] == "valid" for r in got)
    assert "paper" in capsys.readouterr().out


@needs_data
@pytest.mark.parametrize("suite,rows", [("bnm", 2), ("astar", 6), ("quality", 5), ("fleet", 2), ("scale", 2),
                                        ("tsplib", 5)])
def test_data_suites(tmp_path: Path, suite: str, rows: int) -> None:
    got = _run(tmp_path, suite)
    assert len(got) == rows
    assert {"seed", "check", "reason"} <= set(got[0])


def test_same_seed_same_rows() -> None:
    a = bench.run_suite("table1", bench.Params(instances=1, quick=True, seed=3), scheduler="none")
    b = bench.run_suite("table1", bench.Params(instances=1, quick=True, seed=3), scheduler="none")
    drop = ("seconds", "core_ms")
    assert [{k: v for k, v in r.items() if k not in drop} for r in a] == \
           [{k: v for k, v in r.items() if k not in drop} for r in b]


def test_failed_check_is_a_row(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    def broken(plan):  # the reported length no longer matches the path
        return dataclasses.replace(plan, length=plan.length + 100.0)

    monkeypatch.setattr(core, "PLAN_HOOK", broken)
    got = _run(tmp_path, "table1")
    assert len(got) == 2
    assert all(r["check"] == "invalid" and r["reason"] for r in got)


def test_missing_data(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["bench", "bnm", "--quick", "--scheduler", "none", "--data", str(tmp_path / "none"),
                 "--out", str(tmp_path)])
    assert code == 2
    err = capsys.readouterr().err
    assert "--data" in err and bench.DATA_ENV in err


def test_unknown_scheduler(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench", "table1", "--quick", "--scheduler", "nowhere"]) == 2
    assert "scheduler" in capsys.readouterr().err


@needs_data
def test_missing_peer(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    installed = peers.installed  # the other peers as they are on this machine
    monkeypatch.setattr(peers, "installed", lambda peer: peer != "elkai" and installed(peer))
    got = _run(tmp_path, "tsplib")
    assert [r["check"] for r in got if r["solver"] == "elkai"] == [peers.NOT_INSTALLED]
    assert peers.NOT_INSTALLED in (tmp_path / "tsplib.md").read_text(encoding="utf-8")


@pytest.fixture(scope="session")
def rust_peer() -> Path:
    """The Rust A* peer binary, built here once (``cargo`` is on the machine wherever the core
    builds)."""
    if peers.rust_astar_binary() is None:
        if shutil.which("cargo") is None:
            pytest.skip(f"cargo not found; build the peer with {peers.RUST_ASTAR_BUILD}")
        subprocess.run(peers.RUST_ASTAR_BUILD.split(), cwd=ROOT, check=True, capture_output=True)
    binary = peers.rust_astar_binary()
    assert binary is not None
    return binary


@needs_data
def test_rust_peer_lengths_are_optimal(rust_peer: Path) -> None:
    from multigoal.io.goals import load_scen

    assert DATA is not None
    problems = [q for q in load_scen(DATA / "movingai" / "scen" / "arena.map.scen") if q.start != q.goal][::16]
    got = peers.rust_astar(DATA / "movingai" / "maps" / "arena.map", [(q.start, q.goal) for q in problems], 2)
    assert got is not None and len(got) == len(problems) > 5
    for q, ((ours_s, ours_len), (peer_s, peer_len), (jps_s, jps_len)) in zip(problems, got, strict=True):
        assert ours_len == pytest.approx(q.optimal_length, abs=1e-3)
        assert peer_len == pytest.approx(q.optimal_length, abs=1e-3)
        assert jps_len == pytest.approx(q.optimal_length, abs=1e-3)
        assert ours_s > 0 and peer_s > 0 and jps_s > 0


@needs_data
def test_astar_suite_with_and_without_rust_peer(tmp_path: Path, rust_peer: Path,
                                                monkeypatch: pytest.MonkeyPatch) -> None:
    got = {r["tool"]: r for r in _run(tmp_path, "astar")}
    assert got["multigoal-core"]["check"] == got["pathfinding-rs"]["check"] == "valid"
    assert got["multigoal-core jps"]["check"] == "valid"
    monkeypatch.setenv(peers.RUST_ASTAR_ENV, str(tmp_path / "absent"))
    got = {r["tool"]: r for r in _run(tmp_path, "astar")}
    assert got["pathfinding-rs"]["check"] == got["multigoal-core jps"]["check"] == peers.NOT_INSTALLED
    assert got["multigoal"]["check"] == "valid"


def test_local_pool_matches_sequential() -> None:
    params = bench.Params(instances=1, quick=True)
    local = bench.run_suite("table1", params, scheduler="local")
    none = bench.run_suite("table1", params, scheduler="none")
    assert [r["seed"] for r in local] == [r["seed"] for r in none]


@pytest.mark.parametrize("script", ["run_all.py", "lkh_gap.py"])
def test_benchmark_scripts_answer_help_and_refuse_unknown_options(script):
    # run_all.py once ignored its unknown arguments, so that --help started every suite
    path = ROOT / "benchmarks" / script
    shown = subprocess.run([sys.executable, str(path), "--help"], capture_output=True, text=True, timeout=60)
    assert shown.returncode == 0 and shown.stdout.startswith("usage:")
    refused = subprocess.run([sys.executable, str(path), "--no-such-option"], capture_output=True, text=True,
                             timeout=60)
    assert refused.returncode == 2 and "unrecognized arguments: --no-such-option" in refused.stderr
