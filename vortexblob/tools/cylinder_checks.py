"""The impulsively started cylinder's drag against the published curves, from the
forces.csv of runs of cases/cylinder_re550.toml (or cylinder_re3000.toml), held in the
stream or towed through fluid at rest.

    vortexblob tool cylinder_checks RUN_DIR [RUN_DIR ...]

For each run: the Reynolds number, blobs and wall time (summary.json), the minimum of cd
after T = 0.2 and where, the peak after it and where, cd(5), the relative RMS deviation
from the digitised KL95 curve at its points in 0.1 <= T <= min(7, the run's end), and the
largest deviation from the Collins-Dennis series over 0.1 <= T <= 0.45.
"""

import json
from pathlib import Path

import numpy as np

from .. import analytic, io
from ..bodies import settled
from . import parser, run_folder


def checks(run: Path) -> dict:
    info = json.loads((run / "run.json").read_text())["scene"]
    if (run / "summary.json").exists():
        summary = json.loads((run / "summary.json").read_text())
    else:  # a run still going (or stopped): its last output step
        last = io.read_csv(run / "diagnostics.csv")[-1]
        summary = {"n_blobs": int(last["n_blobs"]), "wall_seconds": float(last["wall_seconds"])}
    body = info["bodies"][0]
    # the free stream's speed, or a towed cylinder's in fluid at rest
    speed = float(np.hypot(*info["flow"]["freestream"])) or float(
        np.hypot(*body.get("motion", {}).get("velocity", (0.0, 0.0))))
    radius = body["radius"]
    reynolds = 2.0 * radius * speed / info["flow"]["viscosity"]
    rows = settled(io.read_csv(run / "forces.csv"), "0")
    T = np.array([float(r["t"]) for r in rows]) * speed / radius
    cd = np.array([float(r["cd"]) for r in rows])
    late = T >= 0.2
    i = np.flatnonzero(late)[np.argmin(cd[late])]
    after = T >= T[i]
    j = np.flatnonzero(after)[np.argmax(cd[after])]
    out = {"Re": reynolds, "spacing": info["discretization"]["spacing"],
           "dt": info["time"]["dt"], "blobs": summary["n_blobs"],
           "wall_s": summary["wall_seconds"], "min": cd[i], "T_min": T[i], "peak": cd[j],
           "T_peak": T[j], "cd_5": float(np.interp(5.0, T, cd)) if T[-1] >= 5 else None}
    early = (T >= 0.1 - 1e-9) & (T <= 0.45 + 1e-9)
    out["collins_dennis_max_dev"] = float(np.abs(
        cd[early] / analytic.collins_dennis_drag(reynolds, T[early]) - 1).max())
    reference = analytic.kl95_drag(reynolds)
    if reference is not None:
        kt, kc = reference
        keep = (kt >= 0.1) & (kt <= min(7.0, T[-1]))
        out["kl95_rms_dev"] = float(np.sqrt(np.mean((np.interp(kt[keep], T, cd) / kc[keep]
                                                      - 1.0) ** 2)))
    return out


def main(argv=None):
    command = parser("cylinder_checks", __doc__)
    command.add_argument("runs", nargs="+", type=Path, metavar="RUN_DIR")
    args = command.parse_args(argv)
    rows = [checks(run_folder(run, "forces.csv")) for run in args.runs]
    keys = list(rows[0])
    print("| " + " | ".join(keys) + " |")
    print("|" + "---|" * len(keys))
    for r in rows:
        print("| " + " | ".join("" if r[k] is None else f"{r[k]:.4g}" for k in keys) + " |")

