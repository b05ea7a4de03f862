"""Unit tests of the ROS conversion functions and the node core, with stand-in messages."""

from __future__ import annotations

import math
import subprocess
import sys
from types import SimpleNamespace as NS

import fuzzyavoid as fa
import numpy as np
import pytest
from fuzzyavoid.ros import convert
from fuzzyavoid.ros.core import (
    ARM_ROBOT_45,
    AvoidCore,
    CoreConfig,
    parse_arms,
    parse_footprint,
    parse_planner,
    parse_predict,
)
from helpers import arm_robot


def laser_scan(ranges, angle_min=-math.pi, inc=None, range_min=0.05, range_max=4.0, frame=""):
    ranges = list(ranges)
    if inc is None:
        inc = 2 * math.pi / len(ranges)
    return NS(
        header=NS(frame_id=frame, stamp=0),
        angle_min=angle_min,
        angle_max=angle_min + (len(ranges) - 1) * inc,
        angle_increment=inc,
        time_increment=0.0,
        scan_time=0.1,
        range_min=range_min,
        range_max=range_max,
        ranges=ranges,
        intensities=[],
    )


def quaternion(yaw):
    return NS(x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2))


def odometry(x, y, yaw, frame="odom", v=(0.5, 0.0, 0.0)):
    """An Odometry at (x, y, yaw) moving at v = (vx, vy, omega) in the base frame (the default:
    already at 0.5 m/s forward, so the safety layer's dynamic window lets the full speed
    through)."""
    pose = NS(position=NS(x=x, y=y, z=0.0), orientation=quaternion(yaw))
    twist = NS(twist=NS(linear=NS(x=v[0], y=v[1], z=0.0), angular=NS(x=0.0, y=0.0, z=v[2])))
    return NS(
        header=NS(frame_id=frame), child_frame_id="base_link", pose=NS(pose=pose), twist=twist
    )


def pose_stamped(x, y, frame="odom"):
    return NS(
        header=NS(frame_id=frame),
        pose=NS(position=NS(x=x, y=y, z=0.0), orientation=quaternion(0.0)),
    )


def twist():
    return NS(linear=NS(x=9.0, y=9.0, z=9.0), angular=NS(x=9.0, y=9.0, z=9.0))


def test_no_ros_import():
    code = (
        "import sys, fuzzyavoid.ros.convert, fuzzyavoid.ros.core, fuzzyavoid.ros.node1, "
        "fuzzyavoid.ros.node2; "
        "bad = [m for m in ('rospy', 'rclpy', 'sensor_msgs', 'geometry_msgs') if m in sys.modules];"
        "sys.exit(1 if bad else 0)"
    )
    assert subprocess.run([sys.executable, "-c", code], timeout=60).returncode == 0


def test_scan_kwargs_float32_and_fields():
    msg = laser_scan(np.full(8, 2.0, dtype=np.float32), angle_min=-1.0, inc=0.25, range_max=5.0)
    kw = convert.scan_kwargs(msg)
    assert set(kw) == {"ranges", "angle_min", "angle_increment", "range_min", "range_max"}
    assert kw["ranges"].dtype == np.float64 and kw["ranges"].shape == (8,)
    assert (kw["angle_min"], kw["angle_increment"]) == (-1.0, 0.25)
    assert (kw["range_min"], kw["range_max"]) == (0.05, 5.0)
    kw = convert.scan_kwargs(msg, mount=(0.1, -0.2, 0.5))
    assert kw["mount"] == (0.1, -0.2, 0.5)


def test_scan_kwargs_duplicate_beam():
    # 361 beams over [-pi, pi] inclusive: the last one repeats the first direction
    n = 361
    msg = laser_scan(np.arange(n, dtype=float), inc=2 * math.pi / (n - 1))
    assert convert.duplicate_last_beam(n, 2 * math.pi / (n - 1))
    kw = convert.scan_kwargs(msg)
    assert kw["ranges"].shape == (n - 1,) and kw["ranges"][-1] == n - 2
    assert convert.scan_kwargs(msg, drop_duplicate=False)["ranges"].shape == (n,)
    # a ROS-style full circle (n * inc = 2 pi) and a half circle keep every beam
    assert not convert.duplicate_last_beam(360, 2 * math.pi / 360)
    assert not convert.duplicate_last_beam(181, math.pi / 180)
    assert not convert.duplicate_last_beam(1, 2 * math.pi)
    assert convert.duplicate_last_beam(5, -math.pi / 2)  # clockwise scans too


def test_scan_kwargs_bad_angles():
    with pytest.raises(ValueError, match="finite"):
        convert.scan_kwargs(laser_scan([1.0, 1.0], inc=float("nan")))
    with pytest.raises(ValueError, match="angle_increment"):
        convert.scan_kwargs(laser_scan([1.0, 1.0], inc=0.0))


def test_scan_kwargs_feed_step_scan():
    n = 720
    a = -math.pi + 2 * math.pi * np.arange(n) / n
    ranges = np.where(np.abs(a) < 0.3, 1.0, np.inf)  # something 1 m ahead
    msg = laser_scan(ranges.astype(np.float32))
    ctrl = fa.Controller(arm_robot(45, 45))
    cmd = ctrl.step_scan(goal=(3.0, 0.0), **convert.scan_kwargs(msg))
    assert math.isfinite(cmd.vx) and cmd.speed < 0.5
    free = fa.Controller(arm_robot(45, 45)).step_scan(
        goal=(3.0, 0.0),
        velocity=(0.5, 0.0, 0.0),
        **convert.scan_kwargs(laser_scan(np.full(n, np.inf))),
    )
    assert free.vx == pytest.approx(0.5) and free.vy == pytest.approx(0.0)
    # from rest the dynamic window gives what the base reaches in one cycle (a_max dt)
    start = fa.Controller(arm_robot(45, 45)).step_scan(
        goal=(3.0, 0.0), **convert.scan_kwargs(laser_scan(np.full(n, np.inf)))
    )
    assert start.vx == pytest.approx(0.05) and start.speed == pytest.approx(0.5)


def test_odom_velocity():
    assert convert.odom_velocity(odometry(0.0, 0.0, 0.0, v=(0.3, -0.1, 0.2))) == (0.3, -0.1, 0.2)
    assert convert.odom_velocity(pose_stamped(1.0, 2.0)) is None
    assert convert.odom_velocity(odometry(0.0, 0.0, 0.0, v=(math.nan, 0.0, 0.0))) is None


@pytest.mark.parametrize("yaw", [0.0, 0.5, math.pi / 2, -2.0, math.pi])
def test_yaw_and_odom_pose(yaw):
    assert convert.yaw_from_quaternion(quaternion(yaw)) == pytest.approx(
        math.atan2(math.sin(yaw), math.cos(yaw)), abs=1e-12
    )
    x, y, th = convert.odom_pose(odometry(1.5, -2.0, yaw))
    assert (x, y) == (1.5, -2.0)
    assert math.cos(th - yaw) == pytest.approx(1.0)
    # a pose (PoseStamped / Pose) works too
    assert convert.odom_pose(pose_stamped(3.0, 4.0))[:2] == (3.0, 4.0)
    assert convert.odom_pose(odometry(1.0, 2.0, yaw).pose.pose)[:2] == (1.0, 2.0)


def test_yaw_unnormalised_and_tilted():
    q = quaternion(0.7)
    q2 = NS(x=q.x * 3, y=q.y * 3, z=q.z * 3, w=q.w * 3)
    assert convert.yaw_from_quaternion(q2) == pytest.approx(0.7)
    assert convert.yaw_from_quaternion(NS(x=0.0, y=0.0, z=0.0, w=0.0)) == 0.0


def test_goal_xy_accepts_message_kinds():
    assert convert.goal_xy(pose_stamped(1.0, 2.0)) == (1.0, 2.0)
    assert convert.goal_xy(pose_stamped(1.0, 2.0).pose) == (1.0, 2.0)
    assert convert.goal_xy(NS(x=3.0, y=-1.0, z=0.0)) == (3.0, -1.0)
    assert convert.goal_xy(NS(header=NS(frame_id="odom"), point=NS(x=5.0, y=6.0, z=0.0))) == (
        5.0,
        6.0,
    )
    with pytest.raises(TypeError, match="goal"):
        convert.goal_xy(NS(foo=1))
    with pytest.raises(ValueError, match="finite"):
        convert.goal_xy(NS(x=float("nan"), y=0.0))


def test_goal_in_robot_frame():
    assert convert.goal_in_robot_frame((0.0, 0.0, 0.0), (3.0, 0.0)) == (3.0, 0.0)
    gx, gy = convert.goal_in_robot_frame((1.0, 1.0, math.pi / 2), (1.0, 4.0))
    assert gx == pytest.approx(3.0) and gy == pytest.approx(0.0, abs=1e-12)
    gx, gy = convert.goal_in_robot_frame((0.0, 0.0, math.pi / 2), (1.0, 0.0))  # on the right
    assert gx == pytest.approx(0.0, abs=1e-12) and gy == pytest.approx(-1.0)
    gx, gy = convert.goal_in_robot_frame((2.0, 0.0, math.pi), (0.0, 0.0))  # straight ahead
    assert gx == pytest.approx(2.0) and gy == pytest.approx(0.0, abs=1e-12)


def test_twist_fields_and_fill():
    cmd = NS(vx=0.3, vy=-0.1, omega=0.2)
    assert convert.twist_fields(cmd) == {"linear_x": 0.3, "linear_y": -0.1, "angular_z": 0.2}
    assert convert.twist_fields(None) == {"linear_x": 0.0, "linear_y": 0.0, "angular_z": 0.0}
    bad = NS(vx=float("nan"), vy=0.0, omega=0.0)
    assert convert.twist_fields(bad)["linear_x"] == 0.0
    t = convert.fill_twist(twist(), cmd)
    assert (t.linear.x, t.linear.y, t.linear.z) == (0.3, -0.1, 0.0)
    assert (t.angular.x, t.angular.y, t.angular.z) == (0.0, 0.0, 0.2)
    real = fa.Controller(arm_robot(45, 45)).step([[1.0, 0.5]], (3.0, 0.0))
    t = convert.fill_twist(twist(), real)
    assert (t.linear.x, t.linear.y, t.angular.z) == (real.vx, real.vy, real.omega)


def test_parse_footprint():
    assert parse_footprint([[0, 0, 0.3]]) == [(0.0, 0.0, 0.3)]
    assert parse_footprint([0, 0, 0.3, 0.1, 0.2, 0.1]) == [(0.0, 0.0, 0.3), (0.1, 0.2, 0.1)]
    for bad in ([], [0, 0], [[0, 0]]):
        with pytest.raises(ValueError, match="footprint"):
            parse_footprint(bad)
    np.testing.assert_allclose(
        np.asarray(fa.Footprint.circles(list(ARM_ROBOT_45)).circle_array()),
        np.asarray(arm_robot(45, 45).circle_array()),
        atol=1e-12,
    )


def test_core_stops_until_everything_is_there():
    core = AvoidCore(CoreConfig())
    free = laser_scan(np.full(720, np.inf))
    assert core.command(0.0) == (None, "no goal")
    assert core.on_goal(pose_stamped(1.0, 4.0)) is None
    assert core.command(0.0) == (None, "no odometry")
    core.on_odom(odometry(1.0, 1.0, math.pi / 2), now=0.0)
    assert core.command(0.1) == (None, "no scan")
    core.on_scan(free, now=0.1)
    cmd, status = core.command(0.2)
    assert status == "ok"
    assert cmd.vx == pytest.approx(0.5) and abs(cmd.vy) < 1e-9  # goal straight ahead
    assert core.command(0.1 + 0.6)[1] == "stale odometry"
    core.on_odom(odometry(1.0, 1.0, math.pi / 2), now=0.7)
    assert core.command(0.7) == (None, "stale scan")
    core.on_scan(free, now=0.7)
    core.on_odom(odometry(1.0, 3.95, math.pi / 2), now=0.7)
    assert core.command(0.75) == (None, "goal reached")
    core.clear_goal()
    assert core.command(0.75) == (None, "no goal")


def test_core_goal_frame_and_mount():
    # (the controller alone: the navigator's carrot would move the command by a few mm/s)
    core = AvoidCore(
        CoreConfig(footprint=[(0.0, 0.0, 0.3)], laser_mount=(0.2, 0.0, math.pi), planner="none")
    )
    core.on_odom(odometry(0.0, 0.0, 0.0, frame="odom"), now=0.0)
    problem = core.on_goal(pose_stamped(3.0, 0.0, frame="map"))
    assert problem is not None and "map" in problem and core.goal is None
    assert core.on_goal(pose_stamped(3.0, 0.0, frame="/odom")) is None
    assert core.on_goal(pose_stamped(3.0, 0.0, frame="")) is None
    # a laser mounted backwards: its beam at angle 0 looks behind the robot
    n = 360
    a = -math.pi + 2 * math.pi * np.arange(n) / n
    behind_in_laser = np.where(np.abs(a) < 0.2, 0.6, np.inf)  # 0.6 m "ahead" of the laser
    core.on_scan(laser_scan(behind_in_laser), now=0.0)
    cmd, status = core.command(0.0)
    assert status == "ok" and cmd.vx == pytest.approx(0.5)  # the obstacle is behind: free ahead
    ahead = AvoidCore(CoreConfig(footprint=[(0.0, 0.0, 0.3)], planner="none"))
    ahead.on_odom(odometry(0.0, 0.0, 0.0), now=0.0)
    ahead.on_goal(pose_stamped(3.0, 0.0))
    ahead.on_scan(laser_scan(behind_in_laser), now=0.0)
    assert ahead.command(0.0)[0].speed < 0.5  # unmounted, the same scan blocks the way


def test_core_config_validation():
    with pytest.raises(ValueError, match="timeout"):
        AvoidCore(CoreConfig(scan_timeout=0.0))
    with pytest.raises(ValueError):
        AvoidCore(CoreConfig(mode="nonsense"))


def test_node1_config_from_params():
    from fuzzyavoid.ros.node1 import config_from_params

    params = {"~mode": "paper", "~footprint": [0.0, 0.0, 0.3], "~rate": 20, "~v_max": 0.4}
    cfg, rate = config_from_params(lambda name, default: params.get(name, default))
    assert cfg.mode == "paper" and cfg.footprint == [(0.0, 0.0, 0.3)] and cfg.v_max == 0.4
    assert rate == 20.0
    cfg, rate = config_from_params(lambda name, default: default)
    assert cfg.footprint is None and cfg.mode == "default" and rate == 10.0
    assert len(cfg.make_footprint()) == 3 and len(cfg.make_footprint().arms) == 2
    assert cfg.planner is None and cfg.planner_in_use() == "grid" and cfg.base_frame == "base_link"
    more = {"~planner": "none", "~base_frame": "base_footprint"}
    cfg, _ = config_from_params(lambda name, default: more.get(name, default))
    assert cfg.planner == "none" and cfg.base_frame == "base_footprint"
    with pytest.raises(ValueError, match="planner"):
        config_from_params(lambda name, default: "x" if name == "~planner" else default)
    with pytest.raises(ValueError, match="rate"):
        config_from_params(lambda name, default: 0.0 if name == "~rate" else default)


def _inside(poly: list[tuple[float, float]], q: tuple[float, float], slack: float) -> bool:
    """Whether ``q`` lies within the counter-clockwise convex ``poly`` grown by ``slack``."""
    for (ax, ay), (bx, by) in zip(poly, poly[1:] + poly[:1]):
        ex, ey = bx - ax, by - ay
        if (ex * (q[1] - ay) - ey * (q[0] - ax)) / math.hypot(ex, ey) < -slack:
            return False
    return True


@pytest.mark.parametrize("seed", range(5))
def test_the_footprint_outline_is_the_hull_of_its_circles(seed):
    rng = np.random.default_rng(seed)
    circles = [
        tuple(float(v) for v in rng.uniform((-0.5, -0.5, 0.05), (0.5, 0.5, 0.4)))
        for _ in range(int(rng.integers(1, 5)))
    ]
    poly = convert.footprint_outline(circles)
    # counter-clockwise, convex
    area = 0.5 * sum(ax * by - bx * ay for (ax, ay), (bx, by) in zip(poly, poly[1:] + poly[:1]))
    assert area > 0
    for a, b, c in zip(poly, poly[1:] + poly[:1], poly[2:] + poly[:2]):
        assert (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]) > 0
    # every circle inside, to the polygon's chord error r (1 - cos(pi / 16))
    for x, y, r in circles:
        for t in np.linspace(0, 2 * math.pi, 97):
            q = (x + r * math.cos(t), y + r * math.sin(t))
            assert _inside(poly, q, r * (1 - math.cos(math.pi / 16)) + 1e-9), (q, circles)
    # and nothing more: every vertex on a circle
    for vx, vy in poly:
        assert min(abs(math.hypot(vx - x, vy - y) - r) for x, y, r in circles) < 1e-9


def test_the_path_and_the_polygon_fill_messages():
    def pose_msg():
        return NS(header=NS(frame_id="", stamp=None), pose=NS(position=NS(), orientation=NS()))

    path = convert.fill_path(
        NS(header=NS(frame_id="", stamp=None), poses=[]),
        np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]),
        pose_msg,
        "odom",
        7,
    )
    assert path.header.frame_id == "odom" and path.header.stamp == 7
    assert [(p.pose.position.x, p.pose.position.y) for p in path.poses] == [
        (0.0, 0.0),
        (1.0, 0.0),
        (1.0, 1.0),
    ]
    yaws = [2 * math.atan2(p.pose.orientation.z, p.pose.orientation.w) for p in path.poses]
    assert yaws == pytest.approx([0.0, math.pi / 2, math.pi / 2])
    assert all(p.header.frame_id == "odom" for p in path.poses)
    empty = convert.fill_path(NS(header=NS(), poses=[1]), np.zeros((0, 2)), pose_msg, "odom", 0)
    assert empty.poses == []
    poly = convert.fill_polygon(NS(points=[]), [(1.0, 2.0), (3.0, 4.0)], NS)
    assert [(q.x, q.y, q.z) for q in poly.points] == [(1.0, 2.0, 0.0), (3.0, 4.0, 0.0)]


def test_the_core_plans_a_path_in_the_default_mode_and_not_in_the_papers():
    assert parse_planner("") is None and parse_planner("grid") == "grid"
    with pytest.raises(ValueError, match="^planner"):
        parse_planner("astar")
    with pytest.raises(ValueError, match="^planner"):
        AvoidCore(CoreConfig(planner="astar"))
    assert AvoidCore(CoreConfig(mode="paper")).navigator is None
    assert AvoidCore(CoreConfig(planner="none")).navigator is None
    core = AvoidCore(CoreConfig())
    assert core.navigator is not None and core.path().shape == (0, 2)
    # a wall 1.5 m ahead, 2 m wide, the goal 3 m ahead behind it
    n = 720
    a = -math.pi + 2 * math.pi * np.arange(n) / n
    with np.errstate(divide="ignore"):
        r = np.where(np.abs(np.tan(a)) * 1.5 < 1.0, 1.5 / np.cos(a), np.inf)
    r = np.where(np.cos(a) > 0, r, np.inf)
    core.on_odom(odometry(1.0, 1.0, 0.0), now=0.0)
    assert core.on_goal(pose_stamped(4.0, 1.0)) is None
    for k in range(3):
        core.on_scan(laser_scan(r), now=0.1 * k)
        core.on_odom(odometry(1.0, 1.0, 0.0), now=0.1 * k)
        cmd, status = core.command(0.1 * k)
        assert status == "ok"
    path = core.path()
    assert path.shape[0] >= 2
    assert np.hypot(*(path[0] - (1.0, 1.0))) < 0.1 and np.hypot(*(path[-1] - (4.0, 1.0))) < 0.1
    # round the wall's end, not through it: the path leaves y = 1 by more than the wall's half
    assert np.abs(path[:, 1] - 1.0).max() > 1.0
    assert core.odom_frame == "odom"


def test_the_default_robot_is_the_arm_robot_with_its_joints():
    core = AvoidCore(CoreConfig())
    got = core.controller.footprint.circle_array()
    np.testing.assert_allclose(got, np.asarray(ARM_ROBOT_45), atol=1e-12)
    assert parse_arms([0.0, 0.25, 0.25, 0.25, 45.0]) == [(0.0, 0.25, 0.25, 0.25, 45.0)]
    assert parse_arms([]) == []
    with pytest.raises(ValueError, match="^arms: a flat list needs 5 numbers"):
        parse_arms([0.0, 0.25, 0.25])
    with pytest.raises(ValueError, match="^arms: each arm"):
        parse_arms([[0.0, 0.25]])
    with pytest.raises(ValueError, match="^arm_joints: one joint name per arm"):
        AvoidCore(CoreConfig(arm_joints=("only_one",)))


def test_joint_states_move_the_arms_the_map_and_the_outline():
    core = AvoidCore(CoreConfig())
    before = list(core.outline)
    width = core.controller.footprint.max_width()
    # a partial message: only the left arm's joint (and one the robot does not have)
    msg = NS(name=["head_pan", "left_arm_joint"], position=[1.0, math.radians(90.0)])
    assert core.on_joint_states(msg) is None
    arms = core.controller.footprint.arms
    assert arms[0].angle == pytest.approx(math.radians(90.0))
    assert arms[1].angle == pytest.approx(math.radians(45.0))
    assert core.navigator.footprint.arms[0].angle == pytest.approx(math.radians(90.0))
    assert core.outline != before
    assert core.controller.footprint.max_width() != pytest.approx(width)
    # the outline is the hull of the moved circles
    assert core.outline == convert.footprint_outline(
        core.controller.footprint.circle_array().tolist()
    )
    # a position that is not finite: refused, nothing moved
    bad = NS(name=["right_arm_joint"], position=[float("nan")])
    problem = core.on_joint_states(bad)
    assert problem is not None and "right_arm_joint" in problem
    assert core.controller.footprint.arms[1].angle == pytest.approx(math.radians(45.0))
    # a footprint of circles has no arms to move
    plain = AvoidCore(CoreConfig(footprint=[(0.0, 0.0, 0.3)]))
    assert "no arms" in plain.on_joint_states(msg)


def _person_scan(cx: float, cy: float, r: float = 0.25, n: int = 1440) -> np.ndarray:
    """The ranges of an n-beam full scan from the origin seeing one circle (nothing else)."""
    a = -math.pi + 2 * math.pi * np.arange(n) / n
    d = np.stack([np.cos(a), np.sin(a)], axis=1)
    b = d @ np.array([cx, cy])
    disc = b * b - (cx * cx + cy * cy - r * r)
    return np.where((disc >= 0) & (b > 0), b - np.sqrt(np.maximum(disc, 0.0)), np.inf)


def test_the_core_tracks_people_in_the_default_mode_and_hands_them_to_the_controller():
    assert parse_predict("") is None and parse_predict("true") is True
    assert parse_predict(False) is False and parse_predict(" FALSE ") is False
    with pytest.raises(ValueError, match="^predict"):
        parse_predict("sometimes")
    assert AvoidCore(CoreConfig(mode="paper")).tracker is None
    assert AvoidCore(CoreConfig(predict=False)).tracker is None
    assert AvoidCore(CoreConfig(mode="paper", predict=True)).tracker is not None
    core = AvoidCore(CoreConfig(footprint=[(0.0, 0.0, 0.3)]))
    assert core.tracker is not None and core.movers.shape == (0, 5)
    assert core.on_goal(pose_stamped(5.0, 0.0)) is None
    # the robot stands at (1, 0) facing +y; a person walks across 2 m ahead of it at 1 m/s
    # (+x in the odometry frame, which is -y in the robot's)
    for k in range(20):
        t = 0.1 * k
        px, py = -1.0 + 1.0 * t, 2.0  # odometry frame
        core.on_odom(odometry(1.0, 0.0, math.pi / 2, v=(0.0, 0.0, 0.0)), now=t)
        # the scan in the robot frame: the person at (py, -(px - 1)) from the robot
        core.on_scan(laser_scan(_person_scan(py, -(px - 1.0))), now=t)
        _, status = core.command(t)
        assert status == "ok"
    assert core.movers.shape == (1, 5), core.movers
    x, y, vx, vy, radius = core.movers[0]
    # where the person is now, robot frame, and walking at 1 m/s towards -y
    assert abs(x - 2.0) < 0.2 and abs(y - 0.1) < 0.3, core.movers
    assert abs(vx) < 0.2 and abs(vy + 1.0) < 0.2, core.movers
    assert 0.2 < radius < 0.6


def _walk_past(core: AvoidCore) -> list[int]:
    """A person walks across 2 m ahead of the robot standing at (1, 0) facing +y at 0.5 m/s
    (+x in the odometry frame) for 3 s; per cycle, the occupied cells of the core's map on the
    person's way (odometry y 1.6-2.4 m)."""
    assert core.on_goal(pose_stamped(5.0, 0.0)) is None and core.navigator is not None
    counts = []
    for k in range(30):
        t = 0.1 * k
        px, py = -0.5 + 0.5 * t, 2.0
        core.on_odom(odometry(1.0, 0.0, math.pi / 2, v=(0.0, 0.0, 0.0)), now=t)
        core.on_scan(laser_scan(_person_scan(py, -(px - 1.0))), now=t)
        assert core.command(t)[1] == "ok"
        g = core.navigator.grid()
        rows, _ = np.nonzero(g["states"] == 100)
        y = g["origin"][1] + (rows + 0.5) * g["resolution"]
        counts.append(int(np.count_nonzero(np.abs(y - 2.0) <= 0.4)))
    return counts


def test_the_cores_map_leaves_out_the_people_it_tracks():
    """With the planner, the moving tracks' returns stay out of the ROS node's map as out of
    the simulator's (``Navigator.set_movers``): once the walker's track moves it is no longer
    drawn in as a still obstacle; without prediction it is, every cycle."""
    off = _walk_past(AvoidCore(CoreConfig(footprint=[(0.0, 0.0, 0.3)], predict=False)))
    on = _walk_past(AvoidCore(CoreConfig(footprint=[(0.0, 0.0, 0.3)])))
    assert all(c > 0 for c in off), off
    assert all(c == 0 for c in on[-10:]), on
    assert 2 * sum(on) < sum(off), (on, off)
