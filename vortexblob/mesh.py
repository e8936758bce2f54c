"""Particle-mesh velocity: the regularised Biot-Savart sum as a lattice convolution.

Blobs on the lattice x = h (i, j) induce at the nodes a discrete convolution of the
node circulations with the kernel K_sigma sampled at lattice offsets; a zero-padded
real FFT evaluates it exactly in free space (Hockney & Eastwood, Computer Simulation
Using Particles, 1988, ch. 6). The kernel's transform is computed once per (padded
shape, spacing, core) and kept.

Blobs off the nodes (Runge-Kutta stages, steps between remeshes) and targets anywhere
split the kernel, K_sigma = K_f + (K_sigma - K_f), with K_f of a wider core sigma_f:
the smooth part goes through the lattice (circulations scattered with a remeshing
kernel, convolved, the velocity interpolated back with the same kernel), the
short-range remainder is summed over cell-list neighbours within
r = sigma_f sqrt(2 ln(1 / tolerance)). sigma_f / h is chosen from the tolerance by
the table SPLIT (measured by scripts/mesh_accuracy.py).
"""

from __future__ import annotations

import functools
import math

import numpy as np
import scipy.fft
from numba import njit, prange

from . import neighbors, remesh
from .fastexp import one_minus_exp

TWO_PI = 2.0 * math.pi

#: (tolerance, sigma_f / h): for each tolerance the smallest sigma_f whose measured
#: relative error max |u - u_direct| / max |u_direct| is at most half the tolerance, blobs
#: of sigma = h displaced by up to 0.5 h, Lambda_4,2 interpolation (measured by
#: scripts/mesh_accuracy.py: 4.4e-5 at 2 h, 6.0e-6 at 3 h, 4.5e-7 at 5 h, 5.9e-8 at 8 h).
SPLIT = ((1e-4, 2.0), (1e-5, 3.0), (1e-6, 5.0), (1e-7, 8.0))
#: Off the lattice the split reaches no smaller tolerance than this.
FINEST = SPLIT[-1][0]
#: Positions within this many spacings of a node count as on the lattice.
ON_LATTICE = 1e-9
#: The interpolation kernel of the smooth part.
INTERPOLATION = "lambda42"


def split_core(tolerance: float) -> float:
    """sigma_f / h for `tolerance` (the SPLIT row at or below it)."""
    for tol, ratio in SPLIT:
        if tolerance >= tol:
            return ratio
    raise ValueError(f"velocity method 'mesh' reaches a tolerance of {FINEST:g} off the lattice "
                     f"(asked: {tolerance:g}); use a larger velocity.tolerance, or 'fmm' or "
                     "'direct'")


def on_lattice(points, spacing) -> bool:
    f = np.asarray(points) / spacing
    return bool(np.all(np.abs(f - np.round(f)) <= ON_LATTICE))


@functools.lru_cache(maxsize=8)
def kernel_transform(shape, spacing, core):
    """rfft2 of (K_x, K_y) of core `core` sampled at the lattice offsets of a padded
    (P, Q) grid: offset i for i <= P / 2, i - P above (circular indexing)."""
    p, q = shape
    di = np.arange(p, dtype=float)
    dj = np.arange(q, dtype=float)
    di[di > p // 2] -= p
    dj[dj > q // 2] -= q
    dx = (di * spacing)[:, None]
    dy = (dj * spacing)[None, :]
    r2 = dx * dx + dy * dy
    with np.errstate(invalid="ignore", divide="ignore"):
        f = np.where(r2 > 0.0, -np.expm1(-r2 / (2.0 * core * core)) / (TWO_PI * r2), 0.0)
    workers = _workers()
    return (scipy.fft.rfft2(-dy * f, workers=workers),
            scipy.fft.rfft2(dx * f, workers=workers))


def _workers():
    import numba

    return numba.get_num_threads()


def convolve(grid, spacing, core):
    """(u, v) at every node of `grid` (node circulations): the free-space lattice sum."""
    nx, ny = grid.shape
    shape = (scipy.fft.next_fast_len(2 * nx - 1, real=True),
             scipy.fft.next_fast_len(2 * ny - 1, real=True))
    kx, ky = kernel_transform(shape, float(spacing), float(core))
    workers = _workers()
    g = scipy.fft.rfft2(grid, s=shape, workers=workers)
    u = scipy.fft.irfft2(g * kx, s=shape, workers=workers)[:nx, :ny]
    v = scipy.fft.irfft2(g * ky, s=shape, workers=workers)[:nx, :ny]
    return u, v


@njit(inline="always", cache=True)
def _remainder_block(acc, order, k0, k1, data):
    xs, ys, gamma, half_inv_sigma2, ratio, a_max, x, y = data
    su, sv = acc
    for k in range(k0, k1):
        j = order[k]
        dx = x - xs[j]
        dy = y - ys[j]
        r2 = dx * dx + dy * dy
        a = r2 * half_inv_sigma2
        if r2 > 0.0 and a * ratio <= a_max:
            f = gamma[j] * (one_minus_exp(a) - one_minus_exp(a * ratio)) / r2
            su -= f * dy
            sv += f * dx
    return su, sv


@njit(parallel=True, fastmath={"reassoc", "contract"}, cache=True)
def remainder_sum(xs, ys, gamma, half_inv_sigma2, ratio, a_max, xt, yt, cells, u, v):
    """Add sum_j Gamma_j [K_sigma - K_f](x - x_j) over the neighbours with
    r^2 / 2 sigma_f^2 <= a_max to u, v; half_inv_sigma2 = 1 / 2 sigma^2,
    ratio = sigma^2 / sigma_f^2."""
    inv_two_pi = 1.0 / TWO_PI
    search = np.sqrt(a_max / (half_inv_sigma2 * ratio))
    for i in prange(xt.size):
        su, sv = neighbors.gather(cells, xt[i], yt[i], search, _remainder_block, (0.0, 0.0),
                                  (xs, ys, gamma, half_inv_sigma2, ratio, a_max, xt[i], yt[i]))
        u[i] += su * inv_two_pi
        v[i] += sv * inv_two_pi


def _lattice_only(positions, gamma, spacing, core):
    """The exact lattice sum at the blobs, all of them on nodes."""
    idx = np.round(positions / spacing).astype(np.int64)
    i0, j0 = idx.min(axis=0)
    shape = tuple(idx.max(axis=0) - (i0, j0) + 1)
    grid = np.zeros(shape)
    np.add.at(grid, (idx[:, 0] - i0, idx[:, 1] - j0), gamma)
    u, v = convolve(grid, spacing, core)
    return np.column_stack((u[idx[:, 0] - i0, idx[:, 1] - j0], v[idx[:, 0] - i0, idx[:, 1] - j0]))


def split_velocity(positions, gamma, core, targets, spacing, wide, a_max, kernel=INTERPOLATION):
    """The smooth part of core `wide` through the lattice, interpolated with `kernel`, plus
    the remainder K_core - K_wide summed to r^2 / 2 wide^2 = a_max (module doc)."""
    _, reach = remesh.kernel_of(kernel)
    both = np.vstack((positions, targets))
    lo = np.floor(both.min(axis=0) / spacing).astype(np.int64) - reach
    hi = np.floor(both.max(axis=0) / spacing).astype(np.int64) + reach + 1
    grid = np.zeros(tuple(hi - lo + 1))
    kid, _ = remesh.KERNELS[kernel]
    remesh.scatter(np.ascontiguousarray(positions[:, 0]), np.ascontiguousarray(positions[:, 1]),
                   gamma, spacing, int(lo[0]), int(lo[1]), kid, reach, grid)
    ug, vg = convolve(grid, spacing, wide)
    u = remesh.interpolate(ug, lo[0], lo[1], targets, spacing, kernel)
    v = remesh.interpolate(vg, lo[0], lo[1], targets, spacing, kernel)
    cells = neighbors.build(positions[:, 0], positions[:, 1], wide * math.sqrt(2.0 * a_max))
    s = cells.order
    t = s if targets is positions else neighbors.build(
        targets[:, 0], targets[:, 1], cells.cell_size).order
    ut, vt = u[t], v[t]
    remainder_sum(positions[s, 0], positions[s, 1], gamma[s], 0.5 / (core * core),
                  (core / wide) ** 2, a_max, targets[t, 0], targets[t, 1],
                  neighbors.in_cell_order(cells), ut, vt)
    u[t], v[t] = ut, vt
    return np.column_stack((u, v))


def _split(positions, gamma, core, targets, spacing, tolerance):
    wide = max(split_core(tolerance) * spacing, 1.5 * core)
    return split_velocity(positions, gamma, core, targets, spacing, wide,
                          math.log(1.0 / tolerance))


def velocity(positions, gamma, sigma, targets, spacing, tolerance):
    """(M, 2) velocity of blobs of one core radius at `targets` (None: at the blobs), by the
    lattice convolution: exact when the blobs (and the targets) are on the nodes, the split
    of the module doc otherwise."""
    if spacing is None or not spacing > 0.0:
        raise ValueError("velocity method 'mesh' needs the lattice spacing: pass spacing=h")
    if positions.shape[0] == 0:
        n = positions.shape[0] if targets is None else targets.shape[0]
        return np.zeros((n, 2))
    core = float(sigma[0])
    if np.abs(sigma - core).max() > 1e-12 * core:
        raise ValueError("velocity method 'mesh' needs blobs of one core radius (these range "
                         f"from {sigma.min():.6g} to {sigma.max():.6g}); use 'fmm' or 'direct'")
    if targets is None and on_lattice(positions, spacing):
        return _lattice_only(positions, gamma, spacing, core)
    return _split(positions, gamma, core, positions if targets is None else targets, spacing,
                  tolerance)
