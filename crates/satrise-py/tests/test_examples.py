"""The examples at the repository root run and write their figures."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


@pytest.mark.parametrize(
    "script, figures",
    [
        ("saturated_run.py", ["saturated_run.png"]),
        ("walkthrough.py", ["tracking.png", "error.png", "torque.png", "lyapunov.png"]),
    ],
)
def test_example_runs(script: str, figures: list[str], tmp_path: Path) -> None:
    p = subprocess.run(
        [sys.executable, str(EXAMPLES / script), str(tmp_path)],
        capture_output=True,
        text=True,
        check=False,
        cwd=tmp_path,
    )
    assert p.returncode == 0, p.stdout + p.stderr
    for name in figures:
        assert (tmp_path / name).stat().st_size > 1000, name


def test_robustness_study_on_dask_runs(tmp_path: Path) -> None:
    pytest.importorskip("dask.distributed")
    pytest.importorskip("pandas")
    p = subprocess.run(
        [sys.executable, str(EXAMPLES / "robustness_study_dask.py"), "--runs", "200", "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        check=False,
        cwd=tmp_path,
        timeout=120,
    )
    assert p.returncode == 0, p.stdout + p.stderr
    assert "200 runs on 2 worker(s)" in p.stdout, p.stdout
    assert (tmp_path / "robustness_dask.png").stat().st_size > 1000
    assert len((tmp_path / "robustness_dask.csv").read_text().splitlines()) == 201
