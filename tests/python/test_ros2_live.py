"""The ROS 2 node against a live ROS 2 graph, in-process: the node of
``fuzzyavoid.ros.node2.make_node`` and a client node on one executor. The client publishes
``scan`` (free space), ``odom`` (the robot at (1, 1) facing +x) and ``goal`` ((4, 1), 3 m
ahead), and checks what comes back: a forward ``cmd_vel``, a ``plan`` from the robot to the goal
(the default mode plans), and the latched ``footprint`` polygon.

Skipped, with its reason, where ROS 2's Python client (``rclpy``) cannot be imported: ROS 2
comes from its own package archives (or a source build), not from Debian's; source a ROS 2
installation (``source /opt/ros/<distro>/setup.bash``) whose Python can import ``fuzzyavoid``.
"""

from __future__ import annotations

import math
import time

import pytest

rclpy = pytest.importorskip(
    "rclpy",
    reason="ROS 2 (rclpy) is not installed here: ROS 2 is not in Debian's archive; source a "
    "ROS 2 installation to run the live ROS 2 test",
)


def test_node2_drives_plans_and_publishes_its_footprint() -> None:
    from fuzzyavoid.ros.node2 import make_node
    from geometry_msgs.msg import PolygonStamped, PoseStamped, Twist
    from nav_msgs.msg import Odometry, Path
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import DurabilityPolicy, QoSProfile, qos_profile_sensor_data
    from sensor_msgs.msg import LaserScan

    rclpy.init()
    node = client = None
    try:
        node = make_node()
        client = rclpy.create_node("fuzzyavoid_test_client")
        twists: list[tuple[float, float, float]] = []
        plans: list[list[tuple[float, float]]] = []
        polygons: list[int] = []
        client.create_subscription(
            Twist, "cmd_vel", lambda m: twists.append((m.linear.x, m.linear.y, m.angular.z)), 10
        )
        client.create_subscription(
            Path,
            "plan",
            lambda m: plans.append([(p.pose.position.x, p.pose.position.y) for p in m.poses]),
            10,
        )
        latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        client.create_subscription(
            PolygonStamped, "footprint", lambda m: polygons.append(len(m.polygon.points)), latched
        )
        scan_pub = client.create_publisher(LaserScan, "scan", qos_profile_sensor_data)
        odom_pub = client.create_publisher(Odometry, "odom", 10)
        goal_pub = client.create_publisher(PoseStamped, "goal", 10)
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        executor.add_node(client)

        beams = 720
        scan = LaserScan()
        scan.header.frame_id = "laser"
        scan.angle_min = -math.pi
        scan.angle_increment = 2 * math.pi / beams
        scan.angle_max = scan.angle_min + (beams - 1) * scan.angle_increment
        scan.range_min, scan.range_max = 0.05, 4.0
        scan.ranges = [math.inf] * beams
        odom = Odometry()
        odom.header.frame_id, odom.child_frame_id = "odom", "base_link"
        odom.pose.pose.position.x, odom.pose.pose.position.y = 1.0, 1.0
        odom.pose.pose.orientation.w = 1.0
        goal = PoseStamped()
        goal.header.frame_id = "odom"
        goal.pose.position.x, goal.pose.position.y = 4.0, 1.0
        goal.pose.orientation.w = 1.0

        end = time.monotonic() + 5.0
        while time.monotonic() < end:
            stamp = node.get_clock().now().to_msg()
            scan.header.stamp = odom.header.stamp = goal.header.stamp = stamp
            # the base follows its command (the safety layer reads the odometry's twist)
            if twists:
                odom.twist.twist.linear.x, odom.twist.twist.linear.y = twists[-1][:2]
            scan_pub.publish(scan)
            odom_pub.publish(odom)
            goal_pub.publish(goal)
            executor.spin_once(timeout_sec=0.05)
        assert any(vx > 0.3 and abs(vy) < 0.05 for vx, vy, _ in twists), twists[-10:]
        full = [p for p in plans if len(p) >= 2]
        assert full, f"no plan: {len(plans)} messages"
        assert math.dist(full[-1][0], (1.0, 1.0)) < 0.1
        assert math.dist(full[-1][-1], (4.0, 1.0)) < 0.1
        assert polygons and polygons[-1] >= 3
    finally:
        for n in (node, client):
            if n is not None:
                n.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
