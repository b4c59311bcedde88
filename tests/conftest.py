"""Shared fixtures. Benchmark data from ``../shared/data`` (relative to the project root) is
optional: tests that need it skip with a message when it is absent."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from hypothesis import settings

ROOT = Path(__file__).resolve().parent.parent
DATA = Path(__file__).resolve().parent / "data"
SHARED = ROOT.parent / "shared" / "data"

settings.register_profile("ci", max_examples=150, deadline=None)
settings.register_profile("dev", max_examples=60, deadline=None)
settings.load_profile("ci" if os.environ.get("CI") else "dev")


def shared_file(*parts: str) -> Path:
    """A file of the shared benchmark data, or skip the test."""
    path = SHARED.joinpath(*parts)
    if not path.is_file():
        pytest.skip(f"shared benchmark data not found at ../shared/data/{'/'.join(parts)}")
    return path


@pytest.fixture(scope="session")
def arena():
    import multigoal.data

    return multigoal.data.load("arena.map")


@pytest.fixture()
def corridor():
    """A 9x5 map: a wall with one gap."""
    import multigoal

    rows = [
        ".........",
        ".........",
        "@@@@.@@@@",
        ".........",
        ".........",
    ]
    return multigoal.OccupancyGrid([[c != "." for c in r] for r in rows], source="corridor")
