//! `Controller`: the saturated RISE controller stepped from NumPy arrays.

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use satrise_core::{DSatRise, Law, Mode, Sample};

use crate::convert;
use crate::errors;
use crate::gains::Gains;

/// The saturated RISE controller (eqs. 14-15), discretised on `w = Tanh(v)`, `s = Tanh(ef)`.
#[pyclass(module = "satrise._satrise", name = "Controller")]
#[derive(Debug, Clone)]
pub struct Controller {
    inner: DSatRise<f64>,
}

/// The law's Python name.
pub fn law_name(law: Law) -> &'static str {
    match law {
        Law::AsPrinted => "as_printed",
        Law::Derived => "derived",
    }
}

/// A law from its Python name.
///
/// # Errors
/// `InputError` for any other name.
pub fn parse_law(py: Python<'_>, law: &str) -> PyResult<Law> {
    match law {
        "derived" => Ok(Law::Derived),
        "as_printed" => Ok(Law::AsPrinted),
        other => Err(errors::input(
            py,
            format!("law must be \"derived\" or \"as_printed\", got {other:?}"),
        )),
    }
}

#[pymethods]
impl Controller {
    /// A controller in mode "idle" with `v(0) = ef(0) = 0`.
    /// `law` is "derived" (default) or "as_printed" (the paper's eq. (15) as printed).
    #[new]
    #[pyo3(signature = (gains, law="derived"))]
    fn py_new(py: Python<'_>, gains: &Gains, law: &str) -> PyResult<Self> {
        Ok(Self {
            inner: DSatRise::new(gains.inner.clone(), parse_law(py, law)?),
        })
    }

    /// One sampled update; returns the torque `u` (shape (n,)), `|u_i| <= gamma1_i` always.
    ///
    /// `q, qdot, qd, qd_dot` have shape (n,), `M, Mdot` shape (n, n), `dt > 0` (s).
    /// Raises `ShapeError` (before touching the state) for a wrong shape; `InputError` for
    /// NaN/inf, `dt <= 0` or an `M` that is not symmetric positive definite (the controller
    /// then latches "faulted" and outputs zero torque until `reset()`); `FaultedError` while
    /// faulted. With `check_m=False` the SPD test of `M` is skipped.
    #[pyo3(signature = (q, qdot, qd, qd_dot, M, Mdot, dt, *, check_m=true))]
    #[allow(non_snake_case, clippy::too_many_arguments)]
    fn update<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qdot: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qd_dot: &Bound<'py, PyAny>,
        M: &Bound<'py, PyAny>,
        Mdot: &Bound<'py, PyAny>,
        dt: &Bound<'py, PyAny>,
        check_m: bool,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let dt = convert::real(dt, "dt")?;
        let n = self.inner.dof();
        let q = convert::vector(py, q, "q", n, false)?;
        let qdot = convert::vector(py, qdot, "qdot", n, false)?;
        let qd = convert::vector(py, qd, "qd", n, false)?;
        let qd_dot = convert::vector(py, qd_dot, "qd_dot", n, false)?;
        let m = convert::matrix(py, M, "M", n, false)?;
        let m_dot = convert::matrix(py, Mdot, "Mdot", n, false)?;
        let sample = Sample {
            q: &q,
            q_dot: &qdot,
            qd: &qd,
            qd_dot: &qd_dot,
            m: &m,
            m_dot: &m_dot,
        };
        let out = if check_m {
            self.inner.update(&sample, dt)
        } else {
            self.inner.update_unchecked(&sample, dt)
        };
        match out {
            Ok(sig) => Ok(convert::to_array1(py, &sig.u)),
            Err(e) => Err(errors::core(py, e)),
        }
    }

    /// Back to mode "idle" with `v = ef = 0`, clearing any fault.
    fn reset(&mut self) {
        self.inner.reset();
    }

    /// "idle", "running" or "faulted".
    #[getter]
    fn mode(&self) -> &'static str {
        match self.inner.mode() {
            Mode::Idle => "idle",
            Mode::Running => "running",
            Mode::Faulted => "faulted",
        }
    }

    /// The message of the error that faulted the controller, or None.
    #[getter]
    fn fault(&self) -> Option<String> {
        self.inner.fault().map(errors::core_message)
    }

    /// The torque to apply now (zero when idle or faulted).
    #[getter]
    fn torque<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        convert::to_array1(py, self.inner.torque())
    }

    /// The signals of the last successful update, each of shape (n,): e1, e1_dot, e2,
    /// tanh_e1, tanh_e2, h_inertial, h_damping, h_sign, h_direct, h, s_dot, u.
    #[getter]
    fn signals<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = self.inner.signals();
        let d = PyDict::new(py);
        for (name, v) in [
            ("e1", &s.e1),
            ("e1_dot", &s.e1_dot),
            ("e2", &s.e2),
            ("tanh_e1", &s.tanh_e1),
            ("tanh_e2", &s.tanh_e2),
            ("h_inertial", &s.h_inertial),
            ("h_damping", &s.h_damping),
            ("h_sign", &s.h_sign),
            ("h_direct", &s.h_direct),
            ("h", &s.h),
            ("s_dot", &s.s_dot),
            ("u", &s.u),
        ] {
            d.set_item(name, convert::to_array1(py, v))?;
        }
        Ok(d)
    }

    /// The state `w = Tanh(v)`, shape (n,).
    #[getter]
    fn w<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        convert::to_array1(py, &self.inner.state().w)
    }

    /// The state `s = Tanh(ef)`, shape (n,).
    #[getter]
    fn s<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        convert::to_array1(py, &self.inner.state().s)
    }

    /// `v = atanh(w)`, shape (n,).
    #[getter]
    fn v<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        convert::to_array1(py, &self.inner.v())
    }

    /// `ef = atanh(s)`, shape (n,).
    #[getter]
    fn ef<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        convert::to_array1(py, &self.inner.ef())
    }

    /// The gains.
    #[getter]
    fn gains(&self) -> Gains {
        Gains {
            inner: self.inner.gains().clone(),
        }
    }

    /// "derived" or "as_printed".
    #[getter]
    fn law(&self) -> &'static str {
        law_name(self.inner.law())
    }

    /// Number of joints.
    #[getter]
    fn dof(&self) -> usize {
        self.inner.dof()
    }

    fn __repr__(&self) -> String {
        let g = self.gains();
        format!(
            "Controller(law={:?}, mode={:?}, gains={})",
            self.law(),
            self.mode(),
            g.__repr__()
        )
    }
}
