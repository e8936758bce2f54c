"""The lattice velocity at 10^6 blobs against bare pyfmmlib, measured in one run.

    python scripts/mesh_million.py [--side 1000]

side^2 blobs on the unit square's lattice, sigma = 1.5 h, random circulations: the
mesh on the lattice, then displaced by up to 0.25 h at tolerances 1e-4 and 1e-6; the
errors against the direct sum at 2000 sampled blobs; medians of 3 (1 for the slow ones).
"""

import argparse

import numpy as np

from vortexblob import biot_savart
from vortexblob.bench import median_time


def median(fn, repeats=3):
    fn()  # compile and warm the caches
    return median_time(fn, repeats)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--side", type=int, default=1000)
    args = parser.parse_args()
    rng = np.random.default_rng(1)
    h = 1.0 / args.side
    i, j = np.meshgrid(np.arange(args.side), np.arange(args.side), indexing="ij")
    p = np.column_stack((i.ravel(), j.ravel())) * h
    g = rng.normal(size=p.shape[0]) * h * h
    s = np.full(p.shape[0], 1.5 * h)
    sample = rng.choice(p.shape[0], 2000, replace=False)
    bare = median(lambda: biot_savart.point_vortex_fmm(p, g, None, 1e-6), 1)
    print("| blobs | tolerance | seconds | / bare pyfmmlib | relative error |")
    print("|---|---|---|---|---|")
    print(f"| bare pyfmmlib (N = {p.shape[0]}) | 1e-6 | {bare:.2f} | 1 | |")

    def row(q, label, tol):
        ref = biot_savart.velocity(q, g, s, q[sample], method="direct")
        run = lambda: biot_savart.velocity(q, g, s, method="mesh", spacing=h,  # noqa: E731
                                           tolerance=tol)
        seconds = median(run, 3 if label == "on the lattice" else 1)
        err = np.abs(run()[sample] - ref).max() / np.abs(ref).max()
        print(f"| {label} | {tol:g} | {seconds:.3f} | {seconds / bare:.3f} | {err:.1e} |",
              flush=True)

    row(p, "on the lattice", 1e-8)
    q = p + rng.uniform(-0.25, 0.25, p.shape) * h
    for tol in (1e-4, 1e-6):
        row(q, "displaced by up to 0.25 h", tol)


if __name__ == "__main__":
    main()
