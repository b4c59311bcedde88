"""The paper's workspaces, regenerated.

The paper (Figure 2, Tables 1-3) uses three 67x109 workspaces with 1682, 1060 and 956 obstacle
cells, built from rectangular blocks of unit cells, and a 48x44 workspace with 304 obstacle
cells for the multi-robot runs. The originals are not published, so :func:`generate_block_map`
rebuilds workspaces with exactly those sizes and counts from a seed; the results ship as
``.map`` files in :mod:`multigoal.data` and a test checks that regenerating them gives the
same bytes.

Sizes are read as MATLAB and numpy read them, rows x columns: 67x109 is 67 rows (height) by 109
columns (width), 48x44 is 48 rows by 44 columns. The paper's goal coordinates are 1-based
``[x, y]``; cell ``(x, y)`` of the paper is cell ``(x - 1, y - 1)`` here (:func:`table2_goals`).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .grid import OccupancyGrid

__all__ = ["PAPER_ENVIRONMENTS", "TABLE2_SCENARIOS", "BlockMapSpec", "generate_block_map", "table2_goals",
           "write_paper_maps"]

#: Table 2 of the paper: goal points of the three multi-robot scenarios, 1-based [x, y].
TABLE2_SCENARIOS: dict[str, list[list[int]]] = {
    "first": [[14, 5], [37, 20], [29, 41], [19, 23]],
    "second": [[14, 5], [29, 41], [19, 23]],
    "third": [[14, 5], [19, 23]],
}


def table2_goals(scenario: str = "first") -> np.ndarray:
    """The goals of a Table 2 scenario as 0-based cells ``(x - 1, y - 1)``."""
    return np.asarray(TABLE2_SCENARIOS[scenario], dtype=np.int64) - 1


@dataclass(frozen=True)
class BlockMapSpec:
    """How one workspace is generated: size, exact obstacle cell count, block sides, seed."""

    name: str
    width: int
    height: int
    obstacle_cells: int
    min_side: int
    max_side: int
    seed: int
    keep_free: tuple[tuple[int, int], ...] = ()


_TABLE2_CELLS = tuple((int(x), int(y)) for x, y in table2_goals("first"))

#: The four workspaces of the paper, by the name of their bundled map file.
PAPER_ENVIRONMENTS: dict[str, BlockMapSpec] = {
    "paper-env1.map": BlockMapSpec("paper-env1.map", 109, 67, 1682, 2, 9, 1),
    "paper-env2.map": BlockMapSpec("paper-env2.map", 109, 67, 1060, 2, 12, 2),
    "paper-env3.map": BlockMapSpec("paper-env3.map", 109, 67, 956, 1, 6, 3),
    "paper-48x44.map": BlockMapSpec("paper-48x44.map", 44, 48, 304, 1, 6, 4, _TABLE2_CELLS),
}


def _connected(blocked: np.ndarray) -> bool:
    """All free cells form one component under free moves at clearance 0.5."""
    _, sizes = OccupancyGrid(blocked).components(0.5)
    return len(sizes) == 1 and sizes[0] == int((~blocked).sum())


def _try_block(blocked: np.ndarray, spec: BlockMapSpec, rng: np.random.Generator, remaining: int) -> bool:
    """Places one random block (shrunk to a strip when it would overshoot); keeps it if the
    free space stays connected and the protected cells stay free."""
    bw, bh = (int(v) for v in rng.integers(spec.min_side, spec.max_side + 1, size=2))
    if bw * bh > remaining:
        bw, bh = (min(remaining, spec.width), 1) if rng.random() < 0.5 else (1, min(remaining, spec.height))
    x = int(rng.integers(0, spec.width - bw + 1))
    y = int(rng.integers(0, spec.height - bh + 1))
    region = blocked[y:y + bh, x:x + bw]
    new = int((~region).sum())
    if new == 0 or new > remaining:
        return False
    if any(x <= gx < x + bw and y <= gy < y + bh for gx, gy in spec.keep_free):
        return False
    candidate = blocked.copy()
    candidate[y:y + bh, x:x + bw] = True
    if not _connected(candidate):
        return False
    blocked[:] = candidate
    return True


def generate_block_map(spec: BlockMapSpec) -> np.ndarray:
    """A ``(height, width)`` bool array with exactly ``spec.obstacle_cells`` blocked cells made
    of rectangular blocks, connected free space and ``spec.keep_free`` free; deterministic
    for a spec (numpy PCG64 from ``spec.seed``)."""
    rng = np.random.default_rng(spec.seed)
    blocked = np.zeros((spec.height, spec.width), dtype=bool)
    for _ in range(200_000):
        remaining = spec.obstacle_cells - int(blocked.sum())
        if remaining == 0:
            return blocked
        _try_block(blocked, spec, rng, remaining)
    raise RuntimeError(f"could not place {spec.obstacle_cells} obstacle cells for {spec.name}")


def write_paper_maps(folder: str | Path) -> list[Path]:
    """Regenerate the paper's workspaces into ``folder`` as MovingAI ``.map`` files."""
    from .io.maps import write_movingai_map

    out = []
    for name, spec in PAPER_ENVIRONMENTS.items():
        target = Path(folder) / name
        target.parent.mkdir(parents=True, exist_ok=True)
        write_movingai_map(generate_block_map(spec), target)
        out.append(target)
    return out
