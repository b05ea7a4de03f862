"""``scripts/test.sh`` installs system packages only when asked (``--with-ros`` or
``FUZZYAVOID_WITH_ROS=1``), and CI asks. Run against stand-ins for apt-get, dpkg-query, sudo and
python3 that only write down how they were called (python3 then fails, which stops the script
before it builds anything), so nothing on the machine changes."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest

#: Repository root (tests/python -> tests -> root).
REPO_ROOT = Path(__file__).resolve().parents[2]
TEST_SH = REPO_ROOT / "scripts" / "test.sh"
#: The exit status of the stand-in python3: the script stops there.
STOPPED = 97

needs_bash = pytest.mark.skipif(shutil.which("bash") is None, reason="bash is not installed")


def _run(tmp_path: Path, *args: str, env: dict[str, str] | None = None) -> tuple[int, str, str]:
    """Run test.sh with the stand-ins first on PATH; (exit status, their calls, stderr)."""
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir(exist_ok=True)
    log = tmp_path / "calls.log"
    log.write_text("")
    stands = {
        "apt-get": "exit 0",
        "dpkg-query": "echo 'install ok installed'",
        "sudo": 'exec "$@"',
        "python3": f"exit {STOPPED}",
    }
    for name, body in stands.items():
        path = bin_dir / name
        path.write_text(f'#!/bin/sh\necho "{name} $*" >> "{log}"\n{body}\n')
        path.chmod(0o755)
    full_env = {k: v for k, v in os.environ.items() if k != "FUZZYAVOID_WITH_ROS"}
    full_env["PATH"] = f"{bin_dir}{os.pathsep}{full_env.get('PATH', '')}"
    full_env.update(env or {})
    proc = subprocess.run(
        ["bash", str(TEST_SH), *args], capture_output=True, text=True, env=full_env, timeout=60
    )
    return proc.returncode, log.read_text(), proc.stderr


@needs_bash
def test_by_default_no_system_package_is_looked_at_or_installed(tmp_path: Path) -> None:
    status, calls, err = _run(tmp_path)
    assert status == STOPPED  # it went on to make the virtual environment
    assert calls.splitlines() == ["python3 -m venv .venv"]
    assert "ROS 1 packages not installed (--with-ros installs them)" in err


@needs_bash
@pytest.mark.parametrize(
    ("args", "env"),
    [(["--with-ros"], {}), ([], {"FUZZYAVOID_WITH_ROS": "1"})],
    ids=["flag", "environment"],
)
def test_with_ros_runs_the_system_setup_first(
    args: list[str], env: dict[str, str], tmp_path: Path
) -> None:
    status, calls, _ = _run(tmp_path, *args, env=env)
    assert status == STOPPED
    lines = calls.splitlines()
    # ci-setup.sh asked dpkg about each package (all "installed" here, so no apt-get) ...
    assert sum(line.startswith("dpkg-query ") for line in lines) == 6
    assert "ros-core" in calls and not any(line.startswith("apt-get") for line in lines)
    # ... before the build
    assert lines[-1] == "python3 -m venv .venv"


@needs_bash
@pytest.mark.parametrize(
    ("args", "env", "message"),
    [
        (["--ros"], {}, "test.sh: unknown argument '--ros' (known: --with-ros, --help)"),
        ([], {"FUZZYAVOID_WITH_ROS": "yes"}, "FUZZYAVOID_WITH_ROS must be 0 or 1, got 'yes'"),
    ],
    ids=["unknown-argument", "bad-environment"],
)
def test_bad_arguments_stop_before_anything_runs(
    args: list[str], env: dict[str, str], message: str, tmp_path: Path
) -> None:
    status, calls, err = _run(tmp_path, *args, env=env)
    assert status == 2 and calls == ""
    assert message in err and len(err.splitlines()) == 1


def test_ci_asks_for_the_ros_packages() -> None:
    lines = (REPO_ROOT / ".ci" / "run").read_text().splitlines()
    assert "bash scripts/test.sh --with-ros" in lines
