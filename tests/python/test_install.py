"""The package as installed: the extension is built on CPython's stable ABI (one wheel for every
CPython >= 3.9 of a platform, README "Set up on a fresh machine")."""

from __future__ import annotations

import platform
from pathlib import Path

import fuzzyavoid
import fuzzyavoid._core as core
import pytest


@pytest.mark.skipif(platform.python_implementation() != "CPython", reason="CPython's stable ABI")
def test_the_extension_is_built_for_the_stable_abi() -> None:
    name = Path(core.__file__).name
    assert name.startswith("_core.") and ".abi3." in name, name


def test_the_version_is_the_package_version() -> None:
    assert core.__version__ == fuzzyavoid.__version__
