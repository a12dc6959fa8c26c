//! The SDP certificate from Python (`satrise_sim::certificate`, feature `sdp` of this crate):
//! `certificate(gains, inertia=None)` and the designer mode `design_gains(...,
//! max_decay=True)` (in [`crate::gains`]). Built without the feature, both raise
//! `CertificateError` naming it.

use pyo3::prelude::*;
use pyo3::types::PyList;

use crate::errors::{self, Kind};
use crate::gains::Gains;

/// The message of every certificate function in an extension built without `sdp`.
pub const NO_SDP: &str = "the certificate needs satrise's `sdp` feature (Clarabel with the \
    system OpenBLAS): rebuild the extension with MATURIN_PEP517_ARGS=\"--features sdp\" pip \
    install ./crates/satrise-py (system packages: scripts/sdp-deps.sh)";

/// Each joint's Lyapunov certificate `V_c = z'Xz + kappa P` of its linearisation in
/// `z = (e1, e2, s, r)` (one joint with that joint's gamma1 and alpha3).
///
/// Parameters
/// ----------
/// gains : Gains
///     The controller's gains.
/// inertia : float or sequence of float, optional
///     Each joint's inertia m_i (kg m^2; one number for all): gives `kappa = 2 X[r,r] / m_i`.
///
/// Returns
/// -------
/// list of dict
///     One per joint: ``x`` (4x4 array), ``sigma`` (the certified decay rate, 1/s),
///     ``sigma_unstructured`` (``-max Re eig A``), the structure flags ``x_e1_r_zero``,
///     ``x_s_r_zero``, ``x_e2_r_nonnegative`` and ``rise_structure``, ``level`` (c*, the
///     certified sublevel of the scalar loop, at most the level inside ``|s| <= 1``) and
///     ``kappa`` (None without ``inertia``).
///
/// Raises
/// ------
/// CertificateError
///     A joint without a certificate (the message names it and why), or an extension built
///     without the ``sdp`` feature.
/// InputError, ShapeError
///     A bad ``inertia``.
#[pyfunction]
#[pyo3(signature = (gains, *, inertia=None))]
#[allow(clippy::missing_errors_doc)] // numpydoc: the Raises section
pub fn certificate<'py>(
    py: Python<'py>,
    gains: &Gains,
    inertia: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyList>> {
    let n = gains.inner.dof();
    let inertia = match inertia {
        None => None,
        Some(obj) => {
            let v = if obj.extract::<f64>().is_ok() {
                nalgebra::DVector::from_element(n, crate::convert::real(obj, "inertia")?)
            } else {
                crate::convert::vector(py, obj, "inertia", n, true)?
            };
            if v.iter().any(|&m| m <= 0.0) {
                return Err(errors::input(py, "inertia must be > 0"));
            }
            Some(v)
        }
    };
    joints(py, gains, inertia.as_ref())
}

#[cfg(feature = "sdp")]
fn joints<'py>(
    py: Python<'py>,
    gains: &Gains,
    inertia: Option<&nalgebra::DVector<f64>>,
) -> PyResult<Bound<'py, PyList>> {
    use pyo3::types::PyDict;
    use satrise_sim::certificate::{certify_gains, has_rise_structure};
    use satrise_sim::sublevel::{JointGains, certified_level};
    let g = &gains.inner;
    let out = PyList::empty(py);
    for (i, c) in certify_gains(g).into_iter().enumerate() {
        let c = c.map_err(|e| errors::new_err(py, Kind::Certificate, format!("joint {i}: {e}")))?;
        let joint = JointGains {
            alpha1: g.alpha1(),
            alpha2: g.alpha2(),
            alpha3: g.alpha3().get(i).copied().unwrap_or(f64::NAN),
            gamma1: g.gamma1().get(i).copied().unwrap_or(f64::NAN),
            gamma2: g.gamma2().get(i).copied().unwrap_or(f64::NAN),
        };
        let d = PyDict::new(py);
        let x = nalgebra::DMatrix::from_iterator(4, 4, c.x.iter().copied());
        d.set_item("x", crate::convert::to_array2(py, &x))?;
        d.set_item("sigma", c.sigma)?;
        d.set_item("sigma_unstructured", c.sigma_unstructured)?;
        d.set_item("x_e1_r_zero", c.x.m14 == 0.0 && c.x.m41 == 0.0)?;
        d.set_item("x_s_r_zero", c.x.m34 == 0.0 && c.x.m43 == 0.0)?;
        d.set_item("x_e2_r_nonnegative", c.x.m24 >= 0.0)?;
        d.set_item("rise_structure", has_rise_structure(&c.x))?;
        d.set_item("level", certified_level(&c.x, &joint))?;
        d.set_item("kappa", inertia.and_then(|m| m.get(i)).map(|&m| c.kappa(m)))?;
        out.append(d)?;
    }
    Ok(out)
}

#[cfg(not(feature = "sdp"))]
fn joints<'py>(
    py: Python<'py>,
    _: &Gains,
    _: Option<&nalgebra::DVector<f64>>,
) -> PyResult<Bound<'py, PyList>> {
    Err(errors::new_err(py, Kind::Certificate, NO_SDP))
}

/// Whether the extension was built with the `sdp` feature (the certificate functions work).
///
/// Returns
/// -------
/// bool
///     True when `certificate` and `design_gains(..., max_decay=True)` are available.
#[pyfunction]
pub fn has_sdp() -> bool {
    cfg!(feature = "sdp")
}

/// The saturated RISE gains of a scenario and the extreme inertias of its plant, as `certify`
/// reads them; `ScenarioError` for a scenario without such a controller or whose `M(q)`
/// cannot be sampled.
fn scenario_gains(
    py: Python<'_>,
    scenario: Option<&Bound<'_, PyAny>>,
    overrides: Option<&Bound<'_, pyo3::types::PyDict>>,
) -> PyResult<(
    satrise_core::Gains<f64, nalgebra::Dyn>,
    satrise_sim::inertia_range::InertiaRange,
)> {
    let mut src = crate::scenario::source(py, scenario)?;
    src.apply(py, overrides)?;
    let built = src.build(py)?;
    let Some(c) = built.controller.satrise() else {
        return Err(errors::new_err(
            py,
            Kind::Scenario,
            "controller: certify needs the saturated RISE controller (controller.kind = \
             \"satrise\" with law \"derived\" or \"as_printed\")",
        ));
    };
    let gains = c.gains().clone();
    let range =
        satrise_sim::inertia_range::scenario_inertia_range(&built, 2000, 1).ok_or_else(|| {
            errors::new_err(
                py,
                Kind::Scenario,
                "cannot sample M(q) over the scenario's region (q0 +- 1 rad and the trajectory): \
                 not finite or not positive definite there",
            )
        })?;
    Ok((gains, range))
}

/// Per joint of a scenario's saturated RISE controller: the Routh-Hurwitz test of its
/// linearisation and its Lyapunov certificate `V_c = z'Xz + kappa P` (docs/lyapunov.md), at
/// the scenario's extreme inertias.
///
/// The linearisation of each joint (the ``beta sgn(e2)`` term dropped) and its certificate
/// ``X`` do not depend on the inertia; ``kappa = 2 X[r,r] / m`` does, and is given at the
/// smallest and largest ``M(q)_ii`` sampled over the region ``q0 +- 1`` rad and the desired
/// trajectory ``+- 0.1`` rad (2,000 seeded samples, as ``satrise gains --scenario`` samples
/// ``m_lower``). For several joints or a configuration-dependent ``M`` the per-joint verdict is
/// an indication, not a proof.
///
/// Parameters
/// ----------
/// scenario : str, os.PathLike, dict or None
///     A scenario file or dict (None: the default scenario), as in :func:`simulate`.
/// **overrides
///     Dotted scenario keys, e.g. ``**{"controller.alpha3": [20.0, 2.0]}``.
///
/// Returns
/// -------
/// dict
///     ``certified`` (every joint Hurwitz and with a certificate), ``m_lower`` and ``m_upper``
///     (the extreme eigenvalues of ``M(q)`` sampled) and ``joints``, one dict per joint:
///     ``joint``, ``gamma1``, ``alpha3``, ``hurwitz`` (bool), ``hurwitz_margin`` (the smallest
///     ``lhs / rhs - 1`` of the two inequalities, > 0 when it passes), ``inertia`` ((smallest,
///     largest) ``M(q)_ii``), ``certificate`` (None, or a dict with ``x`` (4x4 array), ``sigma``
///     (the certified decay rate, 1/s), ``sigma_unstructured``, ``level`` (c*) and ``kappa``
///     ((at the largest, at the smallest) ``M(q)_ii``)) and ``reason`` (why there is no
///     certificate, or None).
///
/// Raises
/// ------
/// ScenarioError
///     A scenario that cannot be built, a controller that is not saturated RISE, or an
///     ``M(q)`` that cannot be sampled (the message names the key).
/// InputError
///     A scenario of another type.
/// CertificateError
///     An extension built without the ``sdp`` feature.
///
/// Examples
/// --------
/// >>> r = satrise.certify()
/// >>> [j.get("hurwitz") for j in r.get("joints")]
/// [True, False]
#[pyfunction]
#[pyo3(signature = (scenario=None, **overrides))]
#[allow(clippy::missing_errors_doc)] // numpydoc: the Raises section
pub fn certify<'py>(
    py: Python<'py>,
    scenario: Option<&Bound<'py, PyAny>>,
    overrides: Option<&Bound<'py, pyo3::types::PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    let (gains, range) = scenario_gains(py, scenario, overrides)?;
    certify_joints(py, &gains, &range)
}

#[cfg(feature = "sdp")]
fn certify_joints<'py>(
    py: Python<'py>,
    g: &satrise_core::Gains<f64, nalgebra::Dyn>,
    range: &satrise_sim::inertia_range::InertiaRange,
) -> PyResult<Bound<'py, PyAny>> {
    use pyo3::types::PyDict;
    use satrise_core::hurwitz_check;
    use satrise_sim::certificate::certify as certify_joint;
    use satrise_sim::sublevel::{JointGains, certified_level};
    let joints = PyList::empty(py);
    let mut all = true;
    for (i, ((&g1, &a3), &g2)) in g
        .gamma1()
        .iter()
        .zip(g.alpha3().iter())
        .zip(g.gamma2().iter())
        .enumerate()
    {
        let h = hurwitz_check(i, g.alpha1(), g.alpha2(), a3, g1, g2);
        let m = (
            range.diag_min.get(i).copied().unwrap_or(f64::NAN),
            range.diag_max.get(i).copied().unwrap_or(f64::NAN),
        );
        let d = PyDict::new(py);
        d.set_item("joint", i)?;
        d.set_item("gamma1", g1)?;
        d.set_item("alpha3", a3)?;
        d.set_item("gamma2", g2)?;
        d.set_item("hurwitz", h.holds())?;
        d.set_item("hurwitz_margin", h.relative_margin())?;
        d.set_item("inertia", m)?;
        match certify_joint(g.alpha1(), g.alpha2(), a3, g1, g2) {
            Ok(c) => {
                let joint = JointGains {
                    alpha1: g.alpha1(),
                    alpha2: g.alpha2(),
                    alpha3: a3,
                    gamma1: g1,
                    gamma2: g2,
                };
                let cd = PyDict::new(py);
                let x = nalgebra::DMatrix::from_iterator(4, 4, c.x.iter().copied());
                cd.set_item("x", crate::convert::to_array2(py, &x))?;
                cd.set_item("sigma", c.sigma)?;
                cd.set_item("sigma_unstructured", c.sigma_unstructured)?;
                cd.set_item("level", certified_level(&c.x, &joint))?;
                cd.set_item("kappa", (c.kappa(m.1), c.kappa(m.0)))?;
                d.set_item("certificate", cd)?;
                d.set_item("reason", py.None())?;
                all &= h.holds();
            }
            Err(e) => {
                d.set_item("certificate", py.None())?;
                d.set_item("reason", e.to_string())?;
                all = false;
            }
        }
        joints.append(d)?;
    }
    let out = PyDict::new(py);
    out.set_item("certified", all)?;
    out.set_item("m_lower", range.eig_min)?;
    out.set_item("m_upper", range.eig_max)?;
    out.set_item("joints", joints)?;
    Ok(out.into_any())
}

#[cfg(not(feature = "sdp"))]
fn certify_joints<'py>(
    py: Python<'py>,
    _: &satrise_core::Gains<f64, nalgebra::Dyn>,
    _: &satrise_sim::inertia_range::InertiaRange,
) -> PyResult<Bound<'py, PyAny>> {
    Err(errors::new_err(py, Kind::Certificate, NO_SDP))
}
