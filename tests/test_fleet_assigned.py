"""Assigned fleets: each robot with its own start and goals (a tasks file, or the agents of a
MovingAI MAPF scenario), checked by the fleet checker."""

from __future__ import annotations

import json
import numpy as np
import pytest

import multigoal
from multigoal import GoalFormatError, InvalidParameterError
from multigoal.cli import main
from multigoal.io.tasks import RobotTasks, load_tasks


@pytest.fixture()
def room() -> multigoal.OccupancyGrid:
    blocked = np.zeros((16, 16), dtype=bool)
    blocked[7, 2:10] = True
    return multigoal.OccupancyGrid.from_array(blocked)


TASKS = [{"start": [1, 1], "goals": [[12, 2], [12, 12]]}, {"start": [1, 14], "goals": [[3, 3]]},
         {"start": [14, 14], "goals": []}]


def _visits(robot) -> list[int]:
    return [s.to_goal for s in robot.segments if s.to_goal is not None]


def test_each_robot_visits_its_own_goals_in_the_given_order(room):
    plan = multigoal.plan(room, None, mode="assigned", tasks=TASKS, seed=1)
    assert plan.status == "ok" and plan.settings["mode"] == "assigned"
    assert plan.settings["order"] == "given" and plan.settings["distance"] == "geodesic"
    assert [_visits(r) for r in plan.robots] == [[0, 1], [2], []]
    assert [tuple(r.start) for r in plan.robots] == [(1, 1), (1, 14), (14, 14)]
    assert multigoal.check_fleet(room, plan).valid
    # closed by default: each robot returns to its start
    assert all(tuple(r.trajectory[-1, 1:]) == tuple(r.start) for r in plan.robots)


def test_open_assigned_routes_stay_at_the_last_goal(room):
    plan = multigoal.plan(room, None, mode="assigned", tasks=TASKS, open_tours=True, seed=1)
    assert tuple(plan.robots[0].trajectory[-1, 1:]) == (12, 12)
    assert multigoal.check_fleet(room, plan).valid


def test_an_ordering_can_be_asked_for(room):
    tasks = [{"start": [1, 1], "goals": [[12, 12], [2, 3], [12, 2]]}, {"start": [14, 14], "goals": [[13, 13]]}]
    given = multigoal.plan(room, None, mode="assigned", tasks=tasks, seed=1)
    ordered = multigoal.plan(room, None, mode="assigned", tasks=tasks, order="exact", seed=1)
    assert _visits(given.robots[0]) == [0, 1, 2]
    assert ordered.settings["order"] == "exact" and sorted(_visits(ordered.robots[0])) == [0, 1, 2]
    assert ordered.robots[0].length <= given.robots[0].length + 1e-9


def test_task_files(tmp_path, room):
    (tmp_path / "t.json").write_text(json.dumps({"robots": TASKS, "note": "other keys are ignored"}))
    (tmp_path / "t.csv").write_text("robot,x,y\n0,1,1\n0,12,2\n0,12,12\n1,1,14\n1,3,3\n2,14,14  # parked\n")
    expected = [RobotTasks((1, 1), ((12, 2), (12, 12))), RobotTasks((1, 14), ((3, 3),)), RobotTasks((14, 14), ())]
    assert load_tasks(tmp_path / "t.json") == expected
    assert load_tasks(tmp_path / "t.csv") == expected
    (tmp_path / "bad.csv").write_text("0,1,1\n2,3,3\n")
    with pytest.raises(GoalFormatError, match=r"bad.csv, line 2: robot 2 out of order") as exc:
        load_tasks(tmp_path / "bad.csv")
    assert exc.value.line == 2
    (tmp_path / "bad.json").write_text('{"robots": [{"start": [1, 1]}]}')
    with pytest.raises(GoalFormatError, match="robot 0: expected"):
        load_tasks(tmp_path / "bad.json")


def test_a_mapf_scenario_is_a_fleet(tmp_path):
    blocked = np.zeros((8, 8), dtype=bool)
    grid = multigoal.OccupancyGrid.from_array(blocked)
    lines = ["version 1"] + [f"0\tm.map\t8\t8\t{sx}\t{sy}\t{gx}\t{gy}\t5.0"
                             for sx, sy, gx, gy in [(0, 0, 7, 7), (7, 0, 0, 7), (0, 7, 7, 0), (7, 7, 0, 0)]]
    (tmp_path / "m.scen").write_text("\n".join(lines) + "\n")
    robots = load_tasks(tmp_path / "m.scen", agents=3)
    assert robots == [RobotTasks((0, 0), ((7, 7),)), RobotTasks((7, 0), ((0, 7),)), RobotTasks((0, 7), ((7, 0),))]
    with pytest.raises(InvalidParameterError, match=r"5 agents asked for, m\.scen has 4"):
        load_tasks(tmp_path / "m.scen", agents=5)
    plan = multigoal.plan(grid, None, mode="assigned", tasks=tmp_path / "m.scen", open_tours=True, seed=1)
    assert plan.status == "ok" and multigoal.check_fleet(grid, plan).valid
    for robot, (gx, gy) in zip(plan.robots, [(7, 7), (0, 7), (7, 0), (0, 0)], strict=True):
        assert tuple(robot.trajectory[-1, 1:]) == (gx, gy)


def test_the_command_line_takes_tasks_and_scenarios(tmp_path, capsys):
    rows = ["type octile", "height 8", "width 8", "map"] + ["." * 8] * 8
    (tmp_path / "m.map").write_text("\n".join(rows) + "\n")
    (tmp_path / "m.scen").write_text("".join(f"0\tm.map\t8\t8\t{a}\t0\t{7 - a}\t7\t5.0\n" for a in range(4)))
    out = tmp_path / "out"
    code = main(["plan", str(tmp_path / "m.map"), "--scen", str(tmp_path / "m.scen"), "--agents", "3", "--stay",
                 "--out", str(out)])
    assert code == 0 and "3 robots, 3 goals, mode assigned: status ok" in capsys.readouterr().out
    assert main(["check", str(tmp_path / "m.map"), str(out / "plan.json"), "--fleet"]) == 0
    capsys.readouterr()
    scen = str(tmp_path / "m.scen")
    for argv, text in [(["--scen", scen, "--starts", scen], "--starts does not"),
                       (["--random-goals", "3", "--stay"], "--stay applies to --tasks or --scen"),
                       (["--scen", str(tmp_path / "m.map")], "expected a MovingAI .scen file")]:
        assert main(["plan", str(tmp_path / "m.map"), *argv, "--out", str(out)]) == 2
        assert text in capsys.readouterr().err


def test_assigned_mode_needs_tasks(room):
    with pytest.raises(InvalidParameterError, match="mode='assigned' takes tasks"):
        multigoal.plan(room, [(1, 1), (3, 3)], mode="assigned", tasks=TASKS)
    with pytest.raises(InvalidParameterError, match="tasks apply to mode='assigned' only"):
        multigoal.plan(room, [(1, 1), (3, 3)], tasks=TASKS)
    with pytest.raises(GoalFormatError, match="non-empty list of robots"):
        multigoal.plan(room, None, mode="assigned", tasks=[])
