"""Point-to-point query time of multigoal's grid A* next to scipy and python-pathfinding.

The same MovingAI scenario problems for every tool, in the same run, on ``arena``, ``den312d``
and ``Berlin_1_256`` (``../shared/data/movingai``, relative to the project root); ``--problems N``
(default 200) per map, evenly sampled over the scenario file (all of them where it has fewer).
The grid is 8-connected with octile costs (1 and sqrt 2) and a diagonal move may not cut a
corner (both side cells free), MovingAI's rule, so every tool should find the optimal length
that the scenario file lists.

* ``multigoal``: ``multigoal.find_path(grid, start, goal, planner="astar")``; the collision model
  (``grid.model(0.5)``) is built before timing.
* ``scipy``: ``scipy.sparse.csgraph.dijkstra(csr, directed=False, indices=s,
  return_predecessors=True)`` on the CSR graph of the free grid (built once per map, not timed).
  This is a full single-source sweep over the map, not a point query: an exact oracle, and a
  bound on what a compiled general-purpose graph search costs here.
* ``pathfinding`` (python-pathfinding, pure Python): ``AStarFinder(diagonal_movement=
  DiagonalMovement.only_when_no_obstacle).find_path(grid.node(sx, sy), grid.node(gx, gy), grid)``
  on a ``Grid`` built once per map (1 = walkable, 0 = obstacle). ``grid.cleanup()`` runs between
  queries, outside the timing, and is reported apart ("reset ms"); ``grid.dirty`` is then cleared
  so that ``find_path`` does not reset the grid a second time inside the timed call.

Measured per map and tool: mean and median wall time per query in ms (``time.perf_counter``
around the call only), queries per second, the number of queries whose length differs from the
scenario's optimal length by more than 1e-3 (a failed query counts too; the file prints 3-8
decimals), and each tool's mean time over multigoal's. A peer that is not installed is skipped
with a note (``pip install -r benchmarks/requirements.txt``).

Usage::

    python benchmarks/peers_grid.py [--problems 200] [--json rows.json]
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import statistics
import time
from pathlib import Path
from typing import Any

import numpy as np

import multigoal
from multigoal import OccupancyGrid
from multigoal.io.goals import load_scen
from _common import markdown_table, shared_or_exit

try:
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import dijkstra
except ImportError:
    csr_matrix = dijkstra = None

try:
    from pathfinding.core.diagonal_movement import DiagonalMovement
    from pathfinding.core.grid import Grid as PfGrid
    from pathfinding.finder.a_star import AStarFinder
except ImportError:
    PfGrid = None

CASES = [
    ("arena.map", "scen/arena.map.scen"),
    ("den312d.map", "scen/den312d.map.scen"),
    ("Berlin_1_256.map", "scen/Berlin_1_256.map.scen"),
]
TOLERANCE = 1e-3
SQRT2 = math.sqrt(2.0)
Cell = tuple[int, int]


# --------------------------------------------------------------------------------------------
# The tools: set up once per map (not timed), then reset() (not timed) and solve() (timed) per
# query, length() (not timed) to read the result.


class MultigoalAstar:
    """multigoal's A*."""

    key = "multigoal"

    def __init__(self, grid: OccupancyGrid):
        self.grid = grid
        grid.model(0.5)

    def reset(self) -> None:
        """Nothing to reset."""

    def solve(self, start: Cell, goal: Cell) -> Any:
        """One query."""
        return multigoal.find_path(self.grid, start, goal, planner="astar")

    def length(self, raw: Any, start: Cell, goal: Cell) -> float:
        """The path length, NaN if it failed."""
        return float(raw.length) if raw.status == "ok" else math.nan


def octile_csr(blocked: np.ndarray) -> Any:
    """The 8-connected graph of the free cells as a CSR matrix over cells ``y * width + x``:
    straight edges cost 1, diagonal edges sqrt 2 and exist only when the two side cells are
    free too (no corner cutting). Each edge is stored once; use it with ``directed=False``."""
    free = ~np.asarray(blocked, dtype=bool)
    h, w = free.shape
    ids = np.arange(h * w).reshape(h, w)
    square = free[:-1, :-1] & free[:-1, 1:] & free[1:, :-1] & free[1:, 1:]  # all four cells of a 2x2 block
    parts = [
        (free[:, :-1] & free[:, 1:], ids[:, :-1], ids[:, 1:], 1.0),  # right
        (free[:-1, :] & free[1:, :], ids[:-1, :], ids[1:, :], 1.0),  # down
        (square, ids[:-1, :-1], ids[1:, 1:], SQRT2),  # down-right
        (square, ids[:-1, 1:], ids[1:, :-1], SQRT2),  # down-left
    ]
    rows = np.concatenate([a[m] for m, a, _, _ in parts])
    cols = np.concatenate([b[m] for m, _, b, _ in parts])
    costs = np.concatenate([np.full(int(m.sum()), c) for m, _, _, c in parts])
    return csr_matrix((costs, (rows, cols)), shape=(h * w, h * w))


class ScipyDijkstra:
    """scipy's Dijkstra from the start: a full single-source sweep."""

    key = "scipy"

    def __init__(self, grid: OccupancyGrid):
        self.width = grid.width
        self.csr = octile_csr(grid.blocked)

    def reset(self) -> None:
        """Nothing to reset."""

    def solve(self, start: Cell, goal: Cell) -> Any:
        """One sweep from the start."""
        return dijkstra(self.csr, directed=False, indices=start[1] * self.width + start[0],
                        return_predecessors=True)

    def length(self, raw: Any, start: Cell, goal: Cell) -> float:
        """The distance to the goal, NaN if unreachable."""
        d = float(raw[0][goal[1] * self.width + goal[0]])
        return d if math.isfinite(d) else math.nan


class PathfindingAstar:
    """python-pathfinding's A* without corner cutting."""

    key = "pathfinding"

    def __init__(self, grid: OccupancyGrid):
        self.grid = PfGrid(matrix=(~grid.blocked).astype(np.int8))  # 1 = walkable, 0 = obstacle
        self.finder = AStarFinder(diagonal_movement=DiagonalMovement.only_when_no_obstacle)
        self.reset_ms: list[float] = []

    def reset(self) -> None:
        """``grid.cleanup()`` (timed apart); then mark the grid clean so that ``find_path`` does
        not clean it again."""
        t = time.perf_counter()
        self.grid.cleanup()
        self.reset_ms.append(1000.0 * (time.perf_counter() - t))
        self.grid.dirty = False

    def solve(self, start: Cell, goal: Cell) -> Any:
        """One query."""
        return self.finder.find_path(self.grid.node(*start), self.grid.node(*goal), self.grid)

    def length(self, raw: Any, start: Cell, goal: Cell) -> float:
        """The length of the returned path (steps of 1 and sqrt 2), NaN if there is none."""
        path = raw[0]
        if not path:
            return 0.0 if start == goal else math.nan
        return math.fsum(SQRT2 if a.x != b.x and a.y != b.y else 1.0 for a, b in itertools.pairwise(path))


def available_tools() -> list[type]:
    """The tool classes whose packages are installed; prints a note for each peer that is not."""
    tools: list[type] = [MultigoalAstar]
    if dijkstra is not None:
        tools.append(ScipyDijkstra)
    else:
        print("note: scipy is not installed; skipped (pip install -r benchmarks/requirements.txt)")
    if PfGrid is not None:
        tools.append(PathfindingAstar)
    else:
        print("note: pathfinding (python-pathfinding) is not installed; skipped "
              "(pip install -r benchmarks/requirements.txt)")
    return tools


# --------------------------------------------------------------------------------------------
# Running and reporting


def sample(problems: list[Any], count: int) -> list[Any]:
    """``count`` problems evenly spread over the list (all of them if it has no more)."""
    if count >= len(problems):
        return list(problems)
    return [problems[i] for i in np.linspace(0, len(problems) - 1, count).round().astype(int)]


def run_tool(tool: Any, problems: list[Any]) -> dict[str, Any]:
    """Time every query of one tool and check its lengths against the scenario's optima."""
    times_ms: list[float] = []
    mismatches: list[dict[str, Any]] = []
    for p in problems:
        tool.reset()
        t = time.perf_counter()
        raw = tool.solve(p.start, p.goal)
        times_ms.append(1000.0 * (time.perf_counter() - t))
        length = tool.length(raw, p.start, p.goal)
        if not abs(length - p.optimal_length) <= TOLERANCE:
            mismatches.append({"line": p.line, "start": p.start, "goal": p.goal, "optimal": p.optimal_length,
                               "length": None if math.isnan(length) else length})
    mean = statistics.fmean(times_ms)
    result = {"tool": tool.key, "queries": len(problems), "mean_ms": mean, "median_ms": statistics.median(times_ms),
              "queries_per_s": 1000.0 / mean if mean > 0 else math.inf, "mismatches": len(mismatches),
              "mismatch_examples": mismatches[:5]}
    if isinstance(tool, PathfindingAstar):
        result["reset_mean_ms"] = statistics.fmean(tool.reset_ms)
    return result


def run_map(base: Path, map_name: str, scen: str, count: int, tools: list[type]) -> list[dict[str, Any]]:
    """All tools on the sampled problems of one map; the rows gain the setup time and the ratio
    of the mean time to multigoal's."""
    grid = OccupancyGrid.load(base / "maps" / map_name)
    problems = sample(load_scen(base / scen), count)
    rows = []
    for cls in tools:
        t = time.perf_counter()
        tool = cls(grid)
        setup_ms = 1000.0 * (time.perf_counter() - t)
        rows.append({"map": map_name, "setup_ms": setup_ms, **run_tool(tool, problems)})
    base_ms = rows[0]["mean_ms"]
    for row in rows:
        row["ratio_to_multigoal"] = row["mean_ms"] / base_ms
    return rows


def table(rows: list[dict[str, Any]]) -> str:
    """The Markdown table, one row per map and tool."""
    header = ["map", "tool", "queries", "mean ms", "median ms", "queries/s", "mismatches", "mean / multigoal",
              "setup ms (untimed)"]
    lines = [[r["map"].removesuffix(".map"), r["tool"], r["queries"], f"{r['mean_ms']:.3f}", f"{r['median_ms']:.3f}",
              f"{r['queries_per_s']:.0f}", r["mismatches"], f"{r['ratio_to_multigoal']:.1f}", f"{r['setup_ms']:.0f}"]
             for r in rows]
    return markdown_table(header, lines)


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    """The command line."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--problems", type=int, default=200,
                        help="problems per map, evenly sampled over the scenario file (default 200)")
    parser.add_argument("--json", type=Path, metavar="FILE", help="also write the rows as JSON to FILE")
    args = parser.parse_args(argv)
    if args.problems < 1:
        parser.error("--problems must be at least 1")
    return args


def main(argv: list[str] | None = None) -> int:
    """Run every tool on every map and print the table."""
    args = parse_args(argv)
    base = shared_or_exit("movingai")
    for map_name, scen in CASES:
        shared_or_exit("movingai", "maps", map_name)
        shared_or_exit("movingai", scen)
    tools = available_tools()
    rows = [row for map_name, scen in CASES for row in run_map(base, map_name, scen, args.problems, tools)]
    print(f"MovingAI point-to-point queries (../shared/data/movingai), up to {args.problems} problems per map, "
          f"the same for every tool; ms = wall time of one query call; mismatches = |length - optimal| > "
          f"{TOLERANCE:g} or no path.")
    if dijkstra is not None:
        print("scipy = scipy.sparse.csgraph.dijkstra from the start over the whole map (a full single-source sweep, "
              "not a point query); its CSR graph is built once per map, untimed.")
    if PfGrid is not None:
        resets = ", ".join(f"{r['map'].removesuffix('.map')} {r['reset_mean_ms']:.2f}" for r in rows
                           if "reset_mean_ms" in r)
        print(f"pathfinding = python-pathfinding AStarFinder(only_when_no_obstacle); grid.cleanup() between queries "
              f"is outside the timing (mean reset ms: {resets}).")
    print()
    print(table(rows))
    if args.json is not None:
        payload = {"data": "../shared/data/movingai", "problems_per_map": args.problems, "tolerance": TOLERANCE,
                   "rows": rows}
        args.json.write_text(json.dumps(payload, indent=2) + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
