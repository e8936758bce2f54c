"""The measured stability limit of the sph scheme, and sub-stepping beyond it."""

import math

import numpy as np
import pytest

from vortexblob import NumericalFailure, Simulation, diffusion, integrators
from tests.helpers import lamb_oseen_scene


def patch(overlap, n=36, h=1.0):
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    positions = np.column_stack((i.ravel() * h, j.ravel() * h)).astype(float)
    return positions, np.full(n * n, overlap * h), np.full(n * n, h * h)


def growth(overlap, number, integrator_name, steps=300, seed=1):
    """max|Omega| after `steps` pure-diffusion steps at diffusion number nu dt / h^2,
    from random circulations of max 1, positions fixed."""
    scene = lamb_oseen_scene(overlap=overlap, h=1.0, nu=1.0)
    scheme = diffusion.build(scene)
    positions, sigma, area = patch(overlap)
    rng = np.random.default_rng(seed)
    circulation = rng.uniform(-1, 1, positions.shape[0])
    integrator = integrators.get(integrator_name)

    state = (circulation,)
    rhs = lambda s, t: (scheme.rates(positions, s[0], sigma, area)[0],)
    for _ in range(steps):
        state = integrator(rhs, state, 0.0, number)
    return np.abs(state[0]).max()


@pytest.mark.slow
@pytest.mark.parametrize("overlap", [0.75, 1.0, 1.5])
@pytest.mark.parametrize("name", ["euler", "rk4"])
def test_limit_separates_stable_from_unstable_runs(overlap, name):
    scene = lamb_oseen_scene(overlap=overlap, h=1.0, nu=1.0)
    limit = diffusion.build(scene).limit(integrators.get(name))
    assert growth(overlap, 0.97 * limit, name) < 1.0
    assert growth(overlap, 1.10 * limit, name) > 1e3


def test_limit_scales_with_overlap_squared():
    rk2 = integrators.get("rk2")
    for overlap in (1.0, 1.5, 2.0, 3.0):
        limit = diffusion.build(lamb_oseen_scene(overlap=overlap)).limit(rk2)
        assert limit / overlap ** 2 == pytest.approx(math.e, rel=2e-3)


def test_beyond_the_limit_the_step_is_substepped_and_stays_accurate():
    # nu dt / h^2 = 0.05 * 0.08 / 0.04^2 = 2.5, beyond 0.9 x the rk2 limit 2.72.
    base = dict(nu=0.05, h=0.04, start=0.5, end=0.66, remesh=0, threshold=1e-7)
    coarse = Simulation(lamb_oseen_scene(dt=0.08, **base))
    assert coarse.plan.substeps == 2
    coarse.run()
    half = Simulation(lamb_oseen_scene(dt=0.04, **base))
    assert half.plan.substeps == 1
    half.run()
    assert np.allclose(coarse.blobs.circulation, half.blobs.circulation, rtol=0, atol=1e-15)
    fine = Simulation(lamb_oseen_scene(dt=0.01, **base))
    fine.run()
    assert coarse.errors()["l2"] < 1.2 * fine.errors()["l2"]


def test_substepping_switched_off_is_refused_with_the_number_and_the_limit():
    scene = lamb_oseen_scene(nu=0.05, h=0.04, start=0.5, end=0.66, dt=0.08)
    import dataclasses

    scene = dataclasses.replace(scene, diffusion=dataclasses.replace(scene.diffusion,
                                                                     substep=False))
    with pytest.raises(NumericalFailure, match=r"2\.5.*limit 2\.71"):
        Simulation(scene)


def test_core_spreading_grows_sigma_squared_by_2_nu_t():
    import dataclasses

    scene = lamb_oseen_scene(nu=0.02, h=0.05, end=1.5, dt=0.05, remesh=0)
    scene = dataclasses.replace(scene, diffusion=dataclasses.replace(
        scene.diffusion, scheme="core_spreading"))
    sim = Simulation(scene)
    sigma0 = sim.blobs.core_radius.copy()
    circ0 = sim.blobs.circulation.copy()
    sim.run()
    assert np.allclose(sim.blobs.core_radius ** 2, sigma0 ** 2 + 2 * 0.02 * 0.5, rtol=1e-6)
    assert np.array_equal(sim.blobs.circulation, circ0)


def test_sph_below_overlap_075_is_refused_for_its_lattice_drift():
    with pytest.raises(NumericalFailure, match="does not conserve circulation"):
        Simulation(lamb_oseen_scene(overlap=0.5, h=0.05, end=1.5))
    Simulation(lamb_oseen_scene(overlap=0.75, h=0.05, end=1.5))
