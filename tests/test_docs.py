"""The documentation site: it builds with warnings as errors, its code runs, its pages load.

The build runs on a copy of docs/ (sphinx-gallery writes its pages beside the
sources), and the built pages are opened in headless system Chromium, where
every image must load and no page may log an error.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import sys
from pathlib import Path

import pytest

sphinx_build = pytest.importorskip("sphinx.cmd.build")
pytest.importorskip("numpydoc")
pytest.importorskip("sphinx_gallery")

DOCS = Path(__file__).resolve().parents[1] / "docs"
BLOCK = re.compile(r"^\.\. code-block:: python\n\n((?:(?:    .*)?\n)+)", re.M)
SKIP = ("_build", "_generated", "auto_gallery", "gallery")
SOURCES = sorted(p.relative_to(DOCS) for p in DOCS.rglob("*.rst")
                 if not any(part in SKIP for part in p.relative_to(DOCS).parts))
GALLERY = ["auto_gallery/index.html", "auto_gallery/plot_fig2_fig3.html",
           "auto_gallery/plot_paper_fig4.html", "auto_gallery/plot_paper_fig6.html"]
PAGES = [str(p.with_suffix(".html")) for p in SOURCES] + GALLERY

sys.path.insert(0, str(DOCS / "_ext"))


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    import matplotlib

    matplotlib.use("Agg")
    root = tmp_path_factory.mktemp("docs")
    src = root / "src"
    shutil.copytree(DOCS, src, ignore=shutil.ignore_patterns("_build", "auto_gallery",
                                                             "_generated"))
    out = root / "html"
    code = sphinx_build.build_main(["-W", "--keep-going", "-q", "-b", "html", str(src),
                                    str(out)])
    assert code == 0, "sphinx reported warnings or errors (see the captured output)"
    return out


def test_every_page_and_gallery_image_is_built(site):
    for page in PAGES:
        assert (site / page).is_file(), page
    images = sorted(p.name for p in (site / "_images").iterdir())
    for name in ("sphx_glr_plot_fig2_fig3_001.png", "sphx_glr_plot_paper_fig4_002.png",
                 "sphx_glr_plot_paper_fig6_001.png", "sphx_glr_plot_paper_fig6_002.png"):
        assert name in images  # the paper's Figs. 2-7, redrawn by the build
    api = (site / "api/plotting.html").read_text(encoding="utf-8")
    assert "save_figure" in api and "LabelPlacer" in api and "plot_comparison" in api
    model = (site / "model.html").read_text(encoding="utf-8")
    for eq in range(1, 7):
        assert f'id="equation-eq{eq}"' in model
    assert "sphx_glr_plot_paper_fig6_002.png" in model


def test_the_references_are_generated(site):
    from frontview.cli import COMMANDS
    from frontview.scenario.reference import scenario_schema

    scenario = (site / "reference/scenario.html").read_text(encoding="utf-8")
    for key in ("max_turn_rate_deg", "plan_dt", "energy_weight", "fov_deg", "arrivals"):
        assert key in scenario
    schema = [p for p in (site / "_downloads").rglob("scenario.schema.json")]
    assert len(schema) == 1 and json.loads(schema[0].read_text()) == scenario_schema()
    assert json.loads((site / "scenario.schema.json").read_text()) == scenario_schema()
    cli = (site / "reference/cli.html").read_text(encoding="utf-8")
    for name in COMMANDS:
        assert f'id="cli-{name}"' in cli
    assert "--live-speed" in cli and "--policies" in cli
    sim = (site / "api/sim.html").read_text(encoding="utf-8")
    assert 'id="frontview.sim.Simulation.step"' in sim


def test_the_scenario_reference_page_lists_every_section_and_key():
    from scenario_reference import reference_rst

    from frontview.scenario.reference import scenario_schema

    schema = scenario_schema()
    text = reference_rst(schema)
    for name in schema["$defs"]:
        assert f".. _scenario-{name.lower().replace('_', '-')}:" in text
    for key in schema["properties"]:
        assert f"``{key}``" in text
    assert "``max_turn_rate_deg``" in text and "deg/s" in text


def test_the_cli_reference_has_every_command_and_option():
    import argparse

    from frontview_docs import cli_reference

    from frontview.cli import build_parser

    text = cli_reference()
    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    for name, parser in sub.choices.items():
        assert f".. _cli-{name}:" in text
        for action in parser._actions:
            if action.help == argparse.SUPPRESS:
                continue
            for option in action.option_strings:
                if option not in ("-h", "--help"):
                    assert f"``{option}``" in text, (name, option)


def rst_blocks() -> list[tuple[str, str]]:
    out = []
    for name in SOURCES:
        text = (DOCS / name).read_text(encoding="utf-8")
        for m in BLOCK.finditer(text):
            code = "\n".join(line[4:] for line in m.group(1).splitlines())
            out.append((f"{name}:{text[: m.start()].count(chr(10)) + 1}", code))
    return out


@pytest.mark.parametrize(("where", "code"), rst_blocks(), ids=[w for w, _ in rst_blocks()])
def test_docs_code_blocks_run(where, code, tmp_path, monkeypatch):
    import matplotlib

    matplotlib.use("Agg")
    monkeypatch.chdir(tmp_path)
    exec(compile(code, where, "exec"), {"__name__": "__docs__"})


def test_there_are_code_blocks_to_run():
    pages = {where.split(":")[0] for where, _ in rst_blocks()}
    for tutorial in ("placement", "scheduling", "simulation", "worlds", "perception",
                     "policies", "viewing", "checkers"):
        assert f"tutorials/{tutorial}.rst" in pages, tutorial
    assert len(rst_blocks()) >= 25


def _chromium() -> str:
    for name in ("chromium", "chromium-browser"):
        path = shutil.which(name)
        if path:
            return path
    if hasattr(os, "geteuid") and os.geteuid() == 0:
        pytest.fail("chromium is missing: `apt-get install chromium` (make installs it)")
    pytest.skip("chromium is not installed and we are not root to install it")


def test_pages_load_in_a_browser(site):
    sync = pytest.importorskip("playwright.sync_api")
    with sync.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=_chromium(), args=["--no-sandbox"])
        try:
            page = browser.new_page()  # one tab for all pages: a new one costs more than a page
            problems: list[str] = []
            page.on("console", lambda m: problems.append(m.text) if m.type == "error" else None)
            page.on("pageerror", lambda e: problems.append(str(e)))
            for page_name in PAGES:
                problems.clear()
                page.goto((site / page_name).as_uri())
                page.wait_for_load_state("load")
                broken = page.eval_on_selector_all(
                    "img", "els => els.filter(e => !(e.complete && e.naturalWidth > 0))"
                           ".map(e => e.getAttribute('src'))")
                assert broken == [], f"{page_name}: images that did not load: {broken}"
                assert problems == [], f"{page_name}: {problems}"
                assert page.title(), page_name
            page.goto((site / "model.html").as_uri())  # the equations are typeset, offline
            page.wait_for_selector("mjx-container", timeout=10_000)
            assert problems == [], problems
        finally:
            browser.close()
