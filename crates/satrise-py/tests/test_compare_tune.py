"""satrise.compare(..., tune=BUDGET): every controller tuned with the same budget, cost and
seed before the comparison, as `satrise compare --tune`."""

from __future__ import annotations

import tomllib

import pytest

import satrise

SHORT = {"simulation.duration": 1.0}
# SatRISE gains that pass (23)-(26) and the Hurwitz test (the default's fail it on joint 1:
# then SatRISE is tuned from the designer's gains and may end above the default's cost).
ADMISSIBLE = {
    "controller.alpha1": 1.0,
    "controller.alpha3": 100.0,
    "controller.gamma2": 5.0,
}


def test_compare_tunes_every_controller_and_repeats_for_a_seed() -> None:
    a = satrise.compare(tune=4, seed=2, **SHORT, **ADMISSIBLE)
    assert a.tuned is not None and len(a.tuned) == len(a) == 6
    assert [t["name"] for t in a.tuned] == a.names
    assert [t["table"] for t in a.tuned][:2] == ["controller", "baselines.0"]
    for t in a.tuned:
        assert t["evaluations"] <= 4
        assert t["cost"] <= t["initial_cost"]
        assert all(k.startswith(t["table"] + ".") for k in t["best"])
    assert a.tuned_toml is not None
    tuned = tomllib.loads(a.tuned_toml)
    assert tuned["controller"]["beta"] == a.tuned[0]["best"]["controller.beta"]
    b = satrise.compare(tune=4, seed=2, **SHORT, **ADMISSIBLE)
    assert a.tuned == b.tuned
    assert a.rows == b.rows


def test_compare_without_tune_has_no_tunings() -> None:
    c = satrise.compare(**SHORT)
    assert c.tuned is None and c.tuned_toml is None


def test_compare_tune_names_bad_inputs() -> None:
    with pytest.raises(satrise.ScenarioError, match="tune.budget"):
        satrise.compare(tune=2, **SHORT)
    with pytest.raises(satrise.ScenarioError, match="tune.weight"):
        satrise.compare(tune=4, weight=-1.0, **SHORT)


def test_dotted_keys_index_arrays_natively_and_in_distributed() -> None:
    from satrise import distributed as sd

    r = satrise.simulate(**SHORT, **{"baselines.2.kp.1": 50.0, "controller.gamma1.0": 25.0})
    assert r.metrics["limit"][0] == 25.0
    for bad, message in [
        ("baselines.5.kp", "index 5 is out of range, baselines has 5 entries"),
        ("baselines.x.kp", "is not an index"),
    ]:
        with pytest.raises(satrise.ScenarioError, match=message):
            satrise.simulate(**SHORT, **{bad: 1.0})
        with pytest.raises(satrise.ScenarioError, match=message):
            sd.set_dotted(sd.default_scenario(), bad, 1.0)
    sc = sd.default_scenario()
    sd.set_dotted(sc, "baselines.2.kp.1", 50.0)
    assert sc["baselines"][2]["kp"] == [400.0, 50.0]
