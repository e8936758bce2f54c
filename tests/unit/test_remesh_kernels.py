"""The remeshing kernels: interpolation, moments, and the order of one remesh."""

import math

import numpy as np
import pytest

from vortexblob import remesh
from vortexblob.initial import gaussian_vorticity

#: name -> (the highest moment sum_n (x - n)^k W(x - n) that vanishes, measured order)
EXPECTED = {"m4p": (2, 2.0), "lambda42": (4, 4.0)}


def weights(name, s):
    out = np.empty(s.size)
    kid, reach = remesh.KERNELS[name]
    grid = np.zeros((2 * reach + 8, 1))
    for k, value in enumerate(s):
        # the weight a node at distance `value` gets: gather a unit spike
        grid[:] = 0.0
        grid[reach + 4, 0] = 1.0
        out[k] = remesh.interpolate(grid, -(reach + 4), 0, [[value, 0.0]], 1.0, name)[0]
    return out


@pytest.mark.parametrize("name", sorted(remesh.KERNELS))
def test_kernels_interpolate_and_keep_their_moments(name):
    kid, reach = remesh.KERNELS[name]
    assert weights(name, np.arange(-reach, reach + 1.0)) == pytest.approx(
        [1.0 if n == 0 else 0.0 for n in range(-reach, reach + 1)], abs=1e-14)
    x = np.linspace(0.0, 1.0, 9)
    n = np.arange(-reach - 1, reach + 3, dtype=float)
    top, _ = EXPECTED[name]
    for k in range(top + 2):
        moments = np.array([((xx - n) ** k * weights(name, xx - n)).sum() for xx in x])
        target = 1.0 if k == 0 else 0.0
        if k <= top:
            # round-off: the outer pieces cancel terms of size 10 to 100 at |x - n| ~ 3
            assert np.abs(moments - target).max() < 1e-13 * 3.0 ** k, (name, k)
        else:
            assert np.abs(moments - target).max() > 1e-3, (name, k)


@pytest.mark.parametrize("name", sorted(remesh.KERNELS))
def test_one_remesh_of_a_shifted_gaussian_converges_at_the_kernel_order(name):
    """Omega_j = omega(x_j + d) h^2 on the lattice, displaced by d = (0.3 h, 0.17 h) and
    remeshed: the error of the new lattice values against omega there falls like h^order."""
    errors, spacings = [], (0.04, 0.02, 0.01)
    for h in spacings:
        k = np.arange(-int(1.2 / h), int(1.2 / h) + 1)
        ii, jj = np.meshgrid(k, k, indexing="ij")
        lattice = np.column_stack((ii.ravel() * h, jj.ravel() * h))
        moved = lattice + np.array([0.3, 0.17]) * h
        omega = gaussian_vorticity(moved, 1.0, (0.0, 0.0), 0.04)
        new_p, new_c = remesh.remesh(moved, omega * h * h, h, kernel=name)
        exact = gaussian_vorticity(new_p, 1.0, (0.0, 0.0), 0.04)
        errors.append(math.sqrt(((new_c / (h * h) - exact) ** 2).sum() / (exact ** 2).sum()))
    order = np.polyfit(np.log(spacings), np.log(errors), 1)[0]
    assert order > EXPECTED[name][1] - 0.1, (errors, order)


def test_interpolate_reproduces_cubics_with_lambda42_and_quadratics_with_m4p(rng):
    h = 0.1
    k = np.arange(-20, 21)
    ii, jj = np.meshgrid(k, k, indexing="ij")
    for name, degree in (("m4p", 2), ("lambda42", 3)):
        grid = (ii * h) ** degree + 0.5 * (jj * h) ** degree
        points = rng.uniform(-1.0, 1.0, (200, 2))
        got = remesh.interpolate(grid, -20, -20, points, h, name)
        assert got == pytest.approx(points[:, 0] ** degree + 0.5 * points[:, 1] ** degree,
                                    abs=1e-12)


@pytest.mark.parametrize("kernel", ["m4p", "lambda42"])
@pytest.mark.parametrize("threshold", [1e-10, 1e-6, 1e-3])
def test_population_control_keeps_circulation_and_linear_impulse(kernel, threshold):
    """Dropping the blobs below threshold x peak moves their circulation and first moments
    onto the kept blobs: both exact to round-off (1e-13 of sum |Omega| times the extent),
    while the blob count falls."""
    rng = np.random.default_rng(1)
    p = rng.normal(size=(4000, 2)) * 0.3 + np.array([3.0, -2.0])
    g = np.exp(-((p - [3.0, -2.0]) ** 2).sum(axis=1) / 0.05) * rng.uniform(0.5, 1.5, 4000)
    q, c = remesh.remesh(p, g, 0.02, threshold, kernel)
    _, everything = remesh.remesh(p, g, 0.02, 0.0, kernel)
    assert c.size < everything.size
    scale = np.abs(g).sum() * 4.0
    assert abs(c.sum() - g.sum()) < 1e-13 * scale
    assert abs(c @ q[:, 0] - g @ p[:, 0]) < 1e-13 * scale
    assert abs(c @ q[:, 1] - g @ p[:, 1]) < 1e-13 * scale
