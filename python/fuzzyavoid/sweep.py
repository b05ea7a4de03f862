"""Parameter sweeps over many episodes: ``fuzzyavoid sweep`` and :func:`fuzzyavoid.sweep`
(``docs/sweep.md`` gives the whole syntax with examples)::

    fuzzyavoid sweep SOURCE... [--set KEY=V1,V2,...]... [--seeds 0..19] [--jobs N]
                     [--backend local|ray] [--address HOST:PORT] [--out FILE.jsonl] [--resume]
                     [--parquet] [--report] [--plot FILE.png] [--worlds-file PATH] [--quiet]

A SOURCE is a scenario file (``my-world.toml``), a glob of them (``'worlds/*.toml'``), a
built-in name (``paper-4.2``), ``barn`` (every BARN world, the episode of ``fuzzyavoid bench
barn`` at its defaults: v_max 0.5 m/s, d_s 0.1 m, default mode), ``barn:SEL`` (a selection:
``barn:0:50`` the first 50, ``barn:0,2,4`` or ``barn:0..48`` by world index, inclusive) or
``generate:N[:SEED]`` (N BARN-like worlds of :mod:`fuzzyavoid.worldgen`, generator seed 0 by
default). The grid is the product of every ``--set`` (scenario keys as dotted paths, values as
TOML, split at top-level commas) and ``--seeds`` (``sensor.seed``; ``0..19`` inclusive, ``7``,
``1,3,5``), run for every scenario. An unknown key, a value of the wrong type, an empty grid or
a malformed range is an error before anything runs.

Each episode is one JSON object on a line of ``--out`` (stdout without it), written and flushed
as it finishes: ``scenario`` (the file as given, the built-in name, ``barn:<index>`` or the
generated world's index), ``params`` (the swept keys and values), ``seed`` (None without
``--seeds``: the scenario's own), ``outcome``, ``time`` [s], ``min_clearance`` [m],
``path_length`` [m], for BARN worlds ``optimal_time`` [s] and ``metric``, every other scalar of
the result, and last ``wall_time`` [s] (the episode's wall-clock time, the only field that
differs between runs). A scenario that cannot be read or built, or an episode that raises, is a
row with ``outcome = "error"`` and an ``error`` message. When the sweep completes the file is
in the grid's order (rewritten if the episodes finished in another; so it does not depend on
the backend or the number of jobs) and a CSV is written beside it (Parquet too with
``--parquet``). ``--resume`` keeps the rows already in the file (by scenario, params and seed)
and runs only the others; a cut last line is dropped. Ctrl-C stops the workers, leaves only
whole lines and exits 130.

Import names from this module (``from fuzzyavoid.sweep import parse_seeds``): the package's
``fuzzyavoid.sweep`` is the function.

Exit status: 0 the episodes ran (whatever their outcomes); 2 bad arguments; 3 an optional
package asked for is missing (matplotlib, Ray, pyarrow); 130 interrupted; 1 unexpected failure.
"""

from __future__ import annotations

import dataclasses
import glob as _glob
import importlib.resources
import json
import os
import sys
import time as _time
from collections.abc import Generator, Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any, Callable, TextIO

from fuzzyavoid import sim as _sim
from fuzzyavoid.barn import WorldsFileError, barn_metric, load_worlds, optimal_time
from fuzzyavoid.bench import (
    _apply_set,
    _json_number,
    _result_scalars,
    barn_scenario_dict,
    parse_set,
    parse_worlds,
)
from fuzzyavoid.scenario import Scenario, ScenarioError, builtin_names

if sys.version_info >= (3, 11):
    import tomllib as _toml
else:  # pragma: no cover - exercised on Python < 3.11 only
    import tomli as _toml

__all__ = [
    "Episode",
    "MissingExtraError",
    "ROW_KEYS",
    "episode_key",
    "expand_sources",
    "grid",
    "parse_seeds",
    "parse_set_values",
    "read_rows",
    "run_episode",
    "sweep",
    "tasks",
]

#: Leading keys of a row, in order (BARN rows add ``optimal_time`` and ``metric`` after these;
#: the result's other scalars follow, ``wall_time`` [s] is last).
ROW_KEYS: tuple[str, ...] = (
    "scenario",
    "params",
    "seed",
    "outcome",
    "time",
    "min_clearance",
    "path_length",
)

#: The largest seed the scenario format takes (``sensor.seed``: 0..2^63-1).
MAX_SEED = 2**63 - 1
_SEED_KEY = "sensor.seed"
_GLOB_CHARS = frozenset("*?[")


class MissingExtraError(ImportError):
    """An optional package that was asked for is not installed; ``str(error)`` is one line
    naming the extra to install (``pip install 'fuzzyavoid[ray]'``)."""


# --------------------------------------------------------------------------------------------
# The grid: --set and --seeds


def _split_top_level(text: str) -> list[str]:
    """Split ``text`` at the commas outside brackets, braces and quoted strings."""
    parts: list[str] = []
    depth = 0
    quote = ""
    start = 0
    i = 0
    while i < len(text):
        ch = text[i]
        if quote:
            if ch == "\\" and quote == '"':
                i += 1
            elif ch == quote:
                quote = ""
        elif ch in "\"'":
            quote = ch
        elif ch in "[{":
            depth += 1
        elif ch in "]}":
            depth -= 1
        elif ch == "," and depth == 0:
            parts.append(text[start:i])
            start = i + 1
        i += 1
    parts.append(text[start:])
    return parts


def parse_set_values(items: Iterable[str]) -> dict[str, list[Any]]:
    """Parse ``--set`` arguments ``"section.key=V1,V2,..."`` into ``{"section.key": [V1, ...]}``
    (keys in the order given). The values are split at top-level commas (``[[1, 2], [3, 4]]``
    is one value) and each read as :func:`fuzzyavoid.bench.parse_set` reads one (TOML, else a
    bare string). Raises ``ValueError`` starting with ``set`` for an item without ``=``, no
    value, an empty value between commas or a key given twice."""
    out: dict[str, list[Any]] = {}
    for item in items:
        key, sep, raw = str(item).partition("=")
        key = key.strip()
        if not sep or not key or any(not part for part in key.split(".")):
            raise ValueError(f"set: {item!r}: expected SECTION.KEY=V1,V2,...")
        if key in out:
            raise ValueError(f"set: {key} is given twice (put all its values in one --set)")
        if not raw.strip():
            raise ValueError(f"set: {key}= has no values: the grid would be empty")
        values = []
        for part in _split_top_level(raw):
            if not part.strip():
                raise ValueError(f"set: {item!r}: an empty value between commas")
            values.append(parse_set([f"{key}={part}"])[key])
        out[key] = values
    return out


def _set_arg(set: Mapping[str, Any] | Sequence[str] | None) -> dict[str, list[Any]]:
    """The ``set`` argument of :func:`sweep` as ``{key: [values]}``: ``--set`` strings, or a
    mapping of a key to its list of values (a value that is not a list or tuple is the one
    value)."""
    if set is None:
        return {}
    if isinstance(set, str):
        return parse_set_values([set])
    if not isinstance(set, Mapping):
        if not all(isinstance(s, str) for s in set):
            raise TypeError("set: expected a mapping {key: [values]} or KEY=V1,V2 strings")
        return parse_set_values(set)
    out: dict[str, list[Any]] = {}
    for key, values in set.items():
        if not isinstance(key, str) or not key or any(not p for p in key.split(".")):
            raise ValueError(f"set: {key!r}: expected a dotted scenario key (section.key)")
        vals = list(values) if isinstance(values, (list, tuple)) else [values]
        if not vals:
            raise ValueError(f"set: {key} has no values: the grid would be empty")
        out[key] = vals
    return out


def _seed(text: str, spec: str) -> int:
    """One seed of a ``--seeds`` spec."""
    t = text.strip()
    if not t.isdigit():
        raise ValueError(f"seeds: {spec!r}: {t!r} is not a whole number >= 0")
    n = int(t)
    if n > MAX_SEED:
        raise ValueError(f"seeds: {spec!r}: {n} is beyond 2^63-1")
    return n


def parse_seeds(spec: str | int | Iterable[int] | None) -> list[int] | None:
    """The seeds of ``--seeds``: ``"0..19"`` (inclusive), ``"7"``, ``"1,3,5"``, a mix
    (``"0..4,10"``), an int or an iterable of ints; None gives None (each scenario keeps its
    own ``sensor.seed``). Raises ``ValueError`` starting with ``seeds`` for a malformed or
    descending range, a negative or non-integer seed, a seed given twice or no seed, and
    ``TypeError`` for a value of another type."""
    if spec is None:
        return None
    if isinstance(spec, bool):
        raise TypeError("seeds: expected a range 'A..B', numbers or ints, got bool")
    if isinstance(spec, int):
        seeds = [_seed(str(spec), str(spec))]
    elif isinstance(spec, str):
        seeds = []
        for part in spec.split(","):
            lo, dots, hi = part.partition("..")
            if not dots:
                seeds.append(_seed(part, spec))
                continue
            a, b = _seed(lo, spec), _seed(hi, spec)
            if b < a:
                raise ValueError(f"seeds: {spec!r}: the range {a}..{b} is empty (need A <= B)")
            seeds.extend(range(a, b + 1))
    else:
        try:
            items = list(spec)
        except TypeError:
            msg = f"seeds: expected a range 'A..B', numbers or ints, got {spec!r}"
            raise TypeError(msg) from None
        if not all(isinstance(s, int) and not isinstance(s, bool) for s in items):
            raise TypeError(f"seeds: expected whole numbers, got {items!r}")
        seeds = [_seed(str(s), str(items)) for s in items]
    if not seeds:
        raise ValueError("seeds: no seed: the grid would be empty")
    seen: set[int] = set()
    for seed in seeds:
        if seed in seen:
            raise ValueError(f"seeds: {seed} is given twice")
        seen.add(seed)
    return seeds


def grid(settings: Mapping[str, Sequence[Any]]) -> list[dict[str, Any]]:
    """The product of the values of every key, the first key varying slowest: ``{"a": [1, 2],
    "b": [3]}`` gives ``[{"a": 1, "b": 3}, {"a": 2, "b": 3}]``; no key gives ``[{}]``."""
    cells: list[dict[str, Any]] = [{}]
    for key, values in settings.items():
        cells = [{**c, key: v} for c in cells for v in values]
    return cells


#: The scenario the keys and values of a grid are checked on before anything runs.
_CHECK_SCENARIO: dict[str, Any] = {
    "obstacles": [],
    "start": {"position": [0.0, 0.0], "yaw_deg": 0.0},
    "goal": {"position": [5.0, 0.0]},
}


def _check_grid(settings: Mapping[str, Sequence[Any]], seeds: list[int] | None) -> None:
    """Raise ``ValueError`` starting with ``set`` for a key the scenario format does not have,
    a value of the wrong type for its key, or a table that cannot be set: each value is
    written into a small scenario and parsed (the scenario parser's own messages). Errors
    that depend on the scenario (a start pose given twice, a threshold against the footprint)
    are left to the episodes' error rows."""
    if seeds is not None and _SEED_KEY in settings:
        raise ValueError(f"set: {_SEED_KEY} is swept by seeds (--seeds), not by set")
    for key, values in settings.items():
        for value in values:
            try:
                Scenario.from_dict(_with_settings(_CHECK_SCENARIO, {key: value}), source="--set")
            except ScenarioError as e:
                own = e.key == key and e.problem.startswith("expected")
                if "unknown" in e.problem or "cannot set" in e.problem or own:
                    raise ValueError(f"set: {key}={value!r}: {e}") from None


def _with_settings(base: Mapping[str, Any], settings: Mapping[str, Any]) -> dict[str, Any]:
    """A copy of the TOML-shaped ``base`` with ``settings`` (``{"a.b": value}``) written in;
    only the tables on the keys' paths are copied (``base`` itself is not changed)."""
    d = dict(base)
    for dotted in settings:
        parts = dotted.split(".")
        node = d
        for part in parts[:-1]:
            child = node.get(part)
            if not isinstance(child, Mapping):
                break
            node[part] = dict(child)
            node = node[part]
    _apply_set(d, settings)
    return d


# --------------------------------------------------------------------------------------------
# Sources and episodes


@dataclasses.dataclass(frozen=True)
class Episode:
    """One episode of a sweep: the ``scenario`` label of its row, the TOML-shaped ``base``
    dict of the scenario (None when it could not be read: ``error`` says why), the swept
    ``params`` written over it, the ``seed`` (``sensor.seed``; None keeps the scenario's),
    ``optimal_time`` [s] (BARN worlds; None otherwise) and the ``source`` named in errors."""

    scenario: str
    base: Mapping[str, Any] | None
    params: Mapping[str, Any]
    seed: int | None
    optimal_time: float | None = None
    error: str | None = None
    source: str = ""


@dataclasses.dataclass(frozen=True)
class _Source:
    """A scenario of the sweep before the grid: label, base dict or error, BARN optimal time."""

    label: str
    base: Mapping[str, Any] | None
    error: str | None = None
    optimal_time: float | None = None


def _barn_sources(data: Mapping[str, Any], sel: str | None, spec: str) -> list[_Source]:
    """The BARN-shaped worlds ``data`` (a worlds file or generated) selected by ``sel``."""
    header = {k: v for k, v in data.items() if k != "worlds"}
    worlds = data["worlds"]
    indices = [w["index"] for w in worlds]
    if sel is not None and ".." in sel:
        wanted: list[int] = []
        for part in sel.split(","):
            lo, dots, hi = part.partition("..")
            try:
                a, b = int(lo), int(hi) if dots else int(lo)
            except ValueError:
                raise ValueError(f"sources: {spec!r}: expected world indices A..B") from None
            if b < a:
                raise ValueError(f"sources: {spec!r}: the range {a}..{b} is empty")
            wanted += [i for i in indices if isinstance(i, int) and a <= i <= b]
        if not wanted:
            raise ValueError(f"sources: {spec!r}: selects no world")
        sel = ",".join(str(i) for i in wanted)
    try:
        positions = parse_worlds(sel, indices)
    except ValueError as e:
        raise ValueError(f"sources: {spec!r}: {str(e).replace('--worlds', 'worlds')}") from None
    out = []
    for p in positions:
        w = worlds[p]
        label = f"barn:{w['index']}" if isinstance(w["index"], int) else str(w["index"])
        out.append(_Source(label, barn_scenario_dict(w, header), None, optimal_time(w, header)))
    return out


def _generated(spec: str, rest: str) -> list[_Source]:
    """``generate:N[:SEED]``."""
    from fuzzyavoid.worldgen import generate_worlds

    n_text, _, seed_text = rest.partition(":")
    if not n_text.strip().isdigit() or (seed_text and not seed_text.strip().isdigit()):
        raise ValueError(f"sources: {spec!r}: expected generate:N or generate:N:SEED")
    try:
        data = generate_worlds(int(n_text), int(seed_text or 0))
    except ValueError as e:
        raise ValueError(f"sources: {spec!r}: {e}") from None
    return _barn_sources(data, None, spec)


def _file_source(path: str) -> _Source:
    """A scenario file: its TOML dict, or the scenario parser's message when it cannot be read."""
    try:
        return _Source(path, _toml.loads(Path(path).read_bytes().decode("utf-8")))
    except (OSError, UnicodeDecodeError, _toml.TOMLDecodeError):
        try:  # the same failure, with the parser's one-line message
            Scenario.from_file(path)
        except ScenarioError as e:
            return _Source(path, None, str(e))
        raise  # pragma: no cover - the parser read what we could not


def _builtin_source(name: str) -> _Source:
    """A built-in scenario's TOML dict."""
    res = importlib.resources.files("fuzzyavoid").joinpath("scenarios").joinpath(f"{name}.toml")
    return _Source(name, _toml.loads(res.read_text(encoding="utf-8")))


def expand_sources(
    specs: str | Sequence[str], worlds_file: str | Path | None = None
) -> list[_Source]:
    """The scenarios of ``specs`` (see the module docstring), duplicates dropped (first kept).
    Raises ``ValueError`` starting with ``sources`` for no source, a glob that matches no file,
    a name that is neither a file nor a built-in, a bad ``barn:`` selection or ``generate:``
    count, and a missing or bad BARN worlds file (``worlds_file``, else the default paths of
    :func:`fuzzyavoid.barn.default_worlds_paths`)."""
    if isinstance(specs, (str, Path)):
        specs = [str(specs)]
    if not specs:
        raise ValueError("sources: no scenario given (files, globs, built-in names, barn, ...)")
    out: list[_Source] = []
    worlds: dict[str, Any] | None = None
    names = set(builtin_names())
    for spec in (str(s) for s in specs):
        head, colon, rest = spec.partition(":")
        if head == "barn" and (not colon or not Path(spec).exists()):
            if worlds is None:
                try:
                    worlds = load_worlds(worlds_file)
                except WorldsFileError as e:
                    raise ValueError(f"sources: {spec}: {e}") from None
            out += _barn_sources(worlds, rest if colon else None, spec)
        elif head == "generate" and colon and not Path(spec).exists():
            out += _generated(spec, rest)
        elif _GLOB_CHARS & set(spec) and not Path(spec).exists():
            paths = sorted(_glob.glob(spec, recursive=True))
            if not paths:
                raise ValueError(f"sources: {spec!r} matches no file")
            out += [_file_source(p) for p in paths]
        elif Path(spec).exists() or spec.endswith(".toml") or os.sep in spec:
            if not Path(spec).exists():
                raise ValueError(f"sources: {spec}: no such file")
            out.append(_file_source(spec))
        elif spec in names:
            out.append(_builtin_source(spec))
        else:
            raise ValueError(
                f"sources: {spec!r}: no such file or built-in scenario ('fuzzyavoid scenarios' "
                "lists them; barn, barn:SEL and generate:N[:SEED] are the world sets)"
            )
    unique: dict[str, _Source] = {}
    for s in out:
        unique.setdefault(s.label, s)
    return list(unique.values())


def tasks(
    sources: Sequence[_Source], settings: Mapping[str, Sequence[Any]], seeds: list[int] | None
) -> list[Episode]:
    """Every episode: for each cell of :func:`grid` (in order), each source, each seed."""
    return [
        Episode(s.label, s.base, cell, seed, s.optimal_time, s.error, s.label)
        for cell in grid(settings)
        for s in sources
        for seed in (seeds if seeds is not None else [None])
    ]


def episode_key(row: Mapping[str, Any] | Episode) -> tuple[str, str, Any]:
    """The key of a row or :class:`Episode` (scenario, params, seed), as ``--resume`` uses."""
    if isinstance(row, Episode):
        scenario, params, seed = row.scenario, row.params, row.seed
    else:
        scenario, params, seed = str(row.get("scenario")), row.get("params") or {}, row.get("seed")
    return (scenario, json.dumps(params, sort_keys=True, default=str), seed)


def run_episode(ep: Episode) -> dict[str, Any]:
    """Run one episode and return its row (see the module docstring). Never raises for a
    scenario that cannot be built or an episode that fails: that is a row with ``outcome =
    "error"`` and ``error``."""
    t0 = _time.perf_counter()
    row: dict[str, Any] = {
        "scenario": ep.scenario,
        "params": dict(ep.params),
        "seed": ep.seed,
        "outcome": "error",
        "time": None,
        "min_clearance": None,
        "path_length": None,
    }
    if ep.optimal_time is not None:
        row.update(optimal_time=ep.optimal_time, metric=0.0)
    try:
        if ep.base is None:
            raise ScenarioError("", ep.error or "no scenario")
        settings = dict(ep.params)
        if ep.seed is not None:
            settings[_SEED_KEY] = ep.seed
        d = _with_settings(ep.base, settings)
        result = _sim.run(Scenario.from_dict(d, source=ep.source))
    except ScenarioError as e:
        row["error"] = str(e)
    except Exception as e:  # noqa: BLE001 - a failing episode is a row, not the end
        row["error"] = f"{type(e).__name__}: {' '.join(str(e).split())}"
    else:
        row["outcome"] = str(result.outcome)
        row["time"] = _json_number(result.time)
        row["min_clearance"] = _json_number(result.min_clearance)
        row["path_length"] = _json_number(result.path_length)
        if ep.optimal_time is not None:
            row["metric"] = barn_metric(bool(result.reached), float(result.time), ep.optimal_time)
        for k, v in _result_scalars(result).items():
            row.setdefault(k, v)
        del result  # its arrays (trajectory, map) are freed within the episode's wall time
    row["wall_time"] = _time.perf_counter() - t0
    return row


# --------------------------------------------------------------------------------------------
# The output file


def _dumps(row: Mapping[str, Any]) -> str:
    """One JSON line."""
    return json.dumps(row, allow_nan=False, default=str)


def read_rows(path: str | Path, *, repair: bool = False) -> list[dict[str, Any]]:
    """The rows of a sweep's JSONL file (none when it does not exist). The last line is left
    out when it is not a JSON object (a write cut short: without its newline, or cut), and
    with ``repair`` it is cut from the file too; blank lines are skipped. Raises
    ``ValueError`` starting with ``out`` for a bad line before the last."""
    p = Path(path)
    if not p.exists():
        return []
    data = p.read_bytes()
    lines = data.split(b"\n")
    if lines and not lines[-1]:
        lines.pop()  # the file ends with a newline
    rows: list[dict[str, Any]] = []
    good = 0  # bytes of the lines kept
    for i, line in enumerate(lines):
        if line.strip():
            try:
                row = json.loads(line)
            except ValueError:
                row = None
            if not isinstance(row, dict):
                if i == len(lines) - 1:
                    break
                raise ValueError(f"out: {p} line {i + 1} is not a JSON object; fix or remove it")
            rows.append(row)
        good += len(line) + 1
    if repair and good < len(data):
        with open(p, "r+b") as f:
            f.truncate(good)
    elif repair and data and not data.endswith(b"\n"):
        with open(p, "ab") as f:
            f.write(b"\n")  # a whole last row without its newline: the next row goes after it
    return rows


def _write_rows(path: Path, rows: Sequence[Mapping[str, Any]]) -> None:
    """Replace the file with ``rows`` (through a temporary file beside it)."""
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text("".join(_dumps(r) + "\n" for r in rows), encoding="utf-8")
    os.replace(tmp, path)


# --------------------------------------------------------------------------------------------
# The sweep


def _jobs(jobs: int | None) -> int:
    """The number of processes: ``jobs``, or every core this process may use."""
    if jobs is None:
        try:
            return len(os.sched_getaffinity(0))
        except AttributeError:  # pragma: no cover - not on Linux
            return os.cpu_count() or 1
    if isinstance(jobs, bool) or not isinstance(jobs, int):
        raise TypeError(f"jobs: expected an int, got {type(jobs).__name__}")
    if jobs < 1:
        raise ValueError(f"jobs: must be >= 1, got {jobs}")
    return jobs


def sweep(
    sources: str | Sequence[str],
    *,
    set: Mapping[str, Any] | Sequence[str] | None = None,
    seeds: str | int | Iterable[int] | None = None,
    jobs: int | None = None,
    backend: str = "local",
    address: str | None = None,
    out: str | Path | None = None,
    resume: bool = False,
    worlds_file: str | Path | None = None,
    csv: bool = True,
    parquet: bool = False,
    progress: bool = False,
    on_row: Callable[[dict[str, Any]], None] | None = None,
    _stdout: TextIO | None = None,
    _stderr: TextIO | None = None,
) -> list[dict[str, Any]]:
    """Run every episode of the grid and return their rows in the grid's order (see the
    module docstring and ``docs/sweep.md``).

    ``sources``: scenario files, globs, built-in names, ``barn``, ``barn:SEL``,
    ``generate:N[:SEED]``; ``set``: ``{"controller.safe_distance": [0.05, 0.1]}`` or
    ``["controller.safe_distance=0.05,0.1"]``; ``seeds``: ``"0..19"``, an int or ints
    (``sensor.seed``); ``jobs``: processes, or Ray tasks in flight (None: every usable core;
    with Ray the cluster's CPUs); ``backend``: ``"local"`` or ``"ray"`` (``address``: an
    existing cluster, ``"auto"`` or ``HOST:PORT``; None starts a local Ray); ``out``: the JSONL
    file; ``resume``: keep the rows ``out`` holds and run the others; ``csv`` / ``parquet``:
    the tables written beside ``out`` at the end; ``progress``: a progress bar on stderr;
    ``on_row``: called with each new row once it is written.

    Raises ``ValueError`` / ``TypeError`` starting with the argument's name for bad input,
    :class:`MissingExtraError` when Ray or pyarrow is asked for and missing, and lets
    ``KeyboardInterrupt`` through after stopping the workers (the file then holds whole lines
    only).
    """
    from fuzzyavoid import sweep_backends as _backends
    from fuzzyavoid.sweep_report import Progress, write_tables

    if backend not in ("local", "ray"):
        raise ValueError(f"backend: must be 'local' or 'ray', got {backend!r}")
    if address is not None and backend != "ray":
        raise ValueError("address: only with backend 'ray'")
    n_jobs = _jobs(jobs)
    settings = _set_arg(set)
    seed_list = parse_seeds(seeds)
    _check_grid(settings, seed_list)
    if resume and out is None:
        raise ValueError("resume: needs out (the file to go on with)")
    if parquet and out is None:
        raise ValueError("parquet: needs out (the table is written beside it)")
    if parquet:
        _backends.require("pyarrow", "Parquet needs pyarrow: pip install pyarrow")
    episodes = tasks(expand_sources(sources, worlds_file), settings, seed_list)
    ray_mod = _backends.import_ray() if backend == "ray" else None
    path = Path(out) if out is not None else None
    keys = [episode_key(ep) for ep in episodes]
    rows: dict[tuple[str, str, Any], dict[str, Any]] = {}
    before: list[dict[str, Any]] = []  # the file's rows, kept by --resume
    if path is not None and resume:
        before = read_rows(path, repair=True)
        for r in before:
            rows.setdefault(episode_key(r), r)
    file_keys = [episode_key(r) for r in before]  # the rows in the file, in its order
    todo = [i for i, k in enumerate(keys) if k not in rows]
    sink: TextIO | None = _stdout
    if path is not None:
        try:
            sink = open(path, "a" if resume else "w", encoding="utf-8")  # closed below
        except OSError as e:
            raise ValueError(f"out: {path}: {e.strerror or e}") from None
    bar: Progress | None = None
    results: Generator[tuple[int, dict[str, Any]], None, None] | None = None
    try:
        run = [episodes[i] for i in todo]
        if ray_mod is not None and run:  # nothing left to run: no cluster to start
            started = _backends.start_ray(ray_mod, n_jobs if jobs is not None else None, address)
            results = _backends.run_ray(run, jobs and n_jobs, ray_mod, shutdown=started)
        else:
            results = _backends.run_local(run, n_jobs)
        bar = Progress(len(run), len(episodes) - len(run), quiet=not progress, stream=_stderr)
        for j, row in results:
            key = keys[todo[j]]
            rows[key] = row
            if sink is not None:
                sink.write(_dumps(row) + "\n")
                sink.flush()
                file_keys.append(key)
            bar.update(row)
            if on_row is not None:
                on_row(row)
    finally:
        if bar is not None:
            bar.close()
        if results is not None:
            results.close()  # stops the workers when the loop did not finish
        if path is not None and sink is not None:
            sink.close()
    ordered = [rows[k] for k in keys]
    if path is None:
        return ordered
    if file_keys != keys:  # finished out of order, or other rows in the file: the grid's order
        mine = frozenset(keys)
        other = [r for r, k in zip(before, file_keys) if k not in mine]
        _write_rows(path, ordered + other)
    if csv or parquet:
        write_tables(ordered, path, csv=csv, parquet=parquet)
    return ordered
