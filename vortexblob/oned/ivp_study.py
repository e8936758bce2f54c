"""Section 6.3 as data: every problem by FDM, SPH0 and MPS, the exact solution or a
converged reference, and the error table."""

from __future__ import annotations

import math
import os
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context

import numpy as np

from ..analytic import burgers_cole_hopf
from . import ivp

METHODS = ("FDM", "SPH0", "MPS")
#: the particle methods again with lengths from the initial spacing (`ivp.lagrangian`)
FIXED_LENGTHS = ("SPH0/initial lengths", "MPS/initial lengths")
SNAPSHOTS = 8
#: cells of the Lagrangian reference of the viscous problems
REFERENCE_CELLS = 401
#: Burgers: the FDM resolution whose agreement with Cole-Hopf is checked (Figure 17),
#: and a three times finer grid that shows whether its density has converged
BURGERS_FINE = 369
BURGERS_FINER = 1107


def solve(task):
    """One (problem, method) run; a top-level function so that worker processes can run it."""
    name, method = task
    problem = ivp.PROBLEMS[name]
    if method == "FDM":
        return ivp.fdm(problem, snapshots=SNAPSHOTS)
    if method.startswith("FDM"):
        result = ivp.fdm(problem, n=int(method[3:]), snapshots=SNAPSHOTS)
        result.method = method
        return result
    if method.startswith("reference"):
        cells = int(method[9:] or REFERENCE_CELLS)
        return ivp.lagrangian_reference(problem, n=cells, snapshots=SNAPSHOTS)
    base, _, lengths = method.partition("/")
    result = ivp.lagrangian(problem, base, snapshots=SNAPSHOTS,
                            lengths="initial" if lengths else "current")
    result.method = method
    return result


def tasks():
    out = [(name, m) for name in ivp.PROBLEMS for m in METHODS + FIXED_LENGTHS]
    out += [(name, ref) for name, p in ivp.PROBLEMS.items()
            if p.viscosity and p.end_velocity is None
            for ref in ("reference", f"reference{2 * REFERENCE_CELLS - 1}")]
    out += [("burgers", f"FDM{BURGERS_FINE}"), ("burgers", f"FDM{BURGERS_FINER}")]
    # longest first, so that two workers finish together
    return sorted(out, key=lambda t: (t[1].startswith("FDM"), -ivp.PROBLEMS[t[0]].steps))


def run_all(workers=None):
    """{(problem, method): Result}, in `workers` processes (default: one per core)."""
    workers = workers or os.cpu_count() or 1
    todo = tasks()
    if workers == 1:
        return {t: solve(t) for t in todo}
    saved = os.environ.get("NUMBA_NUM_THREADS")
    os.environ["NUMBA_NUM_THREADS"] = "1"  # one process a core, one thread a process
    try:
        with ProcessPoolExecutor(workers, mp_context=get_context("spawn")) as pool:
            return dict(zip(todo, pool.map(solve, todo)))
    finally:
        if saved is None:
            os.environ.pop("NUMBA_NUM_THREADS", None)
        else:
            os.environ["NUMBA_NUM_THREADS"] = saved


def _relative(computed, reference):
    scale = np.linalg.norm(reference)
    return float(np.linalg.norm(computed - reference) / scale) if scale > 0 else math.nan


def reference_at(problem, results, t):
    """A callable (positions x, initial positions X, Lagrangian?) -> (rho, u) of the exact
    solution or the reference at time t, with a label; rho None where there is none."""
    if problem.end_velocity is not None:  # Burgers: u by Cole-Hopf, rho has no reference
        def at(x, x0, lagrangian):
            return None, burgers_cole_hopf(x, t, problem.viscosity,
                                           lambda y: problem.velocity(y, problem.length))
        return at, "Cole-Hopf"
    if not problem.viscosity:
        fine = np.linspace(0.0, problem.length, 20001)
        xf, rf, uf = ivp.gravity_exact(problem, t, fine)

        def at(x, x0, lagrangian):
            if lagrangian:
                _, rho, u = ivp.gravity_exact(problem, t, x0)
                return rho, u
            return np.interp(x, xf, rf), np.interp(x, xf, uf)
        return at, "exact"
    ref = results[(problem.name, "reference")]
    k = int(np.argmin(np.abs(np.asarray(ref.times) - t)))
    x0_ref = ref.x[0]

    def at(x, x0, lagrangian):
        if lagrangian:
            return np.interp(x0, x0_ref, ref.rho[k]), np.interp(x0, x0_ref, ref.u[k])
        return np.interp(x, ref.x[k], ref.rho[k]), np.interp(x, ref.x[k], ref.u[k])
    return at, f"Lagrangian reference, {REFERENCE_CELLS} cells"


def material_region(problem, results, t):
    """Where the fluid that started in [0, L] is at time t (per the reference)."""
    if problem.end_velocity is None and not problem.viscosity:
        x, _, _ = ivp.gravity_exact(problem, t, np.array([0.0, problem.length]))
        return x[0], x[1]
    if problem.end_velocity is not None:
        u = problem.end_velocity  # the ends move with their prescribed speeds
        return u[0] * t, problem.length + u[1] * t
    ref = results[(problem.name, "reference")]
    k = int(np.argmin(np.abs(np.asarray(ref.times) - t)))
    return ref.x[k][0], ref.x[k][-1]


def error_rows(results):
    """One row per problem x method: time reached, relative L2 errors of rho and u
    against the exact solution or the reference, inside the material region."""
    rows = []
    for name, problem in ivp.PROBLEMS.items():
        for method in METHODS + FIXED_LENGTHS:
            r = results[(name, method)]
            t = r.times[-1]
            at, label = reference_at(problem, results, t)
            lagrangian = method != "FDM"
            x = r.x[-1]
            keep = np.ones(x.size, bool)
            if not lagrangian:
                lo, hi = material_region(problem, results, t)
                keep = (x >= lo) & (x <= hi)
            rho_ref, u_ref = at(x[keep], r.x[0][keep], lagrangian)
            rows.append({
                "problem": name, "figure": problem.figure, "method": method,
                "t_end": problem.end_time, "t_reached": t, "failure": r.failure,
                "reference": label, "points_compared": int(keep.sum()),
                "rho_l2": _relative(r.rho[-1][keep], rho_ref) if rho_ref is not None
                else math.nan,
                "u_l2": _relative(r.u[-1][keep], u_ref),
                "rho_min": float(r.rho[-1].min()),
                "mass_change": mass_change(r, lagrangian)})
    return rows


def mass_change(result, lagrangian):
    """Relative change of the total mass from the first to the last snapshot, sum rho_i
    dx_i: for particles with the cell widths of Eq. 74a from their current positions (the
    carried masses M_i are fixed; this measures how far the density the method computes
    is from them), for the fixed grid on its own cells (inflow through the ends)."""
    if lagrangian:
        first, last = (float(np.sum(result.rho[k] * ivp.centred_widths(result.x[k])))
                       for k in (0, -1))
    else:
        first, last = result.rho[0].sum(), result.rho[-1].sum()
    return float(last / first - 1.0)


def convergence_rows(results):
    """How far the references are from converged: the reference against one on twice the
    cells (max difference at the end, in the mass coordinate), and Burgers' FDM density
    at BURGERS_FINE against BURGERS_FINER."""
    rows = []
    for name, p in ivp.PROBLEMS.items():
        if not (p.viscosity and p.end_velocity is None):
            continue
        a = results[(name, "reference")]
        b = results[(name, f"reference{2 * REFERENCE_CELLS - 1}")]
        rows.append({"problem": name, "compared": f"{a.x[0].size} vs {b.x[0].size} cells",
                     "rho_max_difference": float(np.abs(
                         a.rho[-1] - np.interp(a.x[0], b.x[0], b.rho[-1])).max()),
                     "u_max_difference": float(np.abs(
                         a.u[-1] - np.interp(a.x[0], b.x[0], b.u[-1])).max()),
                     "rho_max": float(a.rho[-1].max())})
    a = results[("burgers", f"FDM{BURGERS_FINE}")]
    b = results[("burgers", f"FDM{BURGERS_FINER}")]
    rows.append({"problem": "burgers", "compared": f"FDM {BURGERS_FINE} vs {BURGERS_FINER}",
                 "rho_max_difference": float(np.abs(
                     a.rho[-1] - np.interp(a.x[-1], b.x[-1], b.rho[-1])).max()),
                 "u_max_difference": float(np.abs(
                     a.u[-1] - np.interp(a.x[-1], b.x[-1], b.u[-1])).max()),
                 "rho_max": float(b.rho[-1].max())})
    return rows


def burgers_check(results):
    """max |u - Cole-Hopf| of the fine FDM at the last time (Figure 17)."""
    problem = ivp.PROBLEMS["burgers"]
    r = results[("burgers", f"FDM{BURGERS_FINE}")]
    exact = burgers_cole_hopf(r.x[-1], r.times[-1], problem.viscosity,
                              lambda y: problem.velocity(y, problem.length))
    return float(np.abs(r.u[-1] - exact).max())


def poisson_alternative(problem):
    """Uniform acceleration that Dirichlet ends (Pi(0) = Pi(L) = 0) add to the free-space
    field at t = 0, and the displacement it gives at t_end: for the Lagrangian solution
    the density is unchanged, only the whole fluid drifts."""
    x = np.linspace(0.0, problem.length, 200001)
    rho, _ = problem.initial(x)
    m = np.concatenate(([0.0], np.cumsum(0.5 * (rho[1:] + rho[:-1]) * np.diff(x))))
    g = problem.gravity
    free = 2.0 * math.pi * g * m[-1]
    mean_m = float(np.sum(0.5 * (m[1:] + m[:-1]) * np.diff(x)) / problem.length)
    dirichlet = 4.0 * math.pi * g * mean_m
    shift = dirichlet - free  # -Pi_x changes by this constant
    return shift, 0.5 * shift * problem.end_time ** 2
