"""Seeded random occupancy grids, small enough that volume is cheap.

Every generator takes a numpy ``Generator`` and returns a ``(h, w)`` bool array (True =
blocked). Sizes run from 3 to 40 cells a side, mostly small.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable

import numpy as np

Blocked = np.ndarray


def _size(rng: np.random.Generator, lo: int = 3, hi: int = 40) -> tuple[int, int]:
    """Height and width, biased towards small maps (most bugs show on small maps, and they are
    cheap); one side in five is drawn from the whole range."""
    def side() -> int:
        return int(rng.integers(lo, hi + 1)) if rng.random() < 0.2 else int(rng.integers(lo, min(hi, 20) + 1))
    return side(), side()


def random_cells(rng: np.random.Generator) -> Blocked:
    """Independent cells at one of several densities (0.5 and up makes many pinch corners)."""
    h, w = _size(rng)
    density = float(rng.choice([0.05, 0.1, 0.2, 0.3, 0.45, 0.55]))
    return rng.random((h, w)) < density


def rectangles(rng: np.random.Generator) -> Blocked:
    """Random axis-aligned blocks of 1..6 cells a side."""
    h, w = _size(rng, 5)
    blocked = np.zeros((h, w), bool)
    for _ in range(int(rng.integers(1, max(2, h * w // 25) + 1))):
        bh, bw = int(rng.integers(1, 7)), int(rng.integers(1, 7))
        y, x = int(rng.integers(0, h)), int(rng.integers(0, w))
        blocked[y:y + bh, x:x + bw] = True
    return blocked


def maze(rng: np.random.Generator) -> Blocked:
    """A depth-first maze with passages ``scale`` cells wide (wide ones admit large clearances),
    some extra walls knocked out so that it has loops."""
    scale = int(rng.choice([1, 1, 2, 3]))
    most = (40 // scale - 1) // 2  # at most 40 cells a side
    cells_h, cells_w = (int(rng.integers(1, (most if rng.random() < 0.2 else min(most, 8)) + 1)) for _ in range(2))
    h, w = 2 * cells_h + 1, 2 * cells_w + 1
    grid = np.ones((h, w), bool)
    seen = np.zeros((cells_h, cells_w), bool)
    stack = [(int(rng.integers(cells_h)), int(rng.integers(cells_w)))]
    seen[stack[0]] = True
    grid[2 * stack[0][0] + 1, 2 * stack[0][1] + 1] = False
    while stack:
        cy, cx = stack[-1]
        options = [(cy + dy, cx + dx) for dy, dx in ((0, 1), (1, 0), (0, -1), (-1, 0))
                   if 0 <= cy + dy < cells_h and 0 <= cx + dx < cells_w and not seen[cy + dy, cx + dx]]
        if not options:
            stack.pop()
            continue
        ny, nx = options[int(rng.integers(len(options)))]
        seen[ny, nx] = True
        grid[2 * ny + 1, 2 * nx + 1] = False
        grid[cy + ny + 1, cx + nx + 1] = False
        stack.append((ny, nx))
    walls = np.argwhere(grid[1:-1, 1:-1]) + 1
    for y, x in walls[rng.random(len(walls)) < 0.1]:
        grid[y, x] = False
    big = np.kron(grid, np.ones((scale, scale), bool))
    if rng.random() < 0.5:  # sometimes without the outer wall: the map border is the wall
        big = big[scale:-scale, scale:-scale] if min(big.shape) > 2 * scale + 2 else big
    return big


def corridors(rng: np.random.Generator) -> Blocked:
    """Solid rock with straight corridors 1..3 cells wide carved between random points."""
    h, w = _size(rng, 5)
    blocked = np.ones((h, w), bool)
    points = [(int(rng.integers(h)), int(rng.integers(w))) for _ in range(int(rng.integers(2, 7)))]
    for (y0, x0), (y1, x1) in itertools.pairwise(points):
        width = int(rng.integers(1, 4))
        ys = slice(min(y0, y1), max(y0, y1) + 1)
        blocked[ys, x0:x0 + width] = False  # vertical leg, then horizontal
        blocked[y1:y1 + width, min(x0, x1):max(x0, x1) + 1] = False
    return blocked


def rooms(rng: np.random.Generator) -> Blocked:
    """A grid of rooms separated by one-cell walls with doors 1..3 cells wide (some walls have
    no door, some rooms may be closed off)."""
    room = int(rng.integers(2, 7))
    nx, ny = int(rng.integers(1, 6)), int(rng.integers(1, 6))
    h, w = ny * (room + 1) + 1, nx * (room + 1) + 1
    blocked = np.zeros((h, w), bool)
    blocked[::room + 1, :] = True
    blocked[:, ::room + 1] = True
    for j in range(ny):
        for i in range(nx):
            y0, x0 = j * (room + 1) + 1, i * (room + 1) + 1
            if i + 1 < nx and rng.random() < 0.85:  # door in the east wall
                d, s = int(rng.integers(1, min(3, room) + 1)), int(rng.integers(0, room))
                blocked[y0 + s:y0 + min(room, s + d), x0 + room] = False
            if j + 1 < ny and rng.random() < 0.85:  # door in the south wall
                d, s = int(rng.integers(1, min(3, room) + 1)), int(rng.integers(0, room))
                blocked[y0 + room, x0 + s:x0 + min(room, s + d)] = False
    if rng.random() < 0.5:
        blocked = blocked[1:-1, 1:-1] if min(h, w) > 4 else blocked
    return blocked


def diagonals(rng: np.random.Generator) -> Blocked:
    """Diagonal lines of blocked cells: walls that touch only at corners (pinch points), the
    hardest case of the clearance-0 rule."""
    h, w = _size(rng, 4)
    blocked = np.zeros((h, w), bool)
    for _ in range(int(rng.integers(1, max(2, (h + w) // 4) + 1))):
        y, x = int(rng.integers(h)), int(rng.integers(w))
        dx = int(rng.choice([-1, 1]))
        for _ in range(int(rng.integers(2, max(h, w) + 1))):
            if 0 <= y < h and 0 <= x < w:
                blocked[y, x] = True
            y, x = y + 1, x + dx
    return blocked


def all_free(rng: np.random.Generator) -> Blocked:
    """No obstacles: only the map border constrains."""
    return np.zeros(_size(rng), bool)


def nearly_blocked(rng: np.random.Generator) -> Blocked:
    """Everything blocked but a random walk (or two) of free cells."""
    h, w = _size(rng)
    blocked = np.ones((h, w), bool)
    for _ in range(int(rng.integers(1, 3))):
        y, x = int(rng.integers(h)), int(rng.integers(w))
        for _ in range(int(rng.integers(2, max(3, h * w // 6)))):
            blocked[y, x] = False
            dy, dx = ((0, 1), (1, 0), (0, -1), (-1, 0), (1, 1), (-1, -1))[int(rng.integers(6))]
            y, x = min(max(y + dy, 0), h - 1), min(max(x + dx, 0), w - 1)
    return blocked


#: The generators by name, with their weights in a run.
GENERATORS: dict[str, tuple[Callable[[np.random.Generator], Blocked], float]] = {
    "random": (random_cells, 3.0),
    "rectangles": (rectangles, 2.0),
    "maze": (maze, 1.5),
    "corridors": (corridors, 1.0),
    "rooms": (rooms, 1.5),
    "diagonals": (diagonals, 1.0),
    "free": (all_free, 1.0),
    "nearly-blocked": (nearly_blocked, 0.7),
}


def random_map(rng: np.random.Generator) -> tuple[str, Blocked]:
    """One map from a generator chosen by weight; returns (generator name, blocked)."""
    names = list(GENERATORS)
    weights = np.array([GENERATORS[n][1] for n in names])
    name = names[int(rng.choice(len(names), p=weights / weights.sum()))]
    blocked = GENERATORS[name][0](rng)
    return name, np.ascontiguousarray(blocked, dtype=bool)


def to_rows(blocked: Blocked) -> list[str]:
    """The map as MovingAI-style rows, ``@`` blocked and ``.`` free (the reproducer format)."""
    return ["".join("@" if b else "." for b in row) for row in np.asarray(blocked, bool)]


def from_rows(rows: list[str]) -> Blocked:
    """Inverse of :func:`to_rows`."""
    return np.array([[ch == "@" for ch in row] for row in rows], dtype=bool).reshape(len(rows), -1)
