"""Interacting vortices against their theories, at reduced resolution and with other
values than the shipped cases."""

import json
import math

import pytest

from vortexblob import Simulation, scene as sc


def run(tmp_path, vortex, spacing, end, dt, flow=None, remesh=5, start=0.0, **time):
    data = {"name": "scene", "flow": flow or {"viscosity": 0.0}, "vortices": [vortex],
            "discretization": {"spacing": spacing, "threshold": 1e-8},
            "time": {"start": start, "end": end, "dt": dt, **time},
            "remesh": {"every": remesh}, "output": {"every": 10, "checkpoint_every": 1000}}
    sim = Simulation(sc.from_dict(data))
    sim.run(out=tmp_path / "run")
    return json.loads((tmp_path / "run" / "summary.json").read_text()), sim


@pytest.mark.slow
def test_corotating_pair_rotates_at_gamma_over_pi_b2(tmp_path):
    vortex = {"type": "pair", "circulation": -2.0, "center": [0.3, -0.2], "separation": 0.8,
              "core_radius": 0.08, "angle": 25.0}
    summary, _ = run(tmp_path, vortex, spacing=0.03, end=1.5, dt=0.004)
    t = summary["theory"]
    assert t["theory"] == pytest.approx(-2.0 / (math.pi * 0.8 ** 2))
    assert t["relative_error"] < 0.01
    assert (tmp_path / "run" / "trajectories.png").exists()


@pytest.mark.slow
def test_dipole_translates_at_gamma_over_2_pi_b(tmp_path):
    vortex = {"type": "dipole", "circulation": 1.5, "center": [0.0, 0.5], "separation": 0.6,
              "core_radius": 0.07, "angle": 120.0}
    summary, sim = run(tmp_path, vortex, spacing=0.03, end=1.0, dt=0.004)
    t = summary["theory"]
    assert t["theory"] == pytest.approx(1.5 / (2 * math.pi * 0.6))
    assert t["relative_error"] < 0.01
    # it moves along (sin 120, -cos 120), not just at the right speed
    moved = sim.blobs.positions[sim.blobs.circulation > 0].mean(axis=0) - [0.0, 0.5]
    direction = moved / math.hypot(*moved)
    assert direction @ [math.sin(math.radians(120)), -math.cos(math.radians(120))] > 0.99


@pytest.mark.slow
def test_kirchhoff_ellipse_rotates_at_omega_ab_over_a_plus_b_squared(tmp_path):
    vortex = {"type": "elliptic_patch", "vorticity": -2.0, "center": [0.1, 0.1],
              "semi_axes": [0.6, 0.3], "angle": 40.0, "edge": 0.03}
    summary, _ = run(tmp_path, vortex, spacing=0.015, end=2.0, dt=0.05, remesh=2)
    t = summary["theory"]
    assert t["theory"] == pytest.approx(-2.0 * 0.18 / 0.81)
    assert t["relative_error"] < 0.02


@pytest.mark.slow
def test_freestream_carries_the_lamb_oseen_error_along(tmp_path):
    vortex = {"type": "lamb_oseen", "circulation": 1.0, "center": [0.2, 0.1]}
    flow = {"viscosity": 0.02}
    rest, _ = run(tmp_path / "rest", vortex, spacing=0.04, start=0.5, end=1.0, dt=0.025,
                  flow=flow)
    moving, sim = run(tmp_path / "moving", vortex, spacing=0.04, start=0.5, end=1.0, dt=0.025,
                      flow={**flow, "freestream": [0.6, -0.3]})
    assert moving["error"]["l2"] == pytest.approx(rest["error"]["l2"], rel=0.1)
    assert sim.solution.center(1.0) == pytest.approx([0.2 + 0.3, 0.1 - 0.15])
    # impulse = Gamma (c_y, -c_x) about the reference point: it follows the free stream,
    # up to the (sph) circulation drift times the distance travelled (the drift accrues
    # along the way, so the product matches to a few per cent, not exactly)
    inv = moving["invariants"]
    drift = inv["circulation"]["final"] - inv["circulation"]["initial"]
    c = sim.solution.center(1.0) - sim.reference.origin
    assert inv["impulse_x"]["final"] - inv["impulse_x"]["expected"] == pytest.approx(
        drift * c[1], rel=0.05)
    assert inv["impulse_y"]["final"] - inv["impulse_y"]["expected"] == pytest.approx(
        -drift * c[0], rel=0.05)


@pytest.mark.slow
def test_viscous_pair_merges_near_the_critical_core_ratio(tmp_path):
    """Re = |Gamma| / nu = 1000 as in the shipped case, other circulation and separation:
    time scales as b0^2 / Gamma. Critical a / b0: 0.22 (Le Dizes & Verga 2002) to 0.24
    (Meunier et al. 2002)."""
    gamma, b0 = -1.5, 0.8
    scale = b0 ** 2 / abs(gamma)
    vortex = {"type": "pair", "circulation": gamma, "center": [0.0, 0.0], "separation": b0,
              "core_radius": 0.2 * b0}
    summary, _ = run(tmp_path, vortex, spacing=0.05 * b0, end=12.0 * scale, dt=0.03 * scale,
                     flow={"viscosity": abs(gamma) / 1000.0})
    t = summary["theory"]
    assert 0.2 < t["measured"] < 0.28
    assert t["onset_time"] < t["merged_time"] <= 12.0 * scale
