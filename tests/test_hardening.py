"""Regression tests of the hardening findings in the planners and the checker: tiny clearances,
absurd robot counts, the fleet radius at clearance 0, open tours in visit-all mode."""

from __future__ import annotations

import numpy as np
import pytest

import multigoal
from multigoal import OccupancyGrid
from multigoal.cli import main
from multigoal.exceptions import InvalidGoalError, InvalidParameterError

from geometry_oracle import segment_free
import itertools

#: 7 columns x 5 rows, column 3 blocked from top to bottom: no way from the left to the right.
WALL = np.zeros((5, 7), dtype=bool)
WALL[:, 3] = True
PLANNERS = ("astar", "theta", "exact", "bnm")
TINY = (1e-300, 1e-12, 1e-9, 1e-7, 0.99e-6)


@pytest.fixture
def wall() -> OccupancyGrid:
    return OccupancyGrid.from_array(WALL)


@pytest.mark.parametrize("clearance", TINY)
def test_clearances_below_the_minimum_are_refused_everywhere(wall, clearance):
    for call in (lambda: multigoal.find_path(wall, (0, 2), (6, 2), clearance=clearance),
                 lambda: multigoal.plan(wall, [(0, 2), (6, 2)], clearance=clearance),
                 lambda: multigoal.random_goals(wall, 3, clearance=clearance),
                 lambda: wall.info(clearance),
                 lambda: wall.free_cells(clearance)):
        with pytest.raises(InvalidParameterError, match="at least 1e-6 cells") as exc:
            call()
        assert exc.value.name == "clearance"


@pytest.mark.parametrize("planner", PLANNERS)
@pytest.mark.parametrize("clearance", (1e-6, 1e-3))
def test_the_smallest_clearances_keep_the_wall_closed(wall, planner, clearance):
    result = multigoal.find_path(wall, (0, 2), (6, 2), planner=planner, clearance=clearance)
    assert result.status == "failed" and len(result.path) == 0
    with pytest.raises(InvalidGoalError, match="cannot be reached") as exc:
        multigoal.plan(wall, [(0, 2), (6, 2)], planner=planner, clearance=clearance, fallback="none")
    assert exc.value.reason == "unreachable"


@pytest.mark.parametrize("clearance", (1e-6, 1e-3))
def test_free_cells_and_random_goals_stay_out_of_obstacles(wall, clearance):
    free = wall.free_cells(clearance)
    assert not free[WALL].any() and free[~WALL].all()
    info = wall.info(clearance)
    assert info["free_at_clearance"] == 30 and info["components"] == 2
    for seed in range(20):
        goals = multigoal.random_goals(wall, 10, clearance=clearance, seed=seed)
        assert not WALL[goals[:, 1], goals[:, 0]].any()


def test_the_checker_is_not_fooled_by_a_plan_claiming_a_tiny_clearance(wall):
    """A plan made on an open map, then claimed at clearance 1e-9 on the walled map."""
    open_map = OccupancyGrid.from_array(np.zeros_like(WALL))
    plan = multigoal.plan(open_map, [(0, 2), (6, 2)], planner="astar", enhance="none", clearance=0.5)
    assert multigoal.check(open_map, plan).valid
    for clearance in TINY + (1e-6,):
        plan.settings["clearance"] = clearance
        report = multigoal.check(wall, plan)
        assert not report.valid and any(p.kind == "collision" for p in report.problems), clearance
    # the oracle of the tests agrees
    assert not segment_free(WALL, 1e-9, (0.0, 2.0), (6.0, 2.0))


def test_cli_refuses_a_tiny_clearance_with_one_line(tmp_path, capsys):
    path = tmp_path / "wall.npy"
    np.save(path, WALL.astype(np.uint8))
    for argv in (["path", str(path), "--from", "0,2", "--to", "6,2", "--clearance", "1e-9"],
                 ["info", str(path), "--clearance", "1e-9"],
                 ["plan", str(path), "--random-goals", "3", "--clearance", "1e-9", "--out", str(tmp_path)]):
        code = main(argv)
        _, err = capsys.readouterr()
        assert code == 2 and err.count("\n") == 1 and "clearance" in err, (argv, err)


def test_an_impossible_robot_count_is_refused(tmp_path):
    grid = OccupancyGrid.from_array(np.zeros((64, 64), dtype=bool))
    with pytest.raises(InvalidParameterError, match="1000000 robots and 2 goals exceed the limit of 20000"):
        multigoal.plan(grid, [(0, 0), (5, 5)], robots=10**6, mode="split")
    with pytest.raises(InvalidParameterError, match="cannot place 5000 distinct robot starts"):
        multigoal.plan(grid, [(0, 0), (5, 5)], robots=5000, mode="split")
    for robots in (2**32 + 1, 10**30, -1):
        with pytest.raises(InvalidParameterError, match=r"invalid robots: .* \(must be a whole number from 1 to"):
            multigoal.plan(grid, [(0, 0), (5, 5)], robots=robots)
    with pytest.raises(InvalidParameterError, match="count must be an integer"):
        multigoal.random_goals(grid, 10**30)


def test_a_fleet_at_clearance_zero_gets_a_radius_of_half_a_cell():
    grid = OccupancyGrid.from_array(np.zeros((8, 8), dtype=bool))
    plan = multigoal.plan(grid, [(1, 1), (6, 6), (1, 6)], robots=2, clearance=0.0, seed=1)
    assert plan.status == "ok" and plan.settings["robot_radius"] == 0.5
    assert multigoal.check_fleet(grid, plan).valid
    for radius in (0.0, -1.0, float("nan"), float("inf")):
        with pytest.raises(InvalidParameterError, match=r"invalid robot_radius: .*must be a finite number, above 0"):
            multigoal.plan(grid, [(1, 1), (6, 6)], robots=2, clearance=0.0, robot_radius=radius)


def test_open_tours_are_refused_in_visit_all_mode():
    grid = OccupancyGrid.from_array(np.zeros((8, 8), dtype=bool))
    with pytest.raises(InvalidParameterError, match="open tours apply to split mode only") as exc:
        multigoal.plan(grid, [(1, 1), (6, 6)], robots=2, open_tours=True)
    assert exc.value.name == "open_tours"
    plan = multigoal.plan(grid, [(1, 1), (6, 6), (1, 6)], robots=2, mode="split", open_tours=True, seed=2)
    assert plan.status == "ok" and plan.settings["open"] is True
    for robot in plan.robots:  # open routes end at their last goal
        if robot.tour:
            assert tuple(robot.segments[-1].path[-1]) == tuple(plan.goals[robot.tour[-1]])


def test_more_goals_than_the_distance_matrix_may_hold_are_refused():
    grid = OccupancyGrid.from_array(np.zeros((150, 150), dtype=bool))
    goals = np.argwhere(np.ones((150, 150), dtype=bool))[:, ::-1][:20001]
    with pytest.raises(InvalidGoalError, match="20001 goals exceed the limit of 20000 goals") as exc:
        multigoal.plan(grid, goals)
    assert exc.value.reason == "too_many" and exc.value.other == (20001, 20000)
    with pytest.raises(InvalidGoalError, match="exceed the limit of 20000 goals"):
        multigoal.order_goals(np.random.default_rng(0).random((20001, 2)))
    with pytest.raises(InvalidParameterError, match="exceed the limit of 20000 starts and goals together"):
        multigoal.plan(grid, goals[:2], starts=goals[2:20001], mode="split")


@pytest.mark.parametrize("point", [(2**70, 1), (1, -(2**64)), "ab", None, [1] * 1000, (1.5, 2)])
def test_a_query_point_beyond_any_map_is_a_clear_error(point):
    grid = OccupancyGrid.from_array(np.zeros((5, 5), dtype=bool))
    with pytest.raises(InvalidParameterError) as exc:
        multigoal.find_path(grid, (1, 1), point)
    assert exc.value.name == "goal" and len(str(exc.value)) < 200


def test_starts_that_cannot_be_spaced_say_why():
    grid = OccupancyGrid.from_array(np.zeros((20, 20), dtype=bool))
    with pytest.raises(InvalidParameterError, match="robot starts fit pairwise 2 x robot radius") as exc:
        multigoal.plan(grid, [(5, 5), (9, 9)], robots=20, robot_radius=4)
    assert exc.value.name == "robots"
    # a robot is a disk that keeps its radius from the border: one of 1e6 cells fits nowhere
    with pytest.raises(InvalidParameterError, match="does not fit the 20x20 map") as exc:
        multigoal.plan(grid, [(1, 1), (5, 5)], robots=2, robot_radius=1e6)
    assert exc.value.name == "robot_radius"


def test_a_path_of_one_point_has_length_plus_zero():
    grid = OccupancyGrid.from_array(np.zeros((5, 5), dtype=bool))
    result = multigoal.find_path(grid, (1, 1), (1, 1))
    assert result.length == 0.0 and np.copysign(1.0, result.length) == 1.0


@pytest.mark.parametrize("kwargs", [{"order": "best"}, {"robots": 2, "mode": "split"}])
def test_time_limits_beyond_a_day_are_refused_by_name(kwargs):
    # they used to panic in the core's clock arithmetic; the options table bounds them to a day
    grid = OccupancyGrid.from_array(np.zeros((12, 12), dtype=bool))
    with pytest.raises(InvalidParameterError, match=r"best_time_limit_ms: 1e300 .*at most 86400000") as exc:
        multigoal.plan(grid, [(1, 1), (5, 5), (9, 9), (2, 8)], best_time_limit_ms=1e300, seed=1, **kwargs)
    assert exc.value.name == "best_time_limit_ms" and exc.value.value == 1e300
    plan = multigoal.plan(grid, [(1, 1), (5, 5), (9, 9), (2, 8)], best_time_limit_ms=86_400_000, seed=1, **kwargs)
    assert plan.status == "ok"


def test_huge_numbers_in_messages_stay_short():
    grid = OccupancyGrid.from_array(np.zeros((5, 5), dtype=bool))
    with pytest.raises(InvalidParameterError, match=r"1e300 \(must be a finite number") as exc:
        multigoal.find_path(grid, (1, 1), (1, 2), clearance=1e300)
    assert len(str(exc.value)) < 120


#: A maze found by the stress campaign (clearance 0, planner exact, visit-all): the guide of
#: each leg was the exact path rounded to cells, which jumped through blocked cells.
MAZE = ["@@@@@@@@@@@@@@@@@@@@@", "@.................@.@", "@@@.@.@.@@@@@@@@@.@.@", "@...@.@.........@...@",
        "@.@.@.@@@.@@@.@.@@@.@", "@...@...@.......@...@", "@.@.@..@@.@@@@@@@.@@@", "@.@.......@.........@",
        "@@@@@@@@@@@@@@@@@@@@@"]


def _grid(rows):
    return OccupancyGrid.from_array(_blocked(rows))


@pytest.mark.parametrize("planner", PLANNERS)
@pytest.mark.parametrize("clearance", (0.0, 0.5))
def test_visit_all_follows_only_cell_paths_whatever_the_planner(planner, clearance):
    grid = _grid(MAZE)
    goals = [(5, 4), (10, 3), (1, 1), (19, 4), (10, 1), (15, 3), (5, 2)]
    for robots in (1, 2):
        plan = multigoal.plan(grid, goals, planner=planner, enhance="none", clearance=clearance, robots=robots,
                              fleet=True, seed=3, order="exact", distance="geodesic")
        assert multigoal.check_fleet(grid, plan).valid, (planner, robots)


def test_a_fleet_goal_off_the_map_is_named_before_starts_are_drawn():
    grid = OccupancyGrid.from_array(np.zeros((10, 10), dtype=bool))
    with pytest.raises(InvalidGoalError, match="off the map") as exc:
        multigoal.plan(grid, [(0, 10), (3, 3)], robots=2)
    assert exc.value.index == 0 and exc.value.reason == "off_map"


#: Found by the stress campaign: at clearance 1e-6 the taut path bends around corners at
#: exactly the clearance, 1e-15 from it after rounding; the tolerance must cover that.
CORNERS = ["....@...@..@..@..", "..........@......", "....@...@........", "@....@...@.....@.", ".@..@...@..@...@.",
           "@@@@...@@......@@", "@.@@...@.@.@..@.@", "...........@@...@", ".@@...........@@.", ".......@@..@@...@",
           "..@..@@...@..@@@.", "..@..@.......@...", "........@...@@@..", "..@@@...@..@..@@@", "....@.....@......",
           "@@@..@.....@....@"]


@pytest.mark.parametrize("planner,enhance", [("bnm", "taut"), ("exact", "none"), ("theta", "pem")])
def test_paths_bent_at_the_smallest_clearance_check_as_free(planner, enhance):
    grid, blocked = _grid(CORNERS), _blocked(CORNERS)
    goals = multigoal.random_goals(grid, 12, clearance=1e-6, seed=5)
    plan = multigoal.plan(grid, goals, planner=planner, enhance=enhance, clearance=1e-6, order="best")
    assert plan.status == "ok" and multigoal.check(grid, plan).valid
    for s in plan.segments:
        pts = np.asarray(s.path, float)
        assert all(segment_free(blocked, 1e-6, a, b) for a, b in itertools.pairwise(pts))


def _blocked(rows):
    return np.array([[c == "@" for c in r] for r in rows])


def test_bool_maps_with_bytes_other_than_one_are_read_as_blocked():
    raw = np.frombuffer(bytes([2] + [0] * 11), dtype=bool).reshape(3, 4)
    grid = OccupancyGrid(raw)
    assert grid.blocked.view(np.uint8)[0, 0] == 1 and grid.blocked_count == 1
    assert not grid.free_cells(0.0)[0, 0]
