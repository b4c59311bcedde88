"""Behaviour is kept: the plans of a fixed set of problems (every planner, ordering and fleet
mode) equal the recorded ones, apart from timings. Fields added since the recording are allowed;
every recorded field must keep its value. Re-record with ``python tests/golden/record.py`` only
for an intended change of plans."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

import pytest

GOLDEN = Path(__file__).parent / "golden"
sys.path.insert(0, str(GOLDEN))
from cases import CASES  # noqa: E402
from record import OUT, run_case  # noqa: E402


def first_difference(recorded: Any, now: Any, where: str = "plan") -> str | None:
    """Where ``now`` departs from ``recorded`` (``None``: every recorded value is kept)."""
    if isinstance(recorded, dict):
        if not isinstance(now, dict):
            return f"{where}: expected an object, got {now!r:.80}"
        for key, value in recorded.items():
            if key not in now:
                return f"{where}.{key}: missing"
            found = first_difference(value, now[key], f"{where}.{key}")
            if found:
                return found
        return None
    if isinstance(recorded, list):
        if not isinstance(now, list) or len(now) != len(recorded):
            return f"{where}: expected a list of {len(recorded)}, got {now!r:.80}"
        for k, (a, b) in enumerate(zip(recorded, now, strict=True)):
            found = first_difference(a, b, f"{where}[{k}]")
            if found:
                return found
        return None
    return None if recorded == now else f"{where}: recorded {recorded!r:.80}, now {now!r:.80}"


@pytest.mark.parametrize("name", sorted(CASES))
def test_plan_equals_the_recorded_one(name: str, capsys: pytest.CaptureFixture[str]) -> None:
    recorded = json.loads((OUT / f"{name}.json").read_text())
    now = json.loads(json.dumps(run_case(name)))
    capsys.readouterr()
    assert first_difference(recorded, now) is None, first_difference(recorded, now)


def test_first_difference_sees_a_changed_value() -> None:
    recorded = {"robots": [{"length": 1.0, "tour": [0, 1]}]}
    assert first_difference(recorded, {"robots": [{"length": 1.0, "tour": [0, 1]}], "new": 1}) is None
    assert first_difference(recorded, {"robots": [{"length": 1.0, "tour": [1, 0]}]}) == \
        "plan.robots[0].tour[0]: recorded 0, now 1"
    assert "missing" in first_difference(recorded, {"robots": [{"tour": [0, 1]}]})
