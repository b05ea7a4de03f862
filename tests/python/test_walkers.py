"""Obstacles that walk a route (``[[obstacles]]`` circle with ``waypoints``, ``speed``,
``loop``; docs/scenario-format.md): parsing, positions, the simulator, bad input."""

from __future__ import annotations

import math
import textwrap

import fuzzyavoid as fa
import pytest

BASE = textwrap.dedent(
    """
    [start]
    pose = [0.0, 0.0, 0.0]
    [goal]
    position = [6.0, 0.0]
    [run]
    max_time = 30.0
    """
)


def scenario(obstacle: str) -> fa.Scenario:
    return fa.Scenario.from_toml(f"obstacles = [{{ {obstacle} }}]\n" + BASE)


def test_a_walker_goes_along_its_route_in_the_scenario_and_the_simulator():
    s = scenario(
        'kind = "circle", radius = 0.3, waypoints = [[3.0, 3.0], [3.0, -3.0]], speed = 0.5, '
        "loop = true"
    )
    (o,) = s.obstacles
    assert o.moving and o.loop and o.speed == 0.5 and o.center == (3.0, 3.0)
    assert o.waypoints == ((3.0, 3.0), (3.0, -3.0))
    # 6 m out and 6 m back at 0.5 m/s: a lap of 24 s
    assert o.at(6.0).center == pytest.approx((3.0, 0.0))
    assert o.at(18.0).center == pytest.approx((3.0, 0.0))
    assert o.at(24.0 + 2.0).center == pytest.approx((3.0, 2.0))
    # the file round-trips, and the simulator runs it to an end
    back = fa.Scenario.from_dict(s.to_dict())
    assert back.obstacles == s.obstacles
    r = fa.run(s)
    assert r.outcome in {"reached", "collided", "stuck", "timeout"}
    # without loop it stays at the last waypoint
    stay = scenario(
        'kind = "circle", radius = 0.3, waypoints = [[3.0, 3.0], [3.0, 2.0]], speed = 0.5'
    ).obstacles[0]
    assert stay.at(100.0).center == pytest.approx((3.0, 2.0))


@pytest.mark.parametrize(
    "obstacle, message",
    [
        (
            'kind = "circle", radius = 0.3, waypoints = [[3.0, 3.0]], speed = 0.5',
            "obstacles[0].waypoints: needs at least 2 points, got 1",
        ),
        (
            'kind = "circle", radius = 0.3, waypoints = [[3.0, 3.0], [3.0, 1.0]], speed = -1.0',
            "obstacles[0].speed: must be finite and > 0, got -1",
        ),
        (
            'kind = "circle", radius = 0.3, waypoints = [[3.0, 3.0], [3.0, 1.0]]',
            "obstacles[0].speed: missing",
        ),
        (
            'kind = "circle", center = [3.0, 3.0], radius = 0.3, '
            "waypoints = [[3.0, 3.0], [3.0, 1.0]], speed = 1.0",
            "obstacles[0].center: a walker starts at its first waypoint",
        ),
        (
            'kind = "circle", radius = 0.3, velocity = [1.0, 0.0], '
            "waypoints = [[3.0, 3.0], [3.0, 1.0]], speed = 1.0",
            "obstacles[0].velocity: give velocity or waypoints, not both",
        ),
        (
            'kind = "circle", center = [3.0, 3.0], radius = 0.3, speed = 1.0',
            "obstacles[0].speed: only with waypoints",
        ),
        (
            'kind = "circle", radius = 0.3, waypoints = [[3.0, 3.0], [3.0, 3.0]], speed = 1.0',
            "obstacles[0].waypoints: points 0 and 1 coincide",
        ),
        (
            'kind = "box", center = [3.0, 3.0], size = [1.0, 1.0], '
            "waypoints = [[3.0, 3.0], [3.0, 1.0]]",
            "obstacles[0].waypoints: unknown key",
        ),
    ],
)
def test_bad_routes_are_named(obstacle: str, message: str):
    with pytest.raises(fa.ScenarioError) as e:
        scenario(obstacle)
    assert message in str(e.value)


def test_the_simulator_takes_a_walker_dict_and_names_its_errors():
    fp = fa.Footprint.with_arms(0.3, [])
    walker = {"kind": "circle", "radius": 0.3, "waypoints": [(3.0, 2.0), (3.0, -2.0)]}
    ok = fa.Simulator(fp, fa.Params(), [{**walker, "speed": 1.0}], (0.0, 0.0, 0.0), (6.0, 0.0))
    assert ok.step() == "running"
    with pytest.raises(ValueError, match=r"obstacles\[0\].speed: must be finite and > 0"):
        fa.Simulator(fp, fa.Params(), [{**walker, "speed": 0.0}], (0, 0, 0), (6.0, 0.0))
    with pytest.raises(ValueError, match=r"obstacles\[0\].speed: missing"):
        fa.Simulator(fp, fa.Params(), [walker], (0, 0, 0), (6.0, 0.0))
    with pytest.raises(TypeError, match=r"obstacles\[0\].loop"):
        fa.Simulator(fp, fa.Params(), [{**walker, "speed": 1.0, "loop": "yes"}], (0, 0, 0), (6, 0))
    assert math.isclose(fa._core.route_position([(0, 0), (2, 0)], 1.0, True, 5.0)[0], 1.0)
