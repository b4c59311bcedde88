"""Suite ``tsplib``: multigoal's ordering solvers and the peers (elkai, OR-Tools) against the
published TSPLIB optima (``--data DIR``/tsplib)."""

from __future__ import annotations

import math
import time
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from . import peers
from .core import Params, Row, Summary, Suite, Task, fmt, groups, invalid, line_figure, mean, register

if TYPE_CHECKING:
    from matplotlib.figure import Figure

SOLVERS = ("mg-int", "mg-xy", "ga", "elkai", "ortools")
#: OR-Tools' guided local search always spends its whole limit.
ORTOOLS_SECONDS = 0.5


def tsplib_tasks(p: Params) -> list[Task]:
    """Every instance of the folder (quick: the smallest) x seeds x solvers."""
    from ..io.tsplib import load_tsp

    assert p.data is not None
    folder = p.data / "tsplib"
    names = sorted((q.name.removesuffix(".tsp") for q in folder.glob("*.tsp")),
                   key=lambda n: (load_tsp(folder / f"{n}.tsp").dimension, n))
    tasks: list[Task] = []
    for name in names[:1] if p.quick else names:
        for solver in SOLVERS:
            for k in range(p.count(3)):
                tasks.append(Task("tsplib", len(tasks), p.seed + k,
                                  {"data": str(p.data), "instance_name": name, "solver": solver, "instance": k}))
    return tasks


def tsplib_run(task: Task) -> list[Row]:
    """One solver on one instance: its EUC_2D tour length, gap to the optimum, seconds; the
    check is that the tour is a permutation and not shorter than the optimum."""
    from .. import api
    from ..io.tsplib import load_best_solutions, load_tsp, tsplib_length

    folder = Path(task["data"]) / "tsplib"
    inst = load_tsp(folder / f"{task['instance_name']}.tsp")
    optimum = load_best_solutions(folder / "bestSolutions.txt")[inst.name]
    d = inst.coords[:, None, :] - inst.coords[None, :, :]
    rounded = np.floor(np.sqrt((d * d).sum(axis=2)) + 0.5)
    matrix = rounded.astype(np.int64).tolist()
    row = {k: v for k, v in task.settings.items() if k != "data"} | {"seed": task.seed, "n": inst.dimension,
                                                                       "optimum": optimum}
    solver = task["solver"]
    if solver in ("elkai", "ortools") and not peers.installed(solver):
        return [row | {"length": math.nan, "gap_pct": math.nan, "seconds": math.nan, "check": peers.NOT_INSTALLED,
                       "reason": ""}]
    runs = {"mg-int": lambda: api.solve_tsp(rounded, order="best", seed=task.seed),
            "mg-xy": lambda: api.order_goals(inst.coords, order="best", seed=task.seed),
            "ga": lambda: api.order_goals(inst.coords, order="ga", seed=task.seed),
            "elkai": lambda: peers.elkai_tour(matrix),
            "ortools": lambda: peers.ortools_tour(matrix, ORTOOLS_SECONDS)}
    t = time.perf_counter()
    tour = [int(v) for v in runs[solver]()]
    seconds = time.perf_counter() - t
    if len(tour) == inst.dimension + 1 and tour[0] == tour[-1]:  # elkai closes its tours
        tour = tour[:-1]
    if sorted(tour) != list(range(inst.dimension)):
        return [row | {"length": math.nan, "gap_pct": math.nan, "seconds": seconds, "check": "invalid",
                       "reason": "the tour is not a permutation of the nodes"}]
    length = tsplib_length(inst.coords, tour)
    ok = length >= optimum
    return [row | {"length": length, "gap_pct": 100 * (length - optimum) / optimum, "seconds": seconds,
                   "check": "valid" if ok else "invalid", "reason": "" if ok else "shorter than the optimum"}]


def tsplib_summary(rows: list[Row]) -> Summary:
    """Per instance and solver: mean gap %, mean ms, time over mg-int's."""
    ours = {k[0]: mean(r["seconds"] for r in rs) for k, rs in groups(rows, "instance_name", "solver").items()
            if k[1] == "mg-int"}
    out = []
    for (name, solver), rs in groups(rows, "instance_name", "solver").items():
        if rs[0]["check"] == peers.NOT_INSTALLED:
            out.append([name, rs[0]["n"], solver, peers.NOT_INSTALLED, "", "", ""])
            continue
        secs = mean(r["seconds"] for r in rs)
        out.append([name, rs[0]["n"], solver, fmt(mean(r["gap_pct"] for r in rs)), fmt(1e3 * secs, 1),
                    f"{secs / ours[name]:.1f}x", invalid(rs)])
    return Summary(["instance", "n", "solver", "gap %", "mean ms", "time / mg-int", "invalid"], out,
                   ["TSPLIB EUC_2D lengths, gap to the published optimum; mg-int: solve_tsp(best) on the rounded "
                    "matrix; mg-xy: order_goals(best) on coordinates; ga: order_goals(ga); elkai: LKH-3 runs=1; "
                    f"ortools: guided local search {ORTOOLS_SECONDS:g} s; all in the same process."])


def tsplib_figure(rows: list[Row]) -> Figure:
    """Mean gap % against n, one line per solver."""
    series = {}
    for (solver,), rs in groups(rows, "solver").items():
        cells = groups([r for r in rs if r["check"] != peers.NOT_INSTALLED], "n")
        series[solver] = ([float(k[0]) for k in cells], [mean(r["gap_pct"] for r in v) for v in cells.values()])
    return line_figure(series, title="TSPLIB gap to the optimum", xlabel="cities", ylabel="gap %")


TSPLIB = register(Suite("tsplib", "ordering solvers against the TSPLIB optima, and the peers", tsplib_tasks,
                        tsplib_run, tsplib_summary, tsplib_figure, ("tsplib",)))
