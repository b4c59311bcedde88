"""Runs the benchmarks (``make bench``).

``--suites``: every suite of ``multigoal bench`` into ``benchmarks/results/``, then
``benchmarks/RESULTS.md`` (every suite's table, the machine, the command and the date). Without
it: also the scripts that are not suites (view size, render speed, fleet acceptance).
``--results-only``: only rewrite ``benchmarks/RESULTS.md`` from what ``results/`` holds, e.g.
after ``python benchmarks/lkh_gap.py --out benchmarks/results/lkh_gap.md``.
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "results"
SUITES = ["table1", "table3", "bnm", "quality", "tsplib", "astar", "scale", "fleet"]
SCRIPTS = [["view_size.py"], ["render_speed.py"]]


def machine() -> str:
    """CPU model and cores, from /proc/cpuinfo where there is one."""
    model = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text(encoding="utf-8").splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return (f"{model}, {os.cpu_count()} cores, {platform.system()} {platform.release()}, "
            f"Python {platform.python_version()}")


def run_suites() -> int:
    """Every suite, then RESULTS.md from their Markdown tables."""
    status = 0
    for suite in SUITES:
        command = [sys.executable, "-m", "multigoal.cli", "bench", suite, "--out", str(RESULTS)]
        status |= subprocess.call(command, cwd=HERE.parent)
    write_results()
    return status


#: Sections of RESULTS.md written by scripts outside `make bench` (kept when it is rewritten).
EXTRA_SECTIONS = ["lkh_gap"]


def write_results() -> None:
    """RESULTS.md from the suites' Markdown tables in results/ (and the extra sections there)."""
    parts = ["# Benchmark results", "",
             f"Machine: {machine()}.  ",
             f"Command: `make bench` (`multigoal bench SUITE --out benchmarks/results` for each of "
             f"{', '.join(SUITES)}, default instance counts).  ",
             f"Date: {datetime.date.today().isoformat()}.", "",
             "Each suite's per-instance rows are in `results/SUITE.csv`, its figure in `results/SUITE.png`; "
             "docs/bench.md explains the columns.", ""]
    for suite in SUITES:
        md = RESULTS / f"{suite}.md"
        if md.is_file():
            parts += [md.read_text(encoding="utf-8").replace("## ", "## ", 1), f"![{suite}](results/{suite}.png)", ""]
    for name in EXTRA_SECTIONS:
        md = RESULTS / f"{name}.md"
        if md.is_file():
            parts += [md.read_text(encoding="utf-8"), ""]
    (HERE / "RESULTS.md").write_text("\n".join(parts), encoding="utf-8")


def main() -> int:
    # argparse, so that --help (or a misspelt option) does not start an hour of benchmarks
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    which = parser.add_mutually_exclusive_group()
    which.add_argument("--suites", action="store_true", help="only the suites of `multigoal bench`")
    which.add_argument("--results-only", action="store_true", help="only rewrite RESULTS.md from results/")
    args = parser.parse_args()
    if args.results_only:
        write_results()
        return 0
    status = run_suites()
    if not args.suites:
        for script, *script_args in SCRIPTS:
            print(f"\n## {script} {' '.join(script_args)}\n", flush=True)
            status |= subprocess.call([sys.executable, str(HERE / script), *script_args], cwd=HERE.parent)
    return status


if __name__ == "__main__":
    sys.exit(main())
