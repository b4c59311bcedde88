"""Planning a tour end to end: validity by the independent checker, plan file, schema, errors."""

from __future__ import annotations

import itertools
import json

import jsonschema
import numpy as np
import pytest

import multigoal
from multigoal.plan import plan_schema


def _tour_length_oracle(grid, goals, order):
    """Closed-tour length from independent A* queries."""
    total = 0.0
    for a, b in zip(order, order[1:] + order[:1]):
        total += multigoal.find_path(grid, goals[a], goals[b]).length
    return total


def test_plan_is_valid_and_consistent(arena):
    goals = multigoal.random_goals(arena, 10, seed=3)
    plan = multigoal.plan(arena, goals, seed=3, order="nearest", planner="astar", enhance="none")
    assert plan.status == "ok"
    report = multigoal.check(arena, plan)
    assert report.valid, [str(p) for p in report.problems]
    robot = plan.robots[0]
    assert sorted(robot.tour) == list(range(10))
    assert tuple(robot.start) == tuple(goals[robot.tour[0]])
    assert len(robot.segments) == 10 and robot.segments[-1].to == robot.start
    assert plan.length == pytest.approx(_tour_length_oracle(arena, goals.tolist(), robot.tour), abs=1e-9)
    assert plan.robots[0].segments[0].path.shape[1] == 2


def test_nearest_neighbour_order_on_a_line():
    grid = multigoal.OccupancyGrid(np.zeros((1, 20), bool))
    goals = [[0, 0], [10, 0], [2, 0], [5, 0], [19, 0]]
    plan = multigoal.plan(grid, goals, order="nearest", clearance=0.5)
    assert plan.robots[0].tour == [0, 2, 3, 1, 4]
    assert plan.length == pytest.approx(38.0)
    given = multigoal.plan(grid, goals, order="given")
    assert given.robots[0].tour == [0, 1, 2, 3, 4]
    assert given.length == pytest.approx(10 + 8 + 3 + 14 + 19)


def test_same_seed_same_plan(arena):
    a = multigoal.plan(arena, multigoal.random_goals(arena, 8, seed=11), seed=11).to_dict()
    b = multigoal.plan(arena, multigoal.random_goals(arena, 8, seed=11), seed=11).to_dict()
    a.pop("timings_ms"), b.pop("timings_ms")
    assert a == b


def test_plan_file_round_trip_and_schema(arena, tmp_path):
    plan = multigoal.plan(arena, multigoal.random_goals(arena, 6, seed=1))
    path = plan.to_json(tmp_path / "out" / "plan.json")
    data = json.loads(path.read_text())
    jsonschema.Draft202012Validator(plan_schema()).validate(data)
    assert data["schema"] == "multigoal/plan@1"
    assert data["map"] == {"source": str(arena.source), "width": 49, "height": 49, "resolution": None, "origin": None}
    assert set(data["settings"]) >= {"order", "planner", "enhance", "clearance", "robot_radius", "mode", "seed"}
    back = multigoal.Plan.from_json(path)
    assert back.to_dict() == plan.to_dict()
    assert multigoal.check(arena, back).valid


def test_schema_rejects_broken_files(arena, tmp_path):
    data = multigoal.plan(arena, multigoal.random_goals(arena, 3, seed=1)).to_dict()
    data["robots"][0]["segments"][1]["status"] = "great"
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(data))
    with pytest.raises(multigoal.PlanFormatError, match=r"bad\.json.*robots/0/segments/1/status"):
        multigoal.Plan.from_json(bad)
    bad.write_text("{not json")
    with pytest.raises(multigoal.PlanFormatError, match="not valid JSON"):
        multigoal.Plan.from_json(bad)
    with pytest.raises(multigoal.MapFileNotFoundError):
        multigoal.Plan.from_json(tmp_path / "missing.json")


def test_checker_finds_tampering(arena):
    plan = multigoal.plan(arena, multigoal.random_goals(arena, 5, seed=2))
    blocked_y, blocked_x = np.nonzero(arena.blocked)
    seg = plan.robots[0].segments[0]
    k = len(seg.path) // 2
    seg.path[k] = [blocked_x[0], blocked_y[0]]
    report = multigoal.check(arena, plan)
    assert not report.valid
    kinds = {p.kind for p in report.problems}
    assert "collision" in kinds and "length" in kinds

    plan = multigoal.plan(arena, multigoal.random_goals(arena, 5, seed=2))
    del plan.robots[0].segments[2]
    kinds = {p.kind for p in multigoal.check(arena, plan).problems}
    assert {"gap", "goal"} <= kinds

    plan = multigoal.plan(arena, multigoal.random_goals(arena, 5, seed=2))
    plan.robots[0].segments[-1].path = plan.robots[0].segments[-1].path[:-1]
    assert not multigoal.check(arena, plan).valid


def test_failed_segment_is_kept_and_reported(arena):
    plan = multigoal.plan(arena, multigoal.random_goals(arena, 4, seed=5))
    seg = plan.robots[0].segments[1]
    seg.status, seg.message, seg.path, seg.length = "failed", "no path", np.zeros((0, 2)), 0.0
    plan.robots[0].length = sum(s.length for s in plan.robots[0].segments)
    plan.length = plan.robots[0].length
    report = multigoal.check(arena, plan)
    assert [p.kind for p in report.problems] == ["failed", "goal"]  # and its goal is never reached
    assert "never reached" in report.problems[1].message
    assert multigoal.Plan.from_dict(plan.to_dict()).robots[0].segments[1].status == "failed"


def test_checker_rejects_other_map(arena):
    plan = multigoal.plan(arena, multigoal.random_goals(arena, 3, seed=2))
    other = multigoal.OccupancyGrid(np.zeros((10, 10), bool))
    assert [p.kind for p in multigoal.check(other, plan).problems] == ["map"]


def test_small_tours_are_checked_against_brute_force():
    grid = multigoal.OccupancyGrid(np.zeros((12, 12), bool))
    rng = np.random.default_rng(0)
    for _ in range(5):
        goals = multigoal.random_goals(grid, 6, seed=int(rng.integers(1 << 30)))
        plan = multigoal.plan(grid, goals, planner="astar", enhance="none")
        best = min(_tour_length_oracle(grid, goals.tolist(), [0, *p]) for p in itertools.permutations(range(1, 6)))
        # nearest neighbour is a heuristic: it is never better than the optimum
        assert plan.length >= best - 1e-9
        assert multigoal.check(grid, plan).valid


class TestGoalErrors:
    def _raises(self, grid, goals, reason, text, **kwargs):
        with pytest.raises(multigoal.InvalidGoalError, match=text) as info:
            multigoal.plan(grid, goals, **kwargs)
        assert info.value.reason == reason
        assert isinstance(info.value, ValueError) and isinstance(info.value, multigoal.MultigoalError)
        return info.value

    def test_off_map(self, corridor):
        e = self._raises(corridor, [[0, 0], [9, 1]], "off_map", r"goal 1 at \(9, 1\) is off the map")
        assert (e.index, tuple(e.goal)) == (1, (9, 1))

    def test_in_obstacle(self, corridor):
        self._raises(corridor, [[0, 0], [0, 2]], "obstacle", r"goal 1 at \(0, 2\) is inside an obstacle")

    def test_too_close(self, corridor):
        self._raises(corridor, [[0, 0], [4, 3]], "too_close", r"goal 0 at \(0, 0\) is closer than the clearance 1",
                     clearance=1.0)

    def test_duplicate(self, corridor):
        e = self._raises(corridor, [[0, 0], [3, 3], [0, 0]], "duplicate", r"goal 2 at \(0, 0\) duplicates goal 0")
        assert e.other == 0

    def test_too_few(self, corridor):
        self._raises(corridor, [[0, 0]], "too_few", "need at least 2 goals, got 1")
        self._raises(corridor, np.zeros((0, 2)), "too_few", "need at least 2 goals, got 0")

    def test_unreachable(self, corridor):
        blocked = np.array(corridor.blocked)
        blocked[2, 4] = True
        grid = multigoal.OccupancyGrid(blocked)
        e = self._raises(grid, [[0, 0], [8, 4], [1, 1]], "unreachable", r"goal 1 at \(8, 4\) cannot be reached from goal\(s\) 0, 2")
        assert e.other == [0, 2]

    def test_bad_options(self, corridor):
        for kwargs, name in [({"order": "magic"}, "order"), ({"planner": "rrt"}, "planner"), ({"seed": -1}, "seed"),
                             ({"robots": -1}, "robots"), ({"objective": "fast", "robots": 2}, "objective"), ({"clearance": -1}, "clearance"), ({"mode": "x"}, "mode")]:
            with pytest.raises(multigoal.InvalidParameterError) as info:
                multigoal.plan(corridor, [[0, 0], [8, 4]], **kwargs)
            assert info.value.name == name


def test_random_goals_too_many(corridor):
    with pytest.raises(multigoal.InvalidParameterError, match="cannot place 100 distinct goals"):
        multigoal.random_goals(corridor, 100)


def test_map_size_limit():
    with pytest.raises(multigoal.MapSizeError, match="raise max_cells") as info:
        multigoal.OccupancyGrid(np.zeros((100, 100), bool), max_cells=5000)
    assert (info.value.width, info.value.height, info.value.limit) == (100, 100, 5000)
    with pytest.raises(multigoal.MapSizeError, match="empty"):
        multigoal.OccupancyGrid(np.zeros((0, 5), bool))
    with pytest.raises(multigoal.MapFormatError, match="2-D"):
        multigoal.OccupancyGrid(np.zeros(5, bool))
    assert multigoal.OccupancyGrid(np.zeros((2, 2)), max_cells=4).width == 2
