"""The replay in a real browser: headless system Chromium driven by Playwright."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from frontview.viz import write_replay

playwright = pytest.importorskip("playwright.sync_api")

# playback and streaming on the wall clock: run alone, after the parallel tests (make test)
pytestmark = pytest.mark.serial


@pytest.fixture(scope="module")
def browser(chromium):
    with playwright.sync_playwright() as p:
        b = p.chromium.launch(executable_path=chromium, args=["--no-sandbox"])
        yield b
        b.close()


def _open(browser, path):
    page = browser.new_page(viewport={"width": 1280, "height": 820})
    problems, requests = [], []
    page.on("console", lambda m: problems.append(m.text) if m.type in ("error", "warning")
            else None)
    page.on("pageerror", lambda e: problems.append(str(e)))
    page.on("request", lambda r: requests.append(r.url))
    page.goto(path.as_uri())
    page.wait_for_function("() => window.frontviewReplay && window.frontviewReplay.ready")
    return page, problems, requests


def _translate(attr):
    x, y = re.fullmatch(r"translate\(([-\d.e]+) ([-\d.e]+)\)", attr).groups()
    return float(x), float(y)


def _rotate(attr):
    return math.radians(float(re.fullmatch(r"rotate\(([-\d.e]+)\)", attr).group(1)))


def _angle_close(a, b, tol=1e-3):
    return abs((a - b + math.pi) % (2 * math.pi) - math.pi) < tol


def test_fig6_replay_draws_the_trace(browser, fig6_trace, tmp_path):
    path = write_replay(fig6_trace, tmp_path / "fig6.html").path
    page, problems, requests = _open(browser, path)
    assert requests == [path.as_uri()]  # nothing fetched but the page itself
    assert page.locator("g.robot").count() == fig6_trace.n_robots
    # move the slider to the sample at t = 6 s, as a user would
    row = int(np.argmin(np.abs(fig6_trace.t - 6.0)))
    page.locator("#slider").fill(str(row))
    assert page.evaluate("frontviewReplay.row") == row
    assert page.locator("#clock").inner_text().startswith("t = 6.00 s")
    drawn = page.eval_on_selector_all(
        "g.robot", "els => els.map(e => [e.getAttribute('transform'), "
        "e.querySelector('g.headingg').getAttribute('transform'), "
        "e.querySelector('g.pan').getAttribute('transform')])")
    for i, (pos, heading, pan) in enumerate(drawn):
        x, y, h, p = fig6_trace.robots[row, i]
        assert _translate(pos) == pytest.approx((x, y), abs=1e-3)
        assert _angle_close(_rotate(heading), h) and _angle_close(_rotate(pan), p)
    # the targets, and the observer lines of the plan made at 6 s: camera 1 -> O2, 6 -> O1
    for k in range(fig6_trace.n_targets):
        pos = page.get_attribute(f"#target-{k}", "transform")
        assert _translate(pos) == pytest.approx(tuple(fig6_trace.targets[row, k, :2]), abs=1e-3)
    assert page.locator("#plantitle").inner_text().startswith("Plan 13 of")
    plan_rows = page.eval_on_selector_all("#plan tr[data-camera]",
                                          "els => els.map(e => e.dataset.camera)")
    assert sorted(plan_rows) == ["0", "5"]
    # the drawn marker sits where the scene's transform puts the trace position on screen
    box = page.locator("#robot-5 circle.body").bounding_box()
    ctm = page.evaluate("""() => { const m = document.querySelector('#flip').getScreenCTM();
        return [m.a, m.b, m.c, m.d, m.e, m.f]; }""")
    x, y = fig6_trace.robots[row, 5, :2]
    sx, sy = ctm[0] * x + ctm[2] * y + ctm[4], ctm[1] * x + ctm[3] * y + ctm[5]
    assert box["x"] + box["width"] / 2 == pytest.approx(sx, abs=1.0)
    assert box["y"] + box["height"] / 2 == pytest.approx(sy, abs=1.0)
    # a tooltip names the object under the mouse
    page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    tip = page.locator("#tip")
    assert tip.is_visible() and tip.inner_text().startswith("camera 6")
    assert "observing O1" in tip.inner_text()
    # play moves time forward; pause stops it
    page.select_option("#speed", "4")
    page.locator("#play").click()
    page.wait_for_function(f"() => frontviewReplay.row > {row + 5}")
    page.locator("#play").click()
    assert not page.evaluate("frontviewReplay.isPlaying()")
    assert problems == []


def test_region_replay_renders_walls_and_doors(browser, crowded_trace, tmp_path):
    path = write_replay(crowded_trace, tmp_path / "crowded.html").path
    page, problems, _ = _open(browser, path)
    assert page.locator("polygon.bound").count() == 1
    assert page.locator("polygon.obstacle").count() == 1
    assert page.locator("line.portal").count() == 2  # west and east, each entrance and exit
    last = len(crowded_trace.t) - 1
    page.keyboard.press("End")
    assert page.evaluate("frontviewReplay.row") == last
    shown = page.eval_on_selector_all("g.target", "els => els.map(e => e.style.display !== 'none')")
    assert shown == list(crowded_trace.present[last])
    assert problems == []
