"""Summaries of BARN rows (:mod:`fuzzyavoid.bench`): success, collision, stuck and timeout
shares, the BARN metric and the clearance, per run and as a Markdown grid over v_max and d_s.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, Callable

from fuzzyavoid.barn import BARN_GRID_DS, BARN_GRID_V, OUTCOMES


def _mean(xs: Sequence[float]) -> float | None:
    """The mean, or None of nothing."""
    return sum(xs) / len(xs) if xs else None


def summarize(rows: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """The summary of a list of rows: ``episodes``; the share of episodes (errors counted in
    the denominator) that ``reached`` (``success_rate``), ``collided``, timed out, got
    stuck and were found unreachable; ``errors`` (count); ``mean_metric``; ``min_clearance``
    [m] (the minimum over the episodes of their min clearance),
    ``min_clearance_minus_half_ds`` [m] (the minimum of min clearance - safe_distance / 2),
    ``below_half_ds`` (the number of episodes whose min
    clearance is below safe_distance / 2); ``mean_time_reached`` [s] (successful episodes).
    Rates and means are None for no episode."""
    n = len(rows)
    count = {o: sum(1 for r in rows if r.get("outcome") == o) for o in OUTCOMES}
    clear = [r for r in rows if r.get("min_clearance") is not None]
    margins = [float(r["min_clearance"]) - float(r["safe_distance"]) / 2.0 for r in clear]
    reached_times = [float(r["time"]) for r in rows if r.get("outcome") == "reached"]

    def rate(k: str) -> float | None:
        return count[k] / n if n else None

    return {
        "summary": True,
        "episodes": n,
        "success_rate": rate("reached"),
        "collision_rate": rate("collided"),
        "timeout_rate": rate("timeout"),
        "stuck_rate": rate("stuck"),
        "unreachable_rate": rate("unreachable"),
        "errors": count["error"],
        "mean_metric": _mean([float(r.get("metric") or 0.0) for r in rows]),
        "min_clearance": min((float(r["min_clearance"]) for r in clear), default=None),
        "min_clearance_minus_half_ds": min(margins, default=None),
        "below_half_ds": sum(1 for m in margins if m < 0.0),
        "mean_time_reached": _mean(reached_times),
    }


def _pct(x: float | None) -> str:
    """A rate as a percentage with one decimal."""
    return "n/a" if x is None else f"{100.0 * x:.1f}"


def _m(x: float | None, digits: int = 3) -> str:
    """Metres (or seconds) with ``digits`` decimals, ``n/a`` for None."""
    return "n/a" if x is None else f"{x:.{digits}f}"


def summary_line(s: Mapping[str, Any], label: str = "barn") -> str:
    """The human one-line version of :func:`summarize`'s dict."""
    return (
        f"{label}: {s['episodes']} episodes: reached {_pct(s['success_rate'])} %, collided "
        f"{_pct(s['collision_rate'])} %, timeout {_pct(s['timeout_rate'])} %, stuck "
        f"{_pct(s['stuck_rate'])} %, unreachable {_pct(s['unreachable_rate'])} %, errors "
        f"{s['errors']}; mean metric {_m(s['mean_metric'], 4)}; "
        f"min clearance {_m(s['min_clearance'])} m, {s['below_half_ds']} below ds/2 (min "
        f"clearance - ds/2 {_m(s['min_clearance_minus_half_ds'])} m); mean time (reached) "
        f"{_m(s['mean_time_reached'], 1)} s"
    )


def _cell_key(row: Mapping[str, Any]) -> tuple[str, float, float]:
    """(mode, v_max, safe_distance) of a row."""
    return (str(row["mode"]), float(row["v_max"]), float(row["safe_distance"]))


def grid_markdown(
    rows: Sequence[Mapping[str, Any]],
    *,
    modes: Sequence[str] | None = None,
    v_values: Sequence[float] = BARN_GRID_V,
    ds_values: Sequence[float] = BARN_GRID_DS,
    title: str = "",
) -> str:
    """Markdown tables of a grid run: one row per (mode, v_max), one column per safe
    distance; cells "collided % / reached % / min clearance [m]", then how close the
    episodes came relative to ds/2, then timeout % / stuck % / unreachable % / mean metric."""
    by_cell: dict[tuple[str, float, float], list[Mapping[str, Any]]] = {}
    for r in rows:
        by_cell.setdefault(_cell_key(r), []).append(r)
    if modes is None:
        modes = list(dict.fromkeys(str(r["mode"]) for r in rows))
    head = "| mode, v_max [m/s] | " + " | ".join(f"ds {float(ds)!r} m" for ds in ds_values) + " |"
    rule = "| --- |" + " --- |" * len(ds_values)

    def table(cell: Callable[[list[Mapping[str, Any]], float], str]) -> list[str]:
        lines = [head, rule]
        for mode in modes:
            for v in v_values:
                cells = []
                for ds in ds_values:
                    group = by_cell.get((mode, float(v), float(ds)), [])
                    cells.append(cell(group, ds) if group else "-")
                lines.append(f"| {mode}, {float(v)!r} | " + " | ".join(cells) + " |")
        return lines

    def main_cell(group: list[Mapping[str, Any]], ds: float) -> str:
        s = summarize(group)
        return f"{_pct(s['collision_rate'])} / {_pct(s['success_rate'])} / {_m(s['min_clearance'])}"

    def margin_cell(group: list[Mapping[str, Any]], ds: float) -> str:
        s = summarize(group)
        safe = [r for r in group if r.get("outcome") not in ("collided", "error")]
        m_safe = summarize(safe)["min_clearance_minus_half_ds"] if safe else None
        return f"{_m(s['min_clearance_minus_half_ds'])} / {_m(m_safe)} ({s['below_half_ds']})"

    def other_cell(group: list[Mapping[str, Any]], ds: float) -> str:
        s = summarize(group)
        return (
            f"{_pct(s['timeout_rate'])} / {_pct(s['stuck_rate'])} / "
            f"{_pct(s['unreachable_rate'])} / {_m(s['mean_metric'], 4)}"
        )

    out: list[str] = []
    if title:
        out += [title, ""]
    out += ["collided % / reached % / min clearance [m] (the minimum over the episodes)", ""]
    out += table(main_cell)
    out += [
        "",
        "min over the episodes of (min clearance - ds/2) [m]: all episodes / the episodes "
        "without a collision (number of episodes closer than ds/2)",
        "",
    ]
    out += table(margin_cell)
    out += ["", "timeout % / stuck % / unreachable % / mean BARN metric", ""]
    out += table(other_cell)
    overall = summarize(rows)
    errors = overall["errors"]
    out += [
        "",
        f"{overall['episodes']} episodes; {overall['below_half_ds']} came closer than ds/2 "
        f"(min of min clearance - ds/2: {_m(overall['min_clearance_minus_half_ds'])} m); "
        f"{errors} error{'s' if errors != 1 else ''}.",
    ]
    return "\n".join(out) + "\n"


# --------------------------------------------------------------------------------------------
# Progress
