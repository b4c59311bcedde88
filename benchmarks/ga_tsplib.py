"""Benchmark of the goal-ordering GA on TSPLIB ``EUC_2D`` instances.

Runs ``multigoal.order_goals(order="ga")`` with several seeds on every instance of
``../shared/data/tsplib`` (relative to the project root), measures each tour with TSPLIB's
rounded ``EUC_2D`` rule, compares it with the published optimum in ``bestSolutions.txt``, and
prints a Markdown table. The nearest-neighbour order (``order="nearest"``) is shown for
comparison.

The GA minimises unrounded Euclidean length, while the optima are for the rounded metric. The gap
is therefore a slightly pessimistic measure of how well the GA solves its own problem.

Usage::

    python benchmarks/ga_tsplib.py [--seeds 5] [--population N] [--generations N] [--stall N]
                                   [--json rows.json]
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from multigoal import GA_DEFAULTS, order_goals
from multigoal.io.tsplib import TspInstance, load_best_solutions, load_tour, load_tsp, tsplib_length

ROOT = Path(__file__).resolve().parents[1]
TSPLIB_DIR = ROOT.parent / "shared" / "data" / "tsplib"
TSPLIB_DIR_SHOWN = "../shared/data/tsplib"


@dataclass(frozen=True)
class Row:
    """The results on one instance. Lengths are EUC_2D (rounded); gaps are percent above the
    optimum."""

    instance: str
    n: int
    optimum: int
    seeds: int
    ga_lengths: list[int]
    ga_mean_length: float
    ga_mean_gap_pct: float
    ga_best_gap_pct: float
    ga_mean_time_ms: float
    nearest_length: int
    nearest_gap_pct: float


def gap_pct(length: float, optimum: int) -> float:
    """Percent by which ``length`` exceeds ``optimum``."""
    return 100.0 * (length - optimum) / optimum


def instance_names(folder: Path) -> list[str]:
    """The instances of the folder that have a ``.tsp`` file, ordered by size, then by name."""
    names = [p.name.removesuffix(".tsp") for p in folder.glob("*.tsp")]
    return sorted(names, key=lambda name: (load_tsp(folder / f"{name}.tsp").dimension, name))


def check_opt_tour(folder: Path, inst: TspInstance, optimum: int) -> None:
    """Exit if the instance's ``.opt.tour`` (when present) does not have the listed optimum
    under EUC_2D. This guards the length rule and the data."""
    tour_path = folder / f"{inst.name}.opt.tour"
    if tour_path.is_file():
        length = tsplib_length(inst.coords, load_tour(tour_path))
        if length != optimum:
            sys.exit(f"{tour_path.name}: length {length} differs from bestSolutions.txt ({optimum})")


def run_instance(inst: TspInstance, optimum: int, seeds: int, ga: dict[str, Any]) -> Row:
    """Run the GA with seeds 0..seeds-1 and the nearest-neighbour order on one instance."""
    lengths: list[int] = []
    times_ms: list[float] = []
    for seed in range(seeds):
        start = time.perf_counter()
        tour = order_goals(inst.coords, order="ga", seed=seed, ga=ga)
        times_ms.append(1000.0 * (time.perf_counter() - start))
        lengths.append(tsplib_length(inst.coords, tour))
    nearest = tsplib_length(inst.coords, order_goals(inst.coords, order="nearest"))
    mean = statistics.fmean(lengths)
    return Row(instance=inst.name, n=inst.dimension, optimum=optimum, seeds=seeds, ga_lengths=lengths,
               ga_mean_length=mean, ga_mean_gap_pct=gap_pct(mean, optimum),
               ga_best_gap_pct=gap_pct(min(lengths), optimum), ga_mean_time_ms=statistics.fmean(times_ms),
               nearest_length=nearest, nearest_gap_pct=gap_pct(nearest, optimum))


def markdown_table(rows: list[Row]) -> str:
    """The rows as a Markdown table, with a last line averaging the gaps over the instances."""
    lines = ["| instance | n | optimum | GA mean length | GA mean gap % | GA best gap % | GA mean time ms "
             "| NN length | NN gap % |",
             "|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        lines.append(f"| {r.instance} | {r.n} | {r.optimum} | {r.ga_mean_length:.1f} | {r.ga_mean_gap_pct:.2f} "
                     f"| {r.ga_best_gap_pct:.2f} | {r.ga_mean_time_ms:.1f} | {r.nearest_length} "
                     f"| {r.nearest_gap_pct:.2f} |")
    if rows:
        lines.append(f"| **mean** | | | | **{statistics.fmean(r.ga_mean_gap_pct for r in rows):.2f}** "
                     f"| {statistics.fmean(r.ga_best_gap_pct for r in rows):.2f} "
                     f"| {statistics.fmean(r.ga_mean_time_ms for r in rows):.1f} | "
                     f"| {statistics.fmean(r.nearest_gap_pct for r in rows):.2f} |")
    return "\n".join(lines)


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    """The command line."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", type=int, default=5, help="GA runs per instance, seeds 0..N-1 (default 5)")
    parser.add_argument("--population", type=int, help=f"GA population (default {GA_DEFAULTS['population']})")
    parser.add_argument("--generations", type=int, help=f"GA generations (default {GA_DEFAULTS['generations']})")
    parser.add_argument("--stall", type=int, help=f"GA stall limit (default {GA_DEFAULTS['stall']})")
    parser.add_argument("--json", type=Path, metavar="FILE", help="also write the rows as JSON to FILE")
    args = parser.parse_args(argv)
    if args.seeds < 1:
        parser.error("--seeds must be at least 1")
    return args


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark and print the table."""
    args = parse_args(argv)
    if not TSPLIB_DIR.is_dir():
        sys.exit(f"TSPLIB data not found: expected the folder {TSPLIB_DIR_SHOWN} relative to the project root "
                 f"({TSPLIB_DIR})")
    ga = {key: value for key in ("population", "generations", "stall")
          if (value := getattr(args, key)) is not None}
    best = load_best_solutions(TSPLIB_DIR / "bestSolutions.txt")
    rows = []
    for name in instance_names(TSPLIB_DIR):
        inst = load_tsp(TSPLIB_DIR / f"{name}.tsp")
        if name not in best:
            sys.exit(f"{name}: no optimum in bestSolutions.txt")
        check_opt_tour(TSPLIB_DIR, inst, best[name])
        rows.append(run_instance(inst, best[name], args.seeds, ga))
    settings = {**GA_DEFAULTS, **ga}
    print(f"GA on TSPLIB ({TSPLIB_DIR_SHOWN}), seeds 0..{args.seeds - 1}, settings "
          + ", ".join(f"{k}={v}" for k, v in settings.items()))
    print("Lengths use EUC_2D rounding; gap % = 100 * (length - optimum) / optimum; "
          "NN = nearest neighbour from node 1.")
    print()
    print(markdown_table(rows))
    if args.json is not None:
        payload = {"data": TSPLIB_DIR_SHOWN, "seeds": args.seeds, "ga": settings, "rows": [asdict(r) for r in rows]}
        args.json.write_text(json.dumps(payload, indent=2) + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
