"""Benchmarks over published world sets: ``python -m fuzzyavoid.bench barn`` (or
``fuzzyavoid bench barn``).

``barn`` runs the controller in the static worlds of BARN (Perille, Truong, Xiao, Stone,
"Benchmarking Metric Ground Navigation", SSRR 2020), each world one episode of the built-in
simulator::

    fuzzyavoid bench barn [--worlds-file PATH] [--v V] [--ds DS] [--mode default|paper]
                          [--set SECTION.KEY=VALUE ...] [--worlds 0:150 | 0,2,4]
                          [--jobs N] [--out FILE.jsonl] [--quiet]
    fuzzyavoid bench barn --grid [--modes default,paper] [...]

The episode (the setting of the issue "Safe at speed"): a Jackal-sized omnidirectional robot,
two circles of radius 0.25 m at x = +-0.127 m (robot frame); a 1440-beam 360 deg lidar of range
4 m; ``a_max`` = 0.5 m/s^2 (the other motion limits at their defaults); start (-2.25, 3.0)
facing +y; goal (-2.25, 13.0) with a tolerance of 1 m; 100 s; every cylinder of the world an
obstacle circle of the file's ``cylinder_radius`` (0.075 m). Each episode is a
:class:`fuzzyavoid.Scenario` built by :meth:`~fuzzyavoid.Scenario.from_dict` from a TOML-shaped
dict (:func:`barn_scenario_dict`) and run by :func:`fuzzyavoid.sim.run`, so any key the
scenario format knows can be changed with ``--set`` (``--set sensor.noise_std=0.01``).

Each world gives one JSON line (``world``, ``mode``, ``v_max``, ``safe_distance``, ``set``,
``outcome``, ``time`` [s], ``min_clearance`` [m], ``path_length`` [m], ``optimal_time`` [s],
``metric``, then every other numeric or boolean attribute of the run's result); a world whose
scenario cannot be built (the start footprint overlapping a cylinder, say) is a row with
``outcome = "error"`` and an ``error`` message. A last line with ``"summary": true`` gives the
rates (:func:`summarize`); a human version of it goes to stderr. BARN's score: optimal time
``OT`` = length of the polyline (start, the world's A* path cells, goal) / 2 m/s, and
``metric = reached * OT / clip(time, 2 OT, 8 OT)`` (:func:`barn_metric`).

``--grid`` runs v_max in {0.5, 1.0, 1.5} m/s x safe_distance in {0.02, 0.05, 0.1, 0.2} m x the
``--modes`` and prints markdown tables (:func:`grid_markdown`): collided % / reached % / min
clearance per (mode, v_max) row and safe-distance column, and how close the episodes came
relative to ds/2. The rows (and one summary line per cell) go to ``--out`` when given.

The worlds file is not part of the package (see ``shared/data/PROVENANCE.md``): it is
``--worlds-file PATH``, else ``$FUZZYAVOID_DATA/barn/worlds.json``, else
``../shared/data/barn/worlds.json`` relative to the current directory.

Exit status: 0 when the episodes ran (whatever their outcomes), 2 for bad arguments, a bad
``--set`` key or value (the scenario parser's one-line message), or a missing or unreadable
worlds file (one line on stderr naming the paths tried), 1 for an unexpected failure.

The module imports the package by its absolute name (``fuzzyavoid.scenario``, not
``.scenario``), so a copy of this file also runs as a plain script against an installed
``fuzzyavoid`` (``python bench.py barn ...``).
"""

from __future__ import annotations

import argparse
import concurrent.futures
import dataclasses
import functools
import json
import math
import numbers
import os
import sys
import time as _time
from collections.abc import Iterable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any, TextIO

from fuzzyavoid import sim as _sim
from fuzzyavoid.barn import (
    BARN_A_MAX,
    BARN_GOAL_TOLERANCE,
    BARN_GRID_DS,
    BARN_GRID_V,
    BARN_MAX_TIME,
    BARN_SENSOR,
    JACKAL_CIRCLES,
    OUTCOMES,
    WorldsFileError,
    barn_metric,
    cell_to_metres,
    default_worlds_paths,
    load_worlds,
    optimal_time,
    path_polyline,
)
from fuzzyavoid.bench_report import grid_markdown, summarize, summary_line
from fuzzyavoid.scenario import Scenario, ScenarioError
from fuzzyavoid.sweep_report import Progress

if sys.version_info >= (3, 11):
    import tomllib as _toml
else:  # pragma: no cover - exercised on Python < 3.11 only
    import tomli as _toml

__all__ = [
    "BARN_GRID_DS",
    "BARN_GRID_V",
    "EXIT_BAD_INPUT",
    "EXIT_ERROR",
    "EXIT_OK",
    "JACKAL_CIRCLES",
    "OUTCOMES",
    "ROW_KEYS",
    "WorldsFileError",
    "barn",
    "barn_metric",
    "barn_scenario",
    "barn_scenario_dict",
    "cell_to_metres",
    "default_worlds_paths",
    "grid_markdown",
    "load_worlds",
    "main",
    "optimal_time",
    "parse_set",
    "parse_worlds",
    "path_polyline",
    "run_world",
    "summarize",
    "summary_line",
]

EXIT_OK = 0
EXIT_ERROR = 1
EXIT_BAD_INPUT = 2

#: Leading keys of a row, in order; the result's other scalar attributes follow.
ROW_KEYS: tuple[str, ...] = (
    "world",
    "mode",
    "v_max",
    "safe_distance",
    "set",
    "outcome",
    "time",
    "min_clearance",
    "path_length",
    "optimal_time",
    "metric",
)

# Result attributes that are not copied into a row as extras (the row has its own version, or
# they are not scalars worth a column).
_SKIP_RESULT_ATTRS = frozenset({"trajectory", "name", "mode", "outcome", "clearance"})


def parse_set(items: Iterable[str]) -> dict[str, Any]:
    """Parse ``--set`` arguments ``"section.key=value"`` into ``{"section.key": value}``.

    ``value`` is read as a TOML value (``0.01``, ``false``, ``[1, 2]``, ``"paper"``); a value
    that is not valid TOML is taken as a bare string (``controller.mode=paper``). Raises
    ``ValueError`` for an item without ``=`` or with an empty key; the keys themselves are
    checked by the scenario parser (:func:`barn_scenario`).
    """
    out: dict[str, Any] = {}
    for item in items:
        key, sep, raw = item.partition("=")
        key = key.strip()
        if not sep or not key or any(not part for part in key.split(".")):
            raise ValueError(f"--set {item!r}: expected SECTION.KEY=VALUE")
        text = raw.strip()
        try:
            value = _toml.loads(f"v = {text}")["v"]
        except _toml.TOMLDecodeError:
            value = text
        out[key] = value
    return out


def _apply_set(d: dict[str, Any], settings: Mapping[str, Any]) -> None:
    """Write each ``"a.b.c" -> value`` of ``settings`` into the nested dict ``d``."""
    for dotted, value in settings.items():
        parts = dotted.split(".")
        node = d
        for i, part in enumerate(parts[:-1]):
            child = node.setdefault(part, {})
            if not isinstance(child, dict):
                where = ".".join(parts[: i + 1])
                raise ScenarioError(dotted, f"cannot set: {where} is not a table")
            node = child
        node[parts[-1]] = value


def barn_scenario_dict(
    world: Mapping[str, Any],
    header: Mapping[str, Any],
    v_max: float = 0.5,
    safe_distance: float = 0.1,
    mode: str = "default",
    set: Mapping[str, Any] | None = None,
) -> dict[str, Any]:
    """The TOML-shaped scenario dict of one BARN world (see the module docstring), ``v_max``
    [m/s] and ``safe_distance`` [m] in ``[controller]``, then the ``set`` overrides
    (``{"sensor.noise_std": 0.01}``) written over it."""
    init = header["init"]
    radius = float(header["cylinder_radius"])
    d: dict[str, Any] = {
        "name": f"barn-{world['index']}",
        "description": f"BARN world {world['index']} (Jackal footprint, goal within 1 m).",
        "robot": {
            "circles": [{"center": [x, y], "radius": r} for x, y, r in JACKAL_CIRCLES],
        },
        "controller": {"safe_distance": safe_distance, "v_max": v_max, "mode": mode},
        "sensor": dict(BARN_SENSOR),
        "motion": {"a_max": BARN_A_MAX},
        "obstacles": [
            {"kind": "circle", "center": [float(c[0]), float(c[1])], "radius": radius}
            for c in world["cylinders"]
        ],
        "start": {
            "position": [float(init[0]), float(init[1])],
            "yaw_deg": float(init[2]) if len(init) > 2 else 90.0,
        },
        "goal": {
            "position": [float(header["goal"][0]), float(header["goal"][1])],
            "tolerance": BARN_GOAL_TOLERANCE,
        },
        "run": {"max_time": BARN_MAX_TIME},
    }
    if set:
        _apply_set(d, set)
    return d


def barn_scenario(
    world: Mapping[str, Any],
    header: Mapping[str, Any],
    v_max: float = 0.5,
    safe_distance: float = 0.1,
    mode: str = "default",
    set: Mapping[str, Any] | None = None,
) -> Scenario:
    """The :class:`~fuzzyavoid.Scenario` of one BARN world: ``world`` is an entry of the
    file's ``worlds``, ``header`` the file's dict (``init``, ``goal``, ``cylinder_radius``);
    ``v_max`` [m/s], ``safe_distance`` [m], ``mode`` and the ``set`` overrides as in
    :func:`barn_scenario_dict`. Raises :class:`~fuzzyavoid.ScenarioError` (one line) when
    the scenario is invalid, e.g. the start footprint overlapping a cylinder."""
    d = barn_scenario_dict(world, header, v_max, safe_distance, mode, set)
    return Scenario.from_dict(d, source=f"barn world {world['index']}")


def _check_settings(
    header: Mapping[str, Any],
    v_max: float,
    safe_distance: float,
    mode: str,
    settings: Mapping[str, Any] | None,
) -> None:
    """Raise :class:`ScenarioError` when the parameters are bad for every world: build the
    scenario of a world without cylinders."""
    empty = {"index": "check", "cylinders": [], "path_cells": []}
    barn_scenario(empty, header, v_max, safe_distance, mode, settings)


#: The header used to check the settings before the worlds file is read.
_NOMINAL_HEADER: dict[str, Any] = {
    "cylinder_radius": 0.075,
    "init": [-2.25, 3.0, 90.0],
    "goal": [-2.25, 13.0],
}


# --------------------------------------------------------------------------------------------
# Episodes


def _json_number(x: Any) -> Any:
    """A JSON-safe scalar: bool, int, a finite float or None (for inf / nan)."""
    t = type(x)
    if t is float:  # the common case first: no abstract-class checks
        return x if math.isfinite(x) else None
    if t is bool or t is int:
        return x
    if isinstance(x, bool):
        return x
    if isinstance(x, numbers.Integral):
        return int(x)
    x = float(x)
    return x if math.isfinite(x) else None


def _scalar(value: Any) -> bool:
    """Whether ``value`` is a number or a boolean (numpy scalars included)."""
    t = type(value)
    if t is float or t is bool or t is int:
        return True
    if t is str or t is dict or t is list:
        return False
    if hasattr(value, "item") and getattr(value, "shape", None) == ():
        value = value.item()
    return isinstance(value, (bool, numbers.Real))


@functools.lru_cache(maxsize=32)
def _class_names(cls: type) -> tuple[str, ...]:
    """A result class's dataclass fields, then its public properties (looked up once a class:
    a sweep asks for every episode)."""
    fields = [f.name for f in dataclasses.fields(cls)] if dataclasses.is_dataclass(cls) else []
    props = [
        k
        for k in dir(cls)
        if not k.startswith("_") and isinstance(getattr(cls, k, None), property) and k not in fields
    ]
    return (*fields, *props)


def _result_scalars(result: Any) -> dict[str, Any]:
    """Every numeric or boolean attribute of a run's result (dataclass fields, instance
    attributes and properties), and every dict of such values keyed by strings (e.g. the
    safety governor's intervention counts), except the trajectory, the per-obstacle
    clearances and what a row has already."""
    if dataclasses.is_dataclass(result):
        names = list(_class_names(type(result)))
    else:
        names = [k for k in getattr(result, "__dict__", {}) if not k.startswith("_")]
        names += [k for k in _class_names(type(result)) if k not in names]
    out: dict[str, Any] = {}
    for name in names:
        if name in _SKIP_RESULT_ATTRS:
            continue
        try:
            value = getattr(result, name)
        except Exception:  # noqa: BLE001 - a property that fails is simply left out
            continue
        if _scalar(value):
            out[name] = _json_number(value.item() if hasattr(value, "item") else value)
        elif (
            isinstance(value, Mapping)
            and all(isinstance(k, str) for k in value)
            and all(_scalar(v) for v in value.values())
        ):
            out[name] = {
                k: _json_number(v.item() if hasattr(v, "item") else v) for k, v in value.items()
            }
    return out


def _effective(d: Mapping[str, Any], key: str, fallback: Any) -> Any:
    """``d["controller"][key]`` when a ``--set`` changed it to a plain value, else ``fallback``."""
    c = d.get("controller")
    value = c.get(key, fallback) if isinstance(c, Mapping) else fallback
    return value if isinstance(value, (str, int, float)) else fallback


def run_world(
    world: Mapping[str, Any],
    header: Mapping[str, Any],
    v_max: float = 0.5,
    safe_distance: float = 0.1,
    mode: str = "default",
    set: Mapping[str, Any] | None = None,
) -> dict[str, Any]:
    """Run one BARN world and return its row (see the module docstring). Never raises for a
    world that cannot be built or run: that is a row with ``outcome = "error"``."""
    settings = dict(set or {})
    ot = optimal_time(world, header)
    row: dict[str, Any] = {
        "world": world["index"],
        "mode": mode,
        "v_max": v_max,
        "safe_distance": safe_distance,
        "set": settings,
        "outcome": "error",
        "time": None,
        "min_clearance": None,
        "path_length": None,
        "optimal_time": ot,
        "metric": 0.0,
    }
    try:
        d = barn_scenario_dict(world, header, v_max, safe_distance, mode, settings)
        row["mode"] = _effective(d, "mode", mode)
        row["v_max"] = _effective(d, "v_max", v_max)
        row["safe_distance"] = _effective(d, "safe_distance", safe_distance)
        scenario = Scenario.from_dict(d, source=f"barn world {world['index']}")
        result = _sim.run(scenario)
    except ScenarioError as e:
        row["error"] = str(e)
        return row
    except Exception as e:  # noqa: BLE001 - a failing world is a row, not a crash
        row["error"] = f"{type(e).__name__}: {' '.join(str(e).split())}"
        return row
    reached = bool(result.reached)
    row["outcome"] = str(result.outcome)
    row["time"] = _json_number(result.time)
    row["min_clearance"] = _json_number(result.min_clearance)
    row["path_length"] = _json_number(result.path_length)
    row["metric"] = barn_metric(reached, float(result.time), ot)
    for k, v in _result_scalars(result).items():
        row.setdefault(k, v)
    return row


def _run_task(task: tuple[Any, ...]) -> dict[str, Any]:
    """:func:`run_world` on a tuple of its arguments (the pool's picklable entry point)."""
    return run_world(*task)


def _run_tasks(tasks: Sequence[tuple[Any, ...]], jobs: int) -> Iterator[dict[str, Any]]:
    """Run the tasks, ``jobs`` processes at a time, and yield their rows in task order."""
    jobs = max(1, min(jobs, len(tasks)))
    if jobs == 1:
        for task in tasks:
            yield _run_task(task)
        return
    chunk = max(1, min(16, len(tasks) // (jobs * 8)))
    with concurrent.futures.ProcessPoolExecutor(max_workers=jobs) as pool:
        yield from pool.map(_run_task, tasks, chunksize=chunk)


def parse_worlds(spec: str | slice | Iterable[int] | None, indices: Sequence[int]) -> list[int]:
    """Select worlds: return positions into the file's ``worlds`` list (whose ``index``
    values are ``indices``).

    ``spec`` is None (all), a Python slice of the list as text (``"0:150"``, ``"::10"``,
    ``"-5:"``) or as a :class:`slice`, or world indices (``"0,2,4"``, ``"8"`` or an iterable of
    ints). Raises ``ValueError`` for bad syntax, an index the file does not hold, or an empty
    selection.
    """
    n = len(indices)
    if spec is None:
        positions = list(range(n))
    elif isinstance(spec, slice):
        positions = list(range(n))[spec]
    elif isinstance(spec, str) and ":" in spec:
        parts = spec.split(":")
        if len(parts) > 3:
            raise ValueError(f"--worlds {spec!r}: a slice has at most 3 parts (start:stop:step)")
        try:
            bounds = [int(p) if p.strip() else None for p in parts]
        except ValueError:
            raise ValueError(f"--worlds {spec!r}: slice bounds must be integers") from None
        if len(bounds) == 3 and bounds[2] == 0:
            raise ValueError(f"--worlds {spec!r}: the slice step must not be 0")
        positions = list(range(n))[slice(*bounds)]
    else:
        if isinstance(spec, str):
            try:
                wanted = [int(p) for p in spec.split(",") if p.strip()]
            except ValueError:
                raise ValueError(
                    f"--worlds {spec!r}: expected a slice (0:150) or world indices (0,2,4)"
                ) from None
        else:
            wanted = [int(i) for i in spec]
        where = {idx: pos for pos, idx in enumerate(indices)}
        missing = [i for i in wanted if i not in where]
        if missing:
            raise ValueError(
                f"--worlds: no world with index {missing[0]} in the file (it holds "
                f"{n} worlds, indices {indices[0]}..{indices[-1]})"
            )
        positions = [where[i] for i in wanted]
    if not positions:
        raise ValueError(f"--worlds {spec!r}: selects no world")
    return positions


def _tasks(
    data: Mapping[str, Any],
    positions: Sequence[int],
    cells: Sequence[tuple[str, float, float]],
    settings: Mapping[str, Any],
) -> list[tuple[Any, ...]]:
    """One :func:`run_world` argument tuple per (cell, world); a cell is (mode, v, ds)."""
    header = {k: v for k, v in data.items() if k != "worlds"}
    worlds = data["worlds"]
    return [
        (worlds[p], header, v, ds, mode, dict(settings)) for mode, v, ds in cells for p in positions
    ]


def barn(
    worlds_file: str | Path | None = None,
    v_max: float = 0.5,
    safe_distance: float = 0.1,
    mode: str = "default",
    set: Mapping[str, Any] | None = None,
    worlds: str | slice | Iterable[int] | None = None,
    jobs: int | None = None,
) -> list[dict[str, Any]]:
    """Run the BARN worlds and return one row per world (see the module docstring).

    ``worlds_file``: path of ``worlds.json`` (None: :func:`default_worlds_paths`); ``v_max``
    [m/s], ``safe_distance`` [m], ``mode`` (``"default"`` or ``"paper"``); ``set``: scenario
    overrides ``{"section.key": value}``; ``worlds``: the selection of :func:`parse_worlds`;
    ``jobs``: processes (None: ``os.cpu_count()``). The rows do not depend on ``jobs``.

    Raises :class:`WorldsFileError` for a missing or bad file, ``ValueError`` for a bad
    selection and :class:`~fuzzyavoid.ScenarioError` for settings no world can use.
    """
    settings = dict(set or {})
    data = load_worlds(worlds_file)
    header = {k: v for k, v in data.items() if k != "worlds"}
    _check_settings(header, v_max, safe_distance, mode, settings)
    positions = parse_worlds(worlds, [w["index"] for w in data["worlds"]])
    tasks = _tasks(data, positions, [(mode, v_max, safe_distance)], settings)
    return list(_run_tasks(tasks, jobs or os.cpu_count() or 1))


# --------------------------------------------------------------------------------------------
# Summaries and tables


class _Progress(Progress):
    """Progress on stderr: tqdm when it is installed, else a counter line every 10 episodes;
    nothing when ``quiet``."""

    def __init__(self, total: int, quiet: bool, stream: TextIO) -> None:
        super().__init__(total, quiet=quiet, stream=stream, desc="barn")

    def due(self) -> bool:
        """Every 10 episodes and at the end."""
        return self.done % 10 == 0 or self.done == self.total

    def line(self) -> str:
        """``barn: 10/150 episodes (reached 9, collided 1)``."""
        return f"barn: {self.done}/{self.total} episodes ({self.tally()})"


# --------------------------------------------------------------------------------------------
# Command line


class _Parser(argparse.ArgumentParser):
    """argparse whose usage errors print one line (``error: <message>``) and exit 2."""

    def error(self, message: str) -> Any:  # type: ignore[override]
        self.exit(EXIT_BAD_INPUT, f"error: {message} (see {self.prog} --help)\n")


class _Failure(Exception):
    """A bad argument: exit 2 with a one-line message."""


def _parser(prog: str) -> argparse.ArgumentParser:
    """The argument parser of ``bench``."""
    p = _Parser(prog=prog, description="Benchmarks over published world sets.")
    sub = p.add_subparsers(dest="benchmark", metavar="BENCHMARK", parser_class=_Parser)
    b = sub.add_parser(
        "barn",
        help="the BARN static worlds (Perille et al. 2020) with a Jackal-sized robot",
        description=(
            "Run the controller in BARN's static worlds, one episode per world (Jackal "
            "footprint, 1 m goal tolerance, 100 s), and print one JSON line per world and a "
            "summary line."
        ),
        epilog=(
            "exit status: 0 the episodes ran; 2 bad arguments, a bad --set or a missing "
            "worlds file; 1 unexpected failure"
        ),
    )
    b.add_argument(
        "--worlds-file",
        metavar="PATH",
        help="BARN worlds.json (default: $FUZZYAVOID_DATA/barn/worlds.json, else "
        "../shared/data/barn/worlds.json from the current directory)",
    )
    b.add_argument("--v", type=float, default=None, metavar="V", help="v_max [m/s] (0.5)")
    b.add_argument("--ds", type=float, default=None, metavar="DS", help="safe_distance [m] (0.1)")
    b.add_argument(
        "--mode", choices=("default", "paper"), default=None, help="controller mode (default)"
    )
    b.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="SECTION.KEY=VALUE",
        help="override a scenario key, value as TOML (e.g. sensor.noise_std=0.01); repeatable",
    )
    b.add_argument(
        "--generate",
        type=int,
        default=None,
        metavar="N",
        help="run N BARN-like worlds generated from --seed instead of the worlds file "
        "(fuzzyavoid.worldgen)",
    )
    b.add_argument(
        "--seed",
        type=int,
        default=None,
        metavar="S",
        help="with --generate: the generator's seed (0)",
    )
    b.add_argument(
        "--worlds",
        default=None,
        metavar="SEL",
        help="a slice of the world list (0:150, ::10) or world indices (0,2,4); default all",
    )
    b.add_argument(
        "--jobs", type=int, default=None, metavar="N", help="processes (default: all cores)"
    )
    b.add_argument("--out", metavar="FILE.jsonl", help="write the JSON lines here, not stdout")
    b.add_argument(
        "--grid",
        action="store_true",
        help="v_max 0.5, 1.0, 1.5 x safe_distance 0.02, 0.05, 0.1, 0.2 x --modes: print "
        "markdown tables (rows to --out when given)",
    )
    b.add_argument(
        "--modes",
        default=None,
        metavar="M1,M2",
        help="with --grid: the modes, comma separated (default: default)",
    )
    b.add_argument("--quiet", action="store_true", help="no progress or summary on stderr")
    from fuzzyavoid.people import add_parser as _people_parser

    _people_parser(sub)
    return p


def _dumps(obj: Mapping[str, Any]) -> str:
    """One JSON line (non-JSON values such as TOML dates as strings)."""
    return json.dumps(obj, allow_nan=False, default=str)


def _cells(args: argparse.Namespace) -> list[tuple[str, float, float]]:
    """The (mode, v_max, safe_distance) cells the arguments ask for."""
    if not args.grid:
        if args.modes is not None:
            raise _Failure("--modes needs --grid (use --mode for one run)")
        v = 0.5 if args.v is None else args.v
        ds = 0.1 if args.ds is None else args.ds
        return [(args.mode or "default", v, ds)]
    options = (("--v", args.v), ("--ds", args.ds), ("--mode", args.mode))
    given = [name for name, value in options if value is not None]
    if given:
        raise _Failure(f"{given[0]} does not apply with --grid (it sweeps v, ds and --modes)")
    modes = [m.strip() for m in (args.modes or "default").split(",") if m.strip()]
    bad = [m for m in modes if m not in ("default", "paper")]
    if bad or not modes:
        raise _Failure(f"--modes: expected default and/or paper, got {args.modes!r}")
    modes = list(dict.fromkeys(modes))
    return [(m, v, ds) for m in modes for v in BARN_GRID_V for ds in BARN_GRID_DS]


def _cmd_barn(args: argparse.Namespace, stdout: TextIO, stderr: TextIO) -> int:
    """``bench barn``."""
    t0 = _time.perf_counter()
    cells = _cells(args)
    try:
        settings = parse_set(args.set)
    except ValueError as e:
        raise _Failure(str(e)) from None
    for mode, v, ds in cells:  # the same check the worlds get, before reading the file
        try:
            _check_settings(_NOMINAL_HEADER, v, ds, mode, settings)
        except ScenarioError as e:
            raise _Failure(f"--set: {e}") from None
    jobs = (os.cpu_count() or 1) if args.jobs is None else args.jobs
    if jobs < 1:
        raise _Failure(f"--jobs: must be >= 1, got {jobs}")
    if args.generate is not None:
        if args.worlds_file is not None:
            raise _Failure("--generate and --worlds-file exclude each other")
        from fuzzyavoid.worldgen import generate_worlds

        try:
            data = generate_worlds(args.generate, 0 if args.seed is None else args.seed)
        except ValueError as e:
            name, _, rest = str(e).partition(": ")
            flag = {"count": "--generate", "seed": "--seed"}.get(name, name)
            raise _Failure(f"{flag}: {rest}") from None
    elif args.seed is not None:
        raise _Failure("--seed needs --generate")
    else:
        try:
            data = load_worlds(args.worlds_file)
        except WorldsFileError as e:
            raise _Failure(str(e)) from None
    header = {k: v for k, v in data.items() if k != "worlds"}
    for mode, v, ds in cells[:1]:  # the file's own header (start, goal, cylinder radius)
        try:
            _check_settings(header, v, ds, mode, settings)
        except ScenarioError as e:
            raise _Failure(f"{args.worlds_file or 'worlds file'}: {e}") from None
    try:
        positions = parse_worlds(args.worlds, [w["index"] for w in data["worlds"]])
    except ValueError as e:
        raise _Failure(str(e)) from None
    tasks = _tasks(data, positions, cells, settings)

    out: TextIO
    if args.out:
        try:
            out = open(args.out, "w", encoding="utf-8")  # closed below
        except OSError as e:
            raise _Failure(f"--out {args.out}: {e.strerror or e}") from None
    else:
        out = stdout
    write_rows = bool(args.out) or not args.grid
    progress = _Progress(len(tasks), args.quiet, stderr)
    rows: list[dict[str, Any]] = []
    try:
        n_worlds = len(positions)
        for i, row in enumerate(_run_tasks(tasks, jobs)):
            rows.append(row)
            progress.update(row)
            if write_rows:
                out.write(_dumps(row) + "\n")
                out.flush()
            if (i + 1) % n_worlds == 0:  # a cell is complete
                cell_rows = rows[-n_worlds:]
                s = summarize(cell_rows)
                mode, v, ds = cells[i // n_worlds]
                s.update({"mode": mode, "v_max": v, "safe_distance": ds, "set": settings})
                if write_rows:
                    out.write(_dumps(s) + "\n")
                    out.flush()
                if args.grid and not args.quiet:
                    progress.note(summary_line(s, f"barn {mode} v={v:g} ds={ds:g}"))
    finally:
        progress.close()
        if out is not stdout:
            out.close()
    if args.grid:
        sel = args.worlds or "all"
        fname = (
            f"generated worlds (seed {args.seed or 0})"
            if args.generate is not None
            else Path(args.worlds_file or "worlds.json").name
        )
        sets = ", ".join(f"{k}={v!r}" for k, v in settings.items()) or "none"
        title = (
            f"BARN: {len(positions)} worlds ({sel}) of {fname}; Jackal footprint (2 circles "
            f"r 0.25 m at x +-0.127 m), a_max {BARN_A_MAX} m/s^2, "
            f"goal tolerance {BARN_GOAL_TOLERANCE:g} m, {BARN_MAX_TIME:g} s; --set: {sets}"
        )
        modes = list(dict.fromkeys(c[0] for c in cells))
        stdout.write(grid_markdown(rows, modes=modes, title=title))
        stdout.flush()
    if not args.quiet:
        wall = _time.perf_counter() - t0
        print(
            summary_line(summarize(rows), "barn total" if args.grid else "barn")
            + f"; wall {wall:.1f} s, {jobs} jobs",
            file=stderr,
        )
    return EXIT_OK


def main(
    argv: Sequence[str] | None = None,
    *,
    prog: str = "fuzzyavoid bench",
    stdout: TextIO | None = None,
    stderr: TextIO | None = None,
) -> int:
    """Run ``bench`` with ``argv`` (default ``sys.argv[1:]``); returns the exit status."""
    stdout = sys.stdout if stdout is None else stdout
    stderr = sys.stderr if stderr is None else stderr
    parser = _parser(prog)
    try:
        args = parser.parse_args(None if argv is None else list(argv))
    except SystemExit as e:  # --help, or a usage error already printed
        return int(e.code) if isinstance(e.code, int) else EXIT_BAD_INPUT
    try:
        if args.benchmark == "barn":
            return _cmd_barn(args, stdout, stderr)
        if args.benchmark == "people":
            from fuzzyavoid.people import main_people

            return main_people(args, stdout, stderr)
        parser.print_help(stdout)
        return EXIT_BAD_INPUT
    except _Failure as e:
        print(f"error: {e}", file=stderr)
        return EXIT_BAD_INPUT
    except BrokenPipeError:  # e.g. piped into head
        return EXIT_OK
    except KeyboardInterrupt:
        print("error: interrupted", file=stderr)
        return 130
    except Exception as e:  # noqa: BLE001 - one line, no traceback, for any failure
        if os.environ.get("FUZZYAVOID_TRACEBACK"):
            raise
        print(f"error: {type(e).__name__}: {' '.join(str(e).split())}", file=stderr)
        return EXIT_ERROR


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main(prog="python -m fuzzyavoid.bench"))
