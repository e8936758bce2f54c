"""The state of a run and one step of it; `run` is the short driver around the step.

A step composes only what the scene names: the Biot-Savart velocity (plus the free
stream when there is one), the diffusion scheme's rates through the integrator, the
scheme's after-step move, and remeshing on its cadence. Preflight and the in-run checks
are `guards`', the output folder the `recorder`'s.
"""

from __future__ import annotations

import logging
import time as _time
from collections import defaultdict
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import analytic, biot_savart, bodies, diagnostics, diffusion, guards, initial, integrators
from . import io as vio
from . import kernels, lattice, operators, remesh, theories
from .blobs import Blobs
from .guards import NumericalFailure  # noqa: F401  (part of the public API)

log = logging.getLogger(__name__)


class StopRequest:
    """A request to stop a run at the end of its current step (a signal handler's): the
    run then writes its checkpoint, whole, and raises KeyboardInterrupt."""

    def __init__(self):
        self.requested = False

    def request(self):
        self.requested = True

    def clear(self):
        self.requested = False


#: The request every run looks at between steps.
STOP = StopRequest()


def interrupted(error: BaseException) -> bool:
    """Whether `error` is an interrupt: KeyboardInterrupt, or the SystemError numba's
    dispatcher turns a KeyboardInterrupt raised inside a compiled call into."""
    return isinstance(error, KeyboardInterrupt) or (
        isinstance(error, SystemError)
        and isinstance(error.__cause__ or error.__context__, KeyboardInterrupt))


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


@dataclass
class Reference:
    """The run's fixed reference: the |Omega|-weighted initial centroid, the invariants
    about it at the start, and the scales their errors are measured against."""

    origin: np.ndarray
    invariants: dict
    scales: dict

    @classmethod
    def of(cls, blobs):
        origin = diagnostics.reference_point(blobs)
        return cls(origin, diagnostics.invariants(blobs, origin),
                   diagnostics.invariant_scales(blobs, origin))


class Simulation:
    """Blobs advected by their Biot-Savart velocity (Eq. 40) and diffused by a scheme,
    with the scene's bodies (`bodies.Bodies`, or `bodies.NoBodies`) as the boundaries."""

    def __init__(self, scene, blobs=None, motions=None):
        """`motions`: one per body of the scene (a callable t -> `bodies.Kinematics`, or
        None at rest) in the place of the case file's motion tables."""
        self.scene = scene
        self.kernel = kernels.get(scene.discretization.kernel)
        self.integrator = integrators.get(scene.time.integrator)
        self.freestream = np.asarray(scene.flow.freestream, float) if scene.flow.has_freestream \
            else None
        self.step_count, self.time, self.n_steps = 0, scene.time.start, scene.time.steps
        self.timers = Timers()
        # the blobs, the bodies they flow past, the diffusion scheme and the checks
        blobs = initial.make_blobs(scene) if blobs is None else blobs
        self.bodies = bodies.Bodies.of_scene(scene, self.timers, motions)
        self.blobs = self.bodies.place(blobs)
        scale, extent = self.bodies.scales()
        self.scheme = diffusion.build(scene, walls=self.bodies.images)
        #: with remesh.stages = "lattice": the lattice of the step under way (None between
        #: steps and for a step that does not start on it), and how far its grids reach
        self.frame = None
        self.frame_pad = self._frame_pad() if scene.remesh.stages == "lattice" else None
        self.plan = guards.preflight(scene, self.scheme, self.integrator, self.blobs,
                                     self.vorticity)
        self.reference = Reference.of(self.blobs)
        self.watch = guards.Watch(self.blobs, self.reference.origin,
                                  scene.discretization.core_radius, self.plan, self.freestream,
                                  scene.time.start, circulation_scale=scale, extent=extent)
        # what the run is measured against
        self.solution = analytic.solution(scene)
        self.theory = theories.theory(scene)

    @property
    def forces(self) -> list:
        """The rows of forces.csv so far (none without bodies)."""
        return self.bodies.force_rows

    # ---- fields ---------------------------------------------------------------

    def velocity(self, points=None, blobs=None, t=None):
        """(M, 2) velocity at `points` (None: at the blobs), free stream included, and
        with bodies the velocity of their no-slip sheet (Eq. 38's surface term) and of the
        far wake at time t (None: now)."""
        return self.bodies.velocity(self._blob_velocity, self.blobs if blobs is None else blobs,
                                    points, self.time if t is None else t)

    def _blob_velocity(self, b, points=None, extra=None):
        """The Biot-Savart velocity of the blobs `b` at `points` (None: at the blobs), and
        after those rows at the points `extra` where given. In a lattice run it is the
        velocity of the blobs' lattice field (`vortexblob.lattice`)."""
        n = len(b) if points is None else len(points)
        if len(b) == 0:
            return np.zeros((n + (0 if extra is None else len(extra)), 2))
        if self.frame_pad is not None:
            d = self.scene.discretization
            u = lattice.velocity(self.frame, b, points, extra, d.spacing,
                                 self.scene.velocity.tolerance, self.scene.remesh.kernel)
            if u is not None:
                return u
        if extra is not None:
            points = np.vstack((b.positions if points is None else points, extra))
        v = self.scene.velocity
        return biot_savart.velocity(b.positions, b.circulation, b.core_radius, points,
                                    method=v.method, tolerance=v.tolerance,
                                    precision=v.precision,
                                    spacing=self.scene.discretization.spacing)

    def _frame_pad(self):
        """The nodes a lattice step's grids reach beyond its blobs: the diffusion stencil's."""
        if not hasattr(self.scheme, "stencil"):
            return 0
        d = self.scene.discretization
        return int(np.abs(self.scheme.stencil(d.spacing, d.core_radius)[0]).max())

    def stream_function(self, psi, points):
        """`psi`, the blobs' stream function at `points`, plus the free stream's and, with
        bodies, their sheet's and the far wake's."""
        return self.bodies.add_streamfunction(psi, points, self._blob_velocity, self.blobs,
                                              self.time)

    def vorticity(self, points):
        """(M,) blob vorticity sum_j w(x - x_j) Omega_j (Eq. 44) at (M, 2) points."""
        b = self.blobs
        value, _ = operators.blob_field(np.asarray(points, float), b.positions, b.circulation,
                                        b.core_radius, self.kernel,
                                        self.scene.discretization.cutoff)
        return value

    # ---- one step -------------------------------------------------------------

    def time_at(self, step):
        t = self.scene.time
        return t.end if step >= self.n_steps else t.start + step * t.dt

    def advance_to(self, t):
        """Step until the time reaches t (or time.end)."""
        while self.time < t - 1e-9 and self.step_count < self.n_steps:
            self.advance()

    def advance(self):
        """One step of time.dt (the last one ends exactly at time.end)."""
        t0, t1 = self.time, self.time_at(self.step_count + 1)
        dt = t1 - t0
        far_moved = self._integrate(t0, dt)
        self._redistribute(dt)
        self.blobs.positions = self.bodies.reflect(self.blobs.positions, t1)
        self.step_count, self.time = self.step_count + 1, t1
        self.watch.check(self.blobs, self.reference, self.step_count, self.time,
                         removed=self.bodies.removed_circulation)
        if self._remesh_due():
            with self.timers("remesh"):
                self.remesh()
        self.blobs = self.bodies.shed(self.blobs, self._blob_velocity, dt, self.time,
                                      self.step_count, far_moved)

    def _integrate(self, t0, dt):
        """The integrator's sub-steps of the velocity and the diffusion rates over dt (a
        body's first step starts from no blobs: nothing to move); returns the change of
        the far wake's impulse the same stages give (None where no stage ran)."""
        b = self.blobs
        substeps = self.plan.substeps
        sub = dt / substeps
        state = (b.positions, b.circulation, b.core_radius ** 2, np.zeros(2))
        if self.frame_pad is not None:
            self.frame = lattice.Frame.of(b.positions, self.scene.discretization.spacing,
                                          self.frame_pad)
        try:
            for k in range(substeps if len(b) else 0):
                state = self.integrator(self._rates, state, t0 + k * sub, sub)
        finally:
            self.frame = None
        self.blobs = Blobs(state[0], state[1], np.sqrt(state[2]), b.area)
        return state[3] if len(b) else None

    def _rates(self, state, t):
        guards.check_stage(state, self.step_count + 1, t)
        positions, circulation, core2, _ = state
        core_radius = np.sqrt(core2)
        with self.timers("velocity"):
            u, far_rate = self.bodies.stage(
                self._blob_velocity, Blobs(positions, circulation, core_radius, self.blobs.area), t)
        with self.timers("diffusion"):
            if self.frame is not None and hasattr(self.scheme, "lattice_rates"):
                dcirc, dcore = self.scheme.lattice_rates(self.frame, circulation, core_radius,
                                                         self.blobs.area)
            else:
                dcirc, dcore = self.scheme.rates(positions, circulation, core_radius,
                                                 self.blobs.area)
        return u, dcirc, dcore, far_rate

    def _redistribute(self, dt):
        """The scheme's move after the step (the random walk) and its redistribution (VRM)."""
        self.blobs.positions = self.scheme.after_step(self.blobs.positions, dt)
        if len(self.blobs):
            with self.timers("diffusion"):
                self.blobs = self.scheme.redistribute(self.blobs, dt)

    def _remesh_due(self) -> bool:
        """Remeshing on its cadence (remesh.every; 0: never), but not after the last step
        unless the bodies need the lattice there."""
        every = self.scene.remesh.every
        return bool(every) and self.step_count % every == 0 and (
            self.step_count < self.n_steps or self.bodies.remesh_at_end)

    def remesh(self):
        """Carry the circulations back onto the lattice (remesh.kernel), dropping
        negligible blobs."""
        d = self.scene.discretization
        b = self.blobs
        positions, circulation = remesh.remesh(b.positions, b.circulation, d.spacing,
                                               d.threshold, self.scene.remesh.kernel)
        core = float(b.core_radius.max()) if len(b) else d.core_radius
        self.blobs = Blobs.on_lattice(positions, circulation, core, d.spacing)

    # ---- diagnostics ----------------------------------------------------------

    def errors(self) -> dict:
        """Relative L2 / Linf error of the blob field on the probe grid and the particle
        L2 error, against the analytic vorticity (None where there is none)."""
        return diagnostics.errors_against(self.solution, self.blobs, self.time, self.vorticity)

    def columns(self):
        extra = () if self.theory is None else self.theory.columns
        return vio.DIAGNOSTIC_COLUMNS + extra

    def diagnostics_row(self, wall, previous=None):
        """One row of diagnostics.csv; `previous` is the row before (for unwrapped angles)."""
        row = {"t": self.time, "step": self.step_count, "n_blobs": len(self.blobs)}
        row.update(diagnostics.invariants(self.blobs, self.reference.origin))
        e = self.errors()
        row["error_l2"], row["error_linf"] = e["l2"], e["linf"]
        row["wall_seconds"] = wall
        if self.theory is not None:
            row.update(self.theory.row(self.blobs, self.vorticity, previous))
        return row

    def invariant_report(self) -> dict:
        s, ref = self.scene, self.reference
        return diagnostics.full_invariant_report(
            ref.invariants, diagnostics.invariants(self.blobs, ref.origin), ref.scales,
            s.viscosity, s.flow.freestream, self.time - s.time.start)

    def summary(self, wall) -> dict:
        s, plan = self.scene, self.plan
        return {
            "scene": s.name,
            "time": {"start": s.time.start, "end": s.time.end},
            "steps": self.step_count,
            "n_blobs": len(self.blobs),
            "wall_seconds": wall,
            "error": self.errors(),
            "invariants": self.invariant_report(),
            "reference_point": [float(c) for c in self.reference.origin],
            "diffusion": {"scheme": s.scheme, "diffusion_number": plan.diffusion_number,
                          "limit": plan.diffusion_limit, "substeps": plan.substeps,
                          **self.scheme.report()},
            "advection": {"rotation_per_step": plan.rotation_per_step,
                          "warning_above": guards.ROTATION_WARNING},
            "initialization": {"asked": s.discretization.initialization,
                               "vortices": [v.initialization(s) for v in s.vortices]},
            "timers": dict(self.timers),
            **self.bodies.report(),
        }

    # ---- checkpoints ----------------------------------------------------------

    def state(self) -> dict:
        """Everything a restart needs, as arrays and JSON strings."""
        import json

        b, ref = self.blobs, self.reference
        return {"positions": b.positions, "circulation": b.circulation,
                "core_radius": b.core_radius, "area": b.area,
                "step": np.int64(self.step_count), "time": np.float64(self.time),
                "scheme": np.str_(json.dumps(self.scheme.state())), "origin": ref.origin,
                "initial_invariants": np.str_(json.dumps(ref.invariants)),
                "scales": np.str_(json.dumps(ref.scales)),
                **self.bodies.state()}

    def restore(self, state: dict):
        import json

        self.blobs = Blobs(state["positions"].copy(), state["circulation"].copy(),
                           state["core_radius"].copy(), state["area"].copy())
        self.step_count = int(state["step"])
        self.time = float(state["time"])
        self.scheme.restore(json.loads(str(state["scheme"])))
        self.reference = Reference(state["origin"].copy(),
                                   json.loads(str(state["initial_invariants"])),
                                   json.loads(str(state["scales"])))
        self.bodies.restore(state)

    # ---- the run --------------------------------------------------------------

    def run(self, out=None, progress=False, resume=False, force=False):
        """Step to time.end; with `out`, write the outputs of docs/design.md section 5."""
        from .recorder import Recorder

        recorder = None if out is None else Recorder(self, Path(out), resume, force)
        wall0 = _time.perf_counter() - (recorder.wall_before if recorder else 0.0)
        if recorder and not recorder.resumed:
            recorder.snapshot(0.0)
        every, keep = self.scene.output.every, self.scene.output.checkpoint_every
        bar = _progress(self.n_steps, self.step_count, progress)
        try:
            while self.step_count < self.n_steps:
                self.advance()
                bar.update(1)
                last = self.step_count == self.n_steps
                if recorder:
                    wall = _time.perf_counter() - wall0
                    if last or self.step_count % every == 0:
                        recorder.snapshot(wall)
                    if last or self.step_count % keep == 0 or STOP.requested:
                        recorder.checkpoint(wall)
                if STOP.requested and not last:
                    raise KeyboardInterrupt(f"checkpoint saved at step {self.step_count}"
                                            if recorder else f"stopped at step {self.step_count}")
        except BaseException as error:
            # An interrupt inside a step leaves the step half done: the last checkpoint,
            # written between steps, is the one kept.
            if interrupted(error) and not isinstance(error, KeyboardInterrupt):
                raise KeyboardInterrupt(
                    "stopped within a step; the last checkpoint kept") from error
            raise
        finally:
            bar.close()
        summary = self.summary(_time.perf_counter() - wall0)
        if recorder:
            recorder.finish(summary)
        return summary


def _progress(total, done, enabled):
    from tqdm import tqdm

    return tqdm(total=total, initial=done, disable=not enabled, unit="step", leave=False)


def snapshot_velocity(run, points):
    """The whole velocity at `points` of a stored run's last snapshot (`run`: a
    `plotting.StoredRun`): its blobs', the free stream and, with bodies, the walls' sheet
    for those blobs at the snapshot's pose (`Simulation.velocity` of its scene)."""
    return Simulation(run.scene).velocity(points, blobs=run.blobs, t=run.time)
