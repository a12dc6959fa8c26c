"""Gains, check_conditions and design_gains."""

from __future__ import annotations

import numpy as np
import pytest

import satrise


def test_gains_properties_and_repr() -> None:
    g = satrise.Gains(4.0, 1.0, 20.0, [30.0, 8.0], 20.0, 2.0)
    assert (g.alpha1, g.alpha2, g.alpha3, g.gamma2, g.beta) == (4.0, 1.0, 20.0, 20.0, 2.0)
    np.testing.assert_array_equal(g.gamma1, [30.0, 8.0])
    assert g.dof == 2
    assert not g.is_uniform
    assert repr(g) == "Gains(alpha1=4.0, alpha2=1.0, alpha3=20.0, gamma1=[30.0, 8.0], gamma2=20.0, beta=2.0)"


def test_uniform_gains_with_dof_and_equality() -> None:
    a = satrise.Gains(2.0, 1.0, 12.0, 20.0, 12.0, 2.0, dof=3)
    b = satrise.Gains(2.0, 1.0, 12.0, np.full(3, 20.0), 12.0, 2.0)
    assert a == b
    assert a.is_uniform and a.dof == 3


def test_check_conditions_report() -> None:
    g = satrise.Gains(2.0, 1.0, 12.0, 20.0, 12.0, 2.0, dof=2)
    r = satrise.check_conditions(g, m_lower=0.1, zeta_nd1=10.0, zeta_nd2=50.0, zeta=(2.0 / 20.0) ** 0.5)
    assert r.all_hold
    assert r.lambda_ > 0
    assert [c.name for c in r.checks] == ["alpha1", "alpha2", "alpha3", "gamma2", "beta"]
    assert r["beta"].holds and r["beta"].lhs == pytest.approx(40.0)
    assert r["alpha3"].margin == pytest.approx(r["alpha3"].lhs - r["alpha3"].rhs)
    assert r.gamma_a == pytest.approx(0.5 * 0.1 * 20.0) and r.gamma_b == pytest.approx(1.0)
    assert r.uniform_gamma1 and r.gamma1_min == r.gamma1_max == 20.0
    text = repr(r)
    assert text.startswith("ConditionReport(all_hold=True")
    assert "beta gamma1 > zeta_Nd1 + zeta_Nd2/alpha3 (26)" in text
    assert "holds" in repr(r["alpha1"])


def test_check_conditions_reports_a_violation() -> None:
    g = satrise.Gains(0.4, 1.0, 12.0, 20.0, 12.0, 2.0, dof=2)
    r = satrise.check_conditions(g, m_lower=0.1, zeta_nd1=10.0, zeta_nd2=50.0, zeta=0.3)
    assert not r.all_hold
    assert not r["alpha1"].holds
    assert "VIOLATED" in repr(r)


def test_design_gains_satisfies_conditions() -> None:
    d = satrise.design_gains([60.0, 15.0], m_lower=0.15, zeta_nd1=20.0, zeta_nd2=60.0)
    assert d.report.all_hold
    assert d.zeta == pytest.approx((2.0 / 60.0) ** 0.5)
    np.testing.assert_array_equal(d.gains.gamma1, [60.0, 15.0])
    again = satrise.check_conditions(d.gains, m_lower=0.15, zeta_nd1=20.0, zeta_nd2=60.0, zeta=d.zeta)
    assert again.all_hold
    assert repr(d).startswith("Design(gains=Gains(")


def test_design_gains_keeps_fixed_gains() -> None:
    d = satrise.design_gains([30.0, 8.0], m_lower=0.1, zeta_nd1=10.0, zeta_nd2=50.0, alpha1=5.0, beta=3.0)
    assert d.gains.alpha1 == 5.0 and d.gains.beta == 3.0


def test_design_gains_infeasible() -> None:
    with pytest.raises(satrise.GainError, match=r"no gains satisfy alpha3 > 1/2"):
        satrise.design_gains([30.0], m_lower=0.1, zeta_nd1=1.0, zeta_nd2=1.0, alpha3=0.4)


def test_per_joint_alpha3() -> None:
    g = satrise.Gains(0.8, 0.1, [20.0, 3.0], [30.0, 8.0], 15.0, 2.0)
    np.testing.assert_array_equal(g.alpha3, [20.0, 3.0])
    assert "alpha3=[20.0, 3.0]" in repr(g)
    # A sequence of equal values is the scalar gains.
    assert satrise.Gains(0.8, 0.1, [3.0, 3.0], [30.0, 8.0], 15.0, 2.0) == satrise.Gains(
        0.8, 0.1, 3.0, [30.0, 8.0], 15.0, 2.0
    )
    with pytest.raises(satrise.ShapeError, match="alpha3"):
        satrise.Gains(0.8, 0.1, [20.0, 3.0, 1.0], [30.0, 8.0], 15.0, 2.0)
    with pytest.raises(satrise.GainError, match="alpha3"):
        satrise.Gains(0.8, 0.1, [20.0, -3.0], [30.0, 8.0], 15.0, 2.0)
    with pytest.raises(satrise.GainError, match="alpha3"):
        satrise.Gains(0.8, 0.1, [20.0, float("nan")], [30.0, 8.0], 15.0, 2.0)
    # (25) per joint: the light joint's alpha3 is checked against its own gamma1.
    r = satrise.check_conditions(g, m_lower=0.1, zeta_nd1=1.0, zeta_nd2=1.0, zeta=0.2)
    assert r["alpha3"].lhs == 3.0
    assert r["alpha3"].rhs == pytest.approx(0.5 + 8.0**2 * 0.04 / 4)
    assert r["alpha3"].holds
    assert r.is_hurwitz


def test_designer_chooses_alpha3_per_joint() -> None:
    d = satrise.design_gains([30.0, 8.0], m_lower=0.1, zeta_nd1=1.0, zeta_nd2=1.0)
    a3 = d.gains.alpha3
    assert not isinstance(a3, float) and a3[0] > a3[1]
    assert d.report.all_hold


def test_per_joint_alpha3_runs_a_scenario() -> None:
    g = satrise.Gains(6.0, 1.0, [40.0, 10.0], [30.0, 8.0], 40.0, 26.0)
    res = satrise.simulate(gains=g, simulation__duration=0.2)
    assert res.metrics["bound_violations"] == 0
