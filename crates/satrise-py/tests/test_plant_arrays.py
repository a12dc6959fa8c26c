"""The plant methods read a contiguous float64 array without NumPy's borrow tracking and
build their result in one allocation (``src/fast.rs``): the results are the same whatever
form the input takes (array, list, strided view, other dtype), matrices come back
C-contiguous in row order, and the refusals are unchanged."""

from __future__ import annotations

import numpy as np
import pytest

import satrise


@pytest.fixture
def robot(urdf_text: str) -> satrise.UrdfRobot:
    return satrise.UrdfRobot.from_string(urdf_text)


def _forms(x: np.ndarray) -> list[object]:
    strided = np.zeros(2 * x.size)
    strided[::2] = x
    # float32 holds these values exactly.
    return [x, list(x), strided[::2], x.astype(np.float32), tuple(x)]


def test_every_input_form_gives_the_same_results(robot: satrise.UrdfRobot) -> None:
    q = np.array([0.25, -0.75, 1.125])
    v = np.array([0.5, 0.25, -0.375])
    a = np.array([-0.25, 0.125, 0.5])
    np.testing.assert_array_equal(robot.gravity(np.array([1, 0, -2])), robot.gravity([1.0, 0.0, -2.0]))
    for qq in _forms(q):
        np.testing.assert_array_equal(robot.mass_matrix(qq), robot.mass_matrix(q))
        np.testing.assert_array_equal(robot.gravity(qq), robot.gravity(q))
        np.testing.assert_array_equal(robot.rnea(qq, v, a), robot.rnea(q, v, a))
        np.testing.assert_array_equal(robot.forward_dynamics(qq, v, a), robot.forward_dynamics(q, v, a))
        np.testing.assert_array_equal(robot.coriolis_matrix(qq, v), robot.coriolis_matrix(q, v))


def test_matrices_are_c_contiguous_and_not_transposed(robot: satrise.UrdfRobot) -> None:
    q = np.array([0.3, -0.7, 1.1])
    v = np.array([0.5, 0.2, -0.4])
    m = robot.mass_matrix(q)
    assert m.flags.c_contiguous and m.dtype == np.float64 and m.shape == (3, 3)
    np.testing.assert_array_equal(m, m.T)
    # rnea(q, v, a) = M a + C v + G: a wrong orientation of C (not symmetric) breaks it.
    c = robot.coriolis_matrix(q, v)
    assert c.flags.c_contiguous and not np.allclose(c, c.T)
    a = np.array([1.0, -2.0, 0.5])
    np.testing.assert_allclose(robot.rnea(q, v, a), m @ a + c @ v + robot.gravity(q), atol=1e-12)


def test_refusals_are_unchanged(robot: satrise.UrdfRobot) -> None:
    with pytest.raises(satrise.ShapeError, match=r"q must have shape \(3,\), got \(2,\)"):
        robot.mass_matrix(np.zeros(2))
    with pytest.raises(satrise.InputError, match="q contains a non-finite value"):
        robot.mass_matrix(np.array([0.0, np.nan, 0.0]))
    with pytest.raises(satrise.InputError, match="qdot contains a non-finite value"):
        robot.rnea(np.zeros(3), np.array([np.inf, 0.0, 0.0]), np.zeros(3))
    with pytest.raises(satrise.InputError, match="q must be an array of real numbers"):
        robot.gravity(np.array(["a", "b", "c"]))
