"""The velocity of F sources at M other targets, direct sum against the FMM and the
sources' own lattice (`method="mesh"`): the far wake of a cylinder run (`flow.far_wake`)
acting on its blobs, measured in one run; and the method `WakeCut.velocity` takes
(`bodies.wake.MESH_TARGETS`).

    python -m verification.measurements.far_wake_velocity [--quick]

The sources are far-wake nodes: a lattice of cell 0.4 (8 spacings of 0.05) in 10 rows
across |y| < 2 downstream of x = 14, cores 0.4, circulations of alternating sign; the
targets are blobs uniform in [-2, 14] x [-3, 3]. For each (F, M), medians of 3 of
`biot_savart.velocity(method=...)` at tolerances 1e-4 (the cylinder cases') and 1e-8 (the
default; the mesh with the nodes moved half a cell across, onto its lattice, and the
targets with them), the method `auto` takes there and the one the far wake takes.
"""

import sys

import numpy as np

from verification import pagekit
from vortexblob import biot_savart
from vortexblob.bench import median_time

TOLERANCES = (1e-4, 1e-8)
CELL = 0.4


def far_wake(count, rng):
    rows = 10
    columns = -(-count // rows)
    i, j = np.meshgrid(np.arange(columns), np.arange(rows), indexing="ij")
    nodes = np.column_stack((14.0 + CELL * i.ravel(), -2.0 + CELL * (j.ravel() + 0.5)))[:count]
    gamma = np.where(np.arange(count) % 2, 1.0, -1.0) * rng.uniform(0.5, 1.5, count) * 1e-2
    return nodes, gamma, np.full(count, CELL)


def measure(quick):
    rng = np.random.default_rng(7)
    sources = (500, 2000) if quick else (500, 1000, 2000, 4000, 8000)
    targets = (20_000,) if quick else (2_000, 5_000, 20_000, 80_000)
    rows = []
    onto = np.array([0.0, 0.5 * CELL])  # the rows' nodes onto the lattice cell (i, j)
    for tolerance in TOLERANCES:
        for m in targets:
            t = np.column_stack((rng.uniform(-2, 14, m), rng.uniform(-3, 3, m)))
            for f in sources:
                p, g, s = far_wake(f, rng)
                calls = {method: lambda method=method: biot_savart.velocity(
                    p, g, s, t, method=method, tolerance=tolerance) for method in ("direct", "fmm")}
                calls["mesh"] = lambda: biot_savart.velocity(
                    p + onto, g, s, t + onto, method="mesh", tolerance=tolerance, spacing=CELL)
                times = {}
                for method, call in calls.items():
                    call()
                    times[method] = median_time(call, 3)
                rows.append({"tolerance": tolerance, "sources": f, "targets": m, **times,
                             "auto": biot_savart.choose_method("auto", f, tolerance,
                                                               n_targets=m),
                             "far_wake": far_wake_method(f, m, tolerance)})
    return {"rows": rows}


def far_wake_method(sources, targets, tolerance) -> str:
    """The method `WakeCut.velocity` takes for `sources` nodes at `targets` points."""
    from vortexblob.bodies import wake

    mesh = targets > wake.MESH_TARGETS and tolerance >= biot_savart.MESH_TOLERANCE
    return "mesh" if mesh else "direct"


def render(f):
    def fastest(r):
        return min(("direct", "fmm", "mesh"), key=lambda k: r.get(k, np.inf))

    body = [(f"{r['tolerance']:g}", f"{r['sources']:,}", f"{r['targets']:,}",
             f"{r['sources'] * r['targets']:.2g}", f"{r['direct']:.3g}", f"{r['fmm']:.3g}",
             f"{r['mesh']:.3g}", f"{r['direct'] / r['fmm']:.2f}", f"{r['mesh'] / r['direct']:.2f}",
             fastest(r), r["auto"], r["far_wake"]) for r in f["rows"]]
    return f"""Far-wake nodes (cell and core {CELL}, 10 rows) acting on uniform targets; seconds, medians of
3:

{pagekit.table(("tolerance", "sources F", "targets M", "pairs", "direct s", "fmm s", "mesh s",
                "direct / fmm", "mesh / direct", "fastest", "auto", "far wake"), body)}
"""


if __name__ == "__main__":
    pagekit.main(sys.modules[__name__])
