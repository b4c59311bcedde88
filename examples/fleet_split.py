"""A fleet sharing the goals: 6 robots, 30 goals, min-makespan allocation, timed
conflict-free trajectories checked by the independent checker, and an animation.

    python examples/fleet_split.py [OUT_DIR]
"""

import sys
from pathlib import Path

import multigoal
import multigoal.data
from multigoal.plot import animate_fleet, plot_plan, save_figure


def main(out: Path) -> None:
    grid = multigoal.data.load("arena.map")
    goals = multigoal.random_goals(grid, 30, seed=2)
    plan = multigoal.plan(grid, goals, robots=6, mode="split", distance="geodesic", seed=2)
    report = multigoal.check(grid, plan)  # includes the continuous-time separation check
    print(f"status {plan.status}, makespan {plan.makespan:.1f}, sum {plan.length:.1f}, valid {report.valid}")
    save_figure(plot_plan(grid, plan, show_initial=False), out / "fleet_split.png")
    animate_fleet(grid, plan, out / "fleet_split.gif", max_frames=40)


if __name__ == "__main__":
    main(Path(sys.argv[1] if len(sys.argv) > 1 else "out/examples"))
