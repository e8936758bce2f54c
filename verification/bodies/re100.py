"""The periodic shedding at Re = 100 (cases/cylinder_re100.toml): the case and its
continuations at finer spacings, with the wake cut twice as far behind and at half the
step, the force budget, the drag against the unbounded flow's and the lift against the
fits of measurements, and the runs with the far wake dropped (`vortexblob tool
cylinder_shedding`, `cylinder_continue`, `cylinder_force_budget`).

    python -m verification.bodies.re100
"""

import shutil
import sys
import tempfile
from pathlib import Path

import numpy as np

from verification import bodykit, pagekit
from verification.bodykit import at, ceil_half_percent, change, commit, n, pc, spc

GROUPS = {
    "main": "the case to T = 170",
    "images": "the case with the wall images to T = 133.15",
    "before_images": "the case without the wall images to T = 170",
    "h035": "its continuation at h = 0.035",
    "h025": "the continuation at h = 0.025", "cut24": "the continuation cut 24 behind",
    "dt025": "the continuation at half the step", "budget": "the force budget at T = 170",
    "budget_h025": "the force budget at h = 0.025", "qu2013": "the drags of bounded domains",
    "fits": "the fits' values", "dropped_bitwise": "the far wake dropped against e70572e",
    "dropped": "the case with the far wake dropped, to T = 120",
    "dropped_fine": "the dropped run continued at h = 0.04",
    "dropped_h05": "the dropped run continued to T = 170",
    "dropped_cut24": "the dropped run continued cut 24 behind"}
#: The issue's targets and the periodic window's spread (`vortexblob tool cylinder_shedding`).
TARGET_CD, TARGET_ST, PERIODIC_SPREAD = (1.33, 1.37), (0.164, 0.006), 0.05
SHEDDING = ("start", "periods", "window", "periodic", "swing_spread", "strouhal", "cd_mean",
            "cd_wall_mean", "cd_pressure_mean", "cd_friction_mean", "cd_swing", "cl_swing",
            "cl_rms")


def shedding(run_dir, periods, start, **extra) -> dict:
    """`vortexblob tool cylinder_shedding RUN --start S --periods P` and the run's cost."""
    from vortexblob.tools.cylinder_shedding import shedding as read

    s = read(run_dir, periods, start)
    scene = bodykit.json.loads((run_dir / "run.json").read_text())["scene"]
    return {**{k: s.get(k) for k in SHEDDING}, "start": start, "periods": periods,
            **bodykit.cost(run_dir), "end": s["t_end"], "spacing": s["spacing"],
            "dt": s["dt"], "cut": s["wake_length"],
            "far_wake": scene["flow"].get("far_wake", "kept"), **extra}


def periods_of(run_dir, start):
    """The lift's whole periods after `start`: their edges (upward mean crossings)."""
    from vortexblob.bodies import upward_crossings

    f = bodykit.forces(run_dir)
    late = f["t"] >= start
    return f, upward_crossings(f["t"][late], f["cl"][late])


def peaks(run_dir, start, count=None) -> list:
    """[T, cl] of the lift's largest value in each whole period after `start` (the last
    `count`)."""
    f, edges = periods_of(run_dir, start)
    out = []
    for a, b in zip(edges[:-1], edges[1:]):
        inside = (f["t"] >= a) & (f["t"] < b)
        k = np.flatnonzero(inside)[np.argmax(f["cl"][inside])]
        out.append([float(f["t"][k]), float(f["cl"][k])])
    return out[-count:] if count else out


def half_periods(run_dir, start) -> list:
    """The shortest and longest time between successive mean crossings of the lift."""
    f = bodykit.forces(run_dir)
    late = f["t"] >= start
    t, c = f["t"][late], f["cl"][late] - f["cl"][late].mean()
    k = np.flatnonzero(np.sign(c[:-1]) != np.sign(c[1:]))
    crossings = t[k] - c[k] * (t[k + 1] - t[k]) / (c[k + 1] - c[k])
    d = np.diff(crossings)
    return [float(d.min()), float(d.max())]


def first_row(run_dir) -> list:
    """The wall drag and the impulse lift of a continuation's first settled step."""
    f = bodykit.forces(run_dir)
    return [float(f["cd_wall"][0]), float(f["cl"][0])]


def early(run_dir) -> list:
    """The least and largest deviation of the impulse drag from the Collins-Dennis series
    over 0.2 <= T <= 0.45."""
    from vortexblob import analytic

    f = bodykit.forces(run_dir)
    keep = (f["t"] >= 0.2 - 1e-9) & (f["t"] <= 0.45 + 1e-9)
    d = f["cd"][keep] / analytic.collins_dennis_drag(100, f["t"][keep]) - 1
    return [float(d.min()), float(d.max())]


def summary(run_dir) -> dict:
    return bodykit.json.loads((run_dir / "summary.json").read_text())


def case(run_dir) -> dict:
    """What the section reads of a run of the case beyond its shedding: its blob count
    from T = 20 on, the far wake, the removed blobs, the rotation per step, the shares of
    its timed sections and its early drag."""
    s, d = summary(run_dir), bodykit.diagnostics(run_dir)
    total = sum(s["timers"].values())
    cut = bodykit.wake_cut(run_dir)
    return {"bounded": float(np.round(d["n_blobs"][d["t"] >= 20].mean(), -3)),
            "far_nodes": cut["far_wake"]["nodes"], "removed": cut["removed"],
            "rotation": s["advection"]["rotation_per_step"], "early": early(run_dir),
            "shares": {k: v / total for k, v in s["timers"].items()}}


def budget(run_dir, steps) -> dict:
    from vortexblob.tools.cylinder_force_budget import budget as split

    d = split(run_dir, steps, {})
    return {"steps": steps, "T": list(d["t"]), "emission": d["emission"],
            "diffusion": d["diffusion"], "advection": d["advection"],
            "wake_cut": d["wake cut"], "cross": d["rk cross term"],
            "nodes_out": d["nodes moved out of the body"], "reflection": d["reflection"],
            "remesh": d["remesh"], "impulse": d["impulse drag (forces.csv cd)"],
            "pressure": d["wall pressure drag"], "friction": d["wall friction drag"],
            "viscous": d["emission"] - d["wall pressure drag"] + d["diffusion"],
            "pair_net": None}


def fits(h025, main) -> dict:
    from vortexblob import analytic

    def reynolds(g):
        return [analytic.shedding_reynolds(g["strouhal"], analytic.williamson_strouhal),
                analytic.shedding_reynolds(g["cl_rms"], analytic.norberg_lift_rms)]

    return {"strouhal": float(analytic.williamson_strouhal(100.0)),
            "cl_rms": float(analytic.norberg_lift_rms(100.0)), "h025": reynolds(h025),
            "images": reynolds(main), "images_values": [main["strouhal"], main["cl_rms"]]}


#: T from which the impulse and the wall drag are compared, past the start's transient.
SETTLED_T = 20.0
#: The figure of the case's forces on the page, `vortexblob run`'s forces.png of the run.
FIGURE = pagekit.ROOT / "docs" / "figures" / "cylinder_re100_forces.png"


def agreement(run_dir, window) -> dict:
    """How the impulse drag cd follows the wall's cd_wall = cd_pressure + cd_friction:
    their difference (mean, least, largest) from T = SETTLED_T on and over the periodic
    `window`, and the largest change of each from one step to the next after T = 1, with
    its T (a jump of the impulse force, such as a far wake's node counted as the body's,
    stands out against the wall's)."""
    f = bodykit.forces(run_dir)
    t, cd, wall = f["t"], f["cd"], f["cd_wall"]
    out = {}
    for name, keep in (("settled", t >= SETTLED_T - 1e-9),
                       ("window", (t >= window[0]) & (t <= window[1]))):
        gap = cd[keep] - wall[keep]
        out[name] = [float(gap.mean()), float(gap.min()), float(gap.max())]
    late = np.flatnonzero(t > 1.0)[:-1]
    for name, column in (("step_cd", cd), ("step_wall", wall)):
        k = late[np.argmax(np.abs(column[late + 1] - column[late]))]
        out[name] = [float(abs(column[k + 1] - column[k])), float(t[k + 1])]
    return out


def kept(tmp: Path, want) -> dict:
    """The case as shipped to T = 170 and its continuations (the groups `want` accepts;
    a continuation runs the case it starts from)."""
    from verification.bodies.early_drag import deviations

    out = {}
    main = bodykit.run("cylinder_re100", {}, tmp / "main")
    window = shedding(main, 4, 100.0)
    if want("main"):
        m = {**window, **case(main), "images": True, "friction": "fit",
             "last_period": shedding(main, 1, 150.0),
             "early_550": abs(deviations(550.0)["largest"]["impulse"][0])}
        out["main"] = {**m, "agreement": agreement(main, m["window"])}
        if FIGURE.parent.is_dir():
            shutil.copyfile(main / "forces.png", FIGURE)
    if want("budget"):
        out["budget"] = budget(main, 244)
    if want("dt025"):
        dt025 = bodykit.resume(main, tmp / "dt025", {"time.end": 192.0, "time.dt": 0.025})
        out["dt025"] = shedding(dt025, 1, 176.0, base="main")
    if want("cut24"):
        cut24 = bodykit.resume(main, tmp / "cut24", {"time.end": 206.0,
                                                     "flow.wake_length": 24.0})
        two = shedding(cut24, 2, 176.0)
        out["cut24"] = shedding(cut24, 1, 184.0, two_start=176.0,
                                two_spread=two["swing_spread"], base="main")
    finer = ("h025", "budget_h025", "fits")
    if want("h035") or any(want(g) for g in finer):
        h035 = bodykit.resume(main, tmp / "h035", {"time.end": 194.0,
                                                   "discretization.spacing": 0.035,
                                                   "time.dt": 0.03})
        out["h035"] = shedding(h035, 1, 172.0, base="main", **{"from": "h = 0.05 at T = 170"})
    if any(want(g) for g in finer):
        h025 = bodykit.resume(h035, tmp / "h025", {"time.end": 220.0,
                                                   "discretization.spacing": 0.025,
                                                   "time.dt": 0.025})
        out["h025"] = shedding(h025, 1, 200.0, rotation=case(h025)["rotation"], base="main",
                               **{"from": "h = 0.035 at T = 194"})
        budget_h025 = budget(h025, 4)
        out["budget_h025"] = {k: budget_h025[k] for k in ("steps", "T", "viscous", "cross",
                                                          "friction", "pressure")}
        out["fits"] = fits(out["h025"], window)
    return {k: v for k, v in out.items() if want(k)}


def dropped(tmp: Path) -> dict:
    """The case with the far wake dropped to T = 120 and its continuations to T = 150
    and 170."""
    import numba

    run = bodykit.run("cylinder_re100", {"flow.far_wake": "dropped", "time.end": 120.0},
                      tmp / "dropped")
    four, three = shedding(run, 4, None), shedding(run, 3, None)
    d = bodykit.diagnostics(run)
    late = d["t"] >= 60.0 - 1e-9
    shares = case(run)
    out = {"dropped": {
        **four, **shares, "peaks": peaks(run, 60.0, 3), "spread3": three["swing_spread"],
        "strouhal3": three["strouhal"], "cl_swing3": three["cl_swing"],
        "late": {"from": 60.0, "to": 120.0,
                 "wall_s": float(d["wall_seconds"][-1] - d["wall_seconds"][late][0]),
                 "s_a_step": float(np.diff(d["wall_seconds"][late]).sum()
                                   / np.diff(d["step"][late]).sum())}}}
    fine = bodykit.resume(run, tmp / "fine", {"time.end": 150.0, "discretization.spacing": 0.04,
                                              "time.dt": 0.025})
    out["dropped_fine"] = shedding(fine, 2, 122.0, rotation=case(fine)["rotation"],
                                   peaks=[p for _, p in peaks(fine, 122.0, 2)])
    h05 = bodykit.resume(run, tmp / "h05", {"time.end": 170.0})
    out["dropped_h05"] = shedding(h05, 3, 122.0, half_period=half_periods(h05, 145.0)[0],
                                  first=first_row(h05))
    cut24 = bodykit.resume(run, tmp / "cut24", {"time.end": 170.0, "flow.wake_length": 24.0})
    out["dropped_cut24"] = shedding(
        cut24, 2, 130.0, peaks=[p for _, p in peaks(cut24, 151.5)], peaks_from=151.5,
        half_periods=half_periods(cut24, 145.0), half_from=145.0, first=first_row(cut24),
        late_s_a_step=bodykit.seconds_a_step(cut24, 1, 100)[1],
        threads=numba.config.NUMBA_NUM_THREADS)
    return out


def measure(quick, groups=None):
    """The section's runs; `groups` (names), only those the named groups need."""
    def want(name):
        return groups is None or name in groups

    with tempfile.TemporaryDirectory() as tmp:
        out = kept(Path(tmp), want) if any(want(g) for g in KEPT) else {}
        if any(want(g) for g in DROPPED):
            out.update({k: v for k, v in dropped(Path(tmp)).items() if want(k)})
        return out


#: The groups that `kept` and `dropped` measure.
KEPT = ("main", "budget", "h035", "h025", "budget_h025", "fits", "cut24", "dt025")
DROPPED = ("dropped", "dropped_fine", "dropped_h05", "dropped_cut24")


def reached(cd) -> str:
    return "reached" if TARGET_CD[0] <= cd <= TARGET_CD[1] else "NOT reached"


def reached_st(st) -> str:
    return "reached" if abs(st - TARGET_ST[0]) <= TARGET_ST[1] + 1e-12 else "NOT reached"


def bound(a, b, step) -> float:
    """max(|a|, |b|) rounded up to a multiple of `step`."""
    return float(np.ceil(max(abs(a), abs(b)) / step - 1e-9) * step)


def signed(x) -> str:
    return "0.0000" if round(x, 4) == 0 else f"{x:+.4f}"


def window(g, times=True) -> str:
    head = f"{g['start']:g}, {g['periods']}"
    return f"{head}: T = {g['window'][0]:.1f} to {g['window'][1]:.1f}" if times else head


def main_table(m) -> str:
    parts = "over both parts " if m.get("resumed") else ""
    shared = ("; both parts shared the cores with tests at times" if m.get("resumed") else
              "; the cores shared with other work at times") if m.get("shared") else ""
    return bodykit.table(["check", "target (the issue)", "measured"], [
        ("periodic shedding", "",
         f"{'yes' if m['periodic'] else 'no'}: the {m['periods']} periods from T = "
         f"{m['window'][0]:.1f} to {m['window'][1]:.1f}, lift swings within "
         f"{pc(m['swing_spread'], 1)} of their mean"),
        ("Strouhal number", f"{TARGET_ST[0]:.3f} +- {TARGET_ST[1]:.3f}",
         f"{m['strouhal']:.3f} ({m['strouhal']:.4f}): {reached_st(m['strouhal'])}"),
        ("mean C_D over the window", f"{TARGET_CD[0]:.2f} to {TARGET_CD[1]:.2f}",
         f"{m['cd_mean']:.3f} from the impulse ({m['cd_wall_mean']:.3f} from the wall's "
         f"pressure and shear): {reached(m['cd_mean'])}"),
        ("lift swing (peak to peak), drag swing", "", f"{m['cl_swing']:.3f}, {m['cd_swing']:.3f}"),
        ("cost", "", f"{m['steps']} steps, {n(m['blobs'])} blobs at T = {m['end']:g} (about "
         f"{n(m['bounded'])} from T = 20 on) and {n(m['far_nodes'])} far-wake nodes; "
         f"{n(m['removed'])} blobs removed; {n(m['wall_s'])} s of wall time on 2 cores "
         f"{parts}(about {m['s_a_step']:.1f} s a step{shared})")])


def spacing_table(m, b, c) -> str:
    return bodykit.table(
        ["spacing", "dt", "continued from", "window (S, P)", "St", "mean C_D (wall)",
         "lift swing", "blobs at the end", "wall s (s a step)"],
        [(f"{g['spacing']:g}", f"{g['dt']:g}",
          "(the case, above)" if g is m else f"{g['from']}, to T = {g['end']:g}", window(g),
          f"{g['strouhal']:.4f}", f"{g['cd_mean']:.4f} ({g['cd_wall_mean']:.4f})",
          f"{g['cl_swing']:.3f}", n(g["blobs"]), f"{n(g['wall_s'])} ({g['s_a_step']:.1f})")
         for g in (m, b, c)])


def budget_table(u) -> str:
    return bodykit.table(["stage", "C_D"], [
        ("emission of the wall's sheet onto the fluid nodes", signed(u["emission"])),
        ("diffusion (pse)", signed(u["diffusion"])), ("advection", signed(u["advection"])),
        ("wake cut (the far wake's impulse moving on)", signed(u["wake_cut"])),
        ("Runge-Kutta cross term (advection times diffusion)", signed(u["cross"])),
        ("lattice nodes inside the body moved out", signed(u["nodes_out"])),
        ("reflection, remesh", signed(u["reflection"] + u["remesh"])),
        ("impulse drag", f"{u['impulse']:.4f}"),
        ("wall: pressure drag, friction drag", f"{u['pressure']:.4f}, {u['friction']:.4f}")])


def dropped_table(d) -> str:
    peak_t = ", ".join(f"{t:.1f}" for t, _ in d["peaks"])
    peak_v = ", ".join(f"{v:.3f}" for _, v in d["peaks"])
    growth = change(d["peaks"][-1][1], d["peaks"][-2][1])
    late = d["late"]
    shares = d["shares"]
    shared = (f", of which the first {n(d['shared_steps'])} steps shared the cores with other "
              "work" if d.get("shared_steps") else "")
    idle = " with the cores otherwise idle but for a few seconds" if d.get("shared_steps") else ""
    return bodykit.table(["check", "target (the issue)", "measured"], [
        ("periodic shedding", "",
         ("yes" if d["periodic"] else f"NOT reached by T = {d['end']:g}")
         + f": the lift's peaks at T = {peak_t} are {peak_v} (still growing by "
         f"{pc(growth, 0)} a period); spread of the last {d['periods']} periods' swings "
         f"{pc(d['swing_spread'], 0)} ({pc(d['spread3'], 0)} over the last 3)"),
        (f"mean C_D over the last {d['periods']} periods (T = {d['window'][0]:.1f} to "
         f"{d['window'][1]:.1f})", f"{TARGET_CD[0]:.2f} to {TARGET_CD[1]:.2f}",
         f"{d['cd_mean']:.3f} from the impulse ({d['cd_wall_mean']:.3f} from the wall's "
         f"pressure and shear): {reached(d['cd_mean'])}"),
        ("Strouhal number", f"{TARGET_ST[0]:.3f} +- {TARGET_ST[1]:.3f}",
         f"{d['strouhal']:.3f} (last {d['periods']} periods), {d['strouhal3']:.3f} (last 3): "
         f"{reached_st(d['strouhal'])}"),
        ("lift swing (peak to peak)", "",
         f"{d['cl_swing']:.2f} (last {d['periods']} periods), {d['cl_swing3']:.2f} (last 3)"),
        ("cost", "", f"{d['steps']} steps, {n(d['blobs'])} blobs at T = {d['end']:g} (about "
         f"{n(d['bounded'])} from T = 20 on: the wake cut bounds them; {n(d['removed'])} "
         f"removed), {n(d['wall_s'])} s of wall time on 2 cores{shared}; T = {late['from']:g} "
         f"to {late['to']:g} took {n(late['wall_s'])} s{idle} ({late['s_a_step']:.1f} s a step; "
         f"over the whole run velocity {pc(shares['velocity'], 0)}, diffusion "
         f"{pc(shares['diffusion'], 0)}, the wall sheet and flux {pc(shares['walls'], 0)}, "
         f"remesh {pc(shares['remesh'], 0)} of the timed sections)")])


def continued_table(e, h, k) -> str:
    rows = []
    for g in (e, h, k):
        label = f"h {g['spacing']:g}, dt {g['dt']:g}, cut {g['cut']:g}"
        label += f" (above, to T = {g['end']:g})" if g is e else ""
        blobs = n(g["blobs"]) + (f" (T = {g['end']:g})" if g["end"] != k["end"] else "")
        rows.append((label, window(g, g is not e),
                     f"{'yes' if g['periodic'] else 'no'} ({pc(g['swing_spread'], 1)})",
                     f"{g['strouhal']:.3f}", f"{g['cd_mean']:.3f} ({g['cd_wall_mean']:.3f})",
                     f"{g['cl_swing']:.2f}", blobs, n(g["wall_s"])))
    return bodykit.table(["continued from T = 120", "window (S, P)", "periodic (swing spread)",
                          "St", "mean C_D (wall)", "lift swing", f"blobs at T = {k['end']:g}",
                          "wall s"], rows)


def deviation(span) -> str:
    """[least, largest] relative deviation as 'X to Y % below' (or above, or 'from .. to ..
    of')."""
    lo, hi = span
    if hi < 0:
        return f"{-100 * hi:.1f} to {pc(-lo, 1)} below"
    if lo > 0:
        return f"{100 * lo:.1f} to {pc(hi, 1)} above"
    return f"from {spc(lo, 1)} to {spc(hi, 1)} of"


def shipped(m, group, before) -> str:
    """The case as shipped: its table, how its impulse force follows the wall's, the
    figure."""
    a = m["agreement"]
    gap = "{:+.4f} (from {:+.4f} to {:+.4f})".format
    b = before["facts"]
    return f"""The case as shipped (with the wall images and the wall fit), {at(group)}:

{main_table(m)}

How the two estimates of the drag follow each other (the figure below is this run's
`forces.png`): from T = {SETTLED_T:g} on, the impulse drag lies {gap(*a['settled'])}
from the wall's pressure and shear, and over the periodic window {gap(*a['window'])}; the
largest change from one step to the next after T = 1 is {a['step_cd'][0]:.4f} in the impulse drag (at
T = {a['step_cd'][1]:.2f}) and {a['step_wall'][0]:.4f} in the wall's (at T = {a['step_wall'][1]:.2f}). The figure this page showed
before came from the run without the wall images below, started at commit
{b['resumed']['started']} and resumed at T = {b['resumed']['T']:g} {at(before)}: before the resume its impulse force
counted the force Gamma z x (U - u) on the far wake's nodes, which move with the free
stream and not with the flow, as the body's, so that its impulse drag swung between about
0.9 and 1.65 from T = 35 to 60 (read off that figure), while the vortices shed then
crossed the cut, and jumped where the code changed at the resume. Since {commit(before).removeprefix('commit ')} the far wake's impulse moves on with the velocity at its
nodes, as if they moved with the flow, and that force is not the body's. This run's early
impulse drag lies {deviation(m['early'])} the Collins-Dennis series at T = 0.2 to 0.45
(at the Re = 550 case's spacing rule the deviation is at most {pc(m['early_550'], 1)}).

![Re = 100 forces](figures/cylinder_re100_forces.png)

"""


def render(f):
    def facts(name):
        return f[name]["facts"] if name in f else None

    new, m = facts("main"), facts("before_images")
    i, b, c = facts("images"), facts("h035"), facts("h025")
    x, s, u, v = facts("cut24"), facts("dt025"), facts("budget"), facts("budget_h025")
    q, fit, w = facts("qu2013"), facts("fits"), facts("dropped_bitwise")
    d, e, h, k = facts("dropped"), facts("dropped_fine"), facts("dropped_h05"), facts("dropped_cut24")
    def base(g):
        """The run a continuation starts from (its T = 170 checkpoint), and its name."""
        if g.get("base") == "main":
            return new, "the case as shipped"
        return m, "the h = 0.05 run without the wall images"

    (bx, x_from), (bs, s_from) = base(x), base(s)
    if b.get("base") or c.get("base"):
        raise ValueError("re100: the h = 0.035 and 0.025 facts continue the case as shipped, "
                         "and this section's text compares them with the run without the "
                         "wall images: write the text for them")
    lx, ls = bx["last_period"], bs["last_period"]
    spread = u["emission"] - u["pressure"]
    viscous = spread + u["diffusion"]
    domains = [f"{cd:.3f} at {'H = ' if j == 0 else ''}{size:g} D"
               for j, (size, cd) in enumerate(q["domains"])]
    domains = ", ".join(domains[:-1]) + " and " + domains[-1]
    sizes = np.array([1.0 / size for size, _ in q["domains"]])
    end = round(float(np.polyfit(sizes, [cd for _, cd in q["domains"]], 1)[1]), 3)
    same = [cd for size, cd in q["domains"] if size == q["small_step"]["H"]][0]
    step_adds = round(q["small_step"]["cd"] - same, 3)
    stepped = end + step_adds
    best = max(g["cd_mean"] for g in (d, e, h, k))
    shared_e = " on 2 cores shared with a test run for part of it" if e.get("shared") else ""
    spacing_tbl = spacing_table(m, b, c)
    text = f"""`vortexblob run cases/cylinder_re100.toml --out runs/cylinder_re100`, then
`vortexblob tool cylinder_shedding runs/cylinder_re100 --start {m['start']:g}` (the lift's upward
mean crossings give the periods; the last {m['periods']} whole periods after T = {m['start']:g} are the window,
called periodic when the lift swing of each is within 5 % of their mean). The case starts
impulsively with two opposite Gaussian vortices (+-1.5, core 0.25) behind the cylinder
to break the symmetry; they leave through the wake cut into the far wake. The spacing is
D / (4 sqrt(Re)), coarser than the D / (10 sqrt(Re)) of the other cylinder cases, to keep
the run to about an hour.

"""
    if new is not None:
        text += shipped(new, f["main"], f["before_images"])
    if i is not None:
        text += f"""An earlier run with the wall images and the wall fit (the same command {at(f['images'])}, before
b25cb63's vertex rule; stopped by SIGTERM at T = {i['stopped']:g}, read with `vortexblob tool
cylinder_shedding runs/cylinder_re100 --start {i['start']:g} --periods {i['periods']}`): periodic over
T = {i['window'][0]:.1f} to {i['window'][1]:.1f} (the two swings within {pc(i['swing_spread'], 1)}), St {i['strouhal']:.4f}, mean C_D {i['cd_mean']:.4f} from the
impulse and {i['cd_wall_mean']:.4f} from the wall (pressure {i['cd_pressure_mean']:.4f}, friction {i['cd_friction_mean']:.4f}), lift swing {i['cl_swing']:.3f},
lift RMS {i['cl_rms']:.4f}; {n(i['steps'])} steps to T = {i['steps_T']:g}, {n(i['blobs'])} blobs, {n(i['wall_s'])} s (cores shared with the
Re = 550 run and a test run for about half of it). Against the run below without them
({m['cd_mean']:.4f}, wall {m['cd_wall_mean']:.4f} with pressure {m['cd_pressure_mean']:.4f} and the Shepard friction {m['cd_friction_mean']:.4f}, St {m['strouhal']:.4f},
swing {m['cl_swing']:.3f}, RMS {m['cl_rms']:.4f}): the impulse drag moves by {spc(change(i['cd_mean'], m['cd_mean']), 1)}, the pressure drag by {spc(change(i['cd_pressure_mean'], m['cd_pressure_mean']), 1)},
and the two estimates now part by {pc(change(i['cd_mean'], i['cd_wall_mean']), 1)} instead of {pc(change(m['cd_mean'], m['cd_wall_mean']), 1)}, the fit's friction being {pc(change(i['cd_friction_mean'], m['cd_friction_mean']), 0)}
above the Shepard estimate. The mean drag stays below {TARGET_CD[0]:.2f} ({pc(-change(i['cd_mean'], TARGET_CD[0]), 1)} below from the impulse):
the target is still {reached(i['cd_mean'])} at this spacing, and the wall images, which put the
Re = 20 recirculation length on Fornberg's, are not what holds the Re = 100 drag low. The
runs at finer spacings (the table below) were made before the images.

"""
    starts = ("the continuations of this section start" if bx is m and bs is m else
              "the continuations at finer spacings start")
    text += f"""The case before the wall images (`diffusion.wall_images` did not exist, and the wall's
friction was the Shepard estimate), from whose T = 170 checkpoint
{starts}:

"""
    if m.get("resumed"):
        text += f"""The run below was started at commit {m['resumed']['started']} and resumed from its checkpoint at T = {m['resumed']['T']:g}
(`--resume`) {at(f['before_images'])}, which changed only how the far wake's impulse moves on
(the flow is the same at both): before T = {m['resumed']['T']:g} its impulse force (cd, cl) carries the
force Gamma z x (U - u) of the far wake's nodes; the wall's drag and everything after
T = {m['resumed']['T']:g} are what {commit(f['before_images']).removeprefix('commit ')} gives.

"""
    text += main_table(m) + "\n\n"
    text += f"""The far wake is what moved St onto its target: with it dropped, the same case settled to
St {h['strouhal']:.3f} (the table below), {pc(change(h['strouhal'], TARGET_ST[0]), 0)} high. The mean drag fell with it ({h['cd_mean']:.3f} -> {m['cd_mean']:.3f}): the
swinging cross-flow of the vortices vanishing at the cut had driven a larger lift swing
({h['cl_swing']:.2f} against {m['cl_swing']:.2f}) and with it more drag. The drag stays below its target; this run's
spacing gives 4 blobs across the boundary layer thickness D / sqrt(Re) = 0.2, and this
run's early impulse drag is {-100 * m['early'][1]:.1f} to {pc(-m['early'][0], 1)} below the Collins-Dennis series at T = 0.2 to
0.45 (its forces.csv against `analytic.collins_dennis_drag(100, T)`; at the Re = 550
case's spacing rule the deviation is at most {pc(m['early_550'], 1)}).

"""
    text += f"""The drag rises with the resolution from h = 0.05 and then stops. Each finer run continues
the one before it from its last checkpoint (`vortexblob tool cylinder_continue RUN OUT
--set ...`, the far wake moving onto the new lattice of 8 spacings), and is read over
the whole periods after a transient of at least half a period with `vortexblob tool
cylinder_shedding OUT --start S --periods P`:

{{spacing_table}}

(The second run: `vortexblob tool cylinder_continue runs/cylinder_re100 runs/re100_h035
--set time.end=194 --set discretization.spacing=0.035 --set time.dt=0.03`; the third:
`vortexblob tool cylinder_continue runs/re100_h035 runs/re100_h025 --set time.end=220
--set discretization.spacing=0.025 --set time.dt=0.025`; its rotation per step is {c['rotation']:.2f} rad.)
From h = 0.05 to 0.035 the mean drag rose by {pc(change(b['cd_mean'], m['cd_mean']), 1)} (the wall's by {pc(change(b['cd_wall_mean'], m['cd_wall_mean']), 1)}); from 0.035 to
0.025 it moved by {spc(change(c['cd_mean'], b['cd_mean']), 1)} (the wall's by {spc(change(c['cd_wall_mean'], b['cd_wall_mean']), 1)}); St moved by {b['strouhal'] - m['strouhal']:+.4f}, then {c['strouhal'] - b['strouhal']:+.4f}. With
this wake cut and far wake the mean drag settles near {(b['cd_mean'] + c['cd_mean']) / 2:.3f} from the impulse and {(b['cd_wall_mean'] + c['cd_wall_mean']) / 2:.2f} from
the wall, below the target's {TARGET_CD[0]:.2f}: the target stays {reached(c['cd_mean'])}, and below h = 0.035 the
spacing (with dt refined alongside) is not what holds it.

""".replace("{spacing_table}", spacing_tbl)
    text += f"""Nor is the wake cut. Continued from the T = 170 checkpoint of {x_from} (measured {at(f['cut24'])})
with the cut twice as far behind (`vortexblob tool cylinder_continue runs/cylinder_re100 runs/re100_cut24
--set time.end=206 --set flow.wake_length=24.0`; the far wake's nodes between 12 and 24 move
on out of the way by T = 182), then `vortexblob tool cylinder_shedding runs/re100_cut24
--start {x['start']:g} --periods 1`: over T = {x['window'][0]:.1f} to {x['window'][1]:.1f}, St {x['strouhal']:.4f}, mean C_D {x['cd_mean']:.4f} (wall {x['cd_wall_mean']:.4f}),
lift swing {x['cl_swing']:.3f} (with the period before it, `--start {x['two_start']:g} --periods 2`, the two swings
differ by {pc(x['two_spread'], 1)} of their mean: the longer wake had {'not ' if x['two_spread'] > PERIODIC_SPREAD else ''}settled), against St {lx['strouhal']:.4f}, {lx['cd_mean']:.4f}
(wall {lx['cd_wall_mean']:.4f}) and {lx['cl_swing']:.3f} over the last period of the cut at 12 (`vortexblob tool
cylinder_shedding runs/cylinder_re100 --start {lx['start']:g} --periods 1`); {n(x['steps'])} steps,
{n(x['blobs'])} blobs at T = {x['end']:g}, {n(x['wall_s'])} s ({x['s_a_step']:.1f} s a step). The cut twice as far behind moves the mean
drag by {pc(abs(change(x['cd_mean'], lx['cd_mean'])))}.

"""
    same = "the same checkpoint" if bs is bx else f"the T = 170 checkpoint of {s_from}"
    text += f"""Nor is the step: {same} continued at half the step (measured {at(f['dt025'])}; `vortexblob tool
cylinder_continue runs/cylinder_re100 runs/re100_dt025 --set time.end=192 --set
time.dt=0.025`, then `vortexblob tool cylinder_shedding runs/re100_dt025 --start 176
--periods 1`) gives over T = {s['window'][0]:.1f} to {s['window'][1]:.1f} St {s['strouhal']:.4f}, mean C_D {s['cd_mean']:.4f} (wall {s['cd_wall_mean']:.4f}) and
lift swing {s['cl_swing']:.3f}, against {ls['cd_mean']:.4f} (wall {ls['cd_wall_mean']:.4f}) and {ls['cl_swing']:.3f} at dt = 0.05; {n(s['steps'])} steps, {n(s['blobs'])}
blobs, {n(s['wall_s'])} s ({s['s_a_step']:.1f} s a step). The two estimates of the drag part by {pc(abs(change(s['cd_mean'], s['cd_wall_mean'])), 1)} at half
the step against {pc(abs(change(ls['cd_mean'], ls['cd_wall_mean'])), 1)} at dt = 0.05: the wall's drag moves with the step by {spc(change(s['cd_wall_mean'], ls['cd_wall_mean']), 1)}, the
impulse drag by {spc(change(s['cd_mean'], ls['cd_mean']), 2)}.

"""
    pairs = ("" if u.get("pair_net") is None else "; the far wake's pair terms (advection of the "
             "blobs by the far wake, the far wake's impulse moved by the blobs) nearly cancel "
             f"({u['pair_net']:+.4f} net)")
    text += f"""Where the two estimates part: `vortexblob tool cylinder_force_budget runs/cylinder_re100
--steps {u['steps']}` continues the case as shipped from its T = 170 checkpoint for one period
(T = {u['T'][0]:.2f} to {u['T'][1]:.2f}, {at(f['budget'])}) and splits the impulse drag by the stages of the step that move
sum Omega y (mean contributions to C_D; the stages sum to the forces.csv drag exactly):

{{budget_table}}

The wall's pressure drag is the sheet's moment at the wall, -sum y gamma L / dt, and the
emission exceeds it by the sheet's spread into the fluid over the step ({spread:+.4f}): the two
estimates share the pressure drag and part in the viscous terms, {viscous:.4f} from the spread and
pse ({viscous + u['cross']:.4f} with the cross term) against the wall friction's {u['friction']:.4f}{pairs}. At h = 0.025 (the continuation without the wall images, `vortexblob tool cylinder_force_budget
runs/re100_h025 --steps {v['steps']}`, T = {v['T'][0]:.2f} to {v['T'][1]:.3f}, {'four' if v['steps'] == 4 else v['steps']} steps only, {at(f['budget_h025'])}) the viscous parts are
{v['viscous']:.4f} ({v['viscous'] + v['cross']:.4f} with the cross term) against {v['friction']:.4f}, the pressure drag {v['pressure']:.4f}. Over the
windows of the spacing table above, the runs without the wall images (`vortexblob tool
cylinder_shedding RUN --start S --periods P`,
which prints the means of forces.csv's `cd_pressure` and `cd_friction` and the lift's RMS),
the mean pressure drag is {m['cd_pressure_mean']:.4f} at h = 0.05 and {c['cd_pressure_mean']:.4f} at h = 0.025, the mean friction
drag {m['cd_friction_mean']:.4f} and {c['cd_friction_mean']:.4f}, the lift's RMS {m['cl_rms']:.4f} and {c['cl_rms']:.4f}. Whichever of the two estimates is
taken, the drag below the target is pressure drag: their parting ({pc(change(c['cd_mean'], c['cd_wall_mean']), 1)} at h = 0.025) is
smaller than the shortfall ({pc(-change(c['cd_mean'], TARGET_CD[0]), 1)} below {TARGET_CD[0]:.2f} from the impulse, {pc(-change(c['cd_wall_mean'], TARGET_CD[0]), 1)} from the wall).

""".replace("{budget_table}", budget_table(u))
    text += "#### The target's band and the unbounded flow\n\n"
    text += f"""The band 1.33 to 1.37 is that of computations in bounded domains, and the drag falls as
the domain grows. Qu, Norberg, Davidson, Peng & Wang (2013, J. Fluids Struct. 39,
347-370; their series of square domains of side H with the cylinder at the centre, dt =
0.02 D / U, as tabulated from their paper in a third-party compilation, not checked
against the paper here) give {domains}, with St {q['strouhal'][0]:.4f} to {q['strouhal'][1]:.4f} and the RMS lift {q['cl_rms'][0]:.4f} to {q['cl_rms'][1]:.4f}; at H = {q['small_step']['H']:g} D the
step {q['small_step']['dt']:g} D / U gives {q['small_step']['cd']:.3f} and RMS lift {q['small_step']['cl_rms']:.4f}. A straight line through their four
domains in D / H (least squares) meets D / H = 0 at {end:.3f}. A vortex method's fluid is
unbounded: the h = 0.035 and 0.025 runs' {b['cd_mean']:.4f} and {c['cd_mean']:.4f} from the impulse lie within
{bound(b['cd_mean'] - end, c['cd_mean'] - end, 0.001):.3f} of that line's end, and within {bound(b['cd_mean'] - stepped, c['cd_mean'] - stepped, 0.001):.3f} of it with the {step_adds:.3f} their smaller step adds
at {q['small_step']['H']:g} D ({stepped:.3f}); the wall's {b['cd_wall_mean']:.4f} and {c['cd_wall_mean']:.4f} lie about {-50 * (change(b['cd_wall_mean'], end) + change(c['cd_wall_mean'], end)):.0f} % below. Against the
unbounded flow so estimated the impulse drag at h <= 0.035 is within {100 * max(abs(change(b['cd_mean'], end)), abs(change(c['cd_mean'], end))):.1f} %; the issue's
band stays {reached(c['cd_mean'])}.

The lift has no target in the issue, and it is low against a fit of measurements: `vortexblob tool cylinder_shedding RUN --start S --periods P` prints
the run's St and RMS lift against the fits of Williamson (1989, St) and Norberg (2003,
RMS lift) at the run's Re, and the Re at which each fit takes the measured value
(`analytic.williamson_strouhal`, `analytic.norberg_lift_rms`,
`analytic.shedding_reynolds`; applied here to the values measured above). The fits give
St {fit['strouhal']:.4f} and RMS lift {fit['cl_rms']:.4f} at Re = 100; the h = 0.025 run's St {c['strouhal']:.4f} stands for Re = {fit['h025'][0]:.1f} and its
RMS lift {c['cl_rms']:.4f} for Re = {fit['h025'][1]:.1f}, {pc(-change(c['cl_rms'], fit['cl_rms']), 0)} below the fit; the h = 0.05 run with the wall images
(St {fit['images_values'][0]:.4f}, RMS {fit['images_values'][1]:.4f}) for Re = {fit['images'][0]:.1f} and {fit['images'][1]:.1f}. The shedding frequency is that of
Re = 100 and its lift swing that of a weaker shedding; a lower effective Reynolds number
(too much diffusion) would lower St with it. Which part of the method damps the swing is
not found: the spacing raised the RMS lift by {pc(change(c['cl_rms'], m['cl_rms']), 0)} from h = 0.05 to 0.025, while the lift
swing moved by {spc(change(c['cl_swing'], b['cl_swing']), 1).replace('+', '')} from h = 0.035 to 0.025 ({b['cl_swing']:.3f} to {c['cl_swing']:.3f}: settled in the spacing);
the step and the wake cut's distance (12 or 24 behind) did not move the lift swing by
more than {ceil_half_percent(max(abs(change(s['cl_swing'], ls['cl_swing'])), abs(change(x['cl_swing'], lx['cl_swing'])))):g} %.

"""
    text += "#### Before the far wake (`far_wake = \"dropped\"`, the code before commit 0d0df2a)\n\n"
    text += f"""These runs were made before the far wake existed; `flow.far_wake = "dropped"` takes the
code path they took (no far wake, the removed impulse moving on at U): a cylinder run
(h = 0.1, dt = 0.1, cut 0.5, to T = 3) gives the same forces, circulations and positions
bit for bit at commit {w['against']} and with `far_wake = "dropped"` {at(f['dropped_bitwise'])}.

`vortexblob run cases/cylinder_re100.toml --out runs/cylinder_re100` ({at(f['dropped'])}), then
`vortexblob tool cylinder_shedding runs/cylinder_re100` (the lift's upward mean
crossings give the periods; the last 4 whole periods are the window, called periodic
when the lift swing of each is within 5 % of their mean). The case starts impulsively
with two opposite Gaussian vortices (+-1.5, core 0.25) behind the cylinder to break the
symmetry; they leave through the wake cut. The spacing is D / (4 sqrt(Re)), coarser than
the D / (10 sqrt(Re)) of the other cylinder cases, to keep the run to about an hour.

{{dropped_table}}

The run warns that its local rotation per step, dt max|omega| / 2 = {d['rotation']:.2f} rad, is above
the 0.15 the solver trusts (`summary.json["advection"]`): at this spacing and step the
shedding is resolved only roughly, and St and the mean drag miss their targets.

Continued from the run's checkpoint at T = 120 at a finer spacing and a smaller step
(`vortexblob tool cylinder_continue runs/cylinder_re100 runs/re100_fine --set
time.end=150 --set discretization.spacing=0.04 --set time.dt=0.025`, rotation per step
{e['rotation']:.3f} rad; then `vortexblob tool cylinder_shedding runs/re100_fine --periods {e['periods']} --start
{e['start']:g}`): {'periodic' if e['periodic'] else 'not periodic'} over its last {e['periods']} periods (T = {e['window'][0]:.1f} to {e['window'][1]:.1f}, swings within {pc(e['swing_spread'], 1)}), mean
C_D {e['cd_mean']:.3f} from the impulse ({e['cd_wall_mean']:.3f} from the wall), St {e['strouhal']:.3f}, lift swing {e['cl_swing']:.2f} (peaks {e['peaks'][0]:.3f},
{e['peaks'][1]:.3f}): the mean drag moved toward its target ({d['cd_mean']:.3f} -> {e['cd_mean']:.3f}, still {reached(e['cd_mean'])}) and the
Strouhal number did not ({d['strouhal']:.3f} -> {e['strouhal']:.3f}, {reached_st(e['strouhal'])}). {n(e['steps'])} steps, {n(e['blobs'])} blobs at
T = {e['end']:g}, {n(e['wall_s'])} s ({e['s_a_step']:.1f} s a step){shared_e}.

Two more continuations from the same checkpoint (T = 120) to T = 170 test what holds St
above its target: one at the case's own settings (`--set time.end=170`), one with the
wake cut twice as far behind (`--set time.end=170 --set flow.wake_length=24.0`); each
ran with one numba thread, the two side by side on the 2 cores. Read with
`vortexblob tool cylinder_shedding RUN --start S --periods P`:

{{continued_table}}

- The spacing and the step are not what holds St: at h = 0.05, dt = 0.05 the shedding
  settles by T = {np.ceil(h['window'][0]):g} to the same St ({h['strouhal']:.3f}), mean drag ({h['cd_mean']:.3f}) and lift swing ({h['cl_swing']:.2f}) as
  at h = 0.04, dt = 0.025. The coarse run's {d['strouhal']:.3f} over T = {round(d['window'][0]):g} to {round(d['window'][1]):g} was that of a lift
  still growing.
- The wake cut moves St: with the cut 12 D behind instead of 6 D, St falls to {k['strouhal']:.3f} and
  the lift swing to {k['cl_swing']:.2f} (lift peaks {', '.join(f'{p:.3f}' for p in k['peaks'])} from T = {k['peaks_from']:g} on, the
  half periods {round(k['half_periods'][0], 2):g} to {round(k['half_periods'][1], 2):g} after T = {k['half_from']:g} against {round(h['half_period'], 2):g} with the cut at 6 D); the mean drag
  does not move ({k['cd_mean']:.3f} against {h['cd_mean']:.3f}). Removing the wake's vortices 6 D behind acts on
  the body at once: one step after the restart the wall drag of the two runs differs by
  {pc(abs(change(k['first'][0], h['first'][0])), 1)} ({k['first'][0]:.4f} against {h['first'][0]:.4f}) and the impulse lift by {abs(k['first'][1] - h['first'][1]):.2f} ({k['first'][1]:.3f} against {h['first'][1]:.3f}).
- Both targets stay {reached(best)}: St {k['strouhal']:.3f} is {k['strouhal'] - TARGET_ST[0]:.3f} above {TARGET_ST[0]:.3f} (the edge of the
  target's band, not inside it) with the cut at 24, and no setting tried brings the mean
  drag above {best:.3f}. A cut farther still, from T = 0, is untested: it would cost well over
  the {n(k['blobs'])} blobs of the cut at 24 ({k['late_s_a_step']:.1f} s a step{' on one thread' if k.get('threads') == 1 else ''} here).

""".replace("{dropped_table}", dropped_table(d)).replace(
        "{continued_table}", continued_table(e, h, k))
    return text


pagekit.section("re100", "Re = 100, periodic shedding (`cases/cylinder_re100.toml`: h = 0.05, "
                "dt = 0.05, wake cut 12 behind the cylinder, far wake kept)", 80, measure,
                render, level=3, groups=GROUPS,
                records=("qu2013", "dropped_bitwise", "images", "before_images"),
                cost_s=40000)


if __name__ == "__main__":
    pagekit.main(sys.modules[__name__])
