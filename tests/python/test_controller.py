"""Controller: Table 2 snapshots (paper section 4.1), invariants (docs/ALGORITHM.md, "Command and
explain()"), explain(), bad input."""

from __future__ import annotations

import math

import fuzzyavoid as fa
import numpy as np
import pytest
from helpers import arm_robot, scan_circles, situations
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

REFERENCE = {
    "A1": 77.0,
    "A2": 0.0,
    "A3": -74.5,
    "A4": -2.5,
    "A5": 67.0,
    "A6": -73.5,
    "A7": -1.5,
    "B1": 67.0,
    "B2": -1.0,
}
PASS = {"A2", "A4", "A7", "B2"}
INC = 2 * math.pi / 1440


def wrap_deg(a: float) -> float:
    return (a + 180.0) % 360.0 - 180.0


@pytest.mark.parametrize("name,fp,psi,gap", situations())
def test_table2_first_cycle_heading(name: str, fp: fa.Footprint, psi: float, gap: float) -> None:
    y = gap / 2 + 0.40
    ranges = scan_circles([(1.5, y, 0.40), (1.5, -y, 0.40)], (0.0, 0.0, math.radians(psi)))
    p = math.radians(psi)
    goal = (3.0 * math.cos(p), -3.0 * math.sin(p))
    ctrl = fa.Controller(fp, fa.Params(mode="paper"))
    cmd = ctrl.step_scan(ranges, -math.pi, INC, goal, range_max=4.0)
    world = wrap_deg(math.degrees(cmd.heading) + psi)
    assert world == pytest.approx(REFERENCE[name], abs=1.0)
    if name in PASS:
        assert abs(world) <= 3.0
    else:
        assert abs(world) > 45.0


def test_points_and_scan_give_the_same_command() -> None:
    fp = arm_robot(45, 45)
    ranges = scan_circles([(1.5, 1.0, 0.4), (1.5, -1.0, 0.4)], (0.0, 0.0, 0.0))
    a = -math.pi + INC * np.arange(1440)
    ok = np.isfinite(ranges)
    pts = np.column_stack([ranges[ok] * np.cos(a[ok]), ranges[ok] * np.sin(a[ok])])
    c1 = fa.Controller(fp, fa.Params(mode="paper")).step_scan(ranges, -math.pi, INC, (3.0, 0.0))
    c2 = fa.Controller(fp, fa.Params(mode="paper")).step(pts, (3.0, 0.0))
    assert (c1.heading, c1.speed, c1.omega, c1.gaps) == (c2.heading, c2.speed, c2.omega, c2.gaps)


def test_explain_holds_every_membership_function() -> None:
    fp = arm_robot(45, 45)
    ctrl = fa.Controller(fp, fa.Params(mode="paper", directions=360))
    ranges = scan_circles([(1.5, 0.75, 0.4), (1.5, -0.75, 0.4)], (0.0, 0.0, 0.0))
    a = -math.pi + INC * np.arange(1440)
    ok = np.isfinite(ranges)
    pts = np.column_stack([ranges[ok] * np.cos(a[ok]), ranges[ok] * np.sin(a[ok])])
    mf = ctrl.explain(pts, (3.0, 0.0))
    keys = [
        "phi",
        "t_mu_O",
        "t_mu_G",
        "t_mu_mix",
        "r_mu_M",
        "r_mu_E",
        "r_mu_O",
        "r_mu_G",
        "r_mu_mix",
        "w_E",
    ]
    for k in keys:
        assert mf[k].shape == (360,), k
    assert np.allclose(mf["t_mu_mix"], mf["t_mu_G"] * mf["t_mu_O"])
    assert np.allclose(mf["r_mu_mix"], np.maximum(mf["r_mu_G"], mf["r_mu_O"]))
    cmd = mf["command"]
    k = int(np.argmin(np.abs(mf["phi"] - cmd.heading)))
    assert cmd.speed == pytest.approx(mf["t_mu_mix"][k] * 0.5)
    assert cmd.speed == pytest.approx(mf["t_mu_mix"].max() * 0.5)
    # the gate is closed here (1.2 m gap, robot 1.35 wide facing forward): rotational MFs built
    assert not cmd.gate_open
    assert mf["w_E"].max() > 0
    # rotation off: every rotational array is zero, omega = turn = 0
    off = fa.Controller(fp, fa.Params(mode="paper", directions=360, rotation=False))
    mf2 = off.explain(pts, (3.0, 0.0))
    for k in ["r_mu_M", "r_mu_E", "r_mu_O", "r_mu_G", "r_mu_mix", "w_E"]:
        assert not mf2[k].any(), k
    assert mf2["command"].omega == 0.0 and mf2["command"].turn == 0.0


def test_gate_open_in_free_space_turns_towards_the_goal() -> None:
    ctrl = fa.Controller(arm_robot(45, 45), fa.Params(mode="paper"))
    cmd = ctrl.step(np.empty((0, 2)), (0.0, 3.0))
    assert cmd.gate_open
    assert cmd.heading == pytest.approx(math.pi / 2)
    assert cmd.turn == pytest.approx(math.pi / 2)
    assert cmd.omega == pytest.approx(math.radians(60) / 2)
    mf = ctrl.memberships()
    assert not mf["r_mu_O"].any() and not mf["w_E"].any()


def test_goal_at_the_robot_gives_zero_command() -> None:
    ctrl = fa.Controller(arm_robot(45, 45), fa.Params(mode="paper"))
    cmd = ctrl.step([[1.0, 1.0]], (0.0, 0.0))
    assert (cmd.vx, cmd.vy, cmd.omega, cmd.speed) == (0.0, 0.0, 0.0, 0.0)


def test_set_footprint_changes_the_decision() -> None:
    # A5 (arms 0/0, psi 90): detour; the same scene with arms 45/45 (A7): pass
    y = 1.20 / 2 + 0.40
    ranges = scan_circles([(1.5, y, 0.40), (1.5, -y, 0.40)], (0.0, 0.0, math.pi / 2))
    goal = (0.0, -3.0)
    ctrl = fa.Controller(arm_robot(0, 0), fa.Params(mode="paper"))
    c5 = ctrl.step_scan(ranges, -math.pi, INC, goal)
    ctrl.set_footprint(arm_robot(45, 45))
    c7 = ctrl.step_scan(ranges, -math.pi, INC, goal)
    assert abs(wrap_deg(math.degrees(c5.heading) + 90)) > 45
    assert abs(wrap_deg(math.degrees(c7.heading) + 90)) <= 3
    assert ctrl.footprint.min_width() == pytest.approx(0.78, abs=0.005)
    ctrl.set_arm_angle(0, 0.0)
    assert ctrl.footprint.arms[0].angle == 0.0


@pytest.mark.parametrize(
    "kwargs,field",
    [
        ({"safe_distance": -0.1}, "safe_distance"),
        ({"t_eta": 1.0}, "t_eta"),
        ({"r_eta": -0.1}, "r_eta"),
        ({"directions": 722}, "directions"),
        ({"directions": 4}, "directions"),
        ({"v_max": -1.0}, "v_max"),
        ({"v_max": float("nan")}, "v_max"),
        ({"omega_max": 0.0}, "omega_max"),
        ({"t_threshold": 0.0}, "t_threshold"),
        ({"r_threshold": -2.0}, "r_threshold"),
        ({"mode": "fast"}, "mode"),
    ],
)
def test_params_validation(kwargs: dict, field: str) -> None:
    with pytest.raises(ValueError, match=field):
        fa.Params(**kwargs)


def test_t_threshold_must_exceed_the_footprint() -> None:
    # max l_R of the 45/45 arm robot is 0.71; + d_s 0.2 = 0.91
    with pytest.raises(ValueError, match="t_threshold"):
        fa.Controller(arm_robot(45, 45), fa.Params(t_threshold=0.9))
    ctrl = fa.Controller(arm_robot(45, 45), fa.Params(t_threshold=1.0))
    with pytest.raises(ValueError, match="t_threshold"):
        ctrl.set_footprint(fa.Footprint.circles([(0.0, 0.0, 1.0)]))
    assert ctrl.footprint.max_width() == pytest.approx(1.35, abs=0.005)  # unchanged


@pytest.mark.parametrize(
    "points,exc,arg",
    [
        (np.zeros((4, 3)), ValueError, "points"),
        (np.zeros(4) + 1.0, ValueError, "points"),
        (np.array([[1.0, np.nan]]), ValueError, "points"),
        (np.array([[1.0, np.inf]]), ValueError, "points"),
        (np.array([[1 + 2j, 0]]), TypeError, "points"),
        (np.array([["a", "b"]]), TypeError, "points"),
    ],
)
def test_bad_points(points: np.ndarray, exc: type, arg: str) -> None:
    ctrl = fa.Controller(arm_robot(45, 45))
    with pytest.raises(exc, match=arg):
        ctrl.step(points, (3.0, 0.0))


def test_bad_goal_and_scan_parameters() -> None:
    ctrl = fa.Controller(arm_robot(45, 45))
    with pytest.raises(ValueError, match="goal"):
        ctrl.step([[1.0, 1.0]], (float("nan"), 0.0))
    with pytest.raises(TypeError, match="goal"):
        ctrl.step([[1.0, 1.0]], (1.0, 2.0, 3.0))
    r = np.ones(10)
    for kw, arg in [
        ({"angle_min": float("nan")}, "angle_min"),
        ({"angle_increment": float("inf")}, "angle_increment"),
        ({"angle_increment": 0.0}, "angle_increment"),
        ({"range_min": float("nan")}, "range_min"),
        ({"range_max": float("nan")}, "range_max"),
        ({"range_min": 5.0, "range_max": 4.0}, "range_min"),
    ]:
        args = {"angle_min": 0.0, "angle_increment": 0.1, **kw}
        with pytest.raises(ValueError, match=arg):
            ctrl.step_scan(
                r, args.pop("angle_min"), args.pop("angle_increment"), (3.0, 0.0), **args
            )
    with pytest.raises(ValueError, match="ranges"):
        ctrl.step_scan(np.ones((3, 2)), 0.0, 0.1, (3.0, 0.0))


def test_conversions_are_documented_and_correct() -> None:
    ctrl = fa.Controller(arm_robot(45, 45), fa.Params(mode="paper"))
    pts = np.array([[0.9, 0.1], [1.0, -0.3], [-0.5, 0.8]])
    ref = ctrl.step(pts, (3.0, 0.0)).as_dict()
    for variant in [
        np.asfortranarray(pts),
        pts.tolist(),
        np.hstack([pts, pts])[:, :2],
    ]:
        assert (
            fa.Controller(arm_robot(45, 45), fa.Params(mode="paper"))
            .step(variant, (3.0, 0.0))
            .as_dict()
            == ref
        )
    # float32-rounded points: the same fuzzy command, a clearance within the rounding
    rounded = fa.Controller(arm_robot(45, 45), fa.Params(mode="paper")).step(
        pts.astype(np.float32).astype(np.float64), (3.0, 0.0)
    )
    got = rounded.as_dict()
    assert got.pop("clearance") == pytest.approx(ref.pop("clearance"), abs=1e-6)
    assert got == ref
    f32 = ctrl.step(pts.astype(np.float32), (3.0, 0.0))
    assert f32.speed == pytest.approx(ref["speed"], abs=1e-6)


points_strategy = arrays(
    np.float64,
    st.tuples(st.integers(0, 60), st.just(2)),
    elements=st.floats(-3.0, 3.0, allow_nan=False, allow_infinity=False),
)


@settings(max_examples=150, deadline=None)
@given(
    points=points_strategy,
    gx=st.floats(-5, 5),
    gy=st.floats(-5, 5),
    mode=st.sampled_from(["paper", "default"]),
    seed=st.integers(0, 2**32 - 1),
)
def test_invariants(points: np.ndarray, gx: float, gy: float, mode: str, seed: int) -> None:
    params = fa.Params(mode=mode, directions=360)
    ctrl = fa.Controller(arm_robot(90, 0), params)
    cmd = ctrl.step(points, (gx, gy))
    vals = [cmd.vx, cmd.vy, cmd.omega, cmd.heading, cmd.speed, cmd.turn]
    assert all(math.isfinite(v) for v in vals)
    assert 0.0 <= cmd.speed <= params.v_max + 1e-12
    assert abs(cmd.omega) <= params.omega_max + 1e-12
    # the safety layer only slows the fuzzy speed down; from rest, the default mode's dynamic
    # window gives at most what the base reaches in one cycle (a_max dt = 0.05 m/s)
    v = math.hypot(cmd.vx, cmd.vy)
    assert v <= (cmd.speed if mode == "paper" else min(cmd.speed, 0.05)) + 1e-12
    # order independence (up to exact ties, which random floats do not produce)
    perm = np.random.default_rng(seed).permutation(len(points))
    again = fa.Controller(arm_robot(90, 0), params).step(points[perm], (gx, gy))
    assert again.as_dict() == cmd.as_dict()
