"""Random planning at volume: ``python tests/stress/run.py --instances N [--seed S] [--jobs J]``.

Instance ``i`` of seed ``S`` is drawn from ``(S, i)`` alone (``instances.draw``), so any one can
be re-run by number (``--index I``) and every violation is saved as a reproducer
(``out/stress/S-I.json``: map rows, goals, options, seeds, problems) that ``--replay FILE`` runs
again and ``--shrink FILE`` minimises. Each instance runs in a worker process with a time budget: one that exceeds
``--timeout`` seconds is killed and counted as a violation (a hang); those above ``--slow``
seconds are listed. Prints the counts and a breakdown per category; exits 1 if there was any
violation.
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import os
import sys
import time
from collections import Counter, defaultdict
from multiprocessing.connection import wait
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # tests/: geometry_oracle, stress

OUTCOMES = ("ok", "partial", "failed", "refused", "violation")
ROOT = Path(__file__).resolve().parents[2]


def _worker(conn, seed: int) -> None:
    """Runs the instances the parent sends (their indices) and sends back their summaries."""
    from stress.instances import draw, run, categories

    while True:
        index = conn.recv()
        if index is None:
            return
        spec = draw(seed, index)
        record = run(spec)
        conn.send((index, {"outcome": record["outcome"], "seconds": record["seconds"], "categories": categories(spec),
                           "problems": record["problems"],
                           "reproducer": _reproducer(spec, record) if record["outcome"] == "violation" else None}))


def _reproducer(spec: dict[str, Any], record: dict[str, Any]) -> dict[str, Any]:
    """What a violation's JSON file holds: the spec (map rows, goals, options, seeds), the goals
    actually used, the problems and the exception, and how to run it again."""
    return {"spec": spec, "goals": record.get("goals", spec.get("goals")), "outcome": record["outcome"],
            "problems": record["problems"], "exception": record.get("exception"),
            "replay": "python tests/stress/run.py --replay THIS_FILE",
            "shrink": "python tests/stress/run.py --shrink THIS_FILE"}


class Pool:
    """Worker processes fed one instance at a time, so that a hung instance can be killed
    alone (a Rust call cannot be interrupted from Python) and its worker replaced."""

    def __init__(self, jobs: int, seed: int):
        self.ctx = mp.get_context("spawn")  # the Rust core's thread pool does not survive fork
        self.seed = seed
        self.workers: list[dict[str, Any]] = [self._spawn() for _ in range(jobs)]

    def _spawn(self) -> dict[str, Any]:
        parent, child = self.ctx.Pipe()
        proc = self.ctx.Process(target=_worker, args=(child, self.seed), daemon=True)
        proc.start()
        return {"proc": proc, "conn": parent, "index": None, "since": 0.0}

    def map(self, indices, timeout: float):
        """Yields (index, summary) as instances finish; a hung one yields a hang summary."""
        todo = list(reversed(list(indices)))
        busy = 0
        for w in self.workers:
            if todo:
                self._send(w, todo.pop())
                busy += 1
        while busy:
            ready = wait([w["conn"] for w in self.workers if w["index"] is not None], timeout=min(1.0, timeout / 4))
            now = time.monotonic()
            for w in self.workers:
                if w["index"] is None:
                    continue
                if w["conn"] in ready:
                    try:
                        index, summary = w["conn"].recv()
                    except EOFError:  # the worker died (a crash of the process itself)
                        index, summary = w["index"], _lost(w["index"], "the worker process died")
                        self._replace(w)
                elif now - w["since"] > timeout:
                    index, summary = w["index"], _lost(w["index"], f"no answer after {timeout:.0f} s (hang)")
                    self._replace(w)
                else:
                    continue
                w["index"] = None
                busy -= 1
                yield index, summary
                if todo:
                    self._send(w, todo.pop())
                    busy += 1

    def _send(self, w: dict[str, Any], index: int) -> None:
        w["index"], w["since"] = index, time.monotonic()
        w["conn"].send(index)

    def _replace(self, w: dict[str, Any]) -> None:
        w["proc"].kill()
        w["proc"].join()
        w.update(self._spawn(), index=w["index"])

    def close(self) -> None:
        for w in self.workers:
            w["conn"].send(None)
            w["proc"].join(timeout=5)


def _lost(index: int, why: str) -> dict[str, Any]:
    """The summary of an instance whose worker never answered; its spec is drawn again here
    (cheap, no planning) for the reproducer."""
    from stress.instances import categories, draw

    spec = draw(_SEED[0], index)
    record = {"outcome": "violation", "problems": [f"hang: {why}"]}
    return {"outcome": "violation", "seconds": float("inf"), "categories": categories(spec),
            "problems": record["problems"], "reproducer": _reproducer(spec, record)}


_SEED = [0]


class Tally:
    """Counts per outcome, overall and per category value; slow instances; violations."""

    def __init__(self, out: Path, seed: int, slow: float):
        self.total: Counter[str] = Counter()
        self.by: dict[str, dict[str, Counter[str]]] = defaultdict(lambda: defaultdict(Counter))
        self.kinds: Counter[str] = Counter()
        self.slow: list[tuple[float, int, dict[str, str]]] = []
        self.out, self.seed, self.slow_s = out, seed, slow
        self.seconds = 0.0
        self.saved: list[Path] = []

    def add(self, index: int, summary: dict[str, Any]) -> None:
        """Counts one finished instance; a violation's reproducer is written at once."""
        outcome = summary["outcome"]
        self.total[outcome] += 1
        for dim, value in summary["categories"].items():
            self.by[dim][value][outcome] += 1
        if summary["seconds"] > self.slow_s:
            self.slow.append((summary["seconds"], index, summary["categories"]))
        if summary["seconds"] != float("inf"):
            self.seconds += summary["seconds"]
        if outcome == "violation":
            for p in summary["problems"]:
                self.kinds[p.split(":", 1)[0]] += 1
            self.out.mkdir(parents=True, exist_ok=True)
            path = self.out / f"{self.seed}-{index}.json"
            path.write_text(json.dumps(summary["reproducer"], indent=1, default=str) + "\n", encoding="utf-8")
            self.saved.append(path)

    def report(self, wall: float, jobs: int) -> str:
        """Counts, rate, problem kinds, the breakdown per category and the slowest instances."""
        tried = sum(self.total.values())
        lines = [f"tried {tried}  " + "  ".join(f"{o} {self.total[o]}" for o in OUTCOMES),
                 f"wall {wall:.1f} s with {jobs} job(s): {tried / max(wall, 1e-9):.1f} instances/s; "
                 f"{1e3 * self.seconds / max(tried, 1):.1f} ms per instance in a worker"]
        if self.kinds:
            lines.append("problem kinds in violations: " + ", ".join(f"{k} {n}" for k, n in self.kinds.most_common()))
        for dim in sorted(self.by):
            lines.append(f"\n{dim}:")
            lines.append(f"  {'':24}" + "".join(f"{o:>10}" for o in ("tried",) + OUTCOMES))
            for value, counts in sorted(self.by[dim].items()):
                cells = [sum(counts.values())] + [counts[o] for o in OUTCOMES]
                lines.append(f"  {value:24}" + "".join(f"{c:>10}" for c in cells))
        if self.slow:
            lines.append(f"\nslow instances (> {self.slow_s} s):")
            for seconds, index, cats in sorted(self.slow, key=lambda s: s[0], reverse=True)[:20]:
                lines.append(f"  {index}: {seconds:.2f} s {cats}")
        if self.saved:
            lines.append(f"\n{len(self.saved)} reproducer(s) in {self.out} (first: {self.saved[0].name})")
        return "\n".join(lines)


def _replay(path: Path) -> int:
    """Runs a saved reproducer again; exit 1 if it still violates."""
    from stress.instances import run

    data = json.loads(path.read_text(encoding="utf-8"))
    record = run(data["spec"])
    print(json.dumps({k: record.get(k) for k in ("outcome", "problems", "exception", "seconds")}, indent=1))
    return 1 if record["outcome"] == "violation" else 0


def _shrink(path: Path) -> int:
    """Minimises a saved reproducer, prints it and writes it next to the original."""
    from stress.instances import run
    from stress.shrink import shrink

    data = json.loads(path.read_text(encoding="utf-8"))
    small = shrink(data["spec"])
    record = run(small)
    out = path.with_suffix(".min.json")
    out.write_text(json.dumps(_reproducer(small, record), indent=1, default=str) + "\n", encoding="utf-8")
    keys = ("rows", "clearance", "call", "goals", "start", "goal", "options")
    print(json.dumps({k: small[k] for k in keys if small.get(k) is not None}, indent=1))
    print("\n".join(record["problems"]))
    print(f"written {out}")
    return 0


def main(argv: list[str] | None = None) -> int:
    """The command line; returns the exit code (1 if any instance violated)."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--instances", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--start", type=int, default=0, help="first instance index")
    ap.add_argument("--jobs", type=int, default=max(1, min(2, os.cpu_count() or 1)))
    ap.add_argument("--timeout", type=float, default=120.0, help="seconds before an instance counts as hung")
    ap.add_argument("--slow", type=float, default=3.0, help="list instances slower than this (seconds)")
    ap.add_argument("--out", type=Path, default=ROOT / "out" / "stress")
    ap.add_argument("--index", type=int, help="run this one instance in this process and print it")
    ap.add_argument("--replay", type=Path, help="run a saved reproducer again")
    ap.add_argument("--shrink", type=Path, help="minimise a saved reproducer; writes FILE.min.json")
    args = ap.parse_args(argv)
    if args.replay:
        return _replay(args.replay)
    if args.shrink:
        return _shrink(args.shrink)
    if args.index is not None:
        from stress.instances import draw, run

        spec = draw(args.seed, args.index)
        print(json.dumps({"spec": spec, "record": run(spec)}, indent=1, default=str))
        return 0
    os.environ.setdefault("RAYON_NUM_THREADS", "1")  # one thread per worker: the jobs are the parallelism
    os.environ["RUST_BACKTRACE"] = "0"  # a caught panic is reported and saved; its backtrace only floods the log
    _SEED[0] = args.seed
    tally = Tally(args.out, args.seed, args.slow)
    pool = Pool(args.jobs, args.seed)
    t0 = last = time.monotonic()
    try:
        indices = range(args.start, args.start + args.instances)
        for done, (index, summary) in enumerate(pool.map(indices, args.timeout), 1):
            tally.add(index, summary)
            if time.monotonic() - last > 30:
                last = time.monotonic()
                print(f"... {done}/{args.instances} in {last - t0:.0f} s, {tally.total['violation']} violation(s)",
                      file=sys.stderr, flush=True)
    finally:
        pool.close()
    print(tally.report(time.monotonic() - t0, args.jobs))
    return 1 if tally.total["violation"] else 0


if __name__ == "__main__":
    sys.exit(main())
