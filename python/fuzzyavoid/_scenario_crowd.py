"""``[crowd]`` of a scenario file: social walkers spawned at random in an area
(docs/scenario-format.md). The checks and the spawning are native (the crate's ``sim::Crowd``),
the same for ``Scenario.from_toml`` and for ``fuzzyavoid._core.Simulator(crowd=...)``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ._core import CROWD_DEFAULTS


@dataclass(frozen=True)
class CrowdSpec:
    """``count`` social walkers of ``radius`` [m] at random, non-overlapping start points in
    ``area`` = (xmin, ymin, xmax, ymax) [m], clear of the obstacles and at least 1 m from the
    robot's start footprint and from the goal; each at a preferred speed drawn uniformly from
    ``speed`` = (lo, hi) [m/s], walking a route of ``waypoints`` points (its start first, the
    others drawn in the area, clear of the static obstacles), round again with ``loop``;
    ``seed`` seeds the draws (docs/ALGORITHM.md, "People that walk")."""

    count: int
    area: tuple[float, float, float, float]
    speed: tuple[float, float]
    radius: float = CROWD_DEFAULTS["radius"]
    seed: int = CROWD_DEFAULTS["seed"]
    waypoints: int = CROWD_DEFAULTS["waypoints"]
    loop: bool = CROWD_DEFAULTS["loop"]

    def to_dict(self) -> dict[str, Any]:
        """The ``[crowd]`` table; also the ``crowd`` argument of ``fuzzyavoid._core.Simulator``."""
        return {
            "count": self.count,
            "area": list(self.area),
            "speed": list(self.speed),
            "radius": self.radius,
            "seed": self.seed,
            "waypoints": self.waypoints,
            "loop": self.loop,
        }

    @classmethod
    def from_view(cls, v: dict[str, Any]) -> CrowdSpec:
        """From the native parser's ``crowd`` dict."""
        return cls(**{**v, "area": tuple(v["area"]), "speed": tuple(v["speed"])})
