"""Benchmark of the velocity methods and the full step against N (same as `vortexblob bench`).

    python scripts/bench_velocity.py [--quick] [--out DIR]
"""

import sys

from vortexblob.cli import main

if __name__ == "__main__":
    sys.exit(main(["bench", *sys.argv[1:]]))
