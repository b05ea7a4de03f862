#!/usr/bin/env python3
"""Run seeded random corridors (fuzzyavoid.randomized) in three configurations and print a
markdown report: the default mode, mode "paper", and the paper's conventional baseline (one
circle r = 0.70 m, rotation off) in the same worlds.

    python scripts/stress_report.py --count 500 --seed 1 [--jobs 2] [--max-time 60]

Scenario i has seed ``base * 100000 + i`` (``fuzzyavoid.randomized.scenario_seed``), so any row
can be re-run alone: ``fuzzyavoid.randomized.random_scenario(seed)``. Collisions are listed by
seed with the scenario as TOML (``--dump DIR``) for a bug report. Exit status 1 when the default
mode or the conventional baseline collided, else 0.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

from fuzzyavoid.randomized import conventional, random_scenario, scenario_seed
from fuzzyavoid.sim import Result, run

CONFIGS = ("default", "paper", "conventional")
OUTCOMES = ("reached", "stuck", "timeout", "collided")


def run_one(seed: int, config: str, max_time: float) -> tuple[int, str, Result]:
    """One episode of scenario ``seed`` in ``config``."""
    s = random_scenario(seed, max_time=max_time)
    if config == "conventional":
        return seed, config, run(conventional(s))
    return seed, config, run(s, mode=config)


def median(xs: list[float]) -> float:
    return statistics.median(xs) if xs else float("nan")


def table(results: dict[str, list[tuple[int, Result]]]) -> str:
    """The markdown summary table."""
    head = (
        "| mode | episodes | reached | success rate | collisions | stuck | timeout "
        "| median min clearance [m] | median total rotation [deg] "
        "| median rotation, reached [deg] | median time, reached [s] |"
    )
    lines = [head, "|" + "---|" * 11]
    for config in CONFIGS:
        rs = [r for _, r in results[config]]
        n = len(rs)
        count = {o: sum(r.outcome == o for r in rs) for o in OUTCOMES}
        reached = [r for r in rs if r.reached]
        lines.append(
            f"| {config} | {n} | {count['reached']} | {100.0 * count['reached'] / max(n, 1):.1f} % "
            f"| {count['collided']} | {count['stuck']} | {count['timeout']} "
            f"| {median([r.min_clearance for r in rs]):.3f} "
            f"| {median([r.total_rotation_deg for r in rs]):.1f} "
            f"| {median([r.total_rotation_deg for r in reached]):.1f} "
            f"| {median([r.time for r in reached]):.1f} |"
        )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--count", type=int, default=500, help="number of scenarios (500)")
    ap.add_argument("--seed", type=int, default=1, help="base seed (1)")
    ap.add_argument(
        "--jobs",
        type=int,
        default=2,
        help="parallel episodes (2; the GIL is released while an episode runs)",
    )
    ap.add_argument("--max-time", type=float, default=60.0, help="time limit per episode [s]")
    ap.add_argument("--dump", metavar="DIR", help="write every collided scenario as TOML here")
    args = ap.parse_args(argv)

    seeds = [scenario_seed(args.seed, i) for i in range(args.count)]
    jobs = [(s, c) for s in seeds for c in CONFIGS]
    results: dict[str, list[tuple[int, Result]]] = {c: [] for c in CONFIGS}
    t0 = time.monotonic()
    with ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        for seed, config, r in pool.map(lambda j: run_one(j[0], j[1], args.max_time), jobs):
            results[config].append((seed, r))
    wall = time.monotonic() - t0

    print(f"## Stress report: {args.count} random corridors, base seed {args.seed}\n")
    print(
        f"fuzzyavoid.randomized scenarios {seeds[0]}..{seeds[-1]}, time limit "
        f"{args.max_time:g} s, {len(jobs)} episodes in {wall:.0f} s ({args.jobs} jobs).\n"
    )
    print(table(results))
    collided: dict[str, list[int]] = {
        c: sorted(seed for seed, r in results[c] if r.collided) for c in CONFIGS
    }
    outcome = {c: dict(results[c]) for c in CONFIGS}
    missed = {seed for seed in seeds if not outcome["default"][seed].reached}
    behind = sorted(seed for seed in missed if outcome["conventional"][seed].reached)
    paper_only = sorted(seed for seed in missed if outcome["paper"][seed].reached)
    print()
    print(
        f"- default not reached where the conventional baseline reached: {len(behind)}"
        + (
            f" (seeds {', '.join(map(str, behind[:20]))}{' ...' if len(behind) > 20 else ''})"
            if behind
            else ""
        )
    )
    print(
        f"- default not reached where mode paper reached: {len(paper_only)}"
        + (
            f" (seeds {', '.join(map(str, paper_only[:20]))}"
            f"{' ...' if len(paper_only) > 20 else ''})"
            if paper_only
            else ""
        )
    )
    for c in CONFIGS:
        if collided[c]:
            print(f"- {c} collided in seeds: {', '.join(map(str, collided[c]))}")
            for seed, r in results[c]:
                if r.collided:
                    x, y = r.trajectory[-1, 1], r.trajectory[-1, 2]
                    print(
                        f"  - seed {seed}: t = {r.time:.1f} s at ({x:.2f}, {y:.2f}), "
                        f"clearance {dict((k, round(v, 3)) for k, v in r.clearance.items())}"
                    )
        else:
            print(f"- {c}: no collision")
    if args.dump:
        out = Path(args.dump)
        out.mkdir(parents=True, exist_ok=True)
        for c in CONFIGS:
            for seed in collided[c]:
                s = random_scenario(seed, max_time=args.max_time)
                s = conventional(s) if c == "conventional" else s.with_mode(c)
                (out / f"{s.name}-{c}.toml").write_text(s.to_toml())
    bad: Any = collided["default"] or collided["conventional"]
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
