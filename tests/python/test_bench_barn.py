"""The BARN benchmark runner (``fuzzyavoid.bench``, ``fuzzyavoid bench barn``).

The tests that need BARN's ``worlds.json`` (not part of the repository) take it from the
``barn_file`` fixture of ``conftest.py``: ``$FUZZYAVOID_DATA/barn/worlds.json`` or
``<repo>/../shared/data/barn/worlds.json``, skipped when absent (failed under ``CI=true``).
The others use small worlds files written here.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from fuzzyavoid import bench
from fuzzyavoid.cli import main as cli_main

#: BARN's header (the values of the real file).
HEADER: dict[str, Any] = {
    "cylinder_radius": 0.075,
    "init": [-2.25, 3.0, 90.0],
    "goal": [-2.25, 13.0],
}


@pytest.fixture(scope="module")
def barn_data(barn_file: Path) -> dict[str, Any]:
    """The parsed worlds file."""
    return bench.load_worlds(barn_file)


@pytest.fixture()
def small_file(tmp_path: Path) -> Path:
    """A worlds file of two made-up worlds: 10 has one cylinder 2.75 m beside the straight
    line to the goal; 12 has a cylinder on the start (its scenario cannot be built)."""
    data = {
        **HEADER,
        "worlds": [
            {"index": 10, "cylinders": [[0.5, 8.0]], "path_cells": [[15, 0], [15, 29]]},
            {"index": 12, "cylinders": [[-2.25, 3.1]], "path_cells": [[15, 0]]},
        ],
    }
    path = tmp_path / "worlds.json"
    path.write_text(json.dumps(data))
    return path


# --------------------------------------------------------------------------------------------
# Scenario and metric


def test_scenario_of_a_world(barn_data: dict[str, Any]) -> None:
    header = {k: v for k, v in barn_data.items() if k != "worlds"}
    world = barn_data["worlds"][0]
    s = bench.barn_scenario(world, header, v_max=1.0, safe_distance=0.05, mode="paper")
    assert s.name == f"barn-{world['index']}"
    circles = s.robot.circles
    assert circles is not None and len(circles) == 2
    assert [(c.center, c.radius) for c in circles] == [((0.127, 0.0), 0.25), ((-0.127, 0.0), 0.25)]
    assert s.start == pytest.approx((-2.25, 3.0, math.pi / 2))
    assert s.goal == (-2.25, 13.0)
    assert s.tolerance == 1.0 and s.max_time == 100.0
    assert len(s.obstacles) == len(world["cylinders"]) > 0
    assert {o.kind for o in s.obstacles} == {"circle"}
    assert {o.radius for o in s.obstacles} == {0.075}
    assert [o.center for o in s.obstacles] == [tuple(c) for c in world["cylinders"]]
    assert (s.sensor.beams, s.sensor.fov, s.sensor.range_max) == (1440, 2 * math.pi, 4.0)
    assert s.motion.a_max == 0.5
    c = s.controller
    assert (c.v_max, c.safe_distance, c.mode) == (1.0, 0.05, "paper")


def test_set_overrides_any_scenario_key(barn_data: dict[str, Any]) -> None:
    header = {k: v for k, v in barn_data.items() if k != "worlds"}
    s = bench.barn_scenario(
        barn_data["worlds"][0],
        header,
        set={"sensor.noise_std": 0.01, "run.max_time": 50, "controller.rotation": False},
    )
    assert (s.sensor.noise_std, s.max_time, s.controller.rotation) == (0.01, 50.0, False)


def test_cell_to_metres() -> None:
    assert bench.cell_to_metres(0, 0) == pytest.approx((-4.575, 5.075))
    assert bench.cell_to_metres(29, 29) == pytest.approx((-0.225, 9.425))


def test_metric_on_a_hand_computed_path() -> None:
    # start 4 m below cell (0, 0); cells (0, 0) -> (0, 20): 3 m; -> (20, 20): 3 m; goal 4 m
    # above (20, 20): 14 m in all, OT = 7 s
    header = {"cylinder_radius": 0.075, "init": [-4.575, 1.075, 90.0], "goal": [-1.575, 12.075]}
    world = {"index": 0, "cylinders": [], "path_cells": [[0, 0], [0, 20], [20, 20]]}
    ot = bench.optimal_time(world, header)
    assert ot == pytest.approx(7.0)
    assert bench.barn_metric(True, 20.0, ot) == pytest.approx(7.0 / 20.0)
    assert bench.barn_metric(True, 10.0, ot) == pytest.approx(0.5)  # clipped to 2 OT
    assert bench.barn_metric(True, 70.0, ot) == pytest.approx(0.125)  # clipped to 8 OT
    assert bench.barn_metric(False, 20.0, ot) == 0.0


def test_optimal_time_of_the_real_worlds(barn_data: dict[str, Any]) -> None:
    header = {k: v for k, v in barn_data.items() if k != "worlds"}
    ots = [bench.optimal_time(w, header) for w in barn_data["worlds"]]
    # the straight line is 10 m: OT >= 5 s; the A* paths stay within the 4.5 m wide field
    assert all(5.0 <= ot < 15.0 for ot in ots)


# --------------------------------------------------------------------------------------------
# Runs


def test_jobs_do_not_change_the_rows(barn_file: Path) -> None:
    one = bench.barn(barn_file, worlds="0:2", jobs=1)
    two = bench.barn(barn_file, worlds="0:2", jobs=2)
    assert one == two
    assert [r["world"] for r in one] == [0, 2]
    for r in one:
        assert list(r)[: len(bench.ROW_KEYS)] == list(bench.ROW_KEYS)
        assert r["outcome"] in bench.OUTCOMES and r["outcome"] != "error"
        assert "trajectory" not in r and "clearance" not in r
        assert isinstance(r["cycles"], int) and isinstance(r["reached"], bool)
        json.dumps(r, allow_nan=False)


def test_a_world_that_cannot_be_built_is_an_error_row(small_file: Path) -> None:
    rows = bench.barn(small_file, v_max=1.0, jobs=1)
    assert [r["world"] for r in rows] == [10, 12]
    ok, bad = rows
    assert ok["outcome"] == "reached" and ok["metric"] > 0.0
    assert ok["min_clearance"] == pytest.approx(2.75 - 0.075 - 0.25, abs=0.05)
    assert bad["outcome"] == "error" and bad["metric"] == 0.0 and bad["time"] is None
    assert bad["error"].startswith("start: footprint overlaps obstacle")
    s = bench.summarize(rows)
    assert (s["episodes"], s["errors"], s["success_rate"]) == (2, 1, 0.5)


def test_summarize() -> None:
    def row(outcome: str, time: float, clearance: float | None, metric: float) -> dict[str, Any]:
        return {
            "outcome": outcome,
            "time": time,
            "min_clearance": clearance,
            "safe_distance": 0.1,
            "metric": metric,
        }

    rows = [
        row("reached", 20.0, 0.04, 0.3),
        row("reached", 30.0, 0.2, 0.1),
        row("collided", 5.0, 0.0, 0.0),
        row("timeout", 100.0, 0.3, 0.0),
        row("error", 0.0, None, 0.0),
    ]
    s = bench.summarize(rows)
    assert s["summary"] is True and s["episodes"] == 5
    assert (s["success_rate"], s["collision_rate"], s["timeout_rate"], s["stuck_rate"]) == (
        0.4,
        0.2,
        0.2,
        0.0,
    )
    assert s["errors"] == 1
    assert s["mean_metric"] == pytest.approx(0.08)
    assert s["min_clearance"] == 0.0
    assert s["min_clearance_minus_half_ds"] == pytest.approx(-0.05)
    assert s["below_half_ds"] == 2
    assert s["mean_time_reached"] == pytest.approx(25.0)
    assert bench.summarize([])["success_rate"] is None


@dataclass(frozen=True)
class _FakeResult:
    reached: bool
    time: float
    governor_interventions: int
    speed_cap: Any
    note: str
    interventions: dict[str, float]
    trajectory: np.ndarray = field(default_factory=lambda: np.zeros((1, 7)))
    clearance: dict[str, float] = field(default_factory=lambda: {"circle 1": 0.5})
    nested: dict[str, Any] = field(default_factory=lambda: {"a": [1.0]})

    @property
    def inf_clearance(self) -> float:
        return math.inf


def test_every_scalar_of_the_result_goes_into_the_row() -> None:
    counts = {"intervened": 4.0, "stopped": np.int64(1), "min_scale": math.inf}
    r = _FakeResult(True, 1.5, 3, np.float64(0.25), "text", counts)
    got = bench._result_scalars(r)
    assert got == {
        "reached": True,
        "time": 1.5,
        "governor_interventions": 3,
        "speed_cap": 0.25,
        "interventions": {"intervened": 4.0, "stopped": 1, "min_scale": None},
        "inf_clearance": None,
    }
    assert type(got["interventions"]["stopped"]) is int
    json.dumps(got, allow_nan=False)


# --------------------------------------------------------------------------------------------
# Arguments


def test_parse_set() -> None:
    got = bench.parse_set(
        ["sensor.noise_std=0.01", "safety.governor=false", "a.b=[1, 2]", "c.mode=paper", 'd.s="x"']
    )
    assert got == {
        "sensor.noise_std": 0.01,
        "safety.governor": False,
        "a.b": [1, 2],
        "c.mode": "paper",
        "d.s": "x",
    }
    for bad in ("novalue", "=1", "a..b=1"):
        with pytest.raises(ValueError, match="SECTION.KEY=VALUE"):
            bench.parse_set([bad])


def test_parse_worlds() -> None:
    indices = list(range(0, 300, 2))  # as in the file: 0, 2, ..., 298
    assert bench.parse_worlds(None, indices) == list(range(150))
    assert bench.parse_worlds("0:150", indices) == list(range(150))
    assert bench.parse_worlds("0:2", indices) == [0, 1]
    assert bench.parse_worlds("::50", indices) == [0, 50, 100]
    assert bench.parse_worlds("-1:", indices) == [149]
    assert bench.parse_worlds(" 0, 4,8 ", indices) == [0, 2, 4]
    assert bench.parse_worlds("298", indices) == [149]
    assert bench.parse_worlds(slice(1, 3), indices) == [1, 2]
    assert bench.parse_worlds([8, 0], indices) == [4, 0]
    for bad, msg in (
        ("x", "slice"),
        ("1", "no world with index 1"),
        ("3:3", "selects no world"),
        ("1:2:0", "step"),
        ("1:2:3:4", "at most 3"),
        ("a:b", "integers"),
    ):
        with pytest.raises(ValueError, match=msg):
            bench.parse_worlds(bad, indices)


def _one_line_error(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("error: ")
    return lines[0]


@pytest.mark.parametrize("entry", ["bench", "cli"])
def test_bad_set_key_exits_2_with_one_line(entry: str, capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["barn", "--set", "controller.bogus=1", "--worlds", "0"]
    status = bench.main(argv) if entry == "bench" else cli_main(["bench", *argv])
    assert status == 2
    out, err = capsys.readouterr()
    assert out == ""
    line = _one_line_error(err)
    assert "controller.bogus: unknown key" in line


def test_bad_set_value_and_arguments_exit_2(
    small_file: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    for argv, msg in (
        (["--set", "sensor.beams=many"], "sensor.beams: expected an integer"),
        (["--set", "robot.circles.radius=1"], "robot.circles is not a table"),
        (["--set", "nokey"], "SECTION.KEY=VALUE"),
        (["--worlds", "1"], "no world with index 1"),
        (["--jobs", "0"], "--jobs"),
        (["--grid", "--v", "1.0"], "--v does not apply with --grid"),
        (["--modes", "paper"], "--modes needs --grid"),
        (["--grid", "--modes", "fast"], "--modes"),
    ):
        assert bench.main(["barn", "--worlds-file", str(small_file), *argv]) == 2, argv
        out, err = capsys.readouterr()
        assert out == ""
        assert msg in _one_line_error(err), argv


def test_missing_worlds_file_exits_2_naming_the_path(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    missing = tmp_path / "nowhere" / "worlds.json"
    assert bench.main(["barn", "--worlds-file", str(missing)]) == 2
    assert str(missing) in _one_line_error(capsys.readouterr().err)
    # the default places: $FUZZYAVOID_DATA and ../shared/data from the current directory
    work = tmp_path / "a" / "b"
    work.mkdir(parents=True)
    monkeypatch.chdir(work)
    monkeypatch.setenv("FUZZYAVOID_DATA", str(tmp_path / "data"))
    assert cli_main(["bench", "barn"]) == 2
    line = _one_line_error(capsys.readouterr().err)
    assert str(tmp_path / "data" / "barn" / "worlds.json") in line
    assert str(tmp_path / "a" / "shared" / "data" / "barn" / "worlds.json") in line


def test_bad_worlds_file_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    for text, msg in (("{", "cannot read"), ('{"worlds": []}', "missing key")):
        path = tmp_path / "w.json"
        path.write_text(text)
        assert bench.main(["barn", "--worlds-file", str(path)]) == 2
        line = _one_line_error(capsys.readouterr().err)
        assert str(path) in line and msg in line


# --------------------------------------------------------------------------------------------
# Command line runs


def test_cli_rows_and_summary(small_file: Path, tmp_path: Path) -> None:
    out = tmp_path / "rows.jsonl"
    proc = subprocess.run(
        [sys.executable, "-m", "fuzzyavoid.bench", "barn", "--worlds-file", str(small_file)]
        + ["--v", "1.0", "--ds", "0.05", "--set", "sensor.noise_std=0.0", "--jobs", "1"]
        + ["--out", str(out)],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout == ""
    lines = [json.loads(x) for x in out.read_text().splitlines()]
    assert [r.get("world") for r in lines[:2]] == [10, 12]
    assert [r["outcome"] for r in lines[:2]] == ["reached", "error"]
    assert all(r["v_max"] == 1.0 and r["safe_distance"] == 0.05 for r in lines[:2])
    assert lines[0]["set"] == {"sensor.noise_std": 0.0}
    summary = lines[2]
    assert summary["summary"] is True and summary["episodes"] == 2 and summary["errors"] == 1
    assert "barn: 2 episodes: reached 50.0 %" in proc.stderr


def test_cli_grid_prints_the_tables(small_file: Path, capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["bench", "barn", "--worlds-file", str(small_file), "--worlds", "10"]
    assert cli_main([*argv, "--grid", "--modes", "default,paper", "--quiet"]) == 0
    out, err = capsys.readouterr()
    assert err == ""
    lines = out.splitlines()
    head = "| mode, v_max [m/s] | ds 0.02 m | ds 0.05 m | ds 0.1 m | ds 0.2 m |"
    assert lines.count(head) == 3
    first = lines.index(head)
    body = lines[first + 2 : first + 8]
    assert [x.split(" | ")[0] for x in body] == [
        "| default, 0.5",
        "| default, 1.0",
        "| default, 1.5",
        "| paper, 0.5",
        "| paper, 1.0",
        "| paper, 1.5",
    ]
    # the one world is open: reached, no collision, every cell
    assert all(cell.startswith("0.0 / 100.0 / ") for x in body for cell in x.split(" | ")[1:])
    assert "24 episodes; 0 came closer than ds/2" in out
