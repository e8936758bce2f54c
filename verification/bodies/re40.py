"""The steady wake at Re = 40 against Fornberg (1980): the drags and the recirculation
length of cases/cylinder_re40.toml, at half the spacing, the force budget, and the wake
cut twice as far behind (`vortexblob tool cylinder_steady`, `cylinder_continue`,
`cylinder_force_budget`).

    python -m verification.bodies.re40 [--quick]
"""

import sys
import tempfile
from pathlib import Path

from verification import bodykit, pagekit
from verification.bodykit import at, change, n, pc, spc

GROUPS = {"h05": "the case to T = 61.55", "h035": "its continuation at h = 0.035",
          "budget": "the force budget at T = 50.75", "cut24": "the continuation cut 24 behind",
          "far_wake_velocity": "`python -m verification.measurements.far_wake_velocity`"}
FORNBERG = {"cd": 1.50, "length": 2.24}


def far_wake_ratios(quick) -> dict:
    """The direct sum's time over the FMM's for 2,000 or more far-wake nodes at 1e-4."""
    from verification.measurements import far_wake_velocity

    rows = [r for r in far_wake_velocity.measure(quick)["rows"]
            if r["tolerance"] == 1e-4 and r["sources"] >= 2000]
    ratios = [r["direct"] / r["fmm"] for r in rows]
    return {"sources": [min(r["sources"] for r in rows), max(r["sources"] for r in rows)],
            "targets": sorted({r["targets"] for r in rows}), "ratio": [min(ratios), max(ratios)]}


def budget(run_dir, steps) -> dict:
    from vortexblob.tools.cylinder_force_budget import budget as split

    d = split(run_dir, steps, {})
    return {"T": list(d["t"]), "steps": steps, "impulse": d["impulse drag (forces.csv cd)"],
            "emission": d["emission"], "pressure": d["wall pressure drag"],
            "diffusion": d["diffusion"], "cross": d["rk cross term"],
            "advection": d["advection"], "wake_cut": d["wake cut"],
            "friction": d["wall friction drag"]}


def measure(quick):
    first, end, fine, far = (1.0, 2.0, 2.2, 2.5) if quick else (50.65, 61.55, 65.15, 71.55)
    every = {"output.every": 20}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        a = bodykit.run("cylinder_re40", {"time.end": first}, tmp / "a")
        length_first = bodykit.steady(a, 1.0)["length"]
        split = budget(a, 4)
        b = bodykit.resume(a, tmp / "b", {"time.end": end})
        h05 = {**bodykit.steady(b, 5.0), **bodykit.cost(b), "spacing": 0.05, "dt": 0.05,
               "first_stop": first, "length_first": length_first, "cut_D": 6.0,
               "images": True}
        h05["wall_s"] += bodykit.cost(a)["wall_s"]
        h05["far_nodes"] = bodykit.wake_cut(b)["far_wake"]["nodes"]
        c = bodykit.resume(b, tmp / "c", {"time.end": fine, "discretization.spacing": 0.035,
                                          "time.dt": 0.03, **every})
        h035 = {**bodykit.steady(c, 1.0), **bodykit.cost(c), "spacing": 0.035, "dt": 0.03}
        d = bodykit.resume(b, tmp / "d", {"time.end": far, "flow.wake_length": 24.0, **every})
        cut24 = {**bodykit.steady(d, 1.0), **bodykit.cost(d)}
    return {"h05": h05, "h035": h035, "budget": split, "cut24": cut24,
            "far_wake_velocity": far_wake_ratios(quick)}


def row(g) -> tuple:
    window = " to ".join(f"{t:g}" for t in g["window"])
    wall_s = n(g["wall_s"]) + (f" to T = {g['wall_s_to']:g}" if "wall_s_to" in g else "")
    return (f"{g['spacing']:g}", f"{g['dt']:g}", window,
            f"{g['cd']:.4f} ({spc(g['cd_vs'], 1)})",
            f"{g['wall']:.4f} ({g['pressure']:.4f}, {g['friction']:.4f}) ({spc(g['wall_vs'], 1)})",
            f"{g['length']:.3f} D at T = {g['length_T']:g} ({spc(g['length_vs'], 1)})",
            n(g["blobs"]), f"{wall_s} ({g['s_a_step']:.1f})")


def render(f):
    a, b, s = f["h05"]["facts"], f["h035"]["facts"], f["budget"]["facts"]
    c, w = f["cut24"]["facts"], f["far_wake_velocity"]["facts"]
    if not a.get("images"):
        raise ValueError("re40: the text is written for runs with the wall images; these facts "
                         "were measured without them")
    table = bodykit.table(["spacing", "dt", "T", "impulse drag", "wall drag (pressure, friction)",
                           "recirculation length", "blobs", "wall s (s a step)"], [row(a), row(b)])
    spread = s["emission"] - s["pressure"]
    viscous = spread + s["diffusion"]
    gap_a, gap_b = change(a["cd"], a["wall"]), change(b["cd"], b["wall"])
    if a["cd_vs"] * a["wall_vs"] < 0 and b["cd_vs"] * b["wall_vs"] < 0:
        sides = "bracket Fornberg's drag"
    elif min(a["cd_vs"], a["wall_vs"], b["cd_vs"], b["wall_vs"]) > 0:
        sides = "lie above Fornberg's drag"
    elif max(a["cd_vs"], a["wall_vs"], b["cd_vs"], b["wall_vs"]) < 0:
        sides = "lie below Fornberg's drag"
    else:
        sides = "lie on either side of Fornberg's drag or on one side, by the spacing"
    closer = "draws them together" if abs(gap_b) < abs(gap_a) else "draws them apart"
    settled = abs(b["drift"][0]) < 1e-3 and abs(b["drift"][1]) < 1e-3
    moved_b = change(b["length"], a["length"])
    moved_c = change(c["length"], a["length"])
    if w["ratio"][0] >= 1:
        verdict = ": the FMM the faster at each size"
    elif w["ratio"][1] < 1:
        verdict = ": the direct sum the faster at each size, the crossover too low at this commit"
    else:
        verdict = (": the direct sum the faster at some of these sizes, the crossover not "
                   "what this commit's timings give")
    unfound = "" if abs(b["length_vs"]) < 0.05 else f""" With the images the region is
  still long at Re = 40; what keeps it long is not found here (the wake cut twice as far
  behind {'shortens' if moved_c < 0 else 'lengthens'} it by {pc(abs(moved_c), 1)}, below)."""
    return f"""Below the onset of shedding the wake settles to a steady one, for which Fornberg (1980,
J. Fluid Mech. 98, 819-855) gives the drag and the length of the recirculation region in
an unbounded fluid: at Re = 40, C_D {FORNBERG['cd']:.2f} and {FORNBERG['length']:.2f} D. The case has the Re = 100 case's
spacing and step, the wall images (item 1 of "One step") and no perturbing vortices; the
runs {at(f['h05'])}. `vortexblob run cases/cylinder_re40.toml --out
runs/cylinder_re40` (stopped by an interrupt at T = {a['first_stop']:g}, which writes a checkpoint, and
resumed with `--resume` to a second interrupt at T = {a['length_T']:g}), then `vortexblob tool
cylinder_steady runs/cylinder_re40 --last {a['window'][1] - a['window'][0]:g}` (the means of forces.csv over the
last {a['window'][1] - a['window'][0]:g} time units written, T = {a['window'][0]:g} to {a['window'][1]:g}, and the recirculation length from the checkpoint):

{table}

(Percentages against Fornberg's values.) The drag still moved by {a['drift'][0]:+.4f} (impulse) and
{a['drift'][1]:+.4f} (wall) over the {a['window'][1] - a['window'][0]:g} time units before T = {a['window'][1]:g}, and the recirculation length from {a['length_first']:.3f} D
at T = {a['first_stop']:g} (`vortexblob tool cylinder_steady` on the checkpoint of the first
interrupt) to {a['length']:.3f} D. The second
row continues the first from T = {a['length_T']:g} (`vortexblob tool cylinder_continue
runs/cylinder_re40 runs/re40_h035 --set time.end={b['length_T']:g} --set discretization.spacing={b['spacing']:g}
--set time.dt={b['dt']:g} --set output.every=20`, read with `--last 1`); its drags {'had stopped moving' if settled else 'still moved'}
(drift {b['drift'][0]:+.4f} and {b['drift'][1]:+.4f} over the last time unit), its recirculation length went from
{a['length']:.3f} to {b['length']:.3f} D ({spc(moved_b, 1)}) in {b['length_T'] - a['length_T']:.1f} time units. A steady wake sends
vorticity through the cut all the time ({n(a['far_nodes'])} far-wake nodes at T = {a['length_T']:g}), and in these runs
({at(f['h05'])}) the far wake's velocity at the blobs was the FMM's at that node count
(`biot_savart.TARGETS_CROSSOVER`: at `velocity.tolerance` 1e-4, once the far wake held more
than 1,500 nodes and the blobs were at least twice as many); since commit 260f6fa it is
taken on the far wake's own lattice (`bodies.wake.MESH_TARGETS`). `python -m verification.measurements.far_wake_velocity`
{at(f['far_wake_velocity'])} gives the direct sum's time over the FMM's, for {n(w['sources'][0])} to {n(w['sources'][1])} nodes at
{' and '.join(n(t) for t in w['targets'])} blobs, {w['ratio'][0]:.2f} to {w['ratio'][1]:.2f}{verdict} (not measured in a cylinder run).

What the steady wake says:

- The two force estimates {sides}, and refining the spacing {closer}
  (the gap from {pc(gap_a, 1)} to {pc(gap_b, 1)} of the wall's), the wall's moving by {spc(change(b['wall'], a['wall']), 1)}
  (its friction {spc(change(b['friction'], a['friction']), 1)} and pressure {spc(change(b['pressure'], a['pressure']), 1)}; the impulse {spc(change(b['cd'], a['cd']), 1)}). `vortexblob tool
  cylinder_force_budget runs/cylinder_re40 --steps {s['steps']}` (on the checkpoint of the
  first interrupt, T = {s['T'][0]:.2f} to {s['T'][1]:.2f}, {at(f['budget'])}) splits the impulse drag of {s['impulse']:.4f} as at Re = 100:
  the emission {s['emission']:.4f} (the wall's pressure drag {s['pressure']:.4f} and the sheet's spread {spread:.4f}),
  pse diffusion {s['diffusion']:.4f}, the cross term {s['cross']:.4f}, advection and wake cut {s['advection']:+.4f} and {s['wake_cut']:+.4f};
  the wall friction is {s['friction']:.4f} against the impulse's viscous {viscous:.4f} ({viscous + s['cross']:.4f} with the cross
  term). Which of the two viscous estimates is nearer the flow's own friction is not
  measured here.
- The recirculation region is {spc(a['length_vs'], 1)} (h = {a['spacing']:g}) and {spc(b['length_vs'], 1)} (h = {b['spacing']:g}) from
  Fornberg's {FORNBERG['length']:.2f} D (what the wall images do to it is measured at Re = 20, in "Re = 20:
  the wall's zero-flux condition and the recirculation length" below).{unfound} The wake cut, {a['cut_D']:g} D behind the cylinder, is {a['cut_D'] - a['length']:.1f} D behind the
  end of the region; the far wake's nodes move at U where the flow on the
  axis at the cut moves at {a['u_at_cut']:.4f} U (of which the far wake's own velocity {a['far_u_at_cut']:.4f}), and the
  far wake's velocity on the axis at the end of the region is {a['far_u_at_end']:.4f} U (the script's
  lines at T = {a['length_T']:g}). With the cut twice as far behind (`vortexblob tool
  cylinder_continue runs/cylinder_re40 runs/re40_cut24 --set time.end={c['length_T']:g} --set
  flow.wake_length=24.0 --set output.every=20` from T = {a['length_T']:g}, read with `--last 1`, {at(f['cut24'])}) the
  region is {c['length']:.3f} D at T = {c['length_T']:g} ({spc(c['length_vs'], 1)}; {spc(moved_c, 1)} from the case's), the impulse drag {c['cd']:.4f} and
  the wall's {c['wall']:.4f} (pressure {c['pressure']:.4f}, friction {c['friction']:.4f}; {spc(change(c['cd'], a['cd']), 1)} and
  {spc(change(c['wall'], a['wall']), 1)} from the case's), drifting by {c['drift'][0]:+.4f}
  and {c['drift'][1]:+.4f} over the last time unit; the far wake's velocity at the end of the region is
  {c['far_u_at_end']:.4f} U there. {n(c['steps'])} steps, {n(c['blobs'])} blobs at T = {c['length_T']:g}, {n(c['wall_s'])} s ({c['s_a_step']:.1f} s a step).
"""


pagekit.section("re40", "Re = 40, the steady wake (`cases/cylinder_re40.toml`: h = 0.05, "
                "dt = 0.05, wake cut 12 behind the cylinder, far wake kept)", 60, measure,
                render, level=3, groups=GROUPS, cost_s=9000)


if __name__ == "__main__":
    pagekit.main(sys.modules[__name__])
