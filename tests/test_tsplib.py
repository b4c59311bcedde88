"""Tests of multigoal.io.tsplib: TSPLIB .tsp, .opt.tour and bestSolutions.txt files, tour lengths.

The vendored instances (``tests/data/tsplib``) always run. The eight instances in the shared
folder ``../shared/data/tsplib`` (relative to the project root) run when that folder exists.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from multigoal.exceptions import GoalFormatError, InvalidParameterError, MapFileNotFoundError
from multigoal.io.tsplib import (TspInstance, euclidean_length, load_best_solutions, load_tour, load_tsp,
                                 tsplib_length)

DATA = Path(__file__).resolve().parent / "data" / "tsplib"
SHARED_TSPLIB = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "tsplib"
VENDORED = ("eil51", "berlin52")
#: The instances of the shared folder (see its README) and their EUC_2D optima.
SHARED_INSTANCES = {"eil51": 426, "berlin52": 7542, "st70": 675, "eil76": 538, "kroA100": 21282, "rd100": 7910,
                    "eil101": 629, "ch150": 6528}


def shared_dir() -> Path:
    """The shared TSPLIB folder, or skip the test."""
    if not SHARED_TSPLIB.is_dir():
        pytest.skip("shared TSPLIB data not found at ../shared/data/tsplib (relative to the project root)")
    return SHARED_TSPLIB


def write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8", newline="")
    return path


def tsp_text(nodes: str, *, dimension: str | None = "3", edge: str | None = "EUC_2D", extra: str = "") -> str:
    """A small .tsp file with the given node lines and header values (None leaves a key out)."""
    head = ["NAME : tiny", "COMMENT : a test", "TYPE : TSP"]
    if dimension is not None:
        head.append(f"DIMENSION : {dimension}")
    if edge is not None:
        head.append(f"EDGE_WEIGHT_TYPE : {edge}")
    return "\n".join(head) + "\n" + extra + "NODE_COORD_SECTION\n" + nodes


def check_format_error(exc: pytest.ExceptionInfo[GoalFormatError], path: Path, line: int | None,
                       *fragments: str) -> None:
    """A GoalFormatError is a ValueError naming the file and the 1-based line, with the
    fragments in its message."""
    err = exc.value
    assert isinstance(err, ValueError)
    assert Path(err.path) == path
    assert str(path) in str(err) and path.name in str(err)
    assert err.line == line
    if line is not None:
        assert f"line {line}:" in str(err)
    for fragment in fragments:
        assert fragment in str(err)


# --------------------------------------------------------------------------------------------
# Vendored instances


def test_load_eil51() -> None:
    inst = load_tsp(DATA / "eil51.tsp")
    assert isinstance(inst, TspInstance)
    assert (inst.name, inst.comment, inst.dimension, inst.edge_weight_type) == (
        "eil51", "51-city problem (Christofides/Eilon)", 51, "EUC_2D")
    assert inst.path == DATA / "eil51.tsp"
    assert inst.coords.shape == (51, 2) and inst.coords.dtype == np.float64
    assert inst.coords[0].tolist() == [37, 52]    # node 1
    assert inst.coords[50].tolist() == [30, 40]   # node 51
    assert inst.coords[:, 0].min() == 5 and inst.coords[:, 0].max() == 63
    assert inst.coords[:, 1].min() == 6 and inst.coords[:, 1].max() == 69


def test_load_berlin52_colon_without_space() -> None:
    inst = load_tsp(DATA / "berlin52.tsp")   # "DIMENSION: 52", trailing blank line after EOF
    assert (inst.name, inst.comment, inst.dimension) == ("berlin52", "52 locations in Berlin (Groetschel)", 52)
    assert inst.coords[0].tolist() == [565.0, 575.0]
    assert inst.coords[51].tolist() == [1740.0, 245.0]


@pytest.mark.parametrize(("name", "optimum", "unrounded"), [("eil51", 426, 429.98), ("berlin52", 7542, 7544.37)])
def test_vendored_opt_tours_have_the_known_optimum(name: str, optimum: int, unrounded: float) -> None:
    inst = load_tsp(DATA / f"{name}.tsp")
    tour = load_tour(DATA / f"{name}.opt.tour")
    assert sorted(tour) == list(range(inst.dimension))
    assert tour[0] == 0
    assert tsplib_length(inst.coords, tour) == optimum
    assert round(euclidean_length(inst.coords, tour), 2) == unrounded


def test_vendored_files_equal_the_shared_copies() -> None:
    shared = shared_dir()
    for name in VENDORED:
        for suffix in (".tsp", ".opt.tour"):
            assert (DATA / f"{name}{suffix}").read_bytes() == (shared / f"{name}{suffix}").read_bytes()


# --------------------------------------------------------------------------------------------
# Shared instances


def test_shared_folder_holds_the_expected_instances() -> None:
    shared = shared_dir()
    assert sorted(p.name.removesuffix(".tsp") for p in shared.glob("*.tsp")) == sorted(SHARED_INSTANCES)


def test_best_solutions_file() -> None:
    best = load_best_solutions(shared_dir() / "bestSolutions.txt")
    assert len(best) == 112
    assert list(best)[:3] == ["a280", "ali535", "att48"]
    for name, optimum in SHARED_INSTANCES.items():
        assert best[name] == optimum
    assert best["usa13509"] == 19982859


@pytest.mark.parametrize("name", sorted(SHARED_INSTANCES))
def test_shared_opt_tours_match_best_solutions(name: str) -> None:
    shared = shared_dir()
    best = load_best_solutions(shared / "bestSolutions.txt")
    inst = load_tsp(shared / f"{name}.tsp")
    tour = load_tour(shared / f"{name}.opt.tour")
    assert inst.name == name and inst.edge_weight_type == "EUC_2D"
    assert inst.coords.shape == (inst.dimension, 2)
    assert sorted(tour) == list(range(inst.dimension))
    assert tsplib_length(inst.coords, tour) == best[name]
    # An optimum of the rounded metric cannot beat the rounded length by more than n/2.
    assert abs(euclidean_length(inst.coords, tour) - best[name]) <= inst.dimension / 2


def test_rd100_scientific_notation_and_many_ids_per_line() -> None:
    shared = shared_dir()
    inst = load_tsp(shared / "rd100.tsp")
    assert inst.coords[0].tolist() == [143.775, 862.63]
    tour = load_tour(shared / "rd100.opt.tour")   # no DIMENSION, ten ids a line
    assert tour[:4] == [0, 17, 61, 86]
    assert len(tour) == 100


# --------------------------------------------------------------------------------------------
# Format variants


def test_header_spacing_tabs_crlf_and_no_eof(tmp_path: Path) -> None:
    text = ("NAME:tiny\r\nCOMMENT : first\r\nCOMMENT: second\r\nTYPE\t:\tTSP\r\n  DIMENSION   :3  \r\n"
            "EDGE_WEIGHT_TYPE: euc_2d\r\nNODE_COORD_SECTION\r\n\r\n3 1.5e1 -2\r\n  1\t0  0\r\n2 .5 +3.0\r\n")
    inst = load_tsp(write(tmp_path, "tiny.tsp", text))
    assert (inst.name, inst.comment, inst.dimension, inst.edge_weight_type) == ("tiny", "first second", 3, "EUC_2D")
    assert inst.coords.tolist() == [[0, 0], [0.5, 3.0], [15.0, -2.0]]


def test_unknown_header_keys_are_ignored_and_name_defaults_to_the_file(tmp_path: Path) -> None:
    text = "DIMENSION : 2\nEDGE_WEIGHT_TYPE : EUC_2D\nCAPACITY : 7\nNODE_COORD_SECTION\n1 0 0\n2 3 4\nEOF\n"
    inst = load_tsp(write(tmp_path, "two.tsp", text))
    assert (inst.name, inst.comment, inst.dimension) == ("two", "", 2)
    assert tsplib_length(inst.coords, [0, 1]) == 10


def test_lines_after_eof_are_ignored(tmp_path: Path) -> None:
    inst = load_tsp(write(tmp_path, "t.tsp", tsp_text("1 0 0\n2 1 0\n3 0 1\nEOF\nwhatever\n")))
    assert inst.dimension == 3


# --------------------------------------------------------------------------------------------
# .tsp errors


def test_missing_tsp_file(tmp_path: Path) -> None:
    path = tmp_path / "absent.tsp"
    with pytest.raises(MapFileNotFoundError) as exc:
        load_tsp(path)
    assert isinstance(exc.value, FileNotFoundError)
    assert exc.value.path == path
    assert str(exc.value) == f"TSPLIB file not found: {path}"


def test_tsp_directory(tmp_path: Path) -> None:
    with pytest.raises(GoalFormatError) as exc:
        load_tsp(tmp_path)
    check_format_error(exc, tmp_path, None, "is a directory")


def test_missing_dimension(tmp_path: Path) -> None:
    path = write(tmp_path, "t.tsp", tsp_text("1 0 0\n", dimension=None))
    with pytest.raises(GoalFormatError) as exc:
        load_tsp(path)
    check_format_error(exc, path, 5, "DIMENSION missing")  # the NODE_COORD_SECTION line


def test_missing_edge_weight_type(tmp_path: Path) -> None:
    path = write(tmp_path, "t.tsp", tsp_text("1 0 0\n", edge=None))
    with pytest.raises(GoalFormatError) as exc:
        load_tsp(path)
    check_format_error(exc, path, 5, "EDGE_WEIGHT_TYPE missing")


@pytest.mark.parametrize("edge", ["ATT", "GEO", "CEIL_2D", "EUC_3D", "EXPLICIT"])
def test_unsupported_edge_weight_type(tmp_path: Path, edge: str) -> None:
    path = write(tmp_path, "t.tsp", tsp_text("1 0 0\n", edge=edge))
    with pytest.raises(GoalFormatError) as exc:
        load_tsp(path)
    check_format_error(exc, path, 5, f"EDGE_WEIGHT_TYPE {edge!r} is not supported", "EUC_2D")


def test_unsupported_type(tmp_path: Path) -> None:
    path = write(tmp_path, "t.tsp", "NAME : x\nTYPE : ATSP\nDIMENSION : 1\n")
    with pytest.raises(GoalFormatError) as exc:
        load_tsp(path)
    check_format_error(exc, path, 2, "TYPE 'ATSP' is not supported")


def test_tour_file_given_as_tsp() -> None:
    path = DATA / "eil51.opt.tour"
    with pytest.raises(GoalFormatError) as exc:
        load_tsp(path)
    check_format_error(exc, path, 3, "TYPE 'TOUR'")


@pytest.mark.parametrize(("value", "message"), [("many", "DIMENSION 'many' is not an integer"),
                                                ("3.0", "DIMENSION '3.0' is not an integer"),
                                                ("0", "DIMENSION must be at least 1")])
def test_bad_dimension(tmp_path: Path, value: str, message: str) -> None:
    path = write(tmp_path, "t.tsp", tsp_text("1 0 0\n", dimension=value))
    with pytest.raises(GoalFormatError) as exc:
        load_tsp(path)
    check_format_error(exc, path, 4, message)


def test_duplicate_header_key(tmp_path: Path) -> None:
    path = write(tmp_path, "t.tsp", tsp_text("1 0 0\n", extra="DIMENSION : 3\n"))
    with pytest.raises(GoalFormatError) as exc:
        load_tsp(path)
    check_format_error(exc, path, 6, "DIMENSION given twice")


def test_header_line_without_colon(tmp_path: Path) -> None:
    path = write(tmp_path, "t.tsp", tsp_text("1 0 0\n", extra="just words\n"))
    with pytest.raises(GoalFormatError) as exc:
        load_tsp(path)
    check_format_error(exc, path, 6, "expected a header line 'KEY : value'", "'just words'")


def test_unsupported_section(tmp_path: Path) -> None:
    path = write(tmp_path, "t.tsp", tsp_text("1 0 0\n", extra="EDGE_WEIGHT_SECTION\n"))
    with pytest.raises(GoalFormatError) as exc:
        load_tsp(path)
    check_format_error(exc, path, 6, "section EDGE_WEIGHT_SECTION is not supported")


def test_no_node_coord_section(tmp_path: Path) -> None:
    path = write(tmp_path, "t.tsp", "NAME : x\nDIMENSION : 3\nEDGE_WEIGHT_TYPE : EUC_2D\n")
    with pytest.raises(GoalFormatError) as exc:
        load_tsp(path)
    check_format_error(exc, path, 3, "no NODE_COORD_SECTION")


def test_too_few_nodes(tmp_path: Path) -> None:
    path = write(tmp_path, "t.tsp", tsp_text("1 0 0\n2 1 1\nEOF\n"))
    with pytest.raises(GoalFormatError) as exc:
        load_tsp(path)
    check_format_error(exc, path, 9, "expected 3 nodes (DIMENSION), found 2")  # the EOF line


def test_too_few_nodes_without_eof(tmp_path: Path) -> None:
    path = write(tmp_path, "t.tsp", tsp_text("1 0 0\n2 1 1\n"))
    with pytest.raises(GoalFormatError) as exc:
        load_tsp(path)
    check_format_error(exc, path, 8, "expected 3 nodes (DIMENSION), found 2")  # the last line


def test_too_many_nodes(tmp_path: Path) -> None:
    path = write(tmp_path, "t.tsp", tsp_text("1 0 0\n2 1 1\n3 2 2\n4 3 3\nEOF\n"))
    with pytest.raises(GoalFormatError) as exc:
        load_tsp(path)
    check_format_error(exc, path, 10, "node id 4 outside 1..3 (DIMENSION)")


def test_duplicate_node_id(tmp_path: Path) -> None:
    path = write(tmp_path, "t.tsp", tsp_text("1 0 0\n2 1 1\n2 2 2\nEOF\n"))
    with pytest.raises(GoalFormatError) as exc:
        load_tsp(path)
    check_format_error(exc, path, 9, "node id 2 given twice (first on line 8)")


@pytest.mark.parametrize(("node_line", "message"), [
    ("2 1 abc", "y 'abc' is not a number"),
    ("2 1,5 2", "x '1,5' is not a number"),
    ("2 nan 2", "x 'nan' is not a number"),
    ("2 1e999 2", "x '1e999' is out of range"),
    ("2 1_000 2", "x '1_000' is not a number"),
    ("two 1 2", "node id 'two' is not an integer"),
    ("2.0 1 2", "node id '2.0' is not an integer"),
    ("0 1 2", "node id 0 outside 1..3"),
    ("2 1", "expected a node line 'id x y', got 2 fields"),
    ("2 1 2 3", "expected a node line 'id x y', got 4 fields"),
])
def test_bad_node_line(tmp_path: Path, node_line: str, message: str) -> None:
    path = write(tmp_path, "t.tsp", tsp_text(f"1 0 0\n{node_line}\n3 2 2\nEOF\n"))
    with pytest.raises(GoalFormatError) as exc:
        load_tsp(path)
    check_format_error(exc, path, 8, message)


def test_other_section_after_the_nodes(tmp_path: Path) -> None:
    path = write(tmp_path, "t.tsp", tsp_text("1 0 0\n2 1 1\n3 2 2\nDISPLAY_DATA_SECTION\n1 0 0\n"))
    with pytest.raises(GoalFormatError) as exc:
        load_tsp(path)
    check_format_error(exc, path, 10, "unexpected 'DISPLAY_DATA_SECTION'")


def test_not_utf8(tmp_path: Path) -> None:
    path = tmp_path / "t.tsp"
    path.write_bytes(b"NAME : \xff\n")
    with pytest.raises(GoalFormatError) as exc:
        load_tsp(path)
    check_format_error(exc, path, None, "not UTF-8")


# --------------------------------------------------------------------------------------------
# .tour


def tour_text(section: str, *, dimension: str | None = "3") -> str:
    head = "NAME : t.tour\nTYPE : TOUR\n" + (f"DIMENSION : {dimension}\n" if dimension is not None else "")
    return head + "TOUR_SECTION\n" + section


def test_load_tour_zero_based(tmp_path: Path) -> None:
    assert load_tour(write(tmp_path, "t.tour", tour_text("3\n1\n2\n-1\nEOF\n"))) == [2, 0, 1]
    assert load_tour(write(tmp_path, "u.tour", tour_text(" 3 1\n 2 -1\n", dimension=None))) == [2, 0, 1]


def test_load_tour_reads_only_the_first_tour(tmp_path: Path) -> None:
    assert load_tour(write(tmp_path, "t.tour", tour_text("1 2 3 -1\n3 2 1 -1\n-1\nEOF\n"))) == [0, 1, 2]


def test_load_vendored_tour() -> None:
    tour = load_tour(DATA / "eil51.opt.tour")
    assert tour[:3] == [0, 21, 7] and tour[-1] == 31 and len(tour) == 51


def test_missing_tour_file(tmp_path: Path) -> None:
    path = tmp_path / "absent.opt.tour"
    with pytest.raises(MapFileNotFoundError) as exc:
        load_tour(path)
    assert isinstance(exc.value, FileNotFoundError)
    assert exc.value.path == path
    assert str(exc.value) == f"TSPLIB tour file not found: {path}"


@pytest.mark.parametrize(("section", "line", "message"), [
    ("1\n2\nx\n-1\n", 7, "node id 'x' is not an integer"),
    ("1\n2\n2\n-1\n", 7, "node id 2 visited twice (first on line 6)"),
    ("1\n2\n4\n-1\n", 7, "node id 4 is not 1..3 (DIMENSION)"),
    ("1\n0\n2\n-1\n", 6, "node id 0 is not 1..3"),
    ("1\n2\n-1\n", 7, "expected 3 nodes (DIMENSION), found 2"),
    ("1\n2\n3\nEOF\n", 8, "EOF before the -1"),
    ("1\n2\n3\n", 7, "end of file before the -1"),
])
def test_bad_tour_section(tmp_path: Path, section: str, line: int, message: str) -> None:
    path = write(tmp_path, "t.tour", tour_text(section))
    with pytest.raises(GoalFormatError) as exc:
        load_tour(path)
    check_format_error(exc, path, line, message)


def test_tour_without_section(tmp_path: Path) -> None:
    path = write(tmp_path, "t.tour", "NAME : t\nTYPE : TOUR\nEOF\n")
    with pytest.raises(GoalFormatError) as exc:
        load_tour(path)
    check_format_error(exc, path, 3, "no TOUR_SECTION")


def test_tsp_file_given_as_tour() -> None:
    path = DATA / "eil51.tsp"
    with pytest.raises(GoalFormatError) as exc:
        load_tour(path)
    check_format_error(exc, path, 3, "TYPE 'TSP' is not a tour")


def test_tour_bad_dimension(tmp_path: Path) -> None:
    path = write(tmp_path, "t.tour", tour_text("1\n-1\n", dimension="three"))
    with pytest.raises(GoalFormatError) as exc:
        load_tour(path)
    check_format_error(exc, path, 3, "DIMENSION 'three' is not an integer")


# --------------------------------------------------------------------------------------------
# bestSolutions.txt


def test_load_best_solutions_spacing(tmp_path: Path) -> None:
    path = write(tmp_path, "best.txt", "a280 : 2579\n\neil51:426\r\n  berlin52 :  7542  \n")
    assert load_best_solutions(path) == {"a280": 2579, "eil51": 426, "berlin52": 7542}


@pytest.mark.parametrize(("text", "line", "message"), [
    ("eil51 : 426\nberlin52 7542\n", 2, "expected 'name : length', got 'berlin52 7542'"),
    ("eil51 : 426\n : 7542\n", 2, "expected 'name : length'"),
    ("eil51 : 426\nberlin 52 : 7542\n", 2, "expected 'name : length'"),
    ("eil51 : 426.5\n", 1, "length of eil51 '426.5' is not an integer"),
    ("eil51 : \n", 1, "length of eil51 '' is not an integer"),
    ("eil51 : 426\n\neil51 : 427\n", 3, "instance eil51 given twice (first on line 1)"),
])
def test_bad_best_solutions(tmp_path: Path, text: str, line: int, message: str) -> None:
    path = write(tmp_path, "best.txt", text)
    with pytest.raises(GoalFormatError) as exc:
        load_best_solutions(path)
    check_format_error(exc, path, line, message)


def test_missing_best_solutions(tmp_path: Path) -> None:
    path = tmp_path / "bestSolutions.txt"
    with pytest.raises(MapFileNotFoundError) as exc:
        load_best_solutions(path)
    assert exc.value.path == path
    assert str(exc.value) == f"TSPLIB solutions file not found: {path}"


# --------------------------------------------------------------------------------------------
# Lengths


def test_lengths_of_small_tours() -> None:
    square = np.array([[0, 0], [3, 0], [3, 4], [0, 4]], dtype=float)
    assert tsplib_length(square, [0, 1, 2, 3]) == 14
    assert tsplib_length(square, [0, 2, 1, 3]) == 5 + 4 + 5 + 4
    assert euclidean_length(square, [0, 2, 1, 3]) == 18.0
    assert tsplib_length(square, [2, 0]) == 10          # closed: there and back
    assert tsplib_length(square, [1]) == 0 and tsplib_length(square, []) == 0
    assert euclidean_length(square, []) == 0.0
    assert isinstance(tsplib_length(square, [0, 1]), int)
    assert isinstance(euclidean_length(square, [0, 1]), float)


def test_edges_are_rounded_one_by_one_half_up() -> None:
    # Edges 2.5, 2.5 and 1.0: each rounds half up (3 + 3 + 1); rounding the total would give 6.
    pts = [[0.0, 0.0], [1.5, 2.0], [1.5, 3.0]]
    assert tsplib_length(pts, [0, 1, 2, 1]) == 3 + 1 + 1 + 3
    assert tsplib_length([[0.0, 0.0], [0.0, 1.49]], [0, 1]) == 2
    assert euclidean_length([[0.0, 0.0], [0.0, 1.49]], [0, 1]) == pytest.approx(2.98)


def test_lengths_match_a_plain_python_computation() -> None:
    rng = np.random.default_rng(7)
    pts = rng.random((40, 2)) * 1000
    tour = rng.permutation(40).tolist()
    edges = [(pts[a], pts[b]) for a, b in zip(tour, tour[1:] + tour[:1], strict=True)]
    dists = [math.sqrt((p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2) for p, q in edges]
    assert tsplib_length(pts, tour) == sum(int(d + 0.5) for d in dists)
    assert euclidean_length(pts, tour) == pytest.approx(sum(dists), rel=1e-12)


@pytest.mark.parametrize(("coords", "tour", "name"), [
    ([[0, 0], [1, 1]], [0, 2], "tour"),
    ([[0, 0], [1, 1]], [-1, 0], "tour"),
    ([[0, 0], [1, 1]], [0.0, 1.0], "tour"),
    ([0, 0, 1, 1], [0, 1], "coords"),
])
def test_length_rejects_bad_input(coords: list, tour: list, name: str) -> None:
    for length in (tsplib_length, euclidean_length):
        with pytest.raises(InvalidParameterError) as exc:
            length(coords, tour)
        assert exc.value.name == name


# --------------------------------------------------------------------------------------------
# Hostile input: long numbers, huge declared sizes


def test_long_digit_runs_are_matched_in_linear_time(tmp_path: Path) -> None:
    """The number pattern once backtracked quadratically: 20,000 digits and a stray character
    took 8 s, a megabyte of digits hours."""
    import time

    path = tmp_path / "long.tsp"
    path.write_text("TYPE : TSP\nDIMENSION : 1\nEDGE_WEIGHT_TYPE : EUC_2D\nNODE_COORD_SECTION\n1 "
                    + "1" * 1_000_000 + "x 0\n")
    start = time.perf_counter()
    with pytest.raises(GoalFormatError, match="x '1111") as exc:
        load_tsp(path)
    assert time.perf_counter() - start < 10  # linear: milliseconds
    assert exc.value.line == 5 and len(str(exc.value)) < len(str(path)) + 100


@pytest.mark.parametrize("text", [
    "TYPE : TSP\nDIMENSION : " + "9" * 5000 + "\n", "TYPE : TOUR\nDIMENSION : 3\nTOUR_SECTION\n" + "1" * 5000 + "\n",
])
def test_integers_of_thousands_of_digits(tmp_path: Path, text: str) -> None:
    path = tmp_path / ("x.tsp" if "TSP" in text else "x.tour")
    path.write_text(text)
    with pytest.raises(GoalFormatError, match="more than 18 digits"):
        (load_tsp if path.suffix == ".tsp" else load_tour)(path)


def test_huge_dimension_is_refused_before_allocation(tmp_path: Path) -> None:
    path = tmp_path / "huge.tsp"
    path.write_text("TYPE : TSP\nDIMENSION : 1000000000000\nEDGE_WEIGHT_TYPE : EUC_2D\nNODE_COORD_SECTION\n1 0 0\n")
    with pytest.raises(GoalFormatError, match="DIMENSION 1000000000000 is above the limit of 1000000 nodes") as exc:
        load_tsp(path)
    assert exc.value.line == 2 and exc.value.path == path


def rounded_matrix(inst: TspInstance) -> np.ndarray:
    """The TSPLIB EUC_2D distances: Euclidean, rounded to the nearest integer."""
    xy = np.asarray(inst.coords, dtype=float)
    return np.floor(np.hypot(*(xy[:, None, :] - xy[None, :, :]).transpose(2, 0, 1)) + 0.5)


@pytest.mark.parametrize("seed", [0, 1, 2])
@pytest.mark.parametrize("name", sorted(SHARED_INSTANCES))
def test_best_order_is_optimal_on_every_shared_instance(name: str, seed: int) -> None:
    """`solve_tsp(best)` on the TSPLIB distances reaches the published optimum (eil51 included)
    within its default budget of one second, for every seed tried."""
    import multigoal

    inst = load_tsp(shared_dir() / f"{name}.tsp")
    tour = multigoal.solve_tsp(rounded_matrix(inst), order="best", seed=seed)
    assert sorted(tour) == list(range(inst.dimension))
    assert tsplib_length(inst.coords, tour) == SHARED_INSTANCES[name]


@pytest.mark.parametrize("name", VENDORED)
def test_best_order_is_optimal_on_the_vendored_instances(name: str) -> None:
    import multigoal

    inst = load_tsp(DATA / f"{name}.tsp")
    tour = multigoal.solve_tsp(rounded_matrix(inst), order="best")
    assert tsplib_length(inst.coords, tour) == SHARED_INSTANCES[name]
