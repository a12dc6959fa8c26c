"""satrise: saturated RISE control for robots, from Python.

A continuous robust tracking controller for uncertain Euler-Lagrange systems whose torque is
bounded a priori, ``|u_i| <= gamma1_i``. The controller, the gain designer, the robot
dynamics and the simulator are Rust (the native module ``satrise._satrise``); this package
re-exports them and adds matplotlib plots (``satrise.plot``, extra ``satrise[plot]``).

Quick start::

    import satrise
    result = satrise.simulate()                      # the default scenario
    result.u.shape                                   # (samples, 2)
    satrise.simulate(**{"controller.beta": 3.0})     # a dotted-key override
    table = satrise.sweep(base=None, grid={"controller.beta": [1.0, 2.0, 4.0]})

    # the same sweep on a Dask cluster (extra satrise[dask]): a pandas DataFrame
    from dask.distributed import Client
    frame = satrise.sweep(grid={"controller.beta": [1.0, 2.0, 4.0]}, client=Client(address))

Errors are subclasses of :class:`SatriseError`; those caused by a bad argument
(:class:`GainError`, :class:`ShapeError`, :class:`InputError`, :class:`ScenarioError`) are
also :class:`ValueError`.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from typing import Any, Optional, Union

from satrise._satrise import (
    Comparison,
    ConditionCheck,
    ConditionReport,
    Controller,
    Design,
    FaultedError,
    GainError,
    Gains,
    InputError,
    NLinkArm,
    Pendulum,
    Plant,
    SatriseError,
    ScenarioError,
    ShapeError,
    SimResult,
    SimulationError,
    TwoLinkArm,
    UrdfError,
    UrdfRobot,
    __version__,
    check_conditions,
    compare,
    design_gains,
    lyapunov_origin_rate,
    simulate,
)
from satrise._satrise import sweep as _native_sweep

__all__ = [
    "Comparison",
    "ConditionCheck",
    "ConditionReport",
    "Controller",
    "Design",
    "FaultedError",
    "GainError",
    "Gains",
    "InputError",
    "NLinkArm",
    "Pendulum",
    "Plant",
    "SatriseError",
    "ScenarioError",
    "ShapeError",
    "SimResult",
    "SimulationError",
    "TwoLinkArm",
    "UrdfError",
    "UrdfRobot",
    "__version__",
    "check_conditions",
    "compare",
    "design_gains",
    "lyapunov_origin_rate",
    "simulate",
    "sweep",
]


_Scenario = Union[Mapping[str, Any], str, os.PathLike[str], None]


def sweep(
    scenarios: Optional[Sequence[_Scenario]] = None,
    *,
    base: _Scenario = None,
    grid: Optional[Mapping[str, Sequence[Any]]] = None,
    progress: Any = None,
    client: Any = None,
    chunk_size: Optional[int] = None,
    return_logs: bool = False,
    as_frame: Optional[bool] = None,
    retries: int = 3,
) -> Any:
    """Runs many scenarios in parallel and returns a table, one row per run, in input order.

    Either ``scenarios``, a list of scenarios (dicts, TOML paths or None), or a ``base``
    scenario with a ``grid`` of dotted keys to lists of values (every combination, last key
    fastest; each key becomes a column). Columns: ``index``, the grid keys, ``error`` (None,
    or the message of a failed run, whose metrics are NaN), the scalar metrics, per-joint
    metrics as ``name_i``, and the monitor's ``p_min``, ``v_increases``, ``origin_rate``,
    ``p_nonnegative``, ``v_non_increasing``, ``consistent``. A grid key whose values do not
    form a regular array (lists of different shapes) becomes a 1-D object column. Each run equals a sequential :func:`simulate` of the
    same scenario exactly.

    Without ``client`` the runs are spread over this machine's cores (Rust, rayon, GIL
    released) exactly as before: a scenario that cannot be built raises
    :class:`ScenarioError` (naming the run) before anything runs.

    With ``client``, a ``dask.distributed.Client`` (extra ``satrise[dask]``), the runs are
    expanded here in the same order and split into chunks of ``chunk_size`` consecutive runs
    (default: about four chunks per worker); each chunk is one Dask task running the Rust
    sweep on a worker (which needs only ``pip install satrise``), resubmitted up to
    ``retries`` times if it fails, and recomputed by Dask if its worker is lost. Only plain
    data travels (scenario dicts out, metric columns back). The table equals the local one
    row for row, bit for bit, whatever the chunking. A scenario that cannot be built becomes
    a row whose ``error`` is ``"invalid scenario: ..."`` instead of raising. TOML paths are
    read on the client.

    Return type: ``as_frame=None`` (the default) gives the local sweep's dict of NumPy columns
    without ``client`` and a frame with ``client``; ``as_frame=True`` always gives a frame,
    ``as_frame=False`` always the dict. A frame is a pandas DataFrame when pandas is
    importable, else a NumPy structured array, with the same columns in the same order.

    Without ``return_logs`` a sweep keeps only the table (each run's metrics and monitor
    verdicts, never its log), so its memory does not grow with the runs' duration. With
    ``return_logs=True`` the result is ``(table, logs)``: ``logs[i]`` is a dict of NumPy
    arrays (``t`` and every signal, as :attr:`SimResult.signals`) of run ``i``, or None if it
    failed. Locally the runs keep their logs as they go; with a client each log is recomputed
    by :func:`simulate` on the client, which about doubles the cost: keep it for small
    sweeps.

    ``progress``: None, True (``sweep: done/total`` on stderr), a callable
    ``progress(done, total)`` or a tqdm bar (``update(n)``; its ``total`` is set when None),
    per run locally, per chunk with a client. Ctrl-C stops a local sweep within a fraction
    of a second with ``KeyboardInterrupt``.
    """
    from satrise import distributed

    if client is None:
        if chunk_size is not None:
            raise InputError("chunk_size needs a client (a dask.distributed.Client)")
        table = dict(
            _native_sweep(scenarios, base=base, grid=grid, progress=progress, logs=return_logs)
        )
        logs = distributed.logs_of_results(table.pop("result")) if return_logs else None
        out: Any = distributed.to_frame(table) if as_frame else table
    else:
        table, logs = distributed.sweep_on_client(
            client,
            scenarios,
            base=base,
            grid=grid,
            progress=progress,
            chunk_size=chunk_size,
            return_logs=return_logs,
            retries=retries,
        )
        out = table if as_frame is False else distributed.to_frame(table)
    if return_logs:
        return out, logs
    return out
