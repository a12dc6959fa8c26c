"""Gains(gamma2=scalar|sequence): G2 = diag(gamma2_i) in (9), M G2 e2 in h (docs/reproduction.md)."""

import numpy as np
import pytest

import satrise


def test_per_joint_gamma2() -> None:
    g = satrise.Gains(0.8, 0.1, 60.0, [30.0, 8.0], [15.0, 5.0], 2.0)
    np.testing.assert_array_equal(g.gamma2, [15.0, 5.0])
    assert "gamma2=[15.0, 5.0]" in repr(g)
    # A sequence of equal values is the scalar gains, and a scalar stays a float.
    one = satrise.Gains(0.8, 0.1, 60.0, [30.0, 8.0], 15.0, 2.0)
    assert satrise.Gains(0.8, 0.1, 60.0, [30.0, 8.0], [15.0, 15.0], 2.0) == one
    assert one.gamma2 == 15.0 and isinstance(one.gamma2, float)
    assert satrise.Gains(0.8, 0.1, 60.0, 30.0, np.array([15.0, 5.0]), 2.0, dof=2).gamma2[1] == 5.0
    with pytest.raises(satrise.ShapeError, match="gamma2"):
        satrise.Gains(0.8, 0.1, 60.0, [30.0, 8.0], [15.0, 5.0, 1.0], 2.0)
    with pytest.raises(satrise.GainError, match="gamma2"):
        satrise.Gains(0.8, 0.1, 60.0, [30.0, 8.0], [15.0, 0.0], 2.0)
    with pytest.raises(satrise.GainError, match="gamma2"):
        satrise.Gains(0.8, 0.1, 60.0, [30.0, 8.0], [15.0, float("inf")], 2.0)
    # (25) per joint, gamma2_i > 1/zeta^2: the smallest gamma2 is checked (1/0.5^2 = 4).
    r = satrise.check_conditions(g, m_lower=0.1, zeta_nd1=1.0, zeta_nd2=4.0, zeta=0.5)
    assert (r["gamma2"].lhs, r["gamma2"].rhs) == (5.0, 4.0)
    assert r["gamma2"].holds
    low = satrise.Gains(0.8, 0.1, 60.0, [30.0, 8.0], [15.0, 3.0], 2.0)
    assert not satrise.check_conditions(low, m_lower=0.1, zeta_nd1=1.0, zeta_nd2=4.0, zeta=0.5)["gamma2"].holds


def test_per_joint_gamma2_runs_a_scenario() -> None:
    each = satrise.Gains(6.0, 1.0, 40.0, [30.0, 8.0], [40.0, 20.0], 26.0)
    res = satrise.simulate(gains=each, simulation__duration=0.2)
    assert res.metrics["bound_violations"] == 0
    # The broadcast list runs exactly the scalar gains; a per-joint one differs.
    one = satrise.simulate(gains=satrise.Gains(6.0, 1.0, 40.0, [30.0, 8.0], 40.0, 26.0), simulation__duration=0.2)
    same = satrise.simulate(
        gains=satrise.Gains(6.0, 1.0, 40.0, [30.0, 8.0], [40.0, 40.0], 26.0), simulation__duration=0.2
    )
    np.testing.assert_array_equal(one.u, same.u)
    assert not np.array_equal(one.u, res.u)
