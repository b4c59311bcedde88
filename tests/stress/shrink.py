"""Greedy minimisation of a violating instance to a tiny reproducer.

Keeps any change that leaves the instance violating with a problem of the same kind: options
back to their defaults, fewer goals and robots, rows and columns cut from the map's edges,
blocked cells opened one at a time. Coordinates are shifted when a first row or column goes.
"""

from __future__ import annotations

import copy
from collections.abc import Callable
from typing import Any

from stress.instances import run

Spec = dict[str, Any]


def kinds(record: dict[str, Any]) -> set[str]:
    """The problem kinds of a record (the text before the first colon)."""
    return {p.split(":", 1)[0] for p in record["problems"]}


def _shift(spec: Spec, dx: int, dy: int) -> None:
    """Moves every coordinate of the spec by (dx, dy)."""
    def move(p):
        return [p[0] + dx, p[1] + dy]
    for key in ("start", "goal"):
        if spec.get(key) is not None:
            spec[key] = move(spec[key])
    if spec.get("goals") is not None:
        spec["goals"] = [move(g) for g in spec["goals"]]
    starts = spec.get("options", {}).get("starts")
    if starts is not None:
        spec["options"]["starts"] = [move(s) for s in starts]


def _candidates(spec: Spec):
    """Smaller variants of ``spec``, most promising first."""
    opts = spec.get("options", {})
    for key in [k for k in opts if k not in ("robots", "starts", "mode", "fleet")]:
        s = copy.deepcopy(spec)
        del s["options"][key]
        yield s
    goals = spec.get("goals")
    if goals is not None:
        for k in range(len(goals)):
            s = copy.deepcopy(spec)
            del s["goals"][k]
            yield s
    starts = opts.get("starts")
    if starts and len(starts) > 1:
        for k in range(len(starts)):
            s = copy.deepcopy(spec)
            del s["options"]["starts"][k]
            s["options"]["robots"] = len(s["options"]["starts"])
            yield s
    elif opts.get("robots", 1) > 1 and not starts:
        s = copy.deepcopy(spec)
        s["options"]["robots"] -= 1
        yield s
    rows = spec["rows"]
    for cut in ("top", "bottom", "left", "right"):
        if (cut in ("top", "bottom") and len(rows) > 1) or (cut in ("left", "right") and len(rows[0]) > 1):
            s = copy.deepcopy(spec)
            if cut == "top":
                s["rows"] = rows[1:]
                _shift(s, 0, -1)
            elif cut == "bottom":
                s["rows"] = rows[:-1]
            elif cut == "left":
                s["rows"] = [r[1:] for r in rows]
                _shift(s, -1, 0)
            else:
                s["rows"] = [r[:-1] for r in rows]
            yield s
    for y, row in enumerate(rows):
        for x, ch in enumerate(row):
            if ch == "@":
                s = copy.deepcopy(spec)
                s["rows"][y] = row[:x] + "." + row[x + 1:]
                yield s


def shrink(spec: Spec, keep: Callable[[dict[str, Any]], bool] | None = None, budget: int = 4000) -> Spec:
    """The smallest variant of ``spec`` found that still violates with a shared problem kind
    (or satisfies ``keep``), trying at most ``budget`` runs."""
    spec = copy.deepcopy(spec)
    first = run(spec)
    if keep is None:
        wanted = kinds(first) - {"harness"}

        def keep(record):
            return record["outcome"] == "violation" and bool(kinds(record) & wanted)
    if spec.get("goals") is None and first.get("goals") is not None and "random_goals" not in kinds(first):
        spec["goals"], spec["goals_from"] = first["goals"], "oracle"
        spec.pop("random_goals", None)
    runs, improved = 0, True
    while improved and runs < budget:
        improved = False
        for candidate in _candidates(spec):
            runs += 1
            if keep(run(candidate)):
                spec, improved = candidate, True
                break
            if runs >= budget:
                break
    return spec
