"""Speed of the ``exact`` planner (the Euclidean shortest path at the clearance) on a 256x256 map.

    python benchmarks/exact_speed.py [--map Berlin_1_256] [--every 5] [--clearance 0.5]

Runs every ``--every``-th query of the map's MovingAI scenario file (all buckets, short to long)
with ``multigoal.find_path(grid, start, goal, planner="exact")`` after one warm-up query (the
collision model and its corners are built once per grid and clearance), and prints the mean,
median and max time per query (wall clock, and the CPU time of the process, which a busy machine
disturbs less), then checks each length against A* on the same query: the exact
length is at most the A* (octile) length and at least the straight-line distance.
Data: ``../shared/data/movingai`` relative to the project root.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

import multigoal
from multigoal.io.goals import load_scen
from _common import markdown_table, shared_or_exit


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--map", default="Berlin_1_256")
    parser.add_argument("--every", type=int, default=5, help="run every N-th query of the scenario file")
    parser.add_argument("--clearance", type=float, default=0.5)
    args = parser.parse_args()
    grid = multigoal.OccupancyGrid.load(shared_or_exit("movingai", "maps", f"{args.map}.map"))
    problems = load_scen(shared_or_exit("movingai", "scen", f"{args.map}.map.scen"))[::args.every]
    multigoal.find_path(grid, problems[0].start, problems[0].goal, planner="exact", clearance=args.clearance)
    times, cpu, worst, bad = [], [], (0.0, None), []
    for p in problems:
        t, c = time.perf_counter(), time.process_time()
        exact = multigoal.find_path(grid, p.start, p.goal, planner="exact", clearance=args.clearance)
        ms = (time.perf_counter() - t) * 1e3
        cpu.append((time.process_time() - c) * 1e3)
        times.append(ms)
        worst = max(worst, (ms, p), key=lambda w: w[0])
        astar = multigoal.find_path(grid, p.start, p.goal, planner="astar", clearance=args.clearance)
        straight = math.dist(p.start, p.goal)
        if exact.status == "failed" or not straight - 1e-9 <= exact.length <= astar.length + 1e-9:
            bad.append((p.line, exact.status, exact.length, astar.length, straight))
    ms_worst, p_worst = worst
    print(f"{args.map}, clearance {args.clearance}: {len(problems)} scenario queries (every {args.every}-th)\n")
    print(markdown_table(["queries", "mean ms", "median ms", "max ms", "mean CPU ms", "max CPU ms",
                          "slowest query (line: start -> goal)", "length checks failed"],
                         [[len(times), f"{statistics.fmean(times):.2f}", f"{statistics.median(times):.2f}",
                           f"{ms_worst:.1f}", f"{statistics.fmean(cpu):.2f}", f"{max(cpu):.1f}",
                           f"{p_worst.line}: {p_worst.start} -> {p_worst.goal}", len(bad)]]))
    for line, status, length, a_len, straight in bad:
        print(f"  line {line}: {status}, exact {length:.6f}, A* {a_len:.6f}, straight {straight:.6f}")


if __name__ == "__main__":
    main()
