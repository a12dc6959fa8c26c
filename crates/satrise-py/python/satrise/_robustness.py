"""``satrise.robustness``: the native robustness run (``satrise._satrise.robustness``), here
or on a Dask cluster (``client=...``), as ``satrise.sweep`` distributes its runs.

With a client, the scenario is read on the client (TOML paths, as
:func:`satrise.distributed.scenario_dict`) and the overrides applied to it there; the set's
cases are split into chunks of consecutive indices, each one Dask task calling the native
``robustness(scenario, cases=[...])`` on a worker (only ``pip install satrise`` needed there);
the results come back as plain dicts and :func:`satrise._satrise.robustness_report` puts them
together in the set's order. Every run is deterministic, so the report equals the local
one exactly, whatever the chunking.
"""

from __future__ import annotations

import sys
import uuid
from typing import Any, Optional

from satrise import distributed as _distributed
from satrise._satrise import InputError
from satrise._satrise import robustness as _native_robustness
from satrise._satrise import robustness_report


def run_cases(scenario: Optional[dict[str, Any]], indices: list[int]) -> list[dict[str, Any]]:
    """One Dask task: the cases ``indices`` of the scenario's set (plain dicts)."""
    out: list[dict[str, Any]] = _native_robustness(scenario, cases=indices)["cases"]
    return out


def robustness(
    scenario: Any = None,
    *,
    design: bool = False,
    progress: Any = None,
    client: Any = None,
    chunk_size: Optional[int] = None,
    retries: int = 3,
    **overrides: Any,
) -> dict[str, Any]:
    """Run the scenario's controller over its ``[uncertainty]`` set (payload and
    inertia-scale ranges of the plant, gridded or sampled) in satrise's own simulator, as
    ``satrise robustness`` does: here, or with ``client`` (a ``dask.distributed.Client``,
    extra ``satrise[dask]``) on a Dask cluster.

    Parameters
    ----------
    scenario : str, os.PathLike, dict or None
        A scenario file, TOML text or dict with an ``[uncertainty]`` table.
    design : bool
        Choose the controller's model (nominal, upper or scaled M) and gains (the
        scenario's, or designed for the bounds over the whole set) so that the whole set
        passes, verified by the robustness run (local only).
    progress : None, bool, callable or tqdm-like
        As in :func:`simulate`; with a client, True prints ``robustness: done/total cases``
        per chunk and a callable gets ``progress(done, total)``.
    client : dask.distributed.Client, optional
        Runs the cases on a Dask cluster, in chunks of ``chunk_size`` consecutive cases
        (default: about four chunks per worker), each resubmitted up to ``retries`` times.
        The report equals the local one exactly.
    chunk_size : int, optional
        Cases per Dask task (only with ``client``).
    retries : int, default 3
        Resubmissions of a failed chunk (only with ``client``).
    **overrides
        Dotted scenario keys, e.g. ``**{"uncertainty.points": 3}``.

    Returns
    -------
    dict
        ``passed``, ``tolerance``, ``max_bound_share``, ``saturation_threshold``, ``worst``
        (index of the worst case), ``tolerated_payload`` (kg or None), ``tolerated_scale``
        ((lower, upper) or None), ``tolerated_link_scales`` (link -> (lower, upper) or
        None), ``cases`` (one dict per case: ``payload_mass``, ``inertia_scale``,
        ``link_scales``, ``rms_e1``, ``rms_e1_joint``, ``worst_joint_rms``,
        ``bound_share``, ``max_torque_ratio``, ``passed``, ``error``,
        ``failing_assumptions`` (the paper's assumptions the case breaks, as text: Assumption
        4 when its model's M differs from its plant's), ``inertia_mismatch``), ``summary``
        (text) and ``csv`` (the table). With ``design=True`` also ``chosen``,
        ``designed_toml``, ``impossible``, ``tried``, ``set_bounds`` and ``set_gains`` (as
        the native :func:`satrise._satrise.robustness`).

    Raises
    ------
    ScenarioError
        A scenario or an uncertainty set that cannot be built (the message names the key).
    InputError
        ``design=True``, ``chunk_size`` or ``retries`` with a client, or ``chunk_size``
        without one (the message names the argument).
    ImportError
        A client without the extra ``satrise[dask]``.
    KeyboardInterrupt
        On Ctrl-C (local runs).
    """
    if client is None:
        if chunk_size is not None:
            raise InputError("chunk_size needs a client (a dask.distributed.Client)")
        out: dict[str, Any] = _native_robustness(
            scenario, design=design, progress=progress, **overrides
        )
        return out
    if design:
        raise InputError("design: the designer runs locally; give client or design=True, not both")
    dask = _distributed._import_optional("distributed", "robustness(client=...)")
    value = _distributed.scenario_dict(scenario)
    if value is None:
        value = _distributed.default_scenario()
    for key, new in overrides.items():
        _distributed.set_dotted(value, key, _distributed._plain(new))
    count = int(_native_robustness(value, cases=[])["count"])
    if chunk_size is None:
        workers = len(client.scheduler_info().get("workers", {})) or 1
        chunk_size = _distributed.default_chunk_size(count, workers)
    if isinstance(chunk_size, bool) or not isinstance(chunk_size, int) or chunk_size < 1:
        raise InputError(f"chunk_size must be a positive integer, got {chunk_size!r}")
    if isinstance(retries, bool) or not isinstance(retries, int) or retries < 0:
        raise InputError(f"retries must be a non-negative integer, got {retries!r}")
    token = uuid.uuid4().hex
    futures = [
        client.submit(
            run_cases,
            value,
            list(range(start, min(start + chunk_size, count))),
            key=f"satrise-robustness-{token}-{start}",
            retries=retries,
            pure=False,
        )
        for start in range(0, count, chunk_size)
    ]
    rows: list[dict[str, Any]] = []
    try:
        for fut in dask.as_completed(futures):
            rows.extend(fut.result())
            if callable(progress):
                progress(len(rows), count)
            elif progress:
                sys.stderr.write(f"\rrobustness: {len(rows)}/{count} cases")
                if len(rows) == count:
                    sys.stderr.write("\n")
                sys.stderr.flush()
    finally:
        client.cancel([f for f in futures if not f.done()])
    rows.sort(key=lambda r: int(r["index"]))
    report: dict[str, Any] = robustness_report(value, rows)
    return report


__all__ = ["robustness", "robustness_report", "run_cases"]
