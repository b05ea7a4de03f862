"""A :class:`fuzzyavoid.Scenario` from the native parser (``fuzzyavoid._core.parse_scenario``,
the crate's ``scenario`` module): the parsing, the checks and every default are the crate's;
this module turns what it returns into the typed view (the keys: ``docs/scenario-format.md``).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from ._core import parse_scenario
from ._scenario_table import ScenarioError, _toml_type
from .scenario import (
    ArmSpec,
    CircleSpec,
    ControllerSpec,
    CrowdSpec,
    MotionSpec,
    NavigationSpec,
    Obstacle,
    RobotSpec,
    SafetySpec,
    Scenario,
    SensorSpec,
)


def _plain(v: Any) -> Any:
    """Mappings as dicts, all the way down (the native parser reads dicts, lists and scalars)."""
    if isinstance(v, Mapping):
        return {k: _plain(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    return v


def _parse_scenario(d: Mapping[str, Any], source: str) -> Scenario:
    """Check a TOML-shaped dict with the native parser and build the typed scenario."""
    if not isinstance(d, Mapping):
        raise ScenarioError("scenario", f"expected a table, got {_toml_type(d)}")
    try:
        v = parse_scenario(_plain(d), source)
    except ValueError as e:
        if len(e.args) == 2:
            raise ScenarioError(e.args[0], e.args[1]) from None
        raise
    return scenario_of_view(v, source)


def obstacle_of_view(o: dict[str, Any]) -> Obstacle:
    """The typed obstacle of one of the native parser's obstacle dicts."""
    o = dict(o)
    for k in ("points", "waypoints"):
        if k in o:
            o[k] = tuple(tuple(p) for p in o[k])
    return Obstacle(**o)


def scenario_of_view(v: dict[str, Any], source: str) -> Scenario:
    """The typed scenario of the native parser's dict."""
    r = v["robot"]
    if "circles" in r:
        robot = RobotSpec(circles=tuple(CircleSpec((x, y), rad) for x, y, rad in r["circles"]))
    else:
        robot = RobotSpec(
            body_radius=r["body_radius"],
            body_center=tuple(r["body_center"]),
            arms=tuple(ArmSpec(**a) for a in r["arms"]),
        )
    c = dict(v["controller"])
    c["departures"] = tuple((k, on) for k, on in c["departures"])
    if c["predict"] == (c["mode"] == "default"):
        c["predict"] = None  # the mode's choice, as a file that does not set it
    obstacles = [obstacle_of_view(o) for o in v["obstacles"]]
    crowd = None if v["crowd"] is None else CrowdSpec.from_view(v["crowd"])
    return Scenario(
        name=v["name"],
        description=v["description"],
        robot=robot,
        controller=ControllerSpec(**c),
        motion=MotionSpec(**v["motion"]),
        sensor=SensorSpec(**v["sensor"]),
        safety=SafetySpec(**v["safety"]),
        navigation=NavigationSpec(**v["navigation"]),
        obstacles=tuple(obstacles),
        start=tuple(v["start"]),
        goal=tuple(v["goal"]),
        tolerance=v["tolerance"],
        waypoints=tuple(tuple(w) for w in v["waypoints"]),
        crowd=crowd,
        max_time=v["max_time"],
        stuck_window=v["stuck_window"],
        stuck_distance=v["stuck_distance"],
        source=source,
    )
