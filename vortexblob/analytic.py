"""Closed-form solutions the runs are compared with."""

from __future__ import annotations

import math

import numpy as np

from .initial import Gaussian, LambOseen, Point, gaussian_vorticity


def lamb_oseen_velocity(points, circulation, center, core2):
    """u = Gamma / (2 pi r^2) (1 - exp(-r^2 / r_c^2)) (-dy, dx), u_theta of Lamb-Oseen."""
    points = np.asarray(points, float)
    dx = points[:, 0] - center[0]
    dy = points[:, 1] - center[1]
    r2 = dx * dx + dy * dy
    with np.errstate(divide="ignore", invalid="ignore"):
        f = np.where(r2 > 1e-14 * core2, -np.expm1(-r2 / core2) / r2, 1.0 / core2)
    f *= circulation / (2.0 * math.pi)
    return np.column_stack((-f * dy, f * dx))


class AxisymmetricSolution:
    """Concentric Gaussian vortices: each diffuses as Lamb-Oseen, r_c^2 + 4 nu (t - start),
    and an axisymmetric field only rotates, so the sum is exact; a free stream carries it."""

    def __init__(self, scene):
        self.scene = scene
        self.center0 = np.asarray(scene.vortices[0].center, float)
        self.freestream = np.asarray(scene.flow.freestream, float)

    def center(self, t):
        return self.center0 + self.freestream * (t - self.scene.time.start)

    def core_radius(self, t):
        """The largest r_c(t) of the elements."""
        return math.sqrt(max(v.core2_at(self.scene, t) for v in self.scene.vortices))

    def vorticity(self, points, t):
        c = self.center(t)
        return sum(gaussian_vorticity(points, v.circulation, c, v.core2_at(self.scene, t))
                   for v in self.scene.vortices)

    def velocity(self, points, t):
        c = self.center(t)
        u = sum(lamb_oseen_velocity(points, v.circulation, c, v.core2_at(self.scene, t))
                for v in self.scene.vortices)
        return u + self.freestream


def is_axisymmetric(scene) -> bool:
    """All elements are single Gaussians and share one centre: the flow is a pure rotation
    (never with bodies)."""
    if not scene.vortices or scene.bodies:
        return False
    c0 = scene.vortices[0].center
    return all(type(v) in (LambOseen, Gaussian, Point) and tuple(v.center) == tuple(c0)
               for v in scene.vortices)


def solution(scene):
    """The analytic solution of a scene, or None where none is known."""
    if is_axisymmetric(scene):
        return AxisymmetricSolution(scene)
    return None


def heat_kernel(x, t, nu, dim=2):
    """Fundamental solution of d phi/dt = nu lap phi in `dim` dimensions."""
    x = np.asarray(x, float)
    r2 = (x ** 2).sum(axis=-1) if dim > 1 else x ** 2
    return np.exp(-r2 / (4 * nu * t)) / (4 * math.pi * nu * t) ** (dim / 2)


def burgers_cole_hopf(x, t, nu, u0, span=(-20.0, 20.0), points=40001):
    """u(x, t) of Burgers' equation u_t + u u_x = nu u_xx on the line by Cole-Hopf:

        u(x, t) = int (x - y) / t e^{-F} dy / int e^{-F} dy,
        F(y) = (x - y)^2 / (4 nu t) + U0(y) / (2 nu),  U0(y) = int_0^y u0,

    by the trapezoidal rule on `points` nodes over `span` (u0 is continued by its end
    values beyond it), with the largest exponent taken out (no overflow at small nu);
    the nodes are refined to at least 50 per heat-kernel width sqrt(4 nu t). The error is
    second order in the node spacing (about 1e-7 on a front of width 0.1 with the
    default nodes).
    """
    from scipy.integrate import trapezoid

    x = np.atleast_1d(np.asarray(x, float))
    points = max(points, int(50 * (span[1] - span[0]) / math.sqrt(4.0 * nu * t)) + 1)
    y = np.linspace(span[0], span[1], points)
    u = np.asarray(u0(y), float)
    U = np.concatenate(([0.0], np.cumsum(0.5 * (u[1:] + u[:-1]) * np.diff(y))))
    U -= np.interp(0.0, y, U)
    out = np.empty_like(x)
    for start in range(0, x.size, 256):
        xs = x[start:start + 256, None]
        f = (xs - y) ** 2 / (4.0 * nu * t) + U / (2.0 * nu)
        e = np.exp(-(f - f.min(axis=1, keepdims=True)))
        out[start:start + 256] = trapezoid((xs - y) * e, y, axis=1) / (t * trapezoid(e, y, axis=1))
    return out


#: The brackets of Collins & Dennis (1973), J. Fluid Mech. 60, 105-127, Eqs. 80 (friction)
#: and 81 (pressure), as {(power of T, power of k): coefficient}. Both come from one
#: expansion of the wall vorticity in powers of T and k: the friction bracket is its value
#: at the wall, the pressure bracket its wall gradient divided by k, so at each power of T
#: the pressure stops one power of k below the friction (k^2 against k^3 at T^0, T^2 and
#: T^4; k^0 against k^1 at T^6). The two terms of the T^4 k^3 vorticity term, the friction's
#: 84.21 T^4 k^3 and the pressure's 333.24 T^4 k^2, are the expansion's own, re-derived
#: with every other coefficient of Eqs. 80-81 within a unit of its last digit and checked
#: against a direct solution (tests/unit/test_collins_dennis.py); the transcriptions of
#: the series in use give -24.35 T^4 k^3 and 219.3 T^4 k^3 (or -219.3 T^4 k^2) there.
COLLINS_DENNIS_FRICTION = {
    (0, 0): 2.257, (0, 1): 1.0, (0, 2): -0.141, (0, 3): 0.062,
    (2, 0): -0.092, (2, 1): 1.6, (2, 2): -6.9, (2, 3): 22.7,
    (4, 0): -0.074, (4, 1): 1.24, (4, 2): -12.12, (4, 3): 84.21,
    (6, 0): 0.008, (6, 1): 0.196}
COLLINS_DENNIS_PRESSURE = {
    (0, 0): 2.257, (0, 1): 1.0, (0, 2): -0.141,
    (2, 0): 4.59, (2, 1): -22.1, (2, 2): 78.8,
    (4, 0): 2.68, (4, 1): -40.5, (4, 2): 333.24,
    (6, 0): 0.894}


def collins_dennis_drag(reynolds, T, part="total"):
    """Drag coefficient C_D = F_x / (rho U^2 R) of an impulsively started circular cylinder
    at early times T = t U / R, Re = U D / nu: the series of Collins & Dennis (1973),
    J. Fluid Mech. 60, 105-127, their Eqs. 80 (friction) and 81 (pressure),
    pi / sqrt(2 Re T) times the brackets COLLINS_DENNIS_FRICTION and
    COLLINS_DENNIS_PRESSURE in T and k = 2 sqrt(2 T / Re) (their k = 2 (2 t / R)^(1/2),
    with R = U D / nu and t = T). To leading order both halves are 2 sqrt(2 pi / (Re T))
    (Bar-Lev & Yang 1975): C_D ~ 4 sqrt(2 pi / (Re T)). Valid while the boundary layer is
    thin and unseparated (T below about 0.5-1). The series is asymptotic in k: against a
    direct solution of the equations the terms it leaves out are within 0.2 % of C_D up to
    T = 0.3 for Re >= 550, and at T = 0.45 0.2, 0.6 and 1.2 % for Re = 3000, 1000 and
    550 (the series above), 10 % at Re = 100. part: "total", "friction" or "pressure"."""
    if part not in ("total", "friction", "pressure"):
        raise ValueError(f"part must be total, friction or pressure, got {part!r}")
    T = np.asarray(T, float)
    k = 2.0 * np.sqrt(2.0 * T / reynolds)
    front = np.pi / np.sqrt(2.0 * reynolds * T)

    def bracket(coefficients):
        return sum(c * T ** m * k ** n for (m, n), c in coefficients.items())

    friction = front * bracket(COLLINS_DENNIS_FRICTION)
    pressure = front * bracket(COLLINS_DENNIS_PRESSURE)
    return {"total": friction + pressure, "friction": friction, "pressure": pressure}[part]


#: The range of Re = U D / nu of the laminar, parallel shedding behind a circular cylinder
#: over which Williamson's Strouhal fit holds.
SHEDDING_REYNOLDS = (49.0, 178.0)
#: The onset of shedding in Norberg's lift fit.
NORBERG_ONSET = 47.4


def _shedding_range(reynolds):
    reynolds = np.asarray(reynolds, float)
    lo, hi = SHEDDING_REYNOLDS
    if np.any((reynolds < lo) | (reynolds > hi)):
        raise ValueError(f"the shedding fits hold for {lo:g} <= Re <= {hi:g}, got {reynolds}")
    return reynolds


def williamson_strouhal(reynolds):
    """Strouhal number f D / U of the parallel shedding behind a circular cylinder, the fit
    of Williamson (1989), J. Fluid Mech. 206, 579-627, to his measurements over
    49 <= Re <= 178: St = -3.3265 / Re + 0.1816 + 1.6e-4 Re."""
    re = _shedding_range(reynolds)
    return -3.3265 / re + 0.1816 + 1.6e-4 * re


def norberg_lift_rms(reynolds):
    """RMS lift coefficient of the laminar shedding behind a circular cylinder, the fit of
    Norberg (2003), J. Fluids Struct. 17, 57-96: C_L' = sqrt(e / 30 + e^2 / 90) with
    e = (Re - 47.4) / 47.4, for the same range as the Strouhal fit."""
    e = (_shedding_range(reynolds) - NORBERG_ONSET) / NORBERG_ONSET
    return np.sqrt(e / 30.0 + e * e / 90.0)


def shedding_reynolds(value, fit):
    """The Re at which `fit` (williamson_strouhal or norberg_lift_rms, both increasing over
    their range) takes `value`: the Reynolds number a measured St or lift RMS stands for."""
    from scipy.optimize import brentq

    lo, hi = SHEDDING_REYNOLDS
    lo = max(lo, NORBERG_ONSET + 1e-9)
    if not fit(lo) <= value <= fit(hi):
        return float("nan")
    return float(brentq(lambda re: float(fit(re)) - value, lo, hi, xtol=1e-10))


#: The KL95 drag curves shipped in vortexblob/data, by Reynolds number.
KL95_REYNOLDS = (550, 3000)


def kl95_drag(reynolds):
    """(T, C_D) of Koumoutsakos & Leonard (1995) at Re = 550 or 3000 (digitised), or None."""
    from pathlib import Path

    for re in KL95_REYNOLDS:
        if abs(reynolds / re - 1.0) < 0.01:
            path = Path(__file__).with_name("data") / f"kl95_cylinder_re{re}.csv"
            data = np.loadtxt(path, delimiter=",", skiprows=4)
            return data[:, 0], data[:, 1]
    return None


# ---- the impulsively rotated cylinder -----------------------------------------

def talbot_inverse(transform, t, nodes=32):
    """f(t) from its Laplace transform F(s) (a callable on complex arrays) by the fixed
    Talbot contour of Abate & Valko (2004, Int. J. Numer. Meth. Eng. 60, 979-993):
    s_k = r theta_k (cot theta_k + i), r = 2 M / (5 t), relative error near 10^(-0.6 M)
    down to round-off for the smooth transforms here."""
    t = np.atleast_1d(np.asarray(t, float))
    m = int(nodes)
    r = 2.0 * m / (5.0 * t)
    theta = np.arange(1, m) * math.pi / m
    cot = 1.0 / np.tan(theta)
    s = r[:, None] * theta[None, :] * (cot + 1j)[None, :]
    sigma = theta + (theta * cot - 1.0) * cot
    f0 = 0.5 * np.exp(r * t) * transform(r + 0j).real
    terms = (np.exp(t[:, None] * s) * transform(s) * (1.0 + 1j * sigma)[None, :]).real
    return r / m * (f0 + terms.sum(axis=1))


def rotating_cylinder_moment(t, radius, rate, nu):
    """The moment (rho = 1, per unit span) on a circle of radius a set turning at rate W
    at t = 0 in viscous fluid at rest: by the Laplace transform of the radial diffusion
    of u_theta, u(r, s) = (W a / s) K1(q r) / K1(q a), q = sqrt(s / nu), the wall stress
    nu (du/dr - u / r) gives M(s) = 2 pi a^2 nu (W / s) (-q a K0(q a) / K1(q a) - 2), which
    tends to -4 pi nu a^2 W."""
    from scipy.special import kve

    a = float(radius)

    def transform(s):
        qa = np.sqrt(s / nu) * a
        return 2.0 * math.pi * a * a * nu * (rate / s) * (-qa * kve(0, qa) / kve(1, qa) - 2.0)

    return talbot_inverse(transform, t)


def rotating_cylinder_velocity(r, t, radius, rate, nu):
    """u_theta(r, t) of the same flow (`rotating_cylinder_moment`), r >= a."""
    from scipy.special import kve

    a = float(radius)
    r = np.atleast_1d(np.asarray(r, float))
    out = np.empty(r.shape)
    for i, ri in enumerate(r.ravel()):
        def transform(s, ri=ri):
            q = np.sqrt(s / nu)
            return (rate * a / s) * kve(1, q * ri) / kve(1, q * a) * np.exp(-q * (ri - a))
        out.flat[i] = talbot_inverse(transform, t)[0]
    return out


# ---- the hovering wing ------------------------------------------------------------

#: Wang, Birch & Dickinson's (2004) normalisation of Eldredge's curves: the peaks of their
#: quasi-steady lift and drag coefficients.
HOVER_LIFT_PEAK, HOVER_DRAG_PEAK = 1.2, 1.4


def eldredge_hover(name):
    """(t / T, value) of Eldredge's (2007) hovering ellipse at Re = 75, `name` "cl" (lift
    over 0.5 U_max^2 c, divided by 1.2) or "cd" (drag over the same, divided by 1.4, its
    sign that of a force opposing the stroke); digitised."""
    from pathlib import Path

    path = Path(__file__).with_name("data") / f"eldredge2007_hover_re75_{name}.csv"
    data = np.loadtxt(path, delimiter=",", skiprows=5)
    return data[:, 0], data[:, 1]


def hover_coefficients(t, fx, fy, speed, length, period, stroke_velocity):
    """(t / T, cl, cd) in Eldredge's normalisation from a run's forces: fy and fx over
    0.5 U^2 c and the peaks 1.2 and 1.4, the drag's sign reversed where the stroke runs
    along +x (`stroke_velocity` > 0), so that drag opposing the stroke is positive."""
    dynamic = 0.5 * speed * speed * length
    sign = -np.sign(np.asarray(stroke_velocity, float))
    return (np.asarray(t) / period, np.asarray(fy) / dynamic / HOVER_LIFT_PEAK,
            sign * np.asarray(fx) / dynamic / HOVER_DRAG_PEAK)


# ---- the cylinder oscillating in line ------------------------------------------

def stokes_oscillating_cylinder(beta):
    """(C_m, C_d KC) of a circle oscillating in line with small amplitude in viscous fluid
    at rest, from Stokes' (1851) linear solution, beta = D^2 f / nu. The force on a circle
    of radius a moving at U e^(i w t) is -i w rho pi a^2 U (1 + 4 K1(k a) / (k a K0(k a))),
    k = sqrt(i w / nu), k a = sqrt(i pi beta / 2): its part in phase with the acceleration
    is the added mass (C_m - 1) rho pi a^2, its part in phase with the velocity a linear
    damping whose Fourier-averaged Morison drag coefficient is C_d (`morison_coefficients`).
    Wang's (1968) expansion for large beta is `wang_coefficients`."""
    from scipy.special import kve

    ka = np.sqrt(1j * np.pi * np.asarray(beta, float) / 2.0)
    ratio = 4.0 * kve(1, ka) / (ka * kve(0, ka))
    # F / (rho pi a^2 w U) = -i (1 + ratio): added mass 1 + Re(ratio), damping -Im(ratio)
    # per unit rho pi a^2 w; C_d KC = (3 pi / 4) (damping / (rho U D)) (2 pi U / (w D)).
    damping = -ratio.imag
    return 2.0 + ratio.real, 3.0 * np.pi ** 3 / 8.0 * damping


def wang_coefficients(beta):
    """(C_m, C_d KC) of Wang's (1968, J. Fluid Mech. 32, 55-68) expansion for KC << 1 and
    beta >> 1: C_m = 2 + 4 (pi beta)^(-1/2) + (pi beta)^(-3/2), C_d KC = (3 pi^3 / 2)
    ((pi beta)^(-1/2) + (pi beta)^(-1) - (pi beta)^(-3/2) / 4); the C_m of a fluid
    oscillating past the circle at rest, one more than the body's added mass."""
    x = 1.0 / np.sqrt(np.pi * np.asarray(beta, float))
    return 2.0 + 4.0 * x + x ** 3, 1.5 * np.pi ** 3 * (x + x * x - 0.25 * x ** 3)


def morison_coefficients(t, force, velocity, acceleration, diameter, frequency, speed):
    """(C_a, C_d) of the Morison fit F = -C_a rho (pi D^2 / 4) dU/dt - 0.5 rho C_d D U |U|
    (rho = 1) to the in-line force on a body moving at U = U_m cos(w t + phase) through
    fluid at rest, by Fourier averages over whole periods of the samples: C_a from F's part
    in phase with the acceleration, C_d = -(3 pi / 2) <F U> / (rho D U_m^3), the quadratic
    drag that dissipates the same work over a period. `t` must span whole
    periods; the samples are trapezoid-weighted."""
    t, f = np.asarray(t, float), np.asarray(force, float)
    u, a = np.asarray(velocity, float), np.asarray(acceleration, float)
    span = t[-1] - t[0]
    periods = span * frequency
    if abs(periods - round(periods)) > 1e-6 or round(periods) < 1:
        raise ValueError(f"the samples span {periods:.4f} periods, not a whole number")
    w = 2.0 * np.pi * frequency

    def mean(g):
        return np.trapezoid(g, t) / span

    # <u^2> = U_m^2 / 2 and <a^2> = U_m^2 w^2 / 2 over whole periods.
    c_a = -mean(f * a) / (np.pi * diameter ** 2 / 4.0) / (0.5 * speed ** 2 * w ** 2)
    # <U^2 |U|> = (4 / (3 pi)) U_m^3 over whole periods; the inertia term drops out.
    c_d = -1.5 * np.pi * mean(f * u) / (diameter * speed ** 3)
    return c_a, c_d
