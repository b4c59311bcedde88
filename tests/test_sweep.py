"""Sweeps: the YAML file's checks, the OMPL-layout database and the CSV, equal rows whatever the
scheduler, resuming, and the memory guard."""

from __future__ import annotations

import csv
import sqlite3
import subprocess
import sys
from pathlib import Path

import pytest

from multigoal.exceptions import ResultsFormatError, SweepFormatError
from multigoal.sweep import load_sweep, run_sweep

EXAMPLE = Path(__file__).resolve().parent.parent / "examples" / "sweep.yaml"
TINY = """
name: tiny
maps:
  - bundled: arena
  - random: {width: 24, height: 18, density: 0.1, seed: 3}
goals: [4]
robots: [1, 2]
pipelines:
  - {name: paper, order: ga, planner: bnm, enhance: pem}
  - {name: nearest, order: nearest, distance: geodesic, planner: astar, enhance: none, mode: split}
seeds: [0, 1]
time_limit: 30
"""
#: Columns that are measured, so differ from run to run.
TIMINGS = {"time", "check_time", "memory"}


def _write(tmp_path: Path, text: str, name: str = "sweep.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def _rows(db: Path) -> dict[str, tuple]:
    """Every run by its key, without ids and timings."""
    conn = sqlite3.connect(db)
    cur = conn.execute("SELECT s.key, r.* FROM runs r JOIN sweepRuns s ON s.runid = r.id")
    names = [d[0] for d in cur.description]
    keep = [i for i, n in enumerate(names) if n not in TIMINGS | {"id"}]
    rows = {row[0]: tuple(row[i] for i in keep) for row in cur}
    conn.close()
    return rows


@pytest.mark.parametrize("text,field,words", [
    ("goals: [3]\npipelines: [{}]\n", "maps", "missing"),
    ("maps: [{bundled: nope}]\ngoals: [3]\npipelines: [{}]\n", "maps[0].bundled", "no bundled map"),
    ("maps: [missing.map]\ngoals: [3]\npipelines: [{}]\n", "maps[0].file", "no such file"),
    ("maps: [{random: {width: 1, height: 5}}]\ngoals: [3]\npipelines: [{}]\n", "maps[0].random.width", "integer"),
    ("maps: [{bundled: arena}]\ngoals: [1]\npipelines: [{}]\n", "goals[0]", "from 2"),
    ("maps: [{bundled: arena}]\ngoals: [3]\npipelines: [{planner: foo}]\n", "pipelines[0].planner", "bnm"),
    ("maps: [{bundled: arena}]\ngoals: [3]\npipelines: [{bogus: 1}]\n", "pipelines[0].bogus", "unknown option"),
    ("maps: [{bundled: arena}]\ngoals: [3]\npipelines: [{mode: assigned}]\n", "pipelines[0].mode", "split"),
    ("maps: [{bundled: arena}]\ngoals: [3]\npipelines: [{}, {}]\n", "pipelines[1]", "twice"),
    ("maps: [{bundled: arena}]\ngoals: [3]\npipelines: [{}]\ntime_limit: -1\n", "time_limit", "above 0"),
    ("maps: [{bundled: arena}]\ngoals: [3]\npipelines: [{}]\nextra: 1\n", "extra", "unknown field"),
])
def test_bad_fields_are_named(tmp_path, text, field, words):
    path = _write(tmp_path, text)
    with pytest.raises(SweepFormatError) as info:
        load_sweep(path)
    assert info.value.field == field and info.value.path == path
    assert words in str(info.value) and str(path) in str(info.value)


def test_not_yaml_and_not_a_mapping(tmp_path):
    with pytest.raises(SweepFormatError, match="not YAML"):
        load_sweep(_write(tmp_path, "maps: [\n"))
    with pytest.raises(SweepFormatError, match="expected a mapping"):
        load_sweep(_write(tmp_path, "- 1\n"))


def test_schedulers_agree_and_write_the_ompl_tables(tmp_path):
    sweep = load_sweep(_write(tmp_path, TINY))
    none = run_sweep(sweep, tmp_path / "none", scheduler="none")
    local = run_sweep(sweep, tmp_path / "local", scheduler="local", workers=2)
    assert none.ran == local.ran == 16 and none.skipped == 0
    assert _rows(none.database) == _rows(local.database)
    conn = sqlite3.connect(none.database)
    tables = {r[0] for r in conn.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
    assert {"experiments", "plannerConfigs", "runs", "enums", "progress"} <= tables
    columns = {t: [r[1] for r in conn.execute(f"PRAGMA table_info({t})")] for t in ("experiments", "plannerConfigs",
                                                                                    "runs")}
    assert columns["experiments"][:12] == ["id", "name", "totaltime", "timelimit", "memorylimit", "runcount",
                                           "version", "hostname", "cpuinfo", "date", "seed", "setup"]
    assert columns["plannerConfigs"] == ["id", "name", "settings"]
    assert columns["runs"][:3] == ["id", "experimentid", "plannerid"]
    # OMPL's names for the properties it has (Planner Arena plots them beside OMPL's planners)
    assert {"time", "memory", "solution_length", "gap", "status", "correct_solution", "solution_segments",
            "makespan", "solved"} <= set(columns["runs"])
    assert conn.execute("SELECT COUNT(*) FROM experiments").fetchone()[0] == 4
    # OMPL's statistics script joins the tables this way for its views
    solved = conn.execute("SELECT AVG(solved) FROM plannerConfigs INNER JOIN experiments INNER JOIN runs "
                          "ON plannerConfigs.id = runs.plannerid AND experiments.id = runs.experimentid").fetchone()
    assert solved[0] == 1.0
    assert conn.execute("SELECT MIN(gap) FROM runs").fetchone()[0] == 0.0
    assert conn.execute("SELECT COUNT(*) FROM runs WHERE makespan IS NOT NULL").fetchone()[0] == 8
    conn.close()
    with none.csv.open() as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 16 and {r["status"] for r in rows} == {"ok"} and {r["checked"] for r in rows} == {"True"}


def test_resume_skips_done_runs(tmp_path):
    sweep = load_sweep(_write(tmp_path, TINY))
    first = run_sweep(sweep, tmp_path / "out", scheduler="none")
    conn = sqlite3.connect(first.database)
    conn.execute("PRAGMA foreign_keys = ON")
    conn.execute("DELETE FROM runs WHERE id IN (SELECT id FROM runs ORDER BY id DESC LIMIT 5)")  # as if interrupted
    conn.commit()
    conn.close()
    again = run_sweep(sweep, tmp_path / "out", scheduler="none")
    assert (again.ran, again.skipped) == (5, 11)
    assert _rows(again.database).keys() == _rows(first.database).keys()
    assert run_sweep(sweep, tmp_path / "out", scheduler="none").ran == 0


def test_older_database_is_refused_by_name(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    conn = sqlite3.connect(out / "results.db")
    conn.execute("CREATE TABLE runs (id INTEGER PRIMARY KEY, experimentid INTEGER, plannerid INTEGER, length REAL)")
    conn.close()
    with pytest.raises(ResultsFormatError, match="solution_length") as info:
        run_sweep(load_sweep(_write(tmp_path, TINY)), out, scheduler="none")
    assert "correct_solution" in info.value.missing and info.value.path == out / "results.db"


def test_memory_guard_makes_a_row(tmp_path):
    text = "maps: [{bundled: arena}]\ngoals: [4]\npipelines: [{order: nearest}]\nmemory_limit: 40\n"
    report = run_sweep(load_sweep(_write(tmp_path, text)), tmp_path / "out", scheduler="none")
    assert [r["memory_limit"] for r in report.summary] == [1]
    conn = sqlite3.connect(report.database)
    status = conn.execute("SELECT e.description FROM runs r JOIN enums e ON e.name = 'status' AND "
                          "e.value = r.status").fetchall()
    assert status == [("memory_limit",)]


def test_example_sweep_runs_from_the_command_line(tmp_path):
    done = subprocess.run([sys.executable, "-m", "multigoal.cli", "sweep", str(EXAMPLE), "--out", str(tmp_path),
                           "--scheduler", "local", "--workers", "2"], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert "paper" in done.stdout and "48 runs done" in done.stdout
    assert (tmp_path / "results.db").is_file() and (tmp_path / "results.csv").is_file()


def test_unknown_scheduler_is_an_input_error(tmp_path):
    from multigoal.cli import main

    assert main(["sweep", str(EXAMPLE), "--out", str(tmp_path), "--scheduler", "nope"]) == 2


def test_pool_workers_share_the_cores_out_among_their_thread_pools(monkeypatch):
    # One worker per core: each core's thread pool is one thread, so that the two searches of
    # order best in one worker do not take the core of the next worker; a caller's value wins.
    import os

    from multigoal.runner import run_tasks

    monkeypatch.delenv("RAYON_NUM_THREADS", raising=False)
    cores = os.cpu_count() or 1
    seen = dict(run_tasks(os.getenv, ["RAYON_NUM_THREADS"] * 2, scheduler="local", workers=cores))
    assert set(seen.values()) == {"1"}
    seen = dict(run_tasks(os.getenv, ["RAYON_NUM_THREADS"], scheduler="local", workers=1))
    assert seen == {0: str(cores)}
    monkeypatch.setenv("RAYON_NUM_THREADS", "3")
    assert dict(run_tasks(os.getenv, ["RAYON_NUM_THREADS"], scheduler="local", workers=cores)) == {0: "3"}
