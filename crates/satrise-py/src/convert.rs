//! NumPy <-> nalgebra conversion with the shape and dtype checks every entry point runs
//! before calling into Rust (nalgebra asserts dimensions, so nothing unchecked may reach it).
//!
//! Inputs: any array-like (`ndarray`, list, tuple) of a real numeric dtype (bool, integer or
//! float) is converted with `numpy.asarray(x, dtype=float64)`; complex, object, string or
//! ragged inputs are refused with `InputError`, wrong shapes with `ShapeError`.

use nalgebra::{DMatrix, DVector};
use numpy::ndarray::Array2;
use numpy::{
    IntoPyArray, PyArray1, PyArray2, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods,
};
use pyo3::prelude::*;

use crate::errors;

/// `(2,)`, `(2, 3)`, `()`: Python's notation of a shape.
pub fn shape_text(shape: &[usize]) -> String {
    match shape {
        [one] => format!("({one},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// `obj` as a float64 array, refusing non-numeric dtypes.
///
/// # Errors
/// `InputError` for an input that is not an array of real numbers.
pub fn float_array<'py>(
    py: Python<'py>,
    obj: &Bound<'py, PyAny>,
    name: &str,
) -> PyResult<PyReadonlyArrayDyn<'py, f64>> {
    if let Ok(a) = obj.extract::<PyReadonlyArrayDyn<'py, f64>>() {
        return Ok(a);
    }
    let np = py.import("numpy")?;
    let arr = match np.call_method1("asarray", (obj,)) {
        Ok(a) => a,
        Err(e) => {
            return Err(errors::input(
                py,
                format!(
                    "{name} must be an array of real numbers, got {} ({})",
                    type_name(obj),
                    e.value(py)
                ),
            ));
        }
    };
    let kind: String = arr.getattr("dtype")?.getattr("kind")?.extract()?;
    if !matches!(kind.as_str(), "b" | "i" | "u" | "f") {
        let dtype: String = arr.getattr("dtype")?.str()?.extract()?;
        return Err(errors::input(
            py,
            format!("{name} must be an array of real numbers (float64), got dtype {dtype}"),
        ));
    }
    let cast = arr.call_method1("astype", ("float64",))?;
    cast.extract::<PyReadonlyArrayDyn<'py, f64>>()
}

/// The Python type name of `obj`.
pub fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .and_then(|n| n.extract::<String>())
        .unwrap_or_else(|_| "object".into())
}

/// A vector of length `n` named `name` in errors.
///
/// # Errors
/// `ShapeError` for any shape but `(n,)`, `InputError` for a non-numeric input or, with
/// `finite`, a NaN or infinity.
pub fn vector(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    name: &str,
    n: usize,
    finite: bool,
) -> PyResult<DVector<f64>> {
    let arr = float_array(py, obj, name)?;
    if arr.shape() != [n] {
        return Err(errors::shape(
            py,
            format!(
                "{name} must have shape ({n},), got {}",
                shape_text(arr.shape())
            ),
        ));
    }
    let v = DVector::from_iterator(n, arr.as_array().iter().copied());
    if finite && !v.iter().all(|x| x.is_finite()) {
        return Err(non_finite(py, name));
    }
    Ok(v)
}

/// A vector of any length >= 1 (for inputs that set the number of joints).
///
/// # Errors
/// As [`vector`], for any shape but `(k,)` with `k >= 1`.
pub fn any_vector(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    name: &str,
    finite: bool,
) -> PyResult<DVector<f64>> {
    let arr = float_array(py, obj, name)?;
    let shape = arr.shape().to_vec();
    drop(arr);
    match shape.as_slice() {
        [k] if *k >= 1 => vector(py, obj, name, *k, finite),
        other => Err(errors::shape(
            py,
            format!(
                "{name} must have shape (n,) with n >= 1, got {}",
                shape_text(other)
            ),
        )),
    }
}

/// An `n x n` matrix.
///
/// # Errors
/// As [`vector`], for any shape but `(n, n)`.
pub fn matrix(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    name: &str,
    n: usize,
    finite: bool,
) -> PyResult<DMatrix<f64>> {
    let arr = float_array(py, obj, name)?;
    if arr.shape() != [n, n] {
        return Err(errors::shape(
            py,
            format!(
                "{name} must have shape ({n}, {n}), got {}",
                shape_text(arr.shape())
            ),
        ));
    }
    // Logical (row-major) order, whatever the strides.
    let row_major: Vec<f64> = arr.as_array().iter().copied().collect();
    let m = DMatrix::from_row_slice(n, n, &row_major);
    if finite && !m.iter().all(|x| x.is_finite()) {
        return Err(non_finite(py, name));
    }
    Ok(m)
}

/// The `InputError` for a NaN or infinity in `name`.
pub fn non_finite(py: Python<'_>, name: &str) -> PyErr {
    errors::input(
        py,
        format!("{name} contains a non-finite value (NaN or infinity)"),
    )
}

/// A finite float.
///
/// # Errors
/// `InputError` for NaN or infinity.
pub fn finite_scalar(py: Python<'_>, x: f64, name: &str) -> PyResult<f64> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(non_finite(py, name))
    }
}

/// A real number (a Python `int`, `float`, `bool` or anything with `__float__`) named
/// `name` in errors: pyo3's own message ("must be real number, not str") does not say which
/// argument was wrong.
///
/// # Errors
/// `TypeError` naming `name` and the type that came.
pub fn real(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<f64> {
    obj.extract::<f64>().map_err(|_| {
        pyo3::exceptions::PyTypeError::new_err(format!(
            "{name} must be a real number, got {}",
            type_name(obj)
        ))
    })
}

/// [`real`] for an optional argument: absent or `None` is `None`.
///
/// # Errors
/// As [`real`].
pub fn opt_real(obj: Option<&Bound<'_, PyAny>>, name: &str) -> PyResult<Option<f64>> {
    match obj {
        Some(o) if !o.is_none() => real(o, name).map(Some),
        _ => Ok(None),
    }
}

/// An optional fixed-length tuple of real numbers (`fd=(5.3, 1.1)`), named `name` in errors.
///
/// # Errors
/// `ShapeError` for any length but `N`, `InputError` for a non-numeric entry.
pub fn opt_array<const N: usize>(
    py: Python<'_>,
    obj: Option<&Bound<'_, PyAny>>,
    name: &str,
) -> PyResult<Option<[f64; N]>> {
    let Some(o) = obj.filter(|o| !o.is_none()) else {
        return Ok(None);
    };
    let v = vector(py, o, name, N, false)?;
    let mut out = [0.0; N];
    for (d, s) in out.iter_mut().zip(v.iter()) {
        *d = *s;
    }
    Ok(Some(out))
}

/// A vector as a 1-D array.
pub fn to_array1<'py>(py: Python<'py>, v: &DVector<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v.as_slice())
}

/// A slice as a 1-D array.
pub fn slice_array<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v)
}

/// A matrix as a 2-D array (row-major copy).
pub fn to_array2<'py>(py: Python<'py>, m: &DMatrix<f64>) -> Bound<'py, PyArray2<f64>> {
    let (r, c) = m.shape();
    Array2::from_shape_fn((r, c), |(i, j)| m.get((i, j)).copied().unwrap_or(f64::NAN))
        .into_pyarray(py)
}

/// A flat sample-major signal (`k * n + i`) as a `(samples, n)` array.
///
/// # Errors
/// When NumPy cannot reshape (never for a consistent log).
pub fn flat_to_array2<'py>(
    py: Python<'py>,
    flat: &[f64],
    n: usize,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let rows = flat.len().checked_div(n).unwrap_or(0);
    let arr = PyArray1::from_slice(py, flat.get(..rows * n).unwrap_or(&[]));
    arr.reshape([rows, n])
}
