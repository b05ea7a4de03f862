"""Footprint: the paper's Tables 1-3 and bad input."""

from __future__ import annotations

import math

import fuzzyavoid as fa
import numpy as np
import pytest
from helpers import arm_robot, situations

TABLE2 = {
    "A1": 1.20,
    "A2": 1.00,
    "A3": 1.00,
    "A4": 0.85,
    "A5": 0.85,
    "A6": 1.35,
    "A7": 0.78,
    "B1": 0.85,
    "B2": 0.76,
}


@pytest.mark.parametrize("name,fp,psi,_gap", situations())
def test_table2_widths(name: str, fp: fa.Footprint, psi: float, _gap: float) -> None:
    assert fp.width(-math.radians(psi)) == pytest.approx(TABLE2[name], abs=0.005)


def test_table3_min_max() -> None:
    one = fa.Footprint.circles([(0.0, 0.0, 0.70)])
    assert one.min_width() == pytest.approx(1.40, abs=0.005)
    assert one.max_width() == pytest.approx(1.40, abs=0.005)
    arms = arm_robot(45, 45)
    assert arms.max_width() == pytest.approx(1.35, abs=0.005)
    assert arms.min_width() == pytest.approx(0.78, abs=0.005)


def test_b_arms_narrowest_direction() -> None:
    b = arm_robot(90, 0)
    assert b.min_width() == pytest.approx(0.76, abs=0.005)
    assert math.degrees(b.narrowest_direction()) == pytest.approx(-71.5, abs=0.5)


def test_width_period_and_contour_of_one_circle() -> None:
    fp = arm_robot(90, 0)
    phi = np.linspace(-math.pi, math.pi, 37)
    assert np.allclose(fp.width(phi), fp.width(phi + math.pi))
    disc = fa.Footprint.circles([(0.1, 0.0, 0.5)])
    # contour of an off-centre circle: 0.6 ahead, 0.4 behind
    assert disc.contour(0.0) == pytest.approx(0.6)
    assert disc.contour(math.pi) == pytest.approx(0.4)
    assert disc.width(0.3) == pytest.approx(1.0)


def test_arm_positions_follow_the_spec() -> None:
    left = fa.Arm("left", (0.0, 0.25), 0.25, 0.25, angle_deg=90.0)
    right = fa.Arm("right", (0.0, -0.25), 0.25, 0.25, angle_deg=90.0)
    assert left.circle() == pytest.approx((0.0, 0.5, 0.25))
    assert right.circle() == pytest.approx((0.0, -0.5, 0.25))
    fp = arm_robot(0, 0)
    moved = fp.with_arm_angle(0, math.radians(90))
    assert moved.circle_array()[1] == pytest.approx([0.0, 0.5, 0.25])
    assert fp.circle_array()[1] == pytest.approx([0.25, 0.25, 0.25])  # unchanged


@pytest.mark.parametrize(
    "make,arg",
    [
        (lambda: fa.Footprint.circles([(0, 0, 0.0)]), "radius"),
        (lambda: fa.Footprint.circles([(0, 0, -1.0)]), "radius"),
        (lambda: fa.Footprint.circles([(0, 0, float("nan"))]), "radius"),
        (lambda: fa.Footprint.circles([(float("inf"), 0, 1.0)]), "center"),
        (lambda: fa.Footprint.circles([]), "circles"),
        (lambda: fa.Footprint.with_arms(0.0, []), "body_radius"),
        (lambda: fa.Arm("up", (0, 0), 0.2, 0.2), "side"),
        (lambda: fa.Arm("left", (0, 0), 0.2, -0.2), "radius"),
        (lambda: fa.Arm("left", (0, 0), -0.2, 0.2), "length"),
        (lambda: fa.Arm("left", (0, 0), 0.2, 0.2, angle_deg=float("nan")), "angle"),
        (lambda: arm_robot(0, 0).with_arm_angle(5, 0.0), "index"),
    ],
)
def test_bad_footprints_raise_value_error_naming_the_argument(make, arg: str) -> None:
    with pytest.raises(ValueError, match=arg):
        make()


def test_wrong_types_raise_type_error() -> None:
    with pytest.raises(TypeError, match="circles"):
        fa.Footprint.circles([(0.0, 0.0)])
    with pytest.raises(TypeError, match="axis"):
        fa.Arm("left", "abc", 0.2, 0.2)


def test_arm_angles_in_degrees_agree_with_radians() -> None:
    """Radians under bare names, degrees under ``_deg``: both forms give the same footprint."""
    fp = arm_robot(45, 45)
    a = fp.with_arm_angle(1, math.radians(30.0))
    b = fp.with_arm_angle_deg(1, 30.0)
    np.testing.assert_allclose(a.circle_array(), b.circle_array(), rtol=0, atol=1e-12)
    assert b.arms[1].angle_deg == pytest.approx(30.0)
    c = fa.Controller(fp)
    c.set_arm_angle_deg(0, -20.0)
    np.testing.assert_allclose(
        c.footprint.circle_array(),
        fp.with_arm_angle(0, math.radians(-20.0)).circle_array(),
        rtol=0,
        atol=1e-12,
    )
