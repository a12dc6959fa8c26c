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


def test_figures_are_readable(tmp_path: Path) -> None:
    """Joints from 1, q and qd in different styles, a log |e1| panel, legends off the axes,
    V_L and P labelled; satrise.plot after a plain ``import satrise``."""
    import subprocess
    import sys

    plain = "import satrise; print(callable(satrise.plot.tracking))"
    done = subprocess.run([sys.executable, "-c", plain], capture_output=True, text=True)
    assert done.stdout.strip() == "True", done.stderr
    r = satrise.simulate(**{"simulation.duration": 2.0})
    fig = plot.tracking(r)
    q_line, qd_line = fig.axes[0].lines[:2]
    assert (q_line.get_label(), qd_line.get_label()) == ("q_1", "qd_1")
    assert q_line.get_color() != qd_line.get_color()
    assert q_line.get_linestyle() != qd_line.get_linestyle()
    assert fig.axes[1].get_ylabel() == "joint 2 (rad)"
    legend = fig.axes[0].get_legend()
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    box, axes_box = legend.get_window_extent(renderer), fig.axes[0].get_window_extent(renderer)
    assert box.x0 >= axes_box.x1, "the legend overlaps the data"
    err = plot.error(r)
    assert len(err.axes) == 3 and err.axes[-1].get_yscale() == "log"
    assert [ln.get_label() for ln in err.axes[-1].lines] == ["|e1_1|", "|e1_2|"]
    lyap = plot.lyapunov(r)
    assert "mixed units" in lyap.axes[0].get_ylabel()
    assert "mixed units" in lyap.axes[1].get_ylabel()
