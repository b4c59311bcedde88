"""The paper's pipeline on one of its workspaces: GA order, BNM initial path, PEM path.

    python examples/paper_tour.py [OUT_DIR]

Writes OUT_DIR/paper_tour.png (like the paper's Figure 9) and prints the lengths.
"""

import sys
from pathlib import Path

import multigoal
import multigoal.data
from multigoal.demo import initial_length
from multigoal.plot import plot_plan, save_figure


def main(out: Path) -> None:
    grid = multigoal.data.load("paper-env1.map")
    goals = multigoal.random_goals(grid, 20, seed=1)
    plan = multigoal.plan(grid, goals, seed=1)  # order="ga", planner="bnm", enhance="pem"
    assert multigoal.check(grid, plan).valid
    print(f"IFP {initial_length(plan):.1f} cells, PEM {plan.length:.1f} cells, {plan.timings_ms['total']:.1f} ms")
    save_figure(plot_plan(grid, plan), out / "paper_tour.png")


if __name__ == "__main__":
    main(Path(sys.argv[1] if len(sys.argv) > 1 else "out/examples"))
