"""The parsers' resource limits (docs/limits.md): one test per limit -- just over the limit is
refused with the right error naming the input and the limit, at the limit the input passes --
and the helpers behind them (the JSON nesting scan, bounded messages, lazy lines)."""

from __future__ import annotations

import io
import json
import re
import tracemalloc
from dataclasses import fields
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st
from PIL import Image

from multigoal import cli
from multigoal.exceptions import (GoalFormatError, GoalLimitError, InvalidParameterError, LimitExceededError,
                                  MapFormatError, MapLimitError, MapSizeError, MultigoalError, PlanFormatError,
                                  PlanLimitError)
from multigoal.grid import DEFAULT_MAX_CELLS
from multigoal.io._files import describe, iter_lines
from multigoal.io._json import nesting_depth
from multigoal.io.goals import load_goals, load_scen, parse_goals
from multigoal.io.limits import DEFAULT_LIMITS, Limits
from multigoal.io.maps import load_image_map, load_map, load_movingai_map, load_npy_map, load_ros_map
from multigoal.io.tsplib import load_best_solutions, load_tour, load_tsp
from multigoal.plan import Plan

ROOT = Path(__file__).resolve().parent.parent
DATA = Path(__file__).parent / "data"
ARENA = DATA / "movingai" / "arena.map"
ARENA_SCEN = DATA / "movingai" / "arena.map.scen"
EIL51 = DATA / "tsplib" / "eil51.tsp"
EIL51_TOUR = DATA / "tsplib" / "eil51.opt.tour"


def write(tmp_path: Path, name: str, data: str | bytes) -> Path:
    path = tmp_path / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(data.encode() if isinstance(data, str) else data)
    return path


def check_limit(exc: pytest.ExceptionInfo[Exception], path: Path, *, limit: int, option: str | None, what: str,
                base: type[MultigoalError]) -> None:
    """A limit error: the format's error and a LimitExceededError, naming the file, the limit
    and (unless fixed) the option, on one line."""
    err = exc.value
    assert isinstance(err, base) and isinstance(err, LimitExceededError) and isinstance(err, ValueError)
    assert Path(err.path) == path and str(path) in str(err)  # type: ignore[attr-defined]
    assert err.limit == limit and err.option == option and err.what == what  # type: ignore[attr-defined]
    assert str(limit) in str(err)
    if option is not None:
        assert option in str(err)
    assert "\n" not in str(err)


def small_plan(tmp_path: Path) -> Path:
    import multigoal

    grid = multigoal.OccupancyGrid.load(ARENA)
    return multigoal.plan(grid, multigoal.random_goals(grid, 3, seed=1), seed=1).to_json(tmp_path / "plan.json")


def pgm(tmp_path: Path, name: str = "floor.pgm") -> Path:
    path = tmp_path / name
    Image.fromarray(np.full((3, 4), 254, dtype=np.uint8)).save(path)
    return path


def ros_yaml(tmp_path: Path, text: str = "", name: str = "floor.yaml") -> Path:
    pgm(tmp_path)
    return write(tmp_path, name, "image: floor.pgm\nresolution: 0.05\n" + text)


# --------------------------------------------------------------------------------------------
# The table in docs/limits.md agrees with the code


def doc_rows() -> list[list[str]]:
    """The rows of the table of parser limits (the section "Resource limits of the file parsers")."""
    text = (ROOT / "docs" / "limits.md").read_text(encoding="utf-8")
    section = text.split("## Resource limits of the file parsers", 1)[1].split("\n## ", 1)[0]
    rows = [line.strip().strip("|").split("|") for line in section.splitlines() if line.startswith("| ")]
    return [[cell.strip() for cell in row] for row in rows[1:]]


def test_limits_table_matches_the_code() -> None:
    values = {f.name: getattr(DEFAULT_LIMITS, f.name) for f in fields(Limits)}
    values["DEFAULT_MAX_CELLS"] = DEFAULT_MAX_CELLS
    documented: set[str] = set()
    for parser, limit, default, _option, error, constant in doc_rows():
        assert error.split()[0].strip("`") in {"MapLimitError", "MapSizeError", "MapFormatError", "GoalLimitError",
                                                "GoalFormatError", "PlanLimitError", "ResultsFormatError", "as"}, error
        if constant == "-":
            continue
        name = constant.strip("`")
        assert name in values, f"{parser} / {limit}: unknown constant {name}"
        assert re.search(rf"\b{values[name]}\b", default), f"{name} = {values[name]} but the table says {default}"
        documented.add(name)
    assert documented == set(values), f"limits missing from docs/limits.md: {set(values) - documented}"


@pytest.mark.parametrize("call", [
    lambda: load_map(ARENA, max_bytes=0), lambda: load_map(ARENA, max_yaml_bytes=-1),
    lambda: load_goals(ARENA_SCEN, max_goals=True), lambda: load_goals(ARENA_SCEN, max_bytes="5"),
    lambda: load_goals(ARENA_SCEN, max_depth=1.5), lambda: load_scen(ARENA_SCEN, max_problems=0),
    lambda: load_tsp(EIL51, max_nodes=0), lambda: load_tour(EIL51_TOUR, max_bytes=0),
    lambda: parse_goals([[1, 2]], max_goals=0), lambda: Plan.from_json(ARENA, max_depth=0),
])
def test_limit_options_must_be_positive_integers(call) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(InvalidParameterError) as exc:
        call()
    assert exc.value.name.startswith("max_")


# --------------------------------------------------------------------------------------------
# Bytes of map files (max_bytes, max_yaml_bytes)


def map_files(tmp_path: Path) -> dict[str, Path]:
    """One small file of each map format; the ROS entry is its image."""
    blocked = load_movingai_map(ARENA).blocked
    npy = tmp_path / "arena.npy"
    np.save(npy, blocked)
    png = tmp_path / "arena.png"
    Image.fromarray(np.where(blocked, 0, 255).astype(np.uint8)).save(png)
    return {"movingai": ARENA, "npy": npy, "image": png, "ros": pgm(tmp_path)}


@pytest.mark.parametrize("kind", ["movingai", "npy", "image", "ros"])
def test_map_max_bytes(tmp_path: Path, kind: str) -> None:
    path = map_files(tmp_path)[kind]
    size = path.stat().st_size
    target = ros_yaml(tmp_path) if kind == "ros" else path
    assert load_map(target, max_bytes=size).width > 0
    with pytest.raises(MapLimitError) as exc:
        load_map(target, max_bytes=size - 1)
    check_limit(exc, path, limit=size - 1, option="max_bytes", what="bytes", base=MapFormatError)
    assert exc.value.value == size


def test_default_map_byte_limit_is_checked_before_reading(tmp_path: Path) -> None:
    path = tmp_path / "sparse.map"
    with open(path, "wb") as f:  # a sparse file: 1 GiB + 1 byte on paper, nothing on disk
        f.truncate(DEFAULT_LIMITS.map_bytes + 1)
    with pytest.raises(MapLimitError) as exc:
        load_map(path)
    check_limit(exc, path, limit=DEFAULT_LIMITS.map_bytes, option="max_bytes", what="bytes", base=MapFormatError)


def test_ros_max_yaml_bytes(tmp_path: Path) -> None:
    path = ros_yaml(tmp_path, "# padding\n" * 10)
    size = path.stat().st_size
    assert load_ros_map(path, max_yaml_bytes=size).width == 4
    with pytest.raises(MapLimitError) as exc:
        load_map(path, max_yaml_bytes=size - 1)
    check_limit(exc, path, limit=size - 1, option="max_yaml_bytes", what="bytes", base=MapFormatError)
    big = ros_yaml(tmp_path, "#" * DEFAULT_LIMITS.yaml_bytes, name="big.yaml")
    with pytest.raises(MapLimitError, match="max_yaml_bytes"):
        load_map(big)


# --------------------------------------------------------------------------------------------
# Fixed limits of the ROS YAML and MovingAI formats


def nested_list(depth: int) -> str:
    return "[" * depth + "1" + "]" * depth


def test_ros_yaml_nesting_depth(tmp_path: Path) -> None:
    limit = DEFAULT_LIMITS.yaml_depth
    ok = ros_yaml(tmp_path, f"extra: {nested_list(limit - 1)}\n")  # the mapping is level 1
    assert load_ros_map(ok).width == 4
    deep = ros_yaml(tmp_path, f"extra: {nested_list(limit)}\n", name="deep.yaml")
    with pytest.raises(MapLimitError) as exc:
        load_ros_map(deep)
    check_limit(exc, deep, limit=limit, option=None, what="YAML nesting depth", base=MapFormatError)
    assert exc.value.line == 3


def test_ros_yaml_deep_nesting_is_not_a_recursion_error(tmp_path: Path) -> None:
    path = ros_yaml(tmp_path, f"extra: {nested_list(20000)}\n")
    with pytest.raises(MapLimitError):
        load_ros_map(path)


def test_ros_image_name_length(tmp_path: Path) -> None:
    cap = DEFAULT_LIMITS.yaml_image_chars
    at = write(tmp_path, "at.yaml", f"image: {'a/' * ((cap - 6) // 2)}x.pgm\nresolution: 1\n")
    with pytest.raises(MapFormatError) as exc:  # a long name is fine; this one just does not exist
        load_ros_map(at)
    assert not isinstance(exc.value, MapLimitError)
    over = write(tmp_path, "over.yaml", f"image: {'a' * (cap + 1)}\nresolution: 1\n")
    with pytest.raises(MapLimitError) as exc:
        load_ros_map(over)
    check_limit(exc, over, limit=cap, option=None, what="characters", base=MapFormatError)
    assert exc.value.field == "image" and len(str(exc.value)) < 300


def test_ros_numeric_string_length(tmp_path: Path) -> None:
    cap = DEFAULT_LIMITS.yaml_number_chars
    at = "0.05".ljust(cap, "0")
    pgm(tmp_path)
    path = write(tmp_path, "at.yaml", f"image: floor.pgm\nresolution: '{at}'\n")
    assert load_ros_map(path).resolution == 0.05
    path = write(tmp_path, "over.yaml", f"image: floor.pgm\nresolution: '{at}0'\n")
    with pytest.raises(MapFormatError, match="expected a number") as exc:
        load_ros_map(path)
    assert exc.value.field == "resolution"


def test_movingai_header_line_length(tmp_path: Path) -> None:
    cap = DEFAULT_LIMITS.movingai_header_line_bytes
    rows = "type octile\nheight 1\nwidth 3\nmap\n...\n"
    at = write(tmp_path, "at.map", "type " + "o" * (cap - 6) + "\n" + rows.split("\n", 1)[1])
    assert load_movingai_map(at).width == 3
    over = write(tmp_path, "over.map", "type " + "o" * (cap - 5) + "\n" + rows.split("\n", 1)[1])
    with pytest.raises(MapLimitError) as exc:
        load_movingai_map(over)
    check_limit(exc, over, limit=cap, option=None, what="header line bytes", base=MapFormatError)
    assert exc.value.line == 1


def test_movingai_size_digits(tmp_path: Path) -> None:
    path = write(tmp_path, "digits.map", f"type octile\nheight {'9' * 4000}\nwidth 3\nmap\n...\n")
    with pytest.raises(MapFormatError, match="more than 12 digits") as exc:
        load_movingai_map(path)
    assert exc.value.line == 2 and len(str(exc.value)) < 300
    path = write(tmp_path, "huge.map", f"type octile\nheight {'9' * 12}\nwidth {'9' * 12}\nmap\n...\n")
    with pytest.raises(MapSizeError):
        load_movingai_map(path)


# --------------------------------------------------------------------------------------------
# Declared sizes that the file does not hold (refused before allocation, whatever max_cells)


def peak_memory(call) -> tuple[BaseException | None, int]:  # type: ignore[no-untyped-def]
    """The exception ``call()`` raises and the peak of traced memory meanwhile."""
    tracemalloc.start()
    try:
        call()
        error = None
    except Exception as exc:  # noqa: BLE001
        error = exc
    finally:
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
    return error, peak


def npy_header_only(shape: tuple[int, int], dtype: str = "|u1") -> bytes:
    out = io.BytesIO()
    np.lib.format.write_array_header_1_0(out, {"shape": shape, "fortran_order": False, "descr": dtype})
    return out.getvalue()


def png_header_only(width: int, height: int) -> bytes:
    import struct
    import zlib

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    ihdr = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(b"\0" * 100))
            + chunk(b"IEND", b""))


@pytest.mark.parametrize(("name", "data", "words"), [
    ("claims.map", b"type octile\nheight 100000\nwidth 100000\nmap\n....\n", "row 0 has 4 characters"),
    ("claims-rows.map", b"type octile\nheight 100000\nwidth 4\nmap\n....\n....\n", "file ends after 2 of 100000"),
    ("claims.npy", npy_header_only((100000, 100000)), "need at least 10000000000 bytes"),
    ("claims-f8.npy", npy_header_only((20000, 20000), "<f8") + b"\0" * 1000, "need at least 3200000000 bytes"),
    ("claims.png", png_header_only(12000, 12000), "need at least 17453 bytes of image data"),
    ("claims.pgm", b"P5\n12000 12000\n255\n" + b"\0" * 100, "need at least 18000000 bytes"),
    ("claims-plain.pgm", b"P2\n12000 12000\n255\n0 0 0\n", "need at least 144000000 bytes"),
    ("claims.bmp", None, "of image data"),
])
def test_declared_size_without_the_data(tmp_path: Path, name: str, data: bytes | None, words: str) -> None:
    if data is None:  # a BMP header claiming 12000 x 12000 8-bit pixels, cut after the palette
        out = io.BytesIO()
        Image.fromarray(np.zeros((2, 2), dtype=np.uint8)).save(out, "BMP")
        raw = bytearray(out.getvalue())
        raw[18:26] = (12000).to_bytes(4, "little") * 2
        data = bytes(raw)
    path = write(tmp_path, name, data)
    error, peak = peak_memory(lambda: load_map(path, max_cells=10**10))
    assert isinstance(error, MapFormatError) and not isinstance(error, MapSizeError), error
    assert Path(error.path) == path and words in str(error)
    assert peak < 20_000_000  # the declared grid would take gigabytes


def test_declared_size_with_the_data_passes(tmp_path: Path) -> None:
    blocked = load_movingai_map(ARENA).blocked
    path = tmp_path / "exact.npy"
    np.save(path, blocked)
    truncated = write(tmp_path, "cut.npy", path.read_bytes()[:-1])
    assert load_map(path).width == 49
    with pytest.raises(MapFormatError, match=r"need at least 2401 bytes of array data, but the file holds only 2400"):
        load_map(truncated)


@pytest.mark.parametrize("where", ["movingai", "npy", "image"])
def test_out_of_memory_is_a_map_size_error(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, where: str) -> None:
    """A grid that the limits allow but the machine cannot hold: MapSizeError, not MemoryError."""
    from multigoal.io import maps

    def no_memory(*args: object, **kwargs: object) -> None:
        raise MemoryError

    path = map_files(tmp_path)[where]
    if where == "movingai":
        monkeypatch.setattr(maps.np, "empty", no_memory)
    elif where == "npy":
        monkeypatch.setattr(maps.np.lib.format, "read_array", no_memory)
    else:
        monkeypatch.setattr(maps, "_image_pixels", no_memory)
    with pytest.raises(MapSizeError, match="not enough memory to load a map of 49x49") as exc:
        load_map(path)
    assert Path(exc.value.path) == path and exc.value.limit == DEFAULT_MAX_CELLS


# --------------------------------------------------------------------------------------------
# Goal files: bytes, goals, JSON depth


@pytest.mark.parametrize(("name", "text"), [
    ("g.csv", "x,y\n1,2\n3,4\n"), ("g.json", "[[1, 2], [3, 4]]"), ("g.scen", ARENA_SCEN.read_text()),
])
def test_goal_max_bytes(tmp_path: Path, name: str, text: str) -> None:
    path = write(tmp_path, name, text)
    size = path.stat().st_size
    assert len(load_goals(path, max_bytes=size)) > 0
    with pytest.raises(GoalLimitError) as exc:
        load_goals(path, max_bytes=size - 1)
    check_limit(exc, path, limit=size - 1, option="max_bytes", what="bytes", base=GoalFormatError)


def test_goal_max_goals_csv(tmp_path: Path) -> None:
    path = write(tmp_path, "g.csv", "x,y\n1,2\n# note\n3,4\n5,6\n")
    assert len(load_goals(path, max_goals=3)) == 3
    with pytest.raises(GoalLimitError) as exc:
        load_goals(path, max_goals=2)
    check_limit(exc, path, limit=2, option="max_goals", what="goals", base=GoalFormatError)
    assert exc.value.line == 5


def test_goal_max_goals_json_and_memory(tmp_path: Path) -> None:
    path = write(tmp_path, "g.json", json.dumps({"goals": [[1, 2], [3, 4], [5, 6]]}))
    assert len(load_goals(path, max_goals=3)) == 3
    with pytest.raises(GoalLimitError) as exc:
        load_goals(path, max_goals=2)
    check_limit(exc, path, limit=2, option="max_goals", what="goals", base=GoalFormatError)
    assert exc.value.value == 3
    assert len(parse_goals(np.zeros((3, 2)), max_goals=3)) == 3
    for goals in (np.zeros((3, 2)), [(0, 0)] * 3, ((i, i) for i in range(3))):
        with pytest.raises(GoalLimitError, match="max_goals"):
            parse_goals(goals, source="request", max_goals=2)


def test_goal_max_goals_scen(tmp_path: Path) -> None:
    assert len(load_goals(ARENA_SCEN, max_goals=160)) == 160
    assert len(load_scen(ARENA_SCEN, max_problems=160)) == 160
    with pytest.raises(GoalLimitError) as exc:
        load_goals(ARENA_SCEN, max_goals=159)
    check_limit(exc, ARENA_SCEN, limit=159, option="max_problems", what="problems", base=GoalFormatError)
    assert exc.value.line == 161 and "max_goals" in str(exc.value)
    assert len(load_goals(ARENA_SCEN, scen_columns="both", max_goals=320)) == 320
    with pytest.raises(GoalLimitError) as exc:
        load_goals(ARENA_SCEN, scen_columns="both", max_goals=319)
    check_limit(exc, ARENA_SCEN, limit=319, option="max_goals", what="goals (start and goal of each problem)",
                base=GoalFormatError)


def test_goal_json_depth(tmp_path: Path) -> None:
    limit = DEFAULT_LIMITS.goal_json_depth
    ok = write(tmp_path, "ok.json", '{"goals": [[1, 2]], "meta": ' + nested_list(limit - 1) + "}")
    assert load_goals(ok).tolist() == [[1, 2]]
    deep = write(tmp_path, "deep.json", '{"goals": [[1, 2]], "meta": ' + nested_list(limit) + "}")
    with pytest.raises(GoalLimitError) as exc:
        load_goals(deep)
    check_limit(exc, deep, limit=limit, option="max_depth", what="nesting depth", base=GoalFormatError)
    assert exc.value.value == limit + 1
    assert load_goals(deep, max_depth=limit + 1).tolist() == [[1, 2]]


# --------------------------------------------------------------------------------------------
# TSPLIB: bytes, nodes, digits


@pytest.mark.parametrize(("path", "load"), [(EIL51, load_tsp), (EIL51_TOUR, load_tour)])
def test_tsplib_max_bytes(path: Path, load) -> None:  # type: ignore[no-untyped-def]
    size = path.stat().st_size
    assert len(load(path, max_bytes=size).coords if load is load_tsp else load(path, max_bytes=size)) == 51
    with pytest.raises(GoalLimitError) as exc:
        load(path, max_bytes=size - 1)
    check_limit(exc, path, limit=size - 1, option="max_bytes", what="bytes", base=GoalFormatError)


def test_best_solutions_max_bytes(tmp_path: Path) -> None:
    path = write(tmp_path, "bestSolutions.txt", "eil51 : 426\n")
    assert load_best_solutions(path, max_bytes=12) == {"eil51": 426}
    with pytest.raises(GoalLimitError, match="max_bytes"):
        load_best_solutions(path, max_bytes=11)


def test_tsplib_max_nodes(tmp_path: Path) -> None:
    assert load_tsp(EIL51, max_nodes=51).dimension == 51
    with pytest.raises(GoalLimitError) as exc:
        load_tsp(EIL51, max_nodes=50)
    check_limit(exc, EIL51, limit=50, option="max_nodes", what="nodes", base=GoalFormatError)
    assert exc.value.line == 4 and exc.value.value == 51
    assert len(load_tour(EIL51_TOUR, max_nodes=51)) == 51
    with pytest.raises(GoalLimitError, match="max_nodes"):
        load_tour(EIL51_TOUR, max_nodes=50)
    no_dimension = write(tmp_path, "t.tour", "TYPE : TOUR\nTOUR_SECTION\n1 2 3\n-1\n")
    assert load_tour(no_dimension, max_nodes=3) == [0, 1, 2]
    with pytest.raises(GoalLimitError) as exc:
        load_tour(no_dimension, max_nodes=2)
    check_limit(exc, no_dimension, limit=2, option="max_nodes", what="nodes", base=GoalFormatError)


def test_tsplib_declared_dimension_is_checked_before_allocation(tmp_path: Path) -> None:
    text = "NAME : big\nTYPE : TSP\nDIMENSION : 1000000000000\nEDGE_WEIGHT_TYPE : EUC_2D\nNODE_COORD_SECTION\n1 0 0\n"
    path = write(tmp_path, "big.tsp", text)
    error, peak = peak_memory(lambda: load_tsp(path))
    assert isinstance(error, GoalLimitError) and error.line == 3 and "DIMENSION 1000000000000" in str(error)
    error, peak = peak_memory(lambda: load_tsp(path, max_nodes=10**13))
    assert type(error) is GoalFormatError and "holds at most 16 node lines" in str(error)
    assert peak < 5_000_000


def test_tsplib_integer_digits(tmp_path: Path) -> None:
    digits = DEFAULT_LIMITS.tsp_int_digits
    header = "TYPE : TSP\nEDGE_WEIGHT_TYPE : EUC_2D\nDIMENSION : {}\nNODE_COORD_SECTION\n1 0 0\n"
    with pytest.raises(GoalLimitError):  # 18 digits: read, then over max_nodes
        load_tsp(write(tmp_path, "a.tsp", header.format("9" * digits)))
    with pytest.raises(GoalFormatError, match=f"more than {digits} digits") as exc:
        load_tsp(write(tmp_path, "b.tsp", header.format("9" * 5000)))
    assert exc.value.line == 3 and len(str(exc.value)) < 300


# --------------------------------------------------------------------------------------------
# Plan files: bytes, depth


def test_plan_max_bytes(tmp_path: Path) -> None:
    path = small_plan(tmp_path)
    size = path.stat().st_size
    assert Plan.from_json(path, max_bytes=size).status == "ok"
    with pytest.raises(PlanLimitError) as exc:
        Plan.from_json(path, max_bytes=size - 1)
    check_limit(exc, path, limit=size - 1, option="max_bytes", what="bytes", base=PlanFormatError)


def test_plan_depth(tmp_path: Path) -> None:
    limit = DEFAULT_LIMITS.plan_json_depth
    data = json.loads(small_plan(tmp_path).read_text())
    data["settings"]["note"] = json.loads(nested_list(limit - 2))  # the settings object is level 2
    ok = write(tmp_path, "ok.json", json.dumps(data))
    assert Plan.from_json(ok).settings["note"] is not None
    data["settings"]["note"] = json.loads(nested_list(limit - 1))
    deep = write(tmp_path, "deep.json", json.dumps(data))
    with pytest.raises(PlanLimitError) as exc:
        Plan.from_json(deep)
    check_limit(exc, deep, limit=limit, option="max_depth", what="nesting depth", base=PlanFormatError)
    assert Plan.from_json(deep, max_depth=limit + 1).status == "ok"


# --------------------------------------------------------------------------------------------
# The command line: one line, exit 2


@pytest.mark.parametrize(("args", "files"), [
    (["info", "{dir}/lol.yaml"], {"lol.yaml": "a: &a [x, x]\nimage: *a\nresolution: 1\n"}),
    (["info", "{dir}/huge.map", "--max-cells", "10000000000"],
     {"huge.map": "type octile\nheight 100000\nwidth 100000\nmap\n.\n"}),
    (["plan", "{dir}/m.map", "--goals", "{dir}/deep.json"], {"m.map": "type octile\nheight 1\nwidth 3\nmap\n...\n",
                                                            "deep.json": "[" * 100000}),
    (["check", "{dir}/m.map", "{dir}/plan.json"], {"m.map": "type octile\nheight 1\nwidth 3\nmap\n...\n",
                                                   "plan.json": "[" * 100000}),
    (["tsp", "{dir}/big.tsp"], {"big.tsp": "TYPE : TSP\nDIMENSION : 1000000000000\nEDGE_WEIGHT_TYPE : EUC_2D\n"
                                           "NODE_COORD_SECTION\n1 0 0\n"}),
    (["plan", "{dir}/m.map", "--goals", "{dir}/nan.csv"], {"m.map": "type octile\nheight 1\nwidth 3\nmap\n...\n",
                                                          "nan.csv": "nan,nan\n0,0\n2,0\n"}),
])
def test_cli_reports_limit_errors_on_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str], args: list[str],
                                              files: dict[str, str]) -> None:
    for name, text in files.items():
        write(tmp_path, name, text)
    assert cli.main([a.format(dir=tmp_path) for a in args]) == cli.EXIT_INPUT
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("multigoal: error: ") and str(tmp_path) in err
    assert "Traceback" not in err and len(err) < 400


# --------------------------------------------------------------------------------------------
# Helpers: the JSON nesting scan, bounded messages, lazy lines


def reference_depth(data: bytes) -> int:
    """The depth a left-to-right JSON parser reaches (it stops at a stray closer or backslash)."""
    depth = deepest = 0
    in_string = escaped = False
    for ch in data.decode("latin-1"):
        if in_string:
            if escaped:
                escaped = False
            elif ch == "\\":
                escaped = True
            elif ch == '"':
                in_string = False
        elif ch == "\\":
            return deepest
        elif ch == '"':
            in_string = True
        elif ch in "[{":
            depth += 1
            deepest = max(deepest, depth)
        elif ch in "]}":
            depth -= 1
            if depth < 0:
                return deepest
    return deepest


json_values = st.recursive(st.none() | st.integers() | st.text(alphabet='[]{}"\\ab'),
                           lambda inner: st.lists(inner, max_size=4) | st.dictionaries(
                               st.text(alphabet='[]{}"\\k', max_size=3), inner, max_size=3), max_leaves=30)


def true_depth(value: object) -> int:
    if isinstance(value, list):
        return 1 + max(map(true_depth, value), default=0)
    if isinstance(value, dict):
        return 1 + max(map(true_depth, value.values()), default=0)
    return 0


@pytest.mark.parametrize("chunk", [1, 3, 1 << 20])
@given(value=json_values)
def test_nesting_depth_is_exact_on_json(chunk: int, value: object) -> None:
    import multigoal.io._json as scan

    scan._CHUNK, saved = chunk, scan._CHUNK
    try:
        assert nesting_depth(json.dumps(value).encode()) == true_depth(value)
    finally:
        scan._CHUNK = saved


@given(data=st.binary(max_size=60) | st.text(alphabet='[]{}"\\\\ a,:').map(str.encode))
def test_nesting_depth_never_under_reports(data: bytes) -> None:
    import multigoal.io._json as scan

    saved = scan._CHUNK
    try:
        for chunk in (1, 2, 7, saved):
            scan._CHUNK = chunk
            assert nesting_depth(data) >= reference_depth(data)
    finally:
        scan._CHUNK = saved


def test_nesting_depth_is_linear_and_stops_early() -> None:
    assert 64 < nesting_depth(b"[" * 10_000_000, stop=64) <= 1 << 20  # stopped after the first chunk
    assert nesting_depth(b'["' + b"[" * 1000 + b'"]') == 1
    assert nesting_depth(b'["\\"[[[", [[1]]]') == 3
    assert nesting_depth(b'["\\\\"]]]]]][[[[') == 1


@given(text=st.text(alphabet=st.sampled_from(list("ab \n\r\x0b\x0c\x1c\x1d\x1e\x85\u2028\u2029"))))
def test_iter_lines_splits_like_splitlines(text: str) -> None:
    assert list(iter_lines(text)) == text.splitlines()


def laughs(levels: int) -> list[object]:
    value: list[object] = ["lol"] * 10
    for _ in range(levels):
        value = [value] * 10
    return value


@pytest.mark.parametrize("value", [
    "x" * 10**6, 10**100000, -(10**5000), laughs(9), {"k" * 1000: [1] * 10**5}, b"\0" * 10**5, 1.5e300,
    [[[[[[[[[[[]]]]]]]]]]], object(),
], ids=["long-str", "huge-int", "huge-negative-int", "laughs", "big-dict", "bytes", "float", "nested", "object"])
def test_describe_is_short(value: object) -> None:
    text = describe(value)
    assert len(text) <= 60 and "\n" not in text


def test_ros_billion_laughs_is_refused_fast(tmp_path: Path) -> None:
    lines = ['a: &a ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]']
    for prev, name in zip("abcdefgh", "bcdefghi", strict=True):
        lines.append(f"{name}: &{name} [" + ", ".join([f"*{prev}"] * 10) + "]")
    for field in ("image", "origin", "resolution"):
        path = write(tmp_path, f"{field}.yaml", "\n".join(lines) + f"\n{field}: *i\nimage: m.pgm\nresolution: 1\n")
        assert len(path.read_bytes()) < 1000
        error, peak = peak_memory(lambda: load_ros_map(path))  # noqa: B023
        assert isinstance(error, MapFormatError) and "anchors and aliases" in str(error), error
        assert Path(error.path) == path and error.line == 1 and peak < 2_000_000


def test_yaml_module_still_expands_aliases() -> None:
    """(The refusal is ours: plain safe_load would build the document.)"""
    assert yaml.safe_load("a: &a [1]\nb: *a\n") == {"a": [1], "b": [1]}


def test_limits_defaults_are_sane() -> None:
    limits = DEFAULT_LIMITS
    assert limits.map_bytes == 1 << 30 and limits.goals == 10**6 and limits.goal_json_depth == 64
    assert limits.plan_json_depth == 64 and limits.yaml_bytes == 64 << 10
    with pytest.raises(AttributeError):
        limits.goals = 5  # type: ignore[misc]
    assert issubclass(MapLimitError, MapFormatError) and not issubclass(MapSizeError, LimitExceededError)
    assert MapSizeError.option == "max_cells"


def test_load_image_map_keyword(tmp_path: Path) -> None:
    path = map_files(tmp_path)["image"]
    assert load_image_map(path, max_bytes=path.stat().st_size).width == 49
    assert load_npy_map(map_files(tmp_path)["npy"], max_bytes=10**6).width == 49
