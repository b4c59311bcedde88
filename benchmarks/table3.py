"""Table 3 of the paper, reproduced: the 48x44 workspace, the three Table 2 goal sets,
1..6 robots in visit-all mode, 240 runs each (the seed varies the default starts and the GA),
the full fleet pipeline per run, every plan checked by the independent fleet checker.

    python benchmarks/table3.py [--runs 240] [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

import multigoal
import multigoal.data
from multigoal.environments import TABLE2_SCENARIOS, table2_goals
from _common import markdown_table

#: Table 3 of the paper: mean computational time in seconds per scenario for 1..6 robots.
PAPER_MEAN_S = {
    "first": [12.6479, 25.3430, 38.3126, 52.5791, 66.2990, 80.8070],
    "second": [11.8793, 24.2406, 36.4111, 48.9389, 61.7195, 76.3014],
    "third": [6.0778, 12.1266, 18.5977, 25.3420, 31.8260, 38.7869],
}


def run_cell(grid, goals, robots: int, runs: int) -> dict:
    times, failed, invalid = [], 0, 0
    for seed in range(runs):
        t = time.perf_counter()
        plan = multigoal.plan(grid, goals, robots=robots, mode="visit-all", seed=seed, fleet=True)
        times.append((time.perf_counter() - t) * 1e3)
        failed += plan.status != "ok"
        invalid += not multigoal.check(grid, plan, fleet=True).valid
    return {"mean_ms": float(np.mean(times)), "std_ms": float(np.std(times)), "failed": failed, "invalid": invalid}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=240)
    parser.add_argument("--json")
    args = parser.parse_args()
    grid = multigoal.data.load("paper-48x44.map")
    grid.model(0.5)
    rows, records = [], []
    for robots in range(1, 7):
        row: list[object] = [robots]
        for scenario in TABLE2_SCENARIOS:
            cell = run_cell(grid, table2_goals(scenario), robots, args.runs)
            paper = PAPER_MEAN_S[scenario][robots - 1]
            speedup = paper * 1e3 / cell["mean_ms"]
            row.append(f"{cell['mean_ms']:.2f} +- {cell['std_ms']:.2f} ({paper:.1f} s, {speedup:,.0f}x)"
                       + (f" {cell['failed']} partial" if cell["failed"] else "")
                       + (" INVALID" if cell["invalid"] else ""))
            records.append({"robots": robots, "scenario": scenario, **cell, "paper_mean_s": paper})
        rows.append(row)
    print(f"{args.runs} runs per cell; ours: mean +- std ms per run (the paper's mean, speed-up)\n")
    print(markdown_table(["robots", *[f"{s} scenario ({len(g)} goals)" for s, g in TABLE2_SCENARIOS.items()]], rows))
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump(records, f, indent=1)


if __name__ == "__main__":
    main()
