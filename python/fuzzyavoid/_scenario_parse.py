"""The scenario parser: a TOML-shaped dict to a validated :class:`fuzzyavoid.Scenario`, each
problem a :class:`ScenarioError` naming its key path (the keys: ``docs/scenario-format.md``).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ._core import Controller, Navigator
from ._polygons import (
    _polygon_area,
    _self_intersection,
)
from ._scenario_table import (
    ScenarioError,
    _check,
    _non_negative,
    _number,
    _pair,
    _positive,
    _Table,
    _toml_type,
)
from .scenario import (
    _KIND_KEYS,
    _TOP_KEYS,
    DEPARTURES,
    OBSTACLE_KINDS,
    ArmSpec,
    CircleSpec,
    ControllerSpec,
    MotionSpec,
    NavigationSpec,
    Obstacle,
    RobotSpec,
    SafetySpec,
    Scenario,
    SensorSpec,
    _paper_arms,
    native_error_key,
)


def _parse_scenario(d: Mapping[str, Any], source: str) -> Scenario:
    """Validate the whole file (the keys: `docs/scenario-format.md`)."""
    top = _Table(d, "")
    top.finish(_TOP_KEYS)
    default_name = Path(source).stem if source.endswith(".toml") else (source or "scenario")
    name = top.string("name", default_name)
    description = " ".join(top.string("description", "").split())
    robot = _parse_robot(top.table("robot"))
    controller = _parse_controller(top.table("controller"))
    motion = _parse_motion(top.table("motion"))
    sensor = _parse_sensor(top.table("sensor"))
    safety = _parse_safety(top.table("safety"))
    navigation = _parse_navigation(top.table("navigation"))
    obstacles = _parse_obstacles(top.array("obstacles", required=True))
    if not top.has("start"):
        raise ScenarioError("start", "missing")
    start = _parse_start(top.table("start"))
    if not top.has("goal"):
        raise ScenarioError("goal", "missing")
    goal_t = top.table("goal")
    goal = goal_t.point("position", required=True)
    tolerance = _positive(goal_t.key("tolerance"), goal_t.number("tolerance", 0.1))
    waypoints = tuple(
        _pair(p, f"{goal_t.key('waypoints')}[{i}]")
        for i, p in enumerate(goal_t.array("waypoints", []))
    )
    goal_t.finish()
    run_t = top.table("run")
    max_time = _positive(run_t.key("max_time"), run_t.number("max_time", 120.0))
    stuck_window = _positive(run_t.key("stuck_window"), run_t.number("stuck_window", 10.0))
    stuck_distance = _non_negative(
        run_t.key("stuck_distance"), run_t.number("stuck_distance", 0.05)
    )
    run_t.finish()

    scenario = Scenario(
        name=name,
        description=description,
        robot=robot,
        controller=controller,
        motion=motion,
        sensor=sensor,
        safety=safety,
        navigation=navigation,
        obstacles=obstacles,
        start=start,
        goal=goal,
        tolerance=tolerance,
        waypoints=waypoints,
        max_time=max_time,
        stuck_window=stuck_window,
        stuck_distance=stuck_distance,
        source=source,
    )
    _check_native(scenario)
    _check_start_goal(scenario)
    return scenario


def _parse_robot(t: _Table) -> RobotSpec:
    """The ``[robot]`` table."""
    if t.has("circles"):
        for k in ("body_radius", "body_center", "arms"):
            if t.has(k):
                raise ScenarioError(
                    t.key(k), "give either circles or body_radius/body_center/arms, not both"
                )
        items = t.array("circles")
        if not items:
            raise ScenarioError(t.key("circles"), "needs at least one circle")
        circles = []
        for i, item in enumerate(items):
            c = _Table(item, f"{t.key('circles')}[{i}]")
            center = c.point("center", (0.0, 0.0))
            radius = _positive(c.key("radius"), c.number("radius", required=True))
            c.finish()
            circles.append(CircleSpec(center, radius))
        t.finish()
        return RobotSpec(circles=tuple(circles))
    body_radius = _positive(t.key("body_radius"), t.number("body_radius", 0.35))
    body_center = t.point("body_center", (0.0, 0.0))
    if t.has("arms"):
        arms = tuple(
            _parse_arm(_Table(item, f"{t.key('arms')}[{i}]"))
            for i, item in enumerate(t.array("arms"))
        )
    else:
        arms = _paper_arms()
    t.finish(("body_radius", "body_center", "arms", "circles"))
    return RobotSpec(body_radius=body_radius, body_center=body_center, arms=arms)


def _parse_arm(a: _Table) -> ArmSpec:
    """One entry of ``robot.arms``."""
    side = a.raw("side", required=True)
    if side not in ("left", "right"):
        raise ScenarioError(a.key("side"), 'must be "left" or "right"')
    axis = a.point("axis", (0.0, 0.25 if side == "left" else -0.25))
    length = _non_negative(a.key("length"), a.number("length", 0.25))
    radius = _positive(a.key("radius"), a.number("radius", 0.25))
    angle = a.angle("angle", math.radians(45.0))
    a.finish()
    return ArmSpec(side=side, axis=axis, length=length, radius=radius, angle=angle)


def _parse_controller(t: _Table) -> ControllerSpec:
    """The ``[controller]`` table."""
    c = ControllerSpec(
        safe_distance=_non_negative(t.key("safe_distance"), t.number("safe_distance", 0.2)),
        t_threshold=_positive(t.key("t_threshold"), t.number("t_threshold", 2.0)),
        r_threshold=_positive(t.key("r_threshold"), t.number("r_threshold", 2.0)),
        t_eta=_check(t.key("t_eta"), t.number("t_eta", 0.2), lambda x: 0 <= x < 1, "in [0, 1)"),
        r_eta=_check(t.key("r_eta"), t.number("r_eta", 0.2), lambda x: 0 <= x < 1, "in [0, 1)"),
        v_max=_positive(t.key("v_max"), t.number("v_max", 0.5)),
        omega_max=_positive(
            t.angle_key("omega_max"), t.angle("omega_max", math.radians(60.0)), angle=True
        ),
        rotation=t.boolean("rotation", True),
        directions=int(
            _check(
                t.key("directions"),
                t.integer("directions", 720),
                lambda n: n >= 8 and n % 4 == 0,
                "a multiple of 4 and >= 8",
            )
        ),
        mode=t.string("mode", "default"),
        departures=_parse_departures(t.table("departures")) if t.has("departures") else (),
    )
    if c.mode not in ("default", "paper"):
        raise ScenarioError(t.key("mode"), f'must be "default" or "paper", got "{c.mode}"')
    # a departure switched on in a file that asks for the paper mode would be ignored there
    # (every departure is off in it): say so instead of running something else than asked
    on = [k for k, v in c.departures if v]
    if c.mode == "paper" and on:
        raise ScenarioError(
            f"{t.key('departures')}.{on[0]}",
            'has no effect in mode = "paper" (every departure is off there); remove it, or '
            'use mode = "default"',
        )
    t.finish()
    return c


def _parse_departures(t: _Table) -> tuple[tuple[str, bool], ...]:
    """The ``[controller.departures]`` table: switch name -> true / false."""
    out = tuple((k, t.boolean(k, True)) for k in DEPARTURES if t.has(k))
    t.finish(DEPARTURES)
    return out


def _parse_motion(t: _Table) -> MotionSpec:
    """The ``[motion]`` table."""
    m = MotionSpec(
        a_max=_positive(t.key("a_max"), t.number("a_max", 0.5)),
        alpha_max=_positive(
            t.angle_key("alpha_max"), t.angle("alpha_max", math.radians(60.0)), angle=True
        ),
        dt=_positive(t.key("dt"), t.number("dt", 0.1)),
    )
    t.finish()
    return m


def _parse_sensor(t: _Table) -> SensorSpec:
    """The ``[sensor]`` table."""
    s = SensorSpec(
        beams=int(_check(t.key("beams"), t.integer("beams", 1440), lambda n: n >= 1, ">= 1")),
        fov=_check(
            t.angle_key("fov"),
            t.angle("fov", 2.0 * math.pi),
            lambda x: 0 < x <= 2.0 * math.pi + 1e-12,
            "in (0, 360] degrees",
            angle=True,
        ),
        range_max=_positive(t.key("range_max"), t.number("range_max", 4.0)),
        noise_std=_non_negative(t.key("noise_std"), t.number("noise_std", 0.0)),
        seed=int(
            _check(t.key("seed"), t.integer("seed", 0), lambda n: 0 <= n < 2**64, "in 0..2**64-1")
        ),
        dropout=_check(
            t.key("dropout"), t.number("dropout", 0.0), lambda x: 0 <= x < 1, "in [0, 1)"
        ),
        blackout=_parse_blackout(t),
    )
    t.finish()
    return s


def _parse_blackout(t: _Table) -> tuple[float, float] | None:
    """``[sensor] blackout = [t_start, t_end]``: seconds, 0 <= t_start <= t_end."""
    if not t.has("blackout"):
        return None
    a, b = t.point("blackout")
    if not (0 <= a <= b) or not (math.isfinite(a) and math.isfinite(b)):
        raise ScenarioError(
            t.key("blackout"), f"must be [t_start, t_end] with 0 <= t_start <= t_end, got {[a, b]}"
        )
    return (a, b)


def _parse_safety(t: _Table) -> SafetySpec:
    """The ``[safety]`` table (defaults: :class:`SafetySpec`'s, the extension's own)."""
    d = SafetySpec()
    s = SafetySpec(
        governor=t.boolean("governor", d.governor),
        window=t.boolean("window", d.window),
        braking=t.boolean("braking", d.braking),
        margin=_non_negative(t.key("margin"), t.number("margin", d.margin)),
        latency=_non_negative(t.key("latency"), t.number("latency", d.latency)),
        sectors=int(
            _check(
                t.key("sectors"),
                t.integer("sectors", d.sectors),
                lambda n: 4 <= n <= 3600,
                "in 4..3600",
            )
        ),
        blind_time=_positive(t.key("blind_time"), t.number("blind_time", d.blind_time)),
        blind_half_angle=_check(
            t.angle_key("blind_half_angle"),
            t.angle("blind_half_angle", d.blind_half_angle),
            lambda x: 0 < x <= math.pi,
            "in (0, 180] degrees",
            angle=True,
        ),
    )
    t.finish()
    return s


def _parse_navigation(t: _Table) -> NavigationSpec:
    """The ``[navigation]`` table."""
    d = NavigationSpec()
    planner = t.string("planner", d.planner)
    if planner not in ("none", "grid"):
        raise ScenarioError(t.key("planner"), f'must be "none" or "grid", got "{planner}"')
    n = NavigationSpec(
        planner=planner,
        resolution=_check(
            t.key("resolution"),
            t.number("resolution", d.resolution),
            lambda x: x >= 1e-4,
            ">= 0.0001",
        ),
        size=_positive(t.key("size"), t.number("size", d.size)),
        replan_period=_positive(t.key("replan_period"), t.number("replan_period", d.replan_period)),
        lookahead=_positive(t.key("lookahead"), t.number("lookahead", d.lookahead)),
        inflation=(
            _non_negative(t.key("inflation"), t.number("inflation", 0.0))
            if t.has("inflation")
            else None
        ),
        recovery=t.boolean("recovery", d.recovery),
    )
    if n.size / n.resolution > 4096:
        raise ScenarioError(
            t.key("size"),
            f"size / resolution must be at most 4096 cells, got {n.size / n.resolution:g}",
        )
    t.finish(tuple(f.name for f in dataclasses.fields(NavigationSpec)))
    return n


def _parse_obstacles(items: list[Any]) -> tuple[Obstacle, ...]:
    """The ``[[obstacles]]`` array; unnamed obstacles are named ``"<kind> <n>"``."""
    parsed: list[tuple[_Table, Obstacle | None]] = []
    for i, item in enumerate(items):
        t = _Table(item, f"obstacles[{i}]")
        parsed.append((t, _parse_obstacle(t)))
    # default names: "<kind> <n>", n counting the obstacles of that kind
    taken = {o.name for _, o in parsed if o is not None and o.name}
    counts: dict[str, int] = {}
    out: list[Obstacle] = []
    seen: dict[str, int] = {}
    for i, (_, o) in enumerate(parsed):
        assert o is not None
        if not o.name:
            n = counts.get(o.kind, 0)
            while True:
                n += 1
                candidate = f"{o.kind} {n}"
                if candidate not in taken:
                    break
            counts[o.kind] = n
            taken.add(candidate)
            o = dataclasses.replace(o, name=candidate)
        if o.name in seen:
            raise ScenarioError(
                f"obstacles[{i}].name",
                f'duplicate name "{o.name}" (also obstacles[{seen[o.name]}])',
            )
        seen[o.name] = i
        out.append(o)
    return tuple(out)


def _parse_obstacle(t: _Table) -> Obstacle:
    """One obstacle table."""
    name = t.string("name", "")
    kind = t.raw("kind", required=True)
    if not isinstance(kind, str):
        raise ScenarioError(t.key("kind"), f"expected a string, got {_toml_type(kind)}")
    if kind not in OBSTACLE_KINDS:
        raise ScenarioError(t.key("kind"), f'unknown kind "{kind}" ({", ".join(OBSTACLE_KINDS)})')
    t.finish(("name", "kind", *_KIND_KEYS[kind]), what=f' for kind "{kind}"')
    if kind == "circle":
        center = t.point("center", required=True)
        radius = _positive(t.key("radius"), t.number("radius", required=True))
        velocity = t.point("velocity") if t.has("velocity") else None
        return Obstacle(name=name, kind=kind, center=center, radius=radius, velocity=velocity)
    if kind == "box":
        center = t.point("center", required=True)
        size = t.point("size", required=True)
        for j in (0, 1):
            _positive(f"{t.key('size')}[{j}]", size[j])
        angle = t.angle("angle", 0.0)
        return Obstacle(name=name, kind=kind, center=center, size=size, angle=angle)
    key = t.key("points")
    raw = t.array("points", required=True)
    pts = tuple(_pair(p, f"{key}[{j}]") for j, p in enumerate(raw))
    need = {"segment": 2, "polyline": 2, "polygon": 3}[kind]
    if kind == "segment" and len(pts) != 2:
        raise ScenarioError(key, f"a segment needs exactly 2 points, got {len(pts)}")
    if len(pts) < need:
        raise ScenarioError(key, f"a {kind} needs at least {need} points, got {len(pts)}")
    # consecutive repeats are dropped, and a polygon's closing point (as the simulator does)
    pts = tuple(p for j, p in enumerate(pts) if j == 0 or p != pts[j - 1])
    if kind == "polygon" and len(pts) > 1 and pts[0] == pts[-1]:
        pts = pts[:-1]
    if len(pts) < need:
        raise ScenarioError(key, f"a {kind} needs at least {need} distinct points, got {len(pts)}")
    if kind == "polygon":
        crossing = _self_intersection(pts)
        if crossing is not None:
            a, b = crossing
            raise ScenarioError(key, f"the polygon is not simple: edge {a} crosses edge {b}")
        if abs(_polygon_area(pts)) < 1e-12:
            raise ScenarioError(key, "the polygon has zero area")
    return Obstacle(name=name, kind=kind, points=pts)


def _parse_start(t: _Table) -> tuple[float, float, float]:
    """The ``[start]`` table: ``pose = [x, y, yaw_deg]`` or ``position`` + ``yaw_deg`` / ``yaw``."""
    if t.has("pose"):
        for k in ("position", "yaw", "yaw_deg"):
            if t.has(k):
                raise ScenarioError(
                    t.key(k), "give pose = [x, y, yaw_deg] or position (+ yaw_deg), not both"
                )
        v = t.raw("pose")
        key = t.key("pose")
        if not isinstance(v, (list, tuple)) or len(v) != 3:
            got = _toml_type(v) if not isinstance(v, (list, tuple)) else f"{len(v)} elements"
            raise ScenarioError(key, f"expected an array [x, y, yaw_deg] of 3 numbers, got {got}")
        x, y, yaw_deg = (_number(v[j], f"{key}[{j}]") for j in range(3))
        t.finish(("pose", "position", "yaw", "yaw_deg"))
        return (x, y, math.radians(yaw_deg))
    if not t.has("position"):
        raise ScenarioError(t.key("pose"), "missing (give pose = [x, y, yaw_deg] or position)")
    x, y = t.point("position")
    yaw = t.angle("yaw", 0.0)
    t.finish(("pose", "position", "yaw", "yaw_deg"))
    return (x, y, yaw)


def _check_native(s: Scenario) -> None:
    """Build the native footprint, params and controller to catch what only they know (for
    example ``t_threshold`` against the footprint's reach)."""
    try:
        fp = s.footprint()
    except (ValueError, TypeError) as e:
        key, reason = native_error_key(str(e), "robot")
        raise ScenarioError(key, reason) from None
    try:
        Controller(fp, s.params())
    except (ValueError, TypeError) as e:
        key, reason = native_error_key(str(e), "controller")
        raise ScenarioError(key, reason) from None
    nav = s.navigation.simulator_arg()
    if nav is not None:
        try:
            Navigator(fp, s.params(), navigation=nav)
        except (ValueError, TypeError) as e:
            head, _, reason = str(e).partition(": ")
            key = head if head.startswith("navigation.") else f"navigation.{head}"
            raise ScenarioError(key, reason) from None


def _check_start_goal(s: Scenario) -> None:
    """The start footprint must not overlap an obstacle, the goal and the waypoints must not
    lie inside one."""
    x, y, yaw = s.start
    c, si = math.cos(yaw), math.sin(yaw)
    circles = s.footprint().circle_array()
    for o in s.obstacles:
        for cx, cy, r in circles:
            wx, wy = x + c * cx - si * cy, y + si * cx + c * cy
            gap = o.distance((wx, wy)) - r
            if gap < 0.0:
                raise ScenarioError(
                    "start",
                    f"footprint overlaps obstacle '{o.name}' (by {-gap:.3f} m at "
                    f"({wx:.2f}, {wy:.2f}))",
                )
    for o in s.obstacles:
        if o.distance(s.goal) <= 1e-9:
            raise ScenarioError("goal", f"inside obstacle '{o.name}'")
        for i, w in enumerate(s.waypoints):
            if o.distance(w) <= 1e-9:
                raise ScenarioError(f"goal.waypoints[{i}]", f"inside obstacle '{o.name}'")


# --------------------------------------------------------------------------------------------
# Geometry helpers
