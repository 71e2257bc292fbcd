"""Environment speed: ``python benchmarks/bench_env.py [--quick] [--json]``.

A thin script over :mod:`frontview.bench.env` (``frontview bench env`` runs the
same code); see that module for the scenes and the rows (PettingZoo steps per
second for 8 and 100 agents, against the bare simulation's). Needs
``pip install 'frontview[env]'``.
"""

import sys

from frontview.cli import main

if __name__ == "__main__":
    sys.exit(main(["bench", "env", *sys.argv[1:]]))
