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


# ---- scene theories: a measured quantity against its theoretical value ---------------

def orientation(positions, weights, center):
    """Angle (mod pi) of the principal axis of sum w (x - c)(x - c)^T."""
    d = positions - center
    jxx = (weights * d[:, 0] ** 2).sum()
    jyy = (weights * d[:, 1] ** 2).sum()
    jxy = (weights * d[:, 0] * d[:, 1]).sum()
    return 0.5 * math.atan2(2.0 * jxy, jxx - jyy)


def unwrap(angle, previous, period):
    """`angle` shifted by a multiple of `period` to lie within period / 2 of `previous`."""
    if previous is None:
        return angle
    return angle + period * round((previous - angle) / period)


def centroid(positions, weights):
    return (positions * weights[:, None]).sum(axis=0) / weights.sum()


class Theory:
    """A scene's measured quantity: `observe` gives the per-output observable and the
    centroids of its vortices, `measure` fits the quantity from the stored rows."""

    quantity = ""
    column = ""

    def observe(self, blobs, previous):
        raise NotImplementedError

    def measure(self, rows):
        t = np.array([float(r["t"]) for r in rows])
        y = np.array([float(r[self.column]) for r in rows])
        if t.size < 2:
            return None
        return float(np.polyfit(t, y, 1)[0])

    def report(self, rows):
        measured = self.measure(rows)
        return {"quantity": self.quantity, "measured": measured, "theory": self.expected,
                "relative_error": None if measured is None else
                abs(measured - self.expected) / abs(self.expected)}


class PairRotation(Theory):
    """Two like-signed vortices of Gamma each at separation b rotate at Gamma / (pi b^2)."""

    quantity = "rotation rate (rad per unit time)"
    column = "pair_angle"

    def __init__(self, element):
        self.expected = element.circulation / (math.pi * element.separation ** 2)
        self.sign = math.copysign(1.0, element.circulation)

    def observe(self, blobs, previous):
        w = np.abs(blobs.circulation)
        c = centroid(blobs.positions, w)
        angle = unwrap(orientation(blobs.positions, w, c), previous, math.pi)
        e = np.array([math.cos(angle), math.sin(angle)])
        side = (blobs.positions - c) @ e > 0
        return angle, [centroid(blobs.positions[side], w[side]),
                       centroid(blobs.positions[~side], w[~side])]


class DipoleTranslation(Theory):
    """A dipole of +-Gamma at separation b translates at Gamma / (2 pi b) along (e_y, -e_x)."""

    quantity = "translation speed"
    column = "dipole_travel"

    def __init__(self, element):
        self.expected = abs(element.circulation) / (2.0 * math.pi * element.separation)
        theta = math.radians(element.angle)
        sign = math.copysign(1.0, element.circulation)
        self.direction = sign * np.array([math.sin(theta), -math.cos(theta)])
        self.start = np.asarray(element.center, float)

    def observe(self, blobs, previous):
        g = blobs.circulation
        plus = centroid(blobs.positions[g > 0], g[g > 0])
        minus = centroid(blobs.positions[g < 0], -g[g < 0])
        travel = float((0.5 * (plus + minus) - self.start) @ self.direction)
        return travel, [plus, minus]


class EllipseRotation(Theory):
    """Kirchhoff (1876): an elliptic patch of vorticity omega0 with semi-axes a, b rotates
    rigidly at omega0 a b / (a + b)^2."""

    quantity = "rotation rate (rad per unit time)"
    column = "ellipse_angle"

    def __init__(self, element):
        a, b = element.semi_axes
        self.expected = element.vorticity * a * b / (a + b) ** 2

    def observe(self, blobs, previous):
        w = np.abs(blobs.circulation)
        c = centroid(blobs.positions, w)
        return unwrap(orientation(blobs.positions, w, c), previous, math.pi), [c]


def theory(scene):
    """The theory a scene is checked against, where it is one element with a known one."""
    from .initial import Dipole, EllipticPatch, Pair

    if len(scene.vortices) != 1 or scene.flow.has_freestream:
        return None
    (element,) = scene.vortices
    if isinstance(element, Pair) and scene.viscosity == 0.0:
        return PairRotation(element)
    if isinstance(element, Dipole) and scene.viscosity == 0.0:
        return DipoleTranslation(element)
    if isinstance(element, EllipticPatch) and scene.viscosity == 0.0:
        return EllipseRotation(element)
    return None
