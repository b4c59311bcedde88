"""Delay-tolerant fleets: random small fleets, planned and executed with random delays by their
dependency graph, pass the independent fleet checker at the robot's top speed and visit every
goal."""

from __future__ import annotations

import numpy as np
from hypothesis import assume, given, settings, strategies as st

import multigoal
from conftest import shared_file
from multigoal.execution import Delays, RobotModel, execute

#: A robot 1 cm across on a 1 cm grid: radius 0.5 cells, the plans' default; 10 cm/s.
SMALL = RobotModel("custom", wheel_radius=0.01, axle_length=0.02, max_wheel_speed=10.0, radius=0.005)


@st.composite
def fleets(draw):
    w, h = draw(st.integers(7, 14)), draw(st.integers(7, 14))
    blocked = np.random.default_rng(draw(st.integers(0, 2**32 - 1))).random((h, w)) < draw(st.sampled_from([0, 0.1]))
    grid = multigoal.OccupancyGrid(blocked)
    _, sizes = grid.components(0.5)
    assume(sizes and max(sizes) >= 16)
    goals = multigoal.random_goals(grid, draw(st.integers(2, 5)), seed=draw(st.integers(0, 999)))
    return grid, goals, draw(st.integers(2, 4)), draw(st.sampled_from(["visit-all", "split"])), draw(st.integers(0, 99))


@settings(max_examples=200, deadline=None)
@given(fleets(), st.integers(0, 2**32 - 1), st.sampled_from([0.5, 3.0, 20.0]))
def test_delayed_fleets_stay_apart_and_visit_every_goal(case, seed, max_s):
    grid, goals, robots, mode, plan_seed = case
    try:
        plan = multigoal.plan(grid, goals, robots=robots, mode=mode, seed=plan_seed)
    except multigoal.InvalidParameterError as exc:  # no room for the default starts
        assume("cannot place" not in str(exc))
        raise
    assume(plan.status == "ok")
    run = execute(grid, plan, robot=SMALL, delays=Delays(seed, max_s), resolution=0.01)
    v_max = SMALL.max_linear_speed / 0.01
    assert run.plan.execution["max_linear_speed"] == v_max
    report = multigoal.check_fleet(grid, run.plan, v_max=v_max)
    assert report.valid, [str(p) for p in report.problems]
    visited = {s.to_goal for r in run.plan.robots for s in r.segments if s.to_goal is not None}
    assert visited == set(range(len(goals)))
    assert multigoal.check(grid, run.plan).valid


def test_a_long_fleet_with_cycles_stays_apart_under_delays():
    """20 robots visiting every goal of a 256x256 city map: their routes close dozens of cycles,
    halved together, and the dependencies keep them apart whatever the delays."""
    grid = multigoal.OccupancyGrid.load(shared_file("movingai", "maps", "Berlin_1_256.map"))
    plan = multigoal.plan(grid, multigoal.random_goals(grid, 5, seed=1), robots=20, mode="visit-all", seed=1)
    assert plan.status == "ok"
    v_max = SMALL.max_linear_speed / 0.01
    for seed, max_s in [(1, 3.0), (2, 20.0)]:
        run = execute(grid, plan, robot=SMALL, delays=Delays(seed, max_s), resolution=0.01)
        assert run.halvings > 0
        report = multigoal.check_fleet(grid, run.plan, v_max=v_max)
        assert report.valid, [str(p) for p in report.problems]
