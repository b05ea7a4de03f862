"""The lidar rays of a run, for the pictures of :mod:`fuzzyavoid.plot` and
:mod:`fuzzyavoid.video`.

A run's :class:`~fuzzyavoid.sim.Result` keeps the trajectory but not the scans, so the scans
are taken again by replaying the episode (the simulator is deterministic: the same scenario and
mode give the same cycles, noise and dropouts included). A ray goes from the robot's centre,
where the simulated lidar sits, to its return; a beam without a return (``inf``) is drawn
fainter, out to ``range_max``; a dropped beam (NaN) is not drawn.

Rays are drawn by default only for scans of at most :data:`RAYS_MAX_BEAMS` beams: the
simulator's default 1440-beam full circle draws as a solid disc that hides the path.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from .scenario import Scenario
from .sim import make_simulator

if TYPE_CHECKING:  # pragma: no cover - typing only
    from matplotlib.axes import Axes

__all__ = ["RAYS_MAX_BEAMS", "Scan", "ScanReplay", "draw_rays", "want_rays"]

#: Scans of at most this many beams get their rays drawn by default (``rays=None``): a 360-beam
#: scan (1 degree apart, as the real logs' lasers) still shows the path between its rays.
RAYS_MAX_BEAMS = 360

_RAY = "#d02020"


def want_rays(rays: bool | None, beams: int) -> bool:
    """Whether to draw rays: ``rays`` when given, else (None) whether a scan of ``beams`` beams
    has at most :data:`RAYS_MAX_BEAMS`."""
    if rays is None:
        return int(beams) <= RAYS_MAX_BEAMS
    return bool(rays)


@dataclass(frozen=True, eq=False)
class Scan:
    """One scan of a replayed episode: the cycle's clock ``time`` [s], the robot ``pose``
    (x [m], y [m], yaw [rad], world frame) where it was taken, ``ranges`` [m] at ``angles``
    [rad] (robot frame)."""

    time: float
    pose: tuple[float, float, float]
    ranges: np.ndarray = field(repr=False)
    angles: np.ndarray = field(repr=False)


class ScanReplay:
    """Replay ``scenario`` (in ``mode``) and give the scan of any trajectory row, rows asked
    for in increasing order (each call steps the simulator on, never back).

    Row ``k`` of :attr:`~fuzzyavoid.sim.Result.trajectory` is the pose at which cycle ``k``
    scans and decides; the last row, where the episode ended, has no cycle of its own, and
    gets the scan of the last cycle."""

    def __init__(self, scenario: Scenario, *, mode: str | None = None) -> None:
        self._sim = make_simulator(scenario, mode=mode)
        self._cycles = 0
        self._last: Scan | None = None

    def at(self, row: int) -> Scan:
        """The scan of trajectory row ``row`` (>= 0, not below a row asked for before)."""
        if row < 0:
            raise ValueError(f"row: must be >= 0, got {row}")
        if row < self._cycles - 1:
            raise ValueError(f"row: the replay is at row {self._cycles - 1}, got {row}")
        sim = self._sim
        before: tuple[float, tuple[float, float, float]] | None = None
        while self._cycles <= row and sim.outcome == "running":
            x, y, yaw = (float(v) for v in sim.pose)
            before = (float(sim.time), (x, y, yaw))
            sim.step()
            self._cycles += 1
        if before is not None:
            self._last = Scan(
                time=before[0],
                pose=before[1],
                ranges=np.array(sim.scan(), dtype=float),
                angles=np.array(sim.scan_angles(), dtype=float),
            )
        if self._last is None:  # pragma: no cover - every episode has a first cycle
            raise RuntimeError("the replayed episode has no cycle")
        return self._last


def ray_segments(scan: Scan, range_max: float) -> tuple[np.ndarray, np.ndarray]:
    """The rays of ``scan`` as world-frame segments (N, 2, 2) [m]: those with a return, and
    those without (to ``range_max`` [m]); dropped beams (NaN) are left out."""
    x, y, yaw = scan.pose
    r = np.asarray(scan.ranges, dtype=float)
    a = np.asarray(scan.angles, dtype=float) + yaw
    hit = np.isfinite(r)
    miss = np.isposinf(r)
    out = []
    for mask, length in ((hit, r), (miss, np.full_like(r, float(range_max)))):
        n = int(mask.sum())
        seg = np.empty((n, 2, 2))
        seg[:, 0, 0] = x
        seg[:, 0, 1] = y
        seg[:, 1, 0] = x + length[mask] * np.cos(a[mask])
        seg[:, 1, 1] = y + length[mask] * np.sin(a[mask])
        out.append(seg)
    return out[0], out[1]


def draw_rays(
    ax: Axes, scan: Scan, range_max: float, *, color: Any = _RAY, label: str | None = None
) -> list[Any]:
    """Draw the rays of ``scan`` on ``ax`` as line collections, under the path (the rays with
    a return, labelled ``label`` for a legend; beams without a return fainter, out to
    ``range_max`` [m]); returns the artists."""
    from matplotlib.collections import LineCollection

    hits, misses = ray_segments(scan, range_max)
    artists = []
    for seg, alpha, name in ((hits, 0.35, label), (misses, 0.12, None)):
        if len(seg):
            lc = LineCollection(
                list(seg), colors=[color], linewidths=0.4, alpha=alpha, zorder=2.5, label=name
            )
            ax.add_collection(lc, autolim=False)
            artists.append(lc)
    return artists
