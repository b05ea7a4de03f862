"""The ``fuzzyavoid`` command line (docs/ALGORITHM.md, "Scenario files and the command line").

::

    fuzzyavoid run SCENARIO [--json [--trajectory]] [--mode paper|default] [--planner none|grid]
                   [--plot FILE.png] [--gif FILE.gif] [--video FILE.mp4]
                   [--mf-plot FILE.png [--mf-time T]] [--rays | --no-rays] [--quiet]
    fuzzyavoid scenarios
    fuzzyavoid demo [--plot FILE.png] [--mode paper|default] [--rays | --no-rays]
    fuzzyavoid bench barn [...]      # benchmarks, see fuzzyavoid.bench (fuzzyavoid bench --help)
    fuzzyavoid sweep SOURCE... [--set KEY=V1,V2]... [--seeds 0..19] [--jobs N] [--out F.jsonl]
                     [--resume] [--report] [--backend local|ray]   # see fuzzyavoid.sweep

``SCENARIO`` is a built-in name (``fuzzyavoid scenarios`` lists them) or a path to a TOML file.

Exit status: 0 when the episode ran (whether or not the robot reached the goal: the result
says so), 1 for an unexpected failure, 2 for a bad scenario or bad arguments (one line
``error: <file>: <message>`` on stderr, no traceback), 3 when a plot was asked for but
matplotlib is not installed (``pip install 'fuzzyavoid[plot]'``), or an MP4 but imageio-ffmpeg
is not (``pip install 'fuzzyavoid[video]'``). Set the environment variable
``FUZZYAVOID_TRACEBACK=1`` to see the traceback of an unexpected failure.

Progress (the episode, once it has run 2 s; the frames of a GIF or MP4) goes to stderr, never
stdout: a bar with tqdm (``pip install 'fuzzyavoid[progress]'``), else a line every 2 s;
``--quiet`` turns it off.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any, TextIO

from .scenario import Scenario, ScenarioError, builtin_names, load, load_builtin

__all__ = ["EXIT_BAD_INPUT", "EXIT_ERROR", "EXIT_NO_PLOT", "EXIT_OK", "main"]

EXIT_OK = 0
EXIT_ERROR = 1
EXIT_BAD_INPUT = 2
EXIT_NO_PLOT = 3

DEMO_PROPOSED = "paper-4.2"
DEMO_CONVENTIONAL = "paper-4.2-conventional"
DEMO_PLOT = "fuzzyavoid-demo.png"

_EPILOG = """\
exit status:
  0  the episode ran (also when the goal was not reached: the result says so)
  1  unexpected failure
  2  bad scenario file, unknown scenario name or bad arguments
  3  a plot or GIF was asked for but matplotlib is missing: pip install 'fuzzyavoid[plot]'
     (an MP4 also needs imageio-ffmpeg: pip install 'fuzzyavoid[video]')
"""


class _Parser(argparse.ArgumentParser):
    """argparse, but usage errors print one line (``error: <message>``) and exit 2."""

    def error(self, message: str) -> Any:  # type: ignore[override]
        self.exit(EXIT_BAD_INPUT, f"error: {message} (see {self.prog} --help)\n")


def _parser() -> argparse.ArgumentParser:
    """The argument parser of every command."""
    p = _Parser(
        prog="fuzzyavoid",
        description=(
            "Reactive obstacle avoidance for omnidirectional robots with a multi-circle "
            "footprint (Yorozu & Takahashi 2016): run scenarios in the built-in simulator."
        ),
        epilog=_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    from . import __version__

    p.add_argument("--version", action="version", version=f"fuzzyavoid {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    r = sub.add_parser(
        "run",
        help="run one episode of a scenario",
        description="Run one episode of a scenario and print the result.",
        epilog=_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    r.add_argument("scenario", metavar="SCENARIO", help="built-in name or path to a .toml file")
    r.add_argument("--json", action="store_true", help="print the result as one JSON object")
    r.add_argument(
        "--trajectory",
        action="store_true",
        help="with --json: include the trajectory (rows t, x, y, yaw, vx, vy, omega)",
    )
    _mode_option(r)
    r.add_argument(
        "--planner",
        choices=("none", "grid"),
        default=None,
        help="navigation layer, overriding [navigation] planner of the scenario file ('grid': "
        "a map, a planned path and a carrot for the controller; without either, 'grid' in the "
        "default mode and 'none' in the paper mode)",
    )
    r.add_argument("--plot", metavar="FILE.png", help="write a trajectory / yaw / speed plot")
    r.add_argument("--gif", metavar="FILE.gif", help="write an animated GIF of the run")
    r.add_argument(
        "--video",
        metavar="FILE.mp4",
        help="write an MP4 (H.264) of the run, the frames of --gif (needs imageio-ffmpeg: "
        "pip install 'fuzzyavoid[video]')",
    )
    r.add_argument(
        "--mf-plot",
        metavar="FILE.png",
        help="write the membership functions of the cycle at --mf-time",
    )
    r.add_argument(
        "--mf-time",
        metavar="T",
        type=float,
        default=None,
        help="simulated time [s] of the cycle for --mf-plot, from 0 to the end of the episode "
        "(default 0: the first cycle)",
    )
    _rays_option(r)
    r.add_argument(
        "--quiet",
        action="store_true",
        help="no progress on stderr (shown for an episode that runs over 2 s and while writing "
        "a GIF or MP4)",
    )

    sub.add_parser(
        "scenarios",
        help="list the built-in scenarios",
        description="List the built-in scenarios with a one-line description each.",
    )

    d = sub.add_parser(
        "demo",
        help="the paper's corridor: proposed vs conventional robot, with a plot",
        description=(
            f"Run {DEMO_PROPOSED} (proposed robot) and {DEMO_CONVENTIONAL} (one circle, no "
            "rotation), print a summary of both and write a side-by-side trajectory plot."
        ),
        epilog=_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    d.add_argument(
        "--plot",
        metavar="FILE.png",
        default=None,
        help=f"plot file (default {DEMO_PLOT}; without matplotlib and without this option the "
        "summary alone)",
    )
    _mode_option(d)
    _rays_option(d)

    _sweep_parser(sub)

    sub.add_parser(
        "bench",
        help="benchmarks over published world sets: 'fuzzyavoid bench barn --help'",
        add_help=False,
    )  # its arguments are parsed by fuzzyavoid.bench (see main)
    return p


_SWEEP_EPILOG = """\
SOURCE: a scenario file, a glob of files ('worlds/*.toml'), a built-in name, barn (every BARN
world), barn:SEL (barn:0:50, barn:0,2,4, barn:0..48), generate:N[:SEED] (generated worlds).
docs/sweep.md gives the syntax and examples.

exit status:
  0    the episodes ran (also the ones that ended in an error row)
  1    unexpected failure
  2    bad arguments: an unknown --set key, an empty grid, a malformed --seeds range, --jobs 0,
       an unreachable --address, a missing source
  3    an optional package asked for is missing (matplotlib, Ray, pyarrow)
  130  interrupted (Ctrl-C): the file holds whole rows; --resume goes on
"""


def _sweep_parser(sub: Any) -> None:
    """Add ``sweep``."""
    s = sub.add_parser(
        "sweep",
        help="many episodes: scenarios x a grid of --set values x seeds, on all cores or Ray",
        description=(
            "Run every scenario for every combination of the --set values and --seeds, in "
            "parallel, writing one JSON line per episode as it finishes."
        ),
        epilog=_SWEEP_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    s.add_argument("sources", nargs="+", metavar="SOURCE", help="what to run (see below)")
    s.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=V1,V2,...",
        help="sweep a scenario key over values (TOML, split at top-level commas), e.g. "
        "controller.safe_distance=0.05,0.1; repeatable, the grid is the product",
    )
    s.add_argument(
        "--seeds", metavar="SEEDS", help="sensor.seed values: 0..19 (inclusive), 7 or 1,3,5"
    )
    s.add_argument(
        "--jobs",
        type=int,
        default=None,
        metavar="N",
        help="processes (default: all usable cores); with --backend ray the CPUs of the local "
        "Ray, or at most 2 N tasks in flight on a cluster",
    )
    s.add_argument("--backend", choices=("local", "ray"), default="local", help="(local)")
    s.add_argument(
        "--address", metavar="HOST:PORT", help="with --backend ray: an existing cluster (or auto)"
    )
    s.add_argument("--out", metavar="FILE.jsonl", help="the rows, and FILE.csv at the end")
    s.add_argument(
        "--resume", action="store_true", help="keep the rows --out holds, run the others"
    )
    s.add_argument(
        "--parquet", action="store_true", help="also FILE.parquet at the end (needs pyarrow)"
    )
    s.add_argument(
        "--report",
        action="store_true",
        help="print a table grouped by the swept keys and plot success and collision",
    )
    s.add_argument(
        "--plot",
        metavar="FILE.png",
        help="with --report: the plot (default: beside --out, else sweep-report.png)",
    )
    s.add_argument(
        "--worlds-file",
        metavar="PATH",
        help="BARN worlds.json for barn sources (default: $FUZZYAVOID_DATA/barn/worlds.json, "
        "else ../shared/data/barn/worlds.json)",
    )
    s.add_argument("--quiet", action="store_true", help="no progress or summary on stderr")


def _mode_option(p: argparse.ArgumentParser) -> None:
    """Add ``--mode default|paper``."""
    p.add_argument(
        "--mode",
        choices=("default", "paper"),
        default=None,
        help="controller mode, overriding the scenario file ('paper': the equations as printed)",
    )


def _rays_option(p: argparse.ArgumentParser) -> None:
    """Add ``--rays`` / ``--no-rays``."""
    from .rays import RAYS_MAX_BEAMS

    p.add_argument(
        "--rays",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="draw the lidar rays in the pictures (the last cycle's in --plot, each frame's in "
        "--gif/--video, the cycle's in --mf-plot); default: only for scans of at most "
        f"{RAYS_MAX_BEAMS} beams",
    )


# --------------------------------------------------------------------------------------------
# Output


def _fmt_m(x: float) -> str:
    """Metres with 3 decimals (``none`` when infinite: no obstacle)."""
    return f"{x:.3f} m" if math.isfinite(x) else "none"


def _outcome_line(r: Any, scenario: Scenario) -> str:
    """How the episode ended, with where the robot stopped."""
    x, y = (
        (float(r.trajectory[-1, 1]), float(r.trajectory[-1, 2]))
        if r.trajectory.size
        else (
            scenario.start[0],
            scenario.start[1],
        )
    )
    gx, gy = scenario.goal
    left = math.hypot(gx - x, gy - y)
    if r.outcome == "reached":
        return f"reached the goal in {r.time:.1f} s"
    if r.outcome == "collided":
        return f"COLLIDED at t = {r.time:.1f} s at ({x:.2f}, {y:.2f}), {left:.2f} m from the goal"
    if r.outcome == "stuck":
        return (
            f"stopped (stuck) at t = {r.time:.1f} s at ({x:.2f}, {y:.2f}), "
            f"{left:.2f} m from the goal"
        )
    return f"time limit {r.time:.1f} s reached at ({x:.2f}, {y:.2f}), {left:.2f} m from the goal"


def _summary(r: Any, scenario: Scenario, out: TextIO) -> None:
    """The human summary of ``run``."""
    print(f"{r.name} (mode {r.mode}): {_outcome_line(r, scenario)}", file=out)
    print(f"  path length      {r.path_length:.2f} m, {r.cycles} cycles", file=out)
    print(f"  min clearance    {_fmt_m(r.min_clearance)}", file=out)
    for name, c in r.clearance.items():
        print(f"    {name:<14s} {_fmt_m(c)}", file=out)
    print(
        f"  rotation         {r.total_rotation_deg:.1f} deg in total, "
        f"max |yaw| {r.max_abs_yaw_deg:.1f} deg",
        file=out,
    )


def _one_line(r: Any, scenario: Scenario, label: str) -> str:
    """One summary line (``demo``)."""
    return (
        f"{label:<13s} {_outcome_line(r, scenario)}; min clearance {_fmt_m(r.min_clearance)}, "
        f"total rotation {r.total_rotation_deg:.1f} deg"
    )


def _first_sentence(text: str, limit: int = 160) -> str:
    """The first sentence of a description, at most ``limit`` characters."""
    text = " ".join(text.split())
    for i, ch in enumerate(text):
        if ch == "." and (i + 1 == len(text) or text[i + 1] == " ") and not text[i - 1].isdigit():
            text = text[: i + 1]
            break
    return text if len(text) <= limit else text[: limit - 3].rstrip() + "..."


# --------------------------------------------------------------------------------------------
# Commands


class _Failure(Exception):
    """A command failed with an exit status and a one-line message."""

    def __init__(self, status: int, message: str) -> None:
        super().__init__(message)
        self.status = status
        self.message = message


def _plot_module() -> Any:
    """:mod:`fuzzyavoid.plot` (imported on demand)."""
    from . import plot

    return plot


def _plotting(fn: Any, *args: Any, **kwargs: Any) -> Any:
    """Call a plot function, mapping a missing matplotlib to exit status 3."""
    plot = _plot_module()
    try:
        return fn(*args, **kwargs)
    except plot.PlotUnavailableError as e:
        raise _Failure(EXIT_NO_PLOT, str(e)) from None


def _cmd_run(args: argparse.Namespace, out: TextIO) -> int:
    """``fuzzyavoid run``."""
    from . import sim

    if args.trajectory and not args.json:
        raise _Failure(EXIT_BAD_INPUT, "--trajectory needs --json")
    if args.mf_time is not None and not args.mf_plot:
        raise _Failure(EXIT_BAD_INPUT, "--mf-time needs --mf-plot")
    if args.mf_time is not None and not math.isfinite(args.mf_time):
        raise _Failure(EXIT_BAD_INPUT, f"--mf-time: must be finite, got {args.mf_time}")
    if args.mf_time is not None and args.mf_time < 0:
        raise _Failure(
            EXIT_BAD_INPUT,
            f"--mf-time: must be >= 0 s (the episode starts at 0), got {args.mf_time}",
        )
    _check_media_args(args)
    pictures = args.plot or args.gif or args.video or args.mf_plot
    scenario = load(args.scenario)
    if args.planner is not None:
        scenario = dataclasses.replace(
            scenario, navigation=dataclasses.replace(scenario.navigation, planner=args.planner)
        )
    if pictures:
        _plotting(_plot_module()._require_matplotlib)
    if args.video:
        _plotting(_video_module().require_ffmpeg)
    result = _run_episode(scenario, args)
    if args.mf_time is not None and args.mf_time > result.time + 1e-9:
        raise _Failure(
            EXIT_BAD_INPUT,
            f"--mf-time: {args.mf_time:g} s is past the end of the episode, which lasted "
            f"{result.time:g} s ({result.outcome}): give a time from 0 to {result.time:g}",
        )
    if args.json:
        json.dump(result.to_json_dict(include_trajectory=args.trajectory), out, allow_nan=False)
        out.write("\n")
    else:
        _summary(result, scenario, out)
    plot = _plot_module() if pictures else None
    note = sys.stderr if args.json else out
    if plot is not None and args.plot:
        _plotting(plot.plot_run, scenario, result, args.plot, rays=args.rays)
        print(f"wrote {args.plot}", file=note)
    for path, write in ((args.gif, "save_gif"), (args.video, "save_mp4")):
        if plot is not None and path:
            # the total (frames and the held last one) comes with each frame
            with _progress(0, f"writing {path}", "frames", args) as bar:
                _plotting(
                    getattr(_video_module(), write),
                    scenario,
                    result,
                    path,
                    rays=args.rays,
                    progress=bar.update_to,
                )
            print(f"wrote {path}", file=note)
    if plot is not None and args.mf_plot:
        t = 0.0 if args.mf_time is None else float(args.mf_time)
        snap = sim.replay(scenario, t, mode=args.mode)
        _plotting(
            plot.plot_memberships, scenario, snap, args.mf_plot, mode=result.mode, rays=args.rays
        )
        print(f"wrote {args.mf_plot} (cycle at t = {snap.time:.1f} s)", file=note)
    return EXIT_OK


def _check_media_args(args: argparse.Namespace) -> None:
    """The picture options of ``run``: ``--video`` an .mp4, ``--gif`` not one, ``--rays`` /
    ``--no-rays`` with a picture to draw them in."""
    mp4 = ".mp4"
    if args.video is not None and not args.video.lower().endswith(mp4):
        raise _Failure(
            EXIT_BAD_INPUT, f"--video: writes an MP4: the file must end in .mp4, got {args.video!r}"
        )
    if args.gif is not None and args.gif.lower().endswith(mp4):
        raise _Failure(
            EXIT_BAD_INPUT, f"--gif: writes a GIF, not an MP4: use --video {args.gif} for an MP4"
        )
    if args.rays is not None and not (args.plot or args.gif or args.video or args.mf_plot):
        flag = "--rays" if args.rays else "--no-rays"
        raise _Failure(EXIT_BAD_INPUT, f"{flag} needs --plot, --gif, --video or --mf-plot")


def _video_module() -> Any:
    """:mod:`fuzzyavoid.video` (imported on demand: it imports matplotlib's modules)."""
    from . import video

    return video


def _progress(total: float, desc: str, unit: str, args: argparse.Namespace, **kw: Any) -> Any:
    """A :class:`~fuzzyavoid.progress.Progress` on stderr, off with ``--quiet``."""
    from .progress import Progress

    return Progress(total, desc=desc, unit=unit, enabled=not args.quiet, **kw)


def _run_episode(scenario: Scenario, args: argparse.Namespace) -> Any:
    """:func:`fuzzyavoid.sim.run` in ``--mode``, with its progress on stderr once it has run
    :data:`~fuzzyavoid.progress.RUN_DELAY` seconds (none with ``--quiet``: then the episode
    runs in one native call)."""
    from . import sim
    from .progress import RUN_DELAY

    if args.quiet:
        return sim.run(scenario, mode=args.mode)
    desc, unit = scenario.name, "s simulated"
    with _progress(scenario.max_time, desc, unit, args, decimals=1, delay=RUN_DELAY) as bar:
        result = sim.run(scenario, mode=args.mode, progress=bar.update_to)
        bar.close(total=result.time)
    return result


def _cmd_scenarios(out: TextIO) -> int:
    """``fuzzyavoid scenarios``."""
    names = builtin_names()
    width = max(len(n) for n in names)
    for name in names:
        s = load_builtin(name)
        print(f"{name:<{width}s}  {_first_sentence(s.description)}", file=out)
    return EXIT_OK


def _cmd_demo(args: argparse.Namespace, out: TextIO) -> int:
    """``fuzzyavoid demo``."""
    from . import sim

    runs = []
    for label, name in (("proposed", DEMO_PROPOSED), ("conventional", DEMO_CONVENTIONAL)):
        scenario = load_builtin(name)
        result = sim.run(scenario, mode=args.mode)
        runs.append((label, scenario, result))
        print(_one_line(result, scenario, f"{label}:"), file=out)
    if args.plot is None:
        # the plot is a bonus of the plain command: a base install (no matplotlib) still runs
        plot = _plot_module()
        try:
            plot.plot_demo(runs, DEMO_PLOT, rays=args.rays)
        except plot.PlotUnavailableError:
            print(f"no plot: plotting needs matplotlib ({plot.PLOT_INSTALL_HINT})", file=out)
            return EXIT_OK
        print(f"wrote {DEMO_PLOT}", file=out)
        return EXIT_OK
    _plotting(_plot_module().plot_demo, runs, args.plot, rays=args.rays)
    print(f"wrote {args.plot}", file=out)
    return EXIT_OK


#: Argument names of :func:`fuzzyavoid.sweep` -> their flags, for the one-line errors.
_SWEEP_FLAGS = {
    "set": "--set",
    "seeds": "--seeds",
    "jobs": "--jobs",
    "backend": "--backend",
    "address": "--address",
    "out": "--out",
    "resume": "--resume",
    "parquet": "--parquet",
    "sources": "SOURCE",
}


def _cmd_sweep(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """``fuzzyavoid sweep``."""
    import time

    from .sweep import MissingExtraError, sweep
    from .sweep_report import plot_report, report_table

    if args.plot and not args.report:
        raise _Failure(EXIT_BAD_INPUT, "--plot needs --report")
    if args.report and args.set:
        _plotting(_plot_module()._require_matplotlib)
    written = [0]

    def count(row: dict[str, Any]) -> None:
        written[0] += 1

    t0 = time.perf_counter()
    try:
        rows = sweep(
            args.sources,
            set=args.set,
            seeds=args.seeds,
            jobs=args.jobs,
            backend=args.backend,
            address=args.address,
            out=args.out,
            resume=args.resume,
            worlds_file=args.worlds_file,
            parquet=args.parquet,
            progress=not args.quiet,
            on_row=count,
            _stdout=None if args.out else out,
            _stderr=err,
        )
    except (ValueError, TypeError) as e:
        name, sep, rest = str(e).partition(": ")
        flag = _SWEEP_FLAGS.get(name) if sep else None
        raise _Failure(EXIT_BAD_INPUT, f"{flag}: {rest}" if flag else str(e)) from None
    except MissingExtraError as e:
        raise _Failure(EXIT_NO_PLOT, str(e)) from None
    except KeyboardInterrupt:
        where = f"in {args.out}" if args.out else "on stdout"
        go_on = "; --resume goes on" if args.out else ""
        raise _Failure(130, f"interrupted: {written[0]} new rows {where}{go_on}") from None
    keys = list(rows[0]["params"]) if rows else []
    if args.report:
        out.write(report_table(rows, keys))
        out.flush()
        plot = args.plot or (
            str(Path(args.out).with_suffix(".png")) if args.out else "sweep-report.png"
        )
        if _plotting(plot_report, rows, keys, plot) is not None:
            print(f"wrote {plot}", file=err)
    if not args.quiet:
        errors = sum(1 for r in rows if r.get("outcome") == "error")
        reached = sum(1 for r in rows if r.get("outcome") == "reached")
        print(
            f"sweep: {len(rows)} episodes ({written[0]} run now), {reached} reached, "
            f"{errors} errors; wall {time.perf_counter() - t0:.1f} s"
            + (f"; wrote {args.out} and {Path(args.out).with_suffix('.csv')}" if args.out else ""),
            file=err,
        )
    return EXIT_OK


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line with ``argv`` (default ``sys.argv[1:]``); returns the exit status."""
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv[:1] == ["bench"]:  # the benchmarks have their own parser
        from . import bench

        return bench.main(argv[1:], prog="fuzzyavoid bench")
    parser = _parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:  # --help, or a usage error already printed
        return int(e.code) if isinstance(e.code, int) else EXIT_BAD_INPUT
    out = sys.stdout
    try:
        if args.command == "run":
            return _cmd_run(args, out)
        if args.command == "scenarios":
            return _cmd_scenarios(out)
        if args.command == "demo":
            return _cmd_demo(args, out)
        if args.command == "sweep":
            return _cmd_sweep(args, out, sys.stderr)
        parser.print_help(out)
        return EXIT_BAD_INPUT
    except ScenarioError as e:
        where = e.source or getattr(args, "scenario", "") or "scenario"
        print(f"error: {where}: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except _Failure as e:
        print(f"error: {e.message}", file=sys.stderr)
        return e.status
    except BrokenPipeError:  # e.g. piped into head
        return EXIT_OK
    except KeyboardInterrupt:
        print("error: interrupted", file=sys.stderr)
        return 130
    except Exception as e:  # noqa: BLE001 - one line, no traceback, for any failure
        if os.environ.get("FUZZYAVOID_TRACEBACK"):
            raise
        print(f"error: {type(e).__name__}: {' '.join(str(e).split())}", file=sys.stderr)
        return EXIT_ERROR


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
