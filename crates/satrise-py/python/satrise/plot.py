"""Matplotlib figures of a :class:`satrise.SimResult` (extra ``satrise[plot]``).

Each function returns a ``matplotlib.figure.Figure`` and, given ``path``, also saves it
there (the format follows the suffix: ``.png``, ``.svg``, ``.pdf``). matplotlib is imported
only when a plot is made, so ``import satrise`` works without it.

- :func:`tracking`: ``q`` (solid) against ``qd`` (dashed, black) per joint.
- :func:`error`: the tracking error ``e1 = qd - q`` per joint, and ``|e1|`` on a log axis
  (the steady-state error, 1e-4 rad and below, is invisible on the linear one).
- :func:`torque`: the applied torque ``u`` with its bounds ``+-gamma1``.
- :func:`lyapunov`: the monitor's ``V_L`` (eq. 31) and ``P`` (eq. 29).
- :func:`save_all`: the four into a directory.

Joints are numbered from 1, as in the paper; legends sit right of the axes, off the data.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, Any, Union

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from satrise._satrise import SimResult

PathLike = Union[str, "os.PathLike[str]"]

__all__ = ["error", "lyapunov", "save_all", "torque", "tracking"]


def _pyplot() -> Any:
    try:
        import matplotlib.pyplot as plt
    except ImportError as e:  # pragma: no cover - exercised only without matplotlib
        raise ImportError(
            "satrise.plot needs matplotlib: pip install 'satrise[plot]' (or pip install matplotlib)"
        ) from e
    return plt


def _figure(rows: int, title: str) -> tuple[Figure, list[Any]]:
    plt = _pyplot()
    fig, axes = plt.subplots(rows, 1, sharex=True, figsize=(8.0, 2.2 + 2.0 * rows), squeeze=False)
    fig.suptitle(title)
    return fig, [row[0] for row in axes]


def _legend(ax: Any) -> None:
    """The legend right of the axes (never over the data)."""
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, fontsize="small")


def _finish(fig: Figure, path: PathLike | None) -> Figure:
    fig.tight_layout()
    if path is not None:
        fig.savefig(os.fspath(path))
    return fig


def tracking(result: SimResult, path: PathLike | None = None) -> Figure:
    """Desired ``qd`` and actual ``q`` (rad) of each joint against time.

    Parameters
    ----------
    result : SimResult
        The run to plot.
    path : str or os.PathLike, optional
        Where to save the figure (format from the suffix); not saved when omitted.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (close it with ``matplotlib.pyplot.close`` when done).
    """
    fig, axes = _figure(result.dof, "tracking")
    t, q, qd = result.t, result.q, result.qd
    for i, ax in enumerate(axes):
        ax.plot(t, q[:, i], label=f"q_{i + 1}")
        ax.plot(t, qd[:, i], "--", color="black", linewidth=1.0, label=f"qd_{i + 1}")
        ax.set_ylabel(f"joint {i + 1} (rad)")
        _legend(ax)
    axes[-1].set_xlabel("t (s)")
    return _finish(fig, path)


def error(result: SimResult, path: PathLike | None = None) -> Figure:
    """Tracking error ``e1 = qd - q`` (rad) of each joint against time, and below, ``|e1|``
    of every joint on a log axis.

    Parameters
    ----------
    result : SimResult
        The run to plot.
    path : str or os.PathLike, optional
        Where to save the figure (format from the suffix); not saved when omitted.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (close it with ``matplotlib.pyplot.close`` when done).
    """
    import numpy as np

    fig, axes = _figure(result.dof + 1, "tracking error e1 = qd - q")
    t, e1 = result.t, result.e1
    for i, ax in enumerate(axes[:-1]):
        ax.plot(t, e1[:, i], label=f"e1_{i + 1}")
        ax.axhline(0.0, color="grey", linewidth=0.5)
        ax.set_ylabel(f"e1_{i + 1} (rad)")
        _legend(ax)
    log_ax = axes[-1]
    for i in range(result.dof):
        magnitude = np.abs(e1[:, i])
        log_ax.plot(t, np.where(magnitude > 0.0, magnitude, np.nan), label=f"|e1_{i + 1}|")
    log_ax.set_yscale("log")
    log_ax.set_ylabel("|e1| (rad)")
    _legend(log_ax)
    axes[-1].set_xlabel("t (s)")
    return _finish(fig, path)


def torque(result: SimResult, path: PathLike | None = None) -> Figure:
    """Applied torque ``u`` (N m) of each joint with the a-priori bound ``+-gamma1``.

    Parameters
    ----------
    result : SimResult
        The run to plot.
    path : str or os.PathLike, optional
        Where to save the figure (format from the suffix); not saved when omitted.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (close it with ``matplotlib.pyplot.close`` when done).
    """
    fig, axes = _figure(result.dof, "torque and its bound")
    t, u, limit = result.t, result.u, result.limit
    for i, ax in enumerate(axes):
        ax.plot(t, u[:, i], label=f"u_{i + 1}")
        ax.axhline(limit[i], color="red", linestyle=":", label=f"+-gamma1_{i + 1} = {limit[i]:g}")
        ax.axhline(-limit[i], color="red", linestyle=":")
        ax.set_ylabel(f"u_{i + 1} (N m)")
        _legend(ax)
    axes[-1].set_xlabel("t (s)")
    return _finish(fig, path)


def lyapunov(result: SimResult, path: PathLike | None = None) -> Figure:
    """The monitor's ``V_L`` (31) and ``P`` (29) against time.

    Parameters
    ----------
    result : SimResult
        The run to plot.
    path : str or os.PathLike, optional
        Where to save the figure (format from the suffix); not saved when omitted.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (close it with ``matplotlib.pyplot.close`` when done).

    Raises
    ------
    ValueError
        The run had no monitor (``simulation.monitor = false``).
    """
    mon = result.monitor
    if mon is None:
        raise ValueError("this run has no Lyapunov monitor report (simulation.monitor = false)")
    # V_L and P sum terms of different units (rad, rad/s, N m s): SI values, no unit.
    fig, (ax_v, ax_p) = _figure(2, "Lyapunov monitor: V_L (eq. 31) and P (eq. 29)")
    ax_v.plot(mon["t"], mon["v_l"], label="V_L, Lyapunov function")
    ax_v.set_ylabel("V_L (SI values,\nmixed units)")
    _legend(ax_v)
    ax_p.plot(mon["t"], mon["p"], label="P, must stay >= 0")
    ax_p.axhline(0.0, color="grey", linewidth=0.5)
    ax_p.set_ylabel("P (SI values,\nmixed units)")
    _legend(ax_p)
    ax_p.set_xlabel("t (s)")
    return _finish(fig, path)


def save_all(result: SimResult, directory: PathLike, suffix: str = ".png") -> list[Path]:
    """Writes ``tracking``, ``error``, ``torque`` and (with a monitor) ``lyapunov`` into
    ``directory`` (created if needed).

    Parameters
    ----------
    result : SimResult
        The run to plot.
    directory : str or os.PathLike
        The folder to write into.
    suffix : str, default ".png"
        The file suffix, which sets the format (``".svg"``, ``".pdf"``, ...).

    Returns
    -------
    list of pathlib.Path
        The files written.
    """
    plt = _pyplot()
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    plots = [("tracking", tracking), ("error", error), ("torque", torque)]
    if result.monitor is not None:
        plots.append(("lyapunov", lyapunov))
    for name, make in plots:
        path = out / f"{name}{suffix}"
        plt.close(make(result, path))
        written.append(path)
    return written
