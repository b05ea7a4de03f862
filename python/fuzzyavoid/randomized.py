"""Seeded random scenarios: corridors with posts, boxes and gaps, for stress tests.

>>> from fuzzyavoid.randomized import random_scenario, conventional
>>> s = random_scenario(7)                    # the same scenario for the same seed, everywhere
>>> s.name
'random-7'
>>> c = conventional(s)                       # the paper's baseline robot in the same world

Each scenario is a straight corridor of random width (2.0 to 3.6 m) and length (7 to 11 m),
walls as segments, with one to four *barriers* along it, each at least 1.6 m from the next:

- ``post``: a circle (radius 0.08 to 0.35 m) anywhere across the corridor;
- ``wall-box``: a box on one wall, leaving a gap of random width (0.9 to 2.3 m) to the other;
- ``doorway``: two boxes, one on each wall, leaving a gap of random width (0.9 to 2.0 m) at a
  random offset;
- ``island``: a free-standing box of random size and angle.

The robot is the paper's body (0.35 m) with two arms (radius 0.25 m, length 0.25 m, axes
(0, +-0.25)) at random joint angles in [-10, 100] degrees, often asymmetric; the start is near
one end (random lateral offset and yaw within +-45 degrees), the goal near the other end.
Gaps are drawn without regard to the robot, so some are too narrow for it at any yaw: those
episodes end stuck or at the time limit, which is a correct outcome.

Validity is checked geometrically and the draw retried (a new draw from the same seeded
stream, so a seed still names one scenario): the start footprint of the arm robot *and* of the
conventional robot (one circle r = 0.70 m) keeps at least ``START_CLEARANCE`` from every
obstacle, and the goal point at least ``GOAL_CLEARANCE``. The result is a validated
:class:`~fuzzyavoid.scenario.Scenario` (built with :meth:`Scenario.from_dict`), so it also
passes every check of a scenario file; :meth:`Scenario.to_toml` writes it out for a bug report.
"""

from __future__ import annotations

import math
import random
from typing import Any

from .scenario import Scenario

__all__ = [
    "CONVENTIONAL_RADIUS",
    "GOAL_CLEARANCE",
    "START_CLEARANCE",
    "conventional",
    "random_dict",
    "random_scenario",
    "scenario_seed",
]

#: Radius of the conventional robot (paper Table 3: one circle, w = 1.40 m).
CONVENTIONAL_RADIUS = 0.70
#: Smallest distance from the start footprint (either robot) to any obstacle [m].
START_CLEARANCE = 0.25
#: Smallest distance from the goal point to any obstacle [m].
GOAL_CLEARANCE = 0.75
#: Draws tried per seed before giving up (never reached in practice).
MAX_TRIES = 1000


def scenario_seed(base: int, index: int) -> int:
    """The seed of scenario ``index`` of a batch started from ``base`` (stress_report, tests)."""
    return base * 100_000 + index


def _arm(side: str, angle_deg: float) -> dict[str, Any]:
    y = 0.25 if side == "left" else -0.25
    return {
        "side": side,
        "axis": [0.0, y],
        "length": 0.25,
        "radius": 0.25,
        "angle_deg": round(angle_deg, 3),
    }


def _box(name: str, x0: float, x1: float, y0: float, y1: float) -> dict[str, Any]:
    center = [round((x0 + x1) / 2, 4), round((y0 + y1) / 2, 4)]
    size = [round(x1 - x0, 4), round(y1 - y0, 4)]
    return {"name": name, "kind": "box", "center": center, "size": size, "angle_deg": 0.0}


def _barrier(rng: random.Random, k: int, x: float, half: float) -> list[dict[str, Any]]:
    """The obstacles of barrier ``k`` at corridor position ``x`` (walls at +-half)."""
    kind = rng.choice(["post", "post", "wall-box", "wall-box", "doorway", "doorway", "island"])
    depth = rng.uniform(0.2, 0.6)
    if kind == "post":
        r = rng.uniform(0.08, 0.35)
        y = rng.uniform(-half + r, half - r)
        return [
            {
                "name": f"post {k}",
                "kind": "circle",
                "center": [round(x, 4), round(y, 4)],
                "radius": round(r, 4),
            }
        ]
    if kind == "wall-box":
        gap = min(rng.uniform(0.9, 2.3), 2 * half - 0.3)
        if rng.random() < 0.5:  # on the left wall, the gap on the right
            return [_box(f"box {k}", x, x + depth, -half + gap, half)]
        return [_box(f"box {k}", x, x + depth, -half, half - gap)]
    if kind == "doorway":
        gap = min(rng.uniform(0.9, 2.0), 2 * half - 0.3)
        lo = rng.uniform(-half + 0.15, half - 0.15 - gap)  # the gap's right edge
        return [
            _box(f"door {k} right", x, x + depth, -half, lo),
            _box(f"door {k} left", x, x + depth, lo + gap, half),
        ]
    sx, sy = rng.uniform(0.2, 0.8), rng.uniform(0.2, 0.9)
    y = rng.uniform(-half + 0.2, half - 0.2)
    return [
        {
            "name": f"island {k}",
            "kind": "box",
            "center": [round(x + sx / 2, 4), round(y, 4)],
            "size": [round(sx, 4), round(sy, 4)],
            "angle_deg": round(rng.uniform(-60, 60), 2),
        }
    ]


def _draw(rng: random.Random, seed: int, max_time: float) -> dict[str, Any]:
    """One draw of the scenario dict (not yet checked)."""
    width = rng.uniform(2.0, 3.6)
    length = rng.uniform(7.0, 11.0)
    half = width / 2
    h, end = round(half, 4), round(length + 1.5, 4)
    walls = [
        {"name": "left wall", "kind": "segment", "points": [[-1.5, h], [end, h]]},
        {"name": "right wall", "kind": "segment", "points": [[-1.5, -h], [end, -h]]},
    ]
    obstacles = list(walls)
    x = rng.uniform(1.4, 2.4)
    for k in range(1, rng.randint(1, 4) + 1):
        if x > length - 1.6:
            break
        obstacles += _barrier(rng, k, x, half)
        x += rng.uniform(1.6, 3.0)
    if rng.random() < 0.3:
        left = right = rng.uniform(-10.0, 100.0)
    else:
        left, right = rng.uniform(-10.0, 100.0), rng.uniform(-10.0, 100.0)
    margin = min(half - 0.75, 0.6)
    start = [
        round(rng.uniform(-0.5, 0.3), 4),
        round(rng.uniform(-margin, margin), 4),
        round(rng.uniform(-45.0, 45.0), 2),
    ]
    goal = [
        round(length - rng.uniform(0.0, 0.8), 4),
        round(rng.uniform(-(half - 0.8), half - 0.8), 4),
    ]
    return {
        "name": f"random-{seed}",
        "description": (
            f"Seeded random corridor (fuzzyavoid.randomized, seed {seed}): width "
            f"{width:.2f} m, arms {left:.1f} / {right:.1f} deg."
        ),
        "robot": {"body_radius": 0.35, "arms": [_arm("left", left), _arm("right", right)]},
        "obstacles": obstacles,
        "start": {"pose": start},
        "goal": {"position": goal, "tolerance": 0.1},
        "run": {"max_time": max_time},
    }


def _valid(s: Scenario) -> bool:
    """Start footprints (this robot and the conventional one) and goal keep their clearance."""
    x, y, yaw = s.start
    c, si = math.cos(yaw), math.sin(yaw)
    circles = [tuple(row) for row in s.footprint().circle_array()]
    circles.append((0.0, 0.0, CONVENTIONAL_RADIUS))
    for o in s.obstacles:
        for cx, cy, r in circles:
            if o.distance((x + c * cx - si * cy, y + si * cx + c * cy)) - r < START_CLEARANCE:
                return False
        if o.distance(s.goal) < GOAL_CLEARANCE:
            return False
    return True


def random_dict(seed: int, *, max_time: float = 60.0) -> dict[str, Any]:
    """The scenario of ``seed`` as a TOML-shaped dict (see the module docstring)."""
    rng = random.Random(seed)
    for _ in range(MAX_TRIES):
        d = _draw(rng, seed, max_time)
        if _valid(Scenario.from_dict(d, source=d["name"])):
            return d
    raise RuntimeError(f"seed {seed}: no valid scenario in {MAX_TRIES} draws")  # pragma: no cover


def random_scenario(seed: int, *, max_time: float = 60.0) -> Scenario:
    """The validated scenario of ``seed`` (same seed, same scenario, on every machine)."""
    d = random_dict(seed, max_time=max_time)
    return Scenario.from_dict(d, source=d["name"])


def conventional(s: Scenario) -> Scenario:
    """The same world with the paper's conventional robot: one circle r = 0.70 m, rotation off
    (like the built-in ``paper-4.2-conventional``)."""
    d = s.to_dict()
    d["name"] = f"{s.name}-conventional"
    d["robot"] = {"circles": [{"center": [0.0, 0.0], "radius": CONVENTIONAL_RADIUS}]}
    d["controller"]["rotation"] = False
    return Scenario.from_dict(d, source=d["name"])
