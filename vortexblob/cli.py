"""The `vortexblob` command: argument parsing and exit codes only.

Exit codes: 0 done; 1 internal error (a bug: one line, the traceback in DIR/error.log);
2 bad input; 3 numerical failure; 130 interrupted.
"""

from __future__ import annotations

import argparse
import logging
import os
import signal
import sys
from pathlib import Path

EXIT_OK, EXIT_INTERNAL, EXIT_INPUT, EXIT_NUMERICAL, EXIT_INTERRUPTED = 0, 1, 2, 3, 130


def _positive(kind):
    """An argparse type: a value of `kind` above zero (argparse exits 2 naming the option)."""
    def convert(text):
        value = kind(text)
        if not value > 0:
            raise argparse.ArgumentTypeError(f"must be > 0, got {text}")
        return value
    convert.__name__ = kind.__name__
    return convert


def _parser():
    from . import tools

    parser = argparse.ArgumentParser(prog="vortexblob", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run a case file")
    run.add_argument("case", help="case file (TOML)")
    run.add_argument("--out", help="output folder (default runs/<case name>)")
    run.add_argument("--set", action="append", default=[], metavar="TABLE.KEY=VALUE",
                     help="override a case key; repeatable")
    run.add_argument("--resume", action="store_true", help="continue from DIR/checkpoint.npz")
    run.add_argument("--force", action="store_true",
                     help="write into a non-empty folder that holds another run")
    run.add_argument("--quiet", action="store_true", help="no progress bar, warnings only")
    study = sub.add_parser("study", help="run a parameter study on Dask")
    study.add_argument("study", help="study file (TOML)")
    study.add_argument("--scheduler", help="address of a running Dask scheduler")
    study.add_argument("--out", help="output folder (default runs/<study name>)")
    study.add_argument("--plot-only", action="store_true", help="redraw from results.csv")
    bench = sub.add_parser("bench", help="time the velocity methods and a full step against N")
    bench.add_argument("--quick", action="store_true", help="small sizes only (about a minute)")
    bench.add_argument("--out", default="runs/bench", help="output folder (default runs/bench)")
    bench.add_argument("--only", choices=("velocity", "mesh"),
                       help="one benchmark: the methods and full steps, or the lattice method")
    plot = sub.add_parser("plot", help="redraw every figure of a run from its stored files")
    plot.add_argument("run_dir", help="a run's output folder (finished or interrupted)")
    plot.add_argument("--movie", action="store_true",
                      help="also a film, a frame per snapshot: vorticity.mp4 where ffmpeg is "
                      "found (pip install vortexblob[movie]), else vorticity.gif")
    plot.add_argument("--fps", type=_positive(int), default=6,
                      help="the film's frames per second (default 6)")
    plot.add_argument("--width", type=_positive(int), default=800,
                      help="the film's width in pixels (default 800)")
    plot.add_argument("--contours", action="store_true",
                      help="contour lines of the vorticity on vorticity.png")
    plot.add_argument("--streamlines", action="store_true",
                      help="streamlines of the whole velocity (blobs, free stream, walls) on "
                      "vorticity.png")
    paper = sub.add_parser("paper1d", help="the paper's 1D studies: tables, figures, REPORT.md")
    paper.add_argument("--out", default="runs/paper1d", help="output folder (default runs/paper1d)")
    paper.add_argument("--workers", type=int, help="processes for the initial-value problems "
                       "(default: one per core)")
    tool = sub.add_parser("tool", help="a tool on a body run's folder or a shipped body case",
                          description=tools.__doc__,
                          formatter_class=argparse.RawDescriptionHelpFormatter)
    tool.add_argument("name", choices=tools.NAMES, metavar="NAME",
                      help=f"one of {', '.join(tools.NAMES)}")
    tool.add_argument("args", nargs=argparse.REMAINDER, metavar="ARGS",
                      help="its arguments (NAME --help)")
    tool.set_defaults(quiet=True)  # warnings only: the tool's printout is its output
    return parser


def cmd_tool(args):
    from . import tools

    return tools.run(args.name, args.args)


def cmd_paper1d(args):
    from .oned import report

    headline = report.run(Path(args.out), workers=args.workers)
    default = headline["agreement"][0]
    print(f"paper1d: {default['total']} of {default['of']} of the paper's ratings reproduced "
          f"under the default choices; {headline['wall_seconds']:.0f} s")
    print(f"wrote {args.out}")
    return EXIT_OK


def cmd_plot(args):
    from . import plotting
    from .schema import InputError

    out = Path(args.run_dir)
    missing = [name for name in ("run.json", "diagnostics.csv", "particles.pvd")
               if not (out / name).is_file()]
    if missing:
        raise InputError(f"{out}: not a run folder (no {', '.join(missing)})")
    from .simulation import snapshot_velocity

    written = plotting.run_figures(out, contours=args.contours,
                                   streamlines=snapshot_velocity if args.streamlines else None)
    if args.movie:
        written += plotting.movie(out, fps=args.fps, width=args.width)
    print(f"wrote {', '.join(written)} in {out}")
    return EXIT_OK


def cmd_study(args):
    from . import study as st
    from .schema import InputError

    logging.getLogger("distributed").setLevel(logging.WARNING)
    loaded = st.load_study(args.study)
    out = Path(args.out) if args.out else Path("runs") / loaded.name
    if not args.plot_only:
        rows = st.run(loaded, out, args.scheduler, progress=sys.stderr.isatty())
        counts = {s: sum(r["status"] == s for r in rows) for s in st.STATUSES}
        print(f"{loaded.name}: {len(rows)} points, " +
              ", ".join(f"{n} {s}" for s, n in counts.items() if n))
    elif not (out / "results.csv").exists():
        raise InputError(f"{out / 'results.csv'}: nothing to plot; run the study first")
    st.plot(out)
    print(f"wrote {out}")
    if not args.plot_only and counts["failed"]:
        # unstable and refused points are results of the study; a crashed one is a bug
        print(f"{counts['failed']} point(s) failed: see the message column of results.csv",
              file=sys.stderr)
        return EXIT_INTERNAL
    return EXIT_OK


def cmd_bench(args):
    from . import bench

    print(bench.run(Path(args.out), quick=args.quick, only=args.only))
    print(f"wrote {args.out}")
    return EXIT_OK


def _overrides(pairs, source):
    from .scene import SceneError, parse_value

    out = {}
    for text in pairs:
        name, sep, value = text.partition("=")
        if not sep or not name.strip():
            raise SceneError(source, "--set", text, "expected table.key=value")
        out[name.strip()] = parse_value(value.strip())
    return out


def _interrupt(signum, frame):
    raise KeyboardInterrupt


def _stop_after_step(signum, frame):
    """SIGINT / SIGTERM during a run: the first asks it to stop after its step (the
    checkpoint then holds that step, whole); a second stops it at once (the last
    checkpoint is kept)."""
    from .simulation import STOP

    if STOP.requested:
        raise KeyboardInterrupt("stopped within a step; the last checkpoint kept")
    STOP.request()
    print(f"{signal.Signals(signum).name}: stopping after this step (again: stop now)",
          file=sys.stderr)


class _StopAfterStep:
    """SIGTERM, and SIGINT unless it is ignored (a background job's), stop a run after its
    step while inside this context."""

    def __enter__(self):
        from .simulation import STOP

        STOP.clear()
        self.previous = {}
        for sig in (signal.SIGTERM, signal.SIGINT):
            if signal.getsignal(sig) is not signal.SIG_IGN:
                self.previous[sig] = signal.signal(sig, _stop_after_step)
        return self

    def __exit__(self, *exc):
        from .simulation import STOP

        for sig, handler in self.previous.items():
            signal.signal(sig, handler)
        STOP.clear()
        return False


def cmd_run(args):
    from . import Simulation, load_case

    scene = load_case(args.case, _overrides(args.set, args.case))
    out = Path(args.out) if args.out else Path("runs") / scene.name
    args.folder = out
    sim = Simulation(scene)
    progress = not args.quiet and sys.stderr.isatty()
    with _StopAfterStep():
        summary = sim.run(out=out, progress=progress, resume=args.resume, force=args.force)
    if not args.quiet:
        err = summary["error"]
        line = f"{scene.name}: {summary['steps']} steps, {summary['n_blobs']} blobs, " \
               f"{summary['wall_seconds']:.1f} s"
        if err["l2"] is not None:
            line += f", relative L2 error {err['l2']:.3e}"
        print(line)
        print(f"wrote {out}")
    return EXIT_OK


def _interrupted(error) -> int:
    if isinstance(error, SystemError):
        error = error.__cause__ or error.__context__
    print(f"interrupted: {error or 'checkpoint saved'}", file=sys.stderr)
    return EXIT_INTERRUPTED


def _internal_error(args, error) -> int:
    """Write the traceback to the command's folder (or a temporary file) and say where."""
    import tempfile
    import traceback

    text = "".join(traceback.format_exception(error))
    folder = getattr(args, "folder", None) or getattr(args, "out", None)
    path = None
    if folder is not None and Path(folder).is_dir():
        path = Path(folder) / "error.log"
    try:
        if path is None:
            fd, name = tempfile.mkstemp(prefix="vortexblob-error-", suffix=".log")
            os.close(fd)
            path = Path(name)
        path.write_text(text)
        where = f"traceback in {path}"
    except OSError:
        where = "the traceback could not be written"
    print(f"internal error: {type(error).__name__}: {error}; {where}", file=sys.stderr)
    return EXIT_INTERNAL


COMMANDS = {"run": cmd_run, "study": cmd_study, "bench": cmd_bench, "plot": cmd_plot,
            "paper1d": cmd_paper1d, "tool": cmd_tool}


def main(argv=None) -> int:
    """Run the command line `argv` (default sys.argv[1:]) and return its exit code."""
    try:
        args = _parser().parse_args(argv)
    except SystemExit as stop:  # argparse: --help (0) or a usage error (2)
        return int(stop.code or 0)
    logging.basicConfig(level=logging.WARNING if getattr(args, "quiet", False) else logging.INFO,
                        format="%(levelname)s: %(message)s")
    from .guards import NumericalFailure
    from .schema import InputError

    from .simulation import interrupted

    previous = signal.signal(signal.SIGTERM, _interrupt)
    try:
        return COMMANDS[args.command](args)
    except InputError as error:
        print(f"error: {error}", file=sys.stderr)
        return EXIT_INPUT
    except NumericalFailure as error:
        print(f"numerical failure: {error}", file=sys.stderr)
        return EXIT_NUMERICAL
    except (OverflowError, FloatingPointError) as error:  # settings beyond double precision
        print(f"numerical failure: {type(error).__name__}: {error}; the settings are beyond "
              "what double precision can represent", file=sys.stderr)
        return EXIT_NUMERICAL
    except Exception as error:
        if interrupted(error):
            return _interrupted(error)
        return _internal_error(args, error)
    except KeyboardInterrupt as error:
        return _interrupted(error)
    finally:
        signal.signal(signal.SIGTERM, previous)
