"""Per-scene observables against theory: a rotation rate, a translation speed, the
onset of merging. A theory observes the blobs (and their field), never the simulation,
and measures its quantity from the stored diagnostics rows alone."""

from __future__ import annotations

import math

import numpy as np

from .initial import Dipole, EllipticPatch, Pair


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
    centroids of its vortices from the blobs, their field `vorticity` (a function of
    (M, 2) points) and the previous row (None at the first); `measure` fits the quantity
    from the stored rows. `columns` are the diagnostics columns the theory adds."""

    quantity = ""
    column = ""
    vortices = 2

    @property
    def columns(self) -> tuple:
        out = [self.column]
        for k in range(1, self.vortices + 1):
            out += [f"vortex{k}_x", f"vortex{k}_y"]
        return tuple(out)

    def observe(self, blobs, vorticity, previous):
        raise NotImplementedError

    def row(self, blobs, vorticity, previous) -> dict:
        """This theory's columns of one diagnostics row."""
        value, centroids = self.observe(blobs, vorticity, previous)
        row = {self.column: value}
        for k, c in enumerate(centroids, start=1):
            row[f"vortex{k}_x"], row[f"vortex{k}_y"] = float(c[0]), float(c[1])
        return row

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

    def observe(self, blobs, vorticity, previous):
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

    def observe(self, blobs, vorticity, previous):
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
    vortices = 1

    def __init__(self, element):
        a, b = element.semi_axes
        self.expected = element.vorticity * a * b / (a + b) ** 2

    def observe(self, blobs, vorticity, previous):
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

    def observe(self, blobs, vorticity, previous):
        w = np.abs(blobs.circulation)
        c = centroid(blobs.positions, w)
        angle = orientation(blobs.positions, w, c)
        e = np.array([math.cos(angle), math.sin(angle)])
        s = np.linspace(-1.5 * self.b0, 1.5 * self.b0, 601)
        omega = np.abs(vorticity(c + s[:, None] * e))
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
