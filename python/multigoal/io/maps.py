"""Reading and writing map files.

:func:`load_map` picks the format from the file's suffix (case-insensitive):

``.map`` -- MovingAI benchmark map (:func:`load_movingai_map`)
    A header of the lines ``type <anything>``, ``height H`` and ``width W`` (in any order, each
    exactly once, keywords case-insensitive, blank lines allowed), then a line ``map``, then ``H``
    rows of exactly ``W`` characters.
    The file is read byte by byte: each byte of a row is one cell. ``.``, ``G`` and ``S`` are
    passable; every other character (``@``, ``O``, ``T`` tree, ``W`` water, anything else) is
    blocked. Row 0 is the first row after ``map``; column ``x`` is the ``x``-th character.
    CRLF line endings and blank lines after the last row are accepted.

``.yaml`` / ``.yml`` -- ROS ``map_server`` map (:func:`load_ros_map`)
    Fields: ``image`` (required; relative paths are relative to the YAML file's folder),
    ``resolution`` (required, metres per cell, > 0), ``origin`` (``[x, y, yaw]``, default
    ``[0, 0, 0]``), ``negate`` (0 or 1, default 0), ``occupied_thresh`` (default 0.65),
    ``free_thresh`` (default 0.196; must not exceed ``occupied_thresh``), ``mode``
    (``trinary`` -- the default --, ``scale`` or ``raw``). Other fields are ignored.

    A pixel's grey level ``v`` (0..255) is the average of its colour channels, alpha left out,
    as ``map_server`` computes it. In ``trinary`` and ``scale`` mode its occupancy is
    ``p = (255 - v) / 255`` (``p = v / 255`` when ``negate`` is 1); ``p > occupied_thresh`` is
    occupied, ``p < free_thresh`` free, anything in between unknown (``scale`` mode would give
    such a pixel a graded cost in ROS; a binary grid counts it as unknown). In ``raw`` mode
    ``round(v)`` itself is the occupancy in percent: 0..100 is compared with the thresholds as
    ``v / 100``, anything above 100 (the ROS convention is 255) is unknown; ``negate`` does
    not apply (as in ROS 2's ``nav2_map_server``). Unknown cells are blocked unless
    ``unknown_blocked=False``, then they are free.

    Image row 0 (the top row) stays grid row 0: the grid is **not** flipped. ROS's ``origin``
    is the pose of the *lower-left* pixel, i.e. of grid row ``height - 1``; it is kept on the
    grid unchanged (``grid.origin``), as is ``grid.resolution``.

``.npy`` -- a NumPy array (:func:`load_npy_map`)
    A 2-D bool or numeric array, shape ``(height, width)``; non-zero = blocked. Loaded with
    ``allow_pickle=False``.

anything else -- an image Pillow can read (:func:`load_image_map`), e.g. ``.png``, ``.pgm``, ``.bmp``
    Converted to greyscale (Pillow mode ``L``; 16-bit images are scaled to 0..255); a pixel
    with ``v / 255 < threshold`` is blocked (dark = blocked), default ``threshold=0.5``.

Every loader checks ``width * height`` against ``max_cells`` (default
:data:`multigoal.grid.DEFAULT_MAX_CELLS`) from the header alone, before reading the cells, and
raises :class:`~multigoal.exceptions.MapSizeError` if the map is larger or empty. A missing file
raises :class:`~multigoal.exceptions.MapFileNotFoundError`; a malformed one
:class:`~multigoal.exceptions.MapFormatError`, naming the file and the line or field.
The returned grid's ``source`` is ``str(path)``.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Iterator
from dataclasses import dataclass
from numbers import Integral, Real
from os import PathLike
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from PIL import Image, UnidentifiedImageError

from ..exceptions import InvalidParameterError, MapFileNotFoundError, MapFormatError, MapSizeError, MultigoalError
from ..grid import DEFAULT_MAX_CELLS, OccupancyGrid

__all__ = [
    "load_image_map",
    "load_map",
    "load_movingai_map",
    "load_npy_map",
    "load_ros_map",
    "write_movingai_map",
]

StrPath = str | PathLike[str]

#: Bytes of a MovingAI row that are passable.
_PASSABLE = np.frombuffer(b".GS", dtype=np.uint8)
_ROS_MODES = ("trinary", "scale", "raw")


# --------------------------------------------------------------------------------------------
# Dispatch


def load_map(path: StrPath, *, max_cells: int = DEFAULT_MAX_CELLS, threshold: float = 0.5,
             unknown_blocked: bool = True) -> OccupancyGrid:
    """Load a map file of any supported format, chosen by its suffix (see the module docs).

    :param max_cells: refuse maps with more cells than this (all formats).
    :param threshold: plain images only: grey level (0..1) below which a pixel is blocked.
    :param unknown_blocked: ROS maps only: whether unknown cells count as blocked.
    Options that do not apply to the file's format are checked but otherwise ignored, so one
    call can load any format.
    :raises MapFileNotFoundError: if the file does not exist.
    :raises MapFormatError: if it is malformed, a directory, or not a readable image.
    :raises MapSizeError: if the map is empty or has more than ``max_cells`` cells.
    :raises InvalidParameterError: if an option has a bad value.
    """
    _check_threshold(threshold)
    _check_flag(unknown_blocked, "unknown_blocked")
    suffix = Path(path).suffix.lower()
    if suffix == ".map":
        return load_movingai_map(path, max_cells=max_cells)
    if suffix in (".yaml", ".yml"):
        return load_ros_map(path, unknown_blocked=unknown_blocked, max_cells=max_cells)
    if suffix == ".npy":
        return load_npy_map(path, max_cells=max_cells)
    return load_image_map(path, threshold=threshold, max_cells=max_cells)


# --------------------------------------------------------------------------------------------
# Shared checks


def _existing_file(path: StrPath, what: str) -> Path:
    """``path`` as a :class:`Path`, after checking that it is an existing regular file."""
    p = Path(path)
    if not p.exists():
        raise MapFileNotFoundError(p, what)
    if p.is_dir():
        raise MapFormatError(f"is a directory, not a {what}", path=p)
    return p


def _check_max_cells(max_cells: Any) -> int:
    """``max_cells`` as an int, or :class:`InvalidParameterError` unless it is a positive integer."""
    if isinstance(max_cells, bool) or not isinstance(max_cells, Integral) or max_cells <= 0:
        raise InvalidParameterError(f"max_cells must be a positive integer, got {max_cells!r}",
                                    name="max_cells", value=max_cells)
    return int(max_cells)


def _check_threshold(threshold: Any) -> float:
    """``threshold`` as a float, or :class:`InvalidParameterError` unless it is in [0, 1]."""
    if isinstance(threshold, bool) or not isinstance(threshold, Real) or not 0.0 <= float(threshold) <= 1.0:
        raise InvalidParameterError(f"threshold must be a number from 0 to 1, got {threshold!r}",
                                    name="threshold", value=threshold)
    return float(threshold)


def _check_flag(value: Any, name: str) -> bool:
    """``value`` if it is a bool, else :class:`InvalidParameterError`."""
    if not isinstance(value, (bool, np.bool_)):
        raise InvalidParameterError(f"{name} must be True or False, got {value!r}", name=name, value=value)
    return bool(value)


def _check_size(width: int, height: int, limit: int, path: Path) -> None:
    """Refuse an empty map or one with more than ``limit`` cells, before anything is allocated."""
    if width <= 0 or height <= 0:
        raise MapSizeError(f"map is empty ({width}x{height})", width=width, height=height, limit=limit, path=path)
    if width * height > limit:
        raise MapSizeError(
            f"map of {width}x{height} = {width * height} cells exceeds the limit of {limit} cells "
            f"(pass a larger max_cells to load it)",
            width=width, height=height, limit=limit, path=path)


def _make_grid(blocked: np.ndarray, path: Path, limit: int, *, resolution: float | None = None,
               origin: tuple[float, float, float] | None = None) -> OccupancyGrid:
    """The grid of a loaded file, with ``source`` set to the file name."""
    return OccupancyGrid(blocked, resolution=resolution, origin=origin, source=str(path), max_cells=limit)


# --------------------------------------------------------------------------------------------
# MovingAI


def load_movingai_map(path: StrPath, *, max_cells: int = DEFAULT_MAX_CELLS) -> OccupancyGrid:
    """Load a MovingAI ``.map`` file (format in the module docs).

    :raises MapFileNotFoundError: if the file does not exist.
    :raises MapFormatError: for a missing or garbled header, a row of the wrong length, too
        few rows or extra rows; ``line`` is the 1-based line of the file.
    :raises MapSizeError: if the header's size is empty or exceeds ``max_cells`` (checked
        before the rows are read).
    """
    p = _existing_file(path, "map file")
    limit = _check_max_cells(max_cells)
    with open(p, "rb") as f:
        lines = enumerate(f, start=1)
        width, height, map_line = _read_movingai_header(lines, p)
        _check_size(width, height, limit, p)
        cells = _read_movingai_rows(lines, p, width, height, map_line)
    return _make_grid(~np.isin(cells, _PASSABLE), p, limit)


def _read_movingai_header(lines: Iterator[tuple[int, bytes]], path: Path) -> tuple[int, int, int]:
    """Read the header up to and including the ``map`` line: ``(width, height, map line number)``."""
    fields: dict[str, str] = {}
    line_no = 0
    for line_no, raw in lines:
        if line_no == 1:
            raw = raw.removeprefix(b"\xef\xbb\xbf")
        parts = raw.decode("latin-1").split(maxsplit=1)
        if not parts:
            continue
        key = parts[0].lower()
        if key == "map":
            if len(parts) > 1:
                raise MapFormatError(f"unexpected text after 'map': {parts[1]!r}", path=path, line=line_no)
            missing = [k for k in ("type", "height", "width") if k not in fields]
            if missing:
                raise MapFormatError(f"header lacks the {', '.join(repr(k) for k in missing)} line(s) "
                                     f"before 'map'", path=path, line=line_no)
            return int(fields["width"]), int(fields["height"]), line_no
        if key not in ("type", "height", "width"):
            raise MapFormatError(f"unexpected header line {raw.decode('latin-1').strip()!r}; a MovingAI map "
                                 f"starts with 'type ...', 'height H', 'width W', 'map'", path=path, line=line_no)
        if key in fields:
            raise MapFormatError(f"header has a second {key!r} line", path=path, line=line_no)
        if len(parts) < 2:
            raise MapFormatError(f"header line {key!r} has no value", path=path, line=line_no)
        value = parts[1].strip()
        if key != "type" and not (value.isascii() and value.isdigit()):
            raise MapFormatError(f"bad {key} {value!r}: expected a whole number of cells", path=path, line=line_no)
        fields[key] = value
    if line_no == 0:
        raise MapFormatError("file is empty; expected a MovingAI header ('type octile', 'height H', "
                             "'width W', 'map')", path=path, line=1)
    raise MapFormatError("file ends before the 'map' line that closes the header", path=path, line=line_no + 1)


def _read_movingai_rows(lines: Iterator[tuple[int, bytes]], path: Path, width: int, height: int,
                        map_line: int) -> np.ndarray:
    """Read the ``height`` rows after the ``map`` line into a ``(height, width)`` uint8 array.
    Messages number the rows from 0, like the ``y`` coordinate."""
    cells = np.empty((height, width), dtype=np.uint8)
    y = 0
    last_line = map_line
    for last_line, raw in lines:
        row = raw.rstrip(b"\r\n")
        if y < height:
            if len(row) != width:
                if not row.strip() and all(not rest.strip() for _, rest in lines):
                    break
                raise MapFormatError(f"row {y} has {len(row)} characters, header says width {width}",
                                     path=path, line=last_line)
            cells[y] = np.frombuffer(row, dtype=np.uint8)
            y += 1
        elif row.strip():
            raise MapFormatError(f"extra row after the {height} rows that the header gives (height {height})",
                                 path=path, line=last_line)
    if y < height:
        raise MapFormatError(f"file ends after {y} of {height} rows", path=path, line=map_line + y + 1)
    return cells


def write_movingai_map(grid: OccupancyGrid | np.ndarray, path: StrPath) -> None:
    """Write a grid (or a 2-D bool array, ``True`` = blocked) as a MovingAI ``.map`` file:
    ``type octile``, ``height H``, ``width W``, ``map``, then the rows, ``.`` free and ``@``
    blocked, with ``\\n`` line endings."""
    blocked = grid.blocked if isinstance(grid, OccupancyGrid) else np.asarray(grid)
    if blocked.ndim != 2:
        raise MapFormatError(f"expected a 2-D array, got shape {blocked.shape}", path=path)
    height, width = blocked.shape
    chars = np.where(blocked != 0, ord("@"), ord(".")).astype(np.uint8)
    rows = np.concatenate([chars, np.full((height, 1), ord("\n"), dtype=np.uint8)], axis=1)
    header = f"type octile\nheight {height}\nwidth {width}\nmap\n".encode("ascii")
    Path(path).write_bytes(header + rows.tobytes())


# --------------------------------------------------------------------------------------------
# Images


def load_image_map(path: StrPath, *, threshold: float = 0.5, max_cells: int = DEFAULT_MAX_CELLS) -> OccupancyGrid:
    """Load a plain image (PNG, PGM, BMP, ... anything Pillow reads): a pixel whose grey level
    ``v`` has ``v / 255 < threshold`` is blocked (dark = blocked). Image row 0 is grid row 0.

    :raises MapFileNotFoundError: if the file does not exist.
    :raises MapFormatError: if Pillow cannot read it (or refuses it as a decompression bomb).
    :raises MapSizeError: if the image is empty or has more than ``max_cells`` pixels
        (checked from the image header, before decoding).
    """
    p = _existing_file(path, "map file")
    limit = _check_max_cells(max_cells)
    level = _check_threshold(threshold)
    grey = _read_grey(p, limit, average=False)
    return _make_grid(grey / 255.0 < level, p, limit)


def _read_grey(path: Path, limit: int, *, average: bool) -> np.ndarray:
    """The image's grey levels as a float ``(height, width)`` array in 0..255, after checking
    its size from the header. ``average``: mean of the colour channels (ROS ``map_server``)
    instead of Pillow's luma conversion."""
    try:
        with warnings.catch_warnings():
            # The max_cells check below replaces Pillow's own (lower) warning limit.
            warnings.simplefilter("ignore", Image.DecompressionBombWarning)
            with Image.open(path) as image:
                width, height = image.size
                _check_size(width, height, limit, path)
                return _grey_levels(image, average=average, path=path)
    except MultigoalError:
        raise
    except Image.DecompressionBombError as exc:
        raise MapFormatError(f"Pillow refuses to open the image as a possible decompression bomb ({exc})",
                             path=path) from None
    except UnidentifiedImageError:
        known = path.suffix.lower() in Image.registered_extensions()
        raise MapFormatError("Pillow cannot read it as an image" if known else
                             "not a map file: its suffix is not .map, .yaml, .yml or .npy, and Pillow cannot "
                             "read it as an image", path=path) from None
    except (OSError, ValueError, SyntaxError, EOFError) as exc:
        raise MapFormatError(f"cannot decode the image: {exc}", path=path) from None


def _grey_levels(image: Image.Image, *, average: bool, path: Path) -> np.ndarray:
    """Grey levels 0..255 (float) of an opened image."""
    mode = image.mode
    if mode == "I" or mode.startswith("I;16"):
        return np.clip(np.asarray(image, dtype=np.float64), 0, 65535) / 257.0
    if mode == "F":
        raise MapFormatError("floating-point images are not supported; use an 8- or 16-bit image or .npy",
                             path=path)
    if average and mode not in ("1", "L"):
        rgba = np.asarray(image.convert("RGBA"), dtype=np.float64)
        return rgba[:, :, :3].mean(axis=2)
    return np.asarray(image.convert("L"), dtype=np.float64)


# --------------------------------------------------------------------------------------------
# ROS map_server


@dataclass(frozen=True)
class _RosMeta:
    """The checked fields of a ROS ``map_server`` YAML file."""

    image: Path
    resolution: float
    origin: tuple[float, float, float]
    negate: bool
    occupied_thresh: float
    free_thresh: float
    mode: str


def load_ros_map(path: StrPath, *, unknown_blocked: bool = True, max_cells: int = DEFAULT_MAX_CELLS) -> OccupancyGrid:
    """Load a ROS ``map_server`` map: the YAML file and the image it names (rules in the
    module docs). The grid keeps ``resolution`` and ``origin``; its ``source`` is the YAML file.

    :raises MapFileNotFoundError: if the YAML file or its image does not exist.
    :raises MapFormatError: for unparsable YAML (with ``line``) or a missing or bad field
        (with ``field``), or an unreadable image.
    :raises MapSizeError: if the image is empty or has more than ``max_cells`` pixels.
    """
    p = _existing_file(path, "map YAML file")
    limit = _check_max_cells(max_cells)
    unknown_blocked = _check_flag(unknown_blocked, "unknown_blocked")
    meta = _read_ros_yaml(p)
    if not meta.image.exists():
        raise MapFileNotFoundError(meta.image, f"map image named by {p}")
    if meta.image.is_dir():
        raise MapFormatError(f"the image named by {p} is a directory", path=meta.image)
    grey = _read_grey(meta.image, limit, average=True)
    occupied, free = _ros_classify(grey, meta)
    blocked = ~free if unknown_blocked else occupied
    return _make_grid(blocked, p, limit, resolution=meta.resolution, origin=meta.origin)


def _ros_classify(grey: np.ndarray, meta: _RosMeta) -> tuple[np.ndarray, np.ndarray]:
    """``(occupied, free)`` bool arrays of the pixels; neither = unknown."""
    if meta.mode == "raw":
        value = np.rint(grey)
        known = value <= 100
        p = np.where(known, value, 0.0) / 100.0
        return known & (p > meta.occupied_thresh), known & (p < meta.free_thresh)
    p = grey / 255.0 if meta.negate else (255.0 - grey) / 255.0
    occupied = p > meta.occupied_thresh
    return occupied, ~occupied & (p < meta.free_thresh)


def _read_ros_yaml(path: Path) -> _RosMeta:
    """Parse and check the YAML file of a ROS map."""
    try:
        text = path.read_bytes().decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise MapFormatError(f"not UTF-8 text: {exc}", path=path) from None
    try:
        doc = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        problem = getattr(exc, "problem", None) or str(exc)
        raise MapFormatError(f"not valid YAML: {problem}", path=path,
                             line=mark.line + 1 if mark is not None else None) from None
    if not isinstance(doc, dict):
        raise MapFormatError("expected a YAML mapping with the fields 'image', 'resolution', 'origin', ...",
                             path=path)
    image = doc.get("image")
    if image is None:
        raise MapFormatError("missing required field", path=path, field="image")
    if not isinstance(image, str) or not image.strip():
        raise MapFormatError(f"expected a file name, got {image!r}", path=path, field="image")
    image_path = Path(image.strip())
    if not image_path.is_absolute():
        image_path = path.parent / image_path
    occupied = _ros_number(doc, "occupied_thresh", path, default=0.65)
    free = _ros_number(doc, "free_thresh", path, default=0.196)
    for key, value in (("occupied_thresh", occupied), ("free_thresh", free)):
        if not 0.0 <= value <= 1.0:
            raise MapFormatError(f"must be from 0 to 1, got {value}", path=path, field=key)
    if free > occupied:
        raise MapFormatError(f"free_thresh {free} exceeds occupied_thresh {occupied}", path=path,
                             field="free_thresh")
    resolution = _ros_number(doc, "resolution", path)
    if resolution <= 0:
        raise MapFormatError(f"must be a positive number of metres per cell, got {resolution}", path=path,
                             field="resolution")
    return _RosMeta(image=image_path, resolution=resolution, origin=_ros_origin(doc, path),
                    negate=_ros_negate(doc, path), occupied_thresh=occupied, free_thresh=free,
                    mode=_ros_mode(doc, path))


def _as_float(value: Any) -> float | None:
    """A finite float from a YAML number (or a numeric string such as ``5e-2``, which YAML 1.1
    reads as a string), else ``None``."""
    if isinstance(value, bool):
        return None
    if isinstance(value, (int, float)):
        number = float(value)
    elif isinstance(value, str):
        try:
            number = float(value)
        except ValueError:
            return None
    else:
        return None
    return number if math.isfinite(number) else None


def _ros_number(doc: dict[Any, Any], key: str, path: Path, default: float | None = None) -> float:
    """A numeric field; required when ``default`` is ``None``."""
    if doc.get(key) is None:
        if default is None:
            raise MapFormatError("missing required field", path=path, field=key)
        return default
    number = _as_float(doc[key])
    if number is None:
        raise MapFormatError(f"expected a number, got {doc[key]!r}", path=path, field=key)
    return number


def _ros_origin(doc: dict[Any, Any], path: Path) -> tuple[float, float, float]:
    """The ``origin`` field: ``[x, y, yaw]``, default zeros."""
    value = doc.get("origin")
    if value is None:
        return (0.0, 0.0, 0.0)
    numbers = [_as_float(v) for v in value] if isinstance(value, list) else []
    if len(numbers) != 3 or any(v is None for v in numbers):
        raise MapFormatError(f"expected [x, y, yaw] (3 numbers), got {value!r}", path=path, field="origin")
    return (numbers[0], numbers[1], numbers[2])  # type: ignore[return-value]


def _ros_negate(doc: dict[Any, Any], path: Path) -> bool:
    """The ``negate`` field: 0/1 (or false/true), default 0."""
    value = doc.get("negate", 0)
    if value in (0, 1) and not isinstance(value, float):
        return bool(value)
    raise MapFormatError(f"expected 0 or 1, got {value!r}", path=path, field="negate")


def _ros_mode(doc: dict[Any, Any], path: Path) -> str:
    """The ``mode`` field: ``trinary`` (default), ``scale`` or ``raw``."""
    value = doc.get("mode")
    if value is None:
        return "trinary"
    if isinstance(value, str) and value.strip().lower() in _ROS_MODES:
        return value.strip().lower()
    raise MapFormatError(f"unknown mode {value!r} (choose from {', '.join(_ROS_MODES)})", path=path, field="mode")


# --------------------------------------------------------------------------------------------
# NumPy


def load_npy_map(path: StrPath, *, max_cells: int = DEFAULT_MAX_CELLS) -> OccupancyGrid:
    """Load a ``.npy`` array: 2-D, bool or numeric, non-zero = blocked (``allow_pickle=False``).

    :raises MapFileNotFoundError: if the file does not exist.
    :raises MapFormatError: if it is not a ``.npy`` file, not 2-D, not bool/numeric, or holds NaN.
    :raises MapSizeError: if the array is empty or larger than ``max_cells`` (checked from the
        file header, before the data is read).
    """
    p = _existing_file(path, "map file")
    limit = _check_max_cells(max_cells)
    shape, dtype = _npy_header(p)
    if len(shape) != 2:
        raise MapFormatError(f"expected a 2-D array (height, width), got shape {shape}", path=p)
    if dtype.kind not in "biuf":
        raise MapFormatError(f"expected a bool or numeric array, got dtype {dtype}", path=p)
    _check_size(int(shape[1]), int(shape[0]), limit, p)
    try:
        array = np.load(p, allow_pickle=False)
    except (OSError, ValueError, EOFError) as exc:
        raise MapFormatError(f"cannot read the array: {exc}", path=p) from None
    return _make_grid(array, p, limit)


def _npy_header(path: Path) -> tuple[tuple[int, ...], np.dtype[Any]]:
    """Shape and dtype from a ``.npy`` file's header, without reading the data."""
    with open(path, "rb") as f:
        try:
            version = np.lib.format.read_magic(f)
            if version == (1, 0):
                shape, _, dtype = np.lib.format.read_array_header_1_0(f)
            elif version == (2, 0):
                shape, _, dtype = np.lib.format.read_array_header_2_0(f)
            else:
                raise ValueError(f"unsupported .npy format version {version[0]}.{version[1]}")
        except (ValueError, OSError, EOFError, SyntaxError) as exc:
            raise MapFormatError(f"not a readable .npy file: {exc}", path=path) from None
    return tuple(shape), dtype
