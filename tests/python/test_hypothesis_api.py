"""Property tests of the Python API: shapes, dtypes, layouts and values of every argument.

test_controller.py already checks the invariants of docs/ALGORITHM.md, "Command and explain()", on
finite (M, 2) float64 points in [-3, 3] (and order independence); these tests cover the rest of the
input space: any shape, any dtype, any memory layout, any float (NaN, inf, subnormal, huge),
LaserScan fields, Params fields one at a time, footprints against a NumPy reference of eq. 1 and 2.
"""

from __future__ import annotations

import math
from typing import Any

import fuzzyavoid as fa
import numpy as np
import pytest
from helpers import arm_robot
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import array_shapes, arrays

SETTINGS = settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
FP = arm_robot(45, 45)
OMEGA_MAX = math.pi / 3

any_float = st.floats(allow_nan=True, allow_infinity=True, allow_subnormal=True, width=64)
robot_float = st.floats(-4.0, 4.0, allow_nan=False)
modes = st.sampled_from(["default", "paper"])


def check(
    c: fa.Command, v_max: float = 0.5, omega_max: float = OMEGA_MAX, rotation: bool = True
) -> None:
    vals = (c.vx, c.vy, c.omega, c.heading, c.speed, c.turn)
    assert all(math.isfinite(v) for v in vals), c
    assert 0.0 <= c.speed <= v_max * (1 + 1e-12)
    assert abs(c.omega) <= omega_max * (1 + 1e-12)
    # the safety layer only slows down (and the default mode's dynamic window starts from the
    # last command, here at most v_max)
    assert math.hypot(c.vx, c.vy) <= v_max * (1 + 1e-12)
    assert 0.0 <= c.scale <= 1.0
    assert abs(c.heading) <= math.pi and abs(c.turn) <= math.pi
    if not rotation:
        assert c.omega == 0.0 and c.turn == 0.0


def as_tuple(c: fa.Command) -> tuple:
    return (c.vx, c.vy, c.omega, c.heading, c.speed, c.turn, c.gate_open, c.gaps)


# ---- points: any shape, any value


@SETTINGS
@given(
    shape=array_shapes(min_dims=0, max_dims=3, min_side=0, max_side=5),
    mode=modes,
)
def test_any_shape_is_accepted_as_m_by_2_or_a_value_error(shape: tuple, mode: str) -> None:
    pts = np.full(shape, 1.5)
    ctrl = fa.Controller(FP, fa.Params(mode=mode, directions=360))
    ok = (len(shape) == 2 and shape[1] == 2) or shape == (0,)
    if ok:
        check(ctrl.step(pts, (3.0, 0.0)))
    else:
        with pytest.raises(ValueError, match=r"^points: expected an \(M, 2\) array, got shape"):
            ctrl.step(pts, (3.0, 0.0))


@SETTINGS
@given(
    pts=arrays(np.float64, st.tuples(st.integers(0, 40), st.just(2)), elements=any_float),
    goal=st.tuples(any_float, any_float),
    mode=modes,
)
def test_any_float_is_rejected_exactly_when_not_finite(
    pts: np.ndarray, goal: tuple, mode: str
) -> None:
    ctrl = fa.Controller(FP, fa.Params(mode=mode, directions=360))
    if not np.isfinite(pts).all():
        with pytest.raises(ValueError, match=r"^points: row \d+ is not finite"):
            ctrl.step(pts, goal)
    elif not all(math.isfinite(g) for g in goal):
        with pytest.raises(ValueError, match="^goal: must be finite"):
            ctrl.step(pts, goal)
    else:
        c = ctrl.step(pts, goal)
        check(c)
        if goal[0] == 0.0 and goal[1] == 0.0:
            assert (c.vx, c.vy, c.omega, c.speed) == (0.0, 0.0, 0.0, 0.0)


real_dtypes = st.sampled_from(
    [
        np.float64,
        np.float32,
        np.float16,
        np.int8,
        np.int16,
        np.int32,
        np.int64,
        np.uint8,
        np.uint16,
        np.uint32,
        np.longdouble,
        ">f8",
        "<f4",
        ">i4",
    ]
)


def layout(pts: np.ndarray, how: str) -> Any:
    if how == "fortran":
        return np.asfortranarray(pts)
    if how == "strided":
        return np.repeat(pts, 3, axis=0)[::3]
    if how == "column-slice":
        return np.hstack([pts, pts])[:, 1:3][:, ::-1]
    if how == "reversed":
        return np.ascontiguousarray(pts[::-1])[::-1]
    if how == "list":
        return pts.tolist()
    return pts


@SETTINGS
@given(
    raw=arrays(
        np.float64, st.tuples(st.integers(0, 30), st.just(2)), elements=st.floats(-4.0, 4.0)
    ),
    dtype=real_dtypes,
    how=st.sampled_from(["c", "fortran", "strided", "column-slice", "reversed", "list"]),
    mode=modes,
)
def test_any_real_dtype_and_layout_reads_like_its_float64_copy(
    raw: np.ndarray, dtype: Any, how: str, mode: str
) -> None:
    pts = raw.astype(dtype)
    ref_pts = np.ascontiguousarray(pts, dtype=np.float64)
    params = fa.Params(mode=mode, directions=360)
    ref = fa.Controller(FP, params).step(ref_pts, (3.0, 0.5))
    got = fa.Controller(FP, params).step(layout(pts, how), (3.0, 0.5))
    assert as_tuple(got) == as_tuple(ref)


@SETTINGS
@given(
    dtype=st.sampled_from(
        [np.complex128, np.bool_, np.str_, object, "datetime64[s]", "timedelta64[ms]", np.bytes_]
    ),
    m=st.integers(1, 5),
)
def test_non_real_dtypes_are_type_errors(dtype: Any, m: int) -> None:
    pts = np.ones((m, 2)).astype(dtype)
    ctrl = fa.Controller(FP)
    with pytest.raises(TypeError, match="^points: must hold real numbers"):
        ctrl.step(pts, (3.0, 0.0))
    with pytest.raises(TypeError, match="^ranges: must hold real numbers"):
        ctrl.step_scan(pts[:, 0], 0.0, 0.1, (3.0, 0.0))


# ---- LaserScan: the documented validity rules, field by field


def scan_error(n: int, angle_min: float, inc: float, rmin: float, rmax: float) -> str | None:
    """The argument the documented rules reject first, or None (docs/BAD_INPUT.md, C)."""
    if not math.isfinite(angle_min) or abs(angle_min) > 1e6:
        return "angle_min"
    if not math.isfinite(inc) or inc == 0.0 or abs(inc) * n > 2 * math.pi + abs(inc):
        return "angle_increment"
    if math.isnan(rmin) or rmin < 0.0 or rmin == math.inf:
        return "range_min"
    if math.isnan(rmax) or rmax <= 0.0:
        return "range_max"
    if rmin > rmax:
        return "range_min"
    return None


scan_float = st.one_of(any_float, st.floats(-4.0, 4.0), st.sampled_from([0.0, math.inf]))


@settings(max_examples=200, deadline=None)
@given(
    ranges=arrays(
        np.float64,
        st.integers(0, 400),
        elements=st.one_of(
            st.floats(0.0, 5.0), st.sampled_from([math.nan, math.inf, -math.inf, -1.0, 0.0])
        ),
    ),
    angle_min=st.one_of(st.floats(-7.0, 7.0), any_float),
    inc=st.one_of(
        st.sampled_from([2 * math.pi / 360, -2 * math.pi / 360, math.pi / 180]),
        st.floats(-1.0, 1.0),
        any_float,
    ),
    rmin=st.one_of(st.just(0.0), st.floats(0.0, 1.0), any_float),
    rmax=st.one_of(st.just(math.inf), st.floats(0.5, 6.0), any_float),
    goal=st.tuples(robot_float, robot_float),
    mode=modes,
)
def test_step_scan_rejects_exactly_the_invalid_scans(
    ranges: np.ndarray,
    angle_min: float,
    inc: float,
    rmin: float,
    rmax: float,
    goal: tuple,
    mode: str,
) -> None:
    ctrl = fa.Controller(FP, fa.Params(mode=mode, directions=360))
    want = scan_error(len(ranges), angle_min, inc, rmin, rmax)
    if want is None:
        c = ctrl.step_scan(ranges, angle_min, inc, goal, range_min=rmin, range_max=rmax)
        check(c)
        # the returns (REP 117): the finite ranges above zero within the limits, and -inf (an
        # object too close); without any, the fuzzy command is that of no points, and the
        # safety layer never makes it faster (directions without information are not free)
        with np.errstate(invalid="ignore"):
            ok = np.isfinite(ranges) & (ranges >= rmin) & (ranges <= rmax) & (ranges > 0)
        ok |= ranges == -np.inf
        if not ok.any():
            free = fa.Controller(FP, fa.Params(mode=mode, directions=360)).step(
                np.empty((0, 2)), goal
            )
            assert as_tuple(c)[3:] == as_tuple(free)[3:]
            assert math.hypot(c.vx, c.vy) <= math.hypot(free.vx, free.vy) + 1e-12
    else:
        with pytest.raises(ValueError, match=f"^{want}:"):
            ctrl.step_scan(ranges, angle_min, inc, goal, range_min=rmin, range_max=rmax)


# ---- Params, one field at a time

FIELDS = {
    "safe_distance": lambda v: math.isfinite(v) and v >= 0,
    "t_threshold": lambda v: math.isfinite(v) and v > 0,
    "r_threshold": lambda v: math.isfinite(v) and v > 0,
    "t_eta": lambda v: 0 <= v < 1,
    "r_eta": lambda v: 0 <= v < 1,
    "v_max": lambda v: math.isfinite(v) and v > 0,
    "omega_max": lambda v: math.isfinite(v) and v > 0,
    "turn_saturation": lambda v: math.isfinite(v) and v > 0,
    "check_horizon": lambda v: math.isfinite(v) and v > 0,
    "commit_band": lambda v: 0 <= v < 1,
    "dead_band_angle": lambda v: math.isfinite(v) and v >= 0,
}


@SETTINGS
@given(field=st.sampled_from(sorted(FIELDS)), value=st.one_of(any_float, st.floats(-2.0, 3.0)))
def test_params_accept_exactly_the_valid_range(field: str, value: float) -> None:
    if FIELDS[field](value):
        p = fa.Params(**{field: value})
        assert getattr(p, field, value) == value
    else:
        with pytest.raises(ValueError, match=f"^{field}:"):
            fa.Params(**{field: value})


@SETTINGS
@given(n=st.integers(-(2**80), 2**80))
def test_directions_accept_exactly_multiples_of_4_in_range(n: int) -> None:
    if 8 <= n <= 2**17 and n % 4 == 0:
        assert fa.Params(directions=n).directions == n
    else:
        with pytest.raises(ValueError, match="^directions:"):
            fa.Params(directions=n)


@settings(max_examples=60, deadline=None)
@given(
    sd=st.floats(0.0, 0.4),
    t=st.floats(0.5, 4.0),
    r=st.floats(0.2, 4.0),
    v=st.floats(0.01, 2.0),
    w=st.floats(0.05, 5.0),
    rotation=st.booleans(),
    n=st.sampled_from([8, 12, 36, 360]),
    mode=modes,
    pts=arrays(
        np.float64, st.tuples(st.integers(0, 30), st.just(2)), elements=st.floats(-3.0, 3.0)
    ),
    goal=st.tuples(robot_float, robot_float),
)
def test_any_valid_params_give_valid_commands(
    sd: float,
    t: float,
    r: float,
    v: float,
    w: float,
    rotation: bool,
    n: int,
    mode: str,
    pts: np.ndarray,
    goal: tuple,
) -> None:
    p = fa.Params(
        safe_distance=sd,
        t_threshold=t,
        r_threshold=r,
        v_max=v,
        omega_max=w,
        rotation=rotation,
        directions=n,
        mode=mode,
    )
    phis = -math.pi + 2 * math.pi * np.arange(n) / n
    if t <= FP.contour(phis).max() + sd:  # eq. 3 needs t_l_th > max_k l_R(phi_k) + d_s on the grid
        with pytest.raises(ValueError, match="^t_threshold:"):
            fa.Controller(FP, p)
        return
    ctrl = fa.Controller(FP, p)
    for _ in range(2):  # the default mode keeps state between cycles
        check(ctrl.step(pts, goal), v_max=v, omega_max=w, rotation=rotation)
    mf = ctrl.explain(pts, goal)
    for k in ("t_mu_O", "t_mu_G", "t_mu_mix", "r_mu_O", "r_mu_G", "r_mu_mix"):
        assert mf[k].shape == (n,)
        assert np.isfinite(mf[k]).all() and (mf[k] >= 0).all() and (mf[k] <= 1 + 1e-12).all()


# ---- footprints against a NumPy reference of eq. 1 and 2


def ref_width(c: np.ndarray, phi: float) -> float:
    n = np.array([-math.sin(phi), math.cos(phi)])
    proj = c[:, :2] @ n
    return float((proj + c[:, 2]).max() - (proj - c[:, 2]).min())


def ref_contour(c: np.ndarray, phi: float) -> float:
    u = np.array([math.cos(phi), math.sin(phi)])
    along = c[:, :2] @ u
    cross = c[:, 0] * u[1] - c[:, 1] * u[0]
    disc = c[:, 2] ** 2 - cross**2
    hit = disc >= 0
    return float(max(0.0, (along[hit] + np.sqrt(disc[hit])).max())) if hit.any() else 0.0


circle_st = st.tuples(st.floats(-1.0, 1.0), st.floats(-1.0, 1.0), st.floats(0.01, 0.8))


@SETTINGS
@given(circles=st.lists(circle_st, min_size=1, max_size=6), phi=st.floats(-10.0, 10.0))
def test_width_and_contour_match_the_equations(circles: list, phi: float) -> None:
    fp = fa.Footprint.circles(circles)
    c = np.array(circles)
    assert fp.width(phi) == pytest.approx(ref_width(c, phi), abs=1e-9)
    assert fp.contour(phi) == pytest.approx(ref_contour(c, phi), abs=1e-9)
    phis = np.linspace(-math.pi, math.pi, 7)
    assert np.allclose(fp.width(phis), [ref_width(c, p) for p in phis])
    lo, hi = fp.min_width(), fp.max_width()
    assert lo <= hi + 1e-12
    assert lo <= min(ref_width(c, p) for p in phis) + 1e-9
    # phi_star is on a 0.1 degree grid; w_R changes by at most 2 * reach per radian
    slack = 2 * fp.reach() * math.radians(0.1)
    assert fp.width(fp.narrowest_direction()) == pytest.approx(lo, abs=slack)


@SETTINGS
@given(circles=st.lists(st.tuples(any_float, any_float, any_float), min_size=0, max_size=4))
def test_any_circle_values_build_or_raise_naming_the_circle(circles: list) -> None:
    def valid(x: float, y: float, r: float) -> bool:
        ok = math.isfinite(x) and math.isfinite(y) and math.isfinite(r) and r > 0
        return ok and math.hypot(x, y) + r <= 1e6

    if circles and all(valid(*c) for c in circles):
        fp = fa.Footprint.circles(circles)
        assert len(fp) == len(circles)
        assert math.isfinite(fp.min_width()) and math.isfinite(fp.max_width())
    else:
        with pytest.raises(ValueError, match=r"^circles(\[\d+\](\.radius|\.center)?)?:"):
            fa.Footprint.circles(circles)


@SETTINGS
@given(
    side=st.sampled_from(["left", "right", "L", "R", "up", "", "LEFT", "Left"]),
    length=st.one_of(st.floats(0.0, 0.5), any_float),
    radius=st.one_of(st.floats(0.01, 0.4), any_float),
    angle=st.one_of(st.floats(-180.0, 180.0), any_float),
)
def test_any_arm_builds_or_raises_naming_the_field(
    side: str, length: float, radius: float, angle: float
) -> None:
    known = side in ("left", "Left", "LEFT", "l", "L", "right", "Right", "RIGHT", "r", "R")
    if not known:
        with pytest.raises(ValueError, match="^side:"):
            fa.Arm(side, (0.0, 0.25), length, radius, angle_deg=angle)
        return
    if not math.isfinite(length) or length < 0:
        want = "length"
    elif not (math.isfinite(radius) and radius > 0):
        want = "radius"
    elif not math.isfinite(math.radians(angle)):
        want = "angle"
    else:
        arm = fa.Arm(side, (0.0, 0.25), length, radius, angle_deg=angle)
        assume(0.25 + length + radius <= 1e6)
        fp = fa.Footprint.with_arms(0.35, [arm])
        assert len(fp) == 2 and fp.arms[0].side in ("left", "right")
        return
    with pytest.raises(ValueError, match=f"^{want}:"):
        fa.Arm(side, (0.0, 0.25), length, radius, angle_deg=angle)
