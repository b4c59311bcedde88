"""Run every fuzz target for a while and report what happened.

    python fuzz/run.py [--seconds 60] [--targets movingai,plan,...] [--rss-limit-mb 1536] [--timeout 10]

Each target runs in its own process (``fuzz/fuzz_<target>.py``, libFuzzer through atheris) for
``--seconds`` with ``-max_total_time``, ``-rss_limit_mb`` and a per-input ``-timeout``, one
target at a time. Its corpus grows in ``out/fuzz/corpus/<target>/`` (``out/`` is not in git)
from the seeds of ``fuzz/seeds.py``, which are written to ``out/fuzz/seeds/<target>/``; crashing
inputs land in ``out/fuzz/crashes/<target>/``. A crash ends that target's run (libFuzzer stops
at the first one); the driver moves on to the next target. For each target it prints the
seconds run, the executions and the crashes, and it adds them to the running totals in
``out/fuzz/totals.json``. Exit status 1 if any target crashed.

A crash is fixed at its root; the input is then saved under
``tests/data/fuzz-regressions/<target>/`` where ``tests/test_fuzz_smoke.py`` replays it.
"""

from __future__ import annotations

import argparse
import json
import re
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
OUT = ROOT / "out" / "fuzz"
sys.path.insert(0, str(HERE))

from targets import TARGETS  # noqa: E402
from seeds import seeds  # noqa: E402

#: libFuzzer's status lines (``#1234 NEW ...``, ``#65536 pulse ...``) and final statistics.
_STATUS = re.compile(rb"^#(\d+)\s", re.MULTILINE)
_EXECUTED = re.compile(rb"stat::number_of_executed_units:\s*(\d+)")
_ARTIFACT = re.compile(rb"Test unit written to (\S+)")


def _write_seeds(name: str) -> Path:
    """The seed corpus of ``name`` as files (rewritten each run: the seeds follow the code)."""
    folder = OUT / "seeds" / name
    folder.mkdir(parents=True, exist_ok=True)
    for old in folder.iterdir():
        old.unlink()
    for file_name, data in seeds(name).items():
        (folder / file_name).write_bytes(data)
    return folder


def run_target(name: str, seconds: int, rss_limit_mb: int, timeout: int) -> dict[str, object]:
    """Fuzz one target; its seconds, executions and crash files."""
    corpus = OUT / "corpus" / name
    crashes = OUT / "crashes" / name
    corpus.mkdir(parents=True, exist_ok=True)
    crashes.mkdir(parents=True, exist_ok=True)
    seed_dir = _write_seeds(name)
    log = OUT / "logs" / f"{name}.log"
    log.parent.mkdir(parents=True, exist_ok=True)
    command = [sys.executable, str(HERE / f"fuzz_{name}.py"), str(corpus), str(seed_dir),
               f"-max_total_time={seconds}", f"-rss_limit_mb={rss_limit_mb}", f"-timeout={timeout}",
               f"-artifact_prefix={crashes}/", "-print_final_stats=1"]
    start = time.monotonic()
    # A hung target is killed a while after its time is up.
    proc = subprocess.run(command, cwd=ROOT, capture_output=True, timeout=seconds + 10 * timeout + 120)
    elapsed = time.monotonic() - start
    output = proc.stdout + proc.stderr
    log.write_bytes(output)
    executed = _EXECUTED.findall(output) or _STATUS.findall(output)
    found = [Path(p.decode()).name for p in _ARTIFACT.findall(output)]
    return {"target": name, "seconds": round(elapsed, 1), "executions": int(executed[-1]) if executed else 0,
            "crashes": found, "exit": proc.returncode, "log": str(log.relative_to(ROOT))}


def _add_to_totals(results: list[dict[str, object]]) -> dict[str, dict[str, float]]:
    path = OUT / "totals.json"
    totals: dict[str, dict[str, float]] = json.loads(path.read_text()) if path.is_file() else {}
    for r in results:
        entry = totals.setdefault(str(r["target"]), {"seconds": 0.0, "executions": 0, "crashes": 0, "runs": 0})
        entry["seconds"] += float(r["seconds"])  # type: ignore[arg-type]
        entry["executions"] += int(r["executions"])  # type: ignore[arg-type]
        entry["crashes"] += len(r["crashes"])  # type: ignore[arg-type]
        entry["runs"] += 1
    path.write_text(json.dumps(totals, indent=1) + "\n")
    return totals


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seconds", type=int, default=60, help="fuzzing time per target (default 60)")
    parser.add_argument("--targets", default=",".join(TARGETS), help="comma-separated targets (default: all)")
    parser.add_argument("--rss-limit-mb", type=int, default=1536, help="memory limit of a target (default 1536)")
    parser.add_argument("--timeout", type=int, default=10, help="seconds one input may take (default 10)")
    args = parser.parse_args(argv)
    names = [n.strip() for n in args.targets.split(",") if n.strip()]
    unknown = [n for n in names if n not in TARGETS]
    if unknown:
        parser.error(f"unknown targets {unknown}; choose from {', '.join(TARGETS)}")
    results = []
    print(f"{'target':<12} {'seconds':>8} {'executions':>11} {'crashes':>8}")
    for name in names:
        r = run_target(name, args.seconds, args.rss_limit_mb, args.timeout)
        results.append(r)
        print(f"{name:<12} {r['seconds']:>8} {r['executions']:>11} {len(r['crashes']):>8}", flush=True)
        for crash in r["crashes"]:  # type: ignore[union-attr]
            print(f"  crash: out/fuzz/crashes/{name}/{crash} (log {r['log']})")
        if r["exit"] not in (0,) and not r["crashes"]:
            print(f"  exit status {r['exit']} without a crash file; see {r['log']}")
    totals = _add_to_totals(results)
    print("totals so far (out/fuzz/totals.json):")
    for name in names:
        t = totals[name]
        print(f"  {name:<12} {t['seconds'] / 60:7.1f} min {int(t['executions']):>11} executions "
              f"{int(t['crashes'])} crashes in {int(t['runs'])} runs")
    return 1 if any(r["crashes"] for r in results) else 0


if __name__ == "__main__":
    sys.exit(main())
