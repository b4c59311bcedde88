"""Bounded JSON reading for goal and plan files.

:func:`json.loads` recurses once per nested array or object and raises :class:`RecursionError`
on deep input (100,000 ``[`` are enough); a few hundred thousand digits in one number make it
raise a bare :class:`ValueError`. :func:`load_json` checks the nesting depth first with a cheap
linear scan (:func:`nesting_depth`) and turns every failure of the parser into the format's own
error, naming the file.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from ._files import LimitErrorFactory, one_line

__all__ = ["load_json", "nesting_depth"]

_QUOTE, _BACKSLASH = ord('"'), ord("\\")
_OPENERS = (ord("["), ord("{"))
_CLOSERS = (ord("]"), ord("}"))
#: Bytes scanned at a time: bounds the scan's temporary arrays to a few megabytes.
_CHUNK = 1 << 20

# The scan compares arrays with np.equal, np.less, ... rather than ==, <: the coverage-guided
# fuzzer (atheris) hooks every comparison operator and keeps array operands alive, which made
# long fuzz runs of the JSON parsers run out of memory.


def nesting_depth(data: bytes, stop: int | None = None) -> int:
    """The deepest nesting of arrays and objects in JSON text (``[[1]]`` is 2), brackets inside
    strings not counted. Linear time, memory bounded by the chunk size; it returns as soon as the
    depth exceeds ``stop``. For text that is not JSON the result is what a parser reading from the
    left could reach before failing: the scan ends where more brackets close than opened."""
    buf = np.frombuffer(data, dtype=np.uint8)
    depth = deepest = 0
    in_string = False
    backslashes = 0  # length of the run of backslashes that ends the previous chunk
    for start in range(0, len(buf), _CHUNK):
        chunk = buf[start:start + _CHUNK]
        quotes, backslashes = _unescaped_quotes(chunk, backslashes)
        brackets = np.flatnonzero(np.isin(chunk, _OPENERS + _CLOSERS))
        if brackets.size:
            # A bracket is inside a string iff an odd number of string quotes precede it.
            outside = np.equal((np.searchsorted(quotes, brackets) + in_string) % 2, 0)
            brackets = brackets[outside]
            steps = np.where(np.isin(chunk[brackets], _OPENERS), 1, -1)
            levels = depth + np.cumsum(steps)
            negative = np.flatnonzero(np.less(levels, 0))
            if negative.size:  # unbalanced: a parser stops there
                return max(deepest, int(levels[:negative[0]].max(initial=depth)))
            if levels.size:
                deepest = max(deepest, int(levels.max()))
                depth = int(levels[-1])
            if stop is not None and deepest > stop:
                return deepest
        in_string ^= bool(quotes.size % 2)
    return deepest


def _unescaped_quotes(chunk: np.ndarray, carry: int) -> tuple[np.ndarray, int]:
    """Positions of the quotes in ``chunk`` that are not escaped (not preceded by an odd run of
    backslashes; ``carry`` backslashes end the previous chunk), and the length of the run of
    backslashes that ends this chunk."""
    quotes = np.flatnonzero(np.equal(chunk, _QUOTE))
    slashes = np.flatnonzero(np.equal(chunk, _BACKSLASH))
    if slashes.size == 0:
        if carry % 2:
            quotes = quotes[np.not_equal(quotes, 0)]
        return quotes, 0
    breaks = np.flatnonzero(np.not_equal(np.diff(slashes), 1))
    starts = np.concatenate((slashes[:1], slashes[breaks + 1]))
    ends = np.concatenate((slashes[breaks], slashes[-1:]))
    lengths = ends - starts + 1
    if starts[0] == 0:
        lengths[0] += carry
    escaping = ends[np.equal(lengths % 2, 1)] + 1  # the byte after an odd run is escaped
    if carry % 2 and starts[0] != 0:
        escaping = np.concatenate(([0], escaping))
    trailing = int(lengths[-1]) if int(ends[-1]) == len(chunk) - 1 else 0
    return quotes[~np.isin(quotes, escaping)], trailing


def load_json(data: bytes, path: Path | None, *, max_depth: int, error: Callable[..., Exception],
              limit_error: LimitErrorFactory, depth_option: str = "max_depth", **loads: Any) -> Any:
    """Parse JSON bytes (UTF-8, a BOM allowed) after checking their nesting depth.

    :param error: builds the format error, ``error(message, path=path, line=line)``.
    :param limit_error: builds the format's limit error for a nesting deeper than ``max_depth``.
    :param loads: passed on to :func:`json.loads` (``parse_constant``, ...).
    """
    depth = nesting_depth(data, stop=max_depth)
    if depth > max_depth:
        shown = f"{depth}" if depth <= 10 * max_depth else f"more than {max_depth}"
        raise limit_error(f"JSON nesting depth {shown} is above the limit of {max_depth} "
                          f"(pass a larger {depth_option} to read it)", path=path, limit=max_depth,
                          option=depth_option, what="nesting depth", value=depth if depth <= 10 * max_depth else None)
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise error(f"not UTF-8 text: {one_line(str(exc))}", path=path) from None
    try:
        return json.loads(text, **loads)
    except json.JSONDecodeError as exc:
        raise error(f"not valid JSON: {exc.msg} (column {exc.colno})", path=path, line=exc.lineno) from None
    except RecursionError:  # only when max_depth was raised above what the interpreter allows
        raise error(f"not readable: nested too deeply for the JSON parser (within max_depth {max_depth})",
                    path=path) from None
    except MemoryError:
        raise error("not enough memory to parse the JSON", path=path) from None
    except ValueError as exc:  # e.g. a number of more than 4300 digits
        raise error(f"not valid JSON: {one_line(str(exc))}", path=path) from None
