"""People families: ``fuzzyavoid bench people`` (issue "People and things that move").

Seeded scenes of people walking past the robot, each run with and without the tracker's
prediction (``[controller] predict``), for the paper's arm robot and the Jackal-like two-circle
robot::

    fuzzyavoid bench people [--seeds 0..19] [--families F1,F2] [--footprints arm,jackal]
                            [--way-out] [--jobs N] [--out FILE.jsonl] [--quiet]

The robot drives from (0, 0) to (8, 0) (goal tolerance 0.3 m, 30 s) in the default mode, v_max
1.0 m/s, d_s 0.1 m, 1440 beams to 4 m with 0.01 m range noise. A person is a circle of radius
0.3 m. The families (:data:`FAMILIES`), each seed drawing its own variant:

- ``crossing-S-left`` / ``crossing-S-right`` (S = 0.5, 1.0, 1.5 m/s): the person crosses the
  robot's line at x = 4 m, timed to arrive within 1 s of the robot (uniform);
- ``head-on``: a 2.5 m corridor, the person walking at 1.0 m/s towards the robot from x = 9 m,
  offset up to 0.4 m across it;
- ``overtaken``: the same corridor, a person at 1.5 m/s coming from behind (x = -4.5 m,
  :data:`OVERTAKER_START`), offset up to 0.6 m: they catch the robot up at about x = 4.6 m,
  5.6 s on, with the robot at its speed;
- ``head-on-social`` / ``overtaken-social``: the same two with a person who sees the robot and
  steps aside as people do (a social walker, ``behavior = "social"``);
- ``crowd-5`` / ``crowd-10``: a 10 m x 10 m room crossed corner to corner, (1.2, 1.2) to
  (8.8, 8.8) (60 s), among 5 or 10 social walkers at 0.5-1.2 m/s (``[crowd]``, seeded).

The people of the first eight walk blind, straight through the robot's place.

Each episode is a JSON line: ``family``, ``footprint``, ``seed``, ``predict``, ``outcome``,
``time`` [s], ``min_clearance`` [m], and ``hit`` (``"moving"``: the robot was moving when it
touched, ``"standing"``: a person walked into a robot at rest, ``null``: no contact), and
``way_out``: with ``--way-out``, for an episode not reached whose person walks blind, whether
any of a set of manoeuvres from the person's first sight would have kept off them and the walls
(``true`` / ``false``; :mod:`fuzzyavoid._way_out`), else ``null``. The table after them gives,
per family and footprint, reached %, contacts while moving, contacts standing and the least
clearance, without and with prediction (with ``--way-out``, then the failures that had a way
out, of those checked).
"""

from __future__ import annotations

import argparse
import concurrent.futures
import json
import math
import os
import sys
from collections.abc import Iterable, Iterator, Sequence
from typing import Any, TextIO

import numpy as np

from fuzzyavoid.bench import JACKAL_CIRCLES, _Failure
from fuzzyavoid.scenario import Scenario
from fuzzyavoid.sim import run
from fuzzyavoid.sweep import parse_seeds

__all__ = [
    "FAMILIES",
    "FOOTPRINTS",
    "check_names",
    "people_scenario_dict",
    "run_people",
    "table",
]

#: The families, in table order.
FAMILIES: tuple[str, ...] = (
    *(f"crossing-{s}-{side}" for s in ("0.5", "1.0", "1.5") for side in ("left", "right")),
    "head-on",
    "overtaken",
    "head-on-social",
    "overtaken-social",
    "crowd-5",
    "crowd-10",
)

#: The robots: the paper's arm robot (body 0.35 m, arms at 45 deg) and the Jackal-like one.
FOOTPRINTS: dict[str, dict[str, Any]] = {
    "arm": {
        "body_radius": 0.35,
        "arms": [
            {
                "side": "left",
                "axis": [0.0, 0.25],
                "length": 0.25,
                "radius": 0.25,
                "angle_deg": 45.0,
            },
            {
                "side": "right",
                "axis": [0.0, -0.25],
                "length": 0.25,
                "radius": 0.25,
                "angle_deg": 45.0,
            },
        ],
    },
    "jackal": {"circles": [{"center": [x, y], "radius": r} for x, y, r in JACKAL_CIRCLES]},
}

#: The person's radius [m], the robot's speed limit [m/s] and safe distance [m].
PERSON_RADIUS = 0.3
V_MAX = 1.0
SAFE_DISTANCE = 0.1
#: A robot slower than this [m/s] at the contact was standing.
STANDING_SPEED = 0.05
#: When the robot gets to x = 4 m, accelerating at 0.5 m/s^2 to 1 m/s [s].
ROBOT_AT_CROSSING = 5.0
#: Where the overtaking person starts [m] (x; the robot starts at 0, at rest). From 1.5 m
#: behind, they touched the robot 0.6 s on, before it could move out of their way at a_max.
OVERTAKER_START = -4.5


def _corridor() -> list[dict[str, Any]]:
    return [
        {"name": f"wall {y:+.2f}", "kind": "segment", "points": [[-4.0, y], [14.0, y]]}
        for y in (-1.25, 1.25)
    ]


def _person(center: Sequence[float], velocity: Sequence[float]) -> dict[str, Any]:
    return {
        "name": "person",
        "kind": "circle",
        "center": [float(center[0]), float(center[1])],
        "radius": PERSON_RADIUS,
        "velocity": [float(velocity[0]), float(velocity[1])],
    }


def _social(waypoints: list[list[float]], speed: float) -> dict[str, Any]:
    return {
        "name": "person",
        "kind": "circle",
        "radius": PERSON_RADIUS,
        "waypoints": [[float(x), float(y)] for x, y in waypoints],
        "speed": speed,
        "behavior": "social",
    }


def _robot(footprint: str, seed: int, predict: bool) -> dict[str, Any]:
    """The robot, controller and sensor tables every family shares."""
    return {
        "robot": dict(FOOTPRINTS[footprint]),
        "controller": {
            "mode": "default",
            "v_max": V_MAX,
            "safe_distance": SAFE_DISTANCE,
            "predict": bool(predict),
        },
        "sensor": {"beams": 1440, "range_max": 4.0, "noise_std": 0.01, "seed": int(seed)},
    }


def _crowd(count: int, footprint: str, seed: int, predict: bool) -> dict[str, Any]:
    return {
        "name": f"people-crowd-{count}-{footprint}-{seed}",
        **_robot(footprint, seed, predict),
        "obstacles": [
            {
                "name": "walls",
                "kind": "polyline",
                "points": [[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0], [0.0, 0.0]],
            }
        ],
        "crowd": {
            "count": count,
            "area": [0.5, 0.5, 9.5, 9.5],
            "speed": [0.5, 1.2],
            "radius": 0.25,
            "seed": int(seed),
        },
        "start": {"position": [1.2, 1.2], "yaw_deg": 45.0},
        "goal": {"position": [8.8, 8.8], "tolerance": 0.3},
        "run": {"max_time": 60.0},
    }


def check_names(families: Iterable[str], footprints: Iterable[str]) -> None:
    """Raise ``ValueError`` naming ``family`` or ``footprint`` for one that is not in
    :data:`FAMILIES` / :data:`FOOTPRINTS`."""
    for family in families:
        if family not in FAMILIES:
            raise ValueError(f"family: unknown {family!r}; one of {', '.join(FAMILIES)}")
    for footprint in footprints:
        if footprint not in FOOTPRINTS:
            raise ValueError(f"footprint: unknown {footprint!r}; one of {', '.join(FOOTPRINTS)}")


def people_scenario_dict(
    family: str, footprint: str, seed: int, predict: bool = False
) -> dict[str, Any]:
    """The TOML-shaped scenario dict of one episode: ``family`` of :data:`FAMILIES`,
    ``footprint`` of :data:`FOOTPRINTS`, the variant drawn from ``seed`` (which also seeds the
    lidar's noise), ``predict`` the controller's prediction. Raises ``ValueError`` naming
    ``family`` or ``footprint`` for an unknown one."""
    check_names((family,), (footprint,))
    rng = np.random.default_rng([int(seed), FAMILIES.index(family)])
    if family.startswith("crossing"):
        _, speed_text, side_text = family.split("-")
        speed = float(speed_text)
        side = 1.0 if side_text == "left" else -1.0
        dt = rng.uniform(-1.0, 1.0)
        y0 = side * speed * (ROBOT_AT_CROSSING + dt)
        obstacles = [_person([4.0, y0], [0.0, -side * speed])]
    elif family == "head-on":
        obstacles = [*_corridor(), _person([9.0, rng.uniform(-0.4, 0.4)], [-1.0, 0.0])]
    elif family == "overtaken":
        y = rng.uniform(-0.6, 0.6)
        obstacles = [*_corridor(), _person([OVERTAKER_START, y], [1.5, 0.0])]
    elif family == "head-on-social":
        y = rng.uniform(-0.4, 0.4)
        obstacles = [*_corridor(), _social([[9.0, y], [-3.5, y]], 1.0)]
    elif family == "overtaken-social":
        y = rng.uniform(-0.6, 0.6)
        obstacles = [*_corridor(), _social([[OVERTAKER_START, y], [13.5, y]], 1.5)]
    else:
        return _crowd(int(family.split("-")[1]), footprint, seed, predict)
    return {
        "name": f"people-{family}-{footprint}-{seed}",
        **_robot(footprint, seed, predict),
        "obstacles": obstacles,
        "start": {"position": [0.0, 0.0], "yaw_deg": 0.0},
        "goal": {"position": [8.0, 0.0], "tolerance": 0.3},
        "run": {"max_time": 30.0},
    }


def run_episode(
    task: tuple[str, str, int, bool] | tuple[str, str, int, bool, bool],
) -> dict[str, Any]:
    """One episode of :func:`people_scenario_dict` ``(family, footprint, seed, predict[,
    way_out])``, as its JSON row (``way_out``: check a failure for a way out, default no)."""
    family, footprint, seed, predict = task[:4]
    check = bool(task[4]) if len(task) > 4 else False
    d = people_scenario_dict(family, footprint, seed, predict)
    r = run(Scenario.from_dict(d, source=d["name"]))
    hit = None
    if r.collided:
        last = r.trajectory[-1]
        hit = "moving" if math.hypot(last[4], last[5]) > STANDING_SPEED else "standing"
    way = None
    if check and str(r.outcome) != "reached":
        from fuzzyavoid._way_out import episode_way_out

        way = episode_way_out(d, r.trajectory)
    return {
        "family": family,
        "footprint": footprint,
        "seed": int(seed),
        "predict": bool(predict),
        "outcome": str(r.outcome),
        "time": float(r.time),
        "min_clearance": float(r.min_clearance),
        "hit": hit,
        "way_out": way,
    }


def run_people(
    seeds: Iterable[int],
    families: Sequence[str] = FAMILIES,
    footprints: Sequence[str] = tuple(FOOTPRINTS),
    predict: Sequence[bool] = (False, True),
    jobs: int = 1,
    way_out: bool = False,
) -> Iterator[dict[str, Any]]:
    """Run every family x footprint x seed x predict, ``jobs`` processes at a time; yields
    the rows (:func:`run_episode`; ``way_out``: each failure checked for a way out) in that
    order."""
    tasks = [
        (f, fp, int(s), p, way_out)
        for f in families
        for fp in footprints
        for s in seeds
        for p in predict
    ]
    check_names(families, footprints)  # before any process starts
    if jobs <= 1 or len(tasks) <= 1:
        yield from map(run_episode, tasks)
        return
    with concurrent.futures.ProcessPoolExecutor(max_workers=jobs) as pool:
        yield from pool.map(run_episode, tasks, chunksize=4)


def table(rows: Sequence[dict[str, Any]]) -> str:
    """The markdown table of ``rows``: per family and footprint, without -> with prediction,
    reached % / contacts while moving / contacts standing / least clearance [m]."""
    cells: dict[tuple[str, str], dict[bool, list[dict[str, Any]]]] = {}
    for r in rows:
        cells.setdefault((r["family"], r["footprint"]), {}).setdefault(r["predict"], []).append(r)

    def cell(rs: list[dict[str, Any]] | None) -> str:
        if not rs:
            return "-"
        n = len(rs)
        reached = 100.0 * sum(r["outcome"] == "reached" for r in rs) / n
        moving = sum(r["hit"] == "moving" for r in rs)
        standing = sum(r["hit"] == "standing" for r in rs)
        least = min(r["min_clearance"] for r in rs)
        out = f"{reached:.0f} / {moving} / {standing} / {least:.3f} (n {n})"
        checked = [r["way_out"] for r in rs if r.get("way_out") is not None]
        if checked:
            out += f"; way out {sum(checked)} of {len(checked)}"
        return out

    out = [
        "| family | robot | predict off | predict on |",
        "| --- | --- | --- | --- |",
    ]
    for (family, fp), by in cells.items():
        out.append(f"| {family} | {fp} | {cell(by.get(False))} | {cell(by.get(True))} |")
    return "\n".join(out)


def add_parser(sub: Any) -> None:
    """The ``people`` subcommand of ``fuzzyavoid bench`` (its options)."""
    p = sub.add_parser(
        "people",
        help="people crossing, head-on and overtaking, with and without prediction",
        description=__doc__.split("\n\n")[1] if __doc__ else None,
        epilog="exit status: 0 the episodes ran; 2 bad arguments; 1 unexpected failure",
    )
    p.add_argument("--seeds", default="0..19", help="seeds, e.g. 0..19 or 1,3,5 (0..19)")
    p.add_argument("--families", default=None, help="comma separated (default: all)")
    p.add_argument("--footprints", default="arm,jackal", help="comma separated (arm,jackal)")
    p.add_argument(
        "--way-out",
        action="store_true",
        help="check each failure with a person walking blind: could a manoeuvre have kept off?",
    )
    p.add_argument("--jobs", type=int, default=None, metavar="N", help="processes (all cores)")
    p.add_argument("--out", default=None, metavar="FILE.jsonl", help="rows here, not stdout")
    p.add_argument("--quiet", action="store_true", help="no table on stderr")


def main_people(args: argparse.Namespace, stdout: TextIO, stderr: TextIO) -> int:
    """Run ``fuzzyavoid bench people`` with parsed ``args``."""
    families = tuple(args.families.split(",")) if args.families else FAMILIES
    footprints = tuple(x for x in args.footprints.split(",") if x)
    jobs = args.jobs if args.jobs is not None else (os.cpu_count() or 1)
    try:
        seeds = parse_seeds(args.seeds) or [0]
        if not footprints:
            raise ValueError("--footprints: empty")
        check_names(families, footprints)
        if jobs < 1:
            raise ValueError(f"--jobs: must be >= 1, got {jobs}")
    except ValueError as e:
        raise _Failure(str(e)) from None
    out = open(args.out, "w", encoding="utf-8") if args.out else stdout
    rows = []
    try:
        for row in run_people(seeds, families, footprints, jobs=jobs, way_out=args.way_out):
            rows.append(row)
            out.write(json.dumps(row) + "\n")
            out.flush()
    finally:
        if args.out:
            out.close()
    if not args.quiet:
        print(table(rows), file=stderr)
    return 0


if __name__ == "__main__":  # pragma: no cover
    from fuzzyavoid.bench import main

    sys.exit(main(["people", *sys.argv[1:]], prog="python -m fuzzyavoid.people"))
