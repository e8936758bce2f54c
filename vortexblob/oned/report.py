"""`vortexblob paper1d --out DIR`: every 1D study of the paper, its tables (Markdown and
CSV), figures (PNG) and REPORT.md."""

from __future__ import annotations

import logging
import math
import time
from pathlib import Path

import numpy as np

from .. import io
from ..analytic import burgers_cole_hopf
from . import derivatives, ivp, ivp_study, meshes, operator_study

log = logging.getLogger(__name__)


def _fmt(value):
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return "" if math.isnan(value) else f"{value:.3g}"
    return str(value)


def markdown(rows, columns=None):
    columns = columns or list(rows[0])
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join(_fmt(r[c]) for c in columns) + " |" for r in rows]
    return "\n".join(lines)


def write_table(out, name, rows, columns=None):
    columns = columns or list(rows[0])
    io.write_csv(out / f"{name}.csv", rows, columns)
    io.write_text(out / f"{name}.md", markdown(rows, columns) + "\n")


def ratings_table(rows, key, paper, extended=True):
    """Rows of method x mesh: our error, our rating, the paper's rating."""
    _, _, table = derivatives.agreement(rows, key, paper, extended)
    by = {(r["method"], r["mesh"]): r[key] for r in rows if r["extended"] == extended}
    out = []
    for method in paper:
        row = {"method": method}
        for mesh in derivatives.TABLE_MESHES:
            ours, theirs = table[(method, mesh)]
            mark = "" if ours == theirs else " (differs)"
            row[mesh] = (f"{by[(method, mesh)]:.2g} {derivatives.SYMBOLS[ours]} / "
                         f"{derivatives.SYMBOLS[theirs]}{mark}")
        out.append(row)
    return out


def exact_curves(results):
    """(x, rho, u, label) of the exact solution or reference at each problem's end."""
    curves = {}
    for name, problem in ivp.PROBLEMS.items():
        if problem.end_velocity is not None:
            continue
        t = problem.end_time
        if not problem.viscosity:
            x, rho, u = ivp.gravity_exact(problem, t, np.linspace(0, problem.length, 2001))
            curves[name] = (x, rho, u, "exact")
        else:
            ref = results[(name, "reference")]
            curves[name] = (ref.x[-1], ref.rho[-1], ref.u[-1],
                            f"reference ({ivp_study.REFERENCE_CELLS} cells)")
    return curves


def _names(items):
    items = list(items)
    if not items:
        return "none"
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


def comparison_facts(err, good) -> str:
    """The comparisons of Tables 4-5 as one sentence, every clause from `err`
    ({(method, mesh): row with grad_l2 and lap_l2}, the extended rows) and the rating
    threshold `good`: which methods are accurate on the regular mesh, which method has
    the smallest error on each irregular mesh, where SPH1 / SPH2 beat SPH0, and which
    mesh is each method's hardest."""
    methods = sorted({m for m, _ in err})
    mesh_names = [g for g in derivatives.TABLE_MESHES if any((m, g) in err for m in methods)]
    quantities = (("grad_l2", "gradient"), ("lap_l2", "Laplacian"))
    clauses = []
    if "regular" in mesh_names:
        accurate = [m for m in methods
                    if all(err[(m, "regular")][q] < good for q, _ in quantities)]
        clauses.append(f"on the regular mesh {_names(accurate)} "
                       f"{'is' if len(accurate) == 1 else 'are'} within {good:.0%} in both "
                       f"derivatives, {_names([m for m in methods if m not in accurate])} not")
    for q, label in quantities:
        best = {g: min(methods, key=lambda m: err[(m, g)][q]) for g in mesh_names
                if g != "regular"}
        by_method = {}
        for g, m in best.items():
            by_method.setdefault(m, []).append(g)
        clauses.append(f"the smallest {label} error is " + _names([
            f"{m}'s on the {_names(gs)} mesh{'es' if len(gs) > 1 else ''}"
            for m, gs in sorted(by_method.items())]))
    if "SPH0" in methods:
        for other in ("SPH1", "SPH2"):
            if other not in methods:
                continue
            wins = [f"{label} on the {g} mesh" for q, label in quantities for g in mesh_names
                    if err[(other, g)][q] < err[("SPH0", g)][q]]
            clauses.append(f"{other} beats SPH0 " + ("nowhere" if not wins else
                                                    "only in the " + _names(wins)))
    for q, label in quantities:
        by_mesh = {}
        for m in methods:
            by_mesh.setdefault(max(mesh_names, key=lambda g: err[(m, g)][q]), []).append(m)
        clauses.append(f"the hardest mesh for the {label} is " + _names([
            f"the {g} one for {_names(ms)}" for g, ms in sorted(by_mesh.items())]))
    return "; ".join(clauses)


def run(out: Path, workers=None) -> dict:
    """Run every study into `out`; return the headline numbers."""
    started = time.perf_counter()
    out = Path(out)
    tables = out / "tables"
    figs = out / "figures"
    tables.mkdir(parents=True, exist_ok=True)
    figs.mkdir(parents=True, exist_ok=True)

    log.info("operator studies (Sections 5, 6.2, 7)")
    f5, rows5 = operator_study.section5()
    f6, rows6 = operator_study.section6()
    f7, rows7 = operator_study.section7()
    agreement = operator_study.agreement_table()
    scan = operator_study.threshold_scan(rows6)
    write_table(tables, "section5_errors", rows5)
    write_table(tables, "tables4_5_errors", rows6)
    write_table(tables, "section7_errors", rows7)
    write_table(tables, "agreement", agreement)
    write_table(tables, "threshold_scan", scan)
    t4 = ratings_table(rows6, "grad_l2", derivatives.PAPER_TABLE4)
    t5 = ratings_table(rows6, "lap_l2", derivatives.PAPER_TABLE5)
    write_table(tables, "table4", t4)
    write_table(tables, "table5", t5)

    log.info("initial-value problems (Section 6.3), %s workers", workers or "all")
    results = ivp_study.run_all(workers)
    ivp_rows = ivp_study.error_rows(results)
    write_table(tables, "section6_3_errors", ivp_rows)
    burgers_max = ivp_study.burgers_check(results)
    convergence = ivp_study.convergence_rows(results)
    write_table(tables, "reference_convergence", convergence)
    poisson = [{"problem": n, "extra_acceleration": s, "drift_at_t_end": d}
               for n, p in ivp.PROBLEMS.items() if p.gravity
               for s, d in [ivp_study.poisson_alternative(p)]]
    write_table(tables, "poisson_alternative", poisson)

    log.info("figures")
    from . import figures

    plt = figures._pyplot()
    try:
        figures.section5_figures(plt, f5, figs)
        figures.section6_figures(plt, f6, figs)
        figures.section7_figure(plt, f7, figs)
        figures.ivp_figures(plt, ivp.PROBLEMS, results, exact_curves(results), figs)
        burgers = ivp.PROBLEMS["burgers"]
        figures.burgers_figures(
            plt, burgers, results,
            lambda x, t: burgers_cole_hopf(x, t, burgers.viscosity,
                                           lambda y: burgers.velocity(y, burgers.length))
            if t > 0 else burgers.velocity(x, burgers.length),
            f"FDM{ivp_study.BURGERS_FINE}", figs)
    finally:
        plt.close("all")

    wall = time.perf_counter() - started
    headline = {"agreement": agreement, "burgers_fdm_max_error": burgers_max,
                "wall_seconds": wall}
    io.write_text(out / "REPORT.md", report_text(rows5, rows6, rows7, t4, t5, agreement, scan,
                                                 ivp_rows, burgers_max, poisson, convergence,
                                                 wall))
    return headline


def _pick(rows, **match):
    return [r for r in rows if all(r[k] == v for k, v in match.items())]


def report_text(rows5, rows6, rows7, t4, t5, agreement, scan, ivp_rows, burgers_max, poisson,
                convergence, wall):
    default = agreement[0]
    err = {(r["method"], r["mesh"]): r for r in rows6 if r["extended"]}
    compact_regular = [err[(m, "regular")]["grad_l2"] for m in ("SPH1", "SPH2")]
    by_ivp = {(r["problem"], r["method"]): r for r in ivp_rows}
    inflow = {n: by_ivp[(n, "FDM")]["mass_change"] for n in ("gravity_rectangle", "burgers")}
    burgers_fdm = convergence[-1]
    stops = [f"{m}: {by_ivp[('burgers', m)]['failure']}" for m in ("SPH0", "MPS")
             if by_ivp[("burgers", m)]["failure"]]
    lengths_rows = [r for r in ivp_rows if r["problem"] == "viscous_exponential"
                    and r["method"].startswith("MPS")]
    best = max(scan, key=lambda r: r["matches"])
    algebraic = meshes.widths("algebraic", 40, operator_study.DOMAIN)
    random_cells = meshes.widths("random", 40, operator_study.DOMAIN)
    burgers = ivp.PROBLEMS["burgers"]
    jump = burgers.end_velocity[0] - burgers.end_velocity[1]
    smoothed = ivp.PROBLEMS["viscous_trapezoid"]
    good, fair = derivatives.THRESHOLDS
    cols = ["method", "mesh", "extended", "grad_l2", "grad_linf", "lap_l2", "lap_linf"]
    sec5_cols = ["case", "extended", "grad_l2", "grad_linf", "lap_l2", "lap_linf"]
    sec7_cols = ["case", "edge_pairs", "extended", "grad_l2", "grad_linf", "lap_l2", "lap_linf"]
    sec7 = {(r["form"], r["h_over_dx"], r["edge_pairs"]): r for r in rows7 if r["extended"]}
    wide = [sec7[(f, ratio, e)][k] for f in ("poly", "cos") for ratio in (4, 8)
            for e in ("excluded", "included") for k in ("grad_l2", "lap_l2")]
    ivp_cols = ["problem", "figure", "method", "t_reached", "failure", "reference",
                "points_compared", "rho_l2", "u_l2", "rho_min", "mass_change"]
    lines = [
        "# The paper's 1D studies, reproduced",
        "",
        f"Generated by `vortexblob paper1d` in {wall:.0f} s. Tables are in `tables/` (CSV and "
        "Markdown), figures in `figures/` (numbered as in the paper). Every operator is the 2D "
        "solver's (`vortexblob.operators`), called on 1D positions.",
        "",
        "Errors are relative: L2 = ||computed - exact||_2 / ||exact||_2 and "
        "Linf = max |computed - exact| / max |exact|, over the N mesh particles (the ghosts "
        "of the extension of region are not counted).",
        "",
        "## Section 5: SPH0 with the Gaussian, N = 80, gamma = dx (Figures 2-6)",
        "",
        markdown(rows5, sec5_cols),
        "",
        "Without the extension of region the boundary particles miss half their neighbours and "
        "the errors are O(1) there; with N_end_cor = 8 ghosts a side carrying the exact phi the "
        "regular-mesh error is the kernel's smoothing error 1 - exp(-k^2 gamma^2 / 2) = "
        f"{1 - math.exp(-0.5 * (2 * math.pi / 4 * 0.05) ** 2):.2e} for both derivatives "
        "(k = 2 pi / L).",
        "",
        "## Section 6.2: Tables 4 and 5 (Figures 7-11)",
        "",
        "N = 40, L = 4, rho = 1, gamma_i = dx_i (SPH0), h_i = 8 dx_i (SPH1, SPH2), "
        "h_i = 2 dx_i (MPS), N_end_cor = 8 (SPH) and 2 (MPS).",
        "",
        f"Ratings from the relative L2 error with the extension of region, with thresholds "
        f"fixed before the comparison: ○ below {good:.0%}, Δ below {fair:.0%}, × above. "
        "Each cell: our error, our rating / the paper's rating.",
        "",
        "### Table 4: d phi / dx",
        "",
        markdown(t4),
        "",
        "### Table 5: d2 phi / dx2",
        "",
        markdown(t5),
        "",
        f"**Under the default choices {default['total']} of the paper's {default['of']} "
        f"ratings are reproduced** ({default['table4']} of 20 in Table 4, "
        f"{default['table5']} of 20 in Table 5). Under the alternatives:",
        "",
        markdown(agreement),
        "",
        f"Threshold sensitivity (default choices, `tables/threshold_scan.csv`): the count "
        f"ranges from {min(r['matches'] for r in scan)} to {best['matches']} over good "
        f"thresholds {operator_study.GOOD} and fair thresholds {operator_study.FAIR}; the "
        f"largest, {best['matches']} of 40, needs ○ below {best['good_below']:.0%} and Δ "
        f"below {best['fair_below']:.0%}, thresholds fitted to the paper rather than chosen.",
        "",
        "What the errors say (each clause computed from the table below): "
        + comparison_facts(err, good) + ".",
        "",
        f"Where we differ: with h = 8 dx the compact kernels smooth sin(2 pi x / 4) by "
        f"{min(compact_regular):.1%} to {max(compact_regular):.1%} even on the regular mesh "
        "(their second moment is large), which the paper rates ○; SPH0's Laplacian on the "
        f"algebraic mesh (cells from {algebraic.min():.2g} to {algebraic.max():.2g}) has a {err[('SPH0', 'algebraic')]['lap_l2']:.0%} "
        f"error, and MPS's Laplacian on the random mesh {err[('MPS', 'random')]['lap_l2']:.0%} "
        "(the paper: ○), because a spacing perturbation of a few per cent enters Eq. 70b "
        "divided by dx^2. MPS's gradient on the geometric mesh is accurate here "
        f"({err[('MPS', 'geometric')]['grad_l2']:.1%}), where the paper rates it ×.",
        "",
        "Full numbers (with and without the extension):",
        "",
        markdown(rows6, cols),
        "",
        "## Section 7: C1 Gaussians of finite support (Figure 20)",
        "",
        "gamma = dx = 0.1 (N = 40, regular mesh), support h = 2, 4, 8 dx; alpha of Eq. 91 by "
        "quadrature; N_end_cor = h / dx ghosts in the extended rows.",
        "",
        markdown(rows7, sec7_cols),
        "",
        "Pairs at the edge of the support count as outside (`kernels.SUPPORT_EDGE`: within "
        "1e-9 h of r = h), a rule that does not depend on how the positions round; the "
        "`included` rows widen the support by "
        f"{operator_study.EDGE_WIDENING:g} (gamma kept), so that the same pairs count with "
        "the kernel's inner limit. At h = 2 dx the second neighbours sit exactly at r = h, "
        "where the C1 kernels' w'' jumps (from 8 alpha exp(-h^2 / 2 gamma^2) / h^2 to 0 for "
        "Eq. 90a), and the two readings differ: the Laplacian's L2 error with the extension is "
        f"{sec7[('poly', 2, 'excluded')]['lap_l2']:.0%} (Eq. 90a) and "
        f"{sec7[('cos', 2, 'excluded')]['lap_l2']:.0%} (Eq. 90b) with those pairs excluded, "
        f"{sec7[('poly', 2, 'included')]['lap_l2']:.1%} and "
        f"{sec7[('cos', 2, 'included')]['lap_l2']:.1%} with them included. From h = 4 dx on "
        f"both readings give errors from {min(wide):.2%} to {max(wide):.2%} for both "
        "derivatives, the Gaussian's own smoothing error.",
        "",
        "## Section 6.3: initial-value problems (Figures 12-19)",
        "",
        "FDM: Eulerian central differences on the midpoints, boundary conditions of the paper. "
        "SPH0 / MPS: Lagrangian particles (Eqs. 73), rho by the continuity equation with the "
        "gradient operator, -Pi_x from Eq. 73d with that rho (the masses rho_i dx_i, dx_i of "
        "Eq. 74a), u_xx by the Laplacian operator, the paper's boundary conditions "
        "(rho_0 = rho_1, u_0 = u_1 and their mirror), N_end_cor ghosts a side that "
        "continue the end spacing and carry the end values. All integrated by rk2 at the "
        f"paper's dt = {ivp.PROBLEMS['burgers'].dt:g}.",
        "",
        "References: the inviscid gravity problems have an exact Lagrangian solution (constant "
        "acceleration along each path while paths keep their order): x = X + a t^2 / 2, "
        "rho = rho0 / (1 - 2 pi G rho0 t^2). The viscous problems are compared with a converged "
        f"Lagrangian solution in the mass coordinate ({ivp_study.REFERENCE_CELLS} cells, rho "
        "from the cell widths by Eq. 74, three-point u_xx, sub-stepped for stability). Burgers "
        "is compared with Cole-Hopf by quadrature. The fixed FDM grid is compared only inside "
        "the region the fluid occupies at that time (the grid lets fluid in through its ends; "
        "`mass_change`). Rows marked `initial lengths` use gamma_i, h_i from the initial "
        "spacing instead of Eq. 74a (see the choices below).",
        "",
        markdown(ivp_rows, ivp_cols),
        "",
        "How converged the references are (end time, max differences):",
        "",
        markdown(convergence),
        "",
        f"FDM on Burgers' problem at N = {ivp_study.BURGERS_FINE}: max |u - u_Cole-Hopf| = "
        f"{burgers_max:.2e} at t = {burgers.end_time:g} (Figure 17).",
        "",
        "The particles carry fixed masses M_i; the density they compute, summed over their "
        "cells (rho_i dx_i, dx_i of Eq. 74a), changes by up to "
        f"{max(abs(r['mass_change']) for r in ivp_rows if r['method'] != 'FDM'):.1e} "
        "(`mass_change` of the particle rows; of the largest, "
        f"{max((r for r in ivp_rows if r['method'] != 'FDM'), key=lambda r: abs(r['mass_change']))['problem']}). "
        "The fixed grid gains "
        f"mass through its ends ({inflow['gravity_rectangle']:.0%} on the rectangular problem "
        f"of Figure 13, {inflow['burgers']:.0%} on Burgers, where fluid flows in at speed "
        f"{burgers.end_velocity[0]:g} from both sides).",
        "",
        "Burgers' density has no reference: the fluid piles into the shock without bound, and "
        f"the fixed grid's density at N = {ivp_study.BURGERS_FINE} and "
        f"{ivp_study.BURGERS_FINER} differs by {burgers_fdm['rho_max_difference']:.3g} in a "
        f"peak of {burgers_fdm['rho_max']:.3g}. The particle runs stop where particles "
        f"cross inside the shock ({'; '.join(stops) or 'none here'}): {burgers.n} particles "
        f"cannot resolve a shock of width 2 nu / Delta u = {2 * burgers.viscosity / jump:g}, "
        "the paper's 'SPH0 and MPS "
        "solutions do not give good approximations'. Their last good snapshot is kept and "
        "compared.",
        "",
        "## Choices the paper leaves open",
        "",
        "- **Pair length.** Pair (i, j) uses particle j's length (each particle spreads its "
        "mass with its own width, Eq. 9). Particle i's length or the mean change the "
        "agreement count as in the table above.",
        "- **N_end_cor.** The number of ghost particles added beyond each end (the extension "
        "of region), continuing the end cell's spacing and carrying the exact phi (operator "
        "studies) or the end particle's values (initial-value problems). Mirrored ghosts "
        "(the mesh reflected about each end) are the alternative measured above.",
        "- **rand(i).** Uniform on [0, 1) from numpy's default_rng(seed "
        f"{meshes.RANDOM_SEED}); [-1, 1) is the alternative measured above. After alpha, "
        f"the random cells lie between {random_cells.min() / random_cells.mean() - 1:+.1%} and "
        f"{random_cells.max() / random_cells.mean() - 1:+.1%} of their mean.",
        "- **Poisson boundary conditions for Pi.** Free space with no mass outside the domain: "
        "-Pi_x = -2 pi G (m_left - m_right), Pi_x jumping by 4 pi G M_i across a particle. "
        "With Pi = 0 at both ends instead, -Pi_x changes by a constant; the Lagrangian density "
        "is unchanged and the fluid drifts as a whole (`tables/poisson_alternative.csv`):",
        "",
        markdown(poisson),
        "",
        "- **Smoothing lengths in the initial-value problems**: gamma_i = dx_i of Eq. 74a, "
        "updated as the particles move (the default), or fixed from the initial spacing. "
        "The choice decides MPS on the compressing exponential problem (Figure 15): "
        + "; ".join(f"{r['method']}: rho {r['rho_l2']:.1%}, u {r['u_l2']:.1%}"
                    for r in lengths_rows) + ". With h_i = 2 dx_i the MPS support holds only "
        "the nearest neighbours, and Eq. 70b on a graded row of particles is not consistent.",
        "- **Eq. 86 and Eq. 82** are applied to the smoothed trapezoid only, as in the paper; "
        "the reference leaves out the artificial viscosity mu (a diffusivity mu / dt = "
        f"{smoothed.artificial / smoothed.dt:g} on rho and u, "
        f"{smoothed.artificial / smoothed.dt / smoothed.viscosity:.0%} of nu), which is part "
        "of the differences in that row.",
        "",
    ]
    return "\n".join(lines)
