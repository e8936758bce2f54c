"""Helpers shared by the tests: scenes, fitted orders, a reference velocity, the CLI."""

from __future__ import annotations

import dataclasses
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
CASES = ROOT / "cases"


def is_study(path):
    return "axes" in tomllib.loads(Path(path).read_text())


CASE_FILES = sorted(p for p in CASES.glob("*.toml") if not is_study(p))
STUDY_FILES = sorted(p for p in CASES.glob("*.toml") if is_study(p))


def write_case(path, text):
    path = Path(path)
    path.write_text(text)
    return path


def vortexblob(*args, cwd=ROOT, timeout=600):
    """The command line in a subprocess, as a user runs it."""
    return subprocess.run([sys.executable, "-m", "vortexblob", *map(str, args)], cwd=cwd,
                          capture_output=True, text=True, timeout=timeout)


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
kernel = "{kernel}"
[output]
every = 1000
checkpoint_every = 1000
"""

#: The Lamb-Oseen settings of the diffusion-order tests.
ORDER_CASE = dict(nu=0.02, start=0.5, end=1.0, dt=0.025, integrator="rk4", remesh=2,
                  threshold=1e-6)


def lamb_oseen_scene(**kw):
    """A Lamb-Oseen scene with keyword overrides of the template above."""
    from vortexblob import scene as sc

    values = dict(nu=0.01, gamma=1.0, cx=0.0, cy=0.0, h=0.04, overlap=1.0, threshold=1e-8,
                  start=1.0, end=1.2, dt=0.02, integrator="rk2", remesh=5, kernel="m4p")
    values.update(kw)
    return sc.from_dict(tomllib.loads(LAMB_OSEEN.format(**values)), "<test>")


def scene_with(scheme, **kw):
    """lamb_oseen_scene with diffusion.scheme set."""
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


def blob_sets(rng):
    """(name, positions, circulation, core radius) of awkward blob sets."""
    n = 700
    yield "uniform", rng.random((n, 2)), rng.normal(size=n), np.full(n, 0.03)
    yield "clustered", rng.normal(0, 0.01, (n, 2)), rng.normal(size=n), 0.002 + 0.01 * rng.random(n)
    line = np.column_stack((np.linspace(0, 1, n), np.zeros(n)))
    yield "collinear", line, rng.normal(size=n), np.full(n, 0.01)
    p = np.repeat(rng.random((n // 2, 2)), 2, axis=0)
    yield "coincident", p, rng.normal(size=p.shape[0]), np.full(p.shape[0], 0.05)


def velocity_reference(positions, circulation, core_radius, targets=None, chunk=2048):
    """The regularised Biot-Savart sum in slow, plain NumPy: the tests' reference."""
    TWO_PI = 2.0 * np.pi
    positions = np.asarray(positions, float)
    targets = positions if targets is None else np.asarray(targets, float)
    gamma = np.broadcast_to(np.asarray(circulation, float), positions.shape[:1])
    sigma2 = np.broadcast_to(np.asarray(core_radius, float), positions.shape[:1]) ** 2
    out = np.empty((targets.shape[0], 2))
    for lo in range(0, targets.shape[0], chunk):
        t = targets[lo:lo + chunk]
        dx = t[:, None, 0] - positions[None, :, 0]
        dy = t[:, None, 1] - positions[None, :, 1]
        r2 = dx * dx + dy * dy
        a = 0.5 * r2 / sigma2
        with np.errstate(divide="ignore", invalid="ignore"):
            f = np.where(a < 1e-8, (0.5 / sigma2) * (1.0 - 0.5 * a), -np.expm1(-a) / r2)
        f *= gamma / TWO_PI
        out[lo:lo + chunk, 0] = -(f * dy).sum(axis=1)
        out[lo:lo + chunk, 1] = (f * dx).sum(axis=1)
    return out


