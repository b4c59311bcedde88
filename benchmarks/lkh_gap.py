"""`order best` against LKH-3 (elkai, runs=1) on uniform random points, in one process: the
gap of our tour to elkai's and both times, per point count and time budget.

    python benchmarks/lkh_gap.py [--sizes 200,1000,2000] [--budgets 1,5,10] [--seeds 3] [--runs 1] [--out FILE]

Rows per point set, budget and run (`--runs` seeds of our search on each point set: one run
per set moves the mean by 0.02% at 1000 points), then a summary per size and budget: mean and
worst gap, mean time, and time as a fraction of elkai's.

elkai needs integer distances: both tours are measured on the same matrix of Euclidean
distances x 1000 rounded, over points in a 1000 x 1000 square. Our time is the whole
`order_goals` call (its `best_time_limit_ms` is the budget); a budget that is overrun shows as
time above it; its CPU time is that of the process during the call (our two searches run on
two threads at once, elkai on one, so its CPU time is its time).
elkai (`pip install elkai`, in benchmarks/requirements.txt) is optional: without
it only our lengths and times are printed. It takes minutes at 5000 points.
"""

from __future__ import annotations

import argparse
import datetime
import math
import time
from pathlib import Path

import numpy as np

import multigoal


#: Our seeds on one point set: the set's seed, then this far apart.
RUN_SEED_STEP = 100


def make_points(n: int, seed: int, layout: str) -> np.ndarray:
    """`n` points in a 1000 x 1000 square: uniform, or around 15 uniform centres."""
    rng = np.random.default_rng(seed)
    if layout == "uniform":
        return rng.random((n, 2)) * 1000
    centres = rng.random((15, 2)) * 1000
    return centres[rng.integers(0, 15, n)] + rng.normal(0, 20, (n, 2))


def tour_length(d: np.ndarray, tour: list[int]) -> int:
    """The closed tour's length on the integer matrix."""
    return int(sum(d[a, b] for a, b in zip(tour, tour[1:] + tour[:1], strict=True)))


def matrix(points: np.ndarray) -> np.ndarray:
    diff = points[:, None, :] - points[None, :, :]
    d: np.ndarray = np.rint(np.hypot(diff[..., 0], diff[..., 1]) * 1000).astype(np.int64)
    return d


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="200,1000,2000,5000", help="point counts, comma-separated")
    parser.add_argument("--budgets", default="1,10", help="time budgets of order best, seconds")
    parser.add_argument("--seeds", type=int, default=3, help="point sets per size")
    parser.add_argument("--runs", type=int, default=1, help="runs of our search per point set and budget (seeds)")
    parser.add_argument("--layout", choices=["uniform", "clustered"], default="uniform",
                        help="uniform points, or Gaussian clusters (15, sigma 20) as goal sets in rooms often are")
    parser.add_argument("--out", type=Path, help="also write the summary (and rows) as a Markdown section")
    args = parser.parse_args()
    try:
        import elkai  # type: ignore[import-untyped, import-not-found, unused-ignore]
    except ImportError:
        elkai = None
        print("elkai not installed: our lengths and times only")
    lines = ["| n | point set | budget s | run seed | best length | best s | best CPU s | elkai length | elkai s "
             "| gap to elkai | time / elkai |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    print("\n".join(lines))
    rows: list[tuple[int, float, float, float, float, float]] = []
    for n in (int(v) for v in args.sizes.split(",")):
        for seed in range(args.seeds):
            points = make_points(n, seed, args.layout)
            d = matrix(points)
            ref, ref_s = math.nan, math.nan  # float: NaN without elkai
            if elkai is not None:
                t = time.perf_counter()
                ref = tour_length(d, list(elkai.DistanceMatrix(d.tolist()).solve_tsp(runs=1))[:n])
                ref_s = time.perf_counter() - t
            for budget in (float(v) for v in args.budgets.split(",")):
                for run_seed in range(seed, seed + RUN_SEED_STEP * args.runs, RUN_SEED_STEP):
                    t, cpu = time.perf_counter(), time.process_time()
                    tour = multigoal.order_goals(points, order="best", seed=run_seed, best_time_limit_ms=budget * 1000)
                    ours_s, ours_cpu = time.perf_counter() - t, time.process_time() - cpu
                    ours = tour_length(d, list(tour))
                    gap = 100 * (ours / ref - 1) if math.isfinite(ref) else math.nan
                    rows.append((n, budget, gap, ours_s, ref_s, ours_cpu))
                    lines.append(f"| {n} | {seed} | {budget:g} | {run_seed} | {ours} | {ours_s:.2f} | {ours_cpu:.2f} "
                                 f"| {ref} | {ref_s:.2f} | {gap:.3f}% | {ours_s / ref_s:.3f} |")
                    print(lines[-1], flush=True)
    summary = summarise(rows)
    print("\n" + "\n".join(summary))
    if args.out is not None:
        write_section(args, summary, lines)
    return 0


def write_section(args: argparse.Namespace, summary: list[str], lines: list[str]) -> None:
    """The summary and the rows as a section of the benchmark results; appended to `args.out`
    when it already holds rows of other sizes (a second invocation with other sizes)."""
    command = (f"`python benchmarks/lkh_gap.py --sizes {args.sizes} --budgets {args.budgets} "
               f"--seeds {args.seeds} --runs {args.runs} --layout {args.layout} --out {args.out}`")
    text = "\n".join([f"{args.layout.capitalize()} points. Command: {command}, {datetime.date.today().isoformat()}.",
                      "", *summary, "",
                      "<details><summary>every run</summary>", "", *lines, "", "</details>", ""])
    old = args.out.read_text(encoding="utf-8") if args.out.is_file() else HEADER
    args.out.write_text(old + "\n" + text, encoding="utf-8")


#: The start of the Markdown file of `--out`.
HEADER = """## lkh_gap: `order best` against LKH-3 (elkai, runs=1) on random points

Both tours on the same integer matrix (Euclidean x 1000, rounded) over points in a 1000 x 1000
square (uniform, or in 15 Gaussian clusters); gap of our tour to elkai's, our time (the whole `order_goals` call with
`best_time_limit_ms` = the budget) and elkai's, in one process. Not part of `make bench` (elkai
takes minutes at 5000 points).
"""


def summarise(rows: list[tuple[int, float, float, float, float, float]]) -> list[str]:
    """Mean and worst gap, mean times, per size and budget, as Markdown table lines."""
    out = ["| n | budget s | runs | mean gap | worst gap | best s | best CPU s | elkai s | time / elkai |",
           "|---|---|---|---|---|---|---|---|---|"]
    for key in sorted({(n, b) for n, b, *_ in rows}):
        cell = [r for r in rows if (r[0], r[1]) == key]
        gaps = [r[2] for r in cell]
        ours, ref, cpu = (sum(r[k] for r in cell) / len(cell) for k in (3, 4, 5))
        out.append(f"| {key[0]} | {key[1]:g} | {len(cell)} | {sum(gaps) / len(gaps):.3f}% | {max(gaps):.3f}% | "
                   f"{ours:.2f} | {cpu:.2f} | {ref:.1f} | {ours / ref:.3f} |")
    return out


if __name__ == "__main__":
    raise SystemExit(main())
