"""The command line (docs/ALGORITHM.md, "Scenario files and the command line"): ``scenarios``,
``run`` (human summary, ``--json``, ``--mode``, plots) and ``demo``."""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import pytest
from fuzzyavoid.cli import main
from fuzzyavoid.scenario import builtin_names
from fuzzyavoid.sim import JSON_KEYS

#: The ``--json`` keys of the episode summary (docs/ALGORITHM.md, "Scenario files and the command
#: line").
BASE_JSON_KEYS = {
    "reached",
    "collided",
    "stuck",
    "time",
    "path_length",
    "min_clearance",
    "clearance",
    "total_rotation_deg",
    "max_abs_yaw_deg",
    "cycles",
}
#: The keys after them: the safety layer's, and the run's outcome, name and mode.
EXTRA_JSON_KEYS = {"outcome", "name", "mode", "interventions", "min_speed_limit", "recoveries"}

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
HAVE_MATPLOTLIB = importlib.util.find_spec("matplotlib") is not None
needs_matplotlib = pytest.mark.skipif(
    not HAVE_MATPLOTLIB,
    reason="matplotlib is not installed (pip install 'fuzzyavoid[plot]'); plots cannot be tested",
)


def _cli(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "fuzzyavoid", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=600,
    )


def test_scenarios_lists_every_builtin_with_a_description() -> None:
    proc = _cli("scenarios")
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    listed = [line.split()[0] for line in lines]
    assert listed == builtin_names()
    for line in lines:
        name, _, description = line.partition(" ")
        assert description.strip(), line
        assert "expected" in description, line


def test_run_json_has_exactly_the_spec_keys() -> None:
    proc = _cli("run", "paper-4.2", "--json")
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.strip().splitlines()
    assert len(lines) == 1  # one JSON object on one line
    d = json.loads(lines[0])
    assert set(d) == BASE_JSON_KEYS | EXTRA_JSON_KEYS
    assert set(d) == set(JSON_KEYS)
    for key in ("reached", "collided", "stuck"):
        assert isinstance(d[key], bool)
    for key in ("time", "path_length", "min_clearance", "total_rotation_deg", "max_abs_yaw_deg"):
        assert isinstance(d[key], float)
    assert isinstance(d["cycles"], int) and d["cycles"] > 0
    assert set(d["clearance"]) == {
        "left wall",
        "right wall",
        "obstacle 1",
        "obstacle 2",
        "obstacle 3",
    }
    assert d["min_clearance"] == pytest.approx(min(d["clearance"].values()))
    assert d["name"] == "paper-4.2" and d["mode"] == "default"
    assert d["outcome"] in {"reached", "collided", "stuck", "timeout"}
    if d["outcome"] != "timeout":
        assert d[d["outcome"]] is True


def test_run_json_trajectory(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", "paper-4.1-A2", "--json", "--trajectory"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert set(d) == set(JSON_KEYS) | {"trajectory"}
    rows = d["trajectory"]
    assert len(rows) == d["cycles"] + 1
    assert all(len(r) == 7 for r in rows)
    assert rows[0][:4] == [0.0, 0.0, 0.0, 0.0]  # t, x, y, yaw at the start


@pytest.mark.parametrize("mode", ["paper", "default"])
def test_mode_option_is_accepted(mode: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", "paper-4.1-A2", "--json", "--mode", mode]) == 0
    assert json.loads(capsys.readouterr().out)["mode"] == mode


def test_mode_option_subprocess() -> None:
    proc = _cli("run", "paper-4.2", "--json", "--mode", "paper")
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["mode"] == "paper"


def test_bad_mode_is_a_usage_error() -> None:
    proc = _cli("run", "paper-4.2", "--mode", "fast")
    assert proc.returncode == 2
    assert len(proc.stderr.splitlines()) == 1 and "--mode" in proc.stderr


def test_run_from_a_file_path(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from fuzzyavoid.scenario import load_builtin

    path = tmp_path / "copy.toml"
    path.write_text(load_builtin("paper-4.1-A2").to_toml())
    assert main(["run", str(path), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["name"] == "paper-4.1-A2"


def test_human_summary(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", "paper-4.2-conventional"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("paper-4.2-conventional (mode default): ")
    for word in ("min clearance", "obstacle 2", "rotation", "path length"):
        assert word in out


def test_trajectory_needs_json(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", "paper-4.2", "--trajectory"]) == 2
    assert capsys.readouterr().err.splitlines() == ["error: --trajectory needs --json"]


def test_help_mentions_exit_status_3() -> None:
    proc = _cli("run", "--help")
    assert proc.returncode == 0
    assert "3  a plot or GIF was asked for but matplotlib is missing" in proc.stdout
    assert "pip install 'fuzzyavoid[plot]'" in proc.stdout


def test_missing_matplotlib_exit_3(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # make "import matplotlib" fail in this process
    for mod in [m for m in sys.modules if m == "matplotlib" or m.startswith("matplotlib.")]:
        monkeypatch.delitem(sys.modules, mod)
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    out = tmp_path / "x.png"
    assert main(["run", "paper-4.1-A2", "--plot", str(out)]) == 3
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and "pip install 'fuzzyavoid[plot]'" in err[0]
    assert not out.exists()
    assert main(["demo", "--plot", str(out)]) == 3
    captured = capsys.readouterr()
    assert "proposed" in captured.out and "conventional" in captured.out  # summary still printed
    assert "pip install 'fuzzyavoid[plot]'" in captured.err
    # the plain demo (no --plot) on a base install: the summary, a note, exit 0
    monkeypatch.chdir(tmp_path)
    assert main(["demo"]) == 0
    captured = capsys.readouterr()
    assert "conventional" in captured.out and "pip install 'fuzzyavoid[plot]'" in captured.out
    assert not (tmp_path / "fuzzyavoid-demo.png").exists()


@needs_matplotlib
def test_demo_writes_a_png(tmp_path: Path) -> None:
    out = tmp_path / "demo.png"
    proc = _cli("demo", "--plot", str(out))
    assert proc.returncode == 0, proc.stderr
    data = out.read_bytes()
    assert data.startswith(PNG_MAGIC) and len(data) > 10_000
    lines = proc.stdout.splitlines()
    assert lines[0].startswith("proposed:") and lines[1].startswith("conventional:")
    for line in lines[:2]:
        assert "min clearance" in line and "total rotation" in line


@needs_matplotlib
def test_demo_default_file_and_mode(tmp_path: Path) -> None:
    proc = _cli("demo", "--mode", "paper", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "fuzzyavoid-demo.png").read_bytes().startswith(PNG_MAGIC)


@needs_matplotlib
def test_run_plots(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    png, gif, mf = tmp_path / "run.png", tmp_path / "run.gif", tmp_path / "mf.png"
    status = main(
        [
            "run",
            "paper-4.1-B2",
            "--plot",
            str(png),
            "--gif",
            str(gif),
            "--mf-plot",
            str(mf),
            "--mf-time",
            "2.0",
        ]
    )
    assert status == 0, capsys.readouterr().err
    assert png.read_bytes().startswith(PNG_MAGIC)
    assert mf.read_bytes().startswith(PNG_MAGIC)
    assert gif.read_bytes()[:6] in (b"GIF87a", b"GIF89a")
    assert "cycle at t = 2.0 s" in capsys.readouterr().out


@needs_matplotlib
def test_json_stdout_stays_parseable_with_plots(tmp_path: Path) -> None:
    png = tmp_path / "run.png"
    proc = _cli("run", "paper-4.1-A2", "--json", "--plot", str(png))
    assert proc.returncode == 0, proc.stderr
    json.loads(proc.stdout)  # the "wrote ..." note goes to stderr
    assert png.exists()


def test_version_prints_the_package_version_and_exits_0(
    capsys: pytest.CaptureFixture[str],
) -> None:
    import fuzzyavoid

    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"fuzzyavoid {fuzzyavoid.__version__}"
    proc = subprocess.run(
        [sys.executable, "-m", "fuzzyavoid", "--version"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == f"fuzzyavoid {fuzzyavoid.__version__}"
