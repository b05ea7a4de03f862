"""Animations of a run: an animated GIF (matplotlib's PillowWriter; ``pip install
'fuzzyavoid[plot]'``) or an MP4 (H.264 through imageio-ffmpeg, whose wheel carries its own
ffmpeg; ``pip install 'fuzzyavoid[plot,video]'``).

Both draw the same frames: one per control cycle, thinned to at most ``max_frames``, played at
``fps`` frames per second, the last frame held for a second. imageio-ffmpeg is imported only
when an MP4 is written; without it :func:`save_mp4` raises :class:`VideoUnavailableError`
(a :class:`~fuzzyavoid.plot.PlotUnavailableError`) naming the extra.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable

import numpy as np

from .plot import (
    _PATH,
    PlotUnavailableError,
    _draw_obstacle,
    _figure,
    _no_points,
    _require_matplotlib,
    _world_extent,
    draw_navigation,
    draw_robot,
    draw_world,
    moving_obstacles,
    placed,
)
from .rays import ScanReplay, draw_rays, want_rays
from .scenario import Scenario
from .sim import Result

if TYPE_CHECKING:  # pragma: no cover - typing only
    from matplotlib.figure import Figure

__all__ = [
    "VIDEO_INSTALL_HINT",
    "VideoUnavailableError",
    "animation_rows",
    "require_ffmpeg",
    "save_gif",
    "save_mp4",
]

#: What to install for MP4 output.
VIDEO_INSTALL_HINT = "pip install 'fuzzyavoid[video]'"

#: A frame's width and height in pixels are padded (white) to a multiple of this, as H.264's
#: macroblocks and the yuv420p pixel format need.
_MACRO_BLOCK = 16

#: Called after each frame with (frames written, frames in all).
FrameProgress = Callable[[int, int], None]


class VideoUnavailableError(PlotUnavailableError):
    """imageio-ffmpeg (or its ffmpeg) is not installed."""


def require_ffmpeg() -> Any:
    """Import imageio-ffmpeg and find its ffmpeg, or raise :class:`VideoUnavailableError`
    with the install hint; returns the module."""
    try:
        import imageio_ffmpeg
    except ImportError as e:
        raise VideoUnavailableError(
            f"MP4 output needs imageio-ffmpeg, which is not installed: {VIDEO_INSTALL_HINT}"
        ) from e
    try:
        imageio_ffmpeg.get_ffmpeg_exe()
    except RuntimeError as e:  # an install without its binary, on an unusual platform
        raise VideoUnavailableError(
            f"MP4 output: imageio-ffmpeg finds no ffmpeg ({' '.join(str(e).split())})"
        ) from e
    return imageio_ffmpeg


def animation_rows(samples: int, max_frames: int) -> list[int]:
    """The trajectory rows drawn as frames: every k-th of ``samples`` rows, k the smallest
    stride giving at most ``max_frames`` (plus the last row)."""
    if samples <= 0:
        raise ValueError("result: the trajectory is empty")
    stride = max(1, math.ceil(samples / max(1, max_frames)))
    rows = list(range(0, samples, stride))
    if rows[-1] != samples - 1:
        rows.append(samples - 1)
    return rows


def _frames(
    scenario: Scenario, result: Result, rows: list[int], *, rays: bool | None
) -> Iterator[Figure]:
    """Draw each frame of ``rows`` on one figure and yield the figure after each."""
    traj = result.trajectory
    x0, x1, y0, y1 = _world_extent(scenario, traj[:, 1:3])
    aspect = (y1 - y0) / max(x1 - x0, 1e-6)
    fig = _figure(9.0, min(max(9.0 * aspect + 0.8, 2.5), 8.0))
    ax = fig.add_subplot()
    static = [o for o in scenario.obstacles if not o.moving]
    moving = moving_obstacles(scenario, result)
    nav = result.navigation
    carrots = _no_points() if nav is None else np.asarray(nav.get("carrots", _no_points()))
    if nav is not None:
        draw_navigation(ax, {"grid": nav.get("grid")})
    draw_world(ax, dataclasses.replace(scenario, obstacles=tuple(static)), labels=True)
    (carrot,) = ax.plot([], [], "o", ms=5, color="#e08020", zorder=7)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.grid(True, lw=0.3, alpha=0.5)
    circles = scenario.footprint().circle_array()
    (trail,) = ax.plot([], [], color=_PATH, lw=1.2, zorder=3)
    title = ax.set_title("", fontsize=9)
    scans = (
        ScanReplay(scenario, mode=result.mode) if want_rays(rays, scenario.sensor.beams) else None
    )
    dynamic: list[Any] = []
    for i in rows:
        for artist in dynamic:
            artist.remove()
        dynamic = []
        t = float(traj[i, 0])
        trail.set_data(traj[: i + 1, 1], traj[: i + 1, 2])
        if len(carrots):
            # the carrot of the cycle that starts at this sample
            k = min(i, len(carrots) - 1)
            carrot.set_data([carrots[k, 0]], [carrots[k, 1]])
        if scans is not None:
            dynamic += draw_rays(ax, scans.at(i), scenario.sensor.range_max)
        dynamic += draw_robot(ax, circles, traj[i, 1:4], color=_PATH, lw=1.5)
        for o, track in moving:
            before = len(ax.patches)
            _draw_obstacle(ax, placed(o, track, i, t), color="#e08030")
            dynamic += list(ax.patches[before:])
        speed = math.hypot(float(traj[i, 4]), float(traj[i, 5]))
        title.set_text(
            f"{scenario.name} ({result.mode})  t = {t:5.1f} s  "
            f"speed {speed:.2f} m/s  yaw {math.degrees(float(traj[i, 3])):6.1f} deg"
        )
        yield fig


def _write(
    scenario: Scenario,
    result: Result,
    sink: _GifSink | _Mp4Sink,
    *,
    fps: int,
    max_frames: int,
    rays: bool | None,
    progress: FrameProgress | None,
) -> Path:
    """Draw the frames and hand each to ``sink`` (the last one ``fps`` times more: held for a
    second), reporting to ``progress``; close the sink (also on an error)."""
    rows = animation_rows(len(result.trajectory), max_frames)
    hold = max(1, fps)
    total = len(rows) + hold
    done = 0
    try:
        fig: Figure | None = None
        for fig in _frames(scenario, result, rows, rays=rays):
            sink.grab(fig, repeat=False)
            done += 1
            if progress is not None:
                progress(done, total)
        assert fig is not None  # animation_rows gives at least one row
        for _ in range(hold):
            sink.grab(fig, repeat=True)
            done += 1
        if progress is not None:
            progress(done, total)
    finally:
        sink.close()
    return sink.path


class _GifSink:
    """Frames into an animated GIF through matplotlib's PillowWriter."""

    def __init__(self, path: str | Path, fps: int, dpi: int) -> None:
        _require_matplotlib()
        try:
            from matplotlib.animation import PillowWriter
        except ImportError as e:  # pragma: no cover - pillow is a matplotlib dependency
            raise PlotUnavailableError("GIFs need pillow: pip install 'fuzzyavoid[plot]'") from e
        self.path = Path(path)
        self.dpi = dpi
        self.writer = PillowWriter(fps=fps)
        self.started = False

    def grab(self, fig: Figure, *, repeat: bool) -> None:
        """Add the figure as a frame (drawn again: PillowWriter keeps no copy to repeat)."""
        if not self.started:
            self.writer.setup(fig, str(self.path), self.dpi)
            self.started = True
        self.writer.grab_frame()

    def close(self) -> None:
        """Write the file."""
        if self.started:
            self.writer.finish()


class _Mp4Sink:
    """Frames into an H.264 MP4 (yuv420p) through imageio-ffmpeg's ``write_frames``."""

    def __init__(self, path: str | Path, fps: int, dpi: int) -> None:
        _require_matplotlib()
        self.ffmpeg = require_ffmpeg()
        self.path = Path(path)
        self.fps = fps
        self.dpi = dpi
        self.writer: Any = None
        self.frame = np.zeros((0, 0, 3), dtype=np.uint8)

    def grab(self, fig: Figure, *, repeat: bool) -> None:
        """Add the figure as a frame (``repeat``: the last frame again, not drawn anew)."""
        if not repeat:
            self.frame = _rgb(fig, self.dpi)
        if self.writer is None:
            self.writer = self.ffmpeg.write_frames(
                str(self.path),
                (self.frame.shape[1], self.frame.shape[0]),
                fps=self.fps,
                codec="libx264",
                pix_fmt_in="rgb24",
                pix_fmt_out="yuv420p",
                macro_block_size=_MACRO_BLOCK,
                ffmpeg_log_level="error",
            )
            self.writer.send(None)  # start ffmpeg
        self.writer.send(self.frame.tobytes())

    def close(self) -> None:
        """Let ffmpeg finish the file."""
        if self.writer is not None:
            self.writer.close()


def _rgb(fig: Figure, dpi: int) -> np.ndarray:
    """The figure rendered at ``dpi`` as an (H, W, 3) uint8 array, padded with white to a
    multiple of :data:`_MACRO_BLOCK` pixels each way."""
    fig.set_dpi(dpi)
    fig.canvas.draw()
    rgba = np.asarray(fig.canvas.buffer_rgba())  # type: ignore[attr-defined]
    h, w = rgba.shape[:2]
    ph, pw = -h % _MACRO_BLOCK, -w % _MACRO_BLOCK
    out = np.full((h + ph, w + pw, 3), 255, dtype=np.uint8)
    out[:h, :w] = rgba[..., :3]
    return out


def save_gif(
    scenario: Scenario,
    result: Result,
    path: str | Path,
    *,
    fps: int = 10,
    max_frames: int = 150,
    dpi: int = 80,
    rays: bool | None = None,
    progress: FrameProgress | None = None,
) -> Path:
    """Write an animated GIF of the run (one frame per cycle, thinned to at most
    ``max_frames``; played at ``fps`` frames per second; ``dpi`` dots per inch of a 9-inch wide
    figure) with matplotlib's PillowWriter. With the navigation layer on, the map at the end is
    the background and each frame shows the carrot the controller was steering to. ``rays``:
    draw each frame's lidar rays (None: when the scan has at most
    :data:`~fuzzyavoid.rays.RAYS_MAX_BEAMS` beams). ``progress(done, total)`` is called after
    each frame."""
    sink = _GifSink(path, fps, dpi)
    return _write(
        scenario, result, sink, fps=fps, max_frames=max_frames, rays=rays, progress=progress
    )


def save_mp4(
    scenario: Scenario,
    result: Result,
    path: str | Path,
    *,
    fps: int = 10,
    max_frames: int = 150,
    dpi: int = 80,
    rays: bool | None = None,
    progress: FrameProgress | None = None,
) -> Path:
    """Write an MP4 (H.264, yuv420p) of the run with the frames of :func:`save_gif` (same
    arguments), through imageio-ffmpeg (:class:`VideoUnavailableError` without it). The
    frame is padded with white to a multiple of 16 pixels each way."""
    sink = _Mp4Sink(path, fps, dpi)
    return _write(
        scenario, result, sink, fps=fps, max_frames=max_frames, rays=rays, progress=progress
    )
