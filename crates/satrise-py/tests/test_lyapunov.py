"""The Lyapunov monitor and the origin-rate analysis from Python (see docs/lyapunov.md)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

import satrise

LIGHT_JOINT = Path(__file__).resolve().parents[2] / "satrise-sim" / "scenarios" / "lyapunov_light_joint.toml"


def light_joint(**overrides: Any) -> satrise.SimResult:
    return satrise.simulate(str(LIGHT_JOINT), **{"simulation.duration": 3.0, **overrides})


def test_light_joint_run_is_consistent_with_the_proof() -> None:
    mon = light_joint().monitor
    assert mon is not None
    assert mon["conditions"] is not None and mon["conditions"].all_hold
    assert mon["p_nonnegative"] and mon["v_non_increasing"] and mon["consistent"]
    assert mon["v_increases"] == 0 and mon["clamped_samples"] == 0
    assert mon["v_l"][-1] < 0.25 * mon["v_l"][0]
    assert mon["origin_rate"] < 0.0
    assert mon["m_lower"] == pytest.approx(0.01) and mon["m_upper"] == pytest.approx(0.01)


def test_heavy_joint_with_conditions_satisfied_lets_v_l_rise() -> None:
    heavy = {
        "plant.mass": 3.0,
        "controller.alpha3": 40.0,
        "controller.gamma1": [60.0],
        "controller.gamma2": 30.0,
        "controller.beta": 0.05,
    }
    mon = light_joint(**heavy).monitor
    assert mon is not None
    assert mon["conditions"].all_hold and mon["p_nonnegative"]
    assert not mon["v_non_increasing"] and not mon["consistent"]
    assert mon["origin_rate"] > 0.0


def test_origin_rate_sign_and_errors() -> None:
    light = satrise.Gains(alpha1=2.0, alpha2=0.01, alpha3=8.0, gamma1=[15.0], gamma2=8.5, beta=0.02)
    assert satrise.lyapunov_origin_rate(light, 0.01) < 0.0
    assert satrise.lyapunov_origin_rate(light, 1.0) > 0.0
    for bad in [0.0, -1.0, float("nan"), float("inf")]:
        with pytest.raises(satrise.InputError, match="inertia must be finite and > 0"):
            satrise.lyapunov_origin_rate(light, bad)
    with pytest.raises(ValueError):
        satrise.lyapunov_origin_rate(light, 0.0)
