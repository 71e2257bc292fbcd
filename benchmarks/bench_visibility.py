"""Run the ``visibility`` benchmark suite: ``python benchmarks/bench_visibility.py [--quick]``.

The suite lives in :mod:`frontview.bench.visibility`, so ``frontview bench visibility`` runs
the same code from an installed package.
"""

import sys

from frontview.cli import main

if __name__ == "__main__":
    sys.exit(main(["bench", "visibility", *sys.argv[1:]]))
