"""The Routh-Hurwitz test of the linearisation beside (25)-(26), and the designer that uses it."""

from __future__ import annotations

import numpy as np
import pytest

import satrise


def _linearisation(a1: float, a2: float, a3: float, g1: float, g2: float) -> np.ndarray:
    c4 = a1 + a2 + a3
    return np.array(
        [
            [-a1, 1.0, -1.0, 0.0],
            [0.0, -(a2 + a3), 0.0, 1.0],
            [1.0, -g1, -g2, 0.0],
            [a1**3 - 2 * a1 - g2, 1 - a1**2 - c4 * (a2 + a3), a1**2 - 1 + a1 * g2 + g2**2, c4 - g1],
        ]
    )


def test_the_example_of_issue_14_satisfies_25_26_and_is_flagged() -> None:
    g = satrise.Gains(3.0, 0.1, 1.0, [1.0], 1.0, 0.3)
    r = satrise.check_conditions(g, m_lower=1.0, zeta_nd1=0.052, zeta_nd2=0.141, zeta=1.5**0.5)
    assert r.all_hold
    assert not r.is_hurwitz and not r.all_hold_and_hurwitz
    assert [c.name for c in r.hurwitz] == ["hurwitz_gamma1", "hurwitz_routh"]
    assert not r["hurwitz_gamma1"].holds
    assert r.hurwitz_joint == 0
    assert r.hurwitz_coefficients == pytest.approx((2.0, 5.1, 20.4, 20.4))
    assert "is_hurwitz=False" in repr(r)
    assert np.linalg.eigvals(_linearisation(3.0, 0.1, 1.0, 1.0, 1.0)).real.max() > 0.7


def test_the_test_agrees_with_numpy_eigenvalues() -> None:
    rng = np.random.default_rng(14)
    for _ in range(300):
        a1 = 0.5 + 10 ** rng.uniform(-2, 1.5)
        a2 = 10 ** rng.uniform(-2, 1.5)
        g1 = 10 ** rng.uniform(-1, 2.5)
        z2 = 2 / g1 * 10 ** rng.uniform(-1, 1)
        a3 = (0.5 + g1**2 * z2 / 4) * (1 + 10 ** rng.uniform(-2, 0.5))
        g2 = (1 + 10 ** rng.uniform(-2, 0.5)) / z2
        ev = np.linalg.eigvals(_linearisation(a1, a2, a3, g1, g2))
        if abs(ev.real.max()) < 1e-6 * abs(ev).max():
            continue
        g = satrise.Gains(a1, a2, a3, [g1], g2, 1.0)
        r = satrise.check_conditions(g, m_lower=1.0, zeta_nd1=0.0, zeta_nd2=0.0, zeta=z2**0.5)
        assert r.is_hurwitz == (ev.real.max() < 0), (a1, a2, a3, g1, g2)


def test_the_designer_returns_hurwitz_gains_or_says_why() -> None:
    d = satrise.design_gains([60.0, 1.0], m_lower=0.15, zeta_nd1=20.0, zeta_nd2=60.0)
    assert d.report.all_hold_and_hurwitz
    assert d.gains.alpha1 < 1.0
    with pytest.raises(satrise.GainError, match="joint 1"):
        satrise.design_gains([60.0, 0.4], m_lower=0.15, zeta_nd1=20.0, zeta_nd2=60.0)
    with pytest.raises(satrise.GainError, match="alpha2 or alpha3 free"):
        satrise.design_gains(1.0, m_lower=1.0, zeta_nd1=0.05, zeta_nd2=0.1, alpha2=0.1, alpha3=1.5)
