"""Every row of docs/BAD_INPUT.md (the Python side; the Rust side is tests/bad_input.rs).

Test ids are the row ids of the table (A1, B3, ...). A rejected input must raise the documented
exception with a message that starts with the argument's name; an accepted odd input must have
the documented behaviour.
"""

from __future__ import annotations

import math
from typing import Any, Callable

import fuzzyavoid as fa
import numpy as np
import pytest
from helpers import arm_robot, finite_command, raises, scan_circles

INC = 2 * math.pi / 1440
GOAL = (3.0, 0.0)
PTS = np.array([[0.9, 0.1], [1.0, -0.3], [-0.5, 0.8], [1.2, 0.9]])


def ctrl(mode: str = "default", **kw: Any) -> fa.Controller:
    return fa.Controller(arm_robot(45, 45), fa.Params(mode=mode, **kw))


def cmd_tuple(c: fa.Command) -> tuple:
    return (c.vx, c.vy, c.omega, c.heading, c.speed, c.turn, c.gate_open, c.gaps)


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
