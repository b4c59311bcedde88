"""A* on the 8-connected grid: optimal lengths of the MovingAI scenarios, collision-free paths."""

from __future__ import annotations

import math

import numpy as np
import pytest

import multigoal
from conftest import DATA, shared_file
import itertools


def _scenarios(path):
    rows = []
    for line in path.read_text().splitlines()[1:]:
        f = line.split("\t")
        if len(f) >= 9:
            # lengths are printed with 3 to 8 decimals: compare to 1e-4 or the printed precision
            decimals = len(f[8].split(".")[1]) if "." in f[8] else 0
            tol = max(1e-4, 0.5 * 10.0**-decimals + 1e-9)
            rows.append(((int(f[4]), int(f[5])), (int(f[6]), int(f[7])), float(f[8]), tol))
    return rows


def _assert_optimal(grid, scen):
    problems = _scenarios(scen)
    assert problems, f"no problems read from {scen}"
    model = grid.model(0.5)
    for start, goal, optimal, tol in problems:
        result = multigoal.find_path(grid, start, goal)
        assert result.status == "ok", (start, goal)
        assert abs(result.length - optimal) <= tol, (start, goal, result.length, optimal)
        path = result.path
        assert tuple(path[0]) == start and tuple(path[-1]) == goal
        steps = np.abs(np.diff(path, axis=0))
        assert np.all(steps.max(axis=1) == 1), "8-connected unit moves"
        for p, q in itertools.pairwise(path):
            assert model.segment_free(tuple(p), tuple(q))
        assert math.isclose(float(np.hypot(*np.diff(path, axis=0).T).sum()), result.length, rel_tol=1e-12)


def test_arena_scenarios_are_optimal():
    grid = multigoal.OccupancyGrid.load(DATA / "movingai" / "arena.map")
    _assert_optimal(grid, DATA / "movingai" / "arena.map.scen")


def test_den312d_scenarios_are_optimal():
    grid = multigoal.OccupancyGrid.load(shared_file("movingai", "maps", "den312d.map"))
    _assert_optimal(grid, shared_file("movingai", "scen", "den312d.map.scen"))


def test_no_path_is_a_status(corridor):
    blocked = np.array(corridor.blocked)
    blocked[2, 4] = True  # close the gap
    grid = multigoal.OccupancyGrid(blocked)
    result = multigoal.find_path(grid, (0, 0), (8, 4))
    assert result.status == "failed" and "no path" in result.message
    assert len(result.path) == 0


def test_path_through_the_gap(corridor):
    result = multigoal.find_path(corridor, (0, 0), (8, 4))
    assert result.status == "ok"
    assert [4, 2] in result.path.tolist()
    # (0,0) -> (4,1) octile 3 + sqrt 2, straight through (4,2) to (4,3), then 3 + sqrt 2 to (8,4):
    # entering the gap diagonally would cut the corner of a wall cell
    assert result.length == pytest.approx(8 + 2 * math.sqrt(2), abs=1e-12)
    assert [4, 1] in result.path.tolist() and [4, 3] in result.path.tolist()


@pytest.mark.parametrize("start,goal,role,reason,text", [
    ((-1, 0), (8, 4), "start", "off_map", "start point (-1, 0) is off the map"),
    ((0, 0), (0, 2), "goal", "obstacle", "goal point (0, 2) is inside an obstacle"),
    ((0, 0), (9, 0), "goal", "off_map", "goal point (9, 0) is off the map"),
])
def test_bad_endpoints(corridor, start, goal, role, reason, text):
    with pytest.raises(multigoal.InvalidPointError, match=text.replace("(", r"\(").replace(")", r"\)")) as info:
        multigoal.find_path(corridor, start, goal)
    assert (info.value.role, info.value.reason) == (role, reason)
