"""Where the two drag estimates of a body run part: the impulse drag -d/dt sum Omega y of
steps continued from a run's checkpoint, split by the stages of the step that move the
impulse, beside the wall's pressure and friction drags of the same steps.

    vortexblob tool cylinder_force_budget RUN_DIR [--steps N] [--set key=value ...]

Each stage of `Simulation.advance` that changes the blobs is wrapped to record how it moves
sum Omega y (one body, a free stream along x; drag coefficients as forces.csv's): the
Runge-Kutta step split into its advection (sum Omega_0 dy) and diffusion (sum y_0 dOmega)
parts, the reflection of blobs out of the body, the remesh, the lattice nodes inside the
body moved out, the emission of the wall's sheet onto the fluid nodes, and the wake cut
(the far wake's impulse with it). The stage contributions sum to the impulse drag of each
step (printed as a check). The wall's pressure drag is the sheet's moment at the wall,
-sum y_mid gamma L / dt, exactly; the emission's contribution exceeds it by the sheet's
spread into the fluid over the step, the viscous part the wall's friction drag
nu sum omega t L estimates from the wall vorticity.
"""

from __future__ import annotations

import json
from collections import defaultdict
from pathlib import Path

import numpy as np

from .. import io
from ..schema import InputError
from . import overrides, parser, run_folder
from .cylinder_continue import continued

STAGES = ("advection", "diffusion", "rk cross term", "reflection", "remesh",
          "nodes moved out of the body", "emission", "wake cut")


def moment(positions, circulation) -> float:
    """sum Omega y: the x part of the impulse (sum Omega y, -sum Omega x)."""
    return float(np.dot(circulation, positions[:, 1]))


def instrument(sim, record):
    """Wrap the stages of `sim`'s steps so that each adds its change of sum Omega y to
    `record` (a dict of lists, one entry per call)."""
    integrator, walls, cut = sim.integrator, sim.bodies.wall, sim.bodies.cut
    reflect_blobs, onto_fluid_nodes, shed = walls.reflect, walls.onto_fluid_nodes, walls.shed
    remesh_blobs = sim.remesh
    cut_apply = None if cut is None else cut.apply

    def rk(f, state, t, dt):
        out = integrator(f, state, t, dt)
        (y0, g0), (y1, g1) = (state[0][:, 1], state[1]), (out[0][:, 1], out[1])
        record["advection"].append(float(np.dot(g0, y1 - y0)))
        record["diffusion"].append(float(np.dot(y0, g1 - g0)))
        record["rk cross term"].append(float(np.dot(y1 - y0, g1 - g0)))
        return out

    def reflect(positions):
        out = reflect_blobs(positions)
        record["reflection"].append(float(np.dot(sim.blobs.circulation,
                                                 out[:, 1] - positions[:, 1])))
        return out

    def pair(name, method):
        def wrapped(positions, circulation, *args):
            p, c = method(positions, circulation, *args)
            record[name].append(moment(p, c) - moment(positions, circulation))
            return p, c
        return wrapped

    def remesh():
        before = moment(sim.blobs.positions, sim.blobs.circulation)
        remesh_blobs()
        record["remesh"].append(moment(sim.blobs.positions, sim.blobs.circulation) - before)

    def apply(positions, circulation, dt, t, moved=None):
        before = moment(positions, circulation) + cut.impulse[0]
        p, c = cut_apply(positions, circulation, dt, t, moved)
        record["wake cut"].append(moment(p, c) + cut.impulse[0] - before)
        return p, c

    sim.integrator = rk
    walls.reflect = reflect
    walls.onto_fluid_nodes = pair("nodes moved out of the body", onto_fluid_nodes)
    walls.shed = pair("emission", shed)
    sim.remesh = remesh
    if cut is not None:
        cut.apply = apply


def budget(run: Path, steps: int, settings: dict) -> dict:
    """The mean drag contributions of each stage over `steps` steps continued from RUN_DIR's
    checkpoint with `settings`, beside forces.csv's drags of the same steps."""
    run = run_folder(run, "checkpoint.npz")
    if "time.end" not in settings:  # the steps asked for, wherever the run ended
        t = float(io.read_checkpoint(run / "checkpoint.npz")["time"])
        dt = settings.get("time.dt") or json.loads((run / "run.json").read_text())[
            "scene"]["time"]["dt"]
        settings = {**settings, "time.end": t + (steps + 2) * float(dt)}
    sim = continued(run, settings)
    if len(sim.bodies.shapes) != 1:
        raise InputError(f"{run}: the budget is for a run with one body")
    sim.advance()  # the continuation's first step (its remesh onto the lattice) left out
    record = defaultdict(list)
    instrument(sim, record)
    first = len(sim.forces)
    scale = sim.bodies.forces.dynamic * sim.bodies.forces.lengths[0]
    drag = defaultdict(float)
    for _ in range(steps):
        mark = {k: len(v) for k, v in record.items()}
        t0 = sim.time
        sim.advance()
        dt = sim.time - t0
        for name in STAGES:
            drag[name] -= sum(record[name][mark.get(name, 0):]) / (dt * scale * steps)
    rows = sim.forces[first:]
    drag["impulse drag (forces.csv cd)"] = float(np.mean([r["cd"] for r in rows]))
    drag["wall pressure drag"] = float(np.mean([r["cd_pressure"] for r in rows]))
    drag["wall friction drag"] = float(np.mean([r["cd_friction"] for r in rows]))
    drag["t"] = (rows[0]["t"], rows[-1]["t"])
    return drag


def main(argv=None):
    command = parser("cylinder_force_budget", __doc__)
    command.add_argument("run", type=Path, metavar="RUN_DIR")
    command.add_argument("--steps", type=int, default=10)
    command.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    args = command.parse_args(argv)
    drag = budget(args.run, args.steps, overrides(args.set))
    t0, t1 = drag.pop("t")
    print(f"{args.run}: {args.steps} steps, T = {t0:.3f} to {t1:.3f}; mean drag "
          "contributions (C_D)")
    print("| stage | C_D |\n|---|---|")
    total = 0.0
    for name in STAGES:
        total += drag[name]
        print(f"| {name} | {drag[name]:+.4f} |")
    print(f"| sum of the stages | {total:+.4f} |")
    for name in ("impulse drag (forces.csv cd)", "wall pressure drag", "wall friction drag"):
        print(f"| {name} | {drag[name]:+.4f} |")
    spread = drag["emission"] - drag["wall pressure drag"]
    viscous = spread + drag["diffusion"]
    print(f"| emission beyond the wall's pressure drag (the sheet's spread) | {spread:+.4f} |")
    print(f"| viscous part of the impulse drag (spread + diffusion) | {viscous:+.4f} |")

