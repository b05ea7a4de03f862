"""Scenario files can switch the default mode's departures (``[controller.departures]``)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from fuzzyavoid.scenario import Scenario

BASE = """
name = "departures"
[controller]
mode = "default"
[controller.departures]
{line}
[[obstacles]]
kind = "circle"
center = [2.0, 0.0]
radius = 0.3
[start]
position = [0.0, 0.0]
[goal]
position = [4.0, 0.0]
"""


def test_a_departure_switch_reaches_the_params(tmp_path: Path) -> None:
    f = tmp_path / "s.toml"
    f.write_text(BASE.format(line="travel_distance = false"))
    s = Scenario.from_file(f)
    assert s.params().departures["travel_distance"] is False
    assert s.params().departures["rotation_check"] is True
    assert s.params(mode="paper").departures["rotation_check"] is False
    assert Scenario.from_dict(s.to_dict()).controller.departures == s.controller.departures


def test_an_unknown_switch_is_one_line_exit_2(tmp_path: Path) -> None:
    f = tmp_path / "s.toml"
    f.write_text(BASE.format(line="travel_distnce = false"))
    p = subprocess.run(
        [sys.executable, "-m", "fuzzyavoid", "run", str(f)], capture_output=True, text=True
    )
    assert p.returncode == 2
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and "controller.departures.travel_distnce" in lines[0]


def test_range_median_filters_what_the_fuzzy_part_reads() -> None:
    """D11 from Python: a lone short beam ahead moves the fuzzy command only without D11,
    and the safety layer still stops the robot for it with D11."""
    import fuzzyavoid as fa
    import numpy as np

    n = 720
    ranges = np.full(n, 3.0)
    ranges[0] = 0.3  # beam 0 faces +x, 5 cm in front of the body
    inc = 2 * np.pi / n
    fp = fa.Footprint.circles([(0.0, 0.0, 0.25)])
    off = fa.Safety(governor=False, window=False, braking=False)

    def command(median: bool, safety: fa.Safety) -> fa.Command:
        c = fa.Controller(fp, fa.Params(range_median=median), safety=safety)
        return c.step_scan(ranges, 0.0, inc, (3.0, 0.0), velocity=(0.0, 0.0, 0.0))

    filtered, raw = command(True, off), command(False, off)
    assert filtered.vx > 0.45 and abs(filtered.vy) < 1e-9
    assert raw.vx < 0.5 * filtered.vx or abs(raw.vy) > 0.1 * np.hypot(raw.vx, raw.vy)
    assert command(True, fa.Safety()).vx <= 1e-9
    assert fa.Params().departures["range_median"] is True
    assert fa.Params(mode="paper").departures["range_median"] is False
