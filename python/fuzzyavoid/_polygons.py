"""Plane geometry of scenario obstacles: distances to segments, points in polygons (pure
Python, for :meth:`fuzzyavoid.scenario.Obstacle.distance`)."""

from __future__ import annotations

import math
from collections.abc import Sequence

Point = tuple[float, float]


def _segment_distance(px: float, py: float, a: Point, b: Point) -> float:
    """Distance from point (px, py) to segment ab."""
    ax, ay = a
    dx, dy = b[0] - ax, b[1] - ay
    ll = dx * dx + dy * dy
    t = 0.0 if ll == 0.0 else max(0.0, min(1.0, ((px - ax) * dx + (py - ay) * dy) / ll))
    return math.hypot(px - (ax + t * dx), py - (ay + t * dy))


def _inside_polygon(pts: Sequence[Point], px: float, py: float) -> bool:
    """Even-odd test: whether (px, py) lies inside the closed polygon ``pts``."""
    inside = False
    n = len(pts)
    for i in range(n):
        (x0, y0), (x1, y1) = pts[i], pts[(i + 1) % n]
        if (y0 > py) != (y1 > py):
            xc = x0 + (py - y0) * (x1 - x0) / (y1 - y0)
            if px < xc:
                inside = not inside
    return inside
