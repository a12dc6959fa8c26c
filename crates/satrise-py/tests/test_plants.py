"""Plants: TwoLinkArm, Pendulum, NLinkArm, UrdfRobot and their dynamics terms."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

import satrise

RNG = np.random.default_rng(7)


def plants(urdf_text: str) -> list[satrise.Plant]:
    return [
        satrise.TwoLinkArm(),
        satrise.TwoLinkArm(p1=3.0, p2=0.2, p3=0.25, fd=(1.0, 0.5), fs=(0.0, 0.0), friction_sharpness=50.0),
        satrise.Pendulum(0.5, 1.0, viscous=0.1, coulomb=0.05),
        satrise.NLinkArm([{"length": 0.4, "mass": 1.0}, (0.3, 0.5), (0.2, 0.2, 0.05, 0.01)], gravity=9.81),
        satrise.UrdfRobot.from_string(urdf_text),
    ]


def test_every_plant_satisfies_the_dynamics_identities(urdf_text: str) -> None:
    for plant in plants(urdf_text):
        n = plant.dof
        q, qdot, qddot = RNG.normal(size=n), RNG.normal(size=n), RNG.normal(size=n)
        m = plant.mass_matrix(q)
        assert m.shape == (n, n)
        np.testing.assert_allclose(m, m.T, atol=1e-12)
        assert np.all(np.linalg.eigvalsh(m) > 0)
        # Mdot is the derivative of M along qdot.
        h = 1e-6
        fd = (plant.mass_matrix(q + h * qdot) - plant.mass_matrix(q - h * qdot)) / (2 * h)
        np.testing.assert_allclose(plant.mass_matrix_dot(q, qdot), fd, atol=1e-6)
        # Mdot - 2 Vm is skew-symmetric, and Vm qdot is the Coriolis product.
        c = plant.coriolis_matrix(q, qdot)
        n_mat = plant.mass_matrix_dot(q, qdot) - 2 * c
        np.testing.assert_allclose(n_mat, -n_mat.T, atol=1e-9)
        np.testing.assert_allclose(c @ qdot, plant.coriolis_product(q, qdot), atol=1e-9)
        # Inverse dynamics = M qddot + Vm qdot + G + F, and forward dynamics inverts it.
        tau = plant.inverse_dynamics(q, qdot, qddot)
        expected = m @ qddot + c @ qdot + plant.gravity(q) + plant.friction(qdot)
        np.testing.assert_allclose(tau, expected, atol=1e-9)
        np.testing.assert_allclose(plant.forward_dynamics(q, qdot, tau), qddot, atol=1e-8)
        assert np.isfinite(plant.energy(q, qdot))
        assert isinstance(repr(plant), str)


def test_cached_workspace_gives_the_results_of_a_fresh_plant(urdf_text: str) -> None:
    # Each plant object reuses one workspace across calls; interleaving calls on other
    # states and methods must not change any result (bit for bit).
    def calls(plant: satrise.Plant, q: np.ndarray, qdot: np.ndarray) -> list[Any]:
        return [
            plant.mass_matrix(q),
            plant.mass_matrix_dot(q, qdot),
            plant.coriolis_matrix(q, qdot),
            plant.coriolis_product(q, qdot),
            plant.gravity(q),
            plant.inverse_dynamics(q, qdot, qdot),
            plant.forward_dynamics(q, qdot, q),
            plant.energy(q, qdot),
        ]

    for used, fresh in zip(plants(urdf_text), plants(urdf_text)):
        n = used.dof
        for _ in range(3):
            calls(used, RNG.normal(size=n), RNG.normal(size=n))
        q, qdot = RNG.normal(size=n), RNG.normal(size=n)
        for a, b in zip(calls(used, q, qdot), calls(fresh, q, qdot)):
            np.testing.assert_array_equal(a, b, strict=True)
        if isinstance(used, satrise.UrdfRobot) and isinstance(fresh, satrise.UrdfRobot):
            np.testing.assert_array_equal(used.rnea(q, qdot, qdot), fresh.rnea(q, qdot, qdot), strict=True)


def test_two_link_defaults_and_no_gravity() -> None:
    arm = satrise.TwoLinkArm()
    assert arm.dof == 2
    np.testing.assert_array_equal(arm.gravity([0.3, 0.2]), [0.0, 0.0])
    assert repr(arm).startswith("TwoLinkArm(p1=3.473, p2=0.196, p3=0.242")


def test_pendulum_gravity() -> None:
    p = satrise.Pendulum(1.0, 2.0)
    # Uniform rod, angle from hanging down: G = m g l/2 sin(q).
    assert p.gravity([np.pi / 2])[0] == pytest.approx(2.0 * 9.81 * 0.5)
    np.testing.assert_array_equal(p.coriolis_matrix([0.1], [2.0]), [[0.0]])
    moon = satrise.Pendulum(1.0, 2.0, gravity=1.62)
    assert moon.gravity([np.pi / 2])[0] == pytest.approx(2.0 * 1.62 * 0.5)
    assert "gravity=1.62" in repr(moon)
    np.testing.assert_array_equal(satrise.Pendulum(1.0, 2.0, gravity=0.0).gravity([1.0]), [0.0])
    with pytest.raises(satrise.InputError, match="gravity"):
        satrise.Pendulum(1.0, 2.0, gravity=float("nan"))


def test_urdf_from_file_and_string_agree(urdf_text: str, urdf_path: Path) -> None:
    a = satrise.UrdfRobot.from_file(urdf_path)
    b = satrise.UrdfRobot.from_string(urdf_text)
    assert a.name == "three_link"
    assert a.joint_names == ["shoulder", "elbow", "wrist"]
    assert a.effort_limits == [40.0, 15.0, None]
    assert a.velocity_limits == [5.0, 6.0, None]
    np.testing.assert_array_equal(a.lower_limits[:2], [-3.0, -2.5])
    q = np.array([0.2, -0.4, 0.9])
    np.testing.assert_array_equal(a.mass_matrix(q), b.mass_matrix(q))
    assert isinstance(a, satrise.Plant)


def test_urdf_rnea_is_inverse_dynamics_without_friction(urdf_text: str) -> None:
    r = satrise.UrdfRobot.from_string(urdf_text)
    q, qdot, qddot = RNG.normal(size=3), RNG.normal(size=3), RNG.normal(size=3)
    np.testing.assert_allclose(
        r.rnea(q, qdot, qddot), r.inverse_dynamics(q, qdot, qddot) - r.friction(qdot), atol=1e-12
    )
    np.testing.assert_allclose(r.rnea(q, np.zeros(3), np.zeros(3)), r.gravity(q), atol=1e-12)


def test_urdf_actuated_and_locked(urdf_text: str) -> None:
    act = satrise.UrdfRobot.from_string(urdf_text, actuated=["shoulder", "elbow"])
    assert act.dof == 2 and act.joint_names == ["shoulder", "elbow"]
    locked = satrise.UrdfRobot.from_string(urdf_text, locked={"elbow": 0.5})
    assert locked.joint_names == ["shoulder", "wrist"]
    # Locking the elbow at 0.5 equals the full model's shoulder/wrist block at elbow = 0.5.
    full = satrise.UrdfRobot.from_string(urdf_text)
    m_full = full.mass_matrix([0.1, 0.5, 0.2])
    np.testing.assert_allclose(locked.mass_matrix([0.1, 0.2]), m_full[np.ix_([0, 2], [0, 2])], atol=1e-12)
    zero_g = satrise.UrdfRobot.from_string(urdf_text, gravity=(0.0, 0.0, 0.0), friction_sharpness=10.0)
    np.testing.assert_array_equal(zero_g.gravity([0.3, 0.2, 0.1]), np.zeros(3))
