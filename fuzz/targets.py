"""The fuzz targets: one function per file parser, taking the raw bytes of a file.

Each target writes the bytes to a scratch file with the parser's suffix and calls the parser.
Every :class:`multigoal.MultigoalError` is an expected outcome (the input was refused with a
message); any other exception escaping the parser -- ``IndexError``, a ``ValueError`` that is
not multigoal's, ``RecursionError``, ``MemoryError``, ``UnicodeDecodeError``, a warning
(warnings are errors here) -- is a crash. Used by the atheris scripts ``fuzz_<name>.py`` and,
without atheris, by ``tests/test_fuzz_smoke.py``.
"""

from __future__ import annotations

import atexit
import contextlib
import shutil
import tempfile
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from multigoal.exceptions import MultigoalError
from multigoal.io.goals import load_goals
from multigoal.io.maps import load_image_map, load_movingai_map, load_npy_map, load_ros_map
from multigoal.io.tsplib import load_best_solutions, load_tour, load_tsp
from multigoal.plan import Plan

__all__ = ["TARGETS", "Target", "run_input"]

_SCRATCH = Path(tempfile.mkdtemp(prefix="multigoal-fuzz-"))
atexit.register(shutil.rmtree, _SCRATCH, ignore_errors=True)

#: The small image that the ROS YAML inputs name (written once; see ``seeds.ros_image``).
ROS_IMAGE_NAME = "map.pgm"


@dataclass(frozen=True)
class Target:
    """A parser under test: ``parse`` reads the scratch file ``path``."""

    name: str
    suffix: str
    parse: Callable[[Path], object]
    what: str


def _ros(path: Path) -> object:
    """The YAML file names ``map.pgm`` (the seeds do); it is written next to it on first use."""
    image = path.parent / ROS_IMAGE_NAME
    if not image.exists():
        from seeds import ros_image

        image.write_bytes(ros_image())
    return load_ros_map(path)


def _tour_and_best(path: Path) -> object:
    """A TSPLIB tour file is also fed to the ``bestSolutions.txt`` reader: both are line-based
    readers of the same module, and each must refuse what it cannot read."""
    _run_expected(lambda: load_best_solutions(path))
    return load_tour(path)


def _goals_both(path: Path) -> object:
    return load_goals(path, scen_columns="both")


TARGETS: dict[str, Target] = {t.name: t for t in [
    Target("movingai", ".map", load_movingai_map, "MovingAI .map"),
    Target("scen", ".scen", _goals_both, "MovingAI .scen (load_goals, both columns)"),
    Target("ros_yaml", ".yaml", _ros, "ROS map_server YAML (the image it names is a fixed small PGM)"),
    Target("image", ".png", load_image_map, "PGM/PNG/any Pillow image"),
    Target("npy", ".npy", load_npy_map, "NumPy .npy map"),
    Target("tsplib", ".tsp", load_tsp, "TSPLIB .tsp"),
    Target("tsplib_tour", ".tour", _tour_and_best, "TSPLIB .tour and bestSolutions.txt"),
    Target("goals_csv", ".csv", load_goals, "goal CSV"),
    Target("goals_json", ".json", load_goals, "goal JSON"),
    Target("plan", ".json", Plan.from_json, "plan JSON (Plan.from_json)"),
]}


def _run_expected(call: Callable[[], object]) -> None:
    """``call()``; a MultigoalError is fine, anything else (warnings included) propagates."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with contextlib.suppress(MultigoalError):
            call()


def scratch_dir() -> Path:
    """The folder of the scratch files (the ROS target's image lives there too)."""
    return _SCRATCH


def run_input(target: Target, data: bytes) -> None:
    """Feed ``data`` to ``target`` as a file; raises only for a crash."""
    path = _SCRATCH / f"input{target.suffix}"
    path.write_bytes(data)
    _run_expected(lambda: target.parse(path))
