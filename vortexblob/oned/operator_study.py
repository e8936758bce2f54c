"""The operator studies of Sections 5, 6.2 and 7 as data: what every figure and table
of those sections shows, computed by `derivatives`."""

from __future__ import annotations

import itertools

import numpy as np

from .. import kernels
from . import derivatives, meshes

DOMAIN = 4.0


def non_uniform_density(x):
    """Eq. 66a / 68a: rho = 1 + (x / L)^2."""
    return 1.0 + (np.asarray(x) / DOMAIN) ** 2


#: Section 5 (Figures 2-6): SPH0 with gamma = dx, N = 80 (dx = 0.05).
SECTION5 = (
    ("fig02_03", "regular", None, "uniform density, regular mesh (Sec. 5.1)"),
    ("fig04", "regular", non_uniform_density, "rho = 1 + (x/L)^2, regular mesh (Sec. 5.2)"),
    ("fig05", "geometric", None, "uniform density, geometric mesh (Sec. 5.3)"),
    ("fig06", "geometric", non_uniform_density, "rho = 1 + (x/L)^2, geometric mesh (Sec. 5.4)"),
)


def curves(method, mesh, n, density=None, extension="continued"):
    """x, exact (d1, d2) and the computed (d1, d2) with and without the extension."""
    dx = meshes.widths(mesh, n, DOMAIN)
    x = meshes.midpoints(dx)
    out = {"x": x, "exact": derivatives.exact(x, DOMAIN)}
    out["extended"] = derivatives.on_mesh(method, x, dx, DOMAIN, extension, density=density)
    out["plain"] = derivatives.on_mesh(method, x, dx, DOMAIN, extension, ghosts=0,
                                       density=density)
    return out


def _error_row(label, c, **extra):
    rows = []
    for key in ("plain", "extended"):
        l2_1, inf_1 = derivatives.errors(c[key][0], c["exact"][0])
        l2_2, inf_2 = derivatives.errors(c[key][1], c["exact"][1])
        rows.append({"case": label, **extra, "extended": key == "extended",
                     "grad_l2": l2_1, "grad_linf": inf_1, "lap_l2": l2_2, "lap_linf": inf_2})
    return rows


def section5():
    """({figure: curves}, rows) for Figures 2-6."""
    sph0 = derivatives.METHODS["SPH0"]
    figures, rows = {}, []
    for name, mesh, density, label in SECTION5:
        c = curves(sph0, mesh, 80, density)
        c["title"] = label
        figures[name] = c
        rows += _error_row(label, c)
    return figures, rows


def section6(n=40):
    """({mesh: {method: curves}}, rows) for Figures 7-11 and Tables 4-5."""
    figures = {mesh: {name: curves(method, mesh, n) for name, method in
                      derivatives.METHODS.items()} for mesh in derivatives.TABLE_MESHES}
    return figures, derivatives.study(list(derivatives.TABLE_MESHES), n=n, domain=DOMAIN)


#: Section 7 (Figure 20): gamma = dx = 0.1 (N = 40), h = 2, 4 and 8 dx.
SECTION7_RATIOS = (2, 4, 8)

#: The "included" reading of Section 7 widens the support by this fraction (gamma kept):
#: the neighbours at exactly r = h then count with the kernel's inner limit.
EDGE_WIDENING = 1e-6


def section7(n=40):
    """Figure 20's curves and the error rows, under the rule (pairs at the support's edge
    excluded, `kernels.SUPPORT_EDGE`) and, as a second reading, with them included."""
    figures, rows = {}, []
    for edge, widen in (("excluded", 1.0), ("included", 1.0 + EDGE_WIDENING)):
        for form, ratio in itertools.product(("poly", "cos"), SECTION7_RATIOS):
            method = derivatives.Method(f"C1 {form}, h = {ratio} dx",
                                        kernels.gaussian_c1(form, ratio * widen),
                                        ratio * widen, ratio)
            c = curves(method, "regular", n)
            if edge == "excluded":
                figures[(form, ratio)] = c
            rows += _error_row(method.name, c, form=form, h_over_dx=ratio, edge_pairs=edge)
    return figures, rows


#: Alternatives to the default choices for the agreement count: (label, study options).
ALTERNATIVES = (
    ("default: L2 error, continued ghosts, pair length j, rand on [0, 1)", {}),
    ("no extension of region", {"extended": False}),
    ("Linf error instead of L2", {"norm": "linf"}),
    ("pair length of particle i", {"pair_length": "i"}),
    ("pair length the mean of i and j", {"pair_length": "mean"}),
    ("mirrored ghosts", {"extension": "mirror"}),
    ("rand(i) on [-1, 1)", {"mesh_options": {"symmetric": True}}),
)


def agreement_table(n=40, thresholds=derivatives.THRESHOLDS):
    """One row per alternative: matches of Table 4, of Table 5 and of both (of 40)."""
    rows = []
    for label, opts in ALTERNATIVES:
        norm = opts.get("norm", "l2")
        extended = opts.get("extended", True)
        study = derivatives.study(list(derivatives.TABLE_MESHES), n=n, domain=DOMAIN,
                                  extensions=(extended,),
                                  extension=opts.get("extension", "continued"),
                                  pair_length=opts.get("pair_length", "j"),
                                  mesh_options=opts.get("mesh_options"))
        m4, t4, _ = derivatives.agreement(study, f"grad_{norm}", derivatives.PAPER_TABLE4,
                                          extended, thresholds)
        m5, t5, _ = derivatives.agreement(study, f"lap_{norm}", derivatives.PAPER_TABLE5,
                                          extended, thresholds)
        rows.append({"choice": label, "table4": m4, "table5": m5, "total": m4 + m5,
                     "of": t4 + t5})
    return rows


GOOD = (0.01, 0.02, 0.05, 0.1)
FAIR = (0.1, 0.25, 0.5, 1.0)


def threshold_scan(rows):
    """Matches of both tables (default choices) for every pair of thresholds."""
    out = []
    for good, fair in itertools.product(GOOD, FAIR):
        m4, _, _ = derivatives.agreement(rows, "grad_l2", derivatives.PAPER_TABLE4, True,
                                         (good, fair))
        m5, _, _ = derivatives.agreement(rows, "lap_l2", derivatives.PAPER_TABLE5, True,
                                         (good, fair))
        out.append({"good_below": good, "fair_below": fair, "matches": m4 + m5})
    return out
