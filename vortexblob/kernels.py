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
C1_POLY = 4
C1_COS = 5

#: A pair within this fraction of the support h from its edge counts as outside (the
#: kernel's right-hand limit, 0): where w' or w'' jumps at r = h (the C1 Gaussians, MPS),
#: lattice neighbours at exactly r = h then count the same whatever the rounding of their
#: positions.
SUPPORT_EDGE = 1e-9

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
def c1_shape(kernel, q, ratio):
    """(f, f', f'') in q = r / h of the C1 Gaussians of Eq. 90, gamma = h / ratio:
    f = g(q) exp(-b q^2), b = ratio^2 / 2, with g = (1 - q^2)^2 (90a) or cos^2(pi q / 2)
    (90b); the product rule on g and E = exp(-b q^2) gives Eq. 92."""
    b = 0.5 * ratio * ratio
    e = math.exp(-b * q * q)
    e1 = -2.0 * b * q
    e2 = 4.0 * b * b * q * q - 2.0 * b
    if kernel == C1_POLY:
        s = 1.0 - q * q
        g, g1, g2 = s * s, -4.0 * q * s, 12.0 * q * q - 4.0
    else:
        c = math.cos(math.pi * q)
        g, g1, g2 = 0.5 * (1.0 + c), -0.5 * math.pi * math.sin(math.pi * q), \
            -0.5 * math.pi * math.pi * c
    return g * e, (g1 + g * e1) * e, (g2 + 2.0 * g1 * e1 + g * e2) * e


@njit(inline="always", cache=True)
def compact_norm(kernel, h, dim):
    """The factor that makes a compact kernel integrate to one (MPS: 1, unnormalised)."""
    if kernel == LUCY:
        return 5.0 / (4.0 * h) if dim == 1 else 5.0 / (math.pi * h * h)
    if kernel == OPTIMAL:
        return 4.0 / (3.0 * h) if dim == 1 else 40.0 / (7.0 * math.pi * h * h)
    return 1.0


@njit(inline="always", cache=True)
def evaluate(kernel, r, gamma, dim, ratio, scale):
    """(w, w', w'', w'' + (d - 1) w' / r) at distance r for the kernel id `kernel`, with
    smoothing length gamma (Gaussian: gamma of Eq. 59; compact kernels: support h).

    `ratio` and `scale` serve the C1 Gaussians of Eq. 90 only: ratio = h / gamma, and
    scale = alpha h^d, their normalisation (Eq. 91) for the dimension `dim`
    (`Kernel.params(dim)` gives both; the other kernels ignore them).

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
    if q >= 1.0 - SUPPORT_EDGE:
        return 0.0, 0.0, 0.0, 0.0
    if kernel == C1_POLY or kernel == C1_COS:
        c = scale / gamma ** dim
        f, f1, f2 = c1_shape(kernel, q, ratio)
    else:
        c = compact_norm(kernel, gamma, dim)
        f, f1, f2 = compact_shape(kernel, q)
    w = c * f
    dw = c * f1 / gamma
    d2w = c * f2 / (gamma * gamma)
    if r > 0.0:
        lap = d2w + (dim - 1) * dw / r
    elif kernel != MPS:  # smooth at 0: f'(q) / q -> f''(0)
        lap = dim * d2w
    else:
        lap = math.inf
    return w, dw, d2w, lap


@njit(cache=True)
def _evaluate_many(kernel, r, gamma, dim, ratio, scale, out):
    for i in range(r.size):
        w, dw, d2w, lap = evaluate(kernel, r[i], gamma[i], dim, ratio, scale)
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
    #: h / gamma of the C1 Gaussians (Eq. 90); 0 for the other kernels.
    ratio: float = 0.0
    #: alpha h^d of Eq. 91 in 1D and 2D (the C1 Gaussians); 1 for the other kernels.
    scales: tuple = (1.0, 1.0)

    def params(self, dim: int) -> tuple:
        """(ratio, scale) as `evaluate` takes them in dimension `dim`."""
        return float(self.ratio), float(self.scales[int(dim) - 1])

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
        _evaluate_many(self.kernel_id, r, gamma, int(dim), *self.params(dim), out)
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


C1_FORMS = {"poly": C1_POLY, "cos": C1_COS}

#: h / gamma of the registered C1 Gaussians: Section 7 finds h >= 4 dx enough at gamma = dx.
DEFAULT_C1_RATIO = 4.0


def _c1_profile(kernel_id, ratio):
    def profile(q):
        q = np.asarray(q, float)
        e = np.exp(-0.5 * ratio * ratio * q * q)
        g = (1.0 - q * q) ** 2 if kernel_id == C1_POLY else np.cos(0.5 * np.pi * q) ** 2
        return g * e
    return profile


def gaussian_c1(form: str = "poly", ratio: float = DEFAULT_C1_RATIO) -> Kernel:
    """The C1 Gaussian of finite support of Eq. 90 (form "poly": 90a, "cos": 90b) with
    gamma = h / ratio; alpha by quadrature (Eq. 91) in 1D and in 2D."""
    from scipy import integrate

    if form not in C1_FORMS:
        raise ValueError(f"form must be one of {sorted(C1_FORMS)}, got {form!r}")
    if not ratio > 0 or not math.isfinite(ratio):
        raise ValueError(f"ratio h / gamma must be a positive number, got {ratio!r}")
    kernel_id = C1_FORMS[form]
    f = _c1_profile(kernel_id, ratio)
    one_d = 2.0 * integrate.quad(f, 0.0, 1.0, epsabs=0.0, epsrel=1e-13, limit=200)[0]
    two_d = 2.0 * math.pi * integrate.quad(lambda q: q * f(q), 0.0, 1.0, epsabs=0.0,
                                           epsrel=1e-13, limit=200)[0]
    return Kernel(f"gaussian_c1_{form}", kernel_id, compact=True, ratio=float(ratio),
                  scales=(1.0 / one_d, 1.0 / two_d),
                  description=f"C1 Gaussian of Eq. 90{'a' if form == 'poly' else 'b'}, "
                              f"support h, gamma = h / {ratio:g}")


KERNELS["gaussian_c1_poly"] = gaussian_c1("poly")
KERNELS["gaussian_c1_cos"] = gaussian_c1("cos")


def get(name: str) -> Kernel:
    """The registered kernel called `name`."""
    return KERNELS.get(name)
