"""The ROS 1 node against a real ROS 1 graph: roscore, the node, a client, all as processes.

A ``roscore`` is started on a free port on 127.0.0.1, then ``python3 -m fuzzyavoid.ros.node1``
and the client ``ros1_client.py`` (beside this file), which publishes ``/scan``, ``/odom`` and
``/goal`` and records the ``/cmd_vel`` twists that come back. Every process runs in its own
process group and is killed with its group at the end.

Which Python runs the ROS processes: ``rospy`` comes from the system's packages (Debian:
``python3-rospy`` ...) and is installed for the system interpreter, ``/usr/bin/python3``, which
does not see the test's virtual environment. The node is therefore run by that interpreter with
``PYTHONPATH`` set to a temporary folder holding only a link to the ``fuzzyavoid`` package the
tests import (an installed wheel or the source tree of an editable install). Its compiled
extension imports in any CPython of the same minor version, and NumPy comes from the system
(``python3-numpy``). A probe checks all that first. ``FUZZYAVOID_ROS1_PYTHON`` names another
interpreter. Set up the system packages with ``scripts/ci-setup.sh``.

Skipped when ROS 1 or that interpreter is missing, failed instead when ``CI=true``.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
import xmlrpc.client
from pathlib import Path

import fuzzyavoid
import fuzzyavoid.ros.convert
import fuzzyavoid.ros.core
import pytest

HERE = Path(__file__).resolve().parent
CLIENT = HERE / "ros1_client.py"
ROS_PYTHON = os.environ.get("FUZZYAVOID_ROS1_PYTHON", "/usr/bin/python3")
SYSTEM_PATH = "/usr/bin:/bin:/usr/sbin:/sbin"
SCAN_TIMEOUT = 0.5
PHASE_TIME = 3.0
PHASES = ("no_goal", "free", "wall", "stale")


def _unavailable(reason: str) -> None:
    if os.environ.get("CI", "").strip().lower() == "true":
        pytest.fail(f"{reason} (CI=true: ROS 1 is required; run scripts/ci-setup.sh first)")
    pytest.skip(reason)


def _kill_group(proc: subprocess.Popen, grace: float = 10.0) -> None:
    """SIGINT the process group, then SIGKILL it if it has not exited within ``grace``."""
    if proc.poll() is not None:
        return
    for sig, wait in ((signal.SIGINT, grace), (signal.SIGKILL, 5.0)):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            return
        try:
            proc.wait(timeout=wait)
            return
        except subprocess.TimeoutExpired:
            continue


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.fixture(scope="module")
def ros_env(tmp_path_factory) -> dict[str, str]:
    """Environment for the ROS processes (without the master URI); skips if ROS 1 is missing."""
    roscore = shutil.which("roscore", path=SYSTEM_PATH + os.pathsep + os.environ.get("PATH", ""))
    if roscore is None:
        _unavailable("ROS 1 is not installed: no roscore (Debian: apt-get install ros-core)")
    if not os.access(ROS_PYTHON, os.X_OK):
        _unavailable(f"no Python interpreter for the ROS 1 node at {ROS_PYTHON}")
    root = tmp_path_factory.mktemp("ros1")
    shim = root / "pythonpath"
    shim.mkdir()
    (shim / "fuzzyavoid").symlink_to(Path(fuzzyavoid.__file__).resolve().parent)
    env = {
        k: v
        for k, v in os.environ.items()
        if not k.startswith("ROS_") and k not in ("PYTHONPATH", "PYTHONHOME", "VIRTUAL_ENV")
    }
    env.update(
        PATH=SYSTEM_PATH + os.pathsep + env.get("PATH", ""),
        PYTHONPATH=str(shim),
        PYTHONDONTWRITEBYTECODE="1",
        ROS_IP="127.0.0.1",
        ROS_HOME=str(root / "home"),
        ROS_LOG_DIR=str(root / "log"),
    )
    probe = subprocess.run(
        [
            ROS_PYTHON,
            "-c",
            "import rospy, sensor_msgs.msg, nav_msgs.msg, geometry_msgs.msg;"
            "import fuzzyavoid._core, fuzzyavoid.ros.node1",
        ],
        env=env,
        capture_output=True,
        text=True,
        timeout=60,
    )
    if probe.returncode != 0:
        tail = probe.stderr.strip().splitlines()[-1:] or ["(no output)"]
        _unavailable(
            f"{ROS_PYTHON} cannot import rospy, the messages and fuzzyavoid "
            f"({tail[0]}); the test runs Python {sys.version_info[0]}.{sys.version_info[1]}"
        )
    return env


@pytest.fixture(scope="module")
def master(ros_env):
    """A running roscore on a free loopback port; yields the environment with its URI."""
    port = _free_port()
    env = dict(ros_env, ROS_MASTER_URI=f"http://127.0.0.1:{port}")
    log = open(Path(env["ROS_HOME"]).parent / "roscore.log", "w")  # noqa: SIM115
    proc = subprocess.Popen(
        ["roscore", "-p", str(port)],
        env=env,
        stdin=subprocess.DEVNULL,
        stdout=log,
        stderr=subprocess.STDOUT,
        start_new_session=True,
    )
    try:
        server = xmlrpc.client.ServerProxy(env["ROS_MASTER_URI"])
        deadline = time.monotonic() + 30.0
        while True:
            if proc.poll() is not None:
                pytest.fail(f"roscore exited with status {proc.returncode}, see {log.name}")
            try:
                code, _, _ = server.getSystemState("/fuzzyavoid_test")
                if code == 1:
                    break
            except OSError:
                pass
            if time.monotonic() > deadline:
                pytest.fail(f"roscore did not come up within 30 s, see {log.name}")
            time.sleep(0.2)
        yield env
    finally:
        _kill_group(proc)
        log.close()


def _run_scenario(env: dict[str, str], node_args: list[str]) -> dict:
    """Start the node with ``node_args``, run the client, return the client's JSON output."""
    node_log = open(Path(env["ROS_HOME"]).parent / "node.log", "a")  # noqa: SIM115
    node = subprocess.Popen(
        [ROS_PYTHON, "-m", "fuzzyavoid.ros.node1", *node_args],
        env=env,
        stdin=subprocess.DEVNULL,
        stdout=node_log,
        stderr=subprocess.STDOUT,
        start_new_session=True,
    )
    client = None
    try:
        client = subprocess.Popen(
            [ROS_PYTHON, str(CLIENT), "--phase-time", str(PHASE_TIME)],
            env=env,
            stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            start_new_session=True,
        )
        try:
            out, err = client.communicate(timeout=90)
        except subprocess.TimeoutExpired:
            pytest.fail("the ROS 1 test client did not finish within 90 s")
        assert node.poll() is None, (
            f"the node exited early ({node.returncode}), see {node_log.name}"
        )
        assert client.returncode == 0, f"client failed ({client.returncode}): {out} {err[-2000:]}"
        return json.loads(out.strip().splitlines()[-1])
    finally:
        if client is not None:
            _kill_group(client, grace=5.0)
        _kill_group(node)
        node_log.close()


def _window(data: dict, phase: str, skip: float) -> list[list]:
    start, end = data["phases"][phase]
    rows = [r for r in data["twists"] if start + skip <= r[0] <= end]
    assert len(rows) >= 5, f"only {len(rows)} twists in phase {phase!r}: {data['twists']}"
    return rows


def _check_common(data: dict, v_max: float) -> None:
    for _, _, lx, ly, az in data["twists"]:
        assert all(math.isfinite(v) for v in (lx, ly, az))
        assert math.hypot(lx, ly) <= v_max + 1e-6
        assert abs(az) <= math.radians(60.0) + 1e-6
    for row in _window(data, "no_goal", 0.3):
        assert row[2:] == [0.0, 0.0, 0.0], f"moving without a goal: {row}"
    for row in _window(data, "stale", SCAN_TIMEOUT + 0.4):
        assert row[2:] == [0.0, 0.0, 0.0], f"moving on a stale scan: {row}"


def test_node_drives_stops_and_avoids(master):
    data = _run_scenario(master, ["__name:=fuzzyavoid"])
    _check_common(data, 0.5)
    # free space, goal 3 m ahead in the robot frame (odometry yaw 90 deg): straight ahead, the
    # speed rising by at most a_max dt = 0.05 m/s per cycle from rest (the default mode's
    # dynamic window; the odometry's twist follows the command), then at full speed
    rows = _window(data, "free", 0.0)
    for (_, _, lx0, ly0, _), (_, _, lx, ly, az) in zip(rows, rows[1:]):
        assert math.hypot(lx - lx0, ly - ly0) <= 0.05 + 1e-6, (lx0, lx)
        assert abs(ly) < 0.05 and az == 0.0, (lx, ly, az)
    for _, _, lx, ly, az in _window(data, "free", 1.6):
        assert lx > 0.4, (lx, ly, az)
    # wall 1.5 m ahead, goal behind it: slows down or moves off the straight line
    for _, _, lx, ly, _ in _window(data, "wall", 0.5):
        speed, heading = math.hypot(lx, ly), math.atan2(ly, lx)
        assert speed < 0.5 - 1e-3 or abs(heading) > math.radians(5.0), (lx, ly)
    # the default mode plans: /plan in the odometry frame from the robot (1, 1) to the goal
    # (1, 4), straight in free space and round the wall once it is seen
    plans = {phase: [p for p in data["plans"] if p[1] == phase and p[3]] for phase in PHASES}
    assert plans["free"] and plans["wall"], [(p[1], len(p[3])) for p in data["plans"]]
    for _, _, frame, xy in plans["free"] + plans["wall"]:
        assert frame == "odom"
        assert math.dist(xy[0], (1.0, 1.0)) < 0.1 and math.dist(xy[-1], (1.0, 4.0)) < 0.1, xy
    last = plans["wall"][-1][3]
    assert max(abs(x - 1.0) for x, _ in last) > 0.5, f"the plan goes through the wall: {last}"
    # /footprint: the arm robot at 45/45 deg, then (the client's /joint_states at the start of
    # the wall phase) with its left arm at 90 deg
    arm = fuzzyavoid.ros.core.ARM_ROBOT_45
    _check_footprint(data, "free", [tuple(c) for c in arm])
    moved = fuzzyavoid.Footprint.circles([tuple(c) for c in arm])
    left = fuzzyavoid.ros.core.CoreConfig().make_footprint().with_arm_angle_deg(0, 90.0)
    assert moved.circle_array().tolist() != left.circle_array().tolist()
    _check_footprint(data, "stale", [tuple(c) for c in left.circle_array().tolist()])


def _check_footprint(data: dict, phase: str, circles: list[tuple[float, float, float]]) -> None:
    """The last /footprint of ``phase``: the outline of ``circles`` in base_link."""
    assert phase in data["footprints"], f"no /footprint in {phase}: {list(data['footprints'])}"
    frame, points = data["footprints"][phase]
    assert frame == "base_link" and len(points) >= 3
    want = fuzzyavoid.ros.convert.footprint_outline(circles)
    assert len(points) == len(want), (points, want)
    assert all(math.dist(p, q) < 1e-6 for p, q in zip(points, want)), (points, want)


def test_node_parameters_paper_mode_one_circle(master):
    data = _run_scenario(
        master,
        ["__name:=fuzzyavoid_paper", "_mode:=paper", "_footprint:=[0.0, 0.0, 0.3]", "_v_max:=0.4"],
    )
    _check_common(data, 0.4)
    for _, _, lx, ly, _ in _window(data, "free", 0.5):
        assert lx > 0.3 and abs(ly) < 0.05, (lx, ly)
    for _, _, lx, ly, _ in _window(data, "wall", 0.5):
        speed, heading = math.hypot(lx, ly), math.atan2(ly, lx)
        assert speed < 0.4 - 1e-3 or abs(heading) > math.radians(5.0), (lx, ly)
    # the paper mode has no planner: no /plan; the footprint is the one circle (it has no arms:
    # the client's /joint_states move nothing)
    assert data["plans"] == []
    for phase in ("free", "stale"):
        _check_footprint(data, phase, [(0.0, 0.0, 0.3)])
