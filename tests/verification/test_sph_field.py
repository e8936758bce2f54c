"""sph_field (Eq. 30 on particle values): order where stable, refusal where not."""

import pytest

from vortexblob import NumericalFailure, Simulation
from tests.helpers import fitted_order, scene_with


def field_scene(**kw):
    return scene_with("sph_field", **kw)


def test_second_order_where_stable():
    order, _ = fitted_order("sph_field", [0.08, 0.056, 0.04], nu=0.02, start=0.5, end=0.6,
                            dt=0.0125, integrator="rk4", remesh=2, threshold=1e-6)
    assert order == pytest.approx(2.0, abs=0.3)


@pytest.mark.slow
def test_refused_where_the_edge_modes_would_grow():
    with pytest.raises(NumericalFailure, match=r"unstable on this blob set.*lambda h\^2 = 0\.4"):
        Simulation(field_scene(h=0.02, end=2.0))
    # the same blobs for a tenth of the time grow modes by exp(1.0) only: accepted
    Simulation(field_scene(h=0.02, end=1.1))
