"""satrise.plot with the Agg backend: every figure is written to a file."""

from __future__ import annotations

from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")

import satrise  # noqa: E402
from satrise import plot  # noqa: E402


def test_every_plot_is_written(tmp_path: Path) -> None:
    r = satrise.simulate(**{"simulation.duration": 1.0})
    paths = plot.save_all(r, tmp_path / "figs")
    assert [p.name for p in paths] == ["tracking.png", "error.png", "torque.png", "lyapunov.png"]
    for p in paths:
        assert p.stat().st_size > 1000
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    fig = plot.torque(r, tmp_path / "torque.svg")
    assert (tmp_path / "torque.svg").read_text().lstrip().startswith("<?xml")
    # The bound lines are drawn at +-gamma1.
    ys = {line.get_ydata()[0] for line in fig.axes[1].lines[1:]}
    assert ys == {8.0, -8.0}


def test_lyapunov_needs_the_monitor() -> None:
    r = satrise.simulate(**{"simulation.duration": 0.5, "simulation.monitor": False})
    with pytest.raises(ValueError, match="no Lyapunov monitor"):
        plot.lyapunov(r)
