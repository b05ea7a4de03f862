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
import datetime as _dt
import importlib.resources
import json
import math
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from ._core import Arm, Controller, Footprint, Params, Safety

if sys.version_info >= (3, 11):
    import tomllib as _toml
else:  # pragma: no cover - exercised on Python < 3.11 only
    import tomli as _toml

__all__ = [
    "ArmSpec",
    "CircleSpec",
    "ControllerSpec",
    "MotionSpec",
    "OBSTACLE_KINDS",
    "Obstacle",
    "RobotSpec",
    "SafetySpec",
    "Scenario",
    "ScenarioError",
    "SensorSpec",
    "builtin_names",
    "load",
    "load_builtin",
]

#: Obstacle kinds a scenario may use.
OBSTACLE_KINDS: tuple[str, ...] = ("circle", "box", "polygon", "segment", "polyline")

Point = tuple[float, float]

_SCENARIO_PACKAGE = "fuzzyavoid"
_SCENARIO_DIR = "scenarios"


class ScenarioError(ValueError):
    """A scenario that cannot be used: a bad file, a bad value, a missing or unknown key.

    ``str(error)`` is one line, ``"<key path>: <problem>"`` (for example
    ``obstacles[2].radius: must be > 0, got -0.3``). ``source`` names the file or built-in
    scenario it came from (``""`` when unknown); ``key`` is the key path alone.
    """

    def __init__(self, key: str, problem: str, source: str = "") -> None:
        self.key = key
        self.problem = " ".join(problem.split())  # always one line
        self.source = source
        super().__init__(f"{key}: {self.problem}" if key else self.problem)

    def with_source(self, source: str) -> ScenarioError:
        """Return a copy that names ``source``."""
        return ScenarioError(self.key, self.problem, source)


# --------------------------------------------------------------------------------------------
# The typed scenario


@dataclass(frozen=True)
class ArmSpec:
    """One arm of the footprint (docs/ALGORITHM.md, "Readings of the paper"): circle of
    ``radius`` at ``length`` from ``axis`` (robot frame, metres), joint angle ``angle`` in
    radians (0 = forward)."""

    side: str
    axis: Point
    length: float = 0.25
    radius: float = 0.25
    angle: float = math.radians(45.0)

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
    return (
        ArmSpec("left", (0.0, 0.25)),
        ArmSpec("right", (0.0, -0.25)),
    )


@dataclass(frozen=True)
class RobotSpec:
    """The footprint: explicit ``circles`` (first = body), or a body circle plus ``arms``.

    The default is the paper's proposed robot (Table 3): body 0.35 m, arms at 45 deg.
    """

    body_radius: float = 0.35
    body_center: Point = (0.0, 0.0)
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

    safe_distance: float = 0.2
    t_threshold: float = 2.0
    r_threshold: float = 2.0
    t_eta: float = 0.2
    r_eta: float = 0.2
    v_max: float = 0.5
    omega_max: float = math.radians(60.0)
    rotation: bool = True
    directions: int = 720
    mode: str = "default"
    #: Default-mode departure switches set in ``[controller.departures]`` (name, on), e.g.
    #: ``(("travel_distance", False),)``; the ones not given keep the mode's choice.
    departures: tuple[tuple[str, bool], ...] = ()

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

    a_max: float = 0.5
    alpha_max: float = math.radians(60.0)
    dt: float = 0.1


@dataclass(frozen=True)
class SensorSpec:
    """The simulated lidar: ``beams`` spread over ``fov`` [rad] centred on the robot's front,
    ``range_max`` [m], Gaussian range noise ``noise_std`` [m] drawn from ``seed``."""

    beams: int = 1440
    fov: float = 2.0 * math.pi
    range_max: float = 4.0
    noise_std: float = 0.0
    seed: int = 0
    #: Fraction of beams dropped at random per scan, in [0, 1); a dropped beam reads NaN.
    dropout: float = 0.0
    #: ``(t_start, t_end)`` [s]: every beam reads NaN in that window; None: no blackout.
    blackout: tuple[float, float] | None = None


#: The safety layer's defaults, as the extension defines them (one place for them).
_SAFETY_DEFAULTS: dict[str, Any] = Safety().as_dict()


@dataclass(frozen=True)
class SafetySpec:
    """The safety layer after the fuzzy command (``[safety]``): the ``governor`` (both modes),
    the dynamic ``window`` (default mode) and the ``braking`` bound (both modes), each a
    switch; ``margin`` [m] kept beyond ``d_s / 2``; ``latency`` [s] of the base beyond one
    cycle; the blind-direction memory in ``sectors``, stopping motion into a direction blind
    for ``blind_time`` [s] within ``blind_half_angle`` [rad] of the motion. The motion limits
    are those of ``[motion]``."""

    governor: bool = _SAFETY_DEFAULTS["governor"]
    window: bool = _SAFETY_DEFAULTS["window"]
    braking: bool = _SAFETY_DEFAULTS["braking"]
    margin: float = _SAFETY_DEFAULTS["margin"]
    latency: float = _SAFETY_DEFAULTS["latency"]
    sectors: int = _SAFETY_DEFAULTS["sectors"]
    blind_time: float = _SAFETY_DEFAULTS["blind_time"]
    blind_half_angle: float = _SAFETY_DEFAULTS["blind_half_angle"]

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
class Obstacle:
    """One obstacle, world frame, metres and radians.

    ``circle``: ``center``, ``radius``, optional constant ``velocity`` [m/s];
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

    @property
    def moving(self) -> bool:
        """Whether the obstacle moves (a circle with a non-zero velocity)."""
        return self.velocity is not None and (self.velocity[0] != 0.0 or self.velocity[1] != 0.0)

    @property
    def closed(self) -> bool:
        """Whether the obstacle encloses an area (circle, box, polygon)."""
        return self.kind in ("circle", "box", "polygon")

    def at(self, t: float) -> Obstacle:
        """The obstacle at time ``t`` [s] (moved by its velocity; itself when static)."""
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
    stuck when the robot moved less than ``stuck_distance`` [m] in the last ``stuck_window``
    [s] (by default 0.05 m in 10 s; docs/ALGORITHM.md, "Simulator"). ``source`` names
    the file or built-in the scenario came from (not part of the scenario's content).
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
    tolerance: float = 0.1
    max_time: float = 120.0
    stuck_window: float = 10.0
    stuck_distance: float = 0.05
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
        }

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
                if o.velocity is not None:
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
            "obstacles": obstacles,
            "start": {
                "position": [self.start[0], self.start[1]],
                "yaw_deg": _deg(self.start[2]),
            },
            "goal": {"position": list(self.goal), "tolerance": self.tolerance},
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


def _deg(rad: float) -> float:
    """Radians to degrees, rounded to 12 significant digits so that values written in degrees
    (60 -> 1.0471975511965976 rad) come back exactly."""
    return float(f"{math.degrees(rad):.12g}")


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
# Validation


def _toml_type(v: Any) -> str:
    """The TOML name of a value's type."""
    if isinstance(v, bool):
        return "boolean"
    if isinstance(v, int):
        return "integer"
    if isinstance(v, float):
        return "float"
    if isinstance(v, str):
        return "string"
    if isinstance(v, Mapping):
        return "table"
    if isinstance(v, (list, tuple)):
        return "array"
    if isinstance(v, (_dt.datetime, _dt.date, _dt.time)):
        return "date/time"
    return type(v).__name__


def _fmt(v: float) -> str:
    """A number for an error message."""
    return repr(v) if isinstance(v, float) else str(v)


class _Table:
    """A table being validated: reads keys, remembers which were used, rejects the rest."""

    def __init__(self, d: Any, path: str) -> None:
        if not isinstance(d, Mapping):
            raise ScenarioError(path or "scenario", f"expected a table, got {_toml_type(d)}")
        self.d: Mapping[str, Any] = d
        self.path = path
        self.used: set[str] = set()

    def key(self, k: str) -> str:
        """The key path of ``k`` in this table."""
        return f"{self.path}.{k}" if self.path else k

    def has(self, k: str) -> bool:
        """Whether ``k`` is present."""
        return k in self.d

    def raw(self, k: str, default: Any = None, *, required: bool = False) -> Any:
        """The value of ``k``; ``default`` when absent unless ``required``."""
        self.used.add(k)
        if k not in self.d:
            if required:
                raise ScenarioError(self.key(k), "missing")
            return default
        return self.d[k]

    def number(self, k: str, default: float | None = None, *, required: bool = False) -> float:
        """A finite number (integer or float)."""
        v = self.raw(k, default, required=required)
        return _number(v, self.key(k))

    def integer(self, k: str, default: int) -> int:
        """An integer (an integral float is accepted)."""
        v = self.raw(k, default)
        key = self.key(k)
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise ScenarioError(key, f"expected an integer, got {_toml_type(v)}")
        if isinstance(v, float):
            if not v.is_integer():
                raise ScenarioError(key, f"expected an integer, got {_fmt(v)}")
            v = int(v)
        return int(v)

    def boolean(self, k: str, default: bool) -> bool:
        """A boolean."""
        v = self.raw(k, default)
        if not isinstance(v, bool):
            raise ScenarioError(self.key(k), f"expected true or false, got {_toml_type(v)}")
        return v

    def string(self, k: str, default: str | None = None, *, required: bool = False) -> str:
        """A string."""
        v = self.raw(k, default, required=required)
        if not isinstance(v, str):
            raise ScenarioError(self.key(k), f"expected a string, got {_toml_type(v)}")
        return v

    def angle(self, k: str, default: float) -> float:
        """An angle in radians, given as ``k`` (radians) or ``k_deg`` (degrees), not both."""
        if self.has(k) and self.has(f"{k}_deg"):
            raise ScenarioError(self.key(k), f"give {k} (radians) or {k}_deg (degrees), not both")
        if self.has(f"{k}_deg"):
            self.used.add(k)
            return math.radians(self.number(f"{k}_deg"))
        self.used.add(f"{k}_deg")
        return self.number(k, default)

    def angle_key(self, k: str) -> str:
        """The key path under which angle ``k`` was given (for messages)."""
        return self.key(f"{k}_deg") if self.has(f"{k}_deg") else self.key(k)

    def point(self, k: str, default: Point | None = None, *, required: bool = False) -> Point:
        """An ``[x, y]`` pair of finite numbers."""
        v = self.raw(k, default, required=required)
        return _pair(v, self.key(k))

    def table(self, k: str) -> _Table:
        """A sub-table (empty when absent)."""
        return _Table(self.raw(k, {}), self.key(k))

    def array(self, k: str, default: Any = None, *, required: bool = False) -> list[Any]:
        """An array."""
        v = self.raw(k, default, required=required)
        if not isinstance(v, (list, tuple)):
            raise ScenarioError(self.key(k), f"expected an array, got {_toml_type(v)}")
        return list(v)

    def finish(self, allowed: Sequence[str] | None = None, what: str = "") -> None:
        """Reject every key that was not read (or is not in ``allowed``)."""
        ok = set(self.used if allowed is None else allowed)
        unknown = [k for k in self.d if k not in ok]
        if unknown:
            allowed_list = ", ".join(sorted(ok)) if ok else "none"
            others = f" (also unknown: {', '.join(unknown[1:])})" if len(unknown) > 1 else ""
            where = f"unknown key{what}" if self.path else f"unknown top-level key{what}"
            raise ScenarioError(
                self.key(unknown[0]), f"{where}{others}; allowed keys: {allowed_list}"
            )


def _number(v: Any, key: str) -> float:
    """A finite number (not a boolean), as float."""
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ScenarioError(key, f"expected a number, got {_toml_type(v)}")
    x = float(v)
    if not math.isfinite(x):
        raise ScenarioError(key, f"must be finite, got {_fmt(x)}")
    return x


def _pair(v: Any, key: str) -> Point:
    """An ``[x, y]`` array of two finite numbers."""
    if not isinstance(v, (list, tuple)):
        raise ScenarioError(key, f"expected an array [x, y] of 2 numbers, got {_toml_type(v)}")
    if len(v) != 2:
        raise ScenarioError(key, f"expected an array [x, y] of 2 numbers, got {len(v)} elements")
    return (_number(v[0], f"{key}[0]"), _number(v[1], f"{key}[1]"))


def _check(key: str, value: float, ok: Callable[[float], bool], rule: str) -> float:
    """Return ``value`` if ``ok(value)``, else raise ``<key>: must be <rule>, got <value>``."""
    if not ok(value):
        raise ScenarioError(key, f"must be {rule}, got {_fmt(value)}")
    return value


def _positive(key: str, v: float) -> float:
    """``v > 0``."""
    return _check(key, v, lambda x: x > 0.0, "> 0")


def _non_negative(key: str, v: float) -> float:
    """``v >= 0``."""
    return _check(key, v, lambda x: x >= 0.0, ">= 0")


_TOP_KEYS = (
    "name",
    "description",
    "robot",
    "controller",
    "motion",
    "sensor",
    "safety",
    "obstacles",
    "start",
    "goal",
    "run",
)


def _parse_scenario(d: Mapping[str, Any], source: str) -> Scenario:
    """Validate the whole file (see the module docstring for the keys)."""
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
    obstacles = _parse_obstacles(top.array("obstacles", required=True))
    if not top.has("start"):
        raise ScenarioError("start", "missing")
    start = _parse_start(top.table("start"))
    if not top.has("goal"):
        raise ScenarioError("goal", "missing")
    goal_t = top.table("goal")
    goal = goal_t.point("position", required=True)
    tolerance = _positive(goal_t.key("tolerance"), goal_t.number("tolerance", 0.1))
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
        obstacles=obstacles,
        start=start,
        goal=goal,
        tolerance=tolerance,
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
        omega_max=_positive(t.angle_key("omega_max"), t.angle("omega_max", math.radians(60.0))),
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
    t.finish()
    return c


#: The default mode's departure switches (docs/ALGORITHM.md), as ``Params`` keywords.
DEPARTURES: tuple[str, ...] = tuple(Params().departures)


def _parse_departures(t: _Table) -> tuple[tuple[str, bool], ...]:
    """The ``[controller.departures]`` table: switch name -> true / false."""
    out = tuple((k, t.boolean(k, True)) for k in DEPARTURES if t.has(k))
    t.finish(DEPARTURES)
    return out


def _parse_motion(t: _Table) -> MotionSpec:
    """The ``[motion]`` table."""
    m = MotionSpec(
        a_max=_positive(t.key("a_max"), t.number("a_max", 0.5)),
        alpha_max=_positive(t.angle_key("alpha_max"), t.angle("alpha_max", math.radians(60.0))),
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
        ),
    )
    t.finish()
    return s


_KIND_KEYS: dict[str, tuple[str, ...]] = {
    "circle": ("center", "radius", "velocity"),
    "box": ("center", "size", "angle", "angle_deg"),
    "polygon": ("points",),
    "polyline": ("points",),
    "segment": ("points",),
}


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


def _check_start_goal(s: Scenario) -> None:
    """The start footprint must not overlap an obstacle, the goal must not lie inside one."""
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


# --------------------------------------------------------------------------------------------
# Geometry helpers


def _segment_distance(px: float, py: float, a: Point, b: Point) -> float:
    """Distance from point (px, py) to segment ab."""
    ax, ay = a
    dx, dy = b[0] - ax, b[1] - ay
    ll = dx * dx + dy * dy
    t = 0.0 if ll == 0.0 else max(0.0, min(1.0, ((px - ax) * dx + (py - ay) * dy) / ll))
    return math.hypot(px - (ax + t * dx), py - (ay + t * dy))


def _inside_polygon(pts: Sequence[Point], px: float, py: float) -> bool:
    """Even-odd test: whether (px, py) lies inside the closed polygon ``pts``."""
    inside = False
    n = len(pts)
    for i in range(n):
        (x0, y0), (x1, y1) = pts[i], pts[(i + 1) % n]
        if (y0 > py) != (y1 > py):
            xc = x0 + (py - y0) * (x1 - x0) / (y1 - y0)
            if px < xc:
                inside = not inside
    return inside


def _polygon_area(pts: Sequence[Point]) -> float:
    """Signed area (positive counter-clockwise)."""
    n = len(pts)
    return 0.5 * sum(
        pts[i][0] * pts[(i + 1) % n][1] - pts[(i + 1) % n][0] * pts[i][1] for i in range(n)
    )


def _cross(o: Point, a: Point, b: Point) -> float:
    """z of (a - o) x (b - o)."""
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def _segments_intersect(p1: Point, p2: Point, q1: Point, q2: Point) -> bool:
    """Whether segments p1p2 and q1q2 cross or touch."""
    d1, d2 = _cross(q1, q2, p1), _cross(q1, q2, p2)
    d3, d4 = _cross(p1, p2, q1), _cross(p1, p2, q2)
    if d1 * d2 < 0 and d3 * d4 < 0:
        return True  # proper crossing

    def on(a: Point, b: Point, c: Point) -> bool:
        """Whether ``c`` (collinear with a, b) lies within the segment's bounding box."""
        in_x = min(a[0], b[0]) <= c[0] <= max(a[0], b[0])
        return in_x and min(a[1], b[1]) <= c[1] <= max(a[1], b[1])

    return (
        (d1 == 0 and on(q1, q2, p1))
        or (d2 == 0 and on(q1, q2, p2))
        or (d3 == 0 and on(p1, p2, q1))
        or (d4 == 0 and on(p1, p2, q2))
    )


def _self_intersection(pts: Sequence[Point]) -> tuple[int, int] | None:
    """The first pair of non-adjacent polygon edges that touch or cross, or None."""
    n = len(pts)
    for i in range(n):
        for j in range(i + 1, n):
            if j == i + 1 or (i == 0 and j == n - 1):
                continue
            if _segments_intersect(pts[i], pts[(i + 1) % n], pts[j], pts[(j + 1) % n]):
                return (i, j)
    return None


# --------------------------------------------------------------------------------------------
# A minimal TOML writer (the standard library reads TOML but does not write it)


def _toml_value(v: Any) -> str:
    """A value as TOML (inline tables for dicts)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, Mapping):
        return "{ " + ", ".join(f"{_toml_key(k)} = {_toml_value(x)}" for k, x in v.items()) + " }"
    raise TypeError(f"cannot write {type(v).__name__} as TOML")


def _toml_key(k: str) -> str:
    """A bare key when possible, else a quoted one."""
    if k and all(ch.isalnum() or ch in "_-" for ch in k):
        return k
    return json.dumps(k)


def _dump_toml(d: Mapping[str, Any]) -> str:
    """Write a scenario-shaped dict: plain keys, then tables, then arrays of tables."""
    lines: list[str] = []
    tables: list[tuple[str, Mapping[str, Any]]] = []
    arrays: list[tuple[str, list[Mapping[str, Any]]]] = []
    for k, v in d.items():
        if isinstance(v, Mapping):
            tables.append((k, v))
        elif isinstance(v, list) and v and all(isinstance(x, Mapping) for x in v):
            arrays.append((k, v))
        else:
            lines.append(f"{_toml_key(k)} = {_toml_value(v)}")
    for k, t in tables:
        lines.append("")
        lines.append(f"[{_toml_key(k)}]")
        for kk, vv in t.items():
            if isinstance(vv, list) and vv and all(isinstance(x, Mapping) for x in vv):
                lines.append(f"{_toml_key(kk)} = [")
                lines.extend(f"  {_toml_value(x)}," for x in vv)
                lines.append("]")
            else:
                lines.append(f"{_toml_key(kk)} = {_toml_value(vv)}")
    for k, items in arrays:
        for item in items:
            lines.append("")
            lines.append(f"[[{_toml_key(k)}]]")
            lines.extend(f"{_toml_key(kk)} = {_toml_value(vv)}" for kk, vv in item.items())
    return "\n".join(lines) + "\n"
