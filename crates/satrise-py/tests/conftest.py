"""Shared fixtures: a small URDF robot and short scenarios."""

from __future__ import annotations

import signal
from pathlib import Path
from typing import Any

import pytest

# A shell that starts the test command in the background (`cmd &` without job control) hands
# it SIGINT ignored; Python then installs no KeyboardInterrupt handler, `_thread.interrupt_main`
# does nothing and every child interpreter inherits the ignored signal, so the Ctrl-C tests
# would test the shell, not satrise. Restore Python's own handler for this process (its
# children then start with the default disposition, as from a terminal).
if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)

THREE_LINK_URDF = """<robot name="three_link">
  <link name="base"/>
  <link name="upper"><inertial><origin xyz="0 0 -0.25"/><mass value="2.0"/>
    <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.01"/></inertial></link>
  <link name="fore"><inertial><origin xyz="0 0 -0.2"/><mass value="1.0"/>
    <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.005"/></inertial></link>
  <link name="hand"><inertial><origin xyz="0 0 -0.05"/><mass value="0.3"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="40" velocity="5"/>
    <dynamics damping="0.1" friction="0.2"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/>
    <origin xyz="0 0 -0.5"/><axis xyz="0 1 0"/><limit lower="-2.5" upper="2.5" effort="15" velocity="6"/></joint>
  <joint name="wrist" type="continuous"><parent link="fore"/><child link="hand"/>
    <origin xyz="0 0 -0.4"/><axis xyz="1 0 0"/></joint>
</robot>
"""


@pytest.fixture
def urdf_text() -> str:
    return THREE_LINK_URDF


@pytest.fixture
def urdf_path(tmp_path: Path) -> Path:
    path = tmp_path / "three_link.urdf"
    path.write_text(THREE_LINK_URDF)
    return path


def short(**extra: Any) -> dict[str, Any]:
    """Overrides for a short run of the default scenario."""
    out: dict[str, Any] = {"simulation.duration": 1.0}
    out.update(extra)
    return out


@pytest.fixture
def pendulum_scenario() -> dict[str, Any]:
    """A complete scenario as a dict (the TOML file's structure)."""
    return {
        "plant": {"kind": "pendulum", "length": 0.5, "mass": 1.0, "viscous": 0.05},
        "controller": {
            "alpha1": 4.0,
            "alpha2": 1.0,
            "alpha3": 20.0,
            "gamma1": 6.0,
            "gamma2": 20.0,
            "beta": 1.0,
        },
        "trajectory": {"joints": [{"kind": "sine", "amplitude": 0.5, "omega": 2.0, "start_rate": 5.0}]},
        "simulation": {"duration": 2.0, "period": 1e-3, "q0": [0.3]},
    }
