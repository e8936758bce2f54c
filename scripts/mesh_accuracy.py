"""Accuracy of the lattice (mesh) velocity against the direct sum: the error of the smooth
part against sigma_f / h and the displacement of the blobs off the nodes, for each
interpolation kernel; the table behind `mesh.SPLIT`.

    python scripts/mesh_accuracy.py [--n 120]

Blobs of sigma = h on an n x n lattice carrying two Gaussian patches, displaced by
uniform random offsets of up to d h per axis; relative error max |u - u_direct| /
max |u_direct|, with the remainder summed to r^2 / 2 sigma_f^2 = 40 (so the smooth
part's interpolation is the only error).
"""

import argparse

import numpy as np

from vortexblob import biot_savart, mesh


def blobs(n, h):
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    p = np.column_stack((i.ravel(), j.ravel())) * h
    c = n * h / 2
    g = (np.exp(-((p - c) ** 2).sum(1) / (0.1 * c * c))
         + 0.2 * np.exp(-((p - [0.5 * c, 1.4 * c]) ** 2).sum(1) / (0.02 * c * c))) * h * h
    return p, g, np.full(p.shape[0], h)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=120)
    args = parser.parse_args()
    h = 1.0 / args.n
    p, g, s = blobs(args.n, h)
    rng = np.random.default_rng(7)
    ratios = (1.0, 1.25, 1.5, 1.75, 2.0, 2.25, 2.5, 3.0, 4.0, 5.0, 8.0)
    print("| kernel | displacement / h | " + " | ".join(f"sigma_f = {r:g} h" for r in ratios)
          + " |")
    print("|---|---|" + "---|" * len(ratios))
    for kernel in ("gaussian", "lambda42"):
        for disp in (0.25, 0.5):
            q = p + rng.uniform(-disp, disp, p.shape) * h
            ref = biot_savart.velocity(q, g, s, method="direct")
            cells = []
            for r in ratios:
                u = mesh.split_velocity(q, g, h, q, h, r * h, 40.0, kernel)
                cells.append(f"{np.abs(u - ref).max() / np.abs(ref).max():.1e}")
            print(f"| {kernel} | {disp:g} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
