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

import importlib
import os
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any, Optional, Union

from satrise._satrise import (
    CertificateError,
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
    certificate,
    certify,
    check_conditions,
    compare,
    design_gains,
    has_sdp,
    lyapunov_origin_rate,
    tune,
)
from satrise._robustness import robustness
from satrise._satrise import simulate as _native_simulate
from satrise._satrise import sweep as _native_sweep

if TYPE_CHECKING:
    from satrise import plot as plot

__all__ = [
    "CertificateError",
    "certificate",
    "has_sdp",
    "certify",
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
    "plot",
    "robustness",
    "simulate",
    "sweep",
    "tune",
]


def __getattr__(name: str) -> Any:
    """``satrise.plot`` after a plain ``import satrise``: the module is imported on first use
    (it imports matplotlib only when a figure is made, so the extra stays optional)."""
    if name == "plot":
        return importlib.import_module("satrise.plot")
    raise AttributeError(f"module 'satrise' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | {"plot"})


_Scenario = Union[Mapping[str, Any], str, os.PathLike[str], None]

_GAIN_KEYS = ("alpha1", "alpha2", "alpha3", "gamma1", "gamma2", "beta")


def _gain_overrides(gains: Gains, overrides: Mapping[str, Any]) -> dict[str, Any]:
    """The dotted-key overrides that put ``gains`` in the scenario's controller."""
    if not isinstance(gains, Gains):
        raise TypeError(f"gains must be a satrise.Gains, got {type(gains).__name__}")
    given = {k.replace("__", ".") for k in overrides}
    clash = sorted(f"controller.{k}" for k in _GAIN_KEYS if f"controller.{k}" in given)
    if clash:
        raise InputError(f"gains= and the override(s) {', '.join(clash)} both set the gains: pass one")
    out: dict[str, Any] = {f"controller.{k}": getattr(gains, k) for k in _GAIN_KEYS}
    out["controller.gamma1"] = gains.gamma1.tolist()
    # alpha3 is a float, or one per joint (an array): a list in the scenario.
    alpha3 = gains.alpha3
    if not isinstance(alpha3, float):
        out["controller.alpha3"] = [float(x) for x in alpha3]
    # gamma2 likewise.
    gamma2 = gains.gamma2
    if not isinstance(gamma2, float):
        out["controller.gamma2"] = [float(x) for x in gamma2]
    return out


def simulate(
    scenario: _Scenario = None,
    *,
    gains: Optional[Gains] = None,
    progress: Any = None,
    plant: Any = None,
    reference: Any = None,
    **overrides: Any,
) -> SimResult:
    """Runs a scenario and returns its :class:`SimResult` (the run releases the GIL).

    Parameters
    ----------
    scenario : dict, str, os.PathLike or None
        A dict with the TOML file's structure, a path to a TOML file, or None for the default
        scenario (the two-link arm of ``satrise run``).
    gains : Gains, optional
        Controller gains to run instead of the scenario's (``alpha1 .. beta`` and ``gamma1``
        of its ``[controller]``, which must be a ``satrise`` one); ``gains.dof`` must equal
        the plant's.
    progress : None, True, callable or tqdm bar, optional
        True for a line on stderr, a callable ``progress(done, total)`` or a tqdm bar
        (``update(n)``), in samples.
    plant : object, dict or tuple, optional
        A model of one's own instead of a scenario (docs/own-robot.md): an object with
        methods ``mass_matrix(q) -> (n, n)``, ``mass_matrix_dot(q, qdot) -> (n, n)`` and
        ``forward_dynamics(q, qdot, tau) -> (n,)``, a dict of those three callables, or a
        tuple of them (a dict with none of these keys is the scenario's ``[plant]`` table,
        an override as before). It is both the simulated plant (RK4) and the controller's model; it
        needs ``gains`` (``n = gains.dof``) and ``reference``, and takes only the overrides
        ``simulation.duration`` (default 20), ``simulation.period`` (0.001),
        ``simulation.substeps`` (1), ``simulation.q0``, ``simulation.qdot0`` (zeros),
        ``simulation.decimation`` (1) and ``controller.law``. No disturbance is added and
        the Lyapunov monitor is off (``monitor`` is None). Each sample calls back into
        Python about 6 times (``M``, ``Mdot``, ``reference`` once, ``forward_dynamics`` four
        times per RK4 step); the cost is measured in docs/own-robot.md. An exception a
        callback raises stops the run and is raised with its traceback.
    reference : callable or tuple, optional
        With ``plant``: ``reference(t)`` returning rows ``[qd, qd_dot]`` (shape ``(2, n)``;
        up to 5 rows, the next ones the 2nd to 4th derivatives), or a table ``(t, qd)`` or
        ``(t, qd, qd_dot)`` (``t`` of shape (k,), increasing, covering the run; ``qd`` of
        shape (k, n)), interpolated linearly, the velocities by central differences when
        not given.
    **overrides
        Dotted keys of the scenario, ``**{"controller.beta": 3.0}`` or ``controller__beta=3.0``;
        an override of None removes the key.

    Returns
    -------
    SimResult
        Every logged signal as NumPy arrays, the metrics and the Lyapunov monitor's report.

    Raises
    ------
    ScenarioError
        A scenario that cannot be built or is over budget (``UrdfError`` for a URDF that
        cannot be loaded).
    InputError
        ``gains`` together with an override of the same gain; with ``plant``, a missing
        method, an override that does not apply or a bad reference.
    ShapeError
        With ``plant``, a callback returning the wrong shape.
    SimulationError
        A run that fails (with ``.t`` and ``.signal``).
    KeyboardInterrupt
        On Ctrl-C, within a fraction of a second; nothing partial is returned.

    Examples
    --------
    >>> import satrise
    >>> g = satrise.Gains(6.0, 1.0, 40.0, [30.0, 8.0], 40.0, 26.0)
    >>> r = satrise.simulate(gains=g, **{"simulation.duration": 0.5})
    >>> r.metrics["bound_violations"]
    0
    >>> own = satrise.simulate(plant=satrise.TwoLinkArm(), reference=lambda t: np.zeros((2, 2)),
    ...                        gains=g, **{"simulation.duration": 0.5})
    >>> own.u.shape, own.monitor is None
    ((501, 2), True)
    """
    from satrise import _own_model

    if isinstance(plant, Mapping) and not any(k in plant for k in _own_model.METHODS):
        # A dict without the model's methods is the scenario's [plant] table, as before.
        overrides = {"plant": plant, **overrides}
        plant = None
    if plant is not None:
        return _own_model.simulate_own(scenario, plant, reference, gains, progress, overrides)
    if reference is not None:
        raise InputError("reference= needs plant= (a scenario has its own [trajectory])")
    if gains is not None:
        overrides = {**_gain_overrides(gains, overrides), **overrides}
    return _native_simulate(scenario, progress=progress, **overrides)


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
    ``as_frame=False`` always the dict. A frame is a pandas DataFrame with the same columns in
    the same order; without pandas, asking for one raises ImportError naming the extra
    ``satrise[pandas]`` before anything runs.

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

    Parameters
    ----------
    scenarios : sequence of (dict, str, os.PathLike or None), optional
        The runs, one scenario each; or None with ``base`` and ``grid``.
    base : dict, str, os.PathLike or None
        The scenario the ``grid`` varies (None: the default scenario).
    grid : mapping of str to sequence, optional
        Dotted keys to lists of values; every combination runs, the last key fastest.
    progress : None, True, callable or tqdm bar, optional
        Per run locally, per chunk with a client.
    client : dask.distributed.Client, optional
        Runs the chunks on a Dask cluster (extra ``satrise[dask]``).
    chunk_size : int, optional
        Consecutive runs per Dask task (only with ``client``).
    return_logs : bool, default False
        Also return each run's log.
    as_frame : bool, optional
        True: a pandas DataFrame (extra ``satrise[pandas]``); False: a dict of NumPy
        columns; None: a dict locally, a frame with a client.
    retries : int, default 3
        Resubmissions of a failed chunk (only with ``client``).

    Returns
    -------
    dict of numpy.ndarray or pandas.DataFrame
        The table, or ``(table, logs)`` with ``return_logs=True``.

    Raises
    ------
    ScenarioError
        Locally, a scenario that cannot be built (naming the run), before anything runs.
    InputError
        ``chunk_size`` without a client.
    ImportError
        A frame asked for without pandas (naming the extra), before anything runs.
    KeyboardInterrupt
        On Ctrl-C (local sweeps).

    Examples
    --------
    >>> table = satrise.sweep(grid={"simulation.duration": [0.5], "controller.beta": [1.0, 2.0]})
    >>> table["controller.beta"].tolist(), table["rms_e1"].shape
    ([1.0, 2.0], (2,))
    """
    from satrise import _display, distributed

    if as_frame or (client is not None and as_frame is None):
        _display.pandas("a sweep as a frame (as_frame=True, or a client)")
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
