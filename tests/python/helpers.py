"""Helpers shared by the Python tests: the paper's robots and an analytic circle scan."""

from __future__ import annotations

import math
from typing import Any, Callable

import fuzzyavoid as fa
import numpy as np
import pytest


def arm_robot(left_deg: float, right_deg: float) -> fa.Footprint:
    """The paper's arm robot (Table 1): body 0.35, arms r = 0.25, L = 0.25, axes (0, +-0.25)."""
    return fa.Footprint.with_arms(
        body_radius=0.35,
        arms=[
            fa.Arm(side="left", axis=(0.0, 0.25), length=0.25, radius=0.25, angle_deg=left_deg),
            fa.Arm(side="right", axis=(0.0, -0.25), length=0.25, radius=0.25, angle_deg=right_deg),
        ],
    )


def scan_circles(
    circles: list[tuple[float, float, float]],
    pose: tuple[float, float, float],
    beams: int = 1440,
    range_max: float = 4.0,
) -> np.ndarray:
    """Full-circle ranges (robot frame, beam k at -pi + 2 pi k / beams) of world circles."""
    x, y, yaw = pose
    a = yaw - math.pi + 2 * math.pi * np.arange(beams) / beams
    c, s = np.cos(a), np.sin(a)
    best = np.full(beams, np.inf)
    for cx, cy, r in circles:
        qx, qy = cx - x, cy - y
        along = qx * c + qy * s
        cross = qx * s - qy * c
        disc = r * r - cross * cross
        t = along - np.sqrt(np.maximum(disc, 0.0))
        hit = (disc >= 0) & (t > 0)
        best = np.where(hit & (t < best), t, best)
    best[best > range_max] = np.inf
    return best


def situations() -> list[tuple[str, fa.Footprint, float, float]]:
    """The paper-4.1 situations: (name, footprint, psi in degrees, gap w_G)."""
    disc = fa.Footprint.circles([(0.0, 0.0, 0.60)])
    return [
        ("A1", disc, 0.0, 1.50),
        ("A2", arm_robot(0, 0), 0.0, 1.50),
        ("A3", arm_robot(0, 0), 0.0, 1.30),
        ("A4", arm_robot(0, 0), 90.0, 1.30),
        ("A5", arm_robot(0, 0), 90.0, 1.20),
        ("A6", arm_robot(45, 45), 0.0, 1.20),
        ("A7", arm_robot(45, 45), 90.0, 1.20),
        ("B1", arm_robot(90, 0), 90.0, 1.20),
        ("B2", arm_robot(90, 0), 72.0, 1.20),
    ]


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
