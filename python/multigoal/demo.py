"""``multigoal demo``: the main job on bundled data."""

from __future__ import annotations

from pathlib import Path

from . import data
from .api import plan, random_goals
from .check import check

__all__ = ["run_demo"]


def run_demo(out: Path, *, goals: int = 10, seed: int = 0) -> tuple[bool, list[str]]:
    """Plan a tour over ``goals`` random goals of the bundled arena map, check it and write
    ``out/plan.json``. Returns whether everything is valid and the lines of a summary."""
    grid = data.load("arena.map")
    targets = random_goals(grid, goals, seed=seed)
    result = plan(grid, targets, seed=seed)
    report = check(grid, result)
    written = result.to_json(out / "plan.json")
    lines = [f"arena.map ({grid.width}x{grid.height}), {goals} goals: status {result.status}, "
             f"length {result.length:.3f} cells, {result.timings_ms['total']:.2f} ms, "
             f"check {'valid' if report.valid else 'INVALID'}", f"wrote {written}"]
    return report.valid and result.status == "ok", lines
