"""Type stubs of the native module ``fuzzyavoid._core``."""

from __future__ import annotations

import sys
from collections.abc import Sequence
from typing import Any, Literal, TypedDict, final, overload

import numpy as np
import numpy.typing as npt

if sys.version_info >= (3, 11):
    from typing import Self
else:
    from typing_extensions import Self

__all__ = [
    "Arm",
    "Footprint",
    "Params",
    "Command",
    "Controller",
    "Safety",
    "Governor",
    "Navigator",
    "Simulator",
    "Track",
    "Tracker",
    "NAVIGATION_DEFAULTS",
    "CROWD_DEFAULTS",
    "SCENARIO_TOP_KEYS",
    "SCENARIO_KIND_KEYS",
    "SCENARIO_DEPARTURES",
    "parse_scenario",
    "route_position",
    "__version__",
]

__version__: str
#: NavConfig::DEFAULT: resolution [m], size [m], replan_period [s], lookahead [m],
#: inflation [m] (None: the controller's safe_distance).
NAVIGATION_DEFAULTS: dict[str, float | None]
#: Crowd::new's defaults of ``[crowd]``: radius [m], seed, waypoints, loop.
CROWD_DEFAULTS: dict[str, Any]
#: The scenario format's top-level keys, in the parser's order.
SCENARIO_TOP_KEYS: tuple[str, ...]
#: Obstacle kind -> the keys it takes besides ``name`` and ``kind``.
SCENARIO_KIND_KEYS: dict[str, tuple[str, ...]]
#: The ``[controller.departures]`` switches, in the order of the crate's ``Departures``.
SCENARIO_DEPARTURES: tuple[str, ...]

def parse_scenario(data: dict[str, Any], source: str = "<dict>") -> dict[str, Any]:
    """Parse and check a TOML-shaped scenario dict with the crate's parser; the checked
    scenario as plain values (SI units, radians). ``ValueError((key, problem))`` on the first
    problem (``fuzzyavoid.Scenario.from_dict`` turns it into a ``ScenarioError``)."""

# private aliases (not in the extension, so stubtest skips them)
_ArrayLike = npt.ArrayLike
_FloatArray = npt.NDArray[np.float64]
_Pair = tuple[float, float] | Sequence[float]
_Triple = tuple[float, float, float] | Sequence[float]
_Intervention = Literal["none", "blind", "scaled", "stopped"]

class _Governed(TypedDict):
    """The result of ``Governor.govern`` / ``govern_scan`` (robot frame)."""

    vx: float  # governed forward velocity [m/s]
    vy: float  # governed leftward velocity [m/s]
    omega: float  # governed turn rate [rad/s]
    scale: float  # fraction of the command kept, in [0, 1]
    intervention: _Intervention  # what the governor did
    clearance: float  # footprint's clearance to the nearest point now [m] (inf: no point)

class _Interventions(TypedDict):
    """How often and how much the governor intervened."""

    cycles: int  # commands governed
    intervened: int  # commands changed (blind, scaled or stopped)
    blind: int  # commands slowed for blind directions
    stopped: int  # commands stopped
    reduction: float  # sum of 1 - scale over the changed commands
    min_scale: float  # smallest scale kept (1 when it never intervened)

class _SafetyDict(TypedDict):
    """``Safety.as_dict()``."""

    governor: bool
    window: bool
    braking: bool
    margin: float  # [m]
    a_max: float  # [m/s^2]
    alpha_max: float  # [rad/s^2]
    dt: float  # [s]
    latency: float  # [s]
    sectors: int
    blind_time: float  # [s]
    blind_half_angle: float  # [rad]

@final
class Arm:
    """One moving part: a circle of ``radius`` at ``length`` from the joint ``axis``."""

    def __new__(
        cls,
        side: str,
        axis: _Pair,
        length: float,
        radius: float,
        angle_deg: float | None = None,
        *,
        angle: float | None = None,
    ) -> Self:
        """Side "left"/"right"; axis, length, radius [m]; angle_deg [deg] or angle [rad]."""
    @property
    def side(self) -> str:
        """``"left"`` or ``"right"``."""
    @property
    def axis(self) -> tuple[float, float]:
        """Joint axis (x, y) in the robot frame [m]."""
    @property
    def length(self) -> float:
        """Distance from the axis to the arm circle's centre [m]."""
    @property
    def radius(self) -> float:
        """Arm circle radius [m]."""
    @property
    def angle(self) -> float:
        """Joint angle [rad]."""
    @property
    def angle_deg(self) -> float:
        """Joint angle [deg]."""
    def circle(self) -> tuple[float, float, float]:
        """The arm circle (x, y, r) in the robot frame [m]."""

@final
class Footprint:
    """A multi-circle footprint (robot frame, metres)."""

    @staticmethod
    def circles(circles: Sequence[tuple[float, float, float]]) -> Footprint:
        """A footprint from circles ``[(x, y, r), ...]`` [m]; the first is the body."""
    @staticmethod
    def with_arms(
        body_radius: float,
        arms: Sequence[Arm] | None = None,
        body_center: _Pair | None = None,
    ) -> Footprint:
        """A body circle of ``body_radius`` [m] at ``body_center`` (x, y) [m] plus ``arms``."""
    @overload
    def width(self, phi: float) -> float: ...
    @overload
    def width(self, phi: _ArrayLike) -> _FloatArray: ...
    @overload
    def contour(self, phi: float) -> float: ...
    @overload
    def contour(self, phi: _ArrayLike) -> _FloatArray: ...
    def min_width(self) -> float:
        """Minimum of ``w_R`` over all directions [m]."""
    def max_width(self) -> float:
        """Maximum of ``w_R`` over all directions [m]."""
    def narrowest_direction(self) -> float:
        """``phi_star``, the narrowest travel direction [rad] in [-pi/2, pi/2)."""
    def reach(self) -> float:
        """Largest distance from the robot origin to the footprint [m]."""
    def circle_array(self) -> _FloatArray:
        """The circles as a (K, 3) array of x, y, r [m]."""
    @property
    def arms(self) -> list[Arm]:
        """The arms (empty for a footprint built from circles)."""
    def with_arm_angle(self, index: int, angle: float) -> Footprint:
        """A copy with arm ``index`` at joint angle ``angle`` [rad]."""
    def with_arm_angle_deg(self, index: int, angle_deg: float) -> Footprint:
        """As ``with_arm_angle``, the angle in degrees."""
    def __len__(self) -> int:
        """The number of circles."""

@final
class Params:
    """Controller parameters; radians and SI units."""

    def __new__(
        cls,
        safe_distance: float = 0.2,
        t_threshold: float = 2.0,
        r_threshold: float = 2.0,
        t_eta: float = 0.2,
        r_eta: float = 0.2,
        v_max: float = 0.5,
        omega_max: float = ...,
        rotation: bool = True,
        directions: int = 720,
        mode: str = ...,  # "default"
        *,
        travel_distance: bool | None = None,
        gap_normal: bool | None = None,
        fast_turn: bool | None = None,
        rotation_check: bool | None = None,
        gap_subgoal: bool | None = None,
        target_horizon: bool | None = None,
        commit: bool | None = None,
        close_gaps: bool | None = None,
        dead_band: bool | None = None,
        just_in_time: bool | None = None,
        range_median: bool | None = None,
        evade: bool | None = None,
        turn_saturation: float = ...,
        check_horizon: float = 0.5,
        commit_band: float = 0.02,
        dead_band_angle: float = ...,
    ) -> Self:
        """Distances [m], speeds [m/s], turn rates [rad/s], angles [rad], horizons [s]."""
    @property
    def safe_distance(self) -> float:
        """``d_s`` [m]."""
    @property
    def t_threshold(self) -> float:
        """``t_l_th`` [m]."""
    @property
    def r_threshold(self) -> float:
        """``r_l_th`` [m]."""
    @property
    def t_eta(self) -> float:
        """``t_eta`` (dimensionless)."""
    @property
    def r_eta(self) -> float:
        """``r_eta`` (dimensionless)."""
    @property
    def v_max(self) -> float:
        """Maximum speed [m/s]."""
    @property
    def omega_max(self) -> float:
        """Maximum turn rate [rad/s]."""
    @property
    def rotation(self) -> bool:
        """Rotational control on."""
    @property
    def directions(self) -> int:
        """Number of direction bins N."""
    @property
    def mode(self) -> str:
        """``"default"`` or ``"paper"``."""
    @property
    def departures(self) -> dict[str, bool]:
        """Departure switches in force (all false in paper mode)."""

@final
class Command:
    """The command of one cycle (robot frame)."""

    @property
    def vx(self) -> float:
        """Forward velocity [m/s]."""
    @property
    def vy(self) -> float:
        """Leftward velocity [m/s]."""
    @property
    def omega(self) -> float:
        """Turn rate [rad/s]."""
    @property
    def heading(self) -> float:
        """Travel direction phi_out [rad]."""
    @property
    def speed(self) -> float:
        """Speed v_out [m/s]."""
    @property
    def turn(self) -> float:
        """Rotation phi_ori [rad]."""
    @property
    def gate_open(self) -> bool:
        """Whether the gate was open."""
    @property
    def gaps(self) -> int:
        """Number of movable gaps."""
    @property
    def speed_limit(self) -> float:
        """The braking bound on the speed along the chosen direction [m/s] (inf: none)."""
    @property
    def scale(self) -> float:
        """The fraction of the command the governor kept, in [0, 1]."""
    @property
    def intervention(self) -> _Intervention:
        """What the governor did: "none", "blind", "scaled" or "stopped"."""
    @property
    def clearance(self) -> float:
        """The footprint's clearance to the nearest scan point [m] (inf when not computed)."""
    @property
    def escaping(self) -> bool:
        """Whether D12's escape replaced the translation (a moving body would have been met)."""
    def as_dict(self) -> dict[str, float | bool | int | str]:
        """The fields as a dict (velocities [m/s], [rad/s]; angles [rad]; distances [m])."""

@final
class Safety:
    """The safety stages after the fuzzy command and their settings (SI units, radians)."""

    def __new__(
        cls,
        *,
        governor: bool = True,
        window: bool = True,
        braking: bool = True,
        margin: float = 0.005,
        a_max: float = 0.5,
        alpha_max: float = ...,
        dt: float = 0.1,
        latency: float = 0.0,
        sectors: int = 36,
        blind_time: float = 0.5,
        blind_half_angle: float = ...,
    ) -> Self:
        """margin [m]; a_max [m/s^2]; alpha_max [rad/s^2]; dt, latency, blind_time [s]; rad."""
    @staticmethod
    def off() -> Safety:
        """Every stage off: the fuzzy command as computed."""
    def as_dict(self) -> _SafetyDict:
        """The settings as a dict (same keys and units as the constructor's arguments)."""

class _Detection(TypedDict):
    center: tuple[float, float]
    radius: float
    points: int
    partial: bool
    moved: bool

@final
class Track:
    """One tracked body, odometry frame (SI units)."""

    @property
    def id(self) -> int:
        """Unique for the tracker's life."""
    @property
    def position(self) -> tuple[float, float]:
        """Centre (x, y) [m]."""
    @property
    def velocity(self) -> tuple[float, float]:
        """Velocity (vx, vy) [m/s]."""
    @property
    def speed(self) -> float:
        """Speed [m/s]."""
    @property
    def covariance(self) -> npt.NDArray[np.float64]:
        """Covariance of (x, y, vx, vy), (4, 4) [m^2, m^2/s, m^2/s^2]."""
    @property
    def radius(self) -> float:
        """Half the width seen, smoothed [m]."""
    @property
    def confirmed(self) -> bool:
        """Confirmed by enough hits in a row."""
    @property
    def moving(self) -> bool:
        """Confirmed and moving."""
    @property
    def hits(self) -> int:
        """Hits so far."""
    @property
    def born(self) -> float:
        """Time of the first hit [s]."""
    @property
    def last_seen(self) -> float:
        """Time of the last hit [s]."""
    def predicted(self, dt: float) -> tuple[float, float]:
        """Where the track will be dt [s] on at its present velocity, (x, y) [m]."""
    def mover(self, pose: _Triple) -> tuple[float, float, float, float, float]:
        """(x, y, vx, vy, radius) in the robot frame of a base at pose (a set_movers row)."""

@final
class Tracker:
    """Multi-target tracker: scans and odometry in, tracks out (metres, seconds)."""

    def __new__(
        cls,
        *,
        cluster_break: float = 0.2,
        break_beams: float = 3.0,
        min_points: int = 3,
        max_width: float = 1.0,
        min_width: float = 0.08,
        gate: float = 9.21,
        confirm_hits: int = 3,
        max_missed: float = 0.5,
        accel_std: float = 0.5,
        measurement_std: float = 0.05,
        initial_speed_std: float = 1.0,
        moving_speed: float = 0.3,
        moving_distance: float = 0.3,
        max_tracks: int = 64,
        max_range: float = 8.0,
        grazing_beams: float = 4.0,
        evidence_lag: float = 0.3,
        motion_threshold: float = 0.05,
    ) -> Self:
        """Lengths [m], times [s], speeds [m/s], accel_std [m/s^2]; gate: chi-square, 2 dof."""
    def update(
        self,
        ranges: _ArrayLike,
        angle_min: float,
        angle_increment: float,
        pose: _Triple,
        time: float,
        range_min: float = 0.0,
        range_max: float = ...,
        mount: _Triple | None = None,
    ) -> list[Track]:
        """One scan [m, rad] at time [s] from pose (x, y, yaw) [m, rad] in the odometry frame."""
    @property
    def tracks(self) -> list[Track]:
        """Every track after the last update, oldest first."""
    @property
    def detections(self) -> list[_Detection]:
        """The last update's measurements (center [m], radius [m], points, partial, moved)."""
    def reset(self) -> None:
        """Forget every track (ids go on)."""

@final
class Governor:
    """The last-line safety governor around any command (SI units, radians; robot frame)."""

    def __new__(
        cls,
        footprint: Footprint,
        *,
        safe_distance: float = 0.2,
        margin: float = 0.005,
        a_max: float = 0.5,
        alpha_max: float = ...,
        dt: float = 0.1,
        latency: float = 0.0,
        sectors: int = 36,
        blind_time: float = 0.5,
        blind_half_angle: float = ...,
    ) -> Self:
        """Keeps safe_distance / 2 + margin [m]; other arguments as ``Safety``'s (SI units, rad)."""
    def govern(
        self,
        points: _ArrayLike,
        command: _Triple,
        velocity: _Triple | None = None,
    ) -> _Governed:
        """Govern command (vx, vy, omega) [m/s, rad/s] against (M, 2) points [m] from velocity."""
    def govern_scan(
        self,
        ranges: _ArrayLike,
        angle_min: float,
        angle_increment: float,
        command: _Triple,
        velocity: _Triple | None = None,
        range_min: float = 0.0,
        range_max: float = ...,
        mount: _Triple | None = None,
    ) -> _Governed:
        """Govern command against a LaserScan-style scan (ranges [m], angles [rad], REP 117)."""
    def interventions(self) -> _Interventions:
        """How often and how much it intervened since it was made or reset."""
    def set_movers(self, movers: _ArrayLike) -> None:
        """(M, 5) x, y [m], vx, vy [m/s], radius [m], robot frame: kept clear of, ahead."""
    def reset(self) -> None:
        """Forget blind times, the last command and the statistics."""

@final
class Controller:
    """The reactive controller."""

    def __new__(
        cls,
        footprint: Footprint,
        params: Params | None = None,
        safety: Safety | None = None,
    ) -> Self:
        """``params`` None: ``Params()``; ``safety`` None: ``Safety()`` (all stages on)."""
    def safety(self) -> Safety:
        """The safety stages in force."""
    def interventions(self) -> _Interventions:
        """How often and how much the governor intervened since the controller was made."""
    def step(
        self,
        points: _ArrayLike,
        goal: _Pair,
        full_circle: bool = True,
        velocity: _Triple | None = None,
    ) -> Command:
        """One cycle: points (M, 2) and goal (x, y) [m]; velocity (vx, vy, omega) [m/s, rad/s]."""
    def step_scan(
        self,
        ranges: _ArrayLike,
        angle_min: float,
        angle_increment: float,
        goal: _Pair,
        range_min: float = 0.0,
        range_max: float = ...,
        mount: _Triple | None = None,
        velocity: _Triple | None = None,
    ) -> Command:
        """One cycle on a LaserScan-style scan (ranges [m], angles [rad], REP 117 NaN/inf)."""
    def explain(
        self,
        points: _ArrayLike,
        goal: _Pair,
        full_circle: bool = True,
        velocity: _Triple | None = None,
    ) -> dict[str, Any]:
        """One ``step`` plus its membership functions, "command" and "safety" (SI units)."""
    def reset(self) -> None:
        """Forget the default mode's memory of past cycles."""
    def set_movers(self, movers: _ArrayLike) -> None:
        """(M, 5) x, y [m], vx, vy [m/s], radius [m] (robot frame) for the safety governor."""
    def step_many(
        self,
        points: Sequence[_ArrayLike],
        goals: Sequence[Sequence[float]],
        full_circle: bool = True,
    ) -> list[Command]:
        """Many cycles in one call (points [m], goals (x, y) [m]), GIL released."""
    def memberships(self) -> dict[str, _FloatArray]:
        """The membership functions of the last cycle on the grid ``phi`` [rad]."""
    def movable_gaps(self) -> list[dict[str, Any]]:
        """The movable gaps of the last cycle (a, b, center [m]; width [m]; direction [rad])."""
    def set_footprint(self, footprint: Footprint) -> None:
        """Replace the footprint."""
    def set_arm_angle(self, index: int, angle: float) -> None:
        """Move arm ``index`` to joint angle ``angle`` [rad]."""
    def set_arm_angle_deg(self, index: int, angle_deg: float) -> None:
        """As ``set_arm_angle``, the angle in degrees."""
    def set_rules_safe_distance(self, safe_distance: float | None) -> None:
        """Have the fuzzy rules keep ``safe_distance`` [m] (at most the configured ``d_s``;
        ``None``: the configured one) while the safety layer keeps the configured one."""
    @property
    def rules_safe_distance(self) -> float:
        """The safe distance [m] the fuzzy rules keep."""
    @property
    def footprint(self) -> Footprint:
        """The footprint in use."""
    @property
    def params(self) -> Params:
        """The parameters."""
    @property
    def phi(self) -> _FloatArray:
        """The direction grid phi_k [rad]."""
    def footprint_tables(self) -> dict[str, Any]:
        """Grid values: w_min, w_max, contour_max, contour, width [m]; phi_star [rad]."""

@final
class Navigator:
    """The navigation layer around a controller (map, plan, carrot, recovery), for use
    without the simulator: scan, pose (odometry) and goal in, command out."""

    def __new__(
        cls,
        footprint: Footprint,
        params: Params | None = None,
        safety: Safety | None = None,
        navigation: dict[str, float | bool | None] | None = None,
    ) -> Self:
        """navigation: the ``[navigation]`` keys (resolution [m], size [m], replan_period [s],
        lookahead [m], inflation [m], recovery); None: the defaults."""
    def step(
        self,
        ranges: npt.ArrayLike,
        angle_min: float,
        angle_increment: float,
        pose: _Triple,
        goal: _Pair,
        time: float,
        range_min: float = 0.0,
        range_max: float = ...,
        mount: _Triple | None = None,
        velocity: _Triple | None = None,
    ) -> Command:
        """One cycle: the scan [m, rad] taken at ``pose`` (x [m], y [m], yaw [rad], odometry
        frame) at ``time`` [s]; ``goal`` (x, y) [m] in the odometry frame; ``velocity`` the
        base's (vx [m/s], vy [m/s], omega [rad/s]) in the robot frame. The command is in the
        robot frame."""
    def set_movers(self, movers: _ArrayLike) -> None:
        """(M, 5) x, y [m], vx, vy [m/s], radius [m] (robot frame) for the safety governor;
        the map leaves out their returns."""
    def path(self) -> _FloatArray:
        """The current path, odometry frame [m], shape (N, 2)."""
    @property
    def carrot(self) -> tuple[float, float] | None:
        """The point steered to in the last cycle, odometry frame [m]."""
    @property
    def state(self) -> str:
        """ "following", "backing_off", "unreachable" or "stuck"."""
    @property
    def recoveries(self) -> int:
        """Recoveries so far."""
    @property
    def rules_safe_distance(self) -> float:
        """The ``d_s`` [m] the controller's fuzzy rules keep now: the configured one, or
        ``squeeze * d_s`` after every other recovery until the robot has left the place."""
    def set_arm_angle(self, index: int, angle: float) -> None:
        """Move arm ``index`` to ``angle`` [rad]: the controller and the map's costs follow."""
    @property
    def footprint(self) -> Footprint:
        """The footprint in use."""
    def grid(self) -> dict[str, Any]:
        """The map: ``states`` (int8 (n, n); -1 unknown, 0 free, 100 occupied), ``origin``
        [m], ``resolution`` [m]."""
    def reset(self) -> None:
        """Forget the map, the plan, the recoveries and the controller's state."""

@final
class Simulator:
    """One episode of the 2D kinematic simulator (see ``fuzzyavoid.sim``)."""

    def __new__(
        cls,
        footprint: Footprint,
        params: Params,
        obstacles: list[dict[str, Any]],
        start: _Triple,
        goal: _Pair,
        *,
        goal_tolerance: float = 0.1,
        max_time: float = 120.0,
        dt: float = 0.1,
        a_max: float = 0.5,
        alpha_max: float = ...,
        beams: int = 1440,
        fov: float = ...,
        range_max: float = 4.0,
        noise_std: float = 0.0,
        seed: int = 0,
        stuck_window: float = 10.0,
        stuck_distance: float = 0.05,
        dropout: float = 0.0,
        blackout: _Pair | None = None,
        safety: Safety | None = None,
        navigation: dict[str, float | bool | None] | None = None,
        waypoints: Sequence[_Pair] | None = None,
        predict: bool = False,
        crowd: dict[str, Any] | None = None,
    ) -> Self:
        """start (x, y [m], yaw [rad]); dropout in [0, 1); blackout (t_start, t_end) [s];
        navigation: None (off) or a dict of resolution [m], size [m], replan_period [s],
        lookahead [m], inflation [m] (None: the controller's safe_distance), recovery (bool);
        waypoints: points [m] to pass in order (within goal_tolerance) before the goal;
        predict: a tracker on the scans, the governor keeping clear of its moving tracks;
        crowd: None or a ``[crowd]`` dict (count, area, speed, radius, seed, waypoints, loop),
        social walkers spawned among the obstacles."""
    def run(self) -> dict[str, Any]:
        """Run the episode to its end (GIL released); the result dict (SI units)."""
    def step(self) -> str:
        """One control cycle; the outcome ("running" while the episode goes on)."""
    def result(self) -> dict[str, Any]:
        """The result so far (same keys as ``run``)."""
    @property
    def pose(self) -> tuple[float, float, float]:
        """Robot pose (x [m], y [m], yaw [rad]) in the world frame."""
    @property
    def time(self) -> float:
        """Simulated time [s]."""
    @property
    def outcome(self) -> str:
        """The outcome: "running", "reached", "collided", "stuck", "timeout" or
        "unreachable"."""
    @property
    def last_command(self) -> Command:
        """The command of the last cycle."""
    def scan(self) -> _FloatArray:
        """Ranges of the last scan [m] (NaN: dropped beam; inf: no return)."""
    def scan_angles(self) -> _FloatArray:
        """Beam angles of the scan in the robot frame [rad]."""
    @property
    def waypoints_passed(self) -> int:
        """How many of the waypoints have been passed."""
    @property
    def navigation_state(self) -> str | None:
        """ "following", "backing_off", "unreachable" or "stuck"; None with navigation off."""
    def navigation_path(self) -> _FloatArray | None:
        """The navigator's path, world frame [m], shape (N, 2); None with navigation off."""
    @property
    def navigation_carrot(self) -> tuple[float, float] | None:
        """The goal handed to the controller in the last cycle, world frame [m]; None with
        navigation off or before the first cycle."""
    def navigation_grid(self) -> dict[str, Any] | None:
        """The navigator's map: ``states`` (int8 (n, n), row = y, column = x; -1 unknown,
        0 free, 100 occupied), ``origin`` (lower corner [m]) and ``resolution`` [m]; None with
        navigation off."""
    def walkers(self) -> dict[str, tuple[float, float]]:
        """The social walkers where they are now: name -> (x, y) [m]."""
    def memberships(self) -> dict[str, Any]:
        """The membership functions of the last cycle."""

def route_position(
    waypoints: Sequence[_Pair], speed: float, looped: bool, t: float
) -> tuple[float, float]:
    """Where a walker on waypoints [m] at speed [m/s] is at time t [s] (round again if looped)."""
