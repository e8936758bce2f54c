"""Measure and write the pages of measured facts, docs/verification.md and docs/bodies.md:
every table and every number in their prose.

    python -m verification                 # measure everything, write docs/verification.md
    python -m verification --only mesh_million,scenes
    python -m verification --render        # rewrite the page from stored facts
    python -m verification --page bodies --render      # docs/bodies.md from its facts
    python -m verification --page bodies --only early_drag
    python -m verification --page bodies --only re100 --groups main,budget
    python -m verification --stale         # the sections whose code changed since their facts
    python -m verification --quick --out /tmp/page.md   # a smoke run

Each section is a module of the page's package (`verification.sections`,
`verification.bodies`) with `measure(quick)` and `render(facts)`, declared with
`pagekit.section`; the page takes the declared sections in their order. The facts of the
last measurement of each section are kept in docs/PAGE/NAME.json (with the machine, the
date, the commit and the seconds it took), so that one section can be measured again and
the page rewritten without measuring the others.
"""

from __future__ import annotations

import argparse
import importlib
import json
import sys
import traceback
from dataclasses import dataclass
from pathlib import Path

from verification import pagekit

#: Sections whose measurement takes longer than this are kept from their last runs when
#: their code changes; the cheaper ones are measured again.
LONG_S = 600.0


@dataclass(frozen=True)
class Page:
    """docs/NAME.md, written from the facts docs/NAME/SECTION.json of the sections of
    `package` (whose INTRO opens the page and whose BEFORE, where it has one, maps a
    section to the fixed text that stands before it)."""

    name: str
    package: str

    @property
    def path(self) -> Path:
        return pagekit.ROOT / "docs" / f"{self.name}.md"

    @property
    def facts(self) -> Path:
        return pagekit.ROOT / "docs" / self.name

    @property
    def module(self):
        return importlib.import_module(self.package)

    def sections(self) -> list[pagekit.Section]:
        return pagekit.load(self.module)

    def command(self, section) -> str:
        """The command that measures `section` again."""
        if self.name == "verification":
            return f"python -m verification.sections.{section.name}"
        return f"python -m verification --page {self.name} --only {section.name}"


PAGES = {"verification": Page("verification", "verification.sections"),
         "bodies": Page("bodies", "verification.bodies")}
FACTS = PAGES["verification"].facts
PAGE = PAGES["verification"].path


def page_of(section) -> Page:
    return next(p for p in PAGES.values() if p.package == section.package)


def cost_words(seconds) -> str:
    if seconds < 90:
        return f"{seconds:.0f} s"
    if seconds < 5400:
        return f"{seconds / 60:.0f} min"
    return f"{seconds / 3600:.1f} h"


def measured_line(section, m, lead="Measured") -> str:
    """Where a section's facts were measured: the command, date, machine and commit."""
    return (f"{lead} by `{page_of(section).command(section)}` on {m['date']} "
            f"({m['cores']} cores, {m['numba_threads']} numba threads, "
            f"{pagekit.commit_words(m['commit'])}, {m['seconds']:.0f} s"
            f"{', quick sizes' if m.get('quick') else ''})")


def group_words(label, m) -> str:
    """One group of a section's facts: what it is, where it was measured, its cost."""
    if m.get("reference"):
        return f"{label} ({m['reference']})"
    words = f"{label} at {pagekit.commit_words(m.get('commit'))}"
    if m.get("commit", "unknown") == "unknown" and m.get("page_since"):
        words += f" (on the page since {m['page_since']})"
    if m.get("seconds") is not None:
        words += f", {m['seconds']:,} s"
    return words


def provenance(section, stored) -> str:
    """Where the facts of a section were measured: the machine of a measured one; for a
    section of groups, each group's commit and cost, and whether the groups transcribed
    from earlier runs are to be measured again (a cheap section) or kept (a long one)."""
    if "groups" not in stored:
        return "*" + measured_line(section, stored["machine"]) + ".*"
    parts, runs, transcribed = [], [], False
    for name, group in stored["groups"].items():
        m, label = group["machine"], section.groups.get(name, name)
        if "transcribed" in m or m.get("reference"):
            transcribed = transcribed or "transcribed" in m
            parts.append(group_words(label, m))
            continue
        run = next((r for r in runs if r[0] == m), None)
        if run is None:  # the groups of one measurement share its machine
            run = (m, [])
            runs.append(run)
            parts.append(run)
        run[1].append(label)
    words = [p if isinstance(p, str) else
             f"{measured_line(section, p[0], 'measured')}: {', '.join(p[1])}" for p in parts]
    text = (f"*Facts (`docs/{page_of(section).name}/{section.name}.json`): "
            + "; ".join(words) + ".")
    if transcribed:
        cost = ("" if section.cost_s is None
                else f" (about {cost_words(section.cost_s)} on 2 cores)")
        command = f"`{page_of(section).command(section)}`"
        kept = (" (the groups of older code, which no run of this tree repeats, stay as "
                "they are)" if section.records else "")
        if section.cost_s is not None and section.cost_s <= LONG_S:
            text += (f" Transcribed from earlier runs, to be measured again: {command}{cost}"
                     f"{kept}.")
        else:
            text += f" Kept from those runs: {command} measures them again{cost}{kept}."
    return text + "*"


def render(section, stored):
    return (f"{'#' * section.level} {section.heading}\n\n{provenance(section, stored)}\n\n"
            f"{section.render(pagekit.facts_of(stored)).strip()}\n")


def write(page, declared, facts, out):
    """Write the page from the stored facts in `facts` (a folder) to `out`."""
    before = getattr(page.module, "BEFORE", {})
    parts = [page.module.INTRO]
    for section in declared.values():
        if section.name in before:
            parts.append(before[section.name])
        path = facts / f"{section.name}.json"
        if not path.exists():
            parts.append(f"{'#' * section.level} {section.heading}\n\nNot measured yet: "
                         f"`{page.command(section)}`.\n")
            continue
        parts.append(render(section, json.loads(path.read_text())))
    out.write_text("\n".join(parts))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--page", choices=sorted(PAGES), default=None,
                        help="the page (default verification; with --stale, both)")
    parser.add_argument("--only", help="comma-separated sections to measure")
    parser.add_argument("--groups", help="comma-separated groups of the one section --only "
                        "names to measure (the others keep their facts)")
    parser.add_argument("--render", action="store_true", help="measure nothing")
    parser.add_argument("--stale", action="store_true",
                        help="list the sections whose code changed since their facts")
    parser.add_argument("--quick", action="store_true", help="small sizes (smoke run)")
    parser.add_argument("--out", type=Path, default=None, help="default: the page")
    parser.add_argument("--facts", type=Path, default=None, help="default: docs/PAGE/")
    args = parser.parse_args(argv)
    if args.stale:
        from verification import stale

        return stale.main([PAGES[args.page]] if args.page else list(PAGES.values()))
    page = PAGES[args.page or "verification"]
    out, facts = args.out or page.path, args.facts or page.facts
    declared = {s.name: s for s in page.sections()}
    names = list(declared)
    chosen = [] if args.render else (args.only.split(",") if args.only else names)
    unknown = sorted(set(chosen) - set(names))
    if unknown:
        parser.error(f"--only: unknown section(s) {', '.join(unknown)}; "
                     f"known: {', '.join(names)}")
    groups = args.groups.split(",") if args.groups else None
    if groups and len(chosen) != 1:
        parser.error("--groups: name one section with --only")
    if groups:
        try:
            pagekit.check_groups(declared[chosen[0]], groups)
        except ValueError as error:
            parser.error(f"--groups: {error}")
    facts.mkdir(parents=True, exist_ok=True)
    failed = []
    for name in chosen:
        print(f"measuring {name} ...", file=sys.stderr, flush=True)
        path = facts / f"{name}.json"
        try:
            stored = pagekit.measured(declared[name], args.quick,
                                      json.loads(path.read_text()) if path.exists() else None,
                                      groups)
        except Exception:  # the other sections are still measured; this one keeps its facts
            traceback.print_exc()
            failed.append(name)
            continue
        path.write_text(json.dumps(stored, indent=1) + "\n")
        m = stored["machine"] if "machine" in stored else next(
            (g["machine"] for g in stored["groups"].values() if "date" in g["machine"]), {})
        print(f"  {m.get('seconds')} s", file=sys.stderr, flush=True)
    write(page, declared, facts, out)
    print(f"wrote {out}", file=sys.stderr)
    if failed:
        print(f"not measured (their last facts kept): {', '.join(failed)}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    pagekit.quiet()
    sys.exit(main())
