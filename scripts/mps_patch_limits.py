"""Regenerate vortexblob/data/mps_patch_limits.csv: the MPS scheme's stability limit on
nu dt / h^2, measured by bisection on a 32 x 32 lattice patch for each overlap and
integrator (`stability.measured_limit`). About 15 minutes on one core.

    python scripts/mps_patch_limits.py [--out PATH]
"""

import argparse
import time

from vortexblob import diffusion, integrators, stability
from vortexblob.scene import Discretization

OVERLAPS = (0.5, 0.75, 1.0, 1.25, 1.5, 2.0, 2.5, 3.0)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(stability.PATCH_TABLE))
    args = parser.parse_args()
    lines = ["# MPS diffusion: largest stable nu dt / h^2 on a 32 x 32 lattice patch (h = 1,",
             "# nu = 1, random circulations, 300 steps, unstable = max|Omega| doubles),",
             "# bisected to 1 %. Regenerate with: python scripts/mps_patch_limits.py",
             "overlap,integrator,limit"]
    for overlap in OVERLAPS:
        scheme = diffusion.get("mps")(1.0, Discretization(spacing=1.0, overlap=overlap))
        for name in integrators.INTEGRATORS:
            t0 = time.perf_counter()
            limit = stability.measured_limit(scheme, overlap, integrators.get(name))
            print(f"overlap {overlap:g}, {name}: {limit:.6g} ({time.perf_counter() - t0:.0f} s)",
                  flush=True)
            lines.append(f"{overlap!r},{name},{limit!r}")
    with open(args.out, "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
