"""The stability limit of PSE diffusion beside a wall: the most negative eigenvalue of the
exchange operator on a lattice of blobs around a body, with and without the wall's mirror
images (`diffusion.wall_images`), on both paths of the step (`remesh.stages`), against the
limit the scheme gives the preflight (`scheme.limit`).

    python -m verification.measurements.pse_image_limit [--quick]

The blobs sit on every fluid node of the lattice of spacing h in the body's box widened by
2 on each side, with random circulations; the operator is d Omega / dt / nu of
`scheme.rates` (particles) or `scheme.lattice_rates` (lattice), linear in the
circulations at fixed cores. Power iteration gives its eigenvalue of largest magnitude
lambda; rk2 is stable on the negative real axis for nu dt |lambda| <= 2, so for
nu dt / h^2 <= 2 / |lambda h^2|.
"""

import sys

import numpy as np

from verification import pagekit

#: (case, its body at spacings h) the operator is measured on
CASES = (("cylinder_re100", (0.05, 0.02)), ("naca0012_incidence", (0.01,)),
         ("hovering_ellipse_re75", (0.02,)))
ITERATIONS = 300


def simulation(case, spacing, images, stages):
    """A Simulation of `case` at `spacing` whose blobs sit on every fluid node near the
    body, with random circulations."""
    from vortexblob import load_case
    from vortexblob.blobs import Blobs
    from vortexblob.bodies import Bodies
    from vortexblob.simulation import Simulation

    scene = load_case(pagekit.CASES / f"{case}.toml", {
        "discretization.spacing": spacing, "diffusion.wall_images": images,
        "remesh.stages": stages})
    wall = Bodies.of_scene(scene).wall  # the walls at the start's pose
    lo = np.min([b.nodes.min(axis=0) for b in wall.shapes], axis=0) - 2.0
    hi = np.max([b.nodes.max(axis=0) for b in wall.shapes], axis=0) + 2.0
    i = np.arange(np.floor(lo[0] / spacing), np.ceil(hi[0] / spacing) + 1)
    j = np.arange(np.floor(lo[1] / spacing), np.ceil(hi[1] / spacing) + 1)
    nodes = np.stack(np.meshgrid(i, j, indexing="ij"), axis=-1).reshape(-1, 2) * spacing
    nodes = nodes[~wall.inside(nodes)]
    rng = np.random.default_rng(1)
    d = scene.discretization
    blobs = Blobs.on_lattice(nodes, rng.normal(size=len(nodes)), d.core_radius, spacing)
    return Simulation(scene, blobs)


def largest(sim, stages, iterations):
    """(lambda h^2 by power iteration, the position of the mode's largest entry)."""
    from vortexblob import lattice

    b = sim.blobs
    h = sim.scene.discretization.spacing
    nu = sim.scene.viscosity
    frame = lattice.Frame.of(b.positions, h, sim.frame_pad) if stages == "lattice" else None

    def operator(c):
        if frame is not None:
            return sim.scheme.lattice_rates(frame, c, b.core_radius, b.area)[0] / nu
        return sim.scheme.rates(b.positions, c, b.core_radius, b.area)[0] / nu

    x = np.random.default_rng(0).normal(size=len(b))
    lam = 0.0
    for _ in range(iterations):
        y = operator(x)
        lam = float(x @ y / (x @ x))
        x = y / np.linalg.norm(y)
    return lam * h * h, b.positions[int(np.argmax(np.abs(x)))].tolist()


def measure(quick):
    from vortexblob import guards

    rows = []
    for case, spacings in CASES[:1] if quick else CASES:
        for h in spacings[:1] if quick else spacings:
            for images in (False, True):
                for stages in ("lattice", "particles"):
                    sim = simulation(case, h, images, stages)
                    lam, where = largest(sim, stages, 60 if quick else ITERATIONS)
                    limit = sim.scheme.limit(sim.integrator)
                    rows.append({"case": case, "spacing": h, "images": images, "stages": stages,
                                 "blobs": len(sim.blobs), "lambda_h2": lam, "mode_at": where,
                                 "limit": 2.0 / abs(lam), "scheme_limit": limit,
                                 "allowed": guards.DIFFUSION_SAFETY * limit})
    return {"rows": rows, "iterations": 60 if quick else ITERATIONS}


def render(f):
    body = [(r["case"], f"{r['spacing']:g}", "yes" if r["images"] else "no", r["stages"],
             f"{r['blobs']:,}", f"{r['lambda_h2']:.3f}", f"{r['limit']:.3f}",
             f"{r['scheme_limit']:.3f}", f"{r['allowed']:.3f}",
             f"({r['mode_at'][0]:.3g}, {r['mode_at'][1]:.3g})") for r in f["rows"]]
    return f"""The PSE operator's eigenvalue of largest magnitude ({f['iterations']} power iterations) on
every fluid node near the body, and the rk2 limit of nu dt / h^2 it gives, against the
scheme's limit and what the preflight allows without sub-steps (DIFFUSION_SAFETY times it):

{pagekit.table(("case", "h", "wall images", "stages", "blobs", "lambda h^2", "rk2 limit",
                "scheme's limit", "allowed", "mode's largest entry at"), body)}
"""


if __name__ == "__main__":
    pagekit.main(sys.modules[__name__])
