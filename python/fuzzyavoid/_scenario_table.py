"""Reading and writing scenario tables: :class:`ScenarioError`, a table being validated
(:class:`_Table`, which names the key path of every problem and rejects unknown keys), the
number checks, and the TOML writer of :meth:`fuzzyavoid.Scenario.to_toml`. No scenario
semantics: those are in :mod:`fuzzyavoid.scenario` and its parser.
"""

from __future__ import annotations

import datetime as _dt
import json
import math
from collections.abc import Mapping, Sequence
from typing import Any, Callable

from ._polygons import Point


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


class _Table:
    """A table being validated: reads keys, remembers which were used, rejects the rest."""

    def __init__(self, d: Any, path: str) -> None:
        if not isinstance(d, Mapping):
            raise ScenarioError(path or "scenario", f"expected a table, got {_toml_type(d)}")
        self.d: Mapping[str, Any] = d
        self.path = path
        self.used: set[str] = set()

    def key(self, k: str) -> str:
        """The key path of ``k`` in this table."""
        return f"{self.path}.{k}" if self.path else k

    def has(self, k: str) -> bool:
        """Whether ``k`` is present."""
        return k in self.d

    def raw(self, k: str, default: Any = None, *, required: bool = False) -> Any:
        """The value of ``k``; ``default`` when absent unless ``required``."""
        self.used.add(k)
        if k not in self.d:
            if required:
                raise ScenarioError(self.key(k), "missing")
            return default
        return self.d[k]

    def number(self, k: str, default: float | None = None, *, required: bool = False) -> float:
        """A finite number (integer or float)."""
        v = self.raw(k, default, required=required)
        return _number(v, self.key(k))

    def integer(self, k: str, default: int) -> int:
        """An integer (an integral float is accepted)."""
        v = self.raw(k, default)
        key = self.key(k)
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise ScenarioError(key, f"expected an integer, got {_toml_type(v)}")
        if isinstance(v, float):
            if not v.is_integer():
                raise ScenarioError(key, f"expected an integer, got {_fmt(v)}")
            v = int(v)
        return int(v)

    def boolean(self, k: str, default: bool) -> bool:
        """A boolean."""
        v = self.raw(k, default)
        if not isinstance(v, bool):
            raise ScenarioError(self.key(k), f"expected true or false, got {_toml_type(v)}")
        return v

    def string(self, k: str, default: str | None = None, *, required: bool = False) -> str:
        """A string."""
        v = self.raw(k, default, required=required)
        if not isinstance(v, str):
            raise ScenarioError(self.key(k), f"expected a string, got {_toml_type(v)}")
        return v

    def angle(self, k: str, default: float) -> float:
        """An angle in radians, given as ``k`` (radians) or ``k_deg`` (degrees), not both."""
        if self.has(k) and self.has(f"{k}_deg"):
            raise ScenarioError(self.key(k), f"give {k} (radians) or {k}_deg (degrees), not both")
        if self.has(f"{k}_deg"):
            self.used.add(k)
            return math.radians(self.number(f"{k}_deg"))
        self.used.add(f"{k}_deg")
        return self.number(k, default)

    def angle_key(self, k: str) -> str:
        """The key path under which angle ``k`` was given (for messages)."""
        return self.key(f"{k}_deg") if self.has(f"{k}_deg") else self.key(k)

    def point(self, k: str, default: Point | None = None, *, required: bool = False) -> Point:
        """An ``[x, y]`` pair of finite numbers."""
        v = self.raw(k, default, required=required)
        return _pair(v, self.key(k))

    def table(self, k: str) -> _Table:
        """A sub-table (empty when absent)."""
        return _Table(self.raw(k, {}), self.key(k))

    def array(self, k: str, default: Any = None, *, required: bool = False) -> list[Any]:
        """An array."""
        v = self.raw(k, default, required=required)
        if not isinstance(v, (list, tuple)):
            raise ScenarioError(self.key(k), f"expected an array, got {_toml_type(v)}")
        return list(v)

    def finish(self, allowed: Sequence[str] | None = None, what: str = "") -> None:
        """Reject every key that was not read (or is not in ``allowed``)."""
        ok = set(self.used if allowed is None else allowed)
        unknown = [k for k in self.d if k not in ok]
        if unknown:
            allowed_list = ", ".join(sorted(ok)) if ok else "none"
            others = f" (also unknown: {', '.join(unknown[1:])})" if len(unknown) > 1 else ""
            where = f"unknown key{what}" if self.path else f"unknown top-level key{what}"
            raise ScenarioError(
                self.key(unknown[0]), f"{where}{others}; allowed keys: {allowed_list}"
            )


def _number(v: Any, key: str) -> float:
    """A finite number (not a boolean), as float."""
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ScenarioError(key, f"expected a number, got {_toml_type(v)}")
    x = float(v)
    if not math.isfinite(x):
        raise ScenarioError(key, f"must be finite, got {_fmt(x)}")
    return x


def _pair(v: Any, key: str) -> Point:
    """An ``[x, y]`` array of two finite numbers."""
    if not isinstance(v, (list, tuple)):
        raise ScenarioError(key, f"expected an array [x, y] of 2 numbers, got {_toml_type(v)}")
    if len(v) != 2:
        raise ScenarioError(key, f"expected an array [x, y] of 2 numbers, got {len(v)} elements")
    return (_number(v[0], f"{key}[0]"), _number(v[1], f"{key}[1]"))


def _check(
    key: str, value: float, ok: Callable[[float], bool], rule: str, *, angle: bool = False
) -> float:
    """Return ``value`` if ``ok(value)``, else raise ``<key>: must be <rule>, got <value>``.

    ``angle``: ``value`` is an angle in radians, shown as the user wrote it: in degrees under
    a ``_deg`` key, else in radians with the degrees beside it."""
    if not ok(value):
        if angle and key.endswith("_deg"):
            got = _fmt(_deg(value))
        elif angle:
            got = f"{_fmt(value)} rad ({_fmt(_deg(value))} deg)"
        else:
            got = _fmt(value)
        raise ScenarioError(key, f"must be {rule}, got {got}")
    return value


def _deg(rad: float) -> float:
    """Radians to degrees, rounded to 12 significant digits so that values written in degrees
    (60 -> 1.0471975511965976 rad) come back exactly."""
    return float(f"{math.degrees(rad):.12g}")


def _positive(key: str, v: float, *, angle: bool = False) -> float:
    """``v > 0``."""
    return _check(key, v, lambda x: x > 0.0, "> 0", angle=angle)


def _non_negative(key: str, v: float) -> float:
    """``v >= 0``."""
    return _check(key, v, lambda x: x >= 0.0, ">= 0")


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
