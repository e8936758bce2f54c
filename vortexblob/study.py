"""Parameter studies on Dask: `vortexblob study STUDY.toml [--scheduler ADDRESS] [--out DIR]
[--plot-only]`.

A study file names a base case and the axes to sweep; every combination of the axis
values is one point, run as one task on dask.distributed (a local cluster, one
single-threaded worker per core, unless a scheduler address is given). Running writes
results.csv; `plot` reads only results.csv.
"""

from __future__ import annotations

import itertools
import math
import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import io as vio
from .scene import SceneError, load_case

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

STATUSES = ("ok", "unstable", "refused", "failed")
EFFECTIVE = ("scheme", "remesh_kernel", "spacing", "overlap", "dt", "viscosity", "integrator",
             "diffusion_number")
RESULTS = ("status", "error_l2", "error_linf", "circulation_drift", "angular_growth_error",
           "wall_seconds", "n_blobs", "message")


@dataclass(frozen=True)
class Study:
    name: str
    case: Path
    axes: dict
    source: str

    def points(self) -> list[dict]:
        keys = list(self.axes)
        return [dict(zip(keys, values)) for values in itertools.product(*self.axes.values())]


def load_study(path) -> Study:
    """Read and check a study file; every point must be a valid case."""
    path = Path(path)
    source = str(path)
    try:
        data = tomllib.loads(path.read_text())
    except FileNotFoundError:
        raise SceneError(source, "", None, "no such file") from None
    except tomllib.TOMLDecodeError as error:
        raise SceneError(source, "", None, f"TOML syntax error: {error}") from None
    unknown = sorted(set(data) - {"schema", "name", "case", "axes", "description"})
    if unknown:
        raise SceneError(source, "", unknown[0], "unknown key; known keys are axes, case, "
                         "description, name, schema")
    for key in ("name", "case"):
        if not isinstance(data.get(key), str):
            raise SceneError(source, "", key, "missing or not a string")
    axes = data.get("axes")
    if not isinstance(axes, dict) or not axes:
        raise SceneError(source, "axes", None, "a table of at least one axis is required")
    for key, values in axes.items():
        if not isinstance(values, list) or not values:
            raise SceneError(source, "axes", key, f"must be a non-empty list (got {values!r})")
    case = Path(data["case"])
    case = case if case.is_absolute() else path.parent / case
    study = Study(data["name"], case, axes, source)
    for point in study.points():
        try:
            load_case(case, point)
        except SceneError as error:
            raise SceneError(source, "axes", ", ".join(f"{k}={v!r}" for k, v in point.items()),
                             f"this point is not a valid case: {error}") from None
    return study


def run_point(case, overrides) -> dict:
    """One study point: the swept values, the effective settings and the results."""
    import numba

    from .simulation import NumericalFailure, Simulation

    row = dict(overrides)
    scene = load_case(case, overrides)
    d, t = scene.discretization, scene.time
    row.update(scheme=scene.scheme, remesh_kernel=scene.remesh.kernel, spacing=d.spacing,
               overlap=d.overlap, dt=t.dt,
               viscosity=scene.viscosity, integrator=t.integrator,
               diffusion_number=scene.viscosity * t.dt / d.spacing ** 2)
    threads = numba.get_num_threads()
    numba.set_num_threads(1)  # one task per core; the results do not depend on it
    t0 = time.perf_counter()
    try:
        sim = Simulation(scene)
    except NumericalFailure as error:
        row.update(status="refused", message=str(error))
    else:
        try:
            summary = sim.run()
        except NumericalFailure as error:
            row.update(status="unstable", message=str(error), n_blobs=len(sim.blobs))
        except Exception as error:  # a study records a crash and goes on
            row.update(status="failed", message=f"{type(error).__name__}: {error}")
        else:
            inv = summary["invariants"]
            row.update(status="ok", error_l2=summary["error"]["l2"],
                       error_linf=summary["error"]["linf"],
                       circulation_drift=inv["circulation"]["relative_error"],
                       angular_growth_error=inv["angular_impulse"].get("growth_relative_error"),
                       n_blobs=summary["n_blobs"], message="")
    finally:
        numba.set_num_threads(threads)
    row["wall_seconds"] = time.perf_counter() - t0
    return row


def run(study: Study, out: Path, scheduler: str | None = None, progress=False) -> list[dict]:
    """Run every point on Dask and write out/results.csv."""
    from dask.distributed import Client, LocalCluster, as_completed
    from tqdm import tqdm

    out.mkdir(parents=True, exist_ok=True)
    cluster = None
    if scheduler:
        client = Client(scheduler)
    else:
        cluster = LocalCluster(n_workers=os.cpu_count() or 1, threads_per_worker=1,
                               processes=True, dashboard_address=None)
        client = Client(cluster)
    try:
        points = study.points()
        futures = client.map(run_point, [str(study.case)] * len(points), points, pure=False)
        index = {f.key: k for k, f in enumerate(futures)}
        rows = [None] * len(points)
        for future in tqdm(as_completed(futures), total=len(futures), disable=not progress,
                           unit="point", leave=False):
            rows[index[future.key]] = future.result()
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    columns = list(study.axes) + [c for c in EFFECTIVE + RESULTS if c not in study.axes]
    vio.write_csv(out / "results.csv", rows, columns)
    return rows


def _float(value):
    try:
        return float(value)
    except (TypeError, ValueError):
        return math.nan


def pareto_front(costs, errors):
    """Indices of the points no other point beats in both cost and error."""
    order = np.lexsort((errors, costs))
    front, best = [], math.inf
    for k in order:
        if errors[k] < best:
            front.append(k)
            best = errors[k]
    return front


def _group(row) -> str:
    """The legend entry of a result: its scheme, and its remeshing kernel where recorded."""
    kernel = row.get("remesh_kernel")
    return row["scheme"] if not kernel else f"{row['scheme']} / {kernel}"


def plot(out: Path):
    """pareto.png, convergence.png and stability.png from out/results.csv alone."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = vio.read_csv(out / "results.csv")
    ok = [r for r in rows if r["status"] == "ok" and r["error_l2"] not in ("", None)]
    schemes = sorted({r["scheme"] for r in rows})
    groups = sorted({_group(r) for r in ok})
    if ok:
        wall = np.array([_float(r["wall_seconds"]) for r in ok])
        err = np.array([_float(r["error_l2"]) for r in ok])
        fig, ax = plt.subplots(figsize=(6.5, 4.5))
        for group in groups:
            sel = [k for k, r in enumerate(ok) if _group(r) == group]
            ax.loglog(wall[sel], err[sel], "o", label=group)
        front = pareto_front(wall, err)
        ax.loglog(wall[front], err[front], "k-", lw=1, label="Pareto front")
        ax.set_xlabel("wall seconds")
        ax.set_ylabel("relative L2 error")
        ax.legend()
        fig.tight_layout()
        fig.savefig(out / "pareto.png", dpi=110)
        plt.close(fig)
        fig, ax = plt.subplots(figsize=(6.5, 4.5))
        for group in groups:
            sel = [r for r in ok if _group(r) == group]
            h = np.array([_float(r["spacing"]) for r in sel])
            e = np.array([_float(r["error_l2"]) for r in sel])
            label = group
            if np.unique(h).size >= 2:
                label += f" (order {np.polyfit(np.log(h), np.log(e), 1)[0]:.2f})"
            ax.loglog(h, e, "o-", label=label)
        ax.set_xlabel("spacing h")
        ax.set_ylabel("relative L2 error")
        ax.legend()
        fig.tight_layout()
        fig.savefig(out / "convergence.png", dpi=110)
        plt.close(fig)
    fig, axes = plt.subplots(1, max(1, len(schemes)), figsize=(4.5 * max(1, len(schemes)), 4),
                             squeeze=False)
    markers = {"ok": ("o", "tab:green"), "unstable": ("x", "tab:red"),
               "refused": ("s", "tab:orange"), "failed": ("*", "k")}
    for ax, scheme in zip(axes[0], schemes):
        for status, (marker, color) in markers.items():
            sel = [r for r in rows if r["scheme"] == scheme and r["status"] == status]
            if sel:
                ax.semilogx([_float(r["diffusion_number"]) for r in sel],
                            [_float(r["overlap"]) for r in sel], marker, color=color,
                            label=status, ls="")
        ax.set_title(scheme)
        ax.set_xlabel("nu dt / h^2")
        ax.set_ylabel("overlap")
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "stability.png", dpi=110)
    plt.close(fig)
