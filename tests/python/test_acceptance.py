"""The default mode on the paper's scenarios and ours (issue: simulator and default mode).

Each test runs a built-in scenario in the simulator and checks the outcome the project
promises; docs/ALGORITHM.md records the numbers of both modes.
"""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys

import numpy as np
import pytest
from fuzzyavoid.scenario import load_builtin
from fuzzyavoid.sim import Result, run


def _run(name: str, mode: str = "default", planner: str | None = None) -> Result:
    """Run built-in ``name``; ``planner`` overrides the mode's navigation planner."""
    s = load_builtin(name)
    if planner is not None:
        s = dataclasses.replace(s, navigation=dataclasses.replace(s.navigation, planner=planner))
    return run(s, mode=mode)


@pytest.mark.parametrize("planner", ["none", "grid"])
@pytest.mark.parametrize("name", ["paper-4.2", "paper-exp-5"])
def test_paper_corridors_in_the_default_mode(name: str, planner: str) -> None:
    sc = load_builtin(name)
    r = _run(name, planner=planner)
    assert r.reached and not r.collided, r.outcome
    assert r.min_clearance >= 0.15
    assert r.time < (60.0 if planner == "none" else 30.0)
    # no unnecessary rotation: the 1.90 m gap at obstacle 1 is passed without turning (with
    # the planner the robot turns only as its path bends round obstacle 1)
    ob1 = next(o for o in sc.obstacles if o.name == "obstacle 1")
    x_past = max(p[0] for p in ob1.vertices())
    before = r.trajectory[r.trajectory[:, 1] <= x_past]
    assert len(before) > 10
    assert np.degrees(np.abs(before[:, 3])).max() < (5.0 if planner == "none" else 15.0)


def test_cli_json_paper_42() -> None:
    out = subprocess.run(
        [sys.executable, "-m", "fuzzyavoid", "run", "paper-4.2", "--json"],
        capture_output=True,
        text=True,
        check=True,
    )
    d = json.loads(out.stdout)
    assert d["reached"] and not d["collided"]
    assert d["min_clearance"] >= 0.15 and d["time"] < 60.0


@pytest.mark.parametrize("name", ["paper-4.2-conventional", "paper-exp-5-conventional"])
def test_conventional_stops_before_obstacle_2(name: str) -> None:
    # the reactive layer alone stops in front of the 1.30 m gap it cannot pass
    r = _run(name, planner="none")
    assert not r.reached and not r.collided
    # the navigation layer (costs exact for a robot that does not turn) never routes it
    # through the gap: it goes round the outside of the corridor's walls, or runs out of time
    r = _run(name)
    assert not r.collided, r.outcome
    if r.reached:
        assert np.abs(r.trajectory[:, 2]).max() > 1.2, "round the walls"


PASS = ["A2", "A4", "A7", "B2"]
DETOUR = ["A1", "A3", "A5", "A6", "B1"]


def _lateral_at_posts(r: Result) -> float:
    """|y| where the trajectory crosses the posts' line x = 1.5."""
    tr = r.trajectory
    i = int(np.argmax(tr[:, 1] >= 1.5))
    assert tr[i, 1] >= 1.5, "never reached the posts' line"
    return abs(tr[i, 2])


@pytest.mark.parametrize("case", PASS + DETOUR)
def test_paper_41_closed_loop(case: str) -> None:
    name = f"paper-4.1-{case}"
    sc = load_builtin(name)
    r = run(sc, mode="default")
    assert r.reached and not r.collided, r.outcome
    post_y = min(abs(o.center[1]) for o in sc.obstacles)  # centre of the posts
    y = _lateral_at_posts(r)
    if case in PASS:
        assert y < post_y - 0.40, f"{name}: expected to pass between, crossed at |y| = {y:.2f}"
    else:
        assert y > post_y + 0.40, f"{name}: expected to go around, crossed at |y| = {y:.2f}"


def test_wide_gaps_need_almost_no_rotation() -> None:
    r = _run("wide-gaps", planner="none")
    assert r.reached and not r.collided
    assert r.total_rotation_deg < 20.0
    # with the planner the robot also turns as the path bends (measured: 42 deg), and arrives
    # sooner
    g = _run("wide-gaps")
    assert g.reached and not g.collided and g.time < r.time
    assert g.total_rotation_deg < 60.0


@pytest.mark.parametrize(
    "name", ["doorway-offset", "arm-asymmetric-gap", "slalom", "person-crossing"]
)
def test_our_scenarios_reach_the_goal(name: str) -> None:
    r = _run(name)
    assert r.reached and not r.collided, r.outcome


def test_arm_asymmetric_gap_turns_about_72_degrees() -> None:
    r = _run("arm-asymmetric-gap")
    assert 55.0 < r.max_abs_yaw_deg < 95.0


def test_dead_end_stops_without_collision() -> None:
    # the reactive layer alone is trapped in the dead end; the navigation layer leaves it
    r = _run("dead-end", planner="none")
    assert r.outcome == "stuck" and not r.collided
    g = _run("dead-end")
    assert g.reached and not g.collided, g.outcome
