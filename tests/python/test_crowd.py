"""Social walkers and crowds from Python (``behavior = "social"``, ``[crowd]``;
docs/scenario-format.md, docs/ALGORITHM.md "People that walk"): the scenario, the simulator's
dicts and keyword, the result's tracks, reproducibility, and the bad input of docs/BAD_INPUT.md
rows F26, F27 and G7 (the test ids carry them)."""

from __future__ import annotations

import textwrap
from pathlib import Path

import fuzzyavoid as fa
import numpy as np
import pytest
from fuzzyavoid.cli import main
from fuzzyavoid.scenario import CrowdSpec

ROOM = textwrap.dedent(
    """
    [[obstacles]]
    name = "walls"
    kind = "polyline"
    points = [[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0], [0.0, 0.0]]
    {extra}
    [robot]
    circles = [{{ radius = 0.3 }}]
    [start]
    pose = [1.0, 1.0, 45.0]
    [goal]
    position = [9.0, 9.0]
    [run]
    max_time = 15.0
    """
)

CROWD = "[crowd]\ncount = 5\narea = [0.5, 0.5, 9.5, 9.5]\nspeed = [0.5, 1.2]\n"


def room(extra: str = "") -> fa.Scenario:
    return fa.Scenario.from_toml(ROOM.format(extra=extra))


def fp() -> fa.Footprint:
    return fa.Footprint.circles([(0.0, 0.0, 0.3)])


WALKER = {
    "kind": "circle",
    "radius": 0.25,
    "waypoints": [(5.0, 1.0), (5.0, 9.0)],
    "speed": 1.0,
    "loop": True,
}
WALLS = {
    "kind": "polyline",
    "points": [(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0), (0.0, 0.0)],
}


def test_a_social_walker_from_a_scenario_and_from_a_dict():
    extra = (
        '[[obstacles]]\nname = "person"\nkind = "circle"\nradius = 0.25\n'
        "waypoints = [[5.0, 1.0], [5.0, 9.0]]\nspeed = 1.0\nloop = true\n"
        'behavior = "social"\n'
    )
    s = room(extra)
    (walls, person) = s.obstacles
    assert person.behavior == "social" and walls.behavior == "route"
    assert person.at(5.0) == person, "its place is the simulator's state"
    assert fa.Scenario.from_toml(s.to_toml()) == s
    r = fa.run(s)
    track = r.walkers["person"]
    assert track.shape == (len(r.trajectory), 2)
    assert tuple(track[0]) == (5.0, 1.0)
    assert track[:, 1].max() > 8.5, "it walked north to its waypoint"
    # the same walker as a simulator dict, stepped by hand
    sim = fa.Simulator(
        fp(), fa.Params(), [WALLS, {**WALKER, "behavior": "social"}], (1.0, 1.0, 0.8), (9.0, 9.0)
    )
    assert sim.walkers() == {"obstacle 2": (5.0, 1.0)}
    for _ in range(20):
        sim.step()
    x, y = sim.walkers()["obstacle 2"]
    assert y > 2.0 and abs(x - 5.0) < 1.0
    # a route walker is not a social one
    route = fa.Simulator(fp(), fa.Params(), [WALLS, WALKER], (1.0, 1.0, 0.8), (9.0, 9.0))
    assert route.walkers() == {}


def test_a_crowd_is_the_same_for_a_seed_and_another_for_another():
    s = room(CROWD)
    assert s.crowd == CrowdSpec(count=5, area=(0.5, 0.5, 9.5, 9.5), speed=(0.5, 1.2))
    assert (s.crowd.radius, s.crowd.seed, s.crowd.waypoints, s.crowd.loop) == (0.25, 0, 4, True)
    walkers = s.crowd_walkers()
    assert [o.name for o in walkers] == [f"crowd {k}" for k in range(1, 6)]
    assert all(o.behavior == "social" and o.loop and len(o.waypoints) == 4 for o in walkers)
    assert all(0.5 <= o.speed <= 1.2 for o in walkers)
    assert fa.Scenario.from_toml(s.to_toml()) == s
    a, b = fa.run(s), fa.run(s)
    assert np.array_equal(a.trajectory, b.trajectory)
    assert set(a.walkers) == {o.name for o in walkers}
    for name in a.walkers:
        assert np.array_equal(a.walkers[name], b.walkers[name])
    other = room(CROWD + "seed = 1\n")
    assert other.crowd_walkers() != walkers
    c = fa.run(other)
    assert not np.array_equal(c.walkers["crowd 1"], a.walkers["crowd 1"])
    # the simulator's crowd keyword spawns the same crowd
    sim = fa.Simulator(
        fp(),
        fa.Params(),
        [WALLS],
        s.start,
        s.goal,
        max_time=15.0,
        crowd={"count": 5, "area": (0.5, 0.5, 9.5, 9.5), "speed": (0.5, 1.2)},
        navigation=s.navigation.simulator_arg(),
        predict=s.controller.predicts,
    )
    d = sim.run()
    assert np.array_equal(np.asarray(d["trajectory"]), a.trajectory)
    assert {n: tuple(np.asarray(v)[0]) for n, v in d["walkers"].items()} == {
        o.name: o.center for o in walkers
    }


def test_the_pictures_draw_the_walkers_where_they_were():
    from fuzzyavoid.plot import moving_obstacles, placed

    s = room(CROWD)
    r = fa.run(s)
    movers = moving_obstacles(s, r)
    assert [o.name for o, _ in movers] == [f"crowd {k}" for k in range(1, 6)]
    o, track = movers[0]
    assert track is not None and len(track) == len(r.trajectory)
    last = placed(o, track, len(track) - 1, r.time)
    assert last.center == tuple(track[-1])
    assert last.center != o.center


BAD_CROWDS = [
    ("F27-count-missing", "[crowd]\narea = [0, 0, 9, 9]\nspeed = [1, 1]\n", "crowd.count: missing"),
    (
        "F27-count-0",
        "[crowd]\ncount = 0\narea = [0, 0, 9, 9]\nspeed = [1, 1]\n",
        "crowd.count: must be in 1..10000, got 0",
    ),
    (
        "F27-count-negative",
        "[crowd]\ncount = -4\narea = [0, 0, 9, 9]\nspeed = [1, 1]\n",
        "crowd.count: must be in 1..10000, got -4",
    ),
    (
        "F27-area-reversed",
        "[crowd]\ncount = 2\narea = [5, 5, 1, 9]\nspeed = [1, 1]\n",
        "crowd.area: must be [xmin, ymin, xmax, ymax] with xmin < xmax and ymin < ymax, "
        "got [5, 5, 1, 9]",
    ),
    (
        "F27-speed-negative",
        "[crowd]\ncount = 2\narea = [0, 0, 9, 9]\nspeed = [-0.5, 1]\n",
        "crowd.speed: must be [lo, hi] with 0 < lo <= hi, got [-0.5, 1]",
    ),
    (
        "F27-speed-reversed",
        "[crowd]\ncount = 2\narea = [0, 0, 9, 9]\nspeed = [1.2, 0.5]\n",
        "crowd.speed: must be [lo, hi] with 0 < lo <= hi, got [1.2, 0.5]",
    ),
    (
        "F27-radius",
        "[crowd]\ncount = 2\narea = [0, 0, 9, 9]\nspeed = [1, 1]\nradius = 0\n",
        "crowd.radius: must be finite and > 0, got 0",
    ),
    (
        "F27-waypoints",
        "[crowd]\ncount = 2\narea = [0, 0, 9, 9]\nspeed = [1, 1]\nwaypoints = 1\n",
        "crowd.waypoints: must be >= 2 (a route has at least 2 points), got 1",
    ),
    (
        "F27-too-many",
        "[crowd]\ncount = 500\narea = [0.5, 0.5, 9.5, 9.5]\nspeed = [1, 1]\n",
        "crowd.count: 500 walkers of radius 0.25 m need 392.7 m^2",
    ),
    (
        "F27-no-place",
        "[crowd]\ncount = 1\narea = [8.6, 8.6, 9.4, 9.4]\nspeed = [1, 1]\nradius = 0.1\n",
        "crowd.count: found no start point for walker 1 of 1 in 1000 draws",
    ),
    (
        "F27-unknown",
        "[crowd]\ncount = 2\narea = [0, 0, 9, 9]\nspeed = [1, 1]\nsize = 1\n",
        "crowd.size: unknown key; allowed keys: area, count, loop, radius, seed, speed, waypoints",
    ),
    (
        "F26-behavior",
        '[[obstacles]]\nkind = "circle"\nradius = 0.25\nwaypoints = [[3, 3], [5, 5]]\n'
        'speed = 1\nbehavior = "crowd"\n',
        'obstacles[1].behavior: must be "route" or "social", got "crowd"',
    ),
    (
        "F26-behavior-without-waypoints",
        '[[obstacles]]\nkind = "circle"\ncenter = [3, 3]\nradius = 0.25\nbehavior = "social"\n',
        "obstacles[1].behavior: only with waypoints",
    ),
    (
        "F26-start-in-a-wall",
        '[[obstacles]]\nkind = "circle"\nradius = 0.25\nwaypoints = [[0.1, 5], [5, 5]]\n'
        'speed = 1\nbehavior = "social"\n',
        "obstacles[1].waypoints: a social walker must start clear of the static obstacles",
    ),
    (
        "F26-negative-speed",
        '[[obstacles]]\nkind = "circle"\nradius = 0.25\nwaypoints = [[3, 3], [5, 5]]\n'
        'speed = -1\nbehavior = "social"\n',
        "obstacles[1].speed: must be finite and > 0, got -1",
    ),
    (
        "F26-one-waypoint",
        '[[obstacles]]\nkind = "circle"\nradius = 0.25\nwaypoints = [[3, 3]]\n'
        'speed = 1\nbehavior = "social"\n',
        "obstacles[1].waypoints: needs at least 2 points, got 1",
    ),
]


@pytest.mark.parametrize(
    "extra, message", [c[1:] for c in BAD_CROWDS], ids=[c[0] for c in BAD_CROWDS]
)
def test_bad_crowds_and_social_walkers_are_named(extra: str, message: str):
    with pytest.raises(fa.ScenarioError) as e:
        room(extra)
    assert str(e.value).startswith(message)
    assert "\n" not in str(e.value)


def test_a_bad_crowd_file_exits_2_with_one_line(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
):
    (tmp_path / "crowd.toml").write_text(ROOM.format(extra=BAD_CROWDS[1][1]))
    monkeypatch.chdir(tmp_path)
    assert main(["run", "crowd.toml"]) == 2
    assert capsys.readouterr().err == (
        "error: crowd.toml: crowd.count: must be in 1..10000, got 0\n"
    )


BAD_SIMULATOR = [
    ("G7-not-a-dict", {"crowd": 3}, TypeError, r"crowd: expected a dict or None"),
    (
        "G7-missing",
        {"crowd": {"count": 2, "area": (0, 0, 9, 9)}},
        ValueError,
        r"crowd.speed: missing",
    ),
    (
        "G7-unknown",
        {"crowd": {"count": 2, "area": (0, 0, 9, 9), "speed": (1, 1), "foo": 1}},
        ValueError,
        r"crowd.foo: unknown key; allowed keys: area, count, loop, radius, seed, speed, waypoints",
    ),
    (
        "G7-area-type",
        {"crowd": {"count": 2, "area": "room", "speed": (1, 1)}},
        TypeError,
        r"crowd.area: expected \(xmin, ymin, xmax, ymax\) numbers",
    ),
    (
        "G7-speed",
        {"crowd": {"count": 2, "area": (0, 0, 9, 9), "speed": (-1, 1)}},
        ValueError,
        r"crowd.speed: must be \[lo, hi\] with 0 < lo <= hi, got \[-1, 1\]",
    ),
    (
        "G7-count",
        {"crowd": {"count": 0, "area": (0, 0, 9, 9), "speed": (1, 1)}},
        ValueError,
        r"crowd.count: must be in 1..10000, got 0",
    ),
    (
        "G7-no-place",
        {"crowd": {"count": 1, "area": (8.6, 8.6, 9.4, 9.4), "speed": (1, 1), "radius": 0.1}},
        ValueError,
        r"crowd.count: found no start point",
    ),
    (
        "G7-behavior",
        {"obstacles": [{**WALKER, "behavior": "x"}]},
        ValueError,
        r'obstacles\[0\].behavior: must be "route" or "social", got "x"',
    ),
    (
        "G7-behavior-without-waypoints",
        {"obstacles": [{"kind": "circle", "center": (3, 3), "radius": 0.2, "behavior": "social"}]},
        ValueError,
        r"obstacles\[0\].behavior: only with waypoints",
    ),
]


@pytest.mark.parametrize(
    "kwargs, error, message", [c[1:] for c in BAD_SIMULATOR], ids=[c[0] for c in BAD_SIMULATOR]
)
def test_bad_simulator_crowds_and_behaviors_are_named(kwargs, error, message):
    obstacles = kwargs.pop("obstacles", [WALLS])
    with pytest.raises(error, match=message):
        fa.Simulator(fp(), fa.Params(), obstacles, (1.0, 1.0, 0.8), (9.0, 9.0), **kwargs)


def test_make_simulator_names_the_scenario_key():
    import dataclasses

    from fuzzyavoid.sim import make_simulator

    s = room(CROWD)
    bad = dataclasses.replace(s, crowd=dataclasses.replace(s.crowd, count=0))
    with pytest.raises(fa.ScenarioError) as e:
        make_simulator(bad)
    assert e.value.key == "crowd.count"
