"""Every row of docs/BAD_INPUT.md from D on (the Python side; the Rust side is tests/bad_input.rs):
parameters, footprints and arms, scenario files and the command line, the simulator binding.
Rows A-C (point arrays, goals, scans) are in test_bad_input.py, with the same rules.
"""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path
from typing import Any, Callable

import fuzzyavoid as fa
import numpy as np
import pytest
from fuzzyavoid.cli import main
from fuzzyavoid.scenario import Scenario, ScenarioError
from helpers import arm_robot, finite_command, raises

GOAL = (3.0, 0.0)
PTS = np.array([[0.9, 0.1], [1.0, -0.3], [-0.5, 0.8], [1.2, 0.9]])

# ---- D: Params

PARAMS_OUT_OF_RANGE = [
    ("safe_distance", [-0.1, math.nan, math.inf]),
    ("t_threshold", [0.0, -1.0, math.nan, math.inf]),
    ("r_threshold", [0.0, -2.0, math.nan, math.inf]),
    ("t_eta", [-0.1, 1.0, math.nan]),
    ("r_eta", [-0.1, 1.5, math.nan]),
    ("v_max", [0.0, -1.0, math.nan, math.inf]),
    ("omega_max", [0.0, -1.0, math.nan, math.inf]),
    ("directions", [0, 4, 6, 722, -4, 2**17 + 4, 2**70]),
    ("mode", ["fast", "", "Paper"]),
    ("turn_saturation", [0.0, math.nan, math.inf]),
    ("check_horizon", [0.0, -0.5, math.inf]),
    ("commit_band", [-0.1, 1.0, math.nan]),
    ("dead_band_angle", [-0.1, math.nan, math.inf]),
]


@pytest.mark.parametrize(
    "field,value",
    [pytest.param(f, v, id=f"D1-{f}={v!r}") for f, vs in PARAMS_OUT_OF_RANGE for v in vs],
)
def test_d1_every_params_field_out_of_range(field: str, value: Any) -> None:
    raises(ValueError, f"{field}:", lambda: fa.Params(**{field: value}))


BOOL_FIELDS = [
    "rotation",
    "travel_distance",
    "gap_normal",
    "fast_turn",
    "rotation_check",
    "gap_subgoal",
    "target_horizon",
    "commit",
    "close_gaps",
    "dead_band",
    "just_in_time",
    "range_median",
    "evade",
]
REAL_FIELDS = [
    "safe_distance",
    "t_threshold",
    "r_threshold",
    "t_eta",
    "r_eta",
    "v_max",
    "omega_max",
    "turn_saturation",
    "check_horizon",
    "commit_band",
    "dead_band_angle",
]


@pytest.mark.parametrize(
    "field,value",
    [pytest.param(f, v, id=f"D2-{f}={v!r}") for f in BOOL_FIELDS for v in (1, "yes")]
    + [pytest.param("rotation", None, id="D2-rotation=None")]
    + [pytest.param(f, v, id=f"D3-{f}={v!r}") for f in REAL_FIELDS for v in ("0.2", None, True)]
    + [pytest.param("directions", v, id=f"D4-directions={v!r}") for v in (720.0, "720", True)]
    + [pytest.param("mode", v, id=f"D5-mode={v!r}") for v in (None, 3)],
)
def test_params_of_a_wrong_type_are_type_errors(field: str, value: Any) -> None:
    if field in BOOL_FIELDS[1:] and value is None:  # None = "the mode's choice" for switches
        return
    raises(TypeError, f"{field}:", lambda: fa.Params(**{field: value}))


def test_d6_valid_odd_params_are_accepted() -> None:
    p = fa.Params(
        directions=np.int64(8),
        v_max=np.float32(0.25),
        safe_distance=0,
        t_eta=0.0,
        dead_band_angle=10.0,
        gap_normal=np.bool_(False),
    )
    assert (p.directions, p.safe_distance) == (8, 0.0)
    assert p.departures["gap_normal"] is False
    finite_command(fa.Controller(arm_robot(45, 45), p).step(PTS, GOAL), v_max=0.25)


def test_d7_t_threshold_against_the_footprint() -> None:
    raises(
        ValueError,
        "t_threshold:",
        lambda: fa.Controller(arm_robot(45, 45), fa.Params(t_threshold=0.9)),
    )


def test_d8_unknown_keyword() -> None:
    with pytest.raises(TypeError, match="foo"):
        fa.Params(foo=1)  # type: ignore[call-arg]


# ---- E: Footprint, Arm


def test_e1_empty_footprint() -> None:
    raises(ValueError, "circles:", lambda: fa.Footprint.circles([]))


@pytest.mark.parametrize(
    "circle,arg",
    [
        ((0, 0, 0.0), "circles[1].radius"),
        ((0, 0, -0.2), "circles[1].radius"),
        ((0, 0, math.nan), "circles[1].radius"),
        ((0, 0, math.inf), "circles[1].radius"),
        ((math.nan, 0, 0.2), "circles[1].center"),
        ((0, -math.inf, 0.2), "circles[1].center"),
    ],
    ids=lambda v: "E2" if isinstance(v, tuple) else str(v),
)
def test_e2_e3_bad_circles(circle: tuple, arg: str) -> None:
    raises(ValueError, f"{arg}:", lambda: fa.Footprint.circles([(0, 0, 0.3), circle]))


@pytest.mark.parametrize("circles", [None, 3, [(0, 0)], [(0, 0, 0.3, 1)], ["abc"]])
def test_e4_circles_of_a_wrong_type(circles: Any) -> None:
    raises(TypeError, "circles", lambda: fa.Footprint.circles(circles))


def test_e5_circles_from_a_numpy_array() -> None:
    arr = np.array([[0.0, 0.0, 0.35], [0.2, 0.3, 0.1]])
    fp = fa.Footprint.circles(arr)
    assert fp.circle_array().tolist() == arr.tolist()


@pytest.mark.parametrize("r", [1e-9, 1e-300, 5e-324])
def test_e6_degenerate_tiny_footprint(r: float) -> None:
    fp = fa.Footprint.circles([(0.0, 0.0, r)])
    assert 0.0 <= fp.min_width() <= fp.max_width() <= 2 * r * (1 + 1e-12)
    for mode in ("default", "paper"):
        finite_command(fa.Controller(fp, fa.Params(mode=mode)).step(PTS, GOAL))


def test_e7_huge_footprint_and_t_threshold() -> None:
    big = fa.Footprint.circles([(0.0, 0.0, 3.0)])
    e = raises(ValueError, "t_threshold:", lambda: fa.Controller(big))
    assert "3.2000" in str(e)
    finite_command(fa.Controller(big, fa.Params(t_threshold=4.0)).step(PTS * 3, GOAL))


@pytest.mark.parametrize(
    "make,arg",
    [
        (lambda: fa.Footprint.circles([(0, 0, 1e300)]), "circles[0]"),
        (lambda: fa.Footprint.circles([(0, 0, 0.3), (2e6, 0, 0.1)]), "circles[1]"),
        (lambda: fa.Footprint.with_arms(1e7), "body_radius"),
        (lambda: fa.Footprint.with_arms(0.35, [fa.Arm("left", (0, 0.25), 1e300, 0.25)]), "arms[0]"),
    ],
    ids=["E8-radius", "E8-center", "E8-body", "E8-arm"],
)
def test_e8_beyond_the_reach_limit(make: Callable, arg: str) -> None:
    e = raises(ValueError, f"{arg}:", make)
    assert "reaches" in str(e)


def test_e9_arm_side() -> None:
    for side in ("up", "", "middle"):
        e = raises(ValueError, "side:", lambda s=side: fa.Arm(s, (0, 0.25), 0.25, 0.25))
        assert '"left" or "right"' in str(e)
    raises(TypeError, "side:", lambda: fa.Arm(None, (0, 0.25), 0.25, 0.25))  # type: ignore
    assert fa.Arm("L", (0, 0.25), 0.25, 0.25).side == "left"
    assert fa.Arm("Right", (0, -0.25), 0.25, 0.25).side == "right"


@pytest.mark.parametrize(
    "kwargs,exc,arg",
    [
        ({"length": -0.1}, ValueError, "length"),
        ({"radius": 0.0}, ValueError, "radius"),
        ({"angle_deg": math.nan}, ValueError, "angle"),
        ({"angle": math.inf}, ValueError, "angle"),
        ({"angle_deg": 10.0, "angle": 0.1}, ValueError, "angle"),
        ({"axis": (0.0, math.nan)}, ValueError, "axis"),
        ({"axis": (0, 1, 2)}, TypeError, "axis"),
        ({"length": "long"}, TypeError, "length"),
        ({"radius": None}, TypeError, "radius"),
        ({"angle_deg": "45"}, TypeError, "angle_deg"),
    ],
    ids=lambda v: v if isinstance(v, str) else None,
)
def test_e10_bad_arms(kwargs: dict, exc: type, arg: str) -> None:
    args = {"side": "left", "axis": (0.0, 0.25), "length": 0.25, "radius": 0.25, **kwargs}
    raises(exc, f"{arg}:", lambda: fa.Arm(**args))


def test_e11_with_arms_arguments() -> None:
    raises(ValueError, "body_radius:", lambda: fa.Footprint.with_arms(-0.35))
    raises(TypeError, "body_radius:", lambda: fa.Footprint.with_arms("big"))
    raises(
        TypeError,
        "arms[1]:",
        lambda: fa.Footprint.with_arms(0.35, [fa.Arm("left", (0, 0.25), 0.25, 0.25), 7]),
    )
    raises(TypeError, "arms:", lambda: fa.Footprint.with_arms(0.35, 7))
    raises(
        ValueError, "body_center:", lambda: fa.Footprint.with_arms(0.35, body_center=(math.nan, 0))
    )


def test_e12_arm_index() -> None:
    fp = arm_robot(45, 45)
    c = fa.Controller(fp)
    for bad in (-1, 2, 2**70):
        raises(ValueError, "index:", lambda i=bad: fp.with_arm_angle(i, 0.0))
        raises(ValueError, "index:", lambda i=bad: c.set_arm_angle(i, 0.0))
    raises(TypeError, "index:", lambda: fp.with_arm_angle(0.5, 0.0))
    raises(ValueError, "angle:", lambda: c.set_arm_angle(0, math.nan))
    raises(TypeError, "angle:", lambda: c.set_arm_angle(0, "up"))
    raises(ValueError, "angle_deg:", lambda: c.set_arm_angle_deg(0, math.inf))
    raises(ValueError, "angle_deg:", lambda: fp.with_arm_angle_deg(0, math.nan))
    raises(TypeError, "angle_deg:", lambda: c.set_arm_angle_deg(0, "up"))
    raises(ValueError, "index:", lambda: fp.with_arm_angle_deg(7, 10.0))


def test_e13_width_and_contour_of_a_non_finite_direction() -> None:
    fp = arm_robot(45, 45)
    for phi in (math.nan, math.inf, -math.inf):
        assert math.isnan(fp.width(phi)) and math.isnan(fp.contour(phi))
    w = fp.width(np.array([0.0, np.nan]))
    assert math.isfinite(w[0]) and math.isnan(w[1])
    raises(TypeError, "phi:", lambda: fp.width("north"))
    raises(TypeError, "phi:", lambda: fp.contour(1j))


def test_e14_set_footprint() -> None:
    c = fa.Controller(arm_robot(45, 45))
    raises(TypeError, "footprint:", lambda: c.set_footprint(None))
    raises(ValueError, "t_threshold:", lambda: c.set_footprint(fa.Footprint.circles([(0, 0, 3.0)])))
    assert c.footprint.max_width() == pytest.approx(1.35, abs=0.005)  # unchanged


def test_e15_controller_arguments() -> None:
    raises(TypeError, "footprint:", lambda: fa.Controller(None))  # type: ignore[arg-type]
    raises(TypeError, "footprint:", lambda: fa.Controller(fa.Params()))  # type: ignore
    raises(TypeError, "params:", lambda: fa.Controller(arm_robot(0, 0), "paper"))  # type: ignore


# ---- F: scenario files and the command line

BASE = """
[[obstacles]]
kind = "circle"
center = [2.0, 0.0]
radius = 0.3
"""
START = "[start]\npose = [0.0, 0.0, 0.0]\n"
GOAL_T = "[goal]\nposition = [4.0, 0.0]\n"

SCENARIO_ROWS = [
    ("F1-missing-start", BASE + GOAL_T, "start: missing"),
    ("F1-missing-goal", BASE + START, "goal: missing"),
    ("F1-missing-obstacles", START + GOAL_T, "obstacles: missing"),
    (
        "F1-missing-radius",
        '[[obstacles]]\nkind = "circle"\ncenter = [2.0, 0.0]\n' + START + GOAL_T,
        "obstacles[0].radius: missing",
    ),
    (
        "F1-missing-kind",
        "[[obstacles]]\ncenter = [2.0, 0.0]\n" + START + GOAL_T,
        "obstacles[0].kind: missing",
    ),
    (
        "F2-wrong-type",
        BASE.replace("0.3", '"big"') + START + GOAL_T,
        "obstacles[0].radius: expected a number, got string",
    ),
    ("F2-wrong-type-pose", BASE + '[start]\npose = "origin"\n' + GOAL_T, "start.pose: expected"),
    (
        "F3-unknown-kind",
        BASE.replace('"circle"', '"triangle"') + START + GOAL_T,
        'obstacles[0].kind: unknown kind "triangle"',
    ),
    (
        "F4-negative-radius",
        BASE.replace("0.3", "-0.3") + START + GOAL_T,
        "obstacles[0].radius: must be > 0, got -0.3",
    ),
    (
        "F5-start-inside",
        BASE + "[start]\npose = [1.8, 0.0, 0.0]\n" + GOAL_T,
        "start: footprint overlaps obstacle 'circle 1'",
    ),
    (
        "F6-goal-inside",
        BASE + START + "[goal]\nposition = [2.1, 0.0]\n",
        "goal: inside obstacle 'circle 1'",
    ),
    (
        "F7-unknown-key",
        BASE + START + GOAL_T + "[controller]\nspeed = 1.0\n",
        "controller.speed: unknown key",
    ),
    ("F8-syntax", "this is = not [toml\n", "invalid TOML"),
    (
        "F9-param-range",
        BASE + START + GOAL_T + "[controller]\nt_eta = 2\n",
        "controller.t_eta: must be in [0, 1), got 2",
    ),
    (
        # an angle is shown in the unit it was given in
        "F9-omega_max_deg-negative",
        BASE + START + GOAL_T + "[controller]\nomega_max_deg = -5\n",
        "controller.omega_max_deg: must be > 0, got -5.0",
    ),
    (
        "F9-omega_max-negative",
        BASE + START + GOAL_T + "[controller]\nomega_max = -0.5\n",
        "controller.omega_max: must be > 0, got -0.5 rad (-28.6478897565 deg)",
    ),
    (
        "F9-fov_deg-400",
        BASE + START + GOAL_T + "[sensor]\nfov_deg = 400\n",
        "sensor.fov_deg: must be in (0, 360] degrees, got 400.0",
    ),
    (
        "F9-alpha_max_deg-zero",
        BASE + START + GOAL_T + "[motion]\nalpha_max_deg = 0\n",
        "motion.alpha_max_deg: must be > 0, got 0.0",
    ),
    (
        "F9-departure-on-in-paper-mode",
        BASE
        + START
        + GOAL_T
        + '[controller]\nmode = "paper"\n'
        + "[controller.departures]\ncommit = false\ndead_band = true\n",
        'controller.departures.dead_band: has no effect in mode = "paper"',
    ),
    (
        "F10-robot-too-big",
        BASE
        + START.replace("0.0, 0.0, 0.0", "-5.0, 0.0, 0.0")
        + GOAL_T
        + "[robot]\nbody_radius = 3.0\narms = []\n",
        "controller.t_threshold: must exceed",
    ),
    (
        "F11-seed-too-big",
        BASE + START + GOAL_T + "[sensor]\nseed = 18446744073709551616\n",
        "sensor.seed: must be in 0..2**63-1",
    ),
    (
        "F11-seed-negative",
        BASE + START + GOAL_T + "[sensor]\nseed = -1\n",
        "sensor.seed: must be in 0..2**63-1",
    ),
    (
        "F12-too-many-cycles",
        BASE + START + GOAL_T + "[run]\nmax_time = 1e12\n",
        "run.max_time: max_time / dt",
    ),
    (
        "F15-empty-robot",
        BASE + START + GOAL_T + "[robot]\ncircles = []\n",
        "robot.circles: needs at least one circle",
    ),
    (
        "F15-arm-side",
        BASE + START + GOAL_T + '[robot]\narms = [{ side = "up" }]\n',
        'robot.arms[0].side: must be "left" or "right"',
    ),
    (
        "F15-huge-circle",
        BASE + START + GOAL_T + "[robot]\ncircles = [{ radius = 1e300 }]\n",
        "robot.circles[0]: reaches",
    ),
]


#: Rows the loader accepts and the simulator rejects when the run starts (same one-line error).
AT_RUN = {"F12-too-many-cycles"}


@pytest.mark.parametrize(
    "row,text,expected", [pytest.param(i, t, e, id=i) for i, t, e in SCENARIO_ROWS]
)
def test_bad_scenarios_are_one_line_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], row: str, text: str, expected: str
) -> None:
    with pytest.raises(ScenarioError) as info:
        s = Scenario.from_toml(text)
        if row in AT_RUN:
            fa.run(s)
    assert "\n" not in str(info.value) and expected in str(info.value), str(info.value)
    f = tmp_path / "bad.toml"
    f.write_text(text)
    assert main(["run", str(f)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(f"error: {f}: "), err
    assert expected in err and "Traceback" not in err


@pytest.mark.parametrize("row", ["F1-missing-start", "F3-unknown-kind", "F11-seed-too-big"])
def test_bad_scenario_subprocess_has_no_traceback(tmp_path: Path, row: str) -> None:
    text, expected = next((t, e) for i, t, e in SCENARIO_ROWS if i == row)
    f = tmp_path / "bad.toml"
    f.write_text(text)
    proc = subprocess.run(
        [sys.executable, "-m", "fuzzyavoid", "run", str(f), "--json"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr.count("\n") == 1 and expected in proc.stderr, proc.stderr
    assert "Traceback" not in proc.stderr


def test_f8_unreadable_files(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    binary = tmp_path / "binary.toml"
    binary.write_bytes(b"\xff\xfe\x00")
    for arg, expected in [
        (str(binary), "not UTF-8"),
        (str(tmp_path), "is a directory"),
        (str(tmp_path / "none.toml"), "no such file"),
        ("no-such-builtin", "no such file or built-in scenario"),
    ]:
        assert main(["run", arg]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and expected in err, err


def test_f13_huge_noise_runs_and_reports() -> None:
    text = BASE + START + GOAL_T + "[sensor]\nnoise_std = 1e300\n[run]\nmax_time = 20.0\n"
    r = fa.run(Scenario.from_toml(text))
    assert r.outcome in ("reached", "collided", "stuck", "timeout")  # a blind lidar may collide


def test_f14_absurd_coordinates_run_and_end() -> None:
    text = BASE + "[start]\npose = [1e300, 0.0, 0.0]\n" + GOAL_T + "[run]\nmax_time = 15.0\n"
    r = fa.run(Scenario.from_toml(text))
    assert r.outcome in ("stuck", "timeout") and r.time <= 15.0 + 1e-9


# ---- G: the simulator binding


def sim_args() -> tuple:
    return (arm_robot(45, 45), fa.Params(), [], (0.0, 0.0, 0.0), (3.0, 0.0))


@pytest.mark.parametrize(
    "kw,exc,arg",
    [
        ({"seed": -1}, ValueError, "seed"),
        ({"seed": 2**64}, ValueError, "seed"),
        ({"seed": 1.5}, TypeError, "seed"),
        ({"beams": 10.0}, TypeError, "beams"),
        ({"beams": 0}, ValueError, "beams"),
        ({"beams": 2**70}, ValueError, "beams"),
        ({"dt": "0.1"}, TypeError, "dt"),
        ({"dt": 0.0}, ValueError, "dt"),
        ({"max_time": math.inf}, ValueError, "max_time"),
        ({"goal_tolerance": None}, TypeError, "goal_tolerance"),
        ({"noise_std": -1.0}, ValueError, "noise_std"),
    ],
    ids=lambda v: v if isinstance(v, str) else None,
)
def test_g1_simulator_arguments(kw: dict, exc: type, arg: str) -> None:
    raises(exc, f"{arg}:", lambda: fa.Simulator(*sim_args(), **kw))


def test_g2_simulator_object_arguments() -> None:
    fp, p, obs, start, goal = sim_args()
    raises(TypeError, "footprint:", lambda: fa.Simulator(None, p, obs, start, goal))
    raises(TypeError, "params:", lambda: fa.Simulator(fp, None, obs, start, goal))
    raises(TypeError, "obstacles:", lambda: fa.Simulator(fp, p, {}, start, goal))
    raises(TypeError, "start:", lambda: fa.Simulator(fp, p, obs, (0.0, 0.0), goal))
    raises(ValueError, "start:", lambda: fa.Simulator(fp, p, obs, (math.nan, 0.0, 0.0), goal))
