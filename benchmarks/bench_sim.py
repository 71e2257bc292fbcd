"""Simulator speed and memory: ``python benchmarks/bench_sim.py [--quick] [--json]``.

A thin script over :mod:`frontview.bench.sim` (``frontview bench sim`` runs the
same code); see that module for the scene and the rows (robot-steps per second
for M = 10, 100 and 1000, and bytes per recorded step).
"""

import sys

from frontview.cli import main

if __name__ == "__main__":
    sys.exit(main(["bench", "sim", *sys.argv[1:]]))
