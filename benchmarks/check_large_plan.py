"""Validating a large plan file: the linear-time structural validator next to jsonschema.

    python benchmarks/check_large_plan.py [--points 1000000] [--repeat 3] [--skip-jsonschema]

Builds a real plan on the bundled arena map, replaces one segment's path by ``--points`` points
(a file of about 14 MB for 10^6 points), and times, in the same run: ``json.loads`` of the file,
the structural validator (``multigoal.plan.validate_plan_dict``, best of ``--repeat``),
``Plan.from_json`` end to end, and jsonschema's Draft 2020-12 validator on the shipped schema
(once; it takes tens of seconds). Needs jsonschema for the last figure (it is installed with the
``test`` extra); without it that row is skipped.
"""

from __future__ import annotations

import argparse
import importlib.metadata
import json
import tempfile
import time
from pathlib import Path

import multigoal
import multigoal.data
from multigoal.plan import Plan, plan_schema, validate_plan_dict
from _common import markdown_table


def big_plan(points: int) -> dict:
    """A valid plan whose first segment's path has ``points`` points (cells of the arena)."""
    grid = multigoal.data.load("arena.map")
    data = multigoal.plan(grid, multigoal.random_goals(grid, 2, seed=0), seed=0).to_dict()
    data["robots"][0]["segments"][0]["path"] = [[float(i % 40 + 1), float(i // 40 % 40 + 1)] for i in range(points)]
    return data


def best_of(repeat: int, call) -> float:  # type: ignore[no-untyped-def]
    """The fastest of ``repeat`` runs of ``call()``, in seconds."""
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        call()
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--points", type=int, default=1_000_000)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--skip-jsonschema", action="store_true", help="leave out the (slow) jsonschema run")
    args = parser.parse_args()
    data = big_plan(args.points)
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "plan.json"
        path.write_text(json.dumps(data))
        size_mb = path.stat().st_size / 1e6
        timed = [("json.loads", lambda: json.loads(path.read_text())),
                 ("structural validator (validate_plan_dict)", lambda: validate_plan_dict(data)),
                 ("Plan.from_json (read, parse, validate, build)", lambda: Plan.from_json(path))]
        rows = [[name, f"{best_of(args.repeat, call):.3f}"] for name, call in timed]
    try:
        import jsonschema
    except ImportError:
        jsonschema = None
    if jsonschema is not None and not args.skip_jsonschema:
        validator = jsonschema.Draft202012Validator(plan_schema())
        start = time.perf_counter()
        error = jsonschema.exceptions.best_match(validator.iter_errors(data))
        assert error is None, error.message
        version = importlib.metadata.version("jsonschema")
        rows.append([f"jsonschema {version} Draft202012Validator", f"{time.perf_counter() - start:.3f}"])
    print(f"plan with one path of {args.points} points, {size_mb:.1f} MB")
    print(markdown_table(["step", "seconds"], rows))


if __name__ == "__main__":
    main()
