"""Large goal sets: the GA under a time limit, the note suggesting ``--order best``, and ``best``
on geodesic distances above the full-matrix limit (nearest-goal candidates)."""

from __future__ import annotations

import numpy as np
import pytest

import multigoal
import multigoal.data
from multigoal.cli import GA_NOTE_GOALS, main

ARENA = str(multigoal.data.path("arena.map"))

#: Most goals whose ``best`` order on geodesic distances reads the full matrix (the core's
#: ``GEODESIC_FULL_LIMIT``).
GEODESIC_FULL_LIMIT = 200


def _visits_every_goal_once(plan: multigoal.Plan, n: int) -> None:
    (robot,) = plan.robots
    assert sorted(robot.tour) == list(range(n))
    assert robot.tour[0] == 0
    assert len(robot.segments) == n


def test_ga_stops_at_its_time_budget_with_a_valid_order(arena):
    # Unbounded, the GA's budget for 500 goals is 30,000 generations; the limit ends it, and the
    # plan keeps the best order so far. A stage cut short by its share of the time, with every
    # segment planned, is not a stop of the run: status ok, no `stopped`.
    goals = multigoal.random_goals(arena, 500, seed=3)
    plan = multigoal.plan(arena, goals, order="ga", planner="astar", enhance="none", time_limit=0.3, seed=3)
    _visits_every_goal_once(plan, 500)
    assert plan.status == "ok"
    assert plan.stopped is None
    assert all(s.status != "failed" for s in plan.robots[0].segments)
    assert plan.length == pytest.approx(sum(s.length for s in plan.robots[0].segments))


def _plan_cli(tmp_path, *extra: str) -> int:
    return main(["plan", ARENA, "--planner", "astar", "--enhance", "none", "--time-limit", "0.2",
                 "--out", str(tmp_path), *extra])


def test_cli_suggests_order_best_for_many_goals_with_the_ga(capsys, tmp_path):
    assert _plan_cli(tmp_path, "--random-goals", str(GA_NOTE_GOALS + 1)) == 0
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert err.startswith("multigoal: note: ") and "--order best" in err


@pytest.mark.parametrize("extra", [["--random-goals", str(GA_NOTE_GOALS)],
                                   ["--random-goals", str(GA_NOTE_GOALS + 1), "--order", "best"],
                                   ["--random-goals", str(GA_NOTE_GOALS + 1), "--order", "nearest"]])
def test_no_note_for_few_goals_or_another_order(capsys, tmp_path, extra):
    assert _plan_cli(tmp_path, *extra) == 0
    assert "note" not in capsys.readouterr().err


def test_plan_help_names_the_note(capsys):
    assert main(["plan", "--help"]) == 0
    assert f"more than {GA_NOTE_GOALS} goals" in " ".join(capsys.readouterr().out.split())


def test_best_on_geodesic_candidates_above_the_full_matrix_limit(arena):
    # Above the limit the ordering reads distances to the nearest goals only; the tour still
    # visits every goal once, and its length is that of its planned segments.
    n = GEODESIC_FULL_LIMIT + 50
    goals = multigoal.random_goals(arena, n, seed=1)
    plan = multigoal.plan(arena, goals, order="best", distance="geodesic", planner="astar", enhance="none",
                          seed=1)
    _visits_every_goal_once(plan, n)
    assert plan.status == "ok"
    lengths = [s.length for s in plan.robots[0].segments]
    assert plan.length == pytest.approx(sum(lengths))
    # a good tour on this map: every leg short, none across the map
    assert np.median(lengths) < 5.0

