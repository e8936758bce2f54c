"""The velocity sums a user would write without vortexblob's kernels, kept as the
baselines `vortexblob bench` measures the kernels against: the scalar `math.exp`
loop (which LLVM does not vectorise) and chunked NumPy."""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

TWO_PI = 2.0 * math.pi


@njit(parallel=True, cache=True)
def velocity_plain(xs, ys, gamma, sigma, xt, yt, u, v, use_expm1=False):
    """The same sum around math.exp (or math.expm1): the scalar loops LLVM does not
    vectorise, kept as baselines."""
    inv_two_pi = 1.0 / TWO_PI
    for i in prange(xt.size):
        su = 0.0
        sv = 0.0
        for j in range(xs.size):
            dx = xt[i] - xs[j]
            dy = yt[i] - ys[j]
            r2 = dx * dx + dy * dy
            if r2 > 0.0:
                a = 0.5 * r2 / (sigma[j] * sigma[j])
                num = -math.expm1(-a) if use_expm1 else 1.0 - math.exp(-a)
                f = gamma[j] * num / r2
                su -= f * dy
                sv += f * dx
        u[i] = su * inv_two_pi
        v[i] = sv * inv_two_pi


def velocity_numpy(positions, circulation, core_radius, chunk=512):
    """The sum at the blobs in chunked, vectorised NumPy: the baseline a NumPy user writes."""
    xs, ys = positions[:, 0], positions[:, 1]
    gamma = np.asarray(circulation, float) / TWO_PI
    half_inv = 0.5 / np.asarray(core_radius, float) ** 2
    out = np.empty((xs.size, 2))
    for lo in range(0, xs.size, chunk):
        dx = xs[lo:lo + chunk, None] - xs[None, :]
        dy = ys[lo:lo + chunk, None] - ys[None, :]
        r2 = dx * dx + dy * dy
        f = -np.expm1(-r2 * half_inv)
        np.divide(f, r2, out=f, where=r2 > 0.0)
        f *= gamma
        out[lo:lo + chunk, 0] = -np.einsum("ij,ij->i", f, dy)
        out[lo:lo + chunk, 1] = np.einsum("ij,ij->i", f, dx)
    return out
