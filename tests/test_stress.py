"""Property tests at volume, the fast profile: random maps, goals and options of every kind
through the public API, each plan judged by the project's checker and the independent oracle
(``tests/stress``; ``make stress`` runs 10^5 instances). Plus the oracle's own tests and the
regressions of what the runs found."""

from __future__ import annotations

import copy
import json
from collections import Counter, defaultdict

import numpy as np
import pytest

import multigoal
from geometry_oracle import pieces_free, segment_free
from stress.instances import CLEARANCES, TINY_REFUSED, draw, run
from stress.maps import GENERATORS, from_rows, random_map, to_rows
from stress.oracle import Graph8, fleet_problems, min_separation, path_result_problems, tour_problems

#: The fast profile: instances 0..CI_INSTANCES-1 of seed CI_SEED (about 40 s on one core).
CI_SEED, CI_INSTANCES = 0, 1200


def _grid(rows):
    return multigoal.OccupancyGrid(from_rows(rows))


@pytest.fixture(scope="module")
def ci_run():
    """Every instance of the profile with its record and categories."""
    out = []
    for i in range(CI_INSTANCES):
        spec = draw(CI_SEED, i)
        out.append((spec, run(spec)))
    return out


def _counts(ci_run, dim_of):
    """outcome counts per value of a dimension (``dim_of(spec)``, None: not counted)."""
    table: dict[str, Counter[str]] = defaultdict(Counter)
    for spec, record in ci_run:
        value = dim_of(spec)
        if value is not None:
            table[value][record["outcome"]] += 1
    return table


def _valid(spec):
    """The dimension functions count only requests that were not broken on purpose."""
    return spec["kind"] != "invalid"


# -------------------------------------------------------------------- the fast profile -----

def test_profile_finds_no_violation(ci_run):
    """Every plan passes the checker and the oracle, every refusal is a documented one, equal
    seeds give equal plans, nothing but a ``MultigoalError`` comes out."""
    found = [(spec["index"], record["problems"][:3]) for spec, record in ci_run if record["outcome"] == "violation"]
    assert not found, found


def test_profile_never_hangs(ci_run):
    slowest = max(record["seconds"] for _, record in ci_run)
    assert slowest < 30, slowest


def test_profile_outcomes_are_substantial(ci_run):
    """The profile cannot pass vacuously: most instances plan and pass both judges, and every
    outcome class occurs."""
    total = Counter(record["outcome"] for _, record in ci_run)
    assert total["ok"] >= 0.6 * CI_INSTANCES, total
    assert total["partial"] + total["failed"] >= 10, total
    assert total["refused"] >= 100, total


@pytest.mark.parametrize("clearance", CLEARANCES)
def test_profile_every_clearance_class_plans(ci_run, clearance):
    table = _counts(ci_run, lambda s: repr(s["clearance"]) if _valid(s) else None)
    assert table[repr(clearance)]["ok"] >= 40, dict(table[repr(clearance)])


@pytest.mark.parametrize("dim, values, least", [
    ("planner", multigoal.PLANNERS, 150),
    ("enhance", multigoal.ENHANCERS, 150),
    ("fallback", multigoal.FALLBACKS, 150),
    ("order", multigoal.ORDERS, 80),
    ("distance", multigoal.DISTANCES, 200),
])
def test_profile_every_option_plans(ci_run, dim, values, least):
    table = _counts(ci_run, lambda s: s.get("options", {}).get(dim) if _valid(s) else None)
    for value in values:
        assert table[value]["ok"] >= least, (value, dict(table[value]))


def test_profile_every_call_and_generator_plans(ci_run):
    kinds = _counts(ci_run, lambda s: s["kind"])
    assert kinds["tour"]["ok"] >= 400 and kinds["fleet"]["ok"] >= 180 and kinds["path"]["ok"] >= 150, kinds
    assert kinds["invalid"]["refused"] >= 60 and set(kinds["invalid"]) <= {"refused", "violation"}, kinds["invalid"]
    generators = _counts(ci_run, lambda s: s["generator"] if _valid(s) else None)
    for name in GENERATORS:
        assert generators[name]["ok"] >= 25, (name, dict(generators[name]))


def test_profile_every_fleet_shape_plans(ci_run):
    def fleet(key):
        return lambda s: str(key(s["options"])) if s["kind"] == "fleet" else None

    robots = _counts(ci_run, fleet(lambda o: o["robots"]))
    for m in ("1", "2", "3", "4"):
        assert robots[m]["ok"] >= 25, (m, dict(robots[m]))
    modes = _counts(ci_run, fleet(lambda o: (o["mode"], bool(o.get("open_tours")))))
    for mode in (("visit-all", False), ("split", False), ("split", True)):
        assert modes[str(mode)]["ok"] >= 25, (mode, dict(modes[str(mode)]))
    given = _counts(ci_run, fleet(lambda o: "starts" in o))
    assert given["True"]["ok"] >= 25 and given["False"]["ok"] >= 25, given


def test_profile_is_reproducible_from_its_json():
    """A reproducer is the spec as JSON: drawing again gives the same spec, and running the
    JSON copy gives the same outcome."""
    for index in (3, 175, 568):
        spec = draw(CI_SEED, index)
        assert draw(CI_SEED, index) == spec
        again = json.loads(json.dumps(spec))
        assert run(again)["outcome"] == run(spec)["outcome"]


# ---------------------------------------------------------------- the clearance classes ---

@pytest.mark.parametrize("clearance", TINY_REFUSED)
def test_positive_clearances_below_1e_6_are_refused_everywhere(clearance):
    grid = _grid(["........", "........", "...@....", "........", "........"])
    calls = [lambda: multigoal.find_path(grid, (0, 2), (6, 2), clearance=clearance),
             lambda: multigoal.plan(grid, [[0, 0], [6, 4]], clearance=clearance),
             lambda: multigoal.plan(grid, [[0, 0], [6, 4]], clearance=clearance, robots=2),
             lambda: multigoal.random_goals(grid, 3, clearance=clearance),
             lambda: grid.model(clearance)]
    for call in calls:
        with pytest.raises(multigoal.InvalidParameterError) as info:
            call()
        assert info.value.name == "clearance"


@pytest.mark.parametrize("clearance", [1e-6, 1e-3])
def test_tiny_clearances_plan_sound_paths(clearance):
    """The smallest allowed clearances plan, never through the wall, and the oracle agrees."""
    rows = ["...@...", "...@...", "...@...", ".......", "...@..."]
    blocked = from_rows(rows)
    grid = multigoal.OccupancyGrid(blocked)
    graph = Graph8(blocked, clearance)
    for planner in ("astar", "theta", "bnm"):
        result = multigoal.find_path(grid, (0, 0), (6, 0), planner=planner, clearance=clearance)
        assert result.status == "ok"
        assert result.path[:, 1].max() >= 2.5  # some vertex at the gap of row 3: no way through the wall
        request = {"planner": planner, "enhance": "none", "fallback": "none"}
        assert path_result_problems(blocked, clearance, (0, 0), (6, 0), result, request, graph) == []


# --------------------------------------------------------------------- the oracle itself ---

def test_vectorised_oracle_equals_the_per_segment_oracle():
    rng = np.random.default_rng(11)
    for _ in range(300):
        h, w = rng.integers(1, 10, 2)
        blocked = rng.random((h, w)) < rng.choice([0.0, 0.2, 0.5])
        c = float(rng.choice([0.0, 1e-6, 1e-3, 0.3, 0.5, 1.0, 1.5]))
        a = rng.uniform(-1.5, max(h, w) + 0.5, (12, 2))
        a[:6] = np.round(a[:6] * 2) / 2  # half-integer points: corners, edges, centres
        b = a + rng.integers(-3, 4, (12, 2)) * np.where(np.arange(12)[:, None] < 6, 0.5, rng.random((12, 1)))
        got = pieces_free(blocked, c, a, b)
        assert got.tolist() == [segment_free(blocked, c, p, q) for p, q in zip(a, b, strict=False)]


def test_oracle_graph_matches_the_project_components():
    """Two independent builds of the 8-connected free graph partition the cells alike."""
    rng = np.random.default_rng(5)
    for _ in range(60):
        _, blocked = random_map(rng)
        c = float(rng.choice([0.0, 1e-6, 0.3, 0.5, 1.0]))
        if c > max(blocked.shape):
            continue
        labels, _ = multigoal.OccupancyGrid(blocked).components(c)
        graph = Graph8(blocked, c)
        assert np.array_equal(labels.ravel() >= 0, graph.label >= 0)
        free = graph.label >= 0
        pairs = set(zip(labels.ravel()[free].tolist(), graph.label[free].tolist(), strict=True))
        assert len(pairs) == len({p[0] for p in pairs}) == len({p[1] for p in pairs})


def test_min_separation_is_exact():
    """Against dense sampling: never above the sampled minimum, and within what the robots
    can move between two samples."""
    rng = np.random.default_rng(2)
    for _ in range(200):
        trajs = []
        for _ in range(2):
            k = int(rng.integers(1, 6))
            t = np.concatenate([[0.0], np.cumsum(rng.uniform(0.1, 2.0, k - 1))])
            trajs.append(np.column_stack([t, rng.uniform(0, 5, (k, 2))]))
        exact, _ = min_separation(*trajs)
        times = np.linspace(0, max(tr[-1, 0] for tr in trajs) + 1, 20001)
        pos = [np.column_stack([np.interp(times, tr[:, 0], tr[:, 1]), np.interp(times, tr[:, 0], tr[:, 2])])
               for tr in trajs]
        sampled = np.hypot(*(pos[0] - pos[1]).T).min()
        assert exact <= sampled + 1e-12
        assert sampled - exact <= 2 * 60 * (times[1] - times[0])  # speeds here stay below 60


def _tour_setup():
    rows = ["........", "..@@....", "..@@..@.", "........"]
    blocked = from_rows(rows)
    goals = np.array([[0, 0], [7, 0], [4, 3], [0, 3]])
    return blocked, multigoal.OccupancyGrid(blocked), goals, Graph8(blocked, 0.5)


def test_oracle_rejects_broken_tours():
    """Each corruption of a sound plan is caught with the right kind."""
    blocked, grid, goals, graph = _tour_setup()
    options = {"planner": "astar", "enhance": "none", "order": "given"}
    plan = multigoal.plan(grid, goals, **options)
    assert tour_problems(blocked, 0.5, goals, plan, options, graph) == []

    def kinds_after(edit):
        broken = copy.deepcopy(plan)
        edit(broken)
        return {p.kind for p in tour_problems(blocked, 0.5, goals, broken, options, graph)}

    def through_wall(p):
        s = p.robots[0].segments[0]
        s.path = np.array([s.path[0], [2.0, 1.0], s.path[-1]])
        s.length = float(np.hypot(*np.diff(s.path, axis=0).T).sum())

    def longer(p):
        p.robots[0].segments[1].length += 0.5

    def reordered(p):
        p.robots[0].tour = [0, 2, 1, 3]

    def not_optimal(p):
        s = p.robots[0].segments[0]
        s.path = np.array([[0.0, 0.0], [0.0, 3.0], [7.0, 3.0], [7.0, 0.0]])
        s.initial_path, s.length = s.path, 13.0
        p.robots[0].length = sum(x.length for x in p.robots[0].segments)
        p.length = p.robots[0].length

    assert "collision" in kinds_after(through_wall)
    assert "length" in kinds_after(longer)
    assert "tour" in kinds_after(reordered)
    assert "optimality" in kinds_after(not_optimal)


def test_oracle_rejects_broken_fleets():
    blocked, grid, goals, graph = _tour_setup()
    request = {"starts": [[1, 3], [6, 3]], "mode": "visit-all"}
    plan = multigoal.plan(grid, goals, starts=request["starts"], mode="visit-all")
    assert plan.status == "ok"
    assert fleet_problems(blocked, 0.5, goals, plan, request, graph) == []

    def kinds_after(edit):
        broken = copy.deepcopy(plan)
        edit(broken)
        return {p.kind for p in fleet_problems(blocked, 0.5, goals, broken, request, graph)}

    def chase(p):  # robot 1 drives robot 0's route half a time unit later: they meet
        t = p.robots[0].trajectory.copy()
        p.robots[1].trajectory = np.vstack([[0.0, 6.0, 3.0], t + [0.5 + np.hypot(5, 0), 0, 0]])

    def hurry(p):
        p.robots[0].trajectory[:, 0] *= 0.5

    def late(p):
        p.robots[0].trajectory[:, 0] += 1.0

    assert "separation" in kinds_after(chase)
    assert "speed" in kinds_after(hurry)
    assert "time" in kinds_after(late)


def test_maps_round_trip_as_rows():
    rng = np.random.default_rng(0)
    for name, (make, _) in GENERATORS.items():
        for _ in range(20):
            blocked = make(rng)
            assert min(blocked.shape) >= 1 and max(blocked.shape) <= 42, (name, blocked.shape)
            assert np.array_equal(from_rows(to_rows(blocked)), blocked)


def test_shrink_keeps_the_property_and_makes_the_instance_smaller():
    from stress.shrink import shrink

    rows = ["..........", "..........", "....@@....", "....@@....", ".........."]
    spec = {"kind": "invalid", "call": "tour", "generator": "rectangles", "rows": rows, "clearance": 0.5,
            "goals": [[0, 0], [9, 4], [4, 2]], "goals_from": "oracle", "options": {"planner": "theta"},
            "expect_refusal": "a goal in an obstacle"}
    assert run(spec)["outcome"] == "refused"

    def keep(record):
        return record["outcome"] == "refused" and "obstacle" in (record["exception"] or "")

    small = shrink(spec, keep=keep)
    assert keep(run(small))
    assert sum(map(len, small["rows"])) < sum(map(len, rows)) and small["options"] == {}


def test_the_runner_kills_an_instance_over_its_budget():
    """A worker that does not answer in time is killed and its instance counted as a hang."""
    from stress import run as runner

    runner._SEED[0] = CI_SEED
    pool = runner.Pool(1, CI_SEED)
    try:
        results = list(pool.map([0, 1], timeout=0.01))
    finally:
        pool.close()
    assert [i for i, _ in results] == [0, 1]
    assert all(s["outcome"] == "violation" and s["problems"][0].startswith("hang") for _, s in results)


def test_the_runner_counts_and_saves(tmp_path, capsys, monkeypatch):
    from stress import run as runner

    monkeypatch.setenv("RAYON_NUM_THREADS", "1")  # what the runner sets for its workers, undone after
    monkeypatch.setenv("RUST_BACKTRACE", "0")

    code = runner.main(["--instances", "24", "--seed", "3", "--jobs", "2", "--out", str(tmp_path)])
    out = capsys.readouterr().out
    first = out.splitlines()[0].split()
    counts = dict(zip(first[::2], map(int, first[1::2]), strict=False))
    assert counts["tried"] == 24 == sum(counts[o] for o in ("ok", "partial", "failed", "refused", "violation"))
    assert code == (1 if counts["violation"] else 0)
    assert len(list(tmp_path.glob("*.json"))) == counts["violation"]


# ------------------------------------------ regressions of what the runs found (fixed) ----

def test_fleet_with_the_exact_planner_keeps_off_obstacles():
    """Fleet legs guided by the exact planner once kept only the cell points of its path and
    drove straight through the obstacle the path bent around."""
    rows = ["........", "......@."]
    blocked = from_rows(rows)
    grid = multigoal.OccupancyGrid(blocked)
    request = {"starts": [[0, 0]], "planner": "exact", "mode": "visit-all"}
    plan = multigoal.plan(grid, [[7, 1]], clearance=0.0, starts=[[0, 0]], planner="exact")
    assert multigoal.check(grid, plan).valid
    assert fleet_problems(blocked, 0.0, np.array([[7, 1]]), plan, request, Graph8(blocked, 0.0)) == []


def test_taut_path_at_the_smallest_clearance_is_free():
    """At clearance 1e-6 the taut path's arc points once lay about 1e-15 inside the clearance,
    beyond a tolerance of c 1e-9 = 1e-15: rejected by the planners' own model."""
    rows = ["...."] * 9 + ["..@."]
    grid = _grid(rows)
    result = multigoal.find_path(grid, (3, 9), (2, 8), enhance="taut", clearance=1e-6)
    assert result.status == "ok"
    path = result.path
    assert all(grid.segment_free(path[i], path[i + 1], 1e-6) for i in range(len(path) - 1))
    assert pieces_free(from_rows(rows), 1e-6, path[:-1], path[1:]).all()


def test_exact_planner_is_complete_at_the_smallest_clearance():
    """At clearance 1e-6 the exact planner once found no path into a pocket that A* reaches
    (its tangents failed their own collision test by rounding)."""
    rows = ["......"] * 6 + [".@@@..", "@...@.", "....@.", "......"]
    grid = _grid(rows)
    assert multigoal.find_path(grid, (1, 2), (1, 7), planner="astar", clearance=1e-6).status == "ok"
    assert multigoal.find_path(grid, (1, 2), (1, 7), planner="exact", clearance=1e-6).status == "ok"


def test_fleet_goal_off_the_map_is_an_invalid_goal():
    """Default fleet starts once read the component of a goal off the map before the goals
    were validated: a panic (InternalError) instead of InvalidGoalError."""
    grid = multigoal.OccupancyGrid([[False]])
    with pytest.raises(multigoal.InvalidGoalError):
        multigoal.plan(grid, [[0, 1]], robots=2)
