//! The plant methods' array traffic at the cost of a copy: reading a float64 array without
//! NumPy's borrow tracking (which costs more than the copy at robot sizes) and returning a new
//! array in one allocation.
//!
//! Anything that is not already a contiguous float64 array of the right shape takes the
//! checked path of [`convert`] (which converts lists, other dtypes and strided views and
//! names the argument in its errors), so the fast path changes no behaviour.

use nalgebra::{DMatrix, DVector};
use numpy::ndarray::ArrayView2;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods, ToPyArray};
use pyo3::prelude::*;

use crate::convert;

/// `obj` as a finite vector of length `n` named `name` in errors ([`convert::vector`]).
///
/// # Errors
/// As [`convert::vector`].
pub fn vector(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    name: &str,
    n: usize,
) -> PyResult<DVector<f64>> {
    if let Ok(a) = obj.cast::<PyArray1<f64>>() {
        // `to_vec` copies a contiguous array without a borrow: the GIL is held throughout.
        if a.len() == n {
            if let Ok(v) = a.to_vec() {
                if v.iter().all(|x| x.is_finite()) {
                    return Ok(DVector::from_vec(v));
                }
                return Err(convert::non_finite(py, name));
            }
        }
    }
    convert::vector(py, obj, name, n, true)
}

/// `m` as a new C-contiguous (n, n) array.
pub fn matrix_array<'py>(py: Python<'py>, m: &DMatrix<f64>) -> Bound<'py, PyArray2<f64>> {
    // nalgebra stores columns; the transpose's storage is `m` row by row.
    let t = m.transpose();
    match ArrayView2::from_shape(m.shape(), t.as_slice()) {
        Ok(view) => view.to_pyarray(py),
        // A shape always fits its own storage; the element-wise copy covers the impossible.
        Err(_) => convert::to_array2(py, m),
    }
}

/// The symmetric `m` as a new C-contiguous (n, n) array, without the transpose of
/// [`matrix_array`]: column-major storage read row by row is `m^T = m`. Only for a matrix
/// symmetric by construction (the CRBA's `M(q)` writes `M[i, j]` and `M[j, i]` together).
pub fn symmetric_array<'py>(py: Python<'py>, m: &DMatrix<f64>) -> Bound<'py, PyArray2<f64>> {
    match ArrayView2::from_shape(m.shape(), m.as_slice()) {
        Ok(view) => view.to_pyarray(py),
        Err(_) => convert::to_array2(py, m),
    }
}
