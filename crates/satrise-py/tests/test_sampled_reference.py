"""Scenario dicts take the new trajectory kinds and the SNR noise key: a sampled reference
from NumPy arrays (natural cubic spline, satrise_sim::sampled), a sum of terms, and
sensor.q_noise_snr_db; each bad value raises ScenarioError naming its key."""

from __future__ import annotations

import copy
import math
import tomllib
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import satrise

SCENARIOS = Path(__file__).resolve().parents[2] / "satrise-sim" / "scenarios"
DURATION = 3.0


def default() -> dict[str, Any]:
    with open(SCENARIOS / "default.toml", "rb") as f:
        s = tomllib.load(f)
    s["simulation"]["duration"] = DURATION
    s.setdefault("metrics", {}).pop("window_start", None)
    return s


def sine_table(amplitude: float, dt: float = 0.002) -> tuple[np.ndarray, np.ndarray]:
    """The default scenario's joint reference A sin(t)(1 - exp(-0.3 t^3)), sampled."""
    t = np.arange(0.0, DURATION + dt / 2, dt)
    return t, amplitude * np.sin(t) * (1.0 - np.exp(-0.3 * t**3))


def test_numpy_tables_track_like_the_analytic_reference() -> None:
    s = default()
    analytic = satrise.simulate(s)
    t, y0 = sine_table(0.7)
    _, y1 = sine_table(1.2)
    s["trajectory"]["joints"] = [
        {"kind": "sampled", "times": t, "values": y0},
        {"kind": "sampled", "times": t, "values": y1},
    ]
    sampled = satrise.simulate(s)
    assert np.max(np.abs(sampled.qd[:, 0] - analytic.qd[:, 0])) < 1e-7
    assert np.max(np.abs(sampled.q - analytic.q)) < 1e-5


def test_a_sum_of_terms_in_degrees_from_a_dict() -> None:
    s = default()
    s["trajectory"]["joints"][0] = {
        "kind": "sum",
        "start_rate": 0.3,
        "start_on": "whole",
        "units": "degrees",
        "terms": [
            {"kind": "constant", "value": 10.0},
            {"kind": "sine", "amplitude": 20.0, "omega": 1.0},
            {"kind": "sine", "amplitude": 5.0, "omega": 3.0, "phase": 0.5},
        ],
    }
    r = satrise.simulate(s)
    t = r.t
    f = 1.0 - np.exp(-0.3 * t**3)
    expected = np.radians(10.0 + 20.0 * np.sin(t) + 5.0 * np.sin(3.0 * t + 0.5)) * f
    assert np.max(np.abs(r.qd[:, 0] - expected)) < 1e-12


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda j: j.update(times=np.array([0.0, 1.0, 0.5, 3.0]), values=np.zeros(4)),
         "trajectory.joints[0].times: times must increase strictly"),
        (lambda j: j.update(times=np.array([0.0, 1.0, 3.0]), values=np.array([0.0, math.nan, 0.0])),
         "trajectory.joints[0].times: value 1 is not finite"),
        (lambda j: j.update(times=np.array([0.0, 3.0]), values=np.zeros(2)),
         "trajectory.joints[0].times: has 2 samples, at least 3 are needed"),
        (lambda j: j.update(times=np.array([0.0, 1.0, 2.0]), values=np.zeros(3)),
         "trajectory.joints[0].times: ends at t = 2 s, before simulation.duration = 3 s"),
        (lambda j: j.update(times=np.array([0.0, 1.0, 3.0])),
         "trajectory.joints[0].values: is missing"),
    ],
)
def test_bad_tables_name_their_key(edit: Any, message: str) -> None:
    s = default()
    joint: dict[str, Any] = {"kind": "sampled"}
    edit(joint)
    s["trajectory"]["joints"][0] = joint
    with pytest.raises(satrise.ScenarioError, match=message.replace("[", r"\[").replace("]", r"\]")):
        satrise.simulate(s)


def test_noise_by_snr_equals_noise_by_its_standard_deviation() -> None:
    with open(SCENARIOS / "measurement_noise.toml", "rb") as f:
        base = tomllib.load(f)
    base["simulation"]["duration"] = 1.0
    base.setdefault("metrics", {}).pop("window_start", None)
    by_snr = copy.deepcopy(base)
    by_snr["sensor"].pop("q_noise_std")
    by_snr["sensor"].update(q_noise_snr_db=70.0, q_signal_power=1.0)
    by_std = copy.deepcopy(base)
    by_std["sensor"]["q_noise_std"] = math.sqrt(1.0 * 10 ** (-70.0 / 10.0))
    a, b = satrise.simulate(by_snr), satrise.simulate(by_std)
    assert np.array_equal(a.q, b.q)
    both = copy.deepcopy(by_snr)
    both["sensor"]["q_noise_std"] = 1e-4
    with pytest.raises(satrise.ScenarioError, match="sensor.q_noise_snr_db: give q_noise_std or q_noise_snr_db"):
        satrise.simulate(both)
