"""Fleets that prioritised planning alone cannot separate, through the Python API: the
independent fleet checker is the oracle, and every robot must be planned. (Junctions, corridor
deadlocks and infeasible swaps are tested in the core: crates/multigoal-core/tests/
fleet_deadlocks.rs.)"""

from __future__ import annotations

import multigoal

RING = [".....", ".@@@.", ".@@@.", ".@@@.", "....."]


def _grid(rows):
    return multigoal.OccupancyGrid([[ch == "@" for ch in r] for r in rows])


def _solved(grid, plan):
    report = multigoal.check_fleet(grid, plan)
    assert report.valid, [str(p) for p in report.problems]
    failed = [s.message for r in plan.robots for s in r.segments if s.status == "failed"]
    assert plan.status == "ok", failed


def test_four_robots_rotate_round_a_ring():
    grid = _grid(RING)
    for seed in range(3):
        plan = multigoal.plan(grid, [[2, 0], [4, 2], [2, 4], [0, 2]], starts=[[0, 0], [4, 0], [4, 4], [0, 4]],
                              mode="visit-all", seed=seed)
        _solved(grid, plan)
        assert all(sorted(r.tour) == [0, 1, 2, 3] for r in plan.robots)


def test_a_reversed_tour_is_said_in_the_plan_file(tmp_path):
    grid = _grid(RING)
    plan = multigoal.plan(grid, [[2, 0], [4, 2], [2, 4], [0, 2]], starts=[[0, 0], [4, 0], [4, 4], [0, 4]],
                          mode="visit-all", seed=0)
    flags = [r.reordered for r in plan.robots]
    assert any(flags) and not all(flags)  # on this ring some robots must run their tour the other way
    back = multigoal.Plan.from_json(plan.to_json(tmp_path / "plan.json"))
    assert [r.reordered for r in back.robots] == flags
    assert all(("reordered" in r) == f for r, f in zip(back.to_dict()["robots"], flags, strict=True))
