"""Frames and tables of results: :meth:`SimResult.to_pandas` and the notebook reprs of
:class:`SimResult` (``_repr_html_``, ``_repr_markdown_``). pandas is imported only when a
frame is asked for, so ``import satrise`` works without it."""

from __future__ import annotations

import html
import importlib
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from satrise._satrise import SimResult

PANDAS_EXTRA = "pip install 'satrise[pandas]' (or pip install pandas)"


def pandas(what: str) -> Any:
    """The pandas module, or an ImportError saying that ``what`` needs the extra."""
    try:
        return importlib.import_module("pandas")
    except ImportError as e:
        raise ImportError(f"{what} needs pandas: {PANDAS_EXTRA}") from e


def log_columns(result: SimResult) -> dict[str, np.ndarray]:
    """The log's columns by their ``log.csv`` names: ``t``, then ``q_0 .. q_{n-1}``,
    ``qdot_0``, ... in the CSV's order."""
    cols: dict[str, np.ndarray] = {"t": result.t}
    for name, values in result.signals.items():
        for i in range(result.dof):
            cols[f"{name}_{i}"] = values[:, i]
    return cols


def sim_result_frame(result: SimResult) -> Any:
    """:meth:`SimResult.to_pandas`."""
    pd = pandas("SimResult.to_pandas()")
    return pd.DataFrame(log_columns(result))


def _rows(result: SimResult) -> list[tuple[str, str]]:
    m = result.metrics
    rows = [
        ("samples", f"{len(result)} over {result.duration:g} s, {result.dof} joints"),
        (f"RMS ||e1|| from t = {m['window_start']:.2f} s (rad)", f"{m['rms_e1']:.3e}"),
        ("  RMS e1_i per joint (rad)", " / ".join(f"{x:.3e}" for x in m["rms_e1_joint"])),
        ("max |e1_i| in that window (rad)", f"{m['max_e1']:.3e}"),
        ("max |e1_i| over the run (rad)", f"{m['max_e1_overall']:.3e}"),
    ]
    for i, (u, g) in enumerate(zip(m["max_u"], m["limit"])):
        rows.append((f"max |u_{i}| / gamma1_{i} (N m)", f"{u:.3f} / {g:.3f}"))
    rows.append(
        (f"time near saturation (>= {100 * m['saturation_threshold']:g}%)", f"{100 * m['saturation_share']:.2f}%")
    )
    rows.append(("bound violations", str(m["bound_violations"])))
    mon = result.monitor
    if mon is not None:
        conditions = mon["conditions"]
        rows += [
            ("Lyapunov monitor: P >= 0", "yes" if mon["p_nonnegative"] else "NO"),
            ("V_L non-increasing (off the clamp)", "yes" if mon["v_non_increasing"] else "NO"),
            ("conditions (25)-(26) for the measured bounds", "n/a" if conditions is None else ("hold" if conditions.all_hold else "FAIL")),
        ]
    return rows


def sim_result_markdown(result: SimResult) -> str:
    """``SimResult._repr_markdown_``: the main metrics as a Markdown table."""
    lines = ["| metric | value |", "|---|---:|"]
    lines += [f"| {k.replace('|', chr(92) + '|')} | {v} |" for k, v in _rows(result)]
    return "**SimResult**\n\n" + "\n".join(lines) + "\n"


def sim_result_html(result: SimResult) -> str:
    """``SimResult._repr_html_``: the main metrics as an HTML table."""
    body = "".join(
        f"<tr><td style='text-align:left'>{html.escape(k)}</td><td>{html.escape(v)}</td></tr>" for k, v in _rows(result)
    )
    return f"<table><caption>SimResult</caption><tr><th>metric</th><th>value</th></tr>{body}</table>"
