"""A robustness study on Dask: how often does SatRISE track the default two-link scenario when
the controller's model of the arm's inertia is wrong, and its torque limits are tight?

The grid crosses the model's inertia error (``model.inertia_scale``, 25 values from 0.3 to 3,
log-spaced), the torque bounds (gamma1 at 100 %, 55 %, 50 % and 47 % of the default
``[30, 8]`` N m) and sensor-noise seeds (``sensor.seed``, as many as ``--runs`` asks for,
100 runs per seed). Each run is 5 s of the default scenario with 1 mrad of encoder noise; it
succeeds when it does not fail and its max |e1| from t = 2.5 s is at most 10 mrad. The study
runs as ``satrise.sweep(..., client=client)`` on a LocalCluster (or on the scheduler given
by ``--scheduler``), and writes ``robustness_dask.png`` (success rate vs inertia error, one
curve per torque bound) and ``robustness_dask.csv`` into ``--out``.

Usage: python examples/robustness_study_dask.py [--runs 10000] [--workers 2] [--out DIR]
       [--chunk-size N] [--scheduler tcp://host:8786]
Needs the extra satrise[dask] (dask[distributed], pandas) and matplotlib.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import satrise  # noqa: E402

INERTIA = np.geomspace(0.3, 3.0, 25)
LIMIT_FRACTIONS = [1.0, 0.55, 0.5, 0.47]
DEFAULT_LIMIT = np.array([30.0, 8.0])
TOLERANCE = 0.01  # rad, max |e1| over the window
RUNS_PER_SEED = len(INERTIA) * len(LIMIT_FRACTIONS)


def study_grid(runs: int) -> dict[str, list[Any]]:
    seeds = max(1, round(runs / RUNS_PER_SEED))
    return {
        "simulation.duration": [5.0],
        "simulation.monitor": [False],
        "simulation.decimation": [1000],
        "metrics.window_start": [2.5],
        "sensor.q_noise_std": [1e-3],
        "sensor.seed": list(range(seeds)),
        "controller.gamma1": [(f * DEFAULT_LIMIT).tolist() for f in LIMIT_FRACTIONS],
        "model.inertia_scale": INERTIA.tolist(),
    }


def main(argv: list[str] | None = None) -> float:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=10_000, help="number of simulations (rounded to a multiple of 100)")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes")
    ap.add_argument("--chunk-size", type=int, default=None, help="runs per Dask task (default: ~4 tasks per worker)")
    ap.add_argument("--scheduler", default=None, help="address of a running Dask scheduler instead of a LocalCluster")
    ap.add_argument("--out", type=Path, default=Path("."), help="folder for the figure and the CSV")
    args = ap.parse_args(argv)
    from dask.distributed import Client, LocalCluster

    grid = study_grid(args.runs)
    args.out.mkdir(parents=True, exist_ok=True)
    if args.scheduler:
        cluster = None
        client = Client(args.scheduler)
    else:
        # One rayon thread pool per worker process: share the cores between the workers.
        threads = max(1, (os.cpu_count() or 1) // args.workers)
        cluster = LocalCluster(
            n_workers=args.workers,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
            env={"RAYON_NUM_THREADS": str(threads)},
        )
        client = Client(cluster)
    try:
        client.wait_for_workers(1 if args.scheduler else args.workers, timeout=120)
        t0 = time.perf_counter()
        table = satrise.sweep(base=None, grid=grid, client=client, chunk_size=args.chunk_size, as_frame=True)
        wall = time.perf_counter() - t0
    finally:
        client.close()
        if cluster is not None:
            cluster.close()

    n = len(table)
    ok = np.array([e is None for e in table["error"]]) & (np.asarray(table["max_e1"]) <= TOLERANCE)
    workers = "a scheduler" if args.scheduler else f"{args.workers} worker(s)"
    print(f"{n} runs on {workers} in {wall:.2f} s: {n / wall:.0f} runs/s")
    print(f"failed runs: {sum(e is not None for e in table['error'])}, successes: {int(ok.sum())}/{n}")

    scale = np.asarray(table["model.inertia_scale"])
    limit0 = np.array([g[0] for g in table["controller.gamma1"]])
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for f in LIMIT_FRACTIONS:
        rows = np.isclose(limit0, f * DEFAULT_LIMIT[0])
        rate = [ok[rows & (scale == s)].mean() for s in INERTIA]
        ax.plot(INERTIA, rate, marker="o", ms=3, label=f"gamma1 = {100 * f:.0f} % of [30, 8] N m")
        print(f"gamma1 at {100 * f:3.0f} %: success rate {100 * ok[rows].mean():5.1f} %")
    ax.set_xscale("log")
    ax.axvline(1.0, color="grey", lw=0.8, ls=":")
    ax.set_xlabel("model inertia / true inertia (model.inertia_scale)")
    ax.set_ylabel(f"success rate (max |e1| <= {1e3 * TOLERANCE:.0f} mrad after 2.5 s)")
    ax.set_ylim(-0.03, 1.03)
    ax.set_title(f"SatRISE robustness, {n} runs (Dask)")
    ax.legend(loc="center right", fontsize=8)
    fig.tight_layout()
    png = args.out / "robustness_dask.png"
    fig.savefig(png, dpi=120)
    table.to_csv(args.out / "robustness_dask.csv", index=False)
    print(f"wrote {png}")
    return wall


if __name__ == "__main__":
    main(sys.argv[1:])
