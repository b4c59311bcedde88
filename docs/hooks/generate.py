"""MkDocs hook: the pages and pictures the site makes from the project itself at build time.

* ``images/*``: every picture, drawn by ``docs/make_images.py`` with the current code (the
  committed ``docs/images`` are replaced in the site), and ``images/view.html``, the browser
  viewer on a fleet plan, which ``viewer.md`` embeds;
* ``reference/cli.md``: the command line reference, from the parser ``multigoal`` itself uses;
* ``results.md``: ``benchmarks/RESULTS.md`` (the last ``make bench``) with its figures.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib.util
import io
import re
import tempfile
from pathlib import Path
from typing import Any

from mkdocs.structure.files import File, Files

ROOT = Path(__file__).resolve().parents[2]
_SCRATCH = tempfile.TemporaryDirectory(prefix="multigoal-docs-")


def _add(files: Files, config: Any, uri: str, *, content: str | None = None, path: Path | None = None) -> None:
    """Put a generated file at ``uri``, in place of a committed one of that name."""
    old = files.get_file_from_path(uri)
    if old is not None:
        files.remove(old)
    if content is not None:
        files.append(File.generated(config, uri, content=content))
    else:
        files.append(File.generated(config, uri, abs_src_path=str(path)))


def _pictures(files: Files, config: Any) -> None:
    spec = importlib.util.spec_from_file_location("make_images", ROOT / "docs" / "make_images.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    out = Path(_SCRATCH.name) / "images"
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        module.make_images(out, view=True)
    for picture in sorted(out.iterdir()):
        _add(files, config, f"images/{picture.name}", path=picture)


def _subcommands(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    for action in parser._actions:  # argparse keeps its subparsers here and nowhere public
        if isinstance(action, argparse._SubParsersAction):
            return dict(action.choices)
    return {}


def cli_reference() -> str:
    """The reference page: the top-level usage, then each subcommand's full help."""
    from multigoal.cli import _build_parser

    parser = _build_parser()
    parts = ["# Command line reference", "",
             "Generated from the parser that `multigoal` runs, so it always matches `multigoal COMMAND --help`. "
             "Exit codes and every error: [Errors](../errors.md).", "",
             "```text", parser.format_help().rstrip(), "```", ""]
    for name, sub in _subcommands(parser).items():
        parts += [f"## `multigoal {name}`", "", "```text", sub.format_help().rstrip(), "```", ""]
    return "\n".join(parts)


def _results(files: Files, config: Any) -> None:
    results = ROOT / "benchmarks" / "RESULTS.md"
    if not results.is_file():
        _add(files, config, "results.md", content="# Latest results\n\nNo `benchmarks/RESULTS.md` yet: run "
                                                  "`make bench` ([Benchmarks](bench.md)).\n")
        return
    text = results.read_text(encoding="utf-8")
    for name in sorted(set(re.findall(r"\]\(results/([\w.-]+\.png)\)", text))):
        picture = ROOT / "benchmarks" / "results" / name
        if picture.is_file():
            _add(files, config, f"results/{name}", path=picture)
        else:
            text = text.replace(f"![{name.removesuffix('.png')}](results/{name})", "")
    # the page lives in the site, not beside the results: links to the repository's files as text
    text = re.sub(r"\[([^\]]+)\]\((?!https?:|results/|#)[^)]+\)", r"\1", text)
    _add(files, config, "results.md", content=text)


def on_files(files: Files, config: Any) -> Files:
    """MkDocs: add the generated pages and pictures."""
    _pictures(files, config)
    _add(files, config, "reference/cli.md", content=cli_reference())
    _results(files, config)
    return files
