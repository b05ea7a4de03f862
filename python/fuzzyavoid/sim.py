"""Run a :class:`~fuzzyavoid.scenario.Scenario` in the native simulator (docs/ALGORITHM.md,
"Simulator").

>>> from fuzzyavoid.scenario import load_builtin
>>> from fuzzyavoid.sim import run
>>> result = run(load_builtin("paper-4.2"))                 # doctest: +SKIP
>>> result.reached, result.min_clearance, result.outcome    # doctest: +SKIP

The simulator itself is ``fuzzyavoid._core.Simulator`` (Rust); this module turns a scenario
into its arguments and its result dict into a typed :class:`Result`. :func:`run` runs an episode
to its end; :func:`make_simulator` gives an :class:`Episode` to step (its ``run()`` and
``result()`` give the same :class:`Result`). The native simulator can also be driven directly
(its ``run()`` and ``result()`` give the raw dict)::

    sim = _core.Simulator(footprint, params, obstacles, start, goal, *, goal_tolerance=0.1,
                          max_time=120.0, dt=0.1, a_max=0.5, alpha_max=math.radians(60),
                          beams=1440, fov=2 * math.pi, range_max=4.0, noise_std=0.0, seed=0,
                          stuck_window=10.0, stuck_distance=0.05, crowd=None)
    sim.run() -> dict        # the keys of Result (trajectory as a (T, 7) array)
    sim.step() -> str        # one cycle: "running", "reached", "collided", "stuck", "timeout",
                             # "unreachable"
    sim.pose, sim.time, sim.outcome, sim.last_command, sim.scan(), sim.scan_angles(),
    sim.memberships()        # the last cycle's membership functions

``start`` is ``(x, y, yaw)`` (radians), ``goal`` ``(x, y)``, both world frame. ``crowd`` is
None or the dict of a ``[crowd]`` table (:class:`~fuzzyavoid.scenario.CrowdSpec`), whose
social walkers join the obstacles. ``obstacles`` is
a list of dicts (world frame, metres, radians), each with ``"kind"`` and an optional
``"name"`` (the key of the per-obstacle clearance):

- ``{"kind": "circle", "center": (x, y), "radius": r}``, optionally ``"velocity": (vx, vy)``
  (a moving circle, constant velocity; ``center`` is its position at t = 0);
- ``{"kind": "circle", "radius": r, "waypoints": [(x, y), ...], "speed": v, "loop": False,
  "behavior": "route"}``: a walker from the first waypoint to each next (``"social"``: moved by
  the social force model; ``sim.walkers()`` gives where the social walkers are);
- ``{"kind": "box", "center": (x, y), "size": (sx, sy), "angle": a}`` (full extents, rotated
  by ``a`` about its centre);
- ``{"kind": "polygon", "points": [(x, y), ...]}`` (closed, simple; convex or not);
- ``{"kind": "polyline", "points": [(x, y), ...]}`` (an open chain of walls);
- ``{"kind": "segment", "points": [(x0, y0), (x1, y1)]}``.

:meth:`fuzzyavoid.scenario.Obstacle.to_sim` writes these dicts. Bad arguments raise
``ValueError`` / ``TypeError`` naming the argument (``start: ...``, ``obstacles[2].radius: ...``);
:func:`make_simulator` re-raises them as :class:`~fuzzyavoid.scenario.ScenarioError` naming the
scenario key instead.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

from . import _core
from .scenario import Scenario, ScenarioError, native_error_key

__all__ = [
    "JSON_KEYS",
    "Result",
    "SimulatorUnavailableError",
    "Snapshot",
    "TRAJECTORY_COLUMNS",
    "Episode",
    "make_simulator",
    "replay",
    "run",
]

#: Columns of :attr:`Result.trajectory`; vx, vy are robot frame, yaw in radians.
TRAJECTORY_COLUMNS: tuple[str, ...] = ("t", "x", "y", "yaw", "vx", "vy", "omega")

#: Keys of :meth:`Result.to_json_dict`, in order (docs/ALGORITHM.md, "Scenario files and the command
#: line"), and ``trajectory`` when asked for.
JSON_KEYS: tuple[str, ...] = (
    "reached",
    "collided",
    "stuck",
    "time",
    "path_length",
    "min_clearance",
    "clearance",
    "total_rotation_deg",
    "max_abs_yaw_deg",
    "cycles",
    "interventions",
    "min_speed_limit",
    "recoveries",
    "outcome",
    "name",
    "mode",
)

# Simulator argument -> scenario key, for errors the simulator raises.
_SIM_ARG_KEYS: dict[str, str] = {
    "footprint": "robot",
    "params": "controller",
    "obstacles": "obstacles",
    "start": "start",
    "goal": "goal",
    "goal_tolerance": "goal.tolerance",
    "max_time": "run.max_time",
    "dt": "motion.dt",
    "a_max": "motion.a_max",
    "alpha_max": "motion.alpha_max_deg",
    "beams": "sensor.beams",
    "fov": "sensor.fov_deg",
    "range_max": "sensor.range_max",
    "noise_std": "sensor.noise_std",
    "seed": "sensor.seed",
    "dropout": "sensor.dropout",
    "blackout": "sensor.blackout",
    "safety": "safety",
    "navigation": "navigation",
    "waypoints": "goal.waypoints",
    "crowd": "crowd",
    "stuck_window": "run.stuck_window",
    "stuck_distance": "run.stuck_distance",
}


class SimulatorUnavailableError(RuntimeError):
    """The compiled extension has no ``Simulator`` (an old build)."""


@dataclass(frozen=True, eq=False)
class Result:
    """The outcome of one episode (docs/ALGORITHM.md, "Simulator").

    ``time`` [s], ``path_length`` [m], clearances [m] (distance from the footprint to the
    obstacle; ``clearance`` maps obstacle name -> its minimum over the run), rotations in
    degrees. ``outcome`` is ``"reached"``, ``"collided"``, ``"stuck"``, ``"timeout"`` or
    ``"unreachable"`` (the navigation layer's map closes the goal off).
    ``trajectory`` is a (T, 7) array with the columns :data:`TRAJECTORY_COLUMNS`.
    """

    name: str
    mode: str
    reached: bool
    collided: bool
    stuck: bool
    time: float
    path_length: float
    min_clearance: float
    clearance: dict[str, float]
    total_rotation_deg: float
    max_abs_yaw_deg: float
    cycles: int
    outcome: str
    trajectory: np.ndarray = field(repr=False)
    #: How often and how much the safety governor changed the command: ``cycles``,
    #: ``intervened``, ``blind``, ``stopped``, ``reduction`` (sum of 1 - scale), ``min_scale``.
    interventions: dict[str, float] = field(default_factory=dict)
    #: Smallest braking-bound speed limit of the episode [m/s] (inf: never limited).
    min_speed_limit: float = math.inf
    #: Recoveries of the navigation layer (back off, keep-out, replan); 0 without it.
    recoveries: int = 0
    #: With the navigation layer on: ``path`` (the last plan, (N, 2) [m]), ``grid`` (the map
    #: at the end, as ``Simulator.navigation_grid()``) and ``carrots`` (the point steered to
    #: in each cycle, (T, 2) [m]); None without it.
    navigation: dict[str, Any] | None = field(default=None, repr=False)
    #: Each social walker's centre at each row of the trajectory, by name ((T, 2) [m]).
    walkers: dict[str, np.ndarray] = field(default_factory=dict, repr=False)

    @classmethod
    def from_sim(
        cls,
        d: dict[str, Any],
        *,
        name: str,
        mode: str,
        navigation: dict[str, Any] | None = None,
    ) -> Result:
        """Build from the dict returned by ``Simulator.run()`` (and the navigation layer's
        ``path``, ``grid`` and ``carrots`` when it was on)."""
        traj = np.asarray(d.get("trajectory", np.zeros((0, 7))), dtype=float)
        if traj.ndim != 2 or (traj.size and traj.shape[1] != len(TRAJECTORY_COLUMNS)):
            traj = traj.reshape(-1, len(TRAJECTORY_COLUMNS))
        return cls(
            name=name,
            mode=mode,
            reached=bool(d["reached"]),
            collided=bool(d["collided"]),
            stuck=bool(d["stuck"]),
            time=float(d["time"]),
            path_length=float(d["path_length"]),
            min_clearance=float(d["min_clearance"]),
            clearance={str(k): float(v) for k, v in dict(d["clearance"]).items()},
            total_rotation_deg=float(d["total_rotation_deg"]),
            max_abs_yaw_deg=float(d["max_abs_yaw_deg"]),
            cycles=int(d["cycles"]),
            outcome=str(d["outcome"]),
            trajectory=traj,
            interventions=dict(d.get("interventions", {})),
            min_speed_limit=float(d.get("min_speed_limit", math.inf)),
            recoveries=int(d.get("recoveries", 0)),
            navigation=navigation,
            walkers={
                str(k): np.asarray(v, dtype=float).reshape(-1, 2)
                for k, v in dict(d.get("walkers", {})).items()
            },
        )

    def column(self, name: str) -> np.ndarray:
        """One trajectory column by name (see :data:`TRAJECTORY_COLUMNS`)."""
        return self.trajectory[:, TRAJECTORY_COLUMNS.index(name)]

    def to_json_dict(self, include_trajectory: bool = False) -> dict[str, Any]:
        """The ``--json`` object: exactly :data:`JSON_KEYS` (plus ``trajectory``, a list of
        ``[t, x, y, yaw, vx, vy, omega]`` rows, when ``include_trajectory``). Non-finite
        numbers (an infinite clearance in an empty world) become ``null``."""
        out: dict[str, Any] = {
            "reached": self.reached,
            "collided": self.collided,
            "stuck": self.stuck,
            "time": _finite(self.time),
            "path_length": _finite(self.path_length),
            "min_clearance": _finite(self.min_clearance),
            "clearance": {k: _finite(v) for k, v in self.clearance.items()},
            "total_rotation_deg": _finite(self.total_rotation_deg),
            "max_abs_yaw_deg": _finite(self.max_abs_yaw_deg),
            "cycles": self.cycles,
            "interventions": dict(self.interventions),
            "min_speed_limit": _finite(self.min_speed_limit),
            "recoveries": self.recoveries,
            "outcome": self.outcome,
            "name": self.name,
            "mode": self.mode,
        }
        if include_trajectory:
            out["trajectory"] = [[_finite(float(x)) for x in row] for row in self.trajectory]
        return out


def _finite(x: float) -> float | None:
    """``x``, or None when it is not finite (JSON has no infinity)."""
    return x if math.isfinite(x) else None


def _simulator_class() -> Any:
    """``fuzzyavoid._core.Simulator``, or a clear error for an old build."""
    cls = getattr(_core, "Simulator", None)
    if cls is None:
        raise SimulatorUnavailableError(
            "this build of fuzzyavoid._core has no Simulator; rebuild the extension "
            "(maturin develop --release, or pip install .)"
        )
    return cls


class Episode:
    """One episode of a scenario, to step or to run to its end (:func:`make_simulator`): the
    native ``fuzzyavoid._core.Simulator`` (:attr:`native`) with the scenario's name and mode.
    :meth:`run` and :meth:`result` give the :class:`Result` that :func:`run` gives; every other
    attribute is the native simulator's (``step()``, ``pose``, ``time``, ``last_command``,
    ``scan()``, ``memberships()``, ``navigation_path()``, ...)."""

    def __init__(self, native: Any, scenario: Scenario) -> None:
        #: The native simulator (its ``run()`` and ``result()`` give the raw dict).
        self.native = native
        #: The scenario's name and controller mode.
        self.name = scenario.name
        self.mode = scenario.controller.mode
        self._navigation = scenario.navigation.planner_in(self.mode) != "none"

    def __getattr__(self, name: str) -> Any:
        return getattr(self.native, name)

    def run(self) -> Result:
        """Run to the end (in one native call, the GIL released) and return the result."""
        return self._result(self.native.run())

    def result(self) -> Result:
        """The result so far (the final one once :meth:`step` returned an ending)."""
        return self._result(self.native.result())

    def _result(self, d: dict[str, Any]) -> Result:
        nav = None
        if self._navigation:
            nav = {
                "path": self.native.navigation_path(),
                "grid": self.native.navigation_grid(),
                "carrots": np.asarray(d.get("carrots", np.zeros((0, 2))), dtype=float),
            }
        return Result.from_sim(d, name=self.name, mode=self.mode, navigation=nav)


def make_simulator(scenario: Scenario, *, mode: str | None = None) -> Episode:
    """A fresh :class:`Episode` of ``scenario`` (``mode`` overrides the controller mode).
    Errors the simulator raises about its arguments become
    :class:`~fuzzyavoid.scenario.ScenarioError` naming the scenario key."""
    cls = _simulator_class()
    s = scenario.with_mode(mode)
    try:
        native = cls(
            s.footprint(),
            s.params(),
            [o.to_sim() for o in s.obstacles],
            s.start,
            s.goal,
            **s.simulator_kwargs(),
        )
    except (ValueError, TypeError) as e:
        msg = str(e).splitlines()[0] if str(e) else type(e).__name__
        head, sep, reason = msg.partition(": ")
        arg = head.split("[", 1)[0].split(".", 1)[0]
        if sep and arg in _SIM_ARG_KEYS:
            key = _SIM_ARG_KEYS[arg] + head[len(arg) :]
            if arg in ("footprint", "params"):
                key, reason = native_error_key(reason, _SIM_ARG_KEYS[arg])
            raise ScenarioError(key, reason, scenario.source) from None
        raise ScenarioError("", msg, scenario.source) from None
    return Episode(native, s)


#: With a ``progress`` callback, :func:`run` calls it every this many cycles.
PROGRESS_CYCLES = 20


def run(
    scenario: Scenario,
    *,
    mode: str | None = None,
    progress: Callable[[float], None] | None = None,
) -> Result:
    """Run one episode of ``scenario`` to its end; ``mode`` (``"paper"`` or ``"default"``)
    overrides the controller mode of the scenario.

    ``progress``, when given, is called with the simulated time [s] every
    :data:`PROGRESS_CYCLES` cycles and at the end; the episode is then stepped from Python
    (holding the GIL between cycles) instead of in one native call, with the same result."""
    episode = make_simulator(scenario, mode=mode)
    if progress is None:
        return episode.run()
    cycles = 0
    while episode.step() == "running":
        cycles += 1
        if cycles % PROGRESS_CYCLES == 0:
            progress(float(episode.time))
    progress(float(episode.time))
    return episode.result()


@dataclass(frozen=True, eq=False)
class Snapshot:
    """One control cycle, captured by :func:`replay`: the cycle's clock ``time`` [s], the
    robot ``pose`` (x, y, yaw) at which it decided, the scan it saw (``ranges`` at
    ``angles``, robot frame), its membership functions (dict like
    :meth:`fuzzyavoid.Controller.explain` without ``"command"``) and the ``command``."""

    time: float
    pose: tuple[float, float, float]
    ranges: np.ndarray = field(repr=False)
    angles: np.ndarray = field(repr=False)
    memberships: dict[str, np.ndarray] = field(repr=False)
    command: Any
    outcome: str


def replay(scenario: Scenario, time: float, *, mode: str | None = None) -> Snapshot:
    """Replay ``scenario`` up to simulated time ``time`` [s] and capture the control cycle that
    starts there (the first cycle for ``time`` <= 0; the last one when the episode ends
    earlier). ``mode`` overrides the controller mode."""
    sim = make_simulator(scenario, mode=mode)
    while True:
        t0 = float(sim.time)
        pose = tuple(float(v) for v in sim.pose)
        outcome = sim.step()
        if outcome != "running" or t0 >= time - 1e-9:
            break
    return Snapshot(
        time=t0,
        pose=(pose[0], pose[1], pose[2]),
        ranges=np.asarray(sim.scan(), dtype=float),
        angles=np.asarray(sim.scan_angles(), dtype=float),
        memberships={k: np.asarray(v) for k, v in dict(sim.memberships()).items()},
        command=sim.last_command,
        outcome=outcome,
    )
