"""Tests of multigoal.io.maps: MovingAI, ROS map_server, image and .npy maps."""

from __future__ import annotations

import struct
import tracemalloc
import zlib
from pathlib import Path

import numpy as np
import pytest
import yaml
from PIL import Image

from multigoal import OccupancyGrid
from multigoal.exceptions import (
    InvalidParameterError,
    MapFileNotFoundError,
    MapFormatError,
    MapLimitError,
    MapSizeError,
)
from multigoal.grid import DEFAULT_MAX_CELLS
from multigoal.io.maps import (
    load_image_map,
    load_map,
    load_movingai_map,
    load_npy_map,
    load_ros_map,
    write_movingai_map,
)

DATA = Path(__file__).parent / "data" / "movingai"
ARENA = DATA / "arena.map"
MAZE = DATA / "maze-32-32-2.map"


def independent_blocked(path: Path) -> np.ndarray:
    """Blocked cells of a MovingAI map, parsed differently from the loader: text lines, the grid
    is whatever follows the line 'map'."""
    lines = path.read_text(encoding="ascii").splitlines()
    rows = lines[lines.index("map") + 1:]
    return np.array([[c not in ".GS" for c in row] for row in rows if row])


def movingai_text(rows: list[str], *, width: int | None = None, height: int | None = None) -> str:
    """A MovingAI file for the given rows (header size taken from the rows unless given)."""
    w = len(rows[0]) if width is None else width
    h = len(rows) if height is None else height
    return f"type octile\nheight {h}\nwidth {w}\nmap\n" + "".join(r + "\n" for r in rows)


def write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="ascii", newline="")
    return path


# --------------------------------------------------------------------------------------------
# MovingAI: real files


@pytest.mark.parametrize(("path", "size", "blocked"), [(ARENA, 49, 347), (MAZE, 32, 358)])
def test_real_movingai_maps(path: Path, size: int, blocked: int) -> None:
    grid = load_map(path)
    assert isinstance(grid, OccupancyGrid)
    assert (grid.width, grid.height) == (size, size)
    assert grid.blocked_count == blocked
    assert int(grid.blocked.sum()) == blocked
    np.testing.assert_array_equal(grid.blocked, independent_blocked(path))
    assert grid.source == str(path)
    assert grid.resolution is None and grid.origin is None


def test_real_map_coordinates_are_column_row() -> None:
    grid = load_movingai_map(ARENA)
    rows = ARENA.read_text(encoding="ascii").splitlines()[4:]
    for x, y in [(0, 0), (3, 1), (19, 1), (48, 48), (10, 30)]:
        assert grid.is_blocked(x, y) == (rows[y][x] not in ".GS")


def test_suffix_is_case_insensitive(tmp_path: Path) -> None:
    path = tmp_path / "ARENA.MAP"
    path.write_bytes(ARENA.read_bytes())
    np.testing.assert_array_equal(load_map(path).blocked, load_map(ARENA).blocked)


def test_crlf_and_trailing_blank_lines(tmp_path: Path) -> None:
    text = ARENA.read_bytes().replace(b"\n", b"\r\n") + b"\r\n\r\n  \n"
    path = tmp_path / "crlf.map"
    path.write_bytes(text)
    np.testing.assert_array_equal(load_map(path).blocked, load_map(ARENA).blocked)


def test_movingai_characters(tmp_path: Path) -> None:
    path = write(tmp_path, "chars.map", movingai_text([".GS@OTWx", "........"]))
    grid = load_map(path)
    assert grid.blocked[0].tolist() == [False, False, False, True, True, True, True, True]
    assert not grid.blocked[1].any()


def test_header_in_any_order(tmp_path: Path) -> None:
    path = write(tmp_path, "order.map", "width 3\nType octile\n\nheight 2\nmap\n@..\n...\n")
    grid = load_map(path)
    assert (grid.width, grid.height, grid.blocked_count) == (3, 2, 1)


def test_write_movingai_round_trip(tmp_path: Path) -> None:
    rng = np.random.default_rng(7)
    blocked = rng.random((13, 21)) < 0.3
    path = tmp_path / "out.map"
    write_movingai_map(OccupancyGrid(blocked), path)
    text = path.read_text(encoding="ascii")
    assert text.startswith("type octile\nheight 13\nwidth 21\nmap\n")
    assert set(text.split("map\n", 1)[1]) <= {".", "@", "\n"}
    np.testing.assert_array_equal(load_map(path).blocked, blocked)


def test_write_real_map_round_trip(tmp_path: Path) -> None:
    grid = load_map(MAZE)
    write_movingai_map(grid, tmp_path / "maze.map")
    np.testing.assert_array_equal(load_map(tmp_path / "maze.map").blocked, grid.blocked)


# --------------------------------------------------------------------------------------------
# MovingAI: errors


def check_format_error(exc: pytest.ExceptionInfo[MapFormatError], path: Path, *, line: int | None = None,
                       field: str | None = None) -> None:
    """Common checks of a MapFormatError: a ValueError, naming file and line or field."""
    err = exc.value
    assert isinstance(err, ValueError)
    assert err.path is not None and Path(err.path) == path
    assert str(path) in str(err)
    if line is not None:
        assert err.line == line
        assert f"line {line}" in str(err)
    if field is not None:
        assert err.field == field
        assert repr(field) in str(err)


def test_row_too_short(tmp_path: Path) -> None:
    rows = ["." * 32] * 32
    rows[7] = "." * 30
    path = write(tmp_path, "short.map", movingai_text(rows, width=32))
    with pytest.raises(MapFormatError) as exc:
        load_map(path)
    check_format_error(exc, path, line=12)
    assert "row 7 has 30 characters, header says width 32" in str(exc.value)


def test_row_too_long(tmp_path: Path) -> None:
    rows = ["." * 5] * 4
    rows[2] = "." * 6
    path = write(tmp_path, "long.map", movingai_text(rows, width=5))
    with pytest.raises(MapFormatError) as exc:
        load_map(path)
    check_format_error(exc, path, line=7)
    assert "row 2 has 6 characters, header says width 5" in str(exc.value)


def test_empty_row_in_the_middle(tmp_path: Path) -> None:
    path = write(tmp_path, "gap.map", movingai_text(["...", "", "...", "..."], width=3, height=4))
    with pytest.raises(MapFormatError) as exc:
        load_map(path)
    check_format_error(exc, path, line=6)
    assert "row 1 has 0 characters" in str(exc.value)


@pytest.mark.parametrize("tail", ["", "\n\n", "\r\n"])
def test_too_few_rows(tmp_path: Path, tail: str) -> None:
    path = write(tmp_path, "few.map", movingai_text(["." * 32] * 10, height=32) + tail)
    with pytest.raises(MapFormatError) as exc:
        load_map(path)
    check_format_error(exc, path, line=15)
    assert "file ends after 10 of 32 rows" in str(exc.value)


def test_extra_rows(tmp_path: Path) -> None:
    path = write(tmp_path, "extra.map", movingai_text(["...", "...", "..."], height=2))
    with pytest.raises(MapFormatError) as exc:
        load_map(path)
    check_format_error(exc, path, line=7)
    assert "extra row" in str(exc.value)


@pytest.mark.parametrize(("text", "line", "words"), [
    ("type octile\nheight abc\nwidth 3\nmap\n...\n", 2, "bad height 'abc'"),
    ("type octile\nheight 2\nwidth -3\nmap\n...\n", 3, "bad width '-3'"),
    ("type octile\nheight 2\nwidth 3.5\nmap\n...\n", 3, "bad width '3.5'"),
    ("type octile\nwidth 3\nmap\n...\n", 3, "'height'"),
    ("height 1\nwidth 3\nmap\n...\n", 3, "'type'"),
    ("type octile\nheight 1\nheight 1\nwidth 3\nmap\n...\n", 3, "second 'height'"),
    ("type octile\nheight\nwidth 3\nmap\n...\n", 2, "no value"),
    ("type octile\nheight 1\nwidth 3\nsize 9\nmap\n...\n", 4, "unexpected header line 'size 9'"),
    ("...\n...\n", 1, "unexpected header line"),
    ("type octile\nheight 1\nwidth 3\n", 4, "file ends before the 'map' line"),
    ("type octile\nheight 1\nwidth 3\nmap now\n...\n", 4, "after 'map'"),
    ("", 1, "file is empty"),
])
def test_bad_header(tmp_path: Path, text: str, line: int, words: str) -> None:
    path = write(tmp_path, "bad.map", text)
    with pytest.raises(MapFormatError) as exc:
        load_movingai_map(path)
    assert type(exc.value) is MapFormatError
    check_format_error(exc, path, line=line)
    assert words in str(exc.value)


def test_huge_header_fails_fast(tmp_path: Path) -> None:
    path = write(tmp_path, "huge.map", "type octile\nheight 100000\nwidth 100000\nmap\n" + "." * 100000 + "\n")
    tracemalloc.start()
    try:
        with pytest.raises(MapSizeError) as exc:
            load_map(path)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert peak < 5_000_000  # far below the 10**10 cells the header claims
    err = exc.value
    assert isinstance(err, MapFormatError) and isinstance(err, ValueError)
    assert (err.width, err.height, err.limit) == (100000, 100000, DEFAULT_MAX_CELLS)
    assert Path(err.path) == path and str(path) in str(err)
    assert "max_cells" in str(err)


def test_max_cells_option(tmp_path: Path) -> None:
    with pytest.raises(MapSizeError) as exc:
        load_map(ARENA, max_cells=2400)
    assert (exc.value.width, exc.value.height, exc.value.limit) == (49, 49, 2400)
    assert load_map(ARENA, max_cells=2401).width == 49


def test_empty_map_is_a_size_error(tmp_path: Path) -> None:
    path = write(tmp_path, "empty.map", "type octile\nheight 0\nwidth 5\nmap\n")
    with pytest.raises(MapSizeError) as exc:
        load_map(path)
    assert (exc.value.width, exc.value.height) == (5, 0)
    assert str(path) in str(exc.value)


@pytest.mark.parametrize("value", [0, -5, 2.5, "many", True])
def test_bad_max_cells(value: object) -> None:
    with pytest.raises(InvalidParameterError) as exc:
        load_map(ARENA, max_cells=value)  # type: ignore[arg-type]
    assert exc.value.name == "max_cells" and isinstance(exc.value, ValueError)


def test_bad_options() -> None:
    with pytest.raises(InvalidParameterError) as exc:
        load_map(ARENA, threshold=1.5)
    assert exc.value.name == "threshold"
    with pytest.raises(InvalidParameterError) as exc:
        load_map(ARENA, unknown_blocked="yes")  # type: ignore[arg-type]
    assert exc.value.name == "unknown_blocked"
    with pytest.raises(TypeError):
        load_map(ARENA, negate=True)  # type: ignore[call-arg]


# --------------------------------------------------------------------------------------------
# Missing files and directories


@pytest.mark.parametrize("name", ["nothing.map", "nothing.yaml", "nothing.yml", "nothing.npy", "nothing.png",
                                  "nothing.pgm", "nothing"])
def test_missing_file(tmp_path: Path, name: str) -> None:
    path = tmp_path / name
    with pytest.raises(MapFileNotFoundError) as exc:
        load_map(path)
    assert isinstance(exc.value, FileNotFoundError)
    assert Path(exc.value.path) == path and str(path) in str(exc.value)


@pytest.mark.parametrize("name", ["folder.map", "folder.yaml", "folder.npy", "folder.png", "folder"])
def test_directory(tmp_path: Path, name: str) -> None:
    path = tmp_path / name
    path.mkdir()
    with pytest.raises(MapFormatError) as exc:
        load_map(path)
    check_format_error(exc, path)
    assert "directory" in str(exc.value)


def test_unknown_suffix_not_an_image(tmp_path: Path) -> None:
    path = write(tmp_path, "notes.txt", "hello\n")
    with pytest.raises(MapFormatError) as exc:
        load_map(path)
    check_format_error(exc, path)
    assert "Pillow" in str(exc.value)


def test_unknown_suffix_that_is_an_image(tmp_path: Path) -> None:
    path = tmp_path / "map.data"
    Image.fromarray(np.array([[0, 255, 255]], dtype=np.uint8)).save(path, format="PNG")
    assert load_map(path).blocked.tolist() == [[True, False, False]]


# --------------------------------------------------------------------------------------------
# ROS map_server


#: Grey levels of the map_server trinary convention: 0 occupied, 254 free, 205 unknown.
OCC, FREE, UNK = 0, 254, 205
PIXELS = np.array([[OCC, FREE, UNK, FREE],
                   [FREE, FREE, OCC, UNK],
                   [UNK, OCC, FREE, FREE]], dtype=np.uint8)


def ros_map(tmp_path: Path, pixels: np.ndarray = PIXELS, *, image_file: str = "maps/floor.pgm",
            yaml_name: str = "floor.yaml", **fields: object) -> Path:
    """Write an image (relative to the YAML's folder) and a map_server YAML; return the YAML path.
    ``fields`` override the YAML fields; ``None`` leaves a field out."""
    image_path = tmp_path / image_file
    image_path.parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(pixels).save(image_path)
    doc: dict[str, object] = {"image": image_file, "resolution": 0.05, "origin": [-1.5, 2.0, 0.25], "negate": 0,
                              "occupied_thresh": 0.65, "free_thresh": 0.196}
    doc.update(fields)
    doc = {k: v for k, v in doc.items() if v is not None}
    path = tmp_path / yaml_name
    path.write_text(yaml.safe_dump(doc), encoding="utf-8")
    return path


def test_ros_trinary(tmp_path: Path) -> None:
    path = ros_map(tmp_path)
    grid = load_map(path)
    np.testing.assert_array_equal(grid.blocked, PIXELS != FREE)  # unknown blocked by default
    assert grid.resolution == 0.05
    assert grid.origin == (-1.5, 2.0, 0.25)
    assert grid.source == str(path)
    free = load_map(path, unknown_blocked=False)
    np.testing.assert_array_equal(free.blocked, PIXELS == OCC)
    np.testing.assert_array_equal(load_ros_map(path, unknown_blocked=False).blocked, free.blocked)


def test_ros_is_not_flipped(tmp_path: Path) -> None:
    pixels = np.full((3, 2), FREE, dtype=np.uint8)
    pixels[0, 1] = OCC  # top row of the image
    grid = load_map(ros_map(tmp_path, pixels))
    assert grid.is_blocked(1, 0) and grid.blocked_count == 1


def test_ros_pgm_file_format(tmp_path: Path) -> None:
    path = ros_map(tmp_path)
    assert (tmp_path / "maps" / "floor.pgm").read_bytes().startswith(b"P5")
    assert load_map(path).width == 4


def test_ros_negate(tmp_path: Path) -> None:
    grid = load_map(ros_map(tmp_path, negate=1))
    # p = v / 255: 0 -> free, 254 and 205 (p 0.80) -> occupied
    np.testing.assert_array_equal(grid.blocked, PIXELS != OCC)
    assert load_map(ros_map(tmp_path, negate=True)).blocked_count == grid.blocked_count


def test_ros_defaults(tmp_path: Path) -> None:
    path = ros_map(tmp_path, origin=None, negate=None, occupied_thresh=None, free_thresh=None)
    grid = load_map(path)
    assert grid.origin == (0.0, 0.0, 0.0)
    np.testing.assert_array_equal(grid.blocked, PIXELS != FREE)
    np.testing.assert_array_equal(load_map(path, unknown_blocked=False).blocked, PIXELS == OCC)


def test_ros_thresholds(tmp_path: Path) -> None:
    pixels = np.array([[0, 64, 128, 192, 255]], dtype=np.uint8)  # p = 1, .75, .5, .25, 0
    grid = load_map(ros_map(tmp_path, pixels, image_file="t.png", occupied_thresh=0.6, free_thresh=0.3),
                    unknown_blocked=False)
    assert grid.blocked.tolist() == [[True, True, False, False, False]]
    strict = load_map(ros_map(tmp_path, pixels, image_file="t.png", occupied_thresh=0.6, free_thresh=0.3))
    assert strict.blocked.tolist() == [[True, True, True, False, False]]
    wide = load_map(ros_map(tmp_path, pixels, image_file="t.png", occupied_thresh=0.9, free_thresh=0.1),
                    unknown_blocked=False)
    assert wide.blocked.tolist() == [[True, False, False, False, False]]


def test_ros_scale_mode(tmp_path: Path) -> None:
    pixels = np.array([[0, 128, 254, 205]], dtype=np.uint8)
    path = ros_map(tmp_path, pixels, mode="scale")
    assert load_map(path).blocked.tolist() == [[True, True, False, True]]
    assert load_map(path, unknown_blocked=False).blocked.tolist() == [[True, False, False, False]]


def test_ros_raw_mode(tmp_path: Path) -> None:
    pixels = np.array([[0, 10, 50, 100, 150, 255]], dtype=np.uint8)
    path = ros_map(tmp_path, pixels, mode="raw", negate=1)  # negate does not apply to raw values
    assert load_map(path).blocked.tolist() == [[False, False, True, True, True, True]]
    assert load_map(path, unknown_blocked=False).blocked.tolist() == [[False, False, False, True, False, False]]


def test_ros_rgb_and_alpha_are_averaged(tmp_path: Path) -> None:
    rgba = np.zeros((1, 3, 4), dtype=np.uint8)
    rgba[0, 0] = (255, 255, 0, 255)  # average 170 -> p 0.33: unknown (Pillow's luma 226 would be free)
    rgba[0, 1] = (254, 254, 254, 0)  # free, alpha ignored
    rgba[0, 2] = (0, 0, 0, 128)      # occupied
    image = tmp_path / "colour.png"
    Image.fromarray(rgba, mode="RGBA").save(image)
    path = ros_map(tmp_path, PIXELS)
    doc = yaml.safe_load(path.read_text())
    doc["image"] = "colour.png"
    path.write_text(yaml.safe_dump(doc))
    assert load_map(path).blocked.tolist() == [[True, False, True]]
    assert load_map(path, unknown_blocked=False).blocked.tolist() == [[False, False, True]]
    Image.fromarray(rgba[:, :, :3], mode="RGB").save(image)
    assert load_map(path).blocked.tolist() == [[True, False, True]]


def test_ros_absolute_image_path_and_yml(tmp_path: Path) -> None:
    image = tmp_path / "abs" / "map.png"
    path = ros_map(tmp_path, image_file="abs/map.png", yaml_name="other.yml")
    doc = yaml.safe_load(path.read_text())
    doc["image"] = str(image)
    (tmp_path / "sub").mkdir()
    moved = tmp_path / "sub" / "moved.YML"
    moved.write_text(yaml.safe_dump(doc))
    np.testing.assert_array_equal(load_map(moved).blocked, PIXELS != FREE)


def test_ros_numbers_as_strings(tmp_path: Path) -> None:
    path = tmp_path / "sci.yaml"
    ros_map(tmp_path)
    path.write_text("image: maps/floor.pgm\nresolution: 5e-2\norigin: [0, 0, 0]\nnegate: 0\n"
                    "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
    assert load_map(path).resolution == 0.05


def test_ros_missing_yaml(tmp_path: Path) -> None:
    path = tmp_path / "gone.yaml"
    with pytest.raises(MapFileNotFoundError) as exc:
        load_ros_map(path)
    assert isinstance(exc.value, FileNotFoundError) and str(path) in str(exc.value)


def test_ros_missing_image(tmp_path: Path) -> None:
    path = ros_map(tmp_path)
    (tmp_path / "maps" / "floor.pgm").unlink()
    with pytest.raises(MapFileNotFoundError) as exc:
        load_map(path)
    assert isinstance(exc.value, FileNotFoundError)
    image = tmp_path / "maps" / "floor.pgm"
    assert Path(exc.value.path) == image
    assert str(image) in str(exc.value) and str(path) in str(exc.value)


@pytest.mark.parametrize(("fields", "field", "words"), [
    ({"image": None}, "image", "missing"),
    ({"image": 42}, "image", "file name"),
    ({"image": ""}, "image", "file name"),
    ({"resolution": None}, "resolution", "missing"),
    ({"resolution": 0}, "resolution", "positive"),
    ({"resolution": -0.1}, "resolution", "positive"),
    ({"resolution": "fine"}, "resolution", "number"),
    ({"resolution": [0.05]}, "resolution", "number"),
    ({"resolution": ".nan"}, "resolution", "number"),
    ({"occupied_thresh": 1.5}, "occupied_thresh", "from 0 to 1"),
    ({"free_thresh": -0.1}, "free_thresh", "from 0 to 1"),
    ({"occupied_thresh": "high"}, "occupied_thresh", "number"),
    ({"free_thresh": 0.7, "occupied_thresh": 0.6}, "free_thresh", "exceeds"),
    ({"origin": [1, 2]}, "origin", "3 numbers"),
    ({"origin": [1, 2, "north"]}, "origin", "3 numbers"),
    ({"origin": "zero"}, "origin", "3 numbers"),
    ({"negate": 2}, "negate", "0 or 1"),
    ({"negate": "yes"}, "negate", "0 or 1"),
    ({"mode": "fancy"}, "mode", "unknown mode"),
    ({"mode": 3}, "mode", "unknown mode"),
])
def test_ros_bad_fields(tmp_path: Path, fields: dict[str, object], field: str, words: str) -> None:
    path = ros_map(tmp_path, **fields)
    if fields.get("resolution", 1) == ".nan":
        path.write_text(path.read_text().replace("'.nan'", ".nan"))
    with pytest.raises(MapFormatError) as exc:
        load_map(path)
    check_format_error(exc, path, field=field)
    assert words in str(exc.value)


def test_ros_unparsable_yaml(tmp_path: Path) -> None:
    path = tmp_path / "broken.yaml"
    path.write_text("image: floor.pgm\nresolution: 0.05\norigin: [0, 0, 0\nnegate: 0\n")
    with pytest.raises(MapFormatError) as exc:
        load_map(path)
    check_format_error(exc, path)
    assert exc.value.line is not None and exc.value.line >= 3
    assert f"line {exc.value.line}" in str(exc.value)


@pytest.mark.parametrize("text", ["", "- image: a.pgm\n", "just text\n"])
def test_ros_yaml_not_a_mapping(tmp_path: Path, text: str) -> None:
    path = tmp_path / "list.yaml"
    path.write_text(text)
    with pytest.raises(MapFormatError) as exc:
        load_map(path)
    check_format_error(exc, path)
    assert "mapping" in str(exc.value)


def test_ros_image_too_large(tmp_path: Path) -> None:
    path = ros_map(tmp_path)
    with pytest.raises(MapSizeError) as exc:
        load_map(path, max_cells=11)
    assert (exc.value.width, exc.value.height, exc.value.limit) == (4, 3, 11)


# --------------------------------------------------------------------------------------------
# Plain images


def test_png_round_trip(tmp_path: Path) -> None:
    rng = np.random.default_rng(3)
    blocked = rng.random((17, 23)) < 0.4
    path = tmp_path / "map.png"
    Image.fromarray(np.where(blocked, 0, 255).astype(np.uint8)).save(path)
    grid = load_map(path)
    np.testing.assert_array_equal(grid.blocked, blocked)
    assert grid.source == str(path) and grid.resolution is None


@pytest.mark.parametrize("suffix", [".pgm", ".bmp", ".PNG", ".gif"])
def test_other_image_formats(tmp_path: Path, suffix: str) -> None:
    pixels = np.array([[0, 100, 127, 128, 200, 255]], dtype=np.uint8)
    path = tmp_path / f"map{suffix}"
    Image.fromarray(pixels).save(path)
    assert load_map(path).blocked.tolist() == [[True, True, True, False, False, False]]


def test_image_threshold(tmp_path: Path) -> None:
    pixels = np.array([[0, 51, 102, 153, 204, 255]], dtype=np.uint8)  # 0, .2, .4, .6, .8, 1
    path = tmp_path / "grey.png"
    Image.fromarray(pixels).save(path)
    assert load_map(path, threshold=0.7).blocked.tolist() == [[True, True, True, True, False, False]]
    assert load_image_map(path, threshold=0.1).blocked.tolist() == [[True, False, False, False, False, False]]
    assert not load_map(path, threshold=0.0).blocked.any()


def test_image_colour_uses_luma(tmp_path: Path) -> None:
    rgb = np.array([[[255, 255, 0], [0, 0, 255], [255, 255, 255]]], dtype=np.uint8)
    path = tmp_path / "colour.png"
    Image.fromarray(rgb, mode="RGB").save(path)
    assert load_map(path).blocked.tolist() == [[False, True, False]]


def test_image_16_bit(tmp_path: Path) -> None:
    pixels = np.array([[0, 20000, 40000, 65535]], dtype=np.uint16)
    path = tmp_path / "deep.png"
    Image.fromarray(pixels).save(path)
    assert load_map(path).blocked.tolist() == [[True, True, False, False]]


def test_image_size_checked_before_decoding(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    path = tmp_path / "big.png"
    Image.fromarray(np.zeros((100, 120), dtype=np.uint8)).save(path)

    def no_decoding(*args: object, **kwargs: object) -> None:
        raise AssertionError("the image was decoded")

    monkeypatch.setattr(Image.Image, "load", no_decoding)
    monkeypatch.setattr(Image.Image, "convert", no_decoding)
    with pytest.raises(MapSizeError) as exc:
        load_map(path, max_cells=5000)
    assert (exc.value.width, exc.value.height, exc.value.limit) == (120, 100, 5000)
    assert str(path) in str(exc.value) and "max_cells" in str(exc.value)


def png_chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def test_decompression_bomb(tmp_path: Path) -> None:
    """A tiny PNG whose header claims 100000 x 100000 pixels: Pillow refuses it when opening."""
    path = tmp_path / "bomb.png"
    path.write_bytes(b"\x89PNG\r\n\x1a\n"
                     + png_chunk(b"IHDR", struct.pack(">IIBBBBB", 100000, 100000, 1, 0, 0, 0, 0))
                     + png_chunk(b"IDAT", zlib.compress(b"\0" * 100)) + png_chunk(b"IEND", b""))
    with pytest.raises(MapFormatError) as exc:
        load_map(path, max_cells=10**11)
    check_format_error(exc, path)
    assert "decompression bomb" in str(exc.value)


def test_truncated_image(tmp_path: Path) -> None:
    path = tmp_path / "cut.png"
    rng = np.random.default_rng(1)
    Image.fromarray(rng.integers(0, 256, (40, 40), dtype=np.uint8)).save(path)
    path.write_bytes(path.read_bytes()[:800])
    with pytest.raises(MapFormatError) as exc:
        load_map(path)
    check_format_error(exc, path)
    assert "decode" in str(exc.value)


def test_garbage_png(tmp_path: Path) -> None:
    path = tmp_path / "garbage.png"
    path.write_bytes(b"not really a picture")
    with pytest.raises(MapFormatError) as exc:
        load_map(path)
    check_format_error(exc, path)
    assert "Pillow cannot read it" in str(exc.value)


def test_empty_image_file(tmp_path: Path) -> None:
    path = tmp_path / "empty.pgm"
    path.write_bytes(b"")
    with pytest.raises(MapFormatError) as exc:
        load_map(path)
    check_format_error(exc, path)


# --------------------------------------------------------------------------------------------
# .npy


@pytest.mark.parametrize("dtype", [np.bool_, np.uint8, np.int32, np.float64])
def test_npy(tmp_path: Path, dtype: type) -> None:
    array = np.array([[0, 1, 0], [2, 0, 0]]).astype(dtype)
    path = tmp_path / "map.npy"
    np.save(path, array)
    grid = load_map(path)
    assert grid.blocked.tolist() == [[False, True, False], [True, False, False]]
    assert grid.source == str(path)
    assert load_npy_map(path).blocked_count == 2


def test_npy_real_map_round_trip(tmp_path: Path) -> None:
    blocked = load_map(ARENA).blocked
    np.save(tmp_path / "arena.npy", np.asfortranarray(blocked))
    np.testing.assert_array_equal(load_map(tmp_path / "arena.npy").blocked, blocked)


@pytest.mark.parametrize(("array", "words"), [
    (np.zeros((2, 3, 4)), "2-D"),
    (np.zeros(5), "2-D"),
    (np.array([["a", "b"]]), "dtype"),
    (np.zeros((2, 2), dtype=complex), "dtype"),
    (np.array([[0.0, np.nan]]), "NaN"),
])
def test_npy_bad_arrays(tmp_path: Path, array: np.ndarray, words: str) -> None:
    path = tmp_path / "bad.npy"
    np.save(path, array)
    with pytest.raises(MapFormatError) as exc:
        load_map(path)
    check_format_error(exc, path)
    assert words in str(exc.value)


def test_npy_pickled_objects(tmp_path: Path) -> None:
    path = tmp_path / "objects.npy"
    np.save(path, np.array([[None, 1]], dtype=object), allow_pickle=True)
    with pytest.raises(MapFormatError) as exc:
        load_map(path)
    check_format_error(exc, path)


def test_npy_not_numpy(tmp_path: Path) -> None:
    path = tmp_path / "fake.npy"
    path.write_bytes(b"hello world, no magic here")
    with pytest.raises(MapFormatError) as exc:
        load_map(path)
    check_format_error(exc, path)


def test_npy_truncated(tmp_path: Path) -> None:
    path = tmp_path / "cut.npy"
    np.save(path, np.ones((50, 50), dtype=np.uint8))
    path.write_bytes(path.read_bytes()[:-100])
    with pytest.raises(MapFormatError) as exc:
        load_map(path)
    check_format_error(exc, path)


def test_npy_huge_header_fails_fast(tmp_path: Path) -> None:
    path = tmp_path / "huge.npy"
    with open(path, "wb") as f:
        np.lib.format.write_array_header_1_0(f, {"descr": "|b1", "fortran_order": False,
                                                 "shape": (100000, 100000)})
    with pytest.raises(MapSizeError) as exc:
        load_map(path)
    assert (exc.value.width, exc.value.height, exc.value.limit) == (100000, 100000, DEFAULT_MAX_CELLS)
    assert str(path) in str(exc.value)


def test_npy_empty(tmp_path: Path) -> None:
    path = tmp_path / "empty.npy"
    np.save(path, np.zeros((0, 4), dtype=bool))
    with pytest.raises(MapSizeError) as exc:
        load_map(path)
    assert (exc.value.width, exc.value.height) == (4, 0)


# --------------------------------------------------------------------------------------------
# ROS YAML: hostile fields, aliases, values PyYAML cannot build


@pytest.mark.parametrize(("field", "value"), [
    ("image", list(range(5000))), ("image", {"a" * 100_000: 1}), ("origin", list(range(5000))),
    ("origin", "x" * 100_000), ("resolution", "1" * 100_000), ("resolution", list(range(5000))),
    ("mode", "m" * 100_000), ("negate", [0] * 5000), ("occupied_thresh", 10**4000),
], ids=lambda v: v if isinstance(v, str) and len(v) < 20 else type(v).__name__)
def test_ros_huge_field_values_give_short_messages(tmp_path: Path, field: str, value: object) -> None:
    path = ros_map(tmp_path)
    doc = yaml.safe_load(path.read_text())
    doc[field] = value
    path.write_text(yaml.safe_dump(doc, width=10**9), encoding="utf-8")
    if path.stat().st_size > 65536:
        with pytest.raises(MapLimitError, match="max_yaml_bytes"):  # the first line of defence
            load_map(path)
    with pytest.raises(MapFormatError) as exc:  # the field checks, with the file limit raised
        load_map(path, max_yaml_bytes=10**7)
    check_format_error(exc, path, field=field)
    assert len(str(exc.value)) < len(str(path)) + 200


@pytest.mark.parametrize("alias_field", ["image", "origin", "resolution"])
def test_ros_aliases_and_anchors_are_refused(tmp_path: Path, alias_field: str) -> None:
    path = tmp_path / "alias.yaml"
    ros_map(tmp_path)
    path.write_text(f"base: &b [0, 0, 0]\nimage: maps/floor.pgm\nresolution: 0.05\n{alias_field}: *b\n")
    with pytest.raises(MapFormatError, match="YAML anchor 'b': anchors and aliases") as exc:
        load_map(path)
    check_format_error(exc, path, line=1)
    path.write_text("image: maps/floor.pgm\nresolution: &r 0.05\n")  # an anchor alone is refused too
    with pytest.raises(MapFormatError, match="anchor 'r'"):
        load_map(path)


@pytest.mark.parametrize("text", [
    "resolution: 2001-13-45\n", "resolution: " + "9" * 5000 + "\n", "origin: [2001-02-30, 0, 0]\n",
    "resolution: !!python/object:os.system x\n", "resolution: !!binary 'notbase64!'\n", "---\na: 1\n---\nb: 2\n",
    "resolution: 1.0e400\n", "resolution: .nan\n",
])
def test_ros_yaml_values_that_cannot_be_built(tmp_path: Path, text: str) -> None:
    ros_map(tmp_path)
    path = tmp_path / "odd.yaml"
    path.write_text("image: maps/floor.pgm\n" + text)
    with pytest.raises(MapFormatError) as exc:
        load_map(path)
    assert Path(exc.value.path) == path and "\n" not in str(exc.value)


@pytest.mark.parametrize(("image", "words"), [
    ("a\0b.pgm", "NUL character"), ("x" * 300 + ".pgm", "cannot use the file name"),
    ("/dev/null", "not a regular file"),
])
def test_ros_image_names_that_are_not_usable_files(tmp_path: Path, image: str, words: str) -> None:
    path = tmp_path / "floor.yaml"
    path.write_text(yaml.safe_dump({"image": image, "resolution": 0.05}), encoding="utf-8")
    with pytest.raises(MapFormatError, match=words) as exc:
        load_map(path)
    assert len(str(exc.value)) < len(str(path)) + 250


def test_movingai_overlong_row_is_not_read_whole(tmp_path: Path) -> None:
    path = write(tmp_path, "wide.map", "type octile\nheight 2\nwidth 3\nmap\n" + "." * 10**7 + "\n...\n")
    tracemalloc.start()
    try:
        with pytest.raises(MapFormatError, match="row 0 has more than 5 characters, header says width 3"):
            load_map(path)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert peak < 2_000_000


def test_blank_tail_of_many_lines(tmp_path: Path) -> None:
    path = write(tmp_path, "tail.map", "type octile\nheight 1\nwidth 3\nmap\n...\n" + " \n" * 100_000)
    assert load_map(path).width == 3
    path = write(tmp_path, "extra.map", "type octile\nheight 1\nwidth 3\nmap\n...\n" + "\n" * 5 + "x\n")
    with pytest.raises(MapFormatError, match="extra row") as exc:
        load_map(path)
    check_format_error(exc, path, line=11)


def test_npy_bool_bytes_other_than_0_and_1_are_normalised(tmp_path: Path) -> None:
    """numpy keeps any byte of a ``|b1`` array; the grid hands bool arrays to Rust, whose bool
    must be exactly 0 or 1."""
    path = tmp_path / "bytes.npy"
    np.save(path, np.zeros((2, 3), dtype=bool))
    raw = bytearray(path.read_bytes())
    raw[-6], raw[-1] = 2, 255
    path.write_bytes(bytes(raw))
    grid = load_map(path)
    assert grid.blocked.view(np.uint8).tolist() == [[1, 0, 0], [0, 0, 1]]


def test_npy_garbled_header_is_a_format_error() -> None:
    """Found by fuzzing: numpy's header parser raised tokenize.TokenError."""
    path = Path(__file__).parent / "data" / "fuzz-regressions" / "npy" / "header-tokenize-error.npy"
    with pytest.raises(MapFormatError, match=r"not a readable \.npy file") as exc:
        load_map(path)
    check_format_error(exc, path)
