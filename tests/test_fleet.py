"""Fleets: every plan goes through the independent continuous-time checker."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import assume, given, settings, strategies as st

import multigoal
from multigoal.cli import main

HARD = {"conflict", "collision", "speed", "time", "length", "gap"}


def _grid(rows):
    return multigoal.OccupancyGrid([[ch == "@" for ch in r] for r in rows])


def _failed_robots(plan):
    return {r.id for r in plan.robots for s in r.segments if s.status == "failed"}


def _assert_sound(grid, plan):
    """Never a conflict; problems only where the plan itself says a robot failed."""
    report = multigoal.check(grid, plan)
    hard = [str(p) for p in report.problems if p.kind in HARD]
    assert not hard, hard
    failed = _failed_robots(plan)
    if plan.status == "ok":
        assert report.valid, [str(p) for p in report.problems]
    else:
        assert failed and all("robot" in s.message for r in plan.robots for s in r.segments if s.status == "failed")
    return report


@st.composite
def fleets(draw):
    w, h = draw(st.integers(6, 16)), draw(st.integers(6, 16))
    density = draw(st.sampled_from([0, 0.1, 0.2]))
    blocked = np.random.default_rng(draw(st.integers(0, 2**32 - 1))).random((h, w)) < density
    grid = multigoal.OccupancyGrid(blocked)
    _, sizes = grid.components(0.5)
    assume(sizes and max(sizes) >= 12)
    n_goals, robots = draw(st.integers(1, 5)), draw(st.integers(2, 4))
    goals = multigoal.random_goals(grid, n_goals, seed=draw(st.integers(0, 999)))
    return grid, goals, robots, draw(st.sampled_from(["visit-all", "split"])), draw(st.integers(0, 99))


@settings(max_examples=40, deadline=None)
@given(fleets(), st.booleans())
def test_random_fleets_never_conflict(case, open_tours):
    grid, goals, robots, mode, seed = case
    try:
        plan = multigoal.plan(grid, goals, robots=robots, mode=mode, seed=seed,
                              open_tours=open_tours and mode == "split")
    except multigoal.InvalidParameterError as exc:  # not enough room for the default starts
        assume("cannot place" not in str(exc))
        raise
    _assert_sound(grid, plan)
    assert all(r.trajectory is not None and r.trajectory[0, 0] == 0 for r in plan.robots)


#: Share of solvable fleets (sparse maps, 2-3 robots, 2-5 goals) that must be planned fully:
#: the property test above only asks that failures are reported, this one fails when the planner
#: gives up on instances it should solve.
MIN_SUCCESS = 0.95


@pytest.mark.parametrize("mode", ["visit-all", "split"])
def test_solvable_fleets_are_planned(mode):
    rng = np.random.default_rng(7)
    planned = tried = 0
    for k in range(80):
        side = int(rng.integers(10, 20))
        grid = multigoal.OccupancyGrid(rng.random((side, side)) < 0.08)
        _, sizes = grid.components(0.5)
        if max(sizes, default=0) < side * side // 2:
            continue  # a map cut in pieces: not known to be solvable
        goals = multigoal.random_goals(grid, int(rng.integers(2, 6)), seed=k)
        plan = multigoal.plan(grid, goals, robots=int(rng.integers(2, 4)), mode=mode, seed=k)
        tried += 1
        planned += plan.status == "ok"
        _assert_sound(grid, plan)
        if plan.status == "ok":
            assert multigoal.check_fleet(grid, plan).valid
    assert tried >= 60
    assert planned >= MIN_SUCCESS * tried, f"{planned} of {tried} solvable {mode} fleets planned"


CORRIDOR = ["@@@@@@@@@", ".........", "@@@@.@@@@", "@@@@@@@@@"]


def test_corridor_crossing_resolved_by_waiting():
    grid = _grid(CORRIDOR)
    # robot 0 must go beyond robot 1's goal and back: one of them waits for the other
    plan = multigoal.plan(grid, [[3, 1], [5, 1]], starts=[[0, 1], [8, 1]], mode="visit-all", enhance="none")
    _assert_sound(grid, plan)
    assert plan.status == "ok"
    waits = [np.any((np.diff(r.trajectory[:, 0]) > 0) & np.all(np.diff(r.trajectory[:, 1:], axis=0) == 0, axis=1))
             for r in plan.robots]
    assert any(waits)


def test_corridor_swap_uses_the_pocket():
    """Each robot's goal is the other's start at the far end of a one-cell corridor: prioritised
    planning cannot interleave them; the joint fallback does, through the passing place."""
    grid = _grid(CORRIDOR)
    plan = multigoal.plan(grid, [[8, 1], [0, 1]], starts=[[0, 1], [8, 1]], mode="visit-all")
    _assert_sound(grid, plan)
    assert plan.status == "ok"
    for r in plan.robots:  # both had to step into the pocket at (4, 2), in turn
        assert np.any(np.all(r.trajectory[:, 1:] == [4, 2], axis=1))


def test_impossible_corridor_swap_is_reported_exactly():
    grid = _grid(["@@@@@@@@@", ".........", "@@@@@@@@@"])
    plan = multigoal.plan(grid, [[8, 1], [0, 1]], starts=[[0, 1], [8, 1]], mode="visit-all")
    _assert_sound(grid, plan)
    assert plan.status == "failed"
    for r in plan.robots:
        assert all(s.status == "failed" and f"robot {r.id}: no conflict-free path" in s.message for s in r.segments)


def test_robot_parked_on_a_goal_moves_away():
    grid = multigoal.OccupancyGrid(np.zeros((5, 5), bool))
    plan = multigoal.plan(grid, [[2, 2], [4, 0]], starts=[[0, 0], [2, 2]], mode="visit-all")
    _assert_sound(grid, plan)
    assert plan.status == "ok"
    a = plan.robots[0].trajectory
    assert np.any(np.all(a[:, 1:] == [2, 2], axis=1))  # robot 0 did reach robot 1's start


def _naive_pem_conflicts(grid, plan):
    """Shortcut every leg by line of sight alone, keeping its end times: would it conflict?"""
    import copy

    naive = copy.deepcopy(plan)
    for r in naive.robots:
        traj = r.trajectory
        keep = [0]
        while keep[-1] < len(traj) - 1:
            k = keep[-1] + 1
            while k + 1 < len(traj) and grid.segment_free(traj[keep[-1], 1:], traj[k + 1, 1:], 0.5):
                k += 1
            keep.append(k)
        r.trajectory = traj[keep]
    return any(p.kind == "conflict" for p in multigoal.check_fleet(grid, naive).problems)


def test_pem_repair_keeps_separation():
    grid = multigoal.OccupancyGrid(np.random.default_rng(5).random((10, 10)) < 0.15)
    naive_conflicts = 0
    for seed in range(12):
        goals = multigoal.random_goals(grid, 8, seed=seed)
        raw = multigoal.plan(grid, goals, robots=6, mode="split", enhance="none", seed=seed)
        pem = multigoal.plan(grid, goals, robots=6, mode="split", enhance="pem", seed=seed)
        _assert_sound(grid, pem)
        assert pem.length <= raw.length + 1e-9
        for a, b in zip(raw.robots, pem.robots, strict=False):  # the same arrival times
            assert a.trajectory[-1, 0] == pytest.approx(b.trajectory[-1, 0])
        naive_conflicts += _naive_pem_conflicts(grid, raw)
    assert naive_conflicts > 0, "the scenario must contain shortcuts that timing-blind PEM gets wrong"


def test_bad_starts_are_named():
    grid = _grid(CORRIDOR)
    with pytest.raises(multigoal.InvalidPointError, match=r"start point \(0, 0\) is inside an obstacle"):
        multigoal.plan(grid, [[3, 1]], starts=[[0, 0], [8, 1]])
    with pytest.raises(multigoal.InvalidParameterError, match="closer than twice the robot radius"):
        multigoal.plan(grid, [[3, 1]], starts=[[1, 1], [1, 1]])
    with pytest.raises(multigoal.InvalidParameterError, match="robots=3 but 2 starts"):
        multigoal.plan(grid, [[3, 1]], starts=[[1, 1], [6, 1]], robots=3)


def test_fleet_cli_and_plan_file(tmp_path, capsys):
    import multigoal.data

    arena = str(multigoal.data.path("arena.map"))
    code = main(["plan", arena, "--random-goals", "12", "--robots", "4", "--mode", "split", "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert code == 0 and "4 robots" in out and "makespan" in out
    data = json.loads((tmp_path / "plan.json").read_text())
    assert len(data["robots"]) == 4 and all(len(r["trajectory"]) >= 1 for r in data["robots"])
    assert main(["check", arena, str(tmp_path / "plan.json"), "--fleet"]) == 0
    # a tampered trajectory is caught by the continuous-time checker
    r0, r1 = data["robots"][0], data["robots"][1]
    r1["trajectory"] = [[t, x, y] for t, x, y in r0["trajectory"]]
    (tmp_path / "bad.json").write_text(json.dumps(data))
    capsys.readouterr()
    assert main(["check", arena, str(tmp_path / "bad.json"), "--fleet"]) == 1
    assert "conflict" in capsys.readouterr().out


@pytest.mark.parametrize("argv,text", [
    (["--robots", "0"], "invalid robots: 0 (must be a whole number from 1 to"),
    (["--robots", "3000"], "cannot place 3000 distinct robot starts"),
    (["--robots", "2", "--robot-radius", "-1"], "robot_radius must be a positive number"),
    (["--robots", "2", "--starts", "missing-starts.csv"], "starts file not found: missing-starts.csv"),
])
def test_fleet_user_errors(capsys, argv, text):
    import multigoal.data

    code = main(["plan", str(multigoal.data.path("arena.map")), "--random-goals", "4", *argv])
    err = capsys.readouterr().err
    assert code == 2 and text in err and "Traceback" not in err
