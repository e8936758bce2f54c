"""The MPS diffusion scheme (Eq. 70b in d dimensions) on Lamb-Oseen."""

import pytest

from vortexblob import diffusion, integrators, stability
from tests.helpers import ORDER_CASE as LAMB_OSEEN
from tests.helpers import fitted_order, scene_with


@pytest.mark.slow
def test_mps_error_is_second_order_in_h():
    order, _ = fitted_order("mps", [0.06, 0.042, 0.03], **LAMB_OSEEN)
    assert order == pytest.approx(2.0, abs=0.3)


@pytest.mark.slow
def test_mps_limit_is_the_finite_cloud_one():
    s = diffusion.build(scene_with("mps", overlap=1.0, h=1.0, nu=1.0))
    rk2 = integrators.get("rk2")
    limit = s.limit(rk2)
    assert limit < s.lattice_limit(rk2)
    assert stability.growth_on_lattice(s, 1.0, 0.97 * limit, rk2) < 2.0
    assert stability.growth_on_lattice(s, 1.0, 1.1 * limit, rk2) > 1e3
