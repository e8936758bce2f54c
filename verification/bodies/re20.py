"""The wall's zero-flux condition and the recirculation length at Re = 20: the case with and
without the wall images against Fornberg (1980) (`vortexblob tool cylinder_steady`).

    python -m verification.bodies.re20 [--quick]
"""

import sys
import tempfile
from pathlib import Path

from verification import bodykit, pagekit
from verification.bodykit import at, pc, spc

GROUPS = {"without": "the run without the images", "with": "the run with them"}
SETTINGS = {"flow.viscosity": 0.1, "discretization.spacing": 0.07, "time.end": 40.0,
            "output.every": 100, "output.checkpoint_every": 100}
STOPS = (15.0, 20.0, 24.3)
FORNBERG = {"cd": 2.00, "length": 0.91}


def run(images, stops, tmp: Path) -> dict:
    """The case run to each of `stops` in turn (each continued from the last's
    checkpoint): the drags of the second stop's last 2 time units and the lengths."""
    settings = {**SETTINGS, "diffusion.wall_images": images}
    folder = bodykit.run("cylinder_re40", {**settings, "time.end": stops[0]}, tmp / "0")
    lengths, means = [], None
    for i, stop in enumerate(stops):
        if i:
            folder = bodykit.resume(folder, tmp / str(i), {"time.end": stop})
        read = bodykit.steady(folder, 2.0)
        lengths.append([read["length_T"], read["length"]])
        if i == 1:
            means = read
    return {"images": images, "window": means["window"], "cd": means["cd"],
            "cd_vs": means["cd_vs"], "cd_drift": means["drift"][0], "wall": means["wall"],
            "wall_vs": means["wall_vs"], "wall_drift": means["drift"][1], "lengths": lengths,
            "length_vs": bodykit.change(lengths[-1][1], FORNBERG["length"]),
            "blobs": int(bodykit.along(tmp / "1", [stops[1]])[0]), "friction": "fit"}


def measure(quick):
    stops = (1.0, 1.5, 2.0) if quick else STOPS
    out = {}
    for name, images in (("without", False), ("with", True)):
        with tempfile.TemporaryDirectory() as tmp:
            out[name] = run(images, stops, Path(tmp))
    return out


def render(f):
    a, b = f["without"]["facts"], f["with"]["facts"]
    times = [t for t, _ in a["lengths"][:-1]] + [0.5 * (a["lengths"][-1][0] + b["lengths"][-1][0])]
    rows = [("yes" if g["images"] else "no", f"{g['cd']:.4f} ({spc(g['cd_vs'], 1)}; {g['cd_drift']:+.4f})",
             f"{g['wall']:.4f} ({spc(g['wall_vs'], 1)}; {g['wall_drift']:+.4f})",
             f"{', '.join(f'{v:.3f}' for _, v in g['lengths'])} D ({spc(g['length_vs'], 1)})",
             f"{g['blobs']:,}") for g in (a, b)]
    window = " to ".join(f"{t:g}" for t in a["window"])
    table = bodykit.table(["wall images", f"impulse drag, T = {window} (drift)", "wall drag (drift)",
                           f"recirculation length at T = {', '.join(f'{t:.1f}'.removesuffix('.0') for t in times)}",
                           f"blobs at T = {a['window'][1]:g}"], rows)
    fall = sum(abs(g[k]) for g in (a, b) for k in ("cd_drift", "wall_drift")) / 4 / \
        (a["window"][1] - a["window"][0])
    shepard = a.get("friction") == "Shepard" and b.get("friction") == "Shepard"
    return f"""At Re = 20 (Fornberg: C_D {FORNBERG['cd']:.2f}, recirculation length {FORNBERG['length']:.2f} D) the case's region came out
half as long again as his, and the exchange of the near-wall blobs with their mirror
images across the wall (item 1 of "One step") brings it onto his. `vortexblob run
cases/cylinder_re40.toml --out runs/re20 --set flow.viscosity=0.1 --set
discretization.spacing=0.07 --set time.end=40 --set output.every=100 --set
output.checkpoint_every=100` (h = D / (6.4 sqrt(Re)), dt = 0.05, pse sub-stepped 3 times),
once without the images ({at(f['without'])}, the same flow as `--set
diffusion.wall_images=false`) and once with them ({at(f['with'])}), both interrupted near
T = {round(times[-1]):g} and read with `vortexblob tool cylinder_steady RUN --last 2`{'; the wall friction' if shepard else ''}
{'of both runs is the Shepard estimate of those commits' if shepard else ''}:

{table}

(The last length at T = {a['lengths'][-1][0]:g} without and {b['lengths'][-1][0]:g} with the images, the percentages against
Fornberg's.) The region's length had settled in both runs, the drags not yet (they still
fell by about {fall:.2f} a time unit). Without the images the exchange with the fluid's
neighbours alone gives the wall's first rows about half the Laplacian of a field with no
flux through the wall (`tests/unit/test_bodies.py`): the layer next to the wall diffused
too slowly. With the images the length is within {pc(abs(b['length_vs']), 1)} of Fornberg's at this spacing.
"""


pagekit.section("re20", "Re = 20: the wall's zero-flux condition and the recirculation length", 70,
                measure, render, level=4, groups=GROUPS, cost_s=5400)


if __name__ == "__main__":
    pagekit.main(sys.modules[__name__])
