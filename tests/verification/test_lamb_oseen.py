"""Lamb-Oseen decay against the analytic solution: orders and invariants."""

import numpy as np
import pytest

from vortexblob import Simulation
from tests.helpers import fitted_order, lamb_oseen_scene


def test_sph_error_is_second_order_in_h_at_fixed_overlap():
    order, errors = fitted_order("sph", [0.06, 0.042, 0.03], nu=0.02, start=0.5, end=1.0,
                                 overlap=1.0, dt=0.025, integrator="rk4", remesh=2,
                                 threshold=1e-6)
    assert order == pytest.approx(2.0, abs=0.3)
    assert errors[-1] < 2e-2


def test_angular_impulse_grows_as_4_nu_gamma_t():
    sim = Simulation(lamb_oseen_scene(nu=0.02, gamma=-1.5, start=0.5, end=1.0, h=0.03, dt=0.025,
                                      remesh=2, threshold=1e-8))
    sim.run()
    report = sim.invariant_report()
    a = report["angular_impulse"]
    assert a["expected_growth"] == pytest.approx(4 * 0.02 * -1.5 * 0.5)
    assert a["growth_relative_error"] < 1e-3
    assert report["circulation"]["relative_error"] < 1e-3


def test_inviscid_gaussian_vortex_keeps_its_invariants_over_100_rk4_steps():
    """The semi-discrete system conserves all three exactly (the kernel is odd and
    perpendicular to x_i - x_j); what is left is rk4's error, 1.7e-12 at a local
    rotation of 0.02 rad per step (1.1e-10 at 0.04)."""
    from vortexblob import scene as sc

    data = {"name": "inviscid", "flow": {"viscosity": 0.0},
            "vortices": [{"type": "gaussian", "circulation": 1.0, "center": [0.1, -0.2],
                          "core_radius": 0.2}],
            "discretization": {"spacing": 0.04, "threshold": 1e-8},
            "time": {"start": 0.0, "end": 0.5, "dt": 0.005, "integrator": "rk4"}}
    sim = Simulation(sc.from_dict(data))
    assert sim.scheme.name == "none"
    sim.run()
    assert sim.step_count == 100
    report = sim.invariant_report()
    for name in ("circulation", "impulse_x", "impulse_y", "angular_impulse"):
        entry = report[name]
        scale = max(abs(entry["initial"]), sim.reference.scales[name])
        assert abs(entry["final"] - entry["initial"]) <= 1e-10 * scale, name


@pytest.mark.parametrize("name, steps", [("euler", (200, 400, 800)), ("rk2", (25, 50, 100)),
                                         ("rk4", (8, 16, 32))])
def test_time_order_of_every_integrator(name, steps):
    """Two point blobs of circulation Gamma at separation b rotate at the exact rate
    Gamma (1 - exp(-b^2 / 2 sigma^2)) / (pi b^2)."""
    from vortexblob import scene as sc

    def final_error(n):
        data = {"name": "pair", "flow": {"viscosity": 0.0},
                "vortices": [{"type": "point", "circulation": 1.0, "center": [-0.5, 0.0]},
                             {"type": "point", "circulation": 1.0, "center": [0.5, 0.0]}],
                "discretization": {"spacing": 0.3, "overlap": 1.0},
                "time": {"start": 0.0, "end": 4.0, "dt": 4.0 / n, "integrator": name}}
        sim = Simulation(sc.from_dict(data))
        sim.run()
        rate = (1 - np.exp(-1.0 / (2 * 0.3 ** 2))) / np.pi
        angle = rate * 4.0
        exact = 0.5 * np.array([[-np.cos(angle), -np.sin(angle)], [np.cos(angle), np.sin(angle)]])
        return np.abs(sim.blobs.positions - exact).max()

    errors = [final_error(n) for n in steps]
    order = np.polyfit(np.log(4.0 / np.array(steps)), np.log(errors), 1)[0]
    from vortexblob import integrators

    assert order == pytest.approx(integrators.get(name).order, abs=0.2)


@pytest.mark.slow
def test_sph_stays_second_order_with_lambda42():
    """The paper's scheme multiplies each mode's decay rate by exp(-sigma^2 q^2 / 2): an
    O(sigma^2) error of the scheme itself, which no remeshing kernel removes (order 2.04
    with Lambda_4,2 at h = 0.05, 0.04, 0.03)."""
    from tests.helpers import ORDER_CASE

    order, _ = fitted_order("sph", [0.05, 0.04, 0.03], **dict(ORDER_CASE, kernel="lambda42"))
    assert order == pytest.approx(2.0, abs=0.3)


@pytest.mark.slow
def test_the_accurate_case_reaches_its_error():
    """cases/lamb_oseen_accurate.toml: pse4, rk4, Lambda_4,2 every 2 steps, h = 0.015,
    the mesh velocity at 1e-4 (measured 9.4e-6)."""
    import vortexblob as vb
    from tests.helpers import CASES

    summary = vb.run_case(CASES / "lamb_oseen_accurate.toml")
    assert summary["error"]["l2"] < 1e-5
    # population control at threshold 1e-7 drops 7.6e-8 of the circulation
    assert summary["invariants"]["circulation"]["relative_error"] < 1e-6
