"""Prescribed rigid-body motion: where a body is at time t and how fast it moves.

A body's motion is a callable `motion(t) -> Kinematics`: the pivot's position, velocity
and acceleration, and the angle the body has turned from its table's pose with its rate
and angular acceleration (radians, counter-clockwise). A wall point x then moves with

    u_b(x) = U + W e_z x (x - x_p),      a_b(x) = dU/dt + dW/dt e_z x (x - x_p) - W^2 (x - x_p),

and the body's nodes are x_p + R(theta) (x_0 - x_p0), x_0 the nodes at the table's pose
and x_p0 its pivot there. `Prescribed` is the motion of a `[bodies.motion]` table: a
constant translation and rotation from time t0 (an impulsive start: the body is at rest
before t0) plus sine oscillations along x, y and the angle. Any other callable with the
same result is a motion too (the Python API takes one per body).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ..schema import SceneError, build, key, one_of, positive

#: The columns of kinematics.csv (docs/design.md section 5.4): per step and moving body,
#: its pivot, its orientation (degrees counter-clockwise), the pivot's velocity and the
#: rotation rate (radians per unit time).
KINEMATICS_COLUMNS = ("t", "step", "body", "x", "y", "angle", "u", "v", "rotation_rate")

#: `of` values of an oscillation: the pivot's x, its y, the body's angle.
OSCILLATION_AXES = ("x", "y", "angle")


@dataclass(frozen=True)
class Kinematics:
    """A rigid body's state at one time: pivot (2,), its velocity and acceleration (2,),
    the angle turned from the table's pose, the rotation rate and its rate (radians)."""

    pivot: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    angle: float = 0.0
    rotation_rate: float = 0.0
    angular_acceleration: float = 0.0

    def place(self, nodes, pivot0) -> np.ndarray:
        """Nodes given at the table's pose (pivot `pivot0`) moved to this pose."""
        c, s = math.cos(self.angle), math.sin(self.angle)
        d = np.asarray(nodes, float) - pivot0
        return np.column_stack((self.pivot[0] + c * d[:, 0] - s * d[:, 1],
                                self.pivot[1] + s * d[:, 0] + c * d[:, 1]))

    def wall_velocity(self, points) -> np.ndarray:
        """(N, 2) velocity of the body's points at `points`."""
        d = np.asarray(points, float) - self.pivot
        w = self.rotation_rate
        return np.column_stack((self.velocity[0] - w * d[:, 1], self.velocity[1] + w * d[:, 0]))

    def wall_acceleration(self, points) -> np.ndarray:
        d = np.asarray(points, float) - self.pivot
        w, dw = self.rotation_rate, self.angular_acceleration
        return np.column_stack((self.acceleration[0] - dw * d[:, 1] - w * w * d[:, 0],
                                self.acceleration[1] + dw * d[:, 0] - w * w * d[:, 1]))

    def streamfunction(self, points) -> np.ndarray:
        """psi of the rigid motion, U_x y - U_y x - (W / 2) |x - x_p|^2 (its velocity is
        `wall_velocity`)."""
        p = np.asarray(points, float)
        d = p - self.pivot
        return (self.velocity[0] * p[:, 1] - self.velocity[1] * p[:, 0]
                - 0.5 * self.rotation_rate * (d * d).sum(axis=1))

    @property
    def moving(self) -> bool:
        return bool(np.any(self.velocity) or self.rotation_rate)


def at_rest(pivot) -> Kinematics:
    return Kinematics(np.asarray(pivot, float), np.zeros(2), np.zeros(2))


@dataclass(frozen=True, kw_only=True)
class OscillationSpec:
    """A `[[bodies.motion.oscillations]]` entry: amplitude sin(2 pi f (t - t0) + phase)
    added to x, y or the angle (degrees for the angle; the phase in degrees)."""

    of: str = key(check=one_of(*OSCILLATION_AXES))
    amplitude: float = 0.0
    frequency: float = key(check=positive)
    phase: float = 0.0


@dataclass(frozen=True, kw_only=True)
class MotionSpec:
    """A `[bodies.motion]` table (docs/design.md section 7.7)."""

    velocity: tuple[float, float] = key((0.0, 0.0))
    rotation_rate: float = 0.0
    #: the point the body turns about and moments are taken about; None: its center
    pivot: tuple[float, float] | None = None
    oscillations: tuple = ()

    @property
    def moves(self) -> bool:
        return bool(any(self.velocity) or self.rotation_rate
                    or any(o.amplitude for o in self.oscillations))

    def to_dict(self) -> dict:
        out = {"velocity": list(self.velocity), "rotation_rate": self.rotation_rate,
               "oscillations": [{"of": o.of, "amplitude": o.amplitude,
                                 "frequency": o.frequency, "phase": o.phase}
                                for o in self.oscillations]}
        if self.pivot is not None:
            out["pivot"] = list(self.pivot)
        return out


def build_motion(table, source: str, where: str) -> MotionSpec:
    """A `[bodies.motion]` table, its oscillations each checked, naming file, table, key."""
    where = f"{where}.motion"
    if not isinstance(table, dict):
        raise SceneError(source, where, None, f"must be a table, got {table!r}")
    table = dict(table)
    raw = table.pop("oscillations", [])
    pivot = table.pop("pivot", None)
    if not isinstance(raw, list):
        raise SceneError(source, where, "oscillations", "must be a list of "
                         "[[bodies.motion.oscillations]] tables")
    spec = build(MotionSpec, table, source, where, skip=("pivot", "oscillations"))
    if pivot is not None:
        probe = build(_Pivot, {"pivot": pivot}, source, where)
        spec = replace(spec, pivot=probe.pivot)
    oscillations = tuple(build(OscillationSpec, entry, source, f"{where}.oscillations[{i}]")
                         for i, entry in enumerate(raw))
    return replace(spec, oscillations=oscillations)


@dataclass(frozen=True, kw_only=True)
class _Pivot:
    pivot: tuple[float, float] = (0.0, 0.0)


class Prescribed:
    """The motion of a `MotionSpec` from time t0, about the pivot `pivot0` (the body's
    pivot at its table's pose): x_p(t) = x_p0 + V (t - t0) + the x and y oscillations,
    theta(t) = W (t - t0) + the angle oscillations."""

    def __init__(self, spec: MotionSpec, pivot0, t0: float):
        self.spec = spec
        self.pivot0 = np.asarray(pivot0, float)
        self.t0 = float(t0)

    def __call__(self, t) -> Kinematics:
        s = self.spec
        tau = float(t) - self.t0
        value = {"x": 0.0, "y": 0.0, "angle": 0.0}
        rate = dict(value)
        second = dict(value)
        for o in s.oscillations:
            omega = 2.0 * math.pi * o.frequency
            phase = omega * tau + math.radians(o.phase)
            scale = math.radians(o.amplitude) if o.of == "angle" else o.amplitude
            value[o.of] += scale * math.sin(phase)
            rate[o.of] += scale * omega * math.cos(phase)
            second[o.of] -= scale * omega * omega * math.sin(phase)
        v = np.asarray(s.velocity, float)
        return Kinematics(
            pivot=self.pivot0 + v * tau + np.array([value["x"], value["y"]]),
            velocity=v + np.array([rate["x"], rate["y"]]),
            acceleration=np.array([second["x"], second["y"]]),
            angle=s.rotation_rate * tau + value["angle"],
            rotation_rate=s.rotation_rate + rate["angle"],
            angular_acceleration=second["angle"])


def sample_times(motions, start, end, dt) -> np.ndarray:
    """Times from start to end fine enough to follow the motions: every step, and at
    least 64 points a period of the fastest oscillation (at most 20,001 in all)."""
    fastest = max((o.frequency for m in motions for o in m.spec.oscillations), default=0.0)
    step = dt if not fastest else min(dt, 1.0 / (64.0 * fastest))
    count = int(min(20001, max(2, math.ceil((end - start) / step) + 1)))
    return np.linspace(start, end, count)


def peak_speed(motion, times) -> float:
    """The pivot's largest speed over `times`."""
    return max(float(np.hypot(*motion(t).velocity)) for t in times)
