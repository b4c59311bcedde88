"""Per-call overhead of the public API against the native module alone, and the speed-up of the
batch API ``find_paths`` over a loop of ``find_path`` (issue 14, "Speed where users feel it").

    python benchmarks/overhead.py [--calls 2000] [--repeat 15] [--queries 1000] [--map NAME] [--cpu]

Each figure is the best of ``--repeat`` runs of the mean over ``--calls`` calls in this process
(the best run is the one least disturbed by other work on the machine). The small map is an
empty 10x10 grid; the batch runs on a MovingAI map from ``../shared/data`` (the first of
``--map``, ``Berlin_1_256``, ``den312d``, ``random512-10-0`` that is there), else on a seeded
random 256x256 grid.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

import multigoal
from multigoal import _core

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT.parent / "shared" / "data" / "movingai" / "maps"
MAPS = ("Berlin_1_256", "den312d", "random512-10-0")


#: The clock of the per-call figures: wall time, or with ``--cpu`` the process's CPU time (on a
#: machine shared with other work, time spent waiting for a core is then not counted; work handed
#: to other threads is, with their spinning).
CLOCK = time.perf_counter


def best_mean_us(f: Callable[[], Any], calls: int, repeat: int, clock: Callable[[], float] | None = None) -> float:
    """The best of ``repeat`` means over ``calls`` calls, in microseconds."""
    clock = clock or CLOCK
    f()
    best = float("inf")
    for _ in range(repeat):
        t0 = clock()
        for _ in range(calls):
            f()
        best = min(best, (clock() - t0) / calls)
    return best * 1e6


def _settings(options: dict[str, Any]) -> Any:
    """The options as the native calls take them (a dict where ``_core.Settings`` is absent, to
    measure older builds the same way)."""
    checked = dict(_core.check_options(options))
    settings = getattr(_core, "Settings", None)
    return checked if settings is None else settings(checked)


def small(calls: int, repeat: int) -> list[tuple[str, float, float, float]]:
    """(case, us of _core alone, us of the public call, us of planning inside the core)."""
    grid = multigoal.OccupancyGrid(np.zeros((10, 10), dtype=bool))
    model = grid.model(0.5)
    rows = []
    point = _settings({"planner": "astar", "enhance": "none", "fallback": "none"})
    core = best_mean_us(lambda: _core.find_path(model, (0, 0), (9, 9), point), calls, repeat)
    api = best_mean_us(lambda: multigoal.find_path(grid, (0, 0), (9, 9)), calls, repeat)
    rows.append(("find_path astar (0,0)-(9,9)", core, api, float("nan")))
    goals = np.array([[0, 0], [9, 9], [0, 9]], dtype=np.int64)
    first = multigoal.plan(grid, goals)
    info, recorded = first.map, first.settings
    for name, opts in (("plan 3 goals astar, no enhance", {"planner": "astar", "enhance": "none"}),
                       ("plan 3 goals, defaults (ga, bnm, pem)", {})):
        tour = _settings(opts)
        # the native call as the API makes it: a build with Settings returns the Plan itself
        core_call = ((lambda t=tour: _core.plan_tour(model, goals, t, (info, dict(recorded))))
                     if hasattr(_core, "Settings") else (lambda t=tour: _core.plan_tour(model, goals, t)))
        core = best_mean_us(core_call, calls // 4, repeat)
        api = best_mean_us(lambda o=opts: multigoal.plan(grid, goals, **o), calls // 4, repeat)
        inside = min(multigoal.plan(grid, goals, **opts).timings_ms["total"] for _ in range(200)) * 1e3
        rows.append((name, core, api, inside))
    return rows


def batch_map(name: str | None) -> tuple[str, multigoal.OccupancyGrid]:
    for candidate in ([name] if name else []) + list(MAPS):
        path = DATA / f"{candidate}.map"
        if path.is_file():
            return candidate, multigoal.OccupancyGrid.load(path)
    rng = np.random.default_rng(0)
    return "random 256x256 (20% blocked, seed 0)", multigoal.OccupancyGrid(rng.random((256, 256)) < 0.2)


def batch(queries: int, name: str | None, repeat: int) -> tuple[str, float, float, int]:
    """(map, seconds of a loop of find_path, seconds of find_paths, queries)."""
    label, grid = batch_map(name)
    labels, sizes = grid.components(0.5)
    home = int(np.argmax(sizes))
    ys, xs = np.nonzero(labels == home)
    rng = np.random.default_rng(1)
    pick = rng.integers(0, len(xs), size=(queries, 2))
    pairs = np.stack([xs[pick[:, 0]], ys[pick[:, 0]], xs[pick[:, 1]], ys[pick[:, 1]]], axis=1).astype(np.int64)
    one = [((int(a), int(b)), (int(c), int(d))) for a, b, c, d in pairs]

    def loop() -> None:
        for s, g in one:
            multigoal.find_path(grid, s, g)

    t_loop = best_mean_us(loop, 1, repeat, time.perf_counter) / 1e6
    t_batch = best_mean_us(lambda: multigoal.find_paths(grid, pairs), 1, repeat, time.perf_counter) / 1e6
    return f"{label} ({grid.width}x{grid.height})", t_loop, t_batch, queries


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--calls", type=int, default=2000)
    parser.add_argument("--repeat", type=int, default=15)
    parser.add_argument("--cpu", action="store_true", help="per-call figures in process CPU time, not wall time")
    parser.add_argument("--queries", type=int, default=1000)
    parser.add_argument("--map", default=None, help="a MovingAI map name in ../shared/data")
    args = parser.parse_args(argv)
    global CLOCK  # noqa: PLW0603 (one switch of the clock for the whole run)
    CLOCK = time.process_time if args.cpu else time.perf_counter
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"python {sys.version.split()[0]}, {os.cpu_count()} cpus, load {load:.1f}, best of {args.repeat} means of "
          f"{args.calls} calls, {'process CPU' if args.cpu else 'wall'} time")
    print(f"{'case':40s} {'_core us':>9s} {'api us':>9s} {'api/core':>9s} {'overhead us':>11s} {'planning us':>11s}")
    for case, core, api, inside in small(args.calls, args.repeat):
        print(f"{case:40s} {core:9.2f} {api:9.2f} {api / core:9.2f} {api - core:11.2f} {inside:11.2f}")
    if not hasattr(multigoal, "find_paths"):
        return 0
    label, t_loop, t_batch, n = batch(args.queries, args.map, max(1, args.repeat // 2))
    print(f"batch on {label}, {n} random queries (astar, no enhancement):")
    print(f"  loop of find_path {t_loop * 1e3:9.1f} ms ({t_loop / n * 1e6:.1f} us per query)")
    print(f"  find_paths        {t_batch * 1e3:9.1f} ms ({t_batch / n * 1e6:.1f} us per query)")
    print(f"  speed-up          {t_loop / t_batch:9.2f}x (wall time)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
