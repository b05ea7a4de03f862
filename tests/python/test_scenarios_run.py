"""Closed-loop runs of the built-in scenarios in the simulator (docs/ALGORITHM.md, "Simulator",
"Built-in scenarios").

The safety bar: no built-in scenario may end in a collision, in either mode. The paper's
conventional robot must stop in front of obstacle 2 without colliding. Whether the proposed
robot reaches each goal is asserted elsewhere; the section 4.1 outcomes are printed here
(``pytest -s``) for the record.
"""

from __future__ import annotations

import dataclasses
import math

import pytest
from fuzzyavoid.scenario import builtin_names, load_builtin
from fuzzyavoid.sim import Result, run

MODES = ("default", "paper")

#: Built-in scenarios where the faithful method (mode "paper", safety governor off) is measured
#: to collide; see docs/ALGORITHM.md. The paper never checks that a turning asymmetric
#: footprint stays clear, and its translational MF does not anticipate a moving obstacle. With
#: the safety layer on (the default, both modes) no scenario may collide; these paper-mode runs
#: without it are expected (strictly) to collide, so a change in that behaviour is noticed.
PAPER_COLLIDES = {
    "arm-asymmetric-gap": "the turning arm sweeps into the gap's edge (no rotation check)",
    "person-crossing": "the crossing person walks into a robot that only reacts to the present",
}


def _cases() -> list:
    cases = []
    for name in builtin_names():
        for mode in MODES:
            cases.append(pytest.param(name, mode, True, id=f"{name}-{mode}"))
    for name, why in PAPER_COLLIDES.items():
        mark = pytest.mark.xfail(reason=why, strict=True)
        cases.append(
            pytest.param(name, "paper", False, marks=[mark], id=f"{name}-paper-ungoverned")
        )
    return cases


PAPER_41 = [n for n in builtin_names() if n.startswith("paper-4.1-")]


def _describe(r: Result) -> str:
    x, y = r.trajectory[-1, 1], r.trajectory[-1, 2]
    return (
        f"{r.name} [{r.mode}]: {r.outcome} at t = {r.time:.1f} s, end ({x:.2f}, {y:.2f}), "
        f"min clearance {r.min_clearance:.3f} m, rotation {r.total_rotation_deg:.1f} deg"
    )


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("name", ["paper-4.2-conventional", "paper-exp-5-conventional"])
def test_conventional_robot_stops_without_collision(name: str, mode: str) -> None:
    # the reactive layer alone (the default mode's planner is tested in test_acceptance.py)
    s = load_builtin(name)
    s = dataclasses.replace(s, navigation=dataclasses.replace(s.navigation, planner="none"))
    r = run(s, mode=mode)
    print(_describe(r))
    assert not r.collided, _describe(r)
    assert not r.reached, _describe(r)
    # it stops in front of obstacle 2 (the 1.30 m gap), not somewhere else
    ob2 = next(o for o in s.obstacles if o.name == "obstacle 2")
    x_face = min(p[0] for p in ob2.vertices())
    assert r.trajectory[-1, 1] < x_face, _describe(r)
    assert r.clearance["obstacle 1"] > 0.0


@pytest.mark.parametrize("name,mode,governed", _cases())
def test_no_builtin_scenario_collides(name: str, mode: str, governed: bool) -> None:
    scenario = load_builtin(name)
    if not governed:
        scenario = dataclasses.replace(
            scenario, safety=dataclasses.replace(scenario.safety, governor=False, braking=False)
        )
    r = run(scenario, mode=mode)
    print(_describe(r))
    assert r.mode == mode
    assert not r.collided, _describe(r)
    assert r.outcome != "collided"
    assert math.isfinite(r.min_clearance) and r.min_clearance > 0.0, _describe(r)
    assert r.trajectory.shape == (r.cycles + 1, 7)


@pytest.mark.parametrize("mode", MODES)
def test_paper_41_closed_loop_outcomes(mode: str, capsys: pytest.CaptureFixture[str]) -> None:
    results = [run(load_builtin(n), mode=mode) for n in PAPER_41]
    with capsys.disabled():
        print(f"\npaper-4.1 closed loop, mode {mode}:")
        for r in results:
            print("  " + _describe(r))
    collided = [_describe(r) for r in results if r.collided]
    assert not collided, "; ".join(collided)


@pytest.mark.parametrize("name", ["paper-4.2", "dead-end"])
def test_one_result_whether_run_or_stepped(name: str) -> None:
    """``run(scenario)``, ``make_simulator(scenario).run()`` and an episode stepped to its end
    give the same :class:`Result` (the navigation layer's path, map and carrots too)."""
    import numpy as np
    from fuzzyavoid.sim import Episode, make_simulator

    s = load_builtin(name)
    whole = run(s)
    ep = make_simulator(s)
    assert isinstance(ep, Episode) and ep.name == s.name and ep.mode == s.controller.mode
    at_once = ep.run()
    stepped_ep = make_simulator(s)
    while stepped_ep.step() == "running":
        pass
    stepped = stepped_ep.result()
    for r in (at_once, stepped):
        assert isinstance(r, Result)
        assert r.to_json_dict() == whole.to_json_dict()
        assert np.array_equal(r.trajectory, whole.trajectory)
        assert (r.navigation is None) == (whole.navigation is None)
        if r.navigation is not None:
            assert np.array_equal(r.navigation["path"], whole.navigation["path"])
            assert np.array_equal(r.navigation["carrots"], whole.navigation["carrots"])
    # the native simulator's raw dict is still there
    assert ep.native.result()["outcome"] == whole.outcome
