"""Parameter sweeps (``fuzzyavoid.sweep``, ``fuzzyavoid sweep``; docs/sweep.md).

The episodes are short (built-in scenarios cut to ``run.max_time`` 0.5-2 s, a few BARN worlds);
BARN's ``worlds.json`` comes from the ``barn_file`` fixture (conftest.py). The bad-input tests
carry the ids of docs/BAD_INPUT.md, section W.
"""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import fuzzyavoid
import pytest
from fuzzyavoid import bench, sweep_report
from fuzzyavoid.cli import main as cli_main
from fuzzyavoid.sweep import (
    ROW_KEYS,
    MissingExtraError,
    episode_key,
    expand_sources,
    parse_seeds,
    parse_set_values,
    read_rows,
    sweep,
)

#: A small grid: two built-ins, two times, two speeds, noisy scans so that the seed matters.
GRID: dict[str, list[Any]] = {
    "run.max_time": [1.0, 2.0],
    "controller.v_max": [0.3, 0.5],
    "sensor.noise_std": [0.02],
}
SOURCES = ["paper-4.2", "wide-gaps"]

HEADER: dict[str, Any] = {
    "cylinder_radius": 0.075,
    "init": [-2.25, 3.0, 90.0],
    "goal": [-2.25, 13.0],
}


def need_ray() -> Any:
    """The ``ray`` module; skips the test without it (fails it under ``CI=true``, where
    scripts/test.sh installs the ``ray`` extra)."""
    try:
        import ray
    except ImportError:
        reason = "Ray is not installed: pip install 'fuzzyavoid[ray]'"
        if os.environ.get("CI", "").strip().lower() == "true":
            pytest.fail(f"{reason} (CI=true: scripts/test.sh installs it)")
        pytest.skip(reason)
    return ray


def strip(rows: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    """The rows without their wall-clock field."""
    return [{k: v for k, v in r.items() if k != "wall_time"} for r in rows]


def lines_of(path: Path) -> list[dict[str, Any]]:
    """Every line of a JSONL file, each a whole JSON object (fails otherwise)."""
    text = path.read_text(encoding="utf-8")
    assert text.endswith("\n"), "the file ends in the middle of a line"
    return [json.loads(line) for line in text.splitlines()]


@pytest.fixture()
def small_worlds(tmp_path: Path) -> Path:
    """A worlds file of three made-up worlds (indices 10, 12, 14), each one cylinder aside."""
    data = {
        **HEADER,
        "worlds": [
            {"index": i, "cylinders": [[0.5, 8.0 + i / 10]], "path_cells": [[15, 0], [15, 29]]}
            for i in (10, 12, 14)
        ],
    }
    path = tmp_path / "worlds.json"
    path.write_text(json.dumps(data))
    return path


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, list[dict[str, Any]]]:
    """An uninterrupted sweep of the small grid with seeds 0..1 (16 episodes), and its rows."""
    out = tmp_path_factory.mktemp("ref") / "ref.jsonl"
    rows = sweep(SOURCES, set=GRID, seeds="0..1", jobs=1, out=out)
    return out, rows


# --------------------------------------------------------------------------------------------
# The grid


def test_values_split_at_top_level_commas_only() -> None:
    got = parse_set_values(
        [
            "controller.safe_distance=0.05,0.1,0.2",
            "goal.waypoints=[[1, 2], [3, 4]], [[0, 1]]",
            'name="a,b",c',
            "controller.mode=paper",
            "robot.circles=[{center = [0.0, 0.0], radius = 0.3}],[{radius = 0.2}]",
        ]
    )
    assert got == {
        "controller.safe_distance": [0.05, 0.1, 0.2],
        "goal.waypoints": [[[1, 2], [3, 4]], [[0, 1]]],
        "name": ["a,b", "c"],
        "controller.mode": ["paper"],
        "robot.circles": [[{"center": [0.0, 0.0], "radius": 0.3}], [{"radius": 0.2}]],
    }


def test_seeds() -> None:
    assert parse_seeds("0..19") == list(range(20))
    assert parse_seeds("7") == [7] and parse_seeds(7) == [7]
    assert parse_seeds("1,3,5") == [1, 3, 5]
    assert parse_seeds("0..2, 9") == [0, 1, 2, 9]
    assert parse_seeds(range(3)) == [0, 1, 2]
    assert parse_seeds(None) is None


def test_the_grid_is_the_product_and_each_row_its_episode(
    reference: tuple[Path, list[dict[str, Any]]],
) -> None:
    out, rows = reference
    assert len(rows) == 2 * 2 * 2 * 1 * 2  # sources x max_time x v_max x noise x seeds
    want = [
        (s, {"run.max_time": t, "controller.v_max": v, "sensor.noise_std": 0.02}, seed)
        for t in (1.0, 2.0)
        for v in (0.3, 0.5)
        for s in SOURCES
        for seed in (0, 1)
    ]
    assert [(r["scenario"], r["params"], r["seed"]) for r in rows] == want
    for r in rows:
        assert list(r)[: len(ROW_KEYS)] == list(ROW_KEYS)
        assert list(r)[-1] == "wall_time" and r["wall_time"] > 0.0
        assert r["outcome"] == "timeout" and "error" not in r
        assert r["time"] == pytest.approx(r["params"]["run.max_time"])  # the key took effect
        assert r["cycles"] == round(r["params"]["run.max_time"] / 0.1)
        assert "trajectory" not in r and "clearance" not in r
    # v_max took effect: the faster robot goes farther in the same time
    for slow, fast in zip(rows[0:4], rows[4:8]):
        assert fast["path_length"] > slow["path_length"]
    # the seed took effect (noisy scans): seeds 0 and 1 differ, the same seed twice does not
    assert rows[0]["min_clearance"] != rows[1]["min_clearance"]
    again = sweep(["paper-4.2"], set={k: v[:1] for k, v in GRID.items()}, seeds=[0], jobs=1)
    assert strip(again) == strip(rows[:1])
    assert strip(lines_of(out)) == strip(rows)


def test_the_csv_beside_the_file(reference: tuple[Path, list[dict[str, Any]]]) -> None:
    import csv

    out, rows = reference
    with open(out.with_suffix(".csv"), newline="", encoding="utf-8") as f:
        table = list(csv.DictReader(f))
    assert len(table) == len(rows)
    assert list(table[0])[:4] == [
        "scenario",
        "params.run.max_time",
        "params.controller.v_max",
        "params.sensor.noise_std",
    ]
    assert "interventions.cycles" in table[0]
    for t, r in zip(table, rows):
        assert t["scenario"] == r["scenario"] and int(t["seed"]) == r["seed"]
        assert float(t["params.controller.v_max"]) == r["params"]["controller.v_max"]
        assert float(t["min_clearance"]) == r["min_clearance"]


def test_parquet_when_asked(tmp_path: Path) -> None:
    pq = pytest.importorskip("pyarrow.parquet", reason="pyarrow is not installed")
    out = tmp_path / "p.jsonl"
    rows = sweep(["paper-4.2"], set={"run.max_time": [0.5, 1.0]}, jobs=1, out=out, parquet=True)
    table = pq.read_table(out.with_suffix(".parquet")).to_pylist()
    assert [t["params.run.max_time"] for t in table] == [0.5, 1.0]
    assert [t["time"] for t in table] == [r["time"] for r in rows]


def test_jobs_1_and_2_give_the_same_rows_and_file(
    tmp_path: Path, reference: tuple[Path, list[dict[str, Any]]]
) -> None:
    ref_out, ref_rows = reference
    out = tmp_path / "two.jsonl"
    rows = sweep(SOURCES, set=GRID, seeds="0..1", jobs=2, out=out)
    assert strip(rows) == strip(ref_rows)
    assert strip(lines_of(out)) == strip(lines_of(ref_out))  # rewritten in the grid's order


def test_sources_files_globs_barn_and_generated(tmp_path: Path, small_worlds: Path) -> None:
    from fuzzyavoid.scenario import load_builtin

    text = load_builtin("wide-gaps").to_toml()
    for name in ("b.toml", "a.toml"):
        (tmp_path / name).write_text(text)
    specs = [str(tmp_path / "*.toml"), str(tmp_path / "a.toml"), "paper-4.2", "barn:12..14"]
    got = [s.label for s in expand_sources([*specs, "barn:0:1", "generate:2:3"], small_worlds)]
    assert got == [
        str(tmp_path / "a.toml"),  # sorted, and named once
        str(tmp_path / "b.toml"),
        "paper-4.2",
        "barn:12",
        "barn:14",
        "barn:10",
        "gen-3-0",
        "gen-3-1",
    ]
    assert [s.label for s in expand_sources(["barn"], small_worlds)] == [
        "barn:10",
        "barn:12",
        "barn:14",
    ]


def test_barn_rows_are_the_bench_episode(barn_file: Path) -> None:
    rows = sweep(["barn:0..2"], set={"run.max_time": [30.0]}, jobs=1, worlds_file=barn_file)
    data = bench.load_worlds(barn_file)
    header = {k: v for k, v in data.items() if k != "worlds"}
    assert [r["scenario"] for r in rows] == ["barn:0", "barn:2"]
    for r, w in zip(rows, data["worlds"][:2]):
        b = bench.run_world(w, header, set={"run.max_time": 30.0})
        for k in ("outcome", "time", "min_clearance", "path_length", "optimal_time", "metric"):
            assert r[k] == b[k], k
        assert r["metric"] > 0.0


# --------------------------------------------------------------------------------------------
# Errors are rows


def test_errors_are_rows_and_the_sweep_goes_on(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    bad_toml = tmp_path / "bad.toml"
    bad_toml.write_text("obstacles = [\n")
    overlap = tmp_path / "overlap.toml"
    overlap.write_text(
        'obstacles = [{kind = "circle", center = [0.0, 0.0], radius = 0.5}]\n'
        "[start]\npose = [0.0, 0.0, 0.0]\n[goal]\nposition = [3.0, 0.0]\n"
    )
    from fuzzyavoid import sweep as _unused  # noqa: F401 - the function; the module below

    mod = sys.modules["fuzzyavoid.sweep"]
    real_run = mod._sim.run

    def run(scenario: Any, **kw: Any) -> Any:
        if scenario.name == "wide-gaps":
            raise RuntimeError("boom\nsecond line")
        return real_run(scenario, **kw)

    monkeypatch.setattr(mod._sim, "run", run)
    out = tmp_path / "e.jsonl"
    rows = sweep(
        [str(bad_toml), str(overlap), "wide-gaps", "paper-4.2"],
        set={"run.max_time": [0.5], "controller.safe_distance": [0.1, -1.0]},
        jobs=1,
        out=out,
    )
    by = {(r["scenario"], r["params"]["controller.safe_distance"]): r for r in rows}
    assert len(rows) == 8
    for ds in (0.1, -1.0):
        assert by[(str(bad_toml), ds)]["error"].startswith("invalid TOML")
    assert by[(str(overlap), 0.1)]["error"].startswith("start: footprint overlaps")
    assert by[("wide-gaps", 0.1)]["error"] == "RuntimeError: boom second line"
    assert by[("paper-4.2", 0.1)]["outcome"] == "timeout" and "error" not in by[("paper-4.2", 0.1)]
    for name in (str(overlap), "wide-gaps", "paper-4.2"):  # a bad value is the error of its rows
        assert by[(name, -1.0)]["error"].startswith("controller.safe_distance: must be")
    for r in rows:
        assert ("error" in r) == (r["outcome"] == "error")
        assert list(r)[: len(ROW_KEYS)] == list(ROW_KEYS)
    assert strip(lines_of(out)) == strip(rows)


# --------------------------------------------------------------------------------------------
# Resume and interruption


def test_resume_after_a_cut_file_gives_the_same_file(
    tmp_path: Path, reference: tuple[Path, list[dict[str, Any]]]
) -> None:
    ref_out, ref_rows = reference
    lines = ref_out.read_text(encoding="utf-8").splitlines(keepends=True)
    out = tmp_path / "cut.jsonl"
    out.write_text("".join(lines[:5]) + lines[5][: len(lines[5]) // 2], encoding="utf-8")
    assert len(read_rows(out)) == 5
    new: list[dict[str, Any]] = []
    rows = sweep(SOURCES, set=GRID, seeds="0..1", jobs=2, out=out, resume=True, on_row=new.append)
    assert len(new) == len(ref_rows) - 5  # the cut line was run again
    assert rows[:5] == [json.loads(x) for x in lines[:5]]  # kept as they were, wall time too
    assert strip(rows) == strip(ref_rows)
    assert strip(lines_of(out)) == strip(lines_of(ref_out))
    # a sweep already complete runs nothing
    assert sweep(SOURCES, set=GRID, seeds="0..1", out=out, resume=True, on_row=new.append) == rows
    assert len(new) == len(ref_rows) - 5


@pytest.mark.parametrize("jobs", [1, 2])
def test_ctrl_c_in_python_leaves_whole_rows_and_resumes(
    jobs: int, tmp_path: Path, reference: tuple[Path, list[dict[str, Any]]]
) -> None:
    ref_out, ref_rows = reference
    out = tmp_path / "int.jsonl"
    seen: list[dict[str, Any]] = []

    def hook(row: dict[str, Any]) -> None:
        seen.append(row)
        if len(seen) == 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        sweep(SOURCES, set=GRID, seeds="0..1", jobs=jobs, out=out, on_row=hook)
    assert strip(lines_of(out)) == strip(seen)
    assert not out.with_suffix(".csv").exists()  # the tables come with a complete sweep
    sweep(SOURCES, set=GRID, seeds="0..1", jobs=jobs, out=out, resume=True)
    assert strip(lines_of(out)) == strip(lines_of(ref_out))
    assert strip(read_rows(out)) == strip(ref_rows)


def test_sigint_exits_130_and_resume_completes_the_file(tmp_path: Path) -> None:
    # episodes long enough (6 s each) that the sweep is still running when the third row is
    # seen, on a loaded machine too
    args = ["paper-4.2", "--set", "run.max_time=6", "--set", "sensor.noise_std=0.02"]
    args += ["--seeds", "0..199", "--jobs", "2", "--quiet"]
    out = tmp_path / "sig.jsonl"
    cmd = [sys.executable, "-m", "fuzzyavoid", "sweep", *args, "--out", str(out)]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60.0
    while time.monotonic() < deadline and proc.poll() is None:
        if out.exists() and out.read_text(encoding="utf-8").count("\n") >= 3:
            break
        time.sleep(0.02)
    assert proc.poll() is None, "the sweep ended before it could be interrupted"
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert len(err.strip().splitlines()) == 1 and err.startswith("error: interrupted: "), err
    partial = lines_of(out)
    assert 3 <= len(partial) < 200
    ref = tmp_path / "ref.jsonl"
    assert cli_main(["sweep", *args, "--out", str(ref)]) == 0
    assert cli_main(["sweep", *args, "--out", str(out), "--resume"]) == 0
    assert strip(lines_of(out)) == strip(lines_of(ref))
    assert len(lines_of(out)) == 200


# --------------------------------------------------------------------------------------------
# Report


def test_report_table_and_plot(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "rep.jsonl"
    args = ["sweep", "paper-4.2", "dead-end", "--set", "run.max_time=0.5,30"]
    args += ["--set", "controller.mode=default,paper", "--jobs", "2", "--quiet"]
    assert cli_main([*args, "--out", str(out), "--report"]) == 0
    stdout = capsys.readouterr().out
    rows = read_rows(out)
    table = [line for line in stdout.splitlines() if line.startswith("|")]
    head = [c.strip() for c in table[0].strip("|").split("|")]
    assert head[:3] == ["run.max_time", "controller.mode", "episodes"]
    assert "success %" in head and "collision %" in head and "min clearance [m]" in head
    assert "metric" not in head  # no BARN row
    assert len(table) == 2 + 4
    for line in table[2:]:
        cells = dict(zip(head, (c.strip() for c in line.strip("|").split("|"))))
        group = [
            r
            for r in rows
            if json.dumps(r["params"]["run.max_time"]) == cells["run.max_time"]
            and r["params"]["controller.mode"] == cells["controller.mode"]
        ]
        assert int(cells["episodes"]) == len(group) == 2
        reached = sum(r["outcome"] == "reached" for r in group)
        assert float(cells["success %"]) == pytest.approx(100.0 * reached / 2)
        assert float(cells["timeout %"]) == pytest.approx(
            100.0 * sum(r["outcome"] == "timeout" for r in group) / 2
        )
        assert float(cells["min clearance [m]"]) == pytest.approx(
            min(r["min_clearance"] for r in group), abs=5e-4
        )
    assert any(r["outcome"] == "reached" for r in rows)  # a table of more than timeouts
    png = out.with_suffix(".png")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000


def test_report_of_barn_rows_has_the_metric(small_worlds: Path) -> None:
    rows = sweep(["barn"], set={"controller.safe_distance": [0.1]}, worlds_file=small_worlds)
    text = sweep_report.report_table(rows, ["controller.safe_distance"])
    head, _, line = text.splitlines()
    assert "| metric |" in head
    metric = float(line.split("|")[head.split("|").index(" metric ")])
    assert metric == pytest.approx(sum(r["metric"] for r in rows) / 3, abs=5e-5) and metric > 0


def test_w10_report_without_matplotlib_is_one_line_exit_3(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    args = ["sweep", "paper-4.2", "--set", "run.max_time=0.5", "--report", "--quiet"]
    assert cli_main(args) == 3
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "fuzzyavoid[plot]" in err, err


def test_plain_progress_line(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    import io

    monkeypatch.setitem(sys.modules, "tqdm", None)
    stream = io.StringIO()
    p = sweep_report.Progress(4, 2, stream=stream)
    for _ in range(4):
        p.update({"outcome": "reached"})
    p.close()
    text = stream.getvalue()
    assert "2 episodes already in the file" in text
    last = text.strip().splitlines()[-1]
    assert last.startswith("sweep: 4/4 episodes, ") and "episodes/s" in last and "ETA" in last
    assert "reached 4" in last


# --------------------------------------------------------------------------------------------
# Bad input (docs/BAD_INPUT.md, W)

BAD_CLI: list[tuple[str, list[str], str]] = [
    ("W1-empty-set", ["--set", "controller.safe_distance="], "error: --set: "),
    ("W1-empty-value", ["--set", "controller.safe_distance=0.1,,0.2"], "error: --set: "),
    ("W2-unknown-key", ["--set", "controller.safe_distanc=0.1"], "error: --set: "),
    ("W2-unknown-table", ["--set", "sensr.seed=1"], "error: --set: "),
    ("W2-not-a-table", ["--set", "obstacles.radius=1"], "error: --set: "),
    ("W3-wrong-type", ["--set", "controller.safe_distance=abc"], "error: --set: "),
    ("W4-descending", ["--seeds", "5..2"], "error: --seeds: "),
    ("W4-not-numbers", ["--seeds", "a..b"], "error: --seeds: "),
    ("W4-negative", ["--seeds", "-1"], "error: --seeds: "),
    ("W4-open", ["--seeds", "1.."], "error: --seeds: "),
    ("W4-twice", ["--seeds", "1,1"], "error: --seeds: "),
    ("W5-jobs-0", ["--jobs", "0"], "error: --jobs: "),
    ("W5-jobs-negative", ["--jobs", "-2"], "error: --jobs: "),
    ("W6-bad-address", ["--backend", "ray", "--address", "nowhere"], "error: --address: "),
    ("W8-resume-without-out", ["--resume"], "error: --resume: "),
    ("W8-parquet-without-out", ["--parquet"], "error: --parquet: "),
    ("W8-address-without-ray", ["--address", "127.0.0.1:1"], "error: --address: "),
    ("W9-seed-twice", ["--seeds", "1", "--set", "sensor.seed=2"], "error: --set: "),
]


@pytest.mark.parametrize("args,prefix", [c[1:] for c in BAD_CLI], ids=[c[0] for c in BAD_CLI])
def test_bad_arguments_exit_2_with_one_line(
    args: list[str], prefix: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    if "ray" in args:
        need_ray()
    out = tmp_path / "never.jsonl"
    assert cli_main(["sweep", "paper-4.2", *args, "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(prefix), err
    assert not out.exists()


@pytest.mark.parametrize(
    "source",
    ["no-such-scenario", "missing.toml", "nodir/*.toml", "barn:999", "barn:5..2", "generate:x"],
    ids=["W7-name", "W7-file", "W7-glob", "W7-barn-index", "W7-barn-range", "W7-generate"],
)
def test_bad_sources_exit_2(
    source: str, small_worlds: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    args = ["sweep", source, "--worlds-file", str(small_worlds), "--quiet"]
    assert cli_main(args) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("error: SOURCE: "), err


BAD_API: list[tuple[str, dict[str, Any], type[Exception], str]] = [
    ("W1-empty-set", {"set": {"controller.safe_distance": []}}, ValueError, "set: "),
    ("W1-empty-string", {"set": ["controller.safe_distance="]}, ValueError, "set: "),
    ("W1-no-seed", {"seeds": []}, ValueError, "seeds: "),
    ("W2-unknown-key", {"set": {"controller.safe_distanc": [0.1]}}, ValueError, "set: "),
    ("W3-wrong-type", {"set": {"run.max_time": ["x"]}}, ValueError, "set: "),
    ("W4-descending", {"seeds": "5..2"}, ValueError, "seeds: "),
    ("W4-not-numbers", {"seeds": "a..b"}, ValueError, "seeds: "),
    ("W4-float", {"seeds": [1.5]}, TypeError, "seeds: "),
    ("W5-jobs-0", {"jobs": 0}, ValueError, "jobs: "),
    ("W5-jobs-float", {"jobs": 2.0}, TypeError, "jobs: "),
    ("W7-no-source", {"sources": []}, ValueError, "sources: "),
    ("W8-backend", {"backend": "dask"}, ValueError, "backend: "),
    ("W8-resume-without-out", {"resume": True}, ValueError, "resume: "),
]


@pytest.mark.parametrize("kwargs,exc,prefix", [c[1:] for c in BAD_API], ids=[c[0] for c in BAD_API])
def test_bad_arguments_in_python_name_the_argument(
    kwargs: dict[str, Any], exc: type[Exception], prefix: str
) -> None:
    kw = {"sources": ["paper-4.2"], **kwargs}
    with pytest.raises(exc) as info:
        sweep(kw.pop("sources"), **kw)
    assert type(info.value) is exc and str(info.value).startswith(prefix), str(info.value)


def test_w6_unreachable_ray_address_errors_within_30_s(
    capsys: pytest.CaptureFixture[str],
) -> None:
    need_ray()
    t0 = time.monotonic()
    args = ["sweep", "paper-4.2", "--backend", "ray", "--address", "127.0.0.1:1", "--quiet"]
    assert cli_main(args) == 2
    assert time.monotonic() - t0 < 30.0
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("error: --address: no Ray cluster"), err
    with pytest.raises(ValueError, match="^address: "):
        sweep(["paper-4.2"], backend="ray", address="127.0.0.1:1")


def test_w6_an_address_that_is_not_ray_errors_at_the_deadline() -> None:
    import socket

    need_ray()
    with socket.socket() as listener:  # accepts connections (the backlog), never answers
        listener.bind(("127.0.0.1", 0))
        listener.listen(8)
        port = listener.getsockname()[1]
        code = (
            "import sys\n"
            "import fuzzyavoid.sweep_backends as b\n"
            "b.RAY_CONNECT_TIMEOUT = 3.0\n"
            "from fuzzyavoid.cli import main\n"
            f"sys.exit(main(['sweep', 'paper-4.2', '--backend', 'ray', '--address', "
            f"'127.0.0.1:{port}', '--quiet']))\n"
        )
        # (a recent Ray, 2.61 here, refuses at once, before connecting, when token
        # authentication is on and this client has no token: turned off here, the client
        # tries the address)
        env = {**os.environ, "RAY_AUTH_MODE": "disabled"}
        t0 = time.monotonic()
        done = subprocess.run(
            [sys.executable, "-c", code], capture_output=True, text=True, timeout=60, env=env
        )
        elapsed = time.monotonic() - t0
    assert done.returncode == 2, done.stderr
    last = done.stderr.strip().splitlines()[-1]
    assert last == f"error: --address: no Ray cluster answered at 127.0.0.1:{port} within 3 s"
    assert 3.0 <= elapsed < 20.0


def test_w10_missing_pyarrow_is_one_line_exit_3(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setitem(sys.modules, "pyarrow", None)
    out = tmp_path / "p.jsonl"
    assert cli_main(["sweep", "paper-4.2", "--out", str(out), "--parquet", "--quiet"]) == 3
    err = capsys.readouterr().err
    assert err == "error: Parquet needs pyarrow: pip install pyarrow\n"
    assert not out.exists()


def test_w10_missing_ray_is_one_line_naming_the_extra(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setitem(sys.modules, "ray", None)
    assert cli_main(["sweep", "paper-4.2", "--backend", "ray", "--quiet"]) == 3
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "pip install 'fuzzyavoid[ray]'" in err, err
    with pytest.raises(MissingExtraError, match=r"fuzzyavoid\[ray\]"):
        sweep(["paper-4.2"], backend="ray")


def test_w11_a_bad_line_inside_the_file_stops_resume(tmp_path: Path) -> None:
    out = tmp_path / "bad.jsonl"
    out.write_text('{"scenario": "a"}\nnot json\n{"scenario": "b"}\n')
    with pytest.raises(ValueError, match="^out: .* line 2 is not a JSON object"):
        sweep(["paper-4.2"], out=out, resume=True)
    assert out.read_text().count("\n") == 3  # left as it was


# --------------------------------------------------------------------------------------------
# Ray


def test_ray_gives_the_same_rows_as_the_local_backend(barn_file: Path) -> None:
    ray = need_ray()
    kw: dict[str, Any] = {
        "set": {"run.max_time": [20.0], "controller.safe_distance": [0.05, 0.1]},
        "seeds": "0..1",
        "worlds_file": barn_file,
    }
    sources = ["barn:0..4", "paper-4.2"]
    local = sweep(sources, jobs=2, **kw)
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        remote = sweep(sources, backend="ray", **kw)
    finally:
        ray.shutdown()
    assert len(local) == 4 * 2 * 2
    assert strip(remote) == strip(local)
    assert {episode_key(r) for r in remote} == {episode_key(r) for r in local}
    assert not any(math.isnan(r["wall_time"]) for r in remote)


def test_a_local_sweep_imports_no_optional_package() -> None:
    code = (
        "import sys, fuzzyavoid\n"
        "rows = fuzzyavoid.sweep(['paper-4.2'], set={'run.max_time': [0.5, 1.0]}, jobs=2)\n"
        "assert [r['outcome'] for r in rows] == ['timeout', 'timeout'], rows\n"
        "print(sorted(m for m in ('ray', 'matplotlib', 'pyarrow', 'tqdm') if m in sys.modules))\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "[]"


def test_the_package_exports_the_function() -> None:
    assert fuzzyavoid.sweep is sweep and "sweep" in fuzzyavoid.__all__
