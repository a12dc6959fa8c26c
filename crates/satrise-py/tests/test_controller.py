"""Controller stepped from NumPy arrays."""

from __future__ import annotations

import numpy as np
import pytest

import satrise


def make(law: str = "derived") -> satrise.Controller:
    return satrise.Controller(satrise.Gains(4.0, 1.0, 20.0, [30.0, 8.0], 20.0, 2.0), law=law)


M = np.array([[3.9, 0.4], [0.4, 0.2]])
Z = np.zeros(2)


def test_update_returns_bounded_torque_and_signals() -> None:
    c = make()
    assert c.mode == "idle" and c.dof == 2 and c.law == "derived"
    np.testing.assert_array_equal(c.torque, Z)
    q = np.array([0.5, -0.5])
    u = np.zeros(2)
    for _ in range(2000):
        u = c.update(q, Z, Z, Z, M, np.zeros((2, 2)), 1e-3)
    assert u.shape == (2,) and u.dtype == np.float64
    assert np.all(np.abs(u) <= c.gains.gamma1)
    assert c.mode == "running"
    np.testing.assert_array_equal(c.torque, u)
    sig = c.signals
    assert set(sig) == {
        "e1", "e1_dot", "e2", "tanh_e1", "tanh_e2", "h_inertial", "h_damping", "h_sign", "h_direct", "h", "s_dot", "u",
    }
    np.testing.assert_array_equal(sig["u"], u)
    np.testing.assert_allclose(sig["e1"], -q)
    np.testing.assert_allclose(c.w, u / c.gains.gamma1)
    np.testing.assert_allclose(np.tanh(c.v), c.w, atol=1e-12)
    np.testing.assert_allclose(np.tanh(c.ef), c.s, atol=1e-12)
    assert "Controller(law=\"derived\"" in repr(c)


def test_lists_and_integer_arrays_are_accepted() -> None:
    a, b = make(), make()
    ua = a.update([0.5, -0.5], [0, 0], [0, 0], [0, 0], M.tolist(), [[0, 0], [0, 0]], 1e-3)
    ub = b.update(np.array([0.5, -0.5]), Z, Z, Z, np.asfortranarray(M), np.zeros((2, 2)), 1e-3)
    np.testing.assert_array_equal(ua, ub)


def test_as_printed_law_differs() -> None:
    a, b = make("derived"), make("as_printed")
    q, qdot = np.array([0.3, -0.2]), np.array([0.1, 0.4])
    for _ in range(50):
        ua = a.update(q, qdot, Z, Z, M, np.zeros((2, 2)), 1e-3)
        ub = b.update(q, qdot, Z, Z, M, np.zeros((2, 2)), 1e-3)
    assert b.law == "as_printed"
    assert not np.array_equal(ua, ub)


def test_nan_faults_and_reset_recovers() -> None:
    c = make()
    c.update([0.1, 0.1], Z, Z, Z, M, np.zeros((2, 2)), 1e-3)
    w_before = c.w.copy()
    with pytest.raises(satrise.InputError, match=r"^qdot contains a non-finite value \(NaN or infinity\)$"):
        c.update([0.1, 0.1], [np.nan, 0.0], Z, Z, M, np.zeros((2, 2)), 1e-3)
    assert c.mode == "faulted"
    assert c.fault == "qdot contains a non-finite value (NaN or infinity)"
    np.testing.assert_array_equal(c.torque, Z)
    np.testing.assert_array_equal(c.w, w_before)
    with pytest.raises(satrise.FaultedError, match="controller is faulted; call reset()"):
        c.update([0.1, 0.1], Z, Z, Z, M, np.zeros((2, 2)), 1e-3)
    c.reset()
    assert c.mode == "idle" and c.fault is None
    np.testing.assert_array_equal(c.w, Z)
    c.update([0.1, 0.1], Z, Z, Z, M, np.zeros((2, 2)), 1e-3)
    assert c.mode == "running"


def test_check_m_false_skips_the_spd_test() -> None:
    c = make()
    not_spd = np.array([[1.0, 0.0], [0.0, -1.0]])
    u = c.update([0.1, 0.1], Z, Z, Z, not_spd, np.zeros((2, 2)), 1e-3, check_m=False)
    assert np.all(np.abs(u) <= c.gains.gamma1)
