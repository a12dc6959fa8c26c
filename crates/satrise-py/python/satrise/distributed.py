"""Sweeps on a Dask cluster: ``satrise.sweep(..., client=client)``.

The scenarios are expanded on the client, in Python, in the order of the local sweep
(``base`` + ``grid``: every combination, last key fastest, as ``itertools.product``), and
split into chunks of consecutive runs. Each chunk is one Dask task that calls the native
(Rust) sweep on its scenario dicts: the GIL is released and the runs of the chunk are spread
over the worker's cores by rayon. The chunk tables are gathered and concatenated in index
order into one table.

Only plain data travels: the base scenario and the dotted-key overrides of each run (or the
scenario dicts of a list sweep) to the workers, and NumPy metric columns back (the logs too,
with ``return_logs=True``). The task function lives in this module, so the workers need only
``pip install satrise`` (NumPy is its only dependency); Dask and pandas are needed on the
client only (``pip install 'satrise[dask]'``).

Every run is deterministic (sensor noise has its ``sensor.seed``), so the table does not
depend on the chunking, on which worker ran a chunk, or on a chunk being recomputed after its
worker was lost: it equals the local sweep's row for row, bit for bit.

Differences from the local sweep (all documented on :func:`satrise.sweep`):

* a scenario that cannot be built (say ``controller.beta = -1``) becomes a row whose
  ``error`` is the message (``"invalid scenario: ..."``), instead of raising
  ``ScenarioError`` before anything runs: one bad point must not throw away a study;
* TOML paths are read on the client (relative ``plant.path`` resolved against the file's
  folder), so the workers never read the client's files; a URDF file named by a scenario must
  exist at that path on the workers.
"""

from __future__ import annotations

import copy
import importlib
import itertools
import json
import math
import os
import re
import sys
import uuid
from collections.abc import Iterable, Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any, Optional

import numpy as np
import numpy.typing as npt

from satrise._satrise import InputError, ScenarioError, UrdfError, cli_main, simulate
from satrise._satrise import sweep as _native_sweep

Columns = dict[str, npt.NDArray[Any]]
"""The local sweep's table: column name -> 1-D NumPy array (a grid key of list values: 2-D)."""

Log = Optional[dict[str, npt.NDArray[np.float64]]]
"""One run's log: ``t`` and every signal (``q``, ``qdot``, ``u``, ...), or None if it failed."""

DASK_EXTRA_HINT = "pip install 'satrise[dask]'"

# The native table's columns after `index`, the grid keys and `error` (see simulate.rs).
_SCALARS = [
    "rms_e1",
    "max_e1",
    "max_e1_overall",
    "window_start",
    "saturation_share",
    "last_saturated",
    "control_energy",
    "bound_violations",
    "samples",
    "smoothness_cutoff",
]
_PER_JOINT = [
    "rms_e1_joint",
    "max_e1_joint",
    "max_u",
    "max_u_commanded",
    "limit",
    "torque_variation",
    "torque_rate_rms",
    "torque_high_share",
]
_MONITOR_FLOATS = ["p_min", "v_increases", "origin_rate"]
_MONITOR_FLAGS = ["p_nonnegative", "v_non_increasing", "consistent"]
_RUN_ERROR = re.compile(r"^run (\d+): (.*)$", re.DOTALL)
_JOINT_COLUMN = re.compile(r"^(" + "|".join(_PER_JOINT) + r")_(\d+)$")


def _key_column(values: list[Any]) -> npt.NDArray[Any]:
    """A grid key's column, as the native table builds it: ``numpy.asarray(values)``, or a
    1-D object array of the values when they do not form a regular array."""
    try:
        return np.asarray(values)
    except ValueError:
        col = np.empty(len(values), dtype=object)
        for i, v in enumerate(values):
            col[i] = v
        return col


def _import_optional(name: str, what: str) -> Any:
    try:
        return importlib.import_module(name)
    except ImportError as e:
        raise ImportError(f"{what} needs the optional dependency {name!r}: {DASK_EXTRA_HINT}") from e


# ---------------------------------------------------------------------------------------
# Expansion of the scenarios (client side), mirroring the native sweep.


def _plain(obj: Any) -> Any:
    """A scenario value as plain Python data, as the native module converts it: NumPy to
    lists and floats, os.PathLike to str, None in a dict drops the key."""
    if isinstance(obj, Mapping):
        return {k: _plain(v) for k, v in obj.items() if v is not None}
    if isinstance(obj, (list, tuple)):
        return [_plain(v) for v in obj]
    if hasattr(obj, "tolist") and hasattr(obj, "dtype"):
        return _plain(obj.tolist())
    if isinstance(obj, (bool, int, float, str)) or obj is None:
        return obj
    if hasattr(obj, "__fspath__"):
        return os.fspath(obj)
    return obj  # the native module names the key and the type


def _loads_toml(text: str, what: str) -> dict[str, Any]:
    if sys.version_info >= (3, 11):
        import tomllib
    else:  # pragma: no cover - Python < 3.11
        try:
            tomllib = importlib.import_module("tomli")
        except ImportError as e:
            raise ImportError(
                "sweep(client=...) with a TOML path or the default scenario needs tomli on "
                "Python < 3.11 (pip install tomli), or pass the scenario as a dict"
            ) from e
    try:
        out: dict[str, Any] = tomllib.loads(text)
    except Exception as e:
        raise ScenarioError(f"invalid scenario {what}: {e}") from e
    return out


def default_scenario() -> dict[str, Any]:
    """The embedded default scenario (``satrise run --print-default``) as a dict."""
    code, out, err = cli_main(["run", "--print-default"])
    if code != 0:  # pragma: no cover - the CLI always prints it
        raise ScenarioError(f"cannot read the default scenario: {err}")
    return _loads_toml(out, "(default)")


def scenario_dict(scenario: Any) -> Optional[dict[str, Any]]:
    """A scenario given to ``sweep`` as plain data to send to a worker: a dict stays a dict
    (NumPy values as lists), a TOML path is read here, with a relative ``plant.path`` made
    absolute, and None (the default) stays None."""
    if scenario is None:
        return None
    if isinstance(scenario, Mapping):
        out: dict[str, Any] = _plain(scenario)
        return out
    if isinstance(scenario, (str, os.PathLike)):
        path = Path(os.fspath(scenario))
        try:
            text = path.read_text()
        except OSError as e:
            raise ScenarioError(f"cannot read scenario {path}: {e}") from e
        value = _loads_toml(text, str(path))
        plant = value.get("plant")
        if isinstance(plant, dict) and isinstance(plant.get("path"), str):
            if not Path(plant["path"]).is_absolute():
                plant["path"] = str((path.parent / plant["path"]).absolute())
        return value
    raise InputError(
        f"scenario must be a dict, a path to a TOML file or None, got {type(scenario).__name__}"
    )


def _index(key: str, array: str, part: str, n: int) -> int:
    """``part`` of ``key`` as an index into the list ``array`` of ``n`` entries."""
    if not part.isdigit():
        raise ScenarioError(
            f"cannot override {key}: {array} is an array, {json.dumps(part)} is not an index (0, 1, ...)"
        )
    j = int(part)
    if j >= n:
        entries = "entry" if n == 1 else "entries"
        raise ScenarioError(
            f"cannot override {key}: index {j} is out of range, {array} has {n} {entries}"
        )
    return j


def set_dotted(value: dict[str, Any], key: str, new: Any) -> None:
    """Sets (or, for None, removes) the dotted ``key`` in ``value``, creating tables on the
    way, as the native overrides do (``a.b`` and ``a__b`` are the same key; a part that
    meets a list is an index into it, ``baselines.0.kp``)."""
    key = key.replace("__", ".")
    parts = key.split(".")
    if any(not p for p in parts):
        raise ScenarioError(f"override key {json.dumps(key)} is empty or has an empty part")
    cur: Any = value
    for i, part in enumerate(parts[:-1]):
        if isinstance(cur, dict):
            cur = cur.setdefault(part, {})
        elif isinstance(cur, list):
            cur = cur[_index(key, ".".join(parts[:i]), part, len(cur))]
        else:
            raise ScenarioError(
                f"cannot override {key}: {'.'.join(parts[:i])} is not a table or an array"
            )
    array = ".".join(parts[:-1])
    if isinstance(cur, list):
        j = _index(key, array, parts[-1], len(cur))
        if new is None:
            raise ScenarioError(
                f"cannot remove {key}: removing an array element would shift the later ones"
            )
        cur[j] = new
    elif isinstance(cur, dict):
        if new is None:
            cur.pop(parts[-1], None)
        else:
            cur[parts[-1]] = new
    else:
        raise ScenarioError(f"cannot override {key}: {array} is not a table or an array")


def _grid_axes(grid: Any) -> tuple[list[str], list[list[Any]]]:
    if not isinstance(grid, Mapping):
        raise InputError(f"grid must be a dict, got {type(grid).__name__}")
    keys: list[str] = []
    axes: list[list[Any]] = []
    for k, v in grid.items():
        if not isinstance(k, str):
            raise ScenarioError("grid keys must be strings")
        if hasattr(v, "tolist") and hasattr(v, "dtype"):
            values = list(v.tolist())
        elif isinstance(v, (list, tuple)):
            values = list(v)
        else:
            raise InputError(f"grid[{json.dumps(k)}] must be a list of values, got {type(v).__name__}")
        if not values:
            raise InputError(f"grid[{json.dumps(k)}] is empty")
        keys.append(k)
        axes.append(values)
    return keys, axes


class Plan:
    """The runs of a sweep, in the local sweep's order, as plain data.

    A list sweep holds its scenario dicts (``base`` is None, ``overrides`` empty); a grid
    sweep holds the base scenario and one dict of dotted-key overrides per run.
    """

    def __init__(
        self,
        scenarios: Optional[Sequence[Any]] = None,
        *,
        base: Any = None,
        grid: Optional[Mapping[str, Sequence[Any]]] = None,
    ) -> None:
        self.keys: list[str] = []
        self.key_columns: Columns = {}
        self.base: Optional[dict[str, Any]] = None
        self.scenarios: list[Optional[dict[str, Any]]] = []
        self.overrides: list[dict[str, Any]] = []
        if scenarios is not None and grid is not None:
            raise InputError("pass either scenarios=[...] or base=... with grid={...}, not both")
        if scenarios is not None:
            if not isinstance(scenarios, (list, tuple)):
                raise InputError(f"scenarios must be a list, got {type(scenarios).__name__}")
            self.scenarios = [scenario_dict(s) for s in scenarios]
        elif grid is not None:
            keys, axes = _grid_axes(grid)
            base_dict = scenario_dict(base)
            self.base = default_scenario() if base_dict is None else base_dict
            self.keys = keys
            rows = list(itertools.product(*axes))
            self.overrides = [{k: _plain(v) for k, v in zip(keys, row)} for row in rows]
            # The same construction as the native table's grid columns.
            self.key_columns = {k: _key_column([row[i] for row in rows]) for i, k in enumerate(keys)}
        else:
            raise InputError("sweep needs scenarios=[...] or base=... with grid={...}")

    def __len__(self) -> int:
        return len(self.overrides) if self.base is not None else len(self.scenarios)

    def chunk(self, start: int, stop: int) -> dict[str, Any]:
        """The payload of the task that runs ``start:stop``: plain data only."""
        if self.base is not None:
            return {"start": start, "base": self.base, "overrides": self.overrides[start:stop]}
        return {"start": start, "scenarios": self.scenarios[start:stop]}


# ---------------------------------------------------------------------------------------
# The task (worker side): only NumPy and satrise.


def _error_piece(index: int, message: str) -> Columns:
    piece: Columns = {
        "index": np.array([index], dtype=np.int64),
        "error": np.array([message], dtype=object),
    }
    for name in _SCALARS + _MONITOR_FLOATS:
        piece[name] = np.array([math.nan])
    for name in _MONITOR_FLAGS:
        piece[name] = np.array([False])
    return piece


def _run_pieces(scenarios: list[Optional[dict[str, Any]]], indices: list[int]) -> list[Columns]:
    """Runs ``scenarios`` with the native sweep; a scenario that cannot be built becomes an
    error row and the others are run again (building is cheap: it happens before any run)."""
    if not scenarios:
        return []
    try:
        table = dict(_native_sweep(list(scenarios)))
    except (ScenarioError, UrdfError, InputError) as e:
        message = str(e)
        m = _RUN_ERROR.match(message)
        if m is not None and int(m.group(1)) < len(scenarios):
            k = int(m.group(1))
            bad = _error_piece(indices[k], m.group(2))
            rest = _run_pieces(scenarios[:k] + scenarios[k + 1 :], indices[:k] + indices[k + 1 :])
            return [bad, *rest]
        if len(scenarios) == 1:
            return [_error_piece(indices[0], message)]
        half = len(scenarios) // 2
        return _run_pieces(scenarios[:half], indices[:half]) + _run_pieces(scenarios[half:], indices[half:])
    table["index"] = np.asarray(indices, dtype=np.int64)
    return [table]


def _log_dict(r: Any) -> dict[str, npt.NDArray[np.float64]]:
    """A SimResult's log: ``t`` and every signal."""
    out: dict[str, npt.NDArray[np.float64]] = {"t": r.t}
    out.update(r.signals)
    return out


def _log_of(scenario: Optional[dict[str, Any]]) -> Log:
    try:
        r = simulate(scenario)
    except Exception:
        return None
    return _log_dict(r)


def _logs(scenarios: Sequence[Any], failed: set[int]) -> list[Log]:
    """The logs of the runs (simulate releases the GIL: one thread per core)."""
    todo = [i for i in range(len(scenarios)) if i not in failed]
    logs: list[Log] = [None] * len(scenarios)
    with ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
        for i, log in zip(todo, pool.map(lambda i: _log_of(scenarios[i]), todo)):
            logs[i] = log
    return logs


def run_chunk(payload: dict[str, Any], return_logs: bool = False) -> dict[str, Any]:
    """The Dask task: runs one chunk with the native sweep and returns its table pieces (and
    logs). Runs ``payload["start"] + i`` for i in the chunk; nothing but NumPy columns (and
    strings) is returned."""
    start = int(payload["start"])
    if "base" in payload:
        scenarios: list[Optional[dict[str, Any]]] = []
        for ov in payload["overrides"]:
            sc = copy.deepcopy(payload["base"])
            for key, value in ov.items():
                set_dotted(sc, key, value)
            scenarios.append(sc)
    else:
        scenarios = list(payload["scenarios"])
    indices = list(range(start, start + len(scenarios)))
    pieces = _run_pieces(scenarios, indices)
    out: dict[str, Any] = {"start": start, "stop": start + len(scenarios), "pieces": pieces}
    if return_logs:
        failed = {
            int(i) - start
            for p in pieces
            for i, e in zip(p["index"], p["error"])
            if e is not None
        }
        out["logs"] = _logs(scenarios, failed)
    return out


# ---------------------------------------------------------------------------------------
# Assembly (client side).


def _column_order(names: set[str], keys: list[str]) -> list[str]:
    """The native table's column order (keys: the grid keys, first after ``index``)."""
    dof = 0
    for n in names:
        m = _JOINT_COLUMN.match(n)
        if m is not None:
            dof = max(dof, int(m.group(2)) + 1)
    order = ["index", *keys, "error", *_SCALARS]
    order += [f"{name}_{j}" for j in range(dof) for name in _PER_JOINT]
    order += _MONITOR_FLOATS + _MONITOR_FLAGS
    present = names | set(keys) | {"index", "error"}
    return [c for c in order if c in present] + sorted(present - set(order))


def assemble(pieces: list[Columns], n: int, keys: list[str], key_columns: Columns) -> Columns:
    """Concatenates chunk pieces (each with a global ``index`` column) into one table in index
    order, with the columns of the local sweep in its order. A column missing from a piece
    (a per-joint metric of a run with fewer joints, or of an error row) is NaN (False for a
    flag)."""
    names: set[str] = set()
    dtypes: dict[str, np.dtype[Any]] = {}
    for p in pieces:
        for name, col in p.items():
            names.add(name)
            if name not in dtypes or dtypes[name] == np.dtype(object):
                dtypes[name] = col.dtype
    out: Columns = {}
    position = np.concatenate([p["index"] for p in pieces]) if pieces else np.zeros(0, np.int64)
    if not np.array_equal(np.sort(position), np.arange(n)):
        raise RuntimeError("sweep: the chunks do not cover every run exactly once")
    order = np.argsort(position, kind="stable")
    for name in _column_order(names, keys):
        if name == "index":
            out[name] = np.arange(n, dtype=np.int64)
            continue
        if name in key_columns:
            out[name] = key_columns[name]
            continue
        dtype = dtypes[name]
        parts = []
        for p in pieces:
            rows = len(p["index"])
            if name in p:
                parts.append(p[name])
            elif dtype == np.dtype(bool):
                parts.append(np.zeros(rows, dtype=bool))
            elif dtype == np.dtype(object):
                parts.append(np.full(rows, None, dtype=object))
            else:
                parts.append(np.full(rows, math.nan, dtype=dtype))
        col = np.concatenate(parts)[order]
        if name == "error":
            col = col.astype(object)
        out[name] = col
    return out


def to_frame(table: Columns) -> Any:
    """The table as a pandas DataFrame (same column names and order; a 2-D grid column
    becomes an object column, one array per row); ImportError naming the extra
    ``satrise[pandas]`` when pandas is missing."""
    from satrise._display import pandas

    pd = pandas("a sweep as a frame (as_frame=True, or a client)")
    cols = {}
    for name, col in table.items():
        if col.ndim == 1:
            cols[name] = col
        else:
            obj = np.empty(len(col), dtype=object)
            for i in range(len(col)):
                obj[i] = col[i]
            cols[name] = obj
    # Object columns stay object (error: None or a message; pandas would infer a string
    # dtype with NaN for None).
    series = {
        name: pd.Series(col, dtype=object) if col.dtype == np.dtype(object) else col
        for name, col in cols.items()
    }
    return pd.DataFrame(series, columns=list(cols))


def default_chunk_size(n: int, workers: int) -> int:
    """About four chunks per worker (load balance, and little lost with a worker), at least
    one run each."""
    return max(1, math.ceil(n / max(1, 4 * workers)))


def sweep_on_client(
    client: Any,
    scenarios: Optional[Sequence[Any]] = None,
    *,
    base: Any = None,
    grid: Optional[Mapping[str, Sequence[Any]]] = None,
    progress: bool = False,
    chunk_size: Optional[int] = None,
    return_logs: bool = False,
    retries: int = 3,
) -> tuple[Columns, Optional[list[Log]]]:
    """Runs a sweep on a ``dask.distributed.Client``; returns the table (as the local sweep's
    dict of columns) and, with ``return_logs``, the logs in index order."""
    distributed = _import_optional("distributed", "sweep(client=...)")
    plan = Plan(scenarios, base=base, grid=grid)
    n = len(plan)
    if n == 0:
        return dict(_native_sweep([])), ([] if return_logs else None)
    if chunk_size is None:
        workers = len(client.scheduler_info().get("workers", {})) or 1
        chunk_size = default_chunk_size(n, workers)
    if isinstance(chunk_size, bool) or not isinstance(chunk_size, int) or chunk_size < 1:
        raise InputError(f"chunk_size must be a positive integer, got {chunk_size!r}")
    if isinstance(retries, bool) or not isinstance(retries, int) or retries < 0:
        raise InputError(f"retries must be a non-negative integer, got {retries!r}")
    token = uuid.uuid4().hex
    futures = [
        client.submit(
            run_chunk,
            plan.chunk(start, min(start + chunk_size, n)),
            return_logs,
            key=f"satrise-sweep-{token}-{start}",
            retries=retries,
            pure=False,
        )
        for start in range(0, n, chunk_size)
    ]
    results: list[dict[str, Any]] = []
    done = 0
    try:
        for fut in distributed.as_completed(futures):
            res = fut.result()
            results.append(res)
            done += res["stop"] - res["start"]
            if progress:
                sys.stderr.write(f"\rsweep: {done}/{n} runs")
                if done == n:
                    sys.stderr.write("\n")
                sys.stderr.flush()
    finally:
        client.cancel([f for f in futures if not f.done()])
    results.sort(key=lambda r: int(r["start"]))
    pieces = [p for r in results for p in r["pieces"]]
    table = assemble(pieces, n, plan.keys, plan.key_columns)
    logs: Optional[list[Log]] = None
    if return_logs:
        logs = [log for r in results for log in r["logs"]]
    return table, logs


def logs_of_results(results: Iterable[Any]) -> list[Log]:
    """The logs of a local sweep run with ``logs=True``: its ``result`` column of
    :class:`SimResult` (None for failed runs) as dicts of arrays, in index order."""
    return [None if r is None else _log_dict(r) for r in results]


__all__ = [
    "Columns",
    "Log",
    "Plan",
    "assemble",
    "default_chunk_size",
    "default_scenario",
    "logs_of_results",
    "run_chunk",
    "scenario_dict",
    "set_dotted",
    "sweep_on_client",
    "to_frame",
]
