//! `Controller`: the saturated RISE controller stepped from NumPy arrays.

use nalgebra::allocator::Allocator;
use nalgebra::{Const, DefaultAllocator, Dim, Dyn, OMatrix, OVector};
use numpy::{
    PyArray1, PyArray2, PyArrayDescrMethods, PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use satrise_core::{Error, GainError, Gains as CoreGains, Law, Mode, Sample, SatRise, Signals};

use crate::convert;
use crate::errors;
use crate::gains::Gains;

/// The saturated RISE controller (eqs. 14-15), discretised on `w = Tanh(v)`, `s = Tanh(ef)`.
///
/// Parameters
/// ----------
/// gains : Gains
///     The controller gains.
/// law : {"derived", "as_printed"}, default "derived"
///     The update law: "as_printed" is the paper's eq. (15) as printed.
///
/// Raises
/// ------
/// InputError
///     An unknown `law`.
#[pyclass(module = "satrise._satrise", name = "Controller")]
#[derive(Debug, Clone)]
pub struct Controller {
    inner: Inner,
    /// The gains as given (runtime-sized, whatever the controller's storage).
    gains: CoreGains<f64, Dyn>,
}

/// The controller and its input buffers at dimension `D`: `Const<N>` for n = 1..=7 (stack
/// vectors, loops of known length, as the simulator and the C ABI run it), `Dyn` above.
#[derive(Debug, Clone)]
struct Ctl<D: Dim>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    c: SatRise<f64, D>,
    q: OVector<f64, D>,
    qdot: OVector<f64, D>,
    qd: OVector<f64, D>,
    qd_dot: OVector<f64, D>,
    m: OMatrix<f64, D, D>,
    m_dot: OMatrix<f64, D, D>,
}

/// The update's inputs as slices to fill: four vectors, then `M` and `Mdot` column-major.
struct Buffers<'a> {
    vectors: [(&'a mut [f64], &'static str); 4],
    matrices: [(&'a mut [f64], &'static str); 2],
}

impl<D: Dim> Ctl<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    fn new(gains: &CoreGains<f64, Dyn>, law: Law, d: D) -> Result<Self, GainError> {
        let vector = |v: &OVector<f64, Dyn>| {
            OVector::<f64, D>::from_iterator_generic(d, nalgebra::U1, v.iter().copied())
        };
        let g = CoreGains::new(
            gains.alpha1(),
            gains.alpha2(),
            gains.alpha3_min(),
            vector(gains.gamma1()),
            gains.gamma2_min(),
            gains.beta(),
        )?
        .with_alpha3(vector(gains.alpha3()))?
        .with_gamma2(vector(gains.gamma2()))?;
        let zero = OVector::<f64, D>::zeros_generic(d, nalgebra::U1);
        let zeros = OMatrix::<f64, D, D>::zeros_generic(d, d);
        Ok(Self {
            c: SatRise::new(g, law),
            q: zero.clone(),
            qdot: zero.clone(),
            qd: zero.clone(),
            qd_dot: zero,
            m: zeros.clone(),
            m_dot: zeros,
        })
    }

    fn buffers(&mut self) -> Buffers<'_> {
        Buffers {
            vectors: [
                (self.q.as_mut_slice(), "q"),
                (self.qdot.as_mut_slice(), "qdot"),
                (self.qd.as_mut_slice(), "qd"),
                (self.qd_dot.as_mut_slice(), "qd_dot"),
            ],
            matrices: [
                (self.m.as_mut_slice(), "M"),
                (self.m_dot.as_mut_slice(), "Mdot"),
            ],
        }
    }

    /// One update on the buffers; the torque.
    fn step(&mut self, dt: f64, check_m: bool) -> Result<&[f64], Error> {
        let sample = Sample {
            q: &self.q,
            q_dot: &self.qdot,
            qd: &self.qd,
            qd_dot: &self.qd_dot,
            m: &self.m,
            m_dot: &self.m_dot,
        };
        let sig = if check_m {
            self.c.update(&sample, dt)?
        } else {
            self.c.update_unchecked(&sample, dt)?
        };
        Ok(sig.u.as_slice())
    }

    fn signals(&self) -> [(&'static str, &[f64]); 12] {
        let s: &Signals<f64, D> = self.c.signals();
        [
            ("e1", s.e1.as_slice()),
            ("e1_dot", s.e1_dot.as_slice()),
            ("e2", s.e2.as_slice()),
            ("tanh_e1", s.tanh_e1.as_slice()),
            ("tanh_e2", s.tanh_e2.as_slice()),
            ("h_inertial", s.h_inertial.as_slice()),
            ("h_damping", s.h_damping.as_slice()),
            ("h_sign", s.h_sign.as_slice()),
            ("h_direct", s.h_direct.as_slice()),
            ("h", s.h.as_slice()),
            ("s_dot", s.s_dot.as_slice()),
            ("u", s.u.as_slice()),
        ]
    }
}

/// A controller of one of the sizes.
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)]
enum Inner {
    N1(Ctl<Const<1>>),
    N2(Ctl<Const<2>>),
    N3(Ctl<Const<3>>),
    N4(Ctl<Const<4>>),
    N5(Ctl<Const<5>>),
    N6(Ctl<Const<6>>),
    N7(Ctl<Const<7>>),
    Dyn(Ctl<Dyn>),
}

/// Runs `$body` with `$c` bound to the `Ctl` inside `$inner`.
macro_rules! dispatch {
    ($inner:expr, $c:ident => $body:expr) => {
        match $inner {
            Inner::N1($c) => $body,
            Inner::N2($c) => $body,
            Inner::N3($c) => $body,
            Inner::N4($c) => $body,
            Inner::N5($c) => $body,
            Inner::N6($c) => $body,
            Inner::N7($c) => $body,
            Inner::Dyn($c) => $body,
        }
    };
}

impl Inner {
    fn new(gains: &CoreGains<f64, Dyn>, law: Law) -> Result<Self, GainError> {
        Ok(match gains.dof() {
            1 => Self::N1(Ctl::new(gains, law, Const::<1>)?),
            2 => Self::N2(Ctl::new(gains, law, Const::<2>)?),
            3 => Self::N3(Ctl::new(gains, law, Const::<3>)?),
            4 => Self::N4(Ctl::new(gains, law, Const::<4>)?),
            5 => Self::N5(Ctl::new(gains, law, Const::<5>)?),
            6 => Self::N6(Ctl::new(gains, law, Const::<6>)?),
            7 => Self::N7(Ctl::new(gains, law, Const::<7>)?),
            n => Self::Dyn(Ctl::new(gains, law, Dyn(n))?),
        })
    }
}

/// Copies `obj` into `dst` (length n): straight from a float64 array of shape (n,) without
/// allocating, through [`convert::vector`] (checks, conversion) for anything else.
fn fill_vector(
    py: Python<'_>,
    dst: &mut [f64],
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
    let v = convert::vector(py, obj, name, dst.len(), false)?;
    dst.iter_mut().zip(v.iter()).for_each(|(d, s)| *d = *s);
    Ok(())
}

/// [`fill_vector`] for an (n, n) matrix into `dst` column-major, reading the array in its
/// logical (row-major) order whatever its strides.
fn fill_matrix(
    py: Python<'_>,
    dst: &mut [f64],
    n: usize,
    obj: &Bound<'_, PyAny>,
    name: &str,
) -> PyResult<()> {
    if let Ok(a) = obj.cast::<PyArray2<f64>>() {
        if a.shape() == [n, n] {
            for (k, d) in dst.iter_mut().enumerate() {
                *d = a.get_owned([k % n, k / n]).unwrap_or(f64::NAN);
            }
            return Ok(());
        }
    }
    let m = convert::matrix(py, obj, name, n, false)?;
    dst.iter_mut().zip(m.iter()).for_each(|(d, s)| *d = *s);
    Ok(())
}

/// Fills the buffers of `ctl` from the six input arrays.
fn fill<D: Dim>(py: Python<'_>, ctl: &mut Ctl<D>, inputs: [&Bound<'_, PyAny>; 6]) -> PyResult<()>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let n = ctl.c.dof();
    let b = ctl.buffers();
    let [q, qdot, qd, qd_dot, m, m_dot] = inputs;
    for ((dst, name), obj) in b.vectors.into_iter().zip([q, qdot, qd, qd_dot]) {
        fill_vector(py, dst, obj, name)?;
    }
    for ((dst, name), obj) in b.matrices.into_iter().zip([m, m_dot]) {
        fill_matrix(py, dst, n, obj, name)?;
    }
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
        let inner =
            Inner::new(&gains.inner, parse_law(py, law)?).map_err(|e| errors::gain(py, e))?;
        Ok(Self {
            inner,
            gains: gains.inner.clone(),
        })
    }

    /// One sampled update; the torque `u`, with `|u_i| <= gamma1_i` always.
    ///
    /// Parameters
    /// ----------
    /// q, qdot, qd, qd_dot : array_like, shape (n,)
    ///     Measured and desired positions (rad) and velocities (rad/s).
    /// M, Mdot : array_like, shape (n, n)
    ///     The inertia matrix M(q) (symmetric positive definite) and its time derivative.
    /// dt : float
    ///     The sample period (s), > 0.
    /// check_m : bool, default True
    ///     False skips the symmetric-positive-definite test of `M`.
    ///
    /// Returns
    /// -------
    /// numpy.ndarray, shape (n,)
    ///     The torque (N m), a new array (see `update_into` for the allocation-free call).
    ///
    /// Raises
    /// ------
    /// ShapeError
    ///     A wrong shape, before the state changes.
    /// InputError
    ///     NaN/inf, `dt <= 0` or an `M` that is not SPD: the controller then latches
    ///     "faulted" and outputs zero torque until `reset()`.
    /// FaultedError
    ///     While faulted.
    ///
    /// Examples
    /// --------
    /// >>> import numpy as np
    /// >>> c = satrise.Controller(satrise.Gains(6.0, 1.0, 40.0, [30.0, 8.0], 40.0, 26.0))
    /// >>> z = np.zeros(2)
    /// >>> u = c.update(np.array([0.5, -0.5]), z, z, z, np.eye(2), np.zeros((2, 2)), 1e-3)
    /// >>> bool(np.all(np.abs(u) <= [30.0, 8.0]))
    /// True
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
        dispatch!(&mut self.inner, c => {
            fill(py, c, [q, qdot, qd, qd_dot, M, Mdot])?;
            match c.step(dt, check_m) {
                Ok(u) => Ok(convert::slice_array(py, u)),
                Err(e) => Err(errors::core(py, e)),
            }
        })
    }

    /// `update` writing the torque into `out` instead of returning a new array, for loops
    /// where a call must cost as little as possible (nothing is allocated for float64
    /// array inputs).
    ///
    /// Parameters
    /// ----------
    /// out : numpy.ndarray, float64, shape (n,)
    ///     Receives the torque (N m); writeable and C-contiguous. Left unchanged on any
    ///     error.
    /// q, qdot, qd, qd_dot, M, Mdot, dt, check_m
    ///     As in `update`.
    ///
    /// Returns
    /// -------
    /// None
    ///
    /// Raises
    /// ------
    /// TypeError
    ///     `out` is not a numpy.ndarray.
    /// InputError
    ///     `out` of another dtype, strided or read-only (before the state changes), or an
    ///     input error as in `update`.
    /// ShapeError
    ///     `out` or an input of the wrong shape (before the state changes).
    /// FaultedError
    ///     While faulted.
    ///
    /// Examples
    /// --------
    /// >>> import numpy as np
    /// >>> c = satrise.Controller(satrise.Gains(6.0, 1.0, 40.0, [30.0, 8.0], 40.0, 26.0))
    /// >>> out, z = np.zeros(2), np.zeros(2)
    /// >>> c.update_into(out, np.array([0.5, -0.5]), z, z, z, np.eye(2), np.zeros((2, 2)), 1e-3)
    /// >>> bool(np.all(out == c.torque))
    /// True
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
        check_out(py, out, self.gains.dof())?;
        let Ok(typed) = out.cast::<PyArray1<f64>>() else {
            return Err(errors::input(py, "out must have dtype float64"));
        };
        // Borrowed for writing before the update, so that a read-only `out` fails with the
        // state unchanged.
        let mut rw = typed
            .try_readwrite()
            .map_err(|e| errors::input(py, format!("out cannot be written: {e}")))?;
        let dt = convert::real(dt, "dt")?;
        let slice = rw
            .as_slice_mut()
            .map_err(|e| errors::input(py, format!("out cannot be written: {e}")))?;
        dispatch!(&mut self.inner, c => {
            fill(py, c, [q, qdot, qd, qd_dot, M, Mdot])?;
            let u = c.step(dt, check_m).map_err(|e| errors::core(py, e))?;
            slice.iter_mut().zip(u).for_each(|(d, s)| *d = *s);
        });
        Ok(())
    }

    /// Back to mode "idle" with `v = ef = 0`, clearing any fault.
    fn reset(&mut self) {
        dispatch!(&mut self.inner, c => c.c.reset());
    }

    /// "idle", "running" or "faulted".
    #[getter]
    fn mode(&self) -> &'static str {
        match dispatch!(&self.inner, c => c.c.mode()) {
            Mode::Idle => "idle",
            Mode::Running => "running",
            Mode::Faulted => "faulted",
        }
    }

    /// The message of the error that faulted the controller, or None.
    #[getter]
    fn fault(&self) -> Option<String> {
        dispatch!(&self.inner, c => c.c.fault()).map(errors::core_message)
    }

    /// The torque to apply now (zero when idle or faulted).
    #[getter]
    fn torque<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        dispatch!(&self.inner, c => convert::slice_array(py, c.c.torque().as_slice()))
    }

    /// The signals of the last successful update, each of shape (n,): e1, e1_dot, e2,
    /// tanh_e1, tanh_e2, h_inertial, h_damping, h_sign, h_direct, h, s_dot, u.
    #[getter]
    fn signals<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        dispatch!(&self.inner, c => {
            for (name, v) in c.signals() {
                d.set_item(name, convert::slice_array(py, v))?;
            }
        });
        Ok(d)
    }

    /// The state `w = Tanh(v)`, shape (n,).
    #[getter]
    fn w<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        dispatch!(&self.inner, c => convert::slice_array(py, c.c.state().w.as_slice()))
    }

    /// The state `s = Tanh(ef)`, shape (n,).
    #[getter]
    fn s<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        dispatch!(&self.inner, c => convert::slice_array(py, c.c.state().s.as_slice()))
    }

    /// `v = atanh(w)`, shape (n,).
    #[getter]
    fn v<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        dispatch!(&self.inner, c => convert::slice_array(py, c.c.v().as_slice()))
    }

    /// `ef = atanh(s)`, shape (n,).
    #[getter]
    fn ef<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        dispatch!(&self.inner, c => convert::slice_array(py, c.c.ef().as_slice()))
    }

    /// The gains.
    #[getter]
    fn gains(&self) -> Gains {
        Gains {
            inner: self.gains.clone(),
        }
    }

    /// "derived" or "as_printed".
    #[getter]
    fn law(&self) -> &'static str {
        law_name(dispatch!(&self.inner, c => c.c.law()))
    }

    /// Number of joints.
    #[getter]
    fn dof(&self) -> usize {
        self.gains.dof()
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
