"""Results as a user handles them: SimResult.to_pandas and its notebook reprs, Comparison's
repr, simulate(gains=...), satrise.plot after a plain import, sweep frames without pandas,
and the ``satrise`` console script."""

from __future__ import annotations

import csv
import io
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from conftest import short

import satrise

pd = pytest.importorskip("pandas")


def test_to_pandas_has_the_columns_of_log_csv() -> None:
    r = satrise.simulate(**short())
    frame = r.to_pandas()
    rows = list(csv.reader(io.StringIO(r.to_csv())))
    assert list(frame.columns) == rows[0]
    assert len(frame) == len(r) == len(rows) - 1
    np.testing.assert_array_equal(frame["t"].to_numpy(), r.t)
    np.testing.assert_array_equal(frame["u_1"].to_numpy(), r.u[:, 1])
    np.testing.assert_array_equal(frame["qd_dot_0"].to_numpy(), r.qd_dot[:, 0])
    # The CSV's last row, read back, equals the frame's (shortest round-trip numbers).
    np.testing.assert_array_equal(frame.iloc[-1].to_numpy(), np.array(rows[-1], dtype=float))


def test_without_pandas_frames_are_an_import_error_naming_the_extra(monkeypatch: pytest.MonkeyPatch) -> None:
    r = satrise.simulate(**short())
    monkeypatch.setitem(sys.modules, "pandas", None)
    with pytest.raises(ImportError, match=r"satrise\[pandas\]"):
        r.to_pandas()
    with pytest.raises(ImportError, match=r"satrise\[pandas\]"):
        satrise.sweep(grid={"simulation.duration": [0.5]}, as_frame=True)
    # The dict of columns needs no pandas.
    table = satrise.sweep(grid={"simulation.duration": [0.5]})
    assert isinstance(table, dict) and table["rms_e1"].shape == (1,)


def test_sweep_as_frame_is_a_dataframe() -> None:
    frame = satrise.sweep(grid={"simulation.duration": [0.5], "controller.beta": [1.0, 2.0]}, as_frame=True)
    assert isinstance(frame, pd.DataFrame)
    assert list(frame["controller.beta"]) == [1.0, 2.0]


def test_notebook_reprs_show_the_metrics() -> None:
    r = satrise.simulate(**short())
    md = r._repr_markdown_()
    assert md.startswith("**SimResult**")
    assert "| bound violations | 0 |" in md
    assert f"{r.metrics['rms_e1']:.3e}" in md
    html = r._repr_html_()
    assert html.startswith("<table>") and html.endswith("</table>")
    assert "bound violations" in html and f"{r.metrics['rms_e1']:.3e}" in html
    assert "max |u_1| / gamma1_1" in html
    no_monitor = satrise.simulate(**short(**{"simulation.monitor": False}))
    assert "Lyapunov" not in no_monitor._repr_markdown_()


def test_comparison_repr_is_the_metrics_table() -> None:
    cmp = satrise.compare(**short())
    text = repr(cmp)
    assert text.startswith("Comparison(names=['satrise', ")
    assert cmp.table() in text
    assert "| computed_torque |" in text
    assert cmp._repr_markdown_() == cmp.table()


def test_simulate_takes_a_gains_object() -> None:
    g = satrise.Gains(5.0, 2.0, 30.0, [25.0, 7.0], 30.0, 20.0)
    a = satrise.simulate(gains=g, **short())
    b = satrise.simulate(
        **short(
            **{
                "controller.alpha1": 5.0,
                "controller.alpha2": 2.0,
                "controller.alpha3": 30.0,
                "controller.gamma1": [25.0, 7.0],
                "controller.gamma2": 30.0,
                "controller.beta": 20.0,
            }
        )
    )
    np.testing.assert_array_equal(a.u, b.u)
    np.testing.assert_array_equal(a.limit, [25.0, 7.0])
    assert not np.array_equal(a.u, satrise.simulate(**short()).u)
    with pytest.raises(satrise.ScenarioError, match="controller.gamma1"):
        satrise.simulate(gains=satrise.Gains(5.0, 2.0, 30.0, 9.0, 30.0, 20.0, dof=3), **short())
    with pytest.raises(satrise.InputError, match="controller.beta"):
        satrise.simulate(gains=g, controller__beta=3.0, **short())
    with pytest.raises(TypeError, match="gains must be a satrise.Gains"):
        satrise.simulate(gains={"beta": 1.0})  # type: ignore[arg-type]


def test_plot_is_an_attribute_after_import_satrise() -> None:
    code = (
        "import sys, satrise\n"
        "assert 'satrise.plot' not in sys.modules\n"
        "assert 'plot' in dir(satrise)\n"
        "print(satrise.plot.tracking.__name__)\n"
        "try:\n"
        "    satrise.no_such_thing\n"
        "except AttributeError as e:\n"
        "    print(e)\n"
    )
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
    assert p.returncode == 0, p.stderr
    assert p.stdout.splitlines() == ["tracking", "module 'satrise' has no attribute 'no_such_thing'"]


def test_the_console_script_runs_the_cli() -> None:
    exe = Path(sys.executable).parent / ("satrise.exe" if os.name == "nt" else "satrise")
    assert exe.exists(), f"no console script at {exe}"
    p = subprocess.run([str(exe), "--version"], capture_output=True, text=True, check=False)
    assert p.returncode == 0 and p.stdout.strip() == f"satrise {satrise.__version__}", p
    p = subprocess.run([str(exe), "run", "--help"], capture_output=True, text=True, check=False)
    assert p.returncode == 0 and "metrics.json" in p.stdout and p.stderr == "", p
    p = subprocess.run([str(exe), "run", "--print-default"], capture_output=True, text=True, check=False)
    assert p.returncode == 0 and "[plant]" in p.stdout, p
    p = subprocess.run([str(exe), "run", "--no-such-flag"], capture_output=True, text=True, check=False)
    assert p.returncode == 2 and "--no-such-flag" in p.stderr, p
