"""Invariants of the blob set and errors against an analytic vorticity."""

from __future__ import annotations

import numpy as np

#: Points per side of the probe grid and its half-width in core radii.
PROBE_POINTS = 61
PROBE_HALF_WIDTH = 3.0


def reference_point(blobs) -> np.ndarray:
    """The |Omega|-weighted centroid: the fixed point the moments are taken about, so
    that they do not depend on where the scene sits (nor lose digits far from 0)."""
    weight = np.abs(blobs.circulation)
    total = weight.sum()
    if total == 0.0:
        return np.zeros(2)
    return (blobs.positions * weight[:, None]).sum(axis=0) / total


def invariants(blobs, origin=(0.0, 0.0)) -> dict:
    """Circulation sum Omega, linear impulse sum (y, -x) Omega, angular impulse
    sum |x|^2 Omega (x measured from `origin`), and enstrophy sum Omega^2 / dV."""
    x = blobs.positions[:, 0] - origin[0]
    y = blobs.positions[:, 1] - origin[1]
    omega = blobs.circulation
    return {
        "circulation": float(omega.sum()),
        "impulse_x": float((y * omega).sum()),
        "impulse_y": float((-x * omega).sum()),
        "angular_impulse": float(((x * x + y * y) * omega).sum()),
        "enstrophy": float((omega * omega / blobs.area).sum()),
    }


def expected_invariants(initial: dict, viscosity: float, freestream, elapsed: float) -> dict:
    """The exact values in free space after `elapsed` time.

    Circulation is conserved. The self-induced motion conserves the first moment
    S = sum x Omega and diffusion does not change it, so S(t) = S0 + U Gamma t and
    the impulse (S_y, -S_x) follows. d/dt sum |x|^2 Omega = 2 U . S + 4 nu Gamma.
    """
    gamma = initial["circulation"]
    ux, uy = freestream
    s0x, s0y = -initial["impulse_y"], initial["impulse_x"]
    return {
        "circulation": gamma,
        "impulse_x": initial["impulse_x"] + uy * gamma * elapsed,
        "impulse_y": initial["impulse_y"] - ux * gamma * elapsed,
        "angular_impulse": (initial["angular_impulse"] + 4.0 * viscosity * gamma * elapsed
                            + 2.0 * (ux * s0x + uy * s0y) * elapsed
                            + gamma * (ux * ux + uy * uy) * elapsed ** 2),
    }


def invariant_report(initial: dict, final: dict, expected: dict, scales: dict) -> dict:
    """{name: {initial, final, expected, relative_error}}, the error relative to `scales`."""
    out = {}
    for name, value in expected.items():
        out[name] = {
            "initial": initial[name],
            "final": final[name],
            "expected": value,
            "relative_error": abs(final[name] - value) / scales[name],
        }
    return out


def invariant_scales(blobs, origin=(0.0, 0.0)) -> dict:
    """Magnitudes to measure invariant errors against: sum |Omega| times the matching
    power of the blob set's extent, so that a zero invariant has a finite scale."""
    total = float(np.abs(blobs.circulation).sum()) or 1.0
    r2 = ((blobs.positions - np.asarray(origin)) ** 2).sum(axis=1)
    radius = float(np.sqrt((np.abs(blobs.circulation) * r2).sum() / total)) or 1.0
    return {"circulation": total, "impulse_x": total * radius, "impulse_y": total * radius,
            "angular_impulse": total * radius * radius}


def probe_grid(center, core_radius, points=PROBE_POINTS, half_width=PROBE_HALF_WIDTH):
    """(points^2, 2) grid over center +- half_width core radii."""
    s = np.linspace(-half_width * core_radius, half_width * core_radius, points)
    gx, gy = np.meshgrid(center[0] + s, center[1] + s, indexing="ij")
    return np.column_stack((gx.ravel(), gy.ravel()))


def relative_errors(approx, exact) -> dict:
    """Relative L2 and Linf errors of `approx` against `exact`; None where the exact
    values are all zero (underflowed), since no relative error is defined there."""
    peak = np.abs(exact).max(initial=0.0)
    if not peak > 0.0:
        return {"l2": None, "linf": None}
    diff = (approx - exact) / peak  # scaled, so that huge fields do not overflow the squares
    scaled = exact / peak
    return {
        "l2": float(np.sqrt((diff ** 2).sum() / (scaled ** 2).sum())),
        "linf": float(np.abs(diff).max()),
    }


#: Below this fraction of an invariant's scale a value is round-off.
ROUND_OFF = 1e-12


def full_invariant_report(initial: dict, final: dict, scales: dict, viscosity: float,
                          freestream, elapsed: float) -> dict:
    """`invariant_report` against the exact values after `elapsed`, with the angular
    impulse's growth and its error against the exact growth 4 nu Gamma t (+ free stream)."""
    expected = expected_invariants(initial, viscosity, freestream, elapsed)
    report = invariant_report(initial, final, expected, scales)
    a = report["angular_impulse"]
    a["growth"] = a["final"] - a["initial"]
    a["expected_growth"] = a["expected"] - a["initial"]
    # a relative error only where the exact growth is more than round-off of the scale
    # (a flow of zero circulation, past a body, grows by 4 nu Gamma t = round-off)
    if abs(a["expected_growth"]) > ROUND_OFF * scales["angular_impulse"]:
        a["growth_relative_error"] = abs(a["growth"] / a["expected_growth"] - 1.0)
    return report


def errors_against(solution, blobs, time, vorticity) -> dict:
    """Relative L2 / Linf errors of the blob field `vorticity(points)` on the probe grid,
    and the particle L2 error of Omega_i / dV_i, against `solution` at `time` (None
    everywhere where there is no solution)."""
    if solution is None:
        return {"l2": None, "linf": None, "particle_l2": None}
    grid = probe_grid(solution.center(time), solution.core_radius(time))
    out = relative_errors(vorticity(grid), solution.vorticity(grid, time))
    particle = relative_errors(blobs.vorticity, solution.vorticity(blobs.positions, time))
    out["particle_l2"] = particle["l2"]
    return out
