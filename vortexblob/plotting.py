"""Figures of a run. Only the orchestration imports this module, never a kernel."""

from __future__ import annotations

from pathlib import Path

import numpy as np


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path: Path):
    from .io import atomic_path

    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png")


def run_figures(sim, rows, out: Path):
    """vorticity.png, history.png and, for axisymmetric scenes, profile.png."""
    plt = _pyplot()
    try:
        vorticity_figure(plt, sim, out / "vorticity.png")
        history_figure(plt, sim, rows, out / "history.png")
        if sim.solution is not None:
            profile_figure(plt, sim, out / "profile.png")
        if sim.theory is not None:
            trajectory_figure(plt, sim, rows, out / "trajectories.png")
    finally:
        plt.close("all")


def _field_window(sim):
    if sim.solution is not None:
        return sim.solution.center(sim.time), 3.0 * sim.solution.core_radius(sim.time)
    p = sim.blobs.positions
    lo, hi = p.min(axis=0), p.max(axis=0)
    return 0.5 * (lo + hi), 0.5 * float((hi - lo).max()) + 3 * float(sim.blobs.core_radius.max())


def vorticity_figure(plt, sim, path):
    center, half = _field_window(sim)
    s = np.linspace(-half, half, 121)
    gx, gy = np.meshgrid(center[0] + s, center[1] + s, indexing="ij")
    grid = np.column_stack((gx.ravel(), gy.ravel()))
    omega = sim.vorticity(grid).reshape(gx.shape)
    panels = 1 if sim.solution is None else 2
    fig, axes = plt.subplots(1, panels, figsize=(5.2 * panels, 4.4), squeeze=False)
    ax = axes[0, 0]
    im = ax.pcolormesh(gx, gy, omega, shading="auto", cmap="RdBu_r",
                       vmin=-np.abs(omega).max(), vmax=np.abs(omega).max())
    fig.colorbar(im, ax=ax, label="vorticity")
    ax.set_title(f"blob vorticity, t = {sim.time:.4g}")
    if sim.solution is not None:
        exact = sim.solution.vorticity(grid, sim.time).reshape(gx.shape)
        ax = axes[0, 1]
        err = (omega - exact) / np.abs(exact).max()
        im = ax.pcolormesh(gx, gy, err, shading="auto", cmap="PuOr")
        fig.colorbar(im, ax=ax, label="(blob - exact) / max|exact|")
        ax.set_title("error against the analytic vorticity")
    for ax in axes[0]:
        ax.set_aspect("equal")
        ax.set_xlabel("x")
        ax.set_ylabel("y")
    fig.tight_layout()
    _save(fig, path)


def history_figure(plt, sim, rows, path):
    t = np.array([float(r["t"]) for r in rows])
    fig, axes = plt.subplots(1, 3, figsize=(14, 4))
    init = rows[0]
    scales = sim.scales
    for name in ("circulation", "impulse_x", "impulse_y"):
        values = np.array([float(r[name]) for r in rows])
        axes[0].plot(t, (values - float(init[name])) / scales[name], label=name)
    axes[0].set_title("invariant drift / scale")
    axes[0].legend()
    ang = np.array([float(r["angular_impulse"]) for r in rows])
    axes[1].plot(t, ang - ang[0], label="blobs")
    s = sim.scene
    expected = [sim_expected(sim, ti) - ang[0] for ti in t]
    axes[1].plot(t, expected, "k--", label="exact")
    axes[1].set_title("angular impulse growth")
    axes[1].legend()
    err = [r.get("error_l2") for r in rows]
    if all(e not in (None, "") for e in err):
        axes[2].semilogy(t, [float(e) for e in err], label="L2")
        axes[2].semilogy(t, [float(r["error_linf"]) for r in rows], label="Linf")
        axes[2].legend()
        axes[2].set_title("relative vorticity error")
    else:
        axes[2].set_title("no analytic solution for this scene")
    for ax in axes:
        ax.set_xlabel("t")
    fig.suptitle(s.name)
    fig.tight_layout()
    _save(fig, path)


def sim_expected(sim, t):
    from .diagnostics import expected_invariants

    s = sim.scene
    return expected_invariants(sim.initial_invariants, s.viscosity, s.flow.freestream,
                               t - s.time.start)["angular_impulse"]


def profile_figure(plt, sim, path):
    center = sim.solution.center(sim.time)
    rmax = 3.0 * sim.solution.core_radius(sim.time)
    r = np.linspace(0.0, rmax, 200)
    line = np.column_stack((center[0] + r, np.full_like(r, center[1])))
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(r, sim.solution.vorticity(line, sim.time), "k-", label="analytic")
    ax.plot(r, sim.vorticity(line), "r--", label="blobs")
    b = sim.blobs
    rb = np.hypot(*(b.positions - center).T)
    near = rb < rmax
    ax.plot(rb[near], b.vorticity[near], ".", ms=2, alpha=0.4, label=r"particle $\Omega_i / dV_i$")
    ax.set_xlabel("r")
    ax.set_ylabel("vorticity")
    ax.set_title(f"radial profile, t = {sim.time:.4g}")
    ax.legend()
    fig.tight_layout()
    _save(fig, path)


def trajectory_figure(plt, sim, rows, path):
    """Each vortex's centroid over time, and the measured quantity against its theory."""
    theory = sim.theory
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    k = 1
    while f"vortex{k}_x" in rows[0]:
        x = [float(r[f"vortex{k}_x"]) for r in rows]
        y = [float(r[f"vortex{k}_y"]) for r in rows]
        axes[0].plot(x, y, "-", label=f"vortex {k}")
        axes[0].plot(x[0], y[0], "ko", ms=3)
        k += 1
    axes[0].set_aspect("equal")
    axes[0].set_title("centroid trajectories")
    axes[0].legend()
    t = np.array([float(r["t"]) for r in rows])
    y = np.array([float(r[theory.column]) for r in rows])
    axes[1].plot(t, y, "o", ms=3, label="measured")
    if hasattr(theory, "onset"):
        onset = theory.onset(rows)
        if onset is not None:
            axes[1].axvline(onset, color="k", ls="--", label="onset of merging")
    else:
        axes[1].plot(t, y[0] + theory.expected * (t - t[0]), "k--", label="theory")
    axes[1].set_xlabel("t")
    axes[1].set_ylabel(theory.column)
    axes[1].set_title(theory.quantity)
    axes[1].legend()
    fig.tight_layout()
    _save(fig, path)
