"""BARN-like worlds, generated: ``generate_worlds(count, seed)`` (or ``fuzzyavoid bench barn
--generate N --seed S``).

The worlds are made as BARN's were (Perille, Truong, Xiao, Stone, "Benchmarking Metric Ground
Navigation", SSRR 2020): a 30 x 30 grid of 0.15 m cells in a 4.5 m wide corridor, each cell
filled at random with probability ``fill``, then ``smoothing`` passes of a cellular automaton
(a cell with more than four filled neighbours of eight fills, one with fewer than four
empties), and a cylinder of radius 0.075 m on every filled cell. A world is kept only if a
robot of half-width ``clearance`` [m] (0.35: the Jackal's 0.25 plus 0.1 m) can go through
it from the bottom row to the top one; else it is drawn again. The kept path (the shortest
one in cells) is the world's reference path for BARN's optimal time and metric.

The layout and the frame are those of the shipped ``worlds.json`` (its ``PROVENANCE.md``):
cell ``(col, row)`` at ``x = col * 0.15 - 4.575``, ``y = row * 0.15 + 5.075``; side walls at
columns 1 and 30 from row -33 up, a back wall at row -33; start (-2.25, 3) facing +y, goal
(-2.25, 13). The result is a dict shaped like that file (``cylinder_radius``, ``init``,
``goal``, ``worlds``: ``index``, ``cylinders``, ``path_cells``, plus ``fill`` and
``smoothing``), so every tool that reads the file reads it (``json.dump`` it to keep it).

Fill and smoothing are drawn per world, uniform in ``fill`` (0.30, 0.45) and ``smoothing``
{1, 2}: the filled share of the kept fields then spreads as BARN's does (200 worlds of seed 0:
10th percentile 7.5 %, median 12.1 %, 90th 18.6 %; BARN's 150 shared worlds: 5.0, 12.3 and
20.7 %). A seed gives the same worlds on every machine (NumPy's
PCG64).
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from fuzzyavoid.barn import BARN_CELL, cell_to_metres

__all__ = ["FIELD_COLS", "FIELD_ROWS", "generate_world", "generate_worlds", "passage"]

#: The field's columns (BARN's 2..29; 1 and 30 are the side walls) and rows.
FIELD_COLS = range(2, 30)
FIELD_ROWS = range(0, 30)
#: The rows of the corridor's side walls and of its back wall.
WALL_ROWS = range(-33, 30)
BACK_ROW = -33
#: BARN's header: cylinder radius [m], start (x, y, yaw [deg]), goal (x, y) [m].
CYLINDER_RADIUS = 0.075
INIT = [-2.25, 3.0, 90.0]
GOAL = [-2.25, 13.0]
#: Draws per world before giving up (a world with no passage is drawn again).
MAX_DRAWS = 1000


def _smooth(field: np.ndarray, passes: int) -> np.ndarray:
    """``passes`` passes of the cave automaton on a (rows, cols) bool field; the side walls
    count as filled, the open ends below and above as empty."""
    f = field.copy()
    for _ in range(passes):
        padded = np.zeros((f.shape[0] + 2, f.shape[1] + 2), dtype=np.int8)
        padded[1:-1, 1:-1] = f
        padded[:, 0] = padded[:, -1] = 1
        n = sum(
            padded[1 + dr : padded.shape[0] - 1 + dr, 1 + dc : padded.shape[1] - 1 + dc]
            for dr in (-1, 0, 1)
            for dc in (-1, 0, 1)
            if (dr, dc) != (0, 0)
        )
        f = np.where(n > 4, True, np.where(n < 4, False, f))
    return f


def passage(filled: set[tuple[int, int]], clearance: float = 0.35) -> list[tuple[int, int]] | None:
    """The shortest 8-connected path of cells ``(col, row)`` from the field's bottom row to
    its top row whose cells all keep ``clearance`` [m] plus a cylinder's radius from every
    filled cell's centre (and from the side walls), or None when there is none."""
    reach = (clearance + CYLINDER_RADIUS) / BARN_CELL
    r = math.ceil(reach)
    offsets = [
        (dc, dr) for dc in range(-r, r + 1) for dr in range(-r, r + 1) if math.hypot(dc, dr) < reach
    ]
    walls = {(c, row) for c in (1, 30) for row in range(-r - 1, 30 + r + 1)}
    blocked = filled | walls

    def free(cell: tuple[int, int]) -> bool:
        c, row = cell
        return all((c + dc, row + dr) not in blocked for dc, dr in offsets)

    top = FIELD_ROWS[-1]
    start = [(c, FIELD_ROWS[0]) for c in FIELD_COLS if free((c, FIELD_ROWS[0]))]
    dist: dict[tuple[int, int], float] = {s: 0.0 for s in start}
    parent: dict[tuple[int, int], tuple[int, int] | None] = {s: None for s in start}
    heap = [(0.0, s) for s in start]
    heapq.heapify(heap)
    steps = [(dc, dr) for dc in (-1, 0, 1) for dr in (-1, 0, 1) if (dc, dr) != (0, 0)]
    while heap:
        d, cell = heapq.heappop(heap)
        if d > dist[cell]:
            continue
        if cell[1] == top:
            path = [cell]
            while (p := parent[path[-1]]) is not None:
                path.append(p)
            return path[::-1]
        for dc, dr in steps:
            nxt = (cell[0] + dc, cell[1] + dr)
            if nxt[0] not in FIELD_COLS or nxt[1] not in FIELD_ROWS:
                continue
            nd = d + math.hypot(dc, dr)
            if nd < dist.get(nxt, math.inf) and free(nxt):
                dist[nxt] = nd
                parent[nxt] = cell
                heapq.heappush(heap, (nd, nxt))
    return None


def _cylinders(filled: set[tuple[int, int]]) -> list[list[float]]:
    """The cylinder centres [m]: the filled field cells, the side walls, the back wall."""
    cells = sorted(filled)
    cells += [(c, row) for c in (1, 30) for row in WALL_ROWS]
    cells += [(c, BACK_ROW) for c in FIELD_COLS]
    return [list(cell_to_metres(c, row)) for c, row in cells]


def generate_world(
    rng: np.random.Generator,
    index: int | str = 0,
    *,
    fill: float | tuple[float, float] = (0.30, 0.45),
    smoothing: int | Sequence[int] = (1, 2),
    clearance: float = 0.35,
) -> dict[str, Any]:
    """One world (an entry of ``worlds``) drawn from ``rng``: ``fill`` a probability in
    [0, 1) or a (low, high) range to draw it from; ``smoothing`` a number of passes or the
    choices to draw it from; ``clearance`` [m] the half-width of the robot that must get
    through. Raises ValueError naming the argument for a bad one, and when no world with a
    passage turns up in :data:`MAX_DRAWS` draws (too high a fill or clearance)."""
    lo, hi = (fill, fill) if isinstance(fill, (int, float)) else fill
    if not (0.0 <= lo <= hi < 1.0):
        raise ValueError(f"fill: must be in [0, 1) (a range: low <= high), got {fill!r}")
    passes = [smoothing] if isinstance(smoothing, int) else list(smoothing)
    if not passes or any(not isinstance(p, int) or p < 0 for p in passes):
        raise ValueError(f"smoothing: must be whole numbers >= 0, got {smoothing!r}")
    if not (math.isfinite(clearance) and clearance > 0.0):
        raise ValueError(f"clearance: must be finite and > 0, got {clearance!r}")
    shape = (len(FIELD_ROWS), len(FIELD_COLS))
    for _ in range(MAX_DRAWS):
        p = float(rng.uniform(lo, hi)) if hi > lo else lo
        s = int(rng.choice(passes))
        field = _smooth(rng.random(shape) < p, s)
        filled = {(FIELD_COLS[j], FIELD_ROWS[i]) for i, j in zip(*np.nonzero(field))}
        path = passage(filled, clearance)
        if path is not None:
            return {
                "index": index,
                "cylinders": _cylinders(filled),
                "path_cells": [[c, row] for c, row in path],
                "fill": p,
                "smoothing": s,
            }
    raise ValueError(
        f"fill: no world with a passage for clearance {clearance} m in {MAX_DRAWS} draws "
        f"(fill {fill!r}, smoothing {smoothing!r})"
    )


def generate_worlds(count: int, seed: int = 0, **kwargs: Any) -> dict[str, Any]:
    """``count`` worlds from ``seed``, as a dict shaped like BARN's ``worlds.json``; world
    ``k`` is ``index`` ``"gen-<seed>-<k>"``. Keyword arguments as :func:`generate_world`.
    Raises ValueError naming ``count`` or ``seed`` when either is not a whole number
    (``count`` >= 1, ``seed`` >= 0)."""
    if isinstance(count, bool) or not isinstance(count, int) or count < 1:
        raise ValueError(f"count: must be a whole number >= 1, got {count!r}")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ValueError(f"seed: must be a whole number >= 0, got {seed!r}")
    rng = np.random.default_rng(seed)
    worlds = [generate_world(rng, f"gen-{seed}-{k}", **kwargs) for k in range(count)]
    return {
        "cylinder_radius": CYLINDER_RADIUS,
        "init": list(INIT),
        "goal": list(GOAL),
        "worlds": worlds,
    }
