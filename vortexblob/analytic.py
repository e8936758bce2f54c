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
    from scipy.integrate import trapezoid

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


def previous_value(row, column):
    return None if row is None else float(row[column])


def halves(blobs, weights, center, axis, row):
    """Centroids of the blobs on either side of the line through `center` normal to `axis`,
    the first being the one nearer to the previous row's vortex 1 (labels stay put)."""
    side = (blobs.positions - center) @ axis > 0
    first = centroid(blobs.positions[side], weights[side])
    second = centroid(blobs.positions[~side], weights[~side])
    if row is not None:
        last = np.array([float(row["vortex1_x"]), float(row["vortex1_y"])])
        if np.hypot(*(second - last)) < np.hypot(*(first - last)):
            first, second = second, first
    return [first, second]


class Theory:
    """A scene's measured quantity: `observe` gives the per-output observable and the
    centroids of its vortices (from the state and the previous row, None at the first),
    `measure` fits the quantity from the stored rows."""

    quantity = ""
    column = ""

    def observe(self, sim, previous):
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

    def observe(self, sim, previous):
        blobs = sim.blobs
        w = np.abs(blobs.circulation)
        c = centroid(blobs.positions, w)
        angle = unwrap(orientation(blobs.positions, w, c), previous_value(previous, self.column),
                       math.pi)
        e = np.array([math.cos(angle), math.sin(angle)])
        return angle, halves(blobs, w, c, e, previous)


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

    def observe(self, sim, previous):
        blobs = sim.blobs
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

    def observe(self, sim, previous):
        blobs = sim.blobs
        w = np.abs(blobs.circulation)
        c = centroid(blobs.positions, w)
        return unwrap(orientation(blobs.positions, w, c), previous_value(previous, self.column),
                      math.pi), [c]


class PairMerger(Theory):
    """Two like-signed Gaussian vortices spread at fixed separation b0 until their core
    a = sqrt(a0^2 + 4 nu t) reaches about 0.22 b0 (Le Dizes & Verga 2002; Meunier et al.
    2002 find 0.24 with the same core), then merge convectively.

    The separation b is the distance between the two maxima of the blob vorticity along
    the pair's principal axis (0 once a single maximum is left: merged). Merging sets in
    at the first output where b < ONSET b0; the ratio reported is a / b0 there.
    """

    quantity = "core size / separation at the onset of merging"
    column = "separation"
    ONSET = 0.98
    expected = 0.22

    def __init__(self, element, scene):
        self.b0 = element.separation
        self.core2 = element.core_radius ** 2
        self.viscosity = scene.viscosity
        self.start = scene.time.start

    def observe(self, sim, previous):
        blobs = sim.blobs
        w = np.abs(blobs.circulation)
        c = centroid(blobs.positions, w)
        angle = orientation(blobs.positions, w, c)
        e = np.array([math.cos(angle), math.sin(angle)])
        s = np.linspace(-1.5 * self.b0, 1.5 * self.b0, 601)
        omega = np.abs(sim.vorticity(c + s[:, None] * e))
        peaks = np.flatnonzero((omega[1:-1] > omega[:-2]) & (omega[1:-1] >= omega[2:])) + 1
        peaks = peaks[omega[peaks] > 0.1 * omega.max()]
        separation = float(s[peaks[-1]] - s[peaks[0]]) if peaks.size >= 2 else 0.0
        return separation, halves(blobs, w, c, e, previous)

    def merged(self, rows):
        for r in rows:
            if float(r[self.column]) == 0.0:
                return float(r["t"])
        return None

    def onset(self, rows):
        for r in rows:
            if float(r[self.column]) < self.ONSET * self.b0:
                return float(r["t"])
        return None

    def measure(self, rows):
        t = self.onset(rows)
        if t is None:
            return None
        return math.sqrt(self.core2 + 4.0 * self.viscosity * (t - self.start)) / self.b0

    def report(self, rows):
        out = super().report(rows)
        out["onset_time"] = self.onset(rows)
        out["merged_time"] = self.merged(rows)
        return out


def theory(scene):
    """The theory a scene is checked against, where it is one element with a known one."""
    from .initial import Dipole, EllipticPatch, Pair

    if len(scene.vortices) != 1 or scene.flow.has_freestream:
        return None
    (element,) = scene.vortices
    if isinstance(element, Pair):
        return PairRotation(element) if scene.viscosity == 0.0 else PairMerger(element, scene)
    if isinstance(element, Dipole) and scene.viscosity == 0.0:
        return DipoleTranslation(element)
    if isinstance(element, EllipticPatch) and scene.viscosity == 0.0:
        return EllipseRotation(element)
    return None
