"""The public planning API: ``plan``, ``find_path``, ``random_goals``."""

from __future__ import annotations

from dataclasses import dataclass
from os import PathLike
from typing import Any

import numpy as np

from . import _core
from .exceptions import InvalidParameterError, MapFileNotFoundError
from .grid import OccupancyGrid
from .plan import MapInfo, Plan, RobotPlan, Segment

__all__ = ["DISTANCES", "ENHANCERS", "FALLBACKS", "GA_DEFAULTS", "ORDERS", "PLANNERS", "POTENTIALS", "PathResult", "find_path",
           "order_goals", "plan", "random_goals", "solve_tsp"]

#: Goal orderings: ``ga`` the paper's genetic algorithm, ``nearest`` nearest-neighbour from goal
#: 0, ``given`` the input order, ``exact`` Held-Karp (optimal; up to ``exact_limit`` goals),
#: ``best`` greedy construction + 2-opt + Or-opt + kicks (the strong heuristic).
ORDERS = ("ga", "nearest", "given", "exact", "best")
#: Distances the ordering minimises: ``euclidean`` straight lines (obstacles ignored, as in the
#: paper), ``geodesic`` shortest 8-connected path lengths at the clearance.
DISTANCES = ("euclidean", "geodesic")
#: Segment planners: ``bnm`` the paper's Boundary Node Method, ``astar`` A* on the 8-connected
#: grid of free cell centres (optimal there), ``theta`` Theta* (any angle), ``exact`` the true
#: shortest path at the clearance (straight segments and arcs around obstacle corners).
PLANNERS = ("bnm", "astar", "theta", "exact")
#: Path enhancement: ``pem`` the paper's Path Enhancement Method, ``taut`` the shortest path
#: through the initial path's corridor, ``none`` keeps the path.
ENHANCERS = ("pem", "taut", "none")
#: BNM potentials: ``paper`` E = d_p + w * d_l (default), ``euclidean`` E = d_p, ``literal`` the
#: printed Eq. 2-3 (kept for comparison: it has local minima in free space).
POTENTIALS = ("paper", "euclidean", "literal")
#: Planner that re-plans a failed segment; ``none`` leaves it failed.
FALLBACKS = ("astar", "theta", "none")
#: Fleet modes: every robot visits every goal (the paper), or the goals are shared out.
MODES = ("visit-all", "split")
#: Allocation objectives of ``split``.
OBJECTIVES = ("makespan", "sum")
#: The genetic algorithm's defaults (keys of the ``ga`` option). ``generations`` and ``stall``
#: of 0 mean a budget that grows with the number of goals n: max(600, 60 n) generations,
#: stopping after max(150, 12 n) without improvement.
GA_DEFAULTS = {"population": 60, "generations": 0, "stall": 0, "tournament": 3, "elitism": 2,
               "crossover": 0.9, "mutation": 0.4}


def _choice(name: str, value: Any, allowed: tuple[str, ...]) -> str:
    if value not in allowed:
        raise InvalidParameterError(f"unknown {name} {value!r} (choose from {', '.join(allowed)})", name=name, value=value)
    return str(value)


def _as_grid(grid: OccupancyGrid | str | PathLike[str]) -> OccupancyGrid:
    if isinstance(grid, OccupancyGrid):
        return grid
    return OccupancyGrid.load(grid)


def _as_goals(goals: Any) -> np.ndarray:
    from .io.goals import load_goals, parse_goals

    if isinstance(goals, (str, PathLike)):
        return load_goals(goals)
    return parse_goals(goals)


def _positive(name: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)) or not (
            np.isfinite(value) and value > 0):
        raise InvalidParameterError(f"{name} must be a positive number, got {value!r}", name=name, value=value)
    return float(value)


#: The largest count (goals, robots, limits) any option accepts; larger is refused at once
#: rather than overflowing a machine integer or being tried (checks against the map follow).
MAX_COUNT = 2**32


def _count(name: str, value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not 0 <= value <= MAX_COUNT:
        shown = value if not isinstance(value, int) or abs(value) < 10**30 else f"an integer of {len(str(value))} digits"
        raise InvalidParameterError(f"{name} must be an integer from 0 to {MAX_COUNT}, got {shown!r}", name=name,
                                    value=value)
    return int(value)


def _seed(seed: Any) -> int:
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or not 0 <= int(seed) < 2**64:
        raise InvalidParameterError(f"seed must be an integer from 0 to 2**64 - 1, got {seed!r}", name="seed", value=seed)
    return int(seed)


def _settings(*, order: str, planner: str, enhance: str, clearance: float, seed: Any, potential: str,
              potential_weight: float, fallback: str, ga: dict[str, Any] | None,
              exact_time_limit_ms: float = 5000.0, distance: str = "euclidean", exact_limit: int = 15,
              best_time_limit_ms: float = 1000.0) -> dict[str, Any]:
    unknown = set(ga or {}) - set(GA_DEFAULTS)
    if unknown:
        raise InvalidParameterError(f"unknown GA option(s) {sorted(unknown)} (known: {', '.join(GA_DEFAULTS)})",
                                    name="ga", value=ga)
    if isinstance(clearance, bool) or not isinstance(clearance, (int, float, np.integer, np.floating)) or not (
            np.isfinite(clearance) and clearance >= 0):
        raise InvalidParameterError(f"invalid clearance: {clearance!r} (must be a finite number of cells >= 0)",
                                    name="clearance", value=clearance)
    settings = {"order": _choice("order", order, ORDERS), "planner": _choice("planner", planner, PLANNERS),
                "enhance": _choice("enhance", enhance, ENHANCERS), "clearance": float(clearance),
                "potential": _choice("potential", potential, POTENTIALS), "potential_weight": float(potential_weight),
                "fallback": _choice("fallback", fallback, FALLBACKS), "seed": _seed(seed),
                "exact_time_limit_ms": _positive("exact_time_limit_ms", exact_time_limit_ms),
                "distance": _choice("distance", distance, DISTANCES), "exact_limit": _count("exact_limit", exact_limit),
                "best_time_limit_ms": _positive("best_time_limit_ms", best_time_limit_ms)}
    for key, default in GA_DEFAULTS.items():
        value = (ga or {}).get(key, default)
        kind = float if isinstance(default, float) else int
        if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)) or (
                kind is int and value != int(value)) or not np.isfinite(value) or value < 0:
            raise InvalidParameterError(f"GA option {key!r} must be a non-negative {kind.__name__}, got {value!r}",
                                        name=f"ga_{key}", value=value)
        settings[f"ga_{key}"] = kind(value)
    return settings


def plan(grid: OccupancyGrid | str | PathLike[str], goals: Any, *, order: str = "ga", planner: str = "bnm",
         enhance: str = "pem", clearance: float = 0.5, seed: int = 0, robots: int = 1, mode: str = "visit-all",
         robot_radius: float | None = None, potential: str = "paper", potential_weight: float = 0.5,
         fallback: str = "astar", ga: dict[str, Any] | None = None, exact_time_limit_ms: float = 5000.0,
         distance: str = "euclidean", exact_limit: int = 15, best_time_limit_ms: float = 1000.0,
         starts: Any = None, objective: str = "makespan", open_tours: bool = False,
         fleet: bool | None = None) -> Plan:
    """Plan a shortest collision-free closed tour through ``goals``. The defaults are the
    paper's pipeline: GA ordering, Boundary Node Method, Path Enhancement Method.

    :param grid: an :class:`OccupancyGrid` or a map file.
    :param goals: ``(n, 2)`` array-like of cells ``(x, y)``, or a goal file (CSV, JSON, ``.scen``).
    :param order: goal ordering, one of :data:`ORDERS`.
    :param planner: segment planner, one of :data:`PLANNERS`.
    :param enhance: path enhancement, one of :data:`ENHANCERS`.
    :param clearance: distance in cells that every point of every path keeps from obstacle
        squares and the map border (0.5: no cutting of obstacle corners).
    :param seed: seed of every random choice; equal seeds give equal plans.
    :param distance: what the ordering minimises, one of :data:`DISTANCES`.
    :param exact_limit: most goals ``order="exact"`` accepts (time and memory grow as 2^n).
    :param best_time_limit_ms: time budget of ``order="best"``.
    :param robots: number of robots; more than one (or ``starts``) plans a fleet.
    :param mode: fleets: ``visit-all`` (every robot visits every goal, the paper) or ``split``
        (the goals are allocated among the robots).
    :param robot_radius: robot radius in cells, positive (default: the clearance, or 0.5 at
        clearance 0); robots of a fleet keep twice this distance from each other at every moment.
    :param starts: fleets: ``(m, 2)`` start cells or a goal-format file of them (default:
        ``robots`` seeded random free cells).
    :param objective: split mode: ``makespan`` or ``sum`` of route lengths.
    :param open_tours: split mode: routes end at their last goal instead of returning (refused
        in visit-all mode, whose tours close).
    :param fleet: force (True) the fleet planner, with timed trajectories, even for one robot;
        by default it is used for more than one robot or when ``starts`` are given.
    :param potential: BNM potential, one of :data:`POTENTIALS`; ``potential_weight`` is its w.
    :param fallback: planner for segments the BNM cannot plan (status ``fallback``), or ``none``.
    :param ga: overrides of :data:`GA_DEFAULTS`.
    :param exact_time_limit_ms: time limit of one exact (or taut) query; a segment that hits it
        fails (and goes to the fallback).
    :returns: the :class:`Plan`; a segment that could not be planned has status ``failed``.
    :raises InvalidGoalError: for a goal off the map, in or too close to an obstacle, duplicated,
        unreachable from the others, or fewer than 2 goals.
    :raises InvalidParameterError: for an unknown method name or an out-of-range number.
    """
    g = _as_grid(grid)
    pts = np.ascontiguousarray(_as_goals(goals), dtype=np.int64).reshape(-1, 2)
    settings = _settings(order=order, planner=planner, enhance=enhance, clearance=clearance, seed=seed,
                         potential=potential, potential_weight=potential_weight, fallback=fallback, ga=ga,
                         exact_time_limit_ms=exact_time_limit_ms, distance=distance, exact_limit=exact_limit,
                         best_time_limit_ms=best_time_limit_ms)
    radius = _robot_radius(robot_radius, settings["clearance"])
    settings.update(robot_radius=radius, mode=_choice("mode", mode, MODES), robots=_count("robots", robots))
    if open_tours and settings["mode"] == "visit-all":
        raise InvalidParameterError("open tours apply to split mode only: in visit-all mode every robot's tour "
                                    "returns to its start (as in the paper)", name="open_tours", value=open_tours)
    if starts is None and settings["robots"] == 1 and not fleet:
        raw = _core.plan_tour(g.model(clearance), pts, settings)
        return _plan_from_core(g, pts, settings, raw)
    try:
        first = _as_goals(starts) if starts is not None else np.zeros((0, 2), dtype=np.int64)
    except MapFileNotFoundError as exc:
        raise MapFileNotFoundError(exc.path, "starts file") from None
    first = np.ascontiguousarray(first, dtype=np.int64).reshape(-1, 2)
    if starts is not None and robots not in (1, len(first)):
        raise InvalidParameterError(f"robots={robots} but {len(first)} starts were given", name="robots", value=robots)
    settings.update(robots=len(first) or settings["robots"], objective=_choice("objective", objective, OBJECTIVES),
                    open=bool(open_tours))
    if settings["robots"] < 1:
        raise InvalidParameterError("a fleet needs at least one robot", name="robots", value=robots)
    raw = _core.plan_fleet(g.model(clearance), pts, first, settings["robots"], settings)
    settings["starts"] = raw["starts"].tolist()
    return _plan_from_core(g, pts, settings, raw)


#: The robot radius of a fleet planned at clearance 0 when none is given: robots then occupy
#: their own cell (a radius of 0 would let robots pass through each other).
DEFAULT_ROBOT_RADIUS_AT_ZERO_CLEARANCE = 0.5


def _robot_radius(robot_radius: Any, clearance: float) -> float:
    """The given radius (positive and finite), or the clearance, or 0.5 at clearance 0."""
    if robot_radius is None:
        return clearance if clearance > 0 else DEFAULT_ROBOT_RADIUS_AT_ZERO_CLEARANCE
    if isinstance(robot_radius, bool) or not isinstance(robot_radius, (int, float, np.integer, np.floating)) or not (
            np.isfinite(robot_radius) and robot_radius > 0):
        raise InvalidParameterError(f"robot_radius must be a positive number of cells, got {robot_radius!r}",
                                    name="robot_radius", value=robot_radius)
    return float(robot_radius)


def _plan_from_core(grid: OccupancyGrid, goals: np.ndarray, settings: dict[str, Any], raw: dict[str, Any]) -> Plan:
    robots = []
    for r in raw["robots"]:
        segments = [Segment(from_=s["from"], to=s["to"], to_goal=s["to_goal"], planner=s["planner"],
                            status=s["status"], path=s["path"], length=s["length"], message=s["message"],
                            initial_path=s["initial_path"], optimal_length=s["optimal_length"])
                    for s in r["segments"]]
        robots.append(RobotPlan(id=r["id"], start=r["start"], tour=list(r["tour"]), length=r["length"],
                                segments=segments, trajectory=r.get("trajectory")))
    info = MapInfo(source=grid.source, width=grid.width, height=grid.height, resolution=grid.resolution,
                   origin=grid.origin)
    return Plan(map=info, settings=settings, goals=goals, status=raw["status"], length=raw["length"], robots=robots,
                timings_ms=dict(raw["timings_ms"]))


@dataclass(frozen=True)
class PathResult:
    """A point-to-point path. ``status`` is ``ok``, ``fallback`` (the planner failed and the
    fallback planned it) or ``failed`` (no path: ``path`` is empty and ``message`` says why);
    ``path`` and ``initial_path`` (before enhancement) are ``(k, 2)`` arrays."""

    status: str
    path: np.ndarray
    length: float
    planner: str
    message: str = ""
    initial_path: np.ndarray | None = None
    optimal_length: float | None = None

    @property
    def best_length(self) -> float:
        """The exact length when the planner reports one (``exact``, ``taut``), else ``length``."""
        return self.length if self.optimal_length is None else self.optimal_length


def _cell(name: str, value: Any) -> tuple[int, int]:
    from .io._files import describe

    try:
        arr = np.asarray(value, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError, OverflowError):
        arr = np.zeros(0)
    if arr.size != 2 or not np.all(np.isfinite(arr)) or not np.all(arr == np.round(arr)):
        raise InvalidParameterError(f"{name} must be a cell x,y with integer coordinates, got {describe(value)}",
                                    name=name, value=value)
    if not np.all(np.abs(arr) < 2.0**62):
        # beyond every map; refused here so that the conversion to a machine integer cannot overflow
        raise InvalidParameterError(f"{name} {describe(value)} is off every map (coordinates beyond 2**62)",
                                    name=name, value=value)
    return int(arr[0]), int(arr[1])



def find_path(grid: OccupancyGrid | str | PathLike[str], start: Any, goal: Any, *, planner: str = "astar",
              enhance: str = "none", clearance: float = 0.5, potential: str = "paper", potential_weight: float = 0.5,
              fallback: str = "none", exact_time_limit_ms: float = 5000.0) -> PathResult:
    """The path between two cells with the given planner (and enhancement).

    :raises InvalidPointError: if start or goal is off the map or not free at the clearance.
    :raises InvalidParameterError: for an unknown method name.
    """
    g = _as_grid(grid)
    settings = _settings(order="given", planner=planner, enhance=enhance, clearance=clearance, seed=0,
                         potential=potential, potential_weight=potential_weight, fallback=fallback, ga=None,
                         exact_time_limit_ms=exact_time_limit_ms)
    raw = _core.find_path(g.model(clearance), _cell("start", start), _cell("goal", goal), settings)
    ok = raw["status"] != "failed"
    return PathResult(status=raw["status"], path=raw["path"], length=raw["length"] if ok else float("nan"),
                      planner=raw["planner"], message=raw["message"], initial_path=raw["initial_path"],
                      optimal_length=raw["optimal_length"])


def order_goals(points: Any, *, order: str = "ga", seed: int = 0, ga: dict[str, Any] | None = None,
                exact_limit: int = 15, best_time_limit_ms: float = 1000.0) -> list[int]:
    """The visiting order of ``points`` ((n, 2) array-like, any real coordinates) as a closed
    tour from point 0 on straight-line distances (obstacles ignored, as in the paper).

    :raises InvalidParameterError: for an unknown method, bad options, or more points than
        ``exact_limit`` with ``order="exact"``.
    """
    pts = np.ascontiguousarray(np.asarray(points, dtype=np.float64).reshape(-1, 2))
    if not np.all(np.isfinite(pts)):
        raise InvalidParameterError("points must be finite numbers", name="points", value=None)
    settings = _settings(order=order, planner="astar", enhance="none", clearance=0.0, seed=seed, potential="paper",
                         potential_weight=0.5, fallback="none", ga=ga, exact_limit=exact_limit,
                         best_time_limit_ms=best_time_limit_ms)
    return list(_core.order_tour(pts, settings))


def solve_tsp(distances: Any, *, order: str = "best", seed: int = 0, ga: dict[str, Any] | None = None,
              exact_limit: int = 15, best_time_limit_ms: float = 1000.0) -> list[int]:
    """A closed tour from node 0 over a symmetric ``(n, n)`` matrix of non-negative distances.

    :raises InvalidParameterError: for a matrix that is not square, symmetric, finite and
        non-negative, or bad options.
    """
    d = np.ascontiguousarray(np.asarray(distances, dtype=np.float64))
    if d.ndim != 2 or d.shape[0] != d.shape[1]:
        raise InvalidParameterError(f"distances must be a square matrix, got shape {d.shape}", name="distances")
    if not np.all(np.isfinite(d)) or np.any(d < 0) or not np.allclose(d, d.T, rtol=0, atol=1e-9):
        raise InvalidParameterError("distances must be finite, non-negative and symmetric", name="distances")
    settings = _settings(order=order, planner="astar", enhance="none", clearance=0.0, seed=seed, potential="paper",
                         potential_weight=0.5, fallback="none", ga=ga, exact_limit=exact_limit,
                         best_time_limit_ms=best_time_limit_ms)
    return list(_core.order_matrix(d, settings))


def random_goals(grid: OccupancyGrid | str | PathLike[str], count: int, *, clearance: float = 0.5,
                 seed: int = 0) -> np.ndarray:
    """``count`` distinct random goals, free at the clearance and mutually reachable, seeded.

    :raises InvalidParameterError: if the largest connected free region is too small.
    """
    count = _count("count", count)
    g = _as_grid(grid)
    return _core.random_goals(g.model(clearance), count, _seed(seed))
