"""Suite ``scale``: 10..2000 goals on a 512x512 MovingAI map and a generated 1024x1024 map; time
and peak memory per instance and per stage, and the fitted growth exponents.

Peak memory is the peak resident set size (RSS, ``/proc/self/statm``) above its value before the
call, sampled every 2 ms by a thread in the process that plans: it sees the Rust core's memory,
which ``tracemalloc`` does not. Where ``/proc`` is absent it is NaN. The stages run one after the
other inside one call of the core (distances, order, then the segments, each planned and
enhanced in turn), so each sample is given to the stage whose interval, laid end to end from the
plan's ``timings_ms``, holds it; a stage shorter than the sampling period may get no sample (NaN).
"""

from __future__ import annotations

import math
import os
import threading
import time
from collections.abc import Callable
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING, Any, Final

import numpy as np

from .core import Params, Row, Summary, Suite, Task, checked, fmt, groups, invalid, line_figure, mean, register

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from ..grid import OccupancyGrid

GOALS = (10, 100, 500, 1000, 2000)
STAGES = ("distances", "order", "paths", "enhance", "total")
#: Stages as they follow each other in time: paths and enhance alternate per segment.
PHASES = ("distances", "order", "segments")
#: RSS sampling period, seconds.
PERIOD = 0.002
#: The ordering at scale: the GA's generations grow too slow past a few hundred goals.
ORDER: Final = "best"


@lru_cache(maxsize=4)
def scale_map(data: str, name: str) -> OccupancyGrid:
    """The shared 512x512 map, or ``generated-1024``: random 10% obstacles, seed 0."""
    from ..grid import OccupancyGrid

    if name == "generated-1024":
        grid = OccupancyGrid(np.random.default_rng(0).random((1024, 1024)) < 0.10)
    else:
        grid = OccupancyGrid.load(Path(data) / "movingai" / "maps" / f"{name}.map")
    grid.model(0.5)
    return grid


def _rss_bytes() -> float:
    """The resident set size of this process, NaN without ``/proc``."""
    try:
        with open("/proc/self/statm", encoding="ascii") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError):
        return math.nan


def sampled_rss(fn: Callable[[], Any]) -> tuple[Any, float, float, list[tuple[float, float]]]:
    """``fn()``, its wall seconds, the RSS before it (bytes), and the samples ``(seconds since
    the start, RSS bytes)`` taken every :data:`PERIOD` while it ran (and one at its end)."""
    base, samples, stop = _rss_bytes(), [], threading.Event()
    t = time.perf_counter()

    def sample() -> None:
        while not stop.wait(PERIOD):
            samples.append((time.perf_counter() - t, _rss_bytes()))

    thread = threading.Thread(target=sample, daemon=True)
    thread.start()
    try:
        out = fn()
    finally:
        seconds = time.perf_counter() - t
        stop.set()
        thread.join()
    samples.append((seconds, _rss_bytes()))
    return out, seconds, base, samples


def _mib(peak: float, base: float) -> float:
    return max(0.0, peak - base) / 2**20


def phase_peaks(samples: list[tuple[float, float]], base: float, timings_ms: dict[str, float]) -> dict[str, float]:
    """Peak RSS MiB above ``base`` per entry of :data:`PHASES`, the phases laid end to end from
    the call's start by the plan's stage timings (``segments`` = paths + enhance)."""
    lengths = [timings_ms.get("distances", 0.0), timings_ms.get("order", 0.0),
               timings_ms.get("paths", 0.0) + timings_ms.get("enhance", 0.0)]
    out, start = {}, 0.0
    for phase, ms in zip(PHASES, lengths, strict=True):
        end = start + ms / 1e3
        inside = [rss for t, rss in samples if start <= t <= end]
        out[phase] = _mib(max(inside), base) if inside else math.nan
        start = end
    return out


def scale_tasks(p: Params) -> list[Task]:
    """Goal counts x the two maps (quick: 10 and 20 goals on the 512x512 map)."""
    maps, goals = (("random512-10-0",), (10, 20)) if p.quick else (("random512-10-0", "generated-1024"), GOALS)
    tasks: list[Task] = []
    for m in maps:
        for n in goals:
            for k in range(p.count(3)):
                tasks.append(Task("scale", len(tasks), p.seed + k, {"data": str(p.data), "map": m, "goals": n,
                                                                     "instance": k}))
    return tasks


def scale_run(task: Task) -> list[Row]:
    """One plan with ``order='best'``: seconds, peak RSS MiB, the stage timings, the check."""
    from .. import api

    grid = scale_map(task["data"], task["map"])
    goals = api.random_goals(grid, task["goals"], seed=task.seed)
    plan, seconds, base, samples = sampled_rss(lambda: api.plan(grid, goals, order=ORDER, seed=task.seed))
    stages = {f"{s}_ms": plan.timings_ms.get(s, math.nan) for s in STAGES}
    peaks = {f"{p}_peak_mib": v for p, v in phase_peaks(samples, base, plan.timings_ms).items()}
    return [{k: v for k, v in task.settings.items() if k != "data"} | {"seed": task.seed, "order": ORDER,
            "seconds": seconds, "peak_rss_mib": _mib(max(rss for _, rss in samples), base), **peaks, **stages,
            "status": str(plan.status), "length": plan.length, **checked(grid, plan)}]


def exponent(rows: list[Row], column: str = "seconds") -> float:
    """The slope of log(column) against log(goals): the column grows as goals ** exponent."""
    pairs = [(math.log(r["goals"]), math.log(max(r[column], 1e-9))) for r in rows if math.isfinite(r[column])]
    if len({x for x, _ in pairs}) < 2:
        return math.nan
    return float(np.polyfit([x for x, _ in pairs], [y for _, y in pairs], 1)[0])


def scale_summary(rows: list[Row]) -> Summary:
    """Per map and goal count: seconds, peak MiB (whole call and per phase), stage ms; one note
    per map with the fitted exponents of the time, of each stage's time and of the peak."""
    out = [[m, n, fmt(mean(r["seconds"] for r in rs), 3), fmt(mean(r["peak_rss_mib"] for r in rs), 1),
            *[fmt(mean(r[f"{p}_peak_mib"] for r in rs), 1) for p in PHASES],
            *[fmt(mean(r[f"{s}_ms"] for r in rs), 1) for s in STAGES], invalid(rs)]
           for (m, n), rs in groups(rows, "map", "goals").items()]
    fits = []
    for (m,), rs in groups(rows, "map").items():
        parts = [f"time ~ goals^{fmt(exponent(rs))}",
                 *[f"{s} ~ goals^{fmt(exponent(rs, f'{s}_ms'))}" for s in STAGES[:-1]],
                 f"peak RSS ~ goals^{fmt(exponent(rs, 'peak_rss_mib'))}"]
        fits.append(f"{m}: " + ", ".join(parts))
    return Summary(["map", "goals", "seconds", "peak RSS MiB", *[f"{p} peak MiB" for p in PHASES],
                    *[f"{s} ms" for s in STAGES], "invalid"], out,
                   [f"`multigoal.plan(order='{ORDER}')`; peak RSS above the start of the call, sampled every "
                    f"{PERIOD * 1e3:g} ms in the planning process, for the whole call and per phase (phases laid end "
                    "to end by the stage timings; segments = paths + enhance, which alternate); stage ms: the plan's "
                    "`timings_ms`.", "Fitted growth: " + "; ".join(fits)])


def scale_figure(rows: list[Row]) -> Figure:
    """Seconds against goals, log-log, one line per map."""
    series = {}
    for (m,), rs in groups(rows, "map").items():
        cells = groups(rs, "goals")
        series[m] = ([float(k[0]) for k in cells], [mean(r["seconds"] for r in v) for v in cells.values()])
    return line_figure(series, title="planning time against goals", xlabel="goals", ylabel="seconds", logx=True,
                       logy=True)


SCALE = register(Suite("scale", "10..2000 goals on 512x512 and 1024x1024 maps: time, memory, growth", scale_tasks,
                       scale_run, scale_summary, scale_figure, ("movingai",)))
