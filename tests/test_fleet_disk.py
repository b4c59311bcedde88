"""A fleet robot is a disk: its centre keeps max(clearance, robot_radius) from every obstacle,
and the checker enforces it (it used to check the clearance only, so disks of radius 1 could
overlap walls in plans it called valid)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

import multigoal
from multigoal import InvalidGoalError, OccupancyGrid

from geometry_oracle import segment_free


def _room() -> OccupancyGrid:
    blocked = np.zeros((16, 16), dtype=bool)
    blocked[7, 2:8] = True  # a wall with a wide passage at the right
    return OccupancyGrid.from_array(blocked)


@pytest.mark.parametrize("mode", ["visit-all", "split"])
@pytest.mark.parametrize("radius", [1.0, 1.5])
def test_disks_keep_their_radius_from_walls(mode, radius):
    grid = _room()
    goals = [(3, 3), (12, 3), (3, 12), (12, 12)]
    plan = multigoal.plan(grid, goals, robots=2, mode=mode, robot_radius=radius, seed=1)
    assert plan.settings["robot_radius"] == radius and plan.settings["clearance"] == 0.5
    assert plan.status == "ok"
    for robot in plan.robots:
        xy = robot.trajectory[:, 1:]
        for a, b in itertools.pairwise(xy):
            assert segment_free(grid.blocked, radius, tuple(a), tuple(b)), (robot.id, a, b)
    assert multigoal.check_fleet(grid, plan).valid


def test_the_checker_refuses_disks_that_touch_walls():
    grid = _room()
    plan = multigoal.plan(grid, [(3, 3), (12, 3), (3, 12)], robots=2, mode="split", seed=2)
    assert multigoal.check_fleet(grid, plan).valid  # radius 0.5 = clearance
    # the same trajectories claimed for disks of radius 2: they pass within 2 of the wall
    plan.settings["robot_radius"] = 2.0
    report = multigoal.check_fleet(grid, plan)
    assert not report.valid
    assert any(p.kind == "collision" and "closer than 2" in p.message for p in report.problems)


def test_a_goal_a_disk_cannot_reach_is_refused():
    grid = _room()
    with pytest.raises(InvalidGoalError, match=r"goal 0 at \(1, 1\) is closer than the robot radius 2.0") as exc:
        multigoal.plan(grid, [(1, 1), (12, 12)], robots=2, robot_radius=2.0)
    assert exc.value.reason == "too_close" and exc.value.index == 0
    with pytest.raises(multigoal.InvalidPointError, match=r"start point \(1, 12\) is closer than the robot radius"):
        multigoal.plan(grid, [(4, 4), (12, 12)], starts=[(1, 12), (12, 3)], robot_radius=2.0)
