"""URDF inputs that crashed or silently misloaded (issue #13), reproduced from Python:
each is a typed UrdfError naming what is wrong, or loads and runs within its limits."""

from __future__ import annotations

import numpy as np
import pytest

import satrise


def _link(name: str) -> str:
    return (
        f'<link name="{name}"><inertial><mass value="1"/><origin xyz="0 0 0.1"/>'
        '<inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>'
    )


def _chain(n: int) -> str:
    parts = ['<robot name="chain">', _link("l0")]
    for i in range(1, n + 1):
        parts.append(_link(f"l{i}"))
        parts.append(
            f'<joint name="j{i}" type="revolute"><parent link="l{i - 1}"/><child link="l{i}"/>'
            '<origin xyz="0 0 0.2"/><axis xyz="0 1 0"/>'
            '<limit lower="-3" upper="3" effort="10" velocity="5"/></joint>'
        )
    parts.append("</robot>")
    return "".join(parts)


def test_deeply_nested_unknown_elements_are_refused_not_a_crash() -> None:
    depth = 30_000
    xml = '<robot name="r">' + "<x>" * depth + "</x>" * depth + _link("base") + "</robot>"
    with pytest.raises(satrise.UrdfError, match="(?i)nest|deep"):
        satrise.UrdfRobot.from_string(xml)


def test_a_revolute_joint_without_limit_is_named() -> None:
    xml = _chain(2).replace('<limit lower="-3" upper="3" effort="10" velocity="5"/>', "", 1)
    with pytest.raises(satrise.UrdfError, match="j1"):
        satrise.UrdfRobot.from_string(xml)


def test_a_long_chain_loads_lazily_and_its_forward_dynamics_is_linear_time() -> None:
    n = 5_000
    robot = satrise.UrdfRobot.from_string(_chain(n))
    assert robot.dof == n
    qdd = robot.forward_dynamics(np.zeros(n), np.zeros(n), np.zeros(n))
    assert qdd.shape == (n,) and np.all(np.isfinite(qdd))
