"""Records the plans of ``cases.CASES`` into ``tests/data/golden/`` (timings removed).

Run it only when a change of plans is intended, and say why in the commit:
``python tests/golden/record.py``.
"""

from __future__ import annotations

import json
import sys
import tempfile
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from cases import CASES  # noqa: E402

OUT = HERE.parent / "data" / "golden"


def bundled(name: str) -> Path:
    import multigoal.data

    return Path(multigoal.data.__file__).parent / name


def normalised(plan: dict[str, Any]) -> dict[str, Any]:
    """The plan without what legitimately changes between runs: timings and the map's path."""
    plan = dict(plan)
    plan.pop("timings_ms", None)
    plan["map"] = {k: v for k, v in plan["map"].items() if k != "source"}
    return plan


def run_case(name: str) -> dict[str, Any]:
    from multigoal.cli import main

    map_name, args = CASES[name]
    with tempfile.TemporaryDirectory() as tmp:
        code = main(["plan", str(bundled(map_name)), *args, "--out", tmp])
        if code not in (0, 1):
            raise RuntimeError(f"case {name}: multigoal plan exited {code}")
        (plan_file,) = Path(tmp).glob("*.json")
        return normalised(json.loads(plan_file.read_text()))


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    for name in CASES:
        (OUT / f"{name}.json").write_text(json.dumps(run_case(name), indent=1, sort_keys=True) + "\n")
        print(name)


if __name__ == "__main__":
    main()
