"""The command line's options come from the core's option table; --version, a bare command, --out,
and files written in one step."""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path

import pytest

import multigoal
import multigoal.data
from multigoal import cli
from multigoal.io._files import replacing
from multigoal.options import OPTIONS

ARENA = str(multigoal.data.path("arena.map"))


def _subparser(name: str) -> argparse.ArgumentParser:
    parser = cli._build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return sub.choices[name]


def test_every_option_of_the_table_is_a_plan_flag_with_its_choices_and_default():
    actions = {flag: a for a in _subparser("plan")._actions for flag in a.option_strings}
    flagged = [o for o in OPTIONS if o.flag]
    assert flagged and any(o.name == "time_limit" for o in flagged)
    for o in flagged:
        assert o.flag in actions, f"{o.name}: no {o.flag} on plan"
        action = actions[o.flag]
        assert action.dest == o.name
        assert action.default == o.default, o.name
        if o.kind == "choice":
            assert tuple(action.choices) == o.names, o.name
        assert o.doc.split(";")[0] in " ".join((action.help or "").split()), o.name


def test_time_limit_is_an_option_of_plan_compare_and_tsp():
    for command in ("plan", "compare", "tsp"):
        flags = {f for a in _subparser(command)._actions for f in a.option_strings}
        assert "--time-limit" in flags, command


@pytest.mark.parametrize("value", ["0", "-1", "nan", "inf", "1e10"])
def test_a_bad_time_limit_is_refused_with_its_range(capsys, value):
    code = cli.main(["plan", ARENA, "--random-goals", "3", "--time-limit", value])
    err = capsys.readouterr().err
    assert code == 2 and "argument --time-limit: time_limit must be a positive number up to 1000000000" in err


def test_the_time_limit_reaches_the_api(capsys, tmp_path, monkeypatch):
    seen = {}
    real = multigoal.api.plan

    def spy(*args, **kwargs):
        seen.update(kwargs)
        return real(*args, **kwargs)

    monkeypatch.setattr("multigoal.api.plan", spy)
    code = cli.main(["plan", ARENA, "--random-goals", "4", "--time-limit", "30", "--out", str(tmp_path)])
    assert code == 0, capsys.readouterr().err
    assert seen["time_limit"] == 30.0 and seen["open_tours"] is False and seen["best_time_limit_ms"] == 1000.0


def test_version(capsys):
    assert cli.main(["--version"]) == 0
    assert capsys.readouterr().out == f"multigoal {multigoal.__version__}\n"


def test_no_command_prints_the_help_and_exits_2(capsys):
    assert cli.main([]) == 2
    err = capsys.readouterr().err
    assert err.startswith("usage: multigoal") and "plan" in err and "exit codes" in err


def test_out_is_created_before_planning(capsys, tmp_path):
    out = tmp_path / "a" / "b"
    code = cli.main(["plan", ARENA, "--random-goals", "3", "--out", str(out)])
    assert code == 0, capsys.readouterr().err
    assert sorted(p.name for p in out.iterdir()) == ["plan.json"]


def test_a_failed_run_removes_the_folders_it_created(capsys, tmp_path):
    out = tmp_path / "a" / "b"
    code = cli.main(["plan", ARENA, "--random-goals", "100000", "--out", str(out)])
    assert code == 2 and "cannot place" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_an_unwritable_out_is_refused_at_once(capsys, tmp_path, monkeypatch):
    real_open = os.open

    def refuse(path, *args, **kwargs):
        if ".multigoal-write-test" in str(path):
            raise PermissionError(13, "Permission denied", str(path))
        return real_open(path, *args, **kwargs)

    monkeypatch.setattr("multigoal.api.plan", lambda *a, **k: pytest.fail("planned although --out is unusable"))
    monkeypatch.setattr(os, "open", refuse)
    code = cli.main(["plan", ARENA, "--random-goals", "3", "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert code == 2 and err == f"multigoal: error: --out {tmp_path}: {tmp_path} is not writable (Permission denied)\n"


@pytest.mark.skipif(os.name != "posix" or os.geteuid() == 0, reason="root writes into read-only folders")
def test_a_read_only_out_is_refused(capsys, tmp_path):
    folder = tmp_path / "ro"
    folder.mkdir()
    folder.chmod(0o555)
    try:
        code = cli.main(["plan", ARENA, "--random-goals", "3", "--out", str(folder)])
    finally:
        folder.chmod(0o755)
    assert code == 2 and "is not writable" in capsys.readouterr().err


def test_replacing_writes_in_one_step_and_cleans_up(tmp_path):
    target = tmp_path / "sub" / "plan.json"
    with replacing(target) as temp:
        assert temp.parent == target.parent and temp.name.startswith(".plan.json.") and temp.suffix == ".json"
        temp.write_text("new")
        assert not target.exists()
    assert target.read_text() == "new" and os.listdir(target.parent) == ["plan.json"]
    with pytest.raises(KeyboardInterrupt), replacing(target) as temp:
        temp.write_text("half")
        raise KeyboardInterrupt
    assert target.read_text() == "new" and os.listdir(target.parent) == ["plan.json"]


def test_an_interrupted_plan_leaves_nothing(capsys, tmp_path, monkeypatch):
    def interrupted(*_args, **_kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr("multigoal.api.plan", interrupted)
    out = tmp_path / "new"
    code = cli.main(["plan", ARENA, "--random-goals", "3", "--out", str(out)])
    assert code == 130 and capsys.readouterr().err == "multigoal: interrupted\n"
    assert list(tmp_path.iterdir()) == []


def test_an_interrupted_write_leaves_no_file(capsys, tmp_path, monkeypatch):
    real_write = Path.write_text

    def interrupted(self, data, *args, **kwargs):  # half the plan is on disk when Ctrl-C comes
        real_write(self, data[: len(data) // 2], *args, **kwargs)
        raise KeyboardInterrupt

    monkeypatch.setattr(Path, "write_text", interrupted)
    code = cli.main(["plan", ARENA, "--random-goals", "3", "--out", str(tmp_path)])
    assert code == 130 and list(tmp_path.iterdir()) == []


def test_compare_passes_the_time_limit(capsys):
    code = cli.main(["compare", ARENA, "--random-goals", "4", "--time-limit", "60", "--json"])
    out = capsys.readouterr().out
    assert code == 0 and {r["status"] for r in json.loads(out)} == {"ok"}
