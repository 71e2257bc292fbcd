"""``frontview field``: the evaluation heat map of Figs. 2-3 and the optimum."""

from __future__ import annotations

import argparse
import json
import math
import sys

from ..evaluation import ViewSpec
from ..placement import optimal_position
from ._common import parse_pose_deg, poses_array, save_figure


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "field",
        help="draw the evaluation heat map for one camera and K targets (Figs. 2-3)",
        description=(
            "Evaluate eq. (5) around the targets, find the optimal camera position "
            "(eq. 4), print it with its score, and draw the heat map to --out (PNG)."
        ),
    )
    p.add_argument("--d-opt", type=float, required=True, help="optimal distance d_opt [m]")
    p.add_argument("--sigma", type=float, required=True, help="distance tolerance sigma [m]")
    p.add_argument(
        "--target", type=parse_pose_deg, action="append", required=True, metavar="X,Y,DEG",
        help="a target pose; heading in degrees (repeat for more targets)",
    )
    p.add_argument("--facing-offset", type=float, default=0.0, metavar="DEG",
                   help="desired facing offset in degrees (0 frontal, 90 profile)")
    p.add_argument("--fov", type=float, default=None, metavar="DEG", help="field of view, degrees")
    p.add_argument("--out", default=None, help="write the heat map here (PNG); none if omitted")
    p.add_argument("--resolution", type=int, default=301, help="grid points per axis of the plot")
    p.add_argument("--json", action="store_true", help="print machine-readable JSON")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    spec = ViewSpec(
        args.d_opt, args.sigma, facing_offset=math.radians(args.facing_offset),
        fov=None if args.fov is None else math.radians(args.fov),
    )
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

        if args.resolution < 2:
            raise ValueError(f"--resolution must be >= 2, got {args.resolution}")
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
