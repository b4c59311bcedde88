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
raises :class:`~multigoal.exceptions.MapSizeError` if the map is larger or empty. It also checks,
before allocating the grid, that the file holds at least the data its header declares (a 50-byte
file whose header claims 100000 x 100000 cells is refused as malformed, whatever ``max_cells``
allows), and refuses files above ``max_bytes`` (default 1 GiB) with
:class:`~multigoal.exceptions.MapLimitError`; the ROS YAML file has its own ``max_yaml_bytes``
(default 64 KiB) and may not use YAML anchors or aliases. All limits: ``docs/limits.md``. A map
path must name a regular file (not a directory, pipe or device: its size must be known before
reading). A missing file raises :class:`~multigoal.exceptions.MapFileNotFoundError`; a malformed
one :class:`~multigoal.exceptions.MapFormatError`, naming the file and the line or field; running
out of memory while building a grid that the limits allow, :class:`~multigoal.exceptions.MapSizeError`.
The returned grid's ``source`` is ``str(path)``.
"""

from __future__ import annotations

import math
import os
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from numbers import Integral, Real
from os import PathLike
from pathlib import Path
from typing import IO, TYPE_CHECKING, Any, TypeVar

import numpy as np
import yaml
from PIL import Image, UnidentifiedImageError

from .. import _core
from ..exceptions import (InternalError, InvalidParameterError, MapFileNotFoundError, MapFormatError, MapLimitError,
                          MapSizeError, MultigoalError)
from ._files import check_byte_limit, check_positive_limit, describe, one_line, read_limited, replacing
from .limits import DEFAULT_LIMITS

if TYPE_CHECKING:  # for annotations only: this module builds grids through _grid_type (see there)
    from ..grid import OccupancyGrid

__all__ = [
    "load_image_map",
    "load_map",
    "load_movingai_map",
    "load_npy_map",
    "load_ros_map",
    "register_grid_type",
    "write_movingai_map",
]

#: Default limit on the cells of a map (the same as :data:`multigoal.grid.DEFAULT_MAX_CELLS`).
DEFAULT_MAX_CELLS: int = _core.DEFAULT_MAX_CELLS

#: The class of the grids the loaders return. :mod:`multigoal.grid` depends on this module (for
#: ``OccupancyGrid.load``) and registers :class:`~multigoal.grid.OccupancyGrid` here once it is
#: defined, so this module needs no import of it and the two form no import cycle. Importing any
#: part of the package imports ``multigoal.grid`` first, so the class is always registered.
_grid_type: type[OccupancyGrid] | None = None


def register_grid_type(grid_type: type[OccupancyGrid]) -> None:
    """Set the class the loaders build (done by :mod:`multigoal.grid`; not for users)."""
    global _grid_type  # noqa: PLW0603 -- the one registration point, set once at import
    _grid_type = grid_type

StrPath = str | PathLike[str]
_T = TypeVar("_T")

#: Bytes of a MovingAI row that are passable.
_PASSABLE = np.frombuffer(b".GS", dtype=np.uint8)
_ROS_MODES = ("trinary", "scale", "raw")
#: Digits of a width or height in a header: more is no map that fits in any memory (and the
#: product of two numbers of thousands of digits cannot even be printed by Python).
_MAX_SIZE_DIGITS = 12
#: Bytes read at a time where only blankness matters (the tail of a MovingAI file).
_CHUNK = 1 << 20
#: Deflate (PNG's compression) expands at most about 1032:1, so a PNG's compressed image data
#: is at least its raw scanlines / 1032 bytes long.
_DEFLATE_MAX_RATIO = 1032


# --------------------------------------------------------------------------------------------
# Dispatch


def load_map(path: StrPath, *, max_cells: int = DEFAULT_MAX_CELLS, threshold: float = 0.5,
             unknown_blocked: bool = True, max_bytes: int = DEFAULT_LIMITS.map_bytes,
             max_yaml_bytes: int = DEFAULT_LIMITS.yaml_bytes) -> OccupancyGrid:
    """Load a map file of any supported format, chosen by its suffix (see the module docs).

    :param max_cells: refuse maps with more cells than this (all formats).
    :param threshold: plain images only: grey level (0..1) below which a pixel is blocked.
    :param unknown_blocked: ROS maps only: whether unknown cells count as blocked.
    :param max_bytes: refuse map files (for ROS maps: the image) larger than this many bytes.
    :param max_yaml_bytes: ROS maps only: refuse YAML files larger than this many bytes.
    Options that do not apply to the file's format are checked but otherwise ignored, so one
    call can load any format.
    :raises MapFileNotFoundError: if the file does not exist.
    :raises MapFormatError: if it is malformed, not a regular file, or not a readable image.
    :raises MapSizeError: if the map is empty or has more than ``max_cells`` cells.
    :raises MapLimitError: if a file is larger than ``max_bytes`` / ``max_yaml_bytes``.
    :raises InvalidParameterError: if an option has a bad value.
    """
    _check_threshold(threshold)
    _check_flag(unknown_blocked, "unknown_blocked")
    check_positive_limit(max_bytes, "max_bytes")
    check_positive_limit(max_yaml_bytes, "max_yaml_bytes")
    suffix = Path(path).suffix.lower()
    if suffix == ".map":
        return load_movingai_map(path, max_cells=max_cells, max_bytes=max_bytes)
    if suffix in (".yaml", ".yml"):
        return load_ros_map(path, unknown_blocked=unknown_blocked, max_cells=max_cells, max_bytes=max_bytes,
                            max_yaml_bytes=max_yaml_bytes)
    if suffix == ".npy":
        return load_npy_map(path, max_cells=max_cells, max_bytes=max_bytes)
    return load_image_map(path, threshold=threshold, max_cells=max_cells, max_bytes=max_bytes)


# --------------------------------------------------------------------------------------------
# Shared checks


def _existing_file(path: StrPath, what: str, *, field: str | None = None, named_by: Path | None = None) -> Path:
    """``path`` as a :class:`Path`, after checking that it is an existing regular file.
    ``named_by``: the file whose field ``field`` gave the name (messages name it)."""
    p = Path(path)
    try:
        exists, is_dir, is_file = p.exists(), p.is_dir(), p.is_file()
    except (OSError, ValueError) as exc:  # a name too long for the file system, a NUL byte, ...
        problem = exc.strerror if isinstance(exc, OSError) and exc.strerror else one_line(str(exc))
        raise MapFormatError(f"cannot use the file name {describe(str(p))}: {problem}",
                             path=named_by or p, field=field) from None
    if not exists:
        raise MapFileNotFoundError(p, what if named_by is None else f"{what} named by {named_by}")
    if is_dir:
        raise MapFormatError(f"is a directory, not a {what}" if named_by is None else
                             f"the {what} it names is a directory: {p}", path=named_by or p, field=field)
    if not is_file:
        raise MapFormatError(f"is not a regular file (a pipe or device?); a {what} must be a file whose size is known "
                             f"before it is read", path=p)
    return p


def _limit_error(message: str, **kwargs: Any) -> MapLimitError:
    """The map formats' limit error, for the helpers of :mod:`._files`."""
    return MapLimitError(message, **kwargs)


def _file_size(f: IO[bytes], limit: int, path: Path) -> int:
    """The size of an open file, refused above ``limit`` bytes."""
    size = os.fstat(f.fileno()).st_size
    check_byte_limit(size, limit, path, _limit_error)
    return size


def _check_max_cells(max_cells: Any) -> int:
    """``max_cells`` as an int, or :class:`InvalidParameterError` unless it is a positive integer."""
    if isinstance(max_cells, bool) or not isinstance(max_cells, Integral) or max_cells <= 0:
        raise InvalidParameterError(f"max_cells must be a positive integer, got {describe(max_cells)}",
                                    name="max_cells", value=max_cells)
    return int(max_cells)


def _check_threshold(threshold: Any) -> float:
    """``threshold`` as a float, or :class:`InvalidParameterError` unless it is in [0, 1]."""
    if isinstance(threshold, bool) or not isinstance(threshold, Real) or not 0.0 <= float(threshold) <= 1.0:
        raise InvalidParameterError(f"threshold must be a number from 0 to 1, got {describe(threshold)}",
                                    name="threshold", value=threshold)
    return float(threshold)


def _check_flag(value: Any, name: str) -> bool:
    """``value`` if it is a bool, else :class:`InvalidParameterError`."""
    if not isinstance(value, (bool, np.bool_)):
        raise InvalidParameterError(f"{name} must be True or False, got {describe(value)}", name=name, value=value)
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


def _check_data(available: int, needed: int, width: int, height: int, path: Path, what: str) -> None:
    """Refuse a file whose header declares more cells than the rest of the file can hold: the
    header alone must not make the loader allocate the grid."""
    if available < needed:
        raise MapFormatError(f"the header declares {width}x{height} cells, which need at least {needed} bytes of "
                             f"{what}, but the file holds only {max(available, 0)}", path=path)


def _guard_memory(make: Callable[[], _T], width: int, height: int, limit: int, path: Path) -> _T:
    """``make()``, with running out of memory reported as a :class:`MapSizeError`: the limits
    allow a grid that this machine cannot hold."""
    try:
        return make()
    except MemoryError:
        raise MapSizeError(f"not enough memory to load a map of {width}x{height} = {width * height} cells "
                           f"(within max_cells {limit})", width=width, height=height, limit=limit,
                           path=path) from None


def _make_grid(blocked: np.ndarray, path: Path, limit: int, *, resolution: float | None = None,
               origin: tuple[float, float, float] | None = None) -> OccupancyGrid:
    """The grid of a loaded file, with ``source`` set to the file name."""
    height, width = blocked.shape
    grid_type = _grid_type
    if grid_type is None:  # multigoal.grid registers itself when imported, before any loader can run
        raise InternalError("internal error: no grid type registered with multigoal.io.maps")
    return _guard_memory(lambda: grid_type(blocked, resolution=resolution, origin=origin, source=str(path),
                                               max_cells=limit), width, height, limit, path)


# --------------------------------------------------------------------------------------------
# MovingAI


def load_movingai_map(path: StrPath, *, max_cells: int = DEFAULT_MAX_CELLS,
                      max_bytes: int = DEFAULT_LIMITS.map_bytes) -> OccupancyGrid:
    """Load a MovingAI ``.map`` file (format in the module docs).

    :raises MapFileNotFoundError: if the file does not exist.
    :raises MapFormatError: for a missing or garbled header, a row of the wrong length, too
        few rows or extra rows; ``line`` is the 1-based line of the file.
    :raises MapSizeError: if the header's size is empty or exceeds ``max_cells`` (checked
        before the rows are read).
    :raises MapLimitError: if the file is larger than ``max_bytes``, or a header line longer
        than 4096 bytes.
    """
    p = _existing_file(path, "map file")
    limit = _check_max_cells(max_cells)
    byte_limit = check_positive_limit(max_bytes, "max_bytes")
    with open(p, "rb") as f:
        size = _file_size(f, byte_limit, p)
        width, height, map_line, offset = _read_movingai_header(f, p)
        _check_size(width, height, limit, p)
        # Rows of exactly `width` bytes, separated by line ends: anything shorter cannot be the map.
        if size - offset < width * height + height - 1:
            # The row reader names the first short or missing row; nothing is allocated.
            _read_movingai_rows(f, p, width, height, map_line, None)
            _check_data(size - offset, width * height + height - 1, width, height, p, "rows")
        cells = _guard_memory(lambda: np.empty((height, width), dtype=np.uint8), width, height, limit, p)
        _read_movingai_rows(f, p, width, height, map_line, cells)
    blocked = _guard_memory(lambda: ~np.isin(cells, _PASSABLE), width, height, limit, p)
    return _make_grid(blocked, p, limit)


def _read_movingai_header(f: IO[bytes], path: Path) -> tuple[int, int, int, int]:
    """Read the header up to and including the ``map`` line: ``(width, height, map line number,
    bytes read)``. Header lines are read at most 4096 bytes at a time, so a file of one huge
    line is refused without reading it."""
    cap = DEFAULT_LIMITS.movingai_header_line_bytes
    fields: dict[str, str] = {}
    line_no = offset = 0
    while raw := f.readline(cap + 1):
        line_no += 1
        offset += len(raw)
        if len(raw) > cap:
            raise MapLimitError(f"header line longer than {cap} bytes; a MovingAI map starts with 'type ...', "
                                f"'height H', 'width W', 'map'", path=path, line=line_no, limit=cap, option=None,
                                what="header line bytes")
        if line_no == 1:
            raw = raw.removeprefix(b"\xef\xbb\xbf")
        parts = raw.decode("latin-1").split(maxsplit=1)
        if not parts:
            continue
        key = parts[0].lower()
        if key == "map":
            if len(parts) > 1:
                raise MapFormatError(f"unexpected text after 'map': {describe(parts[1])}", path=path, line=line_no)
            missing = [k for k in ("type", "height", "width") if k not in fields]
            if missing:
                raise MapFormatError(f"header lacks the {', '.join(repr(k) for k in missing)} line(s) "
                                     f"before 'map'", path=path, line=line_no)
            return int(fields["width"]), int(fields["height"]), line_no, offset
        _header_field(key, parts, raw, fields, path, line_no)
    if line_no == 0:
        raise MapFormatError("file is empty; expected a MovingAI header ('type octile', 'height H', "
                             "'width W', 'map')", path=path, line=1)
    raise MapFormatError("file ends before the 'map' line that closes the header", path=path, line=line_no + 1)


def _header_field(key: str, parts: list[str], raw: bytes, fields: dict[str, str], path: Path, line_no: int) -> None:
    """Check one ``type``/``height``/``width`` header line and store its value in ``fields``."""
    if key not in ("type", "height", "width"):
        raise MapFormatError(f"unexpected header line {describe(raw.decode('latin-1').strip())}; a MovingAI map "
                             f"starts with 'type ...', 'height H', 'width W', 'map'", path=path, line=line_no)
    if key in fields:
        raise MapFormatError(f"header has a second {key!r} line", path=path, line=line_no)
    if len(parts) < 2:
        raise MapFormatError(f"header line {key!r} has no value", path=path, line=line_no)
    value = parts[1].strip()
    if key != "type" and not (value.isascii() and value.isdigit()):
        raise MapFormatError(f"bad {key} {describe(value)}: expected a whole number of cells", path=path, line=line_no)
    if key != "type" and len(value.lstrip("0")) > _MAX_SIZE_DIGITS:
        raise MapFormatError(f"bad {key} {describe(value)}: more than {_MAX_SIZE_DIGITS} digits, larger than any "
                             f"map", path=path, line=line_no)
    fields[key] = value


def _read_movingai_rows(f: IO[bytes], path: Path, width: int, height: int, map_line: int,
                        cells: np.ndarray | None) -> None:
    """Read and check the ``height`` rows after the ``map`` line, storing them into the
    ``(height, width)`` array ``cells`` (``None``: check only). Each read stops a little past
    ``width`` bytes, so one overlong line is never held in memory. Messages number the rows
    from 0, like the ``y`` coordinate."""
    cap = width + 2  # a row and its CRLF
    for y in range(height):
        line_no = map_line + y + 1
        raw = f.readline(cap + 1)
        row = raw.rstrip(b"\r\n")
        if len(row) == width and raw:
            if cells is not None:
                cells[y] = np.frombuffer(row, dtype=np.uint8)
            continue
        if not row.strip() and _rest_is_blank(f):
            raise MapFormatError(f"file ends after {y} of {height} rows", path=path, line=line_no)
        count = f"more than {cap}" if len(raw) > cap and not raw.endswith(b"\n") else str(len(row))
        raise MapFormatError(f"row {y} has {count} characters, header says width {width}", path=path, line=line_no)
    line_no = map_line + height + 1
    while raw := f.readline(_CHUNK):
        if raw.strip():
            raise MapFormatError(f"extra row after the {height} rows that the header gives (height {height})",
                                 path=path, line=line_no)
        line_no += raw.endswith(b"\n")


def _rest_is_blank(f: IO[bytes]) -> bool:
    """Whether the rest of the file is whitespace only (read in chunks)."""
    while chunk := f.read(_CHUNK):
        if chunk.strip():
            return False
    return True


def write_movingai_map(grid: OccupancyGrid | np.ndarray, path: StrPath) -> None:
    """Write a grid (or a 2-D bool array, ``True`` = blocked) as a MovingAI ``.map`` file:
    ``type octile``, ``height H``, ``width W``, ``map``, then the rows, ``.`` free and ``@``
    blocked, with ``\\n`` line endings. The file is written in one step (a temporary file renamed
    into place)."""
    blocked = np.asarray(getattr(grid, "blocked", grid))
    if blocked.ndim != 2:
        raise MapFormatError(f"expected a 2-D array, got shape {blocked.shape}", path=path)
    height, width = blocked.shape
    chars = np.where(blocked != 0, ord("@"), ord(".")).astype(np.uint8)
    rows = np.concatenate([chars, np.full((height, 1), ord("\n"), dtype=np.uint8)], axis=1)
    header = f"type octile\nheight {height}\nwidth {width}\nmap\n".encode("ascii")
    with replacing(path) as temp:
        temp.write_bytes(header + rows.tobytes())


# --------------------------------------------------------------------------------------------
# Images


def load_image_map(path: StrPath, *, threshold: float = 0.5, max_cells: int = DEFAULT_MAX_CELLS,
                   max_bytes: int = DEFAULT_LIMITS.map_bytes) -> OccupancyGrid:
    """Load a plain image (PNG, PGM, BMP, ... anything Pillow reads): a pixel whose grey level
    ``v`` has ``v / 255 < threshold`` is blocked (dark = blocked). Image row 0 is grid row 0.

    :raises MapFileNotFoundError: if the file does not exist.
    :raises MapFormatError: if Pillow cannot read it (or refuses it as a decompression bomb), or
        the file is shorter than the pixel data its header declares.
    :raises MapSizeError: if the image is empty or has more than ``max_cells`` pixels
        (checked from the image header, before decoding).
    :raises MapLimitError: if the file is larger than ``max_bytes``.
    """
    p = _existing_file(path, "map file")
    limit = _check_max_cells(max_cells)
    level = _check_threshold(threshold)
    byte_limit = check_positive_limit(max_bytes, "max_bytes")
    grey = _read_grey(p, limit, byte_limit, average=False)
    height, width = grey.shape
    return _make_grid(_guard_memory(lambda: grey / 255.0 < level, width, height, limit, p), p, limit)


def _read_grey(path: Path, limit: int, byte_limit: int, *, average: bool) -> np.ndarray:
    """The image's grey levels as a float ``(height, width)`` array in 0..255, after checking its
    size and its amount of data from the header. ``average``: mean of the colour channels (ROS
    ``map_server``) instead of Pillow's luma conversion."""
    with open(path, "rb") as f:
        size = _file_size(f, byte_limit, path)
        with warnings.catch_warnings():
            # The max_cells check replaces Pillow's own (lower) warning limit; its other warnings
            # (odd EXIF data, ...) do not change the pixels.
            warnings.simplefilter("ignore")
            image = _pillow(lambda: Image.open(f), path)
            width, height = image.size
            _check_size(width, height, limit, path)
            _check_image_data(image, size, path)
            pixels = _guard_memory(lambda: _pillow(lambda: _image_pixels(image, average=average, path=path), path),
                                   width, height, limit, path)
    return _guard_memory(lambda: _grey_levels(pixels), width, height, limit, path)


def _pillow(call: Callable[[], _T], path: Path) -> _T:
    """``call()`` into Pillow, with its failures on a malformed file as :class:`MapFormatError`.
    Pillow's format plugins raise many exception types for broken files (``OSError``,
    ``SyntaxError``, ``struct.error``, ``IndexError``, ...), so every one but ours and
    running out of memory means "cannot decode"."""
    try:
        return call()
    except (MultigoalError, MemoryError):
        raise
    except Image.DecompressionBombError as exc:
        raise MapFormatError("Pillow refuses to open the image as a possible decompression bomb "
                             f"({one_line(str(exc))})", path=path) from None
    except UnidentifiedImageError:
        known = path.suffix.lower() in Image.registered_extensions()
        raise MapFormatError("Pillow cannot read it as an image" if known else
                             "not a map file: its suffix is not .map, .yaml, .yml or .npy, and Pillow cannot "
                             "read it as an image", path=path) from None
    except Exception as exc:  # noqa: BLE001 -- see the docstring
        raise MapFormatError(f"cannot decode the image: {one_line(str(exc) or type(exc).__name__)}",
                             path=path) from None


def _check_image_data(image: Image.Image, file_size: int, path: Path) -> None:
    """Refuse an image whose header declares more pixels than the file's data can hold, before
    Pillow allocates them. Every pixel takes at least one bit: uncompressed data needs
    ``ceil(width / 8)`` bytes per row, PNG's deflated rows at least 1/1032 of that, plain
    (text) PNM a character per pixel. Other encodings are left to Pillow and ``max_cells``."""
    tiles = getattr(image, "tile", None) or []
    if len(tiles) != 1 or len(tiles[0]) < 3:
        return
    codec, extents, offset = tiles[0][0], tiles[0][1], tiles[0][2]
    # Plugins fill in tiles differently (extents may be None); check only the usual shape.
    if not (isinstance(extents, tuple) and len(extents) == 4 and all(isinstance(v, int) for v in extents)
            and isinstance(offset, int)):
        return
    width, height = extents[2] - extents[0], extents[3] - extents[1]
    if width <= 0 or height <= 0:
        return
    packed = height * ((width + 7) // 8)
    needed = {"raw": packed, "zip": (packed + height) // _DEFLATE_MAX_RATIO, "ppm_plain": width * height}.get(codec)
    if needed is not None:
        _check_data(file_size - offset, needed, width, height, path, "image data")


def _image_pixels(image: Image.Image, *, average: bool, path: Path) -> np.ndarray:
    """The decoded pixels of an opened image in one of the modes :func:`_grey_levels` reads:
    16/32-bit integer grey, 8-bit ``RGBA`` (for averaging) or 8-bit ``L``."""
    image.load()
    mode = image.mode
    if mode == "F":
        raise MapFormatError("floating-point images are not supported; use an 8- or 16-bit image or .npy",
                             path=path)
    if mode == "I" or mode.startswith("I;16"):
        return np.asarray(image)
    if average and mode not in ("1", "L"):
        return np.asarray(image.convert("RGBA"))
    return np.asarray(image.convert("L"))


def _grey_levels(pixels: np.ndarray) -> np.ndarray:
    """Grey levels 0..255 (float) of the pixels of :func:`_image_pixels`."""
    if pixels.ndim == 3:  # RGBA: the mean of the colour channels, alpha left out
        grey: np.ndarray = pixels[:, :, :3].sum(axis=2, dtype=np.uint16) / 3.0
        return grey
    if pixels.dtype != np.uint8:  # 16/32-bit grey
        return np.clip(pixels.astype(np.float64), 0, 65535) / 257.0
    return pixels.astype(np.float64)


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


def load_ros_map(path: StrPath, *, unknown_blocked: bool = True, max_cells: int = DEFAULT_MAX_CELLS,
                 max_bytes: int = DEFAULT_LIMITS.map_bytes,
                 max_yaml_bytes: int = DEFAULT_LIMITS.yaml_bytes) -> OccupancyGrid:
    """Load a ROS ``map_server`` map: the YAML file and the image it names (rules in the
    module docs). The grid keeps ``resolution`` and ``origin``; its ``source`` is the YAML file.

    :param max_bytes: refuse images larger than this many bytes.
    :param max_yaml_bytes: refuse YAML files larger than this many bytes.
    :raises MapFileNotFoundError: if the YAML file or its image does not exist.
    :raises MapFormatError: for unparsable YAML (with ``line``), YAML anchors or aliases, a
        missing or bad field (with ``field``), or an unreadable image.
    :raises MapSizeError: if the image is empty or has more than ``max_cells`` pixels.
    :raises MapLimitError: if the YAML file or the image is larger than its byte limit, or the
        YAML is nested deeper than a map file can be.
    """
    p = _existing_file(path, "map YAML file")
    limit = _check_max_cells(max_cells)
    unknown_blocked = _check_flag(unknown_blocked, "unknown_blocked")
    byte_limit = check_positive_limit(max_bytes, "max_bytes")
    meta = _read_ros_yaml(p, check_positive_limit(max_yaml_bytes, "max_yaml_bytes"))
    image = _existing_file(meta.image, "map image", field="image", named_by=p)
    grey = _read_grey(image, limit, byte_limit, average=True)
    height, width = grey.shape
    occupied, free = _guard_memory(lambda: _ros_classify(grey, meta), width, height, limit, image)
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


class _RefusedYaml(yaml.YAMLError):
    """YAML that :class:`_MapYamlLoader` refuses to compose; ``limit`` is set for a nesting limit."""

    def __init__(self, problem: str, mark: Any, limit: int | None = None):
        super().__init__(problem)
        self.problem, self.problem_mark, self.limit = problem, mark, limit


class _MapYamlLoader(yaml.SafeLoader):
    """PyYAML's safe loader without anchors and aliases, and with a limit on the nesting of
    mappings and sequences (``{image: m.pgm, origin: [0, 0, 0]}`` is 2 deep).

    A few hundred bytes of nested aliases (``&a [x, x, ...]``, ``&b [*a, *a, ...]``, ...) expand
    to 10^9 items when the document is built or printed (the "billion laughs"); a map YAML needs
    neither aliases nor nesting deeper than a list inside a mapping, so both are refused while
    the document is composed, before anything is expanded. PyYAML's composer also recurses once
    per nesting level, so deep nesting would otherwise end in a RecursionError."""

    max_depth = DEFAULT_LIMITS.yaml_depth

    def __init__(self, stream: str):
        super().__init__(stream)
        self._depth = 0

    def compose_node(self, parent: Any, index: Any) -> Any:
        event = self.peek_event()
        if isinstance(event, yaml.NodeEvent) and event.anchor is not None:
            kind = "alias" if isinstance(event, yaml.AliasEvent) else "anchor"
            raise _RefusedYaml(f"YAML {kind} {describe(event.anchor)}: anchors and aliases (&name, *name) are "
                               f"not allowed in a map file", event.start_mark)
        if not isinstance(event, yaml.CollectionStartEvent):
            return super().compose_node(parent, index)
        if self._depth >= self.max_depth:
            raise _RefusedYaml(f"YAML nested deeper than {self.max_depth} levels; a map file is one flat "
                               f"mapping", event.start_mark, limit=self.max_depth)
        self._depth += 1
        try:
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


def _parse_ros_yaml(path: Path, max_bytes: int) -> Any:
    """The parsed YAML document of a ROS map (at most ``max_bytes`` bytes, no aliases)."""
    data = read_limited(path, max_bytes, _limit_error, option="max_yaml_bytes")
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise MapFormatError(f"not UTF-8 text: {one_line(str(exc))}", path=path) from None
    try:
        return yaml.load(text, Loader=_MapYamlLoader)  # noqa: S506 -- a SafeLoader subclass
    except _RefusedYaml as exc:
        line = exc.problem_mark.line + 1 if exc.problem_mark is not None else None
        if exc.limit is not None:
            raise MapLimitError(exc.problem, path=path, line=line, limit=exc.limit, option=None,
                                what="YAML nesting depth") from None
        raise MapFormatError(exc.problem, path=path, line=line) from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        problem = getattr(exc, "problem", None) or str(exc)
        raise MapFormatError(f"not valid YAML: {one_line(problem)}", path=path,
                             line=mark.line + 1 if mark is not None else None) from None
    except (ValueError, TypeError, OverflowError) as exc:
        # PyYAML's constructors let these through for values it matched by pattern but cannot
        # build: a date 2001-13-45, an integer of more than 4300 digits, ...
        raise MapFormatError(f"not valid YAML: {one_line(str(exc))}", path=path) from None


def _read_ros_yaml(path: Path, max_bytes: int) -> _RosMeta:
    """Parse and check the YAML file of a ROS map."""
    doc = _parse_ros_yaml(path, max_bytes)
    if not isinstance(doc, dict):
        raise MapFormatError("expected a YAML mapping with the fields 'image', 'resolution', 'origin', ...",
                             path=path)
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
    return _RosMeta(image=_ros_image(doc, path), resolution=resolution, origin=_ros_origin(doc, path),
                    negate=_ros_negate(doc, path), occupied_thresh=occupied, free_thresh=free,
                    mode=_ros_mode(doc, path))


def _ros_image(doc: dict[Any, Any], path: Path) -> Path:
    """The ``image`` field: a file name of at most 4096 characters, relative to the YAML's folder."""
    image = doc.get("image")
    if image is None:
        raise MapFormatError("missing required field", path=path, field="image")
    if not isinstance(image, str) or not image.strip():
        raise MapFormatError(f"expected a file name, got {describe(image)}", path=path, field="image")
    cap = DEFAULT_LIMITS.yaml_image_chars
    if len(image) > cap:
        raise MapLimitError(f"file name of {len(image)} characters, longer than {cap}", path=path, field="image",
                            limit=cap, option=None, what="characters", value=len(image))
    if "\0" in image:
        raise MapFormatError("file name contains a NUL character", path=path, field="image")
    image_path = Path(image.strip())
    return image_path if image_path.is_absolute() else path.parent / image_path


def _as_float(value: Any) -> float | None:
    """A finite float from a YAML number (or a short numeric string such as ``5e-2``, which
    YAML 1.1 reads as a string), else ``None``."""
    if isinstance(value, bool):
        return None
    if isinstance(value, int):
        # float() of an int above 1.8e308 raises; such a number is no usable map parameter.
        number = float(value) if value.bit_length() <= 1000 else math.inf
    elif isinstance(value, float):
        number = value
    elif isinstance(value, str) and len(value) <= DEFAULT_LIMITS.yaml_number_chars:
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
        raise MapFormatError(f"expected a number, got {describe(doc[key])}", path=path, field=key)
    return number


def _ros_origin(doc: dict[Any, Any], path: Path) -> tuple[float, float, float]:
    """The ``origin`` field: ``[x, y, yaw]``, default zeros. The length is checked before the
    items are looked at, and messages show a shortened value."""
    value = doc.get("origin")
    if value is None:
        return (0.0, 0.0, 0.0)
    numbers = [_as_float(v) for v in value] if isinstance(value, list) and len(value) == 3 else []
    if len(numbers) != 3 or any(v is None for v in numbers):
        raise MapFormatError(f"expected [x, y, yaw] (3 numbers), got {describe(value)}", path=path,
                             field="origin")
    return (numbers[0], numbers[1], numbers[2])  # type: ignore[return-value]


def _ros_negate(doc: dict[Any, Any], path: Path) -> bool:
    """The ``negate`` field: 0/1 (or false/true), default 0."""
    value = doc.get("negate", 0)
    if isinstance(value, (bool, int)) and value in (0, 1):
        return bool(value)
    raise MapFormatError(f"expected 0 or 1, got {describe(value)}", path=path, field="negate")


def _ros_mode(doc: dict[Any, Any], path: Path) -> str:
    """The ``mode`` field: ``trinary`` (default), ``scale`` or ``raw``."""
    value = doc.get("mode")
    if value is None:
        return "trinary"
    if isinstance(value, str) and value.strip().lower() in _ROS_MODES:
        return value.strip().lower()
    raise MapFormatError(f"unknown mode {describe(value)} (choose from {', '.join(_ROS_MODES)})", path=path,
                         field="mode")


# --------------------------------------------------------------------------------------------
# NumPy


def load_npy_map(path: StrPath, *, max_cells: int = DEFAULT_MAX_CELLS,
                 max_bytes: int = DEFAULT_LIMITS.map_bytes) -> OccupancyGrid:
    """Load a ``.npy`` array: 2-D, bool or numeric, non-zero = blocked (``allow_pickle=False``).

    :raises MapFileNotFoundError: if the file does not exist.
    :raises MapFormatError: if it is not a ``.npy`` file, not 2-D, not bool/numeric, holds NaN,
        or holds less data than its header declares.
    :raises MapSizeError: if the array is empty or larger than ``max_cells`` (checked from the
        file header, before the data is read).
    :raises MapLimitError: if the file is larger than ``max_bytes``.
    """
    p = _existing_file(path, "map file")
    limit = _check_max_cells(max_cells)
    byte_limit = check_positive_limit(max_bytes, "max_bytes")
    with open(p, "rb") as f:
        size = _file_size(f, byte_limit, p)
        shape, dtype = _npy_header(f, p)
        if len(shape) != 2 or any(d < 0 or d > 10**_MAX_SIZE_DIGITS for d in shape):
            raise MapFormatError(f"expected a 2-D array (height, width), got shape {describe(shape)}", path=p)
        if dtype.kind not in "biuf":
            raise MapFormatError(f"expected a bool or numeric array, got dtype {describe(str(dtype))}", path=p)
        height, width = int(shape[0]), int(shape[1])
        _check_size(width, height, limit, p)
        _check_data(size - f.tell(), width * height * dtype.itemsize, width, height, p, "array data")
        f.seek(0)
        array = _guard_memory(lambda: _npy_data(f, p), width, height, limit, p)
    if array.dtype == np.bool_:
        # A bool array read from bytes keeps any byte value; Rust's bool must be exactly 0 or 1.
        array = _guard_memory(lambda: array.view(np.uint8) != 0, width, height, limit, p)
    return _make_grid(array, p, limit)


def _npy_header(f: IO[bytes], path: Path) -> tuple[tuple[int, ...], np.dtype[Any]]:
    """Shape and dtype from a ``.npy`` file's header, without reading the data; the file is left
    at the start of the data.

    numpy parses the header (at most 10,000 bytes) with :mod:`tokenize`, :func:`ast.literal_eval`
    and the dtype constructor, which raise ``ValueError``, ``SyntaxError``,
    ``tokenize.TokenError``, ``TypeError``, ... for a garbled one: every exception means "not a
    readable header"."""
    try:
        version = np.lib.format.read_magic(f)
        if version == (1, 0):
            shape, _, dtype = np.lib.format.read_array_header_1_0(f)
        elif version == (2, 0):
            shape, _, dtype = np.lib.format.read_array_header_2_0(f)
        else:
            raise ValueError(f"unsupported .npy format version {version[0]}.{version[1]}")
    except Exception as exc:  # noqa: BLE001 -- see the docstring
        raise MapFormatError(f"not a readable .npy file: {one_line(str(exc) or type(exc).__name__)}",
                             path=path) from None
    return tuple(shape), dtype


def _npy_data(f: IO[bytes], path: Path) -> np.ndarray:
    """The array of an open ``.npy`` file (positioned at its start)."""
    try:
        return np.lib.format.read_array(f, allow_pickle=False)
    except (OSError, ValueError, EOFError, SyntaxError, TypeError) as exc:
        raise MapFormatError(f"cannot read the array: {one_line(str(exc))}", path=path) from None
