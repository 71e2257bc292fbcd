"""The documentation site: it builds with warnings as errors, its code runs, its pages load.

The build runs on a copy of docs/ (sphinx-gallery writes its pages beside the
sources), and the built pages are opened in headless system Chromium, where
every image must load and no page may log an error.
"""

from __future__ import annotations

import os
import re
import shutil
from pathlib import Path

import pytest

sphinx_build = pytest.importorskip("sphinx.cmd.build")
pytest.importorskip("numpydoc")
pytest.importorskip("sphinx_gallery")

DOCS = Path(__file__).resolve().parents[1] / "docs"
BLOCK = re.compile(r"^\.\. code-block:: python\n\n((?:(?:    .*)?\n)+)", re.M)
PAGES = ["index.html", "getting_started.html", "figures.html", "api/plotting.html",
         "auto_gallery/index.html", "auto_gallery/plot_fig2_fig3.html",
         "auto_gallery/plot_paper_fig4.html"]


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    import matplotlib

    matplotlib.use("Agg")
    root = tmp_path_factory.mktemp("docs")
    src = root / "src"
    shutil.copytree(DOCS, src, ignore=shutil.ignore_patterns("_build", "auto_gallery"))
    out = root / "html"
    code = sphinx_build.build_main(["-W", "--keep-going", "-q", "-b", "html", str(src),
                                    str(out)])
    assert code == 0, "sphinx reported warnings or errors (see the captured output)"
    return out


def test_every_page_and_gallery_image_is_built(site):
    for page in PAGES:
        assert (site / page).is_file(), page
    images = sorted(p.name for p in (site / "_images").iterdir())
    assert "sphx_glr_plot_fig2_fig3_001.png" in images
    assert "sphx_glr_plot_paper_fig4_002.png" in images  # the evaluation plot
    api = (site / "api/plotting.html").read_text(encoding="utf-8")
    assert "save_figure" in api and "LabelPlacer" in api and "plot_comparison" in api


def rst_blocks() -> list[tuple[str, str]]:
    out = []
    for page in sorted(DOCS.glob("*.rst")):
        for m in BLOCK.finditer(page.read_text(encoding="utf-8")):
            code = "\n".join(line[4:] for line in m.group(1).splitlines())
            out.append((f"{page.name}:{page.read_text()[: m.start()].count(chr(10)) + 1}", code))
    return out


@pytest.mark.parametrize(("where", "code"), rst_blocks(), ids=lambda v: v if ":" in v else "")
def test_docs_code_blocks_run(where, code, tmp_path, monkeypatch):
    import matplotlib

    matplotlib.use("Agg")
    monkeypatch.chdir(tmp_path)
    exec(compile(code, where, "exec"), {"__name__": "__docs__"})


def test_there_are_code_blocks_to_run():
    assert len(rst_blocks()) >= 3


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
            for page_name in PAGES:
                page = browser.new_page()
                problems: list[str] = []
                page.on("console", lambda m, bag=problems: bag.append(m.text)
                        if m.type == "error" else None)
                page.on("pageerror", lambda e, bag=problems: bag.append(str(e)))
                page.goto((site / page_name).as_uri())
                page.wait_for_load_state("load")
                broken = page.eval_on_selector_all(
                    "img", "els => els.filter(e => !(e.complete && e.naturalWidth > 0))"
                           ".map(e => e.getAttribute('src'))")
                assert broken == [], f"{page_name}: images that did not load: {broken}"
                assert problems == [], f"{page_name}: {problems}"
                assert page.title()
                page.close()
        finally:
            browser.close()
