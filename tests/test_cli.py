"""The command line: outputs, plan files, exit codes, one-line errors without tracebacks."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

import multigoal
import multigoal.data
from multigoal.cli import main

ARENA = str(multigoal.data.path("arena.map"))


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_plan_random_goals_writes_valid_plan(capsys, tmp_path):
    code, out, err = run(capsys, "plan", ARENA, "--random-goals", "8", "--seed", "4", "--out", str(tmp_path))
    assert code == 0, err
    assert "8 goals" in out and "status ok" in out
    plan = multigoal.Plan.from_json(tmp_path / "plan.json")
    assert plan.settings["seed"] == 4 and len(plan.goals) == 8
    code, out, _ = run(capsys, "check", ARENA, str(tmp_path / "plan.json"))
    assert code == 0 and out.startswith("valid")


def test_plan_goal_file(capsys, tmp_path):
    goals = tmp_path / "g.csv"
    goals.write_text("x,y\n38,24\n30,6\n18,45\n")
    code, out, err = run(capsys, "plan", ARENA, "--goals", str(goals), "--out", str(tmp_path))
    assert code == 0, err
    assert json.loads((tmp_path / "plan.json").read_text())["goals"] == [[38, 24], [30, 6], [18, 45]]


def test_check_reports_problems(capsys, tmp_path):
    run(capsys, "plan", ARENA, "--random-goals", "4", "--out", str(tmp_path))
    data = json.loads((tmp_path / "plan.json").read_text())
    data["robots"][0]["segments"][0]["length"] += 1.0
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(data))
    code, out, _ = run(capsys, "check", ARENA, str(bad))
    assert code == 1 and "invalid" in out and "length" in out
    code, out, _ = run(capsys, "check", ARENA, str(bad), "--json")
    assert code == 1 and json.loads(out)["valid"] is False


def test_path_and_info(capsys):
    code, out, _ = run(capsys, "path", ARENA, "--from", "1,11", "--to", "1,12", "--json")
    assert code == 0 and json.loads(out)["length"] == 1.0
    code, out, _ = run(capsys, "info", ARENA)
    assert code == 0 and "49 x 49 cells, 347 blocked" in out and "connected component" in out


@pytest.mark.parametrize("argv,text", [
    (["plan", "missing.map", "--random-goals", "3"], "not found: missing.map"),
    (["plan", ARENA, "--random-goals", "100000"], "cannot place 100000 distinct goals"),
    (["path", ARENA, "--from", "0,0", "--to", "1,12"], "start point (0, 0) is inside an obstacle"),
    (["path", ARENA, "--from", "1,11", "--to", "99,12"], "goal point (99, 12) is off the map"),
    (["plan", ARENA, "--random-goals", "3", "--clearance", "-2"], "invalid clearance"),
    (["plan", ARENA, "--random-goals", "3", "--seed", "-2"], "seed must be"),
    (["plan", ARENA, "--random-goals", "1"], "need at least 2 goals, got 1"),
    (["path", ARENA, "--from", "1;1", "--to", "1,12"], "expected X,Y"),
    (["plan", ARENA], "one of the arguments --goals --random-goals is required"),
    (["check", ARENA, "nothing.json"], "plan file not found"),
])
def test_user_errors_exit_2_with_one_line(capsys, argv, text):
    code, out, err = run(capsys, *argv)
    assert code == 2
    assert text in err
    assert err.count("\n") == 1 and "Traceback" not in err


def test_goal_errors_name_the_goal(capsys, tmp_path):
    goals = tmp_path / "g.json"
    goals.write_text(json.dumps({"goals": [[1, 11], [0, 0]]}))
    code, _, err = run(capsys, "plan", ARENA, "--goals", str(goals), "--out", str(tmp_path))
    assert code == 2 and "goal 1 at (0, 0) is inside an obstacle" in err


def test_demo_writes_plans_pictures_and_table(capsys, tmp_path):
    code, out, err = run(capsys, "demo", "--out", str(tmp_path))
    assert code == 0, err
    from multigoal.demo import demo_scenarios

    for name, map_name, goals, robots in demo_scenarios():
        plan = multigoal.Plan.from_json(tmp_path / name / "plan.json")
        assert multigoal.check(multigoal.data.load(map_name), plan).valid
        assert len(plan.goals) == (20 if goals is None else len(goals)) and len(plan.robots) == robots
        assert (plan.settings["order"], plan.settings["planner"], plan.settings["enhance"]) == ("ga", "bnm", "pem")
        assert (tmp_path / name / "plan.png").stat().st_size > 10_000
        assert name in out
    assert "IFP length" in out and "PEM length" in out


def test_installed_entry_point(tmp_path):
    exe = Path(sys.executable).parent / "multigoal"
    if not exe.exists():
        pytest.skip("console script not installed next to this interpreter")
    done = subprocess.run([str(exe), "plan", str(tmp_path / "nope.map"), "--random-goals", "3"],
                          capture_output=True, text=True, env={**os.environ, "PYTHONWARNINGS": "error"})
    assert done.returncode == 2
    assert "not found" in done.stderr and "Traceback" not in done.stderr
