"""Helpers shared by the benchmark scripts."""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SHARED = ROOT.parent / "shared" / "data"


def shared_or_exit(*parts: str) -> Path:
    """A folder or file of the shared benchmark data, or exit with a clear message."""
    path = SHARED.joinpath(*parts)
    if not path.exists():
        sys.exit(f"benchmark data not found: ../shared/data/{'/'.join(parts)} (relative to the project root)")
    return path


def markdown_table(header: list[str], rows: list[list[object]]) -> str:
    """Rows as a Markdown table."""
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)
