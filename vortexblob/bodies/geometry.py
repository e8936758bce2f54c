"""Body shapes: closed counter-clockwise contours of straight panels.

A body is a counter-clockwise polygon of P panels; panel p runs from node p to node
p + 1, with unit tangent t_p (along the contour) and outward normal n_p = (t_y, -t_x).
`panel_frame` gives a point's coordinates in a panel's frame (xi along t from its start,
eta along the inward normal -n), the frame every panel integral and wall distance is
written in.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from numba import njit, prange


@dataclass(frozen=True)
class Body:
    """A closed counter-clockwise contour of straight panels (`nodes[p]` to `nodes[p + 1]`)."""

    nodes: np.ndarray
    reference_length: float

    @property
    def starts(self) -> np.ndarray:
        return self.nodes

    @property
    def ends(self) -> np.ndarray:
        return np.roll(self.nodes, -1, axis=0)

    @property
    def panels(self) -> int:
        return len(self.nodes)

    @property
    def lengths(self) -> np.ndarray:
        return np.hypot(*(self.ends - self.starts).T)

    @property
    def tangents(self) -> np.ndarray:
        return (self.ends - self.starts) / self.lengths[:, None]

    @property
    def normals(self) -> np.ndarray:
        """Outward unit normals."""
        t = self.tangents
        return np.column_stack((t[:, 1], -t[:, 0]))

    @property
    def width(self) -> float:
        """The body's width at its thinnest: the smallest distance between two parallel
        lines that hold it (the least of its convex hull's widths across its edges)."""
        from scipy.spatial import ConvexHull

        hull = self.nodes[ConvexHull(self.nodes).vertices]
        edges = np.roll(hull, -1, axis=0) - hull
        normals = np.column_stack((edges[:, 1], -edges[:, 0])) / np.hypot(*edges.T)[:, None]
        # distance of every hull vertex k from the line of edge e
        offsets = np.einsum("ekc,ec->ek", hull[None, :, :] - hull[:, None, :], normals)
        return float(np.abs(offsets).max(axis=1).min())

    @property
    def area(self) -> float:
        x, y = self.nodes.T
        return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))

    @property
    def centroid(self) -> np.ndarray:
        x, y = self.nodes.T
        x1, y1 = np.roll(x, -1), np.roll(y, -1)
        cross = x * y1 - x1 * y
        return np.array([((x + x1) * cross).sum(), ((y + y1) * cross).sum()]) / (
            3.0 * cross.sum())

    def contains(self, points) -> np.ndarray:
        """True for the points strictly inside the polygon (crossing number)."""
        p = np.asarray(points, float).reshape(-1, 2)
        start, edges = self._slabs
        return _inside(np.ascontiguousarray(p[:, 0]), np.ascontiguousarray(p[:, 1]),
                       np.ascontiguousarray(self.nodes[:, 0]),
                       np.ascontiguousarray(self.nodes[:, 1]), start, edges,
                       np.empty(len(p), np.bool_))

    @functools.cached_property
    def _slabs(self):
        """(start, edges): the edges that reach into each of SLAB_EDGES-edge-wide slabs of
        y over the body's height, slab s's from start[s] to start[s + 1] of `edges` (in
        edge order): a point's crossing number needs only its own slab's edges."""
        y = self.nodes[:, 1]
        lo, hi = np.minimum(y, np.roll(y, -1)), np.maximum(y, np.roll(y, -1))
        slabs = max(1, len(y) // SLAB_EDGES)
        width = (y.max() - y.min()) / slabs or 1.0
        first = np.clip(((lo - y.min()) / width).astype(np.int64), 0, slabs - 1)
        last = np.clip(((hi - y.min()) / width).astype(np.int64), 0, slabs - 1)
        count = last - first + 1
        edge = np.repeat(np.arange(len(y)), count)
        slab = first[edge] + np.arange(len(edge)) - np.repeat(np.cumsum(count) - count, count)
        order = np.argsort(slab, kind="stable")
        start = np.concatenate(([0], np.cumsum(np.bincount(slab, minlength=slabs))))
        return start.astype(np.int64), edge[order].astype(np.int64)


#: Edges per slab of the crossing-number test, on average.
SLAB_EDGES = 8


@njit(parallel=True, cache=True)
def _inside(x, y, nx, ny, start, edges, out):
    m = nx.size
    xlo, xhi, ylo, yhi = nx.min(), nx.max(), ny.min(), ny.max()
    slabs = start.size - 1
    width = (yhi - ylo) / slabs
    if width == 0.0:
        width = 1.0
    for i in prange(x.size):
        out[i] = False
        if x[i] <= xlo or x[i] >= xhi or y[i] <= ylo or y[i] >= yhi:
            continue  # not strictly inside the bounding box
        s = min(max(int((y[i] - ylo) / width), 0), slabs - 1)
        crossings = 0
        for e in range(start[s], start[s + 1]):
            k = edges[e]
            k1 = k + 1 if k + 1 < m else 0
            y0, y1 = ny[k], ny[k1]
            if (y0 > y[i]) != (y1 > y[i]):
                xc = nx[k] + (y[i] - y0) * (nx[k1] - nx[k]) / (y1 - y0)
                if x[i] < xc:
                    crossings += 1
        out[i] = crossings % 2 == 1
    return out


#: Panels longer than this many spacings are refused: the wall flux of a panel would
#: land on too few lattice nodes. The automatic panel counts stay within it.
MAX_PANEL_SPACINGS = 2.0


def panel_count(perimeter: float, spacing: float, panels: int = 0) -> int:
    """The given count, or one panel per spacing of perimeter (at least 8)."""
    if panels:
        return int(panels)
    return max(8, int(math.ceil(perimeter / spacing)))


def circle(center=(0.0, 0.0), radius=1.0, panels=0, spacing=None) -> Body:
    """An inscribed regular polygon; node k at angle 2 pi k / P."""
    n = panel_count(2.0 * math.pi * radius, spacing, panels)
    theta = 2.0 * math.pi * np.arange(n) / n
    nodes = np.column_stack((center[0] + radius * np.cos(theta),
                             center[1] + radius * np.sin(theta)))
    return Body(nodes, 2.0 * radius)


def ellipse(center=(0.0, 0.0), semi_axes=(1.0, 0.5), angle=0.0, panels=0,
            spacing=None) -> Body:
    """Nodes at equal steps of arc length; `angle` in degrees, counter-clockwise, of the
    first semi-axis from x. Reference length: the major axis, 2 max(semi_axes)."""
    a, b = map(float, semi_axes)
    fine = np.linspace(0.0, 2.0 * math.pi, 4097)
    arc = np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(a * np.cos(fine)),
                                                     np.diff(b * np.sin(fine))))))
    n = panel_count(arc[-1], spacing, panels)
    s = np.interp(arc[-1] * np.arange(n) / n, arc, fine)
    local = np.column_stack((a * np.cos(s), b * np.sin(s)))
    return Body(_place(local, center, angle), 2.0 * max(a, b))


def polygon(points, panels=0, spacing=None) -> Body:
    """A counter-clockwise polygon through `points`, each edge cut into panels of about
    the spacing (or `panels` in all, shared in proportion to the edge lengths).
    Reference length: the extent of the points along x (an airfoil's chord in a stream
    along x)."""
    corners = np.asarray(points, float)
    edges = np.roll(corners, -1, axis=0) - corners
    lengths = np.hypot(*edges.T)
    perimeter = float(lengths.sum())
    total = panel_count(perimeter, spacing, panels)
    per_edge = np.maximum(1, np.round(total * lengths / perimeter).astype(int))
    nodes = [corners[k] + edges[k] * (np.arange(m) / m)[:, None]
             for k, m in enumerate(per_edge)]
    return Body(np.concatenate(nodes), float(np.ptp(corners[:, 0])))


def naca4(code="0012", chord=1.0, angle=0.0, center=(0.0, 0.0), panels=0,
          spacing=None) -> Body:
    """A NACA four-digit section with a closed trailing edge (last thickness coefficient
    -0.1036), cosine-spaced nodes, leading edge at `center`, pitched nose up by `angle`
    degrees. Reference length: the chord. The automatic count (`panels` = 0) starts from
    one panel per spacing of a thin section's perimeter, 2.02 chords, and grows where a
    thick or strongly cambered section's longest panel would pass MAX_PANEL_SPACINGS."""
    n = panel_count(2.02 * chord, spacing, panels)
    body = _naca4(code, chord, angle, center, n)
    while not panels and body.lengths.max() > MAX_PANEL_SPACINGS * spacing:
        n = int(math.ceil(n * body.lengths.max() / (MAX_PANEL_SPACINGS * spacing))) + 2
        body = _naca4(code, chord, angle, center, n)
    return body


def _naca4(code, chord, angle, center, n) -> Body:
    m, p, t = int(code[0]) / 100.0, int(code[1]) / 10.0, int(code[2:]) / 100.0
    half = n // 2 + 1
    x = 0.5 * (1.0 - np.cos(np.linspace(0.0, math.pi, half)))
    thickness = 5.0 * t * (0.2969 * np.sqrt(x) - 0.1260 * x - 0.3516 * x ** 2
                           + 0.2843 * x ** 3 - 0.1036 * x ** 4)
    if m > 0.0:
        front = x < p
        camber = np.where(front, m / p ** 2 * (2 * p * x - x ** 2),
                          m / (1 - p) ** 2 * (1 - 2 * p + 2 * p * x - x ** 2))
        slope = np.where(front, 2 * m / p ** 2 * (p - x), 2 * m / (1 - p) ** 2 * (p - x))
    else:
        camber = np.zeros_like(x)
        slope = np.zeros_like(x)
    theta = np.arctan(slope)
    upper = np.column_stack((x - thickness * np.sin(theta), camber + thickness * np.cos(theta)))
    lower = np.column_stack((x + thickness * np.sin(theta), camber - thickness * np.cos(theta)))
    # counter-clockwise: trailing edge, upper surface to the nose, lower surface back
    local = np.concatenate((upper[::-1][:-1], lower[:-1])) * chord
    return Body(_place(local, center, -angle), float(chord))


def _place(local, center, angle_degrees):
    c, s = math.cos(math.radians(angle_degrees)), math.sin(math.radians(angle_degrees))
    return np.column_stack((center[0] + c * local[:, 0] - s * local[:, 1],
                            center[1] + s * local[:, 0] + c * local[:, 1]))



@dataclass(frozen=True)
class Panels:
    """The panels of several bodies, concatenated (body k owns `owner == k`)."""

    ax: np.ndarray
    ay: np.ndarray
    tx: np.ndarray
    ty: np.ndarray
    length: np.ndarray
    owner: np.ndarray

    @classmethod
    def of(cls, bodies) -> "Panels":
        a = np.concatenate([b.starts for b in bodies])
        t = np.concatenate([b.tangents for b in bodies])
        return cls(*(np.ascontiguousarray(v) for v in (a[:, 0], a[:, 1], t[:, 0], t[:, 1])),
                   np.concatenate([b.lengths for b in bodies]),
                   np.concatenate([np.full(b.panels, k) for k, b in enumerate(bodies)]))

    def at(self, fraction) -> np.ndarray:
        """(P, 2) points a fraction of the way along each panel."""
        return np.column_stack((self.ax + fraction * self.length * self.tx,
                                self.ay + fraction * self.length * self.ty))

    @property
    def midpoints(self) -> np.ndarray:
        return self.at(0.5)

    def along_wall(self, first_half, second_half) -> np.ndarray:
        """The integral along each body's wall from its first panel midpoint to every
        midpoint, given each panel's integral over its first half (start to midpoint) and
        its second half (midpoint to end)."""
        out = np.empty(len(self))
        for k in range(int(self.owner.max()) + 1):
            mine = np.flatnonzero(self.owner == k)
            steps = second_half[mine] + np.roll(first_half[mine], -1)
            out[mine] = np.concatenate(([0.0], np.cumsum(steps[:-1])))
        return out

    @property
    def normals(self) -> np.ndarray:
        return np.column_stack((self.ty, -self.tx))

    def __len__(self):
        return self.length.size



@njit(inline="always", cache=True)
def panel_frame(x, y, ax, ay, tx, ty):
    """(xi, eta) of (x, y) in the frame of the panel from (ax, ay) along (tx, ty)."""
    dx = x - ax
    dy = y - ay
    return dx * tx + dy * ty, dy * tx - dx * ty



def _segments_cross(a, b, c, d) -> bool:
    def orient(p, q, r):
        return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])
    return (orient(a, b, c) * orient(a, b, d) < 0) and (orient(c, d, a) * orient(c, d, b) < 0)


def self_intersection(corners):
    """(i, j) of two non-adjacent edges that cross, else None."""
    n = len(corners)
    for i in range(n):
        for j in range(i + 2, n):
            if i == 0 and j == n - 1:
                continue
            if _segments_cross(corners[i], corners[(i + 1) % n], corners[j],
                               corners[(j + 1) % n]):
                return i, j
    return None



def bodies_overlap(a: Body, b: Body) -> bool:
    if a.contains(b.nodes).any() or b.contains(a.nodes).any():
        return True
    p, q = a.starts[:, None], a.ends[:, None]
    r, s = b.starts[None], b.ends[None]

    def orient(u, v, w):
        return (v[..., 0] - u[..., 0]) * (w[..., 1] - u[..., 1]) - \
            (v[..., 1] - u[..., 1]) * (w[..., 0] - u[..., 0])
    cross = (orient(p, q, r) * orient(p, q, s) < 0) & (orient(r, s, p) * orient(r, s, q) < 0)
    return bool(cross.any())

