"""satrise.robustness(..., client=...) (issue #19): the set's cases on a local Dask cluster
give the local report exactly; the pieces (``cases=[...]``) and ``robustness_report``; the
designer's gains, per-link ranges and the Assumption 4 flag in the Python report."""

from __future__ import annotations

import math
from collections.abc import Iterator
from typing import Any

import pytest

import satrise
from satrise import _satrise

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
    "simulation": {"duration": 0.5, "period": 0.001, "q0": [0.1, 0.4, 0.1], "monitor": False},
    "uncertainty": {
        "payload": {"link": "link3", "mass": [0.0, 2.0], "com": [0.1, 0.0, 0.0]},
        "link_inertia_scale": {"link2": [0.5, 1.5]},
        "points": 3,
        "tolerance": 5e-2,
        "max_bound_share": 0.05,
    },
}


def same(a: Any, b: Any) -> bool:
    """Equal, NaN equal to NaN."""
    if isinstance(a, float) and isinstance(b, float):
        return a == b or (math.isnan(a) and math.isnan(b))
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    return bool(a == b)


def test_pieces_put_together_equal_the_whole_report() -> None:
    whole = satrise.robustness(ARM)
    assert len(whole["cases"]) == 9
    first = _satrise.robustness(ARM, cases=[8, 0, 1, 2])
    assert first["count"] == 9 and [c["index"] for c in first["cases"]] == [8, 0, 1, 2]
    rest = _satrise.robustness(ARM, cases=[3, 4, 5, 6, 7])
    rows = sorted(first["cases"] + rest["cases"], key=lambda r: r["index"])
    merged = _satrise.robustness_report(ARM, rows)
    assert same(merged, whole)
    # Per-link range, the Assumption 4 flag of each mismatching case, in the Python report.
    assert set(whole["tolerated_link_scales"]) == {"link2"}
    for c in whole["cases"]:
        nominal = c["payload_mass"] == 0.0 and c["link_scales"]["link2"] == 1.0
        assert (c["failing_assumptions"] == []) == nominal, c
        if not nominal:
            assert c["failing_assumptions"][0].startswith("Assumption 4 (M(q) is known) does not hold")
    assert "Assumption 4 (M(q) is known) does not hold in 8 of 9 cases" in whole["summary"]
    assert whole["csv"].splitlines()[0].endswith(",failing_assumptions")


def test_bad_pieces_name_the_argument() -> None:
    with pytest.raises(satrise.ScenarioError, match=r"cases: index 9 is past the set's 9 cases"):
        _satrise.robustness(ARM, cases=[9])
    with pytest.raises(satrise.InputError, match="cases: the designer runs the whole set"):
        _satrise.robustness(ARM, design=True, cases=[0])
    rows = _satrise.robustness(ARM, cases=[0])["cases"]
    with pytest.raises(satrise.InputError, match="cases has 1 entries, the set has 9 cases"):
        _satrise.robustness_report(ARM, rows)
    nine = [dict(rows[0]) for _ in range(9)]
    del nine[4]["bound_share"]
    with pytest.raises(satrise.InputError, match=r"cases\[4\]\.bound_share"):
        _satrise.robustness_report(ARM, nine)
    with pytest.raises(satrise.InputError, match="chunk_size needs a client"):
        satrise.robustness(ARM, chunk_size=2)


def test_the_designer_reports_its_bounds_and_gains() -> None:
    r = satrise.robustness(
        ARM,
        design=True,
        uncertainty={"inertia_scale": [1.0, 1.0], "points": 1, "tolerance": 1.0, "max_bound_share": 1.0},
    )
    assert r["chosen"] == "nominal model" and r["passed"]
    assert r["set_bounds"]["m_lower"] > 0 and r["set_bounds"]["zeta_nd1"] > 0
    assert r["set_gains"]["gamma1"] == [90.0, 80.0, 70.0] and r["gains_error"] is None


@pytest.fixture(scope="module")
def client() -> Iterator[Any]:
    dask_distributed = pytest.importorskip("dask.distributed")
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


@pytest.mark.parametrize("chunk_size", [1, 4, None])
def test_the_set_on_the_cluster_equals_the_local_run(client: Any, chunk_size: int | None) -> None:
    local = satrise.robustness(ARM, **{"uncertainty.points": 2})
    seen: list[tuple[int, int]] = []
    remote = satrise.robustness(
        ARM,
        client=client,
        chunk_size=chunk_size,
        progress=lambda done, total: seen.append((done, total)),
        **{"uncertainty.points": 2},
    )
    assert same(remote, local)
    assert seen[-1] == (4, 4)


def test_cluster_arguments_are_checked(client: Any, tmp_path: Any) -> None:
    with pytest.raises(satrise.InputError, match="design: the designer runs locally"):
        satrise.robustness(ARM, client=client, design=True)
    with pytest.raises(satrise.InputError, match="chunk_size must be a positive integer"):
        satrise.robustness(ARM, client=client, chunk_size=0)
    with pytest.raises(satrise.ScenarioError, match="uncertainty: is missing"):
        satrise.robustness({k: v for k, v in ARM.items() if k != "uncertainty"}, client=client)
