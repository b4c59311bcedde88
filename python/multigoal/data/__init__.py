"""Maps shipped with the package (see ``README.md`` in this folder for their origin)."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from ..exceptions import InvalidParameterError
from ..grid import OccupancyGrid

__all__ = ["available", "copy", "files", "load", "path"]

#: Suffixes of the bundled data files (maps, ROS map images and YAML, goal lists).
_DATA_SUFFIXES = (".map", ".yaml", ".pgm", ".csv")


def available() -> list[str]:
    """Names of the bundled MovingAI maps (``.map``); :func:`files` lists every bundled file."""
    return [name for name in files() if name.endswith(".map")]


def files() -> list[str]:
    """Names of every bundled data file: maps, the images of ROS maps, goal lists."""
    return sorted(p.name for p in resources.files(__name__).iterdir() if p.name.endswith(_DATA_SUFFIXES))


def path(name: str) -> Path:
    """Filesystem path of a bundled data file, e.g. ``path("arena.map")``.

    :raises InvalidParameterError: for an unknown name.
    """
    if name not in files():
        raise InvalidParameterError(f"no bundled file {name!r} (available: {', '.join(files())})",
                                    name="name", value=name)
    return Path(str(resources.files(__name__).joinpath(name)))


def copy(names: list[str], folder: Path | str = ".") -> list[Path]:
    """Copy bundled files into ``folder`` (created if missing), a ROS map's image with its
    YAML; returns the files written. Existing files of the same name are replaced.

    :raises InvalidParameterError: for an unknown name (before anything is copied).
    """
    import shutil

    wanted: list[str] = []
    for name in names:
        source = path(name)
        wanted.append(name)
        if name.endswith(".yaml"):
            image = source.with_suffix(".pgm").name
            if image in files():
                wanted.append(image)
    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    return [Path(shutil.copyfile(path(name), out / name)) for name in dict.fromkeys(wanted)]


def load(name: str) -> OccupancyGrid:
    """Load a bundled map by name, e.g. ``load("arena.map")``."""
    return OccupancyGrid.load(path(name))
