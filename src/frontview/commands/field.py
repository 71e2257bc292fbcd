"""``frontview field``: the evaluation heat map of Figs. 2-3 and the optimum."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from ..errors import ParameterError
from ..evaluation import ViewSpec
from ..placement import optimal_position
from ._common import degrees_type, float_type, int_type, parse_pose_deg, poses_array, save_figure


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "field",
        help="draw the evaluation heat map for one camera and K targets (Figs. 2-3)",
        description=(
            "Evaluate eq. (5) around the targets, find the optimal camera position "
            "(eq. 4), print it with its score, and draw the heat map to --out (PNG, PDF or "
            "SVG, from the suffix). Angles on the command line are in degrees."
        ),
    )
    p.add_argument("--d-opt", type=float_type(low=0, low_open=True), required=True,
                   help="optimal distance d_opt [m]")
    p.add_argument("--sigma", type=float_type(low=0, low_open=True), required=True,
                   help="distance tolerance sigma [m]")
    p.add_argument(
        "--target", type=parse_pose_deg, action="append", required=True, metavar="X,Y,DEG",
        help="a target pose; heading in degrees (repeat for more targets)",
    )
    p.add_argument("--facing-offset", type=degrees_type(low=-180, high=180), default=0.0,
                   metavar="DEG", help="desired facing offset in degrees (0 frontal, 90 profile)")
    p.add_argument("--fov", type=degrees_type(low=0, high=360, low_open=True), default=None,
                   metavar="DEG", help="field of view, degrees in (0, 360]")
    p.add_argument("--out", default=None,
                   help="write the heat map here: .png, .pdf or .svg (from the suffix; its "
                        "folder must exist); none if omitted")
    p.add_argument("--resolution", type=int_type(minimum=2), default=301,
                   help="grid points per axis of the plot (default 301)")
    p.add_argument("--json", action="store_true", help="print machine-readable JSON")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    if args.out:  # before any work: a bad --out fails at once, and creates nothing
        from ..plotting.output import figure_format

        try:
            figure_format(args.out)
        except ValueError as exc:
            raise ParameterError(f"--out {args.out}: {exc}") from None
        folder = Path(args.out).parent
        if not folder.is_dir():
            raise ParameterError(f"--out {args.out}: the folder {folder} does not exist (create "
                             "it first, or choose another --out)")
    spec = ViewSpec(args.d_opt, args.sigma, facing_offset=args.facing_offset, fov=args.fov)
    targets = poses_array(args.target)
    placement = optimal_position(targets, spec)
    result = {
        "position": [float(v) for v in placement.position],
        "score": placement.score,
        "unique": placement.unique,
        "maxima": placement.maxima.tolist(),
        "maxima_scores": placement.maxima_scores.tolist(),
        "method": placement.method,
        "out": args.out,
    }
    if args.out:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from ..plotting.field import plot_field

        art = plot_field(targets, spec, placement=placement, resolution=args.resolution)
        save_figure(art["ax"].figure, args.out)
        plt.close(art["ax"].figure)
    if args.json:
        json.dump(result, sys.stdout, indent=2)
        print()
    else:
        x, y = placement.position
        print(f"optimum: ({x:.6f}, {y:.6f})  score: {placement.score:.6f}  "
              f"unique: {placement.unique}")
        if args.out:
            print(f"wrote {args.out}")
    return 0
