"""Table 1 of the paper, reproduced: single robot, three 67x109 environments, n = 2..20 goals,
200 random instances each, the full pipeline (GA + BNM + PEM) per instance.

    python benchmarks/table1.py [--instances 200] [--json FILE]

Prints mean and standard deviation of the time per instance in milliseconds (wall time of the
whole ``multigoal.plan`` call from Python, which includes goal validation, and the core's own
total), next to the paper's MATLAB seconds, and the ratio paper / ours.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

import multigoal
import multigoal.data
from _common import markdown_table

#: Table 1 of the paper: mean computational time in seconds, per environment, for n = 2..20.
PAPER_MEAN_S = {
    1: [4.9125, 5.1960, 5.3210, 5.4410, 5.6395, 5.6585, 5.7020, 5.7240, 5.7670, 5.8170],
    2: [4.8895, 5.1235, 5.2915, 5.4935, 5.7085, 5.8520, 5.9955, 6.0505, 6.1275, 6.1575],
    3: [4.5685, 4.8500, 5.0000, 5.0970, 5.1665, 5.2430, 5.3095, 5.3790, 5.4735, 5.5105],
}
GOAL_COUNTS = list(range(2, 21, 2))


def run_cell(grid: multigoal.OccupancyGrid, n: int, instances: int, seed0: int) -> dict[str, float]:
    wall, core, fallbacks = [], [], 0
    grid.model(0.5)  # the collision model is built once per map, as a user would keep it
    for k in range(instances):
        goals = multigoal.random_goals(grid, n, seed=seed0 + k)
        t = time.perf_counter()
        plan = multigoal.plan(grid, goals, seed=seed0 + k)
        wall.append((time.perf_counter() - t) * 1e3)
        core.append(plan.timings_ms["total"])
        fallbacks += plan.count("fallback")
        if plan.status != "ok":
            raise SystemExit(f"instance {k} (n={n}) has status {plan.status}")
    return {"mean_ms": float(np.mean(wall)), "std_ms": float(np.std(wall)), "core_mean_ms": float(np.mean(core)),
            "fallbacks": fallbacks}


def compact_table(records: list[dict]) -> str:
    """Goal counts as rows, each environment's mean +- std ms and the paper's seconds."""
    header = ["goals"] + [f"env {e}: ours ms (paper s)" for e in (1, 2, 3)] + ["speed-up (min)"]
    rows = []
    for n in GOAL_COUNTS:
        cells = [r for r in records if r["goals"] == n]
        row: list[object] = [n]
        row += [f"{r['mean_ms']:.2f} +- {r['std_ms']:.2f} ({r['paper_mean_s']:.2f})" for r in cells]
        row.append(f"{min(r['paper_mean_s'] * 1e3 / r['mean_ms'] for r in cells):,.0f}x")
        rows.append(row)
    return markdown_table(header, rows)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--instances", type=int, default=200)
    parser.add_argument("--json", help="also write the rows to this file")
    parser.add_argument("--compact", action="store_true", help="one row per goal count, environments side by side")
    args = parser.parse_args()
    rows, records = [], []
    for env in (1, 2, 3):
        grid = multigoal.data.load(f"paper-env{env}.map")
        for i, n in enumerate(GOAL_COUNTS):
            cell = run_cell(grid, n, args.instances, seed0=1000 * env + 100 * n)
            paper_ms = PAPER_MEAN_S[env][i] * 1e3
            rows.append([env, n, f"{cell['mean_ms']:.3f}", f"{cell['std_ms']:.3f}", f"{cell['core_mean_ms']:.3f}",
                         f"{PAPER_MEAN_S[env][i]:.4f}", f"{paper_ms / cell['mean_ms']:,.0f}x", cell["fallbacks"]])
            records.append({"environment": env, "goals": n, **cell, "paper_mean_s": PAPER_MEAN_S[env][i]})
    if args.compact:
        print(compact_table(records))
    else:
        print(markdown_table(["env", "goals", "mean ms", "std ms", "core ms", "paper s", "speed-up",
                              "fallback segments"], rows))
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump(records, f, indent=1)


if __name__ == "__main__":
    main()
