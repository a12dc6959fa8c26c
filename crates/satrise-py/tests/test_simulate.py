"""simulate: scenarios as dicts, TOML paths or the default; results; failures."""

from __future__ import annotations

import csv
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from conftest import short

import satrise

SIGNALS = ["q", "qdot", "qd", "qd_dot", "e1", "e2", "u", "u_commanded", "w", "s"]


def test_default_scenario_result_shapes_and_metrics() -> None:
    r = satrise.simulate(**short())
    n = len(r)
    assert n == 1001 and r.dof == 2 and r.duration == 1.0
    assert r.t.shape == (n,)
    for name in SIGNALS:
        arr = getattr(r, name)
        assert arr.shape == (n, 2), name
        np.testing.assert_array_equal(r.signals[name], arr)
    np.testing.assert_array_equal(r.limit, [30.0, 8.0])
    assert np.all(np.abs(r.u) <= r.limit)
    m = r.metrics
    assert m["bound_violations"] == 0 and m["samples"] == n
    assert m["max_u"].shape == (2,)
    assert set(m) >= {"rms_e1", "max_e1", "max_e1_overall", "saturation_share", "last_saturated", "control_energy"}
    mon = r.monitor
    assert mon is not None
    assert mon["v_l"].shape == mon["t"].shape == mon["p"].shape
    assert isinstance(mon["conditions"], satrise.ConditionReport) or mon["conditions"] is None
    assert "rms_e1" in repr(r)
    assert r.summary("x").startswith("scenario: x\n")


def test_overrides_dotted_and_double_underscore_agree() -> None:
    a = satrise.simulate(**short(**{"controller.beta": 3.0}))
    b = satrise.simulate(simulation__duration=1.0, controller__beta=3.0)
    np.testing.assert_array_equal(a.u, b.u)
    c = satrise.simulate(**short())
    assert not np.array_equal(a.u, c.u)


def test_override_none_removes_a_key() -> None:
    r = satrise.simulate(**short(**{"simulation.actuator_limit": None, "simulation.monitor": False}))
    assert r.monitor is None


def test_dict_and_toml_path_scenarios_agree(pendulum_scenario: dict[str, Any], tmp_path: Path) -> None:
    a = satrise.simulate(pendulum_scenario)
    path = tmp_path / "pendulum.toml"
    path.write_text(
        """
[plant]
kind = "pendulum"
length = 0.5
mass = 1.0
viscous = 0.05

[controller]
alpha1 = 4.0
alpha2 = 1.0
alpha3 = 20.0
gamma1 = 6.0
gamma2 = 20.0
beta = 1.0

[trajectory]
joints = [{ kind = "sine", amplitude = 0.5, omega = 2.0, start_rate = 5.0 }]

[simulation]
duration = 2.0
period = 1e-3
q0 = [0.3]
"""
    )
    b = satrise.simulate(path)
    c = satrise.simulate(str(path))
    np.testing.assert_array_equal(a.q, b.q)
    np.testing.assert_array_equal(b.u, c.u)
    assert a.q.shape == (2001, 1)
    assert np.all(np.abs(a.u) <= 6.0)


def test_numpy_values_in_scenarios(pendulum_scenario: dict[str, Any]) -> None:
    pendulum_scenario["simulation"]["q0"] = np.array([0.3])
    pendulum_scenario["controller"]["beta"] = np.float64(1.0)
    a = satrise.simulate(pendulum_scenario)
    pendulum_scenario["simulation"]["q0"] = [0.3]
    pendulum_scenario["controller"]["beta"] = 1.0
    np.testing.assert_array_equal(a.q, satrise.simulate(pendulum_scenario).q)


def test_urdf_scenario(urdf_path: Path) -> None:
    r = satrise.simulate(
        {
            "plant": {"kind": "urdf", "path": str(urdf_path), "locked": {"wrist": 0.0}},
            "controller": {"alpha1": 4.0, "alpha2": 1.0, "alpha3": 20.0, "gamma1": [40.0, 15.0], "gamma2": 20.0, "beta": 1.0},
            "trajectory": {"joints": [{"kind": "constant", "value": 0.2}, {"kind": "constant", "value": -0.1}]},
            "simulation": {"duration": 0.5, "period": 1e-3},
        }
    )
    assert r.q.shape == (501, 2)


def test_simulation_error_carries_t_and_signal() -> None:
    with pytest.raises(satrise.SimulationError) as info:
        satrise.simulate(**short(**{"controller.alpha1": 1e308}))
    e = info.value
    assert isinstance(e, satrise.SatriseError) and not isinstance(e, ValueError)
    assert e.t == 0.0
    assert e.signal == "h"
    assert str(e) == "controller error at t = 0.000000 s: signal h overflowed although every input was finite (inputs out of range)"


def read_csv(path: Path) -> tuple[list[str], np.ndarray]:
    with path.open() as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(x) for x in row] for row in rows[1:]])


def test_trajectory_equals_the_cli_output(tmp_path: Path) -> None:
    out = tmp_path / "out"
    proc = subprocess.run(
        [sys.executable, "-m", "satrise", "run", "--out", str(out)], capture_output=True, text=True, check=False
    )
    assert proc.returncode == 0, proc.stderr
    assert "scenario: default (embedded)" in proc.stdout
    header, data = read_csv(out / "log.csv")
    r = satrise.simulate()
    np.testing.assert_array_equal(data[:, 0], r.t)
    for name in SIGNALS:
        cols = [header.index(f"{name}_{i}") for i in range(r.dof)]
        np.testing.assert_array_equal(data[:, cols], getattr(r, name), err_msg=name)
    assert (out / "log.csv").read_text() == r.to_csv()
    assert r.summary("default (embedded)") in proc.stdout


def test_runs_release_the_gil() -> None:
    import threading

    done = threading.Event()
    results: list[Any] = []

    def work() -> None:
        results.append(satrise.sweep(grid={"simulation.duration": [4.0, 4.0]}))
        results.append(satrise.simulate(**{"simulation.duration": 4.0}))
        done.set()

    thread = threading.Thread(target=work)
    spins = 0
    thread.start()
    while not done.is_set():
        spins += 1
    thread.join()
    assert len(results) == 2
    # With the GIL held by the runs, this thread could not have spun while they ran.
    assert spins > 10_000


def test_summary_names_the_saturation_threshold_used() -> None:
    r = satrise.simulate(None, **{"metrics.saturation_threshold": 0.9, "simulation.duration": 1.0})
    assert r.metrics["saturation_threshold"] == 0.9
    assert "time near saturation (>= 90%)" in r.summary()
    assert "(>= 95%)" in satrise.simulate(None, **{"simulation.duration": 1.0}).summary()


def test_torque_smoothness_metrics_in_simulate_and_sweep() -> None:
    import numpy as np

    r = satrise.simulate(None, **{"simulation.duration": 3.0, "simulation.monitor": False})
    m = r.metrics
    assert m["smoothness_cutoff"] == 50.0
    for key in ("torque_variation", "torque_rate_rms", "torque_high_share"):
        v = np.asarray(m[key])
        assert v.shape == (2,) and np.all(np.isfinite(v)) and np.all(v >= 0), key
    assert np.all(np.asarray(m["torque_high_share"]) <= 1.0)
    # The sampled sgn term chatters: the torque travels far more than the trajectory needs.
    assert m["torque_variation"][0] > 50.0
    table = satrise.sweep(base=None, grid={"controller.beta": [10.0, 26.0], "simulation.duration": [3.0]})
    assert table["torque_variation_0"].shape == (2,)
    # A larger beta chatters more.
    assert table["torque_variation_0"][1] > table["torque_variation_0"][0]
