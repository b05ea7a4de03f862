"""The navigation layer in scenarios (``[navigation]``, docs/scenario-format.md) and the
simulator binding (``Simulator(navigation=...)``): a trap the reactive controller alone is
stuck in is left with the map and the planner, in both modes; the table round-trips; bad input
names its key (docs/BAD_INPUT.md, F18 and G4); on a sample of BARN worlds the planner reaches
the goal at least as often, with no collision and at least half the safe distance kept.
"""

from __future__ import annotations

import copy
import importlib.util
import json
import math
from pathlib import Path
from typing import Any

import fuzzyavoid as fa
import numpy as np
import pytest
from fuzzyavoid import bench
from fuzzyavoid.cli import main
from fuzzyavoid.scenario import NavigationSpec, Scenario, ScenarioError

JACKAL = [{"center": [0.127, 0.0], "radius": 0.25}, {"center": [-0.127, 0.0], "radius": 0.25}]

#: A U-shaped trap open towards the robot, the goal behind its back wall.
U_TRAP: dict[str, Any] = {
    "name": "u-trap",
    "robot": {"circles": JACKAL},
    "obstacles": [
        {"kind": "segment", "points": [[3.0, -1.5], [3.0, 1.5]]},
        {"kind": "segment", "points": [[1.2, 1.5], [3.0, 1.5]]},
        {"kind": "segment", "points": [[1.2, -1.5], [3.0, -1.5]]},
    ],
    "start": {"position": [0.0, 0.0], "yaw_deg": 0.0},
    "goal": {"position": [6.0, 0.0], "tolerance": 0.3},
    "run": {"max_time": 60.0},
}


def u_trap(planner: str, mode: str) -> Scenario:
    d = copy.deepcopy(U_TRAP)
    d["navigation"] = {"planner": planner}
    d["controller"] = {"mode": mode}
    return Scenario.from_dict(d)


@pytest.mark.parametrize("mode", ["default", "paper"])
def test_the_planner_leaves_a_trap_the_controller_alone_is_stuck_in(mode: str) -> None:
    alone = fa.sim.run(u_trap("none", mode))
    assert not alone.reached and not alone.collided, alone
    planned = fa.sim.run(u_trap("grid", mode))
    assert planned.reached and not planned.collided, planned
    d_s = u_trap("grid", mode).controller.safe_distance
    assert planned.min_clearance >= d_s / 2, planned.min_clearance


def test_the_table_defaults_and_round_trips() -> None:
    s = Scenario.from_dict(copy.deepcopy(U_TRAP))
    assert s.navigation == NavigationSpec()
    # no planner named: the mode's, the grid in the default mode and none in the paper's
    assert s.navigation.planner is None and s.simulator_kwargs()["navigation"] is not None
    assert s.navigation.planner_in("default") == "grid"
    assert s.navigation.planner_in("paper") == "none"
    assert s.with_mode("paper").simulator_kwargs()["navigation"] is None
    d = copy.deepcopy(U_TRAP)
    d["navigation"] = {
        "planner": "grid",
        "resolution": 0.1,
        "size": 20.0,
        "replan_period": 0.5,
        "lookahead": 1.5,
        "inflation": 0.3,
        "recovery": False,
        "squeeze": 0.6,
    }
    s = Scenario.from_dict(d)
    assert Scenario.from_toml(s.to_toml()) == s
    # the simulator gets every key of the table but the planner's name
    expected = {k: v for k, v in d["navigation"].items() if k != "planner"}
    assert s.simulator_kwargs()["navigation"] == expected


@pytest.mark.parametrize(
    ("table", "message"),
    [
        pytest.param(
            {"planner": "astar"},
            'navigation.planner: must be "none" or "grid", got "astar"',
            id="F18-planner",
        ),
        pytest.param(
            {"resolution": 0.0}, "navigation.resolution: must be >= 0.0001", id="F18-resolution"
        ),
        pytest.param({"size": -1.0}, "navigation.size: must be > 0", id="F18-size"),
        pytest.param(
            {"size": 500.0},
            "navigation.size: size / resolution must be at most 4096 cells",
            id="F18-too-many-cells",
        ),
        pytest.param({"lookahead": 0}, "navigation.lookahead: must be > 0", id="F18-lookahead"),
        pytest.param(
            {"replan_period": -1}, "navigation.replan_period: must be > 0", id="F18-period"
        ),
        pytest.param({"inflation": -0.1}, "navigation.inflation: must be >= 0", id="F18-inflation"),
        pytest.param({"foo": 1}, "navigation.foo: unknown key", id="F18-unknown-key"),
        pytest.param(
            {"planner": "grid", "size": 0.6},
            "navigation.size: the map's window (0.6 m) must hold the footprint",
            id="F18-window-smaller-than-the-footprint",
        ),
        pytest.param(
            {"recovery": 1}, "navigation.recovery: expected true or false", id="F18-recovery"
        ),
        pytest.param(
            {"squeeze": 0.4},
            "navigation.squeeze: must be within [0.5, 1], got 0.4",
            id="F18-squeeze",
        ),
    ],
)
def test_bad_navigation_keys_are_named(table: dict[str, Any], message: str) -> None:
    d = copy.deepcopy(U_TRAP)
    d["navigation"] = table
    with pytest.raises(ScenarioError) as info:
        Scenario.from_dict(d)
    assert str(info.value).startswith(message), str(info.value)


@pytest.mark.parametrize(
    ("navigation", "exc", "message"),
    [
        pytest.param({"lookahead": -1.0}, ValueError, "navigation.lookahead: must", id="G4-value"),
        pytest.param({"foo": 1.0}, ValueError, "navigation.foo: unknown key", id="G4-key"),
        pytest.param(
            {"size": "big"}, TypeError, "navigation.size: expected a real number", id="G4-type"
        ),
        pytest.param([1, 2], TypeError, "navigation: expected a dict or None", id="G4-not-dict"),
        pytest.param({"squeeze": 1.5}, ValueError, "navigation.squeeze: must", id="G4-squeeze"),
    ],
)
def test_the_binding_names_bad_navigation(navigation: Any, exc: type, message: str) -> None:
    s = u_trap("none", "default")
    kw = {**s.simulator_kwargs(), "navigation": navigation}
    with pytest.raises(exc) as info:
        fa.Simulator(
            s.footprint(), s.params(), [o.to_sim() for o in s.obstacles], s.start, s.goal, **kw
        )
    assert str(info.value).startswith(message), str(info.value)


def test_a_sample_of_barn_worlds_with_the_planner(barn_file: Path) -> None:
    # every tenth world at 1 m/s: no collision either way, the planner reaches at least as
    # many goals and keeps d_s / 2
    worlds = "0:150:10"
    alone = bench.barn(barn_file, v_max=1.0, worlds=worlds, jobs=2)
    planned = bench.barn(
        barn_file, v_max=1.0, worlds=worlds, jobs=2, set={"navigation.planner": "grid"}
    )
    assert len(alone) == len(planned) == 15
    for rows in (alone, planned):
        assert not any(r["outcome"] == "collided" for r in rows), rows
    assert all(r["min_clearance"] >= 0.05 for r in planned), planned
    reached = [sum(r["outcome"] == "reached" for r in rows) for rows in (alone, planned)]
    assert reached[1] >= reached[0], reached


def test_the_command_line_planner_overrides_the_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    f = tmp_path / "u-trap.toml"
    f.write_text(Scenario.from_dict(copy.deepcopy(U_TRAP)).to_toml(), encoding="utf-8")
    reached = {}
    for planner in ("none", "grid"):
        assert main(["run", str(f), "--json", "--planner", planner]) == 0
        reached[planner] = json.loads(capsys.readouterr().out)["reached"]
    assert reached == {"none": False, "grid": True}
    assert main(["run", str(f), "--planner", "astar"]) == 2
    assert "--planner" in capsys.readouterr().err


def test_a_waypoint_route_runs_round_trips_and_names_bad_points() -> None:
    d = copy.deepcopy(U_TRAP)
    d["obstacles"] = [{"kind": "circle", "center": [3.0, 0.0], "radius": 0.3}]
    d["goal"]["waypoints"] = [[2.0, 1.5], [4.0, -1.5]]
    d["navigation"] = {"planner": "grid"}
    s = Scenario.from_dict(d)
    assert s.waypoints == ((2.0, 1.5), (4.0, -1.5))
    assert Scenario.from_toml(s.to_toml()) == s
    sim = fa.sim.make_simulator(s)
    while sim.step() == "running":
        pass
    assert sim.outcome == "reached" and sim.waypoints_passed == 2
    # without waypoints the same scenario goes straight past the post
    plain = copy.deepcopy(d)
    del plain["goal"]["waypoints"]
    straight = fa.sim.run(Scenario.from_dict(plain))
    routed = fa.sim.run(s)
    assert routed.reached and straight.reached
    assert routed.path_length > straight.path_length + 1.0
    for points, message in [
        ([[3.0, 0.1]], "goal.waypoints[0]: inside obstacle"),
        ([[1.0, 1.0], [float("nan"), 0.0]], "goal.waypoints[1][0]: must be finite"),
        ([[1.0]], "goal.waypoints[0]"),
        ("north", "goal.waypoints: expected an array"),
    ]:
        bad = copy.deepcopy(d)
        bad["goal"]["waypoints"] = points
        with pytest.raises(ScenarioError) as info:
            Scenario.from_dict(bad)
        assert str(info.value).startswith(message), str(info.value)


def test_the_simulator_names_bad_waypoints() -> None:
    s = Scenario.from_dict(copy.deepcopy(U_TRAP))
    fp, params = s.footprint(), s.params()
    args = (fp, params, [], (0.0, 0.0, 0.0), (5.0, 0.0))
    with pytest.raises(TypeError, match="waypoints"):
        fa._core.Simulator(*args, waypoints=3)
    with pytest.raises((TypeError, ValueError), match=r"waypoints\[0\]"):
        fa._core.Simulator(*args, waypoints=[(1.0,)])
    with pytest.raises(ValueError, match="waypoints: point 0 must be finite"):
        fa._core.Simulator(*args, waypoints=[(float("inf"), 0.0)])


def test_the_navigator_alone_gives_the_simulators_commands() -> None:
    """``fuzzyavoid.Navigator`` (scan, pose, goal, time and odometry in, command out) fed what
    the simulator's robot sensed gives, cycle by cycle, the command the simulator's navigation
    layer gave: the same layer, usable without the simulator (a ROS node)."""
    s = u_trap("grid", "default")
    sim = fa.sim.make_simulator(s)
    nav = fa.Navigator(
        s.footprint(),
        s.params(),
        s.safety.safety(s.motion),
        navigation=s.navigation.simulator_arg(),
    )
    goal = s.goal
    # the simulator's full-circle lidar: beams from -pi, 2 pi / beams apart
    inc = 2.0 * math.pi / s.sensor.beams
    for _ in range(120):
        pose, t = sim.pose, sim.time
        velocity = tuple(sim.native.result()["trajectory"][-1][4:7])
        if sim.step() != "running":
            break
        cmd = nav.step(
            sim.scan(), -math.pi, inc, pose, goal, t, range_max=s.sensor.range_max,
            velocity=velocity,
        )  # fmt: skip
        want = sim.last_command
        assert (cmd.vx, cmd.vy, cmd.omega) == (want.vx, want.vy, want.omega), t
        assert nav.carrot == sim.navigation_carrot
    assert nav.state == sim.navigation_state
    assert nav.path().shape == sim.navigation_path().shape
    g = nav.grid()
    assert g["states"].dtype == np.int8 and (g["states"] == 100).any()
    nav.reset()
    assert nav.carrot is None and nav.path().shape == (0, 2)


def test_the_navigator_names_bad_input() -> None:
    s = u_trap("grid", "default")
    nav = fa.Navigator(s.footprint(), s.params())
    ranges = np.full(360, 3.0)
    inc = 2 * np.pi / 360
    with pytest.raises(ValueError, match="^pose"):
        nav.step(ranges, -np.pi, inc, (float("nan"), 0.0, 0.0), (5.0, 0.0), 0.0)
    with pytest.raises(ValueError, match="^goal"):
        nav.step(ranges, -np.pi, inc, (0.0, 0.0, 0.0), (float("inf"), 0.0), 0.0)
    with pytest.raises(TypeError, match="^time"):
        nav.step(ranges, -np.pi, inc, (0.0, 0.0, 0.0), (5.0, 0.0), "now")
    nav.step(ranges, -np.pi, inc, (0.0, 0.0, 0.0), (5.0, 0.0), 1.0)
    with pytest.raises(ValueError, match="^time"):
        nav.step(ranges, -np.pi, inc, (0.0, 0.0, 0.0), (5.0, 0.0), 0.5)
    with pytest.raises(ValueError, match="^navigation.lookahead"):
        fa.Navigator(s.footprint(), s.params(), navigation={"lookahead": -1.0})


def test_the_rules_safe_distance_is_the_controllers_own_and_bounded() -> None:
    """E16: the fuzzy rules may keep less than ``d_s`` (a squeeze), never more, and the
    parameters still give the configured one; a navigator starts with the configured one."""
    s = u_trap("grid", "default")
    d_s = s.params().safe_distance
    c = fa.Controller(s.footprint(), s.params())
    assert c.rules_safe_distance == d_s
    c.set_rules_safe_distance(0.75 * d_s)
    assert c.rules_safe_distance == 0.75 * d_s and c.params.safe_distance == d_s
    c.set_rules_safe_distance(None)
    assert c.rules_safe_distance == d_s
    for bad, message in [
        (2 * d_s, "^safe_distance: must be at most the configured d_s"),
        (float("nan"), "^safe_distance: must be finite"),
        (-0.01, "^safe_distance: must be"),
    ]:
        with pytest.raises(ValueError, match=message):
            c.set_rules_safe_distance(bad)
    with pytest.raises(TypeError):
        c.set_rules_safe_distance("near")  # type: ignore[arg-type]
    assert c.rules_safe_distance == d_s
    nav = fa.Navigator(s.footprint(), s.params(), navigation={"squeeze": 0.6})
    assert nav.rules_safe_distance == d_s


@pytest.mark.skipif(
    importlib.util.find_spec("matplotlib") is None,
    reason="matplotlib is not installed (pip install 'fuzzyavoid[plot]'); plots cannot be tested",
)
def test_the_episode_plot_shows_the_map_the_plan_and_the_carrots(tmp_path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from fuzzyavoid import plot

    s = u_trap("grid", "default")
    r = fa.sim.run(s)
    assert r.navigation is not None
    assert r.navigation["carrots"].shape == (r.cycles, 2)
    assert r.navigation["path"].ndim == 2 and r.navigation["grid"]["states"].ndim == 2
    fig, ax = plt.subplots()
    plot.plot_trajectory(ax, s, r)
    assert len(ax.get_images()) == 1  # the map
    labels = {line.get_label() for line in ax.get_lines()}
    assert {"carrot", "last plan"} <= labels
    plt.close(fig)
    out = plot.plot_run(s, r, tmp_path / "nav.png")
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    gif = plot.save_gif(s, r, tmp_path / "nav.gif", max_frames=4)
    assert gif.read_bytes()[:6] in (b"GIF89a", b"GIF87a")
    # without the navigation layer: no map drawn
    plain = fa.sim.run(u_trap("none", "default"))
    assert plain.navigation is None
    fig, ax = plt.subplots()
    plot.plot_trajectory(ax, s, plain)
    assert not ax.get_images()
    plt.close(fig)


def test_the_navigators_arms_move_with_its_controller() -> None:
    """``Navigator.set_arm_angle``: the controller's footprint and the map's costs follow; a
    footprint the map's window cannot hold is refused and nothing moves."""
    fp = fa.Footprint.with_arms(
        0.35,
        [
            fa.Arm("left", (0.0, 0.25), 0.25, 0.25, angle_deg=45.0),
            fa.Arm("right", (0.0, -0.25), 0.25, 0.25, angle_deg=45.0),
        ],
    )
    nav = fa.Navigator(fp, fa.Params(safe_distance=0.1), navigation={"size": 2.8})
    nav.set_arm_angle(0, math.radians(90.0))
    assert nav.footprint.arms[0].angle_deg == pytest.approx(90.0)
    assert nav.footprint.arms[1].angle_deg == pytest.approx(45.0)
    nav.set_arm_angle(1, -math.pi / 2)
    assert nav.footprint.arms[1].angle == pytest.approx(-math.pi / 2)
    # at 45 deg an arm reaches 0.712 m, a window of 2 (0.712 + 0.1) + 0.1 = 1.72 m holds it;
    # straight out sideways 0.75 m, which needs 1.8 m
    small = fa.Navigator(fp, fa.Params(safe_distance=0.1), navigation={"size": 1.75})
    with pytest.raises(ValueError, match=r"^navigation\.size: the map's window"):
        small.set_arm_angle(0, math.radians(90.0))
    assert small.footprint.arms[0].angle_deg == pytest.approx(45.0)
    with pytest.raises(ValueError):
        small.set_arm_angle(5, 0.0)


def _disc_ranges(center: tuple[float, float], radius: float, beams: int = 720) -> np.ndarray:
    """A full-circle scan from the origin that sees one disc and nothing else (+inf)."""
    a = -np.pi + np.arange(beams) * (2 * np.pi / beams)
    along = center[0] * np.cos(a) + center[1] * np.sin(a)
    across2 = center[0] ** 2 + center[1] ** 2 - along**2
    hit = (along > 0) & (across2 < radius**2)
    r = np.full(beams, np.inf)
    r[hit] = along[hit] - np.sqrt(radius**2 - across2[hit])
    return r


def _occupied_near(nav: fa.Navigator, center: tuple[float, float], reach: float) -> int:
    g = nav.grid()
    states, (ox, oy), res = g["states"], g["origin"], g["resolution"]
    n = 0
    for i, j in zip(*np.nonzero(states == 100), strict=True):
        # (row i is y, column j is x)
        x, y = ox + (j + 0.5) * res, oy + (i + 0.5) * res
        n += math.hypot(x - center[0], y - center[1]) <= reach
    return n


def test_the_navigators_map_leaves_out_the_movers_returns() -> None:
    """A body handed to ``Navigator.set_movers`` is kept clear of by the controller and is not
    drawn into the map; set again with none, it is (the ROS nodes hand their moving tracks)."""
    s = u_trap("grid", "default")
    person = ((2.0, 0.5), 0.3)
    ranges = _disc_ranges(*person)
    inc = 2 * np.pi / ranges.size
    args = (ranges, -np.pi, inc, (0.0, 0.0, 0.0), (5.0, 0.0))

    plain = fa.Navigator(s.footprint(), s.params())
    plain.step(*args, 0.0, range_max=4.0)
    assert _occupied_near(plain, person[0], person[1] + 0.1) > 0

    nav = fa.Navigator(s.footprint(), s.params())
    nav.set_movers([[2.0, 0.5, 0.0, -1.0, 0.3]])
    nav.step(*args, 0.0, range_max=4.0)
    assert _occupied_near(nav, person[0], person[1] + 0.1) == 0
    nav.set_movers(np.zeros((0, 5)))
    nav.step(*args, 0.1, range_max=4.0)
    assert _occupied_near(nav, person[0], person[1] + 0.1) > 0
    with pytest.raises(ValueError, match="^movers"):
        nav.set_movers([[2.0, 0.5, 0.0, -1.0, -0.3]])
