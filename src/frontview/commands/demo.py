"""``frontview demo``: the paper's figures on the built-in set-ups."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

from ..evaluation import ViewSpec
from ..placement import optimal_position
from ..plotting.output import FIGURE_FORMATS
from ._common import check_out_folder, int_type

# Fig. 2: d_opt = 2, sigma = 0.4, one target at the origin facing +y (paper, Fig. 2 caption).
FIG2_TARGETS = np.array([[0.0, 0.0, math.pi / 2]])
# Fig. 3 (set-up not given in the paper; our reconstruction): the same spec, two targets 2 m
# apart side by side, both facing +y. The best single camera scores 0.871 ("87%").
FIG3_TARGETS = np.array([[-1.0, 0.0, math.pi / 2], [1.0, 0.0, math.pi / 2]])
PAPER_SPEC = ViewSpec(2.0, 0.4)


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "demo",
        help="reproduce the paper's figures into --out",
        description=(
            "Write fig2.png and fig3.png (evaluation heat maps of Figs. 2-3; .pdf or .svg "
            "with --figure-format) and run the built-in paper scenarios into "
            "OUT/<scenario>/. OUT is created if missing, but its parent folder must exist."
        ),
    )
    p.add_argument("--out", default=None, help="output folder (default: out)")
    p.add_argument("--seed", type=int_type(minimum=0), default=0,
                   help="seed for the scenario runs (default 0)")
    p.add_argument("--figure-format", choices=FIGURE_FORMATS, default="png",
                   help="format of fig2 and fig3 (default png)")
    p.add_argument("--figures-only", action="store_true",
                   help="only the Fig. 2-3 heat maps, no scenario runs")
    p.set_defaults(func=run)


def write_figures(out: Path, *, fmt: str = "png") -> list[Path]:
    """Write the Fig. 2 and Fig. 3 heat maps into ``out`` as ``fmt``; returns the paths."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..plotting.field import plot_field
    from ._common import save_figure

    written = []
    for name, targets, title in (
        (f"fig2.{fmt}", FIG2_TARGETS, "Fig. 2: one target, optimum at (0, 2)"),
        (f"fig3.{fmt}", FIG3_TARGETS, "Fig. 3: one camera, two targets (about 87%)"),
    ):
        placement = optimal_position(targets, PAPER_SPEC)
        art = plot_field(targets, PAPER_SPEC, placement=placement, title=title)
        written.append(save_figure(art["ax"].figure, out / name))
        plt.close(art["ax"].figure)
        x, y = placement.position
        print(f"{name}: optimum ({round(x, 4) + 0.0:.4f}, {round(y, 4) + 0.0:.4f}), "
              f"score {placement.score:.4f}")
    return written


#: the built-in scenarios of Section V that ``demo`` runs
PAPER_SCENARIOS = ("paper-fig4", "paper-fig6")


def run(args: argparse.Namespace) -> int:
    out = check_out_folder(Path("out" if args.out is None else args.out),
                           given=args.out is not None)
    out.mkdir(parents=args.out is None, exist_ok=True)
    write_figures(out, fmt=args.figure_format)
    print(f"wrote the figures into {out}/")
    if args.figures_only:
        return 0
    from .run import run_scenario

    for name in PAPER_SCENARIOS:
        result = run_scenario(name, out / name, seed=args.seed)
        print(f"{name}: wrote {', '.join(sorted(p.name for p in result.files))} into {out / name}/")
    return 0
