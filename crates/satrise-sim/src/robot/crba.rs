//! Composite rigid-body algorithm for the joint-space inertia matrix `M(q)`.

use nalgebra::DVector;

use super::data::{Data, ensure_square};
use super::dimension_check::check;
use super::error::RobotError;
use super::forward_kinematics::placement_pass;
use super::model::Model;

/// Backward CRBA pass (after the placement pass): fills both triangles of `data.mass` from
/// the composite inertias, which it accumulates in `data.composite`.
#[allow(
    clippy::indexing_slicing,
    reason = "hot loop; every buffer has model.dof() entries (validated by the checked entry points)"
)]
#[inline]
pub(crate) fn crba_backward_step(model: &Model, data: &mut Data, i: usize) {
    let column = data.composite[i].apply(&data.s[i]);
    let mut k = Some(i);
    while let Some(j) = k {
        let m = data.s[j].dot(&column);
        data.mass[(j, i)] = m;
        data.mass[(i, j)] = m;
        k = model.parents[j];
    }
}

/// `M(q)` into [`Data::mass_matrix`] (both triangles), without checking sizes.
/// O(n d) for tree depth `d`.
///
/// # Panics
/// If `q` or `data` does not have `model.dof()` entries.
#[allow(
    clippy::indexing_slicing,
    reason = "hot loop; every buffer has model.dof() entries (validated by the checked entry point)"
)]
pub fn crba_unchecked(model: &Model, data: &mut Data, q: &DVector<f64>) {
    placement_pass(model, data, q);
    let n = model.dof();
    ensure_square(&mut data.mass, n);
    data.composite[..n].copy_from_slice(&data.body_inertia[..n]);
    for i in (0..n).rev() {
        crba_backward_step(model, data, i);
        if let Some(p) = model.parents[i] {
            let c = data.composite[i];
            data.composite[p] += c;
        }
    }
}

/// `M(q)` (kg m^2, symmetric positive definite) into [`Data::mass_matrix`].
///
/// # Errors
/// [`RobotError::DimensionMismatch`] if `q` or `data` does not match the model.
pub fn crba(model: &Model, data: &mut Data, q: &DVector<f64>) -> Result<(), RobotError> {
    check(model, data, &[("q", q)])?;
    crba_unchecked(model, data, q);
    Ok(())
}
