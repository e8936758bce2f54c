"""The figures of the paper's 1D studies (Figures 2-20), from the study data."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..plotting import _pyplot, _save  # noqa: F401  (report.py draws through figures._pyplot)

STYLE = {"FDM": dict(color="C0", lw=1.5), "SPH0": dict(color="C1", marker="o", ms=3, lw=1),
         "MPS": dict(color="C2", marker="s", ms=3, lw=1), "SPH1": dict(color="C3", lw=1),
         "SPH2": dict(color="C4", lw=1)}


def _derivative_panel(ax, c, which, label_extended=True):
    x = c["x"]
    ax.plot(x, c["exact"][which], "k-", lw=2.5, alpha=0.35, label="exact")
    ax.plot(x, c["plain"][which], "C3.--", ms=3, lw=0.8, label="without extension")
    if label_extended:
        ax.plot(x, c["extended"][which], "C0o-", ms=3, lw=0.8, label="with extension")
    ax.set_xlabel("x")
    ax.set_ylabel("dphi/dx" if which == 0 else "d2phi/dx2")


def section5_figures(plt, figures, out: Path):
    c = figures["fig02_03"]
    for number, which in (("02", 0), ("03", 1)):
        fig, axes = plt.subplots(1, 2, figsize=(10, 3.6), sharey=True)
        for ax, key, title in zip(axes, ("plain", "extended"),
                                  ("(a) not using extension", "(b) using extension")):
            ax.plot(c["x"], c["exact"][which], "k-", lw=2.5, alpha=0.35, label="exact")
            ax.plot(c["x"], c[key][which], "C0o-", ms=3, lw=0.8, label="SPH0")
            ax.set_title(title)
            ax.set_xlabel("x")
            ax.legend()
        axes[0].set_ylim(*_limits(c["exact"][which]))
        fig.suptitle(f"Figure {int(number)}: SPH0, regular mesh, N = 80, gamma = dx")
        _save(fig, out / f"fig{number}.png")
    for name in ("fig04", "fig05", "fig06"):
        c = figures[name]
        fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
        for ax, which, title in zip(axes, (0, 1), ("(a) gradient", "(b) Laplacian")):
            _derivative_panel(ax, c, which)
            ax.set_ylim(*_limits(c["exact"][which]))
            ax.set_title(title)
        axes[0].legend()
        fig.suptitle(f"Figure {int(name[3:])}: SPH0, {c['title']}, N = 80")
        _save(fig, out / f"{name}.png")


def _limits(exact, margin=0.6):
    span = np.abs(exact).max()
    return -(1 + margin) * span, (1 + margin) * span


def section6_figures(plt, figures, out: Path):
    for number, mesh in zip(range(7, 12), figures):
        fig, axes = plt.subplots(2, 4, figsize=(15, 6.5), sharex=True)
        for col, (name, c) in enumerate(figures[mesh].items()):
            for row, which in enumerate((0, 1)):
                ax = axes[row, col]
                ax.plot(c["x"], c["exact"][which], "k-", lw=2.5, alpha=0.35, label="exact")
                ax.plot(c["x"], c["extended"][which], "o-", ms=3, lw=0.8,
                        color=STYLE[name]["color"], label=f"{name}, with extension")
                ax.set_ylim(*_limits(c["exact"][which]))
                ax.set_title(f"{name}: {'d phi/dx' if which == 0 else 'd2 phi/dx2'}")
                if row == 1:
                    ax.set_xlabel("x")
        fig.suptitle(f"Figure {number}: {mesh} mesh, N = 40")
        fig.tight_layout()
        _save(fig, out / f"fig{number:02d}.png")


def section7_figure(plt, figures, out: Path):
    fig, axes = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
    for col, form in enumerate(("poly", "cos")):
        for row, which in enumerate((0, 1)):
            ax = axes[row, col]
            first = figures[(form, 2)]
            ax.plot(first["x"], first["exact"][which], "k-", lw=2.5, alpha=0.35, label="exact")
            for k, ratio in enumerate((2, 4, 8)):
                c = figures[(form, ratio)]
                ax.plot(c["x"], c["plain"][which], "o-", ms=2.5, lw=0.8, color=f"C{k}",
                        label=f"h = {0.1 * ratio:.1f}")
            ax.set_ylim(*_limits(first["exact"][which]))
            ax.set_title(f"Eq. 90{'a' if form == 'poly' else 'b'}: "
                         f"{'d phi/dx' if which == 0 else 'd2 phi/dx2'}")
    axes[0, 0].legend()
    fig.suptitle("Figure 20: C1 Gaussians, gamma = dx = 0.1, support 2h (no extension)")
    fig.tight_layout()
    _save(fig, out / "fig20.png")


def ivp_figures(plt, problems, results, exact_curves, out: Path):
    """Figures 12-16: rho and u at the end by FDM, SPH0, MPS and the reference."""
    for name, problem in problems.items():
        if problem.end_velocity is not None:
            continue
        fig, axes = plt.subplots(1, 2, figsize=(11, 3.8))
        for method in ("FDM", "SPH0", "MPS", "MPS/initial lengths"):
            r = results[(name, method)]
            style = STYLE.get(method, dict(color="C2", ls="--", lw=1))
            for ax, field in zip(axes, ("rho", "u")):
                ax.plot(r.x[-1], getattr(r, field)[-1], label=f"{method} (t = {r.times[-1]:g})",
                        **style)
        xr, rho_r, u_r, label = exact_curves[name]
        r0 = results[(name, "FDM")]
        axes[0].plot(r0.x[0], r0.rho[0], "k:", lw=1, label="initial")
        axes[0].plot(xr, rho_r, "k-", lw=2.5, alpha=0.35, label=label)
        axes[1].plot(xr, u_r, "k-", lw=2.5, alpha=0.35, label=label)
        axes[0].set_ylabel("rho")
        axes[1].set_ylabel("u")
        for ax in axes:
            ax.set_xlabel("x")
        axes[0].legend(fontsize=8)
        fig.suptitle(f"Figure {problem.figure}: {problem.title}, t = {problem.end_time:g}")
        fig.tight_layout()
        _save(fig, out / f"fig{int(problem.figure):02d}.png")


def burgers_figures(plt, problem, results, cole_hopf, fine_method, out: Path):
    """Figure 17 (FDM against Cole-Hopf), 18 (rho) and 19 (u) by FDM, SPH0, MPS."""
    fine = results[("burgers", fine_method)]
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.8), sharey=True)
    for k, t in enumerate(fine.times):
        axes[0].plot(fine.x[k], fine.u[k], color=f"C{k % 10}", lw=1, label=f"t = {t:g}")
        axes[1].plot(fine.x[k], cole_hopf(fine.x[k], t), color=f"C{k % 10}", lw=1)
    axes[0].set_title(f"(a) FDM, N = {fine.x[0].size}")
    axes[1].set_title("(b) exact (Cole-Hopf)")
    axes[0].legend(fontsize=7)
    for ax in axes:
        ax.set_xlabel("x")
    axes[0].set_ylabel("u")
    fig.suptitle("Figure 17: Burgers' equation, nu = 0.02")
    _save(fig, out / "fig17.png")
    for number, field in ((18, "rho"), (19, "u")):
        fig, axes = plt.subplots(1, 3, figsize=(15, 3.8))
        for ax, method in zip(axes, ("FDM", "SPH0", "MPS")):
            r = results[("burgers", method)]
            for k, t in enumerate(r.times):
                ax.plot(r.x[k], getattr(r, field)[k], color=f"C{k % 10}", lw=1,
                        marker="o" if method != "FDM" else None, ms=2, label=f"t = {t:g}")
                if field == "u" and k:
                    ax.plot(r.x[k], cole_hopf(r.x[k], t), "k-", lw=2, alpha=0.2)
            note = f" (stopped: {r.failure})" if r.failure else ""
            ax.set_title(f"{method}{note}", fontsize=8)
            ax.set_xlabel("x")
        axes[0].set_ylabel(field)
        axes[0].legend(fontsize=7)
        fig.suptitle(f"Figure {number}: Burgers' problem (Eq. 88), {field} by FDM, SPH0 and MPS"
                     + (" (grey: Cole-Hopf)" if field == "u" else ""))
        fig.tight_layout()
        _save(fig, out / f"fig{number}.png")
