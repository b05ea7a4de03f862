"""Every row of docs/BAD_INPUT.md (the Python side; the Rust side is tests/bad_input.rs).

Test ids are the row ids of the table (A1, B3, ...). A rejected input must raise the documented
exception with a message that starts with the argument's name; an accepted odd input must have
the documented behaviour.
"""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path
from typing import Any, Callable

import fuzzyavoid as fa
import numpy as np
import pytest
from fuzzyavoid.cli import main
from fuzzyavoid.scenario import Scenario, ScenarioError
from helpers import arm_robot, scan_circles

INC = 2 * math.pi / 1440
GOAL = (3.0, 0.0)
PTS = np.array([[0.9, 0.1], [1.0, -0.3], [-0.5, 0.8], [1.2, 0.9]])


def ctrl(mode: str = "default", **kw: Any) -> fa.Controller:
    return fa.Controller(arm_robot(45, 45), fa.Params(mode=mode, **kw))


def cmd_tuple(c: fa.Command) -> tuple:
    return (c.vx, c.vy, c.omega, c.heading, c.speed, c.turn, c.gate_open, c.gaps)


def finite_command(c: fa.Command, v_max: float = 0.5, omega_max: float = math.pi / 3) -> None:
    for v in (c.vx, c.vy, c.omega, c.heading, c.speed, c.turn):
        assert math.isfinite(v)
    assert 0.0 <= c.speed <= v_max + 1e-12
    assert abs(c.omega) <= omega_max + 1e-12


def raises(exc: type[BaseException], arg: str, fn: Callable[[], Any]) -> BaseException:
    """``fn()`` raises ``exc`` whose message starts with ``arg`` (the argument's name)."""
    with pytest.raises(exc) as info:
        fn()
    assert type(info.value) is exc, f"{type(info.value).__name__}: {info.value}"
    assert str(info.value).startswith(arg), str(info.value)
    return info.value


def free_space(goal: tuple[float, float] = GOAL) -> tuple:
    return cmd_tuple(ctrl().step(np.empty((0, 2)), goal))


# ---- A: point arrays


@pytest.mark.parametrize(
    "points",
    [
        pytest.param(PTS.astype(complex), id="A1-complex"),
        pytest.param(PTS.astype(bool), id="A2-bool"),
        pytest.param(PTS.astype(str), id="A3-str"),
        pytest.param(PTS.astype(object), id="A4-object"),
        pytest.param(None, id="A4-None"),
        pytest.param([[1.0, "x"]], id="A4-mixed-list"),
        pytest.param(np.zeros((2, 2), dtype="datetime64[s]"), id="A5-datetime"),
        pytest.param(np.zeros(3, dtype=[("x", "f8"), ("y", "f8")]), id="A5-structured"),
        pytest.param(np.ma.masked_array(PTS, mask=np.zeros_like(PTS)), id="A6-masked"),
        pytest.param([[1.0, 2.0], [3.0]], id="A7-ragged"),
    ],
)
def test_points_of_a_wrong_dtype_are_type_errors(points: Any) -> None:
    raises(TypeError, "points:", lambda: ctrl().step(points, GOAL))
    raises(TypeError, "points:", lambda: ctrl().explain(points, GOAL))


@pytest.mark.parametrize(
    "points,shape",
    [
        pytest.param(np.zeros((4, 3)), "(4, 3)", id="A8-(M,3)"),
        pytest.param(np.ones(6), "(6,)", id="A9-(M,)"),
        pytest.param(np.ones(3), "(3,)", id="A9-odd"),
        pytest.param(PTS.T, "(2, 4)", id="A10-transposed"),
        pytest.param(np.ascontiguousarray(PTS.T), "(2, 4)", id="A10-transposed-copy"),
        pytest.param(np.zeros((2, 3, 2)), "(2, 3, 2)", id="A11-3d"),
        pytest.param(np.array(1.0), "()", id="A12-0d"),
        pytest.param(1.0, "()", id="A12-scalar"),
        pytest.param(np.zeros((0, 3)), "(0, 3)", id="A13-(0,3)"),
        pytest.param(np.zeros((3, 0)), "(3, 0)", id="A13-(3,0)"),
        pytest.param(np.zeros((0, 3, 2)), "(0, 3, 2)", id="A13-(0,3,2)"),
    ],
)
def test_points_of_a_wrong_shape_are_value_errors(points: Any, shape: str) -> None:
    e = raises(ValueError, "points:", lambda: ctrl().step(points, GOAL))
    assert f"got shape {shape}" in str(e) and "(M, 2)" in str(e)


def test_a10_a_2x2_array_is_two_points() -> None:
    # (2, 2) is ambiguous only to a reader: it is read as two points, like any (M, 2)
    two = np.array([[1.0, 0.2], [1.0, -0.2]])
    assert cmd_tuple(ctrl().step(two, GOAL)) == cmd_tuple(ctrl().step(two.tolist(), GOAL))


@pytest.mark.parametrize(
    "points",
    [
        pytest.param(np.empty((0, 2)), id="A14-(0,2)"),
        pytest.param([], id="A14-empty-list"),
        pytest.param(np.empty(0), id="A14-(0,)"),
    ],
)
def test_no_points_is_free_space(points: Any) -> None:
    assert cmd_tuple(ctrl().step(points, GOAL)) == free_space()


@pytest.mark.parametrize(
    "variant",
    [
        pytest.param(lambda p: np.asfortranarray(p), id="A15-fortran"),
        pytest.param(lambda p: np.hstack([p, p])[:, :2], id="A16-column-slice"),
        pytest.param(lambda p: np.repeat(p, 2, axis=0)[::2], id="A16-strided-rows"),
        pytest.param(lambda p: np.ascontiguousarray(p[::-1])[::-1], id="A16-reversed-view"),
        pytest.param(lambda p: p.astype(">f8"), id="A17-big-endian"),
        pytest.param(lambda p: p.astype(np.longdouble), id="A17-longdouble"),
        pytest.param(lambda p: p.tolist(), id="A23-list"),
        pytest.param(lambda p: [tuple(r) for r in p], id="A23-tuples"),
        pytest.param(lambda p: memoryview(np.ascontiguousarray(p)), id="A23-memoryview"),
    ],
)
def test_other_layouts_are_converted_with_the_same_result(variant: Callable) -> None:
    for mode in ("default", "paper"):
        ref = cmd_tuple(ctrl(mode).step(PTS, GOAL))
        assert cmd_tuple(ctrl(mode).step(variant(PTS), GOAL)) == ref


@pytest.mark.parametrize("dtype", [np.float32, np.float16, np.int32, np.int64, np.uint16])
def test_a17_other_real_dtypes_are_converted(dtype: type) -> None:
    pts = (PTS * 4).astype(dtype)
    ref = ctrl().step(pts.astype(np.float64), GOAL)
    assert cmd_tuple(ctrl().step(pts, GOAL)) == cmd_tuple(ref)


def test_a18_read_only_array_is_read_in_place() -> None:
    p = PTS.copy()
    p.setflags(write=False)
    assert cmd_tuple(ctrl().step(p, GOAL)) == cmd_tuple(ctrl().step(PTS, GOAL))


@pytest.mark.parametrize(
    "bad",
    [
        pytest.param(np.nan, id="A19-nan"),
        pytest.param(np.inf, id="A20-inf"),
        pytest.param(-np.inf, id="A20-minus-inf"),
    ],
)
def test_non_finite_points_are_value_errors(bad: float) -> None:
    p = PTS.copy()
    p[2, 1] = bad
    e = raises(ValueError, "points:", lambda: ctrl().step(p, GOAL))
    assert "row 2" in str(e)


def test_a21_huge_finite_points_are_beyond_the_thresholds() -> None:
    far = np.array([[1e308, 1e308], [-1.7e308, 0.0], [5e-324, 1e300]])
    c = ctrl().step(far, GOAL)
    finite_command(c)
    assert cmd_tuple(c) == free_space()


@pytest.mark.parametrize("mode", ["default", "paper"])
def test_a22_a_million_rows_work(mode: str) -> None:
    rng = np.random.default_rng(7)
    a = rng.uniform(-math.pi, math.pi, 10**6)
    r = rng.uniform(0.9, 4.0, 10**6)
    pts = np.column_stack([r * np.cos(a), r * np.sin(a)])
    finite_command(ctrl(mode).step(pts, GOAL))


# ---- B: goal


@pytest.mark.parametrize(
    "goal",
    [
        pytest.param((math.nan, 0.0), id="B1-nan"),
        pytest.param((0.0, math.inf), id="B1-inf"),
        pytest.param(np.array([-np.inf, 1.0]), id="B1-array-inf"),
    ],
)
def test_non_finite_goal_is_a_value_error(goal: Any) -> None:
    raises(ValueError, "goal:", lambda: ctrl().step(PTS, goal))
    raises(ValueError, "goal:", lambda: ctrl().step_scan(np.ones(10), 0.0, 0.1, goal))


@pytest.mark.parametrize(
    "goal",
    [
        pytest.param((1.0, 2.0, 3.0), id="B2-triple"),
        pytest.param("ab", id="B2-str"),
        pytest.param(None, id="B2-None"),
        pytest.param((1j, 0.0), id="B2-complex"),
        pytest.param(np.ones((2, 1)), id="B2-2x1"),
    ],
)
def test_goal_of_a_wrong_type_is_a_type_error(goal: Any) -> None:
    raises(TypeError, "goal:", lambda: ctrl().step(PTS, goal))


@pytest.mark.parametrize("mode", ["default", "paper"])
@pytest.mark.parametrize("goal", [(0.0, 0.0), (-0.0, 0.0), (0.0, -0.0)])
def test_b3_goal_at_the_robot_is_a_zero_command(mode: str, goal: tuple) -> None:
    c = ctrl(mode).step(PTS, goal)
    assert (c.vx, c.vy, c.omega, c.speed) == (0.0, 0.0, 0.0, 0.0)
    c = ctrl(mode).step_scan(np.full(1440, 1.5), -math.pi, INC, goal)
    assert (c.vx, c.vy, c.omega, c.speed) == (0.0, 0.0, 0.0, 0.0)


@pytest.mark.parametrize("goal", [(1e308, 1e308), (-1.7e308, 0.0), (5e-324, 0.0)])
def test_b4_extreme_finite_goals_give_finite_commands(goal: tuple) -> None:
    for mode in ("default", "paper"):
        finite_command(ctrl(mode).step(PTS, goal))


def test_b5_goal_as_array_or_numpy_scalars() -> None:
    ref = cmd_tuple(ctrl().step(PTS, GOAL))
    for goal in (np.array(GOAL), np.array([3, 0]), (np.float32(3.0), np.int64(0)), [3.0, 0.0]):
        assert cmd_tuple(ctrl().step(PTS, goal)) == ref


# ---- C: LaserScan


def posts_scan() -> np.ndarray:
    return scan_circles([(1.5, 1.0, 0.4), (1.5, -1.0, 0.4)], (0.0, 0.0, 0.2))


def step_scan(ranges: Any, angle_min: float = -math.pi, inc: float = INC, **kw: Any) -> Any:
    return ctrl().step_scan(ranges, angle_min, inc, GOAL, **kw)


def test_c1_more_than_one_turn_is_a_value_error() -> None:
    e = raises(ValueError, "angle_increment:", lambda: step_scan(np.ones(2000)))
    assert "cover more than one turn" in str(e)
    raises(ValueError, "angle_increment:", lambda: step_scan(np.ones(3), 0.0, 4.0))
    # one turn plus a closing duplicate beam is still one turn
    finite_command(step_scan(np.ones(1441)))


def test_c2_negative_increment_is_a_clockwise_scan() -> None:
    r = posts_scan()
    for mode in ("default", "paper"):
        ccw = ctrl(mode).step_scan(r, -math.pi, INC, GOAL)
        cw = ctrl(mode).step_scan(r[::-1].copy(), -math.pi + 1439 * INC, -INC, GOAL)
        assert cmd_tuple(cw) == pytest.approx(cmd_tuple(ccw), abs=1e-9)


@pytest.mark.parametrize(
    "inc",
    [
        pytest.param(0.0, id="C3-zero"),
        pytest.param(-0.0, id="C3-minus-zero"),
        pytest.param(math.nan, id="C4-nan"),
        pytest.param(math.inf, id="C4-inf"),
    ],
)
def test_bad_increment_is_a_value_error(inc: float) -> None:
    raises(ValueError, "angle_increment:", lambda: step_scan(np.ones(10), 0.0, inc))


@pytest.mark.parametrize(
    "angle_min",
    [
        pytest.param(math.nan, id="C5-nan"),
        pytest.param(-math.inf, id="C5-inf"),
        pytest.param(1e300, id="C6-huge"),
        pytest.param(2e6, id="C6-beyond-1e6"),
    ],
)
def test_bad_angle_min_is_a_value_error(angle_min: float) -> None:
    raises(ValueError, "angle_min:", lambda: step_scan(np.ones(10), angle_min, 0.1))


def test_c6_angle_min_within_the_bound_is_any_turn() -> None:
    r = posts_scan()
    ref = cmd_tuple(step_scan(r))
    assert cmd_tuple(step_scan(r, -math.pi + 4 * math.pi)) == pytest.approx(ref, abs=1e-9)


def test_c7_range_min_above_range_max_is_a_value_error() -> None:
    e = raises(
        ValueError, "range_min:", lambda: step_scan(np.ones(10), range_min=5.0, range_max=4.0)
    )
    assert "range_max" in str(e)


@pytest.mark.parametrize("range_min", [-0.1, math.nan, math.inf])
def test_c8_bad_range_min_is_a_value_error(range_min: float) -> None:
    raises(ValueError, "range_min:", lambda: step_scan(np.ones(10), range_min=range_min))


@pytest.mark.parametrize("range_max", [0.0, -1.0, math.nan, -math.inf])
def test_c9_bad_range_max_is_a_value_error(range_max: float) -> None:
    raises(ValueError, "range_max:", lambda: step_scan(np.ones(10), range_max=range_max))


@pytest.mark.parametrize(
    "ranges,kw",
    [
        pytest.param(np.full(1440, np.inf), {}, id="C10-all-inf"),
        pytest.param(np.full(1440, 9.0), {"range_max": 4.0}, id="C10-all-above-max"),
    ],
)
def test_c10_beams_without_return_are_free_space(ranges: np.ndarray, kw: dict) -> None:
    c = step_scan(ranges, **kw)
    assert cmd_tuple(c) == free_space()
    assert c.gate_open and c.vx > 0.0


@pytest.mark.parametrize("mode", ["default", "paper"])
@pytest.mark.parametrize(
    "ranges,kw",
    [
        pytest.param(np.full(1440, np.nan), {}, id="C19-all-nan"),
        pytest.param(np.full(1440, -np.inf), {}, id="C19-all-minus-inf"),
        pytest.param(np.full(1440, 0.05), {"range_min": 0.1}, id="C19-all-below-min"),
        pytest.param(np.full(1440, 0.0), {}, id="C19-all-zero"),
        pytest.param(np.full(1440, -1.0), {}, id="C19-all-negative"),
        pytest.param(np.empty(0), {}, id="C19-empty"),
    ],
)
@pytest.mark.parametrize("velocity", [None, (0.5, 0.0, 0.0)])
def test_c19_blind_scans_stop_the_robot(
    ranges: np.ndarray, kw: dict, mode: str, velocity: Any
) -> None:
    # REP 117: NaN, zero, negative and below range_min tell nothing; -inf is an object too
    # close to measure. Nothing seen is not free space: the robot stops (or brakes).
    c = ctrl(mode).step_scan(ranges, -math.pi, INC, GOAL, velocity=velocity, **kw)
    assert (c.vx, c.vy) == (0.0, 0.0), c
    if c.speed > 0.0:  # the fuzzy command wanted to move: the governor stopped it
        assert c.intervention in ("blind", "stopped"), c


@pytest.mark.parametrize("mode", ["default", "paper"])
def test_c19_a_blind_front_half_gives_a_stop_or_a_motion_away(mode: str) -> None:
    a = -math.pi + INC * np.arange(1440)
    ranges = np.where(np.cos(a) > 0.0, np.nan, np.inf)
    c = ctrl(mode).step_scan(ranges, -math.pi, INC, (3.0, 1.0))
    assert c.vx <= 0.0, c


def test_c11_nan_and_inf_ranges_are_dropped() -> None:
    r = posts_scan()
    noisy = r.copy()
    miss = ~np.isfinite(r)
    idx = np.flatnonzero(miss)
    noisy[idx[0::3]] = np.nan
    noisy[idx[1::3]] = 0.0  # no information, as NaN
    noisy[idx[2::3]] = 1e9  # beyond range_max: free space
    assert cmd_tuple(step_scan(noisy, range_max=4.0)) == cmd_tuple(step_scan(r, range_max=4.0))


@pytest.mark.parametrize(
    "ranges,shape",
    [
        pytest.param(np.ones((3, 2)), "(3, 2)", id="C12-2d"),
        pytest.param(np.array(1.0), "()", id="C12-0d"),
        pytest.param(2.0, "()", id="C12-scalar"),
    ],
)
def test_c12_ranges_of_a_wrong_shape_are_value_errors(ranges: Any, shape: str) -> None:
    e = raises(ValueError, "ranges:", lambda: step_scan(ranges, 0.0, 0.1))
    assert f"got shape {shape}" in str(e)


@pytest.mark.parametrize(
    "ranges",
    [
        pytest.param(np.ones(10, complex), id="C13-complex"),
        pytest.param(np.ones(10, bool), id="C13-bool"),
        pytest.param(np.array(["1.0"] * 10), id="C13-str"),
        pytest.param(np.ma.masked_array(np.ones(10), mask=[1] + [0] * 9), id="C13-masked"),
    ],
)
def test_c13_ranges_of_a_wrong_dtype_are_type_errors(ranges: Any) -> None:
    raises(TypeError, "ranges:", lambda: step_scan(ranges, 0.0, 0.1))


def test_c14_other_range_layouts_are_converted() -> None:
    r = np.where(np.isfinite(posts_scan()), posts_scan(), 10.0)
    ref = cmd_tuple(step_scan(r))
    assert cmd_tuple(step_scan(np.repeat(r, 2)[::2])) == ref
    assert cmd_tuple(step_scan(r.tolist())) == ref
    assert cmd_tuple(step_scan(r.astype(">f8"))) == ref
    f32 = step_scan(r.astype(np.float32))
    assert cmd_tuple(f32)[4] == pytest.approx(ref[4], abs=1e-3)


@pytest.mark.parametrize(
    "mount,exc",
    [
        pytest.param((math.nan, 0.0, 0.0), ValueError, id="C15-nan"),
        pytest.param((0.0, 0.0, 1e12), ValueError, id="C15-huge-yaw"),
        pytest.param((0.0, 0.0), TypeError, id="C15-pair"),
        pytest.param("front", TypeError, id="C15-str"),
    ],
)
def test_c15_bad_mount(mount: Any, exc: type) -> None:
    raises(exc, "mount:", lambda: step_scan(np.ones(10), 0.0, 0.1, mount=mount))


@pytest.mark.parametrize(
    "kw,arg",
    [
        pytest.param({"angle_min": "0"}, "angle_min", id="C16-angle_min-str"),
        pytest.param({"angle_min": None}, "angle_min", id="C16-angle_min-None"),
        pytest.param({"angle_increment": "x"}, "angle_increment", id="C16-increment-str"),
        pytest.param({"range_min": None}, "range_min", id="C16-range_min-None"),
        pytest.param({"range_max": "inf"}, "range_max", id="C16-range_max-str"),
        pytest.param({"angle_min": True}, "angle_min", id="C16-angle_min-bool"),
    ],
)
def test_c16_scan_numbers_of_a_wrong_type_are_type_errors(kw: dict, arg: str) -> None:
    args = {"angle_min": 0.0, "angle_increment": 0.1, **kw}
    raises(TypeError, f"{arg}:", lambda: ctrl().step_scan(np.ones(10), goal=GOAL, **args))


def test_c18_zero_ranges_are_dropped_with_the_sensors_range_min() -> None:
    r = np.where(np.isfinite(posts_scan()), posts_scan(), 0.0)  # 0 = "no return" here
    clean = np.where(r == 0.0, np.inf, r)
    ref = step_scan(clean, range_max=4.0)
    got = step_scan(r, range_min=0.05, range_max=4.0)
    # the fuzzy inference sees the same points ...
    fuzzy = ("heading", "speed", "turn", "gate_open", "gaps")
    assert [getattr(got, k) for k in fuzzy] == [getattr(ref, k) for k in fuzzy]
    # ... but directions without any return are unknown, not free: never faster
    assert math.hypot(got.vx, got.vy) <= math.hypot(ref.vx, ref.vy) + 1e-12


def test_c17_full_circle_must_be_a_bool() -> None:
    raises(TypeError, "full_circle:", lambda: ctrl().step(PTS, GOAL, full_circle="yes"))
    raises(TypeError, "full_circle:", lambda: ctrl().step(PTS, GOAL, full_circle=None))


# ---- D: Params

PARAMS_OUT_OF_RANGE = [
    ("safe_distance", [-0.1, math.nan, math.inf]),
    ("t_threshold", [0.0, -1.0, math.nan, math.inf]),
    ("r_threshold", [0.0, -2.0, math.nan, math.inf]),
    ("t_eta", [-0.1, 1.0, math.nan]),
    ("r_eta", [-0.1, 1.5, math.nan]),
    ("v_max", [0.0, -1.0, math.nan, math.inf]),
    ("omega_max", [0.0, -1.0, math.nan, math.inf]),
    ("directions", [0, 4, 6, 722, -4, 2**17 + 4, 2**70]),
    ("mode", ["fast", "", "Paper"]),
    ("turn_saturation", [0.0, math.nan, math.inf]),
    ("check_horizon", [0.0, -0.5, math.inf]),
    ("commit_band", [-0.1, 1.0, math.nan]),
    ("dead_band_angle", [-0.1, math.nan, math.inf]),
]


@pytest.mark.parametrize(
    "field,value",
    [pytest.param(f, v, id=f"D1-{f}={v!r}") for f, vs in PARAMS_OUT_OF_RANGE for v in vs],
)
def test_d1_every_params_field_out_of_range(field: str, value: Any) -> None:
    raises(ValueError, f"{field}:", lambda: fa.Params(**{field: value}))


BOOL_FIELDS = [
    "rotation",
    "travel_distance",
    "gap_normal",
    "fast_turn",
    "rotation_check",
    "gap_subgoal",
    "target_horizon",
    "commit",
    "close_gaps",
    "dead_band",
    "just_in_time",
]
REAL_FIELDS = [
    "safe_distance",
    "t_threshold",
    "r_threshold",
    "t_eta",
    "r_eta",
    "v_max",
    "omega_max",
    "turn_saturation",
    "check_horizon",
    "commit_band",
    "dead_band_angle",
]


@pytest.mark.parametrize(
    "field,value",
    [pytest.param(f, v, id=f"D2-{f}={v!r}") for f in BOOL_FIELDS for v in (1, "yes")]
    + [pytest.param("rotation", None, id="D2-rotation=None")]
    + [pytest.param(f, v, id=f"D3-{f}={v!r}") for f in REAL_FIELDS for v in ("0.2", None, True)]
    + [pytest.param("directions", v, id=f"D4-directions={v!r}") for v in (720.0, "720", True)]
    + [pytest.param("mode", v, id=f"D5-mode={v!r}") for v in (None, 3)],
)
def test_params_of_a_wrong_type_are_type_errors(field: str, value: Any) -> None:
    if field in BOOL_FIELDS[1:] and value is None:  # None = "the mode's choice" for switches
        return
    raises(TypeError, f"{field}:", lambda: fa.Params(**{field: value}))


def test_d6_valid_odd_params_are_accepted() -> None:
    p = fa.Params(
        directions=np.int64(8),
        v_max=np.float32(0.25),
        safe_distance=0,
        t_eta=0.0,
        dead_band_angle=10.0,
        gap_normal=np.bool_(False),
    )
    assert (p.directions, p.safe_distance) == (8, 0.0)
    assert p.departures["gap_normal"] is False
    finite_command(fa.Controller(arm_robot(45, 45), p).step(PTS, GOAL), v_max=0.25)


def test_d7_t_threshold_against_the_footprint() -> None:
    raises(
        ValueError,
        "t_threshold:",
        lambda: fa.Controller(arm_robot(45, 45), fa.Params(t_threshold=0.9)),
    )


def test_d8_unknown_keyword() -> None:
    with pytest.raises(TypeError, match="foo"):
        fa.Params(foo=1)  # type: ignore[call-arg]


# ---- E: Footprint, Arm


def test_e1_empty_footprint() -> None:
    raises(ValueError, "circles:", lambda: fa.Footprint.circles([]))


@pytest.mark.parametrize(
    "circle,arg",
    [
        ((0, 0, 0.0), "circles[1].radius"),
        ((0, 0, -0.2), "circles[1].radius"),
        ((0, 0, math.nan), "circles[1].radius"),
        ((0, 0, math.inf), "circles[1].radius"),
        ((math.nan, 0, 0.2), "circles[1].center"),
        ((0, -math.inf, 0.2), "circles[1].center"),
    ],
    ids=lambda v: "E2" if isinstance(v, tuple) else str(v),
)
def test_e2_e3_bad_circles(circle: tuple, arg: str) -> None:
    raises(ValueError, f"{arg}:", lambda: fa.Footprint.circles([(0, 0, 0.3), circle]))


@pytest.mark.parametrize("circles", [None, 3, [(0, 0)], [(0, 0, 0.3, 1)], ["abc"]])
def test_e4_circles_of_a_wrong_type(circles: Any) -> None:
    raises(TypeError, "circles", lambda: fa.Footprint.circles(circles))


def test_e5_circles_from_a_numpy_array() -> None:
    arr = np.array([[0.0, 0.0, 0.35], [0.2, 0.3, 0.1]])
    fp = fa.Footprint.circles(arr)
    assert fp.circle_array().tolist() == arr.tolist()


@pytest.mark.parametrize("r", [1e-9, 1e-300, 5e-324])
def test_e6_degenerate_tiny_footprint(r: float) -> None:
    fp = fa.Footprint.circles([(0.0, 0.0, r)])
    assert 0.0 <= fp.min_width() <= fp.max_width() <= 2 * r * (1 + 1e-12)
    for mode in ("default", "paper"):
        finite_command(fa.Controller(fp, fa.Params(mode=mode)).step(PTS, GOAL))


def test_e7_huge_footprint_and_t_threshold() -> None:
    big = fa.Footprint.circles([(0.0, 0.0, 3.0)])
    e = raises(ValueError, "t_threshold:", lambda: fa.Controller(big))
    assert "3.2000" in str(e)
    finite_command(fa.Controller(big, fa.Params(t_threshold=4.0)).step(PTS * 3, GOAL))


@pytest.mark.parametrize(
    "make,arg",
    [
        (lambda: fa.Footprint.circles([(0, 0, 1e300)]), "circles[0]"),
        (lambda: fa.Footprint.circles([(0, 0, 0.3), (2e6, 0, 0.1)]), "circles[1]"),
        (lambda: fa.Footprint.with_arms(1e7), "body_radius"),
        (lambda: fa.Footprint.with_arms(0.35, [fa.Arm("left", (0, 0.25), 1e300, 0.25)]), "arms[0]"),
    ],
    ids=["E8-radius", "E8-center", "E8-body", "E8-arm"],
)
def test_e8_beyond_the_reach_limit(make: Callable, arg: str) -> None:
    e = raises(ValueError, f"{arg}:", make)
    assert "reaches" in str(e)


def test_e9_arm_side() -> None:
    for side in ("up", "", "middle"):
        e = raises(ValueError, "side:", lambda s=side: fa.Arm(s, (0, 0.25), 0.25, 0.25))
        assert '"left" or "right"' in str(e)
    raises(TypeError, "side:", lambda: fa.Arm(None, (0, 0.25), 0.25, 0.25))  # type: ignore
    assert fa.Arm("L", (0, 0.25), 0.25, 0.25).side == "left"
    assert fa.Arm("Right", (0, -0.25), 0.25, 0.25).side == "right"


@pytest.mark.parametrize(
    "kwargs,exc,arg",
    [
        ({"length": -0.1}, ValueError, "length"),
        ({"radius": 0.0}, ValueError, "radius"),
        ({"angle_deg": math.nan}, ValueError, "angle"),
        ({"angle": math.inf}, ValueError, "angle"),
        ({"angle_deg": 10.0, "angle": 0.1}, ValueError, "angle"),
        ({"axis": (0.0, math.nan)}, ValueError, "axis"),
        ({"axis": (0, 1, 2)}, TypeError, "axis"),
        ({"length": "long"}, TypeError, "length"),
        ({"radius": None}, TypeError, "radius"),
        ({"angle_deg": "45"}, TypeError, "angle_deg"),
    ],
    ids=lambda v: v if isinstance(v, str) else None,
)
def test_e10_bad_arms(kwargs: dict, exc: type, arg: str) -> None:
    args = {"side": "left", "axis": (0.0, 0.25), "length": 0.25, "radius": 0.25, **kwargs}
    raises(exc, f"{arg}:", lambda: fa.Arm(**args))


def test_e11_with_arms_arguments() -> None:
    raises(ValueError, "body_radius:", lambda: fa.Footprint.with_arms(-0.35))
    raises(TypeError, "body_radius:", lambda: fa.Footprint.with_arms("big"))
    raises(
        TypeError,
        "arms[1]:",
        lambda: fa.Footprint.with_arms(0.35, [fa.Arm("left", (0, 0.25), 0.25, 0.25), 7]),
    )
    raises(TypeError, "arms:", lambda: fa.Footprint.with_arms(0.35, 7))
    raises(
        ValueError, "body_center:", lambda: fa.Footprint.with_arms(0.35, body_center=(math.nan, 0))
    )


def test_e12_arm_index() -> None:
    fp = arm_robot(45, 45)
    c = fa.Controller(fp)
    for bad in (-1, 2, 2**70):
        raises(ValueError, "index:", lambda i=bad: fp.with_arm_angle(i, 0.0))
        raises(ValueError, "index:", lambda i=bad: c.set_arm_angle(i, 0.0))
    raises(TypeError, "index:", lambda: fp.with_arm_angle(0.5, 0.0))
    raises(ValueError, "angle:", lambda: c.set_arm_angle(0, math.nan))
    raises(TypeError, "angle:", lambda: c.set_arm_angle(0, "up"))


def test_e13_width_and_contour_of_a_non_finite_direction() -> None:
    fp = arm_robot(45, 45)
    for phi in (math.nan, math.inf, -math.inf):
        assert math.isnan(fp.width(phi)) and math.isnan(fp.contour(phi))
    w = fp.width(np.array([0.0, np.nan]))
    assert math.isfinite(w[0]) and math.isnan(w[1])
    raises(TypeError, "phi:", lambda: fp.width("north"))
    raises(TypeError, "phi:", lambda: fp.contour(1j))


def test_e14_set_footprint() -> None:
    c = fa.Controller(arm_robot(45, 45))
    raises(TypeError, "footprint:", lambda: c.set_footprint(None))
    raises(ValueError, "t_threshold:", lambda: c.set_footprint(fa.Footprint.circles([(0, 0, 3.0)])))
    assert c.footprint.max_width() == pytest.approx(1.35, abs=0.005)  # unchanged


def test_e15_controller_arguments() -> None:
    raises(TypeError, "footprint:", lambda: fa.Controller(None))  # type: ignore[arg-type]
    raises(TypeError, "footprint:", lambda: fa.Controller(fa.Params()))  # type: ignore
    raises(TypeError, "params:", lambda: fa.Controller(arm_robot(0, 0), "paper"))  # type: ignore


# ---- F: scenario files and the command line

BASE = """
[[obstacles]]
kind = "circle"
center = [2.0, 0.0]
radius = 0.3
"""
START = "[start]\npose = [0.0, 0.0, 0.0]\n"
GOAL_T = "[goal]\nposition = [4.0, 0.0]\n"

SCENARIO_ROWS = [
    ("F1-missing-start", BASE + GOAL_T, "start: missing"),
    ("F1-missing-goal", BASE + START, "goal: missing"),
    ("F1-missing-obstacles", START + GOAL_T, "obstacles: missing"),
    (
        "F1-missing-radius",
        '[[obstacles]]\nkind = "circle"\ncenter = [2.0, 0.0]\n' + START + GOAL_T,
        "obstacles[0].radius: missing",
    ),
    (
        "F1-missing-kind",
        "[[obstacles]]\ncenter = [2.0, 0.0]\n" + START + GOAL_T,
        "obstacles[0].kind: missing",
    ),
    (
        "F2-wrong-type",
        BASE.replace("0.3", '"big"') + START + GOAL_T,
        "obstacles[0].radius: expected a number, got string",
    ),
    ("F2-wrong-type-pose", BASE + '[start]\npose = "origin"\n' + GOAL_T, "start.pose: expected"),
    (
        "F3-unknown-kind",
        BASE.replace('"circle"', '"triangle"') + START + GOAL_T,
        'obstacles[0].kind: unknown kind "triangle"',
    ),
    (
        "F4-negative-radius",
        BASE.replace("0.3", "-0.3") + START + GOAL_T,
        "obstacles[0].radius: must be > 0, got -0.3",
    ),
    (
        "F5-start-inside",
        BASE + "[start]\npose = [1.8, 0.0, 0.0]\n" + GOAL_T,
        "start: footprint overlaps obstacle 'circle 1'",
    ),
    (
        "F6-goal-inside",
        BASE + START + "[goal]\nposition = [2.1, 0.0]\n",
        "goal: inside obstacle 'circle 1'",
    ),
    (
        "F7-unknown-key",
        BASE + START + GOAL_T + "[controller]\nspeed = 1.0\n",
        "controller.speed: unknown key",
    ),
    ("F8-syntax", "this is = not [toml\n", "invalid TOML"),
    (
        "F9-param-range",
        BASE + START + GOAL_T + "[controller]\nt_eta = 2\n",
        "controller.t_eta: must be in [0, 1), got 2",
    ),
    (
        "F10-robot-too-big",
        BASE
        + START.replace("0.0, 0.0, 0.0", "-5.0, 0.0, 0.0")
        + GOAL_T
        + "[robot]\nbody_radius = 3.0\narms = []\n",
        "controller.t_threshold: must exceed",
    ),
    (
        "F11-seed-too-big",
        BASE + START + GOAL_T + "[sensor]\nseed = 18446744073709551616\n",
        "sensor.seed: must be in 0..2**64-1",
    ),
    (
        "F11-seed-negative",
        BASE + START + GOAL_T + "[sensor]\nseed = -1\n",
        "sensor.seed: must be in 0..2**64-1",
    ),
    (
        "F12-too-many-cycles",
        BASE + START + GOAL_T + "[run]\nmax_time = 1e12\n",
        "run.max_time: max_time / dt",
    ),
    (
        "F15-empty-robot",
        BASE + START + GOAL_T + "[robot]\ncircles = []\n",
        "robot.circles: needs at least one circle",
    ),
    (
        "F15-arm-side",
        BASE + START + GOAL_T + '[robot]\narms = [{ side = "up" }]\n',
        'robot.arms[0].side: must be "left" or "right"',
    ),
    (
        "F15-huge-circle",
        BASE + START + GOAL_T + "[robot]\ncircles = [{ radius = 1e300 }]\n",
        "robot.circles[0]: reaches",
    ),
]


#: Rows the loader accepts and the simulator rejects when the run starts (same one-line error).
AT_RUN = {"F12-too-many-cycles"}


@pytest.mark.parametrize(
    "row,text,expected", [pytest.param(i, t, e, id=i) for i, t, e in SCENARIO_ROWS]
)
def test_bad_scenarios_are_one_line_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], row: str, text: str, expected: str
) -> None:
    with pytest.raises(ScenarioError) as info:
        s = Scenario.from_toml(text)
        if row in AT_RUN:
            fa.run(s)
    assert "\n" not in str(info.value) and expected in str(info.value), str(info.value)
    f = tmp_path / "bad.toml"
    f.write_text(text)
    assert main(["run", str(f)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(f"error: {f}: "), err
    assert expected in err and "Traceback" not in err


@pytest.mark.parametrize("row", ["F1-missing-start", "F3-unknown-kind", "F11-seed-too-big"])
def test_bad_scenario_subprocess_has_no_traceback(tmp_path: Path, row: str) -> None:
    text, expected = next((t, e) for i, t, e in SCENARIO_ROWS if i == row)
    f = tmp_path / "bad.toml"
    f.write_text(text)
    proc = subprocess.run(
        [sys.executable, "-m", "fuzzyavoid", "run", str(f), "--json"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr.count("\n") == 1 and expected in proc.stderr, proc.stderr
    assert "Traceback" not in proc.stderr


def test_f8_unreadable_files(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    binary = tmp_path / "binary.toml"
    binary.write_bytes(b"\xff\xfe\x00")
    for arg, expected in [
        (str(binary), "not UTF-8"),
        (str(tmp_path), "is a directory"),
        (str(tmp_path / "none.toml"), "no such file"),
        ("no-such-builtin", "no such file or built-in scenario"),
    ]:
        assert main(["run", arg]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and expected in err, err


def test_f13_huge_noise_runs_and_reports() -> None:
    text = BASE + START + GOAL_T + "[sensor]\nnoise_std = 1e300\n[run]\nmax_time = 20.0\n"
    r = fa.run(Scenario.from_toml(text))
    assert r.outcome in ("reached", "collided", "stuck", "timeout")  # a blind lidar may collide


def test_f14_absurd_coordinates_run_and_end() -> None:
    text = BASE + "[start]\npose = [1e300, 0.0, 0.0]\n" + GOAL_T + "[run]\nmax_time = 15.0\n"
    r = fa.run(Scenario.from_toml(text))
    assert r.outcome in ("stuck", "timeout") and r.time <= 15.0 + 1e-9


# ---- G: the simulator binding


def sim_args() -> tuple:
    return (arm_robot(45, 45), fa.Params(), [], (0.0, 0.0, 0.0), (3.0, 0.0))


@pytest.mark.parametrize(
    "kw,exc,arg",
    [
        ({"seed": -1}, ValueError, "seed"),
        ({"seed": 2**64}, ValueError, "seed"),
        ({"seed": 1.5}, TypeError, "seed"),
        ({"beams": 10.0}, TypeError, "beams"),
        ({"beams": 0}, ValueError, "beams"),
        ({"beams": 2**70}, ValueError, "beams"),
        ({"dt": "0.1"}, TypeError, "dt"),
        ({"dt": 0.0}, ValueError, "dt"),
        ({"max_time": math.inf}, ValueError, "max_time"),
        ({"goal_tolerance": None}, TypeError, "goal_tolerance"),
        ({"noise_std": -1.0}, ValueError, "noise_std"),
    ],
    ids=lambda v: v if isinstance(v, str) else None,
)
def test_g1_simulator_arguments(kw: dict, exc: type, arg: str) -> None:
    raises(exc, f"{arg}:", lambda: fa.Simulator(*sim_args(), **kw))


def test_g2_simulator_object_arguments() -> None:
    fp, p, obs, start, goal = sim_args()
    raises(TypeError, "footprint:", lambda: fa.Simulator(None, p, obs, start, goal))
    raises(TypeError, "params:", lambda: fa.Simulator(fp, None, obs, start, goal))
    raises(TypeError, "obstacles:", lambda: fa.Simulator(fp, p, {}, start, goal))
    raises(TypeError, "start:", lambda: fa.Simulator(fp, p, obs, (0.0, 0.0), goal))
    raises(ValueError, "start:", lambda: fa.Simulator(fp, p, obs, (math.nan, 0.0, 0.0), goal))
