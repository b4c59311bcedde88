"""Maps shipped with the package (see ``README.md`` in this folder for their origin)."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from ..exceptions import InvalidParameterError
from ..grid import OccupancyGrid

__all__ = ["available", "load", "path"]


def available() -> list[str]:
    """Names of the bundled maps."""
    return sorted(p.name for p in resources.files(__name__).iterdir() if p.name.endswith(".map"))


def path(name: str) -> Path:
    """Filesystem path of a bundled map.

    :raises InvalidParameterError: for an unknown name.
    """
    if name not in available():
        raise InvalidParameterError(f"no bundled map {name!r} (available: {', '.join(available())})",
                                    name="map", value=name)
    return Path(str(resources.files(__name__).joinpath(name)))


def load(name: str) -> OccupancyGrid:
    """Load a bundled map by name, e.g. ``load("arena.map")``."""
    return OccupancyGrid.load(path(name))
