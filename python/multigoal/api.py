"""The public planning API: ``plan``, ``find_path``, ``random_goals``."""

from __future__ import annotations

from contextlib import AbstractContextManager, nullcontext, suppress
from dataclasses import dataclass
from os import PathLike
from typing import Any, TypeVar

import numpy as np

from . import _core
from .exceptions import InvalidParameterError
from .grid import OccupancyGrid
from .io.goals import as_goals
from .io.limits import DEFAULT_LIMITS
from .options import (OPTIONS, Distance, Enhance, Fallback, FleetMethod, GoalsFrame, Mode, Objective, Order, Planner,
                      Potential, choices)
from .options import default as _d
from .plan import MapInfo, Plan, PlanStatus, SegmentStatus, Stop
from .world import GOALS_FRAMES, WorldInputs, clearance_of, world_inputs

__all__ = ["DISTANCES", "ENHANCERS", "FALLBACKS", "GA_DEFAULTS", "MODES", "OBJECTIVES", "ORDERS", "PLANNERS",
           "POTENTIALS", "PathResult", "find_path", "find_paths", "order_goals", "plan", "random_goals", "solve_tsp"]

#: Goal orderings (the core's table: :func:`multigoal.options.option` ``("order")`` has each
#: one's doc): ``ga`` the paper's genetic algorithm, ``nearest``, ``given``, ``exact`` Held-Karp
#: (optimal; up to ``exact_limit`` goals), ``best`` iterated Lin-Kernighan (anytime: more
#: ``best_time_limit_ms`` gives shorter tours on thousands of goals).
ORDERS = choices("order")
#: Distances the ordering minimises: ``euclidean`` (obstacles ignored, as in the paper) or
#: ``geodesic`` (shortest 8-connected path lengths at the clearance).
DISTANCES = choices("distance")
#: Segment planners: ``bnm`` the paper's Boundary Node Method, ``astar``, ``theta`` (Theta*),
#: ``exact`` (the true shortest path at the clearance).
PLANNERS = choices("planner")
#: Path enhancement: ``pem`` the paper's Path Enhancement Method, ``taut``, ``none``.
ENHANCERS = choices("enhance")
#: BNM potentials: ``paper`` E = d_p + w * d_l (default), ``euclidean``, ``literal``.
POTENTIALS = choices("potential")
#: Planner that re-plans a failed segment; ``none`` leaves it failed.
FALLBACKS = choices("fallback")
#: Fleet modes: every robot visits every goal (the paper), or the goals are shared out.
MODES = choices("mode")
#: Allocation objectives of ``split``.
OBJECTIVES = choices("objective")
#: The genetic algorithm's defaults (keys of the ``ga`` option). ``generations`` and ``stall``
#: of 0 mean a budget that grows with the number of goals n: max(600, 60 n) generations,
#: stopping after max(150, 12 n) without improvement.
GA_DEFAULTS = {o.keyword: o.default for o in OPTIONS if o.name.startswith("ga_")}


def _as_grid(grid: OccupancyGrid | str | PathLike[str]) -> OccupancyGrid:
    if isinstance(grid, OccupancyGrid):
        return grid
    return OccupancyGrid.load(grid)


def _options(ga: dict[str, Any] | None = None, **values: Any) -> dict[str, Any]:
    """The given options checked and normalised by the core, which owns every range and choice
    (``None`` values are dropped: the table's default applies). ``ga`` holds GA options by
    their short keys (:data:`GA_DEFAULTS`)."""
    if ga is not None and not isinstance(ga, dict):
        raise InvalidParameterError(f"ga must be a dict of GA options, got {type(ga).__name__}", name="ga", value=ga)
    unknown = set(ga or {}) - set(GA_DEFAULTS)
    if unknown:
        known = ", ".join(GA_DEFAULTS)
        raise InvalidParameterError(f"unknown GA option(s) {sorted(map(str, unknown))} (known: {known})", name="ga",
                                    value=ga)
    values.update({f"ga_{key}": value for key, value in (ga or {}).items()})
    return dict(_core.check_options(values))


def _with_defaults(given: dict[str, Any], names: tuple[str, ...]) -> dict[str, Any]:
    """Every option in ``names`` with its value: the given one, else the table's default."""
    out = {name: given.get(name, _d(name)) for name in names}
    out.update({k: v for k, v in given.items() if k not in out})
    return {k: v for k, v in out.items() if v is not None}


#: Calls with the same options reuse their settings, converted once (by the core, into a
#: :class:`multigoal._core.Settings`). Keys hold each option's value and the type of each
#: numeric one (``1``, ``1.0`` and ``True`` are equal keys, not equal options); a call with an
#: unhashable value is not cached. Only options the core accepted are kept.
_CACHE_LIMIT = 512


def _remember(cache: dict[Any, Any], key: Any, value: Any) -> None:
    if len(cache) >= _CACHE_LIMIT:
        cache.clear()
    with suppress(TypeError):  # an unhashable option value: converted on every call
        cache[key] = value


def _lookup(cache: dict[Any, Any], key: Any) -> Any:
    try:
        return cache.get(key)
    except TypeError:
        return None


_object_new = object.__new__
_object_set = object.__setattr__


_T = TypeVar("_T")


def _instance(cls: type[_T], fields: dict[str, Any]) -> _T:
    """An instance of the dataclass ``cls`` with ``fields`` (every field, already of its type),
    made without running ``__init__``: the hot path of :func:`plan` builds its results so."""
    obj: _T = _object_new(cls)
    _object_set(obj, "__dict__", fields)
    return obj


#: The options a plan file records, in this order (``time_limit`` and fleet options when given).
_RECORDED = ("order", "planner", "enhance", "clearance", "potential", "potential_weight", "fallback", "seed",
             "exact_time_limit_ms", "distance", "exact_limit", "best_time_limit_ms", "best_runs", "ga_population",
             "ga_generations", "ga_stall", "ga_tournament", "ga_elitism", "ga_crossover", "ga_mutation")


def plan(grid: OccupancyGrid | str | PathLike[str], goals: Any, *, order: Order | None = None,
         planner: Planner = _d("planner"), enhance: Enhance = _d("enhance"), clearance: float = _d("clearance"),
         seed: int = _d("seed"), robots: int = _d("robots"), mode: Mode = _d("mode"),
         robot_radius: float | None = None, potential: Potential = _d("potential"),
         potential_weight: float = _d("potential_weight"), fallback: Fallback = _d("fallback"),
         ga: dict[str, Any] | None = None, exact_time_limit_ms: float = _d("exact_time_limit_ms"),
         distance: Distance | None = None, exact_limit: int = _d("exact_limit"),
         best_time_limit_ms: float = _d("best_time_limit_ms"), best_runs: int = _d("best_runs"), starts: Any = None,
         objective: Objective = _d("objective"), open_tours: bool = _d("open"), fleet: bool | None = None,
         time_limit: float | None = None, fleet_method: FleetMethod = _d("fleet_method"),
         tasks: Any = None, robot_radius_m: float | None = None, goals_frame: GoalsFrame = "cells") -> Plan:
    """Plan a shortest collision-free closed tour through ``goals``. The defaults are the
    paper's pipeline: GA ordering, Boundary Node Method, Path Enhancement Method. Every option,
    its range and its default are defined once in the core (:data:`multigoal.options.OPTIONS`).

    :param grid: an :class:`OccupancyGrid` or a map file.
    :param goals: ``(n, 2)`` array-like of cells ``(x, y)``, or a goal file (CSV, JSON, ``.scen``).
    :param order: goal ordering, one of :data:`ORDERS` (default ``ga``, the paper's; assigned
        fleets keep each robot's goals in the order given unless an ordering is asked for).
    :param planner: segment planner, one of :data:`PLANNERS`.
    :param enhance: path enhancement, one of :data:`ENHANCERS`.
    :param clearance: distance in cells that every point of every path keeps from obstacle
        squares and the map border (0.5: no cutting of obstacle corners).
    :param seed: seed of every random choice; equal seeds give equal plans.
    :param distance: what the ordering minimises, one of :data:`DISTANCES` (default
        ``euclidean`` for one robot and visit-all, as in the paper; ``geodesic`` for split and
        assigned fleets).
    :param exact_limit: most goals ``order="exact"`` accepts (time and memory grow as 2^n).
    :param best_time_limit_ms: time budget of ``order="best"``.
    :param best_runs: independent searches of ``order="best"``, run at once on the cores, each
        with the whole budget; the shortest tour is kept (1: one core).
    :param robots: number of robots; more than one (or ``starts``) plans a fleet.
    :param mode: fleets: ``visit-all`` (every robot visits every goal, the paper) or ``split``
        (the goals are allocated among the robots).
    :param robot_radius: robot radius in cells, positive (default: the clearance, or 0.5 at
        clearance 0). Robots of a fleet keep twice this distance from each other at every moment,
        and their centres keep ``max(clearance, robot_radius)`` from every obstacle.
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
    :param fleet_method: ``planned`` (space-time planning, the default) or ``reactive`` (the
        paper's Section 5.2).
    :param tasks: assigned mode (``mode="assigned"``; ``goals`` is then ``None``): each robot's
        start and goals, as a list of ``{"start": [x, y], "goals": [[x, y], ...]}`` or a tasks
        file (JSON of that shape under ``"robots"``, CSV ``robot,x,y`` with each robot's start
        first, or a MovingAI ``.scen`` MAPF scenario: one robot per agent, from its start to its
        goal, see :func:`multigoal.io.tasks.load_tasks`).
    :param robot_radius_m: the robot's radius in metres, on a map with a resolution: the
        clearance becomes ``robot_radius_m / resolution`` cells (as Nav2 inflates by a radius in
        metres), and so does a fleet's robot radius; recorded in ``settings.robot_radius_m``. Give
        it instead of ``clearance`` and ``robot_radius``.
    :param goals_frame: ``cells`` (default), or ``world``: ``goals``, ``starts`` and ``tasks``
        (arrays or files) are ``(X, Y)`` in metres in the map's frame (:attr:`OccupancyGrid.frame`),
        each planned from the cell that contains it (:mod:`multigoal.world`). The plan holds the
        cells, and world coordinates besides (:mod:`multigoal.plan`). By hand:
        ``grid.frame.cell_of(points_in_metres)``.
    :param time_limit: seconds the whole run may take. When it is reached the plan so far is
        returned: status ``partial`` (or ``failed``), every unplanned segment failed with reason
        ``time_limit``, and :attr:`Plan.stopped` says so. Ctrl-C stops a run the same way within
        a fraction of a second and raises ``KeyboardInterrupt``.
    :returns: the :class:`Plan`; a segment that could not be planned has status ``failed``.
    :raises InvalidGoalError: for a goal off the map, in or too close to an obstacle, duplicated,
        unreachable from the others, or fewer than 2 goals.
    :raises InvalidParameterError: for an unknown method name or an out-of-range number, or for
        ``robot_radius_m`` or ``goals_frame="world"`` on a map without a resolution.
    """
    if (goals_frame == "cells" and robot_radius_m is None and starts is None and tasks is None and ga is None
            and not fleet):
        key = (order, planner, enhance, clearance, seed, robots, mode, robot_radius, potential, potential_weight,
               fallback, exact_time_limit_ms, distance, exact_limit, best_time_limit_ms, best_runs, objective,
               open_tours, time_limit, fleet_method, type(clearance), type(seed), type(robots), type(robot_radius),
               type(potential_weight), type(exact_time_limit_ms), type(exact_limit), type(best_time_limit_ms),
               type(best_runs), type(open_tours), type(time_limit))
        cached = _lookup(_TOURS, key)
        if cached is not None:
            # options seen before (valid, one robot): only the grid and the goals are new
            g = grid if isinstance(grid, OccupancyGrid) else OccupancyGrid.load(grid)
            pts = _goal_array(goals)
            clear, core, recorded = cached
            return _core.plan_tour(g.model(clear), pts, core, (_map_info(g), dict(recorded)))
    else:
        key = None
    g = _as_grid(grid)
    world = _world(g, goals_frame, goals, starts, tasks)
    if world is not None:
        goals, starts, tasks = world.goals, world.starts, world.tasks
    if robot_radius_m is not None:
        clearance = _radius_clearance(g, robot_radius_m, clearance, robot_radius)
    assigned = None
    if mode == "assigned":
        assigned, first_starts, pts = _assigned(tasks, goals, starts)
        starts, robots = first_starts, len(first_starts)
    elif tasks is not None:
        raise InvalidParameterError("tasks apply to mode='assigned' only", name="tasks", value=tasks)
    else:
        pts = _goal_array(goals)
    given = _options(ga, order=order, planner=planner, enhance=enhance, clearance=clearance, seed=seed,
                     potential=potential, potential_weight=potential_weight, fallback=fallback,
                     exact_time_limit_ms=exact_time_limit_ms, distance=distance, exact_limit=exact_limit,
                     best_time_limit_ms=best_time_limit_ms, best_runs=best_runs, robot_radius=robot_radius, mode=mode,
                     robots=robots,
                     time_limit=time_limit, open=open_tours, objective=objective, fleet_method=fleet_method)
    settings = _with_defaults(given, _RECORDED)
    model = g.model(settings["clearance"])
    if starts is None and settings["robots"] == 1 and not fleet:
        core = _core.Settings(settings)
        settings.update(robot_radius=core.robot_radius(model.clearance), mode=settings["mode"], robots=1,
                        order=core.order, distance=core.distance)
        recorded = _recorded(settings, robot_radius_m=robot_radius_m)
        if key is not None:
            _remember(_TOURS, key, (settings["clearance"], core, dict(recorded)))
        with _naming_metres(world):
            return _core.plan_tour(model, pts, core, (_map_info(g), recorded))
    first = as_goals(starts, what="starts file") if starts is not None else np.zeros((0, 2), dtype=np.int64)
    first = np.ascontiguousarray(first, dtype=np.int64).reshape(-1, 2)
    if starts is not None and settings["robots"] not in (1, len(first)):
        raise InvalidParameterError(f"robots={robots} but {len(first)} starts were given", name="robots", value=robots)
    settings.update(robots=len(first) or settings["robots"])
    with _naming_metres(world):
        raw = _core.plan_fleet(model, pts, first, settings["robots"], settings, assigned)
    settings.update(robot_radius=raw["robot_radius"], starts=raw["starts"].tolist(), order=raw["order"],
                    distance=raw["distance"])
    return _plan_from_core(g, pts, _recorded(settings, fleet=True, robot_radius_m=robot_radius_m), raw)


#: Single-robot tours: per options key, the clearance, the core's settings and the recorded
#: settings of the plan (copied into each plan).
_TOURS: dict[Any, tuple[float, _core.Settings, dict[str, Any]]] = {}

_INT64 = np.dtype(np.int64)


def _goal_array(goals: Any) -> np.ndarray:
    """The goals as a fresh C-contiguous ``(n, 2)`` int64 array (an int64 array is copied as is)."""
    if (type(goals) is np.ndarray and goals.dtype is _INT64 and goals.ndim == 2 and goals.shape[1] == 2
            and 0 < goals.shape[0] <= DEFAULT_LIMITS.goals):
        return goals.copy()
    return np.ascontiguousarray(as_goals(goals), dtype=np.int64).reshape(-1, 2)


def _world(grid: OccupancyGrid, goals_frame: Any, goals: Any, starts: Any, tasks: Any) -> WorldInputs | None:
    """The inputs given in metres as cells (``goals_frame="world"``), else ``None``."""
    if goals_frame not in GOALS_FRAMES:
        raise InvalidParameterError(f"goals_frame must be one of {', '.join(GOALS_FRAMES)}, got {goals_frame!r}",
                                    name="goals_frame", value=goals_frame)
    return world_inputs(grid, goals, starts, tasks) if goals_frame == "world" else None


def _naming_metres(world: WorldInputs | None) -> AbstractContextManager[None]:
    """Around a call of the core: its errors about a goal or start given in metres name the metres."""
    return nullcontext() if world is None else world.naming_metres()


def _radius_clearance(grid: OccupancyGrid, robot_radius_m: Any, clearance: float, robot_radius: float | None) -> float:
    """The clearance of ``robot_radius_m``, which replaces ``clearance`` and a fleet's ``robot_radius``."""
    if clearance != _d("clearance") or robot_radius is not None:
        given = "clearance" if clearance != _d("clearance") else "robot_radius"
        raise InvalidParameterError(f"give robot_radius_m or {given}, not both (robot_radius_m sets the clearance and "
                                    f"the robot radius in cells)", name="robot_radius_m", value=robot_radius_m)
    return clearance_of(grid, robot_radius_m)


def _assigned(tasks: Any, goals: Any, starts: Any) -> tuple[list[list[int]], Any, np.ndarray]:
    """Assigned mode: per robot the indices of its goals, the starts, and all goals together."""
    from .io.tasks import as_tasks

    if goals is not None or starts is not None:
        raise InvalidParameterError("mode='assigned' takes tasks (each robot's start and goals), not goals or starts",
                                    name="tasks", value=tasks)
    robots = as_tasks(tasks)
    routes: list[list[int]] = []
    all_goals: list[tuple[float, float]] = []
    k = 0
    for robot in robots:
        routes.append(list(range(k, k + len(robot.goals))))
        all_goals.extend(robot.goals)
        k += len(robot.goals)
    pts = np.asarray(all_goals, dtype=np.int64).reshape(-1, 2)
    return routes, np.asarray([r.start for r in robots], dtype=np.int64).reshape(-1, 2), pts


def _recorded(settings: dict[str, Any], fleet: bool = False, robot_radius_m: float | None = None) -> dict[str, Any]:
    """The settings a plan file keeps: the recorded options, the robot radius (and the one in
    metres it came from, if given), mode and robots, fleet options for fleets, and the time limit
    when one was given."""
    if robot_radius_m is not None:  # not an option of the core: the clearance in cells stands for it there
        settings = {**settings, "robot_radius_m": float(robot_radius_m)}
    keys = [*_RECORDED, "robot_radius", "robot_radius_m", "mode", "robots"]
    if fleet:
        keys += ["objective", "open", "starts", "fleet_method"]
    if "time_limit" in settings:
        keys.append("time_limit")
    return {k: settings[k] for k in keys if k in settings}


#: The core's status names as the plan's enums.
_PLAN_STATUS = {str(v): v for v in PlanStatus}
_STOPS: dict[Any, Stop | None] = {None: None, **{str(v): v for v in Stop}}


def _map_info(grid: OccupancyGrid) -> MapInfo:
    """The plan's record of the map."""
    height, width = grid.blocked.shape
    return _instance(MapInfo, {"source": grid.source, "width": width, "height": height,
                               "resolution": grid.resolution, "origin": grid.origin})


def _plan_from_core(grid: OccupancyGrid, goals: np.ndarray, settings: dict[str, Any], raw: dict[str, Any]) -> Plan:
    """The core's plan of a fleet (the plan file's keys; its robots are :class:`RobotPlan`
    objects made by the core, equal to the plan file reader's, as a test checks) as a
    :class:`Plan`. Single robots get their :class:`Plan` from the core directly."""
    return _instance(Plan, {"map": _map_info(grid), "settings": settings, "goals": goals,
                            "status": _PLAN_STATUS[raw["status"]], "length": raw["length"], "robots": raw["robots"],
                            "timings_ms": raw["timings_ms"], "stopped": _STOPS[raw["stopped"]],
                            "unvisited_goals": raw["unvisited_goals"], "handed_over": raw["handed_over"],
                            "execution": None})


@dataclass(frozen=True)
class PathResult:
    """A point-to-point path. ``status`` is ``ok``, ``fallback`` (the planner failed and the
    fallback planned it) or ``failed`` (no path: ``path`` is empty and ``message`` says why);
    ``path`` and ``initial_path`` (before enhancement) are ``(k, 2)`` arrays."""

    status: SegmentStatus
    path: np.ndarray
    length: float
    planner: str
    message: str = ""
    initial_path: np.ndarray | None = None
    optimal_length: float | None = None
    #: why the path failed or fell back (one of :data:`multigoal.options.REASONS`), else ``None``
    reason: str | None = None

    @property
    def best_length(self) -> float:
        """The exact length when the planner reports one (``exact``, ``taut``), else ``length``."""
        return self.length if self.optimal_length is None else self.optimal_length


#: Coordinates below this in magnitude are exact as floats: a tuple or list of two such ints is
#: a cell as it is (the general check below gives the same for it).
_EXACT = 2**53


def _cell(name: str, value: Any) -> tuple[int, int]:
    if (type(value) is tuple or type(value) is list) and len(value) == 2:
        x, y = value
        if type(x) is int and type(y) is int and -_EXACT < x < _EXACT and -_EXACT < y < _EXACT:
            return x, y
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


#: Point queries: per options key, the clearance and the core's settings.
_POINT_SETTINGS: dict[Any, tuple[float, _core.Settings]] = {}


def _point_settings(key: tuple[Any, ...]) -> tuple[float, _core.Settings]:
    """The clearance and the settings of a point query's options ``key`` (as :func:`find_path`
    builds it: the eight options, then the types of the numeric ones), converted and kept."""
    planner, enhance, clearance, potential, potential_weight, fallback, exact_time_limit_ms, time_limit = key[:8]
    settings = _options(planner=planner, enhance=enhance, clearance=clearance, potential=potential,
                        potential_weight=potential_weight, fallback=fallback, exact_time_limit_ms=exact_time_limit_ms,
                        time_limit=time_limit)
    cached = (settings["clearance"], _core.Settings(settings))
    _remember(_POINT_SETTINGS, key, cached)
    return cached


def find_path(grid: OccupancyGrid | str | PathLike[str], start: Any, goal: Any, *, planner: Planner = "astar",
              enhance: Enhance = "none", clearance: float = _d("clearance"), potential: Potential = _d("potential"),
              potential_weight: float = _d("potential_weight"), fallback: Fallback = "none",
              exact_time_limit_ms: float = _d("exact_time_limit_ms"), time_limit: float | None = None) -> PathResult:
    """The path between two cells with the given planner (and enhancement). A point query
    defaults to A* without enhancement or fallback; the other defaults are the table's.

    :raises InvalidPointError: if start or goal is off the map or not free at the clearance.
    :raises InvalidParameterError: for an unknown method name.
    """
    g = grid if isinstance(grid, OccupancyGrid) else OccupancyGrid.load(grid)
    key = (planner, enhance, clearance, potential, potential_weight, fallback, exact_time_limit_ms, time_limit,
           type(clearance), type(potential_weight), type(exact_time_limit_ms), type(time_limit))
    cached = _lookup(_POINT_SETTINGS, key) or _point_settings(key)
    return _core.find_path(g.model(cached[0]), _cell("start", start), _cell("goal", goal), cached[1])


def find_paths(grid: OccupancyGrid | str | PathLike[str], pairs: Any, *, planner: Planner = "astar",
               enhance: Enhance = "none", clearance: float = _d("clearance"), potential: Potential = _d("potential"),
               potential_weight: float = _d("potential_weight"), fallback: Fallback = "none",
               exact_time_limit_ms: float = _d("exact_time_limit_ms"),
               time_limit: float | None = None) -> list[PathResult]:
    """The paths of many point queries at once, planned in parallel (the core's threads, one
    search state each, without the GIL): the same paths as :func:`find_path` gives them one by
    one, with the same options.

    :param pairs: ``(n, 4)`` array-like of rows ``x0, y0, x1, y1``, or a sequence of
        ``(start, goal)`` pairs of cells.
    :param time_limit: seconds the whole batch may take; queries not planned by then fail with
        reason ``time_limit``.
    :returns: one :class:`PathResult` per pair, in the order given; a query without a path has
        status ``failed`` (its message says why) and the others are kept.
    :raises InvalidParameterError: if ``pairs`` is not such an array (the message names the
        first bad pair), or for a bad option.
    :raises InvalidPointError: if a start or goal is off the map or not free at the clearance;
        the message names the pair (``pair 3: start point ...``) and its ``index`` attribute
        holds its index.
    """
    g = grid if isinstance(grid, OccupancyGrid) else OccupancyGrid.load(grid)
    key = (planner, enhance, clearance, potential, potential_weight, fallback, exact_time_limit_ms, time_limit,
           type(clearance), type(potential_weight), type(exact_time_limit_ms), type(time_limit))
    clear, settings = _lookup(_POINT_SETTINGS, key) or _point_settings(key)
    return _core.find_paths(g.model(clear), _pair_array(pairs), settings)


def _pair_array(pairs: Any) -> np.ndarray:
    """The queries as a C-contiguous ``(n, 4)`` int64 array, each coordinate checked."""
    from .io._files import describe

    try:
        arr = np.asarray(pairs, dtype=np.float64) if not isinstance(pairs, np.ndarray) else pairs
    except (TypeError, ValueError, OverflowError):
        arr = None
    if arr is not None and arr.size == 0 and arr.ndim <= 2:
        return np.zeros((0, 4), dtype=np.int64)
    if arr is not None and arr.ndim == 3 and arr.shape[1:] == (2, 2):
        arr = arr.reshape(-1, 4)
    if arr is None or arr.ndim != 2 or arr.shape[1] != 4 or arr.dtype.kind not in "iuf":
        shape = "" if arr is None else f" (got shape {arr.shape})"
        raise InvalidParameterError(f"pairs must be an (n, 4) array of rows x0, y0, x1, y1 or a list of (start, goal) "
                                    f"cell pairs{shape}", name="pairs", value=None)
    if arr.dtype.kind in "iu" and arr.dtype.itemsize <= 8 and not (arr.dtype.kind == "u" and arr.dtype.itemsize == 8):
        return np.ascontiguousarray(arr, dtype=np.int64)
    values = arr.astype(np.float64)
    bad = ~(np.isfinite(values) & (values == np.round(values))).all(axis=1)
    if bad.any():
        i = int(np.argmax(bad))
        raise InvalidParameterError(f"pair {i} must be two cells with integer coordinates, got "
                                    f"{describe(arr[i].tolist())}", name="pairs", value=None)
    far = ~(np.abs(values) < 2.0**62).all(axis=1)
    if far.any():
        i = int(np.argmax(far))
        raise InvalidParameterError(f"pair {i} {describe(arr[i].tolist())} is off every map (coordinates beyond "
                                    f"2**62)", name="pairs", value=None)
    return np.ascontiguousarray(values, dtype=np.int64)


def order_goals(points: Any, *, order: Order = "ga", seed: int = _d("seed"), ga: dict[str, Any] | None = None,
                exact_limit: int = _d("exact_limit"), best_time_limit_ms: float = _d("best_time_limit_ms"),
                best_runs: int = _d("best_runs"), time_limit: float | None = None) -> list[int]:
    """The visiting order of ``points`` ((n, 2) array-like, any real coordinates) as a closed
    tour from point 0 on straight-line distances (obstacles ignored, as in the paper). With a
    ``time_limit`` (seconds) the best tour found by then is returned.

    :raises InvalidParameterError: for an unknown method, bad options, or more points than
        ``exact_limit`` with ``order="exact"``.
    """
    pts = np.ascontiguousarray(np.asarray(points, dtype=np.float64).reshape(-1, 2))
    if not np.all(np.isfinite(pts)):
        raise InvalidParameterError("points must be finite numbers", name="points", value=None)
    settings = _options(ga, order=order, seed=seed, exact_limit=exact_limit, best_time_limit_ms=best_time_limit_ms,
                        best_runs=best_runs, time_limit=time_limit)
    return list(_core.order_tour(pts, settings))


def solve_tsp(distances: Any, *, order: Order = "best", seed: int = _d("seed"), ga: dict[str, Any] | None = None,
              exact_limit: int = _d("exact_limit"), best_time_limit_ms: float = _d("best_time_limit_ms"),
              best_runs: int = _d("best_runs"), time_limit: float | None = None) -> list[int]:
    """A closed tour from node 0 over a symmetric ``(n, n)`` matrix of non-negative distances
    (``order`` defaults to ``best`` here). With a ``time_limit`` (seconds) the best tour found
    by then is returned.

    :raises InvalidParameterError: for a matrix that is not square, symmetric (up to 1e-9 of
        its largest distance), finite and non-negative (the message names the first bad
        entry), or bad options.
    """
    d = np.ascontiguousarray(np.asarray(distances, dtype=np.float64))
    if d.ndim != 2 or d.shape[0] != d.shape[1]:
        raise InvalidParameterError(f"distances must be a square matrix, got shape {d.shape}", name="distances")
    # finite, non-negative and symmetric (to a relative 1e-9): checked by the core in one pass,
    # naming the first bad entry (numpy's checks built n x n temporaries: 0.8 s at 5000 nodes)
    settings = _options(ga, order=order, seed=seed, exact_limit=exact_limit, best_time_limit_ms=best_time_limit_ms,
                        best_runs=best_runs, time_limit=time_limit)
    return list(_core.order_matrix(d, settings))


#: The most random goals asked for at once (checks against the map follow in the core).
MAX_COUNT = 2**32


def random_goals(grid: OccupancyGrid | str | PathLike[str], count: int, *, clearance: float = _d("clearance"),
                 seed: int = _d("seed")) -> np.ndarray:
    """``count`` distinct random goals, free at the clearance and mutually reachable, seeded.

    :raises InvalidParameterError: if the largest connected free region is too small.
    """
    if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or not 0 <= count <= MAX_COUNT:
        raise InvalidParameterError(f"count must be an integer from 0 to {MAX_COUNT}, got {_short(count)}",
                                    name="count", value=count)
    settings = _options(clearance=clearance, seed=seed)
    g = _as_grid(grid)
    return _core.random_goals(g.model(settings["clearance"]), int(count), settings["seed"])


def _short(value: Any) -> str:
    from .io._files import describe

    return describe(value)
