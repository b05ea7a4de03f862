"""The NumPy baseline of the paper mode (benches/numpy_baseline.py) agrees with the Rust
controller: same heading, speed and turn to within one direction bin, on the paper-4.1 Table 2
snapshots and on scans taken in the paper-4.2 corridor and the slalom."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import fuzzyavoid as fa
import numpy as np
import pytest
from fuzzyavoid import _core
from fuzzyavoid.scenario import load_builtin

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benches"))
from numpy_baseline import Baseline  # noqa: E402


def scan_points(name: str, pose=None):
    """Robot-frame points of the first scan of built-in scenario `name` (optionally from another
    start pose), its footprint and the goal in the robot frame."""
    sc = load_builtin(name)
    start = pose if pose is not None else sc.start
    params = fa.Params(mode="paper")
    sim = _core.Simulator(
        sc.footprint(),
        params,
        [o.to_sim() for o in sc.obstacles],
        start,
        sc.goal,
        **sc.simulator_kwargs(),
    )
    sim.step()
    r = np.asarray(sim.scan())
    a = np.asarray(sim.scan_angles())
    ok = np.isfinite(r)
    pts = np.stack([r[ok] * np.cos(a[ok]), r[ok] * np.sin(a[ok])], axis=1)
    x, y, yaw = start
    gx, gy = sc.goal[0] - x, sc.goal[1] - y
    goal = (math.cos(yaw) * gx + math.sin(yaw) * gy, -math.sin(yaw) * gx + math.cos(yaw) * gy)
    return pts, sc.footprint(), goal


SNAPSHOTS = [f"paper-4.1-{s}" for s in ("A1", "A2", "A3", "A4", "A5", "A6", "A7", "B1", "B2")]
CORRIDOR = [
    ("paper-4.2", None),
    ("paper-4.2", (2.8, -0.2, 0.0)),
    ("paper-4.2", (3.6, -0.55, math.radians(72))),
    ("slalom", (3.0, -0.2, 0.3)),
]


def close_bins(a: float, b: float, n: int) -> bool:
    return abs(math.remainder(a - b, 2 * math.pi)) <= 2 * math.pi / n + 1e-9


@pytest.mark.parametrize("n", [360, 720])
@pytest.mark.parametrize("scene", SNAPSHOTS + CORRIDOR, ids=str)
def test_baseline_matches_rust(scene, n):
    name, pose = (scene, None) if isinstance(scene, str) else scene
    pts, fp, goal = scan_points(name, pose)
    ctrl = fa.Controller(fp, fa.Params(mode="paper", directions=n))
    cmd = ctrl.step(pts, goal)
    base = Baseline(circles=np.asarray(fp.circle_array()), directions=n)
    ref = base.step(pts, goal)
    assert close_bins(cmd.heading, ref["heading"], n), (cmd.heading, ref["heading"])
    assert close_bins(cmd.turn, ref["turn"], n), (cmd.turn, ref["turn"])
    # the speed is the mix at the chosen bin: equal when the bins are, else a neighbour's
    tol = 1e-9 if cmd.heading == pytest.approx(ref["heading"], abs=1e-12) else 0.02
    assert cmd.speed == pytest.approx(ref["speed"], abs=tol)
    assert cmd.gate_open == ref["gate_open"]
    assert cmd.gaps == ref["gaps"]
