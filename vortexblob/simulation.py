"""The time loop: steps, output cadence, stability checks and timers."""

from __future__ import annotations

import json
import logging
import math
import platform
import shutil
import time as _time
from collections import defaultdict
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from . import analytic, biot_savart, diagnostics, diffusion, initial, integrators
from . import io as vio
from . import kernels, operators, remesh
from .scene import SceneError

log = logging.getLogger(__name__)

#: Local rotation per step, dt max|omega| / 2, beyond which the advection loses accuracy.
ROTATION_WARNING = 0.15
#: Steps up to this fraction of the stability limit are taken as they are ...
DIFFUSION_SAFETY = 0.9
#: ... and beyond it, sub-steps are sized to this fraction, where every integrator still
#: damps the fastest modes (rk2's amplification 1 - z + z^2 / 2 is 1 at the limit z = 2).
SUBSTEP_TARGET = 0.5
#: A circulation growing beyond this many times the initial largest one is a blow-up.
BLOWUP_FACTOR = 10.0
#: Total circulation drifting by more than this fraction of sum |Omega| is a failure.
CIRCULATION_DRIFT_LIMIT = diffusion.CIRCULATION_DRIFT_BOUND
#: A blob farther from the reference point than this many initial extents ran away.
RUNAWAY_FACTOR = 1e3
#: More steps, or sub-steps per step, than this are refused as a mistake of input.
MAX_STEPS = 100_000_000
MAX_SUBSTEPS = 100_000


class NumericalFailure(RuntimeError):
    """The numerics failed or would fail (NaN, blow-up, a refused setting)."""

    def __init__(self, message, step=None, time=None):
        where = "" if step is None else f"step {step}, t = {time:.6g}: "
        super().__init__(where + message)
        self.step, self.time = step, time


class Timers(defaultdict):
    def __init__(self):
        super().__init__(float)

    @contextmanager
    def __call__(self, name):
        t0 = _time.perf_counter()
        try:
            yield
        finally:
            self[name] += _time.perf_counter() - t0


class Simulation:
    """Blobs advected by their Biot-Savart velocity (Eq. 40) and diffused by a scheme.

    Only what the scene names is composed: the free stream when it is non-zero, a
    diffusion step when the viscosity is, an analytic comparison where one exists.
    """

    def __init__(self, scene, blobs=None):
        self.scene = scene
        self.blobs = initial.make_blobs(scene) if blobs is None else blobs
        self.kernel = kernels.get(scene.discretization.kernel)
        self.integrator = integrators.get(scene.time.integrator)
        self.scheme = diffusion.get(scene.scheme)(scene)
        self.solution = analytic.solution(scene)
        self.theory = analytic.theory(scene)
        self.freestream = np.asarray(scene.flow.freestream, float) if scene.flow.has_freestream \
            else None
        self.step_count = 0
        self.time = scene.time.start
        self.timers = Timers()
        t = scene.time
        steps = (t.end - t.start) / t.dt
        if not steps <= MAX_STEPS:
            raise SceneError(scene.source, "time", "dt", f"(end - start) / dt = {steps:.3g} steps "
                             f"is more than {MAX_STEPS:.0e}; use a larger dt")
        self.n_steps = max(1, int(math.ceil(steps - 1e-9)))
        self.substeps, self.diffusion_number, self.diffusion_limit = self._plan_diffusion()
        refusal = self.scheme.refusal(self.blobs, t.end - t.start)
        if refusal:
            raise NumericalFailure(refusal)
        self.origin = diagnostics.reference_point(self.blobs)
        self.initial_invariants = diagnostics.invariants(self.blobs, self.origin)
        self.scales = diagnostics.invariant_scales(self.blobs, self.origin)
        self.max_circulation = float(np.abs(self.blobs.circulation).max(initial=0.0))
        self.rotation_per_step = self._check_rotation()
        extent = float(np.sqrt(((self.blobs.positions - self.origin) ** 2).sum(axis=1).max(
            initial=0.0)))
        self.runaway_radius = RUNAWAY_FACTOR * max(extent, scene.discretization.core_radius)

    def _swept(self, t):
        """How far the free stream has carried the blobs by time t."""
        if self.freestream is None:
            return 0.0
        return float(np.hypot(*self.freestream)) * (t - self.scene.time.start)

    # ---- physics --------------------------------------------------------------

    def velocity(self, points=None):
        """(M, 2) velocity at `points` (None: at the blobs), free stream included."""
        b = self.blobs
        v = self.scene.velocity
        u = biot_savart.velocity(b.positions, b.circulation, b.core_radius, points,
                                 method=v.method, tolerance=v.tolerance, precision=v.precision)
        return u if self.freestream is None else u + self.freestream

    def vorticity(self, points):
        """(M,) blob vorticity sum_j w(x - x_j) Omega_j (Eq. 44) at (M, 2) points."""
        b = self.blobs
        value, _ = operators.blob_field(np.asarray(points, float), b.positions, b.circulation,
                                        b.core_radius, self.kernel,
                                        self.scene.discretization.cutoff)
        return value

    def _rates(self, state, t):
        positions, circulation, core2 = state
        for name, values in zip(("positions", "circulation", "core radius"), state):
            if not np.isfinite(values).all():
                raise NumericalFailure(f"non-finite {name} inside the step: the run blew up",
                                       self.step_count + 1, t)
        core_radius = np.sqrt(core2)
        with self.timers("velocity"):
            v = self.scene.velocity
            u = biot_savart.velocity(positions, circulation, core_radius, method=v.method,
                                     tolerance=v.tolerance, precision=v.precision)
            if self.freestream is not None:
                u += self.freestream
        with self.timers("diffusion"):
            dcirc, dcore = self.scheme.rates(positions, circulation, core_radius,
                                             self.blobs.area)
        return u, dcirc, dcore

    # ---- checks ---------------------------------------------------------------

    def _plan_diffusion(self):
        """(substeps, nu dt / h^2, limit): sub-step the whole step beyond the limit."""
        s = self.scene
        number = s.viscosity * s.time.dt / s.discretization.spacing ** 2
        limit = self.scheme.diffusion_limit(self.integrator)
        if number <= DIFFUSION_SAFETY * limit:
            return 1, number, limit
        if not s.diffusion.substep:
            raise NumericalFailure(
                f"diffusion number nu dt / h^2 = {number:.4g} exceeds the stability limit "
                f"{limit:.4g} of scheme {s.scheme!r} with {s.time.integrator} at overlap "
                f"{s.discretization.overlap:g}; lower time.dt or set diffusion.substep = true")
        n = math.ceil(number / (SUBSTEP_TARGET * limit))
        if n > MAX_SUBSTEPS:
            raise NumericalFailure(
                f"diffusion number nu dt / h^2 = {number:.4g} is {number / limit:.3g} times the "
                f"stability limit {limit:.4g} of scheme {s.scheme!r}: that needs {n:.3g} "
                "sub-steps per step; lower time.dt or coarsen the spacing")
        log.info("diffusion number %.4g exceeds %.4g x the limit %.4g of %s: %d sub-steps per "
                 "step", number, DIFFUSION_SAFETY, limit, s.scheme, n)
        return n, number, limit

    def _check_rotation(self):
        if len(self.blobs) == 0:
            return 0.0
        omega = np.abs(self.vorticity(self.blobs.positions)).max()
        rotation = self.scene.time.dt / self.substeps * omega / 2.0
        if rotation > ROTATION_WARNING:
            log.warning("local rotation per step dt max|omega| / 2 = %.3g rad exceeds %.2g: the "
                        "advection loses accuracy (blobs spiral outward); lower time.dt",
                        rotation, ROTATION_WARNING)
        return float(rotation)

    def _check_state(self):
        b = self.blobs
        for name in ("positions", "circulation", "core_radius"):
            if not np.all(np.isfinite(getattr(b, name))):
                raise NumericalFailure(f"non-finite {name}: the run blew up", self.step_count,
                                       self.time)
        total = float(b.circulation.sum())
        drift = abs(total - self.initial_invariants["circulation"]) / self.scales["circulation"]
        if drift > CIRCULATION_DRIFT_LIMIT:
            raise NumericalFailure(
                f"total circulation drifted by {drift:.3g} of sum |Omega| (bound "
                f"{CIRCULATION_DRIFT_LIMIT:g}): the blob set is too disordered for the diffusion "
                "scheme; remesh more often (remesh.every) or lower time.dt", self.step_count,
                self.time)
        if len(b):
            far = float(np.sqrt(((b.positions - self.origin) ** 2).sum(axis=1).max()))
            if far > self.runaway_radius + self._swept(self.time):
                raise NumericalFailure(
                    f"a blob ran away to distance {far:.3g} from the vortex centre (initial "
                    f"extent {self.runaway_radius / RUNAWAY_FACTOR:.3g}): lower time.dt",
                    self.step_count, self.time)
        biggest = float(np.abs(b.circulation).max(initial=0.0))
        if biggest > BLOWUP_FACTOR * self.max_circulation:
            raise NumericalFailure(
                f"largest circulation grew from {self.max_circulation:.3g} to {biggest:.3g}: "
                f"unstable (diffusion number {self.diffusion_number:.3g}, limit "
                f"{self.diffusion_limit:.3g})", self.step_count, self.time)

    # ---- stepping -------------------------------------------------------------

    def time_at(self, step):
        t = self.scene.time
        return t.end if step >= self.n_steps else t.start + step * t.dt

    def advance(self):
        """One step of time.dt (the last one ends exactly at time.end)."""
        t0 = self.time
        t1 = self.time_at(self.step_count + 1)
        h = (t1 - t0) / self.substeps
        b = self.blobs
        state = (b.positions, b.circulation, b.core_radius ** 2)
        for k in range(self.substeps):
            state = self.integrator(self._rates, state, t0 + k * h, h)
        b.positions, b.circulation, b.core_radius = state[0], state[1], np.sqrt(state[2])
        b.positions = self.scheme.after_step(b.positions, t1 - t0)
        self.step_count += 1
        self.time = t1
        self._check_state()
        every = self.scene.remesh.every
        if every and self.step_count % every == 0 and self.step_count < self.n_steps:
            with self.timers("remesh"):
                self.remesh()

    def remesh(self):
        """Carry the circulations back onto the lattice (M4'), dropping negligible blobs."""
        d = self.scene.discretization
        b = self.blobs
        positions, circulation = remesh.remesh(b.positions, b.circulation, d.spacing,
                                               d.threshold)
        n = circulation.size
        self.blobs = initial.Blobs(positions, circulation, np.full(n, float(b.core_radius.max())),
                                   np.full(n, d.spacing ** 2))

    # ---- diagnostics ----------------------------------------------------------

    def errors(self) -> dict:
        """Relative L2 / Linf error of the blob field on the probe grid and the particle
        L2 error, against the analytic vorticity (None where there is none)."""
        if self.solution is None:
            return {"l2": None, "linf": None, "particle_l2": None}
        grid = diagnostics.probe_grid(self.solution.center(self.time),
                                      self.solution.core_radius(self.time))
        out = diagnostics.relative_errors(self.vorticity(grid),
                                          self.solution.vorticity(grid, self.time))
        b = self.blobs
        particle = diagnostics.relative_errors(b.vorticity,
                                               self.solution.vorticity(b.positions, self.time))
        out["particle_l2"] = particle["l2"]
        return out

    def diagnostics_row(self, wall, previous=None):
        """One row of diagnostics.csv; `previous` is the row before (for unwrapped angles)."""
        row = {"t": self.time, "step": self.step_count, "n_blobs": len(self.blobs)}
        row.update(diagnostics.invariants(self.blobs, self.origin))
        e = self.errors()
        row["error_l2"], row["error_linf"] = e["l2"], e["linf"]
        row["wall_seconds"] = wall
        if self.theory is not None:
            value, centroids = self.theory.observe(self, previous)
            row[self.theory.column] = value
            for k, c in enumerate(centroids, start=1):
                row[f"vortex{k}_x"], row[f"vortex{k}_y"] = float(c[0]), float(c[1])
        return row

    def columns(self):
        if self.theory is None:
            return vio.DIAGNOSTIC_COLUMNS
        count = 1 if isinstance(self.theory, analytic.EllipseRotation) else 2
        extra = [self.theory.column]
        for k in range(1, count + 1):
            extra += [f"vortex{k}_x", f"vortex{k}_y"]
        return vio.DIAGNOSTIC_COLUMNS + tuple(extra)

    def invariant_report(self) -> dict:
        s = self.scene
        final = diagnostics.invariants(self.blobs, self.origin)
        expected = diagnostics.expected_invariants(self.initial_invariants, s.viscosity,
                                                   s.flow.freestream, self.time - s.time.start)
        report = diagnostics.invariant_report(self.initial_invariants, final, expected,
                                              self.scales)
        a = report["angular_impulse"]
        a["growth"] = a["final"] - a["initial"]
        a["expected_growth"] = a["expected"] - a["initial"]
        if a["expected_growth"] != 0.0:
            a["growth_relative_error"] = abs(a["growth"] / a["expected_growth"] - 1.0)
        return report

    # ---- the run --------------------------------------------------------------

    def run(self, out=None, progress=False, resume=False, force=False):
        """Step to time.end; with `out`, write the outputs of DESIGN.md section 4."""
        recorder = None if out is None else Recorder(self, Path(out), resume, force)
        wall0 = _time.perf_counter() - (recorder.wall_before if recorder else 0.0)
        if recorder and not recorder.resumed:
            recorder.snapshot(0.0)
        bar = _progress(self.n_steps, self.step_count, progress)
        try:
            while self.step_count < self.n_steps:
                self.advance()
                bar.update(1)
                if recorder:
                    wall = _time.perf_counter() - wall0
                    last = self.step_count == self.n_steps
                    if last or self.step_count % self.scene.output.every == 0:
                        recorder.snapshot(wall)
                    if last or self.step_count % self.scene.output.checkpoint_every == 0:
                        recorder.checkpoint(wall)
        except KeyboardInterrupt:
            if recorder:
                recorder.checkpoint(_time.perf_counter() - wall0)
            raise
        finally:
            bar.close()
        wall = _time.perf_counter() - wall0
        summary = self.summary(wall)
        if recorder:
            recorder.finish(summary)
        return summary

    def summary(self, wall) -> dict:
        s = self.scene
        return {
            "scene": s.name,
            "time": {"start": s.time.start, "end": s.time.end},
            "steps": self.step_count,
            "n_blobs": len(self.blobs),
            "wall_seconds": wall,
            "error": self.errors(),
            "invariants": self.invariant_report(),
            "reference_point": [float(c) for c in self.origin],
            "diffusion": {"scheme": s.scheme, "diffusion_number": self.diffusion_number,
                          "limit": self.diffusion_limit, "substeps": self.substeps},
            "advection": {"rotation_per_step": self.rotation_per_step,
                          "warning_above": ROTATION_WARNING},
            "timers": dict(self.timers),
        }

    def state(self) -> dict:
        b = self.blobs
        return {"positions": b.positions, "circulation": b.circulation,
                "core_radius": b.core_radius, "area": b.area,
                "step": np.int64(self.step_count), "time": np.float64(self.time),
                "rng": np.str_(json.dumps(getattr(self.scheme, "rng", None) and
                                          self.scheme.rng.bit_generator.state)),
                "origin": self.origin, "initial_invariants": np.str_(json.dumps(
                    self.initial_invariants)), "scales": np.str_(json.dumps(self.scales))}

    def restore(self, state: dict):
        self.blobs = initial.Blobs(state["positions"].copy(), state["circulation"].copy(),
                                   state["core_radius"].copy(), state["area"].copy())
        self.step_count = int(state["step"])
        self.time = float(state["time"])
        self.origin = state["origin"].copy()
        rng = json.loads(str(state["rng"]))
        if rng is not None:
            self.scheme.rng.bit_generator.state = rng
        self.initial_invariants = json.loads(str(state["initial_invariants"]))
        self.scales = json.loads(str(state["scales"]))


def _progress(total, done, enabled):
    from tqdm import tqdm

    return tqdm(total=total, initial=done, disable=not enabled, unit="step", leave=False)


def run_info(scene) -> dict:
    import numba

    from . import __version__

    return {"scene": scene.to_dict(), "source": scene.source, "vortexblob": __version__,
            "numba": numba.__version__, "numpy": np.__version__, "python": platform.python_version(),
            "threads": numba.get_num_threads(),
            "seed": scene.diffusion.seed if scene.scheme == "random_walk" else None}


class Recorder:
    """Writes a run's folder: snapshots, diagnostics, checkpoints, summary and figures."""

    def __init__(self, sim: Simulation, out: Path, resume: bool, force: bool):
        self.sim, self.out = sim, out
        self.rows, self.entries = [], []
        self.wall_before = 0.0
        self.resumed = False
        self.scene_key = json.dumps(sim.scene.to_dict(), sort_keys=True)
        prepare_folder(out, sim.scene, resume, force)
        (out / "particles").mkdir(parents=True, exist_ok=True)
        if resume:
            self._resume()
        vio.write_json(out / "run.json", run_info(sim.scene))

    def _resume(self):
        path = self.out / "checkpoint.npz"
        if not path.exists():
            raise FileNotFoundError(f"{path}: no checkpoint to resume from")
        try:
            state = vio.read_checkpoint(path)
            scene = str(state["scene"])
        except Exception as error:  # a truncated zip fails in several ways
            raise ValueError(f"{path}: corrupt or truncated checkpoint ({error}); run again "
                             "without --resume") from None
        if scene != self.scene_key:
            raise ValueError(f"{path}: the checkpoint belongs to another case or other settings; "
                             "resume with the same case file and --set values")
        try:
            self.sim.restore(state)
            self.rows = json.loads(str(state["rows"]))
            self.entries = [tuple(e) for e in json.loads(str(state["entries"]))]
            self.wall_before = float(state["wall"])
        except (KeyError, ValueError) as error:
            raise ValueError(f"{path}: incomplete checkpoint ({error})") from None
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

    def checkpoint(self, wall):
        vio.write_checkpoint(self.out / "checkpoint.npz", **self.sim.state(),
                             scene=np.str_(self.scene_key), rows=np.str_(json.dumps(self.rows)),
                             entries=np.str_(json.dumps(self.entries)), wall=np.float64(wall))

    def finish(self, summary):
        if self.sim.theory is not None:
            summary["theory"] = self.sim.theory.report(self.rows)
        vio.write_json(self.out / "summary.json", summary)
        from . import plotting

        plotting.run_figures(self.sim, self.rows, self.out)


def prepare_folder(out: Path, scene, resume: bool, force: bool):
    """Refuse to write over a folder that holds something other than a run of this case."""
    if resume or not out.exists():
        return
    if not out.is_dir():
        raise FileExistsError(f"{out} exists and is not a folder")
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
        raise FileExistsError(f"{out} is not empty and holds no run of case {scene.name!r}; "
                              "choose another --out or pass --force")
    _clear(out)


OUTPUTS = ("summary.json", "diagnostics.csv", "particles.pvd", "particles", "checkpoint.npz",
           "run.json", "vorticity.png", "history.png", "profile.png", "trajectories.png")


def _clear(out: Path):
    """Remove the outputs of an earlier run (and nothing else)."""
    for name in OUTPUTS:
        path = out / name
        if path.is_dir():
            shutil.rmtree(path)
        elif path.exists():
            path.unlink()
