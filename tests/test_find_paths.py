"""The batch API ``find_paths`` and the fast paths of ``find_path`` and ``plan``: the same results
as the calls one by one and as the plan file reader, the same errors, options converted once."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import multigoal
from multigoal import InvalidParameterError, InvalidPointError, api
from multigoal.plan import Plan, RobotPlan

from conftest import shared_file


def _random_grid(seed: int, side: int = 40, density: float = 0.25) -> multigoal.OccupancyGrid:
    rng = np.random.default_rng(seed)
    return multigoal.OccupancyGrid(rng.random((side, side)) < density)


def _free_pairs(grid: multigoal.OccupancyGrid, count: int, seed: int, clearance: float = 0.5) -> np.ndarray:
    ys, xs = np.nonzero(grid.free_cells(clearance))
    rng = np.random.default_rng(seed)
    pick = rng.integers(0, len(xs), size=(count, 2))
    return np.stack([xs[pick[:, 0]], ys[pick[:, 0]], xs[pick[:, 1]], ys[pick[:, 1]]], axis=1).astype(np.int64)


def _same(batch: multigoal.PathResult, one: multigoal.PathResult) -> None:
    assert type(batch) is type(one) is multigoal.PathResult
    assert batch.status == one.status and batch.reason == one.reason and batch.message == one.message
    assert batch.planner == one.planner
    assert (math.isnan(batch.length) and math.isnan(one.length)) or batch.length == one.length
    assert np.array_equal(batch.path, one.path)
    assert (batch.initial_path is None) == (one.initial_path is None)


@pytest.mark.parametrize("options", [{}, {"planner": "theta"}, {"planner": "bnm", "enhance": "pem"},
                                     {"planner": "astar", "enhance": "pem", "clearance": 0.0}])
def test_find_paths_equal_find_path_one_by_one_on_a_random_grid(options):
    grid = _random_grid(3)
    pairs = _free_pairs(grid, 60, seed=4, clearance=options.get("clearance", 0.5))
    results = multigoal.find_paths(grid, pairs, **options)
    assert len(results) == len(pairs)
    statuses = set()
    for row, got in zip(pairs.tolist(), results, strict=True):
        _same(got, multigoal.find_path(grid, row[:2], row[2:], **options))
        statuses.add(str(got.status))
    assert "ok" in statuses


def test_find_paths_on_a_movingai_map():
    grid = multigoal.OccupancyGrid.load(shared_file("movingai", "maps", "den312d.map"))
    pairs = _free_pairs(grid, 80, seed=5)
    results = multigoal.find_paths(grid, pairs)
    for row, got in zip(pairs.tolist(), results, strict=True):
        _same(got, multigoal.find_path(grid, tuple(row[:2]), tuple(row[2:])))


def test_pairs_as_a_list_of_start_goal_pairs_and_as_rows(corridor):
    as_pairs = multigoal.find_paths(corridor, [((0, 0), (8, 4)), ((0, 0), (2, 0))])
    as_rows = multigoal.find_paths(corridor, [[0, 0, 8, 4], [0, 0, 2, 0]])
    as_floats = multigoal.find_paths(corridor, np.array([[0.0, 0, 8, 4], [0, 0, 2, 0]]))
    for a, b, c in zip(as_pairs, as_rows, as_floats, strict=True):
        _same(a, b)
        _same(a, c)
    assert [r.length for r in as_pairs] == [multigoal.find_path(corridor, (0, 0), (8, 4)).length, 2.0]


def test_a_failed_query_is_reported_in_its_result_and_the_others_kept():
    walled = multigoal.OccupancyGrid.from_array(np.array([[0, 0, 1, 0, 0]] * 3, dtype=bool))
    results = multigoal.find_paths(walled, [((0, 0), (1, 2)), ((0, 0), (4, 0)), ((3, 0), (4, 2))], clearance=0.0)
    assert [str(r.status) for r in results] == ["ok", "failed", "ok"]
    failed = results[1]
    assert failed.reason == "no_path" and len(failed.path) == 0 and math.isnan(failed.length)
    _same(failed, multigoal.find_path(walled, (0, 0), (4, 0), clearance=0.0))


def test_empty_input_gives_no_results(corridor):
    assert multigoal.find_paths(corridor, []) == []
    assert multigoal.find_paths(corridor, np.zeros((0, 4), dtype=np.int64)) == []


@pytest.mark.parametrize("pairs, role, reason, index", [
    ([((0, 0), (1, 1)), ((0, 0), (9, 0))], "goal", "off_map", 1),
    ([((0, 0), (1, 1)), ((1, 1), (0, 0)), ((0, 2), (0, 0))], "start", "obstacle", 2),
    ([((-1, 0), (1, 1))], "start", "off_map", 0),
])
def test_a_bad_pair_is_named_by_its_index(corridor, pairs, role, reason, index):
    with pytest.raises(InvalidPointError) as info:
        multigoal.find_paths(corridor, pairs)
    err = info.value
    assert (err.role, err.reason, err.index) == (role, reason, index)
    assert str(err).startswith(f"pair {index}: {role} point ")
    # the rest of the message is the one find_path gives for that point
    start, goal = pairs[index]
    with pytest.raises(InvalidPointError) as single:
        multigoal.find_path(corridor, start, goal)
    assert str(err) == f"pair {index}: {single.value}"


@pytest.mark.parametrize("pairs, text", [
    ([[0, 0, 1]], "pairs must be an (n, 4) array"),
    ("nope", "pairs must be an (n, 4) array"),
    ([[0, 0, 1, 1], [0, 0.5, 1, 1]], "pair 1 must be two cells with integer coordinates"),
    ([[0, 0, 1, 1], [0, 0, float("nan"), 1]], "pair 1 must be two cells with integer coordinates"),
    ([[0, 0, 1e300, 1]], "pair 0 [0.0, 0.0, 1e+300, 1.0] is off every map"),
])
def test_malformed_pairs_are_parameter_errors(corridor, pairs, text):
    with pytest.raises(InvalidParameterError, match=None) as info:
        multigoal.find_paths(corridor, pairs)
    assert text in str(info.value) and info.value.name == "pairs"


def test_find_paths_options_are_checked_as_find_path_checks_them(corridor):
    with pytest.raises(InvalidParameterError) as batch:
        multigoal.find_paths(corridor, [((0, 0), (1, 1))], planner="nope")
    with pytest.raises(InvalidParameterError) as one:
        multigoal.find_path(corridor, (0, 0), (1, 1), planner="nope")
    assert str(batch.value) == str(one.value)


def test_options_are_converted_once_and_keyed_by_type(corridor):
    api._POINT_SETTINGS.clear()
    for _ in range(3):
        multigoal.find_path(corridor, (0, 0), (8, 4), clearance=0.5)
    assert len(api._POINT_SETTINGS) == 1
    multigoal.find_path(corridor, (0, 0), (8, 4), clearance=np.float64(0.5))
    assert len(api._POINT_SETTINGS) == 2
    # a value the table refuses is refused every time, never cached
    for _ in range(2):
        with pytest.raises(InvalidParameterError):
            multigoal.find_path(corridor, (0, 0), (8, 4), exact_time_limit_ms=True)
    assert len(api._POINT_SETTINGS) == 2
    # an unhashable value is converted on each call (and refused here as before)
    with pytest.raises(InvalidParameterError):
        multigoal.find_path(corridor, (0, 0), (8, 4), planner=["astar"])  # type: ignore[arg-type]


def test_cells_given_in_any_form_give_the_same_path(corridor):
    base = multigoal.find_path(corridor, (0, 0), (8, 4))
    for start in ([0, 0], np.array([0, 0]), (np.int64(0), 0), (0.0, 0.0)):
        _same(multigoal.find_path(corridor, start, (8, 4)), base)
    _same(multigoal.find_path(corridor, (True, 0), (8, 4)), multigoal.find_path(corridor, (1, 0), (8, 4)))
    for bad in ((0, 2**62), (0.5, 0), (0, 0, 0), (-2**62, 0)):
        with pytest.raises(InvalidParameterError):
            multigoal.find_path(corridor, bad, (8, 4))


def _plan_dict(p: Plan) -> dict:
    d = p.to_dict()
    d.pop("timings_ms", None)
    return d


@pytest.mark.parametrize("options", [{}, {"planner": "astar", "enhance": "none"}, {"order": "nearest"},
                                     {"planner": "exact", "enhance": "taut", "order": "exact"},
                                     {"time_limit": 10.0, "seed": 3}])
def test_plans_built_by_the_core_equal_the_plan_file_reader(arena, options):
    goals = multigoal.random_goals(arena, 6, seed=2)
    first = multigoal.plan(arena, goals, **options)
    second = multigoal.plan(arena, goals, **options)  # the cached settings
    assert _plan_dict(first) == _plan_dict(second)
    assert first.settings == second.settings and first.settings is not second.settings
    read = Plan.from_dict(first.to_dict()) if hasattr(Plan, "from_dict") else None
    for robot in first.robots:
        assert type(robot) is RobotPlan
        assert set(vars(robot)) == {f.name for f in dataclasses.fields(RobotPlan)}
        again = RobotPlan.from_dict(robot.to_dict())
        assert again.to_dict() == robot.to_dict()
        for seg, seg_again in zip(robot.segments, again.segments, strict=True):
            assert set(vars(seg)) == {f.name for f in dataclasses.fields(type(seg))}
            assert type(seg.status) is type(seg_again.status) and seg.status == seg_again.status
            assert type(seg.from_[0]) is float and seg.path.dtype == np.float64 and seg.path.flags.c_contiguous
    assert set(vars(first)) == {f.name for f in dataclasses.fields(Plan)}
    assert set(vars(first.map)) == {f.name for f in dataclasses.fields(type(first.map))}
    assert type(first.status) is multigoal.PlanStatus
    if read is not None:
        assert _plan_dict(read) == _plan_dict(first)


def test_path_results_are_complete_frozen_dataclasses(corridor):
    r = multigoal.find_path(corridor, (0, 0), (8, 4), enhance="pem")
    assert set(vars(r)) == {f.name for f in dataclasses.fields(multigoal.PathResult)}
    assert type(r.status) is multigoal.SegmentStatus and r.initial_path is not None
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.length = 1.0  # type: ignore[misc]
    assert r == dataclasses.replace(r)


def test_the_cached_tour_settings_are_those_of_the_first_call(arena):
    goals = multigoal.random_goals(arena, 4, seed=1)
    api._TOURS.clear()
    a = multigoal.plan(arena, goals, planner="astar", seed=1)
    b = multigoal.plan(arena, goals, planner="astar", seed=1)
    assert a.settings == b.settings and len(api._TOURS) == 1
    with pytest.raises(InvalidParameterError, match="invalid seed"):  # equal to 1 as a key, refused as a seed
        multigoal.plan(arena, goals, planner="astar", seed=True)
    b.settings["seed"] = 99  # a plan's settings are its own
    assert multigoal.plan(arena, goals, planner="astar", seed=1).settings["seed"] == 1
