"""Scenario files (docs/ALGORITHM.md, "Scenario files and the command line"): the built-ins
("Built-in scenarios"), the defaults, and one clear error line with exit status 2 for every kind of
bad file."""

from __future__ import annotations

import dataclasses
import math
import subprocess
import sys
import textwrap
from pathlib import Path

import fuzzyavoid as fa
import pytest
from fuzzyavoid.cli import main
from fuzzyavoid.scenario import (
    ControllerSpec,
    MotionSpec,
    RobotSpec,
    Scenario,
    ScenarioError,
    SensorSpec,
    builtin_names,
    load,
    load_builtin,
)

PAPER_NAMES = [
    "paper-4.2",
    "paper-4.2-conventional",
    "paper-exp-5",
    "paper-exp-5-conventional",
    *(f"paper-4.1-A{i}" for i in range(1, 8)),
    "paper-4.1-B1",
    "paper-4.1-B2",
]
OWN_NAMES = [
    "doorway-offset",
    "arm-asymmetric-gap",
    "slalom",
    "dead-end",
    "person-crossing",
    "wide-gaps",
    "crowd-5",
    "crowd-10",
]

# Paper Table 2: arms (left, right) in degrees or None for the one-circle robot, yaw psi [deg],
# gap w_G [m], width w_R(-psi) [m].
TABLE2: dict[str, tuple[tuple[float, float] | None, float, float, float]] = {
    "A1": (None, 0.0, 1.50, 1.20),
    "A2": ((0.0, 0.0), 0.0, 1.50, 1.00),
    "A3": ((0.0, 0.0), 0.0, 1.30, 1.00),
    "A4": ((0.0, 0.0), 90.0, 1.30, 0.85),
    "A5": ((0.0, 0.0), 90.0, 1.20, 0.85),
    "A6": ((45.0, 45.0), 0.0, 1.20, 1.35),
    "A7": ((45.0, 45.0), 90.0, 1.20, 0.78),
    "B1": ((90.0, 0.0), 90.0, 1.20, 0.85),
    "B2": ((90.0, 0.0), 72.0, 1.20, 0.76),
}

MINIMAL = """\
obstacles = []
[start]
pose = [0.0, 0.0, 0.0]
[goal]
position = [3.0, 0.0]
"""


# --------------------------------------------------------------------------------------------
# Built-in scenarios


def test_builtin_names_are_exactly_the_paper_and_own_scenarios() -> None:
    assert sorted(builtin_names()) == sorted(PAPER_NAMES + OWN_NAMES)


@pytest.mark.parametrize("name", PAPER_NAMES + OWN_NAMES)
def test_every_builtin_loads(name: str) -> None:
    s = load_builtin(name)
    assert s.name == name
    assert s.source == name
    assert "expected" in s.description.lower()
    assert s.obstacles
    names = [o.name for o in s.obstacles]
    assert len(set(names)) == len(names)
    fp = s.footprint()
    assert isinstance(fp, fa.Footprint)
    assert isinstance(s.params(), fa.Params)
    assert s.params(mode="paper").mode == "paper"
    assert load(name) == s


@pytest.mark.parametrize("name", ["paper-4.2", "paper-exp-5"])
def test_paper_corridors(name: str) -> None:
    s = load_builtin(name)
    half = 1.2 if name == "paper-4.2" else 1.125
    by_name = {o.name: o for o in s.obstacles}
    assert by_name["left wall"].kind == "segment"
    assert by_name["left wall"].points == ((-1.0, half), (9.0, half))
    assert by_name["right wall"].points == ((-1.0, -half), (9.0, -half))
    boxes = {
        "paper-4.2": {
            "obstacle 1": (1.8, 2.2, -1.2, -0.7),
            "obstacle 2": (3.8, 4.2, 0.1, 1.2),
            "obstacle 3": (5.7, 6.1, -1.2, -0.3),
        },
        "paper-exp-5": {
            "obstacle 1": (1.8, 2.2, -1.125, -0.775),
            "obstacle 2": (4.3, 4.7, 0.175, 1.125),
        },
    }[name]
    assert set(by_name) == {"left wall", "right wall", *boxes}
    for box_name, (x0, x1, y0, y1) in boxes.items():
        v = by_name[box_name].vertices()
        xs, ys = [p[0] for p in v], [p[1] for p in v]
        assert min(xs) == pytest.approx(x0) and max(xs) == pytest.approx(x1)
        assert min(ys) == pytest.approx(y0) and max(ys) == pytest.approx(y1)
    assert s.start == (0.0, 0.0, 0.0) and s.goal == (7.0, 0.0)
    fp = s.footprint()
    assert fp.max_width() == pytest.approx(1.35, abs=0.005)
    assert fp.min_width() == pytest.approx(0.78, abs=0.005)
    assert s.controller.rotation is True


@pytest.mark.parametrize("name", ["paper-4.2-conventional", "paper-exp-5-conventional"])
def test_conventional_robot(name: str) -> None:
    s = load_builtin(name)
    assert s.robot.circles is not None and len(s.robot.circles) == 1
    assert s.robot.circles[0].radius == 0.70
    assert s.controller.rotation is False
    proposed = load_builtin(name.replace("-conventional", ""))
    assert s.obstacles == proposed.obstacles
    assert (s.start, s.goal) == (proposed.start, proposed.goal)


@pytest.mark.parametrize("situation", sorted(TABLE2))
def test_paper_41_situations(situation: str) -> None:
    arms, psi, w_g, w_r = TABLE2[situation]
    s = load_builtin(f"paper-4.1-{situation}")
    assert s.start[:2] == (0.0, 0.0)
    assert math.degrees(s.start[2]) == pytest.approx(psi)
    assert s.goal == (3.0, 0.0)
    assert s.max_time == 30.0
    assert len(s.obstacles) == 2
    ys = sorted(o.center[1] for o in s.obstacles if o.center is not None)
    assert ys == pytest.approx([-(w_g / 2 + 0.4), w_g / 2 + 0.4])
    for o in s.obstacles:
        assert o.kind == "circle" and o.radius == 0.4 and o.center is not None
        assert o.center[0] == 1.5
    if arms is None:
        assert s.robot.circles is not None
        assert [(c.center, c.radius) for c in s.robot.circles] == [((0.0, 0.0), 0.6)]
    else:
        assert s.robot.circles is None and s.robot.body_radius == 0.35
        got = {a.side: a for a in s.robot.arms}
        assert math.degrees(got["left"].angle) == pytest.approx(arms[0])
        assert math.degrees(got["right"].angle) == pytest.approx(arms[1])
        assert got["left"].axis == (0.0, 0.25) and got["right"].axis == (0.0, -0.25)
        assert all(a.length == 0.25 and a.radius == 0.25 for a in s.robot.arms)
    # the width toward the goal (robot frame direction -psi) is the paper's w_R
    assert s.footprint().width(-s.start[2]) == pytest.approx(w_r, abs=0.005)


# --------------------------------------------------------------------------------------------
# Defaults and round trips


def test_defaults_are_the_papers_values() -> None:
    s = Scenario.from_toml(MINIMAL, source="minimal.toml")
    assert s.name == "minimal"
    assert s.robot == RobotSpec()
    assert s.robot.body_radius == 0.35
    assert [(a.side, a.axis, a.length, a.radius) for a in s.robot.arms] == [
        ("left", (0.0, 0.25), 0.25, 0.25),
        ("right", (0.0, -0.25), 0.25, 0.25),
    ]
    assert all(math.degrees(a.angle) == pytest.approx(45.0) for a in s.robot.arms)
    assert s.controller == ControllerSpec(
        safe_distance=0.2,
        t_threshold=2.0,
        r_threshold=2.0,
        t_eta=0.2,
        r_eta=0.2,
        v_max=0.5,
        omega_max=math.radians(60.0),
        rotation=True,
        directions=720,
        mode="default",
    )
    assert s.motion == MotionSpec(a_max=0.5, alpha_max=math.radians(60.0), dt=0.1)
    assert s.sensor == SensorSpec(beams=1440, fov=2 * math.pi, range_max=4.0, noise_std=0.0, seed=0)
    assert (s.tolerance, s.max_time) == (0.1, 120.0)
    assert (s.stuck_window, s.stuck_distance) == (10.0, 0.05)
    p = s.params()
    assert (p.safe_distance, p.t_threshold, p.r_threshold, p.t_eta, p.r_eta) == (
        0.2,
        2.0,
        2.0,
        0.2,
        0.2,
    )
    assert (p.v_max, p.omega_max, p.rotation, p.directions, p.mode) == (
        0.5,
        pytest.approx(math.radians(60.0)),
        True,
        720,
        "default",
    )
    fp = s.footprint()
    assert fp.min_width() == pytest.approx(0.78, abs=0.005)
    assert fp.max_width() == pytest.approx(1.35, abs=0.005)


def test_the_view_takes_the_native_parsers_defaults() -> None:
    # the Python dataclasses hold no second copy of a default: a minimal file, parsed natively,
    # gives exactly the dataclasses' defaults, and those are the native objects' own defaults
    s = Scenario.from_toml(MINIMAL)
    assert (s.controller, s.motion, s.sensor) == (ControllerSpec(), MotionSpec(), SensorSpec())
    fields = ("safe_distance", "t_threshold", "r_threshold", "t_eta", "r_eta", "v_max")
    fields += ("omega_max", "rotation", "directions", "mode", "departures")
    assert [getattr(s.params(), f) for f in fields] == [getattr(fa.Params(), f) for f in fields]
    native = fa.Safety().as_dict()
    assert {k: native[k] for k in ("margin", "sectors", "blind_time")} == {
        "margin": s.safety.margin,
        "sectors": s.safety.sectors,
        "blind_time": s.safety.blind_time,
    }


@pytest.mark.parametrize(
    "extra,expected",
    [
        ({"robot": {"body_radius": None}}, "robot.body_radius: a NoneType cannot be a TOML value"),
        (
            {"sensor": {"seed": 2**64}},
            "sensor.seed: must be in 0..2**63-1, got 18446744073709551616",
        ),
        ({"run": {"max_time": 2**70}}, "run.max_time: must be a TOML integer"),
        ({"robot": {1: 2}}, "robot: table keys must be strings"),
    ],
)
def test_dict_values_toml_cannot_hold_are_named(extra: dict, expected: str) -> None:
    d = {"obstacles": [], "start": {"pose": [0, 0, 0]}, "goal": {"position": [2, 0]}, **extra}
    with pytest.raises(ScenarioError) as info:
        Scenario.from_dict(d, source="d")
    assert str(info.value).startswith(expected), str(info.value)
    assert info.value.source == "d"


def test_round_trip_of_defaults() -> None:
    s = Scenario.from_toml(MINIMAL, source="minimal.toml")
    again = Scenario.from_dict(s.to_dict(), source="again")
    assert again == s
    assert Scenario.from_toml(s.to_toml()) == s
    # every key is written out, so the written file documents all defaults
    d = s.to_dict()
    assert set(d["controller"]) == {
        "safe_distance",
        "t_threshold",
        "r_threshold",
        "t_eta",
        "r_eta",
        "v_max",
        "omega_max_deg",
        "rotation",
        "directions",
        "mode",
    }
    assert d["controller"]["omega_max_deg"] == 60.0
    assert d["motion"] == {"a_max": 0.5, "alpha_max_deg": 60.0, "dt": 0.1}


@pytest.mark.parametrize("name", PAPER_NAMES + OWN_NAMES)
def test_round_trip_of_builtins(name: str) -> None:
    s = load_builtin(name)
    assert Scenario.from_toml(s.to_toml(), source="x") == s


def test_degree_and_radian_keys() -> None:
    text = MINIMAL.replace("pose = [0.0, 0.0, 0.0]", "position = [0.0, 0.0]\nyaw = 0.5")
    text += "[controller]\nomega_max = 1.0\n[sensor]\nfov_deg = 270.0\n"
    s = Scenario.from_toml(text)
    assert s.start == (0.0, 0.0, 0.5)
    assert s.controller.omega_max == 1.0
    assert s.sensor.fov == pytest.approx(math.radians(270.0))
    s2 = Scenario.from_toml(MINIMAL.replace("[0.0, 0.0, 0.0]", "[1.0, 2.0, 90.0]"))
    assert s2.start == (1.0, 2.0, pytest.approx(math.pi / 2))


def test_mode_override() -> None:
    s = load_builtin("paper-4.2")
    assert s.controller.mode == "default"
    assert s.with_mode("paper").params().mode == "paper"
    assert s.params(mode="paper").mode == "paper"
    assert s.with_mode(None) is s
    with pytest.raises(ScenarioError, match="controller.mode"):
        s.with_mode("fast")


def test_scenario_is_frozen() -> None:
    s = load_builtin("paper-4.2")
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.name = "x"  # type: ignore[misc]


def test_default_obstacle_names_and_polygon_closing_point() -> None:
    text = MINIMAL.replace("obstacles = []\n", "") + textwrap.dedent(
        """
        [[obstacles]]
        kind = "box"
        center = [5.0, 0.0]
        size = [0.5, 0.5]
        [[obstacles]]
        kind = "box"
        center = [6.0, 0.0]
        size = [0.5, 0.5]
        [[obstacles]]
        kind = "polygon"
        points = [[8.0, 0.0], [9.0, 0.0], [9.0, 1.0], [8.0, 0.0]]
        """
    )
    s = Scenario.from_toml(text)
    assert [o.name for o in s.obstacles] == ["box 1", "box 2", "polygon 1"]
    assert len(s.obstacles[2].points) == 3


# --------------------------------------------------------------------------------------------
# Bad files: one line naming the key, exit status 2

WALL = """
[[obstacles]]
name = "wall"
kind = "segment"
points = [[-1.0, 1.2], [9.0, 1.2]]
"""

BOX = """
[[obstacles]]
name = "box 1"
kind = "box"
center = [2.0, 0.0]
size = [0.4, 0.4]
"""

START = "\n[start]\npose = [0.0, 0.0, 0.0]\n"
GOAL = "\n[goal]\nposition = [7.0, 0.0]\n"

# (id, file text, expected message: the line must start with this)
BAD_FILES: list[tuple[str, str, str]] = [
    (
        "negative-radius",
        WALL
        + BOX
        + '\n[[obstacles]]\nkind = "circle"\ncenter = [5.0, 1.0]\nradius = -0.3\n'
        + START
        + GOAL,
        "obstacles[2].radius: must be > 0, got -0.3",
    ),
    ("start-missing", WALL + GOAL, "start: missing"),
    ("goal-missing", WALL + START, "goal: missing"),
    ("obstacles-missing", START + GOAL, "obstacles: missing"),
    (
        "arm-side",
        '[robot]\narms = [{ side = "up", axis = [0.0, 0.25] }]\n' + WALL + START + GOAL,
        'robot.arms[0].side: must be "left" or "right"',
    ),
    (
        "unknown-kind",
        WALL + '\n[[obstacles]]\nkind = "cylinder"\ncenter = [1.0, 1.0]\n' + START + GOAL,
        'obstacles[1].kind: unknown kind "cylinder" (circle, box, polygon, segment, polyline)',
    ),
    (
        "wrong-type",
        '[controller]\nv_max = "fast"\n' + WALL + START + GOAL,
        "controller.v_max: expected a number, got string",
    ),
    (
        "unknown-top-level-key",
        "controler = 1\n" + WALL + START + GOAL,
        "controler: unknown top-level key",
    ),
    (
        "unknown-table-key",
        "[controller]\nvmax = 0.4\n" + WALL + START + GOAL,
        "controller.vmax: unknown key",
    ),
    (
        "unknown-obstacle-key",
        WALL + BOX.replace("size = [0.4, 0.4]", "size = [0.4, 0.4]\nradius = 1.0") + START + GOAL,
        'obstacles[1].radius: unknown key for kind "box"',
    ),
    (
        "start-inside-obstacle",
        WALL + BOX.replace("[2.0, 0.0]", "[0.5, 0.0]") + START + GOAL,
        "start: footprint overlaps obstacle 'box 1'",
    ),
    (
        "goal-inside-obstacle",
        WALL + BOX.replace("[2.0, 0.0]", "[7.0, 0.0]") + START + GOAL,
        "goal: inside obstacle 'box 1'",
    ),
    ("toml-syntax", "name = \n" + WALL + START + GOAL, "invalid TOML"),
    (
        "bad-mode",
        '[controller]\nmode = "fast"\n' + WALL + START + GOAL,
        'controller.mode: must be "default" or "paper", got "fast"',
    ),
    (
        "directions",
        "[controller]\ndirections = 30\n" + WALL + START + GOAL,
        "controller.directions: must be a multiple of 4",
    ),
    (
        "threshold-vs-footprint",
        "[controller]\nt_threshold = 0.5\n" + WALL + START + GOAL,
        "controller.t_threshold: must exceed",
    ),
    (
        "duplicate-name",
        WALL + WALL.replace("1.2", "-1.2") + START + GOAL,
        'obstacles[1].name: duplicate name "wall"',
    ),
    (
        "angle-twice",
        WALL + BOX + "angle = 0.1\nangle_deg = 5.0\n" + START + GOAL,
        "obstacles[1].angle: give angle (radians) or angle_deg (degrees), not both",
    ),
    (
        "pose-length",
        WALL + "\n[start]\npose = [0.0, 0.0]\n" + GOAL,
        "start.pose: expected an array [x, y, yaw_deg] of 3 numbers, got 2 elements",
    ),
    (
        "segment-points",
        '[[obstacles]]\nkind = "segment"\npoints = [[0.0, 2.0], [1.0, 2.0], [2.0, 2.0]]\n'
        + START
        + GOAL,
        "obstacles[0].points: a segment needs exactly 2 points, got 3",
    ),
    (
        "self-crossing-polygon",
        '[[obstacles]]\nkind = "polygon"\npoints = [[3, 1], [4, 2], [4, 1], [3, 2]]\n'
        + START
        + GOAL,
        "obstacles[0].points: the polygon is not simple",
    ),
    (
        "negative-tolerance",
        WALL + START + "\n[goal]\nposition = [7.0, 0.0]\ntolerance = -1\n",
        "goal.tolerance: must be > 0, got -1",
    ),
    (
        "boolean-as-number",
        "[run]\nmax_time = true\n" + WALL + START + GOAL,
        "run.max_time: expected a number, got boolean",
    ),
    (
        "robot-circles-and-arms",
        "[robot]\nbody_radius = 0.3\ncircles = [{ center = [0.0, 0.0], radius = 0.5 }]\n"
        + WALL
        + START
        + GOAL,
        "robot.body_radius: give either circles or body_radius",
    ),
]

BAD_IDS = [b[0] for b in BAD_FILES]


def _write(tmp_path: Path, ident: str, text: str) -> Path:
    p = tmp_path / f"{ident}.toml"
    p.write_text(text)
    return p


@pytest.mark.parametrize(("ident", "text", "expected"), BAD_FILES, ids=BAD_IDS)
def test_bad_file_raises_scenario_error(
    ident: str, text: str, expected: str, tmp_path: Path
) -> None:
    path = _write(tmp_path, ident, text)
    with pytest.raises(ScenarioError) as info:
        Scenario.from_file(path)
    err = info.value
    assert isinstance(err, ValueError)
    assert str(err).startswith(expected), str(err)
    assert "\n" not in str(err)
    assert err.source == str(path)


@pytest.mark.parametrize(("ident", "text", "expected"), BAD_FILES, ids=BAD_IDS)
def test_bad_file_main_exit_2_one_line(
    ident: str, text: str, expected: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = _write(tmp_path, ident, text)
    status = main(["run", str(path)])
    captured = capsys.readouterr()
    assert status == 2
    assert captured.out == ""
    lines = captured.err.splitlines()
    assert len(lines) == 1, captured.err
    assert lines[0].startswith(f"error: {path}: {expected}"), lines[0]


@pytest.mark.parametrize(("ident", "text", "expected"), BAD_FILES, ids=BAD_IDS)
def test_bad_file_subprocess_exit_2_one_line(
    ident: str, text: str, expected: str, tmp_path: Path
) -> None:
    path = _write(tmp_path, ident, text)
    proc = subprocess.run(
        [sys.executable, "-m", "fuzzyavoid", "run", str(path)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2, proc.stderr
    assert proc.stdout == ""
    lines = proc.stderr.splitlines()
    assert len(lines) == 1, proc.stderr
    assert lines[0].startswith(f"error: {path}: {expected}"), lines[0]
    assert "Traceback" not in proc.stderr


@pytest.mark.parametrize(
    ("argument", "expected"),
    [
        ("no-such-scenario", "error: no-such-scenario: no such file or built-in scenario"),
        ("missing/file.toml", "error: missing/file.toml: no such file"),
    ],
)
def test_unknown_scenario_exit_2(argument: str, expected: str, tmp_path: Path) -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "fuzzyavoid", "run", argument],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=120,
    )
    assert proc.returncode == 2
    lines = proc.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith(expected), proc.stderr


def test_directory_and_non_utf8(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", str(tmp_path)]) == 2
    assert capsys.readouterr().err.splitlines() == [
        f"error: {tmp_path}: is a directory, not a scenario file"
    ]
    bad = tmp_path / "latin1.toml"
    bad.write_bytes(b'name = "caf\xe9"\n')
    assert main(["run", str(bad)]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and err[0].startswith(f"error: {bad}: not UTF-8 text")
