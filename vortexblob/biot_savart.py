"""Velocity induced by Gaussian blobs: the volume term of Eq. 38, regularised.

A blob of circulation Gamma_j and core sigma_j induces at x

    u(x) = Gamma_j (1 - exp(-r^2 / 2 sigma_j^2)) / (2 pi r^2) (-dy, dx),  (dx, dy) = x - x_j,

the Biot-Savart law with the same Gaussian core that carries the blob's vorticity,
finite at r = 0 (where it vanishes).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

TWO_PI = 2.0 * math.pi
METHODS = ("direct", "auto")


# Cody-Waite split of ln 2 and the Taylor coefficients of -expm1(-r) = r - r^2/2! + ...
LN2_HI = 6.93147180369123816490e-01
LN2_LO = 1.90821492927058770002e-10
INV_LN2 = 1.44269504088896338700e+00
_C = [-((-1.0) ** n) / math.factorial(n) for n in range(1, 15)]
C1, C2, C3, C4, C5, C6, C7, C8, C9, C10, C11, C12, C13, C14 = _C


@njit(inline="always", cache=True)
def one_minus_exp(a):
    """1 - exp(-a) for a >= 0, to a few ulp, in arithmetic that LLVM vectorises.

    a = k ln 2 + r with |r| <= ln 2 / 2, so 1 - exp(-a) = (1 - 2^-k) + 2^-k (1 - e^-r);
    1 - e^-r by its Taylor polynomial (no cancellation as a -> 0), 2^-k exactly by
    selects on the bits of k. a is clamped at 40, where exp(-a) < 5e-18.
    """
    a = min(a, 40.0)
    k = math.floor(a * INV_LN2 + 0.5)
    r = (a - k * LN2_HI) - k * LN2_LO
    q = C14
    q = q * r + C13
    q = q * r + C12
    q = q * r + C11
    q = q * r + C10
    q = q * r + C9
    q = q * r + C8
    q = q * r + C7
    q = q * r + C6
    q = q * r + C5
    q = q * r + C4
    q = q * r + C3
    q = q * r + C2
    q = q * r + C1
    q = q * r
    ki = int(k)
    p = 1.0
    p *= 0.5 if ki & 1 else 1.0
    p *= 0.25 if ki & 2 else 1.0
    p *= 0.0625 if ki & 4 else 1.0
    p *= 0.00390625 if ki & 8 else 1.0
    p *= 1.52587890625e-05 if ki & 16 else 1.0
    p *= 2.3283064365386963e-10 if ki & 32 else 1.0
    return (1.0 - p) + p * q


@njit(parallel=True, fastmath={"reassoc", "contract"}, cache=True)
def velocity_direct(xs, ys, gamma, half_inv_sigma2, xt, yt, u, v):
    """Eq. 38 volume term at the targets, O(Ns Nt), with a vectorised exponential.

    half_inv_sigma2 = 1 / (2 sigma_j^2). One thread per target, each summing its
    sources in the same (vectorised) order: same result for any thread count.
    """
    inv_two_pi = 1.0 / TWO_PI
    for i in prange(xt.size):
        x = xt[i]
        y = yt[i]
        su = 0.0
        sv = 0.0
        for j in range(xs.size):
            dx = x - xs[j]
            dy = y - ys[j]
            r2 = dx * dx + dy * dy
            f = gamma[j] * one_minus_exp(r2 * half_inv_sigma2[j]) / r2 if r2 > 0.0 else 0.0
            su -= f * dy
            sv += f * dx
        u[i] = su * inv_two_pi
        v[i] = sv * inv_two_pi


@njit(parallel=True, cache=True)
def velocity_plain(xs, ys, gamma, sigma, xt, yt, u, v):
    """The same sum with math.exp: the scalar loop LLVM does not vectorise (a baseline)."""
    inv_two_pi = 1.0 / TWO_PI
    for i in prange(xt.size):
        su = 0.0
        sv = 0.0
        for j in range(xs.size):
            dx = xt[i] - xs[j]
            dy = yt[i] - ys[j]
            r2 = dx * dx + dy * dy
            if r2 > 0.0:
                f = gamma[j] * -math.expm1(-0.5 * r2 / (sigma[j] * sigma[j])) / r2
                su -= f * dy
                sv += f * dx
        u[i] = su * inv_two_pi
        v[i] = sv * inv_two_pi


def velocity_reference(positions, circulation, core_radius, targets=None, chunk=2048):
    """Slow NumPy evaluation of the same sum, for tests and baselines."""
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


def velocity(positions, circulation, core_radius, targets=None, method="auto", tolerance=1e-8):
    """(M, 2) velocity of the blobs at `targets` ((M, 2); None: at the blobs themselves).

    method: "direct" (numba direct sum) or "auto". `tolerance` is the relative accuracy
    asked of an approximate method; the direct sum is exact to round-off.
    """
    if method not in METHODS:
        raise ValueError(f"velocity method must be one of {METHODS}, got {method!r}")
    positions = np.asarray(positions, dtype=np.float64)
    if positions.ndim != 2 or positions.shape[1] != 2:
        raise ValueError(f"positions must have shape (N, 2), got {positions.shape}")
    n = positions.shape[0]
    targets = positions if targets is None else np.asarray(targets, dtype=np.float64)
    if targets.ndim != 2 or targets.shape[1] != 2:
        raise ValueError(f"targets must have shape (M, 2), got {targets.shape}")
    gamma = np.ascontiguousarray(np.broadcast_to(np.asarray(circulation, np.float64), (n,)))
    sigma = np.ascontiguousarray(np.broadcast_to(np.asarray(core_radius, np.float64), (n,)))
    u = np.empty(targets.shape[0])
    v = np.empty(targets.shape[0])
    velocity_direct(np.ascontiguousarray(positions[:, 0]), np.ascontiguousarray(positions[:, 1]),
                    gamma, 0.5 / (sigma * sigma), np.ascontiguousarray(targets[:, 0]),
                    np.ascontiguousarray(targets[:, 1]), u, v)
    return np.column_stack((u, v))
