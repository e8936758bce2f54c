"""The MPS diffusion scheme (Eq. 70b in d dimensions) on Lamb-Oseen."""

import numpy as np
import pytest

from vortexblob import Simulation, diffusion, integrators
from tests.verification.test_pse import scene_with


def test_mps_error_is_second_order_in_h():
    hs = np.array([0.06, 0.042, 0.03])
    errors = []
    for h in hs:
        sim = Simulation(scene_with("mps", nu=0.02, start=0.5, end=1.0, h=h, dt=0.025,
                                    integrator="rk4", remesh=2, threshold=1e-6))
        sim.run()
        errors.append(sim.errors()["l2"])
    order = np.polyfit(np.log(hs), np.log(errors), 1)[0]
    assert order == pytest.approx(2.0, abs=0.3)


def test_mps_limit_is_the_finite_cloud_one():
    s = diffusion.get("mps")(scene_with("mps", overlap=1.0, h=1.0, nu=1.0))
    rk2 = integrators.get("rk2")
    limit = s.diffusion_limit(rk2)
    assert limit < s.lattice_limit(rk2)
    assert diffusion.growth_on_lattice(s, 0.97 * limit, rk2) < 2.0
    assert diffusion.growth_on_lattice(s, 1.1 * limit, rk2) > 1e3
