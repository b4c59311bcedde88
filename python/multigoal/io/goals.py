"""Reading and writing goal files.

Goals are cells ``(x, y)``: column ``x``, row ``y``, 0-based. :func:`load_goals` picks the
format from the file's suffix (case-insensitive) and returns an int64 array of shape ``(n, 2)``:

``.csv`` / ``.txt``
    One goal ``x,y`` per line (values may also be separated by blanks instead of a comma;
    whitespace around values is allowed). ``#`` starts a comment; blank lines are ignored.
    The first line may be a header of two column names (each a name starting with a letter or
    ``_`` that is not a number: ``nan`` and ``inf`` are numbers, so a first line ``nan,nan`` is a
    goal, and an error). The header sets the column order: ``y,x`` (or ``row,col``, or
    ``goal_y,goal_x``: the last word of a name counts, case-insensitive) means the first column is
    ``y``. Both names must say their axis: a header such as ``a,b`` or ``x,z`` is refused (the
    columns would be a guess), and so is naming one axis twice.

``.json``
    ``[[x, y], ...]``, ``{"goals": [[x, y], ...]}`` (other keys ignored), or
    ``[{"x": x, "y": y}, ...]``.

``.scen`` (MovingAI scenario)
    An optional first line ``version N``, then one problem per line, tab-separated:
    ``bucket map width height start-x start-y goal-x goal-y optimal-length``. The goals are the
    goal columns of every line, in order; ``scen_columns="start"`` takes the start columns
    instead, ``"both"`` the start and then the goal of each line.

Coordinates must be integer-valued: ``3`` and ``3.0`` are fine, ``3.5`` raises
:class:`~multigoal.exceptions.InvalidGoalError` with ``reason="not_integer"`` and the goal's
0-based ``index``; NaN and infinity in a file raise
:class:`~multigoal.exceptions.NonFiniteCoordinateError`, which is both that error and a
:class:`~multigoal.exceptions.GoalFormatError` (with the file and line). A malformed file raises
:class:`~multigoal.exceptions.GoalFormatError` with the file and 1-based ``line``; a missing file
:class:`~multigoal.exceptions.MapFileNotFoundError`. An empty file gives an empty ``(0, 2)``
array (the planner then reports too few goals).

With ``real=True`` (goals given in world metres, :mod:`multigoal.frame`) CSV and JSON
coordinates may be any finite numbers and come back as a float64 array; NaN and infinity still
raise :class:`~multigoal.exceptions.NonFiniteCoordinateError`. A ``.scen`` file always holds cells
and is refused then.

Limits (``docs/limits.md``), checked before the data is held in memory, each raising
:class:`~multigoal.exceptions.GoalLimitError`: files up to ``max_bytes`` (64 MiB), at most
``max_goals`` goals (10^6; for ``.scen`` files also problems), JSON nested at most ``max_depth``
(64) levels.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Iterable, Iterator, Sized
from numbers import Integral, Real
from os import PathLike
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from ..exceptions import (GoalFormatError, GoalLimitError, InvalidGoalError, InvalidParameterError,
                          MapFileNotFoundError, NonFiniteCoordinateError)
from ._files import check_positive_limit, describe, iter_lines, read_limited, write_text
from ._json import load_json
from .limits import DEFAULT_LIMITS

__all__ = ["ScenProblem", "as_goals", "load_goals", "load_scen", "parse_goals", "write_goals_csv"]

StrPath = str | PathLike[str]

_SCEN_COLUMNS = ("goal", "start", "both")
_INT64_MAX = 2**63 - 1
#: A field of a CSV header line: a name such as ``x``, ``goal_y`` or ``Column 1``.
_HEADER_FIELD = re.compile(r"[A-Za-z_][\w .-]*")
#: The last word of a header name says its axis: ``x``, ``goal_x``, ``col`` ...
_AXES = {"x": "x", "col": "x", "column": "x", "y": "y", "row": "y"}


class ScenProblem(NamedTuple):
    """One line of a MovingAI ``.scen`` file."""

    bucket: int
    map: str
    width: int
    height: int
    start: tuple[int, int]
    goal: tuple[int, int]
    optimal_length: float
    line: int


# --------------------------------------------------------------------------------------------
# Dispatch


def load_goals(path: StrPath, *, scen_columns: str = "goal", max_bytes: int = DEFAULT_LIMITS.goal_bytes,
               max_goals: int = DEFAULT_LIMITS.goals, max_depth: int = DEFAULT_LIMITS.goal_json_depth,
               real: bool = False) -> np.ndarray:
    """Load a goal file (``.csv``, ``.txt``, ``.json`` or ``.scen``; formats in the module docs)
    as an int64 ``(n, 2)`` array of ``(x, y)``.

    :param scen_columns: ``.scen`` files only: ``"goal"`` (default), ``"start"`` or ``"both"``.
    :param real: coordinates are finite real numbers (world metres), returned as float64; a
        ``.scen`` file (cells) is then refused.
    :param max_bytes: refuse files larger than this many bytes.
    :param max_goals: refuse files with more goals than this.
    :param max_depth: JSON files only: refuse nesting deeper than this many arrays/objects.
    :raises MapFileNotFoundError: if the file does not exist.
    :raises GoalFormatError: if the file is malformed, a directory, or of an unknown type.
    :raises GoalLimitError: if the file exceeds one of the limits.
    :raises InvalidGoalError: if a coordinate is not an integer (``reason="not_integer"``).
    :raises InvalidParameterError: for an unknown ``scen_columns`` or a bad limit.
    """
    if scen_columns not in _SCEN_COLUMNS:
        raise InvalidParameterError(f"unknown scen_columns {describe(scen_columns)} (choose from "
                                    f"{', '.join(_SCEN_COLUMNS)})", name="scen_columns", value=scen_columns)
    max_bytes = check_positive_limit(max_bytes, "max_bytes")
    max_goals = check_positive_limit(max_goals, "max_goals")
    max_depth = check_positive_limit(max_depth, "max_depth")
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix in (".csv", ".txt"):
        return _load_csv(p, max_bytes, max_goals, real)
    if suffix == ".json":
        return _load_json(p, max_bytes, max_goals, max_depth, real)
    if suffix == ".scen" and real:
        _check_file(p)
        raise GoalFormatError("a .scen file holds cells, not world coordinates in metres; give those as .csv or "
                              ".json", path=p)
    if suffix == ".scen":
        problems = load_scen(p, max_bytes=max_bytes, max_problems=max_goals)
        return _scen_goals(problems, scen_columns, p, max_goals)
    _check_file(p)  # a missing file is reported as such before the suffix
    raise GoalFormatError(f"unknown goal file type {describe(suffix or '(no suffix)')}; expected .csv, .txt, .json "
                          f"or .scen", path=p)


def as_goals(goals: Any, *, real: bool = False, what: str = "goal file") -> np.ndarray:
    """Goals from a file path (:func:`load_goals`) or from memory (:func:`parse_goals`); ``what``
    names a missing file in the :class:`~multigoal.exceptions.MapFileNotFoundError` (``"starts
    file"``)."""
    if not isinstance(goals, (str, PathLike)):
        return parse_goals(goals, real=real)
    try:
        return load_goals(goals, real=real)
    except MapFileNotFoundError as exc:
        raise MapFileNotFoundError(exc.path, what) from None


def _check_file(path: Path) -> None:
    """Raise unless ``path`` is an existing file (not a directory)."""
    if not path.exists():
        raise MapFileNotFoundError(path, "goal file")
    if path.is_dir():
        raise GoalFormatError("is a directory, not a goal file", path=path)


def _limit_error(message: str, **kwargs: Any) -> GoalLimitError:
    """The goal formats' limit error, for the helpers of :mod:`._files` and :mod:`._json`."""
    return GoalLimitError(message, **kwargs)


def _read_bytes(path: Path, max_bytes: int) -> bytes:
    """The bytes of a goal file, at most ``max_bytes`` of them."""
    _check_file(path)
    return read_limited(path, max_bytes, _limit_error)


def _read_text(path: Path, max_bytes: int) -> str:
    """The text of a goal file (UTF-8, a BOM allowed), at most ``max_bytes`` bytes."""
    try:
        return _read_bytes(path, max_bytes).decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise GoalFormatError(f"not UTF-8 text: {exc}", path=path) from None


def _too_many_goals(count: int | None, max_goals: int, source: Any, line: int | None = None,
                    what: str = "goals") -> GoalLimitError:
    """The error for more than ``max_goals`` goals (``count`` if known)."""
    found = f"{count} {what}" if count is not None else f"more than {max_goals} {what}"
    return GoalLimitError(f"{found}, above the limit of {max_goals} (pass a larger max_goals to read them)",
                          path=source, line=line, limit=max_goals, option="max_goals", what=what, value=count)


# --------------------------------------------------------------------------------------------
# Coordinates


def _cell(value: Any, index: int, goal: tuple[Any, Any], source: Any = None, line: int | None = None) -> int:
    """An integer-valued coordinate as int, else :class:`InvalidGoalError` (``not_integer``;
    :class:`NonFiniteCoordinateError` for NaN or infinity read from ``source``)."""
    if isinstance(value, Integral):
        number = int(value)
    else:
        number_f = float(value)
        if not math.isfinite(number_f) and source is not None:
            raise NonFiniteCoordinateError(f"goal {index} {_show(goal)}: non-finite coordinate; coordinates must "
                                           f"be whole cell numbers", path=source, line=line, index=index,
                                           goal=_goal_tuple(goal))
        if not math.isfinite(number_f) or not number_f.is_integer():
            raise InvalidGoalError(f"{_where(source, line)}goal {index} {_show(goal)}: coordinates must be whole "
                                   f"cell numbers", index=index, goal=_goal_tuple(goal), reason="not_integer")
        number = int(number_f)
    if abs(number) > _INT64_MAX:
        raise InvalidGoalError(f"{_where(source, line)}goal {index} {_show(goal)}: coordinate out of range",
                               index=index, goal=_goal_tuple(goal), reason="off_map")
    return number


def _metre(value: Any, index: int, goal: tuple[Any, Any], source: Any = None, line: int | None = None) -> float:
    """A coordinate in world metres (``real=True``): any finite number, else
    :class:`NonFiniteCoordinateError`."""
    try:
        number = float(value)
    except OverflowError:  # an integer beyond the float range
        number = math.inf
    if not math.isfinite(number):
        raise NonFiniteCoordinateError(f"goal {index} {_show(goal)}: non-finite coordinate; world coordinates must "
                                       f"be finite numbers of metres", path=source, line=line, index=index,
                                       goal=_goal_tuple(goal))
    return number


#: The reader of one coordinate: cells (:func:`_cell`) or world metres (:func:`_metre`).
_Coordinate = Callable[[Any, int, tuple[Any, Any], Any, int | None], int | float]


def _coordinate(real: bool) -> _Coordinate:
    return _metre if real else _cell


def _show(goal: tuple[Any, Any]) -> str:
    """``(x, y)`` as the input gave it (shortened)."""
    return f"({describe(goal[0], 30)}, {describe(goal[1], 30)})"


def _goal_tuple(goal: tuple[Any, Any]) -> tuple[float, float]:
    """A goal as a pair of Python numbers, for the exception's ``goal`` attribute."""
    x, y = (v.item() if isinstance(v, np.generic) else v for v in goal)
    return x, y


def _to_array(goals: Iterable[tuple[Any, Any]], source: Any, real: bool = False) -> np.ndarray:
    """Checked pairs as an int64 ``(n, 2)`` array (float64 metres if ``real``)."""
    read = _coordinate(real)
    cells = [(read(x, i, (x, y), source, None), read(y, i, (x, y), source, None)) for i, (x, y) in enumerate(goals)]
    return np.array(cells, dtype=np.float64 if real else np.int64).reshape(len(cells), 2)


def _where(source: Any, line: int | None = None) -> str:
    """Message prefix naming the source and line, if known."""
    if source is None:
        return ""
    return f"{source}, line {line}: " if line is not None else f"{source}: "


# --------------------------------------------------------------------------------------------
# In-memory goals and JSON


def parse_goals(obj: Any, source: Any = None, *, max_goals: int = DEFAULT_LIMITS.goals,
                real: bool = False) -> np.ndarray:
    """Goals from memory: an ``(n, 2)`` array, a sequence of ``(x, y)`` pairs or of
    ``{"x": .., "y": ..}`` objects, or a mapping with a ``"goals"`` list, as an int64
    ``(n, 2)`` array (float64 world metres with ``real=True``: see the module docs). ``source``
    names the origin in messages.

    :raises GoalFormatError: if the shape is wrong or a coordinate is not a number.
    :raises GoalLimitError: for more than ``max_goals`` goals.
    :raises InvalidGoalError: if a coordinate is not an integer (``reason="not_integer"``).
    """
    max_goals = check_positive_limit(max_goals, "max_goals")
    if isinstance(obj, dict):
        if "goals" not in obj:
            raise GoalFormatError("expected a list of [x, y] pairs or an object with a 'goals' list", path=source)
        obj = obj["goals"]
    if isinstance(obj, np.ndarray):
        if obj.ndim >= 1 and len(obj) > max_goals:
            raise _too_many_goals(len(obj), max_goals, source)
        return _parse_array(obj, source, real)
    if isinstance(obj, (str, bytes)) or not isinstance(obj, Iterable):
        raise GoalFormatError(f"expected a list of [x, y] pairs, got {type(obj).__name__}", path=source)
    if isinstance(obj, Sized) and len(obj) > max_goals:
        raise _too_many_goals(len(obj), max_goals, source)
    return _to_array(_pairs(obj, source, max_goals), source, real)


def _pairs(items: Iterable[Any], source: Any, max_goals: int) -> Iterator[tuple[Real, Real]]:
    """The checked pairs of a goal list, refused past ``max_goals`` (for iterables without a length)."""
    for index, item in enumerate(items):
        if index == max_goals:
            raise _too_many_goals(None, max_goals, source)
        yield _pair(item, index, source)


def _parse_array(array: np.ndarray, source: Any, real: bool = False) -> np.ndarray:
    """Goals from a numeric ``(n, 2)`` array (an empty 1-D or 2-D array gives no goals)."""
    if array.size == 0 and array.ndim <= 2:
        return np.zeros((0, 2), dtype=np.float64 if real else np.int64)
    if array.ndim != 2 or array.shape[1] != 2:
        raise GoalFormatError(f"expected an array of shape (n, 2), got shape {array.shape}", path=source)
    if array.dtype == object:
        return parse_goals(array.tolist(), source, real=real)
    if not real and (array.dtype.kind in "i" or (array.dtype.kind == "u" and array.dtype.itemsize < 8)):
        return array.astype(np.int64)
    if array.dtype.kind not in "iuf":
        raise GoalFormatError(f"expected numeric coordinates, got dtype {array.dtype}", path=source)
    return _to_array(((x, y) for x, y in array), source, real)


def _pair(item: Any, index: int, source: Any) -> tuple[Real, Real]:
    """One goal of a list: ``[x, y]``, ``(x, y)`` or ``{"x": x, "y": y}``, numbers checked."""
    if isinstance(item, dict):
        if "x" not in item or "y" not in item:
            raise GoalFormatError(f"goal {index}: an object goal needs keys 'x' and 'y', got keys "
                                  f"{describe(list(item))}", path=source)
        values = (item["x"], item["y"])
    elif isinstance(item, (list, tuple, np.ndarray)) and len(item) == 2:
        values = (item[0], item[1])
    else:
        raise GoalFormatError(f"goal {index}: expected [x, y], got {describe(item)}", path=source)
    for v in values:
        if isinstance(v, (bool, np.bool_)) or not isinstance(v, Real):
            raise GoalFormatError(f"goal {index}: coordinate {describe(v)} is not a number", path=source)
    return values


def _load_json(path: Path, max_bytes: int, max_goals: int, max_depth: int, real: bool) -> np.ndarray:
    """Goals of a ``.json`` file."""
    data = _read_bytes(path, max_bytes)
    if not data.removeprefix(b"\xef\xbb\xbf").strip():
        return np.zeros((0, 2), dtype=np.float64 if real else np.int64)
    obj = load_json(data, path, max_depth=max_depth, error=GoalFormatError, limit_error=_limit_error)
    return parse_goals(obj, source=path, max_goals=max_goals, real=real)


# --------------------------------------------------------------------------------------------
# CSV


def _load_csv(path: Path, max_bytes: int, max_goals: int, real: bool) -> np.ndarray:
    """Goals of a ``.csv``/``.txt`` file."""
    cells = list(_csv_pairs(path, max_bytes, max_goals, _coordinate(real)))
    return np.array(cells, dtype=np.float64 if real else np.int64).reshape(len(cells), 2)


def _csv_pairs(path: Path, max_bytes: int, max_goals: int,
               read: _Coordinate) -> Iterator[tuple[int | float, int | float]]:
    """The checked ``(x, y)`` of a CSV file, line by line, each coordinate read by ``read``."""
    first = True
    order = (0, 1)  # columns of x and y
    index = 0
    for line_no, raw in enumerate(iter_lines(_read_text(path, max_bytes)), start=1):
        content = raw.split("#", 1)[0].strip()
        if not content:
            continue
        fields = [f.strip() for f in content.split(",")] if "," in content else content.split()
        if first and all(_is_name(f) for f in fields):
            first = False
            order = _header_order(fields, content, path, line_no)
            continue
        first = False
        if len(fields) != 2:
            raise GoalFormatError(f"expected 2 values 'x,y', got {len(fields)}: {describe(content)}", path=path,
                                  line=line_no)
        numbers = [_number(f) for f in fields]
        for field, number in zip(fields, numbers, strict=True):
            if number is None:
                problem = "empty value" if not field else f"{describe(field)} is not a number"
                raise GoalFormatError(f"{problem} in {describe(content)}", path=path, line=line_no)
        if index == max_goals:
            raise _too_many_goals(None, max_goals, path, line_no)
        x, y = numbers[order[0]], numbers[order[1]]
        yield read(x, index, (x, y), path, line_no), read(y, index, (x, y), path, line_no)
        index += 1


def _is_name(field: str) -> bool:
    """Whether a CSV field is a column name: it starts with a letter and is not a number
    (``nan``, ``inf`` and ``infinity`` are numbers to :func:`float`)."""
    return bool(_HEADER_FIELD.fullmatch(field)) and _number(field) is None


def _header_order(fields: list[str], content: str, path: Path, line_no: int) -> tuple[int, int]:
    """The columns ``(x, y)`` that a header line names (module docs)."""
    if len(fields) != 2:
        names = f"{len(fields)} name" + ("s" if len(fields) != 1 else "")
        raise GoalFormatError(f"header has {names}, expected 2 such as 'x,y': {describe(content)}", path=path,
                              line=line_no)
    axes = [_AXES.get(re.split(r"[\s_.-]+", f.lower())[-1]) for f in fields]
    if axes[0] is not None and axes[0] == axes[1]:
        raise GoalFormatError(f"header names the {axes[0]} column twice: {describe(content)}", path=path,
                              line=line_no)
    if None in axes:
        unknown = fields[axes.index(None)].strip()
        raise GoalFormatError(f"header column {unknown!r} is not a coordinate: name the columns x and y (in "
                              f"either order; also col/row, goal_x/goal_y): {describe(content)}", path=path,
                              line=line_no)
    return (1, 0) if axes[0] == "y" else (0, 1)


def _number(text: str) -> int | float | None:
    """An int or float from text, or ``None`` if it is not a number."""
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return None


# --------------------------------------------------------------------------------------------
# MovingAI scenarios


def load_scen(path: StrPath, *, max_bytes: int = DEFAULT_LIMITS.goal_bytes,
              max_problems: int = DEFAULT_LIMITS.goals) -> list[ScenProblem]:
    """The problems of a MovingAI ``.scen`` file, in file order (format in the module docs).

    :param max_bytes: refuse files larger than this many bytes.
    :param max_problems: refuse files with more problems than this.
    :raises MapFileNotFoundError: if the file does not exist.
    :raises GoalFormatError: for a line without 9 columns or with a bad number.
    :raises GoalLimitError: if the file exceeds one of the limits.
    :raises InvalidGoalError: if a start or goal coordinate is not an integer.
    """
    p = Path(path)
    max_bytes = check_positive_limit(max_bytes, "max_bytes")
    max_problems = check_positive_limit(max_problems, "max_problems")
    problems: list[ScenProblem] = []
    seen_content = False
    for line_no, raw in enumerate(iter_lines(_read_text(p, max_bytes)), start=1):
        if not raw.strip():
            continue
        if not seen_content:
            seen_content = True
            head = raw.split(maxsplit=2)
            if head and head[0].lower() == "version":
                if len(head) != 2 or _number(head[1]) is None:
                    raise GoalFormatError(f"bad version line {describe(raw.strip())}", path=p, line=line_no)
                continue
        if len(problems) == max_problems:
            raise GoalLimitError(f"more than {max_problems} problems, above the limit (pass a larger "
                                 f"max_problems, or max_goals to load_goals, to read them)", path=p, line=line_no,
                                 limit=max_problems, option="max_problems", what="problems")
        problems.append(_scen_line(raw, line_no, len(problems), p))
    return problems


def _scen_line(raw: str, line_no: int, index: int, path: Path) -> ScenProblem:
    """One scenario line: ``bucket map width height sx sy gx gy optimal-length``. ``index`` is
    the problem's 0-based position, used as the goal index in errors."""
    text = raw.rstrip("\r\n")
    fields = [f.strip() for f in (text.split("\t") if "\t" in text else text.split())]
    if len(fields) != 9:
        raise GoalFormatError(f"expected 9 tab-separated columns (bucket, map, width, height, start-x, start-y, "
                              f"goal-x, goal-y, optimal-length), got {len(fields)}", path=path, line=line_no)
    bucket, width, height = (_scen_int(fields[i], name, path, line_no)
                             for i, name in ((0, "bucket"), (2, "width"), (3, "height")))
    sx, sy, gx, gy, length = (_scen_number(fields[i], name, path, line_no) for i, name in
                              ((4, "start-x"), (5, "start-y"), (6, "goal-x"), (7, "goal-y"), (8, "optimal-length")))
    start = (_cell(sx, index, (sx, sy), path, line_no), _cell(sy, index, (sx, sy), path, line_no))
    goal = (_cell(gx, index, (gx, gy), path, line_no), _cell(gy, index, (gx, gy), path, line_no))
    return ScenProblem(bucket=bucket, map=fields[1], width=width, height=height, start=start, goal=goal,
                       optimal_length=float(length), line=line_no)


def _scen_number(field: str, name: str, path: Path, line_no: int) -> int | float:
    """A numeric column of a scenario line."""
    number = _number(field)
    if number is None:
        raise GoalFormatError(f"{name} {describe(field)} is not a number", path=path, line=line_no)
    return number


def _scen_int(field: str, name: str, path: Path, line_no: int) -> int:
    """An integer column (bucket, width, height) of a scenario line."""
    number = _number(field)
    if not isinstance(number, int):
        raise GoalFormatError(f"{name} {describe(field)} is not an integer", path=path, line=line_no)
    return number


def _scen_goals(problems: list[ScenProblem], columns: str, path: Path, max_goals: int) -> np.ndarray:
    """The chosen columns of the problems as an ``(n, 2)`` array."""
    if columns == "goal":
        cells = [p.goal for p in problems]
    elif columns == "start":
        cells = [p.start for p in problems]
    else:
        if 2 * len(problems) > max_goals:
            raise _too_many_goals(2 * len(problems), max_goals, path, what="goals (start and goal of each problem)")
        cells = [c for p in problems for c in (p.start, p.goal)]
    return np.array(cells, dtype=np.int64).reshape(len(cells), 2)


# --------------------------------------------------------------------------------------------
# Writing


def write_goals_csv(goals: Any, path: StrPath) -> None:
    """Write goals (anything :func:`parse_goals` accepts) as CSV: a header ``x,y``, then one
    ``x,y`` line per goal."""
    cells = parse_goals(goals)
    lines = ["x,y", *(f"{x},{y}" for x, y in cells.tolist())]
    write_text(path, "\n".join(lines) + "\n")  # in one step: a temporary file renamed into place
