"""Scenario tables in Python: :class:`ScenarioError`, the TOML type names of values, and the
TOML writer of :meth:`fuzzyavoid.Scenario.to_toml`. The parsing and its checks are native
(the crate's ``scenario`` module).
"""

from __future__ import annotations

import datetime as _dt
import json
import math
from collections.abc import Mapping
from typing import Any


class ScenarioError(ValueError):
    """A scenario that cannot be used: a bad file, a bad value, a missing or unknown key.

    ``str(error)`` is one line, ``"<key path>: <problem>"`` (for example
    ``obstacles[2].radius: must be > 0, got -0.3``). ``source`` names the file or built-in
    scenario it came from (``""`` when unknown); ``key`` is the key path alone.
    """

    def __init__(self, key: str, problem: str, source: str = "") -> None:
        self.key = key
        self.problem = " ".join(problem.split())  # always one line
        self.source = source
        super().__init__(f"{key}: {self.problem}" if key else self.problem)

    def with_source(self, source: str) -> ScenarioError:
        """Return a copy that names ``source``."""
        return ScenarioError(self.key, self.problem, source)


# the error belongs to the scenario format: it is shown as fuzzyavoid.scenario.ScenarioError
ScenarioError.__module__ = "fuzzyavoid.scenario"


def _toml_type(v: Any) -> str:
    """The TOML name of a value's type."""
    if isinstance(v, bool):
        return "boolean"
    if isinstance(v, int):
        return "integer"
    if isinstance(v, float):
        return "float"
    if isinstance(v, str):
        return "string"
    if isinstance(v, Mapping):
        return "table"
    if isinstance(v, (list, tuple)):
        return "array"
    if isinstance(v, (_dt.datetime, _dt.date, _dt.time)):
        return "date/time"
    return type(v).__name__


def _fmt(v: float) -> str:
    """A number for an error message."""
    return repr(v) if isinstance(v, float) else str(v)


def _deg(rad: float) -> float:
    """Radians to degrees, rounded to 12 significant digits so that values written in degrees
    (60 -> 1.0471975511965976 rad) come back exactly."""
    return float(f"{math.degrees(rad):.12g}")


def _toml_value(v: Any) -> str:
    """A value as TOML (inline tables for dicts)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, Mapping):
        return "{ " + ", ".join(f"{_toml_key(k)} = {_toml_value(x)}" for k, x in v.items()) + " }"
    raise TypeError(f"cannot write {type(v).__name__} as TOML")


def _toml_key(k: str) -> str:
    """A bare key when possible, else a quoted one."""
    if k and all(ch.isalnum() or ch in "_-" for ch in k):
        return k
    return json.dumps(k)


def _dump_toml(d: Mapping[str, Any]) -> str:
    """Write a scenario-shaped dict: plain keys, then tables, then arrays of tables."""
    lines: list[str] = []
    tables: list[tuple[str, Mapping[str, Any]]] = []
    arrays: list[tuple[str, list[Mapping[str, Any]]]] = []
    for k, v in d.items():
        if isinstance(v, Mapping):
            tables.append((k, v))
        elif isinstance(v, list) and v and all(isinstance(x, Mapping) for x in v):
            arrays.append((k, v))
        else:
            lines.append(f"{_toml_key(k)} = {_toml_value(v)}")
    for k, t in tables:
        lines.append("")
        lines.append(f"[{_toml_key(k)}]")
        for kk, vv in t.items():
            if isinstance(vv, list) and vv and all(isinstance(x, Mapping) for x in vv):
                lines.append(f"{_toml_key(kk)} = [")
                lines.extend(f"  {_toml_value(x)}," for x in vv)
                lines.append("]")
            else:
                lines.append(f"{_toml_key(kk)} = {_toml_value(vv)}")
    for k, items in arrays:
        for item in items:
            lines.append("")
            lines.append(f"[[{_toml_key(k)}]]")
            lines.extend(f"{_toml_key(kk)} = {_toml_value(vv)}" for kk, vv in item.items())
    return "\n".join(lines) + "\n"
