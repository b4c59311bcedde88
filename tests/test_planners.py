"""Reference planners on the shared collision model: Theta*, the exact shortest path, taut
enhancement. Closed-form cases, orderings between planners, exact geometry of every path."""

from __future__ import annotations

import math

import numpy as np
import pytest

import multigoal
from conftest import DATA, shared_file
from geometry_oracle import segment_free as oracle_free
from multigoal.io.goals import load_scen
import itertools


def _grid(rows):
    return multigoal.OccupancyGrid([[ch == "@" for ch in r] for r in rows])


def _assert_free(grid, path, c):
    for p, q in itertools.pairwise(path):
        assert oracle_free(grid.blocked, c, p, q), (p, q)


@pytest.mark.parametrize("c", [0.0, 0.25, 0.5])
def test_exact_around_one_square(c):
    grid = _grid([".......", ".......", "...@...", ".......", "......."])
    r = multigoal.find_path(grid, (0, 2), (6, 2), planner="exact", clearance=c)
    d = math.hypot(2.5, 0.5)
    expect = 2 * math.sqrt(d * d - c * c) + 1.0 + 2 * c * (math.atan(0.5 / 2.5) + math.asin(c / d))
    assert r.status == "ok"
    assert r.optimal_length == pytest.approx(expect, abs=1e-9)
    assert r.length >= r.optimal_length - 1e-12  # the polyline runs outside the arcs
    _assert_free(grid, r.path, c)


def test_exact_corridor_is_straight():
    grid = _grid(["@@@@@@@@@@", "..........", "@@@@@@@@@@"])
    r = multigoal.find_path(grid, (0, 1), (9, 1), planner="exact")
    assert r.path.tolist() == [[0, 1], [9, 1]] and r.optimal_length == 9.0


def test_zero_clearance_bends_at_corners_and_refuses_pinches():
    grid = _grid(["....", ".@..", "...."])
    r = multigoal.find_path(grid, (0, 1), (3, 1), planner="exact", clearance=0.0)
    # touching allowed: (0,1) -> corner (0.5, 0.5) -> corner (1.5, 0.5) -> (3,1)
    expect = math.hypot(0.5, 0.5) + 1.0 + math.hypot(1.5, 0.5)
    assert r.optimal_length == pytest.approx(expect, abs=1e-12)
    pinch = _grid([".@", "@."])
    assert multigoal.find_path(pinch, (0, 0), (1, 1), planner="exact", clearance=0.0).status == "failed"


def _scenario_sample(map_path, scen_path, count):
    problems = load_scen(scen_path)
    return multigoal.OccupancyGrid.load(map_path), problems[:: max(1, len(problems) // count)][:count]


def _compare_planners(grid, problems):
    for p in problems:
        exact = multigoal.find_path(grid, p.start, p.goal, planner="exact")
        assert exact.status == "ok"
        _assert_free(grid, exact.path, 0.5)
        e = exact.optimal_length
        line = math.dist(p.start, p.goal)
        assert e >= line - 1e-9
        for planner, enhance in [("theta", "none"), ("astar", "none"), ("bnm", "pem"), ("astar", "taut")]:
            other = multigoal.find_path(grid, p.start, p.goal, planner=planner, enhance=enhance, fallback="astar")
            assert other.status != "failed"
            _assert_free(grid, other.path, 0.5)
            assert e <= other.best_length + 1e-9, (p.start, p.goal, planner, enhance, e, other.best_length)
        # the 8-connected optimum of the scenario file bounds the exact length from above
        assert e <= p.optimal_length + 5e-4


def test_planner_order_on_arena():
    grid, problems = _scenario_sample(DATA / "movingai" / "arena.map", DATA / "movingai" / "arena.map.scen", 40)
    _compare_planners(grid, problems)


def test_planner_order_on_den312d():
    grid, problems = _scenario_sample(shared_file("movingai", "maps", "den312d.map"),
                                      shared_file("movingai", "scen", "den312d.map.scen"), 40)
    _compare_planners(grid, problems)


def test_taut_enhancement_of_the_paper_pipeline(arena):
    goals = multigoal.random_goals(arena, 8, seed=4)
    taut = multigoal.plan(arena, goals, enhance="taut", seed=4)
    pem = multigoal.plan(arena, goals, enhance="pem", seed=4)
    assert multigoal.check(arena, taut).valid and multigoal.check(arena, pem).valid
    assert taut.robots[0].tour == pem.robots[0].tour
    for s_taut, s_pem in zip(taut.segments, pem.segments, strict=False):
        assert s_taut.optimal_length <= s_pem.length + 1e-9
        assert s_taut.optimal_length <= s_taut.length + 1e-12


def test_exact_timeout_is_a_status():
    rng = np.random.default_rng(0)
    grid = multigoal.OccupancyGrid(rng.random((120, 120)) < 0.3)
    labels, sizes = grid.components(0.5)
    ys, xs = np.nonzero(labels == int(np.argmax(sizes)))
    a, b = (int(xs[0]), int(ys[0])), (int(xs[-1]), int(ys[-1]))
    r = multigoal.find_path(grid, a, b, planner="exact", exact_time_limit_ms=1e-3)
    assert r.status == "failed" and "time limit" in r.message
    rescued = multigoal.find_path(grid, a, b, planner="exact", exact_time_limit_ms=1e-3, fallback="theta")
    assert rescued.status == "fallback" and rescued.planner == "theta"
