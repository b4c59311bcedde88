"""Tests of multigoal.io.goals: CSV, JSON and MovingAI .scen goal files, in-memory goals."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from multigoal.exceptions import (GoalFormatError, InvalidGoalError, InvalidParameterError, MapFileNotFoundError,
                                  NonFiniteCoordinateError)
from multigoal.io.goals import load_goals, load_scen, parse_goals, write_goals_csv
from multigoal.io.maps import load_map

DATA = Path(__file__).parent / "data" / "movingai"
ARENA_SCEN = DATA / "arena.map.scen"
MAZE_SCEN = DATA / "maze-32-32-2-random-1.scen"


def scen_columns_by_split(path: Path) -> list[list[str]]:
    """The problem lines of a .scen file split on tabs, parsed without the loader."""
    lines = path.read_text(encoding="ascii").split("\n")
    assert lines[0] == "version 1"
    return [line.split("\t") for line in lines[1:] if line]


def write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8", newline="")
    return path


def check_goal_format_error(exc: pytest.ExceptionInfo[GoalFormatError], path: Path, line: int | None) -> None:
    """A GoalFormatError is a ValueError naming the file and, if given, the line."""
    err = exc.value
    assert isinstance(err, ValueError)
    assert Path(err.path) == path and str(path) in str(err)
    assert err.line == line
    if line is not None:
        assert f"line {line}" in str(err)


def check_not_integer(exc: pytest.ExceptionInfo[InvalidGoalError], index: int) -> None:
    err = exc.value
    assert isinstance(err, ValueError)
    assert err.reason == "not_integer"
    assert err.index == index
    assert f"goal {index}" in str(err)


# --------------------------------------------------------------------------------------------
# MovingAI scenarios (real files)


@pytest.mark.parametrize(("path", "count"), [(ARENA_SCEN, 160), (MAZE_SCEN, 333)])
def test_real_scen_goal_columns(path: Path, count: int) -> None:
    rows = scen_columns_by_split(path)
    assert len(rows) == count
    goals = load_goals(path)
    assert goals.dtype == np.int64 and goals.shape == (count, 2)
    assert goals.tolist() == [[int(r[6]), int(r[7])] for r in rows]
    starts = load_goals(path, scen_columns="start")
    assert starts.tolist() == [[int(r[4]), int(r[5])] for r in rows]
    both = load_goals(path, scen_columns="both")
    assert both.shape == (2 * count, 2)
    np.testing.assert_array_equal(both[0::2], starts)
    np.testing.assert_array_equal(both[1::2], goals)


def test_real_scen_known_lines() -> None:
    goals = load_goals(ARENA_SCEN)
    # "0\tmaps/dao/arena.map\t49\t49\t1\t11\t1\t12\t1" and the third line "... 1 13 4 12 3.41421"
    assert goals[0].tolist() == [1, 12]
    assert goals[2].tolist() == [4, 12]
    assert load_goals(MAZE_SCEN)[0].tolist() == [1, 27]  # "16 maze-32-32-2.map 32 32 15 2 1 27 64.31370850"


def test_real_scen_problems() -> None:
    problems = load_scen(ARENA_SCEN)
    first = problems[0]
    assert first.map == "maps/dao/arena.map"
    assert (first.bucket, first.width, first.height) == (0, 49, 49)
    assert first.start == (1, 11) and first.goal == (1, 12)
    assert first.optimal_length == 1.0 and first.line == 2
    rows = scen_columns_by_split(ARENA_SCEN)
    assert [p.optimal_length for p in problems] == [float(r[8]) for r in rows]
    assert all(p.bucket == math.floor(p.optimal_length / 4) for p in problems)


@pytest.mark.parametrize(("scen", "map_name"), [(ARENA_SCEN, "arena.map"), (MAZE_SCEN, "maze-32-32-2.map")])
def test_real_scen_cells_are_free_on_their_map(scen: Path, map_name: str) -> None:
    grid = load_map(DATA / map_name)
    for x, y in load_goals(scen, scen_columns="both"):
        assert not grid.is_blocked(int(x), int(y))


# --------------------------------------------------------------------------------------------
# Scenario files: variants and errors


def test_scen_without_version_line_and_with_crlf(tmp_path: Path) -> None:
    path = write(tmp_path, "s.SCEN", "0\tm.map\t8\t8\t1\t2\t3\t4\t2.8\r\n\r\n1\tm.map\t8\t8\t5\t6\t7\t0\t6.5\r\n")
    assert load_goals(path).tolist() == [[3, 4], [7, 0]]
    assert load_goals(path, scen_columns="start").tolist() == [[1, 2], [5, 6]]


def test_scen_map_names_with_spaces(tmp_path: Path) -> None:
    path = write(tmp_path, "s.scen", "version 1\n0\tmy map.map\t8\t8\t1\t2\t3\t4\t2.8\n")
    assert load_scen(path)[0].map == "my map.map"


def test_scen_space_separated(tmp_path: Path) -> None:
    path = write(tmp_path, "s.scen", "version 1.0\n0 m.map 8 8 1 2 3 4 2.8\n")
    assert load_goals(path).tolist() == [[3, 4]]


def test_scen_empty(tmp_path: Path) -> None:
    for text in ("", "version 1\n"):
        goals = load_goals(write(tmp_path, "e.scen", text))
        assert goals.shape == (0, 2) and goals.dtype == np.int64


@pytest.mark.parametrize(("text", "line", "words"), [
    ("version 1\n0\tm.map\t8\t8\t1\t2\t3\t4\n", 2, "got 8"),
    ("version 1\n0\tm.map\t8\t8\t1\t2\t3\t4\t5\t6\n", 2, "got 10"),
    ("version 1\n0\tm.map\t8\t8\t1\t2\t3\t4\t5\n0\tm.map\t8\t8\t1\tb\t3\t4\t5\n", 3, "start-y 'b'"),
    ("version 1\n0\tm.map\t8\t8\t1\t2\t3\t4\tlong\n", 2, "optimal-length 'long'"),
    ("version 1\nx\tm.map\t8\t8\t1\t2\t3\t4\t5\n", 2, "bucket 'x'"),
    ("version 1\n0\tm.map\t8.5\t8\t1\t2\t3\t4\t5\n", 2, "width '8.5'"),
    ("version one\n0\tm.map\t8\t8\t1\t2\t3\t4\t5\n", 1, "version"),
    ("0\tm.map\t8\t8\t1\t2\t3\t4\t5\nversion 1\n", 2, "got 2"),
])
def test_scen_malformed(tmp_path: Path, text: str, line: int, words: str) -> None:
    path = write(tmp_path, "bad.scen", text)
    with pytest.raises(GoalFormatError) as exc:
        load_goals(path)
    check_goal_format_error(exc, path, line)
    assert words in str(exc.value)


def test_scen_not_integer(tmp_path: Path) -> None:
    path = write(tmp_path, "f.scen", "version 1\n0\tm.map\t8\t8\t1\t2\t3\t4\t5\n0\tm.map\t8\t8\t1\t2\t3.5\t4\t5\n")
    with pytest.raises(InvalidGoalError) as exc:
        load_goals(path)
    check_not_integer(exc, 1)
    assert exc.value.goal == (3.5, 4)
    assert str(path) in str(exc.value) and "line 3" in str(exc.value)


def test_bad_scen_columns() -> None:
    with pytest.raises(InvalidParameterError) as exc:
        load_goals(ARENA_SCEN, scen_columns="goals")
    assert exc.value.name == "scen_columns" and exc.value.value == "goals"


# --------------------------------------------------------------------------------------------
# CSV / text


def test_csv_with_header_comments_and_blanks(tmp_path: Path) -> None:
    text = "# goals for the arena\n\nx, y\n 1 , 12\n4,12   # the third\n\n\n 3.0,1e1\n-2,0\n"
    goals = load_goals(write(tmp_path, "g.csv", text))
    assert goals.dtype == np.int64
    assert goals.tolist() == [[1, 12], [4, 12], [3, 10], [-2, 0]]


def test_csv_without_header_and_crlf(tmp_path: Path) -> None:
    assert load_goals(write(tmp_path, "g.CSV", "1,2\r\n3,4\r\n")).tolist() == [[1, 2], [3, 4]]


def test_txt_blank_separated(tmp_path: Path) -> None:
    assert load_goals(write(tmp_path, "g.txt", "X Y\n1 2\n3\t4\n")).tolist() == [[1, 2], [3, 4]]


def test_csv_bom(tmp_path: Path) -> None:
    path = tmp_path / "bom.csv"
    path.write_bytes("\ufeffx,y\n5,6\n".encode())
    assert load_goals(path).tolist() == [[5, 6]]


@pytest.mark.parametrize("text", ["", "\n\n", "# nothing\n", "x,y\n"])
def test_csv_empty(tmp_path: Path, text: str) -> None:
    goals = load_goals(write(tmp_path, "e.csv", text))
    assert goals.shape == (0, 2) and goals.dtype == np.int64


@pytest.mark.parametrize(("text", "line", "words"), [
    ("x,y\n1,2\n3,4,5\n", 3, "got 3"),
    ("1,2\n3\n", 2, "got 1"),
    ("1,2\n3,\n", 2, "empty value"),
    ("1,2\n\n3,four\n", 3, "'four' is not a number"),
    ("x,1\n1,2\n", 1, "'x' is not a number"),
    ("1,2\nx,y\n", 2, "'x' is not a number"),
    ("1,abc\n", 1, "'abc' is not a number"),
    ("1;2\n", 1, "got 1"),
])
def test_csv_malformed(tmp_path: Path, text: str, line: int, words: str) -> None:
    path = write(tmp_path, "bad.csv", text)
    with pytest.raises(GoalFormatError) as exc:
        load_goals(path)
    check_goal_format_error(exc, path, line)
    assert words in str(exc.value)


@pytest.mark.parametrize(("text", "index", "line"), [
    ("x,y\n1,2\n3.5,4\n", 1, 3),
    ("1,nan\n", 0, 1),
    ("1,2\n3,4\ninf,0\n", 2, 3),
    ("# c\n1,2\n-infinity,0\n", 1, 3),
    ("0,1e-3\n", 0, 1),
])
def test_csv_not_integer(tmp_path: Path, text: str, index: int, line: int) -> None:
    path = write(tmp_path, "f.csv", text)
    with pytest.raises(InvalidGoalError) as exc:
        load_goals(path)
    check_not_integer(exc, index)
    assert str(path) in str(exc.value) and f"line {line}" in str(exc.value)
    assert exc.value.goal is not None and len(exc.value.goal) == 2


def test_csv_huge_coordinate(tmp_path: Path) -> None:
    with pytest.raises(InvalidGoalError) as exc:
        load_goals(write(tmp_path, "big.csv", "1,2\n3,99999999999999999999999\n"))
    assert exc.value.index == 1 and exc.value.reason == "off_map"


def test_write_goals_csv_round_trip(tmp_path: Path) -> None:
    goals = load_goals(ARENA_SCEN)
    path = tmp_path / "out.csv"
    write_goals_csv(goals, path)
    text = path.read_text(encoding="utf-8")
    assert text.startswith("x,y\n1,12\n1,10\n4,12\n")
    np.testing.assert_array_equal(load_goals(path), goals)
    write_goals_csv([(0, 0), (2.0, 3)], path)
    assert path.read_text(encoding="utf-8") == "x,y\n0,0\n2,3\n"
    write_goals_csv([], path)
    assert path.read_text(encoding="utf-8") == "x,y\n"
    assert load_goals(path).shape == (0, 2)


# --------------------------------------------------------------------------------------------
# JSON


@pytest.mark.parametrize("obj", [
    [[1, 2], [3, 4]],
    {"goals": [[1, 2], [3, 4]], "map": "arena.map"},
    [{"x": 1, "y": 2}, {"x": 3.0, "y": 4, "name": "b"}],
    {"goals": [{"x": 1, "y": 2}, [3, 4]]},
])
def test_json_shapes(tmp_path: Path, obj: object) -> None:
    path = write(tmp_path, "g.json", json.dumps(obj))
    goals = load_goals(path)
    assert goals.dtype == np.int64 and goals.tolist() == [[1, 2], [3, 4]]


def test_json_empty(tmp_path: Path) -> None:
    for text in ("[]", '{"goals": []}', ""):
        assert load_goals(write(tmp_path, "e.json", text)).shape == (0, 2)


def test_json_syntax_error(tmp_path: Path) -> None:
    path = write(tmp_path, "bad.json", '[\n  [1, 2],\n  [3, 4,]\n]\n')
    with pytest.raises(GoalFormatError) as exc:
        load_goals(path)
    check_goal_format_error(exc, path, 3)
    assert "not valid JSON" in str(exc.value)


@pytest.mark.parametrize(("obj", "words"), [
    ({"points": [[1, 2]]}, "'goals'"),
    ([[1, 2, 3]], "goal 0: expected [x, y]"),
    ([[1, 2], [3]], "goal 1: expected [x, y]"),
    ([[1, 2], 5], "goal 1: expected [x, y]"),
    ("1,2", "got str"),
    (42, "got int"),
    ({"goals": {"x": 1, "y": 2}}, "goal 0"),
    ([{"x": 1}], "needs keys 'x' and 'y'"),
    ([[1, "2"]], "'2' is not a number"),
    ([[True, 2]], "True is not a number"),
    ([[None, 2]], "None is not a number"),
])
def test_json_wrong_shape(tmp_path: Path, obj: object, words: str) -> None:
    path = write(tmp_path, "shape.json", json.dumps(obj))
    with pytest.raises(GoalFormatError) as exc:
        load_goals(path)
    check_goal_format_error(exc, path, None)
    assert words in str(exc.value)


@pytest.mark.parametrize(("text", "index"), [
    ("[[1, 2], [3.5, 4]]", 1),
    ("[[NaN, 2]]", 0),
    ('{"goals": [[0, 0], [1, 1], [2, Infinity]]}', 2),
    ('[{"x": 1, "y": 2.25}]', 0),
])
def test_json_not_integer(tmp_path: Path, text: str, index: int) -> None:
    path = write(tmp_path, "f.json", text)
    with pytest.raises(InvalidGoalError) as exc:
        load_goals(path)
    check_not_integer(exc, index)
    assert str(path) in str(exc.value)


# --------------------------------------------------------------------------------------------
# Files in general


@pytest.mark.parametrize("name", ["none.csv", "none.txt", "none.json", "none.scen", "none.xyz"])
def test_missing_goal_file(tmp_path: Path, name: str) -> None:
    path = tmp_path / name
    with pytest.raises(MapFileNotFoundError) as exc:
        load_goals(path)
    assert isinstance(exc.value, FileNotFoundError)
    assert Path(exc.value.path) == path
    assert "goal file" in str(exc.value) and str(path) in str(exc.value)


def test_goal_file_is_a_directory(tmp_path: Path) -> None:
    path = tmp_path / "goals.csv"
    path.mkdir()
    with pytest.raises(GoalFormatError) as exc:
        load_goals(path)
    check_goal_format_error(exc, path, None)


def test_unknown_goal_suffix(tmp_path: Path) -> None:
    path = write(tmp_path, "goals.xml", "<goals/>")
    with pytest.raises(GoalFormatError) as exc:
        load_goals(path)
    check_goal_format_error(exc, path, None)
    assert ".xml" in str(exc.value)


def test_not_utf8(tmp_path: Path) -> None:
    path = tmp_path / "latin.csv"
    path.write_bytes(b"x,y\n1,2 # caf\xe9\n")
    with pytest.raises(GoalFormatError) as exc:
        load_goals(path)
    check_goal_format_error(exc, path, None)


# --------------------------------------------------------------------------------------------
# parse_goals (in memory)


@pytest.mark.parametrize("obj", [
    [(1, 2), (3, 4)],
    [[1, 2], [3, 4]],
    ((1, 2), (3, 4)),
    np.array([[1, 2], [3, 4]]),
    np.array([[1, 2], [3, 4]], dtype=np.uint16),
    np.array([[1.0, 2.0], [3.0, 4.0]]),
    np.array([[1, 2], [3, 4]], dtype=object),
    [np.array([1, 2]), (np.int32(3), np.float32(4.0))],
    {"goals": [[1, 2], [3, 4]]},
    [{"x": 1, "y": 2}, {"x": 3, "y": 4}],
])
def test_parse_goals(obj: object) -> None:
    goals = parse_goals(obj)
    assert goals.dtype == np.int64 and goals.shape == (2, 2)
    assert goals.tolist() == [[1, 2], [3, 4]]


@pytest.mark.parametrize("obj", [[], (), np.zeros((0, 2)), np.zeros(0), {"goals": []}])
def test_parse_goals_empty(obj: object) -> None:
    goals = parse_goals(obj)
    assert goals.shape == (0, 2) and goals.dtype == np.int64


def test_parse_goals_result_is_a_copy() -> None:
    source = np.array([[1, 2]], dtype=np.int64)
    goals = parse_goals(source)
    goals[0, 0] = 9
    assert source[0, 0] == 1


@pytest.mark.parametrize(("obj", "words"), [
    (np.zeros((3, 3)), "shape (3, 3)"),
    (np.zeros(4), "shape (4,)"),
    (np.zeros((2, 2, 2)), "shape (2, 2, 2)"),
    (np.array([[True, False]]), "dtype bool"),
    (np.array([["1", "2"]]), "dtype <U1"),
    (np.zeros((1, 2), dtype=complex), "dtype complex128"),
    ([(1, 2, 3)], "goal 0"),
    ("12", "got str"),
    (None, "got NoneType"),
    ({"targets": []}, "'goals'"),
])
def test_parse_goals_bad_shape(obj: object, words: str) -> None:
    with pytest.raises(GoalFormatError) as exc:
        parse_goals(obj, source="request")
    assert isinstance(exc.value, ValueError)
    assert exc.value.path == "request" and str(exc.value).startswith("request:")
    assert words in str(exc.value)


@pytest.mark.parametrize(("obj", "index", "goal"), [
    ([(1, 2), (3.5, 4)], 1, (3.5, 4)),
    (np.array([[1.0, 2.0], [3.0, np.nan]]), 1, (3.0, math.nan)),
    ([(math.inf, 0)], 0, (math.inf, 0)),
    (np.array([[0.5, 0.0]], dtype=np.float32), 0, (0.5, 0.0)),
])
def test_parse_goals_not_integer(obj: object, index: int, goal: tuple[float, float]) -> None:
    with pytest.raises(InvalidGoalError) as exc:
        parse_goals(obj)
    check_not_integer(exc, index)
    got = exc.value.goal
    assert got is not None
    assert all((math.isnan(a) and math.isnan(b)) or a == b for a, b in zip(got, goal, strict=True))
    assert all(type(v) in (int, float) for v in got)


def test_parse_goals_large_unsigned() -> None:
    with pytest.raises(InvalidGoalError) as exc:
        parse_goals(np.array([[1, 2**63]], dtype=np.uint64))
    assert exc.value.reason == "off_map" and exc.value.index == 0
    assert parse_goals(np.array([[1, 2]], dtype=np.uint64)).tolist() == [[1, 2]]


# --------------------------------------------------------------------------------------------
# Headers, non-finite values and hostile input


@pytest.mark.parametrize("first", ["nan,nan", "inf,inf", "NaN, 1", "-inf 2", "Infinity,0", "nan\tnan"])
def test_first_line_of_non_finite_numbers_is_an_error_not_a_header(tmp_path: Path, first: str) -> None:
    path = write(tmp_path, "g.txt", f"{first}\n1,2\n3,4\n")
    with pytest.raises(NonFiniteCoordinateError) as exc:
        load_goals(path)
    err = exc.value
    assert isinstance(err, GoalFormatError) and isinstance(err, InvalidGoalError) and isinstance(err, ValueError)
    check_goal_format_error(exc, path, 1)
    check_not_integer(exc, 0)
    assert "non-finite coordinate" in str(err) and len(err.goal) == 2


def test_non_finite_on_a_later_line_and_in_other_formats(tmp_path: Path) -> None:
    with pytest.raises(NonFiniteCoordinateError) as exc:
        load_goals(write(tmp_path, "g.csv", "x,y\n1,2\ninf,0\n"))
    assert exc.value.line == 3 and exc.value.index == 1
    with pytest.raises(NonFiniteCoordinateError) as exc:
        load_goals(write(tmp_path, "g.json", "[[1, 2], [NaN, 3]]"))
    assert exc.value.index == 1 and exc.value.line is None
    scen = "version 1\n0\tm.map\t8\t8\t1\t2\tnan\t4\t5\n"
    with pytest.raises(NonFiniteCoordinateError) as exc:
        load_goals(write(tmp_path, "g.scen", scen))
    assert exc.value.line == 2
    with pytest.raises(InvalidGoalError) as exc:  # in memory there is no file to name
        parse_goals([(math.nan, 1)])
    assert not isinstance(exc.value, GoalFormatError)


@pytest.mark.parametrize(("header", "swapped"), [
    ("x,y", False), ("X Y", False), ("y,x", True), ("Y, X", True), ("row,col", True), ("col,row", False),
    ("goal_y,goal_x", True), ("goal-x goal-y", False), ("Goal X, Goal Y", False),
])
def test_header_sets_the_column_order(tmp_path: Path, header: str, swapped: bool) -> None:
    sep = "," if "," in header else " "
    goals = load_goals(write(tmp_path, "g.csv", f"{header}\n1{sep}2\n3{sep}4\n"))
    assert goals.tolist() == ([[2, 1], [4, 3]] if swapped else [[1, 2], [3, 4]])


@pytest.mark.parametrize(("header", "words"), [
    ("x,x", "names the x column twice"), ("row, y", "names the y column twice"),
    ("x,y,z", "header has 3 names, expected 2"), ("goals", "header has 1 name,"),
    ("a,b", "header column 'a' is not a coordinate"), ("y,b", "header column 'b' is not a coordinate"),
    ("a,x", "header column 'a' is not a coordinate"), ("Column 1,Column 2", "'Column 1' is not a coordinate"),
])
def test_bad_headers(tmp_path: Path, header: str, words: str) -> None:
    path = write(tmp_path, "g.csv", f"{header}\n1,2\n")
    with pytest.raises(GoalFormatError) as exc:
        load_goals(path)
    check_goal_format_error(exc, path, 1)
    assert words in str(exc.value)


def test_header_round_trip_with_swapped_columns(tmp_path: Path) -> None:
    goals = load_goals(ARENA_SCEN)
    path = write(tmp_path, "yx.csv", "y,x\n" + "".join(f"{y},{x}\n" for x, y in goals.tolist()))
    np.testing.assert_array_equal(load_goals(path), goals)


def test_deeply_nested_goal_json_names_the_file(tmp_path: Path) -> None:
    path = write(tmp_path, "deep.json", "[" * 100_000)
    with pytest.raises(GoalFormatError, match="nesting depth more than 64") as exc:
        load_goals(path)
    check_goal_format_error(exc, path, None)
    with pytest.raises(GoalFormatError, match="nested too deeply for the JSON parser"):
        load_goals(path, max_depth=10**6)  # the parser's own recursion limit, still our error


def test_json_number_of_thousands_of_digits(tmp_path: Path) -> None:
    path = write(tmp_path, "digits.json", "[[1, " + "9" * 5000 + "]]")
    with pytest.raises(GoalFormatError, match="not valid JSON") as exc:
        load_goals(path)
    check_goal_format_error(exc, path, None)


@pytest.mark.parametrize("text", [
    "1," + "2" * 10**6 + "x\n", ",".join(["1"] * 10**5) + "\n", "x,y\n" + "a" * 10**6 + ",1\n",
])
def test_messages_stay_short(tmp_path: Path, text: str) -> None:
    with pytest.raises(GoalFormatError) as exc:
        load_goals(write(tmp_path, "long.csv", text))
    assert len(str(exc.value)) < len(str(tmp_path)) + 250


def test_json_goal_messages_stay_short(tmp_path: Path) -> None:
    obj = [[1, 2], [list(range(10**5)), 1], {"x" * 10**5: 1}]
    with pytest.raises(GoalFormatError) as exc:
        load_goals(write(tmp_path, "g.json", json.dumps(obj)))
    assert "goal 1" in str(exc.value) and len(str(exc.value)) < len(str(tmp_path)) + 200
    with pytest.raises(GoalFormatError, match="needs keys 'x' and 'y'"):
        parse_goals([{1: 2, "a": 3}])  # mixed key types cannot be sorted; the message does not try


def test_many_blank_lines_are_read_lazily(tmp_path: Path) -> None:
    path = write(tmp_path, "blank.csv", "\n" * 2_000_000 + "1,2\n")
    assert load_goals(path).tolist() == [[1, 2]]
