"""The SDP certificate from Python: satrise.certificate, satrise.certify(scenario),
design_gains(max_decay=True), and V_c / P_kappa in the monitor dict. scripts/test.sh builds the
extension with the `sdp` feature (MATURIN_PEP517_ARGS="--features sdp"), so the sdp cases run
there; a wheel built without it (plain `pip install ./crates/satrise-py`) runs the no-sdp case
instead, where the functions raise CertificateError naming the feature."""

from __future__ import annotations

import math

import numpy as np
import pytest

import satrise



def test_certificate_error_is_typed() -> None:
    assert issubclass(satrise.CertificateError, satrise.SatriseError)


@pytest.mark.skipif(satrise.has_sdp(), reason="extension built with sdp")
def test_without_sdp_the_error_names_the_feature() -> None:
    g = satrise.Gains(2.0, 1.0, 12.0, 20.0, 12.0, 2.0, dof=1)
    with pytest.raises(satrise.CertificateError, match="sdp"):
        satrise.certificate(g)
    with pytest.raises(satrise.CertificateError, match="sdp"):
        satrise.design_gains([30.0, 8.0], m_lower=0.1, zeta_nd1=1.0, zeta_nd2=1.0, max_decay=True)
    with pytest.raises(satrise.CertificateError, match="sdp"):
        satrise.certify()
    with pytest.raises(satrise.CertificateError, match="sdp"):
        satrise.design_gains([30.0, 8.0], m_lower=0.1, zeta_nd1=1.0, zeta_nd2=1.0, certified=True)
    # Bad gains are still a GainError first.
    with pytest.raises(satrise.GainError):
        satrise.design_gains([30.0, -8.0], m_lower=0.1, zeta_nd1=1.0, zeta_nd2=1.0, max_decay=True)


@pytest.mark.skipif(not satrise.has_sdp(), reason="extension built without sdp")
def test_certificate_per_joint_with_sdp() -> None:
    g = satrise.Gains(0.8, 0.1, [20.0, 3.0], [30.0, 8.0], 15.0, 2.0)
    certs = satrise.certificate(g, inertia=[2.0, 0.5])
    assert len(certs) == 2
    for c, m in zip(certs, [2.0, 0.5]):
        assert c["x"].shape == (4, 4)
        assert c["sigma"] > 0.1 and c["sigma"] <= c["sigma_unstructured"]
        assert c["rise_structure"] and c["x_e1_r_zero"] and c["x_s_r_zero"] and c["x_e2_r_nonnegative"]
        assert c["kappa"] == pytest.approx(2.0 * c["x"][3, 3] / m)
        assert c["level"] > 0
    # The light joint with a shared alpha3 admissible for the heavy one has none.
    with pytest.raises(satrise.CertificateError, match="joint 1"):
        satrise.certificate(satrise.Gains(0.8, 0.1, 15.7, [30.0, 8.0], 15.0, 2.0))
    with pytest.raises(satrise.ShapeError, match="inertia"):
        satrise.certificate(g, inertia=[1.0, 2.0, 3.0])
    with pytest.raises(satrise.InputError, match="inertia"):
        satrise.certificate(g, inertia=-1.0)
    d = satrise.design_gains([30.0, 8.0], m_lower=0.1, zeta_nd1=5.0, zeta_nd2=20.0, max_decay=True)
    assert d.report.all_hold and d.report.is_hurwitz
    assert all(c["sigma"] > 0 for c in satrise.certificate(d.gains))


def test_monitor_dict_has_the_certificate_keys() -> None:
    r = satrise.simulate(**{"simulation.duration": 0.2})
    mon = r.monitor
    assert mon is not None
    for key in ("v_c", "p_kappa", "certificate"):
        assert key in mon
    # The default scenario's own gains (a1 + a2 + a3 = 47 > gamma1) have no certificate on
    # either joint, so there is no V_c and no verdict (with sdp: none found; without: none
    # computed).
    assert len(mon["v_c"]) == 0
    assert mon["certificate"] is None


@pytest.mark.skipif(not satrise.has_sdp(), reason="extension built without sdp")
def test_light_joint_run_has_v_c() -> None:
    import pathlib

    path = pathlib.Path(__file__).parents[2] / "satrise-sim" / "scenarios" / "lyapunov_light_joint.toml"
    r = satrise.simulate(str(path), **{"simulation.duration": 0.5})
    mon = r.monitor
    assert mon is not None
    cert = mon["certificate"]
    assert cert["formed"] and cert["v_non_increasing"] and cert["p_kappa_nonnegative"]
    assert len(mon["v_c"]) == len(mon["t"])
    assert np.all(np.isfinite(mon["v_c"]))
    assert not math.isnan(cert["level"])


SCENARIOS = __import__("pathlib").Path(__file__).parents[2] / "satrise-sim" / "scenarios"


@pytest.mark.skipif(not satrise.has_sdp(), reason="extension built without sdp")
def test_certify_the_default_scenario_and_designed_gains() -> None:
    # The default scenario's own gains: joint 1 fails the Hurwitz test, and neither joint has
    # a certificate (a1 + a2 + a3 = 47 > gamma1); the reasons say so.
    r = satrise.certify()
    assert not r["certified"] and len(r["joints"]) == 2
    j0, j1 = r["joints"]
    assert j0["hurwitz"] and j0["hurwitz_margin"] > 0
    assert not j1["hurwitz"] and j1["hurwitz_margin"] < 0
    assert j0["certificate"] is None and "no RISE-type certificate" in j0["reason"]
    assert j1["certificate"] is None and "not Hurwitz" in j1["reason"]
    assert 0 < r["m_lower"] <= min(j["inertia"][0] for j in r["joints"])
    assert max(j["inertia"][1] for j in r["joints"]) <= r["m_upper"]
    # The designer's certified gains for the same torque limits (what satrise gains returns)
    # have a certificate on both joints of the same scenario; its uncertified ones do not.
    plain = satrise.design_gains([30.0, 8.0], m_lower=0.1, zeta_nd1=5.0, zeta_nd2=20.0)
    with pytest.raises(satrise.CertificateError, match="joint 1"):
        satrise.certificate(plain.gains)
    d = satrise.design_gains([30.0, 8.0], m_lower=0.1, zeta_nd1=5.0, zeta_nd2=20.0, certified=True)
    g = d.gains
    over = {
        "controller.alpha1": g.alpha1,
        "controller.alpha2": g.alpha2,
        "controller.alpha3": [float(x) for x in g.alpha3],
        "controller.gamma2": g.gamma2,
        "controller.beta": g.beta,
    }
    r = satrise.certify(**over)
    assert r["certified"]
    for j, m in zip(r["joints"], satrise.certificate(g)):
        c = j["certificate"]
        assert j["hurwitz"] and j["reason"] is None
        assert c["x"].shape == (4, 4) and np.array_equal(c["x"], m["x"])
        assert 0 < c["sigma"] <= c["sigma_unstructured"] and c["level"] > 0
        lo, hi = j["inertia"]
        assert 0 < lo <= hi
        assert c["kappa"][0] == pytest.approx(2 * c["x"][3, 3] / hi)
        assert c["kappa"][1] == pytest.approx(2 * c["x"][3, 3] / lo)


@pytest.mark.skipif(not satrise.has_sdp(), reason="extension built without sdp")
def test_certify_a_file_and_its_errors() -> None:
    r = satrise.certify(str(SCENARIOS / "lyapunov_light_joint.toml"))
    assert r["certified"] and len(r["joints"]) == 1
    # One joint of constant inertia: the range is one value.
    lo, hi = r["joints"][0]["inertia"]
    assert lo == pytest.approx(hi) and r["m_lower"] == pytest.approx(lo)
    with pytest.raises(satrise.ScenarioError, match="saturated RISE"):
        satrise.certify(str(SCENARIOS / "tac2014_authors.toml"))
    with pytest.raises(satrise.ScenarioError, match="controller.bogus|bogus"):
        satrise.certify(**{"controller.bogus": 1.0})
    with pytest.raises(satrise.InputError, match="scenario"):
        satrise.certify(3)  # type: ignore[arg-type]


@pytest.mark.skipif(not satrise.has_sdp(), reason="extension built without sdp")
def test_certified_design_says_why_none_exists() -> None:
    # A 1 N m joint beside a 60 N m one: Hurwitz gains exist, certified ones do not.
    d = satrise.design_gains([60.0, 1.0], m_lower=0.15, zeta_nd1=20.0, zeta_nd2=60.0)
    assert d.report.is_hurwitz
    with pytest.raises(satrise.CertificateError, match="no certificate on joint 1"):
        satrise.design_gains([60.0, 1.0], m_lower=0.15, zeta_nd1=20.0, zeta_nd2=60.0, certified=True)
