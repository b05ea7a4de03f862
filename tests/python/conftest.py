"""Shared fixtures for the Python tests.

``fa_io`` gives the :mod:`fuzzyavoid.io` module. ``carmen_logs`` locates the CARMEN laser logs
used by the reader tests and ``barn_file`` BARN's worlds; they are not part of the repository
(see ``read_carmen``'s module docstring and the data's own provenance file for their origin and
credits).
"""

from __future__ import annotations

import importlib
import os
from pathlib import Path
from types import ModuleType

import pytest

#: Repository root: two levels above this directory (tests/python -> tests -> root).
REPO_ROOT: Path = Path(__file__).resolve().parent.parent.parent

#: File names of the logs inside the data directory.
CARMEN_LOG_FILES: dict[str, str] = {
    "intel": "intel-corrected.log.gz",
    "fr079": "freiburg-079-corrected.log.gz",
}


def carmen_data_dir() -> Path:
    """Directory holding the CARMEN logs: ``$FUZZYAVOID_DATA`` or ``<repo>/../shared/data``."""
    env = os.environ.get("FUZZYAVOID_DATA")
    if env:
        return Path(env)
    return REPO_ROOT.parent / "shared" / "data"


def _missing_data(reason: str, required: str = "the laser logs") -> None:
    """Skip the test, or fail it when running in CI (``CI=true``: ``required`` are required)."""
    if os.environ.get("CI", "").strip().lower() == "true":
        pytest.fail(f"{reason} (CI=true: {required} are required)")
    pytest.skip(reason)


@pytest.fixture(scope="session")
def fa_io() -> ModuleType:
    """Return the ``fuzzyavoid.io`` module."""
    return importlib.import_module("fuzzyavoid.io")


@pytest.fixture(scope="session")
def barn_file() -> Path:
    """Path of BARN's ``barn/worlds.json`` in the data directory (see :func:`carmen_data_dir`);
    skips (fails under ``CI=true``) when it is absent."""
    path = carmen_data_dir() / "barn" / "worlds.json"
    if not path.is_file():
        _missing_data(
            f"BARN worlds file not found: {path} (set FUZZYAVOID_DATA to the folder holding "
            "barn/worlds.json)",
            required="the BARN worlds",
        )
    return path


@pytest.fixture(scope="session")
def carmen_logs() -> dict[str, Path]:
    """Paths of the CARMEN logs, ``{"intel": path, "fr079": path}``.

    Skips the test when they are absent (set ``FUZZYAVOID_DATA`` to the folder holding them),
    fails it instead when the environment variable ``CI`` is ``true``.
    """
    data_dir = carmen_data_dir()
    if not data_dir.is_dir():
        _missing_data(
            f"CARMEN laser logs not found: no directory {data_dir} "
            "(set FUZZYAVOID_DATA to the folder holding them)"
        )
    paths = {key: data_dir / name for key, name in CARMEN_LOG_FILES.items()}
    missing = [str(p) for p in paths.values() if not p.is_file()]
    if missing:
        _missing_data(
            f"CARMEN laser logs not found: {', '.join(missing)} "
            "(set FUZZYAVOID_DATA to the folder holding them)"
        )
    return paths
