"""One stress instance: drawn from ``(master seed, index)``, run through the public API, judged.

An instance is a plain JSON-ready dict (the *spec*: map rows, clearance, goals or how to draw
them, the call and its options), so that every violation can be saved and replayed as is.
Outcomes:

* ``ok``: a plan (or path) without failed segments that passed the checker and the oracle;
* ``partial`` / ``failed``: the plan's status, its planned parts sound;
* ``refused``: a :class:`multigoal.MultigoalError` for input the oracle also finds invalid;
* ``violation``: the checker or the oracle disagrees with the plan, the same seed gave another
  plan, a valid input was refused or an invalid one accepted, or anything but a
  ``MultigoalError`` (a panic, an ``InternalError``) came out.
"""

from __future__ import annotations

import json
import math
import time
import traceback
from typing import Any

import numpy as np

import multigoal
from stress.maps import from_rows, random_map, to_rows
from stress.oracle import (Graph8, Problem, fleet_problems, goal_problems, incomplete_problems, path_result_problems,
                           start_problems, tour_problems)

#: The clearance classes: touching, the smallest allowed, tiny, and the usual sizes.
CLEARANCES = (0.0, 1e-6, 1e-3, 0.3, 0.5, 1.0, 1.5)
#: Positive clearances below the smallest allowed one: must be refused.
TINY_REFUSED = (1e-12, 1e-9, 1e-7, 5e-7)
#: What an instance calls, with its weight.
KINDS = {"tour": 0.48, "fleet": 0.27, "path": 0.18, "invalid": 0.07}
#: Checker problem kinds that may never appear, even in a partial plan.
HARD_KINDS = {"conflict", "collision", "speed", "time", "length", "gap"}
#: Stages whose time limits can bind (ordering ``best`` and the split allocation: 1000 and
#: 200-500 ms; the exact planner inside taut and the exact segments: 5000 ms), with the time
#: in ms above which equal seeds need not give equal plans (the README promises determinism
#: only where no time limit binds).
TIMED_MS = {"order": 100.0, "paths": 2000.0, "enhance": 2000.0}
#: Every how many instances the plan file round trip is checked (the schema check is slow).
ROUND_TRIP_EVERY = 8


def _pick(rng: np.random.Generator, options, weights=None):
    """One of ``options``, uniformly or by ``weights``."""
    options = list(options)
    if weights is None:
        return options[int(rng.integers(len(options)))]
    p = np.asarray(weights, float)
    return options[int(rng.choice(len(options), p=p / p.sum()))]


# ------------------------------------------------------------------------------- drawing ---

def _oracle_goals(rng, graph: Graph8, count: int, anywhere: bool) -> list[list[int]] | None:
    """``count`` distinct free cells from the largest component (or from anywhere, which may
    span components), chosen with the oracle only."""
    if not graph.sizes:
        return None
    if anywhere:
        pool = np.flatnonzero(graph.free.ravel())
    else:
        pool = np.flatnonzero(graph.label == int(np.argmax(graph.sizes)))
    if len(pool) < count:
        return None
    chosen = rng.choice(pool, size=count, replace=False)
    return [[int(i % graph.w), int(i // graph.w)] for i in chosen]


def _planning_options(rng) -> dict[str, Any]:
    """Every choice of the planning pipeline, uniformly."""
    opts = {"order": _pick(rng, multigoal.ORDERS), "distance": _pick(rng, multigoal.DISTANCES),
            "planner": _pick(rng, multigoal.PLANNERS), "enhance": _pick(rng, multigoal.ENHANCERS),
            "fallback": _pick(rng, multigoal.FALLBACKS), "seed": int(rng.integers(0, 2**32))}
    if rng.random() < 0.3:
        opts["potential"] = _pick(rng, multigoal.POTENTIALS)
        opts["potential_weight"] = float(_pick(rng, [0.0, 0.5, 1.0, 2.0]))
    if rng.random() < 0.1:
        opts["ga"] = {"population": int(rng.integers(4, 40)), "generations": int(rng.integers(1, 200))}
    return opts


def _fleet_starts(rng, graph: Graph8, goals, robots: int, radius: float, anywhere: bool) -> list[list[int]] | None:
    """Up to ``robots`` free cells pairwise at least 2 r apart, in the goals' component (or
    anywhere, which may be unreachable), greedily in random order."""
    label = graph.component(goals[0])
    pool = np.flatnonzero(graph.free.ravel() if anywhere else graph.label == label)
    chosen: list[np.ndarray] = []
    for i in rng.permutation(pool):
        p = np.array([i % graph.w, i // graph.w], float)
        if all(np.hypot(*(p - q)) >= max(2 * radius, 1.0) for q in chosen):
            chosen.append(p)
        if len(chosen) == robots:
            break
    return [[int(v) for v in p] for p in chosen] or None


def draw(master_seed: int, index: int) -> dict[str, Any]:
    """The instance ``index`` of a run: a pure function of its two seeds."""
    rng = np.random.default_rng([master_seed, index])
    generator, blocked = random_map(rng)
    h, w = blocked.shape
    spec: dict[str, Any] = {"master_seed": master_seed, "index": index, "generator": generator,
                            "rows": to_rows(blocked), "clearance": float(_pick(rng, CLEARANCES))}
    kind = _pick(rng, KINDS, list(KINDS.values()))
    base = _pick(rng, ["tour", "fleet", "path"]) if kind == "invalid" else kind
    spec["kind"], spec["call"] = kind, base
    graph = Graph8(blocked, spec["clearance"])
    if base == "path":
        _draw_path(rng, spec, graph)
    else:
        _draw_goals(rng, spec, graph, 1 if base == "fleet" else 2)
        spec["options"] = _planning_options(rng)
        if base == "fleet":
            _draw_fleet(rng, spec, graph)
    if kind == "invalid":
        from stress.mutations import mutate  # mutations builds on this module's helpers
        mutate(rng, spec, graph)
    spec["size"] = f"{h}x{w}"
    return spec


def _draw_goals(rng, spec: dict[str, Any], graph: Graph8, minimum: int) -> None:
    """2..8 goals (1..8 for fleets, few more often), by ``random_goals`` at run time, by the
    oracle from the largest component, or by the oracle from anywhere (may be refused)."""
    count = int(_pick(rng, range(minimum, 9), [4, 4, 3, 3, 2, 2, 1, 1][:9 - minimum]))
    way = _pick(rng, ["random_goals", "oracle", "anywhere"], [0.45, 0.4, 0.15])
    goals = None if way == "random_goals" else _oracle_goals(rng, graph, count, way == "anywhere")
    if goals is None:
        spec["random_goals"] = {"count": count, "seed": int(rng.integers(0, 2**32))}
        spec["goals"] = None
    else:
        spec["goals"] = goals
    spec["goals_from"] = "random_goals" if goals is None else way


def _draw_fleet(rng, spec: dict[str, Any], graph: Graph8) -> None:
    """Robots 1..4, mode, objective and open tours (split only), sometimes a radius and
    given starts; one robot without starts is forced through the fleet planner."""
    opts = spec["options"]
    opts["robots"] = int(rng.integers(1, 5))
    opts["mode"] = _pick(rng, ["visit-all", "split"])
    if opts["mode"] == "split":
        opts["objective"] = _pick(rng, ["makespan", "sum"])
        opts["open_tours"] = bool(rng.random() < 0.5)
    if rng.random() < 0.3:
        opts["robot_radius"] = float(_pick(rng, [0.25, 0.5, 0.75, 1.0]))
    radius = robot_radius(opts, spec["clearance"])
    goals = spec["goals"]
    if goals is not None and rng.random() < 0.4:
        starts = _fleet_starts(rng, graph, goals, opts["robots"], radius, rng.random() < 0.15)
        if starts is not None:
            opts["starts"] = starts
            opts["robots"] = len(starts)
    if opts["robots"] == 1 and "starts" not in opts:
        opts["fleet"] = True


def _draw_path(rng, spec: dict[str, Any], graph: Graph8) -> None:
    """Two free cells (sometimes in different components, sometimes equal) and the options."""
    ends = _oracle_goals(rng, graph, 2, rng.random() < 0.3)
    if ends is None:  # no two free cells: any two cells, which must then be refused
        ends = [[0, 0], [graph.w - 1, graph.h - 1]]
    if rng.random() < 0.05:
        ends[1] = ends[0]
    spec["start"], spec["goal"] = ends
    spec["options"] = {"planner": _pick(rng, multigoal.PLANNERS), "enhance": _pick(rng, multigoal.ENHANCERS),
                       "fallback": _pick(rng, multigoal.FALLBACKS)}
    if rng.random() < 0.3:
        spec["options"]["potential"] = _pick(rng, multigoal.POTENTIALS)


# ------------------------------------------------------------------------------- running ---

def _clearance_problem(c: Any, h: int, w: int) -> str | None:
    """Why a clearance is refused (README and the fix for tiny ones), None if it is usable."""
    if isinstance(c, bool) or not isinstance(c, (int, float)) or not np.isfinite(c) or c < 0:
        return f"clearance {c!r} is not a finite number >= 0"
    if 0 < c < 1e-6:
        return f"positive clearance {c!r} below 1e-6"
    if c > max(h, w):
        return f"clearance {c!r} larger than the map"
    return None


def expected_problems(spec: dict[str, Any], graph: Graph8 | None, goals) -> list[str] | None:
    """Why the request is invalid by the documented rules ([]: valid; None: the oracle cannot
    tell, e.g. whether default fleet starts fit)."""
    if spec.get("expect_refusal"):
        return [spec["expect_refusal"]]
    h, w = len(spec["rows"]), len(spec["rows"][0])
    why = _clearance_problem(spec["clearance"], h, w)
    if why:
        return [why]
    if _clearance_problem(effective_clearance(spec), h, w):
        return [f"robot radius {effective_clearance(spec)!r} does not fit the map"]
    opts = spec.get("options", {})
    if spec["call"] == "path":
        return [f"{role} {p} not free" for role, p in (("start", spec["start"]), ("goal", spec["goal"]))
                if not graph.is_free(p)]
    out = goal_problems(graph, np.asarray(goals), 2 if spec["call"] == "tour" else 1)
    if opts.get("order") == "exact" and len(goals) > opts.get("exact_limit", 15):
        out.append("more goals than exact_limit")
    if spec["call"] == "fleet" and not out:
        radius = robot_radius(opts, spec["clearance"])
        if opts.get("starts") is not None:
            out += start_problems(graph, np.asarray(goals), np.asarray(opts["starts"]), radius)
            return out
        room = graph.sizes[graph.component(goals[0])] - len(goals)  # start cells: the goals' region, no goal
        if opts.get("robots", 1) > room:
            out.append(f"{opts.get('robots', 1)} robots, {room} free cells for their starts")
        elif radius > 0.5:
            return None  # distinct cells are 1 apart: with 2 r > 1 whether the starts fit is a packing question
    return out


def effective_clearance(spec: dict[str, Any]) -> float:
    """The clearance plans keep: a fleet robot is a disk, so its centre keeps the larger of the
    clearance and its radius from obstacles (goals and starts must be free at it)."""
    c = spec["clearance"]
    if spec["call"] != "fleet" or not isinstance(c, float) or not math.isfinite(c) or c < 0:
        return c
    radius = robot_radius(spec.get("options", {}), c)
    return max(c, radius) if math.isfinite(radius) and radius > 0 else c


def robot_radius(options: dict[str, Any], clearance: float) -> float:
    """The fleet's robot radius: as given, else the clearance, else 0.5 at clearance 0."""
    radius = options.get("robot_radius")
    return float(radius) if radius is not None else (clearance if clearance > 0 else 0.5)


def _call(spec: dict[str, Any], grid: multigoal.OccupancyGrid, goals) -> Any:
    """The public API call the spec describes: ``find_path`` or ``plan``."""
    opts = dict(spec.get("options", {}))
    c = spec["clearance"]
    if spec["call"] == "path":
        return multigoal.find_path(grid, spec["start"], spec["goal"], clearance=c, **opts)
    return multigoal.plan(grid, goals, clearance=c, **opts)


def _canonical(result: Any) -> str:
    """A plan or path as text without its timings: equal texts, identical results."""
    if isinstance(result, multigoal.Plan):
        d = result.to_dict()
        d.pop("timings_ms")
    else:
        d = {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in vars(result).items()}
    return json.dumps(d, sort_keys=True, default=str)


def _timing_may_bind(result: Any) -> bool:
    """Whether a time limit may have shaped the result (then a re-run may differ)."""
    if not isinstance(result, multigoal.Plan):
        return "time limit" in result.message
    slow = any(result.timings_ms.get(stage, 0.0) > ms for stage, ms in TIMED_MS.items())
    return slow or any("time limit" in s.message for s in result.segments)


def _goals(spec: dict[str, Any], grid, graph: Graph8 | None) -> tuple[Any, list[Problem]]:
    """The goals of a spec, drawn by ``random_goals`` when the spec says so (and then judged:
    distinct free cells of a largest component, or a refusal only when none is large enough)."""
    if spec.get("goals") is not None or spec["call"] == "path":
        return spec.get("goals"), []
    req = spec["random_goals"]
    try:
        goals = multigoal.random_goals(grid, req["count"], clearance=spec["clearance"], seed=req["seed"])
    except multigoal.MultigoalError as exc:
        big = max(graph.sizes, default=0) if graph is not None else 0
        if graph is not None and big >= req["count"]:
            return None, [Problem("refused-valid", f"random_goals({req['count']}) refused with a component "
                                                   f"of {big} cells: {exc}")]
        raise
    if graph is None:
        raise _Violation([Problem("accepted-invalid", f"random_goals accepted clearance {spec['clearance']!r}")])
    goals = np.asarray(goals).reshape(-1, 2)
    problems = [Problem("random_goals", m) for m in goal_problems(graph, goals, 0)]
    if len(goals) != req["count"]:
        problems.append(Problem("random_goals", f"{len(goals)} goals for a count of {req['count']}"))
    elif not problems and graph.sizes[graph.component(goals[0])] != max(graph.sizes):
        problems.append(Problem("random_goals", "the goals are not in a largest component"))
    return goals.tolist(), problems


def _judge(spec: dict[str, Any], blocked, grid, goals, result, graph: Graph8) -> list[Problem]:
    """Oracle and checker on a returned plan or path."""
    c, opts = effective_clearance(spec), spec.get("options", {})
    if spec["call"] == "path":
        return path_result_problems(blocked, c, spec["start"], spec["goal"], result, opts, graph)
    if spec["call"] == "fleet":
        problems = fleet_problems(blocked, c, goals, result, opts, graph)
    else:
        problems = tour_problems(blocked, c, goals, result, opts, graph)
        problems += incomplete_problems(result.segments, opts.get("planner", "bnm"), opts.get("fallback", "astar"))
    report = multigoal.check(grid, result)
    kinds = {p.kind for p in report.problems}
    if result.status == "ok" and not report.valid:
        problems += [Problem("checker", f"ok plan rejected: {p}") for p in report.problems]
    elif kinds & HARD_KINDS:
        problems += [Problem("checker", f"{result.status} plan: {p}") for p in report.problems if p.kind in HARD_KINDS]
    oracle_hard = [p for p in problems if p.kind in ("collision", "separation", "speed", "time", "gap", "endpoint")]
    if oracle_hard and report.valid:
        problems.append(Problem("checker-missed", f"the checker passed a plan with {oracle_hard[0]}"))
    return problems


def run(spec: dict[str, Any]) -> dict[str, Any]:
    """Run one instance; returns its record (outcome, problems, time, exception, goals)."""
    t0 = time.perf_counter()
    record: dict[str, Any] = {"outcome": None, "problems": [], "exception": None}
    try:
        _run(spec, record)
    except Exception as exc:  # a bug of the oracle or the harness: report it, never hide it
        record["outcome"] = "violation"
        record["problems"].append(str(Problem("harness", f"{type(exc).__name__}: {exc}")))
        record["exception"] = traceback.format_exc()
    record["seconds"] = time.perf_counter() - t0
    return record


def _run(spec: dict[str, Any], record: dict[str, Any]) -> None:
    """Goals, the call, then the judges: expectation, oracle and checker, determinism, file."""
    blocked = from_rows(spec["rows"])
    h, w = blocked.shape
    usable = _clearance_problem(spec["clearance"], h, w) is None and \
        _clearance_problem(effective_clearance(spec), h, w) is None
    graph = Graph8(blocked, effective_clearance(spec)) if usable else None
    grid = multigoal.OccupancyGrid(blocked)
    try:
        goals, problems = _goals(spec, grid, graph)
        record["goals"] = goals
        if problems and goals is None:
            raise _Violation(problems)
        result = _call(spec, grid, goals)
    except _Violation as v:
        return _finish(record, "violation", v.problems)
    except multigoal.MultigoalError as exc:
        return _refusal(spec, graph, record, exc)
    except BaseException as exc:  # a Rust panic surfaces as a BaseException
        if isinstance(exc, (KeyboardInterrupt, SystemExit)):
            raise
        record["exception"] = traceback.format_exc()
        return _finish(record, "violation", [Problem("exception", f"{type(exc).__name__}: {exc}")])
    expected = expected_problems(spec, graph, goals)
    if expected:
        problems.append(Problem("accepted-invalid", "; ".join(expected)))
    if graph is not None:
        problems += _judge(spec, blocked, grid, goals, result, graph)
    problems += _determinism(spec, goals, result)
    if isinstance(result, multigoal.Plan) and spec.get("index", 0) % ROUND_TRIP_EVERY == 0:
        problems += _round_trip(result)
    status = result.status if isinstance(result, multigoal.Plan) else ("failed" if result.status == "failed" else "ok")
    record["status"] = status
    _finish(record, "violation" if problems else status, problems)


class _Violation(Exception):
    """Raised inside ``_run`` to end an instance early as a violation."""

    def __init__(self, problems: list[Problem]):
        super().__init__("; ".join(map(str, problems)))
        self.problems = problems


def _refusal(spec, graph, record, exc: multigoal.MultigoalError) -> None:
    """A refusal is sound iff it is a ``ValueError`` kind of ``MultigoalError`` (never an
    ``InternalError``) for a request the documented rules also find invalid."""
    record["exception"] = f"{type(exc).__name__}: {exc}"
    problems = []
    if isinstance(exc, multigoal.InternalError):
        problems.append(Problem("internal", record["exception"]))
    elif not isinstance(exc, ValueError):
        problems.append(Problem("refusal-type", f"{type(exc).__name__} is not a ValueError"))
    else:
        goals = record.get("goals", spec.get("goals"))
        if goals is None and spec["call"] != "path":  # random_goals refused: judged in _goals
            return _finish(record, "refused", [])
        expected = expected_problems(spec, graph, goals)
        if expected == [] or (expected is None and getattr(exc, "name", None) != "robots"):
            problems.append(Problem("refused-valid", record["exception"]))
    _finish(record, "violation" if problems else "refused", problems)


def _determinism(spec: dict[str, Any], goals, result) -> list[Problem]:
    """The same request on a fresh grid object gives the identical result."""
    if _timing_may_bind(result):
        return []
    again = _call(spec, multigoal.OccupancyGrid(from_rows(spec["rows"])), goals)
    if _canonical(again) != _canonical(result):
        return [Problem("nondeterministic", "the same seed gave a different result")]
    return []


def _round_trip(plan: multigoal.Plan) -> list[Problem]:
    """The plan file keeps everything: written and read back (schema-checked), it is equal."""
    try:
        back = multigoal.Plan.from_dict(json.loads(json.dumps(plan.to_dict())))
    except multigoal.MultigoalError as exc:
        return [Problem("plan-file", f"a plan as written does not read back: {exc}")]
    if _canonical(back) != _canonical(plan):
        return [Problem("plan-file", "the plan read back from its file differs")]
    return []


def _finish(record: dict[str, Any], outcome: str, problems: list[Problem]) -> None:
    """Sets the outcome and the problems (as text, ready for JSON)."""
    record["outcome"] = outcome
    record["problems"] = [str(p) for p in problems]


def categories(spec: dict[str, Any]) -> dict[str, str]:
    """The dimensions an instance is counted under in the breakdown."""
    opts = spec.get("options", {})
    h, w = len(spec["rows"]), len(spec["rows"][0])
    cats = {"kind": spec["kind"], "generator": spec["generator"],
            "size": "<=10" if max(h, w) <= 10 else ("<=20" if max(h, w) <= 20 else ">20")}
    if spec.get("mutation"):  # the options of a broken request say little: count it by what broke
        cats["mutation"] = spec["mutation"]
        return cats
    cats["clearance"] = repr(spec["clearance"])
    for key in ("planner", "enhance", "fallback"):
        if key in opts:
            cats[key] = str(opts[key])
    if spec["call"] != "path":
        for key in ("order", "distance"):
            cats[key] = str(opts.get(key))
    if spec["call"] == "fleet":
        cats["robots"] = str(opts.get("robots"))
        cats["mode"] = str(opts.get("mode")) + (" open" if opts.get("open_tours") else "")
    return cats

