"""The results database, in the layout of OMPL's benchmark databases (``docs/sweep.md``).

OMPL's ``ompl_benchmark_statistics.py`` writes, and Planner Arena reads, the tables
``experiments`` (one problem), ``plannerConfigs`` (one planner with its settings), ``runs`` (one
row per run, a column per measurement, ``status`` an enumeration described in ``enums``) and
``progress``. A sweep's experiment is a map with a number of goals and robots, its planner
configurations are the pipelines, and each seed is a run. The table ``sweepRuns`` (which those
tools ignore) holds each run's key, for resuming, its instance, for the gap, and its message.
"""

from __future__ import annotations

import csv
import json
import math
import platform
import socket
import sqlite3
from collections.abc import Iterable
from datetime import datetime
from pathlib import Path
from typing import Any

from ..exceptions import ResultsFormatError
from .run import FIELDS, STATUSES

__all__ = ["CSV_COLUMNS", "ResultsDB"]

_SCHEMA = """
CREATE TABLE IF NOT EXISTS experiments
    (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512), totaltime REAL, timelimit REAL, memorylimit REAL,
     runcount INTEGER, version VARCHAR(128), hostname VARCHAR(1024), cpuinfo TEXT, date DATETIME,
     seed VARCHAR(24), setup TEXT, map VARCHAR(512), goals INTEGER, robots INTEGER);
CREATE TABLE IF NOT EXISTS plannerConfigs
    (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512) NOT NULL, settings TEXT);
CREATE TABLE IF NOT EXISTS enums
    (name VARCHAR(512), value INTEGER, description TEXT, PRIMARY KEY (name, value));
CREATE TABLE IF NOT EXISTS runs
    (id INTEGER PRIMARY KEY AUTOINCREMENT, experimentid INTEGER, plannerid INTEGER,
     time REAL, memory REAL, status ENUM, solved BOOLEAN, correct_solution BOOLEAN, solution_length REAL,
     gap REAL, makespan REAL, check_time REAL, seed INTEGER, solution_segments INTEGER, failed_segments INTEGER,
     fallback_segments INTEGER,
     FOREIGN KEY (experimentid) REFERENCES experiments(id) ON DELETE CASCADE,
     FOREIGN KEY (plannerid) REFERENCES plannerConfigs(id) ON DELETE CASCADE);
CREATE TABLE IF NOT EXISTS progress
    (runid INTEGER, time REAL, PRIMARY KEY (runid, time),
     FOREIGN KEY (runid) REFERENCES runs(id) ON DELETE CASCADE);
CREATE TABLE IF NOT EXISTS sweepRuns
    (runid INTEGER PRIMARY KEY, key VARCHAR(64) NOT NULL UNIQUE, instance TEXT, message TEXT,
     FOREIGN KEY (runid) REFERENCES runs(id) ON DELETE CASCADE);
"""
#: The row fields that OMPL names otherwise (its properties ``solution length REAL``, ``correct
#: solution BOOLEAN``, ``solution segments INTEGER``): their ``runs`` columns carry OMPL's names so
#: that Planner Arena plots them with OMPL's planners; the CSV keeps the short names.
OMPL_NAMES = {"length": "solution_length", "checked": "correct_solution", "segments": "solution_segments"}
#: The measured fields stored in ``runs`` (the row fields less the message, which is in ``sweepRuns``).
_RUN_FIELDS = tuple(f for f in FIELDS if f != "message")
_RUN_COLUMNS = tuple(OMPL_NAMES.get(f, f) for f in _RUN_FIELDS)
#: The columns of ``results.csv``, in order.
CSV_COLUMNS = ("key", "experiment", "map", "goals", "robots", "pipeline", "seed", "status", "solved", "checked",
               "length", "gap", "makespan", "time", "check_time", "memory", "segments", "failed_segments",
               "fallback_segments", "message")


def _cpuinfo() -> str:
    """The processor's model name, as OMPL records it (``/proc/cpuinfo`` where there is one)."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


class ResultsDB:
    """The database of a sweep folder: created if missing, added to if not."""

    def __init__(self, path: Path):
        self.path = path
        self.conn = sqlite3.connect(path)
        self.conn.execute("PRAGMA foreign_keys = ON")
        self.conn.executescript(_SCHEMA)
        columns = {row[1] for row in self.conn.execute("PRAGMA table_info(runs)")}
        if not set(_RUN_COLUMNS) <= columns:
            self.conn.close()
            missing = tuple(sorted(set(_RUN_COLUMNS) - columns))
            raise ResultsFormatError(f"its runs table lacks the columns {', '.join(missing)} (written by an older "
                                     "multigoal?); sweep into a new folder or move the file away", path=path,
                                     missing=missing)
        self.conn.executemany("INSERT OR IGNORE INTO enums VALUES ('status', ?, ?)", list(enumerate(STATUSES)))
        self.conn.commit()

    def close(self) -> None:
        self.conn.close()

    def experiment(self, name: str, setup: dict[str, Any], *, timelimit: float | None, memorylimit: float | None,
                   seeds: Iterable[int], version: str) -> int:
        """The id of the experiment of this name and setup, added if new."""
        text = json.dumps(setup, sort_keys=True)
        found = self.conn.execute("SELECT id FROM experiments WHERE name = ? AND setup = ?", (name, text)).fetchone()
        if found:
            return int(found[0])
        seed_list = list(seeds)
        cur = self.conn.execute(
            "INSERT INTO experiments (name, totaltime, timelimit, memorylimit, runcount, version, hostname, cpuinfo, "
            "date, seed, setup, map, goals, robots) VALUES (?, 0, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
            (name, timelimit or 0.0, memorylimit or 0.0, len(seed_list), version, socket.gethostname(), _cpuinfo(),
             datetime.now().strftime("%Y-%m-%d %H:%M:%S"), str(seed_list[0]), text, setup["map"], setup["goals"],
             setup["robots"]))
        return int(cur.lastrowid or 0)

    def planner(self, name: str, settings: dict[str, Any]) -> int:
        """The id of the planner configuration of this name and settings, added if new."""
        text = json.dumps(settings, sort_keys=True)
        found = self.conn.execute("SELECT id FROM plannerConfigs WHERE name = ? AND settings = ?",
                                  (name, text)).fetchone()
        if found:
            return int(found[0])
        return int(self.conn.execute("INSERT INTO plannerConfigs (name, settings) VALUES (?, ?)",
                                     (name, text)).lastrowid or 0)

    def done_keys(self) -> set[str]:
        """The keys of the runs already in the database."""
        return {row[0] for row in self.conn.execute("SELECT key FROM sweepRuns")}

    def add(self, key: str, instance: str, experiment: int, planner: int, seed: int, row: dict[str, Any]) -> None:
        """Store one run's row (committed at once: an interrupted sweep keeps it)."""
        values = [STATUSES.index(v) if c == "status" else v for c, v in ((c, row[c]) for c in _RUN_FIELDS)]
        cur = self.conn.execute(
            f"INSERT INTO runs (experimentid, plannerid, seed, {', '.join(_RUN_COLUMNS)}) "
            f"VALUES (?, ?, ?, {', '.join('?' * len(_RUN_COLUMNS))})", (experiment, planner, seed, *values))
        self.conn.execute("INSERT INTO sweepRuns (runid, key, instance, message) VALUES (?, ?, ?, ?)",
                          (cur.lastrowid, key, instance, row.get("message")))
        self.conn.commit()

    def finish(self) -> None:
        """Gaps and the experiments' total times, from every run in the database."""
        best: dict[str, float] = {}
        rows = self.conn.execute("SELECT r.id, s.instance, r.solution_length, r.solved AND r.correct_solution "
                                 "FROM runs r JOIN sweepRuns s ON s.runid = r.id").fetchall()
        for _, instance, length, good in rows:
            if good and length is not None and length > 0:
                best[instance] = min(best.get(instance, math.inf), length)
        # the gap of a solved, checked run to the best such run of its instance; none for the others
        self.conn.executemany("UPDATE runs SET gap = ? WHERE id = ?",
                              [(length / best[instance] - 1.0 if good and instance in best and length else None, rid)
                               for rid, instance, length, good in rows])
        self.conn.execute("UPDATE experiments SET totaltime = (SELECT COALESCE(SUM(COALESCE(time, 0) + "
                          "COALESCE(check_time, 0)), 0) FROM runs WHERE runs.experimentid = experiments.id)")
        self.conn.commit()

    def rows(self) -> list[dict[str, Any]]:
        """Every run as a row of :data:`CSV_COLUMNS`, by experiment, pipeline and seed."""
        cur = self.conn.execute(
            "SELECT s.key, e.name, e.map, e.goals, e.robots, p.name, r.seed, r.status, r.solved, r.correct_solution, "
            "r.solution_length, r.gap, r.makespan, r.time, r.check_time, r.memory, r.solution_segments, "
            "r.failed_segments, r.fallback_segments, "
            "s.message FROM runs r JOIN sweepRuns s ON s.runid = r.id JOIN experiments e ON e.id = r.experimentid "
            "JOIN plannerConfigs p ON p.id = r.plannerid ORDER BY r.experimentid, r.plannerid, r.seed")
        out = []
        for values in cur:
            row = dict(zip(CSV_COLUMNS, values, strict=True))
            row["status"] = STATUSES[row["status"]]
            for flag in ("solved", "checked"):
                row[flag] = None if row[flag] is None else bool(row[flag])
            out.append(row)
        return out

    def write_csv(self, path: Path) -> None:
        """``results.csv``: :meth:`rows`, with a header."""
        from ..io._files import replacing

        with replacing(path) as temp, temp.open("w", newline="", encoding="utf-8") as f:
            writer = csv.DictWriter(f, CSV_COLUMNS)
            writer.writeheader()
            writer.writerows(self.rows())
