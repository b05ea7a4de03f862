"""fuzzyavoid: reactive obstacle avoidance for omnidirectional robots with a changing footprint.

The method of Yorozu & Takahashi (IJCAS 2016): a multi-circle footprint (body + arms), a
translational command from fuzzy membership functions over direction, and a rotational command
from the movable gaps of the scan, so the robot turns only when a gap needs it.

>>> import fuzzyavoid as fa
>>> fp = fa.Footprint.with_arms(0.35, [
...     fa.Arm("left", (0.0, 0.25), 0.25, 0.25, angle_deg=45.0),
...     fa.Arm("right", (0.0, -0.25), 0.25, 0.25, angle_deg=45.0)])
>>> ctrl = fa.Controller(fp, fa.Params(mode="paper"))
>>> cmd = ctrl.step([[1.5, 1.2], [1.6, 1.2]], (3.0, 0.0))
>>> 0.0 <= cmd.speed <= 0.5
True
"""

from __future__ import annotations

from ._core import (
    Arm,
    Command,
    Controller,
    Footprint,
    Governor,
    Navigator,
    Params,
    Safety,
    Simulator,
    Track,
    Tracker,
    __version__,
)
from .scenario import Scenario, ScenarioError, builtin_names, load_builtin
from .sim import Result, run
from .sweep import sweep  # the function; the module's names: from fuzzyavoid.sweep import ...

__all__ = [
    "Arm",
    "Command",
    "Controller",
    "Footprint",
    "Governor",
    "Navigator",
    "Params",
    "Result",
    "Safety",
    "Scenario",
    "ScenarioError",
    "Simulator",
    "Track",
    "Tracker",
    "__version__",
    "builtin_names",
    "load_builtin",
    "run",
    "sweep",
]
