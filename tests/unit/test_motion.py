"""Bodies that move: the prescribed kinematics, the rigid motion's stream function, the
field of a body's own vorticity of solid rotation, the sheet of a moving wall, Kelvin's
theorem in one step, and the bad input of [bodies.motion]."""

import copy
import math

import numpy as np
import pytest

from vortexblob import analytic, bodies, scene as sc
from vortexblob.bodies import forces, motion, sheet
from vortexblob.simulation import Simulation

BASE = {"name": "m", "flow": {"viscosity": 0.01},
        "bodies": [{"type": "circle", "radius": 1.0, "motion": {"velocity": [-1.0, 0.0]}}],
        "discretization": {"spacing": 0.05}, "time": {"end": 0.1, "dt": 0.01},
        "diffusion": {"scheme": "pse"}, "remesh": {"every": 1}}


def with_motion(**keys):
    d = copy.deepcopy(BASE)
    d["bodies"][0]["motion"] = keys
    return d


HOVER = motion.MotionSpec(velocity=(0.3, -0.1), rotation_rate=0.2, oscillations=(
    motion.OscillationSpec(of="x", amplitude=1.4, frequency=0.25, phase=90.0),
    motion.OscillationSpec(of="angle", amplitude=45.0, frequency=0.25),
    motion.OscillationSpec(of="y", amplitude=0.2, frequency=0.5, phase=30.0)))


def test_prescribed_rates_are_the_derivatives_of_the_pose():
    """Velocity, rotation rate and both accelerations against centred differences of the
    pose (h = 1e-4: truncation about 1e-8 of the amplitudes)."""
    m = motion.Prescribed(HOVER, (0.5, 0.0), t0=1.0)
    h = 1e-4
    for t in (1.0, 1.7, 3.2):
        a, b, c = m(t - h), m(t), m(t + h)
        assert np.allclose((c.pivot - a.pivot) / (2 * h), b.velocity, atol=1e-7)
        assert (c.angle - a.angle) / (2 * h) == pytest.approx(b.rotation_rate, abs=1e-7)
        assert np.allclose((c.velocity - a.velocity) / (2 * h), b.acceleration, atol=1e-6)
        assert (c.rotation_rate - a.rotation_rate) / (2 * h) == pytest.approx(
            b.angular_acceleration, abs=1e-6)
    start = m(1.0)  # the pose at t0: the table's plus the oscillations' sin(phase)
    assert np.allclose(start.pivot, [0.5 + 1.4, 0.2 * math.sin(math.radians(30.0))])
    assert start.angle == 0.0


def test_the_rigid_motion_stream_function_gives_the_wall_velocity():
    state = motion.Prescribed(HOVER, (0.5, 0.0), 0.0)(0.8)
    rng = np.random.default_rng(0)
    x = rng.uniform(-2, 2, (50, 2))
    h = 1e-5
    dpsi_dy = (state.streamfunction(x + [0, h]) - state.streamfunction(x - [0, h])) / (2 * h)
    dpsi_dx = (state.streamfunction(x + [h, 0]) - state.streamfunction(x - [h, 0])) / (2 * h)
    assert np.allclose(np.column_stack((dpsi_dy, -dpsi_dx)), state.wall_velocity(x),
                       atol=1e-8)


def test_a_placed_body_keeps_its_shape_and_turns_about_its_pivot():
    body = bodies.ellipse((0.2, 0.1), (0.5, 0.1), 20.0, panels=64)
    state = motion.Kinematics(np.array([1.0, -1.0]), np.zeros(2), np.zeros(2), angle=0.7)
    moved = state.place(body.nodes, np.array([0.2, 0.1]))
    assert np.allclose(np.hypot(*(moved - [1.0, -1.0]).T), np.hypot(*(body.nodes - [0.2, 0.1]).T))
    assert np.allclose(np.diff(np.unwrap(np.arctan2(*(moved - [1.0, -1.0]).T[::-1])
                                         - np.arctan2(*(body.nodes - [0.2, 0.1]).T[::-1]))), 0)


def test_an_elliptic_patch_turns_as_kirchhoff_says_at_second_order_in_the_panels():
    """Inside an ellipse of uniform vorticity 1 the velocity is (-a y, b x) / (a + b)
    (Kirchhoff): the panel formula is exact for the polygon, which converges to the
    ellipse at second order (6.2e-5, 1.5e-5, 3.8e-6 measured for 200, 400, 800)."""
    a, b = 0.5, 0.15
    rng = np.random.default_rng(1)
    errors = []
    for n in (200, 400, 800):
        e = bodies.ellipse((0, 0), (a, b), 0.0, panels=n)
        p = bodies.Panels.of([e])
        q = rng.uniform(-1, 1, (4000, 2)) * [a, b]
        q = q[e.contains(q)][:500]
        u = sheet.patch_velocity([e], p, [1.0], q, [np.zeros(2)], [a])
        exact = np.column_stack((-a / (a + b) * q[:, 1], b / (a + b) * q[:, 0]))
        errors.append(np.abs(u - exact).max())
    assert errors[0] < 1e-4
    assert np.all(np.log2(np.array(errors[:-1]) / errors[1:]) > 1.9)


def test_a_circular_patch_is_a_point_vortex_outside_and_solid_rotation_inside():
    c = bodies.circle((0.3, -0.2), 1.0, panels=2000)
    p = bodies.Panels.of([c])
    center = np.array([0.3, -0.2])
    x = center + np.array([[2.0, 0.0], [0.0, 3.0], [0.5, 0.0], [0.1, 0.4], [0.9, 0.9]])
    x = np.vstack((x, p.at(0.25)))  # on the wall too, where the field is continuous
    u = sheet.patch_velocity([c], p, [1.0], x, [center], [1.0])
    d = x - center
    r2 = (d * d).sum(axis=1)
    outside = r2 > 1.0
    gamma = c.area
    expected = np.where(outside[:, None],
                        gamma / (2 * math.pi) * np.column_stack((-d[:, 1], d[:, 0])) / r2[:, None],
                        0.5 * np.column_stack((-d[:, 1], d[:, 0])))
    assert np.abs(u - expected).max() < 1e-3  # the inscribed polygon's own difference


def test_a_translating_wall_in_fluid_at_rest_has_the_held_walls_sheet():
    """Galilean invariance of the sheet: the body moving at -U through fluid at rest and
    the body held in the stream U need the same slip sheet, to round-off."""
    body = bodies.naca4("2412", 1.0, 8.0, panels=120)
    held = bodies.Sheet([body], (1.0, 0.0))
    moving = bodies.Sheet([body])
    state = motion.Kinematics(np.zeros(2), np.array([-1.0, 0.0]), np.zeros(2))
    quarters = np.zeros((2 * len(held.panels), 2))
    g_held = held.strength(quarters)
    g_moving = moving.strength(quarters, state.streamfunction(moving.panels.midpoints))
    assert np.abs(g_held - g_moving).max() < 1e-12 * np.abs(g_held).max()


def test_body_impulses_of_a_circle_turning_about_its_center():
    """A circle (polygon area A, polar moment J) turning at W about its centroid: no
    linear impulse or momentum, second moment W J and angular momentum W J."""
    c = bodies.circle((0.0, 0.0), 1.0, panels=400)
    state = motion.Kinematics(np.zeros(2), np.zeros(2), np.zeros(2), rotation_rate=2.0)
    out = forces.body_impulses(c, state)
    x, y = c.nodes.T
    x1, y1 = np.roll(x, -1), np.roll(y, -1)
    polar = ((x * x + x * x1 + x1 * x1 + y * y + y * y1 + y1 * y1) * (x * y1 - x1 * y)).sum() / 12
    assert polar == pytest.approx(math.pi / 2, rel=1e-3)
    assert np.allclose(out[[0, 1, 3, 4]], 0.0, atol=1e-12)
    assert out[2] == pytest.approx(2.0 * polar) and out[5] == pytest.approx(2.0 * polar)


def test_a_turning_body_leaves_minus_twice_its_area_times_the_rate_in_the_fluid():
    """Kelvin: the circle set turning at W = 1 holds 2 A W; after each step the blobs
    hold -2 A W, to round-off (sum |Omega| about 4 pi here)."""
    s = Simulation(sc.from_dict(_turning()))
    area = s.bodies.shapes[0].area
    for _ in range(3):
        s.advance()
        assert s.blobs.circulation.sum() == pytest.approx(-2.0 * area, rel=1e-12)
    assert s.bodies.removed_circulation == pytest.approx(2.0 * area, rel=1e-12)


def _turning():
    d = with_motion(rotation_rate=1.0)
    d["bodies"][0]["reference_speed"] = 1.0
    return d


def test_the_exact_moment_of_the_rotated_cylinder_tends_to_its_steady_value():
    """The Talbot inversion against the closed forms it must meet: the steady moment
    -4 pi nu a^2 W at late times, the Rayleigh layer's -2 pi a^2 W sqrt(nu / pi t) at
    early ones, the wall's own speed W a at r = a, and the inverse of 1 / (s + 1)."""
    assert analytic.talbot_inverse(lambda s: 1.0 / (s + 1.0), [1.0])[0] == pytest.approx(
        math.exp(-1.0), abs=1e-11)
    nu = 0.01
    late = analytic.rotating_cylinder_moment([1e4], 1.0, 1.0, nu)[0]
    assert late == pytest.approx(-4 * math.pi * nu, rel=0.01)
    early = analytic.rotating_cylinder_moment([1e-4], 1.0, 1.0, nu)[0]
    assert early == pytest.approx(-2 * math.pi * math.sqrt(nu / (math.pi * 1e-4)), rel=0.01)
    u = analytic.rotating_cylinder_velocity([1.0, 3.0], 1.0, 1.0, 1.0, nu)
    assert u[0] == pytest.approx(1.0, abs=1e-9) and abs(u[1]) < 1e-12


def test_stokes_oscillating_cylinder_has_its_limits_and_wangs_expansion():
    """Stokes' linear solution against what it must meet: Wang's large-beta expansion
    (its next term is O((pi beta)^-2), so the two agree to 1e-4 at beta = 100 and to 1e-9
    at 10^5), the potential added mass C_m = 2 as beta grows, and the Stokes-layer damping
    C_d KC = (3 pi^3 / 2) (pi beta)^(-1/2) at leading order."""
    for beta, tol in ((100.0, 1e-4), (1e5, 1e-9)):
        exact, wang = analytic.stokes_oscillating_cylinder(beta), analytic.wang_coefficients(beta)
        assert exact[0] == pytest.approx(wang[0], rel=tol)
        assert exact[1] == pytest.approx(wang[1], rel=tol)
    cm, cdkc = analytic.stokes_oscillating_cylinder(1e9)
    assert cm == pytest.approx(2.0, abs=1e-3)
    assert cdkc == pytest.approx(1.5 * math.pi ** 3 / math.sqrt(math.pi * 1e9), rel=1e-4)


def test_the_morison_fit_recovers_a_morison_force():
    """A force made of a known added mass and quadratic drag, sampled over two periods at
    an arbitrary phase, gives back both coefficients; a span of a fraction of a period is
    refused."""
    f, speed = 2.0, 0.8
    t = np.linspace(0.25, 1.25, 801)
    u = speed * np.cos(2 * math.pi * f * t + 0.3)
    a = -2 * math.pi * f * speed * np.sin(2 * math.pi * f * t + 0.3)
    force = -1.23 * math.pi / 4 * a - 0.5 * 5.5 * u * np.abs(u)
    c_a, c_d = analytic.morison_coefficients(t, force, u, a, 1.0, f, speed)
    assert c_a == pytest.approx(1.23, rel=1e-5) and c_d == pytest.approx(5.5, rel=1e-4)
    with pytest.raises(ValueError, match="periods"):
        analytic.morison_coefficients(t[:300], force[:300], u[:300], a[:300], 1.0, f, speed)


@pytest.mark.parametrize("keys, table, key", [
    ({"speed": 1.0}, "bodies[0].motion", "speed"),
    ({"oscillations": [{"of": "z", "amplitude": 1.0, "frequency": 1.0}]},
     "bodies[0].motion.oscillations[0]", "of"),
    ({"oscillations": [{"of": "x", "amplitude": 1.0, "frequency": 0.0}]},
     "bodies[0].motion.oscillations[0]", "frequency"),
    ({"oscillations": [{"of": "x", "amplitude": 1.0, "frequency": float("inf")}]},
     "bodies[0].motion.oscillations[0]", "frequency"),
    ({"oscillations": [{"of": "x", "amplitude": 1.0}]},
     "bodies[0].motion.oscillations[0]", "frequency"),
    ({"oscillations": {"of": "x"}}, "bodies[0].motion", "oscillations"),
    ({"rotation_rate": 1.0}, "bodies[0]", "reference_speed"),
    ({"pivot": [1.0]}, "bodies[0].motion", "pivot"),
])
def test_bad_motion_is_refused_naming_the_key(keys, table, key):
    with pytest.raises(sc.SceneError) as err:
        sc.from_dict(with_motion(**keys))
    assert (err.value.table, err.value.key) == (table, key)


def test_bodies_that_touch_along_their_motion_are_refused():
    d = copy.deepcopy(BASE)
    d["bodies"] = [{"type": "circle", "radius": 0.5},
                   {"type": "circle", "radius": 0.5, "center": [3.0, 0.0],
                    "motion": {"velocity": [-1.0, 0.0]}}]
    d["time"]["end"] = 1.0
    sc.from_dict(d)  # 1.0 apart at t = 1
    d["time"]["end"] = 2.5
    with pytest.raises(sc.SceneError, match=r"into contact with bodies\[0\] at t = 2"):
        sc.from_dict(d)


def test_a_vortex_inside_the_body_at_its_starting_pose_is_refused():
    d = with_motion(oscillations=[{"of": "x", "amplitude": 3.0, "frequency": 0.1,
                                   "phase": 90.0}])
    d["vortices"] = [{"type": "gaussian", "circulation": 1.0, "core_radius": 0.1,
                      "center": [3.0, 0.0]}]
    with pytest.raises(sc.SceneError) as err:
        sc.from_dict(d)
    assert (err.value.table, err.value.key) == ("vortices[0]", "center")
    d["vortices"][0]["center"] = [0.0, 0.0]  # inside the table's pose, not the start's
    sc.from_dict(d)


def test_a_body_travelling_past_the_wake_cut_is_refused():
    d = copy.deepcopy(BASE)
    d["flow"].update(freestream=[1.0, 0.0], wake_length=2.0)
    d["bodies"][0]["motion"] = {"velocity": [1.0, 0.0]}
    d["time"]["end"] = 1.0
    sc.from_dict(d)
    d["time"]["end"] = 2.5
    with pytest.raises(sc.SceneError) as err:
        sc.from_dict(d)
    assert (err.value.table, err.value.key) == ("flow", "wake_length")


def test_a_motion_can_be_set_on_a_body_without_a_motion_table():
    d = copy.deepcopy(BASE)
    del d["bodies"][0]["motion"]
    d = sc.apply_overrides(d, {"bodies.0.motion.velocity": [-1.0, 0.0]}, "<test>")
    scene = sc.from_dict(d)
    assert scene.bodies[0].motion.velocity == (-1.0, 0.0)
    assert sc.from_dict(scene.to_dict()) == scene


def test_a_motion_passed_through_the_api_is_the_motion_of_the_run():
    """A user's callable in the place of the table: the same kinematics give the same
    forces and kinematics rows as the case file's motion."""
    scene = sc.from_dict(BASE)
    table = Simulation(scene)
    spec = scene.bodies[0]

    def towed(t):
        return motion.Kinematics(np.array([-t, 0.0]), np.array([-1.0, 0.0]), np.zeros(2))

    api = Simulation(scene, motions=[towed])
    for s in (table, api):
        for _ in range(2):
            s.advance()
    assert spec.pivot.tolist() == [0.0, 0.0]
    assert [r["fx"] for r in api.forces] == pytest.approx([r["fx"] for r in table.forces],
                                                         rel=1e-12)
    assert api.bodies.kinematics_rows[-1]["x"] == pytest.approx(-0.02)


def test_the_turning_bodys_stream_function_gives_its_velocity():
    """The solid rotation's psi (Green's identity over the panels) against its velocity
    (the complex panel formula, Laurent far field) inside the body and out: centred
    differences of psi give the velocity to 1e-8 (5e-11 measured)."""
    e = bodies.ellipse((0.2, 0.1), (0.5, 0.15), 30.0, panels=300)
    s = bodies.Sheet([e])
    x = np.random.default_rng(2).uniform(-1.2, 1.2, (200, 2))
    h = 1e-5

    def psi(p):
        return s.rotation_streamfunction([0.5], p)

    grad = np.column_stack(((psi(x + [0, h]) - psi(x - [0, h])) / (2 * h),
                            -(psi(x + [h, 0]) - psi(x - [h, 0])) / (2 * h)))
    assert e.contains(x).any() and np.abs(grad - s.rotation_velocity([0.5], x)).max() < 1e-8
