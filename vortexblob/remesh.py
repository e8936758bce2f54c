"""M4' remeshing: interpolate the circulations back onto the lattice x = h (i, j).

M4' (Monaghan 1985) reproduces polynomials up to degree two, so the interpolation
conserves circulation, both components of linear impulse and the angular impulse
sum |x|^2 Omega to round-off. Population control then drops the nodes whose
|Omega| is below `threshold` times the largest; nodes appear wherever the
interpolation reaches, so the population grows only where vorticity spreads.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(inline="always", cache=True)
def m4prime(s):
    """The M4' weight of a node at distance s (in lattice spacings)."""
    s = abs(s)
    if s < 1.0:
        return 1.0 - 2.5 * s * s + 1.5 * s * s * s
    if s < 2.0:
        return 0.5 * (2.0 - s) * (2.0 - s) * (1.0 - s)
    return 0.0


@njit(cache=True)
def scatter(x, y, strength, spacing, i0, j0, grid):
    """Add every particle's strength to its 4 x 4 nodes; grid[a, b] is node (i0 + a, j0 + b).

    Particles are visited in order, so the sums are reproducible.
    """
    for p in range(x.size):
        fx = x[p] / spacing
        fy = y[p] / spacing
        ix = int(math.floor(fx))
        iy = int(math.floor(fy))
        for a in range(-1, 3):
            wx = m4prime(fx - (ix + a)) * strength[p]
            if wx == 0.0:
                continue
            for b in range(-1, 3):
                wy = m4prime(fy - (iy + b))
                grid[ix + a - i0, iy + b - j0] += wx * wy


def remesh(positions, circulation, spacing, threshold=0.0):
    """(positions, circulation) of the lattice blobs that carry the interpolated circulation."""
    if circulation.size == 0:
        return positions.copy(), circulation.copy()
    lo = np.floor(positions.min(axis=0) / spacing).astype(np.int64) - 2
    hi = np.floor(positions.max(axis=0) / spacing).astype(np.int64) + 3
    grid = np.zeros((int(hi[0] - lo[0]) + 1, int(hi[1] - lo[1]) + 1))
    scatter(np.ascontiguousarray(positions[:, 0]), np.ascontiguousarray(positions[:, 1]),
            np.ascontiguousarray(circulation), spacing, int(lo[0]), int(lo[1]), grid)
    peak = np.abs(grid).max()
    keep = np.abs(grid) > threshold * peak if threshold > 0 else grid != 0.0
    ii, jj = np.nonzero(keep)
    new_positions = np.column_stack(((ii + lo[0]) * spacing, (jj + lo[1]) * spacing))
    return new_positions, grid[ii, jj].copy()
