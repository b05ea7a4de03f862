"""The pictures' options of ``fuzzyavoid run``: the checked ``--mf-time`` (docs/BAD_INPUT.md
row F23)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest
from fuzzyavoid.cli import main

HAVE_MATPLOTLIB = importlib.util.find_spec("matplotlib") is not None
needs_matplotlib = pytest.mark.skipif(
    not HAVE_MATPLOTLIB,
    reason="matplotlib is not installed (pip install 'fuzzyavoid[plot]'); plots cannot be tested",
)


# --------------------------------------------------------------------------------------------
# Bad input: docs/BAD_INPUT.md F23 (--mf-time)


@needs_matplotlib
@pytest.mark.parametrize(
    ("mf_time", "message"),
    [
        (
            "500",
            "error: --mf-time: 500 s is past the end of the episode, which lasted 6.4 s "
            "(reached): give a time from 0 to 6.4",
        ),
        ("6.5", "error: --mf-time: 6.5 s is past the end of the episode, which lasted 6.4 s"),
        ("-1", "error: --mf-time: must be >= 0 s (the episode starts at 0), got -1.0"),
        ("-0.01", "error: --mf-time: must be >= 0 s (the episode starts at 0), got -0.01"),
    ],
    ids=["F23-far-past-the-end", "F23-just-past-the-end", "F23-negative", "F23-just-negative"],
)
def test_f23_an_mf_time_outside_the_episode_is_exit_2(
    mf_time: str, message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "mf.png"
    argv = ["run", "paper-4.1-B2", "--mf-plot", str(out), f"--mf-time={mf_time}"]
    assert main(argv) == 2
    captured = capsys.readouterr()
    err = captured.err.splitlines()
    assert len(err) == 1 and err[0].startswith(message), err
    assert captured.out == "" and not out.exists()  # nothing printed, nothing written


@needs_matplotlib
@pytest.mark.parametrize("mf_time", ["0", "6.4"], ids=["F23-start", "F23-end"])
def test_f23_the_episode_s_own_span_is_accepted(
    mf_time: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "mf.png"
    assert main(["run", "paper-4.1-B2", "--mf-plot", str(out), "--mf-time", mf_time]) == 0
    assert out.exists()
    at = {"0": "0.0", "6.4": "6.3"}[mf_time]  # the end: the last cycle, which starts at 6.3 s
    assert f"(cycle at t = {at} s)" in capsys.readouterr().out
