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

#: Relative size below which a truncated kernel is treated as zero.
DEFAULT_CUTOFF = 1e-12


@njit(inline="always", cache=True)
def gaussian_norm(gamma, dim):
    """(2 pi gamma^2)^(-d/2): the factor that makes Eq. 59 integrate to one in d dimensions."""
    if dim == 1:
        return 1.0 / (math.sqrt(2.0 * math.pi) * gamma)
    return 1.0 / (2.0 * math.pi * gamma * gamma)


@njit(inline="always", cache=True)
def evaluate(kernel, r, gamma, dim):
    """(w, w', w'', w'' + (d - 1) w' / r) at distance r for the kernel id `kernel`.

    The last entry is the radial Laplacian of Eq. 30 / Eq. 26 (trace of Eq. 25);
    it is finite at r = 0, where it equals d w''(0).
    """
    # Gaussian, Eq. 59: w = c exp(-r^2 / 2 gamma^2).
    inv2 = 1.0 / (gamma * gamma)
    w = gaussian_norm(gamma, dim) * math.exp(-0.5 * r * r * inv2)
    dw = -r * inv2 * w
    d2w = (r * r * inv2 - 1.0) * inv2 * w
    lap = (r * r * inv2 - dim) * inv2 * w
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


def get(name: str) -> Kernel:
    """The registered kernel called `name`."""
    return KERNELS.get(name)
