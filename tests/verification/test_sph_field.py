"""sph_field (Eq. 30 on particle values): order where stable, refusal where not."""

import dataclasses

import numpy as np
import pytest

from vortexblob import NumericalFailure, Simulation
from tests.conftest import lamb_oseen_scene


def field_scene(**kw):
    scene = lamb_oseen_scene(**kw)
    return dataclasses.replace(scene, diffusion=dataclasses.replace(scene.diffusion,
                                                                    scheme="sph_field"))


def test_second_order_where_stable():
    hs = np.array([0.08, 0.056, 0.04])
    errors = []
    for h in hs:
        sim = Simulation(field_scene(nu=0.02, start=0.5, end=0.6, h=h, dt=0.0125,
                                     integrator="rk4", remesh=2, threshold=1e-6))
        sim.run()
        errors.append(sim.errors()["l2"])
    order = np.polyfit(np.log(hs), np.log(errors), 1)[0]
    assert order == pytest.approx(2.0, abs=0.3)


def test_refused_where_the_edge_modes_would_grow():
    with pytest.raises(NumericalFailure, match=r"unstable on this blob set.*lambda h\^2 = 0\.4"):
        Simulation(field_scene(h=0.02, end=2.0))
    # the same blobs for a tenth of the time grow modes by exp(1.0) only: accepted
    Simulation(field_scene(h=0.02, end=1.1))
