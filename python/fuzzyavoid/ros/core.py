"""The logic of the ROS nodes without ROS: latest scan, odometry and goal in, command out.

Both nodes (:mod:`.node1` for ROS 1, :mod:`.node2` for ROS 2) feed their messages into an
:class:`AvoidCore` and publish what :meth:`AvoidCore.command` returns on every timer tick. The
core decides when the robot must stand still (no goal, no or stale scan, no or stale
odometry, goal reached) and otherwise runs one controller cycle. Times are plain floats in
seconds from the node's clock; messages are duck-typed (see :mod:`.convert`).
"""

from __future__ import annotations

import math
import threading
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._core import Arm, Command, Controller, Footprint, Navigator, Params, Tracker
from .convert import (
    footprint_outline,
    goal_in_robot_frame,
    goal_xy,
    odom_pose,
    odom_velocity,
    scan_kwargs,
)

__all__ = [
    "ARM_ROBOT_45",
    "ARMS_45",
    "AvoidCore",
    "CoreConfig",
    "parse_arms",
    "parse_footprint",
    "parse_planner",
    "parse_predict",
]

#: Default footprint: the paper's arm robot with both arms at 45 deg, as (x, y, r) circles.
ARM_ROBOT_45: tuple[tuple[float, float, float], ...] = (
    (0.0, 0.0, 0.35),
    (0.25 * math.cos(math.pi / 4), 0.25 + 0.25 * math.sin(math.pi / 4), 0.25),
    (0.25 * math.cos(math.pi / 4), -0.25 - 0.25 * math.sin(math.pi / 4), 0.25),
)


#: The same robot as a body and two arms: ``(axis_x, axis_y, length, radius, angle_deg)`` per
#: arm (a left arm where ``axis_y >= 0``), with the body radius 0.35 m.
ARMS_45: tuple[tuple[float, float, float, float, float], ...] = (
    (0.0, 0.25, 0.25, 0.25, 45.0),
    (0.0, -0.25, 0.25, 0.25, 45.0),
)


def parse_arms(value: Any) -> list[tuple[float, float, float, float, float]]:
    """Read arms from a parameter: flat ``[axis_x, axis_y, length, radius, angle_deg, ...]``
    (5 numbers an arm; ROS 2 parameters hold no nested lists) or ``[[...], ...]``; empty: none.

    Raises:
        ValueError: for a length that is not a multiple of 5, or an arm not five numbers.
    """
    items = list(value)
    if items and all(isinstance(v, (int, float)) for v in items):
        if len(items) % 5:
            raise ValueError(
                f"arms: a flat list needs 5 numbers per arm (axis_x, axis_y, length, radius, "
                f"angle_deg), got {len(items)} numbers"
            )
        items = [items[i : i + 5] for i in range(0, len(items), 5)]
    arms = []
    for a in items:
        a = list(a)
        if len(a) != 5 or not all(isinstance(v, (int, float)) for v in a):
            raise ValueError(
                f"arms: each arm is [axis_x, axis_y, length, radius, angle_deg], got {a!r}"
            )
        arms.append(tuple(float(v) for v in a))
    return arms  # type: ignore[return-value]


def parse_footprint(value: Any) -> list[tuple[float, float, float]]:
    """Read footprint circles from a parameter: ``[[x, y, r], ...]`` or flat ``[x, y, r, ...]``.

    ROS 2 parameters cannot hold nested lists, hence the flat form.

    Raises:
        ValueError: for an empty list, a flat list whose length is not a multiple of 3, or a
            circle that is not three numbers.
    """
    items = list(value)
    if not items:
        raise ValueError("footprint: at least one circle (x, y, r) is needed")
    if all(isinstance(v, (int, float)) for v in items):
        if len(items) % 3:
            raise ValueError(
                f"footprint: a flat list needs 3 numbers per circle, got {len(items)} numbers"
            )
        items = [items[i : i + 3] for i in range(0, len(items), 3)]
    circles = []
    for c in items:
        c = list(c)
        if len(c) != 3:
            raise ValueError(f"footprint: each circle is [x, y, r], got {c!r}")
        circles.append((float(c[0]), float(c[1]), float(c[2])))
    return circles


def parse_planner(value: Any) -> str | None:
    """Read the ``planner`` parameter: ``""`` (not given: the mode's), ``"grid"`` or ``"none"``.

    Raises:
        ValueError: for another value, naming the parameter.
    """
    text = str(value)
    if text == "":
        return None
    if text not in ("grid", "none"):
        raise ValueError(f'planner must be "grid" or "none", got {text!r}')
    return text


def parse_predict(value: Any) -> bool | None:
    """Read the ``predict`` parameter: ``""`` or ``None`` (not given: the mode's, on in the
    default mode), a boolean, or ``"true"`` / ``"false"``.

    Raises:
        ValueError: for another value, naming the parameter.
    """
    if value is None or isinstance(value, bool):
        return value
    text = str(value).strip().lower()
    if text == "":
        return None
    if text not in ("true", "false"):
        raise ValueError(f'predict must be true, false or "" (the mode\'s), got {value!r}')
    return text == "true"


@dataclass
class CoreConfig:
    """Settings of the nodes (ROS parameter names in brackets).

    Attributes:
        footprint: circles ``(x, y, r)`` in the robot frame (``footprint``), or ``None``: a
            body of ``body_radius`` at the origin with ``arms`` (the default: the paper's arm
            robot at 45/45 deg).
        body_radius: the body circle's radius [m] when ``footprint`` is ``None``
            (``body_radius``).
        arms: ``(axis_x, axis_y, length, radius, angle_deg)`` per arm when ``footprint`` is
            ``None`` (``arms``, flat); a left arm where ``axis_y >= 0``.
        arm_joints: the ``sensor_msgs/JointState`` name of each arm's joint, in order; its
            position [rad] sets the arm's angle at run time (``arm_joints``).
        mode: controller mode, ``"default"`` or ``"paper"`` (``mode``).
        v_max, omega_max, safe_distance, rotation: controller parameters (same names).
        scan_timeout: a scan older than this (s) stops the robot (``scan_timeout``).
        odom_timeout: odometry older than this (s) stops the robot (``odom_timeout``).
        goal_tolerance: within this distance (m) of the goal the robot stops
            (``goal_tolerance``).
        laser_mount: laser pose ``(x, y, yaw)`` in the robot frame (``laser_mount``).
        planner: ``"grid"`` (a map from the scans, a path planned on it, the controller steered
            to a carrot on the path: ``fuzzyavoid.Navigator``), ``"none"`` (the controller
            alone, steered to the goal), or ``None``: the mode's, ``"grid"`` in the default
            mode and ``"none"`` in the paper mode (``planner``).
        base_frame: the robot frame the footprint polygon is stamped with (``base_frame``).
        predict: a tracker on the scans, its moving tracks handed to the controller's safety
            governor and D12 (``fuzzyavoid.Tracker``, ``Controller.set_movers``), or ``None``:
            the mode's, on in the default mode and off in the paper mode (``predict``).
    """

    footprint: Sequence[tuple[float, float, float]] | None = None
    body_radius: float = 0.35
    arms: Sequence[tuple[float, float, float, float, float]] = ARMS_45
    arm_joints: Sequence[str] = ("left_arm_joint", "right_arm_joint")
    mode: str = "default"
    v_max: float = 0.5
    omega_max: float = math.radians(60.0)
    safe_distance: float = 0.2
    rotation: bool = True
    scan_timeout: float = 0.5
    odom_timeout: float = 0.5
    goal_tolerance: float = 0.1
    laser_mount: tuple[float, float, float] = (0.0, 0.0, 0.0)
    planner: str | None = None
    base_frame: str = "base_link"
    predict: bool | None = None

    def make_footprint(self) -> Footprint:
        """The footprint: the circles of ``footprint``, else the body with its arms."""
        if self.footprint is not None:
            return Footprint.circles([tuple(c) for c in self.footprint])
        return Footprint.with_arms(
            self.body_radius,
            [
                Arm("left" if ay >= 0 else "right", (ax, ay), length, r, angle_deg=deg)
                for ax, ay, length, r, deg in self.arms
            ],
        )

    def planner_in_use(self) -> str:
        """The planner that runs: the one given, else the mode's."""
        if self.planner is not None:
            return self.planner
        return "grid" if self.mode == "default" else "none"

    def predicts(self) -> bool:
        """Whether the tracker runs: the choice given, else the mode's."""
        return self.mode == "default" if self.predict is None else bool(self.predict)

    def params(self) -> Params:
        """The controller parameters of this configuration."""
        return Params(
            safe_distance=self.safe_distance,
            v_max=self.v_max,
            omega_max=self.omega_max,
            rotation=self.rotation,
            mode=self.mode,
        )


class AvoidCore:
    """Latest messages and the controller; thread-safe (ROS callbacks run on other threads)."""

    def __init__(self, config: CoreConfig | None = None) -> None:
        self.config = config if config is not None else CoreConfig()
        if self.config.scan_timeout <= 0 or self.config.odom_timeout <= 0:
            raise ValueError("scan_timeout and odom_timeout must be > 0")
        if self.config.planner is not None:
            parse_planner(self.config.planner)
        footprint = self.config.make_footprint()
        self.controller = Controller(footprint, self.config.params())
        self.navigator: Navigator | None = None
        if self.config.planner_in_use() == "grid":
            self.navigator = Navigator(footprint, self.config.params())
        #: The footprint's outline, robot frame [m] (``footprint_outline``), as the arms are.
        self.outline = footprint_outline(footprint.circle_array().tolist())
        n_arms = len(footprint.arms)
        if n_arms and len(self.config.arm_joints) != n_arms:
            raise ValueError(
                f"arm_joints: one joint name per arm ({n_arms}), got {len(self.config.arm_joints)}"
            )
        self._lock = threading.Lock()
        self._scan: dict[str, Any] | None = None
        self._scan_time = -math.inf
        self._pose: tuple[float, float, float] | None = None
        self._velocity: tuple[float, float, float] | None = None
        self._odom_time = -math.inf
        self._odom_frame = ""
        self._goal: tuple[float, float] | None = None
        #: The tracker of ``predict`` (None when off), and the time of the last scan it read.
        self.tracker: Tracker | None = Tracker() if self.config.predicts() else None
        self._tracked_time = -math.inf
        #: The moving tracks last handed to the controller, robot frame: (M, 5) x, y [m],
        #: vx, vy [m/s], radius [m].
        self.movers = np.zeros((0, 5))

    def on_scan(self, msg: Any, now: float) -> None:
        """Store a ``LaserScan`` received at time ``now``."""
        kwargs = scan_kwargs(msg, self.config.laser_mount)
        with self._lock:
            self._scan = kwargs
            self._scan_time = float(now)

    def on_odom(self, msg: Any, now: float) -> None:
        """Store an ``Odometry`` received at time ``now`` (its pose, and its twist as the base's
        present velocity for the safety layer)."""
        pose = odom_pose(msg)
        velocity = odom_velocity(msg)
        frame = _frame_id(msg)
        with self._lock:
            self._pose = pose
            self._velocity = velocity
            self._odom_time = float(now)
            self._odom_frame = frame

    def on_goal(self, msg: Any) -> str | None:
        """Store a goal (``PoseStamped``/``PointStamped``/``Pose``/``Point``, odometry frame).

        Returns ``None`` when the goal was taken, else why it was refused (a frame other than
        the odometry's: the nodes do no tf lookup).
        """
        xy = goal_xy(msg)
        frame = _frame_id(msg)
        with self._lock:
            odom_frame = self._odom_frame
            if frame and odom_frame and frame.lstrip("/") != odom_frame.lstrip("/"):
                return (
                    f"goal ignored: frame {frame!r} is not the odometry frame {odom_frame!r} "
                    "(send goals in the odometry frame)"
                )
            self._goal = xy
        return None

    def on_joint_states(self, msg: Any) -> str | None:
        """Move the arms to a ``sensor_msgs/JointState``: each arm whose joint
        (``arm_joints``) the message names takes its ``position`` [rad]; the others stay (a
        message may name a few joints). Returns ``None``, or why it was refused (a footprint
        without arms, a position that is not finite or that the controller or the map refuses;
        nothing changed then)."""
        names = list(getattr(msg, "name", []))
        positions = list(getattr(msg, "position", []))
        with self._lock:
            arms = self.controller.footprint.arms
            if not arms:
                return "joint states ignored: the footprint has no arms (footprint is set)"
            updates = []
            for i, joint in enumerate(self.config.arm_joints):
                if joint in names and names.index(joint) < len(positions):
                    angle = float(positions[names.index(joint)])
                    if not math.isfinite(angle):
                        return f"joint states ignored: {joint} position is {angle}"
                    updates.append((i, angle))
            old = [a.angle for a in arms]
            try:
                for i, angle in updates:
                    self.controller.set_arm_angle(i, angle)
                    if self.navigator is not None:
                        self.navigator.set_arm_angle(i, angle)
            except ValueError as exc:
                for i, angle in enumerate(old):
                    self.controller.set_arm_angle(i, angle)
                    if self.navigator is not None:
                        self.navigator.set_arm_angle(i, angle)
                return f"joint states ignored: {exc}"
            if updates:
                self.outline = footprint_outline(self.controller.footprint.circle_array().tolist())
        return None

    def clear_goal(self) -> None:
        """Forget the goal (the robot stands still until a new one arrives)."""
        with self._lock:
            self._goal = None

    @property
    def goal(self) -> tuple[float, float] | None:
        """The current goal in the odometry frame, or ``None``."""
        with self._lock:
            return self._goal

    def command(self, now: float) -> tuple[Command | None, str]:
        """One control cycle at time ``now``: ``(command, "ok")`` or ``(None, reason)``.

        ``None`` means "publish a zero twist"; ``reason`` is one of ``"no goal"``,
        ``"no odometry"``, ``"stale odometry"``, ``"no scan"``, ``"stale scan"``,
        ``"goal reached"``, and with the planner ``"navigation unreachable"`` (the map closes
        the goal off) and ``"navigation stuck"`` (recovery did not help), both until a new
        goal.
        """
        cfg = self.config
        with self._lock:
            if self._goal is None:
                return None, "no goal"
            if self._pose is None:
                return None, "no odometry"
            if now - self._odom_time > cfg.odom_timeout:
                return None, "stale odometry"
            if self._scan is None:
                return None, "no scan"
            if now - self._scan_time > cfg.scan_timeout:
                return None, "stale scan"
            goal = goal_in_robot_frame(self._pose, self._goal)
            if self.tracker is not None and self._scan_time > self._tracked_time:
                self._track()
            if math.hypot(goal[0], goal[1]) <= cfg.goal_tolerance:
                return None, "goal reached"
            if self.navigator is None:
                cmd = self.controller.step_scan(goal=goal, velocity=self._velocity, **self._scan)
                return cmd, "ok"
            cmd = self.navigator.step(
                pose=self._pose, goal=self._goal, time=now, velocity=self._velocity, **self._scan
            )
            state = self.navigator.state
        if state in ("unreachable", "stuck"):
            # the map closes the goal off, or recovery did not help: stand still until a new goal
            return None, f"navigation {state}"
        return cmd, "ok"

    def _track(self) -> None:
        """Read the newest scan into the tracker (odometry pose, the scan's time) and hand
        its moving tracks, in the robot frame, to the controller (called with the lock)."""
        assert self.tracker is not None and self._scan is not None and self._pose is not None
        self._tracked_time = self._scan_time
        try:
            tracks = self.tracker.update(pose=self._pose, time=self._scan_time, **self._scan)
        except ValueError:
            # a scan time that went back (a clock reset): start over
            self.tracker.reset()
            return
        movers = [t.mover(self._pose) for t in tracks if t.moving]
        self.movers = np.asarray(movers, dtype=np.float64).reshape(-1, 5)
        target = self.navigator if self.navigator is not None else self.controller
        target.set_movers(self.movers)

    def path(self) -> np.ndarray:
        """The planned path, odometry frame [m], shape (N, 2); empty without the planner or
        before the first plan."""
        with self._lock:
            if self.navigator is None:
                return np.zeros((0, 2))
            return self.navigator.path()

    @property
    def odom_frame(self) -> str:
        """The odometry's ``header.frame_id`` (``""`` before the first odometry)."""
        with self._lock:
            return self._odom_frame


def _frame_id(msg: Any) -> str:
    header = getattr(msg, "header", None)
    return str(getattr(header, "frame_id", "") or "") if header is not None else ""
