"""The SDP certificate from Python: satrise.certificate, design_gains(max_decay=True), and V_c /
P_kappa in the monitor dict. The default wheel is built without the `sdp` feature: there the
functions raise CertificateError naming it; with it, they return the certificate."""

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
    # The default scenario's own gains (a1 + a2 + a3 = 47 > gamma1) have no certificate.
    assert len(mon["v_c"]) == 0
    if satrise.has_sdp():
        assert mon["certificate"] is not None and not mon["certificate"]["formed"]
    else:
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
