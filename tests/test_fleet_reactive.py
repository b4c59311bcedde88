"""The reactive fleet method (the paper's Section 5.2): robots step with their BNM and turn
aside from each other; every plan must pass the independent continuous-time checker."""

from __future__ import annotations

import numpy as np
import pytest

import multigoal
import multigoal.data
from multigoal.environments import TABLE2_SCENARIOS, table2_goals

HARD = {"conflict", "collision", "speed", "time", "length", "gap"}


@pytest.fixture(scope="module")
def paper_grid():
    grid = multigoal.data.load("paper-48x44.map")
    grid.model(0.5)
    return grid


def _assert_valid(grid, plan):
    report = multigoal.check(grid, plan, fleet=True)
    hard = [str(p) for p in report.problems if p.kind in HARD]
    assert not hard, hard
    if plan.status == "ok":
        assert report.valid, [str(p) for p in report.problems]
    else:
        failed = [s for r in plan.robots for s in r.segments if s.status == "failed"]
        assert failed and all("robot" in s.message or "not planned" in s.message for s in failed)


@pytest.mark.parametrize("scenario", list(TABLE2_SCENARIOS))
@pytest.mark.parametrize("robots", range(1, 7))
def test_table2_scenarios_are_valid(paper_grid, scenario, robots):
    plan = multigoal.plan(paper_grid, table2_goals(scenario), robots=robots, mode="visit-all", seed=robots,
                          fleet=True, fleet_method="reactive")
    _assert_valid(paper_grid, plan)
    assert plan.settings.get("fleet_method") == "reactive"
    assert all(s.planner == "reactive" for r in plan.robots for s in r.segments if s.status == "ok")
    if robots <= 3:
        assert plan.status == "ok"


def test_table2_success_rate(paper_grid):
    ok = tried = 0
    for scenario in TABLE2_SCENARIOS:
        for robots in range(2, 7):
            for seed in range(3):
                plan = multigoal.plan(paper_grid, table2_goals(scenario), robots=robots, mode="visit-all",
                                      seed=seed, fleet_method="reactive")
                tried += 1
                ok += plan.status == "ok"
    assert ok >= 0.8 * tried, f"{ok} of {tried}"


def test_head_on_robots_turn_aside():
    grid = multigoal.OccupancyGrid(np.zeros((7, 12), bool))
    # both go right first, then all the way left: they meet head-on in row 3
    plan = multigoal.plan(grid, [[11, 3], [0, 3]], starts=[[1, 3], [10, 3]], mode="visit-all", order="given",
                          fleet_method="reactive", enhance="none")
    _assert_valid(grid, plan)
    assert plan.status == "ok"
    assert any(np.any(r.trajectory[:, 2] != 3) for r in plan.robots)


def test_split_mode_and_time_limit(paper_grid):
    goals = multigoal.random_goals(paper_grid, 12, seed=3)
    plan = multigoal.plan(paper_grid, goals, robots=4, mode="split", fleet_method="reactive", seed=1)
    _assert_valid(paper_grid, plan)
    assert plan.status == "ok"
    plan = multigoal.plan(paper_grid, goals, robots=4, mode="split", fleet_method="reactive", time_limit=1e-9)
    _assert_valid(paper_grid, plan)


def test_random_fleets_never_conflict():
    """Random maps, 2-6 robots, both modes, radii 0.5-0.7, some runs cut short by a time limit:
    a reactive plan may leave robots blocked (reported), never in conflict."""
    rng = np.random.default_rng(11)
    tried = ok = 0
    for k in range(200):
        w, h = int(rng.integers(6, 20)), int(rng.integers(6, 20))
        grid = multigoal.OccupancyGrid(rng.random((h, w)) < rng.choice([0, 0.1, 0.2]))
        _, sizes = grid.components(0.5)
        if not sizes or max(sizes) < 12:
            continue
        goals = multigoal.random_goals(grid, int(rng.integers(1, 7)), seed=k)
        try:
            plan = multigoal.plan(grid, goals, robots=int(rng.integers(2, 7)), mode=["visit-all", "split"][k % 2],
                                  seed=k, open_tours=k % 4 == 1, fleet_method="reactive",
                                  robot_radius=[None, 0.5, 0.7][k % 3], time_limit=0.002 if k % 9 == 4 else None)
        except (multigoal.InvalidParameterError, multigoal.InvalidGoalError):
            continue  # no room for the default starts, or a goal too near a wall for the radius
        tried += 1
        ok += plan.status == "ok"
        _assert_valid(grid, plan)
    assert tried >= 100
    assert ok >= 0.8 * tried, f"{ok} of {tried}"
