"""Long work from Python: Ctrl-C stops it with KeyboardInterrupt (no panic, nothing partial),
progress reaches callables and tqdm-like bars, runs over budget are ScenarioErrors, and a
sweep without logs keeps only its table."""

from __future__ import annotations

import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import satrise

LONG_RUN = textwrap.dedent(
    """
    import sys, time
    import satrise
    print("started", flush=True)
    t0 = time.monotonic()
    try:
        {call}
    except KeyboardInterrupt:
        print("interrupted after %.3f s" % (time.monotonic() - t0), flush=True)
        raise
    print("finished", flush=True)
    """
)


def interrupt(call: str) -> tuple[int, str, str, float]:
    """Starts `call` in a fresh interpreter, sends SIGINT 0.5 s after it started, and returns
    (exit code, stdout, stderr, seconds from SIGINT to exit)."""
    proc = subprocess.Popen(
        [sys.executable, "-c", LONG_RUN.format(call=call)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert proc.stdout is not None
    assert proc.stdout.readline().strip() == "started"
    time.sleep(0.5)
    sent = time.monotonic()
    proc.send_signal(signal.SIGINT)
    try:
        out, err = proc.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        proc.kill()
        pytest.fail(f"{call} ignored Ctrl-C for 30 s")
    return proc.returncode, out, err, time.monotonic() - sent


@pytest.mark.parametrize(
    "call",
    [
        # 1 h of simulated time: minutes of work, far longer than the test waits.
        'satrise.simulate(None, **{"simulation.duration": 3600.0, "simulation.decimation": 100})',
        'satrise.sweep(base=None, grid={"controller.beta": [20.0 + i for i in range(40)], '
        '"simulation.duration": [200.0]})',
        'satrise.compare(None, **{"simulation.duration": 2000.0, "simulation.decimation": 100})',
    ],
    ids=["simulate", "sweep", "compare"],
)
def test_ctrl_c_raises_keyboard_interrupt_promptly(call: str) -> None:
    code, out, err, waited = interrupt(call)
    assert code != 0, out + err
    assert "interrupted after" in out, out + err
    assert "KeyboardInterrupt" in err, err
    assert "PanicException" not in err and "panicked" not in err, err
    assert "finished" not in out
    assert waited < 1.0, f"exited {waited:.2f} s after SIGINT"


def test_progress_reaches_a_callable_and_a_tqdm_like_bar() -> None:
    calls: list[tuple[int, int]] = []
    r = satrise.simulate(None, progress=lambda done, total: calls.append((done, total)),
                         **{"simulation.duration": 2.0})
    assert calls and calls[-1] == (2000, 2000)
    assert all(a[0] <= b[0] for a, b in zip(calls, calls[1:]))
    assert len(r) == 2001

    class Bar:
        def __init__(self) -> None:
            self.total = None
            self.n = 0

        def update(self, k: int) -> None:
            self.n += k

    bar = Bar()
    table = satrise.sweep(base=None, grid={"controller.beta": [20.0, 26.0, 30.0],
                                           "simulation.duration": [0.5]}, progress=bar)
    assert bar.total == 3 and bar.n == 3
    assert len(table["index"]) == 3
    with pytest.raises(TypeError, match="progress"):
        satrise.simulate(None, progress=3)


@pytest.mark.parametrize(
    "overrides, key",
    [
        ({"simulation.duration": 1e10}, "simulation.duration"),
        ({"simulation.duration": 1e300}, "simulation.duration"),
        ({"simulation.substeps": 2**62}, "simulation.substeps"),
        # Within the work budget, but 1e9 samples do not fit in memory: the message says how.
        ({"simulation.duration": 1e6}, "simulation.decimation"),
    ],
)
def test_over_budget_runs_are_scenario_errors(overrides: dict, key: str) -> None:
    t0 = time.monotonic()
    with pytest.raises(satrise.ScenarioError, match="budget") as info:
        satrise.simulate(None, **overrides)
    assert key in str(info.value)
    assert time.monotonic() - t0 < 5.0, "checked before running"


def test_cli_through_python_exits_1_over_budget(tmp_path) -> None:
    scenario = tmp_path / "long.toml"
    scenario.write_text(
        satrise.DEFAULT_SCENARIO.replace("duration = 20.0", "duration = 1e10")
        if hasattr(satrise, "DEFAULT_SCENARIO")
        else subprocess.run(
            [sys.executable, "-m", "satrise", "run", "--print-default"],
            capture_output=True, text=True, check=True,
        ).stdout.replace("duration = 20.0", "duration = 1e10")
    )
    out = subprocess.run(
        [sys.executable, "-m", "satrise", "run", str(scenario), "--out", str(tmp_path)],
        capture_output=True, text=True, timeout=60,
    )
    assert out.returncode == 1, out.stderr
    assert "budget" in out.stderr


def table_bytes(table: dict) -> int:
    return sum(v.nbytes for v in table.values() if isinstance(v, np.ndarray))


def test_a_sweep_without_logs_keeps_only_its_table() -> None:
    grid = {"controller.beta": [20.0 + 0.1 * i for i in range(50)]}
    short = satrise.sweep(base=None, grid={**grid, "simulation.duration": [0.05]})
    longer = satrise.sweep(base=None, grid={**grid, "simulation.duration": [1.0]})
    assert "result" not in short
    # The table has one row per run whatever the runs' length: 20x the samples, same size.
    assert table_bytes(short) == table_bytes(longer)
    assert np.all(longer["samples"] == 1001)
    with_logs, logs = satrise.sweep(base=None, grid={"controller.beta": [20.0, 26.0],
                                                     "simulation.duration": [0.5]},
                                    return_logs=True)
    assert "result" not in with_logs
    assert [len(log["t"]) for log in logs] == [501, 501]
    alone = satrise.simulate(None, **{"controller.beta": 26.0, "simulation.duration": 0.5})
    assert np.array_equal(logs[1]["u"], alone.u)
    assert alone.metrics["rms_e1"] == with_logs["rms_e1"][1]
