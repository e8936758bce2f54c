"""d phi / dx and d^2 phi / dx^2 of phi = sin(2 pi x / L) on the meshes of Table 2 by
SPH0 / SPH1 / SPH2 / MPS (Sections 5, 6.2 and 7), with and without the extension of
region, and their errors.

Every operator is the 2D solver's (`vortexblob.operators`); this module only places
the particles, their ghosts, masses and lengths.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import kernels, operators
from . import meshes


@dataclass(frozen=True)
class Method:
    """A weight of Table 3 with the paper's length per particle (factor x dx_i) and
    its N_end_cor, the number of ghost particles a side in the extension of region."""

    name: str
    kernel: kernels.Kernel
    length_factor: float
    n_end_cor: int

    @property
    def is_mps(self) -> bool:
        return self.kernel.kernel_id == kernels.MPS


#: The paper's parameters of Section 6.2: gamma_i = dx_i (SPH0), h_i = 8 dx_i (SPH1,
#: SPH2), h_i = 2 dx_i (MPS); N_end_cor = 8 for SPH and 2 for MPS.
METHODS = {
    "SPH0": Method("SPH0", kernels.get("gaussian"), 1.0, 8),
    "SPH1": Method("SPH1", kernels.get("lucy"), 8.0, 8),
    "SPH2": Method("SPH2", kernels.get("optimal"), 8.0, 8),
    "MPS": Method("MPS", kernels.get("mps"), 2.0, 2),
}


def phi(x, length):
    return np.sin(2.0 * np.pi * x / length)


def exact(x, length):
    """(d phi / dx, d^2 phi / dx^2) of phi = sin(2 pi x / L)."""
    k = 2.0 * np.pi / length
    return k * np.cos(k * x), -k * k * np.sin(k * x)


def derivatives(method, x, dx, values, density=1.0, pair_length="j", mass=None):
    """(d phi/dx, d^2 phi/dx^2) at the particles x with widths dx by `method`
    (Eqs. 69a-b with rho prescribed and masses M = rho dx unless given, or Eqs. 70a-b)."""
    length = method.length_factor * dx
    if method.is_mps:
        return operators.mps_derivatives(x, values, length, method.kernel, pair_length)
    mass = density * dx if mass is None else mass
    return operators.sph_derivatives(x, values, mass, density, length, method.kernel,
                                     pair_length)


def on_mesh(method, x, dx, domain=4.0, extension="continued", ghosts=None,
            density=None, pair_length="j"):
    """Derivatives of sin(2 pi x / L) at the mesh particles, with `ghosts` ghost
    particles a side (default N_end_cor; 0 for none) carrying the exact phi.

    density: None for rho = 1, else a function rho(x) prescribed at every particle.
    """
    count = method.n_end_cor if ghosts is None else ghosts
    gx, gdx = meshes.extend(x, dx, count, extension)
    allx = np.concatenate((x, gx))
    alldx = np.concatenate((dx, gdx))
    rho = 1.0 if density is None else density(allx)
    first, second = derivatives(method, allx, alldx, phi(allx, domain), rho, pair_length)
    return first[: x.size], second[: x.size]


def errors(computed, reference):
    """(relative L2, relative Linf) of computed against reference."""
    e = computed - reference
    return (float(np.linalg.norm(e) / np.linalg.norm(reference)),
            float(np.abs(e).max() / np.abs(reference).max()))


def study(mesh_names=None, method_names=None, n=40, domain=4.0, extensions=(True, False),
          extension="continued", pair_length="j", mesh_options=None):
    """One row per method x mesh x (with, without extension): relative L2 and Linf
    errors of both derivatives over the N mesh particles."""
    rows = []
    for mesh in mesh_names or list(meshes.MESHES):
        dx = meshes.widths(mesh, n, domain, **(mesh_options or {}))
        x = meshes.midpoints(dx)
        d1, d2 = exact(x, domain)
        for name in method_names or list(METHODS):
            method = METHODS[name]
            for extended in extensions:
                g1, g2 = on_mesh(method, x, dx, domain, extension,
                                 None if extended else 0, pair_length=pair_length)
                l2_1, inf_1 = errors(g1, d1)
                l2_2, inf_2 = errors(g2, d2)
                rows.append({"method": name, "mesh": mesh, "extended": extended,
                             "grad_l2": l2_1, "grad_linf": inf_1,
                             "lap_l2": l2_2, "lap_linf": inf_2})
    return rows


#: The paper's ratings (Tables 4 and 5): "o" good, "D" not good (triangle), "x" bad.
PAPER_TABLE4 = {"SPH0": "ooooD", "SPH1": "oDDox", "SPH2": "oDDox", "MPS": "ooxoo"}
PAPER_TABLE5 = {"SPH0": "oooDD", "SPH1": "DDDDx", "SPH2": "oDDDx", "MPS": "oxxox"}
TABLE_MESHES = ("regular", "algebraic", "geometric", "random", "sinusoidal")
SYMBOLS = {"o": "○", "D": "Δ", "x": "×"}

#: Rating thresholds on the relative L2 error, fixed before comparing with the paper:
#: good below 5 %, not good below 25 %, bad above.
THRESHOLDS = (0.05, 0.25)


def rate(error, thresholds=THRESHOLDS):
    good, fair = thresholds
    return "o" if error < good else ("D" if error < fair else "x")


def agreement(rows, key, paper, extended=True, thresholds=THRESHOLDS):
    """(matches, total, {(method, mesh): (ours, paper)}) of our ratings from column `key`
    against the paper's table."""
    by = {(r["method"], r["mesh"]): r[key] for r in rows if r["extended"] == extended}
    table = {}
    for method, ratings in paper.items():
        for mesh, theirs in zip(TABLE_MESHES, ratings):
            if (method, mesh) in by:
                table[(method, mesh)] = (rate(by[(method, mesh)], thresholds), theirs)
    matches = sum(ours == theirs for ours, theirs in table.values())
    return matches, len(table), table
