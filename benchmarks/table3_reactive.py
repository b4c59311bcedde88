"""Table 3 of the paper, both fleet methods: the 48x44 workspace, the three Table 2 goal sets,
1..6 robots in visit-all mode, `--runs` seeds per cell (the seed varies the default starts and
the GA). Each cell: robots planned fully (success), makespan (latest arrival), sum of the
robots' path lengths, and computing time, for `--fleet-method planned` and `reactive`, next to
the paper's Table 3 mean time. Every plan goes through the independent fleet checker.

    python benchmarks/table3_reactive.py [--runs 10] [--json FILE]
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
from table3 import PAPER_MEAN_S

METHODS = ("planned", "reactive")


def makespan(plan) -> float:
    return max((float(r.trajectory[-1, 0]) for r in plan.robots if r.trajectory is not None), default=0.0)


def mean(xs: list[float]) -> float:
    return float(np.mean(xs)) if xs else float("nan")


def run_cell(grid, goals, robots: int, method: str, runs: int) -> dict:
    times, spans, lengths, ok, invalid = [], [], [], 0, 0
    for seed in range(runs):
        t = time.perf_counter()
        plan = multigoal.plan(grid, goals, robots=robots, mode="visit-all", seed=seed, fleet=True,
                              fleet_method=method)
        times.append((time.perf_counter() - t) * 1e3)
        invalid += not multigoal.check(grid, plan, fleet=True).valid
        if plan.status == "ok":
            ok += 1
            spans.append(makespan(plan))
            lengths.append(plan.length)
    return {"ok": ok, "runs": runs, "invalid": invalid, "mean_ms": mean(times), "std_ms": float(np.std(times)),
            "makespan": mean(spans), "length": mean(lengths)}


def fmt(cell: dict) -> str:
    text = (f"{cell['ok']}/{cell['runs']} ok, span {cell['makespan']:.1f}, len {cell['length']:.1f}, "
            f"{cell['mean_ms']:.1f} ms")
    return text + (f" {cell['invalid']} INVALID" if cell["invalid"] else "")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=10)
    parser.add_argument("--json")
    args = parser.parse_args()
    grid = multigoal.data.load("paper-48x44.map")
    grid.model(0.5)
    records = []
    for scenario, pts in TABLE2_SCENARIOS.items():
        rows = []
        for robots in range(1, 7):
            row: list[object] = [robots, f"{PAPER_MEAN_S[scenario][robots - 1]:.2f} s"]
            for method in METHODS:
                cell = run_cell(grid, table2_goals(scenario), robots, method, args.runs)
                row.append(fmt(cell))
                records.append({"scenario": scenario, "robots": robots, "method": method, **cell,
                                "paper_mean_s": PAPER_MEAN_S[scenario][robots - 1]})
            rows.append(row)
        print(f"\n{scenario} scenario ({len(pts)} goals), {args.runs} seeds per cell; "
              "span = makespan, len = sum of path lengths (means over successful runs), ms = mean time per run\n")
        print(markdown_table(["robots", "paper Table 3 (mean time)", *METHODS], rows))
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump(records, f, indent=1)


if __name__ == "__main__":
    main()
