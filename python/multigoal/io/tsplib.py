"""Reading TSPLIB files: symmetric ``EUC_2D`` instances, tours and the table of optima.

TSPLIB (G. Reinelt, "TSPLIB — A Traveling Salesman Problem Library", ORSA Journal on
Computing 3(4):376–384, 1991) is the standard benchmark library of the travelling salesman
problem. This module reads the parts the GA benchmark needs:

``.tsp`` (:func:`load_tsp`)
    Header lines ``KEY : value`` (the spacing around ``:`` varies: ``DIMENSION: 52`` and
    ``DIMENSION : 51`` both occur), then ``NODE_COORD_SECTION`` with one ``id x y`` line per
    node (ids 1..n in any order), and an optional ``EOF``. Only ``EDGE_WEIGHT_TYPE : EUC_2D``
    is supported; ``TYPE``, if given, must be ``TSP``. Unknown header keys are ignored.

``.opt.tour`` (:func:`load_tour`)
    Header lines, then ``TOUR_SECTION``: node ids in tour order (any number per line), ended
    by ``-1``. Only the first tour of the section is read. ``DIMENSION`` is optional; if given
    the tour must have that many nodes.

``bestSolutions.txt`` (:func:`load_best_solutions`)
    One ``name : length`` line per instance.

Lengths: :func:`tsplib_length` applies TSPLIB's ``EUC_2D`` rule, ``nint(sqrt(dx² + dy²))``
summed over the edges of the closed tour, which is what the published optima measure;
:func:`euclidean_length` is the unrounded length that the GA of :func:`multigoal.order_goals`
minimises.

A malformed file raises :class:`~multigoal.exceptions.GoalFormatError` with ``path`` and the
1-based ``line``; a missing file :class:`~multigoal.exceptions.MapFileNotFoundError`. Limits
(``docs/limits.md``), checked before the data is held in memory: files up to ``max_bytes``
(256 MiB) and instances or tours of at most ``max_nodes`` nodes (10^6; the largest TSPLIB
instance, pla85900, has 85,900) raise :class:`~multigoal.exceptions.GoalLimitError`; a
``DIMENSION`` larger than the file could hold (every node line takes at least 6 bytes) is a
:class:`~multigoal.exceptions.GoalFormatError`, and so is an integer of more than 18 digits.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from os import PathLike
from pathlib import Path
from typing import Any

import numpy as np

from ..exceptions import GoalFormatError, GoalLimitError, InvalidParameterError, MapFileNotFoundError
from ._files import check_positive_limit, describe, iter_lines, read_limited, shorten
from .limits import DEFAULT_LIMITS

__all__ = ["TspInstance", "euclidean_length", "load_best_solutions", "load_tour", "load_tsp", "tsplib_length"]

StrPath = str | PathLike[str]

#: The only edge weight type supported.
SUPPORTED_EDGE_WEIGHT_TYPES = ("EUC_2D",)

_INT = re.compile(r"[+-]?\d+")
#: A real number. The mantissa's parts are unambiguous (``\d+(?:\.\d*)?``, not ``\d+\.?\d*``),
#: so a failed match backtracks in linear, not quadratic, time on a long run of digits.
_REAL = re.compile(r"[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?")
#: The shortest node line, ``1 0 0`` and its line end.
_MIN_NODE_LINE_BYTES = 6


@dataclass(frozen=True, eq=False)
class TspInstance:
    """A symmetric TSPLIB instance. Node ``i + 1`` of the file is row ``i`` of ``coords``,
    an ``(n, 2)`` float64 array of ``(x, y)``."""

    name: str
    comment: str
    dimension: int
    edge_weight_type: str
    coords: np.ndarray
    path: Path


# --------------------------------------------------------------------------------------------
# Reading lines


class _Lines:
    """The non-blank lines of a text file as ``(1-based line number, stripped text)``, produced
    one at a time; several readers can continue where the previous one stopped. ``count`` is
    the number of lines read so far: all of them once the file is exhausted."""

    def __init__(self, text: str, size: int):
        self._lines = iter_lines(text)
        self.count = 0
        #: The file's size in bytes.
        self.size = size

    def __iter__(self) -> Iterator[tuple[int, str]]:
        return self

    def __next__(self) -> tuple[int, str]:
        while True:
            raw = next(self._lines)
            self.count += 1
            text = raw.strip()
            if text:
                return self.count, text


def _limit_error(message: str, **kwargs: Any) -> GoalLimitError:
    """The TSPLIB formats' limit error, for the helpers of :mod:`._files`."""
    return GoalLimitError(message, **kwargs)


def _lines(path: Path, what: str, max_bytes: Any) -> _Lines:
    """The lines of a text file (ASCII or UTF-8, a BOM allowed, any line ending), at most
    ``max_bytes`` bytes."""
    limit = check_positive_limit(max_bytes, "max_bytes")
    if not path.exists():
        raise MapFileNotFoundError(path, what)
    if path.is_dir():
        raise GoalFormatError(f"is a directory, not a {what}", path=path)
    data = read_limited(path, limit, _limit_error)
    try:
        return _Lines(data.decode("utf-8-sig"), len(data))
    except UnicodeDecodeError as exc:
        raise GoalFormatError(f"not UTF-8 text: {exc}", path=path) from None


def _header(text: str, path: Path, line: int) -> tuple[str, str]:
    """A header line ``KEY : value`` as ``(KEY upper-cased, value)``."""
    key, sep, value = text.partition(":")
    if not sep or not key.strip():
        raise GoalFormatError(f"expected a header line 'KEY : value' or a section keyword, got {describe(text)}",
                              path=path, line=line)
    return key.strip().upper(), value.strip()


def _keyword(text: str) -> str:
    """A section keyword as written alone on a line (``NODE_COORD_SECTION``, ``EOF``), upper-cased;
    a trailing ``:`` is allowed."""
    return text.rstrip(":").strip().upper()


def _int_value(text: str, what: str, path: Path, line: int) -> int:
    """An integer field of at most 18 digits (Python's int() refuses thousands of digits, and
    nothing in a TSPLIB file counts that high)."""
    if not _INT.fullmatch(text):
        raise GoalFormatError(f"{what} {describe(text)} is not an integer", path=path, line=line)
    if len(text.lstrip("+-").lstrip("0")) > DEFAULT_LIMITS.tsp_int_digits:
        raise GoalFormatError(f"{what} {describe(text)} has more than {DEFAULT_LIMITS.tsp_int_digits} digits",
                              path=path, line=line)
    return int(text)


def _real_value(text: str, what: str, path: Path, line: int) -> float:
    """A finite real field (plain or scientific notation)."""
    if not _REAL.fullmatch(text):
        raise GoalFormatError(f"{what} {describe(text)} is not a number", path=path, line=line)
    value = float(text)
    if not math.isfinite(value):
        raise GoalFormatError(f"{what} {describe(text)} is out of range", path=path, line=line)
    return value


def _check_dimension(dimension: int, max_nodes: int, lines: _Lines, path: Path, line: int) -> None:
    """Refuse a ``DIMENSION`` above ``max_nodes`` or above what the file can hold, before the
    node array is allocated."""
    if dimension > max_nodes:
        raise GoalLimitError(f"DIMENSION {dimension} is above the limit of {max_nodes} nodes (pass a larger "
                             f"max_nodes to read it)", path=path, line=line, limit=max_nodes, option="max_nodes",
                             what="nodes", value=dimension)
    capacity = (lines.size + 1) // _MIN_NODE_LINE_BYTES
    if dimension > capacity:
        raise GoalFormatError(f"DIMENSION {dimension}, but a file of {lines.size} bytes holds at most {capacity} "
                              f"node lines", path=path, line=line)


# --------------------------------------------------------------------------------------------
# .tsp


def load_tsp(path: StrPath, *, max_bytes: int = DEFAULT_LIMITS.tsp_bytes,
             max_nodes: int = DEFAULT_LIMITS.tsp_nodes) -> TspInstance:
    """Load a TSPLIB ``.tsp`` file of type ``EUC_2D`` (format in the module docs).

    :param max_bytes: refuse files larger than this many bytes.
    :param max_nodes: refuse instances with a larger ``DIMENSION``.
    :raises MapFileNotFoundError: if the file does not exist.
    :raises GoalFormatError: if the file is malformed: a bad header line, ``DIMENSION`` or
        ``EDGE_WEIGHT_TYPE`` missing or not usable (any type but ``EUC_2D`` is named in the
        message), a node line that is not ``id x y`` with numbers, an id outside 1..n or given
        twice, or a number of nodes other than ``DIMENSION``.
    :raises GoalLimitError: if the file or its ``DIMENSION`` exceeds its limit.
    """
    p = Path(path)
    max_nodes = check_positive_limit(max_nodes, "max_nodes")
    lines = _lines(p, "TSPLIB file", max_bytes)
    header: dict[str, tuple[str, int]] = {}  # key -> (value, line)
    comments: list[str] = []
    section_line: int | None = None
    end_line: int | None = None
    for line, text in lines:
        keyword = _keyword(text)
        if keyword == "NODE_COORD_SECTION":
            section_line = line
            break
        if keyword == "EOF":
            end_line = line
            break
        if ":" not in text and keyword.endswith("_SECTION"):
            raise GoalFormatError(f"section {shorten(keyword)} is not supported (only NODE_COORD_SECTION)", path=p,
                                  line=line)
        key, value = _header(text, p, line)
        if key == "COMMENT":
            comments.append(value)
            continue
        if key in header:
            raise GoalFormatError(f"header key {shorten(key)} given twice", path=p, line=line)
        _check_tsp_header(key, value, p, line)
        header[key] = (value, line)
    if section_line is None:
        raise GoalFormatError("no NODE_COORD_SECTION", path=p, line=end_line or lines.count or None)
    for key in ("DIMENSION", "EDGE_WEIGHT_TYPE"):
        if key not in header:
            raise GoalFormatError(f"{key} missing: it must be given in the header before NODE_COORD_SECTION",
                                  path=p, line=section_line)
    dimension = int(header["DIMENSION"][0])
    _check_dimension(dimension, max_nodes, lines, p, header["DIMENSION"][1])
    coords = _node_coords(lines, dimension, p)
    return TspInstance(name=header.get("NAME", (p.name.split(".")[0], 0))[0], comment=" ".join(comments),
                       dimension=dimension, edge_weight_type=header["EDGE_WEIGHT_TYPE"][0].upper(), coords=coords,
                       path=p)


def _check_tsp_header(key: str, value: str, path: Path, line: int) -> None:
    """Reject header values this reader cannot use."""
    if key == "TYPE" and value.upper() != "TSP":
        raise GoalFormatError(f"TYPE {describe(value)} is not supported (only TSP)", path=path, line=line)
    if key == "DIMENSION" and _int_value(value, "DIMENSION", path, line) < 1:
        raise GoalFormatError(f"DIMENSION must be at least 1, got {value}", path=path, line=line)
    if key == "EDGE_WEIGHT_TYPE" and value.upper() not in SUPPORTED_EDGE_WEIGHT_TYPES:
        raise GoalFormatError(f"EDGE_WEIGHT_TYPE {describe(value)} is not supported (only "
                              f"{', '.join(SUPPORTED_EDGE_WEIGHT_TYPES)})", path=path, line=line)
    if key == "NODE_COORD_TYPE" and value.upper() != "TWOD_COORDS":
        raise GoalFormatError(f"NODE_COORD_TYPE {describe(value)} is not supported (only TWOD_COORDS)", path=path,
                              line=line)


def _node_coords(lines: _Lines, dimension: int, path: Path) -> np.ndarray:
    """The ``id x y`` lines after ``NODE_COORD_SECTION`` as an ``(n, 2)`` array, row ``id - 1``."""
    try:
        coords = np.zeros((dimension, 2), dtype=np.float64)
    except MemoryError:  # within max_nodes, but more than this machine holds
        raise GoalFormatError(f"not enough memory for {dimension} nodes (DIMENSION)", path=path) from None
    seen: dict[int, int] = {}  # id -> line
    end_line: int | None = None
    for line, text in lines:
        if _keyword(text) == "EOF":
            end_line = line
            break
        fields = text.split()
        if not _INT.fullmatch(fields[0]) and len(seen) == dimension:
            raise GoalFormatError(f"unexpected {describe(text)} after the {dimension} nodes (only NODE_COORD_SECTION "
                                  f"and EOF are supported)", path=path, line=line)
        if len(fields) != 3:
            raise GoalFormatError(f"expected a node line 'id x y', got {len(fields)} fields: {describe(text)}",
                                  path=path, line=line)
        node = _int_value(fields[0], "node id", path, line)
        x = _real_value(fields[1], "x", path, line)
        y = _real_value(fields[2], "y", path, line)
        if not 1 <= node <= dimension:
            raise GoalFormatError(f"node id {node} outside 1..{dimension} (DIMENSION)", path=path, line=line)
        if node in seen:
            raise GoalFormatError(f"node id {node} given twice (first on line {seen[node]})", path=path, line=line)
        seen[node] = line
        coords[node - 1] = (x, y)
    if len(seen) != dimension:
        raise GoalFormatError(f"expected {dimension} nodes (DIMENSION), found {len(seen)}", path=path,
                              line=end_line or lines.count)
    return coords


# --------------------------------------------------------------------------------------------
# .tour


def load_tour(path: StrPath, *, max_bytes: int = DEFAULT_LIMITS.tsp_bytes,
              max_nodes: int = DEFAULT_LIMITS.tsp_nodes) -> list[int]:
    """The first tour of a TSPLIB ``.tour`` file's ``TOUR_SECTION`` as 0-based node indices
    (ids minus 1), in tour order, without the closing ``-1``. The tour is closed: it returns
    from the last node to the first.

    :param max_bytes: refuse files larger than this many bytes.
    :param max_nodes: refuse tours with a larger ``DIMENSION`` or more nodes.
    :raises MapFileNotFoundError: if the file does not exist.
    :raises GoalFormatError: for a bad header line, a ``TYPE`` other than ``TOUR``, no
        ``TOUR_SECTION``, an id that is not a positive integer (or above ``DIMENSION``) or that
        repeats, no closing ``-1``, or a node count other than ``DIMENSION``.
    :raises GoalLimitError: if the file or the tour exceeds its limit.
    """
    p = Path(path)
    max_nodes = check_positive_limit(max_nodes, "max_nodes")
    lines = _lines(p, "TSPLIB tour file", max_bytes)
    dimension: int | None = None
    section_line: int | None = None
    end_line: int | None = None
    for line, text in lines:
        keyword = _keyword(text)
        if keyword == "TOUR_SECTION":
            section_line = line
            break
        if keyword == "EOF":
            end_line = line
            break
        key, value = _header(text, p, line)
        if key == "TYPE" and value.upper() != "TOUR":
            raise GoalFormatError(f"TYPE {describe(value)} is not a tour (expected TOUR)", path=p, line=line)
        if key == "DIMENSION":
            dimension = _int_value(value, "DIMENSION", p, line)
            if dimension > max_nodes:
                _check_dimension(dimension, max_nodes, lines, p, line)
    if section_line is None:
        raise GoalFormatError("no TOUR_SECTION", path=p, line=end_line or lines.count or None)
    return _tour_section(lines, dimension, max_nodes, p)


def _tour_section(lines: _Lines, dimension: int | None, max_nodes: int, path: Path) -> list[int]:
    """The ids after ``TOUR_SECTION`` up to ``-1``, 0-based."""
    tour: list[int] = []
    seen: dict[int, int] = {}  # id -> line
    for line, text in lines:
        if _keyword(text) == "EOF":
            raise GoalFormatError("EOF before the -1 that ends the tour", path=path, line=line)
        for field in text.split():
            node = _int_value(field, "node id", path, line)
            if node == -1:
                if dimension is not None and len(tour) != dimension:
                    raise GoalFormatError(f"expected {dimension} nodes (DIMENSION), found {len(tour)}",
                                          path=path, line=line)
                return tour
            if node < 1 or (dimension is not None and node > dimension):
                limit = f"1..{dimension} (DIMENSION)" if dimension is not None else "a positive id"
                raise GoalFormatError(f"node id {node} is not {limit}", path=path, line=line)
            if node in seen:
                raise GoalFormatError(f"node id {node} visited twice (first on line {seen[node]})",
                                      path=path, line=line)
            if len(tour) == max_nodes:
                raise GoalLimitError(f"tour of more than {max_nodes} nodes, above the limit (pass a larger "
                                     f"max_nodes to read it)", path=path, line=line, limit=max_nodes,
                                     option="max_nodes", what="nodes")
            seen[node] = line
            tour.append(node - 1)
    raise GoalFormatError("end of file before the -1 that ends the tour", path=path, line=lines.count)


# --------------------------------------------------------------------------------------------
# bestSolutions.txt


def load_best_solutions(path: StrPath, *, max_bytes: int = DEFAULT_LIMITS.tsp_bytes) -> dict[str, int]:
    """The optimal tour lengths of ``bestSolutions.txt``: one ``name : length`` line per
    instance (blank lines ignored), as ``{name: length}`` in file order.

    :param max_bytes: refuse files larger than this many bytes.
    :raises MapFileNotFoundError: if the file does not exist.
    :raises GoalFormatError: for a line that is not ``name : integer`` or a name given twice.
    :raises GoalLimitError: if the file is larger than ``max_bytes``.
    """
    p = Path(path)
    best: dict[str, int] = {}
    where: dict[str, int] = {}
    for line, text in _lines(p, "TSPLIB solutions file", max_bytes):
        name, sep, value = (part.strip() for part in text.partition(":"))
        if not sep or not name or " " in name:
            raise GoalFormatError(f"expected 'name : length', got {describe(text)}", path=p, line=line)
        length = _int_value(value, f"length of {shorten(name, 30)}", p, line)
        if name in best:
            raise GoalFormatError(f"instance {shorten(name)} given twice (first on line {where[name]})", path=p,
                                  line=line)
        best[name] = length
        where[name] = line
    return best


# --------------------------------------------------------------------------------------------
# Tour lengths


def _edge_lengths(coords: np.ndarray | Sequence[Sequence[float]], tour: Sequence[int]) -> np.ndarray:
    """The unrounded length of every edge of the closed tour, ``sqrt(dx*dx + dy*dy)`` as
    TSPLIB computes it (edge ``k`` joins ``tour[k]`` and ``tour[k + 1]``, the last one back to
    ``tour[0]``)."""
    pts = np.asarray(coords, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] != 2:
        raise InvalidParameterError(f"coords must have shape (n, 2), got {pts.shape}", name="coords", value=None)
    order = np.asarray(tour)
    if order.size == 0:
        return np.zeros(0)
    if order.ndim != 1 or order.dtype.kind not in "iu":
        raise InvalidParameterError("tour must be a sequence of integer node indices", name="tour", value=tour)
    if order.min() < 0 or order.max() >= len(pts):
        raise InvalidParameterError(f"tour has a node index outside 0..{len(pts) - 1}", name="tour", value=tour)
    a = pts[order]
    d = np.roll(a, -1, axis=0) - a
    lengths: np.ndarray = np.sqrt(d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1])
    return lengths


def tsplib_length(coords: np.ndarray | Sequence[Sequence[float]], tour: Sequence[int]) -> int:
    """The closed tour's length under TSPLIB's ``EUC_2D`` rule: every edge rounded to the
    nearest integer, ``int(sqrt(dx² + dy²) + 0.5)``, then summed.

    :param coords: ``(n, 2)`` node coordinates.
    :param tour: 0-based node indices in visiting order.
    :raises InvalidParameterError: for a bad shape or an index out of range.
    """
    return int(np.floor(_edge_lengths(coords, tour) + 0.5).astype(np.int64).sum())


def euclidean_length(coords: np.ndarray | Sequence[Sequence[float]], tour: Sequence[int]) -> float:
    """The closed tour's unrounded Euclidean length (what the GA minimises).

    :raises InvalidParameterError: for a bad shape or an index out of range.
    """
    return math.fsum(_edge_lengths(coords, tour).tolist())
