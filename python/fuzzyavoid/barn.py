"""The BARN worlds (Perille, Truong, Xiao, Stone, "Benchmarking Metric Ground Navigation",
SSRR 2020) as this project reads them: the worlds file and where it is found, BARN's grid
coordinates, the reference path's optimal time and BARN's metric, and the settings of a BARN run
(the Jackal-like footprint, the sensor, the limits). The runner is :mod:`fuzzyavoid.bench`;
the file's format is described where the file is (``PROVENANCE.md`` beside it).
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

#: The Jackal's footprint: (x, y, radius) of two circles in the robot frame [m]. The Jackal is
#: 0.508 m x 0.430 m; these two circles cover it.
JACKAL_CIRCLES: tuple[tuple[float, float, float], ...] = ((0.127, 0.0, 0.25), (-0.127, 0.0, 0.25))
#: The Jackal's top speed [m/s], which BARN's optimal time assumes.
JACKAL_SPEED = 2.0
#: Goal tolerance [m] and time limit [s] of a BARN run.
BARN_GOAL_TOLERANCE = 1.0
BARN_MAX_TIME = 100.0
#: Translational acceleration limit [m/s^2] of the episodes.
BARN_A_MAX = 0.5
#: The lidar: beams, field of view [deg], range [m].
BARN_SENSOR: dict[str, Any] = {"beams": 1440, "fov_deg": 360.0, "range_max": 4.0}
#: BARN's occupancy grid: cell size [m] and the offsets of ``cell_to_metres`` [m].
BARN_CELL = 0.15
BARN_X0 = -0.075 - 4.5
BARN_Y0 = 0.075 + 5.0
#: The ``--grid`` sweep: v_max [m/s] and safe_distance [m].
BARN_GRID_V: tuple[float, ...] = (0.5, 1.0, 1.5)
BARN_GRID_DS: tuple[float, ...] = (0.02, 0.05, 0.1, 0.2)
#: Where the worlds file lies inside a data directory.
BARN_WORLDS_RELPATH = Path("barn") / "worlds.json"

#: Outcomes of a row, in the order the summaries list them.
OUTCOMES: tuple[str, ...] = ("reached", "collided", "stuck", "unreachable", "timeout", "error")


class WorldsFileError(Exception):
    """The worlds file is missing, unreadable or not shaped like BARN's ``worlds.json``.
    ``str(error)`` is one line naming the path(s)."""


# --------------------------------------------------------------------------------------------
# The worlds file


def default_worlds_paths() -> list[Path]:
    """Where the worlds file is looked for when no path is given, in order:
    ``$FUZZYAVOID_DATA/barn/worlds.json`` (when the variable is set) and
    ``../shared/data/barn/worlds.json`` relative to the current directory."""
    paths: list[Path] = []
    env = os.environ.get("FUZZYAVOID_DATA")
    if env:
        paths.append(Path(env) / BARN_WORLDS_RELPATH)
    paths.append(Path.cwd().parent / "shared" / "data" / BARN_WORLDS_RELPATH)
    return paths


def load_worlds(path: str | Path | None = None) -> dict[str, Any]:
    """Read BARN's ``worlds.json`` (``path``, or the first of :func:`default_worlds_paths` that
    exists) and return its dict: ``cylinder_radius`` [m], ``init`` [x, y, yaw_deg], ``goal``
    [x, y] and ``worlds`` (each ``index``, ``cylinders`` [[x, y], ...] in metres and
    ``path_cells`` [[col, row], ...]).

    Raises :class:`WorldsFileError` (one line, naming the paths tried) when it is missing,
    unreadable or lacks those keys.
    """
    if path is not None:
        tried = [Path(path)]
    else:
        tried = default_worlds_paths()
    found = next((p for p in tried if p.is_file()), None)
    if found is None:
        if path is not None:
            raise WorldsFileError(f"BARN worlds file not found: {tried[0]}")
        raise WorldsFileError(
            "BARN worlds file not found; tried "
            + ", ".join(str(p) for p in tried)
            + " (give --worlds-file PATH or set FUZZYAVOID_DATA to the data folder)"
        )
    try:
        data = json.loads(found.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, ValueError) as e:
        reason = getattr(e, "strerror", None) or " ".join(str(e).split())
        raise WorldsFileError(f"{found}: cannot read the BARN worlds file: {reason}") from None
    _check_worlds(data, found)
    return data


def _check_worlds(data: Any, path: Path) -> None:
    """Raise :class:`WorldsFileError` unless ``data`` has the keys :func:`load_worlds` names."""

    def bad(problem: str) -> WorldsFileError:
        return WorldsFileError(f"{path}: not a BARN worlds file: {problem}")

    if not isinstance(data, dict):
        raise bad("expected a JSON object")
    for key in ("cylinder_radius", "init", "goal", "worlds"):
        if key not in data:
            raise bad(f"missing key '{key}'")
    if not isinstance(data["worlds"], list) or not data["worlds"]:
        raise bad("'worlds' must be a non-empty list")
    for i, w in enumerate(data["worlds"]):
        if not isinstance(w, dict) or not all(k in w for k in ("index", "cylinders")):
            raise bad(f"worlds[{i}] needs 'index' and 'cylinders'")


def cell_to_metres(col: float, row: float) -> tuple[float, float]:
    """A cell of BARN's 30 x 30 grid, ``(col, row)``, as world coordinates ``(x, y)`` [m]
    (as BARN's ``run.py`` converts its A* path)."""
    return (col * BARN_CELL + BARN_X0, row * BARN_CELL + BARN_Y0)


def path_polyline(world: Mapping[str, Any], header: Mapping[str, Any]) -> list[tuple[float, float]]:
    """The reference path of a world [m]: the start, the world's A* ``path_cells`` in metres,
    the goal."""
    start = (float(header["init"][0]), float(header["init"][1]))
    goal = (float(header["goal"][0]), float(header["goal"][1]))
    cells = [cell_to_metres(float(c), float(r)) for c, r in world.get("path_cells", [])]
    return [start, *cells, goal]


def optimal_time(world: Mapping[str, Any], header: Mapping[str, Any]) -> float:
    """BARN's optimal time [s]: the length of :func:`path_polyline` over the Jackal's 2 m/s."""
    pts = path_polyline(world, header)
    length = sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(pts, pts[1:]))
    return length / JACKAL_SPEED


def barn_metric(reached: bool, time: float | None, ot: float) -> float:
    """BARN's score of one run: ``reached * OT / clip(time, 2 OT, 8 OT)`` (``time`` and the
    optimal time ``ot`` in seconds); 0 for a run that did not reach the goal."""
    if not reached or time is None or ot <= 0.0:
        return 0.0
    return ot / min(max(float(time), 2.0 * ot), 8.0 * ot)


# --------------------------------------------------------------------------------------------
# Scenarios
