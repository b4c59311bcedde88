"""The independent judge of plans: brute-force geometry (``geometry_oracle``), its own
8-connected graph, Dijkstra, travelling-salesman brute force and continuous-time separation.

Nothing here calls the planners' or the project checker's code; the only inputs are the map,
the request and the returned plan. Every function returns a list of :class:`Problem`.
"""

from __future__ import annotations

import heapq
import itertools
from collections import deque
from dataclasses import dataclass
from typing import Any

import numpy as np

from geometry_oracle import EPS, free_cells, pieces_free

#: Relative tolerance on lengths and distances computed two ways from the same points.
LEN_TOL = 1e-9
#: Directions of the 8-connected moves, each undirected edge once.
_HALF_MOVES = ((1, 0), (1, 1), (0, 1), (-1, 1))


@dataclass(frozen=True)
class Problem:
    """One disagreement: ``kind`` names the property, ``message`` gives the coordinates."""

    kind: str
    message: str

    def __str__(self) -> str:
        return f"{self.kind}: {self.message}"


def _close(a: float, b: float) -> bool:
    return abs(a - b) <= LEN_TOL * max(1.0, abs(a), abs(b))


def polyline_length(path: np.ndarray) -> float:
    """Sum of the piece lengths of a ``(k, 2)`` polyline."""
    path = np.asarray(path, float).reshape(-1, 2)
    return float(np.hypot(*np.diff(path, axis=0).T).sum()) if len(path) > 1 else 0.0


class Graph8:
    """The 8-connected graph of free cell centres at a clearance (a move is an edge iff both
    centres are free points and the straight move is a free segment), rebuilt from the oracle's
    geometry. Goal validation, A*, geodesic distances and ``random_goals`` are defined on it."""

    def __init__(self, blocked: np.ndarray, clearance: float):
        self.blocked = np.asarray(blocked, bool)
        self.h, self.w = self.blocked.shape
        self.free = free_cells(self.blocked, clearance)
        self.neighbours: list[list[tuple[int, float]]] = [[] for _ in range(self.h * self.w)]
        self._add_moves(clearance)
        self.label, self.sizes = self._components()
        self._dist: dict[int, np.ndarray] = {}

    def index(self, cell) -> int:
        return int(cell[1]) * self.w + int(cell[0])

    def _add_moves(self, clearance: float) -> None:
        """Every unit move between free centres, tested in one vectorised batch."""
        ys, xs = np.nonzero(self.free)
        starts, ends = [], []
        for dx, dy in _HALF_MOVES:
            nx, ny = xs + dx, ys + dy
            inside = (nx >= 0) & (nx < self.w) & (ny >= 0) & (ny < self.h)
            ok = inside.copy()
            ok[inside] = self.free[ny[inside], nx[inside]]
            starts.append(np.column_stack([xs[ok], ys[ok]]))
            ends.append(np.column_stack([nx[ok], ny[ok]]))
        a, b = np.vstack(starts).astype(float), np.vstack(ends).astype(float)
        good = pieces_free(self.blocked, clearance, a, b)
        for (ax, ay), (bx, by) in zip(a[good].astype(int), b[good].astype(int), strict=True):
            i, j = ay * self.w + ax, by * self.w + bx
            cost = 1.0 if ax == bx or ay == by else float(np.sqrt(2.0))
            self.neighbours[i].append((j, cost))
            self.neighbours[j].append((i, cost))

    def _components(self) -> tuple[np.ndarray, list[int]]:
        """Breadth-first labels of the free cells and the size of each component."""
        label = np.full(self.h * self.w, -1)
        sizes: list[int] = []
        for s in np.flatnonzero(self.free.ravel()):
            if label[s] >= 0:
                continue
            label[s], queue, size = len(sizes), deque([s]), 0
            while queue:
                u = queue.popleft()
                size += 1
                for v, _ in self.neighbours[u]:
                    if label[v] < 0:
                        label[v] = len(sizes)
                        queue.append(v)
            sizes.append(size)
        return label, sizes

    def is_free(self, cell) -> bool:
        x, y = int(cell[0]), int(cell[1])
        return 0 <= x < self.w and 0 <= y < self.h and bool(self.free[y, x])

    def component(self, cell) -> int:
        """Component label of a cell, -1 if it is off the map or not free."""
        return int(self.label[self.index(cell)]) if self.is_free(cell) else -1

    def distances(self, source) -> np.ndarray:
        """Shortest 8-connected path lengths (octile costs) from ``source`` to every cell."""
        s = self.index(source)
        if s not in self._dist:
            dist = np.full(self.h * self.w, np.inf)
            dist[s] = 0.0
            heap = [(0.0, s)]
            while heap:
                d, u = heapq.heappop(heap)
                if d > dist[u]:
                    continue
                for v, cost in self.neighbours[u]:
                    if d + cost < dist[v]:
                        dist[v] = d + cost
                        heapq.heappush(heap, (d + cost, v))
            self._dist[s] = dist
        return self._dist[s]

    def distance(self, a, b) -> float:
        return float(self.distances(a)[self.index(b)])


# ------------------------------------------------------------------------------- inputs ----

def goal_problems(graph: Graph8, goals: np.ndarray, minimum: int) -> list[str]:
    """Why a goal set is invalid by the README's rules (empty: valid): fewer than ``minimum``
    goals, off the map, not free at the clearance, duplicated, or not mutually reachable."""
    goals = np.asarray(goals).reshape(-1, 2)
    out = []
    if len(goals) < minimum:
        out.append(f"{len(goals)} goals, fewer than {minimum}")
    if not np.all(goals == np.round(goals)):
        return out + ["a goal is not a cell"]
    cells = [tuple(int(v) for v in g) for g in goals]
    for i, g in enumerate(cells):
        if not graph.is_free(g):
            out.append(f"goal {i} {g} is off the map or not free at the clearance")
    if len(set(cells)) < len(cells):
        out.append("duplicate goals")
    labels = {graph.component(g) for g in cells if graph.is_free(g)}
    if len(labels) > 1:
        out.append(f"goals lie in {len(labels)} different components")
    return out


def start_problems(graph: Graph8, goals: np.ndarray, starts: np.ndarray, radius: float) -> list[str]:
    """Why given fleet starts are invalid (empty: valid): not free, closer than twice the robot
    radius, or not reachable from the goals."""
    starts = np.asarray(starts).reshape(-1, 2)
    out = []
    goal_labels = {graph.component(g) for g in np.asarray(goals).reshape(-1, 2)}
    for i, s in enumerate(starts):
        if not graph.is_free(s):
            out.append(f"start {i} {tuple(s)} is off the map or not free")
        elif goal_labels and graph.component(s) not in goal_labels:
            out.append(f"start {i} {tuple(s)} cannot reach the goals")
    for i, j in itertools.combinations(range(len(starts)), 2):
        d = float(np.hypot(*(starts[i] - starts[j])))
        if d == 0 or d < 2 * radius - EPS:
            out.append(f"starts {i} and {j} are {d:.6g} apart, closer than 2 r = {2 * radius}")
    return out


# -------------------------------------------------------------------------------- paths ----

def path_problems(blocked: np.ndarray, clearance: float, path, start, end, length: float | None,
                  where: str) -> list[Problem]:
    """A polyline from ``start`` to ``end``: non-empty, its ends exactly there, every piece free,
    its reported ``length`` (if given) equal to its true length."""
    path = np.asarray(path, float).reshape(-1, 2)
    if len(path) == 0:
        return [Problem("path", f"{where}: empty path")]
    out = []
    if np.abs(path[0] - start).max() > EPS or np.abs(path[-1] - end).max() > EPS:
        out.append(Problem("endpoint", f"{where}: runs {path[0].tolist()} -> {path[-1].tolist()}, "
                                       f"expected {list(start)} -> {list(end)}"))
    a, b = (path, path) if len(path) == 1 else (path[:-1], path[1:])
    free = pieces_free(blocked, clearance, a, b)
    if not free.all():
        k = int(np.flatnonzero(~free)[0])
        out.append(Problem("collision", f"{where}: piece {k} {a[k].tolist()} -> {b[k].tolist()} is not free "
                                        f"at clearance {clearance}"))
    if length is not None and not _close(polyline_length(path), float(length)):
        out.append(Problem("length", f"{where}: reported length {length!r}, true {polyline_length(path)!r}"))
    return out


def is_subsequence(short: np.ndarray, long: np.ndarray) -> bool:
    """Whether the points of ``short`` occur in ``long`` in order."""
    it = iter(map(tuple, np.asarray(long, float).reshape(-1, 2)))
    return all(any(q == p for q in it) for p in map(tuple, np.asarray(short, float).reshape(-1, 2)))


def enhancement_problems(segment: Any, enhance: str, where: str) -> list[Problem]:
    """The documented guarantees of each enhancement against the initial path: ``none`` keeps
    it, ``pem`` keeps a subsequence of it and is never longer, ``taut`` is never longer."""
    initial = segment.initial_path
    if initial is None or len(initial) == 0:
        return []
    out = []
    path = np.asarray(segment.path, float).reshape(-1, 2)
    initial_length = polyline_length(initial)
    best = segment.length if segment.optimal_length is None else segment.optimal_length
    if enhance == "none" and not np.array_equal(path, np.asarray(initial, float).reshape(-1, 2)):
        out.append(Problem("enhance", f"{where}: enhance=none changed the path"))
    if enhance == "pem" and not is_subsequence(path, initial):
        out.append(Problem("enhance", f"{where}: the PEM path is not a subsequence of the initial path"))
    if enhance in ("pem", "taut") and best > initial_length * (1 + LEN_TOL) + EPS:
        out.append(Problem("enhance", f"{where}: {enhance} made the path longer ({best!r} > {initial_length!r})"))
    return out


def optimality_problems(graph: Graph8, segment: Any, planner: str, enhance: str, where: str) -> list[Problem]:
    """Lengths against the oracle's shortest paths: an A* or JPS path (not enhanced) is exactly
    the 8-connected optimum; the exact planner is never longer than it nor shorter than the straight
    line; no path is shorter than the straight line."""
    a, b = np.asarray(segment.from_, float), np.asarray(segment.to, float)
    straight = float(np.hypot(*(b - a)))
    best = segment.length if segment.optimal_length is None else segment.optimal_length
    out = []
    if best < straight * (1 - LEN_TOL) - EPS:
        out.append(Problem("optimality", f"{where}: length {best!r} below the straight line {straight!r}"))
    if segment.optimal_length is not None and segment.optimal_length > segment.length * (1 + LEN_TOL) + EPS:
        out.append(Problem("length", f"{where}: optimal_length {segment.optimal_length!r} "
                                     f"above length {segment.length!r}"))
    if segment.status != "ok" or enhance != "none" or planner not in ("astar", "jps", "exact"):
        return out
    if not (np.all(a == np.round(a)) and np.all(b == np.round(b))):
        return out
    grid_optimum = graph.distance(a.astype(int), b.astype(int))
    if planner in ("astar", "jps") and not _close(segment.length, grid_optimum):
        out.append(Problem("optimality", f"{where}: {planner} length {segment.length!r}, "
                                         f"8-connected optimum {grid_optimum!r}"))
    if planner == "exact" and np.isfinite(grid_optimum) and best > grid_optimum * (1 + LEN_TOL) + EPS:
        out.append(Problem("optimality", f"{where}: exact length {best!r} "
                                         f"above the 8-connected optimum {grid_optimum!r}"))
    return out


# -------------------------------------------------------------------------------- tours ----

def tour_cost(d: np.ndarray, tour) -> float:
    """Length of the closed tour ``tour`` under the matrix ``d``."""
    tour = list(tour)
    return float(sum(d[tour[k], tour[(k + 1) % len(tour)]] for k in range(len(tour))))


def optimal_tour_cost(d: np.ndarray) -> float:
    """Brute force over every closed tour from node 0 (n <= 9)."""
    n = len(d)
    if n <= 2:
        return tour_cost(d, range(n))
    perms = np.array(list(itertools.permutations(range(1, n))))
    full = np.column_stack([np.zeros(len(perms), int), perms, np.zeros(len(perms), int)])
    return float(d[full[:, :-1], full[:, 1:]].sum(axis=1).min())


def distance_matrix(graph: Graph8, goals: np.ndarray, distance: str) -> np.ndarray:
    """What an ordering minimises: straight lines, or the oracle's 8-connected path lengths."""
    goals = np.asarray(goals, float).reshape(-1, 2)
    if distance == "euclidean":
        return np.hypot(goals[:, None, 0] - goals[None, :, 0], goals[:, None, 1] - goals[None, :, 1])
    return np.array([[graph.distance(g.astype(int), h.astype(int)) for h in goals] for g in goals])


def ordering_problems(graph: Graph8, goals: np.ndarray, tour: list[int], order: str, distance: str) -> list[Problem]:
    """``given`` keeps the input order; ``nearest`` always moves to a nearest unvisited goal;
    ``exact`` is an optimal tour (by brute force) for the chosen distance."""
    n = len(goals)
    if order == "given" and list(tour) != list(range(n)):
        return [Problem("order", f"order=given produced tour {tour}")]
    if order not in ("nearest", "exact") or n > 9:
        return []
    d = distance_matrix(graph, goals, distance)
    if order == "exact":
        best, got = optimal_tour_cost(d), tour_cost(d, tour)
        if got > best * (1 + LEN_TOL) + EPS:
            return [Problem("order", f"order=exact tour {tour} costs {got!r}, the optimum is {best!r}")]
        return []
    left = set(range(n)) - {tour[0]}
    for cur, nxt in itertools.pairwise(tour):
        nearest = min(d[cur, j] for j in left)
        if d[cur, nxt] > nearest * (1 + LEN_TOL) + EPS:
            return [Problem("order", f"order=nearest went {cur} -> {nxt} ({d[cur, nxt]!r}) past a goal at {nearest!r}")]
        left.discard(nxt)
    return []


def status_problems(plan: Any) -> list[Problem]:
    """The plan status follows from the segment statuses; failed segments have no path."""
    statuses = [s.status for s in plan.segments]
    failed = statuses.count("failed")
    expect = "ok" if failed == 0 else ("failed" if failed == len(statuses) else "partial")
    out = [] if plan.status == expect else [Problem("status", f"plan status {plan.status!r}, segments say {expect!r}")]
    for k, s in enumerate(plan.segments):
        if s.status not in ("ok", "fallback", "failed"):
            out.append(Problem("status", f"segment {k}: unknown status {s.status!r}"))
        if s.status == "failed" and (len(s.path) or s.length != 0 or not s.message):
            out.append(Problem("status", f"segment {k}: failed but has a path, a length or no message"))
    return out


def length_problems(plan: Any) -> list[Problem]:
    """Robot lengths are the sums of their segments, the plan length the sum of the robots."""
    out = []
    for r in plan.robots:
        total = sum(s.length for s in r.segments)
        if not _close(total, r.length):
            out.append(Problem("length", f"robot {r.id}: length {r.length!r}, its segments sum to {total!r}"))
    total = sum(r.length for r in plan.robots)
    if not _close(total, plan.length):
        out.append(Problem("length", f"plan length {plan.length!r}, robots sum to {total!r}"))
    return out


def segment_problems(blocked, clearance, goals, r, k, s, enhance) -> list[Problem]:
    """One segment of robot ``r``: its goal is where it ends, and if it has a path, the path
    and the initial path are free, join its ends and have true lengths."""
    where = f"robot {r} segment {k}"
    out = []
    if s.to_goal is not None and (not 0 <= s.to_goal < len(goals) or tuple(goals[s.to_goal]) != tuple(s.to)):
        out.append(Problem("goal", f"{where}: claims goal {s.to_goal} but ends at {s.to}"))
    if s.status == "failed":
        return out
    out += path_problems(blocked, clearance, s.path, s.from_, s.to, s.length, where)
    if s.initial_path is not None:
        out += path_problems(blocked, clearance, s.initial_path, s.from_, s.to, None, where + " initial path")
    return out + enhancement_problems(s, enhance, where)


def tour_problems(blocked: np.ndarray, clearance: float, goals: np.ndarray, plan: Any, options: dict[str, Any],
                  graph: Graph8) -> list[Problem]:
    """A single-robot closed tour: one robot starting at a goal, its tour a permutation of all
    goals, one segment per leg in tour order ending back at the first goal, every non-failed
    segment sound and as short as its planner promises, the ordering as promised."""
    goals = np.asarray(goals, float).reshape(-1, 2)
    n = len(goals)
    out = status_problems(plan) + length_problems(plan)
    if len(plan.robots) != 1:
        return out + [Problem("tour", f"{len(plan.robots)} robots for a single-robot plan")]
    robot = plan.robots[0]
    tour = list(robot.tour)
    if sorted(tour) != list(range(n)):
        return out + [Problem("tour", f"tour {tour} is not a permutation of the {n} goals")]
    if tuple(robot.start) != tuple(goals[tour[0]]):
        out.append(Problem("tour", f"robot starts at {robot.start}, not at its first goal {goals[tour[0]]}"))
    if len(robot.segments) != n:
        return out + [Problem("tour", f"{len(robot.segments)} segments for a closed tour of {n} goals")]
    planner, enhance = options.get("planner", "bnm"), options.get("enhance", "pem")
    for k, s in enumerate(robot.segments):
        a, b = tour[k], tour[(k + 1) % n]
        if tuple(s.from_) != tuple(goals[a]) or tuple(s.to) != tuple(goals[b]) or s.to_goal != b:
            out.append(Problem("tour", f"segment {k} runs {s.from_} -> {s.to} (goal {s.to_goal}), "
                                       f"expected goal {a} -> {b}"))
            continue
        out += segment_problems(blocked, clearance, goals, 0, k, s, enhance)
        if s.status != "failed":
            out += optimality_problems(graph, s, planner, enhance, f"segment {k}")
    out += ordering_problems(graph, goals, tour, options.get("order", "ga"), options.get("distance", "euclidean"))
    return out


def incomplete_problems(plan_segments, planner: str, fallback: str) -> list[Problem]:
    """With every goal in one component, a complete planner (A*, JPS, Theta* on the same graph,
    the exact planner short of its time limit) or a complete fallback never leaves a segment
    failed."""
    complete = planner in ("astar", "jps", "theta", "exact") or fallback in ("astar", "jps", "theta")
    out = []
    for k, s in enumerate(plan_segments):
        if complete and s.status == "failed" and "time limit" not in s.message:
            out.append(Problem("incomplete", f"segment {k} failed between reachable goals: {s.message}"))
    return out


# -------------------------------------------------------------------------------- fleets ---

def _dedupe(points: np.ndarray) -> np.ndarray:
    """Consecutive repeats (waits) removed."""
    points = np.asarray(points, float).reshape(-1, 2)
    if len(points) < 2:
        return points
    keep = np.concatenate([[True], np.any(np.abs(np.diff(points, axis=0)) > 1e-12, axis=1)])
    return points[keep]


def min_separation(ta: np.ndarray, tb: np.ndarray) -> tuple[float, float]:
    """Exact minimum centre distance of two timed trajectories ``(k, 3)`` of ``[t, x, y]``
    (each held at its first point before its start and parked at its last point after its end),
    and the start of the interval where it occurs. Between merged breakpoints both move
    linearly, so the relative position is a straight piece whose distance to 0 is exact."""
    times = np.union1d(ta[:, 0], tb[:, 0])
    if len(times) == 1:
        times = np.array([times[0], times[0]])

    def at(tr):
        return np.column_stack([np.interp(times, tr[:, 0], tr[:, 1]), np.interp(times, tr[:, 0], tr[:, 2])])

    d = at(ta) - at(tb)
    p, q = d[:-1], d[1:]
    u = q - p
    l2 = np.einsum("ij,ij->i", u, u)
    s = np.clip(np.where(l2 > 0, -np.einsum("ij,ij->i", p, u) / np.where(l2 > 0, l2, 1.0), 0.0), 0.0, 1.0)
    dist = np.hypot(p[:, 0] + s * u[:, 0], p[:, 1] + s * u[:, 1])
    k = int(np.argmin(dist))
    return float(dist[k]), float(times[k])


def trajectory_problems(blocked: np.ndarray, clearance: float, r: int, traj: np.ndarray) -> list[Problem]:
    """Times from 0, never backwards, no jumps, speed at most 1, every piece free."""
    where = f"robot {r} trajectory"
    if traj.ndim != 2 or traj.shape[1] != 3 or len(traj) == 0 or not np.all(np.isfinite(traj)):
        return [Problem("time", f"{where}: not a finite (k, 3) array")]
    out = []
    if abs(traj[0, 0]) > EPS:
        out.append(Problem("time", f"{where}: starts at t = {traj[0, 0]!r}"))
    dt = np.diff(traj[:, 0])
    step = np.hypot(*np.diff(traj[:, 1:], axis=0).T)
    if np.any(dt < 0):
        out.append(Problem("time", f"{where}: time runs backwards at point {int(np.argmax(dt < 0)) + 1}"))
    if np.any((dt <= 0) & (step > 1e-12)):
        out.append(Problem("time", f"{where}: jumps at point {int(np.argmax((dt <= 0) & (step > 1e-12))) + 1}"))
    fast = step > dt * (1 + 1e-9) + 1e-12
    if np.any(fast & (dt > 0)):
        k = int(np.argmax(fast & (dt > 0)))
        out.append(Problem("speed", f"{where}: piece {k} covers {step[k]!r} in {dt[k]!r}"))
    trace = _dedupe(traj[:, 1:])
    free = pieces_free(blocked, clearance, trace, trace) if len(trace) == 1 else \
        pieces_free(blocked, clearance, trace[:-1], trace[1:])
    if not free.all():
        k = int(np.flatnonzero(~free)[0])
        out.append(Problem("collision", f"{where}: piece {k} from {trace[k].tolist()} is not free at {clearance}"))
    return out


def fleet_robot_problems(blocked, clearance, goals, robot, settings, enhance) -> list[Problem]:
    """One robot of a fleet: segments contiguous from its start, each sound; its trajectory
    follows exactly its segment paths (or stays at the start if it failed); closed tours end at
    the start, open ones at a goal."""
    r, out = robot.id, []
    traj = None if robot.trajectory is None else np.asarray(robot.trajectory, float)
    if traj is None:
        return [Problem("trajectory", f"robot {r}: a fleet robot without a trajectory")]
    out += trajectory_problems(blocked, clearance, r, traj)
    if len(traj) and tuple(traj[0, 1:]) != tuple(robot.start):
        out.append(Problem("start", f"robot {r}: trajectory starts at {traj[0, 1:].tolist()}, robot at {robot.start}"))
    at = tuple(robot.start)
    for k, s in enumerate(robot.segments):
        if tuple(s.from_) != at:
            out.append(Problem("gap", f"robot {r} segment {k} starts at {s.from_}, the robot is at {at}"))
        at = tuple(s.to)
        out += segment_problems(blocked, clearance, goals, r, k, s, enhance)
    failed = [s.status == "failed" for s in robot.segments]
    trace = _dedupe(traj[:, 1:]) if len(traj) else np.zeros((0, 2))
    if any(failed):
        if not all(failed):
            out.append(Problem("status", f"robot {r}: only some of its segments failed"))
        if len(trace) != 1 or tuple(trace[0]) != tuple(robot.start):
            out.append(Problem("trajectory", f"robot {r} failed but does not stay at its start"))
        return out
    paths = [np.asarray(s.path, float).reshape(-1, 2) for s in robot.segments]
    expect = _dedupe(np.vstack([np.asarray(robot.start, float).reshape(1, 2)] + paths))
    if expect.shape != trace.shape or np.abs(expect - trace).max(initial=0) > EPS:
        out.append(Problem("trajectory", f"robot {r}: the trajectory does not follow the segment paths"))
    if robot.segments:
        last = robot.segments[-1]
        if not settings.get("open") and (tuple(last.to) != tuple(robot.start) or last.to_goal is not None):
            out.append(Problem("tour", f"robot {r}: a closed tour ends at {last.to}, not back at {robot.start}"))
        if settings.get("open") and last.to_goal is None:
            out.append(Problem("tour", f"robot {r}: an open tour ends away from a goal"))
    reached = [s.to_goal for s in robot.segments if s.to_goal is not None]
    if reached != list(robot.tour):
        out.append(Problem("tour", f"robot {r}: segments reach {reached}, the tour says {list(robot.tour)}"))
    return out


def fleet_problems(blocked: np.ndarray, clearance: float, goals: np.ndarray, plan: Any, request: dict[str, Any],
                   graph: Graph8) -> list[Problem]:
    """A fleet plan: robots numbered in order at valid (given) starts, every robot sound, the
    goals covered as the mode says, and every pair of robots at least 2 r apart at all times."""
    goals = np.asarray(goals, float).reshape(-1, 2)
    settings = plan.settings
    radius = float(settings["robot_radius"])
    out = status_problems(plan) + length_problems(plan)
    robots = plan.robots
    if [r.id for r in robots] != list(range(len(robots))) or len(robots) != settings["robots"]:
        out.append(Problem("fleet", f"robot ids {[r.id for r in robots]} for {settings['robots']} robots"))
    starts = np.array([r.start for r in robots], float).reshape(-1, 2)
    if request.get("starts") is not None and not np.array_equal(starts, np.asarray(request["starts"], float)):
        out.append(Problem("start", f"robots start at {starts.tolist()}, asked for {request['starts']}"))
    out += [Problem("start", m) for m in start_problems(graph, goals, starts, radius)]
    enhance = request.get("enhance", "pem")
    for robot in robots:
        out += fleet_robot_problems(blocked, clearance, goals, robot, settings, enhance)
    out += coverage_problems(plan, len(goals))
    if settings.get("mode") == "visit-all" and plan.status == "ok":
        out += fleet_ordering_problems(graph, goals, plan, request)
    trajs = [np.asarray(r.trajectory, float) for r in robots if r.trajectory is not None and len(r.trajectory)]
    for i, j in itertools.combinations(range(len(trajs)), 2):
        d, t = min_separation(trajs[i], trajs[j])
        if d < 2 * radius - EPS:
            out.append(Problem("separation", f"robots {i} and {j} are {d!r} apart near t = {t!r} (2 r = {2 * radius})"))
    return out


def fleet_ordering_problems(graph: Graph8, goals: np.ndarray, plan: Any, request: dict[str, Any]) -> list[Problem]:
    """visit-all orders each robot's tour from its start like a single tour whose first node
    is the start: ``given``, ``nearest`` and ``exact`` keep their promises there too."""
    order, distance = request.get("order", "ga"), request.get("distance", "euclidean")
    out = []
    for r in plan.robots:
        nodes = np.vstack([np.asarray(r.start, float).reshape(1, 2), goals])
        for p in ordering_problems(graph, nodes, [0] + [g + 1 for g in r.tour], order, distance):
            out.append(Problem(p.kind, f"robot {r.id} (node 0 its start): {p.message}"))
    return out


def coverage_problems(plan: Any, n: int) -> list[Problem]:
    """visit-all: every robot's tour holds every goal once; split: the tours share out the
    goals, each goal to exactly one robot (for robots that were planned)."""
    tours = [list(r.tour) for r in plan.robots]
    if plan.settings.get("mode") == "visit-all":
        bad = [r.id for r, t in zip(plan.robots, tours, strict=True) if sorted(t) != list(range(n))]
        return [Problem("tour", f"visit-all: robots {bad} do not tour every goal")] if bad else []
    together = sorted(g for t in tours for g in t)
    if together == list(range(n)):
        return []
    return [Problem("tour", f"split: the tours {tours} do not share out {n} goals")]


def path_result_problems(blocked: np.ndarray, clearance: float, start, goal, result: Any, request: dict[str, Any],
                         graph: Graph8) -> list[Problem]:
    """A ``find_path`` answer: a sound path when not failed (with the planner's optimality),
    no path and a message when failed, and never failed when a complete planner could have
    found the oracle's 8-connected path."""
    start, goal = np.asarray(start, float), np.asarray(goal, float)
    planner, enhance = request.get("planner", "astar"), request.get("enhance", "none")
    reachable = np.isfinite(graph.distance(start.astype(int), goal.astype(int)))
    if result.status == "failed":
        sound = result.message and len(result.path) == 0
        out = [] if sound else [Problem("status", "failed with a path or no message")]
        return out + (incomplete_problems([result], planner, request.get("fallback", "none")) if reachable else [])
    if result.status not in ("ok", "fallback"):
        return [Problem("status", f"unknown status {result.status!r}")]
    out = path_problems(blocked, clearance, result.path, start, goal, result.length, "path")
    if result.initial_path is not None:
        out += path_problems(blocked, clearance, result.initial_path, start, goal, None, "initial path")
    seg = _PathSegment(result, start, goal)
    out += enhancement_problems(seg, enhance, "path")
    return out + optimality_problems(graph, seg, planner, enhance, "path")


@dataclass
class _PathSegment:
    """A ``PathResult`` seen as a segment, for the shared segment checks."""

    result: Any
    from_: np.ndarray
    to: np.ndarray

    def __getattr__(self, name: str) -> Any:
        return getattr(self.result, name)

