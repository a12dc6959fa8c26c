"""python -m satrise: the Rust CLI's output and exit codes."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import satrise
from satrise._satrise import cli_main


def run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "satrise", *args], capture_output=True, text=True, check=False)


def test_print_default() -> None:
    p = run("run", "--print-default")
    assert p.returncode == 0
    assert "[controller]" in p.stdout


def test_bad_scenario_exit_code_and_message(tmp_path: Path) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text("[plant]\nkind = 'nope'\n")
    p = run("run", str(bad), "--out", str(tmp_path / "o"))
    assert p.returncode == 1
    assert p.stderr.startswith("error: invalid scenario")


def test_usage_error_exit_code() -> None:
    p = run("frobnicate")
    assert p.returncode == 2
    assert "unrecognized subcommand" in p.stderr


def test_gains_subcommand_matches_binding() -> None:
    code, out, err = cli_main(["gains", "--gamma1", "30,8", "--m-lower", "0.1", "--zeta-nd1", "10", "--zeta-nd2", "50"])
    assert code == 0, err
    p = run("gains", "--gamma1", "30,8", "--m-lower", "0.1", "--zeta-nd1", "10", "--zeta-nd2", "50")
    assert p.returncode == 0 and p.stdout == out
    # Built with sdp, `satrise gains` requires a certificate (design_gains(certified=True)).
    d = satrise.design_gains([30.0, 8.0], m_lower=0.1, zeta_nd1=10.0, zeta_nd2=50.0, certified=satrise.has_sdp())
    assert f"{d.gains.alpha3[0]:.4}"[:4] in out  # alpha3 per joint: an array here


def test_run_format_npy_loads_with_numpy_and_equals_simulate(tmp_path: Path) -> None:
    import numpy as np

    scenario = tmp_path / "short.toml"
    scenario.write_text(run("run", "--print-default").stdout.replace("duration = 20.0", "duration = 0.3"))
    p = run("run", str(scenario), "--format", "npy", "--out", str(tmp_path / "o"))
    assert p.returncode == 0, p.stderr
    log = np.load(tmp_path / "o" / "log.npy")
    mon = np.load(tmp_path / "o" / "monitor.npy")
    assert log.dtype.names[:3] == ("t", "q_0", "q_1")
    assert mon.dtype.names == ("t", "v_l", "p", "nd_norm", "nd_dot_norm", "v_c", "p_kappa")
    res = satrise.simulate(str(scenario))
    assert len(log) == len(res.t) == len(mon)
    assert np.array_equal(log["t"], res.t)
    assert np.array_equal(log["u_0"], np.asarray(res.u)[:, 0])
