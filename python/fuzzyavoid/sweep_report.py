"""What a sweep (:mod:`fuzzyavoid.sweep`) shows and leaves: the progress line, the CSV and
Parquet tables beside the JSONL file, and the ``--report``: a table of the outcomes grouped by
the swept keys and a plot of the success and collision rates against each swept key.
"""

from __future__ import annotations

import csv as _csv
import math
import sys
import time as _time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, TextIO

from fuzzyavoid.barn import OUTCOMES

__all__ = [
    "Progress",
    "flatten",
    "group_summaries",
    "plot_report",
    "report_table",
    "write_tables",
]

#: Seconds between two plain progress lines (without tqdm).
PROGRESS_INTERVAL = 5.0


def _duration(seconds: float) -> str:
    """``1h02m``, ``3m05s`` or ``12s``."""
    s = int(round(seconds))
    if s >= 3600:
        return f"{s // 3600}h{s % 3600 // 60:02d}m"
    if s >= 60:
        return f"{s // 60}m{s % 60:02d}s"
    return f"{s}s"


class Progress:
    """The progress of a run of episodes on ``stream`` (stderr): a tqdm bar when tqdm is
    installed (``pip install 'fuzzyavoid[progress]'``), else a line every
    :data:`PROGRESS_INTERVAL` seconds and at the end (:meth:`line`: episodes done of
    ``total``, ``skipped`` more already in the file, the rate [episodes/s], the time left and
    the outcomes so far). Nothing when ``quiet``. ``desc`` names the bar; a subclass changes
    when a plain line is due (:meth:`due`) and what it says (:meth:`line`)."""

    def __init__(
        self,
        total: int,
        skipped: int = 0,
        *,
        quiet: bool = False,
        stream: TextIO | None = None,
        desc: str = "sweep",
    ) -> None:
        self.total = total
        self.skipped = skipped
        self.done = 0
        self.counts: dict[str, int] = {}
        self.quiet = quiet
        self.stream: TextIO = sys.stderr if stream is None else stream
        self.start = _time.monotonic()
        self.last = self.start
        self.bar: Any = None
        if quiet:
            return
        try:
            from tqdm import tqdm  # type: ignore[import-untyped,unused-ignore]  # optional
        except ImportError:
            if skipped:
                print(f"{desc}: {skipped} episodes already in the file", file=self.stream)
        else:
            if skipped:
                desc = f"{desc} ({skipped} done before)"
            self.bar = tqdm(total=total, file=self.stream, unit="episode", desc=desc)

    def tally(self) -> str:
        """The outcomes so far (``reached 9, collided 1``)."""
        return ", ".join(f"{k} {self.counts[k]}" for k in OUTCOMES if k in self.counts)

    def update(self, row: Mapping[str, Any]) -> None:
        """Count one finished episode."""
        self.done += 1
        outcome = str(row.get("outcome"))
        self.counts[outcome] = self.counts.get(outcome, 0) + 1
        if self.quiet:
            return
        if self.bar is not None:
            self.bar.update(1)
            self.bar.set_postfix(
                {k[:4]: self.counts[k] for k in OUTCOMES if k in self.counts}, refresh=False
            )
        elif self.due():
            print(self.line(), file=self.stream)
            self.stream.flush()

    def due(self) -> bool:
        """Whether a plain line is due: :data:`PROGRESS_INTERVAL` after the last, or the end."""
        now = _time.monotonic()
        if now - self.last < PROGRESS_INTERVAL and self.done != self.total:
            return False
        self.last = now
        return True

    def line(self) -> str:
        """The plain progress line."""
        elapsed = _time.monotonic() - self.start
        rate = self.done / elapsed if elapsed > 0 else math.inf
        left = (self.total - self.done) / rate if self.done and rate > 0 else math.nan
        eta = _duration(left) if math.isfinite(left) else "?"
        return (
            f"sweep: {self.done}/{self.total} episodes, {rate:.2f} episodes/s, "
            f"{_duration(elapsed)} elapsed, ETA {eta} ({self.tally() or 'none yet'})"
        )

    def note(self, line: str) -> None:
        """Print a line on the stream without breaking the bar."""
        if self.bar is not None:
            self.bar.write(line, file=self.stream)
        else:
            print(line, file=self.stream)

    def close(self) -> None:
        """Finish the bar."""
        if self.bar is not None:
            self.bar.close()
            self.bar = None


# --------------------------------------------------------------------------------------------
# Tables


def flatten(row: Mapping[str, Any]) -> dict[str, Any]:
    """A row as one level: ``params`` as ``params.<key>``, other dicts as ``<name>.<key>``,
    lists as JSON text."""
    import json

    out: dict[str, Any] = {}
    for k, v in row.items():
        if isinstance(v, Mapping):
            for kk, vv in v.items():
                out[f"{k}.{kk}"] = json.dumps(vv) if isinstance(vv, (list, dict)) else vv
        elif isinstance(v, list):
            out[k] = json.dumps(v)
        else:
            out[k] = v
    return out


def write_tables(
    rows: Sequence[Mapping[str, Any]], jsonl: Path, *, csv: bool = True, parquet: bool = False
) -> list[Path]:
    """Write ``rows`` (:func:`flatten`) as ``<jsonl stem>.csv`` and, with ``parquet``,
    ``<jsonl stem>.parquet`` (pyarrow) beside ``jsonl``; the columns are every key of any
    row, in the order first seen. Returns the paths written."""
    flat = [flatten(r) for r in rows]
    columns = list(dict.fromkeys(k for r in flat for k in r))
    written = []
    if csv:
        path = jsonl.with_suffix(".csv")
        with open(path, "w", encoding="utf-8", newline="") as f:
            w = _csv.DictWriter(f, fieldnames=columns)
            w.writeheader()
            w.writerows(flat)
        written.append(path)
    if parquet:
        import pyarrow as pa  # type: ignore[import-untyped,unused-ignore]
        import pyarrow.parquet as pq  # type: ignore[import-untyped,unused-ignore]

        path = jsonl.with_suffix(".parquet")
        table = pa.table({c: [r.get(c) for r in flat] for c in columns})
        pq.write_table(table, path)
        written.append(path)
    return written


# --------------------------------------------------------------------------------------------
# Report


def _key_of(row: Mapping[str, Any], keys: Sequence[str]) -> tuple[str, ...]:
    """The swept values of a row, as text (the group key)."""
    params = row.get("params") or {}
    return tuple(_text(params.get(k)) for k in keys)


def _text(v: Any) -> str:
    """A swept value as it is shown."""
    import json

    return v if isinstance(v, str) else json.dumps(v)


def _mean(xs: Sequence[float]) -> float | None:
    """The mean, or None of nothing."""
    return sum(xs) / len(xs) if xs else None


def _summary(rows: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """Episodes, the share of each outcome (errors in the denominator), errors, the mean BARN
    metric (None without BARN rows), the minimum of min clearance [m], the mean time of the
    episodes that reached the goal [s]."""
    n = len(rows)
    count = {o: sum(1 for r in rows if r.get("outcome") == o) for o in OUTCOMES}
    metrics = [float(r["metric"]) for r in rows if r.get("metric") is not None]
    clear = [float(r["min_clearance"]) for r in rows if r.get("min_clearance") is not None]
    times = [float(r["time"]) for r in rows if r.get("outcome") == "reached"]
    out: dict[str, Any] = {"episodes": n}
    out.update({f"{o}_rate": (count[o] / n if n else None) for o in OUTCOMES if o != "error"})
    out.update(
        errors=count["error"],
        mean_metric=_mean(metrics) if metrics else None,
        min_clearance=min(clear, default=None),
        mean_time_reached=_mean(times),
    )
    return out


def group_summaries(
    rows: Sequence[Mapping[str, Any]], keys: Sequence[str]
) -> list[tuple[tuple[str, ...], dict[str, Any]]]:
    """One summary per combination of the values of ``keys`` (the swept keys), in the order
    first seen: ``(values as text, summary)``; see :func:`_summary` for the fields."""
    groups: dict[tuple[str, ...], list[Mapping[str, Any]]] = {}
    for r in rows:
        groups.setdefault(_key_of(r, keys), []).append(r)
    return [(k, _summary(g)) for k, g in groups.items()]


def _pct(x: float | None) -> str:
    """A rate in percent."""
    return "n/a" if x is None else f"{100.0 * x:.1f}"


def _num(x: float | None, digits: int) -> str:
    """A number with ``digits`` decimals."""
    return "n/a" if x is None else f"{x:.{digits}f}"


def report_table(rows: Sequence[Mapping[str, Any]], keys: Sequence[str]) -> str:
    """The ``--report`` table (Markdown), one line per combination of the swept ``keys``:
    episodes, success, collision, timeout, stuck and unreachable [%], errors, the mean BARN
    metric (a column only when some row has one), the minimum clearance [m] and the mean time
    of the successful episodes [s]."""
    groups = group_summaries(rows, keys)
    has_metric = any(s["mean_metric"] is not None for _, s in groups)
    head = [*(keys or ["(no swept key)"]), "episodes", "success %", "collision %"]
    head += ["timeout %", "stuck %", "unreachable %", "errors"]
    head += ["metric"] if has_metric else []
    head += ["min clearance [m]", "mean time reached [s]"]
    lines = ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
    for values, s in groups:
        cells = [*(values or ("all",)), str(s["episodes"]), _pct(s["reached_rate"])]
        cells += [_pct(s[f"{o}_rate"]) for o in ("collided", "timeout", "stuck", "unreachable")]
        cells += [str(s["errors"])]
        cells += [_num(s["mean_metric"], 4)] if has_metric else []
        cells += [_num(s["min_clearance"], 3), _num(s["mean_time_reached"], 1)]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def _is_number(v: Any) -> bool:
    """A real number, not a bool."""
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def plot_report(
    rows: Sequence[Mapping[str, Any]], keys: Sequence[str], path: str | Path
) -> Path | None:
    """Write the success and collision rates [%] against each swept key (one panel a key,
    the other keys pooled) to ``path``; None (nothing written) without a swept key. Raises
    :class:`fuzzyavoid.plot.PlotUnavailableError` without matplotlib."""
    if not keys:
        return None
    from fuzzyavoid.plot import _figure, _save

    fig = _figure(4.5 * len(keys), 3.6)
    axes = fig.subplots(1, len(keys), squeeze=False)
    for ax, key in zip(axes[0], keys):
        values: list[Any] = []
        for r in rows:
            v = (r.get("params") or {}).get(key)
            if v not in values:
                values.append(v)
        numeric = all(_is_number(v) for v in values)
        if numeric:
            values.sort()
        xs = values if numeric else list(range(len(values)))
        for name, label, marker in (("reached", "success", "o"), ("collided", "collision", "x")):
            ys = []
            for v in values:
                group = [r for r in rows if (r.get("params") or {}).get(key) == v]
                ys.append(100.0 * sum(r.get("outcome") == name for r in group) / len(group))
            ax.plot(xs, ys, marker=marker, label=label)
        if not numeric:
            ax.set_xticks(xs)
            ax.set_xticklabels([_text(v) for v in values], rotation=30, ha="right")
        ax.set_xlabel(key)
        ax.set_ylabel("episodes [%]")
        ax.set_ylim(-5, 105)
        ax.grid(True, alpha=0.3)
        ax.legend()
    fig.suptitle(f"{len(rows)} episodes; each panel pools the other swept keys")
    return _save(fig, path, dpi=110)
