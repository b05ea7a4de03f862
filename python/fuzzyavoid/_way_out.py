"""Could any motion have kept the robot off the person? (``fuzzyavoid bench people --way-out``)

A failed episode of a family whose person walks blind on a straight line (``crossing-*``,
``head-on``, ``overtaken``) is replayed from the moment the person first comes within the
lidar's range of the robot (the earliest any controller could know of them): the robot's pose
and velocity there, the person's true motion, and a set of manoeuvres the base can follow:

- accelerate at ``a_max`` in one of :data:`DIRECTIONS` directions (world frame) for
  :data:`PUSHES` seconds, speed at most ``v_max``, then brake to rest at ``a_max`` and stay;
- meanwhile, the heading held or turned by one of :data:`TURNS` as fast as the base can
  (``alpha_max``, at most ``omega_max``, from the robot's turn rate there), then held: a robot
  that must turn to fit beside the person (the arm robot, 1.35 m wide, in the 2.5 m corridor)
  may.

The episode had a way out when one of them keeps every footprint circle off the person's disc
and off every wall and polyline over :data:`HORIZON` seconds (backing away as fast as the person
walks, for all that time, counts). "No way out" means that no
manoeuvre of the set avoids the contact, even knowing the person's whole path from first sight;
it does not prove that no motion at all would (the finer timings and turns between the set's,
a turn and a push begun at different times, are not tried).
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
#: Turns of the heading [rad] tried with each translation (0: heading held).
TURNS: tuple[float, ...] = tuple(math.radians(d) for d in (0, 30, -30, 60, -60, 90, -90))


def turn_profile(
    turn: float, omega0: float, alpha_max: float, omega_max: float, steps: int
) -> np.ndarray:
    """The heading change [rad] at each of ``steps`` steps of :data:`STEP` of a turn by
    ``turn`` from turn rate ``omega0``: the rate moves by at most ``alpha_max`` a second
    towards the fastest that can still stop at ``turn`` (at most ``omega_max``), as the
    simulator's base follows a command."""
    out = np.empty(steps)
    phi, w = 0.0, float(omega0)
    dw = alpha_max * STEP
    for k in range(steps):
        rest = turn - phi
        want = math.copysign(min(omega_max, math.sqrt(2.0 * alpha_max * abs(rest))), rest)
        w1 = w + max(-dw, min(dw, want - w))
        phi += 0.5 * (w + w1) * STEP
        w = w1
        out[k] = phi
    return out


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
    turning: tuple[float, float] | None = None,
) -> bool:
    """Whether a manoeuvre of the set (module docstring) from the robot's state ``row``
    (``[t, x, y, yaw, vx, vy, omega]``, velocity in the robot frame) keeps ``circles`` ((N, 3)
    robot frame: x, y, r) off the person (``center``, ``velocity``, ``radius`` at time 0) and
    off ``walls`` ((S, 4) segments) over :data:`HORIZON`. ``turning``: ``(alpha_max,
    omega_max)`` [rad/s^2, rad/s] to try the :data:`TURNS` too; ``None``: heading held."""
    t0, x, y, yaw, vx, vy = (float(v) for v in row[:6])
    omega0 = float(row[6]) if len(row) > 6 else 0.0
    cs, sn = math.cos(yaw), math.sin(yaw)
    rot = np.array([[cs, -sn], [sn, cs]])
    radii = circles[:, 2]
    steps = int(round(HORIZON / STEP))
    # the turns tried, and (T, steps) each one's heading at each step
    if turning is None:
        turns: tuple[float, ...] = (0.0,)
        heading = np.full((1, steps), yaw)
    else:
        turns = TURNS
        heading = yaw + np.stack([turn_profile(a, omega0, *turning, steps) for a in turns])
    th = np.arange(DIRECTIONS) * (2.0 * math.pi / DIRECTIONS)
    per = DIRECTIONS * len(PUSHES)
    dirs = np.tile(
        np.repeat(np.stack([np.cos(th), np.sin(th)], axis=1), len(PUSHES), axis=0),
        (len(turns), 1),
    )
    pushes = np.tile(np.asarray(PUSHES), DIRECTIONS * len(turns))
    which = np.repeat(np.arange(len(turns)), per)  # the turn of each manoeuvre
    m = len(pushes)
    p = np.tile([x, y], (m, 1))
    v = np.tile(rot @ [vx, vy], (m, 1))
    c0 = np.asarray(person["center"], dtype=float)
    w = np.asarray(person["velocity"], dtype=float)
    reach = radii + float(person["radius"])
    ok = np.ones(m, dtype=bool)
    dv = a_max * STEP
    for k in range(1, steps + 1):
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
        h = heading[:, k - 1]  # (T,) each turn's heading now
        c_h, s_h = np.cos(h)[:, None], np.sin(h)[:, None]
        offsets = np.stack(
            [
                c_h * circles[None, :, 0] - s_h * circles[None, :, 1],
                s_h * circles[None, :, 0] + c_h * circles[None, :, 1],
            ],
            axis=-1,
        )  # (T, N, 2) world frame
        centres = p[:, None, :] + offsets[which]  # (M, N, 2)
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
    omega_max = float(sc.params().omega_max)
    return way_out(
        trajectory[k],
        circles,
        person,
        _segments(scenario["obstacles"]),
        motion.a_max,
        v_max,
        turning=(motion.alpha_max, omega_max),
    )
