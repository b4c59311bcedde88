"""The ``multigoal`` command line.

Exit codes: 0 success; 1 a plan is partial or a check found problems; 2 bad input (the message
names the input); 3 an internal error.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any, Sequence

from .exceptions import InternalError, MultigoalError

__all__ = ["main"]

EXIT_OK, EXIT_PARTIAL, EXIT_INPUT, EXIT_INTERNAL = 0, 1, 2, 3


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit 2, as for every input error
        self.exit(EXIT_INPUT, f"{self.prog}: error: {message}\n")


def _xy(text: str) -> tuple[int, int]:
    parts = text.replace(" ", "").split(",")
    try:
        x, y = (int(p) for p in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected X,Y with integer cells, got {text!r}") from None
    return x, y


def _map_options(args: argparse.Namespace) -> dict[str, Any]:
    opts: dict[str, Any] = {}
    if args.max_cells is not None:
        opts["max_cells"] = args.max_cells
    if args.threshold is not None:
        opts["threshold"] = args.threshold
    if args.unknown_free:
        opts["unknown_blocked"] = False
    return opts


def _load(args: argparse.Namespace) -> Any:
    from .grid import OccupancyGrid

    return OccupancyGrid.load(args.map, **_map_options(args))


def _add_goal_source(p: argparse.ArgumentParser) -> None:
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--goals", help="goal file: CSV (x,y per line), JSON, or MovingAI .scen")
    src.add_argument("--random-goals", type=int, metavar="N", help="N random free, mutually reachable goals")
    p.add_argument("--seed", type=int, default=0)


def _goals(args: argparse.Namespace, grid: Any) -> Any:
    """The goal file, or ``--random-goals`` drawn at the clearance with the seed."""
    from .api import random_goals

    if args.goals is not None:
        return args.goals
    return random_goals(grid, args.random_goals, clearance=args.clearance, seed=args.seed)


def _add_map(p: argparse.ArgumentParser) -> None:
    p.add_argument("map", help="map file: MovingAI .map, ROS map_server .yaml, .png/.pgm image or .npy array")
    p.add_argument("--max-cells", type=int, help="refuse maps with more cells (default 67108864)")
    p.add_argument("--threshold", type=float, help="plain images: grey level below which a pixel is blocked (0..1)")
    p.add_argument("--unknown-free", action="store_true", help="ROS maps: treat unknown cells as free")


def _summary(plan: Any) -> str:
    if len(plan.robots) > 1 or plan.settings.get("starts") is not None:
        failed_robots = sorted({r.id for r in plan.robots for s in r.segments if s.status == "failed"})
        note = f", robots that could not be planned: {failed_robots}" if failed_robots else ""
        return (f"{len(plan.robots)} robots, {len(plan.goals)} goals, mode {plan.settings['mode']}: status "
                f"{plan.status}, makespan {plan.makespan:.3f}, sum of lengths {plan.length:.3f} cells, "
                f"{plan.count('failed')} failed segments{note}, {plan.timings_ms.get('total', 0.0):.2f} ms")
    n_seg = len(plan.segments)
    failed, fallback = plan.count("failed"), plan.count("fallback")
    s = plan.settings
    return (f"{len(plan.goals)} goals, order {s['order']}, planner {s['planner']}, enhance {s['enhance']}: "
            f"status {plan.status}, length {plan.length:.3f} cells, {n_seg} segments "
            f"({failed} failed, {fallback} fallback), {plan.timings_ms.get('total', 0.0):.2f} ms")


def cmd_plan(args: argparse.Namespace) -> int:
    from .api import plan as make_plan

    grid = _load(args)
    goals = _goals(args, grid)
    result = make_plan(grid, goals, order=args.order, planner=args.planner, enhance=args.enhance,
                       clearance=args.clearance, seed=args.seed, potential=args.potential,
                       potential_weight=args.potential_weight, fallback=args.fallback, distance=args.distance,
                       exact_limit=args.exact_limit, best_time_limit_ms=args.best_time_ms,
                       exact_time_limit_ms=args.exact_time_ms, robots=args.robots, mode=args.mode, starts=args.starts,
                       objective=args.objective, open_tours=args.open, robot_radius=args.robot_radius)
    out = result.to_json(Path(args.out) / "plan.json")
    print(f"{_summary(result)}\nwrote {out}")
    return EXIT_OK if result.status == "ok" else EXIT_PARTIAL


def cmd_path(args: argparse.Namespace) -> int:
    from .api import find_path

    result = find_path(_load(args), args.start, args.goal, planner=args.planner, enhance=args.enhance,
                       clearance=args.clearance, potential=args.potential, potential_weight=args.potential_weight,
                       fallback=args.fallback, exact_time_limit_ms=args.exact_time_ms)
    found = result.status != "failed"
    if args.json:
        initial = None if result.initial_path is None else result.initial_path.tolist()
        print(json.dumps({"status": result.status, "planner": result.planner, "message": result.message,
                          "length": result.length if found else None, "optimal_length": result.optimal_length,
                          "path": result.path.tolist(), "initial_path": initial}))
    elif found:
        note = f" ({result.message})" if result.message else ""
        exact = "" if result.optimal_length is None else f", exact length {result.optimal_length:.5f}"
        print(f"{result.planner}: length {result.length:.5f} cells{exact}, {len(result.path)} points{note}")
    else:
        print(f"no path from {args.start} to {args.goal}: {result.message}")
    return EXIT_OK if found else EXIT_PARTIAL


def cmd_check(args: argparse.Namespace) -> int:
    from .check import check
    from .plan import Plan

    report = check(_load(args), Plan.from_json(args.plan), fleet=args.fleet)
    if args.json:
        print(json.dumps(report.to_dict()))
    elif report.valid:
        print(f"valid: {report.pieces_checked} straight pieces checked")
    else:
        print(f"invalid: {len(report.problems)} problem(s)")
        for p in report.problems:
            print(f"  {p}")
    return EXIT_OK if report.valid else EXIT_PARTIAL


def cmd_info(args: argparse.Namespace) -> int:
    info = _load(args).info(args.clearance)
    if args.json:
        print(json.dumps(info))
        return EXIT_OK
    res = "unknown" if info["resolution"] is None else f"{info['resolution']} m/cell"
    print(f"{info['source']}: {info['width']} x {info['height']} cells, {info['blocked']} blocked "
          f"({100.0 * info['blocked'] / info['cells']:.1f}%), resolution {res}\n"
          f"at clearance {info['clearance']}: {info['free_at_clearance']} free cells in {info['components']} "
          f"connected component(s), largest {info['largest_component']}")
    return EXIT_OK


def cmd_tsp(args: argparse.Namespace) -> int:
    import time

    import numpy as np

    from .api import order_goals, solve_tsp
    from .io.tsplib import euclidean_length, load_tsp, tsplib_length

    inst = load_tsp(args.file)
    options = {"order": args.order, "seed": args.seed, "best_time_limit_ms": args.best_time_ms,
               "exact_limit": args.exact_limit}
    t = time.perf_counter()
    if args.tsplib_rounding:
        diff = inst.coords[:, None, :] - inst.coords[None, :, :]
        tour = solve_tsp(np.floor(np.hypot(diff[..., 0], diff[..., 1]) + 0.5), **options)
    else:
        tour = order_goals(inst.coords, **options)
    elapsed = (time.perf_counter() - t) * 1e3
    length = tsplib_length(inst.coords, tour) if args.tsplib_rounding else euclidean_length(inst.coords, tour)
    doc = {"name": inst.name, "n": inst.dimension, "order": args.order, "seed": args.seed,
           "rounding": "tsplib" if args.tsplib_rounding else "none", "length": length, "time_ms": elapsed,
           "tour": [i + 1 for i in tour]}
    if not args.json:
        print(f"{inst.name}: {inst.dimension} nodes, order {args.order}, length {length}"
              f"{' (TSPLIB EUC_2D rounding)' if args.tsplib_rounding else ''}, {elapsed:.1f} ms")
    print(json.dumps(doc))
    return EXIT_OK


def cmd_compare(args: argparse.Namespace) -> int:
    from .compare import DEFAULT_COMBINATIONS, compare

    grid = _load(args)
    goals = _goals(args, grid)
    rows = compare(grid, goals, combinations=args.combination or DEFAULT_COMBINATIONS, seed=args.seed,
                   clearance=args.clearance)
    if args.json:
        print(json.dumps([r.to_dict() for r in rows]))
    else:
        print(f"{'combination':<24} {'order+distance+planner+enhance':<34} {'length':>10} {'gap':>8} "
              f"{'time ms':>9}  status")
        for r in rows:
            combo = f"{r.order}+{r.distance}+{r.planner}+{r.enhance}"
            print(f"{r.name:<24} {combo:<34} {r.length:>10.3f} {100 * r.gap:>7.2f}% {r.time_ms:>9.2f}  {r.status}"
                  f"{'' if r.valid else ' INVALID'}")
    return EXIT_OK if all(r.valid and r.status == "ok" for r in rows) else EXIT_PARTIAL


def cmd_demo(args: argparse.Namespace) -> int:
    from .demo import format_table, run_demo

    out = Path(args.out)
    rows = run_demo(out, seed=args.seed, pictures=not args.no_pictures, animate=args.animate)
    print("\n".join(format_table(rows)))
    print(f"wrote {len(rows)} plans{'' if args.no_pictures else ' and pictures'} under {out}/")
    return EXIT_OK if all(r.valid for r in rows) else EXIT_PARTIAL


def _add_planner(p: argparse.ArgumentParser, *, planner: str, enhance: str, fallback: str) -> None:
    from .api import ENHANCERS, FALLBACKS, PLANNERS, POTENTIALS

    p.add_argument("--planner", choices=PLANNERS, default=planner, help=f"segment planner (default {planner})")
    p.add_argument("--enhance", choices=ENHANCERS, default=enhance, help=f"path enhancement (default {enhance})")
    p.add_argument("--potential", choices=POTENTIALS, default="paper", help="BNM potential (default paper)")
    p.add_argument("--potential-weight", type=float, default=0.5, help="w of the paper potential (default 0.5)")
    p.add_argument("--fallback", choices=FALLBACKS, default=fallback,
                   help=f"planner for segments the BNM cannot plan (default {fallback})")
    p.add_argument("--clearance", type=float, default=0.5, help="cells kept from obstacles (default 0.5)")
    p.add_argument("--exact-time-ms", type=float, default=5000.0,
                   help="time limit of one exact or taut query in ms (default 5000)")


def _add_order(p: argparse.ArgumentParser) -> None:
    from .api import DISTANCES, ORDERS

    p.add_argument("--order", choices=ORDERS, default="ga", help="goal ordering (default ga)")
    p.add_argument("--distance", choices=DISTANCES, default="euclidean",
                   help="what the ordering minimises (default euclidean, as in the paper)")
    p.add_argument("--exact-limit", type=int, default=15, help="most goals --order exact accepts (default 15)")
    p.add_argument("--best-time-ms", type=float, default=1000.0, help="time budget of --order best (default 1000)")


def _build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="multigoal", description="Shortest collision-free multi-goal tours on occupancy grids.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser("plan", help="plan a closed tour through goals; writes DIR/plan.json")
    _add_map(p)
    _add_goal_source(p)
    _add_order(p)
    _add_planner(p, planner="bnm", enhance="pem", fallback="astar")
    p.add_argument("--robots", type=int, default=1, help="number of robots (a fleet when more than 1)")
    p.add_argument("--mode", choices=("visit-all", "split"), default="visit-all",
                   help="fleets: every robot visits every goal (the paper), or the goals are shared out")
    p.add_argument("--starts", help="fleets: file of start cells (same formats as --goals)")
    p.add_argument("--objective", choices=("makespan", "sum"), default="makespan", help="split mode objective")
    p.add_argument("--open", action="store_true", help="split mode: routes end at their last goal")
    p.add_argument("--robot-radius", type=float, help="robot radius in cells (default: the clearance)")
    p.add_argument("--out", default=".", help="output folder (default: current)")
    p.set_defaults(func=cmd_plan)

    p = sub.add_parser("path", help="one point-to-point path")
    _add_map(p)
    p.add_argument("--from", dest="start", type=_xy, required=True, metavar="X,Y")
    p.add_argument("--to", dest="goal", type=_xy, required=True, metavar="X,Y")
    _add_planner(p, planner="astar", enhance="none", fallback="none")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_path)

    p = sub.add_parser("check", help="validate a plan file against a map (exit 0 valid, 1 not)")
    _add_map(p)
    p.add_argument("plan", help="plan.json")
    p.add_argument("--fleet", action="store_true",
                   help="also check the trajectories in continuous time (automatic when the plan has them)")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_check)

    p = sub.add_parser("info", help="size, blocked cells, connected components, resolution")
    _add_map(p)
    p.add_argument("--clearance", type=float, default=0.5)
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_info)

    p = sub.add_parser("tsp", help="solve a TSPLIB EUC_2D instance; prints length, time and the tour as JSON")
    p.add_argument("file", help="TSPLIB .tsp file (EUC_2D)")
    p.add_argument("--order", choices=("best", "ga", "nearest", "exact", "given"), default="best")
    p.add_argument("--tsplib-rounding", action="store_true",
                   help="optimise and report the TSPLIB length (each edge rounded to the nearest integer)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--best-time-ms", type=float, default=1000.0)
    p.add_argument("--exact-limit", type=int, default=15)
    p.add_argument("--json", action="store_true", help="print only the JSON document")
    p.set_defaults(func=cmd_tsp)

    p = sub.add_parser("compare", help="one problem, several pipelines: tour length, gap to the best, time")
    _add_map(p)
    _add_goal_source(p)
    p.add_argument("--clearance", type=float, default=0.5)
    p.add_argument("--combination", action="append", metavar="NAME|ORDER+DISTANCE+PLANNER+ENHANCE",
                   help="repeatable; presets: paper, astar, theta, taut, exact (default: all five)")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_compare)

    p = sub.add_parser("demo", help="the paper's scenarios on the bundled workspaces: plans, pictures, a table")
    p.add_argument("--out", default="out/demo", help="output folder (default out/demo)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--no-pictures", action="store_true", help="skip the pictures (no matplotlib needed)")
    p.add_argument("--animate", action="store_true", help="also write fleet.gif animations of the fleet scenarios")
    p.set_defaults(func=cmd_demo)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``multigoal`` command; returns the exit code."""
    try:
        args = _build_parser().parse_args(argv)
    except SystemExit as exc:  # argparse: --help (0) or a usage error (2), already printed
        return int(exc.code or 0)
    try:
        return int(args.func(args))
    except InternalError as exc:
        print(f"multigoal: internal error: {exc}", file=sys.stderr)
        return EXIT_INTERNAL
    except (MultigoalError, OSError) as exc:
        print(f"multigoal: error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    except KeyboardInterrupt:
        print("multigoal: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
