"""Stress: seeded random corridors (fuzzyavoid.randomized) and adversarial worlds.

- 50 random scenarios (base seed 2) in the default mode, mode "paper" and the conventional
  baseline (one circle r = 0.70 m, rotation off): the default mode and the baseline must never
  collide, every episode must end (reached, stuck or timeout). Paper-mode collisions are a
  measured property of the faithful method (it does not check that a turning footprint stays
  clear): they are counted and printed, not hidden, and not failed on.
- Adversarial worlds (boxed in, goal unreachable, goal behind a wall, goal inside a closed
  room): every episode ends by max_time at the latest, without a collision.

The full report over 500 scenarios is ``python scripts/stress_report.py --count 500 --seed 1``.
"""

from __future__ import annotations

import dataclasses
import math
from concurrent.futures import ThreadPoolExecutor

import pytest
from fuzzyavoid.randomized import (
    CONVENTIONAL_RADIUS,
    GOAL_CLEARANCE,
    START_CLEARANCE,
    conventional,
    random_dict,
    random_scenario,
    scenario_seed,
)
from fuzzyavoid.scenario import Scenario
from fuzzyavoid.sim import Result, run

BASE_SEED = 2
COUNT = 50
SEEDS = [scenario_seed(BASE_SEED, i) for i in range(COUNT)]
ENDED = ("reached", "stuck", "timeout", "unreachable")


def describe(seed: int, config: str, r: Result) -> str:
    x, y = r.trajectory[-1, 1], r.trajectory[-1, 2]
    return (
        f"seed {seed} [{config}]: {r.outcome} at t = {r.time:.1f} s, end ({x:.2f}, {y:.2f}), "
        f"min clearance {r.min_clearance:.3f} m, rotation {r.total_rotation_deg:.0f} deg"
    )


def test_generator_is_deterministic_and_valid() -> None:
    for seed in SEEDS[:10]:
        assert random_dict(seed) == random_dict(seed)
        s = random_scenario(seed)
        assert s == Scenario.from_toml(s.to_toml())
        x, y, yaw = s.start
        c, si = math.cos(yaw), math.sin(yaw)
        circles = [tuple(row) for row in s.footprint().circle_array()]
        circles.append((0.0, 0.0, CONVENTIONAL_RADIUS))
        for o in s.obstacles:
            assert o.distance(s.goal) >= GOAL_CLEARANCE
            for cx, cy, r in circles:
                d = o.distance((x + c * cx - si * cy, y + si * cx + c * cy)) - r
                assert d >= START_CLEARANCE, (seed, o.name)
        conv = conventional(s)
        assert conv.footprint().circle_array().tolist() == [[0.0, 0.0, CONVENTIONAL_RADIUS]]
        assert not conv.controller.rotation and conv.obstacles == s.obstacles
    # asymmetric arm poses occur
    arms = [random_scenario(seed).robot.arms for seed in SEEDS]
    assert any(abs(a[0].angle - a[1].angle) > math.radians(30) for a in arms)


def _episode(job: tuple[int, str]) -> tuple[int, str, Result]:
    seed, config = job
    s = random_scenario(seed)
    if config == "conventional":
        return seed, config, run(conventional(s))
    return seed, config, run(s, mode=config)


@pytest.fixture(scope="module")
def results() -> dict[str, list[tuple[int, Result]]]:
    jobs = [(seed, c) for seed in SEEDS for c in ("default", "paper", "conventional")]
    out: dict[str, list[tuple[int, Result]]] = {"default": [], "paper": [], "conventional": []}
    with ThreadPoolExecutor(max_workers=2) as pool:  # Simulator.run releases the GIL
        for seed, config, r in pool.map(_episode, jobs):
            out[config].append((seed, r))
    return out


@pytest.mark.parametrize("config", ["default", "conventional"])
def test_no_collision_and_every_episode_ends(
    results: dict[str, list[tuple[int, Result]]], config: str
) -> None:
    collided = [describe(seed, config, r) for seed, r in results[config] if r.collided]
    assert collided == [], "\n".join(collided)
    for seed, r in results[config]:
        assert r.outcome in ENDED, describe(seed, config, r)
        assert r.time <= 60.0 + 1e-9 and r.min_clearance > 0.0, describe(seed, config, r)


def test_paper_mode_collisions_are_recorded(
    results: dict[str, list[tuple[int, Result]]], capsys: pytest.CaptureFixture[str]
) -> None:
    paper = results["paper"]
    collided = [(seed, r) for seed, r in paper if r.collided]
    for seed, r in paper:
        assert r.outcome in ENDED + ("collided",), describe(seed, "paper", r)
    with capsys.disabled():
        print(f"\nrandom corridors, {COUNT} seeds from {SEEDS[0]}:")
        for config, rs in results.items():
            n = {o: sum(r.outcome == o for _, r in rs) for o in ENDED + ("collided",)}
            print(f"  {config:<12s} " + ", ".join(f"{k} {v}" for k, v in n.items()))
        reached = {c: {seed for seed, r in rs if r.reached} for c, rs in results.items()}
        behind = sorted(reached["conventional"] - reached["default"])
        print(f"  default not reached where the conventional baseline reached: {behind or 'none'}")
        print(f"  paper-mode collisions (a measured fact of the faithful method): {len(collided)}")
        for seed, r in collided:
            print("    " + describe(seed, "paper", r))


# ---- adversarial worlds: every episode ends by max_time, none collides


def _world(
    obstacles: list[dict],
    start: list[float],
    goal: list[float],
    max_time: float = 40.0,
    **robot: object,
) -> Scenario:
    d: dict = {
        "name": "adversarial",
        "obstacles": obstacles,
        "start": {"pose": start},
        "goal": {"position": goal},
        "run": {"max_time": max_time},
    }
    if robot:
        d["robot"] = robot
    return Scenario.from_dict(d)


def _seg(name: str, a: tuple, b: tuple) -> dict:
    return {"name": name, "kind": "segment", "points": [list(a), list(b)]}


def _room(half: float, name: str = "room") -> list[dict]:
    h = half
    return [
        {"name": name, "kind": "polyline", "points": [[-h, -h], [h, -h], [h, h], [-h, h], [-h, -h]]}
    ]


ADVERSARIAL = {
    # a closed square room 2.4 m wide around the robot, goal outside
    "boxed-in": _world(_room(1.2), [0.0, 0.0, 0.0], [5.0, 0.0]),
    # the room is barely larger than the robot: it cannot even turn freely
    "boxed-in-tight": _world(_room(0.95), [0.0, 0.0, 30.0], [5.0, 3.0]),
    # goal inside a closed box-shaped room the robot starts outside of
    "goal-unreachable": _world(_room(1.0, "vault"), [-4.0, 0.0, 0.0], [0.0, 0.0]),
    # a long wall straight across the corridor, goal right behind it
    "goal-behind-a-wall": _world(
        [
            _seg("left wall", (-2, 1.5), (8, 1.5)),
            _seg("right wall", (-2, -1.5), (8, -1.5)),
            _seg("blocking wall", (3.0, -1.5), (3.0, 1.5)),
        ],
        [0.0, 0.0, 0.0],
        [4.0, 0.0],
    ),
    # a dead end: corridor closed at the far end, goal beyond it
    "dead-end": _world(
        [{"name": "u", "kind": "polyline", "points": [[-1, 1.2], [6, 1.2], [6, -1.2], [-1, -1.2]]}],
        [0.0, 0.0, 0.0],
        [9.0, 0.0],
    ),
    # a gap narrower than the robot at any yaw, goal behind it
    "gap-too-narrow": _world(
        [
            _seg("left wall", (-2, 1.5), (8, 1.5)),
            _seg("right wall", (-2, -1.5), (8, -1.5)),
            {"name": "left block", "kind": "box", "center": [3.0, 0.9], "size": [0.4, 1.2]},
            {"name": "right block", "kind": "box", "center": [3.0, -0.9], "size": [0.4, 1.2]},
        ],
        [0.0, 0.0, 0.0],
        [6.0, 0.0],
    ),
    # a big round robot in a cell whose 1.0 m exit it does not fit through
    "big-robot-trapped": _world(
        [
            {
                "name": "cell",
                "kind": "polyline",
                "points": [
                    [0.9, 0.5],
                    [0.9, 1.2],
                    [-1.2, 1.2],
                    [-1.2, -1.2],
                    [0.9, -1.2],
                    [0.9, -0.5],
                ],
            }
        ],
        [0.0, 0.0, 0.0],
        [4.0, 0.0],
        circles=[{"center": [0.0, 0.0], "radius": 0.7}],
    ),
}


@pytest.mark.parametrize("mode", ["default", "paper"])
@pytest.mark.parametrize("name", sorted(ADVERSARIAL))
def test_adversarial_episodes_end_by_max_time(name: str, mode: str) -> None:
    s = ADVERSARIAL[name]
    r = run(s, mode=mode)
    # the default mode's navigation layer may prove the goal unreachable, and end early
    assert r.outcome in ("stuck", "timeout", "unreachable"), (name, mode, r.outcome)
    assert r.time <= s.max_time + 1e-9 and r.cycles <= round(s.max_time / s.motion.dt)
    assert not r.collided and r.min_clearance > 0.0, (name, mode, r.min_clearance)
    # with stuck detection off, the time limit still ends it
    forever = dataclasses.replace(s, stuck_window=math.inf, max_time=15.0)
    r = run(forever, mode=mode)
    if r.outcome != "unreachable":  # (the navigation layer may still end it earlier)
        assert r.outcome == "timeout" and r.time == pytest.approx(15.0), r.outcome
