"""The safety layer from Python: ``fuzzyavoid.Governor`` on its own, its promise checked
against the simulator's base model (hypothesis), the ``[safety]`` and ``[sensor] dropout /
blackout`` scenario keys, a sensor blackout and dropouts in closed-loop episodes, and bad input.

The Rust side is ``tests/safety.rs``. ``docs/BAD_INPUT.md`` lists the bad inputs (rows F16, F17,
G3, S1-S10; the parametrized tests carry the row ids) and what blind scans do ("Blind scans")."""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import fuzzyavoid as fa
import numpy as np
import pytest
from fuzzyavoid.scenario import SafetySpec, Scenario, ScenarioError, SensorSpec
from fuzzyavoid.sim import make_simulator
from helpers import raises
from hypothesis import example, given, note, settings
from hypothesis import strategies as st

N = 1440
INC = 2 * math.pi / N
DISC = fa.Footprint.circles([(0.0, 0.0, 0.3)])
#: A wall 0.6 m ahead of the robot origin, 2 m long.
WALL = np.array([[0.6, -1.0 + 0.1 * i] for i in range(21)])
MINIMAL = """\
obstacles = []
[start]
pose = [0.0, 0.0, 0.0]
[goal]
position = [3.0, 0.0]
"""


# --------------------------------------------------------------------------------------------
# The governor on its own


def test_a_wall_too_near_to_stop_from_full_speed_is_governed() -> None:
    gov = fa.Governor(DISC)
    g = gov.govern(WALL, (0.5, 0.0, 0.0), velocity=(0.5, 0.0, 0.0))
    assert g["vx"] < 0.5, g
    assert g["intervention"] in ("scaled", "stopped"), g
    assert 0.0 <= g["scale"] < 1.0, g
    assert g["clearance"] == pytest.approx(0.3)  # 0.6 m to the wall minus the 0.3 m radius
    assert set(g) == {"vx", "vy", "omega", "scale", "intervention", "clearance"}


def test_a_free_scan_leaves_the_command_untouched() -> None:
    for velocity in (None, (0.3, 0.1, 0.2), (-0.4, 0.2, -0.5)):
        gov = fa.Governor(DISC)
        g = gov.govern_scan(np.full(N, np.inf), -math.pi, INC, (0.3, 0.1, 0.2), velocity=velocity)
        assert (g["vx"], g["vy"], g["omega"]) == (0.3, 0.1, 0.2), g
        assert (g["intervention"], g["scale"]) == ("none", 1.0), g
        assert g["clearance"] == math.inf


def test_an_all_nan_scan_stops_the_robot() -> None:
    gov = fa.Governor(DISC)
    # never seen anything: a stop at once
    g = gov.govern_scan(np.full(N, np.nan), -math.pi, INC, (0.3, 0.1, 0.2), velocity=(0.3, 0, 0))
    assert (g["vx"], g["vy"], g["omega"]) == (0.0, 0.0, 0.0), g
    assert g["intervention"] in ("blind", "stopped") and g["scale"] == 0.0, g
    # after a free scan: slowed by dt / blind_time per blind cycle, stopped at blind_time
    gov.govern_scan(np.full(N, np.inf), -math.pi, INC, (0.3, 0.1, 0.2))
    scales = []
    for _ in range(7):
        g = gov.govern_scan(np.full(N, np.nan), -math.pi, INC, (0.3, 0.1, 0.2))
        assert g["intervention"] in ("blind", "stopped"), g
        scales.append(g["scale"])
    assert scales == pytest.approx([0.8, 0.6, 0.4, 0.2, 0.0, 0.0, 0.0])
    assert (g["vx"], g["vy"], g["omega"]) == (0.0, 0.0, 0.0)
    assert g["intervention"] == "stopped"


def test_interventions_count_the_calls_and_reset_zeroes_them() -> None:
    gov = fa.Governor(DISC)
    fresh = gov.interventions()
    assert fresh == {
        "cycles": 0,
        "intervened": 0,
        "blind": 0,
        "stopped": 0,
        "reduction": 0.0,
        "min_scale": 1.0,
    }
    cmd = (0.5, 0.0, 0.0)
    got = [
        gov.govern(WALL, cmd, velocity=cmd),  # stopped
        gov.govern_scan(np.full(N, np.inf), -math.pi, INC, cmd),  # none
        gov.govern_scan(np.full(N, np.nan), -math.pi, INC, cmd),  # blind (0.8)
        gov.govern(np.empty((0, 2)), cmd),  # none
        gov.govern(WALL, cmd, velocity=cmd),  # stopped
    ]
    kinds = [g["intervention"] for g in got]
    assert kinds == ["stopped", "none", "blind", "none", "stopped"]
    s = gov.interventions()
    assert s["cycles"] == 5
    assert s["intervened"] == sum(k != "none" for k in kinds) == 3
    assert s["blind"] == kinds.count("blind") == 1
    assert s["stopped"] == kinds.count("stopped") == 2
    assert s["reduction"] == pytest.approx(sum(1.0 - g["scale"] for g in got))
    assert s["reduction"] == pytest.approx(2.2)
    assert s["min_scale"] == 0.0
    gov.reset()
    assert gov.interventions() == fresh
    # reset forgets the blind memory too: every direction is unseen again
    g = gov.govern_scan(np.full(N, np.nan), -math.pi, INC, cmd)
    assert g["scale"] == 0.0 and g["intervention"] == "stopped"


def test_the_controller_reports_its_safety_layer() -> None:
    ctrl = fa.Controller(DISC)
    assert ctrl.safety().as_dict() == fa.Safety().as_dict()
    assert fa.Safety.off().as_dict()["governor"] is False
    c = ctrl.step(WALL, (3.0, 0.0), velocity=(0.5, 0.0, 0.0))
    assert c.intervention in ("scaled", "stopped") and c.vx < 0.5, c
    assert c.clearance == pytest.approx(0.3)
    assert c.as_dict()["intervention"] == c.intervention
    assert ctrl.interventions()["cycles"] == 1
    d = ctrl.explain(WALL, (3.0, 0.0), velocity=(0.0, 0.0, 0.0))
    assert set(d["safety"]) == {
        "speed_limit",
        "scale",
        "intervention",
        "clearance",
        "escaping",
        "interventions",
    }
    assert d["safety"]["escaping"] is False
    assert d["safety"]["interventions"]["cycles"] == 2
    # off: the fuzzy command as computed
    off = fa.Controller(DISC, safety=fa.Safety.off()).step(WALL, (3.0, 0.0), velocity=(0.5, 0, 0))
    assert (off.intervention, off.scale, off.speed_limit) == ("none", 1.0, math.inf)


# --------------------------------------------------------------------------------------------
# Blind scans through the controller (docs/BAD_INPUT.md, "Blind scans")

ANGLES = -math.pi + INC * np.arange(N)


@pytest.mark.parametrize("mode", ["default", "paper"])
@pytest.mark.parametrize(
    "ranges,kw",
    [
        pytest.param(np.full(N, np.nan), {}, id="all-nan"),
        pytest.param(np.full(N, -np.inf), {}, id="all-minus-inf"),
        pytest.param(np.zeros(N), {}, id="all-zero"),
        pytest.param(np.full(N, -1.0), {}, id="all-negative"),
        pytest.param(np.full(N, 0.05), {"range_min": 0.1}, id="all-below-range-min"),
        pytest.param(np.empty(0), {}, id="no-beam"),
    ],
)
@pytest.mark.parametrize("velocity", [None, (0.5, 0.0, 0.0), (0.3, -0.3, 0.5)])
def test_a_blind_scan_is_a_stop(
    mode: str, ranges: np.ndarray, kw: dict[str, Any], velocity: Any
) -> None:
    ctrl = fa.Controller(DISC, fa.Params(mode=mode))
    c = ctrl.step_scan(ranges, -math.pi, INC, (3.0, 1.0), velocity=velocity, **kw)
    assert (c.vx, c.vy) == (0.0, 0.0), c
    if ranges.size and np.isneginf(ranges).all():
        # an object too close to measure, at the sensor: the fuzzy command itself stops
        assert c.speed == 0.0 and c.clearance < 0.0, c
    else:
        # nothing seen anywhere: the governor stops the translation and the turn
        assert c.speed > 0.0 and c.intervention == "stopped" and c.scale == 0.0, c
        assert c.omega == 0.0, c


@pytest.mark.parametrize("mode", ["default", "paper"])
@pytest.mark.parametrize(
    "blind,goal",
    [
        pytest.param(np.cos(ANGLES) > 0.0, (3.0, 1.0), id="front-blind-goal-ahead"),
        pytest.param(np.cos(ANGLES) > 0.0, (-3.0, 0.5), id="front-blind-goal-behind"),
        pytest.param(np.sin(ANGLES) > 0.0, (1.0, 3.0), id="left-blind-goal-left"),
        pytest.param(np.sin(ANGLES) > 0.0, (1.0, -3.0), id="left-blind-goal-right"),
    ],
)
def test_half_a_scan_blind_gives_a_stop_or_a_motion_away(
    mode: str, blind: np.ndarray, goal: tuple[float, float]
) -> None:
    ranges = np.where(blind, np.nan, np.inf)
    side = np.array([np.cos(ANGLES[blind]).mean(), np.sin(ANGLES[blind]).mean()])  # blind side
    ctrl = fa.Controller(DISC, fa.Params(mode=mode))
    moved = False
    for _ in range(6):
        c = ctrl.step_scan(ranges, -math.pi, INC, goal)
        assert c.vx * side[0] + c.vy * side[1] <= 1e-12, c  # never towards the blind side
        moved |= math.hypot(c.vx, c.vy) > 0.0
    # with the goal on the seen side the robot goes there
    assert moved == (float(np.dot(goal, side)) < 0.0)


@pytest.mark.parametrize("mode", ["default", "paper"])
def test_a_scan_going_blind_slows_the_robot_to_a_stop_within_blind_time(mode: str) -> None:
    ctrl = fa.Controller(DISC, fa.Params(mode=mode))
    for _ in range(5):
        c = ctrl.step_scan(np.full(N, np.inf), -math.pi, INC, (3.0, 0.0))
    assert c.vx > 0.0 and c.intervention == "none"
    speeds = [c.vx]
    for _ in range(7):
        c = ctrl.step_scan(np.full(N, np.nan), -math.pi, INC, (3.0, 0.0))
        assert c.intervention in ("blind", "stopped"), c
        speeds.append(math.hypot(c.vx, c.vy))
    assert all(b <= a + 1e-12 for a, b in zip(speeds, speeds[1:])), speeds
    blind_time, dt = fa.Safety().as_dict()["blind_time"], fa.Safety().as_dict()["dt"]
    k = round(blind_time / dt)  # 5 blind cycles
    assert speeds[k - 1] > 0.0 and speeds[k:] == [0.0] * (len(speeds) - k), speeds


# --------------------------------------------------------------------------------------------
# The governor's promise, against the simulator's base model


def base_cycle(
    v: tuple[float, float, float],
    u: tuple[float, float, float],
    a_max: float,
    alpha_max: float,
    dt: float,
) -> tuple[float, float, float]:
    """One cycle of the simulator's base: the velocity ``v`` = (vx, vy, omega) moves towards
    the command ``u`` (both in one fixed frame), the translation by at most ``a_max dt`` in
    norm along the change, the turn rate by at most ``alpha_max dt``."""
    dx, dy = u[0] - v[0], u[1] - v[1]
    n = math.hypot(dx, dy)
    lim = a_max * dt
    f = lim / n if n > lim else 1.0
    dw = alpha_max * dt
    return (v[0] + dx * f, v[1] + dy * f, v[2] + min(max(u[2] - v[2], -dw), dw))


def closest_along_stop(
    circles: np.ndarray,
    points: np.ndarray,
    v0: tuple[float, float, float],
    command: tuple[float, float, float],
    a_max: float,
    alpha_max: float,
    dt: float,
) -> np.ndarray:
    """Per point, the smallest edge distance [m] from any circle while the base, starting at
    the origin with velocity ``v0``, follows ``command`` for one cycle and zero commands after,
    until it stands still, as the simulator moves it (:func:`base_cycle`; the pose integrates
    linearly over each cycle: the origin translates, the robot turns about it), checked every
    2 mm and 0.5 degree, and at the start."""
    x = y = th = 0.0
    v = v0
    xs, ys, ths = [np.zeros(1)], [np.zeros(1)], [np.zeros(1)]
    for cycle in range(10_000):
        v = base_cycle(v, command if cycle == 0 else (0.0, 0.0, 0.0), a_max, alpha_max, dt)
        sx, sy, turn = v[0] * dt, v[1] * dt, v[2] * dt
        subs = max(1, math.ceil(max(math.hypot(sx, sy) / 0.002, abs(turn) / math.radians(0.5))))
        fr = np.arange(1, subs + 1) / subs
        xs.append(x + fr * sx)
        ys.append(y + fr * sy)
        ths.append(th + fr * turn)
        x, y, th = x + sx, y + sy, th + turn
        if cycle > 0 and v == (0.0, 0.0, 0.0):
            break
    else:  # pragma: no cover - the velocity reaches zero within |v| / (a_max dt) cycles
        raise AssertionError("the base never stopped")
    px, py, pth = np.concatenate(xs), np.concatenate(ys), np.concatenate(ths)
    c, s = np.cos(pth)[:, None], np.sin(pth)[:, None]
    cx = px[:, None] + c * circles[None, :, 0] - s * circles[None, :, 1]  # (S, K)
    cy = py[:, None] + s * circles[None, :, 0] + c * circles[None, :, 1]
    d = np.hypot(points[None, None, :, 0] - cx[..., None], points[None, None, :, 1] - cy[..., None])
    d -= circles[None, :, 2, None]
    return d.min(axis=(0, 1))


def start_clearance(circles: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Per point, the footprint's edge distance at the origin [m] (negative inside)."""
    d = np.hypot(points[None, :, 0] - circles[:, 0, None], points[None, :, 1] - circles[:, 1, None])
    return (d - circles[:, 2, None]).min(axis=0)


def test_the_base_model_is_the_simulators() -> None:
    """:func:`base_cycle` and the linear pose integration reproduce the simulator's own poses
    and trajectory velocities cycle by cycle (the corridor below, through its blackout)."""
    s = Scenario.from_toml(BLACKOUT)
    sim = make_simulator(s)
    m = s.motion
    v = (0.0, 0.0, 0.0)  # world frame
    for _ in range(90):
        x, y, yaw = sim.pose
        assert sim.step() == "running"
        cmd = sim.last_command
        c, sn = math.cos(yaw), math.sin(yaw)
        u = (c * cmd.vx - sn * cmd.vy, sn * cmd.vx + c * cmd.vy, cmd.omega)
        v = base_cycle(v, u, m.a_max, m.alpha_max, m.dt)
        want = (x + v[0] * m.dt, y + v[1] * m.dt, yaw + v[2] * m.dt)
        got = sim.pose
        assert got[:2] == pytest.approx(want[:2], abs=1e-12)
        assert math.remainder(got[2] - want[2], 2 * math.pi) == pytest.approx(0.0, abs=1e-12)
    row = sim.result().trajectory[-1]
    c, sn = math.cos(sim.pose[2]), math.sin(sim.pose[2])
    assert row[4:] == pytest.approx([c * v[0] + sn * v[1], -sn * v[0] + c * v[1], v[2]], abs=1e-12)


circle_st = st.tuples(
    st.floats(-0.4, 0.4), st.floats(-0.4, 0.4), st.floats(0.05, 0.35)
)  # (x, y, r) [m]
#: (direction [rad], speed [m/s]) of a velocity or command.
polar_st = st.tuples(st.floats(-math.pi, math.pi), st.floats(0.0, 1.0))
#: Points anywhere within 3 m of the origin: (bearing [rad], range [m]).
far_st = st.lists(st.tuples(st.floats(-math.pi, math.pi), st.floats(0.05, 3.0)), max_size=20)
#: Points near a circle: (circle index, bearing from its centre, edge distance -5 mm .. 0.3 m).
near_st = st.lists(
    st.tuples(st.integers(0, 2), st.floats(-math.pi, math.pi), st.floats(-0.005, 0.3)),
    max_size=6,
)
DEFAULT_LIMITS = (0.5, math.pi / 3, 0.1)
#: How much nearer than at the start [m] the governor lets a point already too near come: its
#: ``CLOSE_SLACK`` (src/safety/governor.rs; it checks headings every 1 mm of circle motion). A
#: strict rule fails by micrometres, e.g. a turn in place with a point on a circle's edge (the
#: first example below: 3.4 um); in random search the largest fall was 0.38 mm.
CLOSE_SLACK = 5e-4


def _polar(x: float, y: float) -> tuple[float, float]:
    return (math.atan2(y, x), math.hypot(x, y))


@settings(max_examples=150, deadline=None)
@given(
    circles=st.lists(circle_st, min_size=1, max_size=3),
    far=far_st,
    near=near_st,
    v=polar_st,
    w0=st.floats(-1.0, 1.0),
    u=polar_st,
    wu=st.floats(-1.0, 1.0),
    d_s=st.sampled_from([0.02, 0.05, 0.1, 0.2, 0.3]),
    margin=st.sampled_from([0.0, 0.005, 0.02]),
    limits=st.sampled_from([DEFAULT_LIMITS, (1.0, 2.0, 0.05), (0.3, 0.5, 0.2)]),
)
# A turn in place from rest with a point exactly on the edge of an off-centre circle: the
# distance falls by 3.4 um (second order in the turn), within CLOSE_SLACK ...
@example(
    circles=[(-0.125, 0.0, 0.25)],
    far=[(0.0, 0.125)],
    near=[],
    v=(0.0, 0.0),
    w0=0.0,
    u=(0.0, 0.0),
    wu=1.0,
    d_s=0.02,
    margin=0.0,
    limits=DEFAULT_LIMITS,
)
# ... and counterexamples of the governor before b96c605 (each let a command through that broke the
# promise): a point inside the footprint that the inherited turn brings nearer ...
@example(
    circles=[(0.0, -0.0625, 0.25)],
    far=[(0.0, 0.0625)],
    near=[],
    v=(0.0, 0.0),
    w0=1.0,
    u=(-2.0, 1.0),
    wu=0.0,
    d_s=0.02,
    margin=0.0,
    limits=DEFAULT_LIMITS,
)
# ... a point 12 mm from a circle that the commanded turn swings the circle into later ...
@example(
    circles=[(0.2956, -0.187, 0.0698)],
    far=[_polar(0.3623, -0.14)],
    near=[],
    v=_polar(-0.2108, -0.1184),
    w0=0.4326,
    u=_polar(0.6845, 0.0954),
    wu=0.7203,
    d_s=0.05,
    margin=0.02,
    limits=(1.0, 2.0, 0.05),
)
# ... and a point 4 cm from one circle, so exempt from the sweep of the others: a third
# circle ran into it (to -18 mm), where braking alone kept 5 mm.
@example(
    circles=[(0.06, -0.0447, 0.2583), (-0.0859, -0.2575, 0.1986), (-0.3479, 0.3251, 0.3383)],
    far=[_polar(0.1331, 0.2446)],
    near=[],
    v=_polar(0.1758, -0.1624),
    w0=-0.9289,
    u=_polar(0.6179, 0.5358),
    wu=-0.1015,
    d_s=0.2,
    margin=0.02,
    limits=DEFAULT_LIMITS,
)
def test_governed_commands_keep_half_the_safe_distance(
    circles: list[tuple[float, float, float]],
    far: list[tuple[float, float]],
    near: list[tuple[int, float, float]],
    v: tuple[float, float],
    w0: float,
    u: tuple[float, float],
    wu: float,
    d_s: float,
    margin: float,
    limits: tuple[float, float, float],
) -> None:
    """Any command the governor lets through (anything but a stop), followed for one cycle and
    then braked as the simulator brakes, brings no circle closer than ``d_s / 2`` to any point,
    except a point already within ``d_s / 2 + margin`` at the start whose distance then never
    falls below its start (the governor never moves towards what is already too near).

    When the promise cannot be kept (the present velocity alone carries the base into a
    point), the governed command must be a stop: braking is all a governor that scales the
    command can do. Tolerance 1e-9 m, except :data:`CLOSE_SLACK` for the points already too
    near."""
    a_max, alpha_max, dt = limits
    cs = np.array(circles, dtype=float)
    pts = [(r * math.cos(a), r * math.sin(a)) for a, r in far]
    for i, a, e in near:
        cx, cy, cr = circles[i % len(circles)]
        pts.append((cx + (cr + e) * math.cos(a), cy + (cr + e) * math.sin(a)))
    points = np.array(pts, dtype=float).reshape(-1, 2)
    v0 = (v[1] * math.cos(v[0]), v[1] * math.sin(v[0]), w0)
    cmd = (u[1] * math.cos(u[0]), u[1] * math.sin(u[0]), wu)

    gov = fa.Governor(
        fa.Footprint.circles(circles),
        safe_distance=d_s,
        margin=margin,
        a_max=a_max,
        alpha_max=alpha_max,
        dt=dt,
    )
    g = gov.govern(points, cmd, velocity=v0)
    out = (g["vx"], g["vy"], g["omega"])
    assert 0.0 <= g["scale"] <= 1.0
    assert g["intervention"] in ("none", "blind", "scaled", "stopped")
    if g["intervention"] == "none":
        assert out == cmd
    else:  # a scaled copy of the command
        assert out == pytest.approx(tuple(g["scale"] * c for c in cmd), abs=1e-12)
    if len(points) == 0:
        return

    half, keep = d_s / 2.0, d_s / 2.0 + margin
    d0 = start_clearance(cs, points)
    close = d0 < keep
    # the clearance is computed over the points in reach of this cycle: exact when one is near
    assert g["clearance"] >= d0.min() - 1e-9
    if close.any():
        assert g["clearance"] == pytest.approx(d0.min(), abs=1e-9)
    d = closest_along_stop(cs, points, v0, out, a_max, alpha_max, dt)
    floor = np.where(close, np.minimum(d0, half), half)
    bad = d < floor - np.where(close, CLOSE_SLACK, 1e-9)
    if bad.any():
        k = int(np.flatnonzero(bad)[np.argmin((d - floor)[bad])])
        msg = (
            f"point {points[k].tolist()} ({'close' if close[k] else 'far'}, start {d0[k]:.6f} m) "
            f"came to {d[k]:.6f} m < {floor[k]:.6f} m with {out} ({g['intervention']}, "
            f"scale {g['scale']}) from v0 {v0}, command {cmd}"
        )
        note(msg)
        assert out == (0.0, 0.0, 0.0), msg


# --------------------------------------------------------------------------------------------
# Scenario keys


def test_safety_and_sensor_keys_parse_and_round_trip() -> None:
    text = (
        MINIMAL
        + "[sensor]\ndropout = 0.2\nblackout = [3, 5]\n"
        + "[safety]\ngovernor = false\nwindow = true\nbraking = false\nmargin = 0.01\n"
        + "latency = 0.05\nsectors = 72\nblind_time = 0.8\nblind_half_angle_deg = 30.0\n"
    )
    s = Scenario.from_toml(text)
    assert (s.sensor.dropout, s.sensor.blackout) == (0.2, (3.0, 5.0))
    assert s.safety == SafetySpec(
        governor=False,
        window=True,
        braking=False,
        margin=0.01,
        latency=0.05,
        sectors=72,
        blind_time=0.8,
        blind_half_angle=math.radians(30.0),
    )
    d = s.to_dict()
    assert d["sensor"]["dropout"] == 0.2 and d["sensor"]["blackout"] == [3.0, 5.0]
    assert d["safety"]["blind_half_angle_deg"] == pytest.approx(30.0)
    assert Scenario.from_dict(d) == s
    assert Scenario.from_toml(s.to_toml()) == s
    # radians are accepted too
    r = Scenario.from_toml(MINIMAL + "[safety]\nblind_half_angle = 0.5\n")
    assert r.safety.blind_half_angle == 0.5
    # the simulator gets them
    kw = s.simulator_kwargs()
    assert (kw["dropout"], kw["blackout"]) == (0.2, (3.0, 5.0))
    sd = kw["safety"].as_dict()
    assert (sd["governor"], sd["braking"], sd["sectors"], sd["latency"]) == (False, False, 72, 0.05)
    assert (sd["a_max"], sd["dt"]) == (s.motion.a_max, s.motion.dt)


def test_defaults_round_trip_without_a_blackout() -> None:
    s = Scenario.from_toml(MINIMAL)
    assert s.safety == SafetySpec() and s.sensor == SensorSpec()
    assert s.sensor.blackout is None and s.sensor.dropout == 0.0
    d = s.to_dict()
    assert "blackout" not in d["sensor"]
    assert Scenario.from_dict(d) == s
    assert Scenario.from_toml(s.to_toml()) == s
    assert s.simulator_kwargs()["safety"].as_dict() == fa.Safety().as_dict()


@pytest.mark.parametrize(
    "extra,key",
    [
        pytest.param(
            "[sensor]\ndropout = 1.0", "sensor.dropout: must be in [0, 1)", id="F16-dropout-1"
        ),
        pytest.param(
            "[sensor]\ndropout = -0.1",
            "sensor.dropout: must be in [0, 1)",
            id="F16-dropout-negative",
        ),
        pytest.param(
            "[sensor]\ndropout = 'x'", "sensor.dropout: expected a number", id="F16-dropout-string"
        ),
        pytest.param(
            "[sensor]\nblackout = [5.0, 3.0]",
            "sensor.blackout: must be [t_start, t_end]",
            id="F16-blackout-reversed",
        ),
        pytest.param(
            "[sensor]\nblackout = [-1.0, 3.0]",
            "sensor.blackout: must be [t_start, t_end]",
            id="F16-blackout-negative",
        ),
        pytest.param(
            "[sensor]\nblackout = [1.0]",
            "sensor.blackout: expected an array",
            id="F16-blackout-one",
        ),
        pytest.param(
            "[sensor]\nblackout = [1.0, 2.0, 3.0]",
            "sensor.blackout: expected an array",
            id="F16-blackout-three",
        ),
        pytest.param(
            "[sensor]\nblackout = 3.0",
            "sensor.blackout: expected an array",
            id="F16-blackout-number",
        ),
        pytest.param("[sensor]\nblackout = [1.0, inf]", "sensor.blackout", id="F16-blackout-inf"),
        pytest.param(
            "[safety]\nblind_time = 0", "safety.blind_time: must be > 0", id="F17-blind_time-0"
        ),
        pytest.param(
            "[safety]\nsectors = 2", "safety.sectors: must be in 4..3600", id="F17-sectors-2"
        ),
        pytest.param(
            "[safety]\nsectors = 4.5", "safety.sectors: expected an integer", id="F17-sectors-float"
        ),
        pytest.param("[safety]\nfoo = 1", "safety.foo: unknown key", id="F17-unknown-key"),
        pytest.param(
            "[safety]\ngovernor = 'yes'",
            "safety.governor: expected true or false",
            id="F17-governor-string",
        ),
        pytest.param(
            "[safety]\nmargin = -1", "safety.margin: must be >= 0", id="F17-margin-negative"
        ),
        pytest.param(
            "[safety]\nlatency = -1", "safety.latency: must be >= 0", id="F17-latency-negative"
        ),
        pytest.param(
            "[safety]\nblind_half_angle_deg = 200",
            "safety.blind_half_angle_deg: must be in",
            id="F17-blind_half_angle_deg-200",
        ),
        pytest.param(
            "[safety]\nblind_half_angle = 0",
            "safety.blind_half_angle: must be in",
            id="F17-blind_half_angle-0",
        ),
    ],
)
def test_bad_safety_and_sensor_keys_are_named(extra: str, key: str) -> None:
    with pytest.raises(ScenarioError) as info:
        Scenario.from_toml(MINIMAL + extra + "\n")
    assert str(info.value).startswith(key), str(info.value)
    assert info.value.key.split("[")[0] == key.split(":")[0]


def test_g3_bad_dropout_blackout_and_safety_of_the_simulator_are_named() -> None:
    fp, p = DISC, fa.Params()
    for bad in (1.5, 1.0, -0.1, math.nan):
        raises(
            ValueError,
            "dropout",
            lambda b=bad: fa.Simulator(fp, p, [], (0, 0, 0), (3, 0), dropout=b),
        )
    raises(TypeError, "dropout", lambda: fa.Simulator(fp, p, [], (0, 0, 0), (3, 0), dropout="x"))
    for bad in ((5.0, 3.0), (math.nan, 1.0), (-1.0, 2.0)):
        raises(
            ValueError,
            "blackout",
            lambda b=bad: fa.Simulator(fp, p, [], (0, 0, 0), (3, 0), blackout=b),
        )
    raises(TypeError, "blackout", lambda: fa.Simulator(fp, p, [], (0, 0, 0), (3, 0), blackout=(1,)))
    raises(TypeError, "safety", lambda: fa.Simulator(fp, p, [], (0, 0, 0), (3, 0), safety=1))
    for kw in ({"a_max": 0.0}, {"alpha_max": -1.0}, {"dt": math.inf}):
        raises(
            ValueError, next(iter(kw)), lambda k=kw: fa.Simulator(fp, p, [], (0, 0, 0), (3, 0), **k)
        )
    # accepted: no blackout, the largest dropouts
    fa.Simulator(fp, p, [], (0, 0, 0), (3, 0), blackout=None, dropout=0.999)


# --------------------------------------------------------------------------------------------
# Closed loop: a blackout at full speed, dropouts

BLACKOUT = """\
name = "blackout corridor"
[robot]   # Jackal-like: two circles of 0.25 m at x = +-0.127
circles = [{ center = [0.127, 0.0], radius = 0.25 }, { center = [-0.127, 0.0], radius = 0.25 }]
[controller]
v_max = 1.0
safe_distance = 0.1
[sensor]
blackout = [4.0, 7.0]
[[obstacles]]
name = "left wall"
kind = "segment"
points = [[-1.0, 1.0], [14.0, 1.0]]
[[obstacles]]
name = "right wall"
kind = "segment"
points = [[-1.0, -1.0], [14.0, -1.0]]
[[obstacles]]
name = "post"
kind = "circle"
center = [8.0, 0.4]
radius = 0.2
[start]
pose = [0.0, 0.0, 0.0]
[goal]
position = [12.0, 0.0]
tolerance = 0.3
[run]
max_time = 60.0
"""


def test_a_blackout_at_full_speed_stops_the_robot_and_it_goes_on_after() -> None:
    s = Scenario.from_toml(BLACKOUT)
    r = fa.run(s)
    t = r.column("t")
    speed = np.hypot(r.column("vx"), r.column("vy"))
    # at full speed when the sensor goes dark
    assert speed[np.searchsorted(t, 4.0 - 1e-9)] == pytest.approx(1.0)
    # it brakes to (almost) a stop before the blackout ends, and stays stopped until then
    low = np.flatnonzero((t > 4.0) & (speed <= 0.05))
    assert low.size and t[low[0]] < 7.0, (t[low[:1]], speed[(t > 4.0) & (t < 7.0)])
    assert np.all(speed[(t >= t[low[0]]) & (t <= 7.0 + 1e-9)] <= 0.05 + 1e-12)
    assert np.all(speed[(t >= 6.0) & (t <= 7.0 + 1e-9)] == 0.0)  # stopped by 6.0 s
    # never faster than the base can change its speed
    dv = np.abs(np.diff(np.concatenate([[0.0], speed])))
    assert dv.max() <= s.motion.a_max * s.motion.dt + 1e-9
    # and after the blackout: on to the goal, without touching anything
    assert not r.collided and r.min_clearance > 0.0
    assert r.reached and r.outcome == "reached" and r.time > 7.0, (r.outcome, r.time)
    # it lost about the blackout's 3 s against the same run without it
    free = fa.run(dataclasses.replace(s, sensor=dataclasses.replace(s.sensor, blackout=None)))
    assert free.reached and free.time < r.time <= free.time + 3.0 + 1.0, (free.time, r.time)
    assert r.interventions["cycles"] == r.cycles
    assert r.interventions["blind"] >= 1 and r.interventions["stopped"] >= 1
    assert 0.0 < r.min_speed_limit < math.inf


def test_the_simulator_drives_the_safety_layer_with_its_own_limits() -> None:
    s = Scenario.from_toml(BLACKOUT)
    runs = []
    for safety in (fa.Safety(), fa.Safety(a_max=5.0, alpha_max=9.0, dt=0.3)):
        kw = {**s.simulator_kwargs(), "safety": safety}
        obstacles = [o.to_sim() for o in s.obstacles]
        runs.append(fa.Simulator(s.footprint(), s.params(), obstacles, s.start, s.goal, **kw).run())
    np.testing.assert_array_equal(runs[0]["trajectory"], runs[1]["trajectory"])
    assert runs[0]["interventions"] == runs[1]["interventions"]


def _scans(scenario: Scenario, n: int = 5) -> np.ndarray:
    sim = make_simulator(scenario)
    out = []
    for _ in range(n):
        assert sim.step() == "running"
        out.append(np.asarray(sim.scan(), dtype=float))
    return np.array(out)


def test_dropouts_read_nan_at_their_rate_and_are_seeded() -> None:
    base = fa.load_builtin("slalom")
    s = dataclasses.replace(base, sensor=dataclasses.replace(base.sensor, dropout=0.3))
    scans = _scans(s)
    assert scans.shape == (5, s.sensor.beams)
    frac = np.isnan(scans).mean(axis=1)
    assert np.all(np.abs(frac - 0.3) <= 0.05), frac
    assert abs(np.isnan(scans).mean() - 0.3) <= 0.02
    # the same seed: the same ranges, NaN for NaN
    np.testing.assert_array_equal(_scans(s), scans)
    # another seed: other beams
    other = dataclasses.replace(s, sensor=dataclasses.replace(s.sensor, seed=7))
    assert not np.array_equal(np.isnan(_scans(other)), np.isnan(scans))
    # no dropout: no NaN
    assert not np.isnan(_scans(base)).any()


# --------------------------------------------------------------------------------------------
# Bad input


@pytest.mark.parametrize(
    "kw,arg",
    [
        pytest.param({"a_max": 0.0}, "a_max", id="S1-a_max-0"),
        pytest.param({"a_max": math.nan}, "a_max", id="S1-a_max-nan"),
        pytest.param({"alpha_max": -1.0}, "alpha_max", id="S1-alpha_max-negative"),
        pytest.param({"dt": -1.0}, "dt", id="S1-dt-negative"),
        pytest.param({"dt": 0.0}, "dt", id="S1-dt-0"),
        pytest.param({"margin": -0.1}, "margin", id="S7-margin-negative"),
        pytest.param({"latency": math.inf}, "latency", id="S7-latency-inf"),
        pytest.param({"sectors": 2}, "sectors", id="S4-sectors-2"),
        pytest.param({"sectors": 3601}, "sectors", id="S4-sectors-3601"),
        pytest.param({"sectors": -1}, "sectors", id="S4-sectors-negative"),
        pytest.param({"sectors": 10**30}, "sectors", id="S4-sectors-huge"),
        pytest.param({"blind_time": 0.0}, "blind_time", id="S5-blind_time-0"),
        pytest.param({"blind_half_angle": 4.0}, "blind_half_angle", id="S6-blind_half_angle-4"),
        pytest.param({"blind_half_angle": 0.0}, "blind_half_angle", id="S6-blind_half_angle-0"),
    ],
)
def test_bad_safety_settings_are_value_errors(kw: dict[str, Any], arg: str) -> None:
    raises(ValueError, arg, lambda: fa.Safety(**kw))
    raises(ValueError, arg, lambda: fa.Governor(DISC, **kw))


def test_bad_motion_limits_and_velocities_are_named() -> None:
    raises(ValueError, "a_max", lambda: fa.Safety(a_max=0))
    raises(ValueError, "dt", lambda: fa.Safety(dt=-1))
    raises(ValueError, "a_max", lambda: fa.Governor(DISC, a_max=0))
    raises(ValueError, "safe_distance", lambda: fa.Governor(DISC, safe_distance=-1.0))
    gov = fa.Governor(DISC)
    raises(ValueError, "velocity", lambda: gov.govern(WALL, (0, 0, 0), velocity=(math.nan, 0, 0)))
    raises(ValueError, "command", lambda: gov.govern(WALL, (0, math.inf, 0)))
    raises(
        ValueError,
        "velocity",
        lambda: gov.govern_scan(
            np.full(N, 2.0), -math.pi, INC, (0, 0, 0), velocity=(0, 0, -math.inf)
        ),
    )
    ctrl = fa.Controller(DISC)
    raises(ValueError, "velocity", lambda: ctrl.step(WALL, (3, 0), velocity=(math.inf, 0, 0)))
    raises(
        ValueError,
        "velocity",
        lambda: ctrl.step_scan(np.full(N, 2.0), -math.pi, INC, (3, 0), velocity=(0, math.nan, 0)),
    )
    raises(ValueError, "velocity", lambda: ctrl.explain(WALL, (3, 0), velocity=(0, 0, math.nan)))
    # not three numbers: a TypeError naming velocity (or command)
    raises(TypeError, "velocity", lambda: gov.govern(WALL, (0, 0, 0), velocity=(1, 2)))
    raises(TypeError, "velocity", lambda: ctrl.step(WALL, (3, 0), velocity=(1, 2)))
    raises(TypeError, "velocity", lambda: ctrl.step(WALL, (3, 0), velocity="fast"))
    raises(TypeError, "command", lambda: gov.govern(WALL, (1, 2)))
    # the rejected calls changed nothing
    assert gov.interventions()["cycles"] == 0 and ctrl.interventions()["cycles"] == 0


def test_wrong_types_of_safety_arguments_are_type_errors() -> None:
    raises(TypeError, "governor", lambda: fa.Safety(governor="yes"))
    raises(TypeError, "window", lambda: fa.Safety(window=1))
    raises(TypeError, "sectors", lambda: fa.Safety(sectors=4.0))
    raises(TypeError, "margin", lambda: fa.Safety(margin="0.1"))
    raises(TypeError, "safety", lambda: fa.Controller(DISC, safety=42))
    raises(TypeError, "safety", lambda: fa.Controller(DISC, None, {"governor": False}))
    raises(TypeError, "footprint", lambda: fa.Governor(None))  # type: ignore[arg-type]
    raises(TypeError, "footprint", lambda: fa.Governor([(0.0, 0.0, 0.3)]))  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        fa.Safety(0.1)  # type: ignore[misc]  # keyword-only
