"""Every code block of the README and the documentation runs, each in a fresh temporary folder.

* ``python``: executed as a script; ``sh``, ``bash``: run by bash with ``set -e`` and the
  virtualenv's ``multigoal`` first on ``PATH``; ``console``: its ``$ `` lines are run so, the
  other lines are output; ``json`` and ``yaml``: must parse; ``text``: shown, not run (command
  syntax, outputs). A block with no language fails: say which it is.
* An HTML comment on the line before a block changes how it runs, with directives separated by
  ``;``: ``<!-- example: skip REASON -->`` (not run here; the reason is required: the test
  command itself, or machines the tests do not have), ``exit N`` (the block's last command must
  exit N), ``needs-data`` (needs the shared benchmark data, ``MULTIGOAL_DATA`` or ``--data``;
  skipped without it), ``session NAME`` (the blocks of one page with this name run in order in
  one folder: a worked example over several blocks), ``file NAME`` (the block is not run but
  written to its session's folder as the file NAME, as the page shows it).
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import signal
import subprocess
import sys
import textwrap
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest
import yaml

from multigoal import bench

ROOT = Path(__file__).resolve().parents[1]
SOURCES = [ROOT / "README.md", *sorted(p for p in (ROOT / "docs").rglob("*.md") if "hooks" not in p.parts)]
RUN = {"python", "sh", "bash", "console"}
PARSE = {"json", "yaml"}
SHOW = {"text"}
_FENCE = re.compile(r"^```(\S*)\s*$")
_MARK = re.compile(r"^<!--\s*example:\s*(.*?)\s*-->\s*$")
_DIRECTIVES = ("skip", "exit", "needs-data", "session", "file")
DATA = bench.find_data(None)
#: A block may take this long (seconds) before it counts as hung.
TIMEOUT = 600


@dataclass(frozen=True)
class Block:
    """One fenced code block: where it is, its language, its text and its directives."""

    source: Path
    line: int
    language: str
    text: str
    marks: tuple[tuple[str, str], ...] = ()

    @property
    def name(self) -> str:
        return f"{self.source.relative_to(ROOT)}:{self.line}"

    def mark(self, kind: str) -> str | None:
        """The argument of a directive (``""`` when it has none), ``None`` without it."""
        return next((arg for k, arg in self.marks if k == kind), None)


def _directives(comment: str) -> tuple[tuple[str, str], ...]:
    out = []
    for part in filter(None, (p.strip() for p in comment.split(";"))):
        kind, _, arg = part.partition(" ")
        out.append((kind, arg.strip()))
    return tuple(out)


def blocks(path: Path) -> list[Block]:
    """The fenced blocks of a Markdown file (fences nested in a block are its text)."""
    lines = path.read_text(encoding="utf-8").splitlines()
    out, i = [], 0
    while i < len(lines):
        fence = _FENCE.match(lines[i])
        if fence is None:
            i += 1
            continue
        start, language = i, fence.group(1)
        j = i + 1
        while j < len(lines) and lines[j].strip() != "```":
            j += 1
        mark = _MARK.match(lines[start - 1]) if start > 0 else None
        out.append(Block(path, start + 1, language, "\n".join(lines[start + 1:j]) + "\n",
                         _directives(mark.group(1)) if mark else ()))
        i = j + 1
    return out


ALL = [b for source in SOURCES for b in blocks(source)]


def units() -> list[list[Block]]:
    """What runs as one test: a block, or the blocks of a session in page order."""
    out: list[list[Block]] = []
    sessions: dict[tuple[Path, str], list[Block]] = {}
    for b in ALL:
        session = b.mark("session")
        if session:
            if (b.source, session) not in sessions:
                sessions[(b.source, session)] = []
                out.append(sessions[(b.source, session)])
            sessions[(b.source, session)].append(b)
        elif b.language in RUN and b.mark("file") is None:
            out.append([b])
    return [u for u in out if any(b.language in RUN for b in u)]


def test_blocks_are_found_and_say_what_they_are() -> None:
    assert len(ALL) > 20
    unknown = [b.name for b in ALL if b.language not in RUN | PARSE | SHOW]
    assert unknown == [], f"blocks without a known language (python, sh, console, json, yaml, text): {unknown}"
    bad = [b.name for b in ALL for k, _ in b.marks if k not in _DIRECTIVES]
    assert bad == [], f"unknown example directives: {bad}"
    bare = [b.name for b in ALL if b.mark("skip") == "" or b.mark("session") == "" or b.mark("file") == ""]
    assert bare == [], f"skip needs a reason, session and file a name: {bare}"
    lonely = [b.name for b in ALL if b.mark("file") and not b.mark("session")]
    assert lonely == [], f"a file block belongs to a session: {lonely}"


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{env.get('PATH', '')}"
    env["MPLBACKEND"] = "Agg"
    env.pop("CI", None)  # examples behave as on a user's machine
    if DATA is not None:
        env[bench.DATA_ENV] = str(DATA)
    return env


def _script(block: Block) -> str:
    if block.language == "console":
        commands = [line[2:] for line in block.text.splitlines() if line.startswith("$ ")]
        assert commands, f"{block.name}: a console block has '$ ' command lines"
        return "\n".join(commands) + "\n"
    return block.text


def _run(block: Block, folder: Path) -> None:
    if block.mark("file"):
        (folder / str(block.mark("file"))).write_text(block.text, encoding="utf-8")
        return
    if block.language not in RUN:
        return
    exit_code = block.mark("exit")
    expect = int(exit_code) if exit_code else 0
    if block.language == "python":
        command = [sys.executable, "-c", block.text]
    else:
        command = ["bash", "-c", ("set -e\n" if expect == 0 else "") + _script(block)]
    # its own process group: a block that hangs is stopped with everything it started
    proc = subprocess.Popen(command, cwd=folder, env=_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, start_new_session=True)
    try:
        stdout, stderr = proc.communicate(timeout=TIMEOUT)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        pytest.fail(f"{block.name} still ran after {TIMEOUT} s (stopped, with the processes it started)")
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)  # whatever it left running in the background
    output = textwrap.indent(stdout[-3000:] + stderr[-3000:], "  ")
    assert proc.returncode == expect, f"{block.name} exited {proc.returncode}, expected {expect}:\n{output}"


@pytest.mark.parametrize("unit", units(), ids=lambda u: u[0].name)
def test_block_runs(unit: list[Block], tmp_path: Path) -> None:
    for block in unit:
        reason = block.mark("skip")
        if reason:
            pytest.skip(reason)
        if block.mark("needs-data") is not None and DATA is None:
            pytest.skip(f"needs the shared benchmark data ({bench.DATA_ENV})")
    for block in unit:
        _run(block, tmp_path)


@pytest.mark.parametrize("block", [b for b in ALL if b.language in PARSE], ids=lambda b: b.name)
def test_block_parses(block: Block) -> None:
    if block.language == "json":
        json.loads(block.text)
    else:
        yaml.safe_load(block.text)


def test_cli_page_lists_every_command() -> None:
    """docs/cli.md's table is the parser's list of commands, help lines included."""
    import argparse

    from multigoal.cli import _build_parser

    page = (ROOT / "docs" / "cli.md").read_text(encoding="utf-8")
    sub = next(a for a in _build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    missing = [c.dest for c in sub._choices_actions if f"| `multigoal {c.dest}` | {c.help} |" not in page]
    assert missing == [], f"docs/cli.md lacks (or words otherwise) the commands {missing}"


def test_readme_links_every_page() -> None:
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    linked = set(re.findall(r"\]\((docs/[^)#]+\.md)", readme))
    pages = {str(p.relative_to(ROOT)) for p in SOURCES[1:] if p.parent.name != "reference"}
    assert pages - linked == set(), f"pages the README does not link: {sorted(pages - linked)}"


def _subparsers(parser: Any) -> dict[str, Any]:
    import argparse

    return next((dict(a.choices) for a in parser._actions if isinstance(a, argparse._SubParsersAction)), {})


def _inline_commands() -> list[tuple[str, str]]:
    """The inline code spans that are a ``multigoal`` command line, with where they are."""
    out = []
    for source in SOURCES:
        if source.name == "errors.md":  # wrong on purpose; tests/test_error_catalogue.py runs each row
            continue
        text = source.read_text(encoding="utf-8")
        text = re.sub(r"^```.*?^```", "", text, flags=re.S | re.M)  # blocks run above
        for span in re.findall(r"`(multigoal [^`]+)`", text):
            out.append((f"{source.relative_to(ROOT)}", span))
    return out


@pytest.mark.parametrize(("where", "command"), _inline_commands(), ids=lambda v: v[:60])
def test_inline_command_parses(where: str, command: str) -> None:
    """Inline commands in prose, placeholders (MAP, PLAN.json) and all, are command lines the
    parser takes: every option exists and every choice is one of its choices."""
    import shlex

    from multigoal.cli import _build_parser

    line = re.split(r" # | \\?\| ", command, maxsplit=1)[0]  # a comment, a pipe
    argv = shlex.split(line)[1:]
    if len(argv) < 2 or any(c in command for c in "[(") or "..." in argv:
        pytest.skip("a command's name or its syntax, not a command line")
    parser = _build_parser()
    errors: list[str] = []
    parser.error = errors.append  # type: ignore[method-assign, assignment]
    for sub in _subparsers(parser).values():
        sub.error = errors.append  # type: ignore[method-assign, assignment]
    try:
        parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version
        assert exc.code == 0
    # a placeholder in the place of a choice (`multigoal bench SUITE`) is a pattern
    placeholder = re.search(r"invalid choice: '([A-Z][A-Z0-9_.-]*)'", errors[0]) if errors else None
    assert not errors or placeholder, f"{where}: `{command}`: {errors[0]}"
