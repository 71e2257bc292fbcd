"""Run frontview's benchmark suites: ``python benchmarks/run.py [SUITE ...] [--quick] [--json]``.

The suites live in ``frontview.bench`` so that ``frontview bench`` runs the same code from an
installed package.
"""

import sys

from frontview.cli import main

if __name__ == "__main__":
    sys.exit(main(["bench", *sys.argv[1:]]))
