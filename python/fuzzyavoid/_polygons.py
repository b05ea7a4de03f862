"""Plane geometry of scenario obstacles: distances to segments, points in polygons, areas and
self-intersections (pure Python, for the checks of a scenario file and for
:meth:`fuzzyavoid.scenario.Obstacle.distance`)."""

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


def _polygon_area(pts: Sequence[Point]) -> float:
    """Signed area (positive counter-clockwise)."""
    n = len(pts)
    return 0.5 * sum(
        pts[i][0] * pts[(i + 1) % n][1] - pts[(i + 1) % n][0] * pts[i][1] for i in range(n)
    )


def _cross(o: Point, a: Point, b: Point) -> float:
    """z of (a - o) x (b - o)."""
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def _segments_intersect(p1: Point, p2: Point, q1: Point, q2: Point) -> bool:
    """Whether segments p1p2 and q1q2 cross or touch."""
    d1, d2 = _cross(q1, q2, p1), _cross(q1, q2, p2)
    d3, d4 = _cross(p1, p2, q1), _cross(p1, p2, q2)
    if d1 * d2 < 0 and d3 * d4 < 0:
        return True  # proper crossing

    def on(a: Point, b: Point, c: Point) -> bool:
        """Whether ``c`` (collinear with a, b) lies within the segment's bounding box."""
        in_x = min(a[0], b[0]) <= c[0] <= max(a[0], b[0])
        return in_x and min(a[1], b[1]) <= c[1] <= max(a[1], b[1])

    return (
        (d1 == 0 and on(q1, q2, p1))
        or (d2 == 0 and on(q1, q2, p2))
        or (d3 == 0 and on(p1, p2, q1))
        or (d4 == 0 and on(p1, p2, q2))
    )


def _self_intersection(pts: Sequence[Point]) -> tuple[int, int] | None:
    """The first pair of non-adjacent polygon edges that touch or cross, or None."""
    n = len(pts)
    for i in range(n):
        for j in range(i + 1, n):
            if j == i + 1 or (i == 0 and j == n - 1):
                continue
            if _segments_intersect(pts[i], pts[(i + 1) % n], pts[j], pts[(j + 1) % n]):
                return (i, j)
    return None


# --------------------------------------------------------------------------------------------
# A minimal TOML writer (the standard library reads TOML but does not write it)
