"""The README's Python example runs as written (and says what it prints)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[2] / "README.md"


def _blocks() -> list[str]:
    return re.findall(r"```python\n(.*?)```", README.read_text(encoding="utf-8"), flags=re.S)


@pytest.mark.parametrize("index", range(len(_blocks())))
def test_the_readme_python_example_runs(index: int, capsys: pytest.CaptureFixture[str]) -> None:
    code = _blocks()[index]
    exec(compile(code, f"README.md python block {index}", "exec"), {"__name__": "readme"})
    out = capsys.readouterr().out
    # the widths the comment quotes (paper Table 3), to its two decimals
    if "min_width" in code:
        widths = [round(float(w), 2) for w in out.splitlines()[0].split()]
        assert widths == [0.78, 1.35]
