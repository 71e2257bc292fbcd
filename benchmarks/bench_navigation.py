"""Run the ``navigation`` benchmark suite: ``python benchmarks/bench_navigation.py [--quick]``.

The suite lives in :mod:`frontview.bench.navigation`, so ``frontview bench navigation`` runs
the same code from an installed package.
"""

import sys

from frontview.cli import main

if __name__ == "__main__":
    sys.exit(main(["bench", "navigation", *sys.argv[1:]]))
