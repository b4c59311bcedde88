"""Scale targets of the reference planners and of obstacle-aware ordering.

    python benchmarks/scale.py [--queries 200] [--json FILE]

* exact shortest paths: time per query on the 256x256 Berlin map (scenario problems), with the
  check that exact <= Theta* and exact <= the scenario's 8-connected optimum; target < 1 s;
* geodesic distances between 200 random goals on each 512x512 MovingAI map; target < 1 s;
* ``order="best"`` on 1000 random points (time and gap to the GA and nearest neighbour).
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

import multigoal
from multigoal.io.goals import load_scen
from _common import markdown_table, shared_or_exit


def exact_queries(base, queries: int) -> dict:
    grid = multigoal.OccupancyGrid.load(base / "maps" / "Berlin_1_256.map")
    grid.model(0.5)
    problems = load_scen(base / "scen" / "Berlin_1_256.map.scen")
    problems = problems[:: max(1, len(problems) // queries)][:queries]
    times, worse = [], 0
    for p in problems:
        t = time.perf_counter()
        r = multigoal.find_path(grid, p.start, p.goal, planner="exact", exact_time_limit_ms=10_000)
        times.append((time.perf_counter() - t) * 1e3)
        theta = multigoal.find_path(grid, p.start, p.goal, planner="theta")
        if r.status != "ok" or r.optimal_length > theta.length + 1e-9 or r.optimal_length > p.optimal_length + 5e-4:
            worse += 1
    return {"map": "Berlin_1_256", "queries": len(problems), "mean_ms": float(np.mean(times)),
            "median_ms": float(np.median(times)), "max_ms": float(np.max(times)), "violations": worse}


def geodesic(base) -> list[dict]:
    out = []
    for name in ("random512-10-0", "32room_000", "maze512-8-0"):
        grid = multigoal.OccupancyGrid.load(base / "maps" / f"{name}.map")
        goals = multigoal.random_goals(grid, 200, seed=1)
        plan = multigoal.plan(grid, goals, order="nearest", distance="geodesic", planner="astar", enhance="none")
        out.append({"map": name, "goals": 200, "distances_ms": plan.timings_ms["distances"]})
    return out


def big_tour() -> dict:
    pts = np.random.default_rng(0).random((1000, 2)) * 1000
    res = {}
    for order in ("best", "ga", "nearest"):
        t = time.perf_counter()
        tour = multigoal.order_goals(pts, order=order)
        res[order] = ((time.perf_counter() - t) * 1e3, float(np.hypot(*np.diff(pts[tour + tour[:1]], axis=0).T).sum()))
    return res


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--queries", type=int, default=200)
    parser.add_argument("--json")
    args = parser.parse_args()
    base = shared_or_exit("movingai")
    ex = exact_queries(base, args.queries)
    print(markdown_table(["exact planner", "queries", "mean ms", "median ms", "max ms", "exact > theta or optimum"],
                         [[ex["map"], ex["queries"], f"{ex['mean_ms']:.1f}", f"{ex['median_ms']:.1f}",
                           f"{ex['max_ms']:.1f}", ex["violations"]]]))
    geo = geodesic(base)
    print()
    print(markdown_table(["geodesic matrix", "goals", "ms (2 cores)"],
                         [[g["map"], g["goals"], f"{g['distances_ms']:.0f}"] for g in geo]))
    tours = big_tour()
    print()
    best_len = tours["best"][1]
    print(markdown_table(["1000 random points", "ms", "length", "vs best"],
                         [[k, f"{ms:.0f}", f"{length:.0f}", f"{100 * (length / best_len - 1):+.1f}%"]
                          for k, (ms, length) in tours.items()]))
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump({"exact": ex, "geodesic": geo, "tours": tours}, f, indent=1)


if __name__ == "__main__":
    main()
