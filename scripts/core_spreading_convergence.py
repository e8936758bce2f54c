"""Core spreading converges to the wrong flow (Greengard 1985), measured.

    python scripts/core_spreading_convergence.py

A viscous co-rotating pair (Re = 1000, a0 / b0 = 0.2, t = 0 -> 4): the blob vorticity of
`core_spreading` and of `pse` at three spacings against `pse` at the finest spacing. For
Lamb-Oseen alone core spreading is exact (every core spreads as the heat kernel and the
flow only rotates the rings), so the test needs a flow that strains the cores.
"""

from __future__ import annotations

import logging

import numpy as np

from vortexblob import Simulation, scene as sc


def pair(scheme, spacing):
    return sc.from_dict({
        "name": "pair", "flow": {"viscosity": 0.001},
        "vortices": [{"type": "pair", "circulation": 1.0, "separation": 1.0,
                      "core_radius": 0.2}],
        "discretization": {"spacing": spacing, "threshold": 1e-8},
        "diffusion": {"scheme": scheme},
        "time": {"end": 4.0, "dt": 0.025}, "remesh": {"every": 5 if scheme == "pse" else 0}})


def main():
    logging.basicConfig(level=logging.ERROR)
    s = np.linspace(-1.0, 1.0, 81)
    gx, gy = np.meshgrid(s, s, indexing="ij")
    grid = np.column_stack((gx.ravel(), gy.ravel()))
    reference = Simulation(pair("pse", 0.02))
    reference.run()
    exact = reference.vorticity(grid)
    print("| scheme | spacing | relative L2 difference to pse at h = 0.02 |")
    print("|---|---|---|")
    for scheme in ("core_spreading", "pse"):
        for spacing in (0.06, 0.04, 0.03):
            sim = Simulation(pair(scheme, spacing))
            sim.run()
            diff = sim.vorticity(grid) - exact
            print(f"| {scheme} | {spacing} | "
                  f"{np.sqrt((diff ** 2).sum() / (exact ** 2).sum()):.3e} |", flush=True)


if __name__ == "__main__":
    main()
