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
#[pyfunction]
pub fn has_sdp() -> bool {
    cfg!(feature = "sdp")
}
