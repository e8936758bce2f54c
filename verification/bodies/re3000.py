"""The impulsively started cylinder at Re = 3000 to T = 7 against Koumoutsakos & Leonard
(1995) and the Collins-Dennis series (`vortexblob run cases/cylinder_re3000.toml`, then
`vortexblob tool cylinder_checks`).

    python -m verification.bodies.re3000 [--quick]
"""

import math
import sys
import tempfile
from pathlib import Path

from verification import bodykit, pagekit
from verification.bodies.re550 import case_run
from verification.bodykit import at, n, pc

GROUPS = {"images": "the case to T = 7 with the wall images"}
PEAK_TIMES = (3.7, 4.0, 4.5)
BLOB_TIMES = (0.5, 2.5, 5, 7)


def measure(quick):
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp) / "run"
        end = 0.5 if quick else 7.0
        g = case_run(folder, {"time.end": end}, "cylinder_re3000")
        g.update({
            "cd_at": dict(zip(map(str, PEAK_TIMES), bodykit.cd_at(folder, PEAK_TIMES))),
            "cd_end": bodykit.cd_at(folder, (5, 6, 7)),
            "kl95_rms_dev_5": bodykit.kl95_rms(folder, 3000, min(5.0, end)),
            "blobs_at": dict(zip(map(str, BLOB_TIMES), bodykit.along(folder, BLOB_TIMES))),
            "step_s_near": [6.5, float(bodykit.seconds_a_step(folder, 1, 50)[1])],
            "wall_gap": [3.7, end, bodykit.wall_gap(folder, 3.7, end)]})
    return {"images": g}


def reached(value, target, band) -> str:
    return "reached" if abs(value - target) <= band else "NOT reached"


def render(f):
    g = f["images"]["facts"]
    c = g["checks"]
    peaks = ", ".join(f"{v:.3f} at {'T = ' if i == 0 else ''}{float(t):.1f}"
                      for i, (t, v) in enumerate(g["cd_at"].items()))
    table = bodykit.table(["check", "target (the issue)", "measured"], [
        ("C_D against the Collins-Dennis series, 0.1 <= T <= 0.45", "within 5 %",
         f"largest deviation {pc(c['collins_dennis_max_dev'])}"),
        ("minimum C_D", "0.31 +- 0.03 near T = 0.6",
         f"{c['min']:.4f} at T = {c['T_min']:.3f}: {reached(c['min'], 0.31, 0.03)}"),
        ("peak C_D", "1.42 +- 0.07 near T = 3.7",
         f"{c['peak']:.3f} at T = {c['T_peak']:.3f} ({peaks}): {reached(c['peak'], 1.42, 0.07)}"),
        ("RMS deviation from KL95 at its points, 0.1 <= T <= 6 (the digitised curve ends at "
         "T = 6)", "", f"{pc(c['kl95_rms_dev'])} ({pc(g['kl95_rms_dev_5'])} to T = 5)"),
        ("C_D(5), C_D(6), C_D(7)", "", ", ".join(f"{v:.3f}" for v in g["cd_end"])),
        ("total circulation", "0 to 1e-10 of sum \\|Omega\\|",
         f"at most {g['circulation_max']:.1e} in diagnostics.csv; "
         f"{abs(g['circulation_end']) / g['abs_end']:.1e} of sum \\|Omega\\| = "
         f"{g['abs_end']:.2f} at T = {g['T_end']:g}")])
    blobs = list(g["blobs_at"].items())
    t = g["timers"]
    start, end, gap = g["wall_gap"]
    shared = g.get("shared")
    alone = (f", its first {n(shared['seconds'])} or so seconds (to about T = {shared['T']:g}) "
             "with the cores shared with the\ntest suite, the rest alone") if shared else ""
    return f"""`vortexblob run cases/cylinder_re3000.toml`, then `vortexblob tool cylinder_checks
RUN_DIR` (the run of the case as shipped to T = {g['T_end']:g} {at(f['images'])}, with the wall images):

{table}

The run: {n(g['steps'])} steps, {n(blobs[0][1])} blobs at T = {blobs[0][0]}, {', '.join(f'{n(v)} at T = {k}' for k, v in blobs[1:-1])},
{n(blobs[-1][1])} at T = {blobs[-1][0]}; {n(c['wall_s'])} s of wall time (velocity {n(t['velocity'])} s, walls {n(t['walls'])} s, pse {n(t['diffusion'])} s,
remesh {t['remesh']} s){alone}; {g['step_s_near'][1]:.1f} s a step near T = {g['step_s_near'][0]:g} (diagnostics.csv's `wall_seconds`).
The wall's estimate (pressure + shear) is within {math.ceil(1e4 * gap - 1e-9) / 100:.2f} % of the impulse's over
{start:g} <= T <= {end:g} ({pc(gap, 3)} at most).

![Re = 3000 drag](figures/cylinder_re3000_forces.png)
"""


pagekit.section("re3000", "Re = 3000 (`cases/cylinder_re3000.toml`: h = 0.00365, dt = 0.005)",
                50, measure, render, level=3, groups=GROUPS, cost_s=5700)


if __name__ == "__main__":
    pagekit.main(sys.modules[__name__])
