"""``fuzzyavoid bench people``: the people families, their scenarios and the table."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from fuzzyavoid._way_out import way_out
from fuzzyavoid.people import (
    FAMILIES,
    FOOTPRINTS,
    OVERTAKER_START,
    V_MAX,
    people_scenario_dict,
    run_episode,
    run_people,
    table,
)
from fuzzyavoid.scenario import Scenario


def test_every_family_and_footprint_is_a_valid_scenario_drawn_from_its_seed() -> None:
    for family in FAMILIES:
        for fp in FOOTPRINTS:
            a = people_scenario_dict(family, fp, 3)
            Scenario.from_dict(a)
            assert a == people_scenario_dict(family, fp, 3)
            assert a["controller"]["predict"] is False
            assert people_scenario_dict(family, fp, 3, predict=True)["controller"]["predict"]
            assert a != people_scenario_dict(family, fp, 4), f"{family}: seeds 3 and 4 agree"


def test_a_crossing_person_arrives_about_when_the_robot_does() -> None:
    for speed in (0.5, 1.0, 1.5):
        for side, sign in (("left", 1.0), ("right", -1.0)):
            d = people_scenario_dict(f"crossing-{speed}-{side}", "jackal", 0)
            (p,) = [o for o in d["obstacles"] if o["name"] == "person"]
            assert p["center"][0] == 4.0 and p["center"][1] * sign > 0
            arrival = abs(p["center"][1] / p["velocity"][1])
            assert 4.0 <= arrival <= 6.0


def test_rows_and_table() -> None:
    rows = list(run_people([0], families=("crossing-0.5-left",), footprints=("jackal",)))
    assert [(r["predict"], r["seed"]) for r in rows] == [(False, 0), (True, 0)]
    for r in rows:
        assert r["outcome"] in ("reached", "collided", "stuck", "timeout")
        assert (r["hit"] is None) == (r["outcome"] != "collided")
        assert r["way_out"] is None  # not asked for
    t = table(rows)
    assert "crossing-0.5-left | jackal" in t and "(n 1)" in t


def test_the_overtaking_person_is_still_behind_when_the_robot_is_up_to_speed() -> None:
    # the robot accelerating at a_max from rest along its way reaches v_max before the
    # person, walking at 1.5 m/s from their start, comes within 1 m of its centre
    for family in ("overtaken", "overtaken-social"):
        d = people_scenario_dict(family, "arm", 3)
        (p,) = [o for o in d["obstacles"] if o["name"] == "person"]
        start = p["waypoints"][0][0] if "waypoints" in p else p["center"][0]
        assert start == OVERTAKER_START
        a_max = Scenario.from_dict(d).motion.a_max
        t = V_MAX / a_max
        robot, person = 0.5 * a_max * t * t, start + 1.5 * t
        assert robot - person > 1.0, (family, robot, person)


def test_social_families_walk_social_people() -> None:
    for family in ("head-on-social", "overtaken-social"):
        (p,) = [o for o in people_scenario_dict(family, "arm", 0)["obstacles"] if "behavior" in o]
        assert p["behavior"] == "social" and len(p["waypoints"]) == 2
    crowd = people_scenario_dict("crowd-10", "jackal", 5)
    assert crowd["crowd"]["count"] == 10 and crowd["crowd"]["seed"] == 5
    assert len(Scenario.from_dict(crowd).crowd_walkers()) == 10


def test_unknown_names_are_errors() -> None:
    with pytest.raises(ValueError, match="family: unknown"):
        people_scenario_dict("nope", "arm", 0)
    with pytest.raises(ValueError, match="footprint: unknown"):
        people_scenario_dict("head-on", "tricycle", 0)


def test_cli_writes_rows_and_exits_2_on_bad_input(tmp_path: Path) -> None:
    out = tmp_path / "p.jsonl"
    cmd = [sys.executable, "-m", "fuzzyavoid", "bench", "people", "--seeds", "1"]
    r = subprocess.run(
        [*cmd, "--families", "overtaken", "--footprints", "arm", "--jobs", "1", "--out", str(out)],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    rows = [json.loads(line) for line in out.read_text().splitlines()]
    assert len(rows) == 2 and {r["family"] for r in rows} == {"overtaken"}
    # the person comes from 4.5 m behind: with prediction the arm robot, under way by then,
    # lets them by (from 1.5 m behind they touched it at rest 0.6 s after the start)
    (on,) = [r for r in rows if r["predict"]]
    assert on["outcome"] == "reached" and on["hit"] is None, on
    assert "| overtaken | arm |" in r.stderr
    for bad, msg in (
        (["--families", "nope"], "family: unknown"),
        (["--footprints", "tricycle"], "footprint: unknown"),
        (["--seeds", "3..1"], "seeds"),
        (["--jobs", "0"], "--jobs"),
    ):
        r = subprocess.run([*cmd, *bad], capture_output=True, text=True)
        assert r.returncode == 2 and msg in r.stderr, (bad, r.stderr)
        assert len(r.stderr.strip().splitlines()) == 1


JACKAL = np.array([[0.127, 0.0, 0.25], [-0.127, 0.0, 0.25]])


def test_a_way_out_is_a_manoeuvre_that_keeps_off_the_person_and_the_walls() -> None:
    at_rest = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    no_walls = np.zeros((0, 4))
    # a person walking straight at the robot from 5 m at 1 m/s: a step aside will do
    far = {"center": [5.0, 0.0], "velocity": [-1.0, 0.0], "radius": 0.3}
    assert way_out(at_rest, JACKAL, far, no_walls, 0.5, 1.0)
    # ... and between walls 0.6 m either side (the robot is 0.5 m wide, the person 0.6 m), by
    # backing away as fast as the person walks; not from a person faster than v_max
    walls = np.array([[-20.0, 0.6, 20.0, 0.6], [-20.0, -0.6, 20.0, -0.6]])
    assert way_out(at_rest, JACKAL, far, walls, 0.5, 1.0)
    fast = {**far, "velocity": [-1.5, 0.0]}
    assert not way_out(at_rest, JACKAL, fast, walls, 0.5, 1.0)
    # nor from 1 m at 1.5 m/s in the open: 0.27 s to the contact
    near = {"center": [1.0, 0.0], "velocity": [-1.5, 0.0], "radius": 0.3}
    assert not way_out(at_rest, JACKAL, near, no_walls, 0.5, 1.0)
    # a person passing 2 m to the side: standing still is a way out
    wide = {"center": [5.0, 2.0], "velocity": [-1.0, 0.0], "radius": 0.3}
    assert way_out(at_rest, JACKAL, wide, no_walls, 0.5, 1.0)


def test_an_arm_robot_too_wide_to_let_a_walker_by_has_a_way_out_by_turning() -> None:
    # the arm robot (1.35 m wide) in a 2.5 m corridor, a person 4 m ahead on its line walking
    # at it at 1 m/s, v_max 0.5 m/s (it cannot back away for ever): with the heading held no
    # step aside fits beside the person; turned by a quarter, its arms along the corridor, it
    # does (0.78 m across)
    d = people_scenario_dict("head-on", "arm", 0)
    arm = np.asarray(Scenario.from_dict(d, source="t").footprint().circle_array())
    at_rest = np.zeros(7)
    walls = np.array([[-20.0, 1.25, 20.0, 1.25], [-20.0, -1.25, 20.0, -1.25]])
    ahead = {"center": [4.0, 0.0], "velocity": [-1.0, 0.0], "radius": 0.3}
    turning = (math.radians(60.0), math.radians(60.0))
    assert not way_out(at_rest, arm, ahead, walls, 0.5, 0.5)
    assert way_out(at_rest, arm, ahead, walls, 0.5, 0.5, turning=turning)
    # from 1.5 m the quarter turn (2.5 s at 60 deg/s^2 and 60 deg/s) comes too late
    near = {**ahead, "center": [1.5, 0.0]}
    assert not way_out(at_rest, arm, near, walls, 0.5, 0.5, turning=turning)


def test_failures_are_checked_for_a_way_out_from_the_persons_first_sight() -> None:
    # the arm robot (1.35 m wide) can let a blind walker by in the 2.5 m corridor only by
    # turning its arms along it; where it failed (seed 3: its track moved a cycle too late for
    # the turn), a manoeuvre from first sight would have done it; the Jackal-like robot
    # without prediction is walked into head-on, but a step aside from first sight would have
    # kept it clear; a social walker is not checked
    arm = run_episode(("head-on", "arm", 3, True, True))
    assert arm["outcome"] == "collided" and arm["way_out"] is True
    jackal = run_episode(("head-on", "jackal", 0, False, True))
    assert jackal["outcome"] == "collided" and jackal["way_out"] is True
    social = run_episode(("head-on-social", "arm", 0, True, True))
    assert social["way_out"] is None
