"""The FMM path on unordered blobs against bare pyfmmlib, measured in one run.

    python scripts/fmm_unordered.py [--n 1000000]

n uniform random blobs in the unit square (random memory order), sigma = 1.5 h with
h = 1 / sqrt(n), random circulations; `biot_savart.velocity(method="fmm")` (the
point-vortex FMM plus the Gaussian near correction over cell lists, sources and targets
taken in cell order) against the bare pyfmmlib call; medians of 3.
"""

import argparse

import numpy as np

from vortexblob import biot_savart
from vortexblob.bench import median_time


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=1_000_000)
    args = parser.parse_args()
    rng = np.random.default_rng(4)
    p = rng.random((args.n, 2))
    g = rng.normal(size=args.n) / args.n
    s = np.full(args.n, 1.5 / np.sqrt(args.n))
    print("| tolerance | bare pyfmmlib s | fmm s | fmm / bare |")
    print("|---|---|---|---|")
    for tol in (1e-4, 1e-6):
        biot_savart.velocity(p, g, s, method="fmm", tolerance=tol)
        bare = median_time(lambda: biot_savart.point_vortex_fmm(p, g, None, tol), 3)
        full = median_time(lambda: biot_savart.velocity(p, g, s, method="fmm", tolerance=tol), 3)
        print(f"| {tol:g} | {bare:.2f} | {full:.2f} | {full / bare:.3f} |", flush=True)


if __name__ == "__main__":
    main()
