"""Continue a body run from its checkpoint with other settings (a finer spacing, a smaller
time step, a later end): the blobs of the checkpoint, remeshed (M4') onto the new lattice,
start a new run at the checkpoint's time.

    python scripts/cylinder_continue.py RUN_DIR OUT_DIR [--set key=value ...]

The new run's case is RUN_DIR's (run.json) with time.start = the checkpoint's time and the
--set values; it writes OUT_DIR like `vortexblob run`. A wake cut's removed circulation and
impulse carry over, and its far wake (onto the new lattice of 8 spacings where the spacing
changes). Its first steps carry the change
of settings: read its forces after a transient (a shedding period or two).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from vortexblob import Simulation, io, remesh, scene as sc
from vortexblob.blobs import Blobs


def continued(run: Path, overrides: dict):
    state = io.read_checkpoint(run / "checkpoint.npz")
    data = json.loads((run / "run.json").read_text())["scene"]
    data = sc.apply_overrides(data, {"time.start": float(state["time"]), **overrides},
                              str(run / "run.json"))
    scene = sc.from_dict(data, str(run / "run.json"))
    d = scene.discretization
    positions, circulation = remesh.remesh(state["positions"], state["circulation"],
                                           d.spacing, d.threshold, "m4p")
    sim = Simulation(scene, Blobs.on_lattice(positions, circulation, d.core_radius, d.spacing))
    cut = json.loads(str(state.get("wake_cut", "null")))
    if cut and sim.cut is not None:  # the removed blobs' circulation and impulse go on
        sim.cut.restore(cut, state)
        sim.last_impulse = sim.last_impulse + sim.cut.impulse
        sim.reference.invariants["circulation"] += sim.cut.circulation
    return sim


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run", type=Path)
    parser.add_argument("out", type=Path)
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    args = parser.parse_args(argv)
    overrides = dict(item.split("=", 1) for item in args.set)
    sim = continued(args.run, {k: sc.parse_value(v) for k, v in overrides.items()})
    summary = sim.run(out=args.out, progress=True, force=True)
    print(f"{summary['steps']} steps, {summary['n_blobs']} blobs, "
          f"{summary['wall_seconds']:.1f} s: {args.out}")


if __name__ == "__main__":
    main()
