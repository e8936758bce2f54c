"""The `[[bodies]]` tables of a case file and the checks of a scene with bodies."""

from __future__ import annotations

from dataclasses import dataclass, fields, replace
from typing import ClassVar

import numpy as np

from .. import diffusion, remesh
from ..registry import Registry
from ..schema import SceneError, build_typed, key, non_negative, positive
from .geometry import (MAX_PANEL_SPACINGS, Body, bodies_overlap, circle, ellipse, naca4,
                       polygon, self_intersection)
from .motion import MotionSpec, Prescribed, build_motion, peak_speed, sample_times

BODY_TYPES = Registry("body type", attribute="type")


_body_type = BODY_TYPES.register


def wall_schemes() -> list:
    """The diffusion schemes with a wall condition (their class's `wall_condition`)."""
    return sorted(name for name, scheme in diffusion.SCHEMES.items() if scheme.wall_condition)


@dataclass(frozen=True, kw_only=True)
class BodySpec:
    """A [[bodies]] entry: the shape and its panel count (0: one per spacing)."""

    type: ClassVar[str]
    panels: int = key(0, non_negative)
    #: the length cd and cl are made with; 0: the shape's own (docs/design.md section 7.1)
    reference_length: float = key(0.0, non_negative)
    #: the speed cd, cl and cm are made with; 0: |freestream|, else the pivot's peak speed
    reference_speed: float = key(0.0, non_negative)
    #: the `[bodies.motion]` table (None: at rest; docs/design.md section 7.7)
    motion: MotionSpec | None = None

    def to_dict(self) -> dict:
        out = {"type": self.type}
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name == "motion":
                if value is not None:
                    out["motion"] = value.to_dict()
                continue
            out[f.name] = ([list(v) for v in value] if value and isinstance(value[0], tuple)
                           else list(value)) if isinstance(value, tuple) else value
        return out

    #: the body's orientation at its table's pose, degrees counter-clockwise
    orientation: ClassVar[float] = 0.0

    @property
    def pivot(self) -> np.ndarray:
        """The point the body turns about and moments are taken about: the motion's pivot,
        else the table's center."""
        if self.motion is not None and self.motion.pivot is not None:
            return np.asarray(self.motion.pivot, float)
        return self.center_point()

    def center_point(self) -> np.ndarray:
        return np.asarray(self.center, float)

    def motion_of(self, start):
        """The body's motion from time `start` (`motion.Prescribed`), None at rest."""
        if self.motion is None or not self.motion.moves:
            return None
        return Prescribed(self.motion, self.pivot, start)

    def build(self, spacing) -> Body:
        body = self.shape(spacing)
        if self.reference_length:
            body = replace(body, reference_length=self.reference_length)
        return body

    def problem(self):
        """(key, message) for an unusable shape, else None."""
        return None

    def to_resolve(self, factor) -> tuple:
        """(key, what resolves): the size key, and its value `factor` times larger."""
        raise NotImplementedError


@_body_type("circle")
@dataclass(frozen=True, kw_only=True)
class CircleSpec(BodySpec):
    center: tuple[float, float] = key((0.0, 0.0))
    radius: float = key(1.0, positive)

    def shape(self, spacing):
        return circle(self.center, self.radius, self.panels, spacing)

    def to_resolve(self, factor):
        return "radius", f"the smallest radius that resolves is {self.radius * factor:.3g}"


@_body_type("ellipse")
@dataclass(frozen=True, kw_only=True)
class EllipseSpec(BodySpec):
    center: tuple[float, float] = key((0.0, 0.0))
    semi_axes: tuple[float, float] = key(check=lambda v: None if min(v) > 0 else
                                         "must be two numbers > 0")
    angle: float = 0.0

    def shape(self, spacing):
        return ellipse(self.center, self.semi_axes, self.angle, self.panels, spacing)

    @property
    def orientation(self):
        return self.angle

    def to_resolve(self, factor):
        return "semi_axes", ("the smallest minor semi-axis that resolves is "
                             f"{min(self.semi_axes) * factor:.3g}")


@_body_type("polygon")
@dataclass(frozen=True, kw_only=True)
class PolygonSpec(BodySpec):
    points: tuple[tuple[float, float], ...] = key(check=lambda v: None if len(v) >= 3 else
                                                  "must list at least 3 points")

    def shape(self, spacing):
        return polygon(self.points, self.panels, spacing)

    def center_point(self):
        """The polygon's centroid."""
        return Body(np.asarray(self.points, float), 0.0).centroid

    def to_resolve(self, factor):
        return "points", f"scaled up by {factor:.3g} about any point it resolves"

    def problem(self):
        """Crossing edges first (a bow tie's signed area can be zero or either sign),
        then the orientation."""
        corners = np.asarray(self.points, float)
        pair = self_intersection(corners)
        if pair:
            return "points", f"the polygon intersects itself (edges {pair[0]} and {pair[1]})"
        x, y = corners.T
        if 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y) <= 0:
            return "points", "the polygon runs clockwise (or has no area): list its points " \
                             "counter-clockwise"
        return None


@_body_type("naca4")
@dataclass(frozen=True, kw_only=True)
class Naca4Spec(BodySpec):
    code: str = key("0012", lambda v: None if len(v) == 4 and v.isdigit() and int(v[2:]) > 0
                    else "must be four digits with a thickness > 0, like \"0012\"")
    chord: float = key(1.0, positive)
    angle: float = 0.0
    center: tuple[float, float] = key((0.0, 0.0))

    def shape(self, spacing):
        return naca4(self.code, self.chord, self.angle, self.center, self.panels, spacing)

    @property
    def orientation(self):
        return -self.angle  # the pitch is nose up: clockwise

    def to_resolve(self, factor):
        return "chord", f"the smallest chord that resolves is {self.chord * factor:.3g}"

    def problem(self):
        m, p = int(self.code[0]), int(self.code[1])
        if m and not 0 < p < 10:
            return "code", "a cambered section needs the camber position (second digit) in 1-9"
        return None


def build_body(entry, source: str, where: str) -> BodySpec:
    """A `[[bodies]]` entry as its registered shape (`schema.build_typed`), with its
    `[bodies.motion]` table (`motion.build_motion`)."""
    if not isinstance(entry, dict) or "motion" not in entry:
        return build_typed(BODY_TYPES, entry, source, where)
    entry = dict(entry)
    motion = build_motion(entry.pop("motion"), source, where)
    return replace(build_typed(BODY_TYPES, entry, source, where), motion=motion)


def reference_speed(spec: BodySpec, scene) -> float:
    """The speed the body's coefficients are made with: its `reference_speed`, else
    |freestream|, else its pivot's peak speed over the run (0 for a body at rest with
    neither: the coefficients then divide by 1/2)."""
    if spec.reference_speed:
        return spec.reference_speed
    if scene.flow.has_freestream:
        return float(np.hypot(*scene.flow.freestream))
    motion = spec.motion_of(scene.time.start)
    if motion is None:
        return 0.0
    return peak_speed(motion, motion_times(scene, [motion]))


def motion_times(scene, motions) -> np.ndarray:
    """The times the load-time checks follow the scene's motions at."""
    t = scene.time
    return sample_times([m for m in motions if isinstance(m, Prescribed)], t.start, t.end,
                        t.dt)


def _posed(spec, body, motion, t) -> Body:
    if motion is None:
        return body
    return replace(body, nodes=motion(t).place(body.nodes, spec.pivot))


def _check_motion(scene, built):
    """Refuse moving bodies whose coefficients have no speed, that touch along their
    motion, or that travel past the wake cut."""
    source = scene.source
    motions = [spec.motion_of(scene.time.start) for spec in scene.bodies]
    if not any(motions):
        return
    times = motion_times(scene, motions)
    for i, (spec, motion) in enumerate(zip(scene.bodies, motions)):
        if motion is not None and not reference_speed(spec, scene):
            raise SceneError(source, f"bodies[{i}]", "reference_speed", (
                "the body only turns and there is no free stream: give the speed its "
                "coefficients are made with"))
    if len(built) > 1:
        for t in times:
            posed = [_posed(s, b, m, t) for s, b, m in zip(scene.bodies, built, motions)]
            for i in range(len(posed)):
                for j in range(i):
                    if _apart(posed[i], posed[j]):
                        continue
                    if bodies_overlap(posed[i], posed[j]):
                        raise SceneError(source, f"bodies[{i}]", "motion", (
                            f"brings the body into contact with bodies[{j}] at t = {t:.4g}; "
                            "bodies must stay apart"))
    if scene.flow.wake_length > 0:
        u = np.asarray(scene.flow.freestream, float)
        direction = u / np.hypot(*u)
        limit = max(float((b.nodes @ direction).max()) for b in built) + scene.flow.wake_length
        for t in times:
            for i, (s, b, m) in enumerate(zip(scene.bodies, built, motions)):
                if m is not None and float((_posed(s, b, m, t).nodes @ direction).max()) >= \
                        limit:
                    raise SceneError(source, "flow", "wake_length", (
                        f"bodies[{i}] travels past the wake cut ({scene.flow.wake_length:g} "
                        f"behind the bodies) by t = {t:.4g}: lengthen it or set 0"))


def _apart(a: Body, b: Body) -> bool:
    """Whether the bodies' bounding circles are apart (no contact possible)."""
    ca, cb = a.nodes.mean(axis=0), b.nodes.mean(axis=0)
    ra = float(np.hypot(*(a.nodes - ca).T).max())
    rb = float(np.hypot(*(b.nodes - cb).T).max())
    return float(np.hypot(*(ca - cb))) > ra + rb


def posed_at_start(scene) -> list:
    """The scene's bodies at their poses of time.start."""
    h = scene.discretization.spacing
    return [_posed(spec, spec.build(h), spec.motion_of(scene.time.start), scene.time.start)
            for spec in scene.bodies]


def check_scene(scene):
    """Refuse what the bodies of a scene cannot do, naming the table and key."""
    source = scene.source
    if not scene.bodies:
        if scene.flow.wake_length > 0:
            raise SceneError(source, "flow", "wake_length", "cuts the wake behind bodies; a "
                             "scene without [[bodies]] has none (set it to 0)")
        return
    if scene.flow.wake_length > 0 and not scene.flow.has_freestream:
        raise SceneError(source, "flow", "wake_length", "is measured along the free stream; "
                         "set flow.freestream or wake_length = 0")
    if scene.viscosity <= 0:
        raise SceneError(source, "flow", "viscosity", "a scene with bodies needs a viscosity "
                         "> 0: the no-slip wall makes vorticity by diffusion")
    scheme = diffusion.SCHEMES[scene.scheme]
    if not scheme.wall_condition:
        why = f" ({scheme.wall_refusal})" if scheme.wall_refusal else ""
        raise SceneError(source, "diffusion", "scheme", f"scheme {scene.scheme!r} has no wall "
                         f"condition{why}; with bodies use one of {', '.join(wall_schemes())}")
    if scene.remesh.every != 1:
        raise SceneError(source, "remesh", "every", "with bodies the wall flux is laid on the "
                         "lattice after every remesh: set remesh.every = 1 (got "
                         f"{scene.remesh.every})")
    h = scene.discretization.spacing
    reach = remesh.KERNELS[scene.remesh.kernel][1]
    narrowest = 2 * reach * h
    built = [spec.build(h) for spec in scene.bodies]
    for i, (spec, body) in enumerate(zip(scene.bodies, built)):
        if body.width < narrowest:
            name, resolves = spec.to_resolve(narrowest / body.width)
            raise SceneError(source, f"bodies[{i}]", name, (
                f"the body is {body.width:.3g} across at its thinnest, under {narrowest:.3g} "
                f"({2 * reach} spacings): the {scene.remesh.kernel} remesh kernel reaches "
                f"{reach} spacings, so the circulation remeshed from one side of a thinner "
                f"body lands nearer its other side's wall and crosses to it; {resolves} at "
                f"spacing {h:g}"))
        longest = float(body.lengths.max())
        if longest > MAX_PANEL_SPACINGS * h:
            raise SceneError(source, f"bodies[{i}]", "panels", f"panels of up to {longest:.3g} "
                             f"are too coarse for spacing {h:g} (at most {MAX_PANEL_SPACINGS:g}"
                             " spacings); give more panels or 0 to choose them")
        for j in range(i):
            if bodies_overlap(body, built[j]):
                raise SceneError(source, f"bodies[{i}]", None,
                                 f"overlaps bodies[{j}]; bodies must be apart")
    _check_motion(scene, built)
    for k, vortex in enumerate(scene.vortices):
        for i, body in enumerate(posed_at_start(scene)):
            if body.contains(np.asarray([vortex.center], float))[0]:
                raise SceneError(source, f"vortices[{k}]", "center",
                                 f"{list(vortex.center)} lies inside bodies[{i}]")

