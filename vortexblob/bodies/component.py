"""What a time step asks of the bodies, as one component: `Bodies`, and `NoBodies` with
the same hooks for a scene without them.

The hooks, in the order a step calls them:

- `stage(blob_velocity, blobs, t)`: in each Runge-Kutta stage, the velocity at the blobs
  (`velocity` at them) and the rate of change of the far wake's impulse (None without a
  far wake), which the integrator carries through the step beside the blobs;
- `velocity(blob_velocity, blobs, points, t)`: the velocity at `points` (None: at the
  blobs) of the blobs (`blob_velocity(blobs, points, extra)`, the caller's Biot-Savart
  sum at `points` and after them at the points `extra`, if any), the
  free stream and, with bodies, the far wake and the no-slip sheet (Eq. 38's surface term);
- `reflect(positions, t)`: the positions with none inside a body at its pose at time t;
- `shed(blobs, blob_velocity, dt, t, step, far_moved)`: the blobs after the step's wall
  flux has left the wall (and the wake cut has removed the far blobs), the step's forces
  recorded; `far_moved` is the far wake's impulse change over the step that the stages'
  rates add up to (None: taken from the blobs at the step's end);
- `removed_circulation`: the circulation that left the run on purpose (the wake cut).

Around the run: `place(blobs)` (initial blobs out of the bodies), `scales()` (what the
in-run checks measure against), `images` (the wall a diffusion scheme exchanges mirror
images across, or None), `inside(points)`, `add_streamfunction(...)` for the gridded
fields, `force_rows`, and `state()` / `restore(state)` / `report()` for checkpoints and
summary.json. `remesh_at_end` says whether the last step, too, ends on the lattice.
"""

from __future__ import annotations

import contextlib
import json

import numpy as np

from ..blobs import Blobs
from dataclasses import replace

from .forces import ForceLog, body_impulses, impulse, second_moment, surface_forces
from .motion import at_rest
from .sheet import Sheet
from .specs import motion_times, reference_speed
from .wake import FAR_WAKE_SPACINGS, WakeCut
from .walls import Wall


#: At most about this many poses along a motion set the in-run checks' scales.
SCALE_SAMPLES = 100


class NoBodies:
    """A flow without bodies: the free stream (None: none) at infinity, and nothing else."""

    shapes = ()
    images = None
    cut = None  # no wake cut
    remesh_at_end = False
    removed_circulation = 0.0
    force_rows = ()
    kinematics_rows = ()
    moving = False

    def __init__(self, freestream=None):
        self.freestream = None if freestream is None else np.asarray(freestream, float)

    def place(self, blobs):
        return blobs

    def velocity(self, blob_velocity, blobs, points, t):
        u = blob_velocity(blobs, points)
        return u if self.freestream is None else u + self.freestream

    def stage(self, blob_velocity, blobs, t):
        return self.velocity(blob_velocity, blobs, None, t), None

    def inside(self, points) -> np.ndarray:
        return np.zeros(len(points), bool)

    def reflect(self, positions, t=None):
        return positions

    def shed(self, blobs, blob_velocity, dt, t, step, far_moved=None):
        return blobs

    def scales(self):
        return 0.0, 0.0

    def add_streamfunction(self, psi, points, blob_velocity, blobs, t):
        """psi plus the free stream's U_x y - U_y x at `points`."""
        if self.freestream is not None:
            psi += self.freestream[0] * points[:, 1] - self.freestream[1] * points[:, 0]
        return psi

    def state(self) -> dict:
        return {}

    def restore(self, state: dict):
        """Nothing to take back."""

    def report(self) -> dict:
        return {}


class Bodies(NoBodies):
    """Bodies in a free stream (None: fluid at rest at infinity), at rest or each in its
    own prescribed rigid motion (`motions[k]`: a callable t -> `motion.Kinematics`, None
    for a body at rest): their no-slip sheet, their walls, the wake cut behind them and
    the forces and moments on them.

    A moving body is placed at its pose of each stage's time (the sheet, the walls and the
    mirror images move; the lattice stays in the lab frame). Its sheet cancels the slip
    relative to the wall, and carries the circulation Kelvin's theorem gives: the body
    holds 2 W A of solid rotation, so a change dW of its rotation rate since the last
    shed leaves -2 A dW in the sheet (`held_circulation`).

    `timers` (a dict-like of context managers, `Simulation.timers`) takes the cost of
    `shed` under "walls"."""

    remesh_at_end = True  # the wall flux lands on lattice nodes: every step ends remeshed

    def __init__(self, shapes, discretization, viscosity, dt, freestream=None,
                 wall_images=True, wake_length=0.0, far_wake="kept", tolerance=1e-8,
                 timers=None, motions=None, pivots=None, reference_speeds=None, start=0.0):
        super().__init__(freestream)
        stream = np.zeros(2) if freestream is None else self.freestream
        self.table_shapes = list(shapes)
        self.shapes = list(shapes)
        self.motions = list(motions) if motions is not None else [None] * len(self.shapes)
        self.pivots = [np.asarray(p, float) for p in pivots] if pivots is not None else [
            b.nodes.mean(axis=0) for b in self.shapes]
        self.moving = any(m is not None for m in self.motions)
        self.spacing = discretization.spacing
        self.core_radius = discretization.core_radius
        self.wall = Wall(self.shapes, self.spacing, viscosity, dt)
        self.wall.keep_flux_moments = self.moving
        self.wall.at_rest = not self.moving
        self.sheet = Sheet(self.shapes, stream)
        self.viscosity = float(viscosity)
        self.images = self.wall if wall_images else None
        self.cut = None
        if wake_length > 0:
            cell = FAR_WAKE_SPACINGS * self.spacing if far_wake == "kept" else 0.0
            self.cut = WakeCut(self.shapes, stream, wake_length, cell,
                               discretization.overlap * cell, tolerance)
        self.forces = ForceLog([b.reference_length for b in self.shapes], stream, np.zeros(2),
                               reference_speeds)
        self.timers = timers if timers is not None else lambda name: contextlib.nullcontext()
        self.table_angles = [0.0] * len(self.shapes)
        #: each body's rotation rate at the last shed (at rest before the start)
        self.shed_rates = np.zeros(len(self.shapes))
        self.kinematics_rows = []
        self.states = [at_rest(p) for p in self.pivots]
        self.posed_at = None
        self._pose(start)

    @classmethod
    def of_scene(cls, scene, timers=None, motions=None):
        """The scene's bodies, or NoBodies for a scene without any; `motions` (one per body,
        None: the scene's own) replaces the case file's motion tables."""
        freestream = scene.flow.freestream if scene.flow.has_freestream else None
        if not scene.bodies:
            return NoBodies(freestream)
        d = scene.discretization
        start = scene.time.start
        if motions is None:
            motions = [spec.motion_of(start) for spec in scene.bodies]
        out = cls([spec.build(d.spacing) for spec in scene.bodies], d, scene.viscosity,
                  scene.time.dt, freestream, scene.diffusion.wall_images,
                  scene.flow.wake_length, scene.flow.far_wake, scene.velocity.tolerance,
                  timers, motions, [spec.pivot for spec in scene.bodies],
                  [reference_speed(spec, scene) for spec in scene.bodies], start)
        out.table_angles = [spec.orientation for spec in scene.bodies]
        out.sample_times = motion_times(scene, motions)
        return out

    @property
    def force_rows(self) -> list:
        """The rows of forces.csv (`forces.FORCE_COLUMNS`)."""
        return self.forces.rows

    @property
    def removed_circulation(self) -> float:
        """The circulation out of the blobs on purpose: the wake cut's, and what the
        bodies hold of solid rotation since the last shed (2 W A, `held_circulation`)."""
        cut = self.cut.circulation if self.cut is not None else 0.0
        return cut + float(self.held_circulation) if self.moving else cut

    @property
    def held_circulation(self) -> float:
        return float(sum(2.0 * w * b.area for w, b in zip(self.shed_rates, self.shapes)))

    # ---- the bodies' poses ------------------------------------------------------

    def _pose(self, t):
        """Place the moving bodies at their poses of time t (nothing for bodies at rest)."""
        if not self.moving or t == self.posed_at:
            return
        self.posed_at = t
        self.states = [at_rest(p) if m is None else m(t)
                       for m, p in zip(self.motions, self.pivots)]
        self.shapes = [b if m is None else replace(b, nodes=s.place(b.nodes, p0))
                       for b, m, s, p0 in zip(self.table_shapes, self.motions, self.states,
                                              self.pivots)]
        self.wall.moved(self.shapes)
        self.sheet.moved(self.shapes, rigid=len(self.shapes) == 1)

    def _wall_psi(self):
        """The moving walls' stream function at the panel midpoints (None: all at rest)."""
        if not self.moving:
            return None
        p = self.sheet.panels
        m = p.midpoints
        psi = np.zeros(len(p))
        for k, state in enumerate(self.states):
            mine = p.owner == k
            psi[mine] = state.streamfunction(m[mine])
        return psi

    def _sheet_circulation(self):
        """Each body's sheet circulation by Kelvin: -2 A (W - W at the last shed)."""
        if not self.moving:
            return None
        return np.array([-2.0 * b.area * (s.rotation_rate - w)
                         for b, s, w in zip(self.shapes, self.states, self.shed_rates)])

    def _lattice_blobs(self, positions, circulation):
        return Blobs.on_lattice(positions, circulation, self.core_radius, self.spacing)

    def _impulses(self, positions, circulation):
        """[I_x, I_y, S, P_x, P_y, L] of the blobs and the bodies (`forces`)."""
        out = np.zeros(6)
        out[:2] = impulse(positions, circulation)
        out[2] = second_moment(positions, circulation)
        if self.moving:
            for b, s in zip(self.shapes, self.states):
                out += body_impulses(b, s)
        return out

    def place(self, blobs):
        """The initial blobs with those inside a body moved onto fluid nodes; the impulse
        the first step's force is measured from (the bodies at rest before the start)."""
        if len(blobs) == 0:
            self.forces.last = np.zeros(6)
            return blobs
        positions, circulation = self.wall.onto_fluid_nodes(blobs.positions, blobs.circulation)
        self.forces.last = np.zeros(6)
        self.forces.last[:2] = impulse(positions, circulation)
        self.forces.last[2] = second_moment(positions, circulation)
        return self._lattice_blobs(positions, circulation)

    # ---- the velocity ---------------------------------------------------------------

    def _flow(self, blob_velocity, blobs, points, t, extra=None):
        """The blobs' velocity at `points` (None: at the blobs) and after them at `extra`,
        with the far wake's at time t where the run keeps one and the bodies' own
        vorticity of solid rotation where they turn; and the far wake's part alone (None
        without one)."""
        u = blob_velocity(blobs, points, extra)
        points = blobs.positions if points is None else points
        if extra is not None:
            points = np.vstack((points, extra))
        far = None
        if self.cut is not None and len(self.cut.far_circulation):
            far = self.cut.velocity(points, t)
            u = u + far
        rates = [s.rotation_rate for s in self.states]
        if any(rates):
            u = u + self.sheet.rotation_velocity(rates, points)
        return u, far

    def _strength(self, velocity_at_quarters):
        return self.sheet.strength(velocity_at_quarters, self._wall_psi(),
                                   self._sheet_circulation())

    def velocity(self, blob_velocity, blobs, points, t):
        return self._velocity(blob_velocity, blobs, points, t)[0]

    def stage(self, blob_velocity, blobs, t):
        """The velocity at the blobs, and d/dt of the far wake's impulse from the far
        wake's velocity there (`WakeCut.impulse_rate`): no sum beyond the stage's own."""
        u, far = self._velocity(blob_velocity, blobs, None, t)
        if far is None:
            return u, None
        return u, self.cut.impulse_rate(blobs.circulation, far[:len(blobs)])

    def _velocity(self, blob_velocity, blobs, points, t):
        self._pose(t)
        points = None if points is None else np.asarray(points, float)
        targets = blobs.positions if points is None else points
        with_wall, far = self._flow(blob_velocity, blobs, points, t,
                                    extra=self.sheet.quarter_points)
        gamma = self._strength(with_wall[len(targets):])
        stream = self.sheet.freestream
        return with_wall[:len(targets)] + self.sheet.velocity(gamma, targets) + stream, far

    def sheet_strength(self, blob_velocity, blobs, t) -> np.ndarray:
        """gamma per panel: the sheet that cancels the slip of `blobs` at time t."""
        self._pose(t)
        return self._strength(self._flow(blob_velocity, blobs, self.sheet.quarter_points, t)[0])

    def add_streamfunction(self, psi, points, blob_velocity, blobs, t):
        """psi plus the free stream's, the no-slip sheet's, the far wake's and the turning
        bodies' own vorticity's at `points`."""
        psi = super().add_streamfunction(psi, points, blob_velocity, blobs, t)
        psi += self.sheet.streamfunction(self.sheet_strength(blob_velocity, blobs, t), points)
        rates = [s.rotation_rate for s in self.states]
        if any(rates):
            psi += self.sheet.rotation_streamfunction(rates, points)
        if self.cut is not None and len(self.cut.far_circulation):
            psi += self.cut.streamfunction(points, t)
        return psi

    # ---- the walls ------------------------------------------------------------------

    def inside(self, points) -> np.ndarray:
        return self.wall.inside(points)

    def reflect(self, positions, t=None):
        if t is not None:
            self._pose(t)
        return self.wall.reflect(positions)

    def scales(self):
        """(the largest panel circulation of the potential-flow sheet, the bodies' extent
        from the origin): what the in-run checks measure blow-up and runaways against.
        For moving bodies, the largest over their motion."""
        s = self.sheet
        extent = max(float(np.hypot(*c)) + r for c, r in zip(s.centers, s.radii))
        if not self.moving:
            return s.potential_scale(), extent
        posed = self.posed_at
        scale = 0.0
        times = np.asarray(self.sample_times, float)
        for t in times[::max(1, len(times) // SCALE_SAMPLES)]:
            self._pose(t)
            gamma = self._strength(np.zeros((2 * len(s.panels), 2)))
            scale = max(scale, float(np.abs(gamma * s.panels.length).max()))
            extent = max(extent, max(float(np.hypot(*c)) + r
                                     for c, r in zip(s.centers, s.radii)))
        self._pose(posed)
        return scale, extent

    #: the times `scales` follows a motion over (`of_scene` sets the scene's)
    sample_times = (0.0,)

    def shed(self, blobs, blob_velocity, dt, t, step, far_moved=None):
        """The wall flux of the step: the sheet that cancels the slip of the remeshed blobs
        leaves the wall onto the fluid nodes; the wake cut removes the far blobs (the far
        wake's impulse moved on by `far_moved`, the stages' share, or from the blobs at
        the step's end where None: `WakeCut.apply`); the force is minus the rate of
        change of the impulse (rho = 1) over the step, with the moving bodies' own terms
        (`forces`)."""
        with self.timers("walls"):
            self._pose(t)
            w = self.wall
            blobs = self._lattice_blobs(*w.onto_fluid_nodes(blobs.positions, blobs.circulation))
            gamma = self.sheet_strength(blob_velocity, blobs, t)  # all the blobs in the fluid
            positions, circulation = w.shed(blobs.positions, blobs.circulation, gamma)
            total = np.zeros(6)
            if self.cut is not None:
                positions, circulation = self.cut.apply(positions, circulation, dt, t,
                                                        far_moved)
                total[:2] = self.cut.impulse
            blobs = self._lattice_blobs(positions, circulation)
            self.shed_rates = np.array([s.rotation_rate for s in self.states])
            total += self._impulses(positions, circulation)
            omega = w.wall_vorticity(blobs.positions, blobs.circulation / blobs.area)
            pressure, shear, moments = surface_forces(w.panels, gamma, dt, omega,
                                                      self.viscosity, self.states)
            self.forces.record(t, step, dt, total, pressure, shear, moments,
                               self.states[0].pivot)
            self._record_kinematics(t, step)
        return blobs

    def _record_kinematics(self, t, step):
        if not self.moving:
            return
        for k, (s, spec_angle) in enumerate(zip(self.states, self.table_angles)):
            self.kinematics_rows.append({
                "t": t, "step": step, "body": str(k), "x": float(s.pivot[0]),
                "y": float(s.pivot[1]), "angle": spec_angle + float(np.degrees(s.angle)),
                "u": float(s.velocity[0]), "v": float(s.velocity[1]),
                "rotation_rate": float(s.rotation_rate)})

    # ---- checkpoints and summary ----------------------------------------------------

    def state(self) -> dict:
        cut = self.cut
        return {"forces": np.str_(json.dumps(self.forces.rows)),
                "last_impulse": self.forces.last_impulse,
                "force_state": self.forces.last,
                "shed_rates": self.shed_rates,
                "kinematics": np.str_(json.dumps(self.kinematics_rows)),
                "wake_cut": np.str_(json.dumps(cut.state() if cut else None)),
                **({} if cut is None else cut.arrays())}

    def restore(self, state: dict):
        self.forces.rows = json.loads(str(state["forces"]))
        if "force_state" in state:
            self.forces.last = state["force_state"].copy()
        else:
            self.forces.last_impulse = state["last_impulse"].copy()
        if "shed_rates" in state:
            self.shed_rates = state["shed_rates"].copy()
            self.kinematics_rows = json.loads(str(state["kinematics"]))
        if self.cut is not None:
            self.cut.restore(json.loads(str(state["wake_cut"])), state)

    def report(self) -> dict:
        return {**({} if self.cut is None else {"wake_cut": self.cut.report()}),
                "forces": self.forces.summary()}
