"""The paper's workspaces: exact sizes and obstacle counts, connected, reproducible."""

from __future__ import annotations

import numpy as np
import pytest

import multigoal
import multigoal.data
from multigoal.environments import PAPER_ENVIRONMENTS, TABLE2_SCENARIOS, generate_block_map, table2_goals

COUNTS = {"paper-env1.map": (109, 67, 1682), "paper-env2.map": (109, 67, 1060), "paper-env3.map": (109, 67, 956),
          "paper-48x44.map": (44, 48, 304)}


@pytest.mark.parametrize("name", sorted(COUNTS))
def test_bundled_map_matches_the_paper_and_the_generator(name):
    grid = multigoal.data.load(name)
    assert (grid.width, grid.height, grid.blocked_count) == COUNTS[name]
    info = grid.info(0.5)
    assert info["components"] == 1 and info["free_at_clearance"] == grid.width * grid.height - grid.blocked_count
    assert np.array_equal(generate_block_map(PAPER_ENVIRONMENTS[name]), grid.blocked)


def test_table2_goals_are_free_and_one_based():
    grid = multigoal.data.load("paper-48x44.map")
    assert table2_goals("first").tolist() == [[13, 4], [36, 19], [28, 40], [18, 22]]
    for scenario in TABLE2_SCENARIOS:
        plan = multigoal.plan(grid, table2_goals(scenario))
        assert plan.status == "ok" and multigoal.check(grid, plan).valid
