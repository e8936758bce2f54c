"""Accuracy of the advection against the local rotation per step, dt max|omega| / 2.

    python scripts/advection_rotation.py

An inviscid Gaussian vortex is steady, so every change is error: the angular impulse
grows when the integrator makes the blobs spiral outward, and the blob field departs
from the initial one. Each run lasts one rotation period of the vortex centre,
4 pi / omega_max, with remeshing every 5 steps.
"""

from __future__ import annotations

import logging
import math

from vortexblob import Simulation, scene as sc


def run(rotation, integrator, remesh=5):
    circulation, core = 1.0, 0.2
    omega_max = circulation / (math.pi * core ** 2)
    dt = 2.0 * rotation / omega_max
    period = 4.0 * math.pi / omega_max
    steps = max(1, round(period / dt))
    scene = sc.from_dict({
        "name": "rotation", "flow": {"viscosity": 0.0},
        "vortices": [{"type": "gaussian", "circulation": circulation, "core_radius": core}],
        "discretization": {"spacing": 0.025, "threshold": 1e-8},
        "time": {"start": 0.0, "end": steps * dt, "dt": dt, "integrator": integrator},
        "remesh": {"every": remesh}})
    sim = Simulation(scene)
    sim.run()
    a = sim.invariant_report()["angular_impulse"]
    return steps, (a["final"] - a["initial"]) / a["initial"], sim.errors()["l2"]


def main():
    logging.basicConfig(level=logging.ERROR)
    print("| rotation / step (rad) | integrator | steps per revolution | angular impulse drift | "
          "L2 error after one revolution |")
    print("|---|---|---|---|---|")
    for rotation in (0.025, 0.05, 0.1, 0.2, 0.4):
        for integrator in ("rk2", "rk4"):
            steps, drift, error = run(rotation, integrator)
            print(f"| {rotation} | {integrator} | {steps} | {drift:+.2e} | {error:.2e} |",
                  flush=True)


if __name__ == "__main__":
    main()
