"""Explicit Runge-Kutta integrators of dy/dt = f(y, t) on tuples of arrays.

A state is a tuple of arrays; f returns a tuple of the same length in which None
stands for a component that does not change. `stability_interval` is the length of
the stability region on the negative real axis, which sets the diffusion limit.
"""

from __future__ import annotations

from .registry import Registry

INTEGRATORS = Registry("integrator")


def axpy(state, dt, rate):
    """state + dt * rate, component-wise; a None rate leaves the component as it is."""
    return tuple(y if k is None else y + dt * k for y, k in zip(state, rate))


def combine(rates, weights):
    """sum_k weights[k] * rates[k], component-wise, None where every rate is None."""
    out = []
    for parts in zip(*rates):
        total = None
        for w, k in zip(weights, parts):
            if k is not None:
                total = w * k if total is None else total + w * k
        out.append(total)
    return tuple(out)


def _register(name, order, interval):
    def add(fn):
        fn.order = order
        fn.stability_interval = interval
        return INTEGRATORS.register(name)(fn)
    return add


@_register("euler", order=1, interval=2.0)
def euler(f, state, t, dt):
    """Forward Euler."""
    return axpy(state, dt, f(state, t))


@_register("rk2", order=2, interval=2.0)
def rk2(f, state, t, dt):
    """Explicit midpoint rule."""
    k1 = f(state, t)
    k2 = f(axpy(state, 0.5 * dt, k1), t + 0.5 * dt)
    return axpy(state, dt, k2)


@_register("rk4", order=4, interval=2.785293563405282)
def rk4(f, state, t, dt):
    """Classical fourth-order Runge-Kutta."""
    k1 = f(state, t)
    k2 = f(axpy(state, 0.5 * dt, k1), t + 0.5 * dt)
    k3 = f(axpy(state, 0.5 * dt, k2), t + 0.5 * dt)
    k4 = f(axpy(state, dt, k3), t + dt)
    return axpy(state, dt, combine((k1, k2, k3, k4), (1 / 6, 1 / 3, 1 / 3, 1 / 6)))


def get(name):
    return INTEGRATORS.get(name)
