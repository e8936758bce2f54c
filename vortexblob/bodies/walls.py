"""The bodies' walls as the blobs meet them.

A step keeps its blobs outside the bodies (`Wall.reflect`), puts the remeshed lattice's
nodes inside a body back into the fluid (`Wall.onto_fluid_nodes`), lets PSE exchange with
the blobs' mirror images across the wall (`Wall.mirrors`, the zero-flux condition), and
sheds the step's wall flux onto the fluid nodes (`Wall.shed`); the wall estimate of the
friction reads the wall vorticity (`Wall.wall_vorticity`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from .. import neighbors
from .geometry import Panels, panel_frame


@njit(parallel=True, cache=True)
def nearest_panels(x, y, ax, ay, tx, ty, length, index, depth):
    """For each point the nearest panel (distance to the segment) and the signed distance
    to that panel's line along its outward normal (negative inside)."""
    for i in prange(x.size):
        best = np.inf
        k = 0
        for p in range(ax.size):
            xi, eta = panel_frame(x[i], y[i], ax[p], ay[p], tx[p], ty[p])
            s = min(max(xi, 0.0), length[p])
            d = (xi - s) ** 2 + eta * eta
            if d < best:
                best = d
                k = p
        index[i] = k
        depth[i] = -panel_frame(x[i], y[i], ax[k], ay[k], tx[k], ty[k])[1]



class NodeNearest:
    """The nearest panel and the signed distance of the lattice nodes x = h (i, j) in each
    body's box widened by `margin` spacings (one table a body, so that bodies far apart
    keep no nodes between them), each found when first asked and kept. A point is taken
    for a node only where it is h (i, j) to the last bit, so that what is kept is what the
    search gives for it; other points are searched every time."""

    def __init__(self, shapes, spacing, margin):
        self.spacing = float(spacing)
        self.boxes = []
        for b in shapes:
            lo = np.floor(b.nodes.min(axis=0) / spacing).astype(np.int64) - margin
            hi = np.ceil(b.nodes.max(axis=0) / spacing).astype(np.int64) + margin
            shape = tuple(int(n) for n in hi - lo + 1)
            self.boxes.append((lo, shape, np.full(shape, -1, np.int64), np.zeros(shape)))

    def lookup(self, points, search):
        """(index, depth) at `points` by `search(points)` (`Wall._nearest`), kept for
        the nodes (in the first box that holds them)."""
        h = self.spacing
        key = np.rint(points / h)
        node_like = np.all(key * h == points, axis=1)
        with np.errstate(invalid="ignore"):
            key = key.astype(np.int64)
        index = np.empty(len(points), np.int64)
        depth = np.empty(len(points))
        left = node_like.copy()  # the nodes no box has answered yet
        for lo, shape, kept_index, kept_depth in self.boxes:
            k = key - lo
            node = left & np.all((k >= 0) & (k < shape), axis=1)
            if not node.any():
                continue
            a, b = k[node, 0], k[node, 1]
            new = kept_index[a, b] < 0
            if new.any():
                found, d = search(points[node][new])
                kept_index[a[new], b[new]] = found
                kept_depth[a[new], b[new]] = d
            index[node], depth[node] = kept_index[a, b], kept_depth[a, b]
            left &= ~node
        searched = left | ~node_like
        if searched.any():
            index[searched], depth[searched] = search(points[searched])
        return index, depth


#: The 3 x 3 block of lattice offsets an interior node's circulation is handed over to,
#: and the index of its centre.
BLOCK = np.array([(i, j) for i in (-1, 0, 1) for j in (-1, 0, 1)], float)
CENTRE = 4


class Wall:
    """The bodies' walls as the blobs meet them: which points are inside, blobs reflected
    out, the mirror images of the zero-flux condition, lattice nodes inside moved out, the
    wall vorticity, and the wall flux of a step onto the lattice nodes."""

    #: Whether the walls stay where they are (the bodies' component clears it for moving
    #: bodies): the nearest panel of a lattice node is then found once and kept
    #: (`nearest`).
    at_rest = True
    #: The kept nearest panels cover the bodies' boxes widened by this many spacings.
    NODE_MARGIN = 16

    def __init__(self, shapes, spacing, viscosity, dt):
        self.shapes = list(shapes)
        self.panels = Panels.of(self.shapes)
        self.spacing = float(spacing)
        self.viscosity = float(viscosity)
        self.dt = float(dt)
        self._flux_weights = None
        self._node_nearest = None

    def moved(self, shapes):
        """The walls at the bodies' new poses (the flux weights and the nodes' nearest
        panels found again when asked)."""
        self.shapes = list(shapes)
        self.panels = Panels.of(self.shapes)
        self._flux_weights = None
        self._node_nearest = None

    # ---- keeping blobs outside ---------------------------------------------------

    def inside(self, points) -> np.ndarray:
        points = np.asarray(points, float).reshape(-1, 2)
        mask = np.zeros(len(points), bool)
        for b in self.shapes:
            mask |= b.contains(points)
        return mask

    def nearest(self, points):
        """(index of the nearest panel, signed distance to its line, negative inside). For
        walls at rest, the answer at a lattice node h (i, j) near a body is kept the first
        time it is asked (`NodeNearest`): the same numbers, found once."""
        points = np.asarray(points, float).reshape(-1, 2)
        if not self.at_rest or len(points) == 0:
            return self._nearest(points)
        if self._node_nearest is None:
            self._node_nearest = NodeNearest(self.shapes, self.spacing, self.NODE_MARGIN)
        return self._node_nearest.lookup(points, self._nearest)

    def _nearest(self, points):
        p = self.panels
        index = np.empty(len(points), np.int64)
        depth = np.empty(len(points))
        nearest_panels(np.ascontiguousarray(points[:, 0]), np.ascontiguousarray(points[:, 1]),
                       p.ax, p.ay, p.tx, p.ty, p.length, index, depth)
        return index, depth

    def reflect(self, positions) -> np.ndarray:
        """Points inside a body mirrored across the nearest panel's line."""
        positions = np.array(positions, float)
        inner = np.flatnonzero(self.inside(positions))
        if inner.size:
            index, depth = self.nearest(positions[inner])
            positions[inner] -= 2.0 * depth[:, None] * self.panels.normals[index]
        return positions

    def in_boxes(self, positions, distance) -> np.ndarray:
        """The indices of the points in some body's bounding box widened by `distance`."""
        close = np.zeros(len(positions), bool)
        for b in self.shapes:
            lo, hi = b.nodes.min(axis=0) - distance, b.nodes.max(axis=0) + distance
            close |= np.all((positions >= lo) & (positions <= hi), axis=1)
        return np.flatnonzero(close)

    def mirrors(self, positions, distance):
        """(images, normals), each (N, 2): each fluid point's image 2 p - x through its
        nearest point p on the wall (across the nearest panel's line, or through the vertex
        where that is nearest) where the point lies within `distance` of the wall and the
        image inside a body, and the wall's outward normal at p, (x - p) / |x - p| (the
        panel's normal for a point on the wall); NaN rows elsewhere."""
        positions = np.asarray(positions, float)
        out = np.full(positions.shape, np.nan)
        facing = np.full(positions.shape, np.nan)
        close = self.in_boxes(positions, distance)
        if close.size == 0:
            return out, facing
        # nearer than `distance` to a panel: nearer than distance + half its length to its
        # midpoint
        p = self.panels
        close = close[neighbors.near_any(positions[close], p.midpoints,
                                         distance + 0.5 * p.length.max())]
        index, depth = self.nearest(positions[close])
        start = np.column_stack((p.ax, p.ay))[index]
        tangent = np.column_stack((p.tx, p.ty))[index]
        along = np.clip(((positions[close] - start) * tangent).sum(axis=1), 0.0, p.length[index])
        offset = positions[close] - (start + along[:, None] * tangent)
        image = positions[close] - 2.0 * offset
        gap = np.hypot(*offset.T)
        keep = (depth >= 0.0) & (gap < distance)
        keep[keep] = self.inside(image[keep])
        out[close[keep]] = image[keep]
        on = gap <= 1e-12 * self.spacing
        offset[on] = p.normals[index[on]]
        facing[close[keep]] = offset[keep] / np.hypot(*offset[keep].T)[:, None]
        return out, facing

    def onto_fluid_nodes(self, positions, circulation):
        """Lattice blobs (x = h (i, j)) with the circulation of the nodes inside a body
        handed to the fluid, circulation and linear impulse kept; blobs on one node merged.

        Interior node x_m's circulation Gamma_m goes to the fluid nodes c_k of the 3 x 3
        block around the fluid node nearest its mirror image (pushed out by h along the
        wall normal while still inside), those on the same side of the wall (their nearest
        panel's normal at less than a right angle to x_m's), in the least-squares shares
        q_k = a + b . (c_k - x_m) with sum q_k = Gamma_m and sum q_k (c_k - x_m) = 0: the
        shares keep the node's circulation and its first moments, so the handover moves no
        impulse. Where the block's fluid nodes lie on one line the mirror node takes it all
        (circulation kept, impulse not)."""
        h = self.spacing
        positions = np.asarray(positions, float)
        inner = self.inside(positions)
        if not inner.any():
            return merge_nodes(positions, circulation, h)
        x, gamma = positions[inner], circulation[inner]
        index, depth = self.nearest(x)
        n = self.panels.normals[index]
        mirror = x - 2.0 * depth[:, None] * n
        moved = np.rint(mirror / h) * h
        for k in range(1, 9):
            still = self.inside(moved)
            if not still.any():
                break
            moved[still] = np.rint((mirror[still] + k * h * n[still]) / h) * h
        else:
            raise RuntimeError("a lattice node could not be moved out of a body")
        nodes, shares = self._handover(x, gamma, moved, n)
        return merge_nodes(np.vstack((positions[~inner], nodes)),
                           np.concatenate((circulation[~inner], shares)), h)

    def _handover(self, x, gamma, centre, normal):
        """(nodes, circulation): Gamma_m spread over the fluid nodes of the block around
        centre_m on x_m's side of the wall, keeping sum and first moments about x_m
        (`onto_fluid_nodes`)."""
        h = self.spacing
        m = len(x)
        block = centre[:, None, :] + BLOCK[None, :, :] * h            # (M, K, 2)
        flat = block.reshape(-1, 2)
        fluid = ~self.inside(flat)
        own, _ = self.nearest(flat)
        same = (self.panels.normals[own] * np.repeat(normal, len(BLOCK), axis=0)).sum(axis=1)
        use = (fluid & (same > 0.0)).reshape(m, len(BLOCK))
        use[:, CENTRE] = True  # the mirror node itself is in the fluid, on x_m's side
        offset = (block - x[:, None, :]) / h
        basis = np.concatenate((np.ones((m, len(BLOCK), 1)), offset), axis=2) * use[..., None]
        gram = np.einsum("mki,mkj->mij", basis, basis)
        solvable = np.abs(np.linalg.det(gram)) > 1e-9 * np.abs(gram).max(axis=(1, 2)) ** 3
        weights = np.zeros((m, len(BLOCK)))
        weights[~solvable, CENTRE] = 1.0
        if solvable.any():
            unit = np.zeros((int(solvable.sum()), 3, 1))
            unit[:, 0, 0] = 1.0
            lam = np.linalg.solve(gram[solvable], unit)[..., 0]
            weights[solvable] = np.einsum("mki,mi->mk", basis[solvable], lam)
        taken = use.ravel()
        return flat[taken], (weights * gamma[:, None]).ravel()[taken]

    def wall_vorticity(self, positions, omega, radius=4.0) -> np.ndarray:
        """omega at the panel midpoints from the blob values omega_j = Omega_j / dV_j: at
        each midpoint the weighted least-squares quadratic in the wall's normal and
        tangential offsets (z, s) through the blobs within radius spacings (weights
        exp(-4 r^2 / (radius h)^2)), its value at the wall. A quadratic follows the wall
        layer's curved profile where the normalised blob sum (exact for constants only) is
        biased by the layer's gradient at the wall. A blob whose nearest panel's normal
        makes a right angle or more with the panel's (the other side of a thin section)
        is left out of its fit."""
        p = self.panels
        out = np.zeros(len(p))
        if len(positions) == 0:
            return out
        fit_radius = radius * self.spacing
        candidates = self.in_boxes(positions, fit_radius)
        panel, blob = neighbors.ball_pairs(positions[candidates], p.midpoints, fit_radius)
        blob = candidates[blob]
        near, local = np.unique(blob, return_inverse=True)
        own, _ = self.nearest(positions[near])
        n = p.normals[panel]
        side = (p.normals[own[local]] * n).sum(axis=1) > 0.0
        panel, blob, n = panel[side], blob[side], n[side]
        d = positions[blob] - p.midpoints[panel]
        z = d[:, 0] * n[:, 0] + d[:, 1] * n[:, 1]
        s = d[:, 1] * n[:, 0] - d[:, 0] * n[:, 1]
        r = fit_radius
        basis = np.column_stack((np.ones_like(z), z, s, z * z, z * s, s * s)) / \
            np.array([1.0, r, r, r ** 2, r ** 2, r ** 2])
        w = np.exp(-4.0 * (z * z + s * s) / (fit_radius * fit_radius))
        normal = np.zeros((len(p), 6, 6))
        np.add.at(normal, panel, w[:, None, None] * basis[:, :, None] * basis[:, None, :])
        rhs = np.zeros((len(p), 6))
        np.add.at(rhs, panel, (w * omega[blob])[:, None] * basis)
        fit = np.einsum("pij,pj->pi", np.linalg.pinv(normal, rcond=1e-10), rhs)
        return fit[:, 0]

    # ---- the wall flux -----------------------------------------------------------

    @property
    def flux_depth(self) -> float:
        """How far from the wall the flux of one step is spread: six diffusion lengths
        sqrt(nu dt), at least three spacings."""
        return max(3.0 * self.spacing, 6.0 * math.sqrt(self.viscosity * self.dt))

    def flux_weights(self):
        """(nodes (M, 2), weights (M, P)): the share of panel p's circulation that node i
        receives. Panel p's sheet diffuses for dt into the half space: the 1D heat kernel
        exp(-z^2 / 4 nu dt) / sqrt(pi nu dt) of the wall distance z, integrated over the
        node's cell in z, times the fraction of the cell's extent along the panel that
        lies on it; every column sums to one, so circulation is kept exactly."""
        if self._flux_weights is not None:
            return self._flux_weights
        h, depth = self.spacing, self.flux_depth
        p = self.panels
        nodes = []
        for b in self.shapes:
            lo = np.floor((b.nodes.min(axis=0) - depth - h) / h).astype(int)
            hi = np.ceil((b.nodes.max(axis=0) + depth + h) / h).astype(int)
            i, j = np.meshgrid(np.arange(lo[0], hi[0] + 1), np.arange(lo[1], hi[1] + 1),
                               indexing="ij")
            nodes.append(np.column_stack((i.ravel(), j.ravel())) * h)
        nodes = np.unique(np.concatenate(nodes), axis=0)
        nodes = nodes[~self.inside(nodes)]
        _, distance = self.nearest(nodes)
        nodes = nodes[distance <= depth + h]
        from scipy.sparse import csr_matrix
        from scipy.special import erf

        # the node-panel pairs within the flux's depth of each panel
        panel, node = neighbors.ball_pairs(nodes, p.midpoints, 0.5 * p.length + depth + 2 * h)
        d = nodes[node] - np.column_stack((p.ax, p.ay))[panel]
        xi = d[:, 0] * p.tx[panel] + d[:, 1] * p.ty[panel]
        zeta = d[:, 0] * p.ty[panel] - d[:, 1] * p.tx[panel]
        length = p.length[panel]
        along = np.clip(np.minimum(xi + 0.5 * h, length) - np.maximum(xi - 0.5 * h, 0.0),
                        0.0, None) / h
        scale = 2.0 * math.sqrt(self.viscosity * self.dt)
        across = erf(np.maximum(zeta + 0.5 * h, 0.0) / scale) - \
            erf(np.maximum(zeta - 0.5 * h, 0.0) / scale)
        w = along * across
        weights = csr_matrix((w, (node, panel)), shape=(len(nodes), len(p)))
        total = np.asarray(weights.sum(axis=0)).ravel()
        if not np.all(total > 0):
            raise RuntimeError("a panel has no fluid node to receive its flux")
        weights = csr_matrix(weights.multiply(1.0 / total[None, :]))
        used = np.flatnonzero(np.diff(weights.indptr) > 0)   # nodes some panel feeds
        nodes, weights = nodes[used], weights[used]
        if self.keep_flux_moments:
            weights = self._keep_moments(nodes, weights, scale / math.sqrt(math.pi))
        self._flux_weights = (nodes, weights)
        return self._flux_weights

    #: Whether each panel's flux keeps its first moments (`_keep_moments`): set for
    #: moving walls, whose offset from the lattice changes from step to step.
    keep_flux_moments = False

    def _keep_moments(self, nodes, weights, depth):
        """The weights rescaled node by node, w_i (c + b . (x_i - m_p) / h), so that each
        panel's flux keeps its circulation and lands with its centroid at m_p + depth n_p:
        the panel's midpoint, at the mean depth of the half-space heat kernel (s / sqrt(pi),
        s = 2 sqrt(nu dt)). The cells' discrete moments otherwise depend on the wall's
        offset from the lattice, which a moving wall changes every step. A panel whose
        nodes lie on one line keeps its weights."""
        from scipy.sparse import csc_matrix

        p = self.panels
        h = self.spacing
        w = csc_matrix(weights)
        panel = np.repeat(np.arange(len(p)), np.diff(w.indptr))
        node = w.indices
        r = (nodes[node] - p.midpoints[panel]) / h
        basis = np.column_stack((np.ones(len(node)), r))                 # (E, 3)
        gram = np.zeros((len(p), 3, 3))
        np.add.at(gram, panel, w.data[:, None, None] * basis[:, :, None] * basis[:, None, :])
        target = np.column_stack((np.ones(len(p)), depth * p.normals / h))
        coefficients = np.zeros((len(p), 3))
        coefficients[:, 0] = 1.0
        scale = np.abs(gram).max(axis=(1, 2))
        solvable = np.abs(np.linalg.det(gram)) > 1e-9 * scale ** 3  # nodes not on one line
        coefficients[solvable] = np.linalg.solve(gram[solvable],
                                                 target[solvable, :, None])[..., 0]
        data = w.data * (basis * coefficients[panel]).sum(axis=1)
        from scipy.sparse import csr_matrix

        return csr_matrix(csc_matrix((data, node, w.indptr), shape=w.shape))

    def shed(self, positions, circulation, gamma):
        """The blobs after the sheet gamma has left the wall onto the fluid nodes."""
        nodes, weights = self.flux_weights()
        shed = weights @ (gamma * self.panels.length)
        return merge_nodes(np.vstack((positions, nodes)),
                           np.concatenate((circulation, shed)), self.spacing)



def merge_nodes(positions, circulation, h):
    """Blobs on lattice nodes x = h (i, j) with those on one node summed."""
    unique, total = sum_by_key(np.rint(np.asarray(positions) / h).astype(np.int64),
                               circulation)
    return unique * h, total


#: sum_by_key counts on a dense box of nodes up to this many per key, else sorts.
DENSE_BOX_PER_KEY = 8


def sum_by_key(keys, values):
    """(the distinct (N, 2) integer keys in lexicographic order, the values of each summed
    in their given order). Keys are numbered row by row in their bounding box; where the
    box holds at most DENSE_BOX_PER_KEY nodes a key, occupancy is counted on it (no sort),
    else the numbers are sorted."""
    keys = np.asarray(keys, np.int64).reshape(-1, 2)
    if len(keys) == 0:
        return keys.copy(), np.zeros(0)
    lo = keys.min(axis=0)
    shape = keys.max(axis=0) - lo + 1
    flat = (keys[:, 0] - lo[0]) * shape[1] + (keys[:, 1] - lo[1])
    size = int(shape[0]) * int(shape[1])
    if size <= DENSE_BOX_PER_KEY * len(keys):
        unique = np.flatnonzero(np.bincount(flat, minlength=size))
        index = np.full(size, -1, np.int64)
        index[unique] = np.arange(len(unique))
        inverse = index[flat]
    else:
        unique, inverse = np.unique(flat, return_inverse=True)
    nodes = np.column_stack((unique // shape[1] + lo[0], unique % shape[1] + lo[1]))
    return nodes, np.bincount(inverse, weights=values, minlength=len(unique))

