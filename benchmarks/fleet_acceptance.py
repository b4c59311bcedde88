"""Fleets on every shared MovingAI map: split mode with 2, 10 and 50 robots and 10, 100 and 200
goals, visit-all with 2, 5 and 10 robots and 5 goals (starts from the map's MAPF scenario where
there is one, else drawn; goals random free cells; seeds 1-3), and the MAPF scenarios as
assigned fleets (10, 50 and 100 agents, each parked at its goal). Every plan goes through the
independent fleet checker; the tables give, per map and setting, the plans fully planned and
valid, the mean makespan and sum of lengths, and the mean and worst time.

    python benchmarks/fleet_acceptance.py [--maps NAME ...] [--seeds 3] [--time-limit S] [--quick] [--json FILE]

``--quick`` runs one seed and the smaller settings only.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from pathlib import Path
from typing import Any

import numpy as np

import multigoal
from _common import markdown_table, shared_or_exit
from multigoal.io.goals import load_scen
from multigoal.io.tasks import load_tasks

SPLIT = [(robots, goals) for robots in (2, 10, 50) for goals in (10, 100, 200)]
VISIT_ALL = [(robots, 5) for robots in (2, 5, 10)]
AGENTS = (10, 50, 100)
#: Checker findings that make a plan wrong (not merely incomplete).
HARD = {"conflict", "collision", "speed", "time", "gap", "length"}


def _scenario(base: Path, name: str, kind: str = "random") -> Path | None:
    path = base / "scen-mapf" / f"{name}-{kind}-1.scen"
    return path if path.exists() else None


def _starts(base: Path, grid: multigoal.OccupancyGrid, name: str, robots: int, seed: int) -> Any:
    scen = _scenario(base, name)
    if scen is not None:
        starts = [p.start for p in load_scen(scen)]
        if len(starts) >= robots:
            return np.array(starts[:robots])
    return None  # the planner draws them with the seed


def _record(plan: multigoal.Plan, grid: multigoal.OccupancyGrid, seconds: float, **setting: Any) -> dict[str, Any]:
    report = multigoal.check(grid, plan, fleet=True)
    planned = plan.status == "ok" and not plan.unvisited_goals
    # a partial plan reports its failed robots; a violation is a plan that is wrong where it claims a path
    violations = [p for p in report.problems if p.kind in HARD]
    return {**setting, "seconds": seconds, "status": str(plan.status), "planned": planned,
            "valid": report.valid, "violations": len(violations),
            "makespan": plan.makespan, "sum": plan.length, "unvisited": len(plan.unvisited_goals),
            "problems": [str(p) for p in report.problems[:3]]}


def fleet_case(base: Path, name: str, mode: str, robots: int, goals: int, seed: int,
               time_limit: float | None) -> dict[str, Any]:
    grid = multigoal.OccupancyGrid.load(base / "maps" / f"{name}.map")
    starts = _starts(base, grid, name, robots, seed)
    taken = set() if starts is None else {tuple(s) for s in starts.tolist()}
    pool = [g for g in multigoal.random_goals(grid, goals + robots, seed=seed).tolist() if tuple(g) not in taken]
    t = time.perf_counter()
    try:
        plan = multigoal.plan(grid, np.array(pool[:goals]), starts=starts, robots=robots, mode=mode, seed=seed,
                              time_limit=time_limit)
    except multigoal.MultigoalError as exc:
        return {"map": name, "mode": mode, "robots": robots, "goals": goals, "seed": seed, "refused": str(exc),
                "planned": False, "valid": False, "seconds": time.perf_counter() - t}
    return _record(plan, grid, time.perf_counter() - t, map=name, mode=mode, robots=robots, goals=goals, seed=seed)


def lacam(grid: multigoal.OccupancyGrid, tasks: list[Any], time_limit: float) -> dict[str, Any]:
    """pymapf's LaCAM on the same agents, if installed: a peer on its own motion model (4-connected
    unit steps, agents in cells), so its costs are in steps, not our continuous lengths."""
    try:
        import pymapf
    except ImportError:
        return {"lacam": "not installed"}
    agents = [pymapf.Agent(f"a{i}", (t.start[1], t.start[0]), (t.goals[0][1], t.goals[0][0]))
              for i, t in enumerate(tasks)]
    t0 = time.perf_counter()
    try:
        solution = pymapf.solve(pymapf.MAPFProblem(pymapf.GridMap(grid.blocked), agents), "lacam",
                                time_limit=time_limit)
    except Exception as exc:  # a peer's failure is a row, not a crash of the benchmark
        return {"lacam": f"error: {type(exc).__name__}", "lacam_s": time.perf_counter() - t0}
    ok = solution is not None and solution.is_valid()
    return {"lacam": "ok" if ok else "failed", "lacam_s": time.perf_counter() - t0,
            "lacam_soc": solution.sum_of_costs if ok else None, "lacam_makespan": solution.makespan if ok else None}


def mapf_case(base: Path, name: str, kind: str, agents: int, time_limit: float | None) -> dict[str, Any] | None:
    scen = _scenario(base, name, kind)
    if scen is None:
        return None
    grid = multigoal.OccupancyGrid.load(base / "maps" / f"{name}.map")
    if len(load_scen(scen)) < agents:
        return None  # the scenario has fewer agents
    tasks = load_tasks(scen, agents=agents)
    t = time.perf_counter()
    try:
        plan = multigoal.plan(grid, None, mode="assigned", tasks=tasks, open_tours=True, time_limit=time_limit)
    except multigoal.MultigoalError as exc:
        return {"map": name, "scen": kind, "agents": agents, "refused": str(exc), "planned": False, "valid": False,
                "seconds": time.perf_counter() - t}
    record = _record(plan, grid, time.perf_counter() - t, map=name, scen=kind, agents=agents)
    return {**record, **lacam(grid, tasks, time_limit or 30.0)}


def _mean(records: list[dict[str, Any]], field: str) -> str:
    return f"{statistics.fmean(r[field] for r in records):.1f}" if records else "-"


def _summary(records: list[dict[str, Any]], keys: list[str]) -> list[list[object]]:
    rows = []
    groups: dict[tuple[Any, ...], list[dict[str, Any]]] = {}
    for r in records:
        groups.setdefault(tuple(r[k] for k in keys), []).append(r)
    for key, rs in groups.items():
        ok = [r for r in rs if r["planned"] and r["valid"]]
        invalid = sum(r.get("violations", 0) > 0 for r in rs)
        rows.append([*key, f"{len(ok)}/{len(rs)}", invalid, _mean(ok, "makespan"), _mean(ok, "sum"),
                     f"{statistics.fmean(r['seconds'] for r in rs):.2f}", f"{max(r['seconds'] for r in rs):.2f}"])
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--maps", nargs="*")
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--time-limit", type=float, default=None)
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--json")
    args = parser.parse_args()
    base = shared_or_exit("movingai")
    names = args.maps or sorted(p.stem for p in (base / "maps").glob("*.map"))
    seeds = range(1, 2 if args.quick else args.seeds + 1)
    split = [(r, g) for r, g in SPLIT if not args.quick or (r <= 10 and g <= 100)]
    records: list[dict[str, Any]] = []
    for name in names:
        for seed in seeds:
            for robots, goals in split:
                records.append(fleet_case(base, name, "split", robots, goals, seed, args.time_limit))
            for robots, goals in VISIT_ALL:
                records.append(fleet_case(base, name, "visit-all", robots, goals, seed, args.time_limit))
        print(f"{name}: done", flush=True)
    header = ["map", "mode", "robots", "goals", "planned and valid", "with violations", "makespan", "sum", "mean s",
              "max s"]
    print(markdown_table(header, _summary(records, ["map", "mode", "robots", "goals"])), flush=True)
    print()
    if args.json:
        Path(args.json).write_text(json.dumps({"fleets": records}, indent=1))
    agents = AGENTS[: 2 if args.quick else 3]
    mapf = [m for name in names for kind in ("random", "even") for n in agents
            if (m := mapf_case(base, name, kind, n, args.time_limit)) is not None]
    header = ["map", "scenario", "agents", "planned and valid", "with violations", "makespan", "sum of costs", "mean s",
              "max s", "LaCAM", "LaCAM s", "LaCAM makespan (steps)", "LaCAM sum of costs (steps)"]
    rows = _summary(mapf, ["map", "scen", "agents"])
    for row, m in zip(rows, mapf, strict=True):  # one instance per group
        row += [m.get("lacam", "-"), f"{m['lacam_s']:.2f}" if "lacam_s" in m else "-",
                m.get("lacam_makespan") or "-", m.get("lacam_soc") or "-"]
    print(markdown_table(header, rows))
    if args.json:
        Path(args.json).write_text(json.dumps({"fleets": records, "mapf": mapf}, indent=1))


if __name__ == "__main__":
    main()
