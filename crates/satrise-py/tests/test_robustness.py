"""Payloads and robustness (issue #19): `[[payloads]]` through scenario keys, and
`satrise.robustness`, which runs the controller over the `[uncertainty]` set as
`satrise robustness` does."""

from __future__ import annotations

import math
from typing import Any

import pytest

import satrise

ARM: dict[str, Any] = {
    "plant": {"kind": "synthetic_arm", "dof": 3},
    "controller": {
        "alpha1": 2.0,
        "alpha2": 1.0,
        "alpha3": 68.25,
        "gamma1": [90.0, 80.0, 70.0],
        "gamma2": 67.5,
        "beta": 4.0,
    },
    "trajectory": {
        "joints": [
            {"kind": "sine", "amplitude": 0.3, "omega": 1.0, "start_rate": 1.0},
            {"kind": "sine", "offset": 0.3, "amplitude": 0.2, "omega": 1.2, "start_rate": 1.0},
            {"kind": "sine", "amplitude": 0.3, "omega": 0.8, "start_rate": 1.0},
        ]
    },
    "simulation": {"duration": 1.0, "period": 0.001, "q0": [0.1, 0.4, 0.1], "monitor": False},
}


def test_a_payload_on_the_plant_changes_the_run_and_names_bad_keys() -> None:
    bare = satrise.simulate(ARM)
    heavy = satrise.simulate(ARM, payloads=[{"link": "link3", "mass": 3.0, "com": [0.1, 0.0, 0.0]}])
    assert heavy.metrics["rms_e1"] != bare.metrics["rms_e1"]
    both = satrise.simulate(ARM, payloads=[{"link": "link3", "mass": 3.0, "on": "both"}])
    assert both.metrics["rms_e1"] != heavy.metrics["rms_e1"]
    with pytest.raises(satrise.ScenarioError, match=r"payloads\[0\]\.link: link \"hand\" is not in the robot"):
        satrise.simulate(ARM, payloads=[{"link": "hand", "mass": 1.0}])
    with pytest.raises(satrise.ScenarioError, match=r"payloads\[0\]\.mass: mass = -1 must be finite"):
        satrise.simulate(ARM, payloads=[{"link": "link3", "mass": -1.0}])


def test_robustness_reports_every_case_the_worst_and_the_tolerated_range() -> None:
    seen: list[tuple[int, int]] = []
    r = satrise.robustness(
        ARM,
        uncertainty={"inertia_scale": [1.0, 10.0], "points": 3, "tolerance": 1e-2, "max_bound_share": 0.5},
        progress=lambda done, total: seen.append((done, total)),
    )
    assert len(r["cases"]) == 3 and [c["inertia_scale"] for c in r["cases"]] == [1.0, 5.5, 10.0]
    alone = satrise.simulate(ARM)
    assert r["cases"][0]["rms_e1"] == alone.metrics["rms_e1"]
    worst = r["cases"][r["worst"]]["worst_joint_rms"]
    assert all(c["worst_joint_rms"] <= worst for c in r["cases"])
    assert r["passed"] == all(c["passed"] for c in r["cases"])
    assert r["summary"].startswith("robustness: ") and r["csv"].startswith("case,payload_mass,inertia_scale,")
    assert seen and seen[-1][0] == seen[-1][1]
    if r["tolerated_scale"] is not None:
        assert r["tolerated_scale"][0] == 1.0


def test_robustness_errors_name_the_key() -> None:
    with pytest.raises(satrise.ScenarioError, match="uncertainty: is missing"):
        satrise.robustness(ARM)
    with pytest.raises(satrise.ScenarioError, match=r"uncertainty\.inertia_scale: \[0, 1\] must be finite"):
        satrise.robustness(ARM, uncertainty={"inertia_scale": [0.0, 1.0], "tolerance": 1e-3})
    with pytest.raises(satrise.ScenarioError, match="unknown field `tolerence`"):
        satrise.robustness(ARM, uncertainty={"inertia_scale": [0.5, 1.0], "tolerence": 1e-3})


def test_design_says_when_nothing_passes() -> None:
    r = satrise.robustness(
        ARM, design=True, uncertainty={"inertia_scale": [0.5, 1.0], "points": 2, "tolerance": 1e-12}
    )
    assert r["chosen"] is None and r["designed_toml"] is None
    assert r["impossible"] is not None and "gamma1" in r["impossible"]
    assert [n for n, _ in r["tried"]][:2] == ["nominal model", "upper model (heaviest payload, largest scale)"]
    assert not r["passed"] and not math.isnan(r["cases"][0]["rms_e1"])
