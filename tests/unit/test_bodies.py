"""Bodies: the panel sheet against potential flow, the wall flux, keeping blobs outside,
and the bad input of [[bodies]]."""

import math

import numpy as np
import pytest

from vortexblob import biot_savart, bodies, operators, scene as sc

UNIFORM = np.array([1.0, 0.0])


def potential_sheet(body):
    """The sheet of a body in the uniform stream U = (1, 0), and its panels."""
    panels = bodies.Panels.of([body])
    solver = bodies.SheetSolver(panels)
    return solver.solve(solver.psi_from_flux(np.zeros((2 * len(panels), 2)), UNIFORM)), panels


def circle_sheet_error(n):
    gamma, panels = potential_sheet(bodies.circle(panels=n))
    m = panels.midpoints
    return np.abs(gamma + 2.0 * np.sin(np.arctan2(m[:, 1], m[:, 0]))).max()


def test_circle_sheet_is_the_potential_surface_speed_at_second_order():
    """gamma = -2 U sin(theta): the surface speed 2 U |sin theta| to 1e-3 from 100 panels
    (3.3e-4 measured), converging at second order in the panel count."""
    errors = [circle_sheet_error(n) for n in (100, 200, 400)]
    assert errors[0] < 1e-3
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(orders > 1.9)


def test_no_flow_inside_the_circle_and_through_its_wall():
    gamma, panels = potential_sheet(bodies.circle(panels=400))
    rng = np.random.default_rng(0)
    r, theta = np.sqrt(rng.uniform(0, 0.9 ** 2, 500)), rng.uniform(0, 2 * np.pi, 500)
    inside = np.column_stack((r * np.cos(theta), r * np.sin(theta)))
    u = UNIFORM + bodies.sheet_velocity(panels, gamma, inside)
    assert np.abs(u).max() < 1e-4
    # the flux through each panel, by Gauss quadrature just outside it, against U L
    nodes, weights = np.polynomial.legendre.leggauss(6)
    flux = np.zeros(len(panels))
    for s, w in zip(nodes, weights):
        x = panels.at(0.5 * (s + 1.0)) + 1e-9 * panels.normals
        v = UNIFORM + bodies.sheet_velocity(panels, gamma, x)
        flux += 0.5 * w * panels.length * (v * panels.normals).sum(axis=1)
    assert np.abs(flux).max() < 1e-3 * panels.length.max()


def exact_panel_sums(panels, gamma, t):
    """The sheet's velocity at t, every panel by its exact integral (NumPy, no far-field
    quadrature): u_xi = -gamma angle / 2 pi, u_eta = gamma ln(r0^2 / r1^2) / 4 pi."""
    dx = t[:, 0, None] - panels.ax
    dy = t[:, 1, None] - panels.ay
    xi, eta = dx * panels.tx + dy * panels.ty, dy * panels.tx - dx * panels.ty
    length = panels.length
    angle = np.arctan2(eta, xi - length) - np.arctan2(eta, xi)
    u_xi = -gamma * angle / (2 * np.pi)
    u_eta = gamma * np.log((xi ** 2 + eta ** 2) / ((xi - length) ** 2 + eta ** 2)) / (4 * np.pi)
    return np.column_stack(((u_xi * panels.tx - u_eta * panels.ty).sum(axis=1),
                            (u_xi * panels.ty + u_eta * panels.tx).sum(axis=1)))


def test_sheet_far_field_is_the_doublet_of_potential_flow():
    """Outside the circle the sheet's velocity is the doublet -(cos 2 theta, sin 2 theta)
    / r^2; the Laurent series beyond 1.1 R agrees with the exact panel integrals, and so
    do the panel sums (two Gauss points beyond 8 panel lengths) beyond 1.25 R."""
    gamma, panels = potential_sheet(bodies.circle(panels=400))
    rng = np.random.default_rng(1)
    t = rng.uniform(-3, 3, (4000, 2))
    r = np.hypot(*t.T)
    t = t[r > 1.1]
    r, theta = np.hypot(*t.T), np.arctan2(t[:, 1], t[:, 0])
    exact = -np.column_stack((np.cos(2 * theta), np.sin(2 * theta))) / r[:, None] ** 2
    sums = bodies.sheet_velocity(panels, gamma, t)
    series = bodies.sheet_velocity(panels, gamma, t, [np.zeros(2)], [1.0])
    assert np.abs(sums - exact).max() < 1e-4
    integrals = exact_panel_sums(panels, gamma, t)
    # measured: 1.8e-15 (series), 2.0e-15 (sums beyond 1.25 R); the sums carry 2.0e-7
    # between 1.1 R and 1.25 R (their Gauss points at 6.4 to 16 panel lengths)
    assert np.abs(series - integrals).max() < 1e-12
    assert np.abs(sums - integrals)[r > 1.25].max() < 1e-12


def test_ellipse_sheet_matches_its_potential_flow():
    """Flow along the major axis a of an ellipse: surface speed U (a + b) sin(eta) /
    sqrt(a^2 sin^2 eta + b^2 cos^2 eta) at the parametric angle eta."""
    a, b = 1.0, 0.5
    gamma, panels = potential_sheet(bodies.ellipse(semi_axes=(a, b), panels=400))
    m = panels.midpoints
    eta = np.arctan2(m[:, 1] / b, m[:, 0] / a)
    speed = (a + b) * np.abs(np.sin(eta)) / np.sqrt(a ** 2 * np.sin(eta) ** 2
                                                     + b ** 2 * np.cos(eta) ** 2)
    assert np.abs(np.abs(gamma) - speed).max() < 2e-3


def segment_distance(points, nodes):
    """(M,) distance of each point to the nearest edge of the closed polygon `nodes`."""
    a, b = nodes, np.roll(nodes, -1, axis=0)
    ab = b - a
    t = np.clip(((points[:, None] - a) * ab).sum(-1) / (ab * ab).sum(-1), 0.0, 1.0)
    return np.linalg.norm(points[:, None] - (a + t[..., None] * ab), axis=-1).min(axis=1)


@pytest.mark.parametrize("body, some_outside", [
    (bodies.circle(spacing=0.02), True),
    (bodies.naca4("0012", 1.0, 10.0, spacing=0.01), True),
    (bodies.polygon([[0, 0], [1, 0], [1, 1], [0, 1]], spacing=0.05), False)])
def test_shapes_are_counter_clockwise_closed_and_contain_their_inside(body, some_outside):
    """contains() against matplotlib's path test at a 39 x 39 grid strictly inside the
    bounding box, where the crossings decide (outside the box the box alone rejects),
    leaving out points within 1e-6 of the extent from the wall, where the two may round
    differently; the circle's corners and the airfoil's surroundings give points of both
    kinds (the square fills its box)."""
    from matplotlib.path import Path

    assert body.area > 0
    lo, hi = body.nodes.min(axis=0), body.nodes.max(axis=0)
    g = np.linspace(0.0, 1.0, 41)[1:-1]
    gx, gy = np.meshgrid(g, g)
    points = lo + (hi - lo) * np.column_stack((gx.ravel(), gy.ravel()))
    clear = segment_distance(points, body.nodes) > 1e-6 * (hi - lo).max()
    expected = Path(body.nodes).contains_points(points[clear])
    assert np.array_equal(body.contains(points[clear]), expected)
    assert expected.any() and (~expected).any() == some_outside


def test_naca_section_has_its_thickness_and_chord():
    body = bodies.naca4("0012", chord=2.0, angle=0.0, panels=400)
    x, y = body.nodes.T
    assert np.ptp(x) == pytest.approx(2.0, rel=1e-3)
    assert np.ptp(y) == pytest.approx(0.12 * 2.0, rel=1e-2)


def test_wall_flux_weights_keep_the_circulation_and_stay_outside():
    walls = bodies.Wall([bodies.circle(spacing=0.02)], 0.02, 0.002, 0.01)
    nodes, weights = walls.flux_weights()
    assert np.allclose(np.asarray(weights.sum(axis=0)).ravel(), 1.0, atol=1e-14)
    assert (weights.data >= 0).all() and weights.shape == (len(nodes), len(walls.panels))
    assert not walls.inside(nodes).any()
    assert np.hypot(*nodes.T).max() < 1.0 + walls.flux_depth + 2 * 0.02
    gamma = np.random.default_rng(2).normal(size=len(walls.panels))
    _, shed = walls.shed(np.zeros((0, 2)), np.zeros(0), gamma)
    assert shed.sum() == pytest.approx(np.dot(gamma, walls.panels.length), abs=1e-13)


def half_plane_lattice(h, rows):
    i, j = np.meshgrid(np.arange(-60, 61), np.arange(rows), indexing="ij")
    return np.column_stack((i.ravel() * h, (j.ravel() + 0.5) * h))


def test_pse_images_at_a_straight_wall_are_the_even_extension():
    # omega even in y (zero flux through y = 0): with the images the wall's first rows get
    # the Laplacian of the smooth field; with the fluid's neighbours alone they do not
    h = 0.05
    x = half_plane_lattice(h, 40)
    mirrors = x * [1.0, -1.0]
    w = np.cos(3 * x[:, 1]) * np.exp(-x[:, 0] ** 2)
    exact = (4 * x[:, 0] ** 2 - 11) * w
    plain = operators.pse_laplacian(x, w, h * h, h)
    images = plain + operators.pse_image_laplacian(x, mirrors, w, h * h, h)
    even = operators.pse_laplacian(np.vstack((x, mirrors)), np.concatenate((w, w)), h * h,
                                   h)[:len(x)]
    assert np.abs(images - even).max() < 1e-12 * np.abs(exact).max()
    wall = (np.abs(x[:, 0]) < 0.5) & (x[:, 1] < 0.3)
    scale = np.abs(exact[wall]).max()
    assert np.abs(images - exact)[wall].max() < 0.01 * scale
    assert np.abs(plain - exact)[wall].max() > 0.1 * scale


def circle_in_lattice(h):
    """The unit circle's walls and the lattice nodes x = h (i, j) outside it, |i|, |j| <= 40."""
    walls = bodies.Wall([bodies.circle(spacing=h)], h, 0.002, 0.01)
    i, j = np.meshgrid(np.arange(-40, 41), np.arange(-40, 41), indexing="ij")
    x = np.column_stack((i.ravel(), j.ravel())) * h
    return walls, x[~walls.inside(x)]


def test_pse_images_across_a_curved_wall_keep_the_circulation():
    h = 0.04
    walls, x = circle_in_lattice(h)
    reach = operators.pse_reach() * math.sqrt(2.0) * h
    mirrors, _ = walls.mirrors(x, reach)
    has = np.isfinite(mirrors[:, 0])
    r = np.hypot(*x.T)
    # every point near the wall has an image but those on it (their own: no exchange)
    assert has[(r > 1.0 + 1e-12) & (r < 1.0 + 0.9 * reach)].all()
    assert not has[r > 1.0 + reach + h].any()
    assert walls.inside(mirrors[has]).all()
    assert np.hypot(*mirrors[has].T) == pytest.approx(2.0 - r[has], abs=0.5 * h * h)
    w = np.random.default_rng(4).normal(size=len(x))
    lap = operators.pse_image_laplacian(x, mirrors, w, h * h, h)
    assert abs((h * h * lap).sum()) < 1e-13 * (h * h * np.abs(lap)).sum()
    assert (lap[~has] == 0.0).all() and np.count_nonzero(lap[has]) > 0.9 * has.sum()


def test_the_two_sides_of_a_thin_body_do_not_see_each_other():
    # a NACA 0012's rear half is thinner than the pse reach: without the wall normals the
    # images couple the two sides through the section; with them the upper side's
    # exchange does not see the lower side's values, and the circulation is kept; nor
    # does the wall-vorticity fit at the upper side's panels
    h = 0.02
    walls = bodies.Wall([bodies.naca4("0012", spacing=h)], h, 0.002, 0.01)
    i, j = np.meshgrid(np.arange(-10, 61), np.arange(-15, 16), indexing="ij")
    x = np.column_stack((i.ravel(), j.ravel())) * h
    x = x[~walls.inside(x)]
    reach = operators.pse_reach() * math.sqrt(2.0) * h
    mirrors, normals = walls.mirrors(x, reach)
    has = np.isfinite(mirrors[:, 0])
    assert np.array_equal(np.isfinite(normals[:, 0]), has)
    assert np.hypot(*normals[has].T) == pytest.approx(1.0, abs=1e-12)
    upper = (x[:, 0] > 0.4) & (x[:, 0] < 0.8) & (x[:, 1] > 0.0)
    lower = (x[:, 0] > 0.2) & (x[:, 0] < 0.95) & (x[:, 1] < 0.0)
    w = np.random.default_rng(5).normal(size=len(x))
    changed = w.copy()
    changed[lower] += 1.0

    def images(values, facing):
        return operators.pse_image_laplacian(x, mirrors, values, h * h, h, normals=facing)

    assert np.abs(images(changed, None) - images(w, None))[upper].max() > 1.0
    assert np.array_equal(images(changed, normals)[upper], images(w, normals)[upper])
    lap = images(w, normals)
    assert abs((h * h * lap).sum()) < 1e-13 * (h * h * np.abs(lap)).sum()
    p = walls.panels
    top = (p.midpoints[:, 0] > 0.4) & (p.midpoints[:, 0] < 0.8) & (p.normals[:, 1] > 0.0)
    fits = walls.wall_vorticity(x, w), walls.wall_vorticity(x, changed)
    assert top.sum() > 10 and np.array_equal(fits[0][top], fits[1][top])
    # around a circle, whose wall is flat on the scale of the reach, the normals drop no pair
    walls, x = circle_in_lattice(0.04)
    mirrors, normals = walls.mirrors(x, 2.0 * reach)
    w = np.random.default_rng(6).normal(size=len(x))
    assert np.array_equal(operators.pse_image_laplacian(x, mirrors, w, 0.0016, 0.04),
                          operators.pse_image_laplacian(x, mirrors, w, 0.0016, 0.04,
                                                        normals=normals))


def test_wall_vorticity_fit_is_exact_for_a_quadratic_field():
    h = 0.04
    walls, x = circle_in_lattice(h)

    def field(p):
        return 1.0 + 2.0 * p[:, 0] - p[:, 1] + 0.5 * p[:, 0] ** 2 + 3.0 * p[:, 0] * p[:, 1]

    exact = field(walls.panels.midpoints)
    fitted = walls.wall_vorticity(x, field(x))
    assert np.abs(fitted - exact).max() < 1e-9 * np.abs(exact).max()
    assert not walls.wall_vorticity(np.zeros((0, 2)), np.zeros(0)).any()


def test_blobs_inside_are_put_back_with_their_circulation():
    walls = bodies.Wall([bodies.circle(spacing=0.02)], 0.02, 0.002, 0.01)
    rng = np.random.default_rng(3)
    p = rng.uniform(-1.2, 1.2, (3000, 2))
    g = rng.normal(size=3000)
    reflected = walls.reflect(p)
    assert not walls.inside(reflected).any()
    inside = walls.inside(p)
    # mirrored across the wall: as far outside as it was inside
    depth = 1.0 - np.hypot(*p[inside].T)
    assert np.allclose(np.hypot(*reflected[inside].T) - 1.0, depth, atol=2e-3)
    nodes = np.rint(p / 0.02) * 0.02
    q, c = walls.onto_fluid_nodes(nodes, g)
    assert not walls.inside(q).any()
    # kept to round-off of the handover's least-squares shares, relative to sum |Omega|
    assert c.sum() == pytest.approx(g.sum(), abs=1e-14 * np.abs(g).sum())


@pytest.mark.parametrize("shape", [bodies.naca4("0012", 1.0, 10.0, spacing=0.01),
                                   bodies.circle(radius=0.5, center=(0.013, -0.007),
                                                 spacing=0.02)])
def test_a_wall_at_rest_keeps_the_nodes_nearest_panels_as_the_search_finds_them(shape):
    """Lattice nodes near the body (asked twice, in two orders, some twice in one call),
    nodes outside the kept box and points off the nodes: the kept answers are the
    search's to the last bit, and a node is searched once."""
    h = 0.02
    wall = bodies.Wall([shape], h, 0.002, 0.01)
    rng = np.random.default_rng(5)
    lo, hi = shape.nodes.min(axis=0), shape.nodes.max(axis=0)
    near = np.rint(rng.uniform(lo - 0.2, hi + 0.2, (4000, 2)) / h) * h
    away = np.rint(rng.uniform(hi + 1.0, hi + 2.0, (50, 2)) / h) * h   # past the box
    off = rng.uniform(lo - 0.2, hi + 0.2, (500, 2))
    points = np.vstack((near, near[:300], away, off))
    searched = []

    def search(q):
        searched.append(len(q))
        return wall._nearest(q)

    assert wall.at_rest
    first = wall.nearest(points)
    table = wall._node_nearest
    again = table.lookup(points[::-1], search)
    exact = wall._nearest(points)
    for got in (first, tuple(a[::-1] for a in again)):
        assert np.array_equal(got[0], exact[0]) and np.array_equal(got[1], exact[1])
    assert searched == [len(away) + len(off)]          # the nodes in the box: kept
    assert sum((kept >= 0).sum() for _, _, kept, _ in table.boxes) == len(np.unique(near, axis=0))
    wall.moved([shape])
    assert wall._node_nearest is None


def test_bodies_far_apart_keep_their_nodes_in_a_box_each():
    """Two circles 30 apart: the kept nodes are those of two boxes around them, not of
    the box around both (about 40 times as many nodes here), and each node's answer is the
    search over both bodies' panels."""
    h = 0.05
    shapes = [bodies.circle(spacing=h), bodies.circle(center=(30.0, 30.0), spacing=h)]
    wall = bodies.Wall(shapes, h, 0.002, 0.01)
    rng = np.random.default_rng(9)
    near = np.vstack([np.rint(rng.uniform(c - 1.5, c + 1.5, (2000, 2)) / h) * h
                      for c in (0.0, 30.0)])
    first = wall.nearest(near)
    exact = wall._nearest(near)
    assert np.array_equal(first[0], exact[0]) and np.array_equal(first[1], exact[1])
    kept = sum(np.prod(shape) for _, shape, _, _ in wall._node_nearest.boxes)
    reach = 1.0 + wall.NODE_MARGIN * h
    union = ((30.0 + 2 * reach) / h + 1) ** 2
    assert kept < 0.05 * union  # measured 0.024 of it


@pytest.mark.parametrize("shape, h", [(bodies.circle(radius=0.5, spacing=0.02), 0.02),
                                      (bodies.naca4("0012", 1.0, 10.0, spacing=0.01), 0.01)])
def test_nodes_remeshed_inside_hand_over_their_circulation_and_impulse(shape, h):
    """A wall layer of blobs within 3 spacings outside the wall, remeshed (M4' puts some of
    it on nodes inside): handed to the fluid, every node ends outside with the total
    circulation and the linear impulse kept to round-off (relative to sum |Omega|); handing
    each interior node's circulation to the one fluid node nearest its mirror image alone
    keeps the circulation but moves the impulse, by more than 1e-3 h sum |Omega| for this
    layer, whose circulation changes sign with y like a wall layer's in a stream along x
    (measured 7.5e-3 and 8.7e-3: a node moves by about two spacings). On the airfoil the blocks at the thin trailing edge take shares on
    the interior node's own side only."""
    from vortexblob.remesh import remesh

    wall = bodies.Wall([shape], h, 0.002, 0.01)
    rng = np.random.default_rng(3)
    lo, hi = shape.nodes.min(axis=0) - 3 * h, shape.nodes.max(axis=0) + 3 * h
    grid = np.mgrid[lo[0]:hi[0]:h, lo[1]:hi[1]:h].reshape(2, -1).T
    _, distance = wall.nearest(grid)
    layer = grid[(distance > 0) & (distance < 3 * h)]
    layer = layer + rng.uniform(-0.5 * h, 0.5 * h, layer.shape)
    layer = layer[~wall.inside(layer)]
    strength = np.sign(layer[:, 1] - shape.nodes[:, 1].mean()) + 0.2 * rng.normal(size=len(layer))
    nodes, circulation = remesh(layer, strength, h)
    inside = wall.inside(nodes)
    assert inside.sum() > 100
    q, c = wall.onto_fluid_nodes(nodes, circulation)
    scale = np.abs(circulation).sum()
    assert not wall.inside(q).any()
    assert abs(c.sum() - circulation.sum()) < 1e-13 * scale
    moved = bodies.impulse(q, c) - bodies.impulse(nodes, circulation)
    assert np.abs(moved).max() < 1e-14 * scale
    index, depth = wall.nearest(nodes[inside])
    mirror = nodes[inside] - 2.0 * depth[:, None] * wall.panels.normals[index]
    alone = np.rint(mirror / h) * h - nodes[inside]
    assert np.abs(circulation[inside] @ alone).max() > 1e-3 * h * scale
    assert np.abs(c).max() < 3.0 * np.abs(circulation).max()


BASE = {"name": "b", "flow": {"viscosity": 0.01, "freestream": [1.0, 0.0]},
        "bodies": [{"type": "circle", "radius": 1.0}],
        "discretization": {"spacing": 0.05}, "time": {"end": 0.1, "dt": 0.01},
        "diffusion": {"scheme": "pse"}, "remesh": {"every": 1}}


def with_(**changes):
    import copy

    d = copy.deepcopy(BASE)
    for dotted, value in changes.items():
        table, _, k = dotted.partition("__")
        if k:
            d.setdefault(table, {})[k] = value
        else:
            d[table] = value
    return d


@pytest.mark.parametrize("changes, table, key", [
    ({"bodies": [{"type": "circle", "radius": 1.0},
                 {"type": "circle", "radius": 0.5, "center": [1.2, 0.0]}]}, "bodies[1]", None),
    ({"bodies": [{"type": "polygon", "points": [[0, 0], [0, 1], [1, 1], [1, 0]]}]},
     "bodies[0]", "points"),
    ({"bodies": [{"type": "polygon", "points": [[0, 0], [1, 1], [1, 0], [0, 1]]}]},
     "bodies[0]", "points"),
    ({"bodies": [{"type": "circle", "radius": 1.0, "panels": 20}]}, "bodies[0]", "panels"),
    ({"vortices": [{"type": "gaussian", "circulation": 1.0, "core_radius": 0.1,
                   "center": [0.2, 0.0]}]},
     "vortices[0]", "center"),
    ({"diffusion__scheme": "sph"}, "diffusion", "scheme"),
    ({"remesh__every": 2}, "remesh", "every"),
    ({"flow__viscosity": 0.0}, "flow", "viscosity"),
    ({"bodies": [{"type": "naca4", "code": "12"}]}, "bodies[0]", "code"),
    ({"bodies": [{"type": "sphere"}]}, "bodies[0]", "type"),
    ({"flow__wake_length": -1.0}, "flow", "wake_length"),
    ({"flow__wake_length": 5.0, "flow__freestream": [0.0, 0.0]}, "flow", "wake_length"),
])
def test_bad_bodies_are_refused_naming_the_key(changes, table, key):
    with pytest.raises(sc.SceneError) as err:
        sc.from_dict(with_(**changes))
    assert (err.value.table, err.value.key) == (table, key)


@pytest.mark.parametrize("body, key, smallest", [
    ({"type": "circle", "radius": 0.001}, "radius", "0.108"),
    ({"type": "ellipse", "semi_axes": [1.0, 0.05]}, "semi_axes", "0.1"),
    ({"type": "naca4", "chord": 0.2}, "chord", "1.88"),
    ({"type": "polygon", "points": [[0, 0], [1, 0], [1, 0.1], [0, 0.1]]}, "points", "2"),
])
def test_a_body_thinner_than_the_remesh_kernel_reaches_is_refused(body, key, smallest):
    """A body under 2 x 2 spacings across (the M4' kernel reaches 2 spacings) would have
    the circulation remeshed from one side land nearer the other side's wall: refused,
    naming the size key and the smallest size that resolves at the scene's spacing
    (0.05). At that size, or the lambda42 kernel's 2 x 3 spacings, the rule holds."""
    with pytest.raises(sc.SceneError) as err:
        sc.from_dict(with_(bodies=[body]))
    assert (err.value.table, err.value.key) == ("bodies[0]", key)
    assert f"resolves is {smallest} at spacing 0.05" in str(err.value) or \
        f"scaled up by {smallest} " in str(err.value)
    assert "under 0.2 (4 spacings)" in str(err.value)
    wide = sc.from_dict(with_(bodies=[{"type": "circle", "radius": 0.108}]))
    assert wide.bodies[0].build(0.05).width >= 0.2
    with pytest.raises(sc.SceneError, match=r"under 0.3 \(6 spacings\)"):
        sc.from_dict(with_(bodies=[{"type": "circle", "radius": 0.108}],
                           remesh__kernel="lambda42"))


def test_the_automatic_panel_count_meets_its_own_rule():
    """panels = 0 gives panels within MAX_PANEL_SPACINGS for any section: a 99 % thick,
    9 % cambered NACA section (its perimeter far past the thin section's 2.02 chords) is
    accepted; the shipped 0012 keeps its count, one panel per spacing of 2.02 chords."""
    h = 0.05
    thick = bodies.naca4("9999", spacing=h)
    assert thick.lengths.max() <= bodies.MAX_PANEL_SPACINGS * h
    sc.from_dict(with_(bodies=[{"type": "naca4", "code": "9999"}]))
    assert bodies.naca4("0012", spacing=0.01).panels == 202


def test_an_ellipse_is_measured_by_its_major_axis_whichever_semi_axis_comes_first():
    a = bodies.ellipse(semi_axes=(0.1, 0.5), spacing=0.01)
    b = bodies.ellipse(semi_axes=(0.5, 0.1), angle=90.0, spacing=0.01)
    assert a.reference_length == b.reference_length == 1.0
    assert a.width == pytest.approx(0.2, rel=1e-3) and b.width == pytest.approx(0.2, rel=1e-3)


def test_a_bow_tie_is_refused_for_its_crossing_not_its_area():
    """A symmetric bow tie has zero net area; its crossing edges are what is wrong."""
    with pytest.raises(sc.SceneError, match="intersects itself"):
        sc.from_dict(with_(bodies=[{"type": "polygon",
                                    "points": [[0, 0], [2, 2], [2, 0], [0, 2]]}]))


def test_with_bodies_a_vortex_covers_its_start_alone():
    """A scene with bodies remeshes every step, so an initial vortex's lattice covers
    where it is at the start, not where it would diffuse to by time.end."""
    from vortexblob import initial

    vortex = [{"type": "gaussian", "circulation": 1.0, "core_radius": 0.25,
               "center": [3.0, 0.5]}]
    counts = [len(initial.make_blobs(sc.from_dict(with_(vortices=vortex, time__end=end))))
              for end in (0.1, 100.0)]
    assert counts[0] == counts[1] > 0


def test_a_wake_cut_needs_bodies():
    with pytest.raises(sc.SceneError) as err:
        sc.from_dict({"name": "v", "flow": {"viscosity": 0.01, "wake_length": 3.0},
                      "vortices": [{"type": "gaussian", "circulation": 1.0, "core_radius": 0.2}],
                      "discretization": {"spacing": 0.05}, "time": {"end": 0.1, "dt": 0.01}})
    assert (err.value.table, err.value.key) == ("flow", "wake_length")


@pytest.mark.parametrize("cell", [0.0, 0.4])
def test_wake_cut_keeps_the_impulse_of_blobs_that_move_on_with_the_stream(cell):
    """Blobs carried by the free stream alone: the impulse the cut keeps plus that of the
    blobs left is the impulse of all of them, at every step (exact bookkeeping). The far
    wake's lattice holds the removed circulation and impulse exactly (area weighting keeps
    the first moments), the impulse the cut reports moves on with the blobs' velocity at
    the nodes besides the free stream, and the lattice's velocity far from it is that of
    the removed blobs."""
    u = np.array([0.8, 0.3])
    walls = bodies.Wall([bodies.circle(spacing=0.1)], 0.1, 0.01, 0.05)
    cut = bodies.WakeCut(walls.shapes, u, 2.0, cell, cell)
    rng = np.random.default_rng(5)
    every = rng.uniform(-1.0, 4.0, (500, 2))
    omega = rng.normal(size=500)
    kept, kept_omega = every, omega
    dt, t, induced = 0.05, 0.0, np.zeros(2)
    for _ in range(80):
        t += dt
        every = every + u * dt
        kept = kept + u * dt
        if len(cut.far_circulation) and len(kept):  # what the blobs left add to the far wake's impulse
            w = biot_savart.velocity(kept, kept_omega, cell, cut.far_positions(t),
                                     method="direct")
            induced += dt * np.array([cut.far_circulation @ w[:, 1], -(cut.far_circulation @ w[:, 0])])
        kept, kept_omega = cut.apply(kept, kept_omega, dt, t)
        assert (kept @ cut.direction <= cut.limit).all()
        total = cut.impulse - induced + bodies.impulse(kept, kept_omega)
        assert np.allclose(total, bodies.impulse(every, omega), rtol=0, atol=1e-11)
        if cell:
            far = bodies.impulse(cut.far_positions(t), cut.far_circulation)
            assert np.allclose(far + induced, cut.impulse, rtol=0, atol=1e-10)
    assert cut.removed > 250
    assert (np.abs(induced).max() > 0.01) == (cell > 0)
    assert cut.circulation + kept_omega.sum() == pytest.approx(omega.sum(), abs=1e-11)
    assert cut.limit == pytest.approx(1.0 + 2.0, abs=2e-3)  # the circle's rear point along u
    removed = every @ cut.direction > cut.limit
    targets = np.array([[-6.0, 0.0], [-4.0, -5.0], [0.0, 7.0]])
    exact = biot_savart.velocity(every[removed], omega[removed], 0.1, targets, method="direct")
    if cell:
        assert cut.far_circulation.sum() == pytest.approx(cut.circulation, abs=1e-11)
        far = cut.velocity(targets, t)
        assert np.abs(far - exact).max() < 0.003 * np.abs(exact).max()  # measured 0.00096
    else:
        assert len(cut.far_circulation) == 0 and not cut.velocity(targets, t).any()


def test_far_wake_and_blob_pair_terms_cancel():
    """WakeCut.apply takes the blobs' velocity at the far wake's nodes with the nodes'
    core, the kernel the nodes act on the blobs with (WakeCut.velocity), so that the pair
    terms cancel: sum over nodes of Gamma_n u_blobs(x_n) = - sum over blobs of
    Omega_b u_far(x_b), the kernel being odd. With the blobs' own core at the nodes (a
    smaller one) they would not cancel (checked here, so that the identity is not met by
    accident)."""
    walls = bodies.Wall([bodies.circle(spacing=0.1)], 0.1, 0.01, 0.05)
    cut = bodies.WakeCut(walls.shapes, (1.0, 0.0), 1.0, 0.4, 0.4)
    rng = np.random.default_rng(7)
    cut.apply(rng.uniform(2.5, 6.0, (300, 2)), rng.normal(size=300), 0.05, 1.3)
    assert len(cut.far_circulation) > 20  # a far wake to test with (100 nodes)
    blobs, omega = rng.uniform(-3.0, 5.0, (400, 2)), rng.normal(size=400)
    nodes = cut.far_positions(1.3)
    at_blobs = biot_savart.velocity(nodes, cut.far_circulation, cut.core, blobs, method="direct")

    def pair_sum(core_at_nodes):
        at_nodes = biot_savart.velocity(blobs, omega, core_at_nodes, nodes, method="direct")
        one_side = cut.far_circulation @ at_nodes
        return one_side + omega @ at_blobs, one_side

    net, one_side = pair_sum(cut.core)
    assert np.abs(one_side).max() > 1.0  # the sum is not trivially small (measured 12.6)
    assert np.abs(net).max() < 1e-12 * np.abs(one_side).max()  # measured 1.1e-15
    other, _ = pair_sum(0.1)
    assert np.abs(other).max() > 1e-3 * np.abs(one_side).max()  # measured 0.069


@pytest.mark.parametrize("tolerance", [1e-4, 1e-8])
def test_the_far_wake_velocity_on_its_lattice_is_the_direct_sum_to_the_tolerance(tolerance):
    """At more than MESH_TARGETS targets the far wake's velocity is its nodes' lattice's
    (the nodes moved on by U t, the targets taken back): against the direct sum at blobs
    spread over the wake cut's upstream side and in among the nodes, within the tolerance
    of the largest velocity; at fewer it is the direct sum itself."""
    from vortexblob.bodies import wake

    walls = bodies.Wall([bodies.circle(spacing=0.05)], 0.05, 0.01, 0.05)
    cut = bodies.WakeCut(walls.shapes, (1.0, 0.0), 2.0, 0.4, 0.4, tolerance)
    rng = np.random.default_rng(11)
    t = 2.37
    cut.apply(rng.uniform((3.5, -3.0), (30.0, 3.0), (20_000, 2)), rng.normal(size=20_000),
              0.05, t)
    assert len(cut.far_circulation) > 700  # measured 1,172 nodes
    targets = np.vstack((rng.uniform((-2.0, -2.5), (4.0, 2.5), (40_000, 2)),
                         rng.uniform((3.0, -1.5), (12.0, 1.5), (20_000, 2))))
    assert len(targets) > wake.MESH_TARGETS
    nodes = cut.far_positions(t)
    exact = biot_savart.velocity(nodes, cut.far_circulation, cut.core, targets, method="direct")
    got = cut.velocity(targets, t)
    error = np.abs(got - exact).max() / np.abs(exact).max()
    assert 0.0 < error < tolerance  # measured 2.7e-5 and 7.6e-9: not the direct sum
    few = targets[:wake.MESH_TARGETS]
    assert np.array_equal(cut.velocity(few, t), biot_savart.velocity(
        nodes, cut.far_circulation, cut.core, few, method="direct"))


def test_far_wake_restored_onto_another_lattice_keeps_its_circulation_and_impulse():
    """A continuation at another spacing gathers the far wake onto its own lattice: the sum
    and the first moments (the impulse) stay to round-off; at the same spacing the nodes
    come back as they were."""
    walls = bodies.Wall([bodies.circle(spacing=0.1)], 0.1, 0.01, 0.05)
    cut = bodies.WakeCut(walls.shapes, (1.0, 0.0), 1.0, 0.4, 0.4)
    rng = np.random.default_rng(2)
    cut.apply(rng.uniform(2.5, 6.0, (300, 2)), rng.normal(size=300), 0.05, 1.3)
    assert len(cut.far_circulation) > 20
    same = bodies.WakeCut(walls.shapes, (1.0, 0.0), 1.0, 0.4, 0.4)
    same.restore(cut.state(), cut.arrays())
    assert np.array_equal(same.far_keys, cut.far_keys) and np.array_equal(same.far_circulation, cut.far_circulation)
    finer = bodies.WakeCut(walls.shapes, (1.0, 0.0), 1.0, 0.28, 0.28)
    finer.restore(cut.state(), cut.arrays())
    assert finer.far_circulation.sum() == pytest.approx(cut.far_circulation.sum(), abs=1e-12)
    assert np.allclose(bodies.impulse(finer.far_positions(1.3), finer.far_circulation),
                       bodies.impulse(cut.far_positions(1.3), cut.far_circulation), rtol=0, atol=1e-11)


def test_a_scene_with_bodies_needs_no_vortices_and_round_trips():
    scene = sc.from_dict(BASE)
    assert scene.vortices == () and scene.bodies[0].radius == 1.0
    assert sc.from_dict(scene.to_dict()) == scene
    poly = with_(bodies=[{"type": "polygon", "points": [[2, 0], [3, 0], [3, 1]]}])
    assert sc.from_dict(sc.from_dict(poly).to_dict()).bodies[0].points[2] == (3.0, 1.0)


def test_shedding_fits_and_the_reynolds_number_they_stand_for():
    from vortexblob import analytic as a

    # the values their authors give at Re = 100: St 0.1643 (Williamson 1989), C_L' 0.2251
    # (Norberg 2003, as Qu et al. 2013 quote it); zero lift at the onset
    assert a.williamson_strouhal(100.0) == pytest.approx(0.1643, abs=5e-5)
    assert a.norberg_lift_rms(100.0) == pytest.approx(0.2251, abs=5e-5)
    assert a.norberg_lift_rms(49.0) < 0.05
    for fit in (a.williamson_strouhal, a.norberg_lift_rms):
        for re in (60.0, 100.0, 170.0):
            assert a.shedding_reynolds(float(fit(re)), fit) == pytest.approx(re, rel=1e-9)
        assert math.isnan(a.shedding_reynolds(10.0, fit))
    with pytest.raises(ValueError, match="178"):
        a.williamson_strouhal(300.0)


def test_collins_dennis_series_leading_order():
    from vortexblob.analytic import collins_dennis_drag

    # at small T the series is 4 sqrt(2 pi / (Re T)) (Bar-Lev & Yang 1975)
    for re in (550, 3000):
        T = 1e-4
        assert collins_dennis_drag(re, T) == pytest.approx(4 * math.sqrt(2 * math.pi / (re * T)),
                                                           rel=2e-3)


def test_strouhal_number_of_a_sampled_sine_and_the_first_row_rule():
    """The Strouhal number from cl's upward mean crossings is the sine's frequency f L / U
    to the interpolation's error (a step of 1/40 of a period: measured 2e-5 relative); a
    lift that does not swing gives none. `settled` drops each label's first row only."""
    f, length, speed = 0.21, 2.0, 1.5
    t = np.arange(0.0, 60.0, 1.0 / (40.0 * f))
    cl = 0.3 + 0.4 * np.sin(2.0 * np.pi * f * t + 0.3)
    assert bodies.strouhal(t, cl, length, speed) == pytest.approx(f * length / speed, rel=1e-4)
    assert bodies.strouhal(t, 0.3 + 1e-3 * np.sin(2.0 * np.pi * f * t), length, speed) is None
    assert bodies.strouhal(t, cl, length, 0.0) is None
    rows = [{"t": k // 3, "body": b, "source": s, "cl": 0.0}
            for k, (b, s) in enumerate([("all", "impulse"), ("0", "wall"), ("1", "wall")] * 3)]
    assert [r["t"] for r in bodies.settled(rows, "1")] == [1, 2]
    assert len(bodies.settled(rows, source="wall")) == 5


def _with_far_wake(data, integrator):
    """A Simulation of `data` (a circle in a stream, wake cut 1 behind it) whose far wake
    holds the circulation of 300 blobs gathered at the start, as if cut earlier (of zero
    sum, which leaves the run's circulation check as it was)."""
    from vortexblob.simulation import Simulation

    data = {**data, "flow": {**data["flow"], "wake_length": 1.0},
            "time": {**data["time"], "integrator": integrator}}
    sim = Simulation(sc.from_dict(data, "<far wake>"))
    rng = np.random.default_rng(11)
    circulation = rng.normal(0.0, 0.05, 300)
    sim.bodies.cut.apply(rng.uniform([1.5, -0.8], [3.0, 0.8], (300, 2)),
                         circulation - circulation.mean(), 0.0, sim.time)
    assert len(sim.bodies.cut.far_circulation) > 20  # 30 nodes of cell 0.4
    return sim


def _nodes_rate(cut, positions, circulation, t):
    """z x sum_n Gamma_n (U + u_blobs(x_n)), the blobs' velocity at the nodes summed
    directly with the nodes' core: the rate WakeCut.apply takes at a step's end."""
    nodes = cut.far_positions(t)
    w = cut.stream + biot_savart.velocity(positions, circulation, cut.core, nodes,
                                          method="direct")
    return np.array([cut.far_circulation @ w[:, 1], -(cut.far_circulation @ w[:, 0])])


VORTEX = {**BASE, "bodies": [{"type": "circle", "radius": 0.3}],
          "vortices": [{"type": "gaussian", "circulation": 0.5, "core_radius": 0.2,
                        "center": [-0.8, 0.0]}],
          "discretization": {"spacing": 0.05, "threshold": 1e-9},
          "time": {"end": 0.1, "dt": 0.05}}


def test_a_stage_gives_the_far_wake_impulse_rate_that_the_nodes_sum_gives():
    """Bodies.stage returns the velocity at the blobs (Bodies.velocity's) and d/dt of the
    far wake's impulse from the far wake's velocity at the blobs, which the stage has: by
    the kernel's oddness the sum over the nodes of the blobs' velocity, to round-off; not
    the rate of the free stream alone (checked, so that the blobs' share is seen)."""
    sim = _with_far_wake(VORTEX, "rk2")
    b, cut = sim.blobs, sim.bodies.cut
    u, rate = sim.bodies.stage(sim._blob_velocity, b, sim.time)
    assert np.array_equal(u, sim.velocity())
    expected = _nodes_rate(cut, b.positions, b.circulation, sim.time)
    stream_only = cut.far_circulation.sum() * np.array([cut.stream[1], -cut.stream[0]])
    # the far wake's circulation sums to zero: the free stream's share is nil (1.0 measured)
    assert np.abs(expected - stream_only).max() > 0.5 * np.abs(expected).max()
    assert np.abs(rate - expected).max() < 1e-10 * np.abs(expected).max()  # measured 3.0e-15


@pytest.mark.parametrize("integrator", ["euler", "rk2"])
def test_a_step_moves_the_far_wake_impulse_by_its_stages_rates(integrator):
    """Over one step the far wake's impulse moves by the integrator's rule applied to the
    stages' rates: with Euler dt times the rate at the step's start (the blobs' sum at the
    nodes, taken independently here); with the midpoint rule by dt times the rate at the
    half step, which the Euler step of half dt and the nodes' sum at its blobs give."""
    sim = _with_far_wake(VORTEX, integrator)
    cut = sim.bodies.cut
    before, dt, t0 = cut.impulse.copy(), sim.scene.time.dt, sim.time
    b = sim.blobs
    if integrator == "euler":
        expected = dt * _nodes_rate(cut, b.positions, b.circulation, t0)
    else:
        u, dcirc, _, _ = sim._rates((b.positions, b.circulation, b.core_radius ** 2,
                                     np.zeros(2)), t0)
        half = b.positions + 0.5 * dt * u, b.circulation + 0.5 * dt * dcirc
        expected = dt * _nodes_rate(cut, *half, t0 + 0.5 * dt)
    assert sim.plan.substeps == 1
    removed = cut.removed
    sim.advance()
    assert cut.removed == removed  # no blob cut in this step: the impulse moved by the rate alone
    # measured 1.5e-13 (Euler) and 2.5e-13 (midpoint) of the change; the midpoint rule's
    # change differs from the step's start rate's by 1.9e-3 of it, which the bound sees
    assert np.abs(cut.impulse - before - expected).max() < 1e-10 * np.abs(expected).max()
