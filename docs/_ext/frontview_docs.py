"""Sphinx extension of the frontview docs: reference pages generated from the code.

At ``builder-inited`` it writes, under ``_generated/`` beside the sources:

* ``scenario.schema.json`` and ``scenario-reference.rst``: the JSON Schema of
  scenario files (:mod:`frontview.scenario.reference`, one walk over the live
  dataclasses) and the reference page rendered from it
  (:mod:`scenario_reference`, beside this file);
* ``cli-reference.rst``: every command of :func:`frontview.cli.build_parser`
  with its usage, description, arguments and help.

The schema is also copied to the root of the built site. Files are
rewritten only when their text changes, so incremental builds stay
incremental. The pages ``reference/scenario.rst`` and ``reference/cli.rst``
include them.
"""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path
from typing import Any


def _write(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    if not path.exists() or path.read_text(encoding="utf-8") != text:
        path.write_text(text, encoding="utf-8")


def _cell(text: str) -> str:
    """Help text on one line, with the characters that are markup in RST escaped."""
    text = " ".join((text or "").split())
    for char in "*|":
        text = text.replace(char, "\\" + char)
    return text


def _value(action: argparse.Action) -> str:
    if action.nargs == 0:
        return ""
    if action.choices:
        return "{" + ",".join(str(c) for c in action.choices) + "}"
    metavar = action.metavar or (action.dest.upper() if action.option_strings else action.dest)
    if isinstance(metavar, tuple):
        metavar = " ".join(metavar)
    return f"{metavar} ..." if action.nargs in ("*", "+") else str(metavar)


def _arguments(parser: argparse.ArgumentParser) -> list[str]:
    formatter = parser._get_formatter()
    rows = []
    for action in parser._actions:
        if isinstance(action, (argparse._HelpAction, argparse._SubParsersAction)):
            continue
        if action.help == argparse.SUPPRESS:
            continue
        names = ", ".join(f"``{o}``" for o in action.option_strings) or f"``{_value(action)}``"
        value = _value(action) if action.option_strings else ""
        help_text = formatter._expand_help(action) if action.help else ""
        rows += [f"   * - {names}", f"     - {'``' + value + '``' if value else ''}".rstrip(),
                 f"     - {_cell(help_text)}".rstrip()]
    if not rows:
        return []
    return [".. list-table::", "   :header-rows: 1", "   :widths: 25 20 55", "",
            "   * - argument", "     - value", "     - help", *rows, ""]


def cli_reference() -> str:
    """Every ``frontview`` command: usage, description, arguments (RST)."""
    os.environ.setdefault("COLUMNS", "88")  # argparse wraps usage lines to the terminal
    from frontview.cli import build_parser

    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    summaries = {a.dest: a.help for a in sub._choices_actions}
    out = ["The ``frontview`` command", "-------------------------", "",
           "::", "", *("    " + line for line in parser.format_usage().strip().splitlines()), "",
           _cell(parser.description or ""), "", *_arguments(parser)]
    for name, command in sub.choices.items():
        title = f"``frontview {name}``"
        out += [f".. _cli-{name}:", "", title, "-" * len(title), ""]
        if summaries.get(name):
            out += [_cell(summaries[name][:1].upper() + summaries[name][1:]) + ".", ""]
        out += ["::", "", *("    " + line for line in
                            command.format_usage().strip().splitlines()), ""]
        if command.description:
            out += [_cell(command.description), ""]
        out += _arguments(command)
        if command.epilog:
            out += ["::", "", *("    " + line for line in command.epilog.splitlines()), ""]
    return "\n".join(out).rstrip() + "\n"


def generate(app: Any) -> None:
    from scenario_reference import reference_rst

    from frontview.scenario.reference import scenario_schema

    out = Path(app.srcdir) / "_generated"
    schema = scenario_schema()
    _write(out / "scenario.schema.json", json.dumps(schema, indent=2) + "\n")
    _write(out / "scenario-reference.rst", reference_rst(schema))
    _write(out / "cli-reference.rst", cli_reference())


def publish_schema(app: Any, exception: Exception | None) -> None:
    """The JSON Schema at the site's root too: a stable address for editors."""
    source = Path(app.srcdir) / "_generated" / "scenario.schema.json"
    if exception is None and app.builder.format == "html" and source.is_file():
        _write(Path(app.outdir) / source.name, source.read_text(encoding="utf-8"))


def setup(app: Any) -> dict[str, Any]:
    app.connect("builder-inited", generate)
    app.connect("build-finished", publish_schema)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
