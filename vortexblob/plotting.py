"""Figures of a run, drawn from its stored files alone (`vortexblob plot RUN_DIR`).

Only the orchestration imports this module, never a kernel."""

from __future__ import annotations

import json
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


class StoredRun:
    """A run folder read back from its files alone: the effective scene (run.json), the
    diagnostics rows, the first and the last particle snapshot (particles.pvd), and
    the reference point, initial invariants and scales computed from the first. Every
    blob carries the area h^2 of its lattice cell (the initial blobs and the remeshed
    ones alike), so the snapshots need not store it."""

    def __init__(self, out: Path):
        from . import analytic, diagnostics, io, theories
        from .scene import from_dict

        out = Path(out)
        self.out = out
        info = json.loads((out / "run.json").read_text())
        self.scene = from_dict(info["scene"], info.get("source", str(out / "run.json")))
        self.rows = io.read_csv(out / "diagnostics.csv")
        entries = io.read_pvd(out / "particles.pvd")
        if not entries or not self.rows:
            raise FileNotFoundError(f"{out}: no snapshot written yet")
        first, self.blobs = (self._blobs(out / name) for _, name in (entries[0], entries[-1]))
        self.time = entries[-1][0]
        self.origin = diagnostics.reference_point(first)
        self.initial_invariants = diagnostics.invariants(first, self.origin)
        self.scales = diagnostics.invariant_scales(first, self.origin)
        self.solution = analytic.solution(self.scene)
        self.theory = theories.theory(self.scene)

    def _blobs(self, path):
        from . import io
        from .blobs import Blobs

        positions, data = io.read_vtu(path)
        area = np.full(positions.shape[0], self.scene.discretization.spacing ** 2)
        return Blobs(positions, data["circulation"], data["core_radius"], area)

    def outlines(self, t=None) -> list:
        """Each body's wall, (N, 2) nodes, at its pose of time t (None: the last snapshot):
        from bodies.pvd's snapshot nearest t where the bodies move, else from the scene."""
        from . import fields, io

        index = self.out / "bodies.pvd"
        if index.exists():
            entries = io.read_pvd(index)
            t = self.time if t is None else t
            _, name = min(entries, key=lambda e: abs(e[0] - t))
            return fields.read_bodies(self.out / name)
        h = self.scene.discretization.spacing
        return [spec.build(h).nodes for spec in self.scene.bodies]

    def vorticity(self, points, blobs=None):
        """The blob field of the last snapshot (or of `blobs`) at the points."""
        from .operators import blob_field

        b = self.blobs if blobs is None else blobs
        return blob_field(np.asarray(points, float), b.positions, b.circulation, b.core_radius,
                          cutoff=self.scene.discretization.cutoff)[0]


def run_figures(out: Path):
    """vorticity.png, history.png and, for axisymmetric scenes, profile.png, and for scenes
    with a theory trajectories.png, drawn from the files of the run folder `out` alone."""
    out = Path(out)
    run = StoredRun(out)
    plt = _pyplot()
    written = []
    try:
        vorticity_figure(plt, run, out / "vorticity.png")
        history_figure(plt, run, run.rows, out / "history.png")
        written += ["vorticity.png", "history.png"]
        if run.solution is not None:
            profile_figure(plt, run, out / "profile.png")
            written.append("profile.png")
        if run.theory is not None:
            trajectory_figure(plt, run, run.rows, out / "trajectories.png")
            written.append("trajectories.png")
        if (out / "forces.csv").exists():
            forces_figure(plt, run, out / "forces.csv", out / "forces.png")
            written.append("forces.png")
    finally:
        plt.close("all")
    return written


def _field_window(run):
    if run.solution is not None:
        return run.solution.center(run.time), 3.0 * run.solution.core_radius(run.time)
    p = run.blobs.positions
    lo, hi = p.min(axis=0), p.max(axis=0)
    return 0.5 * (lo + hi), 0.5 * float((hi - lo).max()) + 3 * float(run.blobs.core_radius.max())


def vorticity_figure(plt, run, path):
    center, half = _field_window(run)
    s = np.linspace(-half, half, 121)
    gx, gy = np.meshgrid(center[0] + s, center[1] + s, indexing="ij")
    grid = np.column_stack((gx.ravel(), gy.ravel()))
    omega = run.vorticity(grid).reshape(gx.shape)
    panels = 1 if run.solution is None else 2
    fig, axes = plt.subplots(1, panels, figsize=(5.2 * panels, 4.4), squeeze=False)
    ax = axes[0, 0]
    # with bodies the wall's thin layer would set the scale: take the 99th percentile
    top = float(np.percentile(np.abs(omega), 99) if run.scene.bodies else np.abs(omega).max())
    im = ax.pcolormesh(gx, gy, omega, shading="auto", cmap="RdBu_r", vmin=-top, vmax=top)
    for nodes in run.outlines():
        ax.fill(*nodes.T, color="0.6", zorder=3)
    fig.colorbar(im, ax=ax, label="vorticity")
    ax.set_title(f"blob vorticity, t = {run.time:.4g}")
    if run.solution is not None:
        exact = run.solution.vorticity(grid, run.time).reshape(gx.shape)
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


def history_figure(plt, run, rows, path):
    t = np.array([float(r["t"]) for r in rows])
    fig, axes = plt.subplots(1, 3, figsize=(14, 4))
    init = rows[0]
    scales = run.scales
    for name in ("circulation", "impulse_x", "impulse_y"):
        values = np.array([float(r[name]) for r in rows])
        axes[0].plot(t, (values - float(init[name])) / scales[name], label=name)
    axes[0].set_title("invariant drift / scale")
    axes[0].legend()
    ang = np.array([float(r["angular_impulse"]) for r in rows])
    axes[1].plot(t, ang - ang[0], label="blobs")
    s = run.scene
    expected = [expected_angular(run, ti) - ang[0] for ti in t]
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


def expected_angular(run, t):
    from .diagnostics import expected_invariants

    s = run.scene
    return expected_invariants(run.initial_invariants, s.viscosity, s.flow.freestream,
                               t - s.time.start)["angular_impulse"]


def profile_figure(plt, run, path):
    center = run.solution.center(run.time)
    rmax = 3.0 * run.solution.core_radius(run.time)
    r = np.linspace(0.0, rmax, 200)
    line = np.column_stack((center[0] + r, np.full_like(r, center[1])))
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(r, run.solution.vorticity(line, run.time), "k-", label="analytic")
    ax.plot(r, run.vorticity(line), "r--", label="blobs")
    b = run.blobs
    rb = np.hypot(*(b.positions - center).T)
    near = rb < rmax
    ax.plot(rb[near], b.vorticity[near], ".", ms=2, alpha=0.4, label=r"particle $\Omega_i / dV_i$")
    ax.set_xlabel("r")
    ax.set_ylabel("vorticity")
    ax.set_title(f"radial profile, t = {run.time:.4g}")
    ax.legend()
    fig.tight_layout()
    _save(fig, path)


def trajectory_figure(plt, run, rows, path):
    """Each vortex's centroid over time, and the measured quantity against its theory."""
    theory = run.theory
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


def forces_figure(plt, run, csv_path, path):
    """cd and cl against time from forces.csv; for one circle in a free stream (or towed
    through fluid at rest) against T = t U / R, with the Collins-Dennis early-time series
    and, at Re = 550 or 3000, the digitised curve of Koumoutsakos & Leonard (1995); for
    the hovering ellipse at Re = 75, beside Eldredge's curves (`hover_figure`)."""
    from . import analytic, io
    from .bodies import settled

    stored = io.read_csv(csv_path)
    # the impulse rows (the total force) after the impulsive start's
    rows = settled(stored, source="impulse")
    walls = sorted({r["body"] for r in stored if r.get("source") == "wall"})
    t = np.array([float(r["t"]) for r in rows])
    cd = np.array([float(r["cd"]) for r in rows])
    cl = np.array([float(r["cl"]) for r in rows])
    scene = run.scene
    speed = float(np.hypot(*scene.flow.freestream)) or _towing_speed(scene)
    circle = len(scene.bodies) == 1 and scene.bodies[0].type == "circle" and speed > 0
    if _hovering(scene):
        return hover_figure(plt, run, rows, path)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    if circle:
        radius = scene.bodies[0].radius
        x = t * speed / radius
        ax.set_xlabel("T = t U / R")
        reynolds = 2.0 * radius * speed / scene.viscosity
        early = np.linspace(0.05, 1.0, 200)
        ax.plot(early, analytic.collins_dennis_drag(reynolds, early), "k--", lw=1,
                label="Collins & Dennis (1973) series")
        reference = analytic.kl95_drag(reynolds)
        if reference is not None:
            ax.plot(*reference, "ko", ms=3.5, mfc="none",
                    label=f"Koumoutsakos & Leonard (1995), Re = {reynolds:.0f}")
        ax.set_title(f"impulsively started cylinder, Re = U D / nu = {reynolds:.4g}")
    else:
        x = t
        ax.set_xlabel("t")
        ax.set_title(scene.name)
    ax.plot(x, cd, "C0-", lw=1.2, label="cd (vorticity impulse)")
    if rows and "cd_pressure" in rows[0]:
        surface = np.array([float(r["cd_pressure"]) + float(r["cd_friction"]) for r in rows])
        ax.plot(x, surface, "C2:", lw=1.2, label="cd (wall pressure + shear)")
    ax.plot(x, cl, "C1-", lw=1.0, label="cl")
    for k, body in enumerate(walls):  # several bodies: each one's wall estimate
        mine = settled(stored, body, source="wall")
        tb = np.array([float(r["t"]) for r in mine])
        for name, style in (("cd", "-"), ("cl", "--")):
            ax.plot(tb, [float(r[name]) for r in mine], style, color=f"C{3 + k}", lw=0.8,
                    label=f"{name} of body {body} (its wall)")
    # the scale of the run after its first twentieth (the impulsive start's 1 / sqrt(t))
    settled = np.concatenate((cd[t >= t[-1] / 20], cl[t >= t[-1] / 20])) if t.size else []
    if len(settled):
        ax.set_ylim(min(settled.min(), 0.0) - 0.1, 1.3 * max(settled.max(), 0.0) + 0.1)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    _save(fig, path)


def _towing_speed(scene) -> float:
    """The speed of one body towed at a constant velocity through fluid at rest, else 0
    (its drag is the held body's in a stream of that speed)."""
    if len(scene.bodies) != 1 or scene.bodies[0].motion is None:
        return 0.0
    m = scene.bodies[0].motion
    if m.rotation_rate or any(o.amplitude for o in m.oscillations):
        return 0.0
    return float(np.hypot(*m.velocity))


def _hovering(scene) -> bool:
    """One ellipse in fluid at rest stroking along x while it pitches, at Re = U c / nu
    of 75 (U its reference speed): Wang, Birch & Dickinson's hovering wing, which
    Eldredge's curves describe."""
    from .bodies.specs import reference_speed

    if len(scene.bodies) != 1 or scene.flow.has_freestream:
        return False
    spec = scene.bodies[0]
    axes = {o.of for o in spec.motion.oscillations} if spec.motion is not None else set()
    if spec.type != "ellipse" or not {"x", "angle"} <= axes:
        return False
    reynolds = reference_speed(spec, scene) * 2 * max(spec.semi_axes) / scene.viscosity
    return abs(reynolds / 75.0 - 1.0) < 0.01


def hover_figure(plt, run, rows, path):
    """Lift and drag of the hovering wing in Eldredge's (2007) normalisation beside his
    curves (`analytic.hover_coefficients`), against t / T."""
    from . import analytic
    from .bodies.specs import reference_speed

    scene = run.scene
    spec = scene.bodies[0]
    stroke = next(o for o in spec.motion.oscillations if o.of == "x")
    t = np.array([float(r["t"]) for r in rows])
    fx = np.array([float(r["fx"]) for r in rows])
    fy = np.array([float(r["fy"]) for r in rows])
    motion = spec.motion_of(scene.time.start)
    u = np.array([motion(ti).velocity[0] for ti in t])
    phase, cl, cd = analytic.hover_coefficients(
        t - scene.time.start, fx, fy, reference_speed(spec, scene), 2 * max(spec.semi_axes),
        1.0 / stroke.frequency, u)
    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for ax, name, mine in ((axes[0], "cl", cl), (axes[1], "cd", cd)):
        ax.plot(*analytic.eldredge_hover(name), "k-", lw=1.0, label="Eldredge (2007)")
        ax.plot(phase, mine, "C0-", lw=1.0, label=f"{scene.name} (vorticity impulse)")
        ax.set_ylabel({"cl": "lift / (0.6 U^2 c)", "cd": "drag / (0.7 U^2 c)"}[name])
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        ax.set_ylim(-2.5, 3.0)
    axes[1].set_xlabel("t / T")
    axes[0].set_title("hovering ellipse, Re = 75: Wang, Birch & Dickinson kinematics")
    fig.tight_layout()
    _save(fig, path)


#: Frames of `vortexblob plot --movie` drawn from particle snapshots use this many grid
#: points a side.
MOVIE_GRID = 161


def movie(out: Path, fps=6) -> list:
    """vorticity.gif (and vorticity.mp4 where ffmpeg is found): one frame per snapshot,
    from fields.pvd when the run wrote fields, else the blob field of each particle
    snapshot on one window; one colour scale for every frame, the time in the title,
    bodies drawn. From the stored files alone."""
    from matplotlib import animation

    from . import fields, io

    out = Path(out)
    run = StoredRun(out)
    frames = []
    if (out / "fields.pvd").exists():
        from scipy.interpolate import RegularGridInterpolator

        stored = [(t, *fields.read(out / name)) for t, name in io.read_pvd(out / "fields.pvd")]
        # the automatic extent grows with the blobs: every frame on the largest grid
        _, xs, ys, _ = max(stored, key=lambda f: len(f[1]) * len(f[2]))
        gy, gx = np.meshgrid(ys, xs, indexing="ij")
        for t, fx, fy, data in stored:
            omega = data["vorticity"]
            if omega.shape != gx.shape or not (np.array_equal(fx, xs) and np.array_equal(fy, ys)):
                omega = RegularGridInterpolator((fy, fx), omega, bounds_error=False,
                                                fill_value=0.0)((gy, gx))
            frames.append((t, xs, ys, omega))
    else:
        center, half = _field_window(run)
        s = np.linspace(-half, half, MOVIE_GRID)
        gx, gy = np.meshgrid(center[0] + s, center[1] + s, indexing="xy")
        grid = np.column_stack((gx.ravel(), gy.ravel()))
        for t, name in io.read_pvd(out / "particles.pvd"):
            blobs = run._blobs(out / name)
            omega = run.vorticity(grid, blobs) if len(blobs) else np.zeros(len(grid))
            frames.append((t, center[0] + s, center[1] + s, omega.reshape(gx.shape)))
    values = np.concatenate([np.abs(f[3]).ravel() for f in frames])
    top = float(np.percentile(values, 99.5) if run.scene.bodies else values.max()) or 1.0
    plt = _pyplot()
    written = []
    try:
        fig, ax = plt.subplots(figsize=(6.4, 5.0))
        t0, xs, ys, omega = frames[0]
        image = ax.pcolormesh(xs, ys, omega, shading="auto", cmap="RdBu_r", vmin=-top,
                              vmax=top)
        fig.colorbar(image, ax=ax, label="vorticity")
        walls = [ax.fill(*nodes.T, color="0.6", zorder=3)[0] for nodes in run.outlines(t0)]
        moving = (out / "bodies.pvd").exists()
        ax.set_aspect("equal")
        ax.set_xlabel("x")
        ax.set_ylabel("y")
        title = ax.set_title("")

        def draw(k):
            t, xs, ys, omega = frames[k]
            image.set_array(omega.ravel())
            title.set_text(f"{run.scene.name}: vorticity, t = {t:.4g}")
            if moving:  # each body at its pose of the frame
                for patch, nodes in zip(walls, run.outlines(t)):
                    patch.set_xy(nodes)
            return image, title, *walls

        clip = animation.FuncAnimation(fig, draw, frames=len(frames), blit=False)
        from .io import atomic_path

        with atomic_path(out / "vorticity.gif") as tmp:
            clip.save(tmp, writer=animation.PillowWriter(fps=fps))
        written.append("vorticity.gif")
        if animation.FFMpegWriter.isAvailable():
            with atomic_path(out / "vorticity.mp4") as tmp:
                clip.save(tmp, writer=animation.FFMpegWriter(fps=fps))
            written.append("vorticity.mp4")
    finally:
        plt.close("all")
    return written
