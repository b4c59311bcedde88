"""The ``multigoal`` command line.

Exit codes (docs/errors.md lists every error with an example message):

* 0 success;
* 1 a plan is partial (some segment failed, or ``--time-limit`` was reached: the plan so far is
  written), no path was found, or a check found problems;
* 2 bad input: one line ``multigoal: error: ...`` naming the file or option at fault (an ``--out``
  that is not a writable folder is refused before any planning); ``multigoal`` without a command
  prints the help and exits 2 as well;
* 3 an internal error (a bug): one line ``multigoal: internal error: ...``; set
  ``MULTIGOAL_TRACEBACK=1`` to see the traceback as well;
* 130 interrupted (Ctrl-C): one line ``multigoal: interrupted``; no file of the run is left half
  written, and a plan interrupted before it was written leaves nothing in ``--out``;
* 141 standard output was closed early (``multigoal ... | head -1``), quietly, as a program
  killed by SIGPIPE reports in a shell.

``multigoal --version`` prints ``multigoal X.Y.Z``. The planning options (their flags, choices,
defaults, bounds and help) are built from the core's option table, :data:`multigoal.options.OPTIONS`.
Every file is written to a temporary file in its folder and renamed into place
(:func:`multigoal.io._files.replacing`).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import sys
import traceback
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager, nullcontext
from pathlib import Path
from typing import Any, NoReturn

from . import __version__
from .exceptions import InternalError, InvalidGoalError, InvalidParameterError, InvalidPointError, MultigoalError
from .options import OPTIONS, Option, option
from .world import GOALS_FRAMES

__all__ = ["main"]

EXIT_OK, EXIT_PARTIAL, EXIT_INPUT, EXIT_INTERNAL = 0, 1, 2, 3
#: 128 + SIGINT, what a shell reports for a program stopped by Ctrl-C.
EXIT_INTERRUPTED = 130
#: 128 + SIGPIPE, what a shell reports for a writer whose reader went away (``yes | head -1``),
#: so scripts with ``set -o pipefail`` see multigoal behave like every other tool.
EXIT_BROKEN_PIPE = 141
#: Set this environment variable (to anything but empty or 0) to print the traceback of an
#: internal error as well.
TRACEBACK_ENV = "MULTIGOAL_TRACEBACK"

# Bounds of the numeric options that are not in the core's option table (the table's options
# have their bounds there). They keep every value representable in the core (no OverflowError)
# and refuse absurd ones at once; the planner then checks values against the map (free cells,
# map size) with its own messages. It also owns the minimum counts (at least one robot, at least
# two goals), which is why integer options start at 0 here (see _option_type).
MAX_COUNT = 10**6  # random goals
#: ``plan`` with the GA ordering (the default) and more goals than this prints a note on stderr
#: (after the plan) suggesting ``--order best``: the GA's budget grows with the goals (about a minute at 2000),
#: while local search orders thousands of goals in about a second, and shorter.
GA_NOTE_GOALS = 300
MAX_MAP_CELLS = 10**12
MAX_COORDINATE = 10**12
MAX_RESOLUTION = 10**6  # metres per cell


class _Failure(Exception):
    """Bad input found by the command line itself (or an input error it names better than the
    library can); printed like every input error, exit 2."""


class _Parser(argparse.ArgumentParser):
    """argparse with one-line usage errors (exit 2) and cells such as ``-1,11`` read as values."""

    def __init__(self, *args: Any, **kwargs: Any):
        super().__init__(*args, **kwargs)
        # Python 3.11 and 3.12 take only "-5" or "-.5" for a negative number, so "--from -1,11"
        # read "-1,11" as an unknown option; 3.13 takes anything starting "-digit" as we do. "-inf"
        # and "-nan" are values too, refused by the option's type with its range rather than
        # reported as a missing argument. No option of ours looks like these, so none is shadowed.
        self._negative_number_matcher = re.compile(r"^-(\.?\d|inf|nan)", re.IGNORECASE)

    def error(self, message: str) -> NoReturn:  # one line, exit 2, as for every input error
        self.exit(EXIT_INPUT, f"{self.prog}: error: {_one_line(message)}\n")


# --------------------------------------------------------------------------------------------
# Argument types: each refuses a bad value with one line that names the range.


def _bounded_int(name: str, lo: int, hi: int) -> Callable[[str], int]:
    """An argparse type: an integer from ``lo`` to ``hi`` (Python's int() syntax)."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:  # also the refusal of int() to read more than 4300 digits
            value = None
        if value is None or not lo <= value <= hi:
            raise argparse.ArgumentTypeError(f"{name} must be an integer from {lo} to {hi}, got {_shorten(text)!r}")
        return value

    return parse


def _finite_float(name: str, lo: float, hi: float, *, exclusive: bool = False) -> Callable[[str], float]:
    """An argparse type: a finite number from ``lo`` to ``hi`` (above ``lo`` if ``exclusive``);
    nan and inf, which float() accepts, are refused."""
    wanted = _float_range(lo, hi, exclusive)

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            value = math.nan
        if not (math.isfinite(value) and (value > lo if exclusive else value >= lo) and value <= hi):
            raise argparse.ArgumentTypeError(f"{name} must be {wanted}, got {_shorten(text)!r}")
        return value + 0.0  # -0.0 becomes 0.0, so it is not recorded as "-0.0" in the plan

    return parse


def _float_range(lo: float, hi: float, exclusive: bool) -> str:
    if exclusive:
        return f"a positive number up to {_bound(hi)}" if lo == 0 else f"a number above {_bound(lo)} up to {_bound(hi)}"
    return f"a finite number from {_bound(lo)} to {_bound(hi)}"


def _bound(value: float) -> str:
    """A bound as the user would type it: 1 rather than 1.0."""
    return str(int(value)) if float(value).is_integer() else repr(float(value))


def _xy(text: str) -> tuple[int, int]:
    """An argparse type: a cell ``X,Y`` of two integers."""
    parts = text.replace(" ", "").split(",")
    try:
        x, y = (int(p) for p in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected X,Y with integer cells, got {_shorten(text)!r}") from None
    if max(abs(x), abs(y)) > MAX_COORDINATE:
        raise argparse.ArgumentTypeError(
            f"cell coordinates must be from {-MAX_COORDINATE} to {MAX_COORDINATE}, got {_shorten(text)!r}")
    return x, y


def _pose(text: str) -> tuple[float, float, float]:
    """An argparse type: ``X,Y,YAW``, three finite numbers (metres, metres, radians)."""
    try:
        x, y, yaw = (float(p) for p in text.replace(" ", "").split(","))
    except ValueError:
        x = y = yaw = math.nan
    if not all(math.isfinite(v) and abs(v) <= MAX_COORDINATE for v in (x, y, yaw)):
        raise argparse.ArgumentTypeError(f"expected X,Y,YAW: three finite numbers (metres, metres, radians) within "
                                         f"{MAX_COORDINATE:.0e}, got {_shorten(text)!r}")
    return x + 0.0, y + 0.0, yaw + 0.0


def _path_arg(text: str) -> str:
    """An argparse type: a non-empty path (an empty one would silently mean the current folder)."""
    if not text:
        raise argparse.ArgumentTypeError("expected a path, got an empty string")
    return text


def _shorten(text: str, limit: int = 60) -> str:
    """``text`` cut to ``limit`` characters, so that a pasted megabyte stays one readable line."""
    return text if len(text) <= limit else f"{text[:limit]}... ({len(text)} characters)"


# --------------------------------------------------------------------------------------------
# Output


def _fixed(value: float, digits: int) -> str:
    """``value`` with ``digits`` decimals; a value that rounds to zero prints as 0 without a
    sign (-0.0 from the core, or -1e-12 from rounding, is not "-0.000")."""
    text = f"{value:.{digits}f}"
    return text[1:] if text.startswith("-") and float(text) == 0.0 else text


def _clean(value: Any) -> Any:
    """JSON-ready copy of ``value``: -0.0 becomes 0.0 and non-finite numbers null (json.dumps
    would write NaN and Infinity, which are not JSON)."""
    if isinstance(value, float):
        return value + 0.0 if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    return value


def _print_json(doc: Any) -> None:
    print(json.dumps(_clean(doc), allow_nan=False))


def _one_line(text: str) -> str:
    """``text`` on one line: messages quoting a file (a schema error, an OS message) may hold
    line breaks, and every error is promised to be one line."""
    return re.sub(r"\s*[\r\n]+\s*", " ", str(text)).strip()


def _say(line: str) -> None:
    """Print one line to stderr; a closed stderr cannot be told anything, so that is ignored."""
    try:
        print(_one_line(line), file=sys.stderr)
        sys.stderr.flush()
    except OSError:
        pass


# --------------------------------------------------------------------------------------------
# Inputs


@contextmanager
def _reading(source: str) -> Iterator[None]:
    """Errors that only an absurd input provokes (too big for memory, nested too deeply, a
    number too large for any field) become one input error naming ``source``. The readers refuse
    such files themselves; this is the backstop for any they miss, never a traceback."""
    try:
        yield
    except MemoryError:
        raise _Failure(f"{source}: too large to read (out of memory)") from None
    except RecursionError:
        raise _Failure(f"{source}: nested too deeply to read") from None
    except OverflowError as exc:
        raise _Failure(f"{source}: a number in it is out of range ({exc})") from None


#: The command-line flag of each option by its API keyword (for messages about an option).
_FLAGS = {o.keyword: o.flag for o in OPTIONS if o.flag}


@contextmanager
def _planning(**sources: str | None) -> Iterator[None]:
    """Errors of the planner about one input, prefixed with how the user gave it: ``sources``
    maps ``goals`` (for goal errors, which only know the goal's index), ``starts`` (for start
    errors) and option names of :class:`InvalidParameterError` to a file or an option. Running
    out of memory is an input too large for this machine, not a bug."""
    try:
        yield
    except (InvalidGoalError, InvalidPointError, InvalidParameterError) as exc:
        if isinstance(exc, InvalidGoalError):
            source = sources.get("goals")
        elif isinstance(exc, InvalidPointError):
            source = sources.get("starts") if exc.role == "start" else None
        else:
            # an option the call names itself, else the option's flag from the core's table
            source = sources.get(exc.name) or _FLAGS.get(str(exc.name))
        if source is None:
            raise
        raise _Failure(f"{source}: {exc}") from exc
    except MemoryError:
        raise _Failure("out of memory while planning; try fewer goals or robots, or a smaller map") from None


def _map_options(args: argparse.Namespace) -> dict[str, Any]:
    opts: dict[str, Any] = {}
    if args.max_cells is not None:
        opts["max_cells"] = args.max_cells
    if args.threshold is not None:
        opts["threshold"] = args.threshold
    if args.unknown_free:
        opts["unknown_blocked"] = False
    return opts


def _load(args: argparse.Namespace) -> Any:
    """The map of ``args.map``, placed by ``--resolution`` and ``--origin``. A ``--robot-radius-m``
    becomes the command's clearance in cells here (``args.clearance``), once the resolution is
    known, so that every use of the clearance (random goals, info, planning) sees it."""
    from .grid import OccupancyGrid

    with _reading(args.map):
        grid = OccupancyGrid.load(args.map, **_map_options(args))
    if args.resolution is not None or args.origin is not None:
        if args.resolution is None and grid.resolution is None:
            raise _Failure(f"--origin needs a resolution: {args.map} has none; add --resolution R (metres per cell)")
        grid = grid.with_frame(args.resolution, args.origin)
    if getattr(args, "robot_radius_m", None) is not None:
        args.clearance = _radius_clearance(args.robot_radius_m, grid)
    if _in_metres(args):
        _need_frame(grid, "--goals-frame world")
    return grid


def _need_frame(grid: Any, flag: str) -> None:
    """Refuse ``flag`` (an option in metres) on a map without a frame, naming the flags that give one."""
    if grid.frame is None:
        raise _Failure(f"{flag} needs a map with a resolution (metres per cell): add --resolution R (and --origin "
                       f"X,Y,YAW), or use a ROS map (.yaml)")


def _radius_clearance(metres: float, grid: Any) -> float:
    """The clearance in cells of ``--robot-radius-m``."""
    from .world import clearance_of

    flag = f"--robot-radius-m {_bound(metres)}"
    _need_frame(grid, flag)
    try:
        return clearance_of(grid, metres)
    except InvalidParameterError as exc:
        raise _Failure(f"{flag}: {exc}") from exc


def _in_metres(args: argparse.Namespace) -> bool:
    """Whether the goal inputs are in world metres (``--goals-frame world``)."""
    return getattr(args, "goals_frame", "cells") == "world"


def _read_points(path: str, what: str, real: bool = False) -> Any:
    """The cells (world metres if ``real``) of a goal-format file; ``what`` names it in a "not
    found" message."""
    from .io.goals import as_goals

    with _reading(path):
        return as_goals(path, real=real, what=what)


def _first_starts(starts: Any, robots: int | None, source: str | None) -> Any:
    """The first ``--robots`` starts of a longer starts file (a MAPF scenario lists many more
    starts than a run uses), with a note on stderr; otherwise the starts as given (fewer
    starts than robots stay an error of the planner, naming both)."""
    if starts is None or robots is None or robots <= 1 or len(starts) <= robots:
        return starts
    print(f"note: --starts {source} lists {len(starts)} starts; using the first {robots} (--robots {robots})",
          file=sys.stderr)
    return starts[:robots]


def _read_tasks(args: argparse.Namespace) -> Any:
    """The robots of ``--tasks`` or ``--scen`` (the first ``--agents`` of a scenario)."""
    from .io.tasks import load_tasks

    if args.starts is not None:
        raise _Failure("--starts does not apply with --tasks or --scen (each robot's start is in the file)")
    if args.agents is not None and args.scen is None:
        raise _Failure("--agents applies to --scen only")
    path = args.tasks or args.scen
    if args.scen is not None and Path(path).suffix.lower() != ".scen":
        raise _Failure(f"--scen {path}: expected a MovingAI .scen file")
    with _reading(path):
        try:
            return load_tasks(path, agents=args.agents, real=_in_metres(args))
        except InvalidParameterError as exc:
            raise _Failure(f"--agents {args.agents}: {exc}") from exc


def _goals(args: argparse.Namespace, grid: Any) -> tuple[Any, str]:
    """The goals (from ``--goals``, or ``--random-goals`` drawn at the clearance with the seed)
    and how to name their source in a message; in metres with ``--goals-frame world``."""
    from .api import random_goals

    world = _in_metres(args)
    if args.goals is not None:
        return _read_points(args.goals, "goal file", world), args.goals
    source = f"--random-goals {args.random_goals}"
    with _planning(random_goals=source):
        goals = random_goals(grid, args.random_goals, clearance=args.clearance, seed=args.seed)
    # drawn as cells; in metres like the run's other goal inputs (the cells come back exactly)
    return (grid.frame.to_world(goals) if world else goals), source


@contextmanager
def _output_folder(text: str) -> Iterator[Path]:
    """``--out`` as a folder, checked before any work is done so that a long plan is not lost
    for want of a place to write it: created if missing, and refused unless a file can be made
    in it. If the command fails or is interrupted, the folders created here are removed again
    when nothing was written into them."""
    out = Path(text)
    existing = out
    while not existing.is_dir() and not existing.exists() and existing != existing.parent:
        existing = existing.parent
    if not existing.is_dir():
        what = "exists and is not a folder" if existing == out else f"{existing} is not a folder"
        raise _Failure(f"--out {text}: {what}")
    created = []  # the missing folders, deepest first
    folder = out
    while folder != existing:
        created.append(folder)
        folder = folder.parent
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise _Failure(f"--out {text}: cannot create the folder: {exc.strerror or exc}") from None
    try:
        _check_writable(out, text)
        yield out
    except BaseException:
        for folder in created:
            try:
                folder.rmdir()  # only if empty
            except OSError:
                break
        raise


def _check_writable(folder: Path, text: str) -> None:
    """Refuse ``--out`` unless a file can be created in it (permission bits do not tell: a
    read-only file system, or root, who ignores them)."""
    probe = folder / f".multigoal-write-test-{os.getpid()}"
    try:
        os.close(os.open(probe, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600))
        probe.unlink()
    except OSError as exc:
        raise _Failure(f"--out {text}: {folder} is not writable ({exc.strerror or exc})") from None


def _os_message(exc: OSError) -> str:
    """An OS error as "FILE: reason" (str() gives "[Errno 20] Not a directory: 'FILE'")."""
    if exc.filename is not None and exc.strerror:
        return f"{exc.filename}: {exc.strerror}"
    return str(exc)


# --------------------------------------------------------------------------------------------
# Commands


def _few(values: Sequence[int], shown: int = 12) -> str:
    """A list of indices for a summary line, cut after ``shown`` of them."""
    more = f", ... ({len(values)} in all)" if len(values) > shown else ""
    return "[" + ", ".join(str(v) for v in values[:shown]) + more + "]"


def _length(cells: float, frame: Any) -> str:
    """A length for a summary line: in cells, or in metres and cells on a map with a frame."""
    if frame is None:
        return f"{_fixed(cells, 3)} cells"
    return f"{_fixed(frame.metres(cells), 3)} m ({_fixed(cells, 3)} cells)"


def _summary(plan: Any) -> str:
    total_ms = _fixed(plan.timings_ms.get("total", 0.0), 2)
    if len(plan.robots) > 1 or plan.settings.get("starts") is not None:
        failed_robots = sorted({r.id for r in plan.robots for s in r.segments if s.status == "failed"})
        note = f", robots that could not be planned: {_few(failed_robots)}" if failed_robots else ""
        reversed_tours = [r.id for r in plan.robots if r.reordered]
        if reversed_tours:
            note += f", tours run the other way round: {_few(reversed_tours)}"
        if plan.handed_over:
            note += f", goals handed over from robots {_few(plan.handed_over)}"
        if plan.unvisited_goals:
            note += f", goals no robot visits: {_few(plan.unvisited_goals)}"
        return (f"{len(plan.robots)} robots, {len(plan.goals)} goals, mode {plan.settings['mode']}: status "
                f"{plan.status}, makespan {_fixed(plan.makespan, 3)}, sum of lengths "
                f"{_length(plan.length, plan.frame)}, {plan.count('failed')} failed segments{note}, {total_ms} ms")
    n_seg = len(plan.segments)
    failed, fallback = plan.count("failed"), plan.count("fallback")
    s = plan.settings
    return (f"{len(plan.goals)} goals, order {s['order']}, planner {s['planner']}, enhance {s['enhance']}: "
            f"status {plan.status}, length {_length(plan.length, plan.frame)}, {n_seg} segments "
            f"({failed} failed, {fallback} fallback), {total_ms} ms")


def cmd_plan(args: argparse.Namespace) -> int:
    from .api import plan as make_plan

    if args.plot:
        _need_pictures()
    with _output_folder(args.out) as out:
        grid = _load(args)
        options = _plan_options(args)
        if args.tasks is not None or args.scen is not None:
            goals, starts, source = None, None, args.tasks or args.scen
            options.update(mode="assigned", tasks=_read_tasks(args))
            if args.stay:
                options["open_tours"] = True
        else:
            if args.agents is not None or args.stay:
                raise _Failure(f"{'--agents' if args.agents is not None else '--stay'} applies to --tasks or --scen")
            goals, source = _goals(args, grid)
            starts = None if args.starts is None else _read_points(args.starts, "starts file", _in_metres(args))
            starts = _first_starts(starts, options.get("robots"), args.starts)
        radius = None if args.robot_radius_m is None else f"--robot-radius-m {_bound(args.robot_radius_m)}"
        with _planning(goals=source, random_goals=source, starts=args.starts or source,
                       robots=f"--robots {args.robots}", open_tours="--open", tasks=source, clearance=radius,
                       robot_radius_m=radius):
            result = make_plan(grid, goals, starts=starts, **options)
        _note_ga(options, result)
        if len(result.robots) > 1:  # a fleet plan file carries the order its robots pass shared places
            from .execution import store_dependencies

            store_dependencies(result)
        written = result.to_json(out / "plan.json")
        picture = _default_picture(grid, result, out) if args.plot else None
    print(f"{_summary(result)}\nwrote {written}" + (f"\nwrote {picture}" if picture else ""))
    return EXIT_OK if result.status == "ok" else EXIT_PARTIAL


def _note_ga(options: dict[str, Any], plan: Any) -> None:
    """The note of :data:`GA_NOTE_GOALS`, once the plan is made (so it never comes with an
    error): one line on stderr."""
    goals = len(plan.goals)
    # no order given: the GA for a tour and visit-all (split fleets allocate, assigned keep theirs)
    if options.get("order") in (None, "ga") and options.get("mode", "visit-all") == "visit-all" \
            and goals > GA_NOTE_GOALS:
        print(f"multigoal: note: the GA took {plan.timings_ms.get('order', 0.0) / 1e3:.1f} s to order {goals} goals "
              f"(more than {GA_NOTE_GOALS}); --order best is much faster and usually shorter", file=sys.stderr)


def _plan_options(args: argparse.Namespace) -> dict[str, Any]:
    """The API options of ``plan``: every option of the core's table that has a flag, by its API
    keyword, ``goals_frame``, and ``robot_radius_m`` in place of the clearance: the API sets the
    clearance from it (the one :func:`_load` computed) and records both."""
    options = _option_values(args, args.options)
    options["goals_frame"] = args.goals_frame
    if args.robot_radius_m is not None:
        if args.robot_radius is not None:
            raise _Failure("--robot-radius-m sets the robot radius too (in cells: metres / resolution); drop "
                           "--robot-radius")
        del options["clearance"]
        options["robot_radius_m"] = args.robot_radius_m
    return options


def cmd_path(args: argparse.Namespace) -> int:
    from .api import find_path

    result = find_path(_load(args), args.start, args.goal, **_option_values(args, args.options))
    found = result.status != "failed"
    if args.json:
        initial = None if result.initial_path is None else result.initial_path.tolist()
        _print_json({"status": result.status, "planner": result.planner, "message": result.message,
                     "length": result.length if found else None, "optimal_length": result.optimal_length,
                     "path": result.path.tolist(), "initial_path": initial})
    elif found:
        note = f" ({result.message})" if result.message else ""
        exact = "" if result.optimal_length is None else f", exact length {_fixed(result.optimal_length, 5)}"
        print(f"{result.planner}: length {_fixed(result.length, 5)} cells{exact}, {len(result.path)} points{note}")
    else:
        print(f"no path from {args.start} to {args.goal}: {result.message}")
    return EXIT_OK if found else EXIT_PARTIAL


def cmd_check(args: argparse.Namespace) -> int:
    from .check import check
    from .plan import Plan

    grid = _load(args)
    # Checking only reads the plan once the map is loaded, so what it trips on is the plan's.
    with _reading(args.plan):
        report = check(grid, Plan.from_json(args.plan), fleet=args.fleet)
    if args.json:
        _print_json(report.to_dict())
    elif report.valid:
        print(f"valid: {report.pieces_checked} straight pieces checked")
    else:
        print(f"invalid: {len(report.problems)} problem(s)")
        for p in report.problems:
            print(f"  {p}")
    return EXIT_OK if report.valid else EXIT_PARTIAL


def cmd_info(args: argparse.Namespace) -> int:
    grid = _load(args)
    with _reading(args.map):
        info = grid.info(args.clearance)
    if args.json:
        _print_json(info)
        return EXIT_OK
    res = "unknown" if info["resolution"] is None else f"{info['resolution']} m/cell"
    print(f"{info['source']}: {info['width']} x {info['height']} cells, {info['blocked']} blocked "
          f"({_fixed(100.0 * info['blocked'] / info['cells'], 1)}%), resolution {res}\n"
          f"at clearance {info['clearance']}: {info['free_at_clearance']} free cells in {info['components']} "
          f"connected component(s), largest {info['largest_component']}")
    if grid.frame is not None:
        print(_frame_line(grid))
    return EXIT_OK


def _frame_line(grid: Any) -> str:
    """Where the map lies in the world: its frame, its size in metres, and one cell's centre."""
    f = grid.frame
    x0, y0, yaw = f.origin
    centre = f.to_world((0, 0))
    return (f"frame: origin ({x0:g}, {y0:g}) m, yaw {yaw:g} rad (lower-left corner of cell (0, {grid.height - 1})); "
            f"{_fixed(f.metres(grid.width), 3)} x {_fixed(f.metres(grid.height), 3)} m; the centre of cell (0, 0) is "
            f"at ({_fixed(centre[0], 3)}, {_fixed(centre[1], 3)}) m")


def cmd_tsp(args: argparse.Namespace) -> int:
    import time

    import numpy as np

    from .api import order_goals, solve_tsp
    from .io.tsplib import euclidean_length, load_tsp, tsplib_length

    with _reading(args.file):
        inst = load_tsp(args.file)
    options = _option_values(args, args.options)
    t = time.perf_counter()
    # The tour depends on nothing but the file and the options, so an absurd number met while
    # solving (coordinates near the float range) is the file's.
    with _reading(args.file):
        if args.tsplib_rounding:
            diff = inst.coords[:, None, :] - inst.coords[None, :, :]
            tour = solve_tsp(np.floor(np.hypot(diff[..., 0], diff[..., 1]) + 0.5), **options)
        else:
            tour = order_goals(inst.coords, **options)
        length = tsplib_length(inst.coords, tour) if args.tsplib_rounding else euclidean_length(inst.coords, tour)
    elapsed = (time.perf_counter() - t) * 1e3
    doc = {"name": inst.name, "n": inst.dimension, "order": args.order, "seed": args.seed,
           "rounding": "tsplib" if args.tsplib_rounding else "none", "length": length, "time_ms": elapsed,
           "tour": [i + 1 for i in tour]}
    if not args.json:
        print(f"{inst.name}: {inst.dimension} nodes, order {args.order}, length {length + 0}"
              f"{' (TSPLIB EUC_2D rounding)' if args.tsplib_rounding else ''}, {_fixed(elapsed, 1)} ms")
    _print_json(doc)
    return EXIT_OK


def cmd_compare(args: argparse.Namespace) -> int:
    from .compare import DEFAULT_COMBINATIONS, compare, write_compare

    with _output_folder(args.out) if args.out is not None else nullcontext(None) as out:
        grid = _load(args)
        goals, source = _goals(args, grid)
        with _planning(goals=source, random_goals=source):
            rows = compare(grid, goals, combinations=args.combination or DEFAULT_COMBINATIONS,
                           goals_frame=args.goals_frame, **_option_values(args, args.options))
        written = [] if out is None else write_compare(rows, out)
    if args.json:
        _print_json([r.to_dict() for r in rows])
    else:
        print(f"{'combination':<24} {'order+distance+planner+enhance':<34} {'length':>10} {'gap':>8} "
              f"{'time ms':>9}  status")
        for r in rows:
            combo = f"{r.order}+{r.distance}+{r.planner}+{r.enhance}"
            gap = f"{_fixed(100 * r.gap, 2)}%"
            print(f"{r.name:<24} {combo:<34} {_fixed(r.length, 3):>10} {gap:>8} {_fixed(r.time_ms, 2):>9}  "
                  f"{r.status}{'' if r.valid else ' INVALID'}")
        if written:
            print(f"wrote {len(written) - 1} plans and {written[-1]}")
    return EXIT_OK if all(r.valid and r.status == "ok" for r in rows) else EXIT_PARTIAL


def cmd_demo(args: argparse.Namespace) -> int:
    from .demo import format_table, run_demo

    with _output_folder(args.out) as out:
        rows = run_demo(out, seed=args.seed, pictures=not args.no_pictures, animate=args.animate)
    print("\n".join(format_table(rows)))
    print(f"wrote {len(rows)} plans{'' if args.no_pictures else ' and pictures'} under {out}/")
    return EXIT_OK if all(r.valid for r in rows) else EXIT_PARTIAL


def cmd_export(args: argparse.Namespace) -> int:
    from .export import export, unknown_cells
    from .plan import Plan

    grid = _load(args)
    with _reading(args.map):
        unknown = unknown_cells(args.map)
    with _reading(args.plan):
        plan = Plan.from_json(args.plan)
    # _load placed the map by --resolution and --origin: the export takes the grid's frame
    written = export(plan, grid, args.format, args.out, waypoints=args.waypoints, rate=args.rate,
                     start_time=args.start_time, unknown=unknown)
    files = f" ({len(written)} files)" if Path(args.out).is_dir() else ""
    print(f"exported {len(plan.robots)} robot(s) and {len(plan.goals)} goals as {args.format}\nwrote {args.out}{files}")
    return EXIT_OK


def cmd_execute(args: argparse.Namespace) -> int:
    from .exceptions import ExecutionError
    from .execution import Delays, RobotModel, execute, format_report, write_legs_csv
    from .plan import Plan

    quantities = {k: getattr(args, k) for k in ("wheel_radius", "axle_length", "max_wheel_speed", "robot_radius")}
    flags = {k: "--" + k.replace("_", "-") for k in quantities}
    if args.robot == "custom":
        missing = [flags[k] for k, v in quantities.items() if v is None]
        if missing:
            raise _Failure(f"--robot custom needs {', '.join(missing)}")
        robot = RobotModel("custom", *(float(v) for v in quantities.values()))
    else:
        given = [flags[k] for k, v in quantities.items() if v is not None]
        if given:
            raise _Failure(f"{given[0]} applies to --robot custom")
        robot = RobotModel.epuck()
    try:
        delays = None if args.delays is None else Delays.parse(args.delays)
    except InvalidParameterError as exc:
        raise _Failure(f"--delays: {exc}") from exc
    with _output_folder(args.out) as out:
        grid = _load(args)
        with _reading(args.plan):
            plan = Plan.from_json(args.plan)
        try:
            run = execute(grid, plan, robot=robot, controller=args.controller, delays=delays,
                          resolution=getattr(args, "resolution", None), lookahead=args.lookahead,
                          time_step=args.time_step, tolerance=args.tolerance)
        except ExecutionError as exc:
            raise _Failure(f"{args.plan}: {exc}") from exc
        written = run.plan.to_json(out / "executed.json")
        legs = write_legs_csv(run.legs, out / "legs.csv")
    print("\n".join(format_report(run)))
    ex = run.plan.execution or {}
    delay = "none" if delays is None else f"up to {_bound(delays.max_s)} s per waypoint (seed {delays.seed})"
    print(f"{len(run.plan.robots)} robot(s), {robot.name} ({_fixed(100 * robot.radius, 2)} cm radius = "
          f"{_fixed(run.radius_cells, 3)} cells, top speed {_fixed(100 * robot.max_linear_speed, 2)} cm/s), "
          f"{args.controller}, resolution {_bound(ex['resolution'])} m/cell ({run.resolution_source}), delays {delay}"
          + (f"; dependencies {run.dependencies_source} ({run.halvings} segments halved)" if len(run.plan.robots) > 1
             else "") + (f"; strays up to {_fixed(100 * run.stray_m, 2)} cm from its path" if run.stray_m > 0 else "")
          + f"; makespan {_fixed(run.makespan, 2)} s")
    if run.valid:
        print("executed plan: footprint clear of obstacles, robots apart, speeds and goals ok")
    else:
        print(f"executed plan: {len(run.check.problems)} problem(s)"
              + (" (the first 10; multigoal check lists them all)" if len(run.check.problems) > 10 else ""))
        for problem in run.check.problems[:10]:
            print(f"  {problem}")
    print(f"wrote {written} and {legs}")
    return EXIT_OK if run.valid else EXIT_PARTIAL


def cmd_view(args: argparse.Namespace) -> int:
    from .plan import Plan
    from .view import check_plan_map, write_view

    if Path(args.out).is_dir():
        raise _Failure(f"--out {args.out}: is a folder; give the HTML file to write (such as "
                       f"{Path(args.out) / 'view.html'})")
    grid = _load(args)
    plans = []
    for source in args.plans:
        with _reading(source):
            plan = Plan.from_json(source)
        try:
            check_plan_map(grid, plan)
        except InvalidParameterError as exc:
            raise _Failure(f"{source}: {exc}") from exc
        plans.append(plan)
    try:
        written = write_view(grid, plans, args.out, names=args.plans, title=args.title)
    except OSError as exc:
        raise _Failure(f"--out {args.out}: cannot be written ({exc.strerror or exc})") from None
    count = f"{len(plans)} plan{'' if len(plans) == 1 else 's'}"
    print(f"viewer of {count} on {args.map}: {written.stat().st_size} bytes\nwrote {written}")
    return EXIT_OK


# --------------------------------------------------------------------------------------------
# Pictures: render, animate, plan --plot


def _need_pictures() -> None:
    """Refuse at once, before any planning, a picture that cannot be drawn (no matplotlib)."""
    from .render.style import mpl

    mpl()


def _default_picture(grid: Any, plan: Any, folder: Path) -> Path:
    """``plan.png`` beside a plan: the picture that fits it (``paper`` or ``fleet``)."""
    from .render import default_kind, render, save_figure

    return save_figure(render(default_kind(plan), grid, [plan]), folder / "plan.png", dpi=150)


def _read_plan(path: str) -> Any:
    from .plan import Plan

    with _reading(path):
        return Plan.from_json(path)


def _picture_inputs(args: argparse.Namespace) -> tuple[Any, list[Any], list[str] | None]:
    """The map and the plans of ``render`` (a folder written by ``compare --out`` gives its plans
    and their names)."""
    from .compare import read_compare

    if len(args.inputs) < 2:
        raise _Failure(f"--what {args.what} needs a map and a plan file: multigoal render MAP PLAN.json --what "
                       f"{args.what} --out FILE")
    args.map = args.inputs[0]
    grid = _load(args)
    plans, names = [], []
    for source in args.inputs[1:]:
        if Path(source).is_dir():
            with _reading(source):
                found, loaded = read_compare(source)
            names += found
            plans += loaded
        else:
            plans.append(_read_plan(source))
            names.append(Path(source).parent.name or Path(source).stem)
    folders = any(Path(s).is_dir() for s in args.inputs[1:])
    return grid, plans, names if folders or len(plans) > 1 else None


def cmd_render(args: argparse.Namespace) -> int:
    from .render import check_kind, picture_format, read_results, render, save_figure, sweep_plans

    with _planning(what=f"--what {args.what}", out=f"--out {args.out}"):
        check_kind(args.what)
        picture_format(args.out)
    _need_pictures()
    if args.what == "figures":
        if args.inputs:
            raise _Failure("--what figures draws --results alone: it takes no map or plan files")
        if args.results is None:
            raise _Failure("--what figures draws a results CSV: add --results FILE.csv (columns in docs/pictures.md)")
        with _reading(args.results):
            rows = read_results(args.results)
        figure = render("figures", None, [], results=rows)
    else:
        grid, plans, names = _picture_inputs(args)
        if args.what == "robots-sweep" and len(plans) == 1:
            with _planning(robots=f"--robots {args.robots}"):
                plans = sweep_plans(grid, plans[0], args.robots)
        with _planning(grid=args.map, times=f"--times {args.times}", segment=f"--segment {args.segment}",
                       plans=" ".join(args.inputs[1:])):
            figure = render(args.what, grid, plans, names=names, segment=args.segment, times=args.times)
    print(f"wrote {save_figure(figure, args.out, dpi=args.dpi)}")
    return EXIT_OK


def _progress_bar(what: str) -> Callable[[int, int], None] | None:
    """A progress bar on stderr for a terminal (nothing for a pipe or a file)."""
    if not sys.stderr.isatty():
        return None

    def show(done: int, total: int) -> None:
        filled = int(30 * done / max(total, 1))
        end = "\n" if done >= total else ""
        print(f"\r{what} [{'#' * filled}{'.' * (30 - filled)}] {done}/{total} frames", end=end, file=sys.stderr,
              flush=True)

    return show


def cmd_animate(args: argparse.Namespace) -> int:
    from .render import animate

    _need_pictures()
    grid = _load(args)
    plan = _read_plan(args.plan)
    with _planning(out=f"--out {args.out}", grid=args.map, fps=f"--fps {_bound(args.fps)}",
                   duration=f"--duration {_bound(args.duration)}"):
        written = animate(grid, plan, args.out, fps=args.fps, duration=args.duration, dpi=args.dpi,
                          progress=_progress_bar(f"animating {Path(args.out).name}"))
    print(f"wrote {written}")
    return EXIT_OK


def _sweep_progress() -> Callable[[int, int], None] | None:
    """The sweep's progress line on stderr for a terminal: runs done, rate, time left."""
    if not sys.stderr.isatty():
        return None
    import time

    start = time.monotonic()

    def show(done: int, total: int) -> None:
        elapsed = time.monotonic() - start
        rate = done / elapsed if elapsed > 0 else 0.0
        left = f"{(total - done) / rate:.0f} s left" if rate > 0 else "time left unknown"
        end = "\n" if done >= total else ""
        print(f"\rsweep: {done}/{total} runs, {rate:.2f} runs/s, {left}   ", end=end, file=sys.stderr, flush=True)

    return show


def cmd_sweep(args: argparse.Namespace) -> int:
    from .runner import check_scheduler
    from .sweep import load_sweep, run_sweep

    with _planning(scheduler=f"--scheduler {args.scheduler}"):
        check_scheduler(args.scheduler)
    sweep = load_sweep(args.sweep)
    with _output_folder(args.out) as out:
        report = run_sweep(sweep, out, scheduler=args.scheduler, progress=_sweep_progress(), retries=args.retries,
                           workers=args.workers)
    print(f"{'pipeline':<32} {'runs':>5} {'solved':>6} {'checked':>7} {'mean gap':>9} {'mean time':>10} "
          f"{'limits':>6} {'errors':>6}")
    for r in report.summary:
        gap = "-" if r["mean_gap"] is None else f"{100 * r['mean_gap']:.2f}%"
        seconds = "-" if r["mean_time"] is None else f"{r['mean_time']:.3f} s"
        print(f"{r['pipeline'][:32]:<32} {r['runs']:>5} {r['solved']:>6} {r['checked']:>7} {gap:>9} "
              f"{seconds:>10} {r['time_limit'] + r['memory_limit']:>6} {r['errors']:>6}")
    print(f"{report.ran} runs done, {report.skipped} already in {report.database}; wrote {report.csv}")
    return EXIT_OK


# --------------------------------------------------------------------------------------------
# The parser


def _add_map(p: argparse.ArgumentParser) -> None:
    p.add_argument("map", type=_path_arg,
                   help="map file: MovingAI .map, ROS map_server .yaml, .png/.pgm image or .npy array")
    p.add_argument("--max-cells", type=_bounded_int("max_cells", 1, MAX_MAP_CELLS),
                   help=f"refuse maps with more cells (default 67108864, at most {MAX_MAP_CELLS})")
    p.add_argument("--threshold", type=_finite_float("threshold", 0.0, 1.0),
                   help="plain images: grey level below which a pixel is blocked (0 to 1)")
    p.add_argument("--unknown-free", action="store_true", help="ROS maps: treat unknown cells as free")
    _add_frame_flags(p)


def _add_frame_flags(p: argparse.ArgumentParser) -> None:
    """``--resolution`` and ``--origin``, which place any map in the world (read by :func:`_load`)."""
    p.add_argument("--resolution", type=_finite_float("resolution", 0.0, MAX_RESOLUTION, exclusive=True), metavar="R",
                   help="metres per cell, for any map format (overrides a ROS map's own); places the map in the world "
                        "(docs/frames.md)")
    p.add_argument("--origin", type=_pose, metavar="X,Y,YAW",
                   help="pose of the map's lower-left corner in metres and radians, as in a ROS map (overrides its "
                        "own; needs a resolution; default 0,0,0)")


def _radius_group(p: argparse.ArgumentParser) -> dict[str, Any]:
    """``--robot-radius-m``, exclusive with ``--clearance``, which it sets: the group for
    :func:`_add_options` to put ``--clearance`` in."""
    group = p.add_mutually_exclusive_group()
    group.add_argument("--robot-radius-m", type=_finite_float("robot_radius_m", 0.0, MAX_RESOLUTION, exclusive=True),
                       metavar="M", help="robot radius in metres, on a map with a resolution: sets the clearance to "
                                         "M / resolution cells (as Nav2's inflation radius), and a fleet's robot "
                                         "radius with it")
    return {"clearance": group}


def _add_goal_source(p: argparse.ArgumentParser, tasks: bool = False) -> None:
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--goals", type=_path_arg, help="goal file: CSV (x,y per line), JSON, or MovingAI .scen")
    src.add_argument("--random-goals", type=_bounded_int("random_goals", 0, MAX_COUNT), metavar="N",
                     help=f"N random free, mutually reachable goals (at least 2, at most {MAX_COUNT}), drawn "
                          "with --seed at --clearance")
    p.add_argument("--goals-frame", choices=GOALS_FRAMES, default="cells",
                   help="cells (default), or world: goal, starts and tasks files hold X,Y in metres in the map's "
                        "frame, each mapped to the cell that contains it (needs a resolution)")
    if tasks:
        src.add_argument("--tasks", type=_path_arg, metavar="FILE",
                         help="assigned fleet: each robot's start and goals (JSON {\"robots\": [{\"start\": [x, y], "
                              "\"goals\": [[x, y], ...]}]} or CSV robot,x,y with each robot's start first)")
        src.add_argument("--scen", type=_path_arg, metavar="FILE",
                         help="assigned fleet from a MovingAI MAPF scenario: one robot per agent, start to goal "
                              "(with --agents N the first N)")


def _option_type(o: Option) -> Callable[[str], Any]:
    """The argparse type of a numeric option of the core's table, with the table's bounds. An
    integer option starts at 0 whatever its minimum, so that a count below it (0 robots) gets the
    planner's message, which says why."""
    lo = 0.0 if o.minimum is None else o.minimum
    hi = math.inf if o.maximum is None else o.maximum
    if o.kind == "int":
        return _bounded_int(o.name, min(int(lo), 0), int(hi))
    return _finite_float(o.name, lo, hi, exclusive=o.min_exclusive)


def _option_help(o: Option, default: Any) -> str:
    """The help of an option: the table's doc line, the bounds of a number, the default."""
    notes = []
    if o.kind == "int" and o.maximum is not None:
        notes.append(f"from {int(o.minimum or 0)} to {int(o.maximum)}")
    elif o.kind == "float" and o.maximum is not None:
        notes.append(_float_range(o.minimum or 0.0, o.maximum, o.min_exclusive))
    if default is not None and o.kind != "bool":
        notes.append(f"default {_bound(default) if o.kind == 'float' else default}")
    text = o.doc + (f" ({'; '.join(notes)})" if notes else "")
    return text.replace("%", "%%")  # argparse formats help with %


def _add_options(p: argparse.ArgumentParser, names: Sequence[str] | None = None, *, into: dict[str, Any] | None = None,
                 **defaults: Any) -> list[Option]:
    """Add the options of the core's table called ``names`` (None: every option that has a flag,
    in the table's order) with their choices, bounds, defaults and help; ``defaults`` overrides
    the table's default of a command (``path`` plans with A* by default), ``into`` puts an
    option into an argument group instead (:func:`_radius_group`). The value of an option lands
    in ``args.<name>``. Returns the options added."""
    chosen = [o for o in OPTIONS if o.flag] if names is None else [option(n) for n in names]
    for o in chosen:
        default = defaults.get(o.name, o.default)
        helptext = _option_help(o, default)
        target = (into or {}).get(o.name, p)
        if o.kind == "bool":
            target.add_argument(o.flag, dest=o.name, action="store_true", help=helptext)
        elif o.kind == "choice":
            target.add_argument(o.flag, dest=o.name, choices=o.names, default=default, help=helptext)
        else:
            target.add_argument(o.flag, dest=o.name, type=_option_type(o), default=default,
                                metavar=_METAVARS.get(o.name, o.flag.lstrip("-").upper().replace("-", "_")),
                                help=helptext)
    return chosen


def _option_values(args: argparse.Namespace, chosen: Sequence[Option]) -> dict[str, Any]:
    """``{API keyword: value}`` of the options added by :func:`_add_options`; an unset option
    (None) is left out, so the API's default applies."""
    return {o.keyword: getattr(args, o.name) for o in chosen if getattr(args, o.name) is not None}


#: Metavariables that say more than the flag in capitals.
_METAVARS = {"time_limit": "SECONDS"}
#: The options of ``path``: the segment options of the table, which is what find_path takes.
_PATH_OPTIONS = ("planner", "enhance", "potential", "potential_weight", "fallback", "exact_time_limit_ms",
                 "clearance")
#: The options of ``tsp``.
_TSP_OPTIONS = ("seed", "time_limit", "order", "exact_limit", "best_time_limit_ms", "best_runs")
#: The options of ``compare`` (each combination sets the others).
_COMPARE_OPTIONS = ("seed", "clearance", "time_limit")


def _add_out(p: argparse.ArgumentParser, default: str) -> None:
    p.add_argument("--out", type=_path_arg, default=default,
                   help=f"output folder, created if missing (default {'current' if default == '.' else default})")


def _add_plan(sub: Any) -> None:
    p = sub.add_parser("plan", help="plan a closed tour through goals; writes DIR/plan.json",
                       epilog=f"with the GA ordering (the default) and more than {GA_NOTE_GOALS} goals, a note on "
                              f"stderr after the plan suggests --order best, which orders thousands of goals in "
                              f"about a second")
    _add_map(p)
    _add_goal_source(p, tasks=True)
    p.add_argument("--starts", type=_path_arg, help="fleets: file of start cells (same formats as --goals)")
    p.add_argument("--agents", type=_bounded_int("agents", 1, MAX_COUNT), metavar="N",
                   help="with --scen: plan the first N agents (default: all)")
    p.add_argument("--stay", action="store_true",
                   help="with --tasks or --scen: each robot stays parked at its last goal (the MAPF convention; "
                        "the same as --open)")
    p.add_argument("--plot", action="store_true",
                   help="also write DIR/plan.png: the paper's three panels for one robot, the fleet picture for a "
                        "fleet (needs matplotlib)")
    p.set_defaults(func=cmd_plan, options=_add_options(p, into=_radius_group(p)))
    _add_out(p, ".")


def _add_path(sub: Any) -> None:
    p = sub.add_parser("path", help="one point-to-point path (exit 1 if there is none)")
    _add_map(p)
    p.add_argument("--from", dest="start", type=_xy, required=True, metavar="X,Y")
    p.add_argument("--to", dest="goal", type=_xy, required=True, metavar="X,Y")
    options = _add_options(p, _PATH_OPTIONS, into=_radius_group(p), planner="astar", enhance="none", fallback="none")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_path, options=options)


def _add_check(sub: Any) -> None:
    p = sub.add_parser("check", help="validate a plan file against a map (exit 0 valid, 1 not)")
    _add_map(p)
    p.add_argument("plan", type=_path_arg, help="plan.json")
    p.add_argument("--fleet", action="store_true",
                   help="also check the trajectories in continuous time (automatic when the plan has them)")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_check)


def _add_info(sub: Any) -> None:
    p = sub.add_parser("info", help="size, blocked cells, connected components, resolution")
    _add_map(p)
    _add_options(p, ("clearance",), into=_radius_group(p))
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_info)


def _add_data(sub: Any) -> None:
    p = sub.add_parser("data", help="list the bundled maps and goal files, or copy some into a folder")
    p.add_argument("names", nargs="*", metavar="NAME", help="bundled files to copy (a ROS map's image comes along)")
    p.add_argument("--out", type=Path, default=Path("."), help="folder to copy into (default: the current one)")
    p.set_defaults(func=cmd_data)


def cmd_data(args: argparse.Namespace) -> int:
    """``multigoal data``: the bundled files, or copies of the named ones."""
    from . import data

    if not args.names:
        for name in data.files():
            print(name)
        return 0
    for written in data.copy(args.names, args.out):
        print(f"wrote {written}")
    return 0


def _add_tsp(sub: Any) -> None:
    p = sub.add_parser("tsp", help="solve a TSPLIB EUC_2D instance; prints length, time and the tour as JSON")
    p.add_argument("file", type=_path_arg, help="TSPLIB .tsp file (EUC_2D)")
    p.add_argument("--tsplib-rounding", action="store_true",
                   help="optimise and report the TSPLIB length (each edge rounded to the nearest integer)")
    options = _add_options(p, _TSP_OPTIONS, order="best")
    p.add_argument("--json", action="store_true", help="print only the JSON document")
    p.set_defaults(func=cmd_tsp, options=options)


def _add_compare(sub: Any) -> None:
    p = sub.add_parser("compare", help="one problem, several pipelines: tour length, gap to the best, time")
    _add_map(p)
    _add_goal_source(p)
    options = _add_options(p, _COMPARE_OPTIONS, into=_radius_group(p))
    p.add_argument("--combination", action="append", metavar="NAME|ORDER+DISTANCE+PLANNER+ENHANCE",
                   help="repeatable; presets: paper, astar, theta, taut, exact (default: all five)")
    p.add_argument("--json", action="store_true")
    p.add_argument("--out", type=_path_arg, metavar="DIR",
                   help="also write each combination's plan to DIR/NAME/plan.json and the table to DIR/compare.json "
                        "(multigoal render --what compare MAP DIR draws them)")
    p.set_defaults(func=cmd_compare, options=options)


def _add_demo(sub: Any) -> None:
    p = sub.add_parser("demo", help="the paper's scenarios on the bundled workspaces: plans, pictures, a table")
    _add_out(p, "out/demo")
    _add_options(p, ("seed",))
    p.add_argument("--no-pictures", action="store_true", help="skip the pictures (no matplotlib needed)")
    p.add_argument("--animate", action="store_true", help="also write fleet.gif animations of the fleet scenarios")
    p.set_defaults(func=cmd_demo)


def _add_export(sub: Any) -> None:
    from .export import DEFAULT_RATE, FORMATS, WAYPOINTS

    p = sub.add_parser("export", help="a plan in metres for ROS 2 (Nav2, rosbag2), Foxglove (MCAP), CSV or JSON")
    p.add_argument("plan", type=_path_arg, help="plan.json")
    p.add_argument("--map", required=True, type=_path_arg,
                   help="the plan's map; a ROS map_server .yaml gives the metres (else pass --resolution)")
    p.add_argument("--format", required=True, choices=FORMATS,
                   help="nav2 (folder: map, waypoints, action goals), rosbag2 (bag folder), mcap (Foxglove), csv, json")
    p.add_argument("--out", required=True, type=_path_arg,
                   help="a new (or empty) folder for nav2 and rosbag2, a file for the others")
    _add_frame_flags(p)
    p.add_argument("--waypoints", choices=WAYPOINTS, default="path",
                   help="nav2: every vertex of each path, or only the goals (default path)")
    p.add_argument("--rate", type=_finite_float("rate", 0.0, 1e6, exclusive=True), default=DEFAULT_RATE,
                   metavar="HZ", help=f"rosbag2, mcap: poses per second between trajectory points (default "
                                      f"{_bound(DEFAULT_RATE)})")
    p.add_argument("--start-time", type=_finite_float("start_time", 0.0, 2**31 - 1), default=0.0, metavar="SECONDS",
                   help="rosbag2, mcap: the stamp of plan time 0 (plan time units are seconds; default 0)")
    # the map options of _add_map that _load reads, at their defaults
    p.set_defaults(func=cmd_export, max_cells=None, threshold=None, unknown_free=False)


def _add_execute(sub: Any) -> None:
    from .execution import (CONTROLLERS, DEFAULT_LOOKAHEAD, DEFAULT_TIME_STEP, DEFAULT_TOLERANCE,
                            ROBOTS)

    p = sub.add_parser("execute", help="run a plan on differential-drive robots (the e-puck by default): a Table 4 "
                                       "style report, DIR/legs.csv and DIR/executed.json (exit 1 if the executed "
                                       "plan fails the check)")
    _add_map(p)
    p.add_argument("plan", type=_path_arg, help="plan.json (of multigoal plan)")
    p.add_argument("--robot", choices=ROBOTS, default="epuck",
                   help="epuck (75 mm across, 41 mm wheels 53 mm apart, 1000 steps/s) or custom (default epuck)")
    for flag, what in (("--wheel-radius", "wheel radius, m"), ("--axle-length", "distance between the wheels, m"),
                       ("--max-wheel-speed", "top wheel speed, rad/s"), ("--robot-radius", "footprint radius, m")):
        p.add_argument(flag, type=_finite_float(flag[2:].replace("-", "_"), 0.0, 1e6, exclusive=True),
                       metavar="RAD_S" if "speed" in flag else "M", help=f"with --robot custom: {what}")
    p.add_argument("--controller", choices=CONTROLLERS, default="turn-then-drive",
                   help="turn-then-drive (the paper's: turn in place, drive straight) or pure-pursuit (default "
                        "turn-then-drive)")
    p.add_argument("--lookahead", type=_finite_float("lookahead", 0.0, 1e6, exclusive=True), metavar="M",
                   default=DEFAULT_LOOKAHEAD, help=f"pure pursuit: carrot distance, m (default {DEFAULT_LOOKAHEAD})")
    p.add_argument("--time-step", type=_finite_float("time_step", 0.0, 1e3, exclusive=True), metavar="SECONDS",
                   default=DEFAULT_TIME_STEP, help=f"pure pursuit: simulation step (default {DEFAULT_TIME_STEP})")
    p.add_argument("--tolerance", type=_finite_float("tolerance", 0.0, 1e6, exclusive=True), metavar="M",
                   default=DEFAULT_TOLERANCE,
                   help=f"pure pursuit: distance to a goal at which the robot docks (default {DEFAULT_TOLERANCE})")
    p.add_argument("--delays", metavar="SEED,MAX_S",
                   help="each robot waits an extra random 0 to MAX_S seconds at each waypoint (seeded)")
    _add_out(p, ".")
    p.set_defaults(func=cmd_execute)


def _add_view(sub: Any) -> None:
    p = sub.add_parser("view", help="plans on their map as one self-contained HTML page (pan, zoom, layers, "
                                    "timeline); docs/viewer.md")
    _add_map(p)
    p.add_argument("plans", nargs="+", type=_path_arg, metavar="PLAN", help="plan.json; several to compare them")
    p.add_argument("--out", type=_path_arg, default="view.html", help="the HTML file to write (default view.html)")
    p.add_argument("--title", help="the page's title (default: the plans and the map)")
    p.set_defaults(func=cmd_view)


def _add_render(sub: Any) -> None:
    from .render import KINDS

    p = sub.add_parser("render", help="a picture of a plan: the paper's figures and more, as PNG, SVG or PDF")
    p.add_argument("inputs", nargs="*", type=_path_arg, metavar="MAP PLAN.json",
                   help="the map, then the plan file (compare: several, or a folder of compare --out; robots-sweep: "
                        "one to plan with 1 to 6 robots, or one per panel); figures: none")
    p.add_argument("--what", default="paper", metavar="KIND",
                   help=f"the picture: {', '.join(KINDS)} (default paper; docs/pictures.md shows each)")
    p.add_argument("--out", required=True, type=_path_arg, metavar="FILE", help="the picture: .png, .svg or .pdf")
    p.add_argument("--segment", type=_bounded_int("segment", 0, MAX_COUNT), default=0, metavar="K",
                   help="potential: the segment (0-based, over every robot's segments in order; default 0)")
    p.add_argument("--times", metavar="T1,T2,...",
                   help="snapshots: the times of the panels (default five from the start to the end)")
    p.add_argument("--robots", type=_bounded_int("robots", 1, 12), default=6, metavar="N",
                   help="robots-sweep: plan with 1 to N robots (default 6)")
    p.add_argument("--results", type=_path_arg, metavar="FILE.csv",
                   help="figures: the results CSV (columns suite,goals,robots,seconds[,std,instances])")
    p.add_argument("--dpi", type=_bounded_int("dpi", 20, 1200), default=150, help="pixels per inch (default 150)")
    _add_frame_flags(p)
    p.set_defaults(func=cmd_render, max_cells=None, threshold=None, unknown_free=False, map=None)


def _add_animate(sub: Any) -> None:
    from .render.animate import DEFAULT_DURATION, DEFAULT_FPS

    p = sub.add_parser("animate", help="an animation of a plan: the robots driving their routes (GIF, or MP4)")
    _add_map(p)
    p.add_argument("plan", type=_path_arg, help="plan.json")
    p.add_argument("--out", required=True, type=_path_arg, metavar="FILE",
                   help="the animation: .gif, or .mp4 with the video extra (pip install 'multigoal[video]')")
    p.add_argument("--fps", type=_finite_float("fps", 0.0, 60.0, exclusive=True), default=DEFAULT_FPS,
                   help=f"frames per second (default {DEFAULT_FPS})")
    p.add_argument("--duration", type=_finite_float("duration", 0.0, 600.0, exclusive=True),
                   default=DEFAULT_DURATION, metavar="SECONDS",
                   help=f"length of the animation (default {_bound(DEFAULT_DURATION)}); it runs from t = 0 to the "
                        "last arrival")
    p.add_argument("--dpi", type=_bounded_int("dpi", 20, 600), default=100, help="pixels per inch (default 100)")
    p.set_defaults(func=cmd_animate)


def _add_sweep(sub: Any) -> None:
    from .runner import DEFAULT_RETRIES, SCHEDULERS

    p = sub.add_parser("sweep", help="a grid of maps, goal counts, robot counts, pipelines and seeds: DIR/results.db "
                                     "(OMPL benchmark database, for Planner Arena) and DIR/results.csv; docs/sweep.md")
    p.add_argument("sweep", type=_path_arg, metavar="SWEEP.yaml", help="the sweep file")
    p.add_argument("--scheduler", default="local", metavar="|".join(SCHEDULERS) + "|tcp://HOST:PORT",
                   help="none (in this process), local (a process per core, the default), dask-local (a Dask local "
                        "cluster) or the address of a running Dask scheduler (pip install 'multigoal[cluster]')")
    p.add_argument("--workers", type=_bounded_int("workers", 1, 4096), metavar="N",
                   help="processes of local and dask-local (default: one per core)")
    p.add_argument("--retries", type=_bounded_int("retries", 0, 100), default=DEFAULT_RETRIES, metavar="N",
                   help=f"how often a run whose worker died is run again elsewhere (default {DEFAULT_RETRIES})")
    _add_out(p, "out/sweep")
    p.set_defaults(func=cmd_sweep)


def _bench_progress(name: str) -> Callable[[int, int], None] | None:
    """A progress line on stderr (instances done, rate, time left) when it is a terminal."""
    if not sys.stderr.isatty():
        return None
    import time

    started = time.monotonic()

    def show(done: int, total: int) -> None:
        rate = done / max(time.monotonic() - started, 1e-9)
        left = (total - done) / rate if rate > 0 else 0.0
        bar = "#" * (20 * done // max(total, 1))
        sys.stderr.write(f"\r{name} [{bar:<20}] {done}/{total} {rate:.1f}/s {left:.0f} s left ")
        if done == total:
            sys.stderr.write("\n")
        sys.stderr.flush()

    return show


def cmd_bench(args: argparse.Namespace) -> int:
    """Run a benchmark suite: write SUITE.csv, SUITE.md, SUITE.png into --out, print the table."""
    from . import bench

    names = list(bench.SUITES) if args.suite == "all" else [args.suite]
    data = bench.find_data(args.data)
    for name in names:
        params = bench.Params(instances=args.instances, seed=args.seed, data=data, quick=args.quick)
        rows = bench.run_suite(name, params, scheduler=args.scheduler, progress=_bench_progress(name))
        summary, _ = bench.write_outputs(name, rows, Path(args.out))
        print(f"## {name}: {bench.get_suite(name).title}\n\n{summary.markdown()}", flush=True)
    return EXIT_OK


def _add_bench(sub: Any) -> None:
    from .bench import DATA_ENV, SUITES

    p = sub.add_parser("bench", help="run a benchmark suite: its CSV, Markdown table and figure (docs/bench.md)")
    p.add_argument("suite", choices=[*SUITES, "all"], help="the suite to run (all: every suite in turn)")
    p.add_argument("--instances", type=_bounded_int("instances", 1, 100_000), default=None,
                   help="instances per cell (default: the suite's own, about a minute per suite)")
    p.add_argument("--seed", type=_bounded_int("seed", 0, 2**31 - 1), default=0, help="base seed (default 0)")
    p.add_argument("--out", default="benchmarks/results", help="folder of the results (default benchmarks/results)")
    p.add_argument("--scheduler", default="local", metavar="none|local|dask-local|tcp://HOST:PORT",
                   help="where instances run: none (in this process), local (a process pool, the default), dask-local "
                        "or a running Dask scheduler (pip install 'multigoal[cluster]'); docs/sweep.md")
    p.add_argument("--data", default=None, help=f"folder of the shared data (movingai/, tsplib/); default ${DATA_ENV}, "
                                                "else ../shared/data relative to the project root")
    p.add_argument("--quick", action="store_true", help="the smallest cells of each suite (a smoke test)")
    p.set_defaults(func=cmd_bench)


def _build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="multigoal", description="Shortest collision-free multi-goal tours on occupancy grids.",
                     epilog="exit codes: 0 ok, 1 partial plan (also when --time-limit is reached) / no path / "
                            "check found problems, 2 bad input, "
                            f"3 internal error ({TRACEBACK_ENV}=1 shows its traceback), 130 interrupted, "
                            "141 output closed early (broken pipe); see docs/errors.md")
    parser.add_argument("--version", action="version", version=f"multigoal {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for add in (_add_plan, _add_path, _add_check, _add_info, _add_data, _add_tsp, _add_compare, _add_demo,
                _add_export, _add_execute, _add_view, _add_render, _add_animate, _add_sweep, _add_bench):
        add(sub)
    return parser


# --------------------------------------------------------------------------------------------
# Entry point


def _silence_stdout() -> None:
    """After a broken pipe, point stdout at the null device so that the interpreter's last
    flush does not fail again with a second message (the SIGPIPE note of the Python docs)."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (AttributeError, OSError, ValueError):  # stdout is not a real file (captured, closed)
        pass


def _internal(exc: BaseException) -> int:
    """One line for a bug (exit 3); the traceback too when asked for in the environment."""
    if os.environ.get(TRACEBACK_ENV, "") not in ("", "0"):
        traceback.print_exception(exc, file=sys.stderr)
    text = str(exc) if isinstance(exc, InternalError) else f"{type(exc).__name__}: {exc}"
    # InternalError's own message already starts "internal error in ..."; say it once.
    text = re.sub(r"^internal error:?\s*", "", text)
    _say(f"multigoal: internal error: {_shorten(text, 500)} (please report it; set {TRACEBACK_ENV}=1 to see "
         "the traceback)")
    return EXIT_INTERNAL


def _input_error(message: str) -> int:
    """One line for bad input (exit 2). A message quoting a whole input (a schema error that
    shows the document) is cut: past a few lines of text it no longer helps anyone."""
    _say(f"multigoal: error: {_shorten(message, 1000)}")
    return EXIT_INPUT


def _run(args: argparse.Namespace) -> int:
    """Run the command; every exception becomes one line on stderr and an exit code."""
    try:
        code = int(args.func(args))
        sys.stdout.flush()  # a reader that went away shows up here, not in the interpreter's last flush
        return code
    except BrokenPipeError:
        raise
    except InternalError as exc:
        return _internal(exc)
    except (_Failure, MultigoalError) as exc:
        return _input_error(str(exc))
    except OSError as exc:
        return _input_error(_os_message(exc))
    except MemoryError:
        return _input_error("out of memory; the input is too large for this machine")
    except Exception as exc:  # a bug: one line, not a traceback (MULTIGOAL_TRACEBACK=1 shows it)
        return _internal(exc)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``multigoal`` command; returns the exit code."""
    try:
        parser = _build_parser()
        if not (sys.argv[1:] if argv is None else argv):  # no command: the help, as a usage error
            parser.print_help(sys.stderr)
            return EXIT_INPUT
        try:
            args = parser.parse_args(argv)
        except SystemExit as exc:  # argparse: --help (0) or a usage error (2), already printed
            return exc.code if isinstance(exc.code, int) else EXIT_OK if exc.code is None else EXIT_INPUT
        return _run(args)
    except BrokenPipeError:
        _silence_stdout()
        return EXIT_BROKEN_PIPE
    except KeyboardInterrupt:
        _say("multigoal: interrupted")
        return EXIT_INTERRUPTED


if __name__ == "__main__":
    sys.exit(main())
