"""Where the lattice method overtakes the direct sum and the FMM: Lamb-Oseen blobs of
the shipped case at five spacings, displaced by up to 0.3 h; median seconds of 3 per
velocity evaluation. The numbers behind `biot_savart.MESH_CROSSOVER`.

    python scripts/mesh_crossover.py
"""

import numpy as np

import vortexblob as vb
from vortexblob import biot_savart, initial
from vortexblob.bench import median_time
from pathlib import Path

CASE = Path(__file__).resolve().parents[1] / "cases" / "lamb_oseen.toml"


def main():
    print("| N | direct | mesh 1e-4 | mesh 1e-6 | mesh 1e-8 | fmm 1e-4 | fmm 1e-6 | fmm 1e-8 |")
    print("|---|---|---|---|---|---|---|---|")
    for h in (0.04, 0.028, 0.02, 0.014, 0.01):
        scene = vb.load_case(CASE, {"discretization.spacing": h, "discretization.threshold": 1e-8})
        b = initial.make_blobs(scene)
        p = b.positions + np.random.default_rng(0).uniform(-0.3, 0.3, b.positions.shape) * h

        def timed(**kw):
            run = lambda: biot_savart.velocity(p, b.circulation, b.core_radius, **kw)  # noqa
            run()
            return f"{median_time(run, 3):.4f}"

        cells = [timed(method="direct")]
        cells += [timed(method="mesh", tolerance=t, spacing=h) for t in (1e-4, 1e-6, 1e-8)]
        cells += [timed(method="fmm", tolerance=t) for t in (1e-4, 1e-6, 1e-8)]
        print(f"| {len(b):,} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
