"""Fleet scale: split mode, 50 robots and 200 goals on a 64x64 and a 256x256 MovingAI map,
starts from the shared MAPF scenario files (their first 50 start cells), goals random free
cells; makespan, sum of lengths, time, and the independent check.

    python benchmarks/fleet_scale.py [--robots 50] [--goals 200] [--seeds 3] [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

import multigoal
from multigoal.io.goals import load_scen
from _common import markdown_table, shared_or_exit

CASES = [("random-64-64-10", "random-64-64-10-random-1"), ("room-64-64-8", "room-64-64-8-random-1"),
         ("Berlin_1_256", "Berlin_1_256-random-1")]


def run(base, name: str, scen: str, robots: int, goals: int, seed: int) -> dict:
    grid = multigoal.OccupancyGrid.load(base / "maps" / f"{name}.map")
    starts = np.array([p.start for p in load_scen(base / "scen-mapf" / f"{scen}.scen")[:robots]])
    taken = {tuple(s) for s in starts.tolist()}
    pool = [g for g in multigoal.random_goals(grid, goals + robots, seed=seed).tolist() if tuple(g) not in taken]
    targets = np.array(pool[:goals])
    t = time.perf_counter()
    plan = multigoal.plan(grid, targets, starts=starts, mode="split", distance="geodesic", seed=seed)
    elapsed = time.perf_counter() - t
    report = multigoal.check(grid, plan, fleet=True)
    return {"map": name, "seed": seed, "robots": robots, "goals": goals, "seconds": elapsed, "status": plan.status,
            "makespan": plan.makespan, "sum": plan.length, "valid": report.valid,
            "failed_robots": sorted({r.id for r in plan.robots for s in r.segments if s.status == "failed"})}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--robots", type=int, default=50)
    parser.add_argument("--goals", type=int, default=200)
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--json")
    args = parser.parse_args()
    base = shared_or_exit("movingai")
    records = [run(base, n, s, args.robots, args.goals, seed) for n, s in CASES for seed in range(args.seeds)]
    rows = []
    for name, _ in CASES:
        rs = [r for r in records if r["map"] == name]
        rows.append([name, args.robots, args.goals, f"{np.mean([r['seconds'] for r in rs]):.2f}",
                     f"{max(r['seconds'] for r in rs):.2f}", f"{np.mean([r['makespan'] for r in rs]):.1f}",
                     f"{np.mean([r['sum'] for r in rs]):.0f}", sum(r["status"] == "ok" for r in rs),
                     sum(r["valid"] for r in rs)])
    print(markdown_table(["map", "robots", "goals", "mean s", "max s", "makespan", "sum of lengths", "ok plans",
                          "checked valid"], rows))
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump(records, f, indent=1)


if __name__ == "__main__":
    main()
