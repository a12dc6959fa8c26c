"""sweep: parallel runs equal sequential simulate runs exactly."""

from __future__ import annotations

import itertools
from typing import Any

import numpy as np
import pytest

import satrise

SCALARS = ["rms_e1", "max_e1", "max_e1_overall", "saturation_share", "control_energy", "window_start"]


def test_grid_sweep_equals_sequential_runs() -> None:
    grid = {"controller.beta": [1.0, 3.0], "model.inertia_scale": [0.8, 1.0, 1.2]}
    base = {"simulation.duration": 1.0}
    table = satrise.sweep(base=None, grid={**{k: [v] for k, v in base.items()}, **grid})
    runs = list(itertools.product([1.0], *grid.values()))
    assert len(table["index"]) == len(runs) == 6
    np.testing.assert_array_equal(table["controller.beta"], [r[1] for r in runs])
    np.testing.assert_array_equal(table["model.inertia_scale"], [r[2] for r in runs])
    assert all(e is None for e in table["error"])
    for i, (duration, beta, scale) in enumerate(runs):
        r = satrise.simulate(
            **{"simulation.duration": duration, "controller.beta": beta, "model.inertia_scale": scale}
        )
        m = r.metrics
        for name in SCALARS:
            assert table[name][i] == m[name], (name, i)
        for j in range(2):
            assert table[f"max_u_{j}"][i] == m["max_u"][j]
            assert table[f"rms_e1_joint_{j}"][i] == m["rms_e1_joint"][j]
        assert r.monitor is not None
        assert table["p_min"][i] == r.monitor["p_min"]
        assert table["v_increases"][i] == r.monitor["v_increases"]


def test_list_sweep_equals_sequential_runs(pendulum_scenario: dict[str, Any]) -> None:
    second = {**pendulum_scenario, "controller": {**pendulum_scenario["controller"], "beta": 2.0}}
    table = satrise.sweep([pendulum_scenario, second], progress=True)
    for i, sc in enumerate([pendulum_scenario, second]):
        m = satrise.simulate(sc).metrics
        assert table["rms_e1"][i] == m["rms_e1"]
        assert table["control_energy"][i] == m["control_energy"]
    np.testing.assert_array_equal(table["index"], [0, 1])


def test_failed_runs_are_reported_in_the_error_column() -> None:
    table = satrise.sweep(grid={"simulation.duration": [0.2], "controller.alpha1": [2.0, 1e308]})
    assert table["error"][0] is None
    assert "overflowed" in table["error"][1]
    assert np.isnan(table["rms_e1"][1]) and not np.isnan(table["rms_e1"][0])


def test_sweep_argument_errors() -> None:
    with pytest.raises(satrise.InputError, match=r"^sweep needs scenarios=\[...\] or base=... with grid=\{...\}$"):
        satrise.sweep()
    with pytest.raises(satrise.InputError, match=r"^grid\['controller.beta'\] is empty$|^grid\[\"controller.beta\"\] is empty$"):
        satrise.sweep(grid={"controller.beta": []})
    with pytest.raises(satrise.ScenarioError, match=r"^run 1: invalid scenario: controller: beta must be > 0$"):
        satrise.sweep(grid={"controller.beta": [1.0, -1.0]})


RAGGED = [
    [[{"kind": "sine", "amplitude": 0.5, "omega": 2.0}], []],
    [[{"kind": "sine", "amplitude": 0.5, "omega": 2.0}, {"kind": "constant", "amplitude": 0.3}], [{"kind": "constant", "amplitude": 0.1}]],
]


def test_ragged_grid_values_become_an_object_column() -> None:
    grid = {"simulation.duration": [0.5], "disturbance.joints": RAGGED}
    table = satrise.sweep(grid=grid)
    col = table["disturbance.joints"]
    assert col.dtype == object and col.shape == (2,)
    assert list(col) == RAGGED
    for i, joints in enumerate(RAGGED):
        r = satrise.simulate(**{"simulation.duration": 0.5, "disturbance.joints": joints})
        assert table["rms_e1"][i] == r.metrics["rms_e1"]
        assert r.monitor is not None
        assert table["origin_rate"][i] == r.monitor["origin_rate"]
    assert table["rms_e1"][0] != table["rms_e1"][1]


def test_an_overflowing_run_is_reported_in_the_error_column_and_the_others_are_kept() -> None:
    """A run whose metric overflows (q0 = [1e200, -1e200]) is one failed row, naming the
    metric, with NaN metrics; the finite run beside it is unaffected."""
    table = satrise.sweep(
        grid={"simulation.duration": [0.1], "simulation.q0": [[0.5, -0.5], [1e200, -1e200]]},
    )
    assert table["error"][0] is None
    assert "the run's metric rms_e1 overflowed although every input was finite" in table["error"][1]
    assert np.isfinite(table["rms_e1"][0])
    assert np.isnan(table["rms_e1"][1])
