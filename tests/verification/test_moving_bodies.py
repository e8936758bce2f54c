"""Bodies that move against exact results: the impulsively rotated cylinder (its moment
from the Laplace transform of the radial diffusion, its circulation by Kelvin) and
Galilean invariance (a cylinder towed through fluid at rest against the held one in a
stream)."""

import numpy as np
import pytest

from vortexblob import Simulation, analytic
from vortexblob.scene import load_case
from tests.helpers import ROOT


def rotating(spacing, dt, end):
    return Simulation(load_case(ROOT / "cases" / "rotating_cylinder.toml", {
        "discretization.spacing": spacing, "time.dt": dt, "time.end": end}))


def moment_error(sim):
    """(the largest relative error of the impulse moment against the exact one over
    0.2 <= t <= end, the largest relative error of the fluid's circulation against
    -2 A W over the steps)."""
    area = sim.bodies.shapes[0].area
    circulation = []
    while sim.step_count < sim.n_steps:
        sim.advance()
        circulation.append(sim.blobs.circulation.sum())
    t = np.array([r["t"] for r in sim.forces])
    mz = np.array([r["mz"] for r in sim.forces])
    exact = analytic.rotating_cylinder_moment(t, 1.0, 1.0, sim.scene.viscosity)
    late = t >= 0.2 - 1e-9
    return (float(np.max(np.abs(mz[late] / exact[late] - 1.0))),
            float(np.max(np.abs(np.array(circulation) / (-2.0 * area) - 1.0))))


@pytest.mark.slow
def test_the_rotated_cylinder_has_the_exact_moment_and_circulation():
    """a = 1, W = 1, nu = 0.01 to t = 1: the moment within 1 % of the exact solution over
    0.2 <= t <= 1 at h = 0.02 (0.64 % measured), closer than at h = 0.04 (4.0 %: the layer
    sqrt(nu t) is one spacing there at t = 0.2); the fluid holds -2 A W after every step
    to 1e-10 (1e-15 measured)."""
    fine, kelvin = moment_error(rotating(0.02, 0.02, 1.0))
    coarse, _ = moment_error(rotating(0.04, 0.04, 1.0))
    assert fine < 0.01 and kelvin < 1e-10
    assert coarse > fine


def profile_error(spacing):
    """The largest |u_theta - exact| on the x axis at t = 0.5 from three spacings off the
    wall to r = 1.5."""
    sim = rotating(spacing, spacing, 0.5)
    sim.advance_to(0.5)
    r = np.arange(1.0 + 3 * spacing, 1.5 + 1e-9, spacing / 2)
    u = sim.velocity(np.column_stack((r, np.zeros_like(r))))[:, 1]
    return float(np.abs(u - analytic.rotating_cylinder_velocity(r, 0.5, 1.0, 1.0, 0.01)).max())


@pytest.mark.slow
def test_the_rotated_cylinders_fluid_turns_with_the_exact_profile():
    """u_theta(r, t = 0.5) against the exact profile, which falls from 0.88 W a at
    r = 1.02 to 0.01 W a at 1.5: from three spacings off the wall, within 0.015 W a at
    h = 0.02 (0.0124 measured) and closer than at h = 0.04 (0.0161). Nearer the wall the
    blobs' cores and the residual sheet of the step smooth the profile (0.04 W a at
    one spacing, both spacings)."""
    fine = profile_error(0.02)
    assert fine < 0.015
    assert profile_error(0.04) > fine


def cylinder(overrides):
    return Simulation(load_case(ROOT / "cases" / "cylinder_re550.toml", {
        "discretization.spacing": 0.02, "flow.viscosity": 0.02, "time.end": 0.3,
        "time.dt": 0.01, **overrides}))


@pytest.mark.slow
def test_a_towed_cylinder_feels_the_held_cylinders_drag():
    """Re = 100 at h = 0.02, dt = 0.01, to T = 0.3. The first step's impulse is the
    impulsive start's: the whole fluid's momentum 2 pi a^2 U for the held body (the stream
    started around it), the added mass pi a^2 U alone for the towed one (ratio 1.96
    measured). After it the drag is the same in the mean: the towed body crosses half a
    lattice cell a step, so its drag alternates from step to step about the held one's
    (2.7 % RMS measured); over two steps the two agree to 0.1 % RMS (0.08 % measured)."""
    held = cylinder({})
    towed = cylinder({"flow.freestream": [0.0, 0.0], "bodies.0.motion.velocity": [-1.0, 0.0]})
    for sim in (held, towed):
        sim.advance_to(0.3)
    h = np.array([r["cd"] for r in held.forces])
    t = np.array([r["cd"] for r in towed.forces])
    assert t[0] / h[0] == pytest.approx(0.5, rel=0.05)
    pair = np.ones(2) / 2
    h2, t2 = np.convolve(h[1:], pair, "valid"), np.convolve(t[1:], pair, "valid")
    times = np.array([r["t"] for r in held.forces])[2:]
    late = times >= 0.1
    rms = np.sqrt(np.mean((t2 - h2)[late] ** 2) / np.mean(h2[late] ** 2))
    assert rms < 1e-3
    lift = np.array([r["cl"] for r in towed.forces[1:]])
    assert np.abs(lift).max() < 1e-3 * t[1:].min()


def stokes_coefficients(spacing, dt):
    """(C_a, C_d) of the Morison fit to the in-line impulse force over the second period
    of the shipped small-amplitude case (KC = 0.5, beta = 100), run to t = 1."""
    sim = Simulation(load_case(ROOT / "cases" / "oscillating_cylinder_stokes.toml", {
        "discretization.spacing": spacing, "time.dt": dt, "time.end": 1.0}))
    sim.advance_to(1.0)
    (wave,) = sim.scene.bodies[0].motion.oscillations
    w, amplitude = 2 * np.pi * wave.frequency, wave.amplitude
    t = np.array([r["t"] for r in sim.forces])
    fx = np.array([r["fx"] for r in sim.forces])
    keep = t >= 0.5 - 1e-9
    u = -amplitude * w * np.sin(w * t[keep])
    a = -amplitude * w * w * np.cos(w * t[keep])
    return analytic.morison_coefficients(t[keep], fx[keep], u, a, 1.0, wave.frequency,
                                         amplitude * w)


@pytest.mark.slow
def test_a_small_oscillation_has_stokes_added_mass_and_damping():
    """KC = 0.5, beta = 100 (the Stokes layer 0.056 D; attached flow), second period:
    the added mass within 0.5 % of Stokes' C_m - 1 = 1.2258 at h = 0.02 and 0.014
    (-0.38 %, -0.22 % measured); the drag, the damping of a Stokes layer 2.8 and 4
    spacings deep, is 28 % and 14 % above Stokes' C_d = 5.540 and converges at second
    order (the error's ratio 2.0 for a spacing ratio 1.43 measured): extrapolated from
    the two, within 2 % of Stokes (5.55 measured)."""
    cm, cdkc = analytic.stokes_oscillating_cylinder(100.0)
    added, drag = cm - 1.0, cdkc / 0.5
    coarse, fine = stokes_coefficients(0.02, 0.01), stokes_coefficients(0.014, 0.005)
    for c_a, _ in (coarse, fine):
        assert c_a == pytest.approx(added, rel=0.005)
    assert (coarse[1] - drag) / (fine[1] - drag) > 1.6
    ratio2 = (0.02 / 0.014) ** 2
    extrapolated = (ratio2 * fine[1] - coarse[1]) / (ratio2 - 1.0)
    assert extrapolated == pytest.approx(drag, rel=0.02)
