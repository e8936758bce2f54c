"""One remesh of a displaced lattice field, against the field: the error of each kernel.

    python scripts/remesh_error.py

Omega_j = omega(x_j + d) h^2 for the Lamb-Oseen vortex at t = 1 (nu = 0.01, core^2 =
0.04) on the lattice, displaced by d = (0.3 h, 0.17 h) and remeshed; relative L2 error
of the new lattice values against omega at the nodes.
"""

import math

import numpy as np

from vortexblob import remesh
from vortexblob.initial import gaussian_vorticity


def error(h, kernel):
    k = np.arange(-int(1.2 / h), int(1.2 / h) + 1)
    ii, jj = np.meshgrid(k, k, indexing="ij")
    moved = np.column_stack((ii.ravel() * h, jj.ravel() * h)) + np.array([0.3, 0.17]) * h
    omega = gaussian_vorticity(moved, 1.0, (0.0, 0.0), 0.04)
    new_p, new_c = remesh.remesh(moved, omega * h * h, h, kernel=kernel)
    exact = gaussian_vorticity(new_p, 1.0, (0.0, 0.0), 0.04)
    return math.sqrt(((new_c / (h * h) - exact) ** 2).sum() / (exact ** 2).sum())


def main():
    spacings = (0.04, 0.02, 0.01)
    print("| kernel | " + " | ".join(f"h = {h:g}" for h in spacings) + " | order |")
    print("|---|" + "---|" * (len(spacings) + 1))
    for kernel in sorted(remesh.KERNELS):
        errors = [error(h, kernel) for h in spacings]
        order = np.polyfit(np.log(spacings), np.log(errors), 1)[0]
        print(f"| {kernel} | " + " | ".join(f"{e:.1e}" for e in errors) + f" | {order:.2f} |")


if __name__ == "__main__":
    main()
