import numpy as np
import pytest

from vortexblob import integrators

NAMES = sorted(integrators.INTEGRATORS)


@pytest.mark.parametrize("name", NAMES)
def test_order_on_a_rotating_oscillator(name):
    """y' = A y, A a rotation and a decay: the error at t = 1 falls like dt^order."""
    step = integrators.get(name)
    a = np.array([[-0.3, 2.0], [-2.0, -0.3]])
    exact = np.array([np.exp(-0.3) * np.cos(2.0), -np.exp(-0.3) * np.sin(2.0)])

    def f(state, t):
        return (a @ state[0], None)

    errors, dts = [], []
    for n in (20, 40, 80, 160):
        state = (np.array([1.0, 0.0]), np.array([5.0]))
        for k in range(n):
            state = step(f, state, k / n, 1.0 / n)
        assert state[1][0] == 5.0  # a None rate leaves the component as it is
        errors.append(np.abs(state[0] - exact).max())
        dts.append(1.0 / n)
    order = np.polyfit(np.log(dts), np.log(errors), 1)[0]
    assert order == pytest.approx(step.order, abs=0.15)


@pytest.mark.parametrize("name", NAMES)
def test_stability_interval_on_the_real_axis(name):
    step = integrators.get(name)
    for factor, bounded in ((0.99, True), (1.01, False)):
        y = (np.array([1.0]),)
        lam = -step.stability_interval * factor
        for _ in range(3000):
            y = step(lambda s, t: (lam * s[0],), y, 0.0, 1.0)
        assert (abs(y[0][0]) < 1.0) == bounded
