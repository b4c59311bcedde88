"""Suites ``table1`` and ``table3``: the paper's Tables 1 and 3 (Figures 8 and 12), with the
paper's MATLAB times as a second series."""

from __future__ import annotations

import time
from functools import lru_cache
from typing import TYPE_CHECKING

from ..render.figures import PAPER_TABLE1, PAPER_TABLE3, Result, render_figures
from .core import Params, Row, Summary, Suite, Task, checked, fmt, groups, invalid, mean, register, std, tasks_over

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from ..grid import OccupancyGrid

GOAL_COUNTS = list(range(2, 21, 2))
ROBOT_COUNTS = list(range(1, 7))
METHODS = ("planned", "reactive")


@lru_cache(maxsize=8)
def bundled(name: str) -> OccupancyGrid:
    """A bundled map with its collision model built (once per process, as a user keeps it)."""
    from .. import data

    grid = data.load(name)
    grid.model(0.5)
    return grid


def cell_results(rows: list[Row]) -> list[Result]:
    """The rows as cells of the figures CSV: mean and std seconds per suite, goals and robots."""
    out = []
    for (suite, goals, robots), rs in groups(rows, "suite", "goals", "robots").items():
        secs = [r["seconds"] for r in rs]
        out.append(Result(suite, goals, robots, mean(secs), std(secs), len(rs)))
    return out


def figure(rows: list[Row]) -> Figure:
    """Figures 8 and 12 from the rows, the paper's values as the second series."""
    return render_figures(cell_results(rows))


# --------------------------------------------------------------------------------------------
# Table 1


def table1_tasks(p: Params) -> list[Task]:
    """Three environments x 2..20 goals (quick: 2 and 4 goals on environment 1)."""
    envs, goals = ((1,), GOAL_COUNTS[:2]) if p.quick else ((1, 2, 3), GOAL_COUNTS)
    cells = [{"suite": f"env{e}", "goals": n, "robots": 1} for e in envs for n in goals]
    return tasks_over("table1", cells, p.count(100), p.seed)


def table1_run(task: Task) -> list[Row]:
    """One instance: random goals, the full pipeline (GA + BNM + PEM), timed from Python."""
    from .. import api

    grid = bundled(f"paper-{task['suite']}.map")
    goals = api.random_goals(grid, task["goals"], seed=task.seed)
    t = time.perf_counter()
    plan = api.plan(grid, goals, seed=task.seed)
    seconds = time.perf_counter() - t
    paper = PAPER_TABLE1[task["suite"]][task["goals"]][0]
    return [{**task.settings, "seed": task.seed, "seconds": seconds, "core_ms": plan.timings_ms.get("total"),
             "status": str(plan.status), "length": plan.length, "fallbacks": plan.count("fallback"),
             "paper_seconds": paper, **checked(grid, plan)}]


def table1_summary(rows: list[Row]) -> Summary:
    """Goal counts as rows, each environment's mean +- std ms (the paper's seconds)."""
    cells = groups(rows, "goals", "suite")
    envs = list(dict.fromkeys(r["suite"] for r in rows))
    out = []
    for n in dict.fromkeys(r["goals"] for r in rows):
        line: list[object] = [n]
        for e in envs:
            secs = [r["seconds"] for r in cells.get((n, e), [])]
            line.append(f"{1e3 * mean(secs):.2f} +- {1e3 * std(secs):.2f} ({PAPER_TABLE1[e][n][0]:.2f} s, "
                        f"{PAPER_TABLE1[e][n][0] / mean(secs):,.0f}x)")
        line.append(invalid([r for r in rows if r["goals"] == n]))
        out.append(line)
    count = max(len(v) for v in cells.values()) if cells else 0
    return Summary(["goals", *[f"{e}: ours ms (paper s, speed-up)" for e in envs], "invalid"], out,
                   [f"{count} instances per cell; ours: mean +- std ms of one `multigoal.plan` call (GA + BNM + "
                    "PEM) from Python; paper: Table 1, MATLAB seconds."])


# --------------------------------------------------------------------------------------------
# Table 3


def table3_tasks(p: Params) -> list[Task]:
    """Table 2's three scenarios x 1..6 robots x both fleet methods (quick: first, 1-2 robots)."""
    from ..environments import TABLE2_SCENARIOS

    scenarios, robots = (["first"], ROBOT_COUNTS[:2]) if p.quick else (list(TABLE2_SCENARIOS), ROBOT_COUNTS)
    cells = [{"suite": s if m == "planned" else f"{s}-{m}", "scenario": s, "goals": len(TABLE2_SCENARIOS[s]),
              "robots": k, "method": m} for s in scenarios for k in robots for m in METHODS]
    return tasks_over("table3", cells, p.count(20), p.seed)


def table3_run(task: Task) -> list[Row]:
    """One run: visit-all with the fleet pipeline, checked by the fleet checker."""
    from .. import api
    from ..environments import table2_goals

    grid = bundled("paper-48x44.map")
    t = time.perf_counter()
    plan = api.plan(grid, table2_goals(task["scenario"]), robots=task["robots"], mode="visit-all", seed=task.seed,
                    fleet=True, fleet_method=task["method"])
    seconds = time.perf_counter() - t
    return [{**task.settings, "seed": task.seed, "seconds": seconds, "status": str(plan.status),
             "makespan": plan.makespan, "length": plan.length,
             "paper_seconds": PAPER_TABLE3[task["scenario"]][task["robots"]][0], **checked(grid, plan, fleet=True)}]


def table3_summary(rows: list[Row]) -> Summary:
    """Per scenario, robots and method: ok runs, makespan, sum of lengths, ms (paper s)."""
    out = []
    for (scenario, robots, method), rs in groups(rows, "scenario", "robots", "method").items():
        ok = [r for r in rs if r["status"] == "ok"]
        secs = [r["seconds"] for r in rs]
        paper = PAPER_TABLE3[scenario][robots][0]
        out.append([scenario, robots, method, f"{len(ok)}/{len(rs)}", fmt(mean(r["makespan"] for r in ok), 1),
                    fmt(mean(r["length"] for r in ok), 1), f"{1e3 * mean(secs):.2f} +- {1e3 * std(secs):.2f}",
                    f"{paper:.2f}", f"{paper / mean(secs):,.0f}x", invalid(rs)])
    return Summary(["scenario", "robots", "method", "ok", "makespan", "sum of lengths", "ours ms", "paper s",
                    "speed-up", "invalid"], out,
                   ["Table 2's scenarios on the 48x44 workspace, visit-all mode; the seed varies the default starts "
                    "and the GA; makespan and lengths: means over the ok runs; paper: Table 3, MATLAB seconds."])


TABLE1 = register(Suite("table1", "the paper's Table 1 (Figure 8): one robot, three environments, 2..20 goals",
                        table1_tasks, table1_run, table1_summary, figure))
TABLE3 = register(Suite("table3", "the paper's Table 3 (Figure 12): Table 2's scenarios, 1..6 robots, both fleet "
                                  "methods", table3_tasks, table3_run, table3_summary, figure))
