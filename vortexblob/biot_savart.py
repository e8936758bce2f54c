"""Velocity induced by Gaussian blobs: the volume term of Eq. 38, regularised.

A blob of circulation Gamma_j and core sigma_j induces at x

    u(x) = Gamma_j (1 - exp(-r^2 / 2 sigma_j^2)) / (2 pi r^2) (-dy, dx),  (dx, dy) = x - x_j,

the Biot-Savart law with the same Gaussian core that carries the blob's vorticity,
finite at r = 0 (where it vanishes).
"""

from __future__ import annotations

import math

import numpy as np
from llvmlite import ir
from numba import njit, prange, types
from numba.extending import intrinsic, overload

from . import neighbors

TWO_PI = 2.0 * math.pi
METHODS = ("direct", "fmm", "auto")

#: Blob counts above which method "auto" takes the FMM, by pyfmmlib precision level:
#: the measured crossovers (`vortexblob bench`, 2 cores), where the FMM's time drops below
#: the direct sum's: level 2 between N = 16,005 and 24,017, level 3 between 24,017 and
#: 31,981, level 4 between 31,981 and 64,001 (levels 1 and 5 take their neighbours').
AUTO_CROSSOVER = {1: 20_000, 2: 20_000, 3: 28_000, 4: 48_000, 5: 48_000}

#: pyfmmlib's precision levels iprec and the relative accuracy each asks for.
FMM_LEVELS = ((1, 0.5e-3), (2, 0.5e-6), (3, 0.5e-9), (4, 0.5e-12), (5, 0.5e-15))


# Cody-Waite split of ln 2 and the Taylor coefficients of -expm1(-r) = r - r^2/2! + ...
LN2_HI = 6.93147180369123816490e-01
LN2_LO = 1.90821492927058770002e-10
INV_LN2 = 1.44269504088896338700e+00
_C = [-((-1.0) ** n) / math.factorial(n) for n in range(1, 14)]
C1, C2, C3, C4, C5, C6, C7, C8, C9, C10, C11, C12, C13 = _C


@intrinsic
def _as_float64(typingctx, bits):
    """Reinterpret the bits of an int64 as a float64 (an LLVM bitcast, which vectorises)."""
    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.DoubleType())

    return types.float64(types.int64), codegen


@njit(inline="always", cache=True)
def one_minus_exp(a):
    """1 - exp(-a) for a >= 0, to a few ulp, in arithmetic that LLVM vectorises.

    a = k ln 2 + r with |r| <= ln 2 / 2, so 1 - exp(-a) = (1 - 2^-k) + 2^-k (1 - e^-r);
    1 - e^-r by its Taylor polynomial to r^13 (no cancellation as a -> 0), 2^-k built
    from its exponent bits. a is clamped at 40, where exp(-a) < 5e-18.
    """
    a = min(a, 40.0)
    k = math.floor(a * INV_LN2 + 0.5)
    r = (a - k * LN2_HI) - k * LN2_LO
    q = C13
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
    p = _as_float64((1023 - np.int64(k)) << 52)
    return (1.0 - p) + p * q


@intrinsic
def _as_float32(typingctx, bits):
    """Reinterpret the bits of an int32 as a float32."""
    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.FloatType())

    return types.float32(types.int32), codegen


_C32 = [np.float32(c) for c in _C[:8]]
F1, F2, F3, F4, F5, F6, F7, F8 = _C32
F_INV_LN2 = np.float32(INV_LN2)
F_LN2 = np.float32(math.log(2.0))


@njit(inline="always", cache=True)
def one_minus_exp32(a):
    """1 - exp(-a) in float32 arithmetic: the same reduction, Taylor to r^8, a <= 20."""
    a = min(a, np.float32(20.0))
    k = np.float32(math.floor(a * F_INV_LN2 + np.float32(0.5)))
    r = a - k * F_LN2
    q = F8
    q = q * r + F7
    q = q * r + F6
    q = q * r + F5
    q = q * r + F4
    q = q * r + F3
    q = q * r + F2
    q = q * r + F1
    q = q * r
    p = _as_float32((np.int32(127) - np.int32(k)) << np.int32(23))
    return (np.float32(1.0) - p) + p * q


def one_minus_exp_of(a):
    """1 - exp(-a) in the precision of a: `one_minus_exp` or `one_minus_exp32`."""
    return -math.expm1(-a)


@overload(one_minus_exp_of, inline="always")
def _one_minus_exp_of(a):
    if a == types.float32:
        return lambda a: one_minus_exp32(a)
    return lambda a: one_minus_exp(a)


@njit(parallel=True, fastmath={"reassoc", "contract"}, cache=True)
def velocity_direct(xs, ys, gamma, half_inv_sigma2, xt, yt, u, v):
    """Eq. 38 volume term at the targets, O(Ns Nt), with a vectorised exponential.

    half_inv_sigma2 = 1 / (2 sigma_j^2). One thread per target, each summing its
    sources in the same (vectorised) order: same result for any thread count. float32
    inputs run the pair arithmetic in float32 (sums in float64); their coordinates should
    be relative to a nearby centre, so that close pairs keep their separations.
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
            f = gamma[j] * one_minus_exp_of(r2 * half_inv_sigma2[j]) / r2 if r2 > 0.0 else 0.0
            su -= f * dy
            sv += f * dx
        u[i] = su * inv_two_pi
        v[i] = sv * inv_two_pi


#: The direct sum's far loop treats a pair as a point vortex beyond a = r^2 / 2 sigma^2 =
#: FAR_EXPONENT (exp(-a) < 4.3e-18 there, below round-off), and ramps that weight in
#: linearly from RAMP_START: a pair that the far and near loops, with their own roundings
#: (float32 in the far loop, if asked), see at slightly different a then costs only the
#: ramp's slope times the rounding, 1 / 20 of it, not the whole pair.
FAR_EXPONENT = 40.0
RAMP_START = 20.0


@njit(inline="always", cache=True)
def ramp(a, lo, hi):
    """0 below lo, 1 above hi, linear between."""
    return min(max((a - lo) / (hi - lo), 0.0), 1.0)


@njit(parallel=True, fastmath={"reassoc", "contract"}, cache=True)
def velocity_far(xs, ys, gamma_per_width, half_inv_sigma2, lo, width, xt, yt, u, v):
    """The point-vortex sum Gamma_j g(a) / (2 pi r^2) (-dy, dx), with the ramp
    g = min(max(a - lo, 0), width) / width (lo = RAMP_START, lo + width = FAR_EXPONENT),
    written to u, v: the far part of the direct sum, without an exponential.
    gamma_per_width = Gamma / width; lo and width come in the inputs' precision, so that
    float32 inputs keep the pair arithmetic in float32 (sums in float64)."""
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
            a = r2 * half_inv_sigma2[j]
            f = gamma_per_width[j] * min(a - lo, width) / r2 if a > lo else 0.0 * width
            su -= f * dy
            sv += f * dx
        u[i] = su * inv_two_pi
        v[i] = sv * inv_two_pi


@njit(parallel=True, fastmath={"reassoc", "contract"}, cache=True)
def near_sum(xs, ys, gamma, half_inv_sigma2, a_max, lo, hi, xt, yt, order, start, x0, y0,
             cell_size, nx, ny, u, v):
    """Add Gamma_j (1 - exp(-a) - ramp(a, lo, hi)) / (2 pi r^2) (-dy, dx),
    a = r^2 / 2 sigma_j^2, over the cell-list neighbours with 0 < a <= a_max, to u, v:
    (lo, hi) = (RAMP_START, FAR_EXPONENT) with a_max = FAR_EXPONENT is the near part
    of the direct sum (the rest is `velocity_far`); (-1, 0) with a_max = ln(1 / tolerance)
    the Gaussian correction -exp(-a) of a point-vortex far field (the FMM's)."""
    inv_two_pi = 1.0 / TWO_PI
    hmin = np.inf
    for j in range(xs.size):
        hmin = min(hmin, half_inv_sigma2[j])
    search = np.sqrt(a_max / hmin)
    for i in prange(xt.size):
        x = xt[i]
        y = yt[i]
        su = 0.0
        sv = 0.0
        cx0, cx1, cy0, cy1 = neighbors.cell_range(x, y, search, x0, y0, cell_size, nx, ny)
        for cx in range(cx0, cx1 + 1):
            for cy in range(cy0, cy1 + 1):
                c = cx * ny + cy
                for k in range(start[c], start[c + 1]):
                    j = order[k]
                    dx = x - xs[j]
                    dy = y - ys[j]
                    r2 = dx * dx + dy * dy
                    a = r2 * half_inv_sigma2[j]
                    if r2 > 0.0 and a <= a_max:
                        f = gamma[j] * (one_minus_exp(a) - ramp(a, lo, hi)) / r2
                        su -= f * dy
                        sv += f * dx
        u[i] += su * inv_two_pi
        v[i] += sv * inv_two_pi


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


def fmm_level(tolerance):
    """The coarsest pyfmmlib precision whose accuracy is at or below `tolerance`."""
    for iprec, eps in FMM_LEVELS:
        if eps <= tolerance:
            return iprec
    return FMM_LEVELS[-1][0]


def point_vortex_fmm(positions, circulation, targets, tolerance):
    """Point-vortex velocity sum_j Gamma_j / (2 pi r^2) (-dy, dx) by pyfmmlib's 2D Laplace FMM.

    pyfmmlib returns the field sum_j q_j (x - x_j) / r^2, the gradient of
    sum_j q_j log r (its sign convention), so u = -F_y / 2 pi, v = F_x / 2 pi. With
    targets None it evaluates at the sources, leaving each source's own term out.
    """
    import pyfmmlib

    n = positions.shape[0]
    source = np.ascontiguousarray(positions.T)
    charge = np.asarray(circulation, np.complex128)
    zeros = np.zeros(n, np.complex128)
    at_sources = targets is None
    target = np.zeros((2, 1)) if at_sources else np.ascontiguousarray(targets.T)
    nt = target.shape[1]
    ier, _, fld, _, _, fldtarg, _ = pyfmmlib.lfmm2dparttarg(
        fmm_level(tolerance), source, 1, charge, 0, zeros, np.zeros((2, n)),
        0, 1 if at_sources else 0, 0, nt, target, 0, np.zeros(nt, np.complex128),
        0 if at_sources else 1, np.zeros((2, nt), np.complex128), 0,
        np.zeros((3, nt), np.complex128))
    if ier != 0:
        raise RuntimeError(f"pyfmmlib failed with ier = {ier}")
    field = fld if at_sources else fldtarg
    return -field[1].real / TWO_PI, field[0].real / TWO_PI


def add_near(positions, gamma, sigma, targets, a_max, lo, hi, u, v):
    """`near_sum` over cell lists of the sources sized to its search radius."""
    xs = np.ascontiguousarray(positions[:, 0])
    ys = np.ascontiguousarray(positions[:, 1])
    cells = neighbors.build(xs, ys, float(sigma.max()) * math.sqrt(2.0 * a_max))
    near_sum(xs, ys, gamma, 0.5 / (sigma * sigma), a_max, lo, hi,
             np.ascontiguousarray(targets[:, 0]), np.ascontiguousarray(targets[:, 1]),
             cells.order, cells.start, cells.origin_x, cells.origin_y, cells.cell_size,
             cells.nx, cells.ny, u, v)


#: The direct sum is split into far (no exponential) and near parts when the near disc
#: r <= sqrt(2 FAR_EXPONENT) sigma covers less than this fraction of the blobs' box:
#: measured on 2 cores, the split is 1.10x faster at a fraction of 0.051, 1.42x at 0.025,
#: 1.89x at 0.0063, and 1.22x slower at 0.10 (the cell-list pass does not pay).
SPLIT_BELOW = 0.05


def near_fraction(positions, sigma):
    """Area of the near disc over the area of the sources' bounding box (at most 1)."""
    if positions.shape[0] < 2:
        return 1.0
    span = positions.max(axis=0) - positions.min(axis=0)
    box = max(float(span[0]) * float(span[1]), float(span.max()) ** 2 * 1e-6, 1e-300)
    return min(1.0, math.pi * 2.0 * FAR_EXPONENT * float(sigma.max()) ** 2 / box)


def velocity_fmm(positions, gamma, sigma, targets, tolerance):
    """Regularised velocity = point-vortex far field (FMM) + Gaussian near correction."""
    u, v = point_vortex_fmm(positions, gamma, targets, tolerance)
    u = np.ascontiguousarray(u)
    v = np.ascontiguousarray(v)
    tgt = positions if targets is None else targets
    add_near(positions, gamma, sigma, tgt, math.log(1.0 / tolerance), -1.0, 0.0, u, v)
    # A target on a source (or two coincident blobs) makes the point-vortex sum
    # singular there: those few points are summed directly.
    bad = np.flatnonzero(~(np.isfinite(u) & np.isfinite(v)))
    if bad.size:
        ub = np.empty(bad.size)
        vb = np.empty(bad.size)
        velocity_direct(np.ascontiguousarray(positions[:, 0]),
                        np.ascontiguousarray(positions[:, 1]), gamma, 0.5 / (sigma * sigma),
                        np.ascontiguousarray(tgt[bad, 0]), np.ascontiguousarray(tgt[bad, 1]),
                        ub, vb)
        u[bad], v[bad] = ub, vb
    return np.column_stack((u, v))


def choose_method(method, n_sources, tolerance=1e-8):
    """The method `auto` stands for at this blob count and tolerance."""
    if method == "auto":
        return "fmm" if n_sources > AUTO_CROSSOVER[fmm_level(tolerance)] else "direct"
    return method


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


PRECISIONS = ("float64", "float32")


def _direct(positions, gamma, sigma, targets, precision, split=True):
    """The direct sum, split into `velocity_far` and the exact near part where the near
    disc is a small part of the blob set, one loop otherwise. In float32 the coordinates
    are taken about the blobs' mean (so that close pairs keep their separations) and the
    pair arithmetic of the far loop or the one loop runs in float32, sums in float64; the
    near part stays in float64."""
    u = np.empty(targets.shape[0])
    v = np.empty(targets.shape[0])
    half_inv = 0.5 / (sigma * sigma)
    if precision == "float32":
        center = positions.mean(axis=0) if positions.shape[0] else np.zeros(2)
        cast = lambda a: np.ascontiguousarray(a, dtype=np.float32)  # noqa: E731
        p = positions - center
        t = targets - center
    else:
        cast = np.ascontiguousarray
        p, t = positions, targets
    args = (cast(p[:, 0]), cast(p[:, 1]), cast(gamma), cast(half_inv), cast(t[:, 0]),
            cast(t[:, 1]), u, v)
    if split and near_fraction(positions, sigma) < SPLIT_BELOW:
        kind = np.float32 if precision == "float32" else np.float64
        width = FAR_EXPONENT - RAMP_START
        velocity_far(args[0], args[1], cast(gamma / width), args[3], kind(RAMP_START),
                     kind(width), *args[4:])
        add_near(positions, gamma, sigma, targets, FAR_EXPONENT, RAMP_START, FAR_EXPONENT,
                 u, v)
    else:
        velocity_direct(*args)
    return np.column_stack((u, v))


def velocity(positions, circulation, core_radius, targets=None, method="auto", tolerance=1e-8,
             precision="float64"):
    """(M, 2) velocity of the blobs at `targets` ((M, 2); None: at the blobs themselves).

    method: "direct" (numba direct sum, exact to round-off), "fmm" (pyfmmlib far field
    plus near correction, relative accuracy `tolerance`) or "auto" (the FMM above
    the measured crossover, AUTO_CROSSOVER). precision "float32" runs the direct sum in
    float32 storage and pair arithmetic with float64 sums (relative error about 1e-7).
    """
    if method not in METHODS:
        raise ValueError(f"velocity method must be one of {METHODS}, got {method!r}")
    if precision not in PRECISIONS:
        raise ValueError(f"precision must be one of {PRECISIONS}, got {precision!r}")
    positions = np.asarray(positions, dtype=np.float64)
    if positions.ndim != 2 or positions.shape[1] != 2:
        raise ValueError(f"positions must have shape (N, 2), got {positions.shape}")
    n = positions.shape[0]
    targets = positions if targets is None else np.asarray(targets, dtype=np.float64)
    if targets.ndim != 2 or targets.shape[1] != 2:
        raise ValueError(f"targets must have shape (M, 2), got {targets.shape}")
    gamma = np.ascontiguousarray(np.broadcast_to(np.asarray(circulation, np.float64), (n,)))
    sigma = np.ascontiguousarray(np.broadcast_to(np.asarray(core_radius, np.float64), (n,)))
    if choose_method(method, n, tolerance) == "fmm" and n > 1:
        if not 0.0 < tolerance < 1.0:
            raise ValueError(f"tolerance must be in (0, 1), got {tolerance}")
        return velocity_fmm(positions, gamma, sigma, None if targets is positions else targets,
                            tolerance)
    return _direct(positions, gamma, sigma, targets, precision)
