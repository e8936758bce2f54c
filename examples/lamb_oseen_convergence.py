"""A Lamb-Oseen vortex decaying from t = 1 to t = 1.5 at three blob spacings: the L2
error of the blob vorticity against the analytic decay, and the observed order of
convergence between each pair of spacings.

    python examples/lamb_oseen_convergence.py
"""

import math
from pathlib import Path

import vortexblob as vb

CASE = Path(__file__).resolve().parents[1] / "cases" / "lamb_oseen.toml"

errors = []
for spacing in (0.04, 0.03, 0.02):
    # Any key of the case file can be changed, as `vortexblob run --set` does.
    scene = vb.load_case(CASE, overrides={"discretization.spacing": spacing,
                                         "time.end": 1.5})
    summary = vb.Simulation(scene).run(out=None)  # out=None: nothing written
    errors.append((spacing, summary["error"]["l2"]))
    print(f"h = {spacing:.3f}: L2 error {summary['error']['l2']:.3e}, "
          f"{summary['n_blobs']} blobs, {summary['wall_seconds']:.1f} s")

for (h1, e1), (h2, e2) in zip(errors, errors[1:]):
    print(f"order between h = {h1:g} and {h2:g}: {math.log(e1 / e2) / math.log(h1 / h2):.2f}")
