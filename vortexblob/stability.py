"""Stability limits of the diffusion schemes on the diffusion number nu dt / h^2.

An explicit integrator is stable while dt times the operator's spectral radius stays
inside its stability interval on the negative real axis. For the schemes whose weights
depend only on the lattice offsets, that radius is the maximum of the operator's
symbol over the wavenumbers of the infinite lattice (`lattice_symbol_max`). The MPS
scheme is less stable on a finite cloud than on the infinite lattice; its limit is the
one measured on a lattice patch (`measured_limit`), tabulated in
`data/mps_patch_limits.csv` by `scripts/mps_patch_limits.py`.
"""

from __future__ import annotations

import csv
import functools
import math
from pathlib import Path

import numpy as np

from . import kernels, operators

PATCH_TABLE = Path(__file__).with_name("data") / "mps_patch_limits.csv"


def lattice_symbol_max(weight, reach, exchange=False, samples=97) -> float:
    """max over wavenumbers q of |sum_n c(n) cos(q . n)| on the unit square lattice,
    c(n) = weight(|n|) for |n_x|, |n_y| <= reach; with `exchange`, of
    |sum_n c(n) (cos(q . n) - 1)|, the form sum_j c_ij (omega_j - omega_i)."""
    n = np.arange(-reach, reach + 1, dtype=float)
    nx, ny = np.meshgrid(n, n, indexing="ij")
    c = weight(np.hypot(nx, ny))
    q = np.linspace(0.0, math.pi, samples)
    # sum_nx sum_ny c cos(qx nx) cos(qy ny): two matrix products (c is even in n).
    cx = np.cos(np.outer(q, n))
    symbol = cx @ c @ cx.T
    if exchange:
        symbol = symbol - c.sum()
    return float(np.abs(symbol).max())


@functools.lru_cache(maxsize=64)
def sph_symbol_max(overlap: float, kernel_name: str = "gaussian", exchange: bool = False) -> float:
    """Spectral radius of the `sph` operator (Eq. 26 with rho -> omega, M -> Omega) on
    the infinite lattice, in units h = 1 with sigma = overlap; with `exchange`, of the
    `sph_field` operator sum_j lap w_ij (omega_j - omega_i)."""
    kernel = kernels.get(kernel_name)
    return lattice_symbol_max(lambda r: kernel.laplacian(r, overlap, dim=2),
                              int(math.ceil(kernel.radius() * overlap)), exchange=exchange)


@functools.lru_cache(maxsize=64)
def sph_lattice_sum(overlap: float, kernel_name: str = "gaussian") -> float:
    """sum_n lap w(|n|; sigma = overlap) over the unit lattice: zero for a conserving scheme."""
    kernel = kernels.get(kernel_name)
    reach = int(math.ceil(kernel.radius() * overlap))
    n = np.arange(-reach, reach + 1, dtype=float)
    nx, ny = np.meshgrid(n, n, indexing="ij")
    return float(kernel.laplacian(np.hypot(nx, ny), overlap, dim=2).sum())


@functools.lru_cache(maxsize=64)
def pse_symbol_max(overlap: float, order: int) -> float:
    """Spectral radius of the PSE operator on the infinite lattice (h = 1, eps = sqrt(2) overlap)."""
    eps = math.sqrt(2.0) * overlap
    return lattice_symbol_max(lambda r: operators.pse_kernel_values(r * r / eps ** 2, order)
                              / eps ** 4, int(math.ceil(8.0 * eps)), exchange=True)


def pse_rate_error(overlap: float, order: int) -> float:
    """Relative error of the PSE decay rate of long waves on the infinite lattice:
    1 - M2 / 2, M2 = sum_n eta(|n|^2 / eps^2) n_x^2 / eps^4 (h = 1, eps = sqrt(2) overlap)
    the lattice's second moment of the kernel, 2 in the continuum. The lattice aliases
    the kernel by about exp(-(pi eps)^2); this error does not fall with h: at overlap 1
    it is 3.9e-6 for pse4 (2.0e-7 for pse), 9.2e-8 at overlap 1.1."""
    eps = math.sqrt(2.0) * overlap
    reach = int(math.ceil(8.0 * eps))
    n = np.arange(-reach, reach + 1, dtype=float)
    nx, ny = np.meshgrid(n, n, indexing="ij")
    eta = operators.pse_kernel_values((nx ** 2 + ny ** 2) / eps ** 2, order)
    return float(1.0 - 0.5 * (eta * nx ** 2).sum() / eps ** 4)


@functools.lru_cache(maxsize=64)
def mps_symbol_max(radius: float) -> float:
    """Spectral radius of the MPS Laplacian (Eq. 70b in 2D, weight r_e / r - 1) on the
    infinite unit lattice, r_e = `radius`."""
    kernel = kernels.get("mps")

    def weight(r):
        out = np.zeros_like(r)
        out[r > 0] = kernel.w(r[r > 0], radius, dim=2)
        return out

    reach = int(math.ceil(radius))
    n = np.arange(-reach, reach + 1, dtype=float)
    nx, ny = np.meshgrid(n, n, indexing="ij")
    w = weight(np.hypot(nx, ny))
    n0 = w.sum()
    lam = (w * (nx ** 2 + ny ** 2)).sum() / n0
    scale = 2.0 * 2 / (lam * n0)
    return lattice_symbol_max(lambda r: scale * weight(r), reach, exchange=True)


# ---- limits measured on a finite patch -------------------------------------------

def growth_on_lattice(scheme, overlap, number, integrator, n=32, steps=300, seed=0):
    """max|Omega| after `steps` pure-diffusion steps at diffusion number nu dt / h^2 on an
    n x n patch of the unit lattice (h = 1, nu = 1, core = overlap) from random
    circulations in [-1, 1]; `scheme.rates` gives the rates."""
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    positions = np.column_stack((i.ravel(), j.ravel())).astype(float)
    sigma = np.full(n * n, overlap)
    area = np.ones(n * n)
    state = (np.random.default_rng(seed).uniform(-1.0, 1.0, n * n),)

    def rate(s, t):
        return (scheme.rates(positions, s[0], sigma, area)[0],)

    for _ in range(steps):
        state = integrator(rate, state, 0.0, number)
        if not np.isfinite(state[0]).all() or np.abs(state[0]).max() > 1e6:
            return math.inf
    return float(np.abs(state[0]).max())


def measured_limit(scheme, overlap, integrator, tolerance=0.01, **lattice):
    """The diffusion number at which runs on a lattice patch start to grow, by bisection
    between stable and unstable runs (relative `tolerance`); `scheme` has viscosity 1.

    A run is unstable when max|Omega| ends above twice its start: without a maximum
    principle a stable run may overshoot a little, an unstable mode grows geometrically.
    """
    lo, hi = 0.05, 0.1
    while growth_on_lattice(scheme, overlap, hi, integrator, **lattice) <= 2.0:
        lo, hi = hi, 2.0 * hi
    while hi - lo > tolerance * lo:
        mid = 0.5 * (lo + hi)
        if growth_on_lattice(scheme, overlap, mid, integrator, **lattice) <= 2.0:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


@functools.lru_cache(maxsize=1)
def patch_table() -> dict:
    """{integrator: (overlaps, limits)} read from PATCH_TABLE, overlaps ascending."""
    table: dict = {}
    with PATCH_TABLE.open() as f:
        for row in csv.DictReader(row for row in f if not row.startswith("#")):
            table.setdefault(row["integrator"], []).append((float(row["overlap"]),
                                                            float(row["limit"])))
    return {name: tuple(np.array(v) for v in zip(*sorted(rows))) for name, rows in table.items()}


def patch_ratio(overlap: float, integrator_name: str, lattice_limit) -> float:
    """The tabulated patch limit over the lattice limit `lattice_limit(overlap)`, linear in
    overlap between the tabulated ones and held at the end values beyond them."""
    overlaps, limits = patch_table()[integrator_name]
    ratios = limits / np.array([lattice_limit(o) for o in overlaps])
    return float(np.interp(overlap, overlaps, ratios))
