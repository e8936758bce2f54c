"""The stability limit of the sph diffusion scheme: predicted and measured.

    python scripts/sph_stability.py

Predicted: the integrator's real stability interval over the spectral radius of the
operator on the infinite lattice (`stability.sph_symbol_max`). Measured: bisection on
the diffusion number between runs on a 32 x 32 lattice patch that stay bounded and
runs that grow (`stability.measured_limit`).
"""

from __future__ import annotations

import logging

from vortexblob import diffusion, integrators, scene as sc, stability


def scene_with_overlap(overlap):
    return sc.from_dict({"name": "stability", "flow": {"viscosity": 1.0},
                         "vortices": [{"type": "gaussian", "circulation": 1.0, "core_radius": 5.0}],
                         "discretization": {"spacing": 1.0, "overlap": overlap},
                         "time": {"end": 1.0, "dt": 1.0}})


def main():
    logging.basicConfig(level=logging.WARNING)
    print("| overlap | integrator | predicted nu dt / h^2 | measured | predicted / overlap^2 |")
    print("|---|---|---|---|---|")
    for overlap in (0.5, 0.75, 1.0, 1.5, 2.0, 3.0):
        scheme = diffusion.build(scene_with_overlap(overlap))
        for name in ("euler", "rk2", "rk4"):
            integrator = integrators.get(name)
            predicted = scheme.limit(integrator)
            measured = stability.measured_limit(scheme, overlap, integrator)
            print(f"| {overlap} | {name} | {predicted:.4g} | {measured:.4g} | "
                  f"{predicted / overlap ** 2:.4g} |", flush=True)


if __name__ == "__main__":
    main()
