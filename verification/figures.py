"""The README's pictures, drawn by the package from runs of the shipped cases:

    python -m verification.figures [--quick] [--out DIR]

docs/figures/readme_lamb_oseen.png (the Lamb-Oseen vortex at t = 2 and its error against
the analytic decay), readme_cylinder_re550_vorticity.png (the Re = 550 cylinder at T = 5,
at the run's resolution) and readme_cylinder_re550_forces.png (its drag beside
Koumoutsakos & Leonard and the Collins-Dennis series, to T = 5). Each run goes into a
temporary folder; the figures are `vortexblob plot`'s, copied out. It prints each
figure's pixel size and the seconds it took to draw. The Re = 550 run takes about ten
minutes on two cores; `--quick` runs it to T = 0.5 at twice the spacing.
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
import time
from pathlib import Path

from verification import pagekit

FIGURES = pagekit.ROOT / "docs" / "figures"


def draw(run_dir: Path, out: Path, prefix: str, forces: bool) -> dict:
    """Redraw the run's figures (timing vorticity.png) and copy them out as PREFIX_*.png."""
    from vortexblob import plotting

    plt = plotting._pyplot()
    run = plotting.StoredRun(run_dir)
    t0 = time.perf_counter()
    plotting.vorticity_figure(plt, run, run_dir / "vorticity.png")
    seconds = time.perf_counter() - t0
    plt.close("all")
    xs, _ = plotting.field_grid(run, plotting.field_window(run, outlines=run.outlines()))
    shutil.copyfile(run_dir / "vorticity.png", out / f"{prefix}_vorticity.png")
    if forces:
        shutil.copyfile(run_dir / "forces.png", out / f"{prefix}_forces.png")
    return {"pixel": float(xs[1] - xs[0]), "spacing": run.scene.discretization.spacing,
            "draw_s": seconds, "t": run.time}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="a short, coarse Re = 550 run")
    parser.add_argument("--out", type=Path, default=FIGURES, help="default docs/figures")
    args = parser.parse_args(argv)
    pagekit.quiet()
    args.out.mkdir(parents=True, exist_ok=True)
    cylinder = ({"time.end": 0.5, "discretization.spacing": 0.017, "time.dt": 0.02}
                if args.quick else {"time.end": 5.0})
    with tempfile.TemporaryDirectory() as tmp:
        for name, settings, prefix, forces in (
                ("lamb_oseen", {}, "readme_lamb_oseen", False),
                ("cylinder_re550", cylinder, "readme_cylinder_re550", True)):
            folder = Path(tmp) / name
            pagekit.run_case(name, settings, folder)
            facts = draw(folder, args.out, prefix, forces)
            if name == "lamb_oseen":  # one vorticity-and-error figure, named for the scene
                (args.out / f"{prefix}_vorticity.png").replace(args.out / f"{prefix}.png")
            print(f"{name} at t = {facts['t']:g}: pixel {facts['pixel']:.4g} (spacing "
                  f"{facts['spacing']:g}), vorticity.png drawn in {facts['draw_s']:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
