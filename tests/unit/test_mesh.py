"""The lattice (mesh) velocity against the direct sum."""

import numpy as np
import pytest

from vortexblob import biot_savart, mesh


def patches(n, h):
    """Blobs of core h on an n x n lattice carrying two Gaussian patches."""
    i, j = np.meshgrid(np.arange(n) - n // 3, np.arange(n) - n // 2, indexing="ij")
    p = np.column_stack((i.ravel(), j.ravel())) * h
    g = (np.exp(-((p - [0.3, 0.1]) ** 2).sum(1) / 0.05)
         + 0.2 * np.exp(-((p - [-0.1, 0.3]) ** 2).sum(1) / 0.01)) * h * h
    return p, g, np.full(p.shape[0], h)


def relative(u, ref):
    return np.abs(u - ref).max() / np.abs(ref).max()


def test_on_the_lattice_the_convolution_is_the_direct_sum_to_round_off():
    h = 0.02
    p, g, s = patches(60, h)
    ref = biot_savart.velocity(p, g, s, method="direct")
    assert relative(biot_savart.velocity(p, g, s, method="mesh", spacing=h), ref) < 1e-12
    # a lattice with holes and an odd shape is still a lattice
    keep = np.abs(g) > 1e-3 * np.abs(g).max()
    ref = biot_savart.velocity(p[keep], g[keep], s[keep], method="direct")
    u = biot_savart.velocity(p[keep], g[keep], s[keep], method="mesh", spacing=h)
    assert relative(u, ref) < 1e-12


@pytest.mark.parametrize("tolerance", [1e-3, 1e-4, 1e-6, 1e-8, 1e-10, 1e-12])
def test_off_the_lattice_the_split_meets_the_tolerance(rng, tolerance):
    h = 0.02
    p, g, s = patches(60, h)
    moved = p + rng.uniform(-0.5, 0.5, p.shape) * h
    targets = rng.uniform(-1.0, 1.5, (300, 2))
    for t in (None, targets):
        ref = biot_savart.velocity(moved, g, s, t, method="direct")
        u = biot_savart.velocity(moved, g, s, t, method="mesh", spacing=h, tolerance=tolerance)
        assert relative(u, ref) < tolerance


def test_mesh_refuses_what_it_cannot_do():
    h = 0.02
    p, g, s = patches(20, h)
    with pytest.raises(ValueError, match="spacing"):
        biot_savart.velocity(p, g, s, method="mesh")
    with pytest.raises(ValueError, match="one core radius"):
        biot_savart.velocity(p, g, s * np.linspace(1.0, 1.1, s.size), method="mesh", spacing=h)
    with pytest.raises(ValueError, match="reaches a tolerance"):
        biot_savart.velocity(p + 0.1 * h, g, s, method="mesh", spacing=h, tolerance=1e-15)
    assert biot_savart.velocity(p[:0], g[:0], s[:0], method="mesh", spacing=h).shape == (0, 2)


def test_the_polynomial_interpolation_meets_its_own_table(rng):
    h = 0.02
    p, g, s = patches(60, h)
    moved = p + rng.uniform(-0.5, 0.5, p.shape) * h
    ref = biot_savart.velocity(moved, g, s, method="direct")
    for tolerance, ratio in mesh.SPLIT["lambda42"]:
        u = mesh.split_velocity(moved, g, h, moved, h, ratio * h, np.log(1.0 / tolerance),
                                "lambda42")
        assert relative(u, ref) < tolerance


def test_the_kernel_transform_is_kept_per_shape():
    mesh.kernel_transform.cache_clear()
    h = 0.02
    p, g, s = patches(30, h)
    for _ in range(3):
        biot_savart.velocity(p, g, s, method="mesh", spacing=h)
    info = mesh.kernel_transform.cache_info()
    assert info.misses == 1 and info.hits == 2
