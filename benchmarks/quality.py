"""Quality report over the MovingAI maps: ``multigoal.compare`` with the five default
combinations on random goal sets of every map in ``../shared/data``; mean gap of each to the
exact planner's tour, and mean time.

    python benchmarks/quality.py [--goals 10] [--instances 3] [--json FILE]
"""

from __future__ import annotations

import argparse
import json

import numpy as np

import multigoal
from _common import markdown_table, shared_or_exit

MAPS = ["arena", "den312d", "room-32-32-4", "room-64-64-8", "maze-32-32-2", "random-64-64-10",
        "warehouse-10-20-10-2-1", "Berlin_1_256", "maze-128-128-2"]


def run(goals: int, instances: int) -> list[dict]:
    base = shared_or_exit("movingai", "maps")
    records = []
    for name in MAPS:
        grid = multigoal.OccupancyGrid.load(base / f"{name}.map")
        for k in range(instances):
            targets = multigoal.random_goals(grid, goals, seed=k)
            rows = multigoal.compare(grid, targets, seed=k)
            exact = next(r for r in rows if r.name == "exact")
            for r in rows:
                if not r.valid:
                    raise SystemExit(f"{name}: {r.name} produced an invalid plan")
                records.append({"map": name, "instance": k, "combination": r.name, "length": r.length,
                                "gap_to_exact": r.length / exact.length - 1.0, "time_ms": r.time_ms,
                                "fallbacks": r.fallbacks})
    return records


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--goals", type=int, default=10)
    parser.add_argument("--instances", type=int, default=3)
    parser.add_argument("--json")
    args = parser.parse_args()
    records = run(args.goals, args.instances)
    combos = list(dict.fromkeys(r["combination"] for r in records))
    rows = []
    for name in MAPS:
        row: list[object] = [name]
        for c in combos:
            gaps = [r["gap_to_exact"] for r in records if r["map"] == name and r["combination"] == c]
            row.append(f"{100 * np.mean(gaps):.1f}%")
        rows.append(row)
    mean_row: list[object] = ["**mean gap**"]
    time_row: list[object] = ["mean time ms"]
    for c in combos:
        mean_row.append(f"**{100 * np.mean([r['gap_to_exact'] for r in records if r['combination'] == c]):.1f}%**")
        time_row.append(f"{np.mean([r['time_ms'] for r in records if r['combination'] == c]):.1f}")
    print(f"{args.goals} random goals, {args.instances} instances per map; gap of the tour length to the exact "
          "planner's tour (same clearance 0.5)\n")
    print(markdown_table(["map", *combos], rows + [mean_row, time_row]))
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump(records, f, indent=1)


if __name__ == "__main__":
    main()
