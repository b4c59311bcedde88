"""Reading and writing goal files.

Goals are cells ``(x, y)``: column ``x``, row ``y``, 0-based. :func:`load_goals` picks the
format from the file's suffix (case-insensitive) and returns an int64 array of shape ``(n, 2)``:

``.csv`` / ``.txt``
    One goal ``x,y`` per line (values may also be separated by blanks instead of a comma;
    whitespace around values is allowed). ``#`` starts a comment; blank lines are ignored.
    The first line may be a header such as ``x,y`` (every field a name starting with a letter).

``.json``
    ``[[x, y], ...]``, ``{"goals": [[x, y], ...]}`` (other keys ignored), or
    ``[{"x": x, "y": y}, ...]``.

``.scen`` (MovingAI scenario)
    An optional first line ``version N``, then one problem per line, tab-separated:
    ``bucket map width height start-x start-y goal-x goal-y optimal-length``. The goals are the
    goal columns of every line, in order; ``scen_columns="start"`` takes the start columns
    instead, ``"both"`` the start and then the goal of each line.

Coordinates must be integer-valued: ``3`` and ``3.0`` are fine, ``3.5``, NaN and infinity raise
:class:`~multigoal.exceptions.InvalidGoalError` with ``reason="not_integer"`` and the goal's
0-based ``index``. A malformed file raises :class:`~multigoal.exceptions.GoalFormatError` with
the file and 1-based ``line``; a missing file
:class:`~multigoal.exceptions.MapFileNotFoundError`. An empty file gives an empty ``(0, 2)``
array (the planner then reports too few goals).
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Iterable, Iterator
from numbers import Integral, Real
from os import PathLike
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from ..exceptions import GoalFormatError, InvalidGoalError, InvalidParameterError, MapFileNotFoundError

__all__ = ["ScenProblem", "load_goals", "load_scen", "parse_goals", "write_goals_csv"]

StrPath = str | PathLike[str]

_SCEN_COLUMNS = ("goal", "start", "both")
_INT64_MAX = 2**63 - 1
#: A field of a CSV header line: a name such as ``x``, ``goal_y`` or ``Column 1``.
_HEADER_FIELD = re.compile(r"[A-Za-z_][\w .-]*")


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


def load_goals(path: StrPath, *, scen_columns: str = "goal") -> np.ndarray:
    """Load a goal file (``.csv``, ``.txt``, ``.json`` or ``.scen``; formats in the module docs)
    as an int64 ``(n, 2)`` array of ``(x, y)``.

    :param scen_columns: ``.scen`` files only: ``"goal"`` (default), ``"start"`` or ``"both"``.
    :raises MapFileNotFoundError: if the file does not exist.
    :raises GoalFormatError: if the file is malformed, a directory, or of an unknown type.
    :raises InvalidGoalError: if a coordinate is not an integer (``reason="not_integer"``).
    :raises InvalidParameterError: for an unknown ``scen_columns``.
    """
    if scen_columns not in _SCEN_COLUMNS:
        raise InvalidParameterError(f"unknown scen_columns {scen_columns!r} (choose from {', '.join(_SCEN_COLUMNS)})",
                                    name="scen_columns", value=scen_columns)
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix in (".csv", ".txt"):
        return _load_csv(p)
    if suffix == ".json":
        return _load_json(p)
    if suffix == ".scen":
        return _scen_goals(load_scen(p), scen_columns, p)
    _check_file(p)  # a missing file is reported as such before the suffix
    raise GoalFormatError(f"unknown goal file type {suffix or '(no suffix)'!r}; expected .csv, .txt, .json or .scen",
                          path=p)


def _check_file(path: Path) -> None:
    """Raise unless ``path`` is an existing regular file."""
    if not path.exists():
        raise MapFileNotFoundError(path, "goal file")
    if path.is_dir():
        raise GoalFormatError("is a directory, not a goal file", path=path)


def _read_text(path: Path) -> str:
    """The text of a goal file (UTF-8, a BOM allowed)."""
    _check_file(path)
    try:
        return path.read_bytes().decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise GoalFormatError(f"not UTF-8 text: {exc}", path=path) from None


# --------------------------------------------------------------------------------------------
# Coordinates


def _cell(value: Any, index: int, goal: tuple[Any, Any], where: str) -> int:
    """An integer-valued coordinate as int, else :class:`InvalidGoalError` (``not_integer``)."""
    if isinstance(value, Integral):
        number = int(value)
    else:
        number_f = float(value)
        if not math.isfinite(number_f) or not number_f.is_integer():
            raise InvalidGoalError(f"{where}goal {index} {_show(goal)}: coordinates must be whole cell numbers",
                                   index=index, goal=_goal_tuple(goal), reason="not_integer")
        number = int(number_f)
    if abs(number) > _INT64_MAX:
        raise InvalidGoalError(f"{where}goal {index} {_show(goal)}: coordinate out of range",
                               index=index, goal=_goal_tuple(goal), reason="off_map")
    return number


def _show(goal: tuple[Any, Any]) -> str:
    """``(x, y)`` as the input gave it."""
    return f"({goal[0]!r}, {goal[1]!r})"


def _goal_tuple(goal: tuple[Any, Any]) -> tuple[float, float]:
    """A goal as a pair of Python numbers, for the exception's ``goal`` attribute."""
    return tuple(v.item() if isinstance(v, np.generic) else v for v in goal)  # type: ignore[return-value]


def _to_array(goals: Iterable[tuple[Any, Any]], where: str) -> np.ndarray:
    """Checked pairs as an int64 ``(n, 2)`` array."""
    cells = [(_cell(x, i, (x, y), where), _cell(y, i, (x, y), where)) for i, (x, y) in enumerate(goals)]
    return np.array(cells, dtype=np.int64).reshape(len(cells), 2)


def _where(source: Any, line: int | None = None) -> str:
    """Message prefix naming the source and line, if known."""
    if source is None:
        return ""
    return f"{source}, line {line}: " if line is not None else f"{source}: "


# --------------------------------------------------------------------------------------------
# In-memory goals and JSON


def parse_goals(obj: Any, source: Any = None) -> np.ndarray:
    """Goals from memory: an ``(n, 2)`` array, a sequence of ``(x, y)`` pairs or of
    ``{"x": .., "y": ..}`` objects, or a mapping with a ``"goals"`` list, as an int64
    ``(n, 2)`` array. ``source`` names the origin in messages.

    :raises GoalFormatError: if the shape is wrong or a coordinate is not a number.
    :raises InvalidGoalError: if a coordinate is not an integer (``reason="not_integer"``).
    """
    if isinstance(obj, dict):
        if "goals" not in obj:
            raise GoalFormatError("expected a list of [x, y] pairs or an object with a 'goals' list", path=source)
        obj = obj["goals"]
    if isinstance(obj, np.ndarray):
        return _parse_array(obj, source)
    if isinstance(obj, (str, bytes)) or not isinstance(obj, Iterable):
        raise GoalFormatError(f"expected a list of [x, y] pairs, got {type(obj).__name__}", path=source)
    return _to_array((_pair(item, i, source) for i, item in enumerate(obj)), _where(source))


def _parse_array(array: np.ndarray, source: Any) -> np.ndarray:
    """Goals from a numeric ``(n, 2)`` array (an empty 1-D or 2-D array gives no goals)."""
    if array.size == 0 and array.ndim <= 2:
        return np.zeros((0, 2), dtype=np.int64)
    if array.ndim != 2 or array.shape[1] != 2:
        raise GoalFormatError(f"expected an array of shape (n, 2), got shape {array.shape}", path=source)
    if array.dtype == object:
        return parse_goals(array.tolist(), source)
    if array.dtype.kind in "i" or (array.dtype.kind == "u" and array.dtype.itemsize < 8):
        return array.astype(np.int64)
    if array.dtype.kind not in "uf":
        raise GoalFormatError(f"expected numeric coordinates, got dtype {array.dtype}", path=source)
    return _to_array(((x, y) for x, y in array), _where(source))


def _pair(item: Any, index: int, source: Any) -> tuple[Real, Real]:
    """One goal of a list: ``[x, y]``, ``(x, y)`` or ``{"x": x, "y": y}``, numbers checked."""
    if isinstance(item, dict):
        if "x" not in item or "y" not in item:
            raise GoalFormatError(f"goal {index}: an object goal needs keys 'x' and 'y', got {sorted(item)}",
                                  path=source)
        values = (item["x"], item["y"])
    elif isinstance(item, (list, tuple, np.ndarray)) and len(item) == 2:
        values = (item[0], item[1])
    else:
        raise GoalFormatError(f"goal {index}: expected [x, y], got {item!r}", path=source)
    for v in values:
        if isinstance(v, (bool, np.bool_)) or not isinstance(v, Real):
            raise GoalFormatError(f"goal {index}: coordinate {v!r} is not a number", path=source)
    return values


def _load_json(path: Path) -> np.ndarray:
    """Goals of a ``.json`` file."""
    text = _read_text(path)
    if not text.strip():
        return np.zeros((0, 2), dtype=np.int64)
    try:
        obj = json.loads(text)
    except json.JSONDecodeError as exc:
        raise GoalFormatError(f"not valid JSON: {exc.msg} (column {exc.colno})", path=path, line=exc.lineno) from None
    return parse_goals(obj, source=path)


# --------------------------------------------------------------------------------------------
# CSV


def _load_csv(path: Path) -> np.ndarray:
    """Goals of a ``.csv``/``.txt`` file."""
    return _to_array(_csv_pairs(path), "")


def _csv_pairs(path: Path) -> Iterator[tuple[Real, Real]]:
    """The checked ``(x, y)`` pairs of a CSV file, line by line."""
    first = True
    index = 0
    for line_no, raw in enumerate(_read_text(path).splitlines(), start=1):
        content = raw.split("#", 1)[0].strip()
        if not content:
            continue
        fields = [f.strip() for f in content.split(",")] if "," in content else content.split()
        numbers = [_number(f) for f in fields]
        if first and all(_HEADER_FIELD.fullmatch(f) for f in fields):
            first = False
            continue  # header
        first = False
        if len(fields) != 2:
            raise GoalFormatError(f"expected 2 values 'x,y', got {len(fields)}: {content!r}", path=path, line=line_no)
        for field, number in zip(fields, numbers, strict=True):
            if number is None:
                problem = "empty value" if not field else f"{field!r} is not a number"
                raise GoalFormatError(f"{problem} in {content!r}", path=path, line=line_no)
        x, y = numbers
        where = _where(path, line_no)
        yield _cell(x, index, (x, y), where), _cell(y, index, (x, y), where)
        index += 1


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


def load_scen(path: StrPath) -> list[ScenProblem]:
    """The problems of a MovingAI ``.scen`` file, in file order (format in the module docs).

    :raises MapFileNotFoundError: if the file does not exist.
    :raises GoalFormatError: for a line without 9 columns or with a bad number.
    :raises InvalidGoalError: if a start or goal coordinate is not an integer.
    """
    p = Path(path)
    problems: list[ScenProblem] = []
    seen_content = False
    for line_no, raw in enumerate(_read_text(p).splitlines(), start=1):
        if not raw.strip():
            continue
        if not seen_content:
            seen_content = True
            head = raw.split()
            if head and head[0].lower() == "version":
                if len(head) != 2 or _number(head[1]) is None:
                    raise GoalFormatError(f"bad version line {raw.strip()!r}", path=p, line=line_no)
                continue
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
    where = _where(path, line_no)
    start = (_cell(sx, index, (sx, sy), where), _cell(sy, index, (sx, sy), where))
    goal = (_cell(gx, index, (gx, gy), where), _cell(gy, index, (gx, gy), where))
    return ScenProblem(bucket=bucket, map=fields[1], width=width, height=height, start=start, goal=goal,
                       optimal_length=float(length), line=line_no)


def _scen_number(field: str, name: str, path: Path, line_no: int) -> int | float:
    """A numeric column of a scenario line."""
    number = _number(field)
    if number is None:
        raise GoalFormatError(f"{name} {field!r} is not a number", path=path, line=line_no)
    return number


def _scen_int(field: str, name: str, path: Path, line_no: int) -> int:
    """An integer column (bucket, width, height) of a scenario line."""
    number = _number(field)
    if not isinstance(number, int):
        raise GoalFormatError(f"{name} {field!r} is not an integer", path=path, line=line_no)
    return number


def _scen_goals(problems: list[ScenProblem], columns: str, path: Path) -> np.ndarray:
    """The chosen columns of the problems as an ``(n, 2)`` array."""
    if columns == "goal":
        cells = [p.goal for p in problems]
    elif columns == "start":
        cells = [p.start for p in problems]
    else:
        cells = [c for p in problems for c in (p.start, p.goal)]
    return np.array(cells, dtype=np.int64).reshape(len(cells), 2)


# --------------------------------------------------------------------------------------------
# Writing


def write_goals_csv(goals: Any, path: StrPath) -> None:
    """Write goals (anything :func:`parse_goals` accepts) as CSV: a header ``x,y``, then one
    ``x,y`` line per goal."""
    cells = parse_goals(goals)
    lines = ["x,y", *(f"{x},{y}" for x, y in cells.tolist())]
    Path(path).write_text("\n".join(lines) + "\n", encoding="utf-8")
