"""ROS 1 test client for ``test_ros1_live.py``; runs under a Python that has ``rospy``.

Publishes ``/scan`` (a full-circle ``LaserScan``), ``/odom`` and ``/goal`` the way a robot and a
planner would, records every ``/cmd_vel`` twist the node under test sends back, and prints one
JSON object: ``{"phases": {name: [start, end]}, "twists": [[t, phase, lx, ly, az], ...],
"plans": [[t, phase, frame, [[x, y], ...]], ...], "footprints": {phase: [frame, [[x, y], ...]]}}``
(times in seconds since the client started; ``plans`` the ``/plan`` paths received,
``footprints`` the last ``/footprint`` polygon of each phase). At the start of the ``wall``
phase it publishes ``/joint_states`` with ``left_arm_joint`` at 90 deg. Phases, in order:

* ``no_goal``: scans and odometry, no goal yet;
* ``free``: goal published; nothing in range;
* ``wall``: a wall across the robot's path 1.5 m ahead (robot frame), the goal behind it;
* ``stale``: odometry only, the scans stop.

The robot stands at (1, 1) facing +y (yaw pi/2) in the odometry frame, the goal is (1, 4): 3 m
straight ahead in the robot frame. The odometry's twist is the last ``/cmd_vel`` received (a
base that follows its command; the node's safety layer reads it as the present velocity), its
pose stays. Exits 3 if the node never connects.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import threading
import time

import rospy
from geometry_msgs.msg import PolygonStamped, PoseStamped, Twist
from nav_msgs.msg import Odometry, Path
from sensor_msgs.msg import JointState, LaserScan

BEAMS = 720
RANGE_MAX = 4.0
POSE = (1.0, 1.0, math.pi / 2)
GOAL = (1.0, 4.0)


def make_scan(wall: float | None) -> LaserScan:
    msg = LaserScan()
    msg.header.frame_id = "laser"
    msg.angle_min = -math.pi
    msg.angle_increment = 2 * math.pi / BEAMS
    msg.angle_max = msg.angle_min + (BEAMS - 1) * msg.angle_increment
    msg.range_min = 0.05
    msg.range_max = RANGE_MAX
    ranges = []
    for k in range(BEAMS):
        a = msg.angle_min + k * msg.angle_increment
        r = math.inf
        if wall is not None and math.cos(a) > 1e-9:
            r = wall / math.cos(a)
            if r > RANGE_MAX:
                r = math.inf
        ranges.append(r)
    msg.ranges = ranges
    return msg


def make_odom() -> Odometry:
    msg = Odometry()
    msg.header.frame_id = "odom"
    msg.child_frame_id = "base_link"
    msg.pose.pose.position.x, msg.pose.pose.position.y = POSE[0], POSE[1]
    msg.pose.pose.orientation.z = math.sin(POSE[2] / 2)
    msg.pose.pose.orientation.w = math.cos(POSE[2] / 2)
    return msg


def make_goal() -> PoseStamped:
    msg = PoseStamped()
    msg.header.frame_id = "odom"
    msg.pose.position.x, msg.pose.position.y = GOAL
    msg.pose.orientation.w = 1.0
    return msg


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--phase-time", type=float, default=2.0)
    parser.add_argument("--connect-timeout", type=float, default=30.0)
    args = parser.parse_args(rospy.myargv()[1:])

    rospy.init_node("fuzzyavoid_test_client", disable_signals=True)
    t0 = time.monotonic()
    lock = threading.Lock()
    twists: list[list] = []
    phase = ["connect"]

    last = [0.0, 0.0, 0.0]

    def on_twist(msg: Twist) -> None:
        with lock:
            twists.append(
                [time.monotonic() - t0, phase[0], msg.linear.x, msg.linear.y, msg.angular.z]
            )
            last[:] = [msg.linear.x, msg.linear.y, msg.angular.z]

    plans: list[list] = []
    footprints: dict[str, list] = {}

    def on_plan(msg: Path) -> None:
        xy = [[p.pose.position.x, p.pose.position.y] for p in msg.poses]
        with lock:
            plans.append([time.monotonic() - t0, phase[0], msg.header.frame_id, xy])

    def on_footprint(msg: PolygonStamped) -> None:
        with lock:
            footprints[phase[0]] = [msg.header.frame_id, [[q.x, q.y] for q in msg.polygon.points]]

    rospy.Subscriber("/plan", Path, on_plan, queue_size=10)
    rospy.Subscriber("/footprint", PolygonStamped, on_footprint, queue_size=10)
    joints_pub = rospy.Publisher("/joint_states", JointState, queue_size=1, latch=True)
    scan_pub = rospy.Publisher("/scan", LaserScan, queue_size=1)
    odom_pub = rospy.Publisher("/odom", Odometry, queue_size=1)
    goal_pub = rospy.Publisher("/goal", PoseStamped, queue_size=1, latch=True)
    sub = rospy.Subscriber("/cmd_vel", Twist, on_twist, queue_size=10)

    deadline = time.monotonic() + args.connect_timeout
    while time.monotonic() < deadline:
        if (
            scan_pub.get_num_connections() > 0
            and odom_pub.get_num_connections() > 0
            and goal_pub.get_num_connections() > 0
            and sub.get_num_connections() > 0
        ):
            break
        time.sleep(0.1)
    else:
        print(json.dumps({"error": "node under test did not connect"}))
        return 3

    free, wall = make_scan(None), make_scan(1.5)
    odom = make_odom()
    phases: dict[str, list[float]] = {}
    plan = [("no_goal", free), ("free", free), ("wall", wall), ("stale", None)]
    for name, scan in plan:
        with lock:
            phase[0] = name
        start = time.monotonic() - t0
        if name == "wall":
            joints = JointState()
            joints.header.stamp = rospy.Time.now()
            joints.name, joints.position = ["left_arm_joint"], [math.pi / 2]
            joints_pub.publish(joints)
        if name == "free":
            goal = make_goal()
            goal.header.stamp = rospy.Time.now()
            goal_pub.publish(goal)
        end = start + args.phase_time
        while time.monotonic() - t0 < end:
            stamp = rospy.Time.now()
            odom.header.stamp = stamp
            with lock:
                odom.twist.twist.linear.x, odom.twist.twist.linear.y = last[0], last[1]
                odom.twist.twist.angular.z = last[2]
            odom_pub.publish(odom)
            if scan is not None:
                scan.header.stamp = stamp
                scan_pub.publish(scan)
            time.sleep(0.1)
        phases[name] = [start, time.monotonic() - t0]
    with lock:
        out = {
            "phases": phases,
            "twists": list(twists),
            "plans": list(plans),
            "footprints": dict(footprints),
        }
    print(json.dumps(out))
    sys.stdout.flush()
    rospy.signal_shutdown("done")
    return 0


if __name__ == "__main__":
    sys.exit(main())
