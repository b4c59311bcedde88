"""One query, four planners: BNM + PEM, A*, Theta*, and the exact shortest path.

    python examples/shortest_paths.py [OUT_DIR]

Writes OUT_DIR/shortest_paths.png and prints each length.
"""

import sys
from pathlib import Path

import multigoal
import multigoal.data
from matplotlib.figure import Figure

from multigoal.plot import draw_grid, save_figure


def main(out: Path) -> None:
    grid = multigoal.data.load("arena.map")
    start, goal = (3, 20), (45, 38)
    fig = Figure(figsize=(6, 6))
    ax = fig.add_subplot()
    draw_grid(ax, grid)
    for planner, enhance in [("bnm", "pem"), ("astar", "none"), ("theta", "none"), ("exact", "none")]:
        r = multigoal.find_path(grid, start, goal, planner=planner, enhance=enhance)
        print(f"{planner:6s} {enhance:5s} {r.best_length:8.3f} cells")
        ax.plot(r.path[:, 0], r.path[:, 1], label=f"{planner}+{enhance}: {r.best_length:.2f}")
    ax.legend(loc="lower left", fontsize=8)
    save_figure(fig, out / "shortest_paths.png")


if __name__ == "__main__":
    main(Path(sys.argv[1] if len(sys.argv) > 1 else "out/examples"))
