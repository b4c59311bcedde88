"""multigoal's TSP heuristics next to LKH-3 (elkai) and OR-Tools on TSPLIB ``EUC_2D`` instances.

On every instance of ``../shared/data/tsplib`` (relative to the project root), in the same run:

* ``mg-int``: ``multigoal.solve_tsp(order="best")`` on the rounded ``EUC_2D`` integer matrix,
  ``nint(sqrt(dx² + dy²))``, so that it optimises the TSPLIB objective itself;
* ``mg-xy``: ``multigoal.order_goals(order="best")`` on the coordinates (unrounded distances);
* ``elkai``: ``elkai.DistanceMatrix(int_matrix).solve_tsp(runs=1)`` (LKH-3 inside);
* ``ortools``: OR-Tools routing, ``PATH_CHEAPEST_ARC`` then ``GUIDED_LOCAL_SEARCH`` with a time
  limit (1 s by default) on the same integer matrix; GLS always spends its whole limit;
* ``GA``: ``multigoal.order_goals(order="ga")`` on the coordinates, for reference.

Measured for each: the tour's TSPLIB length (``EUC_2D`` rounding, whatever the solver minimised),
the gap in percent to the published optimum of ``bestSolutions.txt``, and the wall time in ms
(``time.perf_counter`` around the solver call only; the distance matrix is built beforehand; for
OR-Tools the call includes building the routing model). The multigoal solvers run with seeds
0..N-1 and the table shows the mean length and time. elkai 2.0.1 takes no seed (LKH-3 runs with
its fixed default ``SEED = 1``) and OR-Tools is given none, so each runs once. A peer that is not
installed is skipped with a note (``pip install -r benchmarks/requirements.txt``).

Usage::

    python benchmarks/peers_tsp.py [--seeds 3] [--ortools-seconds 1] [--json rows.json]
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

import multigoal
from multigoal.io.tsplib import TspInstance, load_best_solutions, load_tour, load_tsp, tsplib_length
from _common import markdown_table, shared_or_exit

try:
    import elkai
except ImportError:
    elkai = None

try:
    from ortools.constraint_solver import pywrapcp, routing_enums_pb2
except ImportError:
    pywrapcp = routing_enums_pb2 = None

TSPLIB_DIR_SHOWN = "../shared/data/tsplib"


@dataclass(frozen=True)
class Problem:
    """One instance with its distances in the forms the solvers take."""

    name: str
    coords: np.ndarray  # (n, 2) float64
    rounded: np.ndarray  # (n, n) float64 holding the EUC_2D integers
    rounded_lists: list[list[int]]  # the same as Python ints (elkai and OR-Tools want lists)


@dataclass(frozen=True)
class Solver:
    """A solver: ``run(problem, seed)`` returns a tour as 0-based node indices."""

    key: str
    label: str
    run: Callable[[Problem, int], list[int]]
    seeded: bool


@dataclass(frozen=True)
class Result:
    """One solver on one instance: lengths are EUC_2D, one per run (per seed)."""

    solver: str
    lengths: list[int]
    times_ms: list[float]
    mean_length: float
    gap_pct: float
    mean_ms: float


def rounded_matrix(coords: np.ndarray) -> np.ndarray:
    """The ``EUC_2D`` distance matrix ``nint(sqrt(dx² + dy²))``, computed as
    :func:`multigoal.io.tsplib.tsplib_length` computes an edge."""
    d = coords[:, None, :] - coords[None, :, :]
    return np.floor(np.sqrt(d[..., 0] * d[..., 0] + d[..., 1] * d[..., 1]) + 0.5)


def make_problem(inst: TspInstance) -> Problem:
    """The solver inputs of one instance."""
    rounded = rounded_matrix(inst.coords)
    return Problem(name=inst.name, coords=inst.coords, rounded=rounded,
                   rounded_lists=rounded.astype(np.int64).tolist())


def gap_pct(length: float, optimum: int) -> float:
    """Percent by which ``length`` exceeds ``optimum``."""
    return 100.0 * (length - optimum) / optimum


def open_tour(tour: list[int], n: int, solver: str) -> list[int]:
    """The tour without a repeated first city at the end (elkai closes its tours), checked to be
    a permutation of ``0..n-1``."""
    nodes = [int(v) for v in tour]
    if len(nodes) == n + 1 and nodes[0] == nodes[-1]:
        nodes = nodes[:-1]
    if sorted(nodes) != list(range(n)):
        sys.exit(f"{solver}: returned a tour that is not a permutation of the {n} nodes")
    return nodes


# --------------------------------------------------------------------------------------------
# The solvers


def run_mg_int(p: Problem, seed: int) -> list[int]:
    """multigoal's ``best`` heuristic on the rounded integer matrix."""
    return multigoal.solve_tsp(p.rounded, order="best", seed=seed)


def run_mg_xy(p: Problem, seed: int) -> list[int]:
    """multigoal's ``best`` heuristic on the coordinates (unrounded distances)."""
    return multigoal.order_goals(p.coords, order="best", seed=seed)


def run_ga(p: Problem, seed: int) -> list[int]:
    """multigoal's GA on the coordinates."""
    return multigoal.order_goals(p.coords, order="ga", seed=seed)


def run_elkai(p: Problem, seed: int) -> list[int]:
    """LKH-3 through elkai, one run, on the rounded integer matrix (elkai takes no seed)."""
    return elkai.DistanceMatrix(p.rounded_lists).solve_tsp(runs=1)


def ortools_runner(seconds: float) -> Callable[[Problem, int], list[int]]:
    """OR-Tools routing (one vehicle, depot 0) with guided local search for ``seconds``."""

    def run(p: Problem, seed: int) -> list[int]:
        n = len(p.rounded_lists)
        manager = pywrapcp.RoutingIndexManager(n, 1, 0)
        routing = pywrapcp.RoutingModel(manager)
        routing.SetArcCostEvaluatorOfAllVehicles(routing.RegisterTransitMatrix(p.rounded_lists))
        params = pywrapcp.DefaultRoutingSearchParameters()
        params.first_solution_strategy = routing_enums_pb2.FirstSolutionStrategy.PATH_CHEAPEST_ARC
        params.local_search_metaheuristic = routing_enums_pb2.LocalSearchMetaheuristic.GUIDED_LOCAL_SEARCH
        params.time_limit.FromMilliseconds(round(seconds * 1000))
        solution = routing.SolveWithParameters(params)
        if solution is None:
            sys.exit(f"ortools: no solution on {p.name}")
        tour, index = [], routing.Start(0)
        while not routing.IsEnd(index):
            tour.append(manager.IndexToNode(index))
            index = solution.Value(routing.NextVar(index))
        cost = sum(p.rounded_lists[a][b] for a, b in zip(tour, tour[1:] + tour[:1], strict=True))
        if cost != solution.ObjectiveValue():
            sys.exit(f"ortools: objective {solution.ObjectiveValue()} differs from the tour's length {cost}")
        return tour

    return run


def available_solvers(ortools_seconds: float) -> list[Solver]:
    """The solvers whose packages are installed; prints a note for each peer that is not."""
    solvers = [Solver("mg_int", "mg-int", run_mg_int, True), Solver("mg_xy", "mg-xy", run_mg_xy, True)]
    if elkai is not None:
        solvers.append(Solver("elkai", "elkai", run_elkai, False))
    else:
        print("note: elkai is not installed; skipped (pip install -r benchmarks/requirements.txt)")
    if pywrapcp is not None:
        solvers.append(Solver("ortools", "ortools", ortools_runner(ortools_seconds), False))
    else:
        print("note: ortools is not installed; skipped (pip install -r benchmarks/requirements.txt)")
    solvers.append(Solver("ga", "GA", run_ga, True))
    return solvers


# --------------------------------------------------------------------------------------------
# Running and reporting


def run_solver(solver: Solver, p: Problem, optimum: int, seeds: int) -> Result:
    """Run one solver (``seeds`` times if it takes a seed, else once), timing only the call."""
    lengths: list[int] = []
    times_ms: list[float] = []
    for seed in range(seeds if solver.seeded else 1):
        start = time.perf_counter()
        tour = solver.run(p, seed)
        times_ms.append(1000.0 * (time.perf_counter() - start))
        lengths.append(tsplib_length(p.coords, open_tour(tour, len(p.coords), solver.key)))
    mean = statistics.fmean(lengths)
    return Result(solver=solver.key, lengths=lengths, times_ms=times_ms, mean_length=mean,
                  gap_pct=gap_pct(mean, optimum), mean_ms=statistics.fmean(times_ms))


def instance_names(folder: Path) -> list[str]:
    """The instances of the folder that have a ``.tsp`` file, ordered by size, then by name."""
    names = [p.name.removesuffix(".tsp") for p in folder.glob("*.tsp")]
    return sorted(names, key=lambda name: (load_tsp(folder / f"{name}.tsp").dimension, name))


def check_opt_tour(folder: Path, inst: TspInstance, optimum: int) -> None:
    """Exit if the instance's ``.opt.tour`` (when present) does not have the listed optimum."""
    path = folder / f"{inst.name}.opt.tour"
    if path.is_file() and (length := tsplib_length(inst.coords, load_tour(path))) != optimum:
        sys.exit(f"{path.name}: length {length} differs from bestSolutions.txt ({optimum})")


def table(rows: list[dict[str, Any]], solvers: list[Solver]) -> str:
    """The Markdown table: instance, n, optimum, then length / gap % / ms per solver, and a
    last row with each solver's mean gap and mean time."""
    header = ["instance", "n", "optimum"]
    for s in solvers:
        header += [f"{s.label} len", f"{s.label} gap %", f"{s.label} ms"]
    lines: list[list[object]] = []
    for row in rows:
        cells: list[object] = [row["instance"], row["n"], row["optimum"]]
        for s in solvers:
            r = row["results"][s.key]
            length = f"{r['mean_length']:.0f}" if len(r["lengths"]) == 1 else f"{r['mean_length']:.1f}"
            cells += [length, f"{r['gap_pct']:.2f}", f"{r['mean_ms']:.1f}"]
        lines.append(cells)
    summary: list[object] = ["**mean**", "", ""]
    for s in solvers:
        summary += ["", f"**{statistics.fmean(r['results'][s.key]['gap_pct'] for r in rows):.2f}**",
                    f"**{statistics.fmean(r['results'][s.key]['mean_ms'] for r in rows):.1f}**"]
    return markdown_table(header, lines + [summary])


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    """The command line."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", type=int, default=3,
                        help="runs of each seeded solver (the multigoal ones), seeds 0..N-1 (default 3)")
    parser.add_argument("--ortools-seconds", type=float, default=1.0,
                        help="OR-Tools guided local search time limit in seconds (default 1)")
    parser.add_argument("--json", type=Path, metavar="FILE", help="also write the rows as JSON to FILE")
    args = parser.parse_args(argv)
    if args.seeds < 1:
        parser.error("--seeds must be at least 1")
    if not args.ortools_seconds > 0:
        parser.error("--ortools-seconds must be positive")
    return args


def main(argv: list[str] | None = None) -> int:
    """Run every solver on every instance and print the table."""
    args = parse_args(argv)
    folder = shared_or_exit("tsplib")
    best = load_best_solutions(shared_or_exit("tsplib", "bestSolutions.txt"))
    solvers = available_solvers(args.ortools_seconds)
    rows: list[dict[str, Any]] = []
    for name in instance_names(folder):
        inst = load_tsp(folder / f"{name}.tsp")
        if name not in best:
            sys.exit(f"{name}: no optimum in bestSolutions.txt")
        check_opt_tour(folder, inst, best[name])
        problem = make_problem(inst)
        results = {s.key: asdict(run_solver(s, problem, best[name], args.seeds)) for s in solvers}
        rows.append({"instance": name, "n": inst.dimension, "optimum": best[name], "results": results})
    print(f"TSPLIB ({TSPLIB_DIR_SHOWN}): lengths with EUC_2D rounding, gap % = 100 * (length - optimum) / optimum, "
          f"ms = wall time of the solver call.")
    print(f"mg-int = multigoal solve_tsp(best) on the rounded matrix; mg-xy = multigoal order_goals(best) on "
          f"coordinates; elkai = LKH-3 runs=1; ortools = GLS {args.ortools_seconds:g} s; GA = multigoal "
          f"order_goals(ga). multigoal: mean over seeds 0..{args.seeds - 1}; elkai and ortools: one run "
          f"(no seed).")
    print()
    print(table(rows, solvers))
    if args.json is not None:
        payload = {"data": TSPLIB_DIR_SHOWN, "seeds": args.seeds, "ortools_seconds": args.ortools_seconds,
                   "solvers": [s.key for s in solvers], "rows": rows}
        args.json.write_text(json.dumps(payload, indent=2) + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
