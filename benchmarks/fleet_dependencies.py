"""Deriving the dependency graph of long visit-all fleets (``multigoal.execution.fleet_dependencies``).

    python benchmarks/fleet_dependencies.py [--goals 5] [--seed 1] [--case maze512-8-0:20 ...]

Plans each case (a shared MovingAI map and a number of robots, visit-all, ``--goals`` random goals,
seeded) and times, in the same run, the derivation of its dependencies: wall and CPU seconds, with
the trajectory points it starts from and the dependencies found. The default cases are 20 and 8
robots on maze512-8-0 and 20 on Berlin_1_256.
"""

from __future__ import annotations

import argparse
import time

import multigoal
from multigoal.execution import fleet_dependencies
from _common import markdown_table, shared_or_exit

CASES = ["maze512-8-0:20", "maze512-8-0:8", "Berlin_1_256:20"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--goals", type=int, default=5)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--case", action="append", metavar="MAP:ROBOTS",
                        help=f"a map of ../shared/data/movingai/maps and a fleet size (default: {' '.join(CASES)})")
    args = parser.parse_args()
    rows = []
    for case in args.case or CASES:
        name, robots = case.rsplit(":", 1)
        grid = multigoal.OccupancyGrid.load(shared_or_exit("movingai", "maps", f"{name}.map"))
        goals = multigoal.random_goals(grid, args.goals, seed=args.seed)
        start = time.perf_counter()
        plan = multigoal.plan(grid, goals, robots=int(robots), mode="visit-all", seed=args.seed)
        planned = time.perf_counter() - start
        points = sum(len(r.trajectory) for r in plan.robots if r.trajectory is not None)
        wall, cpu = time.perf_counter(), time.process_time()
        deps = fleet_dependencies(plan)
        wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
        found = "not executable" if deps is None else sum(len(d) for d in deps)
        rows.append([name, robots, points, f"{planned:.2f}", f"{wall:.3f}", f"{cpu:.3f}", found])
        print(f"{name} {robots} robots: dependencies in {wall:.3f} s ({cpu:.3f} s CPU)", flush=True)
    print()
    print(markdown_table(["map", "robots", "trajectory points", "plan s", "dependencies s", "CPU s", "dependencies"],
                         rows))


if __name__ == "__main__":
    main()
