"""Particle strength exchange against Lamb-Oseen: order, conservation, stability limit."""

import numpy as np
import pytest

from vortexblob import Simulation, diffusion, integrators, operators, stability
from tests.helpers import ORDER_CASE as LAMB_OSEEN
from tests.helpers import fitted_order, scene_with



def test_pse_error_is_second_order_in_h():
    order, _ = fitted_order("pse", [0.06, 0.042, 0.03], **LAMB_OSEEN)
    assert order == pytest.approx(2.0, abs=0.3)


@pytest.mark.slow
def test_pse4_is_fourth_order_where_remeshing_and_distortion_are_not_the_limit():
    """No remeshing over a short time, rk4 at a small step, fine spacings (the PSE width
    eps = sqrt(2) sigma against r_c = 0.2 goes from 0.21 to 0.11): measured 3.87."""
    order, errors = fitted_order("pse4", [0.03, 0.021, 0.015], nu=0.02, start=0.5, end=0.6,
                                 dt=0.005, integrator="rk4", remesh=0, threshold=1e-10)
    assert order > 3.7
    assert errors[-1] < 1e-5


@pytest.mark.parametrize("scheme", ["pse", "pse4"])
def test_pse_conserves_circulation_to_round_off(scheme):
    sim = Simulation(scene_with(scheme, nu=0.02, start=0.5, end=0.7, h=0.04, dt=0.025,
                                remesh=0))
    sim.run()
    assert sim.invariant_report()["circulation"]["relative_error"] < 1e-12


@pytest.mark.parametrize("order, tolerance", [(2, 1e-2), (4, 1e-4)])
def test_pse_laplacian_of_a_smooth_field(order, tolerance):
    h = 0.05
    i, j = np.meshgrid(np.arange(-40, 41), np.arange(-40, 41), indexing="ij")
    p = np.column_stack((i.ravel() * h, j.ravel() * h))
    f = np.sin(3 * p[:, 0]) * np.cos(2 * p[:, 1])
    lap = operators.pse_laplacian(p, f, h * h, h, order)
    inside = (np.abs(p) < 0.5).all(axis=1)
    assert np.abs(lap + 13 * f)[inside].max() < tolerance * 13


@pytest.mark.slow
@pytest.mark.parametrize("overlap", [1.0, 1.1])
def test_pse4_long_wave_rate_on_the_lattice_has_the_aliasing_error_of_its_moment(overlap):
    """The operator applied to cos(q x) with q h = 0.02 decays at nu q^2 (1 - e), e the
    lattice moment error stability.pse_rate_error (3.9e-6 at overlap 1, 9.2e-8 at 1.1;
    the continuum pse4 error (q eps)^4 is 1e-8 here), read at a node far from the edges."""
    h, q = 1.0, 0.02
    i, j = np.meshgrid(np.arange(-30, 31), np.arange(-30, 31), indexing="ij")
    p = np.column_stack((i.ravel() * h, j.ravel() * h))
    lap = operators.pse_laplacian(p, np.cos(q * p[:, 0]), h * h, overlap * h, order=4)
    centre = np.flatnonzero((i.ravel() == 0) & (j.ravel() == 0))[0]
    measured = 1.0 + lap[centre] / q ** 2
    expected = stability.pse_rate_error(overlap, 4)
    assert measured == pytest.approx(expected, abs=3e-8)
    assert expected > 3e-6 if overlap == 1.0 else expected < 1e-7


@pytest.mark.parametrize("scheme", ["pse", "pse4"])
def test_pse_limit_is_measured(scheme):
    s = diffusion.build(scene_with(scheme, overlap=1.0, h=1.0, nu=1.0))
    rk2 = integrators.get("rk2")
    predicted = s.limit(rk2)
    assert stability.measured_limit(s, 1.0, rk2) == pytest.approx(predicted, rel=0.02)


@pytest.mark.slow
def test_pse4_with_lambda42_remeshing_keeps_its_fourth_order():
    """Remeshed every 2 steps, pse4 converges at 3.77 with Lambda_4,2 and 1.88 with M4'
    (h = 0.05, 0.04, 0.03): the second-order remeshing kernel was its floor."""
    case = dict(LAMB_OSEEN, kernel="lambda42")
    order, _ = fitted_order("pse4", [0.05, 0.04, 0.03], **case)
    assert order >= 3.5
    order_m4p, _ = fitted_order("pse4", [0.05, 0.04, 0.03], **dict(LAMB_OSEEN, kernel="m4p"))
    assert order_m4p < 2.5
