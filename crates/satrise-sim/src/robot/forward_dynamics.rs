//! Forward dynamics by CRBA + in-place Cholesky (no allocation).

use nalgebra::{DMatrix, DVector};

use super::data::{Data, ensure_square};
use super::dimension_check::check;
use super::dynamics_terms::dynamics_terms_slices;
use super::error::RobotError;
use super::friction::friction_slices;
use super::model::Model;

/// In-place Cholesky `A = L L^T` of the lower triangle of `l` (copied from `a`). Returns
/// `false` if `a` is not positive definite or not finite.
#[allow(
    clippy::indexing_slicing,
    reason = "square matrices of the same size, checked by the caller"
)]
fn cholesky_into(a: &DMatrix<f64>, l: &mut DMatrix<f64>) -> bool {
    let n = a.nrows();
    for j in 0..n {
        let mut d = a[(j, j)];
        for k in 0..j {
            d -= l[(j, k)] * l[(j, k)];
        }
        if !(d > 0.0 && d.is_finite()) {
            return false;
        }
        let d = d.sqrt();
        l[(j, j)] = d;
        for i in (j + 1)..n {
            let mut s = a[(i, j)];
            for k in 0..j {
                s -= l[(i, k)] * l[(j, k)];
            }
            l[(i, j)] = s / d;
        }
    }
    true
}

/// Solves `L L^T x = b` in place (`x` holds `b` on entry).
#[allow(clippy::indexing_slicing, reason = "sizes checked by the caller")]
fn cholesky_solve(l: &DMatrix<f64>, x: &mut [f64]) {
    let n = l.nrows();
    for i in 0..n {
        let mut s = x[i];
        for k in 0..i {
            s -= l[(i, k)] * x[k];
        }
        x[i] = s / l[(i, i)];
    }
    for i in (0..n).rev() {
        let mut s = x[i];
        for k in (i + 1)..n {
            s -= l[(k, i)] * x[k];
        }
        x[i] = s / l[(i, i)];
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
    ensure_square(&mut data.cholesky, model.dof());
    if !cholesky_into(&data.mass, &mut data.cholesky) {
        return false;
    }
    cholesky_solve(&data.cholesky, out);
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
