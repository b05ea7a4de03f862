"""What a sweep costs and gains (``fuzzyavoid.sweep``; docs/sweep.md).

    python benches/sweep_bench.py [--worlds-file PATH] [--barn-repeats 3] [--loop-repeats 3]
                                  [--episodes 1000] [--max-time 0.5] [--barn-max-time T]

(a) Speed-up: the 150 BARN worlds at the settings of ``fuzzyavoid bench barn`` (v_max 0.5 m/s,
d_s 0.1 m, default mode, 100 s; ``--barn-max-time`` shortens them) swept with ``jobs=2`` and
``jobs=1``, the two alternating, ``--barn-repeats`` times each; the ratio of the medians,
whether the two gave the same rows (they must), and how many episodes were running on average
(the rows' ``wall_time`` summed over the sweep's wall time: near 2 when the two workers are
kept busy, whatever else the machine runs, which slows the episodes themselves).

(b) Overhead: ``--episodes`` short episodes (paper-4.2 cut to ``--max-time`` s, noisy scans,
one seed each) swept with ``jobs=1`` into a JSONL file (with its final rewrite and the CSV,
no progress bar), against two plain loops over the same episodes: ``run_episode`` (the sweep's
own episode function, so the difference is the sweep's bookkeeping) and a hand-written loop of
``Scenario.from_dict`` + ``sim.run`` (what a user writes without the sweep, no rows built).
One sweep of all the episodes runs, and each time it has written a row, its ``on_row`` runs the
same episode in each loop's body (``run_episode(ep)``; ``sim.run(Scenario.from_dict(d))``),
the order alternating, timed apart: the sweep's time is its wall-clock (and CPU) time less
theirs. A minute of the machine's other load falls on the three alike, episode by episode, and
the sweep's set-up and final rewrite are paid once, as in use. ``--loop-repeats`` passes; the
medians of the times and of the ratios (the target: <= 1.05), and the sweep's own time: its
time less the sum of its rows' ``wall_time`` (the episodes).

Medians of wall-clock seconds; the machine's load average is printed with them (the numbers
are only as quiet as the machine).
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from fuzzyavoid import sim
from fuzzyavoid.barn import default_worlds_paths
from fuzzyavoid.scenario import Scenario
from fuzzyavoid.sweep import _with_settings, expand_sources, run_episode, sweep, tasks


def _strip(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Rows without the wall-clock field."""
    return [{k: v for k, v in r.items() if k != "wall_time"} for r in rows]


def _time(fn: Callable[[], Any]) -> tuple[float, float]:
    """Wall-clock and CPU seconds (this process: all of a ``jobs=1`` sweep) of ``fn()``."""
    t0, c0 = time.perf_counter(), time.process_time()
    fn()
    return time.perf_counter() - t0, time.process_time() - c0


def _load() -> str:
    """The 1, 5 and 15 minute load averages."""
    one, five, fifteen = os.getloadavg()
    return f"load average {one:.2f}, {five:.2f}, {fifteen:.2f}"


def speedup(worlds_file: Path | None, repeats: int, max_time: float | None) -> None:
    """(a): BARN, jobs 2 against jobs 1."""
    settings = {"run.max_time": [max_time]} if max_time is not None else None
    times: dict[int, list[float]] = {1: [], 2: []}
    busy: dict[int, list[float]] = {1: [], 2: []}  # the rows' wall_time summed / wall time
    rows: dict[int, list[dict[str, Any]]] = {}
    for i in range(repeats):
        for jobs in (1, 2) if i % 2 == 0 else (2, 1):
            t0 = time.perf_counter()
            got = sweep(["barn"], set=settings, jobs=jobs, worlds_file=worlds_file)
            t = time.perf_counter() - t0
            times[jobs].append(t)
            busy[jobs].append(sum(r["wall_time"] for r in got) / t)
            rows[jobs] = got
            print(
                f"  barn jobs={jobs}: {t:.2f} s, episodes in flight {busy[jobs][-1]:.2f} "
                f"({_load()})",
                flush=True,
            )
    m1, m2 = statistics.median(times[1]), statistics.median(times[2])
    same = _strip(rows[1]) == _strip(rows[2])
    n = len(rows[1])
    print(
        f"(a) {n} BARN worlds{'' if max_time is None else f' cut to {max_time:g} s'}: "
        f"jobs=1 {m1:.2f} s, jobs=2 {m2:.2f} s (medians of {repeats}): speed-up "
        f"{m1 / m2:.2f}x; rows identical: {same}; episodes in flight (the rows' wall_time "
        f"summed over the wall time) {statistics.median(busy[1]):.2f} / "
        f"{statistics.median(busy[2]):.2f}"
    )


_LOOPS = ("run_episode loop", "hand loop")


def _overhead_pass(
    eps: list[Any], dicts: list[dict[str, Any]], settings: dict[str, list[Any]], out: Path
) -> tuple[dict[str, float], dict[str, float], float]:
    """One sweep of ``eps``, each episode followed (from ``on_row``) by the same one in each
    plain loop's body, the order alternating: wall and CPU time per name (the sweep's less the
    loops'), and the sweep's own time (less its rows' ``wall_time``) [s]."""
    beside = {k: [0.0, 0.0] for k in _LOOPS}
    inside = [0.0]

    def loops(row: dict[str, Any]) -> None:
        k = int(row["seed"])
        inside[0] += row["wall_time"]
        bodies = {
            "run_episode loop": lambda: run_episode(eps[k]),
            "hand loop": lambda: sim.run(Scenario.from_dict(dicts[k], source="paper-4.2")),
        }
        for name in _LOOPS if k % 2 == 0 else _LOOPS[::-1]:
            t, c = _time(bodies[name])
            beside[name][0] += t
            beside[name][1] += c

    seeds = f"0..{len(eps) - 1}"
    t, c = _time(
        lambda: sweep(["paper-4.2"], set=settings, seeds=seeds, jobs=1, out=out, on_row=loops)
    )
    wall = {"sweep": t - sum(v[0] for v in beside.values())}
    cpu = {"sweep": c - sum(v[1] for v in beside.values())}
    for name in _LOOPS:
        wall[name], cpu[name] = beside[name]
    return wall, cpu, wall["sweep"] - inside[0]


def overhead(episodes: int, max_time: float, repeats: int) -> None:
    """(b): one sweep of all the episodes against plain loops over the same episodes, run
    episode by episode beside it."""
    settings = {"run.max_time": [max_time], "sensor.noise_std": [0.01]}
    eps = tasks(expand_sources(["paper-4.2"]), settings, list(range(episodes)))
    dicts = [_with_settings(ep.base or {}, {**ep.params, "sensor.seed": ep.seed}) for ep in eps]
    names = ("sweep", *_LOOPS)
    wall: dict[str, list[float]] = {k: [] for k in names}  # per pass [s]
    cpu: dict[str, list[float]] = {k: [] for k in names}
    own: list[float] = []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(repeats):
            w, c, o = _overhead_pass(eps, dicts, settings, Path(tmp) / "rows.jsonl")
            for k in names:
                wall[k].append(w[k])
                cpu[k].append(c[k])
            own.append(o)
            print(
                f"  pass {i + 1}: "
                + ", ".join(f"{k} {w[k]:.3f} s (cpu {c[k]:.3f} s)" for k in names)
                + f"; sweep / hand loop {w['sweep'] / w['hand loop']:.3f} ({_load()})",
                flush=True,
            )
    print(
        f"(b) {episodes} episodes of paper-4.2 cut to {max_time:g} s, jobs=1: one sweep, each "
        f"episode followed (in the sweep's on_row) by the same episode in each plain loop, the "
        f"order alternating; {repeats} passes. The sweep's own time (its wall time less its "
        f"rows' wall_time, median): {statistics.median(own):.3f} s = "
        f"{100.0 * statistics.median(o / w for o, w in zip(own, wall['sweep'])):.2f} % of it"
    )
    for label, times in (("wall", wall), ("cpu", cpu)):
        ratio = {k: [x / y for x, y in zip(times["sweep"], times[k])] for k in _LOOPS}
        print(
            f"(b) {label} time (medians of {repeats}): sweep "
            f"{statistics.median(times['sweep']):.3f} s, run_episode loop "
            f"{statistics.median(times['run_episode loop']):.3f} s, hand loop "
            f"{statistics.median(times['hand loop']):.3f} s; sweep / run_episode loop "
            f"{statistics.median(ratio['run_episode loop']):.3f}, sweep / hand loop "
            f"{statistics.median(ratio['hand loop']):.3f} "
            f"(passes {', '.join(f'{r:.3f}' for r in ratio['hand loop'])}; target <= 1.05)"
        )


def main(argv: list[str] | None = None) -> int:
    """Run (a) and (b); returns the exit status."""
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--worlds-file", type=Path, default=None, help="BARN worlds.json")
    p.add_argument("--barn-repeats", type=int, default=3, help="runs of each job count (3)")
    p.add_argument("--barn-max-time", type=float, default=None, help="cut the BARN episodes [s]")
    p.add_argument("--loop-repeats", type=int, default=3, help="passes (3)")
    p.add_argument("--episodes", type=int, default=1000, help="short episodes for (b) (1000)")
    p.add_argument("--max-time", type=float, default=0.5, help="their length [s] (0.5)")
    p.add_argument("--skip-barn", action="store_true", help="only (b)")
    args = p.parse_args(argv)
    print(
        f"{platform.processor() or platform.machine()}, {len(os.sched_getaffinity(0))} usable "
        f"cores, Python {platform.python_version()}; {_load()}"
    )
    if not args.skip_barn:
        paths = [args.worlds_file] if args.worlds_file else default_worlds_paths()
        if not any(p.is_file() for p in paths):
            print(f"no BARN worlds file (tried {', '.join(map(str, paths))})", file=sys.stderr)
            return 2
        speedup(args.worlds_file, args.barn_repeats, args.barn_max_time)
    overhead(args.episodes, args.max_time, args.loop_repeats)
    print(f"done; {_load()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
