"""The pictures' options of ``fuzzyavoid run`` / ``demo``: lidar rays (``--rays`` /
``--no-rays``, automatic up to :data:`fuzzyavoid.rays.RAYS_MAX_BEAMS` beams), MP4 output
(``--video``, imageio-ffmpeg), progress on stderr (``--quiet``) and the checked ``--mf-time``
(docs/BAD_INPUT.md rows F23, F24)."""

from __future__ import annotations

import dataclasses
import importlib.util
import io
import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from fuzzyavoid.cli import main
from fuzzyavoid.rays import RAYS_MAX_BEAMS, ScanReplay, want_rays
from fuzzyavoid.scenario import Scenario, load_builtin

HAVE_MATPLOTLIB = importlib.util.find_spec("matplotlib") is not None
HAVE_FFMPEG = importlib.util.find_spec("imageio_ffmpeg") is not None
HAVE_TQDM = importlib.util.find_spec("tqdm") is not None
needs_matplotlib = pytest.mark.skipif(
    not HAVE_MATPLOTLIB,
    reason="matplotlib is not installed (pip install 'fuzzyavoid[plot]'); plots cannot be tested",
)
needs_ffmpeg = pytest.mark.skipif(
    not (HAVE_MATPLOTLIB and HAVE_FFMPEG),
    reason="imageio-ffmpeg or matplotlib is not installed (pip install 'fuzzyavoid[plot,video]'); "
    "MP4 output cannot be tested",
)


def _scenario(beams: int, max_time: float = 1.0, **sensor: Any) -> Scenario:
    """paper-4.1-A2 with ``beams`` beams, cut at ``max_time`` [s] (1 s: 10 cycles, 11 rows)."""
    s = load_builtin("paper-4.1-A2")
    return dataclasses.replace(
        s, max_time=max_time, sensor=dataclasses.replace(s.sensor, beams=beams, **sensor)
    )


def _file(tmp_path: Path, beams: int, max_time: float = 1.0) -> str:
    path = tmp_path / f"a2-{beams}.toml"
    path.write_text(_scenario(beams, max_time).to_toml())
    return str(path)


def _cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "fuzzyavoid", *args], capture_output=True, text=True, timeout=600
    )


# --------------------------------------------------------------------------------------------
# Rays


def test_the_automatic_rule_draws_rays_up_to_the_threshold() -> None:
    assert RAYS_MAX_BEAMS == 360
    assert want_rays(None, 180) and want_rays(None, 360)
    assert not want_rays(None, 361) and not want_rays(None, 1440)
    assert want_rays(True, 1440) and not want_rays(False, 180)


def test_the_replay_gives_the_scan_of_each_trajectory_row() -> None:
    from fuzzyavoid import sim

    # noise and dropped beams: the replay draws the same random numbers as the run
    s = _scenario(180, max_time=3.0, noise_std=0.01, dropout=0.05)
    r = sim.run(s)
    replay = ScanReplay(s, mode=r.mode)
    last = len(r.trajectory) - 1
    scans = {row: replay.at(row) for row in (0, 1, 7, last - 1, last)}
    for row, scan in scans.items():
        k = min(row, last - 1)  # the last row has no cycle: the last cycle's scan
        assert scan.pose == pytest.approx(tuple(r.trajectory[k, 1:4]), abs=0)
        assert scan.time == pytest.approx(r.trajectory[k, 0], abs=1e-12)
        assert scan.ranges.shape == (180,)
    assert np.isnan(scans[7].ranges).any()  # dropouts are in it
    assert not np.array_equal(scans[0].ranges, scans[1].ranges, equal_nan=True)
    with pytest.raises(ValueError, match="row: the replay is at row"):
        replay.at(3)


def _ray_collections(ax: Any) -> list[Any]:
    from matplotlib.collections import LineCollection

    return [c for c in ax.collections if isinstance(c, LineCollection)]


@needs_matplotlib
@pytest.mark.parametrize(
    ("beams", "rays", "drawn"),
    [(180, None, True), (180, False, False), (1440, None, False), (1440, True, True)],
    ids=["180-auto", "180-off", "1440-auto", "1440-on"],
)
def test_the_rays_keyword_changes_what_the_trajectory_panel_draws(
    beams: int, rays: bool | None, drawn: bool
) -> None:
    from fuzzyavoid import plot, sim
    from matplotlib.figure import Figure

    s = _scenario(beams)
    r = sim.run(s)
    ax = Figure().add_subplot()
    plot.plot_trajectory(ax, s, r, rays=rays)
    lines = _ray_collections(ax)
    if not drawn:
        assert lines == []
        return
    # one ray per beam (no dropouts here): returns and beams without a return
    assert sum(len(c.get_segments()) for c in lines) == beams
    labels = [c.get_label() for c in lines]
    assert f"scan at {r.trajectory[-2, 0]:.1f} s" in labels
    # each ray starts where the last cycle decided
    for c in lines:
        starts = np.array([seg[0] for seg in c.get_segments()])
        assert np.allclose(starts, r.trajectory[-2, 1:3])


@needs_matplotlib
def test_the_membership_plot_draws_rays_by_the_same_rule(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from fuzzyavoid import plot, sim

    drawn: list[int] = []
    real = plot.draw_rays

    def counting(ax: Any, scan: Any, range_max: float, **kw: Any) -> list[Any]:
        drawn.append(len(scan.ranges))
        return real(ax, scan, range_max, **kw)

    monkeypatch.setattr(plot, "draw_rays", counting)
    for beams, rays in ((180, None), (1440, None), (1440, True), (180, False)):
        s = _scenario(beams)
        snap = sim.replay(s, 0.5)
        plot.plot_memberships(s, snap, tmp_path / "mf.png", mode="default", rays=rays)
    assert drawn == [180, 1440]


@needs_matplotlib
def test_the_command_line_options_reach_every_picture(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    from fuzzyavoid import plot, video

    calls: dict[str, int] = {"plot": 0, "video": 0}

    def counter(module: Any, key: str) -> None:
        real = module.draw_rays

        def counting(*a: Any, **kw: Any) -> list[Any]:
            calls[key] += 1
            return real(*a, **kw)

        monkeypatch.setattr(module, "draw_rays", counting)

    counter(plot, "plot")
    counter(video, "video")
    pics = ["--plot", str(tmp_path / "r.png"), "--gif", str(tmp_path / "r.gif")]
    pics += ["--mf-plot", str(tmp_path / "mf.png"), "--quiet"]
    few, many = _file(tmp_path, 180, 0.5), _file(tmp_path, 1440, 0.5)
    frames = 6  # 5 cycles: 6 trajectory rows, one frame each
    for argv, expect in (
        ([few], {"plot": 2, "video": frames}),  # automatic: 180 beams
        ([few, "--no-rays"], {"plot": 0, "video": 0}),
        ([many], {"plot": 0, "video": 0}),  # automatic: 1440 beams
        ([many, "--rays"], {"plot": 2, "video": frames}),
    ):
        calls.update(plot=0, video=0)
        assert main(["run", *argv, *pics]) == 0, capsys.readouterr().err
        assert calls == expect, argv
    capsys.readouterr()
    # the demo's plot: off by default (1440 beams), on with --rays
    calls.update(plot=0)
    assert main(["demo", "--plot", str(tmp_path / "d.png"), "--mode", "paper", "--rays"]) == 0
    assert calls["plot"] == 2


# --------------------------------------------------------------------------------------------
# MP4


@needs_ffmpeg
def test_an_mp4_is_written_with_every_frame(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    import imageio_ffmpeg

    out = tmp_path / "run.mp4"
    assert main(["run", _file(tmp_path, 180), "--video", str(out), "--quiet"]) == 0
    assert f"wrote {out}" in capsys.readouterr().out
    data = out.read_bytes()
    assert len(data) > 1000
    assert data[4:8] == b"ftyp"  # the ISO base media file's first box
    assert b"moov" in data and b"avc1" in data  # an index and H.264 video
    frames, seconds = imageio_ffmpeg.count_frames_and_secs(str(out))
    assert frames == 11 + 10  # 11 rows, then the last held for a second at 10 fps
    assert seconds == pytest.approx(2.1, abs=0.05)
    reader = imageio_ffmpeg.read_frames(str(out))
    meta = reader.__next__()
    w, h = meta["size"]
    assert w % 16 == 0 and h % 16 == 0 and w >= 640
    first = np.frombuffer(reader.__next__(), dtype=np.uint8)
    reader.close()
    assert first.size == w * h * 3
    assert 100 < float(first.mean()) < 255  # a picture, not a blank


@needs_ffmpeg
def test_save_mp4_from_python_reports_its_frames(tmp_path: Path) -> None:
    from fuzzyavoid import sim, video

    s = _scenario(1440)
    seen: list[tuple[int, int]] = []
    out = video.save_mp4(s, sim.run(s), tmp_path / "x.mp4", max_frames=4, fps=5, rays=True,
                         progress=lambda done, total: seen.append((done, total)))  # fmt: skip
    assert out.read_bytes()[4:8] == b"ftyp"
    # 11 rows thinned to 4 (stride 3: rows 0, 3, 6, 9) and the last (10), then 5 held
    assert [d for d, _ in seen] == [1, 2, 3, 4, 5, 10] and {t for _, t in seen} == {10}


@needs_matplotlib
def test_a_missing_imageio_ffmpeg_is_exit_3_before_the_episode_runs(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setitem(sys.modules, "imageio_ffmpeg", None)  # "import imageio_ffmpeg" fails
    out = tmp_path / "x.mp4"
    assert main(["run", "paper-4.1-A2", "--video", str(out)]) == 3
    captured = capsys.readouterr()
    assert captured.out == ""  # no summary: nothing ran
    assert captured.err.splitlines() == [
        "error: MP4 output needs imageio-ffmpeg, which is not installed: "
        "pip install 'fuzzyavoid[video]'"
    ]
    assert not out.exists()


def test_help_describes_the_new_options() -> None:
    proc = _cli("run", "--help")
    assert proc.returncode == 0
    text = " ".join(proc.stdout.split())
    for word in (
        "--rays, --no-rays",
        f"only for scans of at most {RAYS_MAX_BEAMS} beams",
        "--video FILE.mp4",
        "pip install 'fuzzyavoid[video]'",
        "--quiet",
        "from 0 to the end of the episode",
    ):
        assert word in text, word
    demo = _cli("demo", "--help")
    assert "--rays, --no-rays" in demo.stdout


# --------------------------------------------------------------------------------------------
# Progress


@needs_matplotlib
def test_progress_goes_to_stderr_and_json_stays_one_object(tmp_path: Path) -> None:
    gif = tmp_path / "r.gif"
    proc = _cli("run", _file(tmp_path, 180), "--json", "--gif", str(gif))
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    assert len(lines) == 1
    assert json.loads(lines[0])["outcome"] == "timeout"
    assert f"writing {gif}" in proc.stderr and "21/21 frames" in proc.stderr
    assert proc.stderr.rstrip().endswith(f"wrote {gif}")
    # --quiet: the note alone
    quiet = _cli("run", _file(tmp_path, 180), "--json", "--gif", str(gif), "--quiet")
    assert quiet.returncode == 0, quiet.stderr
    assert quiet.stderr.splitlines() == [f"wrote {gif}"]
    assert len(quiet.stdout.splitlines()) == 1


def test_a_quick_episode_shows_no_progress(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", "paper-4.1-A2", "--json"]) == 0
    captured = capsys.readouterr()
    assert captured.err == ""
    json.loads(captured.out)


@pytest.mark.parametrize("tqdm", [False, True], ids=["plain", "tqdm"])
def test_a_long_episode_shows_its_progress_on_stderr(
    tqdm: bool, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    from fuzzyavoid import progress

    if tqdm and not HAVE_TQDM:
        pytest.skip("tqdm is not installed (pip install 'fuzzyavoid[progress]')")
    if not tqdm:
        monkeypatch.setitem(sys.modules, "tqdm", None)
    monkeypatch.setattr(progress, "RUN_DELAY", 0.0)  # "long" from the start
    monkeypatch.setattr(progress, "PLAIN_INTERVAL", 0.0)  # a line at every update
    assert main(["run", "paper-4.1-A2", "--json"]) == 0
    captured = capsys.readouterr()
    d = json.loads(captured.out)
    assert "paper-4.1-A2" in captured.err and "s simulated" in captured.err
    # the end: the episode's own length, not the time limit
    assert f"{d['time']:.1f}/{d['time']:.1f} s simulated" in captured.err
    if tqdm:
        assert "100%|" in captured.err
    else:
        lines = captured.err.splitlines()
        assert len(lines) >= 3 and all(line.startswith("paper-4.1-A2: ") for line in lines)
    assert main(["run", "paper-4.1-A2", "--json", "--quiet"]) == 0
    assert capsys.readouterr().err == ""


def test_plain_progress_waits_for_its_delay_and_paces_its_lines(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from fuzzyavoid.progress import PLAIN_INTERVAL, Progress

    monkeypatch.setitem(sys.modules, "tqdm", None)
    now = [0.0]
    out = io.StringIO()
    p = Progress(100, desc="task", unit="frames", stream=out, delay=2.0, clock=lambda: now[0])
    for step in range(1, 11):  # 10 updates, 0.5 s apart: 0.5 .. 5.0 s
        now[0] = 0.5 * step
        p.update_to(step)
    p.close()
    lines = out.getvalue().splitlines()
    # nothing before 2 s, then one line per PLAIN_INTERVAL (2 s: at 2.0 and 4.0 s), and the end
    assert PLAIN_INTERVAL == 2.0
    assert lines == [
        "task: 4/100 frames, 2 s",
        "task: 8/100 frames, 4 s",
        "task: 10/100 frames, 5 s",
    ]
    quick = io.StringIO()
    q = Progress(100, desc="quick", unit="frames", stream=quick, delay=2.0, clock=lambda: 0.0)
    q.update_to(100)
    q.close()
    assert quick.getvalue() == ""  # done before its delay: silent


# --------------------------------------------------------------------------------------------
# Bad input: docs/BAD_INPUT.md F23 (--mf-time) and F24 (the picture options)


@needs_matplotlib
@pytest.mark.parametrize(
    ("mf_time", "message"),
    [
        (
            "500",
            "error: --mf-time: 500 s is past the end of the episode, which lasted 6.4 s "
            "(reached): give a time from 0 to 6.4",
        ),
        ("6.5", "error: --mf-time: 6.5 s is past the end of the episode, which lasted 6.4 s"),
        ("-1", "error: --mf-time: must be >= 0 s (the episode starts at 0), got -1.0"),
        ("-0.01", "error: --mf-time: must be >= 0 s (the episode starts at 0), got -0.01"),
    ],
    ids=["F23-far-past-the-end", "F23-just-past-the-end", "F23-negative", "F23-just-negative"],
)
def test_f23_an_mf_time_outside_the_episode_is_exit_2(
    mf_time: str, message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "mf.png"
    argv = ["run", "paper-4.1-B2", "--mf-plot", str(out), f"--mf-time={mf_time}"]
    assert main(argv) == 2
    captured = capsys.readouterr()
    err = captured.err.splitlines()
    assert len(err) == 1 and err[0].startswith(message), err
    assert captured.out == "" and not out.exists()  # nothing printed, nothing written


@needs_matplotlib
@pytest.mark.parametrize("mf_time", ["0", "6.4"], ids=["F23-start", "F23-end"])
def test_f23_the_episode_s_own_span_is_accepted(
    mf_time: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "mf.png"
    assert main(["run", "paper-4.1-B2", "--mf-plot", str(out), "--mf-time", mf_time]) == 0
    assert out.exists()
    at = {"0": "0.0", "6.4": "6.3"}[mf_time]  # the end: the last cycle, which starts at 6.3 s
    assert f"(cycle at t = {at} s)" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--video", "run.avi"], "error: --video: writes an MP4: the file must end in .mp4"),
        (["--video", "run"], "error: --video: writes an MP4: the file must end in .mp4"),
        (["--gif", "run.MP4"], "error: --gif: writes a GIF, not an MP4: use --video run.MP4"),
        (["--rays"], "error: --rays needs --plot, --gif, --video or --mf-plot"),
        (["--no-rays", "--json"], "error: --no-rays needs --plot, --gif, --video or --mf-plot"),
        (["--rays=yes", "--plot", "x.png"], "error: argument --rays/--no-rays: ignored explicit"),
        (["--video"], "error: argument --video: expected one argument"),
    ],
    ids=[
        "F24-avi",
        "F24-no-suffix",
        "F24-gif-mp4",
        "F24-rays",
        "F24-no-rays",
        "F24-rays-value",
        "F24-video-no-file",
    ],  # fmt: skip
)
def test_f24_bad_picture_options_are_exit_2(
    argv: list[str],
    message: str,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    monkeypatch.chdir(tmp_path)  # where the relative files would be written
    assert main(["run", "paper-4.1-A2", *argv]) == 2
    captured = capsys.readouterr()
    err = captured.err.splitlines()
    assert len(err) == 1 and err[0].startswith(message), err
    assert captured.out == ""
    assert not list(tmp_path.iterdir())
