"""Run the ``localization`` benchmark suite: ``python benchmarks/bench_localization.py [--quick]``.

The suite lives in :mod:`frontview.bench.localization`, so ``frontview bench localization`` runs
the same code from an installed package.
"""

import sys

from frontview.cli import main

if __name__ == "__main__":
    sys.exit(main(["bench", "localization", *sys.argv[1:]]))
