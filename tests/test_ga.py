"""Tests of the genetic algorithm through the public API, ``multigoal.order_goals``.

Small instances are checked against brute force (every closed tour from point 0); the TSPLIB
instance eil51 (vendored in ``tests/data/tsplib``) checks that the GA gives a sensible tour on
a real benchmark.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import multigoal
from multigoal import GA_DEFAULTS, InvalidParameterError, order_goals
from multigoal.io.tsplib import load_tsp, tsplib_length

DATA = Path(__file__).resolve().parent / "data" / "tsplib"
EIL51_OPTIMUM = 426


def distance_matrix(points: np.ndarray) -> np.ndarray:
    """Straight-line distances between all pairs of points."""
    diff = points[:, None, :] - points[None, :, :]
    return np.sqrt((diff**2).sum(axis=-1))


def closed_length(dist: np.ndarray, tour: Sequence[int]) -> float:
    """The length of the closed tour under the distance matrix."""
    return math.fsum(dist[a, b] for a, b in zip(tour, [*tour[1:], tour[0]], strict=True))


def brute_force_optimum(dist: np.ndarray) -> float:
    """The shortest closed tour through every point: all orders of points 1..n-1 after point 0."""
    n = len(dist)
    return min(closed_length(dist, (0, *rest)) for rest in itertools.permutations(range(1, n)))


def assert_tour(tour: Any, n: int) -> None:
    """``tour`` is a list of ints, a permutation of 0..n-1 starting at 0."""
    assert isinstance(tour, list) and all(isinstance(i, int) for i in tour)
    assert sorted(tour) == list(range(n))
    if n:
        assert tour[0] == 0


# --------------------------------------------------------------------------------------------
# Exactness on small instances


@pytest.mark.parametrize("k", range(30))
def test_ga_is_optimal_on_small_instances(k: int) -> None:
    rng = np.random.default_rng(1000 + k)
    n = 4 + k % 5   # 4..8 points, six instances each
    points = rng.random((n, 2)) * 100
    tour = order_goals(points, order="ga", seed=k)
    assert_tour(tour, n)
    dist = distance_matrix(points)
    optimum = brute_force_optimum(dist)
    assert abs(closed_length(dist, tour) - optimum) <= 1e-9, (
        f"instance {k} (n={n}): GA tour {tour} has length {closed_length(dist, tour)}, optimum {optimum}")


@pytest.mark.parametrize("n", [0, 1, 2, 3])
def test_ga_on_trivial_instances(n: int) -> None:
    points = np.arange(2 * n, dtype=float).reshape(n, 2) ** 2
    assert order_goals(points, order="ga", seed=3) == list(range(n))


def test_ga_with_duplicate_and_collinear_points() -> None:
    points = [[0, 0], [5, 0], [5, 0], [2, 0], [9, 0]]
    tour = order_goals(points, order="ga", seed=1)
    assert_tour(tour, 5)
    assert closed_length(distance_matrix(np.array(points, dtype=float)), tour) == pytest.approx(18.0, abs=1e-9)


# --------------------------------------------------------------------------------------------
# Seeds


def test_same_seed_same_tour() -> None:
    points = load_tsp(DATA / "eil51.tsp").coords
    for seed in (0, 1, 2**64 - 1):
        assert order_goals(points, seed=seed) == order_goals(points, seed=seed)


def test_the_seed_is_used() -> None:
    # Different seeds may give the same tour; on eil51 at least two of five differ.
    points = load_tsp(DATA / "eil51.tsp").coords
    tours = {tuple(order_goals(points, seed=seed)) for seed in range(5)}
    assert len(tours) >= 2


# --------------------------------------------------------------------------------------------
# Options


@pytest.mark.parametrize(("ga", "option"), [({"population": 1}, "population"), ({"mutation": 2}, "mutation"),
                                            ({"bogus": 1}, "bogus"), ({"mutation": -0.5}, "mutation"),
                                            ({"crossover": 1.5}, "crossover"), ({"tournament": 0}, "tournament"),
                                            ({"elitism": GA_DEFAULTS["population"]}, "elitism")])
def test_invalid_ga_options(ga: dict[str, Any], option: str) -> None:
    points = np.random.default_rng(0).random((6, 2))
    with pytest.raises(InvalidParameterError) as exc:
        order_goals(points, order="ga", ga=ga)
    assert isinstance(exc.value, ValueError)
    assert option in str(exc.value)
    assert exc.value.name in (f"ga_{option}", "ga")


def test_ga_option_overrides_are_accepted() -> None:
    points = load_tsp(DATA / "eil51.tsp").coords
    tour = order_goals(points, seed=0, ga={"population": 10, "generations": 5, "stall": 5, "tournament": 2,
                                           "elitism": 1, "crossover": 1.0, "mutation": 0.0})
    assert_tour(tour, 51)


def test_ga_defaults_are_public() -> None:
    assert set(multigoal.GA_DEFAULTS) == {"population", "generations", "stall", "tournament", "elitism", "crossover",
                                          "mutation"}


# --------------------------------------------------------------------------------------------
# TSPLIB eil51


def test_ga_on_eil51(record_property: Any) -> None:
    inst = load_tsp(DATA / "eil51.tsp")
    tour = order_goals(inst.coords, order="ga", seed=0)
    assert_tour(tour, inst.dimension)
    length = tsplib_length(inst.coords, tour)
    gap = (length - EIL51_OPTIMUM) / EIL51_OPTIMUM
    record_property("eil51_ga_length", length)
    record_property("eil51_ga_gap_percent", round(100 * gap, 2))
    message = f"eil51: GA tour length {length} (EUC_2D), optimum {EIL51_OPTIMUM}, gap {100 * gap:.2f}%"
    assert length >= EIL51_OPTIMUM, message
    assert gap < 0.5, message
