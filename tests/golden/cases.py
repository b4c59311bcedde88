"""The fixed problems whose plans are recorded (``record.py``) and compared (``test_golden_plans.py``).

Each case is the argument list of ``multigoal plan`` after the map; maps are the bundled ones.
Together they cover every planner, ordering, distance, enhancement, potential and fallback, both
clearance classes and both fleet modes, so that a refactor which changes any plan shows up.
"""

from __future__ import annotations

#: name -> (bundled map, arguments of ``multigoal plan``)
CASES: dict[str, tuple[str, list[str]]] = {
    "paper-bnm": ("paper-48x44.map", ["--random-goals", "8", "--seed", "1"]),
    "paper-astar": ("paper-48x44.map", ["--random-goals", "8", "--seed", "1", "--planner", "astar"]),
    "paper-jps": ("paper-48x44.map", ["--random-goals", "8", "--seed", "1", "--planner", "jps"]),
    "paper-theta": ("paper-48x44.map", ["--random-goals", "8", "--seed", "1", "--planner", "theta"]),
    "paper-exact": ("paper-48x44.map", ["--random-goals", "6", "--seed", "2", "--planner", "exact"]),
    "paper-taut": ("paper-48x44.map", ["--random-goals", "6", "--seed", "3", "--enhance", "taut"]),
    "paper-none": ("paper-48x44.map", ["--random-goals", "6", "--seed", "3", "--enhance", "none"]),
    "env1-ga": ("paper-env1.map", ["--random-goals", "12", "--seed", "4"]),
    "env1-nearest": ("paper-env1.map", ["--random-goals", "12", "--seed", "4", "--order", "nearest"]),
    "env1-given": ("paper-env1.map", ["--random-goals", "12", "--seed", "4", "--order", "given"]),
    "env1-exact": ("paper-env1.map", ["--random-goals", "10", "--seed", "4", "--order", "exact"]),
    "env1-best-geodesic": ("paper-env1.map", ["--random-goals", "15", "--seed", "5", "--order", "best",
                                              "--distance", "geodesic"]),
    "env2-literal-nofallback": ("paper-env2.map", ["--random-goals", "8", "--seed", "6", "--potential", "literal",
                                                   "--fallback", "none"]),
    "env2-euclidean-theta-fallback": ("paper-env2.map", ["--random-goals", "8", "--seed", "6", "--potential",
                                                         "euclidean", "--fallback", "theta"]),
    "env3-clearance0": ("paper-env3.map", ["--random-goals", "10", "--seed", "7", "--clearance", "0"]),
    "env3-clearance1": ("paper-env3.map", ["--random-goals", "10", "--seed", "7", "--clearance", "1"]),
    "arena-ga-custom": ("arena.map", ["--random-goals", "9", "--seed", "8", "--potential-weight", "1.5"]),
    "fleet-visit-all": ("paper-48x44.map", ["--random-goals", "4", "--seed", "9", "--robots", "3"]),
    "fleet-visit-all-astar": ("paper-env1.map", ["--random-goals", "4", "--seed", "10", "--robots", "2",
                                                 "--planner", "astar"]),
    "fleet-split-makespan": ("paper-env1.map", ["--random-goals", "12", "--seed", "11", "--robots", "3",
                                                "--mode", "split"]),
    "fleet-split-sum-open": ("paper-env2.map", ["--random-goals", "10", "--seed", "12", "--robots", "3",
                                                "--mode", "split", "--objective", "sum", "--open"]),
    "fleet-split-best-none": ("arena.map", ["--random-goals", "10", "--seed", "13", "--robots", "2", "--mode",
                                            "split", "--order", "best", "--enhance", "none"]),
}
