"""How complete is the Boundary Node Method? BNM with no fallback on every scenario problem of
the MovingAI maps in ``../shared/data`` whose endpoints are connected (clearance 0.5).

    python benchmarks/bnm_success.py [--json FILE]

Prints per map: problems, BNM successes (%), and the mean ratio of the IFP and the PEM path to
the optimal 8-connected length listed in the scenario file.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

import multigoal
from multigoal.io.goals import load_scen
from _common import markdown_table, shared_or_exit

CASES = [
    ("arena.map", "scen/arena.map.scen"),
    ("den312d.map", "scen/den312d.map.scen"),
    ("Berlin_1_256.map", "scen/Berlin_1_256.map.scen"),
    ("room-32-32-4.map", "scen-mapf/room-32-32-4-random-1.scen"),
    ("room-64-64-8.map", "scen-mapf/room-64-64-8-random-1.scen"),
    ("maze-32-32-2.map", "scen-mapf/maze-32-32-2-random-1.scen"),
    ("maze-128-128-2.map", "scen-mapf/maze-128-128-2-random-1.scen"),
    ("random-32-32-10.map", "scen-mapf/random-32-32-10-random-1.scen"),
    ("random-64-64-10.map", "scen-mapf/random-64-64-10-random-1.scen"),
    ("warehouse-10-20-10-2-1.map", "scen-mapf/warehouse-10-20-10-2-1-random-1.scen"),
]


def run_map(base, map_name: str, scen: str) -> dict[str, object]:
    grid = multigoal.OccupancyGrid.load(base / "maps" / map_name)
    labels, _ = grid.components(0.5)
    ok = total = 0
    ifp_ratio, pem_ratio, failures = [], [], []
    t = time.perf_counter()
    for p in load_scen(base / scen):
        (sx, sy), (gx, gy) = p.start, p.goal
        if (sx, sy) == (gx, gy) or labels[sy, sx] < 0 or labels[sy, sx] != labels[gy, gx]:
            continue
        total += 1
        r = multigoal.find_path(grid, p.start, p.goal, planner="bnm", enhance="pem", fallback="none")
        if r.status != "ok":
            failures.append(f"{p.start}->{p.goal}: {r.message}")
            continue
        ok += 1
        ifp = float(np.hypot(*np.diff(r.initial_path, axis=0).T).sum())
        ifp_ratio.append(ifp / p.optimal_length)
        pem_ratio.append(r.length / p.optimal_length)
    return {"map": map_name, "problems": total, "reached": ok, "percent": 100.0 * ok / max(total, 1),
            "ifp_over_optimal": float(np.mean(ifp_ratio)), "pem_over_optimal": float(np.mean(pem_ratio)),
            "seconds": time.perf_counter() - t, "failures": failures[:5]}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--json", help="also write the rows to this file")
    args = parser.parse_args()
    base = shared_or_exit("movingai")
    records = [run_map(base, m, s) for m, s in CASES]
    rows = [[r["map"], r["problems"], r["reached"], f"{r['percent']:.2f}%", f"{r['ifp_over_optimal']:.2f}",
             f"{r['pem_over_optimal']:.2f}"] for r in records]
    total = sum(r["problems"] for r in records)
    reached = sum(r["reached"] for r in records)
    rows.append(["**all**", total, reached, f"{100.0 * reached / total:.2f}%", "", ""])
    print(markdown_table(["map", "connected problems", "BNM reached", "success", "IFP / optimal", "PEM / optimal"],
                         rows))
    for r in records:
        for f in r["failures"]:
            print(f"  {r['map']}: {f}")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump(records, f, indent=1)


if __name__ == "__main__":
    main()
