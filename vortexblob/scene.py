"""Case files (TOML) -> frozen dataclasses.

A case file is data: nothing in it is evaluated. Every table is a frozen dataclass
whose fields say the type and, through `check`, the allowed range of each key;
`_build` refuses unknown keys, missing keys and bad values with a `SceneError`
that names the file, the table and the key.
"""

from __future__ import annotations

import math
import sys
import typing
from dataclasses import MISSING, dataclass, field, fields, replace
from pathlib import Path
from typing import Any

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

SCHEMA = 1


class SceneError(ValueError):
    """Bad input: `where` names the file and table, `key` the key."""

    def __init__(self, source: str, table: str, key: str | None, message: str):
        self.source, self.table, self.key = source, table, key
        place = f"[{table}]" if table else "(top level)"
        if key is not None:
            place += f" {key}"
        super().__init__(f"{source}: {place}: {message}")


# ---- range checks -----------------------------------------------------------

def positive(v):
    return None if v > 0 else "must be > 0"


def non_negative(v):
    return None if v >= 0 else "must be >= 0"


def unit_interval(v):
    return None if 0 <= v < 1 else "must be in [0, 1)"


def one_of(*choices):
    def check(v):
        return None if v in choices else f"must be one of {', '.join(map(repr, choices))}"
    return check


def key(default=MISSING, check=None):
    return field(default=default, metadata={"check": check})


# ---- tables -----------------------------------------------------------------

@dataclass(frozen=True)
class Flow:
    viscosity: float = key(0.0, non_negative)
    freestream: tuple[float, float] = key((0.0, 0.0))

    @property
    def has_freestream(self) -> bool:
        return any(c != 0.0 for c in self.freestream)


@dataclass(frozen=True)
class Discretization:
    spacing: float = key(check=positive)
    overlap: float = key(1.0, lambda v: None if 0.25 <= v <= 10.0 else
                         "must be in [0.25, 10] (core sigma = overlap x spacing)")
    kernel: str = key("gaussian", one_of("gaussian"))
    threshold: float = key(1e-10, unit_interval)
    initialization: str = key("exact", one_of("exact", "sample"))
    cutoff: float = key(1e-12, lambda v: None if 0 < v < 1e-3 else "must be in (0, 1e-3)")

    @property
    def core_radius(self) -> float:
        return self.overlap * self.spacing


@dataclass(frozen=True)
class Time:
    end: float
    dt: float = key(check=positive)
    start: float = 0.0
    integrator: str = key("rk2", one_of("euler", "rk2", "rk4"))


@dataclass(frozen=True)
class Diffusion:
    scheme: str = key("auto", one_of("auto", "sph", "sph_field", "pse", "pse4", "mps",
                                      "core_spreading", "random_walk", "none"))
    substep: bool = True
    seed: int = key(0, non_negative)


@dataclass(frozen=True)
class Remesh:
    every: int = key(0, non_negative)


@dataclass(frozen=True)
class Velocity:
    method: str = key("auto", one_of("direct", "fmm", "auto"))
    tolerance: float = key(1e-8, lambda v: None if 0 < v < 1 else "must be in (0, 1)")
    precision: str = key("float64", one_of("float64", "float32"))


@dataclass(frozen=True)
class Output:
    every: int = key(10, positive)
    checkpoint_every: int = key(50, positive)


@dataclass(frozen=True)
class Scene:
    name: str
    flow: Flow
    vortices: tuple
    discretization: Discretization
    time: Time
    diffusion: Diffusion = Diffusion()
    remesh: Remesh = Remesh()
    velocity: Velocity = Velocity()
    output: Output = Output()
    description: str = ""
    schema: int = SCHEMA
    source: str = "<scene>"

    @property
    def viscosity(self) -> float:
        return self.flow.viscosity

    @property
    def scheme(self) -> str:
        """The diffusion scheme in effect: none whenever the flow is inviscid."""
        if self.flow.viscosity == 0.0:
            return "none"
        return "sph" if self.diffusion.scheme == "auto" else self.diffusion.scheme

    def to_dict(self) -> dict:
        """The scene as case-file data (the effective scene, after overrides)."""
        out: dict[str, Any] = {"schema": self.schema, "name": self.name,
                               "description": self.description}
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name == "vortices":
                out["vortices"] = [v.to_dict() for v in value]
            elif hasattr(value, "__dataclass_fields__"):
                out[f.name] = {g.name: _plain(getattr(value, g.name)) for g in fields(value)}
        return out


def _plain(value):
    return list(value) if isinstance(value, tuple) else value


# ---- building ---------------------------------------------------------------

def _convert(value, annotation, source, table, name):
    def bad(why):
        return SceneError(source, table, name, f"{why} (got {value!r})")

    if annotation is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise bad("must be a number")
        if not math.isfinite(value):
            raise bad("must be finite")
        return float(value)
    if annotation is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise bad("must be an integer")
        return value
    if annotation is bool:
        if not isinstance(value, bool):
            raise bad("must be true or false")
        return value
    if annotation is str:
        if not isinstance(value, str):
            raise bad("must be a string")
        return value
    if typing.get_origin(annotation) is tuple:
        args = typing.get_args(annotation)
        if not isinstance(value, (list, tuple)) or len(value) != len(args):
            raise bad(f"must be a list of {len(args)} numbers")
        return tuple(_convert(v, a, source, table, name) for v, a in zip(value, args))
    raise TypeError(f"unsupported annotation {annotation!r}")  # pragma: no cover


def build(cls, table: Any, source: str, where: str, skip=()):
    """Instantiate the dataclass `cls` from a TOML table, naming what is wrong."""
    if not isinstance(table, dict):
        raise SceneError(source, where, None, f"must be a table, got {table!r}")
    hints = typing.get_type_hints(cls)
    known = {f.name: f for f in fields(cls) if f.name not in skip}
    unknown = sorted(set(table) - set(known))
    if unknown:
        raise SceneError(source, where, unknown[0],
                         f"unknown key; known keys are {', '.join(sorted(known))}")
    values = {}
    for name, f in known.items():
        if name not in table:
            if f.default is MISSING and f.default_factory is MISSING:
                raise SceneError(source, where, name, "missing required key")
            continue
        value = _convert(table[name], hints[name], source, where, name)
        check = f.metadata.get("check")
        problem = check(value) if check else None
        if problem:
            raise SceneError(source, where, name, f"{problem} (got {value!r})")
        values[name] = value
    return cls(**values)


TABLES = {"flow": Flow, "discretization": Discretization, "time": Time,
          "diffusion": Diffusion, "remesh": Remesh, "velocity": Velocity, "output": Output}


def from_dict(data: dict, source: str = "<scene>") -> Scene:
    """Build and validate a scene from parsed case-file data."""
    from . import initial

    top = {"schema", "name", "description", "vortices", *TABLES}
    unknown = sorted(set(data) - top)
    if unknown:
        raise SceneError(source, "", unknown[0],
                         f"unknown table or key; known ones are {', '.join(sorted(top))}")
    schema = data.get("schema", SCHEMA)
    if schema != SCHEMA:
        raise SceneError(source, "", "schema", f"unsupported schema {schema!r}; this version "
                         f"reads schema = {SCHEMA}")
    for name in ("name", "description"):
        if name in data and not isinstance(data[name], str):
            raise SceneError(source, "", name, f"must be a string (got {data[name]!r})")
    if "name" not in data:
        raise SceneError(source, "", "name", "missing required key")
    if not data["name"] or any(c in data["name"] for c in "/\\"):
        raise SceneError(source, "", "name", f"must be a non-empty name without slashes "
                         f"(got {data['name']!r})")
    for required in ("discretization", "time"):
        if required not in data:
            raise SceneError(source, required, None, "missing required table")
    tables = {name: build(cls, data.get(name, {}), source, name) for name, cls in TABLES.items()}
    t = tables["time"]
    if not t.end > t.start:
        raise SceneError(source, "time", "end", f"must be > time.start = {t.start} (got {t.end})")
    raw = data.get("vortices")
    if not isinstance(raw, list) or not raw:
        raise SceneError(source, "vortices", None, "at least one [[vortices]] entry is required")
    vortices = tuple(initial.build_element(entry, source, f"vortices[{i}]")
                     for i, entry in enumerate(raw))
    scene = Scene(name=data["name"], description=data.get("description", ""),
                  vortices=vortices, source=source, **tables)
    for i, vortex in enumerate(vortices):
        problem = vortex.check(scene)
        if problem:
            raise SceneError(source, f"vortices[{i}]", problem[0], problem[1])
    if scene.scheme == "sph" and all(v.type == "point" for v in vortices):
        raise SceneError(source, "diffusion", "scheme", "a scene of point vortices alone has no "
                         "lattice to diffuse onto with scheme 'sph'; use 'core_spreading' or a "
                         "gaussian vortex")
    return scene


def parse_value(text: str):
    """A --set value: a TOML value (1.5, true, [0, 1], "sph"), else a bare string."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def apply_overrides(data: dict, overrides: dict, source: str) -> dict:
    """Set dotted keys (`time.end`, `vortices.0.circulation`) in the case data."""
    data = _copy(data)
    for dotted, value in overrides.items():
        parts = dotted.split(".")
        if len(parts) < 2 or not all(parts):
            raise SceneError(source, "--set", dotted, "expected table.key=value")
        node = data
        for depth, part in enumerate(parts[:-1]):
            where = ".".join(parts[: depth + 1])
            if isinstance(node, list):
                if not part.isdigit() or int(part) >= len(node):
                    raise SceneError(source, "--set", dotted,
                                     f"{where!r}: no entry {part} (there are {len(node)})")
                node = node[int(part)]
            else:
                if part not in node:
                    if depth == 0 and part in TABLES:
                        node[part] = {}
                    else:
                        raise SceneError(source, "--set", dotted, f"no table {where!r}")
                node = node[part]
            if not isinstance(node, (dict, list)):
                raise SceneError(source, "--set", dotted, f"{where!r} is not a table")
        if isinstance(node, list):
            raise SceneError(source, "--set", dotted, "expected an entry index, then a key")
        node[parts[-1]] = value
    return data


def _copy(data):
    if isinstance(data, dict):
        return {k: _copy(v) for k, v in data.items()}
    if isinstance(data, list):
        return [_copy(v) for v in data]
    return data


def load_case(path, overrides: dict | None = None) -> Scene:
    """Read, override and validate a case file."""
    path = Path(path)
    source = str(path)
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise SceneError(source, "", None, "no such file") from None
    except (OSError, UnicodeDecodeError) as error:
        raise SceneError(source, "", None, f"cannot be read: {error}") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise SceneError(source, "", None, f"TOML syntax error: {error}") from None
    data = apply_overrides(data, overrides or {}, source)
    return from_dict(data, source)


def with_changes(scene: Scene, **tables) -> Scene:
    """A copy of `scene` with some tables replaced: with_changes(s, time=Time(...))."""
    return replace(scene, **tables)
