"""Makes the pictures of the documentation with the multigoal command itself, on the bundled maps.

    python docs/make_images.py [--out docs/images] [--dpi 85]

The documentation build (``make docs``) calls :func:`make_images` into the site, so the site's
pictures are always the current code's; ``docs/images`` holds the same pictures for the README
and for reading the Markdown files on their own.

Every picture is written by ``multigoal render`` (or ``animate``) from plans that ``multigoal
plan`` and ``multigoal compare`` write here first; the results CSV of Figures 8 and 12 is
measured here too, with a few instances per cell (``results.csv``, next to the pictures). Run it
again after a change to the pictures: nothing in docs/images is drawn by hand.
"""

from __future__ import annotations

import argparse
import csv
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import multigoal
import multigoal.data
from multigoal.cli import main as multigoal_cli
from multigoal.environments import table2_goals

HERE = Path(__file__).resolve().parent


def run(*argv: str) -> None:
    """``multigoal ARGV``, which must succeed."""
    code = multigoal_cli(list(argv))
    if code != 0:
        sys.exit(f"multigoal {' '.join(argv)} exited {code}")


def measure(path: Path, instances: int) -> Path:
    """A results CSV like the paper's Tables 1 and 3, from ``instances`` plans per cell."""
    rows = []
    for env in (1, 2, 3):
        grid = multigoal.data.load(f"paper-env{env}.map")
        for goals in range(2, 21, 2):
            times = []
            for k in range(instances):
                points = multigoal.random_goals(grid, goals, seed=k)
                t = time.perf_counter()
                multigoal.plan(grid, points, seed=k)
                times.append(time.perf_counter() - t)
            rows.append([f"env{env}", goals, 1, np.mean(times), np.std(times), instances])
    grid = multigoal.data.load("paper-48x44.map")
    for scenario in ("first", "second", "third"):
        for robots in range(1, 7):
            times = []
            for k in range(instances):
                t = time.perf_counter()
                multigoal.plan(grid, table2_goals(scenario), robots=robots, mode="visit-all", seed=k)
                times.append(time.perf_counter() - t)
            rows.append([scenario, len(table2_goals(scenario)), robots, np.mean(times), np.std(times), instances])
    with path.open("w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["suite", "goals", "robots", "seconds", "std", "instances"])
        writer.writerows([r[:3] + [f"{r[3]:.6f}", f"{r[4]:.6f}", r[5]] for r in rows])
    return path


def make_images(out: Path, dpi: int = 85, instances: int = 5, view: bool = False) -> None:
    """Every picture into ``out`` (and, with ``view``, ``view.html``: the browser viewer on the
    fleet plan)."""
    out.mkdir(parents=True, exist_ok=True)
    env1, small = str(multigoal.data.path("paper-env1.map")), str(multigoal.data.path("paper-48x44.map"))
    d = str(dpi)
    with tempfile.TemporaryDirectory() as scratch:
        work = Path(scratch)
        goals = work / "table2-first.csv"
        goals.write_text("\n".join(f"{x},{y}" for x, y in table2_goals("first")) + "\n")
        run("plan", env1, "--random-goals", "20", "--seed", "0", "--out", str(work / "one"))
        run("plan", small, "--goals", str(goals), "--robots", "5", "--mode", "visit-all", "--out",
            str(work / "fleet"))
        run("compare", env1, "--random-goals", "12", "--seed", "3", "--combination", "paper", "--combination",
            "astar", "--combination", "exact", "--out", str(work / "compare"))
        one, fleet = str(work / "one" / "plan.json"), str(work / "fleet" / "plan.json")
        for kind in ("paper", "tour", "initial", "path"):
            run("render", env1, one, "--what", kind, "--out", str(out / f"{kind}.png"), "--dpi", d)
        run("render", env1, one, "--what", "paper", "--resolution", "0.05", "--origin", "1.5,-2,0", "--out",
            str(out / "paper-metres.png"), "--dpi", d)
        run("render", env1, one, "--what", "potential", "--segment", "4", "--out", str(out / "potential.png"),
            "--dpi", d)
        run("render", env1, str(work / "compare"), "--what", "compare", "--out", str(out / "compare.png"), "--dpi", d)
        run("render", small, fleet, "--what", "fleet", "--out", str(out / "fleet.png"), "--dpi", d)
        run("render", small, fleet, "--what", "snapshots", "--times", "0,20,40,60,126.6", "--out",
            str(out / "snapshots.png"), "--dpi", d)
        run("render", small, fleet, "--what", "robots-sweep", "--out", str(out / "robots-sweep.png"), "--dpi", d)
        run("animate", small, fleet, "--out", str(out / "animation.gif"), "--fps", "6", "--duration", "5",
            "--dpi", "60")
        if view:
            run("view", small, fleet, "--out", str(out / "view.html"), "--title", "Table 2, first goal set, 5 robots")
    results = measure(out / "results.csv", instances)
    run("render", "--what", "figures", "--results", str(results), "--out", str(out / "figures.png"), "--dpi", d)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=HERE / "images")
    parser.add_argument("--dpi", type=int, default=85)
    parser.add_argument("--instances", type=int, default=5, help="plans per cell of results.csv")
    args = parser.parse_args()
    make_images(args.out, args.dpi, args.instances)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
