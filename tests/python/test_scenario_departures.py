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
    """D11 from Python: a lone beam 4 cm short in front of a wall leaves the obstacle MF of the
    scan without it (not so without D11); the safety layer still stops the robot for a lone
    beam 5 cm in front of the body."""
    import fuzzyavoid as fa
    import numpy as np

    n = 720
    phi = np.arange(n) * (2 * np.pi / n)
    wall = np.where(np.cos(phi) > 0.3, 0.75 / np.maximum(np.cos(phi), 1e-9), 3.0)
    noisy = wall.copy()
    noisy[0] -= 0.04
    fp = fa.Footprint.circles([(0.0, 0.0, 0.25)])
    off = fa.Safety(governor=False, window=False, braking=False)

    def run(ranges: np.ndarray, median: bool, safety: fa.Safety) -> tuple[fa.Command, np.ndarray]:
        c = fa.Controller(fp, fa.Params(range_median=median), safety=safety)
        cmd = c.step_scan(ranges, 0.0, 2 * np.pi / n, (3.0, 0.3), velocity=(0.0, 0.0, 0.0))
        return cmd, np.asarray(c.memberships()["t_mu_O"])

    def off_by(median: bool) -> float:
        return float(np.max(np.abs(run(noisy, median, off)[1] - run(wall, median, off)[1])))

    assert off_by(True) < 1e-4 and off_by(False) > 1e-2
    speckle = np.full(n, 3.0)
    speckle[0] = 0.3
    assert run(speckle, True, fa.Safety())[0].vx <= 1e-9
    assert fa.Params().departures["range_median"] is True
    assert fa.Params(mode="paper").departures["range_median"] is False
