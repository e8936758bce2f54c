"""Measure and write docs/verification.md: every table and every number in its prose.

    python scripts/verification_page.py                 # measure everything, write the page
    python scripts/verification_page.py --only mesh_million,scenes
    python scripts/verification_page.py --render        # rewrite the page from stored facts
    python scripts/verification_page.py --quick --out /tmp/page.md   # a smoke run

Each section is a script of this folder with `measure(quick)` and `render(facts)`; the
facts of the last measurement of each section are kept in docs/verification/NAME.json
(with the machine, the date and the seconds it took), so that one section can be
measured again and the page rewritten without measuring the others.
"""

from __future__ import annotations

import argparse
import importlib
import json
import sys
import time
import traceback
from pathlib import Path

import pagekit

FACTS = pagekit.ROOT / "docs" / "verification"
PAGE = pagekit.ROOT / "docs" / "verification.md"

#: (script, heading) in page order.
SECTIONS = [
    ("lamb_oseen_table", "Lamb-Oseen decay with `sph`"),
    ("sph_stability", "Stability limit of `sph`"),
    ("advection_rotation", "Advection: local rotation per step"),
    ("bench_velocity", "Velocity: direct sum and FMM"),
    ("mesh_accuracy", "Lattice velocity (`velocity.method = \"mesh\"`)"),
    ("mesh_million", "The lattice velocity at 10^6 blobs"),
    ("mesh_crossover", "Which velocity method where"),
    ("step_scaling", "One full step from 5,000 to 4,000,000 blobs"),
    ("fmm_unordered", "The FMM on unordered blobs"),
    ("scenes", "Scenes against theory"),
    ("tradeoff", "Choosing a scheme: the speed/accuracy trade"),
    ("remesh_error", "Fourth-order remeshing (`remesh.kernel = \"lambda42\"`)"),
    ("lamb_oseen_budget", "The Lamb-Oseen error budget"),
    ("lamb_oseen_targets", "Lamb-Oseen accuracy targets and the 1e-6 floor"),
    ("long_runs", "Long runs"),
    ("core_spreading_convergence", "Core spreading and pse4 orders"),
    ("vrm_checks", "The vorticity redistribution method (`diffusion.scheme = \"vrm\"`)"),
    ("vrm_overlap", "VRM without remeshing: the receiving noise and the blob overlap"),
    ("vrm_nnls", "VRM: the numba NNLS against scipy"),
    ("stability_map", "Stability map"),
    ("paper1d_tables", "The paper's 1D studies (`vortexblob paper1d --out DIR`)"),
    ("fields_cost", "Fields and films"),
]

INTRO = """# Verification and measurements

This page is written by `python scripts/verification_page.py` from what its scripts
measure: every table and every number in the prose comes from that run (the facts of each
section are kept in `docs/verification/NAME.json`). Each section names the script that
measures it (`python scripts/NAME.py` prints the section alone) and the machine, date
and seconds of its last measurement; the tests in `tests/verification/` assert the
orders and invariants.
"""


def measure(name, quick):
    module = importlib.import_module(name)
    info = pagekit.machine()
    t0 = time.perf_counter()
    facts = module.measure(quick)
    info["seconds"] = round(time.perf_counter() - t0, 1)
    info["quick"] = quick
    return {"machine": info, "facts": facts}


def render(name, heading, stored):
    module = importlib.import_module(name)
    m = stored["machine"]
    commit = m["commit"].rstrip("+") + (" with uncommitted changes" if m["commit"].endswith("+")
                                         else "")
    where = (f"*Measured by `python scripts/{name}.py` on {m['date']} ({m['cores']} cores, "
             f"{m['numba_threads']} numba threads, commit {commit}, {m['seconds']:.0f} s"
             f"{', quick sizes' if m.get('quick') else ''}).*")
    return f"## {heading}\n\n{where}\n\n{module.render(stored['facts']).strip()}\n"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", help="comma-separated section scripts to measure")
    parser.add_argument("--render", action="store_true", help="measure nothing")
    parser.add_argument("--quick", action="store_true", help="small sizes (smoke run)")
    parser.add_argument("--out", type=Path, default=PAGE)
    parser.add_argument("--facts", type=Path, default=FACTS)
    args = parser.parse_args(argv)
    names = [n for n, _ in SECTIONS]
    chosen = [] if args.render else (args.only.split(",") if args.only else names)
    unknown = sorted(set(chosen) - set(names))
    if unknown:
        parser.error(f"--only: unknown section(s) {', '.join(unknown)}; "
                     f"known: {', '.join(names)}")
    args.facts.mkdir(parents=True, exist_ok=True)
    failed = []
    for name in chosen:
        print(f"measuring {name} ...", file=sys.stderr, flush=True)
        try:
            stored = measure(name, args.quick)
        except Exception:  # the other sections are still measured; this one keeps its facts
            traceback.print_exc()
            failed.append(name)
            continue
        path = args.facts / f"{name}.json"
        path.write_text(json.dumps(stored, indent=1) + "\n")
        print(f"  {stored['machine']['seconds']} s", file=sys.stderr, flush=True)
    parts = [INTRO]
    for name, heading in SECTIONS:
        path = args.facts / f"{name}.json"
        if not path.exists():
            parts.append(f"## {heading}\n\nNot measured yet: "
                         f"`python scripts/verification_page.py --only {name}`.\n")
            continue
        parts.append(render(name, heading, json.loads(path.read_text())))
    args.out.write_text("\n".join(parts))
    print(f"wrote {args.out}", file=sys.stderr)
    if failed:
        print(f"not measured (their last facts kept): {', '.join(failed)}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    pagekit.quiet()
    sys.exit(main())
