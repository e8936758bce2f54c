"""The vorticity redistribution method (Shankar & van Dommelen, J. Comput. Phys. 127
(1996) 88-109): each step every blob hands fractions f_ij of its circulation to the
blobs near it, the fractions non-negative and carrying the heat kernel's moments over
the step,

    sum_j f_ij (x_j - x_i)^p (y_j - y_i)^q = E[X^p] E[Y^q],  p + q <= order,

X, Y ~ N(0, 2 nu dt): one, zero odd moments, 2 nu dt, 12 (nu dt)^2, ... (6 equations at
order 2, 10 at 3, 15 at 4). So the total circulation and the linear impulse are kept and
the second moment sum Omega |x - c|^2 grows by exactly 4 nu dt sum Omega each step, as
the heat equation's does; no lattice, no overlap and no step limit are needed.

The fractions of blob i: the Gaussian-weighted least-norm solution f = W A^T (A W A^T)^-1 b
of the moment equations A f = b over the blobs within the radius (a polynomial times the
weight exp(-r^2 / (4 nu dt + h^2)): smooth where the neighbourhood is full), else the
non-negative least-squares solution (Lawson & Hanson); where neither is an exact,
non-negative solution (a one-sided neighbourhood at the edge of the vorticity), new blobs
of zero circulation are inserted one at a time at the emptiest of a ring of sites around
the blob until one is. Blobs weaker than `threshold` times the strongest keep their
circulation (their share of the diffusion is below the threshold). Afterwards weak blobs
closer than MERGE_DISTANCE h to another of the same sign are merged with it at their
circulation-weighted centre (circulation and linear impulse kept), and blobs left with no
circulation are removed, so that the count follows the vorticity's support.

The solves run in parallel over the blobs; the insertions in blob order, one blob at a
time (each sees the blobs inserted before it): the result is independent of the thread
count.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit, prange

from . import neighbors

ORDERS = (2, 3, 4)
#: The neighbourhood radius: max(RADIUS_SPACING[order] h, RADIUS_DIFFUSION sqrt(nu dt)).
RADIUS_SPACING = {2: 1.6, 3: 2.5, 4: 2.5}
RADIUS_DIFFUSION = 3.5
#: Insertion sites: 12 per ring (two hexagons, 30 degrees apart) at RINGS times
#: max(h, sqrt(2 nu dt)) from the blob.
RINGS = (1.0, 1.85, 2.7)
SITES_PER_RING = 12
#: A site is taken when a blob lies closer to it than this fraction of the ring radius.
INSERT_CLEARANCE = 0.3
#: At most this many blobs inserted for one blob in one step.
MAX_INSERTIONS = 36
#: Fourth moments need neighbours close enough: a fraction at distance r adds r^2 times
#: its share of the second moment to the fourth, so with the nearest blobs a spacing away
#: E[X^4] = 3 E[X^2]^2 needs nu dt / h^2 >= 1/6; below this the fourth-order system has
#: no non-negative solution on the lattice and the order is refused.
MIN_DIFFUSION_NUMBER_ORDER4 = 1.0 / 6.0
#: A solution is exact when every moment equation holds to this (in units of the
#: radius, where every right-hand side is at most 1).
RESIDUAL = 1e-12
#: Blobs closer than this many spacings with circulations of one sign are merged where
#: the weaker carries under MERGE_WEAK times the strongest blob's circulation (the weak
#: blobs inserted at the edge of the vorticity; a merge moves the second moment by
#: -O1 O2 d^2 / (O1 + O2)).
MERGE_DISTANCE = 0.3
MERGE_WEAK = 1e-8
#: Inserted blobs near one blob that its neighbourhood can hold beyond its old neighbours.
_NEW_NEAR = 96


def moment_targets(order, h_nu, radius):
    """(px, py, b): the exponents p, q with p + q <= order and the heat kernel's moments
    E[X^p] E[Y^q] over one step, in units of the radius."""
    def gaussian(k):  # E[Z^k] for Z ~ N(0, 2): 2^(k/2) (k - 1)!!
        return 0.0 if k % 2 else 2.0 ** (k // 2) * math.prod(range(k - 1, 0, -2))
    px, py, b = [], [], []
    for total in range(order + 1):
        for q in range(total + 1):
            p = total - q
            px.append(p)
            py.append(q)
            b.append(gaussian(p) * gaussian(q) * (h_nu / radius) ** total)
    return np.array(px, np.int64), np.array(py, np.int64), np.array(b)


def ring_sites():
    """(S, 2) insertion sites around the origin, in units of the ring radius."""
    out = []
    for ring, radius in enumerate(RINGS):
        for k in range(SITES_PER_RING):
            # one hexagon, then the one between it: evenly spread as they are used
            angle = 2.0 * math.pi * ((k % 6) / 6.0 + (k // 6) / 12.0 + ring / 24.0)
            out.append((radius * math.cos(angle), radius * math.sin(angle)))
    return np.array(out)


# ---- small dense solvers (K <= 15 equations) ---------------------------------------

@njit(cache=True)
def _solve_square(G, rhs, out):
    """out = G^-1 rhs by Gaussian elimination with partial pivoting; False if singular."""
    n = rhs.size
    a = G.copy()
    r = rhs.copy()
    scale = 0.0
    for i in range(n):
        scale = max(scale, abs(a[i, i]))
    for c in range(n):
        p = c
        for i in range(c + 1, n):
            if abs(a[i, c]) > abs(a[p, c]):
                p = i
        if abs(a[p, c]) <= 1e-14 * scale:
            return False
        if p != c:
            for k in range(n):
                a[c, k], a[p, k] = a[p, k], a[c, k]
            r[c], r[p] = r[p], r[c]
        for i in range(c + 1, n):
            m = a[i, c] / a[c, c]
            for k in range(c, n):
                a[i, k] -= m * a[c, k]
            r[i] -= m * r[c]
    for i in range(n - 1, -1, -1):
        s = r[i]
        for k in range(i + 1, n):
            s -= a[i, k] * out[k]
        out[i] = s / a[i, i]
    return True


@njit(cache=True)
def _residual(A, f, b):
    worst = 0.0
    for k in range(b.size):
        s = -b[k]
        for j in range(f.size):
            s += A[k, j] * f[j]
        worst = max(worst, abs(s))
    return worst


@njit(cache=True)
def _least_norm(A, w, b, f):
    """f = W A^T (A W A^T)^-1 b; True if it is an exact non-negative solution."""
    K, m = A.shape
    G = np.zeros((K, K))
    for k in range(K):
        for l in range(k, K):
            s = 0.0
            for j in range(m):
                s += A[k, j] * w[j] * A[l, j]
            G[k, l] = s
            G[l, k] = s
    lam = np.empty(K)
    if not _solve_square(G, b, lam):
        return False
    for j in range(m):
        s = 0.0
        for k in range(K):
            s += A[k, j] * lam[k]
        f[j] = w[j] * s
        if f[j] < 0.0:
            return False
    return _residual(A, f, b) <= RESIDUAL


@njit(cache=True)
def _nnls(A, b, f):
    """Lawson & Hanson's non-negative least squares; True if A f = b exactly."""
    K, m = A.shape
    passive = np.zeros(m, np.bool_)
    banned = np.zeros(m, np.bool_)  # columns whose entry came out non-positive at once
    f[:] = 0.0
    z = np.empty(m)
    grad = np.empty(m)
    r = np.empty(K)
    for _ in range(3 * m + 10):
        worst = 0.0
        for k in range(K):  # grad = A^T (b - A f)
            s = b[k]
            for l in range(m):
                s -= A[k, l] * f[l]
            r[k] = s
            worst = max(worst, abs(s))
        if worst <= 0.01 * RESIDUAL:  # solved: adding columns would only add round-off
            break
        for j in range(m):
            s = 0.0
            for k in range(K):
                s += A[k, j] * r[k]
            grad[j] = s
        best, jbest = 1e-15, -1
        for j in range(m):
            if not passive[j] and not banned[j] and grad[j] > best:
                best, jbest = grad[j], j
        if jbest < 0:
            break
        passive[jbest] = True
        for inner in range(m + 1):
            idx = np.flatnonzero(passive)
            n = idx.size
            G = np.empty((n, n))
            rhs = np.empty(n)
            for u in range(n):
                for v in range(n):
                    s = 0.0
                    for k in range(K):
                        s += A[k, idx[u]] * A[k, idx[v]]
                    G[u, v] = s + (1e-14 if u == v else 0.0)
                s = 0.0
                for k in range(K):
                    s += A[k, idx[u]] * b[k]
                rhs[u] = s
            zp = np.empty(n)
            if not _solve_square(G, rhs, zp):  # dependent columns: keep what f is
                return _residual(A, f, b) <= RESIDUAL
            z[:] = 0.0
            for u in range(n):
                z[idx[u]] = zp[u]
            if inner == 0 and z[jbest] <= 0.0:  # degenerate: leave that column out
                passive[jbest] = False
                banned[jbest] = True
                break
            if zp.min() > 0.0:
                f[:] = z
                break
            alpha, jmin = 1.0, -1
            for u in range(n):
                j = idx[u]
                if z[j] <= 0.0:
                    step = f[j] / (f[j] - z[j])
                    if step < alpha:
                        alpha, jmin = step, j
            for j in range(m):
                if passive[j]:
                    f[j] += alpha * (z[j] - f[j])
            if jmin >= 0:  # the entry that reached its bound leaves the passive set
                f[jmin] = 0.0
                passive[jmin] = False
            for j in range(m):
                if passive[j] and f[j] <= 0.0:
                    f[j] = 0.0
                    passive[j] = False
    return _residual(A, f, b) <= RESIDUAL


@njit(cache=True)
def _fractions(dx, dy, px, py, b, inv_radius, width2, f):
    """Fractions of a blob over neighbours at offsets (dx, dy) (its own among them):
    the path that gave an exact non-negative solution (f then holds it): 1 the
    least-norm solution, 2 NNLS; 0 none."""
    m = dx.size
    K = b.size
    if m == 0:
        return 0
    A = np.empty((K, m))
    w = np.empty(m)
    for j in range(m):
        u = dx[j] * inv_radius
        v = dy[j] * inv_radius
        for k in range(K):
            A[k, j] = u ** px[k] * v ** py[k]
        w[j] = math.exp(-(dx[j] * dx[j] + dy[j] * dy[j]) / width2)
    if m >= K and _least_norm(A, w, b, f):
        return 1
    if _nnls(A, b, f):
        return 2
    return 0


# ---- the step -------------------------------------------------------------------

@njit(parallel=True, cache=True)
def _solve_all(x, y, strength, weak, offsets, sources, px, py, b, inv_radius, width2, frac,
               status, path):
    """Fractions of every blob over its neighbour list (CSR offsets / sources). status:
    0 solved, 1 no exact non-negative solution, 2 too weak (keeps its circulation); path:
    the solution's path of `_fractions` (1, 2), 0 where none."""
    for i in prange(x.size):
        k0, k1 = offsets[i], offsets[i + 1]
        if abs(strength[i]) < weak:
            for k in range(k0, k1):
                frac[k] = 1.0 if sources[k] == i else 0.0
            status[i] = 2
            continue
        m = k1 - k0
        dx = np.empty(m)
        dy = np.empty(m)
        for k in range(m):
            dx[k] = x[sources[k0 + k]] - x[i]
            dy[k] = y[sources[k0 + k]] - y[i]
        f = np.empty(m)
        path[i] = _fractions(dx, dy, px, py, b, inv_radius, width2, f)
        if path[i] > 0:
            frac[k0:k1] = f
            status[i] = 0
        else:
            frac[k0:k1] = 0.0
            status[i] = 1


@njit(inline="always", cache=True)
def _nearest_block(best, order, k0, k1, data):
    xs, ys, x, y = data
    for k in range(k0, k1):
        j = order[k]
        d = (xs[j] - x) ** 2 + (ys[j] - y) ** 2
        if d < best:
            best = d
    return best


@njit(cache=True)
def _insert_all(x, y, cells, failed, offsets, sources, px, py, b, inv_radius, width2, radius,
                sites, ring, max_insertions, new_x, new_y, out_target, out_frac, out_start):
    """For each failed blob in turn: insert blobs of zero circulation at the emptiest
    site until an exact non-negative solution exists. New blobs k are numbered n + k;
    the fractions of failed blob number q are out_frac[out_start[q]:out_start[q + 1]] to
    out_target[...]. Returns (new blobs, blobs still unsolved)."""
    n = x.size
    n_new = 0
    unsolved = 0
    at = 0
    r2 = radius * radius
    for q in range(failed.size):
        i = failed[q]
        out_start[q] = at
        k0, k1 = offsets[i], offsets[i + 1]
        cap = (k1 - k0) + _NEW_NEAR + max_insertions
        tx = np.empty(cap)
        ty = np.empty(cap)
        target = np.empty(cap, np.int64)
        m = 0
        for k in range(k0, k1):
            target[m] = sources[k]
            tx[m] = x[sources[k]]
            ty[m] = y[sources[k]]
            m += 1
        for k in range(n_new):
            if m >= (k1 - k0) + _NEW_NEAR:
                break
            ddx = new_x[k] - x[i]
            ddy = new_y[k] - y[i]
            if ddx * ddx + ddy * ddy < r2:
                target[m] = n + k
                tx[m] = new_x[k]
                ty[m] = new_y[k]
                m += 1
        solved = False
        f = np.empty(0)
        for _ in range(max_insertions + 1):
            dx = tx[:m] - x[i]
            dy = ty[:m] - y[i]
            f = np.empty(m)
            if _fractions(dx, dy, px, py, b, inv_radius, width2, f) > 0:
                solved = True
                break
            if n_new >= new_x.size or m >= cap:
                break
            # the site farthest from every blob, old or inserted (up to one ring radius)
            best, sbest = -1.0, 0
            for s in range(sites.shape[0]):
                sx = x[i] + ring * sites[s, 0]
                sy = y[i] + ring * sites[s, 1]
                nearest = neighbors.gather(cells, sx, sy, ring, _nearest_block, ring * ring,
                                           (x, y, sx, sy))
                for k in range(n_new):
                    nearest = min(nearest, (new_x[k] - sx) ** 2 + (new_y[k] - sy) ** 2)
                if nearest > best:
                    best, sbest = nearest, s
            if best < (INSERT_CLEARANCE * ring) ** 2:  # every site is taken
                break
            new_x[n_new] = x[i] + ring * sites[sbest, 0]
            new_y[n_new] = y[i] + ring * sites[sbest, 1]
            target[m] = n + n_new
            tx[m] = new_x[n_new]
            ty[m] = new_y[n_new]
            m += 1
            n_new += 1
        if solved:
            for j in range(m):
                if f[j] != 0.0:
                    out_target[at] = target[j]
                    out_frac[at] = f[j]
                    at += 1
        else:  # keeps its circulation
            out_target[at] = i
            out_frac[at] = 1.0
            at += 1
            unsolved += 1
    out_start[failed.size] = at
    return n_new, unsolved


@njit(cache=True)
def _merge(x, y, strength, offsets, sources, alive, weak):
    """Merge later blobs into each live blob of their pair list (closer than the merge
    distance, circulations of one sign, the weaker under `weak`) at their
    circulation-weighted centre. Returns the number of merges."""
    merges = 0
    for i in range(x.size):
        if not alive[i] or strength[i] == 0.0:
            continue
        for k in range(offsets[i], offsets[i + 1]):
            j = sources[k]
            if j <= i or not alive[j] or strength[j] == 0.0:
                continue
            if (strength[i] > 0.0) != (strength[j] > 0.0):
                continue
            if min(abs(strength[i]), abs(strength[j])) >= weak:
                continue
            total = strength[i] + strength[j]
            x[i] = (strength[i] * x[i] + strength[j] * x[j]) / total
            y[i] = (strength[i] * y[i] + strength[j] * y[j]) / total
            strength[i] = total
            strength[j] = 0.0
            alive[j] = False
            merges += 1
    return merges


def _neighbour_lists(x, y, radius):
    cells = neighbors.build(x, y, radius)
    return (cells, *neighbors.csr(cells, x, y, x, y, radius))


@dataclass
class StepReport:
    """What one redistribution did: blobs solved as they stood, by insertion, left
    unsolved, too weak to diffuse; blobs inserted and merged; blobs before and after;
    the blobs solved as they stood by each path (least-norm, NNLS)."""
    solved: int
    inserted_for: int
    unsolved: int
    weak: int
    inserted: int
    merged: int
    before: int
    after: int
    paths: tuple = (0, 0)


def redistribute(positions, circulation, h_nu, spacing, order=2, threshold=0.0):
    """One VRM step: (positions, circulation, StepReport) after handing every blob's
    circulation to its neighbours (inserting blobs where needed) and merging."""
    n = circulation.size
    if n == 0 or h_nu == 0.0:
        return positions.copy(), circulation.copy(), StepReport(0, 0, 0, n, 0, 0, n, n)
    radius = max(RADIUS_SPACING[order] * spacing, RADIUS_DIFFUSION * h_nu)
    px, py, b = moment_targets(order, h_nu, radius)
    width2 = 4.0 * h_nu * h_nu + spacing * spacing
    x = np.ascontiguousarray(positions[:, 0], np.float64)
    y = np.ascontiguousarray(positions[:, 1], np.float64)
    strength = np.ascontiguousarray(circulation, np.float64)
    weak = threshold * float(np.abs(strength).max())
    cells, offsets, sources = _neighbour_lists(x, y, radius)
    frac = np.empty(sources.size)
    status = np.empty(n, np.int64)
    path = np.zeros(n, np.int64)
    _solve_all(x, y, strength, weak, offsets, sources, px, py, b, 1.0 / radius, width2,
               frac, status, path)
    failed = np.flatnonzero(status == 1)
    max_ins = MAX_INSERTIONS
    capacity = failed.size * max_ins
    new_x, new_y = np.empty(capacity), np.empty(capacity)
    out_len = int((offsets[failed + 1] - offsets[failed]).sum()) + \
        failed.size * (_NEW_NEAR + max_ins)
    out_target = np.empty(out_len, np.int64)
    out_frac = np.empty(out_len)
    out_start = np.empty(failed.size + 1, np.int64)
    ring = max(spacing, math.sqrt(2.0) * h_nu)
    n_new, unsolved = _insert_all(x, y, cells, failed, offsets, sources, px, py, b, 1.0 / radius,
                                  width2, radius, ring_sites(), ring, max_ins, new_x,
                                  new_y, out_target, out_frac, out_start)
    # every blob's circulation to its targets, summed in blob order
    counts = np.diff(offsets)
    ok = np.repeat(status != 1, counts)
    owner = np.repeat(np.arange(n), counts)
    fail_owner = np.repeat(failed, np.diff(out_start))
    targets = np.concatenate((sources[ok], out_target[:out_start[-1]]))
    amounts = np.concatenate((strength[owner[ok]] * frac[ok],
                              strength[fail_owner] * out_frac[:out_start[-1]]))
    total = n + n_new
    new_strength = np.bincount(targets, weights=amounts, minlength=total)
    all_x = np.concatenate((x, new_x[:n_new]))
    all_y = np.concatenate((y, new_y[:n_new]))
    # merge close blobs of one sign; drop the empty ones
    merge_radius = MERGE_DISTANCE * spacing
    _, moffsets, msources = _neighbour_lists(all_x, all_y, merge_radius)
    alive = np.ones(total, np.bool_)
    merged = _merge(all_x, all_y, new_strength, moffsets, msources, alive,
                    MERGE_WEAK * float(np.abs(new_strength).max()))
    keep = alive & (new_strength != 0.0)
    report = StepReport(int((status == 0).sum()), int(failed.size - unsolved), int(unsolved),
                        int((status == 2).sum()), int(n_new), int(merged), n, int(keep.sum()),
                        tuple(int(c) for c in np.bincount(path, minlength=3)[1:]))
    return np.column_stack((all_x[keep], all_y[keep])), new_strength[keep], report
