"""Suites on the shared MovingAI data (``--data DIR``/movingai): ``bnm`` (BNM success and path
quality), ``astar`` (query time and length against the scenario optimum, and the peers),
``quality`` (tour gap of each pipeline to ``exact``) and ``fleet`` (robots and goals scaling)."""

from __future__ import annotations

import math
import time
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from . import peers
from .core import (Params, Row, Summary, Suite, Task, checked, fmt, groups, invalid, line_figure, mean, path_plan,
                   register, tasks_over)

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from ..grid import OccupancyGrid

#: (map, scenario file) of the ``bnm`` suite.
CASES = [("arena", "scen/arena.map.scen"), ("den312d", "scen/den312d.map.scen"),
         ("Berlin_1_256", "scen/Berlin_1_256.map.scen"), ("room-32-32-4", "scen-mapf/room-32-32-4-random-1.scen"),
         ("room-64-64-8", "scen-mapf/room-64-64-8-random-1.scen"),
         ("maze-32-32-2", "scen-mapf/maze-32-32-2-random-1.scen"),
         ("maze-128-128-2", "scen-mapf/maze-128-128-2-random-1.scen"),
         ("random-32-32-10", "scen-mapf/random-32-32-10-random-1.scen"),
         ("random-64-64-10", "scen-mapf/random-64-64-10-random-1.scen"),
         ("warehouse-10-20-10-2-1", "scen-mapf/warehouse-10-20-10-2-1-random-1.scen")]
QUALITY_MAPS = ["arena", "den312d", "room-32-32-4", "room-64-64-8", "maze-32-32-2", "random-64-64-10",
                "warehouse-10-20-10-2-1", "Berlin_1_256", "maze-128-128-2"]
#: Lengths agree with the scenario's optimum within this absolute tolerance, or within
#: :data:`RELATIVE` of it (the files print 6 significant digits: 2436.82 for 2436.8246).
TOLERANCE = 1e-3
RELATIVE = 1e-5


def is_optimal(length: float, optimal: float) -> bool:
    """Whether a length is the scenario's optimum as far as its file's digits tell."""
    return abs(length - optimal) <= max(TOLERANCE, RELATIVE * optimal)


@lru_cache(maxsize=16)
def movingai_map(data: str, name: str) -> OccupancyGrid:
    """A MovingAI map with its collision model built (once per process)."""
    from ..grid import OccupancyGrid

    grid = OccupancyGrid.load(Path(data) / "movingai" / "maps" / f"{name}.map")
    grid.model(0.5)
    return grid


def scenario_tasks(suite: str, cases: list[tuple[str, str]], p: Params, default: int) -> list[Task]:
    """Per map, ``count`` scenario problems evenly spread over its file (start != goal); the
    seed is kept for the record (the problems are fixed by the file)."""
    from ..io.goals import load_scen

    assert p.data is not None
    tasks: list[Task] = []
    for name, scen in cases:
        problems = [q for q in load_scen(p.data / "movingai" / scen) if q.start != q.goal]
        count = min(p.count(default), len(problems))
        for k, i in enumerate(np.linspace(0, len(problems) - 1, count).round().astype(int)):
            q = problems[int(i)]
            tasks.append(Task(suite, len(tasks), p.seed, {"data": str(p.data), "map": name, "instance": k,
                                                          "line": q.line, "start": list(q.start),
                                                          "goal": list(q.goal), "optimal": q.optimal_length}))
    return tasks


def _public(task: Task) -> Row:
    """The task's settings for a row (the data folder is not a setting of the result)."""
    return {k: v for k, v in task.settings.items() if k != "data"} | {"seed": task.seed}


# --------------------------------------------------------------------------------------------
# bnm


def bnm_tasks(p: Params) -> list[Task]:
    """Scenario problems of ten maps (quick: two)."""
    return scenario_tasks("bnm", CASES[3:5] if p.quick else CASES, p, 100)


def bnm_run(task: Task) -> list[Row]:
    """BNM with PEM and no fallback on one problem whose endpoints are connected."""
    from .. import api

    grid = movingai_map(task["data"], task["map"])
    (sx, sy), (gx, gy) = task["start"], task["goal"]
    labels, _ = grid.components(0.5)
    row = _public(task)
    if labels[sy, sx] < 0 or labels[sy, sx] != labels[gy, gx]:
        return [row | {"connected": False, "status": "skipped", "check": "valid", "reason": "endpoints not connected"}]
    t = time.perf_counter()
    r = api.find_path(grid, (sx, sy), (gx, gy), planner="bnm", enhance="pem", fallback="none")
    seconds = time.perf_counter() - t
    ok = r.status == "ok"
    ifp = float(np.hypot(*np.diff(r.initial_path, axis=0).T).sum()) if ok and r.initial_path is not None else math.nan
    return [row | {"connected": True, "status": str(r.status), "seconds": seconds,
                   "ifp_over_optimal": ifp / task["optimal"], "pem_over_optimal": r.length / task["optimal"]
                   if ok else math.nan, **(checked(grid, path_plan(grid, (sx, sy), (gx, gy), r)) if ok else
                                           {"check": "valid", "reason": r.message})}]


def bnm_summary(rows: list[Row]) -> Summary:
    """Per map: connected problems, BNM successes, IFP and PEM length over the optimum."""
    out = []
    for (name,), rs in groups(rows, "map").items():
        conn = [r for r in rs if r["connected"]]
        ok = [r for r in conn if r["status"] == "ok"]
        out.append([name, len(conn), len(ok), f"{100 * len(ok) / max(len(conn), 1):.1f}%",
                    fmt(mean(r["ifp_over_optimal"] for r in ok)), fmt(mean(r["pem_over_optimal"] for r in ok)),
                    invalid(rs)])
    conn = [r for r in rows if r["connected"]]
    ok = sum(r["status"] == "ok" for r in conn)
    out.append(["**all**", len(conn), ok, f"{100 * ok / max(len(conn), 1):.1f}%", "", "", invalid(rows)])
    return Summary(["map", "connected problems", "BNM reached", "success", "IFP / optimal", "PEM / optimal",
                    "invalid"], out, ["BNM with PEM, no fallback, clearance 0.5, on MovingAI scenario problems "
                                      "(evenly sampled); optimal = the scenario's 8-connected length."])


def bnm_figure(rows: list[Row]) -> Figure:
    """Success rate per map."""
    names = list(dict.fromkeys(r["map"] for r in rows))
    rates = []
    for n in names:
        conn = [r for r in rows if r["map"] == n and r["connected"]]
        rates.append(100 * sum(r["status"] == "ok" for r in conn) / max(len(conn), 1))
    return line_figure({"BNM success %": (list(range(len(names))), rates)}, title="BNM success per map (index)",
                       xlabel="map (order of the table)", ylabel="success %")


# --------------------------------------------------------------------------------------------
# astar


#: Maps of the ``astar`` suite: every map of the data with a scenario file of point queries.
ASTAR_CASES = [("arena", "scen/arena.map.scen"), ("den312d", "scen/den312d.map.scen"),
               ("Berlin_1_256", "scen/Berlin_1_256.map.scen"), ("32room_000", "scen/32room_000.map.scen"),
               ("random512-10-0", "scen/random512-10-0.map.scen"), ("maze512-8-0", "scen/maze512-8-0.map.scen")]
#: The rows of the Rust peer binary, in the order it reports them.
RUST_TOOLS = ("multigoal-core", "pathfinding-rs", "multigoal-core jps")
#: Runs per query of multigoal and of the Rust crates; the best one counts (the slow Python
#: peers run once).
REPEATS = 10


def astar_tasks(p: Params) -> list[Task]:
    """Scenario problems of every map with point scenarios (quick: arena)."""
    return scenario_tasks("astar", ASTAR_CASES[:1] if p.quick else ASTAR_CASES, p, 10)


def astar_run(task: Task) -> list[Row]:
    """One query by multigoal's A* (through the Python API, and the core alone in the Rust peer
    binary), by the core's jump point search (in the peer binary) and by each installed peer:
    seconds (best of :data:`REPEATS` for ours and the Rust crate), length, its match with the
    scenario's optimum; multigoal's path goes through the checker too."""
    from .. import api

    grid = movingai_map(task["data"], task["map"])
    start, goal = tuple(task["start"]), tuple(task["goal"])
    row = _public(task)
    seconds = math.inf
    for _ in range(REPEATS):
        t = time.perf_counter()
        r = api.find_path(grid, start, goal, planner="astar")
        seconds = min(seconds, time.perf_counter() - t)
    rows = [row | {"tool": "multigoal", "seconds": seconds, "length": r.length,
                   **(checked(grid, path_plan(grid, start, goal, r)) if r.status == "ok" else
                      {"check": "invalid", "reason": r.message})}]
    measured: dict[str, tuple[float, float] | None] = {}
    rust = peers.rust_astar(Path(task["data"]) / "movingai" / "maps" / f"{task['map']}.map", [(start, goal)], REPEATS)
    for k, tool in enumerate(RUST_TOOLS):
        measured[tool] = None if rust is None else rust[0][k]
    for tool, query in (("scipy", peers.scipy_query), ("pathfinding", peers.pathfinding_query)):
        measured[tool] = query(grid.blocked, start, goal) if peers.installed(tool) else None
    for tool, result in measured.items():
        if result is None:
            rows.append(row | {"tool": tool, "seconds": math.nan, "length": math.nan, "check": peers.NOT_INSTALLED,
                               "reason": ""})
            continue
        secs, length = result
        match = is_optimal(length, task["optimal"])
        rows.append(row | {"tool": tool, "seconds": secs, "length": length, "check": "valid" if match else "invalid",
                           "reason": "" if match else f"length {length} differs from the optimum"})
    for x in rows:
        x["matches_optimum"] = is_optimal(x["length"], task["optimal"])
    return rows


def astar_summary(rows: list[Row]) -> Summary:
    """Per map and tool: queries, mean ms, matches with the optimum, time over multigoal's
    (through Python) and over multigoal-core's (the Rust search alone)."""
    out = []
    means = {key: mean(r["seconds"] for r in rs) for key, rs in groups(rows, "map", "tool").items()}

    def ratio(ms: float, name: str, tool: str) -> str:
        base = means.get((name, tool), math.nan)
        return f"{ms / (1e3 * base):.2f}x" if math.isfinite(base) else ""

    for (name, tool), rs in groups(rows, "map", "tool").items():
        if rs[0]["check"] == peers.NOT_INSTALLED:
            out.append([name, tool, peers.NOT_INSTALLED, "", "", "", "", ""])
            continue
        ms = 1e3 * mean(r["seconds"] for r in rs)
        out.append([name, tool, len(rs), fmt(ms, 4), sum(r["matches_optimum"] for r in rs),
                    ratio(ms, name, "multigoal"), ratio(ms, name, "multigoal-core"), invalid(rs)])
    return Summary(["map", "tool", "queries", "mean ms", "optimal length", "time / multigoal",
                    "time / multigoal-core", "invalid"], out,
                   ["MovingAI point queries, the same for every tool, on one machine; multigoal: "
                    f"find_path(planner='astar') through Python, best of {REPEATS}; multigoal-core, "
                    f"pathfinding-rs and multigoal-core jps: the core's A*, the Rust `pathfinding` crate's "
                    f"`astar` (a successor closure over the same grid) and the core's jump point search in "
                    f"one process of the peer binary "
                    f"(`{peers.RUST_ASTAR_BUILD}`), best of {REPEATS}; scipy: a full Dijkstra sweep from the "
                    "start; pathfinding: python-pathfinding's AStarFinder(only_when_no_obstacle), once. Maps, "
                    "graphs and grids built untimed."])


def astar_figure(rows: list[Row]) -> Figure:
    """Mean query ms per tool, per map."""
    series: dict[str, tuple[list[float], list[float]]] = {}
    names = list(dict.fromkeys(r["map"] for r in rows))
    for (tool,), rs in groups(rows, "tool").items():
        ys = [1e3 * mean(r["seconds"] for r in rs if r["map"] == n) for n in names]
        series[tool] = (list(range(len(names))), ys)
    return line_figure(series, title="A* query time per map", xlabel="map (order of the table)", ylabel="ms",
                       logy=True)


# --------------------------------------------------------------------------------------------
# quality


def quality_tasks(p: Params) -> list[Task]:
    """Random 10-goal sets on nine maps (quick: one map, 4 goals)."""
    maps, goals = (QUALITY_MAPS[2:3], 4) if p.quick else (QUALITY_MAPS, 10)
    return tasks_over("quality", [{"data": str(p.data), "map": m, "goals": goals} for m in maps], p.count(10), p.seed)


def quality_run(task: Task) -> list[Row]:
    """``multigoal.compare`` with the default pipelines: each one's tour gap to ``exact``."""
    from .. import api
    from ..compare import compare

    grid = movingai_map(task["data"], task["map"])
    goals = api.random_goals(grid, task["goals"], seed=task.seed)
    results = compare(grid, goals, seed=task.seed)
    exact = next(r for r in results if r.name == "exact")
    out = []
    for r in results:
        verdict = checked(grid, r.plan) if r.plan is not None else {"check": "invalid", "reason": "no plan"}
        out.append(_public(task) | {"pipeline": r.name, "length": r.length, "gap_to_exact": r.length / exact.length - 1,
                                    "seconds": r.time_ms / 1e3, "fallbacks": r.fallbacks, **verdict})
    return out


def quality_summary(rows: list[Row]) -> Summary:
    """Per map and pipeline: mean gap to exact; last rows the mean gap and time."""
    pipes = list(dict.fromkeys(r["pipeline"] for r in rows))
    cells = groups(rows, "map", "pipeline")
    out: list[list[Any]] = [[m, *[f"{100 * mean(r['gap_to_exact'] for r in cells[(m, p)]):.1f}%" for p in pipes]]
                            for m in dict.fromkeys(r["map"] for r in rows)]
    out.append(["**mean gap**", *[f"{100 * mean(r['gap_to_exact'] for r in rows if r['pipeline'] == p):.1f}%"
                                  for p in pipes]])
    out.append(["mean ms", *[fmt(1e3 * mean(r["seconds"] for r in rows if r["pipeline"] == p), 1) for p in pipes]])
    out.append(["invalid", *[invalid([r for r in rows if r["pipeline"] == p]) for p in pipes]])
    return Summary(["map", *pipes], out, ["`multigoal.compare`'s default pipelines on random goal sets; gap of the "
                                          "tour length to the `exact` pipeline's tour (clearance 0.5)."])


def quality_figure(rows: list[Row]) -> Figure:
    """Mean gap per pipeline, per map."""
    names = list(dict.fromkeys(r["map"] for r in rows))
    xs = [float(i) for i in range(len(names))]
    series: dict[str, tuple[list[float], list[float]]] = {}
    for (p,), rs in groups(rows, "pipeline").items():
        series[p] = (xs, [100 * mean(r["gap_to_exact"] for r in rs if r["map"] == n) for n in names])
    return line_figure(series, title="tour gap to exact", xlabel="map (order of the table)", ylabel="gap %")


# --------------------------------------------------------------------------------------------
# fleet

#: (map, mode, robots, goals) cells of the ``fleet`` suite.
FLEET_CASES = [("random-64-64-10", "split", r, 4 * r) for r in (5, 10, 20, 50)] + \
              [("Berlin_1_256", "split", 50, g) for g in (50, 100, 200)] + \
              [("Berlin_1_256", "visit-all", r, 5) for r in (2, 5, 10, 20)] + \
              [(m, "split", 50, 200) for m in ("random512-10-0", "maze512-8-0")] + \
              [(m, "visit-all", 20, 5) for m in ("random512-10-0", "maze512-8-0")]


def fleet_tasks(p: Params) -> list[Task]:
    """Robots and goals scaling (quick: two small cells)."""
    cases = [("random-64-64-10", "split", 2, 4), ("random-64-64-10", "visit-all", 2, 2)] if p.quick else FLEET_CASES
    cells = [{"data": str(p.data), "map": m, "mode": mode, "robots": r, "goals": g} for m, mode, r, g in cases]
    return tasks_over("fleet", cells, p.count(3), p.seed)


def fleet_run(task: Task) -> list[Row]:
    """One fleet plan: random goals, starts drawn by the planner (seeded), the fleet checker."""
    from .. import api

    grid = movingai_map(task["data"], task["map"])
    goals = api.random_goals(grid, task["goals"], seed=task.seed)
    t = time.perf_counter()
    plan = api.plan(grid, goals, robots=task["robots"], mode=task["mode"], seed=task.seed, fleet=True)
    seconds = time.perf_counter() - t
    return [_public(task) | {"seconds": seconds, "status": str(plan.status), "makespan": plan.makespan,
                             "length": plan.length, **checked(grid, plan, fleet=True)}]


def fleet_summary(rows: list[Row]) -> Summary:
    """Per cell: mean and max seconds, makespan, sum of lengths, ok plans, invalid."""
    out = [[*key, fmt(mean(r["seconds"] for r in rs)), fmt(max(r["seconds"] for r in rs)),
            fmt(mean(r["makespan"] for r in rs), 1), fmt(mean(r["length"] for r in rs), 0),
            sum(r["status"] == "ok" for r in rs), invalid(rs)]
           for key, rs in groups(rows, "map", "mode", "robots", "goals").items()]
    return Summary(["map", "mode", "robots", "goals", "mean s", "max s", "makespan", "sum of lengths", "ok",
                    "invalid"], out, ["Fleet plans (`fleet=True`), random goals, starts drawn by the planner."])


def fleet_figure(rows: list[Row]) -> Figure:
    """Seconds against robots, one line per map and mode."""
    series = {}
    for (m, mode), rs in groups(rows, "map", "mode").items():
        cells = groups(rs, "robots", "goals")
        series[f"{m} {mode}"] = ([float(k[0]) for k in cells], [mean(r["seconds"] for r in v) for v in cells.values()])
    return line_figure(series, title="fleet planning time", xlabel="robots", ylabel="seconds", logy=True)


BNM = register(Suite("bnm", "BNM success and path quality on the MovingAI scenarios", bnm_tasks, bnm_run, bnm_summary,
                     bnm_figure, ("movingai",)))
ASTAR = register(Suite("astar", "A* query time and length against the scenario optimum, and the peers", astar_tasks,
                       astar_run, astar_summary, astar_figure, ("movingai",)))
QUALITY = register(Suite("quality", "tour gap of each pipeline to exact", quality_tasks, quality_run, quality_summary,
                         quality_figure, ("movingai",)))
FLEET = register(Suite("fleet", "robots and goals scaling", fleet_tasks, fleet_run, fleet_summary, fleet_figure,
                       ("movingai",)))
