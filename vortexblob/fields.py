"""Gridded fields of a run for ParaView: `[output] field_spacing` (and `field_extent`).

At every snapshot `fields/step_NNNNNN.vtu` holds, on the uniform grid x = x0 + h_f (i, j):

- `vorticity`: the blob field of Eq. 44, sum_j w(x - x_j) Omega_j;
- `velocity`: the run's own velocity (its method and tolerance, the free stream and the
  bodies' sheet included);
- `stream_function`: psi with (u, v) = (d psi / dy, -d psi / dx): the free-space
  convolution of the gridded vorticity with -(1 / 2 pi) ln r (a zero-padded FFT, the
  logarithm averaged over the cell at r = 0: second order in h_f, from the vorticity
  inside the extent), plus the free stream's U_x y - U_y x and the bodies' sheet;
- `fluid`: 1 outside the bodies, 0 inside, where the other arrays are set to 0;
- `exact_vorticity` and `error` (blob minus exact) where the scene has a closed form.

`fields.pvd` indexes the snapshots with their times.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

#: A field grid of more points than this is refused (input) or, for the automatic extent,
#: coarsened to it.
MAX_FIELD_POINTS = 4_000_000
#: The automatic extent: the blobs' box plus this many core radii each side.
MARGIN_CORES = 4.0


def extent_of(sim) -> tuple:
    """(xmin, xmax, ymin, ymax): the scene's field_extent, or the blobs' (and bodies')
    box plus MARGIN_CORES core radii."""
    given = sim.scene.output.field_extent
    if any(given):
        return given
    p = np.vstack([sim.blobs.positions] + [b.nodes for b in sim.bodies.shapes])
    if len(p) == 0:
        return (-1.0, 1.0, -1.0, 1.0)
    margin = MARGIN_CORES * sim.scene.discretization.core_radius
    lo, hi = p.min(axis=0) - margin, p.max(axis=0) + margin
    return (float(lo[0]), float(hi[0]), float(lo[1]), float(hi[1]))


def grid_shape(extent, spacing):
    """(nx, ny): the nodes x0 + spacing i within the extent along x and y."""
    xmin, xmax, ymin, ymax = extent
    return (int(math.floor((xmax - xmin) / spacing)) + 1,
            int(math.floor((ymax - ymin) / spacing)) + 1)


def grid_axes(extent, spacing):
    """The node coordinates along x and y, spacing widened where the grid would exceed
    MAX_FIELD_POINTS."""
    xmin, _, ymin, _ = extent
    nx, ny = grid_shape(extent, spacing)
    if nx * ny > MAX_FIELD_POINTS:
        spacing *= math.sqrt(nx * ny / MAX_FIELD_POINTS)
        return grid_axes(extent, spacing)
    return xmin + spacing * np.arange(nx), ymin + spacing * np.arange(ny), spacing


@lru_cache(maxsize=1)
def _log_cell_average() -> float:
    """The mean of ln |x| over the unit square centred at 0: by symmetry the mean over
    [0, 1/2]^2, ln(1/2) plus the mean over [0, 1]^2, (ln 2) / 2 - 3 / 2 + pi / 4."""
    return math.log(0.5) + 0.5 * math.log(2.0) - 1.5 + 0.25 * math.pi


def stream_function_of(omega, spacing):
    """psi = -(1 / 2 pi) sum_j ln|x_i - x_j| omega_j h^2 on the grid, by a zero-padded
    real FFT (free space, the cell-averaged logarithm at r = 0)."""
    from scipy import fft

    nx, ny = omega.shape
    i = np.arange(2 * nx)
    j = np.arange(2 * ny)
    di = np.minimum(i, 2 * nx - i) * spacing
    dj = np.minimum(j, 2 * ny - j) * spacing
    r = np.hypot(di[:, None], dj[None, :])
    green = np.empty_like(r)
    nonzero = r > 0
    green[nonzero] = np.log(r[nonzero])
    green[0, 0] = math.log(spacing) + _log_cell_average()
    green *= -spacing * spacing / (2.0 * math.pi)
    shape = (2 * nx, 2 * ny)
    workers = -1
    product = fft.rfft2(green, workers=workers) * fft.rfft2(omega, s=shape, workers=workers)
    return fft.irfft2(product, s=shape, workers=workers)[:nx, :ny]


def evaluate(sim, extent=None, spacing=None):
    """(x axis, y axis, {name: array over the grid's points, x fastest}) for the run now."""
    spacing = sim.scene.output.field_spacing if spacing is None else spacing
    xs, ys, h = grid_axes(extent_of(sim) if extent is None else extent, spacing)
    gy, gx = np.meshgrid(ys, xs, indexing="ij")          # points with x fastest
    points = np.column_stack((gx.ravel(), gy.ravel()))
    fluid = ~sim.bodies.inside(points)
    omega = np.zeros(len(points))
    velocity = np.zeros((len(points), 2))
    if len(sim.blobs):
        omega[fluid] = sim.vorticity(points[fluid])
    velocity[fluid] = sim.velocity(points[fluid])
    psi = stream_function_of(omega.reshape(len(ys), len(xs)).T, h).T.ravel()
    psi = sim.stream_function(psi, points)
    psi[~fluid] = 0.0
    data = {"vorticity": omega, "velocity": velocity, "stream_function": psi,
            "fluid": fluid.astype(float)}
    if sim.solution is not None:
        exact = sim.solution.vorticity(points, sim.time)
        exact[~fluid] = 0.0
        data["exact_vorticity"] = exact
        data["error"] = omega - exact
    return xs, ys, data


def write(path, xs, ys, data):
    """The grid as a VTU of quadrilaterals (ParaView reads it as any unstructured grid)."""
    import meshio

    from .io import atomic_path

    nx, ny = len(xs), len(ys)
    gy, gx = np.meshgrid(ys, xs, indexing="ij")
    points = np.column_stack((gx.ravel(), gy.ravel(), np.zeros(nx * ny)))
    i, j = np.meshgrid(np.arange(nx - 1), np.arange(ny - 1), indexing="xy")
    k = (j * nx + i).ravel()
    quads = np.column_stack((k, k + 1, k + 1 + nx, k + nx))
    point_data = {name: (np.column_stack((v, np.zeros(len(v)))) if v.ndim == 2 else v)
                  for name, v in data.items()}
    with atomic_path(path) as tmp:
        meshio.write(tmp, meshio.Mesh(points, [("quad", quads)], point_data=point_data),
                     file_format="vtu")


def read(path):
    """(x axis, y axis, {name: (ny, nx) or (ny, nx, 2) array}) of a field file of `write`."""
    from .io import read_vtu

    points, data = read_vtu(path)
    xs = np.unique(points[:, 0])
    ys = np.unique(points[:, 1])
    shape = (len(ys), len(xs))
    return xs, ys, {k: v[:, :2].reshape(shape + (2,)) if v.ndim == 2 else v.reshape(shape)
                    for k, v in data.items()}


def read_bodies(path) -> list:
    """The walls `write_bodies` wrote: one (N, 2) node array per body."""
    import meshio

    mesh = meshio.read(path)
    lines = np.concatenate([c.data for c in mesh.cells if c.type == "line"])
    ends = np.flatnonzero(lines[:, 1] < lines[:, 0])  # each body's closing line
    starts = np.concatenate(([0], lines[ends, 0][:-1] + 1))
    return [mesh.points[a:b + 1, :2] for a, b in zip(starts, lines[ends, 0])]


def write_bodies(path, bodies):
    """The bodies' walls as closed polylines (line cells), for ParaView."""
    import meshio

    from .io import atomic_path

    points, lines, start = [], [], 0
    for b in bodies:
        n = len(b.nodes)
        points.append(np.column_stack((b.nodes, np.zeros(n))))
        k = start + np.arange(n)
        lines.append(np.column_stack((k, np.roll(k, -1))))
        start += n
    with atomic_path(path) as tmp:
        meshio.write(tmp, meshio.Mesh(np.vstack(points), [("line", np.vstack(lines))]),
                     file_format="vtu")
