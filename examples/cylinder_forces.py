"""Run the shipped Re = 550 cylinder for a short time at a coarse spacing, read its
forces.csv back, and plot the drag against the early-time series of Collins & Dennis
(1973) that the package ships (`vortexblob.analytic.collins_dennis_drag`).

    python examples/cylinder_forces.py [OUT_DIR]
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import vortexblob as vb  # noqa: E402
from vortexblob import analytic, io  # noqa: E402

out = Path(sys.argv[1] if len(sys.argv) > 1 else "runs/cylinder_forces")
case = Path(__file__).resolve().parents[1] / "cases" / "cylinder_re550.toml"

# Twice the shipped spacing and to T = 0.6: about half a minute on two cores.
vb.run_case(case, out=out, overrides={"discretization.spacing": 0.02, "time.dt": 0.02,
                                      "time.end": 0.6})

# forces.csv: one row per step (docs/design.md section 5.4); the first row is the
# impulsive start's and is left out, as the package's own figures do.
rows = [r for r in io.read_csv(out / "forces.csv") if r["source"] == "impulse"][1:]
T = np.array([float(r["t"]) for r in rows])  # T = t U / R with U = R = 1
cd = np.array([float(r["cd"]) for r in rows])
series = analytic.collins_dennis_drag(550.0, T)

fig, ax = plt.subplots(figsize=(6, 4))
ax.plot(T, cd, "C0-", label="vortexblob, h = 0.02")
ax.plot(T, series, "k--", label="Collins & Dennis (1973) series")
ax.set_xlabel("T = t U / R")
ax.set_ylabel("C_D")
ax.set_ylim(0, 3)
ax.legend()
fig.tight_layout()
fig.savefig(out / "drag_early.png", dpi=110)
late = T >= 0.3
print(f"C_D against the series over 0.3 <= T <= 0.6: largest relative difference "
      f"{np.abs(cd[late] / series[late] - 1).max():.1%}")
print(f"wrote {out / 'drag_early.png'}")
