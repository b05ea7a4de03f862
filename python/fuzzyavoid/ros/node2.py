"""ROS 2 (``rclpy``) node: laser scan + odometry + goal in, ``cmd_vel`` out.

**Not yet run against a live ROS 2 graph.** ROS 2 could not be installed where this project
is developed and tested (it is not in Debian's archive), so this node has never run: the
functions it shares with the ROS 1 node (:mod:`fuzzyavoid.ros.convert`,
:mod:`fuzzyavoid.ros.core`) are tested, the ROS 1 node is tested live, and
``tests/python/test_ros2_live.py`` (this node and a client on one executor: ``cmd_vel``,
``plan``, ``footprint``) runs wherever ``rclpy`` imports and is skipped, saying why, elsewhere.
Check it on a real ROS 2 system before relying on it.

Run it with a sourced ROS 2 installation that can also import ``fuzzyavoid``::

    python3 -m fuzzyavoid.ros.node2 --ros-args -p mode:=paper -r scan:=/base_scan

Topics (relative names, remappable): subscribes ``scan`` (``sensor_msgs/msg/LaserScan``,
sensor-data QoS), ``odom`` (``nav_msgs/msg/Odometry``), ``goal``
(``geometry_msgs/msg/PoseStamped``, a position in the odometry frame); publishes ``cmd_vel``
(``geometry_msgs/msg/Twist``, robot frame) at ``rate`` Hz, zero while there is no goal, no or
stale scan / odometry, at the goal and once on shutdown, exactly as the ROS 1 node; with every
twist ``footprint`` (``geometry_msgs/msg/PolygonStamped``, transient-local) and, with the
planner, ``plan`` (``nav_msgs/msg/Path``).

Parameters as in :mod:`fuzzyavoid.ros.node1`, without the ``~``; ``footprint`` is a flat
``double[]`` ``[x0, y0, r0, x1, y1, r1, ...]`` and ``arms`` a flat ``double[]`` of five numbers
an arm (ROS 2 parameters hold no nested lists); ``joint_states`` moves the arms as there.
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

__all__ = ["main", "make_node"]


def make_node() -> Any:
    """Create the node (``rclpy.init()`` must have been called)."""
    from geometry_msgs.msg import Point32, PolygonStamped, PoseStamped, Twist
    from nav_msgs.msg import Odometry, Path
    from rcl_interfaces.msg import ParameterDescriptor
    from rclpy.node import Node
    from rclpy.parameter import Parameter
    from rclpy.qos import DurabilityPolicy, QoSProfile, qos_profile_sensor_data
    from sensor_msgs.msg import JointState, LaserScan

    class AvoidNode2(Node):
        """The ROS 2 node around an :class:`~fuzzyavoid.ros.core.AvoidCore`."""

        def __init__(self) -> None:
            super().__init__("fuzzyavoid")
            d = CoreConfig()
            p = self.declare_parameter
            # (declared by type: not set, the body and its arms)
            footprint = p("footprint", Parameter.Type.DOUBLE_ARRAY).value
            cfg = CoreConfig(
                footprint=None if not footprint else parse_footprint(footprint),
                body_radius=float(p("body_radius", d.body_radius).value),
                arms=parse_arms(p("arms", [v for a in d.arms for v in a]).value),
                arm_joints=tuple(str(j) for j in p("arm_joints", list(d.arm_joints)).value),
                mode=str(p("mode", d.mode).value),
                v_max=float(p("v_max", d.v_max).value),
                omega_max=float(p("omega_max", d.omega_max).value),
                safe_distance=float(p("safe_distance", d.safe_distance).value),
                rotation=bool(p("rotation", d.rotation).value),
                scan_timeout=float(p("scan_timeout", d.scan_timeout).value),
                odom_timeout=float(p("odom_timeout", d.odom_timeout).value),
                goal_tolerance=float(p("goal_tolerance", d.goal_tolerance).value),
                laser_mount=tuple(float(v) for v in p("laser_mount", list(d.laser_mount)).value),
                planner=parse_planner(p("planner", "").value),
                base_frame=str(p("base_frame", d.base_frame).value),
                # true, false or "" (the mode's): any type
                predict=parse_predict(
                    p("predict", "", ParameterDescriptor(dynamic_typing=True)).value
                ),
            )
            rate = float(p("rate", 10.0).value)
            if not rate > 0:
                raise ValueError(f"rate must be > 0, got {rate}")
            self.core = AvoidCore(cfg)
            self._status = ""
            self.pub = self.create_publisher(Twist, "cmd_vel", 10)
            latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
            self.footprint_pub = self.create_publisher(PolygonStamped, "footprint", latched)
            self.plan_pub = (
                self.create_publisher(Path, "plan", 10) if self.core.navigator is not None else None
            )
            self.create_subscription(LaserScan, "scan", self._on_scan, qos_profile_sensor_data)
            self.create_subscription(Odometry, "odom", self._on_odom, 10)
            self.create_subscription(PoseStamped, "goal", self._on_goal, 10)
            self.create_subscription(JointState, "joint_states", self._on_joints, 10)
            self.create_timer(1.0 / rate, self._on_timer)
            self._twist_type = Twist
            self.get_logger().info(
                f"fuzzyavoid: {len(self.core.controller.footprint)} footprint circles, "
                f"mode {cfg.mode}, "
                f"{rate:.1f} Hz (ROS 2 node: not tested against a live ROS 2 graph)"
            )

        def _now(self) -> float:
            return self.get_clock().now().nanoseconds * 1e-9

        def _on_scan(self, msg: Any) -> None:
            try:
                self.core.on_scan(msg, self._now())
            except ValueError as exc:
                self.get_logger().warning(f"fuzzyavoid: scan ignored: {exc}")

        def _on_odom(self, msg: Any) -> None:
            self.core.on_odom(msg, self._now())

        def _on_goal(self, msg: Any) -> None:
            try:
                problem = self.core.on_goal(msg)
            except (TypeError, ValueError) as exc:
                problem = f"goal ignored: {exc}"
            if problem:
                self.get_logger().warning(f"fuzzyavoid: {problem}")

        def _on_joints(self, msg: Any) -> None:
            problem = self.core.on_joint_states(msg)
            if problem:
                self.get_logger().warning(f"fuzzyavoid: {problem}", throttle_duration_sec=5.0)

        def _on_timer(self) -> None:
            try:
                cmd, status = self.core.command(self._now())
            except ValueError as exc:
                cmd, status = None, f"controller error: {exc}"
            if status != self._status:
                self.get_logger().info(f"fuzzyavoid: {status}")
                self._status = status
            self.pub.publish(fill_twist(self._twist_type(), cmd))
            stamp = self.get_clock().now().to_msg()
            fp = PolygonStamped()
            fp.header.frame_id = self.core.config.base_frame
            fp.header.stamp = stamp
            fill_polygon(fp.polygon, self.core.outline, Point32)
            self.footprint_pub.publish(fp)
            if self.plan_pub is not None:
                frame = self.core.odom_frame or "odom"
                path = fill_path(Path(), self.core.path(), PoseStamped, frame, stamp)
                self.plan_pub.publish(path)

        def stop(self) -> None:
            """Publish one zero twist."""
            self.pub.publish(fill_twist(self._twist_type(), None))

    return AvoidNode2()


def main(argv: Sequence[str] | None = None) -> int:
    """Start the node and spin until shutdown (Ctrl-C)."""
    import rclpy

    rclpy.init(args=list(sys.argv if argv is None else argv))
    node = None
    try:
        try:
            node = make_node()
        except ValueError as exc:
            print(f"fuzzyavoid: bad parameter: {exc}", file=sys.stderr)
            return 2
        rclpy.spin(node)
    except KeyboardInterrupt:
        pass
    finally:
        if node is not None:
            try:
                node.stop()
            finally:
                node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
