"""``multigoal data`` (the bundled files, copied where a user works), ``multigoal.data`` right
after ``import multigoal``, and a starts file longer than ``--robots``."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import multigoal
from multigoal.cli import main


def test_data_lists_and_copies(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["data"]) == 0
    listed = capsys.readouterr().out.split()
    assert {"arena.map", "epuck-arena.yaml", "epuck-arena.pgm", "epuck-goals.csv"} <= set(listed)
    assert main(["data", "arena.map", "epuck-arena.yaml", "--out", str(tmp_path / "here")]) == 0
    assert sorted(p.name for p in (tmp_path / "here").iterdir()) == ["arena.map", "epuck-arena.pgm",
                                                                      "epuck-arena.yaml"]
    grid = multigoal.OccupancyGrid.load(tmp_path / "here" / "epuck-arena.yaml")  # the image came along
    assert grid.frame is not None


def test_data_refuses_an_unknown_name_before_copying(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["data", "arena.map", "nope.map", "--out", str(tmp_path)]) == 2
    assert "no bundled file 'nope.map'" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_data_module_after_import_multigoal() -> None:
    assert multigoal.data.load("arena.map").width == 49


def test_longer_starts_file_takes_the_first(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    main(["data", "arena.map", "--out", str(tmp_path)])
    starts = tmp_path / "starts.csv"
    starts.write_text("x,y\n1,11\n1,12\n2,12\n3,12\n4,12\n")
    code = main(["plan", str(tmp_path / "arena.map"), "--random-goals", "4", "--robots", "2", "--starts", str(starts),
                 "--out", str(tmp_path / "run")])
    assert code == 0
    assert "lists 5 starts; using the first 2 (--robots 2)" in capsys.readouterr().err
    plan = json.loads((tmp_path / "run" / "plan.json").read_text())
    assert plan["settings"]["starts"] == [[1, 11], [1, 12]]
    assert main(["plan", str(tmp_path / "arena.map"), "--random-goals", "4", "--robots", "7", "--starts",
                 str(starts), "--out", str(tmp_path / "run")]) == 2
    assert "robots=7 but 5 starts were given" in capsys.readouterr().err
