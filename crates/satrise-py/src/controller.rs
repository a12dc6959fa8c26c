//! `Controller`: the saturated RISE controller stepped from NumPy arrays.

use nalgebra::{DMatrix, DVector};
use numpy::{
    PyArray1, PyArray2, PyArrayDescrMethods, PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods,
};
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
    /// The inputs of `update_into`, copied here from the caller's arrays (no allocation).
    scratch: Scratch,
}

/// Preallocated inputs of one update.
#[derive(Debug, Clone)]
struct Scratch {
    q: DVector<f64>,
    qdot: DVector<f64>,
    qd: DVector<f64>,
    qd_dot: DVector<f64>,
    m: DMatrix<f64>,
    m_dot: DMatrix<f64>,
}

impl Scratch {
    fn new(n: usize) -> Self {
        Self {
            q: DVector::zeros(n),
            qdot: DVector::zeros(n),
            qd: DVector::zeros(n),
            qd_dot: DVector::zeros(n),
            m: DMatrix::zeros(n, n),
            m_dot: DMatrix::zeros(n, n),
        }
    }
}

/// Copies `obj` into `dst` (length n): straight from a float64 array of shape (n,) without
/// allocating, through [`convert::vector`] (checks, conversion) for anything else.
fn fill_vector(
    py: Python<'_>,
    dst: &mut DVector<f64>,
    obj: &Bound<'_, PyAny>,
    name: &str,
) -> PyResult<()> {
    // Element by element: `get_owned` reads without NumPy's borrow tracking, which costs
    // more than the copy at these sizes.
    if let Ok(a) = obj.cast::<PyArray1<f64>>() {
        if a.len() == dst.len() {
            for (i, d) in dst.iter_mut().enumerate() {
                *d = a.get_owned([i]).unwrap_or(f64::NAN);
            }
            return Ok(());
        }
    }
    *dst = convert::vector(py, obj, name, dst.len(), false)?;
    Ok(())
}

/// [`fill_vector`] for an (n, n) matrix, in logical (row-major) order whatever the strides.
fn fill_matrix(
    py: Python<'_>,
    dst: &mut DMatrix<f64>,
    obj: &Bound<'_, PyAny>,
    name: &str,
) -> PyResult<()> {
    if let Ok(a) = obj.cast::<PyArray2<f64>>() {
        let n = dst.nrows();
        if a.shape() == [n, n] {
            for j in 0..n {
                for i in 0..n {
                    if let Some(d) = dst.get_mut((i, j)) {
                        *d = a.get_owned([i, j]).unwrap_or(f64::NAN);
                    }
                }
            }
            return Ok(());
        }
    }
    *dst = convert::matrix(py, obj, name, dst.nrows(), false)?;
    Ok(())
}

/// Checks `out` of `update_into`: a writeable, C-contiguous float64 array of shape (n,).
fn check_out(py: Python<'_>, out: &Bound<'_, PyAny>, n: usize) -> PyResult<()> {
    let Ok(arr) = out.cast::<PyUntypedArray>() else {
        return Err(pyo3::exceptions::PyTypeError::new_err(format!(
            "out must be a numpy.ndarray of float64 with shape ({n},), got {}",
            convert::type_name(out)
        )));
    };
    if !arr.dtype().is_equiv_to(&numpy::dtype::<f64>(py)) {
        return Err(errors::input(
            py,
            format!("out must have dtype float64, got {}", arr.dtype()),
        ));
    }
    if arr.shape() != [n] {
        return Err(errors::shape(
            py,
            format!(
                "out must have shape ({n},), got {}",
                convert::shape_text(arr.shape())
            ),
        ));
    }
    if !arr.is_c_contiguous() {
        return Err(errors::input(
            py,
            "out must be contiguous (a strided view cannot be written in place)",
        ));
    }
    Ok(())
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
            scratch: Scratch::new(gains.inner.dof()),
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

    /// `update` writing the torque into `out` instead of returning a new array: for loops
    /// where a call must cost as little as possible (no allocation for float64 inputs).
    ///
    /// `out` must be a writeable, C-contiguous float64 array of shape (n,): `TypeError` if it
    /// is not an ndarray, `InputError` for another dtype, a strided view or a read-only
    /// array, `ShapeError` for another shape, all naming `out` and raised before the state
    /// changes. The other arguments and errors are those of `update`; on any error `out` is
    /// left unchanged. Returns None.
    #[pyo3(signature = (out, q, qdot, qd, qd_dot, M, Mdot, dt, *, check_m=true))]
    #[allow(non_snake_case, clippy::too_many_arguments)]
    fn update_into(
        &mut self,
        py: Python<'_>,
        out: &Bound<'_, PyAny>,
        q: &Bound<'_, PyAny>,
        qdot: &Bound<'_, PyAny>,
        qd: &Bound<'_, PyAny>,
        qd_dot: &Bound<'_, PyAny>,
        M: &Bound<'_, PyAny>,
        Mdot: &Bound<'_, PyAny>,
        dt: &Bound<'_, PyAny>,
        check_m: bool,
    ) -> PyResult<()> {
        let n = self.inner.dof();
        check_out(py, out, n)?;
        let Ok(typed) = out.cast::<PyArray1<f64>>() else {
            return Err(errors::input(py, "out must have dtype float64"));
        };
        // Borrowed for writing before the update, so that a read-only `out` fails with the
        // state unchanged.
        let mut rw = typed
            .try_readwrite()
            .map_err(|e| errors::input(py, format!("out cannot be written: {e}")))?;
        let dt = convert::real(dt, "dt")?;
        let sc = &mut self.scratch;
        fill_vector(py, &mut sc.q, q, "q")?;
        fill_vector(py, &mut sc.qdot, qdot, "qdot")?;
        fill_vector(py, &mut sc.qd, qd, "qd")?;
        fill_vector(py, &mut sc.qd_dot, qd_dot, "qd_dot")?;
        fill_matrix(py, &mut sc.m, M, "M")?;
        fill_matrix(py, &mut sc.m_dot, Mdot, "Mdot")?;
        let sample = Sample {
            q: &sc.q,
            q_dot: &sc.qdot,
            qd: &sc.qd,
            qd_dot: &sc.qd_dot,
            m: &sc.m,
            m_dot: &sc.m_dot,
        };
        let result = if check_m {
            self.inner.update(&sample, dt)
        } else {
            self.inner.update_unchecked(&sample, dt)
        };
        let u = &result.map_err(|e| errors::core(py, e))?.u;
        let slice = rw
            .as_slice_mut()
            .map_err(|e| errors::input(py, format!("out cannot be written: {e}")))?;
        slice.iter_mut().zip(u.iter()).for_each(|(d, s)| *d = *s);
        Ok(())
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
