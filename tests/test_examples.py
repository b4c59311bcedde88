"""Every example runs headless and writes what it says."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


@pytest.mark.parametrize("script,outputs", [
    ("paper_tour.py", ["paper_tour.png"]),
    ("shortest_paths.py", ["shortest_paths.png"]),
    ("fleet_split.py", ["fleet_split.png", "fleet_split.gif"]),
    ("tsp_orders.py", []),
])
def test_example_runs(tmp_path, script, outputs):
    done = subprocess.run([sys.executable, str(EXAMPLES / script), str(tmp_path)], capture_output=True, text=True,
                          env={**os.environ, "MPLBACKEND": "Agg"}, timeout=300)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip()
    for name in outputs:
        assert (tmp_path / name).stat().st_size > 1000
