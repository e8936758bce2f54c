"""Closed-form solutions the runs are compared with."""

from __future__ import annotations

import math

import numpy as np

from .initial import gaussian_vorticity, is_axisymmetric


def lamb_oseen_velocity(points, circulation, center, core2):
    """u = Gamma / (2 pi r^2) (1 - exp(-r^2 / r_c^2)) (-dy, dx), u_theta of Lamb-Oseen."""
    points = np.asarray(points, float)
    dx = points[:, 0] - center[0]
    dy = points[:, 1] - center[1]
    r2 = dx * dx + dy * dy
    with np.errstate(divide="ignore", invalid="ignore"):
        f = np.where(r2 > 1e-14 * core2, -np.expm1(-r2 / core2) / r2, 1.0 / core2)
    f *= circulation / (2.0 * math.pi)
    return np.column_stack((-f * dy, f * dx))


class AxisymmetricSolution:
    """Concentric Gaussian vortices: each diffuses as Lamb-Oseen, r_c^2 + 4 nu (t - start),
    and an axisymmetric field only rotates, so the sum is exact; a free stream carries it."""

    def __init__(self, scene):
        self.scene = scene
        self.center0 = np.asarray(scene.vortices[0].center, float)
        self.freestream = np.asarray(scene.flow.freestream, float)

    def center(self, t):
        return self.center0 + self.freestream * (t - self.scene.time.start)

    def core_radius(self, t):
        """The largest r_c(t) of the elements."""
        return math.sqrt(max(v.core2_at(self.scene, t) for v in self.scene.vortices))

    def vorticity(self, points, t):
        c = self.center(t)
        return sum(gaussian_vorticity(points, v.circulation, c, v.core2_at(self.scene, t))
                   for v in self.scene.vortices)

    def velocity(self, points, t):
        c = self.center(t)
        u = sum(lamb_oseen_velocity(points, v.circulation, c, v.core2_at(self.scene, t))
                for v in self.scene.vortices)
        return u + self.freestream


def solution(scene):
    """The analytic solution of a scene, or None where none is known."""
    if is_axisymmetric(scene):
        return AxisymmetricSolution(scene)
    return None


def heat_kernel(x, t, nu, dim=2):
    """Fundamental solution of d phi/dt = nu lap phi in `dim` dimensions."""
    x = np.asarray(x, float)
    r2 = (x ** 2).sum(axis=-1) if dim > 1 else x ** 2
    return np.exp(-r2 / (4 * nu * t)) / (4 * math.pi * nu * t) ** (dim / 2)
