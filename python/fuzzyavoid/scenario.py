"""Scenario files: one TOML file fully describes one simulated run.

A scenario gives the robot (footprint), the controller parameters, the motion limits, the
simulated lidar, the obstacles, the start pose, the goal and the time limit::

    name = "my-corridor"
    description = "What it tests and the expected outcome."

    [robot]                   # either circles = [...] or body_radius + arms
    body_radius = 0.35
    arms = [
      { side = "left",  axis = [0.0, 0.25],  length = 0.25, radius = 0.25, angle_deg = 45.0 },
      { side = "right", axis = [0.0, -0.25], length = 0.25, radius = 0.25, angle_deg = 45.0 },
    ]

    [controller]              # safe_distance, t_threshold, r_threshold, t_eta, r_eta, v_max,
    mode = "default"          # omega_max_deg, rotation, directions, mode

    [motion]                  # a_max, alpha_max_deg, dt
    [sensor]                  # beams, fov_deg, range_max, noise_std, seed, dropout,
                              # blackout = [t_start, t_end]
    [safety]                  # governor, window, braking, margin, latency, sectors,
                              # blind_time, blind_half_angle_deg

    [[obstacles]]
    name = "left wall"
    kind = "segment"          # circle | box | polygon | segment | polyline
    points = [[-1.0, 1.2], [9.0, 1.2]]

    [start]
    pose = [0.0, 0.0, 0.0]    # x, y, yaw in degrees (or position = [x, y] + yaw_deg / yaw)

    [goal]
    position = [7.0, 0.0]
    tolerance = 0.1

    [run]
    max_time = 120.0          # also stuck_window = 10.0, stuck_distance = 0.05

Units: metres, seconds, radians. Degrees appear only under keys whose name ends in ``_deg``
(``angle_deg``, ``omega_max_deg``, ``alpha_max_deg``, ``fov_deg``, ``yaw_deg``) and as the third
element of ``start.pose`` (``[x, y, yaw_deg]``). Every angle key has a radian twin without the
suffix (``angle``, ``omega_max``, ``alpha_max``, ``fov``, ``yaw``); give one of the two, not both.

Defaults are the paper's values (Yorozu & Takahashi 2016, section 4.2 and Table 3): the robot
is the proposed one (body radius 0.35 m, two arms of radius 0.25 m on axes (0, +-0.25) at
length 0.25 m and 45 deg); ``d_s`` = 0.2 m, thresholds 2.0 m, ``eta`` = 0.2, 0.5 m/s, 60 deg/s,
0.5 m/s^2, 60 deg/s^2, 0.1 s cycle, a 1440-beam 360 deg lidar of range 4.0 m, goal tolerance
0.1 m, 120 s. Not from the paper: the mode defaults to ``"default"`` (every departure on), the
safety layer (``[safety]``) is on, and an episode is stuck after 0.05 m in 10 s. Each key has
its own default: a ``[robot]`` table without ``arms`` keeps the paper's arms (write
``arms = []`` for a round robot). ``docs/scenario-format.md`` lists every key.

``obstacles``, ``start`` and ``goal`` are required (``obstacles = []`` is an empty world).
Anything else in the file is an error: unknown keys are rejected by name, so a typo never
silently falls back to a default. Every error is a :class:`ScenarioError` whose message is one
line naming the key path and the problem, e.g. ``obstacles[2].radius: must be > 0, got -0.3``.
"""

from __future__ import annotations

import dataclasses
import importlib.resources
import math
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ._core import (
    SCENARIO_DEPARTURES,
    SCENARIO_KIND_KEYS,
    SCENARIO_TOP_KEYS,
    Arm,
    Footprint,
    Params,
    Safety,
    parse_scenario,
)
from ._polygons import Point, _inside_polygon, _segment_distance
from ._scenario_crowd import CrowdSpec
from ._scenario_table import ScenarioError, _deg, _dump_toml

if sys.version_info >= (3, 11):
    import tomllib as _toml
else:  # pragma: no cover - exercised on Python < 3.11 only
    import tomli as _toml

__all__ = [
    "ArmSpec",
    "CircleSpec",
    "ControllerSpec",
    "CrowdSpec",
    "MotionSpec",
    "OBSTACLE_KINDS",
    "Obstacle",
    "RobotSpec",
    "NavigationSpec",
    "SafetySpec",
    "Scenario",
    "ScenarioError",
    "SensorSpec",
    "builtin_names",
    "load",
    "load_builtin",
]

#: The default mode's departure switches (docs/ALGORITHM.md), as ``Params`` keywords.
DEPARTURES: tuple[str, ...] = tuple(SCENARIO_DEPARTURES)

#: Every default of the format, from the native parser (the one place they are written): the
#: view of the minimal scenario.
_D: dict[str, Any] = parse_scenario(
    {"obstacles": [], "start": {"pose": [0.0, 0.0, 0.0]}, "goal": {"position": [1.0, 0.0]}},
    "<defaults>",
)
_ARM: dict[str, Any] = _D["robot"]["arms"][0]


#: Obstacle kinds a scenario may use.
OBSTACLE_KINDS: tuple[str, ...] = tuple(SCENARIO_KIND_KEYS)

_SCENARIO_PACKAGE = "fuzzyavoid"
_SCENARIO_DIR = "scenarios"


# --------------------------------------------------------------------------------------------
# The typed scenario


@dataclass(frozen=True)
class ArmSpec:
    """One arm of the footprint (docs/ALGORITHM.md, "Readings of the paper"): circle of
    ``radius`` at ``length`` from ``axis`` (robot frame, metres), joint angle ``angle`` in
    radians (0 = forward)."""

    side: str
    axis: Point
    length: float = _ARM["length"]
    radius: float = _ARM["radius"]
    angle: float = _ARM["angle"]

    def arm(self) -> Arm:
        """The native :class:`fuzzyavoid.Arm`."""
        return Arm(self.side, self.axis, self.length, self.radius, angle=self.angle)


@dataclass(frozen=True)
class CircleSpec:
    """One footprint circle: ``center`` (robot frame) and ``radius``, metres."""

    center: Point
    radius: float


def _paper_arms() -> tuple[ArmSpec, ...]:
    """The paper's two arms (Table 1) at 45 deg (Table 3)."""
    return tuple(ArmSpec(**a) for a in _D["robot"]["arms"])


@dataclass(frozen=True)
class RobotSpec:
    """The footprint: explicit ``circles`` (first = body), or a body circle plus ``arms``.

    The default is the paper's proposed robot (Table 3): body 0.35 m, arms at 45 deg.
    """

    body_radius: float = _D["robot"]["body_radius"]
    body_center: Point = _D["robot"]["body_center"]
    arms: tuple[ArmSpec, ...] = field(default_factory=_paper_arms)
    circles: tuple[CircleSpec, ...] | None = None

    def footprint(self) -> Footprint:
        """Build the native :class:`fuzzyavoid.Footprint`."""
        if self.circles is not None:
            return Footprint.circles([(c.center[0], c.center[1], c.radius) for c in self.circles])
        return Footprint.with_arms(
            self.body_radius, arms=[a.arm() for a in self.arms], body_center=self.body_center
        )


@dataclass(frozen=True)
class ControllerSpec:
    """Controller parameters (the ``Params`` keywords); SI units, ``omega_max`` in rad/s."""

    safe_distance: float = _D["controller"]["safe_distance"]
    t_threshold: float = _D["controller"]["t_threshold"]
    r_threshold: float = _D["controller"]["r_threshold"]
    t_eta: float = _D["controller"]["t_eta"]
    r_eta: float = _D["controller"]["r_eta"]
    v_max: float = _D["controller"]["v_max"]
    omega_max: float = _D["controller"]["omega_max"]
    rotation: bool = _D["controller"]["rotation"]
    directions: int = _D["controller"]["directions"]
    mode: str = _D["controller"]["mode"]
    #: Default-mode departure switches set in ``[controller.departures]`` (name, on), e.g.
    #: ``(("travel_distance", False),)``; the ones not given keep the mode's choice.
    departures: tuple[tuple[str, bool], ...] = ()
    #: A tracker on the scans, and the governor keeping clear of where its moving tracks
    #: will be (``[controller] predict``); None: the mode's choice (on in the default mode,
    #: off in the paper mode), see :attr:`predicts`.
    predict: bool | None = None

    @property
    def predicts(self) -> bool:
        """Whether the tracker and the prediction run: :attr:`predict`, or the mode's choice."""
        return self.mode == "default" if self.predict is None else bool(self.predict)

    def params(self, mode: str | None = None) -> Params:
        """Build the native :class:`fuzzyavoid.Params`; ``mode`` overrides :attr:`mode`."""
        return Params(
            **dict(self.departures),
            safe_distance=self.safe_distance,
            t_threshold=self.t_threshold,
            r_threshold=self.r_threshold,
            t_eta=self.t_eta,
            r_eta=self.r_eta,
            v_max=self.v_max,
            omega_max=self.omega_max,
            rotation=self.rotation,
            directions=self.directions,
            mode=self.mode if mode is None else mode,
        )


@dataclass(frozen=True)
class MotionSpec:
    """Kinematic limits of the simulated robot: ``a_max`` [m/s^2] (norm of the translational
    acceleration), ``alpha_max`` [rad/s^2], control cycle ``dt`` [s]."""

    a_max: float = _D["motion"]["a_max"]
    alpha_max: float = _D["motion"]["alpha_max"]
    dt: float = _D["motion"]["dt"]


@dataclass(frozen=True)
class SensorSpec:
    """The simulated lidar: ``beams`` spread over ``fov`` [rad] centred on the robot's front,
    ``range_max`` [m], Gaussian range noise ``noise_std`` [m] drawn from ``seed``."""

    beams: int = _D["sensor"]["beams"]
    fov: float = _D["sensor"]["fov"]
    range_max: float = _D["sensor"]["range_max"]
    noise_std: float = _D["sensor"]["noise_std"]
    seed: int = _D["sensor"]["seed"]
    #: Fraction of beams dropped at random per scan, in [0, 1); a dropped beam reads NaN.
    dropout: float = _D["sensor"]["dropout"]
    #: ``(t_start, t_end)`` [s]: every beam reads NaN in that window; None: no blackout.
    blackout: tuple[float, float] | None = None


@dataclass(frozen=True)
class SafetySpec:
    """The safety layer after the fuzzy command (``[safety]``): the ``governor`` (both modes),
    the dynamic ``window`` (default mode) and the ``braking`` bound (both modes), each a
    switch; ``margin`` [m] kept beyond ``d_s / 2``; ``latency`` [s] of the base beyond one
    cycle; the blind-direction memory in ``sectors``, stopping motion into a direction blind
    for ``blind_time`` [s] within ``blind_half_angle`` [rad] of the motion. The motion limits
    are those of ``[motion]``."""

    governor: bool = _D["safety"]["governor"]
    window: bool = _D["safety"]["window"]
    braking: bool = _D["safety"]["braking"]
    margin: float = _D["safety"]["margin"]
    latency: float = _D["safety"]["latency"]
    sectors: int = _D["safety"]["sectors"]
    blind_time: float = _D["safety"]["blind_time"]
    blind_half_angle: float = _D["safety"]["blind_half_angle"]

    def safety(self, motion: MotionSpec | None = None) -> Safety:
        """The native :class:`fuzzyavoid.Safety` (with the limits of ``motion``)."""
        m = motion or MotionSpec()
        return Safety(
            governor=self.governor,
            window=self.window,
            braking=self.braking,
            margin=self.margin,
            latency=self.latency,
            sectors=self.sectors,
            blind_time=self.blind_time,
            blind_half_angle=self.blind_half_angle,
            a_max=m.a_max,
            alpha_max=m.alpha_max,
            dt=m.dt,
        )


@dataclass(frozen=True)
class NavigationSpec:
    """The navigation layer (``[navigation]``): ``planner = "grid"`` builds a rolling map from
    the scans, plans a path on it every ``replan_period`` [s] (and when the path is blocked)
    and hands the controller a carrot ``lookahead`` [m] along it; ``"none"`` steers the
    controller to the goal; ``None`` (not given) is the mode's choice: ``"grid"`` in the
    default mode, ``"none"`` in the paper mode (:meth:`planner_in`). The map's cells are
    ``resolution`` [m] over a ``size`` [m] window; the soft cost reaches ``inflation`` [m]
    beyond the footprint (``None``: the controller's ``safe_distance``). With ``recovery``
    the navigator backs off, closes the passage ahead for a while and replans when the robot
    stops making progress (every other time first trying the passage once more with the
    fuzzy rules keeping ``squeeze`` times ``safe_distance``, the safety layer keeping all of
    it), and ends the episode ``"stuck"`` when that does not help, or ``"unreachable"`` when
    the map closes the goal off."""

    planner: str | None = _D["navigation"]["planner"]
    resolution: float = _D["navigation"]["resolution"]
    size: float = _D["navigation"]["size"]
    replan_period: float = _D["navigation"]["replan_period"]
    lookahead: float = _D["navigation"]["lookahead"]
    inflation: float | None = _D["navigation"]["inflation"]
    recovery: bool = _D["navigation"]["recovery"]
    squeeze: float = _D["navigation"]["squeeze"]

    def planner_in(self, mode: str) -> str:
        """The planner that runs in ``mode``: the one given, else the mode's."""
        if self.planner is not None:
            return self.planner
        return "grid" if mode == "default" else "none"

    def simulator_arg(self, mode: str = "default") -> dict[str, Any] | None:
        """The ``navigation`` argument of ``fuzzyavoid._core.Simulator`` in ``mode``."""
        if self.planner_in(mode) == "none":
            return None
        return {
            "resolution": self.resolution,
            "size": self.size,
            "replan_period": self.replan_period,
            "lookahead": self.lookahead,
            "inflation": self.inflation,
            "recovery": self.recovery,
            "squeeze": self.squeeze,
        }


@dataclass(frozen=True)
class Obstacle:
    """One obstacle, world frame, metres and radians.

    ``circle``: ``center``, ``radius``, optional constant ``velocity`` [m/s], or ``waypoints``
    walked at ``speed`` [m/s] from the first (its ``center``), round again with ``loop``: along
    the legs blind to everything (``behavior = "route"``) or, ``"social"``, toward each in turn
    moved by the social force model (its place is then the simulator's state:
    ``Result.walkers``);
    ``box``: ``center``, ``size`` (full extents), ``angle``;
    ``polygon`` (closed, simple), ``polyline`` (open chain) and ``segment``: ``points``.
    """

    name: str
    kind: str
    center: Point | None = None
    radius: float | None = None
    size: Point | None = None
    angle: float = 0.0
    points: tuple[Point, ...] = ()
    velocity: Point | None = None
    waypoints: tuple[Point, ...] = ()
    speed: float | None = None
    loop: bool = False
    behavior: str = "route"

    @property
    def moving(self) -> bool:
        """Whether the obstacle moves (a circle with a non-zero velocity or a route)."""
        if self.waypoints:
            return True
        return self.velocity is not None and (self.velocity[0] != 0.0 or self.velocity[1] != 0.0)

    @property
    def closed(self) -> bool:
        """Whether the obstacle encloses an area (circle, box, polygon)."""
        return self.kind in ("circle", "box", "polygon")

    def at(self, t: float) -> Obstacle:
        """The obstacle at time ``t`` [s] (moved by its velocity or along its route; itself
        when static, and for a social walker, whose place only the simulation knows)."""
        if self.behavior == "social":
            return self
        if self.waypoints and self.speed is not None:
            from ._core import route_position

            return dataclasses.replace(
                self, center=route_position(list(self.waypoints), self.speed, self.loop, t)
            )
        if not self.moving or self.center is None or self.velocity is None:
            return self
        cx, cy = self.center
        vx, vy = self.velocity
        return dataclasses.replace(self, center=(cx + vx * t, cy + vy * t))

    def vertices(self) -> tuple[Point, ...]:
        """Corner points: the box's four corners, the points of the other polygonal kinds,
        ``()`` for a circle."""
        if self.kind == "box":
            assert self.center is not None and self.size is not None
            cx, cy = self.center
            hx, hy = self.size[0] / 2.0, self.size[1] / 2.0
            c, s = math.cos(self.angle), math.sin(self.angle)
            corners = ((hx, hy), (-hx, hy), (-hx, -hy), (hx, -hy))
            return tuple((cx + c * x - s * y, cy + s * x + c * y) for x, y in corners)
        return self.points

    def distance(self, p: Sequence[float]) -> float:
        """Distance from point ``p`` to the obstacle (0 inside a closed obstacle)."""
        px, py = float(p[0]), float(p[1])
        if self.kind == "circle":
            assert self.center is not None and self.radius is not None
            return max(0.0, math.hypot(px - self.center[0], py - self.center[1]) - self.radius)
        pts = self.vertices()
        if self.kind in ("box", "polygon") and _inside_polygon(pts, px, py):
            return 0.0
        closed = self.kind in ("box", "polygon")
        n = len(pts)
        edges = n if closed else n - 1
        return min(
            _segment_distance(px, py, pts[i], pts[(i + 1) % n]) for i in range(max(edges, 1))
        )

    def to_sim(self) -> dict[str, Any]:
        """The obstacle as the simulator's dict (``fuzzyavoid._core.Simulator``)."""
        d: dict[str, Any] = {"name": self.name, "kind": self.kind}
        if self.kind == "circle":
            d["center"] = self.center
            d["radius"] = self.radius
            if self.velocity is not None:
                d["velocity"] = self.velocity
            if self.waypoints:
                d["waypoints"] = [list(p) for p in self.waypoints]
                d["speed"] = self.speed
                d["loop"] = self.loop
                d["behavior"] = self.behavior
        elif self.kind == "box":
            d["center"] = self.center
            d["size"] = self.size
            d["angle"] = self.angle
        else:
            d["points"] = list(self.points)
        return d


@dataclass(frozen=True)
class Scenario:
    """A fully described run: robot, controller, motion limits, sensor, world, start and goal.

    ``start`` is ``(x, y, yaw)`` with yaw in radians, ``goal`` ``(x, y)``, both world frame;
    ``tolerance`` is the goal tolerance [m], ``max_time`` the time limit [s]; the episode is
    stuck when the robot is back within ``stuck_distance`` [m] of where it was
    ``stuck_window`` [s] ago, never farther than 0.5 m from there in between (by default
    0.05 m in 10 s; docs/ALGORITHM.md, "Simulator"). ``source`` names the file or built-in
    the scenario came from (not part of the scenario's content).
    """

    name: str
    obstacles: tuple[Obstacle, ...]
    start: tuple[float, float, float]
    goal: Point
    description: str = ""
    robot: RobotSpec = field(default_factory=RobotSpec)
    controller: ControllerSpec = field(default_factory=ControllerSpec)
    motion: MotionSpec = field(default_factory=MotionSpec)
    sensor: SensorSpec = field(default_factory=SensorSpec)
    safety: SafetySpec = field(default_factory=SafetySpec)
    navigation: NavigationSpec = field(default_factory=NavigationSpec)
    tolerance: float = _D["tolerance"]
    #: Points to pass, in order, before the goal (world frame [m]; ``[goal] waypoints``).
    waypoints: tuple[Point, ...] = ()
    #: Social walkers spawned at random (``[crowd]``; :meth:`crowd_walkers`); None: none.
    crowd: CrowdSpec | None = None
    max_time: float = _D["max_time"]
    stuck_window: float = _D["stuck_window"]
    stuck_distance: float = _D["stuck_distance"]
    source: str = field(default="", compare=False)

    # ---- construction

    @classmethod
    def from_file(cls, path: str | Path) -> Scenario:
        """Load and validate a scenario TOML file.

        Raises :class:`ScenarioError` (with ``source`` = the path) for a missing or unreadable
        file, a TOML syntax error, or any invalid content.
        """
        source = str(path)
        try:
            data = Path(path).read_bytes()
        except FileNotFoundError:
            raise ScenarioError("", "no such file", source) from None
        except IsADirectoryError:
            raise ScenarioError("", "is a directory, not a scenario file", source) from None
        except OSError as e:
            raise ScenarioError("", f"cannot read: {e.strerror or e}", source) from None
        return cls.from_toml(data, source=source)

    @classmethod
    def from_toml(cls, text: str | bytes, *, source: str = "<string>") -> Scenario:
        """Parse and validate scenario TOML text."""
        if isinstance(text, bytes):
            try:
                text = text.decode("utf-8")
            except UnicodeDecodeError as e:
                msg = f"not UTF-8 text ({e.reason} at byte {e.start})"
                raise ScenarioError("", msg, source) from None
        try:
            d = _toml.loads(text)
        except _toml.TOMLDecodeError as e:
            raise ScenarioError("", f"invalid TOML: {e}", source) from None
        return cls.from_dict(d, source=source)

    @classmethod
    def from_dict(cls, d: Mapping[str, Any], *, source: str = "<dict>") -> Scenario:
        """Validate a scenario given as a dict shaped like the TOML file (degree keys allowed).

        Raises :class:`ScenarioError` naming the key path and the problem.
        """
        from ._scenario_parse import _parse_scenario  # the native parser, viewed as this class

        try:
            return _parse_scenario(d, source)
        except ScenarioError as e:
            raise e.with_source(source) from None

    # ---- native objects

    def footprint(self) -> Footprint:
        """The robot's :class:`fuzzyavoid.Footprint`."""
        return self.robot.footprint()

    def params(self, mode: str | None = None) -> Params:
        """The controller's :class:`fuzzyavoid.Params`; ``mode`` overrides the file's mode."""
        return self.controller.params(mode)

    def with_mode(self, mode: str | None) -> Scenario:
        """A copy whose controller runs in ``mode`` (itself when ``mode`` is None)."""
        if mode is None or mode == self.controller.mode:
            return self
        if mode not in ("default", "paper"):
            raise ScenarioError("controller.mode", f'must be "default" or "paper", got "{mode}"')
        return dataclasses.replace(self, controller=dataclasses.replace(self.controller, mode=mode))

    def simulator_kwargs(self) -> dict[str, Any]:
        """Keyword arguments of ``fuzzyavoid._core.Simulator`` after footprint, params,
        obstacles, start and goal."""
        return {
            "goal_tolerance": self.tolerance,
            "max_time": self.max_time,
            "dt": self.motion.dt,
            "a_max": self.motion.a_max,
            "alpha_max": self.motion.alpha_max,
            "beams": self.sensor.beams,
            "fov": self.sensor.fov,
            "range_max": self.sensor.range_max,
            "noise_std": self.sensor.noise_std,
            "seed": self.sensor.seed,
            "dropout": self.sensor.dropout,
            "blackout": self.sensor.blackout,
            "stuck_window": self.stuck_window,
            "stuck_distance": self.stuck_distance,
            "safety": self.safety.safety(self.motion),
            "navigation": self.navigation.simulator_arg(self.controller.mode),
            "waypoints": [list(w) for w in self.waypoints] or None,
            "predict": self.controller.predicts,
            "crowd": None if self.crowd is None else self.crowd.to_dict(),
        }

    def crowd_walkers(self) -> tuple[Obstacle, ...]:
        """The social walkers of ``[crowd]`` at their start, named ``crowd <n>`` (none without
        a crowd): the native parser spawns them as the simulator does, the same every time."""
        if self.crowd is None:
            return ()
        from ._scenario_parse import _plain, obstacle_of_view

        v = parse_scenario(_plain(self.to_dict()), self.source or "<scenario>")
        return tuple(obstacle_of_view(o) for o in v["crowd_walkers"])

    # ---- writing

    def to_dict(self) -> dict[str, Any]:
        """The scenario as a TOML-shaped dict (angles under ``_deg`` keys); every key is
        written, defaults included, so the dict documents the run completely.
        ``Scenario.from_dict(s.to_dict()) == s``."""
        r = self.robot
        robot: dict[str, Any]
        if r.circles is not None:
            robot = {"circles": [{"center": list(c.center), "radius": c.radius} for c in r.circles]}
        else:
            robot = {
                "body_radius": r.body_radius,
                "body_center": list(r.body_center),
                "arms": [
                    {
                        "side": a.side,
                        "axis": list(a.axis),
                        "length": a.length,
                        "radius": a.radius,
                        "angle_deg": _deg(a.angle),
                    }
                    for a in r.arms
                ],
            }
        c = self.controller
        obstacles: list[dict[str, Any]] = []
        for o in self.obstacles:
            od: dict[str, Any] = {"name": o.name, "kind": o.kind}
            if o.kind == "circle":
                assert o.center is not None
                od["center"] = list(o.center)
                od["radius"] = o.radius
                if o.waypoints:
                    del od["center"]
                    od["waypoints"] = [list(p) for p in o.waypoints]
                    od["speed"] = o.speed
                    if o.loop:
                        od["loop"] = True
                    if o.behavior != "route":
                        od["behavior"] = o.behavior
                elif o.velocity is not None:
                    od["velocity"] = list(o.velocity)
            elif o.kind == "box":
                assert o.center is not None and o.size is not None
                od["center"] = list(o.center)
                od["size"] = list(o.size)
                od["angle_deg"] = _deg(o.angle)
            else:
                od["points"] = [list(p) for p in o.points]
            obstacles.append(od)
        return {
            "name": self.name,
            "description": self.description,
            "robot": robot,
            "controller": {
                "safe_distance": c.safe_distance,
                "t_threshold": c.t_threshold,
                "r_threshold": c.r_threshold,
                "t_eta": c.t_eta,
                "r_eta": c.r_eta,
                "v_max": c.v_max,
                "omega_max_deg": _deg(c.omega_max),
                "rotation": c.rotation,
                "directions": c.directions,
                "mode": c.mode,
                **({"departures": dict(c.departures)} if c.departures else {}),
                **({} if c.predict is None else {"predict": bool(c.predict)}),
            },
            "motion": {
                "a_max": self.motion.a_max,
                "alpha_max_deg": _deg(self.motion.alpha_max),
                "dt": self.motion.dt,
            },
            "sensor": {
                "beams": self.sensor.beams,
                "fov_deg": _deg(self.sensor.fov),
                "range_max": self.sensor.range_max,
                "noise_std": self.sensor.noise_std,
                "seed": self.sensor.seed,
                "dropout": self.sensor.dropout,
                **(
                    {"blackout": list(self.sensor.blackout)}
                    if self.sensor.blackout is not None
                    else {}
                ),
            },
            "safety": {
                "governor": self.safety.governor,
                "window": self.safety.window,
                "braking": self.safety.braking,
                "margin": self.safety.margin,
                "latency": self.safety.latency,
                "sectors": self.safety.sectors,
                "blind_time": self.safety.blind_time,
                "blind_half_angle_deg": _deg(self.safety.blind_half_angle),
            },
            "navigation": {
                **(
                    {"planner": self.navigation.planner}
                    if self.navigation.planner is not None
                    else {}
                ),
                "resolution": self.navigation.resolution,
                "size": self.navigation.size,
                "replan_period": self.navigation.replan_period,
                "lookahead": self.navigation.lookahead,
                **(
                    {"inflation": self.navigation.inflation}
                    if self.navigation.inflation is not None
                    else {}
                ),
                "recovery": self.navigation.recovery,
                "squeeze": self.navigation.squeeze,
            },
            "obstacles": obstacles,
            **({"crowd": self.crowd.to_dict()} if self.crowd is not None else {}),
            "start": {
                "position": [self.start[0], self.start[1]],
                "yaw_deg": _deg(self.start[2]),
            },
            "goal": {
                "position": list(self.goal),
                "tolerance": self.tolerance,
                **({"waypoints": [list(w) for w in self.waypoints]} if self.waypoints else {}),
            },
            "run": {
                "max_time": self.max_time,
                "stuck_window": self.stuck_window,
                "stuck_distance": self.stuck_distance,
            },
        }

    def to_toml(self) -> str:
        """The scenario as TOML text (see :meth:`to_dict`); loading it gives back the same
        scenario."""
        return _dump_toml(self.to_dict())


# --------------------------------------------------------------------------------------------
# Built-in scenarios


def builtin_names() -> list[str]:
    """Names of the built-in scenarios, sorted."""
    root = importlib.resources.files(_SCENARIO_PACKAGE).joinpath(_SCENARIO_DIR)
    return sorted(
        p.name[: -len(".toml")] for p in root.iterdir() if p.is_file() and p.name.endswith(".toml")
    )


def load_builtin(name: str) -> Scenario:
    """Load the built-in scenario ``name`` (see :func:`builtin_names`)."""
    names = builtin_names()
    if name not in names:
        raise ScenarioError(
            "", "no built-in scenario of that name ('fuzzyavoid scenarios' lists them)", name
        )
    res = importlib.resources.files(_SCENARIO_PACKAGE).joinpath(_SCENARIO_DIR, f"{name}.toml")
    return Scenario.from_toml(res.read_bytes(), source=name)


def load(spec: str | Path) -> Scenario:
    """Load a scenario from a built-in name or a path to a ``.toml`` file.

    A string that names an existing file, contains a path separator or ends in ``.toml`` is a
    path; anything else is a built-in name.
    """
    s = str(spec)
    p = Path(s)
    if isinstance(spec, Path) or p.exists() or s.endswith(".toml") or "/" in s or "\\" in s:
        return Scenario.from_file(p)
    if s in builtin_names():
        return load_builtin(s)
    raise ScenarioError(
        "", "no such file or built-in scenario ('fuzzyavoid scenarios' lists them)", s
    )


# --------------------------------------------------------------------------------------------
# Keys of the format (the native parser's own lists)

_TOP_KEYS: tuple[str, ...] = tuple(SCENARIO_TOP_KEYS)


_KIND_KEYS: dict[str, tuple[str, ...]] = dict(SCENARIO_KIND_KEYS)


_NATIVE_ARG_SECTION = {
    "safe_distance": "controller",
    "t_threshold": "controller",
    "r_threshold": "controller",
    "t_eta": "controller",
    "r_eta": "controller",
    "v_max": "controller",
    "omega_max": "controller",
    "rotation": "controller",
    "directions": "controller",
    "mode": "controller",
    "margin": "safety",
    "latency": "safety",
    "sectors": "safety",
    "blind_time": "safety",
    "blind_half_angle": "safety",
}


def native_error_key(message: str, default_section: str) -> tuple[str, str]:
    """Split a native ``"name: reason"`` error message into a scenario key path and reason."""
    head, sep, reason = message.partition(": ")
    if not sep or " " in head:
        return default_section, message
    base = head.split("[", 1)[0].split(".", 1)[0]
    section = _NATIVE_ARG_SECTION.get(base, default_section)
    return f"{section}.{head}", reason
