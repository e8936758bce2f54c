import math
from dataclasses import replace

import numpy as np
import pytest

from vortexblob.analytic import burgers_cole_hopf
from vortexblob.oned import ivp


def test_cole_hopf_keeps_the_stationary_viscous_shock_to_second_order_in_the_nodes():
    nu, U = 0.05, 0.7
    shock = lambda x: -U * np.tanh(U * (x - 0.3) / (2 * nu))  # noqa: E731
    x = np.linspace(-1, 1.5, 41)
    coarse = np.abs(burgers_cole_hopf(x, 0.8, nu, shock) - shock(x)).max()
    fine = np.abs(burgers_cole_hopf(x, 0.8, nu, shock, points=160001) - shock(x)).max()
    assert coarse < 1e-6
    assert coarse / fine > 12  # trapezoidal rule: 16 for 4 times the nodes


def test_fdm_burgers_at_369_cells_matches_cole_hopf_to_1e_3():
    p = ivp.PROBLEMS["burgers"]
    r = ivp.fdm(p, n=369, snapshots=1)
    exact = burgers_cole_hopf(r.x[-1], p.end_time, p.viscosity, ivp.ramp_velocity)
    assert r.times[-1] == pytest.approx(p.end_time)
    assert np.abs(r.u[-1] - exact).max() < 1e-3


def test_fdm_burgers_converges_at_second_order():
    p = ivp.PROBLEMS["burgers"]
    errors = []
    for n in (123, 369):
        r = ivp.fdm(p, n=n, snapshots=1)
        exact = burgers_cole_hopf(r.x[-1], p.end_time, p.viscosity, ivp.ramp_velocity)
        errors.append(np.abs(r.u[-1] - exact).max())
    assert math.log(errors[0] / errors[1]) / math.log(3) > 1.8


@pytest.mark.parametrize("method", ["SPH0", "MPS"])
def test_inviscid_gravity_particles_follow_the_exact_paths(method):
    """Free-space gravity on ordered particles is constant in time, so x = X + a t^2 / 2 and
    u = a t exactly (rk2 is exact for constant acceleration); rho converges to the
    continuum solution rho0 / (1 - 2 pi G rho0 t^2)."""
    p = replace(ivp.PROBLEMS["gravity_trapezoid"], steps=4000)
    r = ivp.lagrangian(p, method, snapshots=2)
    t = r.times[-1]
    a = ivp.gravity_acceleration(r.mass, p.gravity)
    assert np.allclose(r.x[-1], r.x[0] + 0.5 * a * t * t, atol=1e-12, rtol=0)
    assert np.allclose(r.u[-1], a * t, atol=1e-12, rtol=0)
    _, rho, _ = ivp.gravity_exact(p, t, r.x[0])
    assert np.linalg.norm(r.rho[-1] - rho) / np.linalg.norm(rho) < 0.05
    assert not r.failure


def test_lagrangian_mass_is_conserved_exactly_and_the_fixed_grid_takes_fluid_in():
    p = replace(ivp.PROBLEMS["viscous_exponential"], steps=4000)
    ref = ivp.lagrangian_reference(p, n=101, snapshots=4)
    total = ref.mass.sum()
    for x, rho in zip(ref.x, ref.rho):
        assert np.sum(rho * ivp.centred_widths(x)) == pytest.approx(total, rel=1e-13)
    fdm = ivp.fdm(ivp.PROBLEMS["gravity_rectangle"], snapshots=1)
    assert fdm.rho[-1].sum() / fdm.rho[0].sum() - 1 > 0.05


def test_reference_and_particles_agree_on_the_viscous_exponential():
    p = replace(ivp.PROBLEMS["viscous_exponential"], steps=4000)
    ref = ivp.lagrangian_reference(p, n=201, snapshots=1)
    r = ivp.lagrangian(p, "SPH0", snapshots=1)
    rho_ref = np.interp(r.x[0], ref.x[0], ref.rho[-1])
    assert np.linalg.norm(r.rho[-1] - rho_ref) / np.linalg.norm(rho_ref) < 0.05


@pytest.mark.slow
def test_crossing_particles_stop_the_run_with_the_snapshots_kept():
    r = ivp.lagrangian(ivp.PROBLEMS["burgers"], "SPH0", snapshots=8)
    assert "particles crossed" in r.failure
    assert 0 < r.times[-1] < ivp.PROBLEMS["burgers"].end_time
    assert all(np.all(np.diff(x) > 0) for x in r.x)


def test_bad_lengths_choice_is_refused():
    with pytest.raises(ValueError, match="lengths"):
        ivp.lagrangian(ivp.PROBLEMS["burgers"], "SPH0", lengths="mean")
