"""Could any motion have kept the robot off the person? (``fuzzyavoid bench people --way-out``)

A failed episode of a family whose person walks blind on a straight line (``crossing-*``,
``head-on``, ``overtaken``) is replayed from the moment the person first comes within the
lidar's range of the robot (the earliest any controller could know of them): the robot's pose
and velocity there, the person's true motion, and a set of manoeuvres the base can follow:

- accelerate at ``a_max`` in one of :data:`DIRECTIONS` directions (world frame) for
  :data:`PUSHES` seconds, speed at most ``v_max``, then brake to rest at ``a_max`` and stay;
- the heading held (no turn: a robot that must turn to fit, the arm robot in the 2.5 m
  corridor, is judged without that help).

The episode had a way out when one of them keeps every footprint circle off the person's disc
and off every wall and polyline over :data:`HORIZON` seconds (backing away as fast as the person
walks, for all that time, counts). "No way out" means that no
manoeuvre of the set avoids the contact, even knowing the person's whole path from first sight;
it does not prove that no motion at all would (turning is not tried, nor the finer timings
between the set's).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

#: Directions of the manoeuvres' acceleration, evenly spaced.
DIRECTIONS = 72
#: How long each accelerates [s] before it brakes (the last: to the end of the horizon).
PUSHES: tuple[float, ...] = (*(0.1 * k for k in range(1, 31)), math.inf)
#: How long each manoeuvre is followed [s], and its time step [s].
HORIZON = 10.0
STEP = 0.05


def _segments(obstacles: list[dict[str, Any]]) -> np.ndarray:
    """The walls of ``obstacles`` (``segment`` and ``polyline`` kinds) as an (S, 4) array."""
    out = []
    for o in obstacles:
        if o.get("kind") in ("segment", "polyline"):
            pts = o["points"]
            out.extend([*pts[i], *pts[i + 1]] for i in range(len(pts) - 1))
    return np.asarray(out, dtype=float).reshape(-1, 4)


def _distance_to_segments(q: np.ndarray, seg: np.ndarray) -> np.ndarray:
    """Distance of each point of ``q`` (..., 2) to the nearest of ``seg`` (S, 4)."""
    if len(seg) == 0:
        return np.full(q.shape[:-1], np.inf)
    a, b = seg[:, :2], seg[:, 2:]
    d = b - a
    l2 = np.maximum((d * d).sum(axis=1), 1e-300)
    rel = q[..., None, :] - a  # (..., S, 2)
    f = np.clip((rel * d).sum(axis=-1) / l2, 0.0, 1.0)
    near = a + f[..., None] * d
    return np.sqrt(((q[..., None, :] - near) ** 2).sum(axis=-1)).min(axis=-1)


def first_sight(person: dict[str, Any], trajectory: np.ndarray, range_max: float) -> int | None:
    """Index of the first row of ``trajectory`` (``[t, x, y, ...]``) at which the person's
    centre (``center`` + ``velocity`` t) is within ``range_max`` of the robot's; ``None``:
    never."""
    c0 = np.asarray(person["center"], dtype=float)
    w = np.asarray(person["velocity"], dtype=float)
    t = trajectory[:, 0]
    pc = c0 + w * t[:, None]
    d = np.hypot(pc[:, 0] - trajectory[:, 1], pc[:, 1] - trajectory[:, 2])
    hit = np.nonzero(d <= range_max)[0]
    return int(hit[0]) if len(hit) else None


def way_out(
    row: np.ndarray,
    circles: np.ndarray,
    person: dict[str, Any],
    walls: np.ndarray,
    a_max: float,
    v_max: float,
) -> bool:
    """Whether a manoeuvre of the set (module docstring) from the robot's state ``row``
    (``[t, x, y, yaw, vx, vy, omega]``, velocity in the robot frame) keeps ``circles`` ((N, 3)
    robot frame: x, y, r) off the person (``center``, ``velocity``, ``radius`` at time 0) and
    off ``walls`` ((S, 4) segments) over :data:`HORIZON`."""
    t0, x, y, yaw, vx, vy = (float(v) for v in row[:6])
    cs, sn = math.cos(yaw), math.sin(yaw)
    rot = np.array([[cs, -sn], [sn, cs]])
    offsets = circles[:, :2] @ rot.T  # (N, 2) world frame, heading held
    radii = circles[:, 2]
    th = np.arange(DIRECTIONS) * (2.0 * math.pi / DIRECTIONS)
    dirs = np.repeat(np.stack([np.cos(th), np.sin(th)], axis=1), len(PUSHES), axis=0)
    pushes = np.tile(np.asarray(PUSHES), DIRECTIONS)
    m = len(pushes)
    p = np.tile([x, y], (m, 1))
    v = np.tile(rot @ [vx, vy], (m, 1))
    c0 = np.asarray(person["center"], dtype=float)
    w = np.asarray(person["velocity"], dtype=float)
    reach = radii + float(person["radius"])
    ok = np.ones(m, dtype=bool)
    dv = a_max * STEP
    for k in range(1, int(round(HORIZON / STEP)) + 1):
        t = k * STEP
        pushing = (t <= pushes + 1e-9)[:, None]
        pushed = v + dv * dirs
        speed = np.hypot(pushed[:, 0], pushed[:, 1])[:, None]
        pushed = np.where(speed > v_max, pushed * (v_max / np.maximum(speed, 1e-300)), pushed)
        s = np.hypot(v[:, 0], v[:, 1])[:, None]
        braked = np.where(s > dv, v * (1.0 - dv / np.maximum(s, 1e-300)), 0.0)
        v1 = np.where(pushing, pushed, braked)
        p = p + 0.5 * (v + v1) * STEP
        v = v1
        centres = p[:, None, :] + offsets[None, :, :]  # (M, N, 2)
        person_at = c0 + w * (t0 + t)
        gap = np.hypot(centres[..., 0] - person_at[0], centres[..., 1] - person_at[1]) - reach
        ok &= (gap > 0.0).all(axis=1)
        if len(walls):
            ok &= (_distance_to_segments(centres, walls) > radii).all(axis=1)
        if not ok.any():
            return False
    return bool(ok.any())


def episode_way_out(scenario: dict[str, Any], trajectory: np.ndarray) -> bool | None:
    """:func:`way_out` of a people episode (its TOML-shaped ``scenario`` and the run's
    ``trajectory``) from the person's first sight; ``None`` when the family's person does not
    walk a straight line (a social walker, a crowd) or is never in range."""
    from fuzzyavoid.scenario import Scenario

    people = [o for o in scenario["obstacles"] if o.get("name") == "person"]
    if len(people) != 1 or "velocity" not in people[0]:
        return None
    person = people[0]
    k = first_sight(person, trajectory, float(scenario["sensor"]["range_max"]))
    if k is None:
        return None
    sc = Scenario.from_dict(scenario, source=scenario["name"])
    circles = np.asarray(sc.footprint().circle_array(), dtype=float)
    motion = sc.motion
    v_max = float(scenario["controller"]["v_max"])
    return way_out(
        trajectory[k], circles, person, _segments(scenario["obstacles"]), motion.a_max, v_max
    )
