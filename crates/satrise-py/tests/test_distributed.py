"""sweep(client=...): a sweep on a Dask cluster equals the local sweep row for row."""

from __future__ import annotations

import os
import threading
import time
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import numpy as np
import pytest

import satrise
from satrise import distributed as sd

dask_distributed = pytest.importorskip("dask.distributed")
pd = pytest.importorskip("pandas")

SHORT = {"simulation.duration": [0.5], "simulation.monitor": [False], "simulation.decimation": [100]}


@pytest.fixture(scope="module")
def client() -> Iterator[Any]:
    cluster = dask_distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address=None,
    )
    c = dask_distributed.Client(cluster)
    try:
        c.wait_for_workers(2, timeout=60)
        yield c
    finally:
        c.close()
        cluster.close()


def assert_tables_equal(got: dict[str, np.ndarray], want: dict[str, np.ndarray]) -> None:
    assert list(got) == list(want)
    for name, col in want.items():
        assert got[name].dtype == col.dtype, name
        assert got[name].shape == col.shape, name
        if col.dtype == object:
            assert list(got[name]) == list(col), name
        else:
            # Exact equality (NaN equals NaN).
            np.testing.assert_array_equal(got[name], col, err_msg=name, strict=True)


def noisy_grid() -> dict[str, list[Any]]:
    """Sensor noise with two seeds, gains, model errors, a list-valued key: 24 runs."""
    return {
        "simulation.duration": [1.0],
        "sensor.q_noise_std": [1e-4],
        "sensor.seed": [1, 2],
        "controller.beta": [1.0, 26.0],
        "model.inertia_scale": [0.5, 1.0, 2.0],
        "simulation.q0": [[0.5, -0.5], [0.1, 0.2]],
    }


@pytest.mark.parametrize("chunk_size", [1, 5, 24, None])
def test_grid_on_the_cluster_equals_the_local_sweep(client: Any, chunk_size: int | None) -> None:
    grid = noisy_grid()
    local = satrise.sweep(grid=grid)
    assert len(local["index"]) == 24 and all(e is None for e in local["error"])
    got = satrise.sweep(grid=grid, client=client, chunk_size=chunk_size, as_frame=False)
    assert_tables_equal(got, local)
    # The seeds matter (the runs differ), and the chunking does not.
    assert local["rms_e1"][0] != local["rms_e1"][12]


def test_ragged_grid_values_on_the_cluster(client: Any) -> None:
    ragged = [[[{"kind": "constant", "amplitude": 0.2}], []], [[], [{"kind": "constant", "amplitude": 0.1}]]]
    grid = {**SHORT, "disturbance.joints": ragged}
    local = satrise.sweep(grid=grid)
    assert local["disturbance.joints"].dtype == object
    assert_tables_equal(satrise.sweep(grid=grid, client=client, chunk_size=1, as_frame=False), local)


def test_the_default_result_is_a_dataframe_with_the_local_columns(client: Any) -> None:
    grid = {**SHORT, "controller.beta": [1.0, 2.0, 4.0]}
    local = satrise.sweep(grid=grid)
    frame = satrise.sweep(grid=grid, client=client, chunk_size=2)
    assert isinstance(frame, pd.DataFrame)
    assert list(frame.columns) == list(local)
    for name, col in local.items():
        np.testing.assert_array_equal(frame[name].to_numpy(), col, err_msg=name)
    assert list(frame["error"]) == [None, None, None]
    local_frame = satrise.sweep(grid=grid, as_frame=True)
    pd.testing.assert_frame_equal(frame, local_frame, check_exact=True)


def test_list_sweep_on_the_cluster(client: Any, pendulum_scenario: dict[str, Any], tmp_path: Any) -> None:
    toml = tmp_path / "pendulum.toml"
    toml.write_text(
        '[plant]\nkind = "pendulum"\nlength = 0.5\nmass = 1.0\n'
        "[controller]\nalpha1 = 4.0\nalpha2 = 1.0\nalpha3 = 20.0\ngamma1 = 6.0\ngamma2 = 20.0\nbeta = 1.0\n"
        '[trajectory]\njoints = [{ kind = "sine", amplitude = 0.5, omega = 2.0 }]\n'
        "[simulation]\nduration = 0.5\nperiod = 0.001\nq0 = [0.3]\n"
    )
    second = {**pendulum_scenario, "controller": {**pendulum_scenario["controller"], "beta": 2.0}}
    scenarios = [pendulum_scenario, toml, second, None]
    local = satrise.sweep(scenarios)
    got = satrise.sweep(scenarios, client=client, chunk_size=3, as_frame=False)
    # The default two-link arm has two joints, the pendulum one: NaN where a run has no joint 1.
    assert np.isnan(got["max_u_1"][0]) and not np.isnan(got["max_u_1"][3])
    assert_tables_equal(got, local)


def test_invalid_and_failed_runs_become_error_rows(client: Any) -> None:
    grid = {"simulation.duration": [0.3], "controller.beta": [1.0, -1.0, 2.0, 3.0], "controller.alpha1": [2.0, 1e308]}
    with pytest.raises(satrise.ScenarioError, match=r"^run 2: invalid scenario: controller: beta must be > 0$"):
        satrise.sweep(grid=grid)  # the local sweep refuses the whole grid
    got = satrise.sweep(grid=grid, client=client, chunk_size=3, as_frame=False)
    errors = list(got["error"])
    assert errors[2] == errors[3] == "invalid scenario: controller: beta must be > 0"
    assert "overflowed" in errors[1]  # a diverged run, reported by the Rust sweep
    assert np.isnan(got["rms_e1"][2]) and np.isnan(got["rms_e1"][3])
    assert not got["p_nonnegative"][2]
    good = [i for i in range(8) if i not in (2, 3)]
    local = satrise.sweep(grid={**grid, "controller.beta": [1.0, 2.0, 3.0]})
    for name in local:
        if name == "index":
            continue
        col = got[name][good]
        if local[name].dtype == object:
            assert list(col) == list(local[name]), name
        else:
            np.testing.assert_array_equal(col, local[name], err_msg=name)


def test_return_logs(client: Any) -> None:
    grid = {"simulation.duration": [0.2], "simulation.decimation": [10], "controller.beta": [1.0, -1.0, 2.0]}
    frame, logs = satrise.sweep(grid=grid, client=client, chunk_size=2, return_logs=True)
    assert len(logs) == 3 and logs[1] is None
    assert frame["error"][1] is not None
    for i, beta in [(0, 1.0), (2, 2.0)]:
        log = logs[i]
        assert log is not None
        r = satrise.simulate(**{"simulation.duration": 0.2, "simulation.decimation": 10, "controller.beta": beta})
        np.testing.assert_array_equal(log["t"], r.t)
        np.testing.assert_array_equal(log["u"], r.u)
    local, local_logs = satrise.sweep(grid={**grid, "controller.beta": [1.0, 2.0]}, return_logs=True)
    assert isinstance(local, dict)
    np.testing.assert_array_equal(local_logs[1]["q"], logs[2]["q"])  # type: ignore[index]


def test_a_chunk_whose_worker_is_killed_is_recomputed(client: Any) -> None:
    # 4 chunks of 200 runs of 5 s: about a second each on a worker.
    grid = {
        "simulation.duration": [5.0],
        "simulation.monitor": [False],
        "simulation.decimation": [1000],
        "model.inertia_scale": np.linspace(0.3, 3.0, 800),
    }
    local = satrise.sweep(grid=grid)
    before = set(client.scheduler_info()["workers"])
    killed: list[str] = []

    def kill_a_busy_worker() -> None:
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline and not killed:
            for addr, keys in client.processing().items():
                if any(str(k).startswith("satrise-sweep-") for k in keys):
                    time.sleep(0.2)  # mid-run
                    killed.append(addr)
                    try:
                        client.run(os._exit, 1, workers=[addr])
                    except Exception:  # the worker died before it could answer
                        pass
                    return
            time.sleep(0.02)

    killer = threading.Thread(target=kill_a_busy_worker)
    with ThreadPoolExecutor(1) as pool:
        fut = pool.submit(satrise.sweep, grid=grid, client=client, chunk_size=200, as_frame=False)
        killer.start()
        got = fut.result(timeout=120)
    killer.join(timeout=5)
    assert killed, "no chunk was seen running on a worker"
    assert_tables_equal(got, local)
    # The killed worker is gone (its nanny started a new one).
    client.wait_for_workers(2, timeout=60)
    assert killed[0] not in client.scheduler_info()["workers"]
    assert killed[0] in before


def test_arguments() -> None:
    with pytest.raises(satrise.InputError, match="chunk_size needs a client"):
        satrise.sweep(grid=SHORT, chunk_size=2)
    with pytest.raises(satrise.InputError, match=r"^sweep needs scenarios"):
        sd.Plan()
    with pytest.raises(satrise.InputError, match=r'^grid\["controller.beta"\] is empty$'):
        sd.Plan(grid={"controller.beta": []})
    with pytest.raises(ImportError, match=r"satrise\[dask\]"):
        sd._import_optional("satrise_no_such_module", "sweep(client=...)")


def test_chunk_size_is_checked(client: Any) -> None:
    with pytest.raises(satrise.InputError, match="chunk_size must be a positive integer"):
        satrise.sweep(grid=SHORT, client=client, chunk_size=0)


def test_the_expansion_matches_the_native_overrides() -> None:
    base = sd.default_scenario()
    sc = {"a": {"b": 1}}
    sd.set_dotted(sc, "a__c.d", 2.0)
    sd.set_dotted(sc, "a.b", None)
    assert sc == {"a": {"c": {"d": 2.0}}}
    with pytest.raises(satrise.ScenarioError, match="is not a table"):
        sd.set_dotted({"a": 1}, "a.b", 2)
    # The default scenario parsed in Python runs exactly as the embedded one.
    t = satrise.sweep([base, None])
    assert t["rms_e1"][0] == t["rms_e1"][1] and t["control_energy"][0] == t["control_energy"][1]
