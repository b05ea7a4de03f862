"""ROS 1 (``rospy``) node: laser scan + odometry + goal in, ``cmd_vel`` out.

Run it with a Python that has ``rospy`` and the message packages (Debian/Ubuntu:
``python3-rospy python3-sensor-msgs python3-geometry-msgs python3-nav-msgs``) and can import
``fuzzyavoid``::

    python3 -m fuzzyavoid.ros.node1 [__name:=fuzzyavoid] [_mode:=paper] [scan:=/base_scan]

Topics (relative names, so they can be remapped):

* subscribes ``scan`` (``sensor_msgs/LaserScan``), ``odom`` (``nav_msgs/Odometry``), ``goal``
  (``geometry_msgs/PoseStamped``, a position in the odometry frame; a goal stamped with another
  frame is ignored with a warning, as the node does no tf lookup), ``joint_states``
  (``sensor_msgs/JointState``: the position [rad] of each arm's joint, ``~arm_joints``, moves
  that arm; the controller, the map's costs and the footprint polygon follow);
* publishes ``cmd_vel`` (``geometry_msgs/Twist``, robot frame: ``linear.x`` forward,
  ``linear.y`` left, ``angular.z`` counter-clockwise) at ``~rate`` Hz; ``footprint``
  (``geometry_msgs/PolygonStamped``, the outline of the footprint's circles in ``~base_frame``,
  latched, again with every twist) and, with the planner, ``plan`` (``nav_msgs/Path``, the
  planned path in the odometry frame, with every twist).

The twist is zero while there is no goal, no odometry or no scan, when the last scan or
odometry is older than ``~scan_timeout`` / ``~odom_timeout``, within ``~goal_tolerance`` of the
goal, and once when the node shuts down.

Private parameters (defaults): ``~footprint`` circles ``[[x, y, r], ...]`` or flat
``[x, y, r, ...]`` in the robot frame (not set: a body of ``~body_radius`` (0.35) with
``~arms``, flat ``[axis_x, axis_y, length, radius, angle_deg, ...]``, the paper's arm robot at
45/45 deg, joints ``~arm_joints`` (``[left_arm_joint, right_arm_joint]``)), ``~mode``
(``default``), ``~v_max`` (0.5), ``~omega_max`` (rad/s, 60 deg/s), ``~safe_distance`` (0.2),
``~rotation`` (true), ``~rate`` (10.0), ``~scan_timeout`` (0.5), ``~odom_timeout`` (0.5),
``~goal_tolerance`` (0.1), ``~laser_mount`` (``[x, y, yaw]`` of the laser in the robot frame,
``[0, 0, 0]``; not read from tf), ``~planner`` (``grid``: a map from the scans and a path planned
on it, the controller steered to a carrot on the path; ``none``: the controller alone; default:
``grid`` in the default mode, ``none`` in the paper mode), ``~base_frame`` (``base_link``),
``~predict`` (a tracker on the scans, the safety governor keeping clear of where its moving
tracks will be; ``true``, ``false``, default: on in the default mode, off in the paper mode).
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from typing import Any

from .convert import fill_path, fill_polygon, fill_twist
from .core import (
    AvoidCore,
    CoreConfig,
    parse_arms,
    parse_footprint,
    parse_planner,
    parse_predict,
)

__all__ = ["AvoidNode1", "main"]


def config_from_params(get_param: Any) -> tuple[CoreConfig, float]:
    """Build the core configuration and the rate from ``get_param(name, default)``."""
    d = CoreConfig()
    footprint = get_param("~footprint", None)
    cfg = CoreConfig(
        footprint=None if footprint is None else parse_footprint(footprint),
        body_radius=float(get_param("~body_radius", d.body_radius)),
        arms=parse_arms(get_param("~arms", [v for a in d.arms for v in a])),
        arm_joints=tuple(str(j) for j in get_param("~arm_joints", list(d.arm_joints))),
        mode=str(get_param("~mode", d.mode)),
        v_max=float(get_param("~v_max", d.v_max)),
        omega_max=float(get_param("~omega_max", d.omega_max)),
        safe_distance=float(get_param("~safe_distance", d.safe_distance)),
        rotation=bool(get_param("~rotation", d.rotation)),
        scan_timeout=float(get_param("~scan_timeout", d.scan_timeout)),
        odom_timeout=float(get_param("~odom_timeout", d.odom_timeout)),
        goal_tolerance=float(get_param("~goal_tolerance", d.goal_tolerance)),
        laser_mount=tuple(float(v) for v in get_param("~laser_mount", list(d.laser_mount))),
        planner=parse_planner(get_param("~planner", "")),
        base_frame=str(get_param("~base_frame", d.base_frame)),
        predict=parse_predict(get_param("~predict", "")),
    )
    if len(cfg.laser_mount) != 3:
        raise ValueError(f"~laser_mount must be [x, y, yaw], got {cfg.laser_mount!r}")
    rate = float(get_param("~rate", 10.0))
    if not rate > 0:
        raise ValueError(f"~rate must be > 0, got {rate}")
    return cfg, rate


class AvoidNode1:
    """The ROS 1 node around an :class:`~fuzzyavoid.ros.core.AvoidCore`."""

    def __init__(self) -> None:
        import rospy
        from geometry_msgs.msg import Point32, PolygonStamped, PoseStamped, Twist
        from nav_msgs.msg import Odometry, Path
        from sensor_msgs.msg import JointState, LaserScan

        self._rospy = rospy
        self._twist_type = Twist
        self._msg = {"path": Path, "pose": PoseStamped, "polygon": PolygonStamped, "point": Point32}
        cfg, rate = config_from_params(rospy.get_param)
        self.core = AvoidCore(cfg)
        self._status = ""
        self.pub = rospy.Publisher("cmd_vel", Twist, queue_size=1)
        self.footprint_pub = rospy.Publisher("footprint", PolygonStamped, queue_size=1, latch=True)
        self.plan_pub = (
            rospy.Publisher("plan", Path, queue_size=1) if self.core.navigator is not None else None
        )
        self._publish_footprint()
        self._subs = [
            rospy.Subscriber("scan", LaserScan, self._on_scan, queue_size=1),
            rospy.Subscriber("odom", Odometry, self._on_odom, queue_size=1),
            rospy.Subscriber("goal", PoseStamped, self._on_goal, queue_size=1),
            rospy.Subscriber("joint_states", JointState, self._on_joints, queue_size=1),
        ]
        self._timer = rospy.Timer(rospy.Duration(1.0 / rate), self._on_timer)
        rospy.on_shutdown(self._on_shutdown)
        rospy.loginfo(
            "fuzzyavoid: %d footprint circles (%d arms), mode %s, %.1f Hz",
            len(self.core.controller.footprint),
            len(self.core.controller.footprint.arms),
            cfg.mode,
            rate,
        )

    def _now(self) -> float:
        return self._rospy.get_time()

    def _on_scan(self, msg: Any) -> None:
        try:
            self.core.on_scan(msg, self._now())
        except ValueError as exc:
            self._rospy.logwarn_throttle(5.0, f"fuzzyavoid: scan ignored: {exc}")

    def _on_odom(self, msg: Any) -> None:
        self.core.on_odom(msg, self._now())

    def _on_goal(self, msg: Any) -> None:
        try:
            problem = self.core.on_goal(msg)
        except (TypeError, ValueError) as exc:
            problem = f"goal ignored: {exc}"
        if problem:
            self._rospy.logwarn(f"fuzzyavoid: {problem}")
        else:
            self._rospy.loginfo("fuzzyavoid: new goal (%.2f, %.2f)", *self.core.goal)

    def _on_joints(self, msg: Any) -> None:
        problem = self.core.on_joint_states(msg)
        if problem:
            self._rospy.logwarn_throttle(5.0, f"fuzzyavoid: {problem}")

    def _on_timer(self, _event: Any) -> None:
        try:
            cmd, status = self.core.command(self._now())
        except ValueError as exc:  # a scan the controller refuses: stop
            cmd, status = None, f"controller error: {exc}"
        if status != self._status:
            self._rospy.loginfo(f"fuzzyavoid: {status}")
            self._status = status
        self.pub.publish(fill_twist(self._twist_type(), cmd))
        self._publish_footprint()
        if self.plan_pub is not None:
            path = fill_path(
                self._msg["path"](),
                self.core.path(),
                self._msg["pose"],
                self.core.odom_frame or "odom",
                self._rospy.Time.now(),
            )
            self.plan_pub.publish(path)

    def _publish_footprint(self) -> None:
        msg = self._msg["polygon"]()
        msg.header.frame_id = self.core.config.base_frame
        msg.header.stamp = self._rospy.Time.now()
        fill_polygon(msg.polygon, self.core.outline, self._msg["point"])
        self.footprint_pub.publish(msg)

    def _on_shutdown(self) -> None:
        try:
            self._timer.shutdown()
            self.pub.publish(fill_twist(self._twist_type(), None))
        except Exception:  # noqa: BLE001 - shutting down: nothing more to do
            pass


def main(argv: Sequence[str] | None = None) -> int:
    """Start the node and spin until shutdown."""
    import rospy

    rospy.init_node("fuzzyavoid", argv=list(sys.argv if argv is None else argv))
    try:
        AvoidNode1()
    except ValueError as exc:
        rospy.logfatal(f"fuzzyavoid: bad parameter: {exc}")
        return 2
    rospy.spin()
    return 0


if __name__ == "__main__":
    sys.exit(main())
