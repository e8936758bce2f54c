"""The Lamb-Oseen error budget: what each part of the method costs, one change at a time.

    python scripts/lamb_oseen_budget.py [--out FILE.md]

The base is cases/lamb_oseen.toml (Gamma = 1, nu = 0.01, t = 1 -> 2) with pse4, rk4,
Lambda_4,2 remeshing every 5 steps at h = 0.02, dt = 0.02; each row changes one setting
(or, for the first rows, measures one part alone) and prints the relative L2 error of
the blob field, the blob count and the wall time.
"""

from __future__ import annotations

import argparse
import logging
import time
from pathlib import Path

import vortexblob as vb

CASE = Path(__file__).resolve().parents[1] / "cases" / "lamb_oseen.toml"
BASE = {"diffusion.scheme": "pse4", "time.integrator": "rk4", "remesh.kernel": "lambda42",
        "remesh.every": 5, "discretization.spacing": 0.02, "time.dt": 0.02}
ROWS = [
    ("base", {}),
    ("initial field only (t = start)", {"time.end": 1.0 + 1e-9, "time.dt": 1e-9}),
    ("sampled initialisation", {"discretization.initialization": "sample"}),
    ("M4' remeshing", {"remesh.kernel": "m4p"}),
    ("remesh every 2 steps", {"remesh.every": 2}),
    ("remesh every 10 steps", {"remesh.every": 10}),
    ("never remeshed", {"remesh.every": 0}),
    ("rk2", {"time.integrator": "rk2"}),
    ("rk4, dt = 0.01", {"time.dt": 0.01}),
    ("pse (second order)", {"diffusion.scheme": "pse"}),
    ("sph (the paper's)", {"diffusion.scheme": "sph"}),
    ("overlap 1.5", {"discretization.overlap": 1.5}),
    ("h = 0.03", {"discretization.spacing": 0.03}),
    ("h = 0.015, dt = 0.0125", {"discretization.spacing": 0.015, "time.dt": 0.0125}),
    ("threshold 1e-8", {"discretization.threshold": 1e-8}),
]


def measure(overrides):
    scene = vb.load_case(CASE, {**BASE, **overrides})
    t0 = time.perf_counter()
    sim = vb.Simulation(scene)
    summary = sim.run()
    return summary, time.perf_counter() - t0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path)
    args = parser.parse_args()
    logging.basicConfig(level=logging.WARNING)
    lines = ["| change from the base | L2 error | blobs | sub-steps | wall s |",
             "|---|---|---|---|---|"]
    print("\n".join(lines), flush=True)
    for label, overrides in ROWS:
        s, wall = measure(overrides)
        lines.append(f"| {label} | {s['error']['l2']:.2e} | {s['n_blobs']} | "
                     f"{s['diffusion']['substeps']} | {wall:.1f} |")
        print(lines[-1], flush=True)
    if args.out:
        args.out.write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
