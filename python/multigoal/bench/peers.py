"""Peer tools run beside multigoal in the same process (``pip install 'multigoal[bench]'``): a
peer that is not installed is reported as such, never an error."""

from __future__ import annotations

import importlib
import itertools
import math
import os
import shutil
import subprocess
import time
from pathlib import Path
from typing import Any

import numpy as np

#: The peers and the module each needs.
MODULES = {"elkai": "elkai", "ortools": "ortools.constraint_solver.pywrapcp", "scipy": "scipy.sparse.csgraph",
           "pathfinding": "pathfinding.finder.a_star"}
NOT_INSTALLED = "not installed"
#: The environment variable naming the Rust peer binary (else: PATH, then the project's build).
RUST_ASTAR_ENV = "MULTIGOAL_ASTAR_PEER"
#: How the Rust peer binary is built (from the project's folder).
RUST_ASTAR_BUILD = "cargo build --release --manifest-path benchmarks/astar-peer/Cargo.toml"
_RUST_ASTAR_NAME = "multigoal-astar-peer"
_PROJECT_BUILD = Path(__file__).resolve().parents[3] / "benchmarks" / "astar-peer" / "target" / "release" / \
    _RUST_ASTAR_NAME


def installed(peer: str) -> bool:
    """Whether the peer's package imports here."""
    try:
        importlib.import_module(MODULES[peer])
    except ImportError:
        return False
    return True


def elkai_tour(matrix: list[list[int]]) -> list[int]:
    """LKH-3 through elkai, one run, on an integer matrix (elkai takes no seed)."""
    import elkai  # type: ignore[import-untyped, import-not-found, unused-ignore]

    return list(elkai.DistanceMatrix(matrix).solve_tsp(runs=1))


def ortools_tour(matrix: list[list[int]], seconds: float) -> list[int]:
    """OR-Tools routing (one vehicle, depot 0), guided local search for ``seconds``."""
    from ortools.constraint_solver import pywrapcp, routing_enums_pb2  # type: ignore[import-untyped, import-not-found, unused-ignore]

    manager = pywrapcp.RoutingIndexManager(len(matrix), 1, 0)
    routing = pywrapcp.RoutingModel(manager)
    routing.SetArcCostEvaluatorOfAllVehicles(routing.RegisterTransitMatrix(matrix))
    params = pywrapcp.DefaultRoutingSearchParameters()
    params.first_solution_strategy = routing_enums_pb2.FirstSolutionStrategy.PATH_CHEAPEST_ARC
    params.local_search_metaheuristic = routing_enums_pb2.LocalSearchMetaheuristic.GUIDED_LOCAL_SEARCH
    params.time_limit.FromMilliseconds(round(seconds * 1000))
    solution = routing.SolveWithParameters(params)
    tour, index = [], routing.Start(0)
    while not routing.IsEnd(index):
        tour.append(manager.IndexToNode(index))
        index = solution.Value(routing.NextVar(index))
    return tour


def octile_csr(blocked: np.ndarray) -> Any:
    """The 8-connected graph of the free cells (cells ``y * width + x``), diagonals only where
    both side cells are free (MovingAI's rule); each edge once, for ``directed=False``."""
    from scipy.sparse import csr_matrix  # type: ignore[import-untyped, import-not-found, unused-ignore]

    free = ~np.asarray(blocked, dtype=bool)
    h, w = free.shape
    ids = np.arange(h * w).reshape(h, w)
    square = free[:-1, :-1] & free[:-1, 1:] & free[1:, :-1] & free[1:, 1:]
    parts = [(free[:, :-1] & free[:, 1:], ids[:, :-1], ids[:, 1:], 1.0),
             (free[:-1, :] & free[1:, :], ids[:-1, :], ids[1:, :], 1.0),
             (square, ids[:-1, :-1], ids[1:, 1:], math.sqrt(2.0)),
             (square, ids[:-1, 1:], ids[1:, :-1], math.sqrt(2.0))]
    rows = np.concatenate([a[m] for m, a, _, _ in parts])
    cols = np.concatenate([b[m] for m, _, b, _ in parts])
    costs = np.concatenate([np.full(int(m.sum()), c) for m, _, _, c in parts])
    return csr_matrix((costs, (rows, cols)), shape=(h * w, h * w))


def scipy_query(blocked: np.ndarray, start: tuple[int, int], goal: tuple[int, int]) -> tuple[float, float]:
    """scipy's Dijkstra from the start (a full sweep; the graph is built untimed): seconds and
    the distance to the goal, NaN if none."""
    from scipy.sparse.csgraph import dijkstra  # type: ignore[import-untyped, import-not-found, unused-ignore]

    csr, width = octile_csr(blocked), blocked.shape[1]
    t = time.perf_counter()
    d = float(dijkstra(csr, directed=False, indices=start[1] * width + start[0])[goal[1] * width + goal[0]])
    return time.perf_counter() - t, d if math.isfinite(d) else math.nan


def pathfinding_query(blocked: np.ndarray, start: tuple[int, int], goal: tuple[int, int]) -> tuple[float, float]:
    """python-pathfinding's A* without corner cutting (its grid built untimed): seconds and the
    path length, NaN if none."""
    from pathfinding.core.diagonal_movement import DiagonalMovement  # type: ignore[import-untyped, import-not-found, unused-ignore]
    from pathfinding.core.grid import Grid  # type: ignore[import-untyped, import-not-found, unused-ignore]
    from pathfinding.finder.a_star import AStarFinder  # type: ignore[import-untyped, import-not-found, unused-ignore]

    grid = Grid(matrix=(~np.asarray(blocked, dtype=bool)).astype(np.int8))
    finder = AStarFinder(diagonal_movement=DiagonalMovement.only_when_no_obstacle)
    t = time.perf_counter()
    path, _ = finder.find_path(grid.node(*start), grid.node(*goal), grid)
    seconds = time.perf_counter() - t
    if not path:
        return seconds, math.nan
    return seconds, math.fsum(math.sqrt(2.0) if a.x != b.x and a.y != b.y else 1.0 for a, b in itertools.pairwise(path))


def rust_astar_binary() -> Path | None:
    """The Rust peer binary (multigoal-core's A* and JPS beside the ``pathfinding`` crate's A*): the path
    in ``MULTIGOAL_ASTAR_PEER``, else on ``PATH``, else the project's own build; ``None`` if
    none is there (``make bench`` builds it)."""
    named = os.environ.get(RUST_ASTAR_ENV)
    if named:
        return Path(named) if Path(named).is_file() else None
    found = shutil.which(_RUST_ASTAR_NAME)
    if found:
        return Path(found)
    return _PROJECT_BUILD if _PROJECT_BUILD.is_file() else None


def rust_astar(map_file: Path, queries: list[tuple[tuple[int, int], tuple[int, int]]],
               repeats: int) -> list[tuple[tuple[float, float], tuple[float, float], tuple[float, float]]] | None:
    """Per query, (seconds, length) of multigoal-core's A*, of the ``pathfinding`` crate's A* and
    of multigoal-core's jump point search, best of ``repeats`` each, all in one process of the
    peer binary; ``None`` when it is not built. A length is NaN where a search found no path."""
    binary = rust_astar_binary()
    if binary is None:
        return None
    lines = "".join(f"{s[0]} {s[1]} {g[0]} {g[1]}\n" for s, g in queries)
    done = subprocess.run([str(binary), str(map_file), str(repeats)], input=lines, capture_output=True, text=True,
                          check=False)
    if done.returncode != 0:
        raise RuntimeError(f"{binary} failed on {map_file}: {done.stderr.strip()}")
    out = []
    for line in done.stdout.splitlines():
        fields = line.split()
        if len(fields) != 6:
            raise RuntimeError(f"{binary} prints {len(fields)} fields per query, not 6: rebuild it "
                               f"({RUST_ASTAR_BUILD})")
        ours_s, peer_s, ours_len, peer_len, jps_s, jps_len = (float(v) for v in fields)
        out.append(((ours_s, ours_len), (peer_s, peer_len), (jps_s, jps_len)))
    return out
