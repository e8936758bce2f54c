"""Error, invariant drift and wall time of cases/lamb_oseen.toml over (spacing, overlap, dt).

    python scripts/lamb_oseen_table.py [--quick] [--out FILE.md]

Each point is one run of the shipped case with `--set` style overrides; the table is
printed as Markdown (and written to --out).
"""

from __future__ import annotations

import argparse
import itertools
import logging
import time
from pathlib import Path

import vortexblob as vb

CASE = Path(__file__).resolve().parents[1] / "cases" / "lamb_oseen.toml"


def measure(overrides):
    scene = vb.load_case(CASE, overrides)
    t0 = time.perf_counter()
    sim = vb.Simulation(scene)
    summary = sim.run()
    inv = summary["invariants"]
    return {"n_blobs": summary["n_blobs"], "l2": summary["error"]["l2"],
            "linf": summary["error"]["linf"],
            "circulation": inv["circulation"]["final"] / inv["circulation"]["initial"] - 1.0,
            "angular_growth": inv["angular_impulse"]["growth_relative_error"],
            "rotation": summary["advection"]["rotation_per_step"],
            "wall": time.perf_counter() - t0}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="coarse spacings only")
    parser.add_argument("--out", type=Path)
    parser.add_argument("--remesh", type=int, default=5, help="remesh.every (0: never)")
    args = parser.parse_args()
    logging.basicConfig(level=logging.WARNING)
    spacings = (0.04, 0.028) if args.quick else (0.04, 0.028, 0.02)
    lines = ["| spacing | overlap | dt | rotation/step | n_blobs | L2 error | Linf error | "
             "circulation drift | angular impulse growth error | wall s |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for h, overlap, dt in itertools.product(spacings, (1.0, 1.5), (0.04, 0.02, 0.01)):
        m = measure({"discretization.spacing": h, "discretization.overlap": overlap,
                     "time.dt": dt, "remesh.every": args.remesh})
        lines.append(f"| {h} | {overlap} | {dt} | {m['rotation']:.3f} | {m['n_blobs']} | "
                     f"{m['l2']:.2e} | {m['linf']:.2e} | {m['circulation']:+.1e} | "
                     f"{m['angular_growth']:.1e} | {m['wall']:.1f} |")
        print(lines[-1], flush=True)
    if args.out:
        args.out.write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
