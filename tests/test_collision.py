"""The exact collision model: accelerated segment test equals a brute force over all cells."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, strategies as st

import multigoal
from geometry_oracle import segment_free as oracle_free


@st.composite
def maps_and_segments(draw):
    w = draw(st.integers(1, 14))
    h = draw(st.integers(1, 14))
    density = draw(st.sampled_from([0.0, 0.1, 0.3, 0.6]))
    seed = draw(st.integers(0, 2**32 - 1))
    blocked = np.random.default_rng(seed).random((h, w)) < density
    coord = st.floats(-1.5, max(w, h) + 0.5, allow_nan=False)
    a = (draw(coord), draw(coord))
    # half the time, integer cell centres: the moves planners actually make
    if draw(st.booleans()):
        a = (float(round(a[0])), float(round(a[1])))
        b = (a[0] + draw(st.integers(-3, 3)), a[1] + draw(st.integers(-3, 3)))
    else:
        b = (draw(coord), draw(coord))
    clearance = draw(st.sampled_from([0.0, 0.25, 0.5, 0.5, 0.7071067811865476, 1.0, 1.5]))
    return blocked, clearance, a, b


@given(maps_and_segments())
def test_segment_check_equals_brute_force(case):
    blocked, clearance, a, b = case
    assume(clearance <= max(blocked.shape))  # larger clearances are refused as absurd
    grid = multigoal.OccupancyGrid(blocked)
    assert grid.segment_free(a, b, clearance) == oracle_free(blocked, clearance, a, b)


def test_corner_cutting_rule():
    grid = multigoal.OccupancyGrid([[False, False], [True, False]])
    assert not grid.segment_free((0, 0), (1, 1), 0.5)  # diagonal past a blocked corner
    assert grid.segment_free((0, 0), (1, 0), 0.5)      # along the wall, exactly 0.5 away
    assert grid.segment_free((0, 0), (1, 1), 0.0)      # touching is allowed at clearance 0


def test_edge_between_two_blocked_cells_is_inside_the_wall():
    grid = multigoal.OccupancyGrid([[False, False, False], [True, True, False], [False, False, False]])
    assert not grid.segment_free((0.5, 0.6), (0.5, 1.4), 0.0)
    assert grid.segment_free((0.0, 0.5), (1.5, 0.5), 0.0)


def test_pinch_point_is_not_a_passage():
    grid = multigoal.OccupancyGrid([[False, True], [True, False]])
    assert not grid.segment_free((0, 0), (1, 1), 0.0)


def test_border_counts_as_obstacle():
    grid = multigoal.OccupancyGrid(np.zeros((3, 3), bool))
    assert grid.segment_free((0, 0), (2, 0), 0.5)
    assert not grid.segment_free((0, 0), (2, 0), 0.6)
    assert not grid.segment_free((-1, 0), (1, 0), 0.0)


@pytest.mark.parametrize("bad", [-0.5, float("nan"), float("inf"), 1e9])
def test_bad_clearance(bad):
    grid = multigoal.OccupancyGrid(np.zeros((3, 3), bool))
    with pytest.raises(multigoal.InvalidParameterError, match="clearance") as info:
        grid.model(bad)
    assert info.value.name == "clearance"
    assert isinstance(info.value, ValueError)
