"""Viscous diffusion schemes, d omega / dt = nu lap omega (Eq. 37 in 2D), one class each.

A scheme turns the blob state into rates (dOmega/dt, d(sigma^2)/dt), either of which
may be None, and states its stability limit on the diffusion number nu dt / h^2.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from . import integrators, kernels, operators
from .registry import Registry

SCHEMES = Registry("diffusion scheme")
register = SCHEMES.register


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
def sph_symbol_max(overlap: float, kernel_name: str = "gaussian") -> float:
    """Spectral radius of the `sph` operator (Eq. 26 with rho -> omega, M -> Omega) on
    the infinite lattice, in units h = 1 with sigma = overlap."""
    kernel = kernels.get(kernel_name)
    return lattice_symbol_max(lambda r: kernel.laplacian(r, overlap, dim=2),
                              int(math.ceil(kernel.radius() * overlap)))


#: A scheme whose lattice drift over the run would exceed this fraction is refused.
CIRCULATION_DRIFT_BOUND = 0.05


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


class Scheme:
    """Base: no diffusion, no limit."""

    name = "none"

    def __init__(self, scene):
        self.scene = scene
        self.viscosity = scene.viscosity

    def rates(self, positions, circulation, core_radius, area):
        return None, None

    def after_step(self, positions, dt):
        """Positions after a step of dt; the deterministic schemes leave them alone."""
        return positions

    def refusal(self, blobs, duration):
        """Why the scheme cannot run on these blobs for `duration`, or None."""
        return None

    def diffusion_limit(self, integrator) -> float:
        """Largest stable nu dt / h^2 with `integrator`; inf when there is none."""
        return math.inf


register("none")(Scheme)


class KernelScheme(Scheme):
    """A scheme that sums a smoothing kernel over cell-list neighbours."""

    def __init__(self, scene):
        super().__init__(scene)
        self.kernel = kernels.get(scene.discretization.kernel)
        self.cutoff = scene.discretization.cutoff


@register("sph")
class SPHDiffusion(KernelScheme):
    """The paper's scheme: Eq. 26 with rho -> omega, M -> Omega (Eqs. 41-44).

    [lap omega]_i = sum_j [w''(r_ij) + (d - 1) w'(r_ij) / r_ij] Omega_j, with the self
    term j = i (its limit d w''(0)) included, and dOmega_i/dt = nu dV_i [lap omega]_i.
    Neighbours through cell lists: O(N x neighbours) per evaluation.
    """

    name = "sph"

    def rates(self, positions, circulation, core_radius, area):
        _, lap = operators.blob_field(positions, positions, circulation, core_radius,
                                      self.kernel, self.cutoff)
        return self.viscosity * area * lap, None

    def diffusion_limit(self, integrator):
        overlap = self.scene.discretization.overlap
        return integrator.stability_interval / sph_symbol_max(float(overlap),
                                                              self.kernel.name)

    def refusal(self, blobs, duration):
        """Refuse where the lattice sum of the kernel Laplacian, sum_n h^2 lap w(n h), is
        far from zero: the scheme then makes or destroys circulation at the rate
        nu |sum| / h^2 (the Gaussian aliases below overlap 1: |sum| = 1.15 at overlap 0.5,
        2.4e-3 at 0.75, 4e-7 at 1)."""
        overlap = float(self.scene.discretization.overlap)
        h = self.scene.discretization.spacing
        rate = self.viscosity * abs(sph_lattice_sum(overlap, self.kernel.name)) / h ** 2
        if rate * duration > CIRCULATION_DRIFT_BOUND:
            return (f"scheme 'sph' at overlap {overlap:g} does not conserve circulation on the "
                    f"lattice: it drifts at nu |sum_n h^2 lap w| / h^2 = {rate:.3g} per unit "
                    f"time, {rate * duration:.3g} over the run (bound "
                    f"{CIRCULATION_DRIFT_BOUND:g}); use overlap >= 0.75")
        return None


class ParticleStrengthExchange(Scheme):
    """Degond & Mas-Gallic (1989) with the Gaussian kernel: dOmega_i/dt =
    nu sum_j (Omega_j V_i - Omega_i V_j) eta_eps(x_i - x_j) / eps^2, eps = sqrt(2) sigma,
    eta_eps = eta(x / eps) / eps^2.
    Antisymmetric in (i, j): conserves circulation to round-off."""

    order = 2

    def __init__(self, scene):
        super().__init__(scene)
        self.cutoff = scene.discretization.cutoff

    def rates(self, positions, circulation, core_radius, area):
        lap = operators.pse_laplacian(positions, circulation / area, area, core_radius,
                                      self.order, self.cutoff)
        return self.viscosity * area * lap, None

    def diffusion_limit(self, integrator):
        return integrator.stability_interval / pse_symbol_max(
            float(self.scene.discretization.overlap), self.order)


@register("pse")
class PSE(ParticleStrengthExchange):
    """Second-order PSE."""

    name = "pse"


@register("pse4")
class PSE4(ParticleStrengthExchange):
    """Fourth-order PSE, eta = (4 / pi)(3 - |x|^2) exp(-|x|^2)."""

    name = "pse4"
    order = 4


#: sph_field is refused when a perturbation could grow by more than this factor in a run.
FIELD_GROWTH_LIMIT = 10.0


@register("sph_field")
class SPHField(KernelScheme):
    """Eq. 30 on the particle values omega_i = Omega_i / dV_i with uniform density
    rho = 1 and M_j = dV_j: dOmega_i / dt = nu dV_i [lap omega]_i.

    Its weights are negative for close neighbours (no maximum principle) and on a finite
    cloud the 2 grad(omega) . grad(rho) term of Eq. 30 gives the operator eigenvalues of
    positive real part at the edge, about 0.41 / h^2 at overlap 1 and 0.20 / h^2 at 1.5.
    The run is refused when exp(nu lambda_max (end - start)) > FIELD_GROWTH_LIMIT, with
    lambda_max found by ARPACK on the initial blobs.
    """

    name = "sph_field"

    def rates(self, positions, circulation, core_radius, area):
        lap = operators.sph_laplacian(positions, circulation / area, area, 1.0, core_radius,
                                      self.kernel, cutoff=self.cutoff)
        return self.viscosity * area * lap, None

    def diffusion_limit(self, integrator):
        overlap = float(self.scene.discretization.overlap)
        kernel = self.kernel
        radius = lattice_symbol_max(lambda r: kernel.laplacian(r, overlap, dim=2),
                                    int(math.ceil(kernel.radius() * overlap)), exchange=True)
        return integrator.stability_interval / radius

    def growth_rate(self, blobs):
        """Largest real part of the eigenvalues of omega -> lap omega on the blob set."""
        from scipy.sparse.linalg import LinearOperator, eigs

        n = len(blobs)
        if n < 4:
            return 0.0

        def apply(w):
            return operators.sph_laplacian(blobs.positions, np.asarray(w).real.ravel(),
                                           blobs.area, 1.0, blobs.core_radius, self.kernel,
                                           cutoff=self.cutoff)

        start = np.random.default_rng(0).uniform(-1.0, 1.0, n)
        values = eigs(LinearOperator((n, n), matvec=apply, dtype=float), k=2, which="LR",
                      return_eigenvectors=False, maxiter=10 * n, tol=1e-4, v0=start)
        return float(values.real.max())

    def refusal(self, blobs, duration):
        rate = self.growth_rate(blobs)
        growth = self.viscosity * rate * duration
        if growth > math.log(FIELD_GROWTH_LIMIT):
            h = self.scene.discretization.spacing
            return (f"scheme 'sph_field' is unstable on this blob set: at the edge of the cloud "
                    f"its operator grows modes at nu lambda = {self.viscosity * rate:.3g} per "
                    f"unit time (lambda h^2 = {rate * h * h:.3g}), a factor "
                    f"exp({growth:.3g}) over the run (limit {FIELD_GROWTH_LIMIT:g}); use a "
                    "coarser spacing, a larger overlap, a shorter run or scheme 'sph' / 'pse'")
        return None


#: The MPS influence radius r_e in core radii sigma.
MPS_RADIUS = 3.0


@register("mps")
class MPSDiffusion(Scheme):
    """The MPS Laplacian, Eq. 70b in d dimensions, on the particle values omega_i =
    Omega_i / dV_i: dOmega_i/dt = nu dV_i 2 d / (lambda_i n_i) sum_j (omega_j - omega_i)
    w(r_ij), with the MPS weight r_e / r - 1 of Table 3, r_e = MPS_RADIUS sigma, and
    n_i, lambda_i of Eq. 71 from the current particles."""

    name = "mps"

    def __init__(self, scene):
        super().__init__(scene)
        self.kernel = kernels.get("mps")

    def rates(self, positions, circulation, core_radius, area):
        lap = operators.mps_laplacian(positions, circulation / area, MPS_RADIUS * core_radius,
                                      self.kernel)
        return self.viscosity * area * lap, None

    def diffusion_limit(self, integrator):
        """The smaller of the infinite-lattice limit and the one measured on a 32 x 32
        patch: at a cloud's edge n_i and lambda_i shrink and the coefficients grow, so
        (unlike sph and pse) a finite cloud is less stable than the infinite lattice
        (0.75 against 0.95 at overlap 1 with rk2)."""
        return min(self.lattice_limit(integrator),
                   _measured_patch_limit(self.name, float(self.scene.discretization.overlap),
                                         integrator.__name__))

    def lattice_limit(self, integrator):
        radius = MPS_RADIUS * float(self.scene.discretization.overlap)
        kernel = self.kernel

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
        return integrator.stability_interval / lattice_symbol_max(
            lambda r: scale * weight(r), reach, exchange=True)


@functools.lru_cache(maxsize=32)
def _measured_patch_limit(scheme_name, overlap, integrator_name):
    from . import scene as sc

    scene = sc.from_dict({"name": "limit", "flow": {"viscosity": 1.0},
                          "vortices": [{"type": "gaussian", "circulation": 1.0,
                                        "core_radius": 5.0}],
                          "discretization": {"spacing": 1.0, "overlap": overlap},
                          "diffusion": {"scheme": scheme_name},
                          "time": {"end": 1.0, "dt": 1.0}})
    return measured_limit(get(scheme_name)(scene), integrators.get(integrator_name))


@register("random_walk")
class RandomWalk(Scheme):
    """Chorin (1973): after each step every blob takes a Gaussian step of variance
    2 nu dt per axis. Seeded (`diffusion.seed`), drawn in blob order: reproducible and
    independent of the thread count; its error falls like N^-1/2."""

    name = "random_walk"

    def __init__(self, scene):
        super().__init__(scene)
        self.rng = np.random.default_rng(scene.diffusion.seed)

    def after_step(self, positions, dt):
        step = self.rng.standard_normal(positions.shape)
        return positions + math.sqrt(2.0 * self.viscosity * dt) * step


@register("core_spreading")
class CoreSpreading(Scheme):
    """Every core grows as the heat kernel does: d(sigma^2)/dt = 2 nu, circulations fixed.

    Exact for one blob, and for Lamb-Oseen (the flow only rotates the rings of blobs);
    for many blobs in a straining flow it solves a different equation (Greengard 1985):
    on a viscous pair its difference to converged PSE stalls at 13 % as h -> 0
    (scripts/core_spreading_convergence.py).
    """

    name = "core_spreading"

    def rates(self, positions, circulation, core_radius, area):
        # sigma^2 grows linearly, so every Runge-Kutta method integrates it exactly.
        return None, np.full_like(core_radius, 2.0 * self.viscosity)


def get(name):
    return SCHEMES.get(name)


def growth_on_lattice(scheme, number, integrator, n=32, steps=300, seed=0):
    """max|Omega| after `steps` pure-diffusion steps at diffusion number nu dt / h^2 on an
    n x n patch of the unit lattice (h = 1, nu = 1) from random circulations in [-1, 1]."""
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    positions = np.column_stack((i.ravel(), j.ravel())).astype(float)
    sigma = np.full(n * n, scheme.scene.discretization.overlap)
    area = np.ones(n * n)
    state = (np.random.default_rng(seed).uniform(-1.0, 1.0, n * n),)

    def rate(s, t):
        return (scheme.rates(positions, s[0], sigma, area)[0],)

    for _ in range(steps):
        state = integrator(rate, state, 0.0, number)
        if not np.isfinite(state[0]).all() or np.abs(state[0]).max() > 1e6:
            return math.inf
    return float(np.abs(state[0]).max())


def measured_limit(scheme, integrator, tolerance=0.01, **lattice):
    """The diffusion number at which runs on a lattice patch start to grow, by bisection
    between stable and unstable runs (relative `tolerance`).

    A run is unstable when max|Omega| ends above twice its start: without a maximum
    principle a stable run may overshoot a little, an unstable mode grows geometrically.
    """
    lo, hi = 0.05, 0.1
    while growth_on_lattice(scheme, hi, integrator, **lattice) <= 2.0:
        lo, hi = hi, 2.0 * hi
    while hi - lo > tolerance * lo:
        mid = 0.5 * (lo + hi)
        if growth_on_lattice(scheme, mid, integrator, **lattice) <= 2.0:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)
