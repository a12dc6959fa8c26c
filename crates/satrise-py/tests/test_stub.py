"""The type stub matches the native module (mypy.stubtest) and the package type-checks."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import satrise

PACKAGE = Path(satrise.__file__).parent


def test_stubtest() -> None:
    p = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "satrise._satrise"], capture_output=True, text=True, check=False
    )
    assert p.returncode == 0, p.stdout + p.stderr


def test_mypy_strict_on_the_package() -> None:
    p = subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", "-p", "satrise"], capture_output=True, text=True, check=False, cwd=PACKAGE.parent.parent
    )
    assert p.returncode == 0, p.stdout + p.stderr


def test_typed_marker_and_stub_are_installed() -> None:
    assert (PACKAGE / "py.typed").exists()
    assert (PACKAGE / "_satrise.pyi").exists()
