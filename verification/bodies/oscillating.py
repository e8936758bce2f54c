"""A cylinder oscillating in line through fluid at rest: the small oscillation against
Stokes' linear solution (and Wang's expansion of it), and the case of Duetsch et al.
(1998) at KC = 5, Re = 100.

    python -m verification.bodies.oscillating [--quick]
"""

import json
import sys
import tempfile
from pathlib import Path

import numpy as np

from verification import bodykit, pagekit
from verification.bodykit import at, n, pc, spc

GROUPS = {"stokes": "the small oscillation at three spacings",
          "kc5": "the KC = 5, Re = 100 case to six periods"}
#: The small oscillation's (spacing, dt) runs, each to STOKES_END (three periods).
STOKES = ((0.02, 0.01), (0.014, 0.005), (0.01, 0.0025))
STOKES_END = 1.5
#: The Morison coefficients Duetsch et al. (1998) give for KC = 5, Re = 100.
DUETSCH = {"c_d": 2.09, "c_a": 1.45}


def motion_of(name):
    """(amplitude, frequency, phase in radians) of a shipped case's one x oscillation."""
    (wave,) = pagekit.case_value(name, "bodies")[0]["motion"]["oscillations"]
    return wave["amplitude"], wave["frequency"], np.radians(wave.get("phase", 0.0))


def fits(t, fx, name, first, last):
    """The Morison fit (`analytic.morison_coefficients`) of each whole period from `first`
    to `last` (counted from 1) and of all of them together: [(period, C_a, C_d)]."""
    from vortexblob import analytic

    amplitude, f, phase = motion_of(name)
    w = 2.0 * np.pi * f
    u = amplitude * w * np.cos(w * t + phase)
    a = -amplitude * w * w * np.sin(w * t + phase)
    out = []
    for label, lo, hi in [*((k, k, k) for k in range(first, last + 1)), ("all", first, last)]:
        keep = (t >= (lo - 1) / f - 1e-9) & (t <= hi / f + 1e-9)
        c_a, c_d = analytic.morison_coefficients(t[keep], fx[keep], u[keep], a[keep], 1.0, f,
                                                 amplitude * w)
        out.append({"period": label, "c_a": float(c_a), "c_d": float(c_d)})
    return out


def stokes_run(spacing, dt, end) -> dict:
    import time

    from vortexblob import Simulation, load_case

    sim = Simulation(load_case(pagekit.CASES / "oscillating_cylinder_stokes.toml", {
        "discretization.spacing": spacing, "time.dt": dt, "time.end": end}))
    t0 = time.perf_counter()
    sim.advance_to(end)
    seconds = time.perf_counter() - t0
    rows = sim.forces
    t = np.array([r["t"] for r in rows])
    impulse = np.array([r["fx"] for r in rows])
    scale = 0.5  # 0.5 U_m^2 D
    wall = np.array([(r["cd_pressure"] + r["cd_friction"]) * scale for r in rows])
    last = int(round(end * motion_of("oscillating_cylinder_stokes")[1]))
    return {"spacing": spacing, "dt": dt, "blobs": len(sim.blobs), "seconds": seconds,
            "steps": sim.step_count,
            "impulse": fits(t, impulse, "oscillating_cylinder_stokes", 2, last),
            "wall": fits(t, wall, "oscillating_cylinder_stokes", 2, last)}


def stokes(quick) -> dict:
    from vortexblob import analytic

    beta = 100.0
    kc = 0.5
    cm, cdkc = analytic.stokes_oscillating_cylinder(beta)
    wm, wdkc = analytic.wang_coefficients(beta)
    runs = STOKES[:1] if quick else STOKES
    end = 1.0 if quick else STOKES_END
    return {"beta": beta, "kc": kc, "stokes": {"c_a": float(cm - 1.0), "c_d": float(cdkc / kc)},
            "wang": {"c_a": float(wm - 1.0), "c_d": float(wdkc / kc)},
            "runs": [stokes_run(h, dt, end) for h, dt in runs]}


def kc5(quick) -> dict:
    from vortexblob import analytic, io

    end = {"time.end": 10.0} if quick else {}
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp) / "kc5"
        bodykit.run("oscillating_cylinder_kc5_re100", end, folder)
        summary = json.loads((folder / "summary.json").read_text())
        rows = io.read_csv(folder / "forces.csv")
    t = np.array([float(r["t"]) for r in rows])
    fx = np.array([float(r["fx"]) for r in rows])
    wall = np.array([(float(r["cd_pressure"]) + float(r["cd_friction"])) * 0.5 for r in rows])
    first, last = (2, 2) if quick else (4, 6)
    cm, cdkc = analytic.stokes_oscillating_cylinder(20.0)
    return {"blobs": summary["n_blobs"], "seconds": summary["wall_seconds"],
            "steps": summary["steps"], "timers": bodykit.timers(summary),
            "impulse": fits(t, fx, "oscillating_cylinder_kc5_re100", first, last),
            "wall": fits(t, wall, "oscillating_cylinder_kc5_re100", first, last),
            "lift": float(np.abs([float(r["cl"]) for r in rows]).max()),
            "stokes": {"c_a": float(cm - 1.0), "c_d": float(cdkc / 5.0)}}


def measure(quick):
    return {"stokes": stokes(quick), "kc5": kc5(quick)}


def extrapolated(runs, key):
    """The two finest runs' whole-window C_d (impulse) extrapolated at second order."""
    (h1, c1), (h2, c2) = [(r["spacing"], r["impulse"][-1][key]) for r in runs[-2:]]
    q = (h1 / h2) ** 2
    return (q * c2 - c1) / (q - 1.0)


def render(f):
    s = f["stokes"]["facts"]
    ref = s["stokes"]
    rows = []
    for r in s["runs"]:
        imp, wall = r["impulse"][-1], r["wall"][-1]
        rows.append((f"{r['spacing']:g} / {r['dt']:g}", n(r["blobs"]), f"{r['seconds']:.0f}",
                     f"{imp['c_a']:.4f} ({spc(imp['c_a'] / ref['c_a'] - 1.0)})",
                     f"{imp['c_d']:.3f} ({spc(imp['c_d'] / ref['c_d'] - 1.0)})",
                     f"{wall['c_a']:.4f}", f"{wall['c_d']:.3f}"))
    table = bodykit.table(["spacing / dt", "blobs at the end", "wall s", "C_a, impulse",
                           "C_d, impulse", "C_a, wall", "C_d, wall"], rows)
    layer = 1.0 / np.sqrt(np.pi * s["beta"])  # sqrt(2 nu / w) over D
    deep = " to ".join(f"{layer / r['spacing']:.1f}" for r in (s["runs"][0], s["runs"][-1]))
    lines = [f"""**A small oscillation** (`cases/oscillating_cylinder_stokes.toml`: D = 1,
x = A cos(2 pi f t), KC = 2 pi A / D = {s['kc']:g}, beta = D^2 f / nu = {s['beta']:g},
Re = KC beta = {s['kc'] * s['beta']:g}; {at(f['stokes'])}). At this KC the flow stays
attached and the force is close to the linear one of Stokes (1851); beta = {s['beta']:g}
makes the Stokes layer sqrt(2 nu / w) = {layer:.3f} D, {deep} spacings deep over the runs.
`analytic.stokes_oscillating_cylinder` gives the body's added mass C_a = C_m - 1 =
{ref['c_a']:.4f} and the Morison drag C_d = {ref['c_d']:.3f} (Wang's expansion:
{s['wang']['c_a']:.4f} and {s['wang']['c_d']:.3f}). The Morison fit
(`analytic.morison_coefficients`) of the force over periods 2 to
{s['runs'][0]['impulse'][-2]['period']}, from the impulse and from the wall (pressure and
shear):""", "", table, ""]
    if len(s["runs"]) >= 2:
        lines.append(f"""The added mass is within {pc(max(abs(r['impulse'][-1]['c_a'] / ref['c_a'] - 1.0) for r in s['runs']))}
of Stokes' at every spacing. The drag is the damping of the Stokes layer, the wall's shear
carries it, and its error falls at second order with the spacing: extrapolated from the
two finest runs, C_d = {extrapolated(s['runs'], 'c_d'):.3f}
({spc(extrapolated(s['runs'], 'c_d') / ref['c_d'] - 1.0)} from Stokes).""")
    k = f["kc5"]["facts"]
    ki, kw = k["impulse"][-1], k["wall"][-1]
    per = ", ".join(f"{p['c_a']:.3f} / {p['c_d']:.3f}" for p in k["impulse"][:-1])
    lines.append(f"""
**KC = 5, Re = 100** (`cases/oscillating_cylinder_kc5_re100.toml`, the case of Duetsch,
Durst, Becker & Lienhart 1998, J. Fluid Mech. 360, 249-271: x = -A sin(2 pi f t), beta =
20, h = 0.02, dt = 0.02; {at(f['kc5'])}): the Morison fit over periods
{k['impulse'][0]['period']} to {k['impulse'][-2]['period']} gives C_a = {ki['c_a']:.3f} and
C_d = {ki['c_d']:.3f} from the impulse ({kw['c_a']:.3f} and {kw['c_d']:.3f} from the
wall; each period C_a / C_d {per}). Duetsch et al.'s Morison coefficients for this case,
as the literature cites them, are C_d = {DUETSCH['c_d']}, C_m = {DUETSCH['c_a']} (their
C_m multiplies the body's acceleration: the added mass); their paper could not be read
here, so these two values are unchecked against it. Stokes' linear solution at beta = 20
gives C_a = {k['stokes']['c_a']:.3f} and C_d = {k['stokes']['c_d']:.3f}: at KC = 5 the
flow separates and the drag is the vortices', not the layer's. The flow stays symmetric: the largest |C_L| is
{k['lift']:.1e}. Cost: {k['seconds']:.0f} s for {k['steps']} steps, {n(k['blobs'])} blobs at
the end (an immersed-boundary code on a GPU, PetIBM, runs its example of this case in
about 16 minutes on 6 cores and one V100).""")
    return "\n".join(lines) + "\n"


pagekit.section("oscillating", "A cylinder oscillating in line", 49, measure, render,
                groups=GROUPS, cost_s=1500)


if __name__ == "__main__":
    pagekit.main(sys.modules[__name__])
