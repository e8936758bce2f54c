import os
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
CASES = ROOT / "cases"

os.environ.setdefault("MPLBACKEND", "Agg")


@pytest.fixture
def rng():
    return np.random.default_rng(20141124)


def write_case(path, text):
    path = Path(path)
    path.write_text(text)
    return path


LAMB_OSEEN = """
schema = 1
name = "lo_test"
[flow]
viscosity = {nu}
[[vortices]]
type = "lamb_oseen"
circulation = {gamma}
center = [{cx}, {cy}]
[discretization]
spacing = {h}
overlap = {overlap}
threshold = {threshold}
[time]
start = {start}
end = {end}
dt = {dt}
integrator = "{integrator}"
[remesh]
every = {remesh}
[output]
every = 1000
checkpoint_every = 1000
"""


def lamb_oseen_scene(**kw):
    """A Lamb-Oseen scene with keyword overrides of the template above."""
    import sys

    from vortexblob import scene as sc

    values = dict(nu=0.01, gamma=1.0, cx=0.0, cy=0.0, h=0.04, overlap=1.0, threshold=1e-8,
                  start=1.0, end=1.2, dt=0.02, integrator="rk2", remesh=5)
    values.update(kw)
    text = LAMB_OSEEN.format(**values)
    if sys.version_info >= (3, 11):
        import tomllib
    else:  # pragma: no cover
        import tomli as tomllib
    return sc.from_dict(tomllib.loads(text), "<test>")


def scene_with(scheme, **kw):
    """lamb_oseen_scene with diffusion.scheme set."""
    import dataclasses

    scene = lamb_oseen_scene(**kw)
    return dataclasses.replace(scene, diffusion=dataclasses.replace(scene.diffusion,
                                                                    scheme=scheme))


def fitted_order(scheme, spacings, **kw):
    """Slope of log(L2 error) against log(h) for Lamb-Oseen runs of `scheme`."""
    from vortexblob import Simulation

    errors = []
    for h in spacings:
        sim = Simulation(scene_with(scheme, h=h, **kw))
        sim.run()
        errors.append(sim.errors()["l2"])
    return np.polyfit(np.log(spacings), np.log(errors), 1)[0], errors
