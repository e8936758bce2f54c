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


def _save(fig, path: Path, dpi=110):
    from .io import atomic_path

    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=dpi, format="png")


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


def run_figures(out: Path, contours=False, streamlines=None):
    """vorticity.png (with contour lines, and streamlines of the velocity(run, points)
    `streamlines`, if asked: `vorticity_figure`),
    history.png and, for axisymmetric scenes, profile.png, and for scenes with a theory
    trajectories.png, drawn from the files of the run folder `out` alone."""
    out = Path(out)
    run = StoredRun(out)
    plt = _pyplot()
    written = []
    try:
        vorticity_figure(plt, run, out / "vorticity.png", contours, streamlines)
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


#: A figure's pixel is the run's spacing, up to this many pixels along the longer side.
FIELD_PIXELS = 900
#: ... and at least this many: a small frame is sampled finer than the spacing.
FIELD_MIN_PIXELS = 241
#: The frame holds the blobs whose vorticity is above this fraction of the peak, and the
#: bodies, with a margin of FRAME_MARGIN of its size (and three core radii).
FRAME_FRACTION = 2e-3
FRAME_MARGIN = 0.05
#: With bodies, the colour scale is symmetric and clipped at this percentile of |omega|
#: over the pixels above FRAME_FRACTION of the peak: the wall's thin layer would set it
#: otherwise and the wake would be white.
CLIP_PERCENTILE = 98.0


def field_window(run, blobs=None, outlines=()):
    """(lower-left corner, upper-right corner) of the frame: around the analytic solution
    (three core radii) where the scene has one, else around where the vorticity is."""
    if run.solution is not None:
        center = np.asarray(run.solution.center(run.time), float)
        half = 3.0 * run.solution.core_radius(run.time)
        return center - half, center + half
    b = run.blobs if blobs is None else blobs
    omega = np.abs(b.vorticity)
    keep = omega > FRAME_FRACTION * omega.max() if omega.size and omega.max() > 0 else None
    points = [b.positions[keep]] if keep is not None and keep.any() else [b.positions]
    points += [np.asarray(nodes, float) for nodes in outlines]
    points = np.concatenate(points) if points else np.zeros((1, 2))
    lo, hi = points.min(axis=0), points.max(axis=0)
    margin = FRAME_MARGIN * float((hi - lo).max()) + 3.0 * float(b.core_radius.max(initial=0.0))
    return lo - margin, hi + margin


def _union(windows):
    lo = np.min([w[0] for w in windows], axis=0)
    hi = np.max([w[1] for w in windows], axis=0)
    return lo, hi


def field_grid(run, window, pixels=FIELD_PIXELS):
    """(xs, ys) of a grid over `window` whose step is the run's spacing, coarser where the
    longer side would have over `pixels` points, finer where it would have under
    FIELD_MIN_PIXELS."""
    lo, hi = window
    extent = float((hi - lo).max())
    h = run.scene.discretization.spacing
    step = min(max(h, extent / pixels), extent / (FIELD_MIN_PIXELS - 1)) if extent > 0 else h
    return _axes(window, step)


def _axes(window, step):
    """(xs, ys) at `step` from the window's lower-left corner to its upper-right one."""
    lo, hi = window
    return (np.arange(lo[0], hi[0] + 0.5 * step, step),
            np.arange(lo[1], hi[1] + 0.5 * step, step))


def _vorticity_grid(run, xs, ys, blobs=None):
    gx, gy = np.meshgrid(xs, ys, indexing="xy")
    grid = np.column_stack((gx.ravel(), gy.ravel()))
    b = run.blobs if blobs is None else blobs
    omega = run.vorticity(grid, b) if len(b) else np.zeros(len(grid))
    return grid, omega.reshape(gx.shape)


def colour_limit(run, omega) -> float:
    """The symmetric colour scale's end: the peak without bodies, the CLIP_PERCENTILE of
    the pixels that hold vorticity with them."""
    magnitude = np.abs(np.asarray(omega))
    peak = float(magnitude.max()) if magnitude.size else 0.0
    if peak == 0.0:
        return 1.0
    if not run.scene.bodies:
        return peak
    return float(np.percentile(magnitude[magnitude > FRAME_FRACTION * peak], CLIP_PERCENTILE))


def _figure_size(xs, ys, panels=1, width=6.4):
    """Inches of a figure of `panels` field panels side by side, each `width` wide, of the
    grid's aspect (bounded so that a long wake stays readable)."""
    aspect = float(np.clip((ys[-1] - ys[0]) / max(xs[-1] - xs[0], 1e-300), 0.25, 2.0))
    return (width * panels + 1.2 * panels, max(2.4, 0.8 * width * aspect + 0.9))


def field_panel(ax, fig, xs, ys, omega, top, outlines, label="vorticity", cmap="RdBu_r",
                contours=False):
    """One field on `ax` as an image of its grid, pixel for pixel, with the bodies drawn
    and, optionally, contour lines of the field."""
    step = xs[1] - xs[0] if len(xs) > 1 else 1.0
    extent = (xs[0] - step / 2, xs[-1] + step / 2, ys[0] - step / 2, ys[-1] + step / 2)
    image = ax.imshow(omega, origin="lower", extent=extent, cmap=cmap, vmin=-top, vmax=top,
                      interpolation="nearest")
    if contours:
        levels = top * np.array([-0.5, -0.2, -0.05, 0.05, 0.2, 0.5])
        ax.contour(xs, ys, omega, levels=levels, colors="k", linewidths=0.4)
    for nodes in outlines:
        ax.fill(*np.asarray(nodes).T, color="0.6", zorder=3)
    fig.colorbar(image, ax=ax, label=label, shrink=0.85)
    ax.set_xlim(extent[:2])
    ax.set_ylim(extent[2:])
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    return image


def vorticity_figure(plt, run, path, contours=False, streamlines=None):
    """The last snapshot's vorticity at the run's resolution (`field_grid`), framed on
    where it is, bodies at their pose; beside it the error against the analytic vorticity
    where the scene has one; `contours` adds contour lines of the vorticity, `streamlines`
    (None, or velocity(run, points)) the streamlines of that velocity (`velocity_grid`)."""
    outlines = run.outlines()
    window = field_window(run, outlines=outlines)
    xs, ys = field_grid(run, window)
    grid, omega = _vorticity_grid(run, xs, ys)
    panels = 1 if run.solution is None else 2
    fig, axes = plt.subplots(1, panels, figsize=_figure_size(xs, ys, panels), squeeze=False)
    ax = axes[0, 0]
    field_panel(ax, fig, xs, ys, omega, colour_limit(run, omega), outlines, contours=contours)
    if streamlines:
        ax.streamplot(*velocity_grid(run, window, streamlines), color="k", linewidth=0.4,
                      density=1.2, arrowsize=0.6)
    step = xs[1] - xs[0]
    ax.set_title(f"vorticity, t = {run.time:.4g} (pixel {step:.3g}, spacing "
                 f"{run.scene.discretization.spacing:.3g})", fontsize=9)
    if run.solution is not None:
        exact = run.solution.vorticity(grid, run.time).reshape(omega.shape)
        err = (omega - exact) / np.abs(exact).max()
        field_panel(axes[0, 1], fig, xs, ys, err, float(np.abs(err).max()) or 1.0, outlines,
                    label="(blob - exact) / max|exact|", cmap="PuOr")
        axes[0, 1].set_title("error against the analytic vorticity", fontsize=9)
    fig.tight_layout()
    _save(fig, path, dpi=_dpi(fig, axes[0, 0], len(xs)))


def _dpi(fig, ax, pixels) -> float:
    """The resolution at which the axes are at least `pixels` wide (110 at the least)."""
    fig.canvas.draw()
    width = ax.get_window_extent().width / fig.dpi
    return float(np.clip(pixels / max(width, 1e-6), 110.0, 300.0))


#: Streamlines are traced on a grid of at most this many points a side.
STREAM_GRID = 160


def velocity_grid(run, window, velocity):
    """(xs, ys, u, v): `velocity(run, points)` (the whole velocity of the run's last
    snapshot: `simulation.snapshot_velocity`) on a grid of at most STREAM_GRID points a
    side over `window`."""
    lo, hi = window
    xs, ys = _axes(window, float((hi - lo).max()) / (STREAM_GRID - 1))
    gx, gy = np.meshgrid(xs, ys, indexing="xy")
    vel = velocity(run, np.column_stack((gx.ravel(), gy.ravel())))
    return xs, ys, vel[:, 0].reshape(gx.shape), vel[:, 1].reshape(gx.shape)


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


#: The film's default frame rate and width in pixels (`plot --fps`, `plot --width`).
MOVIE_FPS = 6
MOVIE_WIDTH = 800


def ffmpeg() -> str | None:
    """The ffmpeg binary the `movie` extra installs (imageio-ffmpeg), else one on the
    path, else None."""
    try:
        import imageio_ffmpeg

        return imageio_ffmpeg.get_ffmpeg_exe()
    except (ImportError, RuntimeError):
        import shutil

        return shutil.which("ffmpeg")


def _movie_frames(run, out):
    """[(t, xs, ys, omega)]: from fields.pvd when the run wrote fields (each on the
    largest frame's grid), else the blob field of each particle snapshot on one grid over
    the union of the snapshots' frames, at the run's resolution up to the film's width."""
    from . import fields, io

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
        return frames
    snapshots = [(t, run._blobs(out / name)) for t, name in io.read_pvd(out / "particles.pvd")]
    windows = [field_window(run, b, run.outlines(t)) for t, b in snapshots if len(b)]
    xs, ys = field_grid(run, _union(windows) if windows else field_window(run), MOVIE_WIDTH)
    for t, blobs in snapshots:
        frames.append((t, xs, ys, _vorticity_grid(run, xs, ys, blobs)[1]))
    return frames


def movie(out: Path, fps=MOVIE_FPS, width=MOVIE_WIDTH) -> list:
    """vorticity.mp4 where ffmpeg is found (`ffmpeg`: the `movie` extra ships one), else
    vorticity.gif: one frame per snapshot (`_movie_frames`), `width` pixels wide at `fps`
    frames a second; one colour scale for every frame (`colour_limit` over all of them),
    the time in the title, bodies drawn at each frame's pose. From the stored files
    alone. Returns the file written."""
    import logging

    from matplotlib import animation

    from .io import atomic_path

    logging.getLogger("matplotlib.animation").setLevel(logging.WARNING)
    out = Path(out)
    run = StoredRun(out)
    frames = _movie_frames(run, out)
    top = colour_limit(run, np.concatenate([f[3].ravel() for f in frames]))
    plt = _pyplot()
    try:
        t0, xs, ys, omega = frames[0]
        inches = _figure_size(xs, ys)
        # whole, even pixel counts: the mp4 encoder's yuv420p needs both sides even
        pixels = [2 * max(1, round(v)) for v in (width / 2, width * inches[1] / inches[0] / 2)]
        dpi = 100.0
        fig, ax = plt.subplots(figsize=(pixels[0] / dpi, pixels[1] / dpi), dpi=dpi)
        image = field_panel(ax, fig, xs, ys, omega, top, run.outlines(t0))
        walls = ax.patches[:]
        moving = (out / "bodies.pvd").exists()
        title = ax.set_title("", fontsize=9)
        fig.tight_layout()

        def draw(k):
            t, _, _, omega = frames[k]
            image.set_array(omega)
            title.set_text(f"{run.scene.name}: vorticity, t = {t:.4g}")
            if moving:  # each body at its pose of the frame
                for patch, nodes in zip(walls, run.outlines(t)):
                    patch.set_xy(nodes)
            return image, title, *walls

        clip = animation.FuncAnimation(fig, draw, frames=len(frames), blit=False)
        binary = ffmpeg()
        if binary is not None:
            plt.rcParams["animation.ffmpeg_path"] = binary
            name, writer = "vorticity.mp4", animation.FFMpegWriter(
                fps=fps, codec="libx264", extra_args=["-pix_fmt", "yuv420p"])
        else:
            name, writer = "vorticity.gif", animation.PillowWriter(fps=fps)
        with atomic_path(out / name) as tmp:
            clip.save(tmp, writer=writer, dpi=dpi)
    finally:
        plt.close("all")
    return [name]
