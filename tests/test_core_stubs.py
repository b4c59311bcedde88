"""The shipped stubs of ``multigoal._core`` match the compiled module (mypy's stubtest): a
function added, removed or re-signed in the binding without its stub fails here."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def test_stubs_match_the_native_module() -> None:
    pytest.importorskip("mypy")
    result = subprocess.run([sys.executable, "-m", "mypy.stubtest", "multigoal._core"],
                            capture_output=True, text=True, cwd=ROOT, timeout=600)
    assert result.returncode == 0, result.stdout + result.stderr


def test_stubs_are_shipped_next_to_the_module() -> None:
    import multigoal

    assert (Path(multigoal.__file__).parent / "_core.pyi").is_file()
