"""satrise._satrise.tune: CMA-ES over dotted scenario keys with a fixed budget."""

from __future__ import annotations

import pytest

import satrise
from satrise import tune

# SatRISE gains that pass (23)-(26) and the Hurwitz test: tuning rejects candidates that do
# not, and the default's fail it on joint 1 (beta alone cannot mend that).
SHORT = {
    "simulation.duration": 2.0,
    "controller.alpha1": 1.0,
    "controller.alpha3": 100.0,
    "controller.gamma2": 5.0,
}


def test_tune_lowers_the_cost_within_the_budget_and_repeats_for_a_seed() -> None:
    a = tune(params={"controller.beta": (1.0, 60.0)}, budget=9, seed=3, **SHORT)
    assert a["evaluations"] <= 9
    assert a["cost"] <= a["initial_cost"]
    assert 1.0 <= a["best"]["controller.beta"] <= 60.0
    assert "beta = " in a["scenario_toml"]
    b = tune(params={"controller.beta": (1.0, 60.0)}, budget=9, seed=3, **SHORT)
    assert a == b


def test_tune_names_bad_inputs() -> None:
    with pytest.raises(satrise.ScenarioError, match="controller.beta"):
        tune(params={"controller.beta": (5.0, 1.0)}, budget=9, **SHORT)
    with pytest.raises(satrise.ScenarioError, match="tune.budget"):
        tune(params={"controller.beta": (1.0, 5.0)}, budget=2, **SHORT)
    with pytest.raises(satrise.ScenarioError, match="pair"):
        tune(params={"controller.beta": "wide"}, budget=9, **SHORT)


def test_tune_rejects_inadmissible_satrise_gains() -> None:
    r = tune(
        params={
            "controller.alpha1": (0.6, 60.0),
            "controller.alpha3": (4.0, 400.0),
            "controller.gamma2": (4.0, 400.0),
            "controller.beta": (2.6, 260.0),
        },
        budget=25,
        seed=3,
        **{"simulation.duration": 2.0},
    )
    assert r["initial_admissible"] is False
    assert r["rejected"] > 0
    with pytest.raises(satrise.ScenarioError, match="no candidate"):
        tune(params={"controller.beta": (0.1, 100.0)}, budget=5, **{"simulation.duration": 2.0})
