"""``check``: the independent validation of a plan against its map."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import _core
from .grid import OccupancyGrid
from .plan import Plan

__all__ = ["CheckProblem", "CheckReport", "check"]


@dataclass(frozen=True)
class CheckProblem:
    """One violation: ``kind`` is ``collision``, ``gap``, ``length``, ``goal``, ``failed``,
    ``tour`` or ``map``; ``robot`` and ``segment`` locate it."""

    kind: str
    message: str
    robot: int | None = None
    segment: int | None = None

    def __str__(self) -> str:
        where = "" if self.robot is None else f"robot {self.robot}"
        if self.segment is not None:
            where += f" segment {self.segment}"
        return f"{where + ': ' if where else ''}{self.kind}: {self.message}"


@dataclass
class CheckReport:
    """The verdict: ``valid`` is true iff ``problems`` is empty."""

    problems: list[CheckProblem] = field(default_factory=list)
    pieces_checked: int = 0

    @property
    def valid(self) -> bool:
        return not self.problems

    def __bool__(self) -> bool:
        return self.valid

    def to_dict(self) -> dict[str, Any]:
        return {"valid": self.valid, "pieces_checked": self.pieces_checked,
                "problems": [{"kind": p.kind, "message": p.message, "robot": p.robot, "segment": p.segment}
                             for p in self.problems]}


def _core_dict(plan: Plan) -> dict[str, Any]:
    def seg(s: Any) -> dict[str, Any]:
        initial = None if s.initial_path is None else np.ascontiguousarray(s.initial_path, dtype=np.float64).reshape(-1, 2)
        return {"from": s.from_, "to": s.to, "to_goal": s.to_goal, "planner": s.planner, "status": s.status,
                "message": s.message, "path": np.ascontiguousarray(s.path, dtype=np.float64).reshape(-1, 2),
                "initial_path": initial, "length": float(s.length)}

    robots = [{"id": r.id, "start": r.start, "tour": list(r.tour), "length": float(r.length),
               "segments": [seg(s) for s in r.segments]} for r in plan.robots]
    goals = np.ascontiguousarray(plan.goals, dtype=np.int64).reshape(-1, 2)
    return {"goals": goals, "robots": robots, "length": float(plan.length)}


def check(grid: OccupancyGrid, plan: Plan) -> CheckReport:
    """Validate ``plan`` on ``grid`` with geometry that shares no code with the planners: every
    segment and initial path collision-free at the plan's clearance, segments contiguous,
    reported lengths true, each goal visited, each tour closed, and the map size matching."""
    report = CheckReport()
    if (plan.map.width, plan.map.height) != (grid.width, grid.height):
        report.problems.append(CheckProblem("map", f"plan was made on a {plan.map.width}x{plan.map.height} map, "
                                                   f"this map is {grid.width}x{grid.height}"))
        return report
    clearance = float(plan.settings.get("clearance", 0.5))
    visit_all = plan.settings.get("mode", "visit-all") == "visit-all"
    raw = _core.check_plan(grid._core, clearance, _core_dict(plan), visit_all)
    report.pieces_checked = int(raw["pieces_checked"])
    report.problems.extend(CheckProblem(p["kind"], p["message"], p["robot"], p["segment"]) for p in raw["problems"])
    return report
