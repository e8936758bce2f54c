"""Ten core-diffusion times of a Lamb-Oseen vortex, with and without remeshing.

    python scripts/long_runs.py

Gamma = 1, nu = 0.01, t = 0.5 -> 5 (the core area r_c^2 = 4 nu t grows tenfold),
h = 0.05, rk2, dt = 0.02; the error against the analytic solution along the way.
"""

from __future__ import annotations

import logging

from vortexblob import Simulation, scene as sc


def scene(scheme, remesh):
    return sc.from_dict({
        "name": "long", "flow": {"viscosity": 0.01},
        "vortices": [{"type": "lamb_oseen", "circulation": 1.0}],
        "discretization": {"spacing": 0.05},
        "diffusion": {"scheme": scheme},
        "time": {"start": 0.5, "end": 5.0, "dt": 0.02}, "remesh": {"every": remesh}})


def main():
    logging.basicConfig(level=logging.ERROR)
    marks = (1.0, 2.0, 3.0, 5.0)
    print("| scheme | remesh every | " + " | ".join(f"L2 at t = {t:g}" for t in marks) +
          " | circulation drift |")
    print("|---|---|" + "---|" * (len(marks) + 1))
    for scheme in ("sph", "pse"):
        for remesh in (5, 0):
            sim = Simulation(scene(scheme, remesh))
            errors = []
            try:
                for t in marks:
                    while sim.time < t - 1e-9:
                        sim.advance()
                    errors.append(f"{sim.errors()['l2']:.2e}")
                drift = f"{sim.invariant_report()['circulation']['relative_error']:.1e}"
            except Exception as error:  # a blow-up is a result here
                errors += ["failed"] * (len(marks) - len(errors))
                drift = type(error).__name__
            print(f"| {scheme} | {remesh} | " + " | ".join(errors) + f" | {drift} |",
                  flush=True)


if __name__ == "__main__":
    main()
