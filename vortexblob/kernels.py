"""Smoothing kernels w(r; gamma) with w' and w'', normalised in 1D and 2D.

A kernel is addressed inside numba code by an integer id, so that the operator
loops stay free of Python objects; `get(name)` returns the `Kernel` record that
carries the id, its support and vectorised NumPy evaluations for users and tests.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from .registry import Registry

GAUSSIAN = 0
LUCY = 1
OPTIMAL = 2
MPS = 3

#: Relative size below which a truncated kernel is treated as zero.
DEFAULT_CUTOFF = 1e-12


@njit(inline="always", cache=True)
def gaussian_norm(gamma, dim):
    """(2 pi gamma^2)^(-d/2): the factor that makes Eq. 59 integrate to one in d dimensions."""
    if dim == 1:
        return 1.0 / (math.sqrt(2.0 * math.pi) * gamma)
    return 1.0 / (2.0 * math.pi * gamma * gamma)


@njit(inline="always", cache=True)
def compact_shape(kernel, q):
    """(f, f', f'') of a compact kernel's shape in q = r / h on 0 <= q < 1 (Table 3)."""
    if kernel == LUCY:  # (1 + 3q)(1 - q)^3 = 1 - 6 q^2 + 8 q^3 - 3 q^4
        return (1.0 - 6.0 * q * q + 8.0 * q ** 3 - 3.0 * q ** 4, -12.0 * q * (1.0 - q) ** 2,
                -12.0 * (1.0 - q) * (1.0 - 3.0 * q))
    if kernel == OPTIMAL:  # the cubic spline of Table 3 (SPH2)
        if q < 0.5:
            return 1.0 - 6.0 * q * q + 6.0 * q ** 3, -12.0 * q + 18.0 * q * q, -12.0 + 36.0 * q
        return 2.0 * (1.0 - q) ** 3, -6.0 * (1.0 - q) ** 2, 12.0 * (1.0 - q)
    # MPS, h / r - 1 (singular at r = 0; the MPS sums leave j = i out)
    if q * q * q == 0.0:
        return math.inf, -math.inf, math.inf
    return 1.0 / q - 1.0, -1.0 / (q * q), 2.0 / (q * q * q)


@njit(inline="always", cache=True)
def compact_norm(kernel, h, dim):
    """The factor that makes a compact kernel integrate to one (MPS: 1, unnormalised)."""
    if kernel == LUCY:
        return 5.0 / (4.0 * h) if dim == 1 else 5.0 / (math.pi * h * h)
    if kernel == OPTIMAL:
        return 4.0 / (3.0 * h) if dim == 1 else 40.0 / (7.0 * math.pi * h * h)
    return 1.0


@njit(inline="always", cache=True)
def evaluate(kernel, r, gamma, dim):
    """(w, w', w'', w'' + (d - 1) w' / r) at distance r for the kernel id `kernel`, with
    smoothing length gamma (Gaussian: gamma of Eq. 59; compact kernels: support h).

    The last entry is the radial Laplacian of Eq. 30 / Eq. 26 (trace of Eq. 25);
    it is finite at r = 0 for the smooth kernels, where it equals d w''(0).
    """
    if kernel == GAUSSIAN:  # Eq. 59: w = c exp(-r^2 / 2 gamma^2)
        inv2 = 1.0 / (gamma * gamma)
        w = gaussian_norm(gamma, dim) * math.exp(-0.5 * r * r * inv2)
        dw = -r * inv2 * w
        d2w = (r * r * inv2 - 1.0) * inv2 * w
        lap = (r * r * inv2 - dim) * inv2 * w
        return w, dw, d2w, lap
    q = r / gamma
    if q >= 1.0:
        return 0.0, 0.0, 0.0, 0.0
    c = compact_norm(kernel, gamma, dim)
    f, f1, f2 = compact_shape(kernel, q)
    w = c * f
    dw = c * f1 / gamma
    d2w = c * f2 / (gamma * gamma)
    if r > 0.0:
        lap = d2w + (dim - 1) * dw / r
    elif kernel == LUCY or kernel == OPTIMAL:  # f'(q) / q -> -12 as q -> 0
        lap = d2w - (dim - 1) * 12.0 * c / (gamma * gamma)
    else:
        lap = math.inf
    return w, dw, d2w, lap


@njit(cache=True)
def _evaluate_many(kernel, r, gamma, dim, out):
    for i in range(r.size):
        w, dw, d2w, lap = evaluate(kernel, r[i], gamma[i], dim)
        out[0, i] = w
        out[1, i] = dw
        out[2, i] = d2w
        out[3, i] = lap


@dataclass(frozen=True)
class Kernel:
    """A radial weight w(r; gamma) of the paper (Eq. 59, Table 3).

    `radius(cutoff)` is the distance, in units of the smoothing length, beyond which
    |w| and its derivatives are below `cutoff` times their peak (compact kernels: 1).
    """

    name: str
    kernel_id: int
    compact: bool
    description: str
    normalised: bool = True

    def radius(self, cutoff: float = DEFAULT_CUTOFF) -> float:
        if self.compact:
            return 1.0
        # exp(-q^2/2) q^2 < cutoff once q > sqrt(-2 ln cutoff) + a margin for the q^2 of w''.
        q = math.sqrt(-2.0 * math.log(cutoff))
        return math.sqrt(q * q + 6.0 * math.log(q))

    def _table(self, r, gamma, dim):
        r = np.asarray(r, dtype=float)
        shape = r.shape
        r = np.ascontiguousarray(r.ravel())
        gamma = np.ascontiguousarray(np.broadcast_to(np.asarray(gamma, float), shape).ravel())
        out = np.empty((4, r.size))
        _evaluate_many(self.kernel_id, r, gamma, int(dim), out)
        return out.reshape((4,) + shape)

    def w(self, r, gamma, dim=2):
        """w(r; gamma), normalised so that its integral over R^dim is one."""
        return self._table(r, gamma, dim)[0]

    def dw(self, r, gamma, dim=2):
        """dw/dr."""
        return self._table(r, gamma, dim)[1]

    def d2w(self, r, gamma, dim=2):
        """d^2 w / dr^2."""
        return self._table(r, gamma, dim)[2]

    def laplacian(self, r, gamma, dim=2):
        """w'' + (d - 1) w' / r, the Laplacian of w(|x|) in dim dimensions."""
        return self._table(r, gamma, dim)[3]


KERNELS = Registry("kernel")
KERNELS["gaussian"] = Kernel(
    "gaussian", GAUSSIAN, compact=False,
    description="Gaussian of Eq. 59, exp(-r^2 / 2 gamma^2) / (2 pi gamma^2)^(d/2)",
)


KERNELS["lucy"] = Kernel("lucy", LUCY, compact=True,
                         description="Lucy (1977), SPH1 of Table 3, support h")
KERNELS["optimal"] = Kernel("optimal", OPTIMAL, compact=True,
                            description="the cubic spline of Table 3 (SPH2), support h")
KERNELS["mps"] = Kernel("mps", MPS, compact=True, normalised=False,
                        description="MPS weight h / r - 1 of Table 3, unnormalised")


def get(name: str) -> Kernel:
    """The registered kernel called `name`."""
    return KERNELS.get(name)
