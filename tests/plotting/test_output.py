"""Every figure can be written as PNG, PDF or SVG."""

from __future__ import annotations

import matplotlib
import pytest
from matplotlib.figure import Figure

from frontview.plotting.evaluation import plot_evaluation
from frontview.plotting.output import FIGURE_FORMATS, figure_format, save_figure
from frontview.plotting.trajectories import plot_trajectories

matplotlib.use("Agg")

MAGIC = {"png": b"\x89PNG", "pdf": b"%PDF", "svg": b"<?xm"}


@pytest.mark.parametrize("fmt", FIGURE_FORMATS)
def test_trajectories_and_evaluation_in_every_format(crowd, tmp_path, fmt):
    fig = Figure(figsize=(6, 4))
    plot_trajectories(crowd, ax=fig.add_subplot())
    path = save_figure(fig, tmp_path / f"traj.{fmt}", dpi=40)
    assert path.read_bytes()[:4] == MAGIC[fmt]
    fig = Figure()
    plot_evaluation(crowd, axes=list(fig.subplots(2, 1, sharex=True)))
    assert save_figure(fig, tmp_path / "ev.out", fmt=fmt, dpi=40).read_bytes()[:4] == MAGIC[fmt]


def test_pdf_and_svg_are_reproducible(tmp_path):
    fig = Figure()
    fig.add_subplot().plot([0, 1], [0, 1])
    for fmt in ("pdf", "svg"):
        a = save_figure(fig, tmp_path / f"a.{fmt}").read_bytes()
        b = save_figure(fig, tmp_path / f"b.{fmt}").read_bytes()
        assert a == b
        # no creation date inside (two saves within one second would hide it)
        assert b"CreationDate" not in a and b"<dc:date>" not in a


def test_unknown_format_is_refused():
    with pytest.raises(ValueError, match="figure format must be one of png, pdf, svg"):
        figure_format("fig.jpeg")
    assert figure_format("x.bin", "SVG") == "svg"
