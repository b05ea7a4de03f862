"""Conversions between ROS messages and the controller, shared by the ROS 1 and ROS 2 nodes.

Every function takes duck-typed messages: any object with the attributes of the ROS message
(``msg.ranges``, ``msg.pose.pose.position.x`` ...) will do, so the functions run and are tested
without ROS. Nothing here imports ``rospy`` or ``rclpy``.

Frames (REP-103 / REP-105):

* ``sensor_msgs/LaserScan``: beam ``k`` at ``angle_min + k * angle_increment`` in the laser
  frame, counter-clockwise; NaN, +-inf and ranges outside ``[range_min, range_max]`` are no
  return. The laser frame sits at ``mount = (x, y, yaw)`` in the robot frame (``base_link``),
  given as a parameter (the nodes do not look it up in tf).
* ``nav_msgs/Odometry``: the pose of the robot (``child_frame_id``, normally ``base_link``) in the
  ``odom`` frame; yaw is read from the orientation quaternion.
* The goal (``geometry_msgs/PoseStamped``, ``PointStamped``, ``Pose`` or ``Point``) is a position
  in the same ``odom`` frame; only its x and y are used.
* ``geometry_msgs/Twist`` on ``cmd_vel`` is in the robot frame: ``linear.x`` forward,
  ``linear.y`` left, ``angular.z`` counter-clockwise (rad/s).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

__all__ = [
    "duplicate_last_beam",
    "fill_path",
    "fill_polygon",
    "footprint_outline",
    "goal_in_robot_frame",
    "goal_xy",
    "odom_pose",
    "scan_kwargs",
    "odom_velocity",
    "twist_fields",
    "fill_twist",
    "yaw_from_quaternion",
]

_TWO_PI = 2.0 * math.pi


def duplicate_last_beam(n_beams: int, angle_increment: float, tol: float = 1e-6) -> bool:
    """True when the last beam of a scan points where the first one does (a closed circle).

    A scan whose ``n`` beams are spread over ``[angle_min, angle_min + 2 pi]`` *inclusive*
    (``(n - 1) * angle_increment == 2 pi``, as IR-SIM and some lidar drivers write a full-circle
    scan) measures the direction ``angle_min`` twice. The controller expects each direction once
    (a full circle is ``n * angle_increment == 2 pi``), so the last beam should be dropped.
    """
    if n_beams < 2 or not math.isfinite(angle_increment):
        return False
    return abs(abs((n_beams - 1) * angle_increment) - _TWO_PI) <= tol


def scan_kwargs(
    msg: Any, mount: Sequence[float] | None = None, *, drop_duplicate: bool = True
) -> dict[str, Any]:
    """Turn a ``sensor_msgs/LaserScan``-like message into keyword arguments of ``step_scan``.

    Returns ``{"ranges", "angle_min", "angle_increment", "range_min", "range_max"}`` and, when
    ``mount`` is given, ``"mount"``: call ``ctrl.step_scan(goal=goal, **scan_kwargs(msg))``.
    ``ranges`` is a float64 array (ROS ``float32[]`` lists and arrays are converted). With
    ``drop_duplicate`` the last beam is left out when it repeats the first direction
    (:func:`duplicate_last_beam`).

    Raises:
        ValueError: for a non-finite ``angle_min`` / ``angle_increment`` or a zero increment.
    """
    ranges = np.asarray(msg.ranges, dtype=np.float64).reshape(-1)
    angle_min = float(msg.angle_min)
    angle_increment = float(msg.angle_increment)
    if not (math.isfinite(angle_min) and math.isfinite(angle_increment)):
        raise ValueError(
            f"scan angle_min / angle_increment must be finite, got {angle_min}, {angle_increment}"
        )
    if angle_increment == 0.0 and ranges.shape[0] > 1:
        raise ValueError("scan angle_increment must not be 0 for more than one beam")
    if drop_duplicate and duplicate_last_beam(ranges.shape[0], angle_increment):
        ranges = ranges[:-1]
    out: dict[str, Any] = {
        "ranges": ranges,
        "angle_min": angle_min,
        "angle_increment": angle_increment,
        "range_min": float(msg.range_min),
        "range_max": float(msg.range_max),
    }
    if mount is not None:
        x, y, yaw = (float(v) for v in mount)
        out["mount"] = (x, y, yaw)
    return out


def yaw_from_quaternion(q: Any) -> float:
    """Yaw (rotation about z, radians in [-pi, pi]) of a ``geometry_msgs/Quaternion``-like object.

    The quaternion need not be normalised; an all-zero one gives 0.
    """
    x, y, z, w = float(q.x), float(q.y), float(q.z), float(q.w)
    return math.atan2(2.0 * (w * z + x * y), w * w + x * x - y * y - z * z)


def _unwrap(msg: Any, done: Any, steps: Sequence[str], what: str) -> Any:
    """Follow the attributes in ``steps`` (first one present wins) until ``done(obj)`` holds."""
    obj = msg
    for _ in range(4):
        if done(obj):
            return obj
        for attr in steps:
            if hasattr(obj, attr):
                obj = getattr(obj, attr)
                break
        else:
            break
    raise TypeError(f"{what}: cannot read a position from a {type(msg).__name__}")


def odom_pose(msg: Any) -> tuple[float, float, float]:
    """``(x, y, yaw)`` of the robot in the odometry frame, from a ``nav_msgs/Odometry``-like msg.

    Also accepts a ``PoseStamped``, ``PoseWithCovariance`` or ``Pose``.
    """
    pose = _unwrap(msg, lambda o: hasattr(o, "position"), ("pose",), "odometry")
    p = pose.position
    return float(p.x), float(p.y), yaw_from_quaternion(pose.orientation)


def odom_velocity(msg: Any) -> tuple[float, float, float] | None:
    """The base's velocity ``(vx, vy, omega)`` (robot frame, m/s and rad/s) from the twist of a
    ``nav_msgs/Odometry``-like msg (``twist.twist``, in its ``child_frame_id``, the base frame);
    ``None`` when the message has no twist or a non-finite one (a ``PoseStamped``): the
    controller then takes its last command for the present velocity."""
    tw = getattr(getattr(msg, "twist", None), "twist", None)
    lin, ang = getattr(tw, "linear", None), getattr(tw, "angular", None)
    if lin is None or ang is None:
        return None
    try:
        v = (float(lin.x), float(lin.y), float(ang.z))
    except (AttributeError, TypeError, ValueError):
        return None
    return v if all(math.isfinite(x) for x in v) else None


def goal_xy(msg: Any) -> tuple[float, float]:
    """The goal ``(x, y)`` from a ``PoseStamped``, ``PointStamped``, ``Pose`` or ``Point``.

    Raises:
        TypeError: for an object that holds no position.
        ValueError: for a non-finite goal.
    """
    point = _unwrap(
        msg,
        lambda o: hasattr(o, "x") and hasattr(o, "y"),
        ("position", "pose", "point"),
        "goal",
    )
    x, y = float(point.x), float(point.y)
    if not (math.isfinite(x) and math.isfinite(y)):
        raise ValueError(f"goal must be finite, got ({x}, {y})")
    return x, y


def goal_in_robot_frame(pose: Sequence[float], goal: Sequence[float]) -> tuple[float, float]:
    """Express a world-frame (odometry-frame) goal ``(x, y)`` in the frame of the robot at ``pose``.

    ``pose = (x, y, yaw)``; the result is ``R(-yaw) (goal - position)``: x forward, y left.
    """
    x, y, yaw = (float(v) for v in pose)
    dx, dy = float(goal[0]) - x, float(goal[1]) - y
    c, s = math.cos(yaw), math.sin(yaw)
    return c * dx + s * dy, -s * dx + c * dy


def twist_fields(cmd: Any | None) -> dict[str, float]:
    """``{"linear_x", "linear_y", "angular_z"}`` of a command (all zero for ``None``).

    ``cmd`` is a :class:`fuzzyavoid.Command` or anything with ``vx``, ``vy``, ``omega``; a
    non-finite field gives an all-zero twist (stop rather than send garbage).
    """
    if cmd is None:
        return {"linear_x": 0.0, "linear_y": 0.0, "angular_z": 0.0}
    vx, vy, wz = float(cmd.vx), float(cmd.vy), float(cmd.omega)
    if not (math.isfinite(vx) and math.isfinite(vy) and math.isfinite(wz)):
        return {"linear_x": 0.0, "linear_y": 0.0, "angular_z": 0.0}
    return {"linear_x": vx, "linear_y": vy, "angular_z": wz}


def fill_twist(twist: Any, cmd: Any | None) -> Any:
    """Write a command into a ``geometry_msgs/Twist``-like object (in place) and return it.

    Sets ``linear.x``, ``linear.y``, ``angular.z`` from :func:`twist_fields` and zeroes
    ``linear.z``, ``angular.x``, ``angular.y``.
    """
    f = twist_fields(cmd)
    twist.linear.x = f["linear_x"]
    twist.linear.y = f["linear_y"]
    twist.linear.z = 0.0
    twist.angular.x = 0.0
    twist.angular.y = 0.0
    twist.angular.z = f["angular_z"]
    return twist


def footprint_outline(
    circles: Sequence[Sequence[float]], per_circle: int = 16
) -> list[tuple[float, float]]:
    """The footprint's outline for a ``geometry_msgs/PolygonStamped`` (robot frame [m]): the
    convex hull, counter-clockwise, of ``per_circle`` points on each circle ``(x, y, r)``
    (the polygon through them reaches at least ``r cos(pi / per_circle)`` from each centre,
    and contains every circle's points; a footprint with arms is drawn with the room between
    the arms filled, as a costmap's footprint polygon is)."""
    pts = sorted(
        {
            (
                float(x) + float(r) * math.cos(2 * math.pi * k / per_circle),
                float(y) + float(r) * math.sin(2 * math.pi * k / per_circle),
            )
            for x, y, r in circles
            for k in range(per_circle)
        }
    )
    if len(pts) < 3:
        return pts

    def cross(o: tuple[float, float], a: tuple[float, float], b: tuple[float, float]) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    # Andrew's monotone chain
    lower: list[tuple[float, float]] = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list[tuple[float, float]] = []
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


def fill_polygon(polygon: Any, points: Sequence[Sequence[float]], point_type: Any) -> Any:
    """Write ``points`` (x, y) into a ``geometry_msgs/Polygon``-like object (``polygon.points``
    of ``point_type()``: ``geometry_msgs/Point32``) and return it."""
    out = []
    for x, y in points:
        q = point_type()
        q.x, q.y, q.z = float(x), float(y), 0.0
        out.append(q)
    polygon.points = out
    return polygon


def fill_path(path: Any, xy: Any, pose_type: Any, frame_id: str, stamp: Any) -> Any:
    """Write the planned path ``xy`` ((N, 2) [m], odometry frame) into a ``nav_msgs/Path``-like
    object: one ``pose_type()`` (``geometry_msgs/PoseStamped``) per point, stamped
    ``frame_id`` / ``stamp``, each facing the next point (the last the one before); returns it."""
    pts = np.asarray(xy, dtype=float).reshape(-1, 2)
    path.header.frame_id = frame_id
    path.header.stamp = stamp
    poses = []
    for i, (x, y) in enumerate(pts):
        j, k = (i, i + 1) if i + 1 < len(pts) else (i - 1, i)
        yaw = math.atan2(pts[k][1] - pts[j][1], pts[k][0] - pts[j][0]) if len(pts) > 1 else 0.0
        ps = pose_type()
        ps.header.frame_id = frame_id
        ps.header.stamp = stamp
        ps.pose.position.x, ps.pose.position.y, ps.pose.position.z = float(x), float(y), 0.0
        ps.pose.orientation.x, ps.pose.orientation.y = 0.0, 0.0
        ps.pose.orientation.z, ps.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
        poses.append(ps)
    path.poses = poses
    return path
