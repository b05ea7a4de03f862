"""Replay of the real CARMEN logs (``examples/replay_carmen.py``): bounds and a safety property.

Both logs are replayed in full (Intel: 910 scans, fr079: 4,791 scans; a few seconds each) with
the paper's arm robot at 45/45 deg and the goal 3 m ahead, in both modes.

Safety, checked here with geometry of its own (not the controller's): for the commanded
translation ``v = (vx, vy)`` and the scan's points in the robot frame, ``D`` is the distance the
footprint (its circles, not inflated by ``d_s``) can travel along ``v`` before some circle touches
a point (0 if a point already inside a circle would be pushed deeper). The command is safe when
the robot can stop before contact under the acceleration limit,

    |v| = 0   or   D >= |v|^2 / (2 a_max) + |v| dt + margin,

with ``a_max = 0.5 m/s^2``, ``dt = 0.1 s`` (one cycle at the commanded speed before braking) and
``margin = 0.05 m``. The logs were recorded by a smaller robot than the arm robot, so in about a
quarter of the Intel scans and 40 % of the fr079 scans some point lies inside the arm robot's
footprint; the default mode must be safe on every scan all the same. Mode ``paper`` scores a
direction by ``|P_j| - l_R(phi)`` (eq. 3), not by the travel distance, and does move slowly
(below 0.07 m/s) toward points that already touch an arm; it is held to the property on every
scan whose footprint clearance is at least ``d_s / 2``.
"""

from __future__ import annotations

import importlib.util
import math
import sys
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest
from fuzzyavoid.io import read_carmen

REPO_ROOT = Path(__file__).resolve().parent.parent.parent
EXAMPLE = REPO_ROOT / "examples" / "replay_carmen.py"

A_MAX = 0.5  # m/s^2
DT = 0.1  # s
MARGIN = 0.05  # m
EXPECTED_SCANS = {"intel": 910, "fr079": 4791}
LOGS = ("intel", "fr079")
MODES = ("default", "paper")


def _load_example() -> ModuleType:
    name = "_fuzzyavoid_example_replay_carmen"
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, EXAMPLE)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # dataclasses look the module up here
    spec.loader.exec_module(module)
    return module


def arm_circles_45() -> np.ndarray:
    """The arm robot's circles at 45/45 deg from the paper's geometry: (x, y, r) rows."""
    c, s = math.cos(math.radians(45.0)), math.sin(math.radians(45.0))
    return np.array(
        [
            [0.0, 0.0, 0.35],
            [0.25 * c, 0.25 + 0.25 * s, 0.25],
            [0.25 * c, -0.25 - 0.25 * s, 0.25],
        ]
    )


def scan_points(scan) -> np.ndarray:
    """Robot-frame points of the valid beams of a CARMEN scan, (M, 2)."""
    r = np.asarray(scan.ranges, dtype=np.float64)
    a = scan.angle_min + scan.angle_increment * np.arange(r.shape[0]) + scan.mount[2]
    ok = np.isfinite(r) & (r >= scan.range_min) & (r <= scan.range_max)
    return np.column_stack(
        (r[ok] * np.cos(a[ok]) + scan.mount[0], r[ok] * np.sin(a[ok]) + scan.mount[1])
    )


def travel_to_contact(points: np.ndarray, circles: np.ndarray, phi: float) -> float:
    """Distance the footprint can translate along ``phi`` before a circle touches a point.

    0 when a point inside a circle would move deeper into it; +inf when nothing is in the way.
    """
    if points.shape[0] == 0:
        return math.inf
    u = np.array([math.cos(phi), math.sin(phi)])
    q = points[None, :, :] - circles[:, None, :2]  # (C, M, 2): point relative to circle centre
    r = circles[:, 2][:, None]
    along = q @ u
    cross = q[..., 0] * u[1] - q[..., 1] * u[0]
    inside = (q * q).sum(axis=-1) <= r * r
    if np.any(inside & (along > 0.0)):
        return 0.0
    hit = ~inside & (np.abs(cross) < r) & (along > 0.0)
    if not hit.any():
        return math.inf
    t = along[hit] - np.sqrt(np.maximum(r * r - cross * cross, 0.0)[hit])
    return float(t.min())


def clearance(points: np.ndarray, circles: np.ndarray) -> float:
    """Smallest distance from a point to the footprint (negative: inside a circle)."""
    if points.shape[0] == 0:
        return math.inf
    d = np.hypot(points[None, :, 0] - circles[:, None, 0], points[None, :, 1] - circles[:, None, 1])
    return float((d - circles[:, 2][:, None]).min())


def stopping_distance(v: float) -> float:
    return v * v / (2.0 * A_MAX) + v * DT + MARGIN


@pytest.fixture(scope="module")
def example() -> ModuleType:
    return _load_example()


@pytest.fixture(scope="module")
def replays(carmen_logs, example):
    """Replay results, computed once per (log, mode)."""
    cache: dict[tuple[str, str], object] = {}

    def get(log: str, mode: str):
        key = (log, mode)
        if key not in cache:
            cache[key] = example.replay(carmen_logs[log], mode)
        return cache[key]

    return get


def test_footprint_matches_paper_geometry(example):
    fp = example.arm_robot()
    np.testing.assert_allclose(np.asarray(fp.circle_array()), arm_circles_45(), atol=1e-12)
    assert fp.max_width() == pytest.approx(1.35, abs=0.005)
    assert fp.min_width() == pytest.approx(0.78, abs=0.005)


def test_travel_to_contact_geometry():
    one = np.array([[0.0, 0.0, 0.5]])
    ahead = np.array([[2.0, 0.0]])
    assert travel_to_contact(ahead, one, 0.0) == pytest.approx(1.5)
    assert travel_to_contact(ahead, one, math.pi) == math.inf
    # grazing: 0.3 off the axis touches after 2 - sqrt(0.25 - 0.09) = 1.6
    assert travel_to_contact(np.array([[2.0, 0.3]]), one, 0.0) == pytest.approx(1.6)
    assert travel_to_contact(np.array([[2.0, 0.6]]), one, 0.0) == math.inf
    inside = np.array([[0.2, 0.0]])
    assert travel_to_contact(inside, one, 0.0) == 0.0
    assert travel_to_contact(inside, one, math.pi) == math.inf  # moving away from it
    assert clearance(ahead, one) == pytest.approx(1.5)
    assert clearance(inside, one) == pytest.approx(-0.3)


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("log", LOGS)
def test_replay_commands_bounded(replays, log, mode):
    res = replays(log, mode)
    assert res.scans == EXPECTED_SCANS[log]
    cols = {
        "vx": res.vx,
        "vy": res.vy,
        "omega": res.omega,
        "speed": res.speed,
        "heading": res.heading,
    }
    for name, values in cols.items():
        assert np.isfinite(values).all(), f"{name} has non-finite values"
    v_max, omega_max = res.params.v_max, res.params.omega_max
    assert (res.speed >= 0.0).all()
    assert res.speed.max() <= v_max + 1e-12
    assert np.abs(res.omega).max() <= omega_max + 1e-12
    # the safety layer only slows the fuzzy speed down in paper mode; the default mode's dynamic
    # window moves from the last command towards it (a replay gives no odometry velocity)
    v = np.hypot(res.vx, res.vy)
    assert v.max() <= v_max + 1e-12
    if mode == "paper":
        assert (v <= res.speed + 1e-9).all()
    assert np.isfinite(res.latency).all() and (res.latency > 0).all()
    # real data is no empty corridor: the robot both drives and stops somewhere in each log
    assert (res.speed > 0.25).any() and (res.speed == 0.0).any()


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("log", LOGS)
def test_replay_safety(replays, carmen_logs, log, mode):
    res = replays(log, mode)
    circles = arm_circles_45()
    min_clearance = res.params.safe_distance / 2.0 if mode == "paper" else -math.inf
    checked = moving = 0
    worst = math.inf
    failures: list[str] = []
    for k, scan in enumerate(read_carmen(carmen_logs[log])):
        v = math.hypot(res.vx[k], res.vy[k])
        if v == 0.0:
            continue
        moving += 1
        pts = scan_points(scan)
        if clearance(pts, circles) < min_clearance:
            continue
        checked += 1
        d = travel_to_contact(pts, circles, math.atan2(res.vy[k], res.vx[k]))
        slack = d - stopping_distance(v)
        worst = min(worst, slack)
        if slack < 0.0 and len(failures) < 5:
            failures.append(
                f"scan {k}: |v| {v:.3f} m/s, free {d:.3f} m, needs {stopping_distance(v):.3f} m"
            )
    assert k + 1 == EXPECTED_SCANS[log]
    assert checked >= 0.5 * moving > 0
    assert not failures, f"{log} mode {mode}: unsafe commands: " + "; ".join(failures)
    assert worst >= 0.0


def test_example_cli_writes_plot(carmen_logs, example, tmp_path, capsys):
    pytest.importorskip("matplotlib")
    out = tmp_path / "replay.png"
    rc = example.main([str(carmen_logs["intel"]), "--max-scans", "40", "--plot", str(out)])
    assert rc == 0
    text = capsys.readouterr().out
    assert "40 scans, mode default" in text
    assert "median" in text and "p99" in text
    assert out.is_file() and out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_example_cli_bad_file(example, tmp_path, capsys):
    rc = example.main([str(tmp_path / "missing.log")])
    assert rc == 2
    assert "replay_carmen:" in capsys.readouterr().err
