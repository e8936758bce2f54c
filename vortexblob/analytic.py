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


def burgers_cole_hopf(x, t, nu, u0, span=(-20.0, 20.0), points=40001):
    """u(x, t) of Burgers' equation u_t + u u_x = nu u_xx on the line by Cole-Hopf:

        u(x, t) = int (x - y) / t e^{-F} dy / int e^{-F} dy,
        F(y) = (x - y)^2 / (4 nu t) + U0(y) / (2 nu),  U0(y) = int_0^y u0,

    by the trapezoidal rule on `points` nodes over `span` (u0 is continued by its end
    values beyond it), with the largest exponent taken out (no overflow at small nu);
    the nodes are refined to at least 50 per heat-kernel width sqrt(4 nu t). The error is
    second order in the node spacing (about 1e-7 on a front of width 0.1 with the
    default nodes).
    """
    from scipy.integrate import trapezoid

    x = np.atleast_1d(np.asarray(x, float))
    points = max(points, int(50 * (span[1] - span[0]) / math.sqrt(4.0 * nu * t)) + 1)
    y = np.linspace(span[0], span[1], points)
    u = np.asarray(u0(y), float)
    U = np.concatenate(([0.0], np.cumsum(0.5 * (u[1:] + u[:-1]) * np.diff(y))))
    U -= np.interp(0.0, y, U)
    out = np.empty_like(x)
    for start in range(0, x.size, 256):
        xs = x[start:start + 256, None]
        f = (xs - y) ** 2 / (4.0 * nu * t) + U / (2.0 * nu)
        e = np.exp(-(f - f.min(axis=1, keepdims=True)))
        out[start:start + 256] = trapezoid((xs - y) * e, y, axis=1) / (t * trapezoid(e, y, axis=1))
    return out
