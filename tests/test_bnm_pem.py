"""The paper's methods through the public API: BNM paths are contiguous and collision-free,
PEM is a free, never longer subsequence of the IFP, failures and fallbacks are statuses."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, strategies as st

import multigoal
from geometry_oracle import segment_free as oracle_free
import itertools


@st.composite
def problems(draw):
    w, h = draw(st.integers(3, 24)), draw(st.integers(3, 24))
    density = draw(st.sampled_from([0.0, 0.1, 0.2, 0.3]))
    blocked = np.random.default_rng(draw(st.integers(0, 2**32 - 1))).random((h, w)) < density
    clearance = draw(st.sampled_from([0.5, 0.5, 0.0, 0.3]))
    grid = multigoal.OccupancyGrid(blocked)
    labels, sizes = grid.components(clearance)
    assume(sizes and max(sizes) >= 2)
    big = int(np.argmax(sizes))
    ys, xs = np.nonzero(labels == big)
    i, j = draw(st.integers(0, len(xs) - 1)), draw(st.integers(0, len(xs) - 1))
    assume(i != j)
    return grid, clearance, (int(xs[i]), int(ys[i])), (int(xs[j]), int(ys[j]))


def _length(path):
    return float(np.hypot(*np.diff(path, axis=0).T).sum()) if len(path) > 1 else 0.0


def _is_subsequence(short, long):
    it = iter(map(tuple, long))
    return all(any(p == q for q in it) for p in map(tuple, short))


@given(problems())
def test_bnm_and_pem_properties(case):
    grid, c, start, goal = case
    r = multigoal.find_path(grid, start, goal, planner="bnm", enhance="pem", clearance=c, fallback="none")
    if r.status == "failed":
        assert len(r.path) == 0 and "bnm failed" in r.message
        return
    ifp, pem = r.initial_path, r.path
    assert tuple(ifp[0]) == start and tuple(ifp[-1]) == goal
    assert np.all(np.abs(np.diff(ifp, axis=0)).max(axis=1) == 1), "IFP moves to boundary nodes"
    for p, q in itertools.pairwise(ifp):
        assert oracle_free(grid.blocked, c, p, q)
    assert _is_subsequence(pem, ifp)
    assert tuple(pem[0]) == start and tuple(pem[-1]) == goal
    for p, q in itertools.pairwise(pem):
        assert oracle_free(grid.blocked, c, p, q)
    assert r.length <= _length(ifp) + 1e-9
    assert r.length == pytest.approx(_length(pem), abs=1e-9)


@given(problems(), st.sampled_from(["ga", "nearest"]), st.integers(0, 1000))
def test_every_paper_plan_passes_the_checker(case, order, seed):
    grid, c, _start, _goal = case
    _labels, sizes = grid.components(c)
    assume(max(sizes) >= 3)
    goals = multigoal.random_goals(grid, min(6, max(sizes)), clearance=c, seed=seed)
    plan = multigoal.plan(grid, goals, order=order, clearance=c, seed=seed)
    assert plan.status == "ok"  # the A* fallback is complete
    report = multigoal.check(grid, plan)
    assert report.valid, [str(p) for p in report.problems]
    for seg in plan.segments:
        assert seg.length <= _length(seg.initial_path) + 1e-9


def test_literal_potential_stalls_in_free_space_and_falls_back():
    grid = multigoal.OccupancyGrid(np.zeros((20, 20), bool))
    stuck = multigoal.find_path(grid, (1, 11), (7, 14), planner="bnm", potential="literal", fallback="none")
    assert stuck.status == "failed" and "(5, 13)" in stuck.message
    paper = multigoal.find_path(grid, (1, 11), (7, 14), planner="bnm", potential="paper", fallback="none")
    assert paper.status == "ok"
    rescued = multigoal.find_path(grid, (1, 11), (7, 14), planner="bnm", potential="literal", fallback="astar")
    assert rescued.status == "fallback" and rescued.planner == "astar" and "re-planned by astar" in rescued.message


def test_fallback_segments_are_marked_and_counted(capsys, tmp_path):
    grid = multigoal.OccupancyGrid(np.zeros((20, 20), bool))
    goals = [[1, 11], [7, 14], [13, 11]]  # the horizontal leg suits even the literal potential
    plan = multigoal.plan(grid, goals, potential="literal")
    assert plan.count("fallback") >= 1 and plan.status == "ok"
    assert multigoal.check(grid, plan).valid
    failed = multigoal.plan(grid, goals, potential="literal", fallback="none")
    assert failed.status == "partial" and failed.count("failed") >= 1
    kept = [s for s in failed.segments if s.status == "ok"]
    assert all(len(s.path) > 0 for s in kept)
    from multigoal.cli import main
    from multigoal.io.maps import write_movingai_map

    write_movingai_map(grid, tmp_path / "empty.map")
    (tmp_path / "g.csv").write_text("\n".join(f"{x},{y}" for x, y in goals))
    code = main(["plan", str(tmp_path / "empty.map"), "--goals", str(tmp_path / "g.csv"), "--potential", "literal",
                 "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert code == 0 and "fallback)" in out and " 0 fallback" not in out
    code = main(["plan", str(tmp_path / "empty.map"), "--goals", str(tmp_path / "g.csv"), "--potential", "literal",
                 "--fallback", "none", "--out", str(tmp_path)])
    assert code == 1 and "status partial" in capsys.readouterr().out


def test_bnm_detours_a_wall_like_figure_4():
    rows = ["............", "......@.....", "......@.....", "......@.....", "......@.....", "............"]
    grid = multigoal.OccupancyGrid([[ch == "@" for ch in r] for r in rows])
    r = multigoal.find_path(grid, (2, 3), (10, 3), planner="bnm", enhance="pem", fallback="none")
    assert r.status == "ok"
    ys = r.initial_path[:, 1]
    assert ys.min() == 0 or ys.max() == 5  # it went around the wall's end
    assert len(r.path) < len(r.initial_path)
