"""What the measurements share: the registry of the pages' sections, Markdown tables,
fitted orders, Lamb-Oseen scenes, runs of the shipped cases, and the machine a
measurement ran on.

A section of a page is a module of the page's package (`verification.sections` for
docs/verification.md, `verification.bodies` for docs/bodies.md) that defines
`measure(quick) -> dict` (the facts, JSON-serialisable) and `render(facts) -> str` (the
Markdown written from those facts alone) and declares itself with `section(name, heading,
order, measure, render)`; `python -m verification` measures the sections and assembles
the page in their order.

A section declared with `groups` keeps its facts in named groups, each with the machine
and commit it was measured at: `measure` returns {group: facts} and `render` reads
{group: {"machine": ..., "facts": ...}}. The groups named in `records` are facts of older
code that no run of this tree repeats (the rows "before the images" and the like): a new
measurement keeps them as stored.
"""

from __future__ import annotations

import inspect
import json
import logging
import math
import os
import platform
import subprocess
import tempfile
import time
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
CASES = ROOT / "cases"


@dataclass(frozen=True)
class Section:
    """A section of a page: its facts are docs/PAGE/NAME.json, its heading the heading of
    that `level` on the page, and the sections stand on the page by ascending `order`.

    `groups` names the section's groups of facts (what each is, for the line that says
    where they were measured; empty for a section of one group), `records` the groups a
    new measurement keeps, and `cost_s` the seconds `measure(False)` takes on the 2-core
    machine (None where not estimated)."""

    name: str
    heading: str
    order: int
    measure: Callable[[bool], dict]
    render: Callable[[dict], str]
    level: int = 2
    groups: dict = field(default_factory=dict)
    records: tuple = ()
    cost_s: float | None = None

    @property
    def package(self) -> str:
        """The package of the section's module: which page it is on."""
        return self.measure.__module__.rpartition(".")[0]


#: The declared sections by name (filled as the modules of the pages' packages load).
SECTIONS: dict[str, Section] = {}


def section(name, heading, order, measure, render, **options) -> Section:
    """Declare a section of a page (`options`: level, groups, records, cost_s); a name
    taken by another module, or an order taken on the same page, is refused."""
    declared = Section(name, heading, order, measure, render, **options)
    for other in SECTIONS.values():
        if other.measure.__module__ != measure.__module__ and (
                other.name == name or (other.order == order
                                       and other.package == declared.package)):
            raise ValueError(f"section {name!r} (order {order}): taken by {other.name!r} "
                             f"(order {other.order}) of {other.measure.__module__}")
    SECTIONS[name] = declared
    return declared


def modules(package) -> list[str]:
    """The names of the modules of `package` (a package module)."""
    import pkgutil

    return sorted(info.name for info in pkgutil.iter_modules(package.__path__))


def load(package) -> list[Section]:
    """Every section declared by the modules of `package`, in page order."""
    import importlib

    for name in modules(package):
        importlib.import_module(f"{package.__name__}.{name}")
    return sorted((s for s in SECTIONS.values() if s.package == package.__name__),
                  key=lambda s: s.order)


def check_groups(section, groups):
    """ValueError unless `section` measures named groups and knows each of `groups`."""
    if not section.groups or "groups" not in inspect.signature(section.measure).parameters:
        raise ValueError(f"{section.name}: its measure() takes no groups; measure the "
                         "whole section")
    unknown = sorted(set(groups) - set(section.groups))
    if unknown:
        raise ValueError(f"{section.name}: unknown group(s) {', '.join(unknown)}; known: "
                         f"{', '.join(section.groups)}")


def measured(section, quick, stored=None, groups=None) -> dict:
    """What a measurement of `section` stores: its facts with the machine, date, commit
    and seconds; for a section of groups, one entry per group, the `records` kept from
    `stored` (the facts stored before). `groups` (names) measures only those groups of a
    section whose `measure` takes them (`measure(quick, groups)`), and keeps every other
    group from `stored` as it was, with the commit and cost it names."""
    if groups is not None:
        check_groups(section, groups)
    info = machine()
    t0 = time.perf_counter()
    facts = section.measure(quick) if groups is None else section.measure(quick, groups=groups)
    info["seconds"] = round(time.perf_counter() - t0, 1)
    info["quick"] = quick
    if not section.groups:
        return {"machine": info, "facts": facts}
    unknown = sorted(set(facts) - set(section.groups))
    if unknown:
        raise ValueError(f"{section.name}: measure() returned undeclared groups {unknown}")
    before = (stored or {}).get("groups", {})
    out = {}
    for name in section.groups:
        if name in facts:
            out[name] = {"machine": info, "facts": facts[name]}
        elif (name in section.records or groups is not None) and name in before:
            out[name] = before[name]
    return {"groups": out}


def facts_of(stored) -> dict:
    """What a section's `render` reads from its stored facts."""
    return stored["groups"] if "groups" in stored else stored["facts"]


def table(columns, rows) -> str:
    """A Markdown table; each row a sequence of cells, written with str()."""
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join("" if c is None else str(c) for c in row) + " |"
              for row in rows]
    return "\n".join(lines)


def e(x, digits=2) -> str:
    """x in exponent notation with `digits` decimals ('' for None)."""
    return "" if x is None else f"{x:.{digits}e}"


def g(x, digits=3) -> str:
    """x to `digits` significant figures ('' for None)."""
    return "" if x is None else f"{x:.{digits}g}"


def pct(x, digits=2) -> str:
    return f"{100.0 * x:.{digits}g} %"


def order(spacings, errors) -> float:
    """The slope of log(error) against log(spacing)."""
    return float(np.polyfit(np.log(spacings), np.log(errors), 1)[0])


def local_orders(spacings, errors) -> list:
    return [math.log(errors[i] / errors[i + 1]) / math.log(spacings[i] / spacings[i + 1])
            for i in range(len(errors) - 1)]


def median(values):
    return float(np.median(values))


def lamb_oseen(scheme="sph", *, nu=0.01, h=0.04, overlap=1.0, start=1.0, end=2.0, dt=0.02,
               integrator="rk2", remesh=5, kernel="m4p", threshold=1e-8, **extra):
    """A Lamb-Oseen scene (Gamma = 1 at the origin) as a case dictionary's scene."""
    from vortexblob import scene as sc

    case = {"name": "lamb_oseen_page", "flow": {"viscosity": nu},
            "vortices": [{"type": "lamb_oseen", "circulation": 1.0}],
            "discretization": {"spacing": h, "overlap": overlap, "threshold": threshold},
            "diffusion": {"scheme": scheme},
            "time": {"start": start, "end": end, "dt": dt, "integrator": integrator},
            "remesh": {"every": remesh, "kernel": kernel}}
    for key, value in extra.items():
        table_name, name = key.split("__")
        case.setdefault(table_name, {})[name] = value
    return sc.from_dict(case, "<page>")


def run_scene(scene) -> tuple[dict, float]:
    """Run a scene in this process: its summary and the wall seconds of the whole run."""
    from vortexblob import Simulation

    t0 = time.perf_counter()
    summary = Simulation(scene).run()
    return summary, time.perf_counter() - t0


def run_case(name, overrides=None, out=None) -> dict:
    """Run cases/NAME.toml with `--set` style overrides into `out` (a temporary folder
    when None) and return its summary.json as written."""
    from vortexblob import load_case

    return run_to_summary(load_case(CASES / f"{name}.toml", overrides or {}), out)


def run_to_summary(scene, out=None) -> dict:
    """Run a scene with its outputs into `out` (a temporary folder when None) and return
    the summary.json it wrote."""
    from vortexblob import Simulation

    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(out or tmp)
        Simulation(scene).run(out=folder, force=True)
        return json.loads((folder / "summary.json").read_text())


def case_value(name, dotted):
    """A key of a shipped case file, e.g. case_value("lamb_oseen", "time.dt")."""
    value = tomllib.loads((CASES / f"{name}.toml").read_text())
    for part in dotted.split("."):
        value = value[part]
    return value


def cli(*args, timeout=3600) -> float:
    """Run `vortexblob ARGS` in a subprocess; its wall seconds (raises on failure)."""
    import sys

    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "vortexblob", *map(str, args)], cwd=ROOT,
                   check=True, capture_output=True, text=True, timeout=timeout)
    return time.perf_counter() - t0


def machine() -> dict:
    """Where and when a measurement ran."""
    import numba

    try:
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT,
                                capture_output=True, text=True).stdout.strip()
        # uncommitted changes to the code (docs/ is what the measurements themselves
        # write: the facts and the pages of the sections measured before this one)
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no", "--",
                                ".", ":(exclude)docs"],
                               cwd=ROOT, capture_output=True, text=True).stdout.strip()
        commit += "+" if dirty else ""  # measured on uncommitted changes to that commit
    except OSError:
        commit = ""
    return {"date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
            "cores": os.cpu_count(), "numba_threads": numba.config.NUMBA_NUM_THREADS,
            "python": platform.python_version(), "commit": commit}


def commit_words(commit) -> str:
    """A measured commit as the pages name it ("X+": commit X with uncommitted changes)."""
    if not commit or commit == "unknown":
        return "an unknown commit"
    if commit.endswith("+"):
        return f"commit {commit[:-1]} with uncommitted changes"
    return f"commit {commit}"


def quiet():
    logging.basicConfig(level=logging.ERROR)
    logging.getLogger("vortexblob").setLevel(logging.ERROR)


def main(module, argv=None):
    """The command line of a section or a measurement: print render(measure(quick))."""
    import argparse

    parser = argparse.ArgumentParser(description=(module.__doc__ or "").splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="small sizes, for a smoke run")
    args = parser.parse_args(argv)
    quiet()
    declared = [s for s in SECTIONS.values() if s.measure.__module__ == module.__name__]
    if declared and declared[0].groups:
        print(module.render(facts_of(measured(declared[0], args.quick))))
    else:
        print(module.render(module.measure(args.quick)))
