"""Invalid requests: a valid instance with one thing broken that the README says is refused.

Each mutation edits the spec in place and records what must make the call fail in
``spec["expect_refusal"]`` (and its name in ``spec["mutation"]``); the runner then demands a
:class:`multigoal.MultigoalError` that is also a ``ValueError``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from stress.instances import TINY_REFUSED, _pick
from stress.oracle import Graph8

Spec = dict[str, Any]


def _goal_list(spec: Spec) -> list[list[float]] | None:
    """The goals to break (a path's start and goal count as two goals)."""
    if spec["call"] == "path":
        return [spec["start"], spec["goal"]]
    return spec.get("goals")


def _set_goal(spec: Spec, k: int, cell) -> None:
    if spec["call"] == "path":
        spec["start" if k == 0 else "goal"] = list(cell)
    else:
        spec["goals"][k] = list(cell)


def goal_in_obstacle(rng, spec: Spec, graph: Graph8) -> str | None:
    goals = _goal_list(spec)
    ys, xs = np.nonzero(graph.blocked)
    if goals is None or len(xs) == 0:
        return None
    k = int(rng.integers(len(xs)))
    _set_goal(spec, int(rng.integers(len(goals))), (int(xs[k]), int(ys[k])))
    return "a goal in an obstacle"


def goal_too_close(rng, spec: Spec, graph: Graph8) -> str | None:
    """A free cell whose centre is nearer than the clearance to an obstacle or the border."""
    goals = _goal_list(spec)
    ys, xs = np.nonzero(~graph.blocked & ~graph.free)
    if goals is None or len(xs) == 0:
        return None
    k = int(rng.integers(len(xs)))
    _set_goal(spec, int(rng.integers(len(goals))), (int(xs[k]), int(ys[k])))
    return "a goal closer than the clearance to an obstacle"


def goal_off_map(rng, spec: Spec, graph: Graph8) -> str | None:
    goals = _goal_list(spec)
    if goals is None:
        return None
    cell = _pick(rng, [(-1, 0), (0, -1), (graph.w, 0), (0, graph.h), (graph.w + 5, graph.h + 5)])
    _set_goal(spec, int(rng.integers(len(goals))), cell)
    return "a goal off the map"


def goal_not_integer(rng, spec: Spec, graph: Graph8) -> str | None:
    goals = _goal_list(spec)
    if goals is None:
        return None
    k = int(rng.integers(len(goals)))
    _set_goal(spec, k, (goals[k][0] + 0.5, goals[k][1]))
    return "a goal that is not a cell"


def duplicate_goal(rng, spec: Spec, graph: Graph8) -> str | None:
    goals = spec.get("goals")
    if spec["call"] == "path" or goals is None or len(goals) < 2:
        return None
    goals[1] = list(goals[0])
    return "duplicate goals"


def one_goal(rng, spec: Spec, graph: Graph8) -> str | None:
    if spec["call"] != "tour" or spec.get("goals") is None:
        return None
    spec["goals"] = spec["goals"][:1]
    return "fewer than 2 goals"


def unreachable_goal(rng, spec: Spec, graph: Graph8) -> str | None:
    """A goal in another component than goal 0."""
    goals = spec.get("goals")
    if spec["call"] == "path" or goals is None or len(goals) < 2:
        return None
    other = np.flatnonzero((graph.label >= 0) & (graph.label != graph.component(goals[0])))
    if len(other) == 0:
        return None
    i = int(rng.choice(other))
    goals[-1] = [int(i % graph.w), int(i // graph.w)]
    return "a goal unreachable from the others" if goals[-1] not in goals[:-1] else "duplicate goals"


def tiny_clearance(rng, spec: Spec, graph: Graph8) -> str | None:
    spec["clearance"] = float(_pick(rng, TINY_REFUSED))
    return f"positive clearance {spec['clearance']!r} below 1e-6"


def bad_clearance(rng, spec: Spec, graph: Graph8) -> str | None:
    spec["clearance"] = _pick(rng, [-0.5, float("nan"), float("inf"), float(max(graph.w, graph.h) + 1)])
    return f"clearance {spec['clearance']!r} out of range"


def bad_name(rng, spec: Spec, graph: Graph8) -> str | None:
    keys = ["planner", "enhance", "fallback", "potential"]
    if spec["call"] != "path":
        keys += ["order", "distance"]
    if spec["call"] == "fleet":
        keys += ["mode", "objective"]
    key = _pick(rng, keys)
    spec["options"][key] = _pick(rng, ["", "dijkstra", "BNM", "random"])
    return f"unknown {key}"


def bad_number(rng, spec: Spec, graph: Graph8) -> str | None:
    choices: list[tuple[str, Any]] = [("exact_time_limit_ms", 0.0), ("exact_time_limit_ms", -5.0),
                                      ("exact_time_limit_ms", float("nan"))]
    if spec["call"] != "path":
        choices += [("seed", -1), ("seed", 2**64), ("best_time_limit_ms", 0.0), ("exact_limit", -1),
                    ("ga", {"population": -1}), ("ga", {"crossover": float("nan")}), ("ga", {"colonies": 3})]
    key, value = choices[int(rng.integers(len(choices)))]
    spec["options"][key] = value
    return f"{key}={value!r}"


def over_exact_limit(rng, spec: Spec, graph: Graph8) -> str | None:
    """``order="exact"`` with more goals than ``exact_limit`` (not in split mode: there the
    allocation orders the goals and ``order`` does not apply)."""
    goals = spec.get("goals")
    if spec["call"] == "path" or goals is None or len(goals) < 3 or spec["options"].get("mode") == "split":
        return None
    spec["options"].update(order="exact", exact_limit=int(rng.integers(0, len(goals))))
    return "more goals than exact_limit"


def bad_fleet(rng, spec: Spec, graph: Graph8) -> str | None:
    """Fleet options the README refuses: no robots, a start count that does not match, starts
    closer than twice the radius, open tours in visit-all, a negative radius."""
    if spec["call"] != "fleet":
        return None
    opts = spec["options"]
    choice = _pick(rng, ["robots", "count", "close", "open", "radius"])
    if choice == "robots":
        opts.pop("starts", None)
        opts.pop("fleet", None)
        opts["robots"] = 0
        return "no robots"
    if choice == "open":
        opts.update(mode="visit-all", open_tours=True)
        return "open tours in visit-all mode"
    if choice == "radius":
        opts["robot_radius"] = _pick(rng, [-0.5, 0.0, float("nan")])
        return "robot radius not positive"
    starts = opts.get("starts")
    if not starts:
        return None
    if choice == "count":
        opts["robots"] = len(starts) + 1
        return "more robots than starts"
    opts["starts"] = starts[:1] * 2 + starts[1:]
    opts["robots"] = len(opts["starts"])
    return "two robots at one start"


#: Every mutation; those that do not apply to a spec return None and another is tried.
MUTATIONS: dict[str, Callable[[Any, Spec, Graph8], str | None]] = {
    "goal-in-obstacle": goal_in_obstacle, "goal-too-close": goal_too_close, "goal-off-map": goal_off_map,
    "goal-not-integer": goal_not_integer, "duplicate-goal": duplicate_goal, "one-goal": one_goal,
    "unreachable-goal": unreachable_goal, "tiny-clearance": tiny_clearance, "bad-clearance": bad_clearance,
    "bad-name": bad_name, "bad-number": bad_number, "over-exact-limit": over_exact_limit, "bad-fleet": bad_fleet,
}


def mutate(rng, spec: Spec, graph: Graph8) -> None:
    """Break one thing of ``spec``; goals drawn by ``random_goals`` are resolved by the oracle
    first (the mutation needs them)."""
    if spec.get("goals") is None and spec["call"] != "path":
        from stress.instances import _oracle_goals
        spec["goals"] = _oracle_goals(rng, graph, spec["random_goals"]["count"], False) or [[0, 0], [0, 0]]
        spec.pop("random_goals", None)
        spec["goals_from"] = "oracle"
    names = list(MUTATIONS)
    for k in rng.permutation(len(names)):
        why = MUTATIONS[names[k]](rng, spec, graph)
        if why is not None:
            spec["mutation"], spec["expect_refusal"] = names[k], why
            return
