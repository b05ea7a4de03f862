"""Figures of simulated runs: trajectories (paper Fig. 10), yaw (Fig. 11), the membership
functions of one cycle (Figs. 5, 6, 9), optionally with the lidar rays
(:mod:`fuzzyavoid.rays`); the animated GIFs and MP4s are in :mod:`fuzzyavoid.video`.

matplotlib is optional (``pip install 'fuzzyavoid[plot]'``) and imported only when a figure is
made; without it every function raises :class:`PlotUnavailableError`. Figures are drawn on
matplotlib's non-interactive Agg canvas (no pyplot, no GUI, the global backend is left alone).

The simulator records the trajectory (t, x, y, yaw, vx, vy, omega) but not the clearance of
every cycle (only its minimum per obstacle), so the time-history panels show yaw, speed and
turn rate; the minimum clearances are written in the title and legend.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .rays import Scan, ScanReplay, draw_rays, want_rays
from .scenario import Obstacle, Scenario
from .sim import Result, Snapshot

if TYPE_CHECKING:  # pragma: no cover - typing only
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = [
    "PLOT_INSTALL_HINT",
    "PlotUnavailableError",
    "draw_world",
    "plot_memberships",
    "plot_run",
    "plot_trajectory",
    "plot_demo",
    "save_gif",  # noqa: F822 - from fuzzyavoid.video, on first use (__getattr__)
]

#: What to install for plotting.
PLOT_INSTALL_HINT = "pip install 'fuzzyavoid[plot]'"

#: Footprints are drawn every this many seconds of the trajectory (as in the paper's Fig. 10).
SNAPSHOT_INTERVAL = 2.0

_OBSTACLE_FACE = "#9a9a9a"
_OBSTACLE_EDGE = "#404040"
_WALL = "#303030"
_PATH = "#1f5fbf"


class PlotUnavailableError(RuntimeError):
    """matplotlib (or pillow, for GIFs) is not installed."""


def _require_matplotlib() -> Any:
    """Import matplotlib or raise :class:`PlotUnavailableError` with the install hint."""
    try:
        import matplotlib  # noqa: F401
        from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: F401
        from matplotlib.figure import Figure  # noqa: F401
    except ImportError as e:
        raise PlotUnavailableError(
            f"plotting needs matplotlib, which is not installed: {PLOT_INSTALL_HINT}"
        ) from e
    return matplotlib


def _figure(width: float, height: float) -> Figure:
    """A figure on an Agg canvas (independent of the pyplot backend)."""
    _require_matplotlib()
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _save(fig: Figure, path: str | Path, dpi: int = 120) -> Path:
    """Write ``fig`` to ``path`` (format from the suffix)."""
    p = Path(path)
    fig.savefig(p, dpi=dpi)
    return p


# --------------------------------------------------------------------------------------------
# World and robot drawing


def _world_extent(
    scenario: Scenario, extra: np.ndarray | None = None, margin: float = 0.4
) -> tuple[float, float, float, float]:
    """Axis limits (x0, x1, y0, y1) around the static obstacles, start, goal and ``extra``."""
    xs: list[float] = [scenario.start[0], scenario.goal[0]]
    ys: list[float] = [scenario.start[1], scenario.goal[1]]
    for o in scenario.obstacles:
        if o.moving:
            continue  # a moving obstacle may walk off to infinity
        if o.kind == "circle":
            assert o.center is not None and o.radius is not None
            xs += [o.center[0] - o.radius, o.center[0] + o.radius]
            ys += [o.center[1] - o.radius, o.center[1] + o.radius]
        else:
            xs += [p[0] for p in o.vertices()]
            ys += [p[1] for p in o.vertices()]
    if extra is not None and extra.size:
        xs += [float(np.min(extra[:, 0])), float(np.max(extra[:, 0]))]
        ys += [float(np.min(extra[:, 1])), float(np.max(extra[:, 1]))]
    return (min(xs) - margin, max(xs) + margin, min(ys) - margin, max(ys) + margin)


def _draw_obstacle(ax: Axes, o: Obstacle, *, alpha: float = 1.0, color: Any = None) -> None:
    """Draw one obstacle: a filled shape, or a thick line for a wall."""
    from matplotlib.patches import Circle, Polygon

    if o.kind == "circle":
        assert o.center is not None and o.radius is not None
        ax.add_patch(
            Circle(
                o.center,
                o.radius,
                facecolor=color or _OBSTACLE_FACE,
                edgecolor=_OBSTACLE_EDGE,
                alpha=alpha,
                lw=1.0,
                zorder=2,
            )
        )
    elif o.kind in ("box", "polygon"):
        ax.add_patch(
            Polygon(
                list(o.vertices()),
                closed=True,
                facecolor=color or _OBSTACLE_FACE,
                edgecolor=_OBSTACLE_EDGE,
                alpha=alpha,
                lw=1.0,
                zorder=2,
            )
        )
    else:
        pts = np.asarray(o.points)
        ax.plot(
            pts[:, 0], pts[:, 1], color=_WALL, lw=2.5, alpha=alpha, zorder=2, solid_capstyle="butt"
        )


def moving_obstacles(
    scenario: Scenario, result: Result
) -> list[tuple[Obstacle, np.ndarray | None]]:
    """The obstacles that move in ``result``'s run of ``scenario`` (its crowd's walkers too),
    each with its track: the rows of ``result.walkers`` for a social walker, None for one the
    time places (:meth:`~fuzzyavoid.scenario.Obstacle.at`)."""
    return [
        (o, result.walkers.get(o.name) if o.behavior == "social" else None)
        for o in (*scenario.obstacles, *scenario.crowd_walkers())
        if o.moving
    ]


def placed(o: Obstacle, track: np.ndarray | None, row: int, t: float) -> Obstacle:
    """``o`` where it is at trajectory row ``row`` (time ``t`` [s]): on its ``track`` when it
    has one (:func:`moving_obstacles`), else at ``o.at(t)``."""
    if track is None or not len(track):
        return o.at(t)
    x, y = track[min(row, len(track) - 1)]
    return dataclasses.replace(o, center=(float(x), float(y)))


#: Worlds with more obstacles than this get labels only on the closest ones ...
MAX_LABELS = 12
#: ... this many.
CLOSEST_LABELS = 3


def _label_obstacle(
    ax: Axes, o: Obstacle, clearance: float | None, toward: Sequence[float]
) -> None:
    """Write the obstacle's name (and its minimum clearance) on it; a wall's label sits near
    the start of its longest edge, on the side of the point ``toward``."""
    if o.moving:
        return
    text = o.name if clearance is None else f"{o.name}: {clearance:.2f} m"
    if o.kind in ("segment", "polyline"):
        pts = np.asarray(o.points, dtype=float)
        edges = pts[1:] - pts[:-1]
        i = int(np.argmax(np.hypot(edges[:, 0], edges[:, 1])))
        a, e = pts[i], edges[i]
        length = float(np.hypot(e[0], e[1]))
        along = a + e * min(0.5, 0.6 / max(length, 1e-9))
        normal = np.array([-e[1], e[0]]) / max(length, 1e-9)
        side = 1.0 if float(np.dot(np.asarray(toward[:2]) - along, normal)) >= 0 else -1.0
        x, y = along + side * 0.14 * normal
        angle = math.degrees(math.atan2(e[1], e[0]))
        if angle > 90.0 or angle < -90.0:
            angle -= 180.0 * math.copysign(1.0, angle)
        ax.text(
            x,
            y,
            text,
            fontsize=7,
            ha="left",
            va="center",
            rotation=angle,
            rotation_mode="anchor",
            color="#202020",
            zorder=6,
        )
        return
    if o.kind == "circle":
        assert o.center is not None
        x, y = o.center
    else:
        v = np.asarray(o.vertices())
        x, y = float(v[:, 0].mean()), float(v[:, 1].mean())
    text = text.replace(": ", "\n", 1)
    ax.annotate(
        text,
        (x, y),
        fontsize=7,
        ha="center",
        va="center",
        color="#202020",
        zorder=6,
        bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.7},
    )


def draw_world(
    ax: Axes,
    scenario: Scenario,
    *,
    t: float = 0.0,
    clearance: dict[str, float] | None = None,
    labels: bool = True,
) -> None:
    """Draw the obstacles of ``scenario`` (moving ones at time ``t``), the start and the goal
    (with its tolerance) on ``ax``; label each obstacle with its name and, when given, its
    minimum clearance (in a world of more than :data:`MAX_LABELS` obstacles, only the
    :data:`CLOSEST_LABELS` closest ones, when the clearances are given)."""
    from matplotlib.patches import Circle

    labelled = {o.name for o in scenario.obstacles}
    if len(scenario.obstacles) > MAX_LABELS:
        ranked = sorted((clearance or {}).items(), key=lambda kv: kv[1])
        labelled = {name for name, _ in ranked[:CLOSEST_LABELS]}
    for o in scenario.obstacles:
        _draw_obstacle(ax, o.at(t))
        if labels and o.name in labelled:
            c = None if clearance is None else clearance.get(o.name)
            _label_obstacle(ax, o, c, scenario.start)
    gx, gy = scenario.goal
    ax.add_patch(Circle((gx, gy), scenario.tolerance, fill=False, ec="#c03020", lw=1.0, zorder=5))
    ax.plot([gx], [gy], marker="*", ms=12, color="#c03020", zorder=5, ls="none")
    ax.annotate(
        "goal",
        (gx, gy),
        xytext=(0, 9),
        textcoords="offset points",
        fontsize=7,
        ha="center",
        color="#c03020",
        zorder=6,
    )
    sx, sy, _ = scenario.start
    ax.plot([sx], [sy], marker="o", ms=4, color="black", zorder=5, ls="none")
    ax.annotate(
        "start",
        (sx, sy),
        xytext=(0, -11),
        textcoords="offset points",
        fontsize=7,
        ha="center",
        color="black",
        zorder=6,
    )
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")


def _world_circles(circles: np.ndarray, pose: Sequence[float] | np.ndarray) -> np.ndarray:
    """Footprint circles (K, 3) moved to the world ``pose`` (x, y, yaw)."""
    x, y, yaw = float(pose[0]), float(pose[1]), float(pose[2])
    c, s = math.cos(yaw), math.sin(yaw)
    out = circles.copy()
    out[:, 0] = x + c * circles[:, 0] - s * circles[:, 1]
    out[:, 1] = y + s * circles[:, 0] + c * circles[:, 1]
    return out


def draw_robot(
    ax: Axes,
    circles: np.ndarray,
    pose: Sequence[float] | np.ndarray,
    *,
    color: Any = "#1f5fbf",
    lw: float = 1.0,
    alpha: float = 1.0,
    fill: bool = False,
) -> list[Any]:
    """Draw the footprint ``circles`` (robot frame, (K, 3)) at world ``pose`` and a tick from
    the centre toward the robot's front; returns the artists."""
    from matplotlib.patches import Circle

    artists: list[Any] = []
    for cx, cy, r in _world_circles(circles, pose):
        patch = Circle(
            (cx, cy),
            r,
            fill=fill,
            ec=color,
            fc=color if fill else "none",
            lw=lw,
            alpha=alpha,
            zorder=4,
        )
        ax.add_patch(patch)
        artists.append(patch)
    x, y, yaw = float(pose[0]), float(pose[1]), float(pose[2])
    body = float(circles[0, 2])
    (line,) = ax.plot(
        [x, x + body * math.cos(yaw)],
        [y, y + body * math.sin(yaw)],
        color=color,
        lw=lw,
        alpha=alpha,
        zorder=4,
    )
    artists.append(line)
    return artists


def _snapshot_rows(traj: np.ndarray, every: float) -> list[int]:
    """Row indices of the trajectory at t = 0, every, 2 every, ... and the last row."""
    if traj.size == 0:
        return []
    t = traj[:, 0]
    rows: list[int] = []
    k = 0
    while k * every <= t[-1] + 1e-9:
        rows.append(int(np.argmin(np.abs(t - k * every))))
        k += 1
    if rows[-1] != len(t) - 1:
        rows.append(len(t) - 1)
    return rows


def plot_trajectory(
    ax: Axes,
    scenario: Scenario,
    result: Result,
    *,
    every: float = SNAPSHOT_INTERVAL,
    title: str | None = None,
    colorbar: bool = True,
    rays: bool | None = None,
) -> None:
    """The path of ``result`` in its world with the footprint drawn every ``every`` seconds
    (coloured by time; a moving obstacle is drawn at the same instants in the same colours),
    like the paper's Fig. 10. ``rays``: also draw the lidar rays of the last cycle, where the
    robot ended (taken by replaying the episode); None: only when the scan has at most
    :data:`~fuzzyavoid.rays.RAYS_MAX_BEAMS` beams."""
    from matplotlib import colormaps
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Normalize

    traj = result.trajectory
    if result.navigation is not None:
        draw_navigation(ax, result.navigation)
    draw_world(ax, scenario, t=0.0, clearance=result.clearance)
    for k, w in enumerate(scenario.waypoints):
        ax.plot([w[0]], [w[1]], marker="D", ms=6, color="#2060c0", zorder=6, ls="none")
        ax.annotate(str(k + 1), w, xytext=(4, 4), textcoords="offset points", fontsize=7)
    circles = scenario.footprint().circle_array()
    t_end = float(traj[-1, 0]) if traj.size else 0.0
    norm = Normalize(vmin=0.0, vmax=max(t_end, 1e-6))
    cmap = colormaps["viridis"]
    rows = _snapshot_rows(traj, every)
    movers = moving_obstacles(scenario, result)
    for i in rows:
        t = float(traj[i, 0])
        color = cmap(norm(t))
        draw_robot(ax, circles, traj[i, 1:4], color=color, lw=1.0, alpha=0.9)
        for o, track in movers:
            _draw_obstacle(ax, placed(o, track, i, t), alpha=0.45, color=color)
    drew_rays = bool(traj.size) and want_rays(rays, scenario.sensor.beams)
    if drew_rays:
        last = ScanReplay(scenario, mode=result.mode).at(len(traj) - 1)
        draw_rays(ax, last, scenario.sensor.range_max, label=f"scan at {last.time:.1f} s")
    if traj.size:
        ax.plot(traj[:, 1], traj[:, 2], color=_PATH, lw=1.2, zorder=3)
        if result.collided:
            ax.plot(
                [traj[-1, 1]],
                [traj[-1, 2]],
                marker="X",
                ms=11,
                color="#d01010",
                zorder=6,
                ls="none",
                label="collision",
            )
        if result.collided or drew_rays:
            ax.legend(loc="lower right", fontsize=7, framealpha=0.8)
    x0, x1, y0, y1 = _world_extent(scenario, traj[:, 1:3] if traj.size else None)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.grid(True, lw=0.3, alpha=0.5)
    if colorbar and traj.size:
        sm = ScalarMappable(norm=norm, cmap=cmap)
        cb = ax.figure.colorbar(sm, ax=ax, pad=0.01, fraction=0.03)
        cb.set_label(f"time [s] (footprint every {every:g} s)", fontsize=8)
    ax.set_title(title if title is not None else _run_title(result), fontsize=10)


def _no_points() -> np.ndarray:
    """An empty (0, 2) array of points."""
    return np.zeros((0, 2))


def draw_navigation(ax: Axes, nav: dict[str, Any]) -> None:
    """The navigation layer's map (occupied dark, seen free white, unknown light grey),
    its last path (dashed green) and the carrots it steered to (small orange dots)."""
    grid = nav.get("grid")
    if grid is not None:
        states = np.asarray(grid["states"])
        n = states.shape[0]
        ox, oy = grid["origin"]
        res = float(grid["resolution"])
        shade = np.where(states < 0, 0.8, np.where(states >= 50, 0.25, 1.0))
        ax.imshow(
            shade,
            origin="lower",
            cmap="gray",
            vmin=0.0,
            vmax=1.0,
            extent=(ox, ox + n * res, oy, oy + n * res),
            interpolation="nearest",
            alpha=0.55,
            zorder=0,
        )
    carrots = np.asarray(nav.get("carrots", _no_points()))
    if carrots.size:
        ax.plot(carrots[:, 0], carrots[:, 1], ".", ms=2, color="#e08020", zorder=2,
                label="carrot")  # fmt: skip
    path = np.asarray(nav.get("path", _no_points()))
    if path.size:
        ax.plot(path[:, 0], path[:, 1], "--", lw=1.2, color="#20a040", zorder=4,
                label="last plan")  # fmt: skip


def _outcome_text(result: Result) -> str:
    """How the episode ended, for titles."""
    return {
        "reached": f"reached the goal in {result.time:.1f} s",
        "collided": f"COLLIDED at {result.time:.1f} s",
        "stuck": f"stuck at {result.time:.1f} s",
        "timeout": f"time limit at {result.time:.1f} s",
        "unreachable": f"goal unreachable (map) at {result.time:.1f} s",
    }.get(result.outcome, f"{result.outcome} at {result.time:.1f} s")


def _run_title(result: Result) -> str:
    """The title line of a run: outcome, minimum clearance, total rotation."""
    return (
        f"{result.name} (mode {result.mode}): {_outcome_text(result)},\n"
        f"min clearance {result.min_clearance:.2f} m, "
        f"rotation {result.total_rotation_deg:.0f} deg"
    )


def _plot_yaw(ax: Axes, results: Sequence[tuple[str, Result]]) -> None:
    """Yaw [deg] over time for each (label, result)."""
    for label, r in results:
        if r.trajectory.size:
            ax.plot(r.column("t"), np.degrees(np.unwrap(r.column("yaw"))), lw=1.3, label=label)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("yaw [deg]")
    ax.grid(True, lw=0.3, alpha=0.5)
    ax.set_title("yaw angle (paper Fig. 11)", fontsize=9)
    if len(results) > 1:
        ax.legend(fontsize=7)


def _plot_speed(ax: Axes, result: Result) -> None:
    """Speed (left axis) and turn rate (right axis) over time."""
    t = result.column("t")
    speed = np.hypot(result.column("vx"), result.column("vy"))
    ax.plot(t, speed, color=_PATH, lw=1.3, label="speed [m/s]")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("speed [m/s]", color=_PATH)
    ax.set_ylim(bottom=0.0)
    ax.grid(True, lw=0.3, alpha=0.5)
    ax2 = ax.twinx()
    ax2.plot(t, np.degrees(result.column("omega")), color="#c06010", lw=1.0)
    ax2.set_ylabel("turn rate [deg/s]", color="#c06010")
    ax.set_title("speed and turn rate (per-cycle clearance is not recorded)", fontsize=9)


def plot_run(
    scenario: Scenario, result: Result, path: str | Path, *, rays: bool | None = None
) -> Path:
    """Write a PNG: the trajectory with footprints every 2 s, yaw over time, speed and turn
    rate over time; ``rays`` as in :func:`plot_trajectory`."""
    x0, x1, y0, y1 = _world_extent(scenario, result.trajectory[:, 1:3])
    aspect = (y1 - y0) / max(x1 - x0, 1e-6)
    width = 11.0
    top = min(max(width * aspect * 0.95, 2.6), 7.5)
    fig = _figure(width, top + 2.8)
    grid = fig.add_gridspec(2, 2, height_ratios=[top, 2.4])
    plot_trajectory(fig.add_subplot(grid[0, :]), scenario, result, rays=rays)
    _plot_yaw(fig.add_subplot(grid[1, 0]), [(result.name, result)])
    _plot_speed(fig.add_subplot(grid[1, 1]), result)
    return _save(fig, path)


def plot_demo(
    runs: Sequence[tuple[str, Scenario, Result]],
    path: str | Path,
    *,
    rays: bool | None = None,
) -> Path:
    """Write a PNG comparing runs (label, scenario, result): one trajectory panel per run,
    above a common yaw panel; ``rays`` as in :func:`plot_trajectory`."""
    sc0 = runs[0][1]
    x0, x1, y0, y1 = _world_extent(sc0, runs[0][2].trajectory[:, 1:3])
    aspect = (y1 - y0) / max(x1 - x0, 1e-6)
    width = 11.0
    row = min(max(width * aspect * 0.95, 2.4), 6.0)
    fig = _figure(width, row * len(runs) + 2.6)
    grid = fig.add_gridspec(len(runs) + 1, 1, height_ratios=[row] * len(runs) + [2.2])
    for i, (label, sc, r) in enumerate(runs):
        ax = fig.add_subplot(grid[i, 0])
        plot_trajectory(ax, sc, r, title=f"{label}: {_run_title(r)}", rays=rays)
    _plot_yaw(fig.add_subplot(grid[len(runs), 0]), [(label, r) for label, _, r in runs])
    return _save(fig, path)


# --------------------------------------------------------------------------------------------
# Membership functions of one cycle


def _mf_label(key: str) -> str:
    """``t_mu_mix`` -> the paper's notation, as mathtext."""
    side, _, sub = key.split("_", 2)
    return f"${{}}^{side}\\mu_{{{sub}}}$"


def plot_memberships(
    scenario: Scenario,
    snap: Snapshot,
    path: str | Path,
    *,
    mode: str,
    rays: bool | None = None,
) -> Path:
    """Write a PNG of one control cycle: the scene around the robot with the scan's returns
    (and its rays: ``rays`` True, or None and at most :data:`~fuzzyavoid.rays.RAYS_MAX_BEAMS`
    beams), the translational MFs (t_mu_O, t_mu_G, t_mu_mix; paper Figs. 5, 9) and the
    rotational MFs (r_mu_M, r_mu_E, r_mu_O, r_mu_G, r_mu_mix; paper Fig. 6) over direction in
    degrees."""
    from matplotlib.patches import FancyArrow

    m = snap.memberships
    cmd = snap.command
    phi = np.degrees(np.asarray(m["phi"]))
    fig = _figure(13.0, 6.2)
    grid = fig.add_gridspec(2, 2, width_ratios=[1.0, 1.55])
    ax_scene = fig.add_subplot(grid[:, 0])
    ax_t = fig.add_subplot(grid[0, 1])
    ax_r = fig.add_subplot(grid[1, 1], sharex=ax_t)

    # scene: world frame, 2.5 m around the robot
    x, y, yaw = snap.pose
    draw_world(ax_scene, scenario, t=snap.time, labels=False)
    circles = scenario.footprint().circle_array()
    draw_robot(ax_scene, circles, snap.pose, color=_PATH, lw=1.5)
    if want_rays(rays, len(snap.ranges)):
        scan = Scan(time=snap.time, pose=snap.pose, ranges=snap.ranges, angles=snap.angles)
        draw_rays(ax_scene, scan, scenario.sensor.range_max)
    ok = np.isfinite(snap.ranges)
    a = snap.angles[ok] + yaw
    ax_scene.scatter(
        x + snap.ranges[ok] * np.cos(a),
        y + snap.ranges[ok] * np.sin(a),
        s=1.5,
        color="#d02020",
        zorder=5,
        label="scan",
    )
    heading = yaw + float(cmd.heading)
    length = 0.4 + 2.0 * float(cmd.speed)
    ax_scene.add_patch(
        FancyArrow(
            x,
            y,
            length * math.cos(heading),
            length * math.sin(heading),
            width=0.03,
            color="#10a040",
            zorder=6,
            label="travel direction",
        )
    )
    ax_scene.set_xlim(x - 2.6, x + 2.6)
    ax_scene.set_ylim(y - 2.6, y + 2.6)
    ax_scene.grid(True, lw=0.3, alpha=0.5)
    ax_scene.legend(loc="lower left", fontsize=7, framealpha=0.8)
    ax_scene.set_title(
        f"t = {snap.time:.1f} s, pose ({x:.2f}, {y:.2f}, {math.degrees(yaw):.1f} deg)", fontsize=9
    )

    gx, gy = scenario.goal
    phi_g = math.degrees(math.atan2(gy - y, gx - x) - yaw)
    phi_g = (phi_g + 180.0) % 360.0 - 180.0

    for key, style in (("t_mu_O", "-"), ("t_mu_G", "--"), ("t_mu_mix", "-")):
        lw = 2.0 if key == "t_mu_mix" else 1.2
        ax_t.plot(phi, m[key], ls=style, lw=lw, label=_mf_label(key))
    ax_t.axvline(
        math.degrees(float(cmd.heading)),
        color="#10a040",
        lw=1.0,
        ls=":",
        label=f"heading {math.degrees(float(cmd.heading)):.1f} deg",
    )
    ax_t.axvline(phi_g, color="#c03020", lw=0.8, ls=":", label=f"goal {phi_g:.1f} deg")
    ax_t.set_ylabel("translational grade")
    ax_t.set_ylim(-0.03, 1.05)
    ax_t.grid(True, lw=0.3, alpha=0.5)
    ax_t.legend(fontsize=7, loc="upper left", ncol=2)
    ax_t.set_title(
        f"translation: speed {float(cmd.speed):.2f} m/s toward "
        f"{math.degrees(float(cmd.heading)):.1f} deg (robot frame)",
        fontsize=9,
    )

    for key, style in (
        ("r_mu_M", "-"),
        ("r_mu_E", "-"),
        ("r_mu_O", "--"),
        ("r_mu_G", "--"),
        ("r_mu_mix", "-"),
    ):
        lw = 2.0 if key == "r_mu_mix" else 1.1
        ax_r.plot(phi, m[key], ls=style, lw=lw, label=_mf_label(key))
    ax_r.axvline(
        math.degrees(float(cmd.turn)),
        color="#10a040",
        lw=1.0,
        ls=":",
        label=f"turn {math.degrees(float(cmd.turn)):.1f} deg",
    )
    ax_r.set_xlabel("direction / rotation relative to the robot's front [deg]")
    ax_r.set_ylabel("rotational grade")
    ax_r.set_ylim(-0.03, 1.05)
    ax_r.set_xlim(-180.0, 180.0)
    ax_r.set_xticks(np.arange(-180, 181, 45))
    ax_r.grid(True, lw=0.3, alpha=0.5)
    ax_r.legend(fontsize=7, loc="upper left", ncol=3)
    gate = "open (no rotational MF)" if cmd.gate_open else "closed"
    ax_r.set_title(
        f"rotation: omega {math.degrees(float(cmd.omega)):.1f} deg/s, gate {gate}, "
        f"{int(cmd.gaps)} movable gap(s)",
        fontsize=9,
    )
    fig.suptitle(f"{scenario.name} (mode {mode}): membership functions of one cycle", fontsize=11)
    return _save(fig, path)


def __getattr__(name: str) -> Any:
    """``save_gif`` lives in :mod:`fuzzyavoid.video` (with ``save_mp4``); this name stays."""
    if name == "save_gif":
        from .video import save_gif

        return save_gif
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
