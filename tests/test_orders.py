"""Goal orderings beyond the paper: Held-Karp, the strong local search, geodesic distances,
``multigoal tsp`` and ``multigoal compare``."""

from __future__ import annotations

import itertools
import json

import numpy as np
import pytest

import multigoal
from conftest import DATA
from multigoal.cli import main
from multigoal.io.tsplib import load_tsp, tsplib_length


def _closed(d, tour):
    return sum(d[a][b] for a, b in zip(tour, tour[1:] + tour[:1], strict=False))


def _brute(d):
    n = len(d)
    return min(_closed(d, [0, *p]) for p in itertools.permutations(range(1, n)))


@pytest.mark.parametrize("order", ["exact", "best"])
def test_orders_reach_the_brute_force_optimum(order):
    rng = np.random.default_rng(3)
    for n in range(2, 10):
        pts = rng.random((n, 2)) * 100
        d = np.hypot(*(pts[:, None, :] - pts[None, :, :]).transpose(2, 0, 1))
        tour = multigoal.solve_tsp(d, order=order, seed=n)
        assert sorted(tour) == list(range(n)) and tour[0] == 0
        assert _closed(d, tour) == pytest.approx(_brute(d), abs=1e-9)


def test_exact_order_limit_is_a_clear_error():
    pts = np.random.default_rng(0).random((16, 2))
    with pytest.raises(multigoal.InvalidParameterError, match="exceed the exact ordering limit of 15") as info:
        multigoal.order_goals(pts, order="exact")
    assert info.value.name == "exact_limit"
    assert len(multigoal.order_goals(pts, order="exact", exact_limit=16)) == 16


def test_more_best_runs_never_give_a_longer_tour_and_bad_counts_are_refused(tmp_path):
    # Run 0 of several is the single search of the seed; 150 points settle long before the
    # generous budget, so the comparison does not hang on the machine's speed.
    pts = np.random.default_rng(8).random((150, 2)) * 1000
    d = np.hypot(*(pts[:, None, :] - pts[None, :, :]).transpose(2, 0, 1))
    for solve in (lambda runs: multigoal.order_goals(pts, order="best", seed=4, best_runs=runs,
                                                     best_time_limit_ms=60_000),
                  lambda runs: multigoal.solve_tsp(d, seed=4, best_runs=runs, best_time_limit_ms=60_000)):
        one, three = solve(1), solve(3)
        assert sorted(three) == list(range(150)) and three[0] == 0
        assert _closed(d, three) <= _closed(d, one) + 1e-9
    for bad in (0, 65):
        with pytest.raises(multigoal.InvalidParameterError, match="best_runs") as info:
            multigoal.order_goals(pts, order="best", best_runs=bad)
        assert info.value.name == "best_runs" and info.value.value == bad
    tsp = tmp_path / "square.tsp"
    tsp.write_text("NAME: square\nTYPE: TSP\nDIMENSION: 4\nEDGE_WEIGHT_TYPE: EUC_2D\nNODE_COORD_SECTION\n"
                   "1 0 0\n2 10 0\n3 10 10\n4 0 10\nEOF\n")
    assert main(["tsp", str(tsp), "--order", "best", "--best-runs", "1"]) == 0
    assert main(["tsp", str(tsp), "--best-runs", "0"]) == 2


@pytest.mark.parametrize("name,optimum", [("eil51", 426), ("berlin52", 7542)])
def test_best_order_is_near_the_tsplib_optimum(name, optimum):
    inst = load_tsp(DATA / "tsplib" / f"{name}.tsp")
    tour = multigoal.order_goals(inst.coords, order="best")
    length = tsplib_length(inst.coords, tour)
    assert optimum <= length <= optimum * 1.01, f"gap {100 * (length / optimum - 1):.2f}%"


def test_geodesic_exact_order_is_optimal_for_the_real_paths(arena):
    goals = multigoal.random_goals(arena, 7, seed=8)
    geo = multigoal.plan(arena, goals, order="exact", distance="geodesic", planner="astar", enhance="none")
    euc = multigoal.plan(arena, goals, order="exact", distance="euclidean", planner="astar", enhance="none")
    pair = [[multigoal.find_path(arena, a, b).length if i != j else 0.0 for j, b in enumerate(goals.tolist())]
            for i, a in enumerate(goals.tolist())]
    assert geo.length == pytest.approx(_brute(pair), abs=1e-9)
    assert geo.length <= euc.length + 1e-9
    assert multigoal.check(arena, geo).valid and geo.timings_ms["distances"] >= 0


def test_solve_tsp_refuses_bad_matrices():
    for bad in [np.zeros((2, 3)), np.array([[0, 1], [2, 0]]), np.array([[0, -1], [-1, 0]]),
                np.array([[0, np.inf], [np.inf, 0]])]:
        with pytest.raises(multigoal.InvalidParameterError):
            multigoal.solve_tsp(bad)
    # the core checks the values, naming the entry
    with pytest.raises(multigoal.InvalidParameterError, match="from goal 0 to goal 1 is 1, back 2") as err:
        multigoal.solve_tsp(np.array([[0.0, 1.0], [2.0, 0.0]]))
    assert err.value.name == "distances"
    with pytest.raises(multigoal.InvalidParameterError, match="from goal 1 to goal 0 is not finite"):
        multigoal.solve_tsp(np.array([[0.0, 1.0], [np.nan, 0.0]]))


def test_tsp_command(capsys):
    code = main(["tsp", str(DATA / "tsplib" / "eil51.tsp"), "--tsplib-rounding", "--json"])
    doc = json.loads(capsys.readouterr().out)
    assert code == 0 and doc["n"] == 51 and sorted(doc["tour"]) == list(range(1, 52))
    inst = load_tsp(DATA / "tsplib" / "eil51.tsp")
    assert doc["length"] == tsplib_length(inst.coords, [i - 1 for i in doc["tour"]]) <= 426 * 1.01
    assert main(["tsp", str(DATA / "tsplib" / "missing.tsp")]) == 2


def test_compare_table(arena, capsys):
    goals = multigoal.random_goals(arena, 6, seed=2)
    rows = multigoal.compare(arena, goals)
    assert [r.name for r in rows] == ["paper", "astar", "theta", "taut", "exact"]
    by = {r.name: r for r in rows}
    assert all(r.valid and r.status == "ok" for r in rows)
    assert min(r.gap for r in rows) == 0.0
    for name in ("astar", "theta", "taut"):  # same order as exact, so never shorter
        assert by[name].length >= by["exact"].length - 1e-9
    with pytest.raises(multigoal.InvalidParameterError, match="unknown planner 'rrt'"):
        multigoal.compare(arena, goals, combinations=["ga+euclidean+rrt+pem"])
    code = main(["compare", str(multigoal.data.path("arena.map")), "--random-goals", "5", "--combination", "paper",
                 "--combination", "best+geodesic+exact+none", "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code == 0 and [r["name"] for r in out] == ["paper", "best+geodesic+exact+none"]
