"""A scene built in code rather than read from a case file: two Gaussian vortices of
opposite sign (a dipole) next to a circular cylinder at rest. The dipole drives itself
towards the cylinder; the run prints the force the cylinder feels, the fluid's total
circulation (zero by Kelvin's theorem, to round-off) and its positive part, which grows
as the wall sheds vorticity of both signs, and draws its figures.

    python examples/custom_scene.py [OUT_DIR]
"""

import sys

import numpy as np

import vortexblob as vb
from vortexblob.scene import from_dict

out = sys.argv[1] if len(sys.argv) > 1 else "runs/custom_scene"

# The same tables as a case file (docs/design.md section 2): a Python dict is a TOML table.
scene = from_dict({
    "schema": 1,
    "name": "dipole_meets_cylinder",
    "description": "a Gaussian dipole driving itself at a circle of radius 0.5",
    "flow": {"viscosity": 0.002},
    "vortices": [
        {"type": "gaussian", "circulation": 1.0, "center": [-2.0, 0.3], "core_radius": 0.15},
        {"type": "gaussian", "circulation": -1.0, "center": [-2.0, -0.3], "core_radius": 0.15},
    ],
    "bodies": [{"type": "circle", "center": [0.0, 0.0], "radius": 0.5,
                "reference_speed": 1.0 / (2 * np.pi * 0.6)}],
    "discretization": {"spacing": 0.04, "threshold": 1e-8},
    "time": {"start": 0.0, "end": 1.0, "dt": 0.02, "integrator": "rk2"},
    "diffusion": {"scheme": "pse"},
    "remesh": {"every": 1, "kernel": "m4p"},
    "output": {"every": 10},
}, source="examples/custom_scene.py")

sim = vb.Simulation(scene)
summary = sim.run(out=out)
fx = np.array([row["fx"] for row in sim.forces])
print(f"{summary['steps']} steps, {summary['n_blobs']} blobs at t = {sim.time:g}")
print(f"largest |fx| on the cylinder: {np.abs(fx).max():.4f} (per unit span, rho = 1)")
gamma = sim.blobs.circulation
print(f"the fluid's circulation now: {gamma.sum():+.2e} (its positive part "
      f"{gamma[gamma > 0].sum():.4f}, 1 at the start)")
print(f"figures and files in {out}")
