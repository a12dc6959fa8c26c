"""docs/own-robot.md's examples: the MuJoCo loop (mj_step1/mj_step2, Mdot by finite
differences) and the Pinocchio model in simulate(plant=...) track within the torque bounds.
Each is skipped, with the package's name, when its extra is not installed (the test command
installs both)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def load(name: str):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_mujoco_loop_tracks_within_the_bounds() -> None:
    pytest.importorskip("mujoco", reason="MuJoCo is not installed (pip install mujoco)")
    out = load("own_robot_mujoco").main()
    assert out["u_peak_1"] <= 30.0 and out["u_peak_2"] <= 8.0
    assert out["rms_e1_last_2s"] < 1e-2, out


def test_pinocchio_plant_tracks_within_the_bounds() -> None:
    pytest.importorskip("pinocchio", reason="Pinocchio is not installed (pip install pin)")
    out = load("own_robot_pinocchio").main()
    assert out["bound_violations"] == 0
    assert out["u_peak_1"] <= 30.0 and out["u_peak_2"] <= 8.0
    assert out["rms_e1"] < 1e-2, out
