"""`benches/sweep_bench.py` (b): the paired overhead pass times the sweep and both plain loops
over the same episodes, and charges the sweep only its own time."""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benches"))

import sweep_bench  # noqa: E402
from fuzzyavoid.sweep import _with_settings, expand_sources, tasks  # noqa: E402


def test_overhead_pass_times_every_loop(tmp_path: Path) -> None:
    settings = {"run.max_time": [0.2], "sensor.noise_std": [0.01]}
    eps = tasks(expand_sources(["paper-4.2"]), settings, list(range(4)))
    dicts = [_with_settings(ep.base or {}, {**ep.params, "sensor.seed": ep.seed}) for ep in eps]
    wall, cpu, own = sweep_bench._overhead_pass(eps, dicts, settings, tmp_path / "rows.jsonl")
    assert set(wall) == set(cpu) == {"sweep", "run_episode loop", "hand loop"}
    # each loop ran the four episodes (a 0.2 s episode is at least a few cycles of real work)
    assert all(t > 0.0 for t in wall.values())
    # the loops' time is taken out of the sweep's: it keeps its episodes and its own time only
    assert 0.0 <= own < wall["sweep"]
    assert (tmp_path / "rows.jsonl").read_text().count("\n") == 4


def test_overhead_prints_the_ratio(capsys) -> None:
    sweep_bench.overhead(episodes=3, max_time=0.1, repeats=1)
    out = capsys.readouterr().out
    assert "sweep / hand loop" in out and "target <= 1.05" in out
