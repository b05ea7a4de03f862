"""The tracker from Python (``fuzzyavoid.Tracker``; ``docs/ALGORITHM.md``, "Tracking"):
a person walking past a still robot, bad input, and the real laser logs."""

from __future__ import annotations

import math
import textwrap
from pathlib import Path
from types import ModuleType

import fuzzyavoid as fa
import numpy as np
import pytest

N = 1440
ANGLE_MIN = -math.pi
INC = 2.0 * math.pi / N


def circle_scan(centres: list[tuple[float, float]], radius: float, range_max: float = 4.0):
    """A full-circle scan from the origin of circles of ``radius`` (exact ranges)."""
    a = ANGLE_MIN + np.arange(N) * INC
    c, s = np.cos(a), np.sin(a)
    ranges = np.full(N, np.inf)
    for cx, cy in centres:
        b = c * cx + s * cy
        disc = b * b - (cx * cx + cy * cy - radius * radius)
        hit = (disc >= 0) & (b > 0)
        r = np.where(hit, b - np.sqrt(np.maximum(disc, 0.0)), np.inf)
        ranges = np.minimum(ranges, r)
    ranges[ranges > range_max] = np.inf
    return ranges


def test_a_person_walking_past_is_one_moving_track_with_its_velocity():
    tracker = fa.Tracker()
    v = (0.0, 1.0)
    post = (1.5, 1.5)
    for k in range(25):
        t = 0.1 * k
        person = (2.5, -1.5 + v[1] * t)
        ranges = np.minimum(circle_scan([person], 0.25), circle_scan([post], 0.1))
        tracks = tracker.update(
            ranges,
            ANGLE_MIN,
            INC,
            (0.0, 0.0, 0.0),
            t,
            range_max=4.0,
        )
    moving = [tr for tr in tracks if tr.moving]
    still = [tr for tr in tracks if tr.confirmed and not tr.moving]
    assert len(moving) == 1, tracks
    p = moving[0]
    assert abs(p.velocity[0] - v[0]) < 0.1 and abs(p.velocity[1] - v[1]) < 0.1, p
    assert abs(p.position[0] - 2.5) < 0.1 and abs(p.position[1] - 0.9) < 0.1, p
    assert p.speed == pytest.approx(math.hypot(*p.velocity))
    px, py = p.predicted(0.5)
    assert py == pytest.approx(p.position[1] + 0.5 * p.velocity[1])
    cov = p.covariance
    assert cov.shape == (4, 4) and np.allclose(cov, cov.T) and np.all(np.diag(cov) > 0)
    assert len(still) == 1 and math.dist(still[0].position, post) < 0.1
    assert "moving=True" in repr(p)
    # the tracks property and the detections of the last scan
    assert [tr.id for tr in tracker.tracks] == [tr.id for tr in tracks]
    dets = tracker.detections
    assert len(dets) == 2 and {"center", "radius", "points", "partial", "moved"} <= set(dets[0])
    tracker.reset()
    assert tracker.tracks == []


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"min_points": 0}, "min_points: must be in 1.."),
        ({"max_width": -1.0}, "max_width: must be finite and > 0"),
        ({"min_width": 2.0}, "min_width: must be below max_width"),
        ({"gate": math.nan}, "gate: must be finite and > 0"),
        ({"max_tracks": 0}, "max_tracks: must be in 1.."),
        ({"evidence_lag": -0.1}, "evidence_lag: must be finite and >= 0"),
        ({"motion_threshold": 0.0}, "motion_threshold: must be finite and > 0"),
    ],
)
def test_bad_settings_are_named(kwargs, message):
    with pytest.raises(ValueError, match=message):
        fa.Tracker(**kwargs)


def test_bad_updates_are_named():
    tracker = fa.Tracker()
    ranges = np.full(N, np.inf)
    with pytest.raises(ValueError, match="pose: must be finite"):
        tracker.update(ranges, ANGLE_MIN, INC, (math.nan, 0.0, 0.0), 0.0)
    with pytest.raises(ValueError, match="time: must be finite"):
        tracker.update(ranges, ANGLE_MIN, INC, (0.0, 0.0, 0.0), math.inf)
    tracker.update(ranges, ANGLE_MIN, INC, (0.0, 0.0, 0.0), 1.0)
    with pytest.raises(ValueError, match="time: must not go back"):
        tracker.update(ranges, ANGLE_MIN, INC, (0.0, 0.0, 0.0), 0.5)
    with pytest.raises(ValueError, match="angle_increment"):
        tracker.update(ranges, ANGLE_MIN, 0.0, (0.0, 0.0, 0.0), 2.0)
    with pytest.raises(ValueError, match="ranges"):
        tracker.update(np.zeros((2, 3)), ANGLE_MIN, INC, (0.0, 0.0, 0.0), 2.0)
    with pytest.raises(TypeError, match="pose"):
        tracker.update(ranges, ANGLE_MIN, INC, "origin", 2.0)
    with pytest.raises(TypeError, match="time"):
        tracker.update(ranges, ANGLE_MIN, INC, (0.0, 0.0, 0.0), "now")


def _moving_tracks_per_minute(fa_io: ModuleType, path: Path) -> tuple[float, int, int]:
    """Run every scan of a log through a tracker: (distinct moving tracks per minute, scans
    used, scans left out because their time stamp went back)."""
    scans = fa_io.load_carmen(path)
    tracker = fa.Tracker()
    moving: set[int] = set()
    last = -math.inf
    back = 0
    for s in scans:
        if s.timestamp < last:  # out of order: a driver's queue would drop it too
            back += 1
            continue
        last = s.timestamp
        for tr in tracker.update(
            s.ranges,
            s.angle_min,
            s.angle_increment,
            s.pose,
            s.timestamp,
            range_min=s.range_min,
            range_max=s.range_max,
            mount=s.mount,
        ):
            if tr.moving:
                moving.add(tr.id)
    minutes = (scans[-1].timestamp - scans[0].timestamp) / 60.0
    return len(moving) / minutes, len(scans) - back, back


def test_the_real_logs_show_few_moving_tracks(carmen_logs, fa_io):
    # Both logs are of buildings with few or no people in view: almost every cluster is a
    # still wall, door frame or piece of furniture seen from a moving robot. Measured with
    # this build: Intel 0 per minute (its scans are 2.9 s apart, too far apart to associate:
    # every track starts anew), Freiburg 079 1.30 per minute (wall corners and furniture as the
    # robot turns past them, and perhaps people). The bounds keep it there.
    intel, used, back = _moving_tracks_per_minute(fa_io, carmen_logs["intel"])
    assert used > 900 and back < 10
    assert intel == 0.0
    fr079, used, back = _moving_tracks_per_minute(fa_io, carmen_logs["fr079"])
    assert used == 4791 and back == 0
    assert fr079 <= 1.5, f"{fr079:.2f} moving tracks per minute"


def test_predict_in_a_scenario_turns_the_tracker_on_in_the_simulator():
    base = textwrap.dedent(
        """
        obstacles = [{ kind = "circle", center = [3.0, -2.0], radius = 0.3, velocity = [0.0, 0.5] }]
        [start]
        pose = [0.0, 0.0, 0.0]
        [goal]
        position = [6.0, 0.0]
        [run]
        max_time = 20.0
        """
    )
    # the mode's choice when not given: on in the default mode, off in the paper mode
    on = fa.Scenario.from_toml(base)
    paper = fa.Scenario.from_toml(base + '[controller]\nmode = "paper"\n')
    off = fa.Scenario.from_toml(base + "[controller]\npredict = false\n")
    assert (on.controller.predict, on.controller.predicts) == (None, True)
    assert (paper.controller.predict, paper.controller.predicts) == (None, False)
    assert (off.controller.predict, off.controller.predicts) == (False, False)
    assert on.simulator_kwargs()["predict"] is True
    assert paper.simulator_kwargs()["predict"] is False
    assert off.simulator_kwargs()["predict"] is False
    # the round trip keeps a choice that differs from the mode's, and only that
    assert fa.Scenario.from_dict(off.to_dict()).controller.predicts is False
    assert "predict" not in on.to_dict()["controller"]
    assert off.to_dict()["controller"]["predict"] is False
    forced = fa.Scenario.from_toml(base + '[controller]\nmode = "paper"\npredict = true\n')
    assert fa.Scenario.from_dict(forced.to_dict()).controller.predicts is True
    # both run to an end; the runs differ only by what the governor is told
    r_off, r_on = fa.run(off), fa.run(on)
    assert r_off.outcome in {"reached", "collided", "stuck", "timeout"}
    assert r_on.outcome in {"reached", "stuck", "timeout"}
    with pytest.raises(fa.ScenarioError, match="controller.predict: expected true or false"):
        fa.Scenario.from_toml(base + '[controller]\npredict = "yes"\n')


def test_the_governor_keeps_clear_of_a_mover_given_from_python():
    fp = fa.Footprint.circles([(0.127, 0.0, 0.25), (-0.127, 0.0, 0.25)])
    gov = fa.Governor(fp, safe_distance=0.1, a_max=0.5)
    ahead = (0.5, 0.0, 0.0)
    # a person 0.9 m ahead, 1 m to the right, walking across at 1 m/s
    gov.set_movers([[0.9, -1.0, 0.0, 1.0, 0.3]])
    g = gov.govern(np.zeros((0, 2)), command=ahead, velocity=ahead)
    assert g["vx"] < 0.5 and g["intervention"] != "none", g
    gov.set_movers(np.zeros((0, 5)))
    assert gov.govern(np.zeros((0, 2)), command=ahead, velocity=ahead)["vx"] == 0.5
    with pytest.raises(ValueError, match="movers"):
        gov.set_movers([[0.9, -1.0, 0.0, 1.0, -0.3]])
    with pytest.raises(ValueError, match="movers"):
        gov.set_movers([[0.9, -1.0, 0.0]])
    with pytest.raises(TypeError, match="movers"):
        gov.set_movers([["a", "b", "c", "d", "e"]])
    ctrl = fa.Controller(fp, fa.Params(safe_distance=0.1))
    ctrl.set_movers([[0.9, -1.0, 0.0, 1.0, 0.3]])
    with pytest.raises(ValueError, match="movers"):
        ctrl.set_movers([[math.nan, 0.0, 0.0, 0.0, 0.3]])


def test_the_command_says_when_d12s_escape_took_over():
    """A person crossing fast just ahead: the controller's translation is replaced by D12's
    escape, and ``Command.escaping`` (also in ``as_dict`` and ``explain()["safety"]``) says so."""
    fp = fa.Footprint.circles([(0.127, 0.0, 0.25), (-0.127, 0.0, 0.25)])
    pts = np.zeros((0, 2))
    crossing = [[1.1, -2.5, 0.0, 1.5, 0.3]]
    ctrl = fa.Controller(fp, fa.Params(safe_distance=0.1, v_max=1.0))
    ctrl.set_movers(crossing)
    cmd = ctrl.step(pts, (5.0, 0.0), velocity=(1.0, 0.0, 0.0))
    assert cmd.escaping and cmd.as_dict()["escaping"] is True
    ctrl.set_movers(crossing)
    assert ctrl.explain(pts, (5.0, 0.0), velocity=(1.0, 0.0, 0.0))["safety"]["escaping"] is True
    plain = fa.Controller(fp, fa.Params(safe_distance=0.1, v_max=1.0))
    assert not plain.step(pts, (5.0, 0.0), velocity=(1.0, 0.0, 0.0)).escaping
    paper = fa.Controller(fp, fa.Params(safe_distance=0.1, v_max=1.0, mode="paper"))
    paper.set_movers(crossing)
    assert not paper.step(pts, (5.0, 0.0), velocity=(1.0, 0.0, 0.0)).escaping
