"""Every registered diffusion scheme and vortex type keeps the contract the rest of the
package relies on; a new entry in a registry is tested here without a line added."""

import json
import math

import numpy as np
import pytest

from vortexblob import Simulation, diffusion, initial, integrators
from vortexblob.blobs import Blobs
from tests.helpers import scene_with

SCHEMES = sorted(diffusion.SCHEMES)
#: One example table per vortex type (a type without one fails the test below).
VORTEX_EXAMPLES = {
    "lamb_oseen": {"circulation": 1.0},
    "gaussian": {"circulation": -0.7, "core_radius": 0.25, "center": [0.1, -0.2]},
    "point": {"circulation": 0.3},
    "pair": {"circulation": 1.0, "separation": 0.8, "core_radius": 0.2, "angle": 30.0},
    "dipole": {"circulation": 1.0, "separation": 0.8, "core_radius": 0.2},
    "elliptic_patch": {"vorticity": 5.0, "semi_axes": [0.5, 0.25], "edge": 0.02},
}


def small_scene(scheme, **kw):
    values = dict(h=0.1, nu=0.01, dt=0.05, end=1.3, remesh=2, threshold=1e-6)
    values.update(kw)
    return scene_with(scheme, **values)


@pytest.mark.parametrize("name", SCHEMES)
def test_scheme_rates_limits_and_refusal(name):
    scene = small_scene(name)
    scheme = diffusion.build(scene)
    assert scheme.name == name
    blobs = initial.make_blobs(scene)
    rates = scheme.rates(blobs.positions, blobs.circulation, blobs.core_radius, blobs.area)
    assert len(rates) == 2
    for rate in rates:
        assert rate is None or (rate.shape == (len(blobs),) and np.isfinite(rate).all())
    for step in integrators.INTEGRATORS.values():
        limit = scheme.limit(step)
        assert limit > 0.0 and not math.isnan(limit)
    assert scheme.refusal(blobs, 0.3) is None
    moved = scheme.after_step(blobs.positions, 0.05)
    assert moved.shape == blobs.positions.shape and np.isfinite(moved).all()


@pytest.mark.parametrize("name", SCHEMES)
def test_scheme_state_restores_an_exact_continuation(name):
    """Steps after restore(state()) equal the steps the run would have taken."""
    first = Simulation(small_scene(name))
    for _ in range(2):
        first.advance()
    saved = {k: (v.copy() if isinstance(v, np.ndarray) else v) for k, v in first.state().items()}
    json.loads(str(saved["scheme"]))
    for _ in range(3):
        first.advance()
    second = Simulation(small_scene(name))
    second.restore(saved)
    for _ in range(3):
        second.advance()
    assert np.array_equal(first.blobs.positions, second.blobs.positions)
    assert np.array_equal(first.blobs.circulation, second.blobs.circulation)
    assert np.array_equal(first.blobs.core_radius, second.blobs.core_radius)


def test_every_vortex_type_has_an_example():
    assert set(VORTEX_EXAMPLES) == set(initial.ELEMENTS)


@pytest.mark.parametrize("kind", sorted(initial.ELEMENTS))
def test_vortex_type_carries_its_circulation_and_round_trips(kind):
    from vortexblob import scene as sc

    table = {"type": kind, **VORTEX_EXAMPLES[kind]}
    data = {"name": "contract", "flow": {"viscosity": 0.01}, "vortices": [table],
            "discretization": {"spacing": 0.02, "threshold": 1e-9},
            "diffusion": {"scheme": "pse"}, "time": {"start": 1.0, "end": 1.1, "dt": 0.05}}
    scene = sc.from_dict(data, "<contract>")
    (element,) = scene.vortices
    assert initial.build_element(element.to_dict(), "<again>", "vortices[0]") == element
    blobs = initial.make_blobs(scene)
    assert isinstance(blobs, Blobs) and len(blobs) > 0
    parts = element.parts() if hasattr(element, "parts") else [(element.circulation, None)]
    expected = sum(g for g, _ in parts)
    scale = max(abs(g) for g, _ in parts)
    # A smoothed patch edge moves circulation by O(edge^2 / a^2); the Gaussians carry
    # theirs to the lattice quadrature and the threshold.
    tolerance = 5e-3 if kind == "elliptic_patch" else 1e-7
    assert abs(blobs.circulation.sum() - expected) <= tolerance * scale
