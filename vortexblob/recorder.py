"""A run's output folder: snapshots, diagnostics rows, checkpoints, run.json, summary.

The recorder writes what the simulation hands it and reads nothing of the simulation
but its public state (`blobs`, `time`, `step_count`, `state()` / `restore()`, the
diagnostics row and the summary). Every file goes through a temporary file and a rename.
"""

from __future__ import annotations

import json
import logging
import platform
import shutil
from pathlib import Path

import numpy as np

from . import diffusion
from . import io as vio
from .bodies import FORCE_COLUMNS, KINEMATICS_COLUMNS
from .schema import InputError

log = logging.getLogger(__name__)

#: The files and folders a run writes (and `--force` removes, nothing else).
OUTPUTS = ("summary.json", "diagnostics.csv", "particles.pvd", "particles", "checkpoint.npz",
           "run.json", "error.log", "vorticity.png", "history.png", "profile.png",
           "trajectories.png", "forces.csv", "forces.png", "kinematics.csv", "fields",
           "fields.pvd", "bodies.vtu", "bodies.pvd", "bodies", "vorticity.gif",
           "vorticity.mp4")


class OutputError(InputError):
    """An output folder or checkpoint that cannot be used as asked."""


def run_info(scene) -> dict:
    import numba

    from .version import __version__

    return {"scene": scene.to_dict(), "source": scene.source, "vortexblob": __version__,
            "numba": numba.__version__, "numpy": np.__version__, "python": platform.python_version(),
            "threads": numba.get_num_threads(),
            "seed": scene.diffusion.seed if diffusion.get(scene.scheme).seeded else None}


class Recorder:
    """Writes a run's folder: snapshots, diagnostics, checkpoints, summary and figures."""

    def __init__(self, sim, out: Path, resume: bool, force: bool):
        self.sim, self.out = sim, out
        self.rows, self.entries, self.field_entries, self.body_entries = [], [], [], []
        self.wall_before = 0.0
        self.resumed = False
        self.scene_key = json.dumps(sim.scene.to_dict(), sort_keys=True)
        prepare_folder(out, sim.scene, resume, force)
        if resume:
            self._resume()
        (out / "particles").mkdir(parents=True, exist_ok=True)
        if sim.scene.output.field_spacing > 0:
            (out / "fields").mkdir(exist_ok=True)
        if sim.bodies.shapes:
            from . import fields

            fields.write_bodies(out / "bodies.vtu", sim.bodies.shapes)
        vio.write_json(out / "run.json", run_info(sim.scene))

    def _resume(self):
        path = self.out / "checkpoint.npz"
        if not path.exists():
            raise OutputError(f"{path}: no checkpoint to resume from")
        try:
            state = vio.read_checkpoint(path)
            scene = str(state["scene"])
        except Exception as error:  # a truncated zip fails in several ways
            raise OutputError(f"{path}: corrupt or truncated checkpoint ({error}); run again "
                              "without --resume") from None
        if scene != self.scene_key:
            raise OutputError(f"{path}: the checkpoint belongs to another case or other "
                              "settings; resume with the same case file and --set values")
        try:
            self.sim.restore(state)
            self.rows = json.loads(str(state["rows"]))
            self.entries = [tuple(e) for e in json.loads(str(state["entries"]))]
            self.field_entries = [tuple(e) for e in
                                  json.loads(str(state.get("field_entries", "[]")))]
            self.body_entries = [tuple(e) for e in
                                 json.loads(str(state.get("body_entries", "[]")))]
            self.wall_before = float(state["wall"])
        except (KeyError, ValueError) as error:
            raise OutputError(f"{path}: incomplete checkpoint ({error})") from None
        self.resumed = True
        log.info("resumed from %s at step %d, t = %g", path, self.sim.step_count, self.sim.time)

    def snapshot(self, wall):
        sim = self.sim
        b = sim.blobs
        name = f"particles/step_{sim.step_count:06d}.vtu"
        u = sim.velocity()
        vio.write_vtu(self.out / name, b.positions, {
            "circulation": b.circulation, "core_radius": b.core_radius,
            "velocity": np.column_stack((u, np.zeros(len(b)))),
            "vorticity": sim.vorticity(b.positions)})
        self.entries = [e for e in self.entries if e[0] != sim.time] + [(sim.time, name)]
        vio.write_pvd(self.out / "particles.pvd", self.entries)
        self.rows.append(sim.diagnostics_row(wall, self.rows[-1] if self.rows else None))
        vio.write_csv(self.out / "diagnostics.csv", self.rows, sim.columns())
        if sim.bodies.force_rows:
            vio.write_csv(self.out / "forces.csv", sim.bodies.force_rows, FORCE_COLUMNS)
        if sim.bodies.kinematics_rows:
            vio.write_csv(self.out / "kinematics.csv", sim.bodies.kinematics_rows,
                          KINEMATICS_COLUMNS)
        if sim.bodies.moving:
            from . import fields

            outline = f"bodies/step_{sim.step_count:06d}.vtu"
            (self.out / "bodies").mkdir(exist_ok=True)
            fields.write_bodies(self.out / outline, sim.bodies.shapes)
            self.body_entries = [e for e in self.body_entries if e[0] != sim.time] + \
                [(sim.time, outline)]
            vio.write_pvd(self.out / "bodies.pvd", self.body_entries)
        if sim.scene.output.field_spacing > 0:
            from . import fields

            with sim.timers("fields"):
                field = f"fields/step_{sim.step_count:06d}.vtu"
                fields.write(self.out / field, *fields.evaluate(sim))
            self.field_entries = [e for e in self.field_entries if e[0] != sim.time] + \
                [(sim.time, field)]
            vio.write_pvd(self.out / "fields.pvd", self.field_entries)

    def checkpoint(self, wall):
        vio.write_checkpoint(self.out / "checkpoint.npz", **self.sim.state(),
                             scene=np.str_(self.scene_key), rows=np.str_(json.dumps(self.rows)),
                             entries=np.str_(json.dumps(self.entries)),
                             field_entries=np.str_(json.dumps(self.field_entries)),
                             body_entries=np.str_(json.dumps(self.body_entries)),
                             wall=np.float64(wall))

    def finish(self, summary):
        if self.sim.theory is not None:
            summary["theory"] = self.sim.theory.report(self.rows)
        vio.write_json(self.out / "summary.json", summary)
        from . import plotting

        plotting.run_figures(self.out)

    def failure(self, text: str):
        """Write error.log (a traceback) into the folder."""
        vio.write_text(self.out / "error.log", text)


def prepare_folder(out: Path, scene, resume: bool, force: bool):
    """Refuse to write over a folder that holds something other than a run of this case."""
    if resume or not out.exists():
        return
    if not out.is_dir():
        raise OutputError(f"{out} exists and is not a folder")
    if not any(out.iterdir()) or force:
        if force:
            _clear(out)
        return
    info = out / "run.json"
    try:
        same = json.loads(info.read_text())["scene"]["name"] == scene.name
    except (OSError, ValueError, KeyError, TypeError):
        same = False
    if not same:
        raise OutputError(f"{out} is not empty and holds no run of case {scene.name!r}; "
                          "choose another --out or pass --force")
    _clear(out)


def _clear(out: Path):
    """Remove the outputs of an earlier run (and nothing else)."""
    for name in OUTPUTS:
        path = out / name
        if path.is_dir():
            shutil.rmtree(path)
        elif path.exists():
            path.unlink()
