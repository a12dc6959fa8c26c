"""compare: the scenario's controller beside its baselines, as `satrise compare` runs them."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import satrise

SHORT = {"simulation.duration": 2.0}


def test_default_comparison_matches_separate_runs(tmp_path: Path) -> None:
    cmp = satrise.compare(**SHORT)
    assert cmp.names == ["satrise", "rise_clamped", "rise_anti_windup", "pd_feedforward", "saturated_pd", "computed_torque"]
    assert len(cmp) == 6 and "satrise" in cmp and "nope" not in cmp
    ours = cmp["satrise"]
    alone = satrise.simulate(**SHORT)
    np.testing.assert_array_equal(ours.u, alone.u)
    rows = {r["name"]: r for r in cmp.rows}
    assert rows["satrise"]["rms_e1"] == alone.metrics["rms_e1"]
    assert rows["satrise"]["bound_violations"] == 0
    for r in cmp.rows:
        assert np.all(np.asarray(r["max_u"]) <= np.asarray(r["limit"])), r["name"]
        assert r["settling_time"] is None or r["settling_time"] >= 0.0
    table = cmp.table()
    assert table.startswith("| controller |") and table.count("\n| ") >= 6
    cmp.write_svg(tmp_path / "compare.svg")
    assert "<svg" in (tmp_path / "compare.svg").read_text()
    assert repr(cmp).startswith("Comparison(names=['satrise', 'rise_clamped', ")


def test_comparison_errors() -> None:
    cmp = satrise.compare(**{"simulation.duration": 0.2, "baselines": None})
    assert cmp.names == ["satrise"]
    with pytest.raises(KeyError, match="no controller 'rise' in this comparison"):
        cmp["rise"]
    with pytest.raises(satrise.ScenarioError, match="unknown field"):
        satrise.compare(**{"controller.alphaa1": 1.0})
    with pytest.raises(OSError, match="cannot write"):
        cmp.write_svg("/nonexistent/dir/x.svg")
