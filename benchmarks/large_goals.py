"""Large goal sets: ``order="best", distance="geodesic"`` on the 512x512 MovingAI maps.

    python benchmarks/large_goals.py [--goals 1000 5000] [--maps random512-10-0 maze512-8-0]
                                     [--planner astar] [--enhance pem] [--seed 0]

Each case (map, goal count) runs in a fresh process, so that its peak resident memory
(``ru_maxrss``) is its own: the map is loaded, ``count`` seeded random goals are drawn, and one
plan is made. Printed per case: the plan's stage times (``timings_ms``), the total wall time of
``plan()``, the peak memory of the process, the plan's status and length.

Above ``GEODESIC_FULL_LIMIT`` goals (a core constant, 500), ``order="best"`` reads geodesic
distances only between each goal and its nearest goals; the full n x n matrix is the path below
it. ``cargo bench -p multigoal-core --bench large_goals`` compares both paths on the same goals
(distances and ordering only, where the full matrix is feasible).
Data: ``../shared/data/movingai/maps`` relative to the project root.
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import time

from _common import markdown_table, shared_or_exit


def one(map_name: str, count: int, planner: str, enhance: str, seed: int) -> dict[str, object]:
    """Plans one case in this process and returns its figures."""
    import multigoal

    grid = multigoal.OccupancyGrid.load(shared_or_exit("movingai", "maps", f"{map_name}.map"))
    goals = multigoal.random_goals(grid, count, seed=seed)
    t = time.perf_counter()
    plan = multigoal.plan(grid, goals, order="best", distance="geodesic", planner=planner, enhance=enhance,
                          seed=seed)
    total = time.perf_counter() - t
    peak_kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return {"map": map_name, "goals": count, "timings_ms": plan.timings_ms, "total_s": total,
            "peak_mb": peak_kb / 1024, "status": plan.status, "length": plan.length}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--goals", type=int, nargs="+", default=[1000, 5000])
    parser.add_argument("--maps", nargs="+", default=["random512-10-0", "maze512-8-0"])
    parser.add_argument("--planner", default="astar")
    parser.add_argument("--enhance", default="pem")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--one", nargs=2, metavar=("MAP", "COUNT"), help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.one:
        print(json.dumps(one(args.one[0], int(args.one[1]), args.planner, args.enhance, args.seed)))
        return
    rows = []
    for map_name in args.maps:
        for count in args.goals:
            out = subprocess.run([sys.executable, __file__, "--one", map_name, str(count), "--planner", args.planner,
                                  "--enhance", args.enhance, "--seed", str(args.seed)],
                                 check=True, capture_output=True, text=True).stdout
            r = json.loads(out)
            t = r["timings_ms"]
            stages = ", ".join(f"{k.removesuffix('_ms')} {v:.0f}" for k, v in t.items() if k != "total_ms" and v >= 1)
            rows.append([map_name, count, f"{r['total_s']:.2f}", f"{r['peak_mb']:.0f}", stages, r["status"],
                         f"{r['length']:.1f}"])
            print(f"{map_name} {count} goals: {r['total_s']:.2f} s, peak {r['peak_mb']:.0f} MB ({stages})",
                  file=sys.stderr)
    print(f"order best, distance geodesic, planner {args.planner}, enhance {args.enhance}, seed {args.seed}\n")
    print(markdown_table(["map", "goals", "plan() s", "peak MB", "stages (ms)", "status", "length"], rows))


if __name__ == "__main__":
    main()
