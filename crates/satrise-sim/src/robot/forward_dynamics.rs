//! Forward dynamics by CRBA + in-place Cholesky (no allocation).

use nalgebra::DVector;

use super::data::{Data, ensure_square};
use super::dimension_check::check;
use super::dynamics_terms::dynamics_terms_slices;
use super::error::RobotError;
use super::friction::friction_slices;
use super::model::Model;

// The factor is stored row by row (`L[i][k]` at `l[k + i n]`, i.e. `L^T` column-major), so
// that the inner products of the factorisation and of the forward substitution run over
// contiguous memory; the operations and their order are those of the textbook column-wise
// (left-looking) Cholesky, so the results are the same numbers.

/// In-place Cholesky `A = L L^T` of the symmetric `n x n` matrix `a` (column-major, both
/// triangles; only the lower one is read) into `l` (row-wise, see above; entries above the
/// diagonal of `L` are not written). Returns `false` if `a` is not positive definite or not
/// finite.
#[allow(
    clippy::indexing_slicing,
    reason = "square matrices of the same size, checked by the caller"
)]
fn cholesky_into(a: &[f64], l: &mut [f64], n: usize) -> bool {
    for j in 0..n {
        let (done, rest) = l.split_at_mut(j * n + n);
        let row_j = &mut done[j * n..];
        let mut d = a[j + j * n];
        for &x in &row_j[..j] {
            d -= x * x;
        }
        if !(d > 0.0 && d.is_finite()) {
            return false;
        }
        let d = d.sqrt();
        row_j[j] = d;
        let row_j = &row_j[..j];
        for (row_i, &a_ij) in rest.chunks_exact_mut(n).zip(&a[j * n + j + 1..j * n + n]) {
            let mut s = a_ij;
            for (x, y) in row_i[..j].iter().zip(row_j) {
                s -= x * y;
            }
            row_i[j] = s / d;
        }
    }
    true
}

/// Solves `L L^T x = b` in place (`x` holds `b` on entry; `l` row-wise as above).
#[allow(clippy::indexing_slicing, reason = "sizes checked by the caller")]
fn cholesky_solve(l: &[f64], x: &mut [f64], n: usize) {
    for i in 0..n {
        let row_i = &l[i * n..i * n + n];
        let (done, rest) = x.split_at_mut(i);
        let mut s = rest[0];
        for (a, b) in row_i[..i].iter().zip(done.iter()) {
            s -= a * b;
        }
        rest[0] = s / row_i[i];
    }
    for i in (0..n).rev() {
        let (head, tail) = x.split_at_mut(i + 1);
        let mut s = head[i];
        // Column i of L below the diagonal: L[k][i] at l[i + k n], k > i.
        let below = l.get(i + (i + 1) * n..).unwrap_or_default();
        for (a, b) in below.iter().step_by(n).zip(tail.iter()) {
            s -= a * b;
        }
        head[i] = s / l[i + i * n];
    }
}

/// Forward dynamics `q'' = M^-1 (tau - C q' - G [- F(q')])` into [`Data::qddot`], without
/// checking sizes. With `with_friction` the URDF friction [`friction`](super::friction) is
/// subtracted too. Returns `false` if `M(q)` is not positive definite or not finite.
///
/// # Panics
/// If a vector or `data` does not have `model.dof()` entries.
pub fn forward_dynamics_unchecked(
    model: &Model,
    data: &mut Data,
    q: &DVector<f64>,
    qdot: &DVector<f64>,
    tau: &DVector<f64>,
    with_friction: bool,
) -> bool {
    let mut qddot = core::mem::replace(&mut data.qddot, DVector::zeros(0));
    let ok = forward_dynamics_slices(
        model,
        data,
        [q.as_slice(), qdot.as_slice(), tau.as_slice()],
        with_friction,
        qddot.as_mut_slice(),
    );
    data.qddot = qddot;
    ok
}

/// [`forward_dynamics_unchecked`] on the slices `[q, qdot, tau]`, into `out` (not
/// [`Data::qddot`]).
pub(crate) fn forward_dynamics_slices(
    model: &Model,
    data: &mut Data,
    [q, qdot, tau]: [&[f64]; 3],
    with_friction: bool,
    out: &mut [f64],
) -> bool {
    dynamics_terms_slices(model, data, q, qdot);
    if with_friction {
        friction_slices(model, qdot, data.friction.as_mut_slice());
    } else {
        data.friction.fill(0.0);
    }
    for ((((x, t), c), g), f) in out
        .iter_mut()
        .zip(tau.iter())
        .zip(data.coriolis_product.iter())
        .zip(data.gravity.iter())
        .zip(data.friction.iter())
    {
        *x = t - c - g - f;
    }
    let n = model.dof();
    ensure_square(&mut data.cholesky, n);
    if !cholesky_into(data.mass.as_slice(), data.cholesky.as_mut_slice(), n) {
        return false;
    }
    cholesky_solve(data.cholesky.as_slice(), out, n);
    true
}

/// Rigid-body forward dynamics `q'' = M^-1 (tau - C q' - G)` (no friction) into
/// [`Data::qddot`]. Returns `Ok(false)` if `M(q)` could not be factorised.
///
/// # Errors
/// [`RobotError::DimensionMismatch`] if a vector or `data` does not match the model.
pub fn forward_dynamics(
    model: &Model,
    data: &mut Data,
    q: &DVector<f64>,
    qdot: &DVector<f64>,
    tau: &DVector<f64>,
) -> Result<bool, RobotError> {
    check(model, data, &[("q", q), ("qdot", qdot), ("tau", tau)])?;
    Ok(forward_dynamics_unchecked(model, data, q, qdot, tau, false))
}
