"""The fuzz targets' smoke test, without atheris: every parser of ``fuzz/targets.py`` is fed its
seed corpus (the real files and formats derived from them), every input that once crashed it
(``tests/data/fuzz-regressions/<target>/``) and a few hundred deterministic random mutations;
only :class:`multigoal.MultigoalError` may escape. ``make fuzz`` does the coverage-guided runs."""

from __future__ import annotations

import os
import sys
import tempfile
import time
from pathlib import Path

import pytest

FUZZ = Path(__file__).resolve().parent.parent / "fuzz"
sys.path.insert(0, str(FUZZ))

import seeds  # noqa: E402
import targets  # noqa: E402

#: Mutations per target: a few hundred, so that the whole file stays well under a minute.
MUTATIONS = 300


def _replay(name: str, inputs: list[tuple[str, bytes]]) -> None:
    """Run every input; a crash fails with the input's label and a reproducer hint."""
    target = targets.TARGETS[name]
    for label, data in inputs:
        try:
            targets.run_input(target, data)
        except Exception as exc:  # noqa: BLE001 -- anything but MultigoalError is a crash
            fd, crash = tempfile.mkstemp(prefix=f"fuzz-crash-{name}-{label}-", suffix=target.suffix)
            os.write(fd, data)
            os.close(fd)
            pytest.fail(f"{target.what}: {type(exc).__name__}: {exc} on input {label} (saved as {crash})")


@pytest.mark.parametrize("name", sorted(targets.TARGETS))
def test_seeds_and_regressions(name: str) -> None:
    corpus = seeds.seeds(name)
    assert corpus, f"target {name} has no seeds"
    _replay(name, sorted(corpus.items()))


@pytest.mark.parametrize("name", sorted(targets.TARGETS))
def test_mutations(name: str) -> None:
    corpus = seeds.seeds(name)
    start = time.perf_counter()
    _replay(name, [(f"mutation-{i}", data) for i, data in enumerate(seeds.mutations(corpus, MUTATIONS, seed=1))])
    assert time.perf_counter() - start < 30, "the smoke test must stay fast"


def test_every_regression_folder_is_a_target() -> None:
    folders = {p.name for p in seeds.REGRESSIONS.iterdir() if p.is_dir()} if seeds.REGRESSIONS.is_dir() else set()
    assert folders <= set(targets.TARGETS)


def test_seed_files_are_parsed_without_error() -> None:
    """The real files (not the mutations) must load: seeds that fail would fuzz only the error paths."""
    from multigoal.exceptions import MultigoalError

    refused = []
    for name, target in targets.TARGETS.items():
        for label, data in seeds.seeds(name).items():
            if label.startswith("regression-") or (name, label) == ("tsplib_tour", "bestSolutions.txt"):
                continue  # (that seed is for the target's second reader, load_best_solutions)
            path = targets.scratch_dir() / f"input{target.suffix}"
            path.write_bytes(data)
            try:
                target.parse(path)
            except MultigoalError as exc:
                refused.append(f"{name}/{label}: {exc}")
    assert not refused, refused
