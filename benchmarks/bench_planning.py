"""One planning step at scale: ``python benchmarks/bench_planning.py [--quick] [--json]``.

A thin script over :mod:`frontview.bench.planning` (``frontview bench planning``
runs the same code); see that module for the scenes and the rows.
"""

import sys

from frontview.cli import main

if __name__ == "__main__":
    sys.exit(main(["bench", "planning", *sys.argv[1:]]))
