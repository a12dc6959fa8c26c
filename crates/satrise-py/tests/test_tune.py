"""satrise._satrise.tune: CMA-ES over dotted scenario keys with a fixed budget."""

from __future__ import annotations

import pytest

import satrise
from satrise import tune

SHORT = {"simulation.duration": 2.0}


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
