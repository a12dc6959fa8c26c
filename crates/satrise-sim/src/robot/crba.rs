//! Composite rigid-body algorithm for the joint-space inertia matrix `M(q)`.

use nalgebra::{DMatrix, DVector};

use super::data::{Data, ensure_square};
use super::dimension_check::check;
use super::error::RobotError;
use super::forward_kinematics::placement_pass;
use super::model::Model;
use super::spatial::{Motion, SpatialInertia};

/// Backward CRBA step for body `i` (after the placement pass): column `i` of `M` and its
/// mirror in row `i`, from the composite inertia `composite_i` of `i`'s subtree, into the
/// column-major `n x n` slice `mass`. Takes the fields it needs rather than `Data`, so that
/// `mass` can be a field of the same `Data` or the caller's own buffer.
#[allow(
    clippy::indexing_slicing,
    reason = "hot loop; every buffer has model.dof() entries (validated by the checked entry points)"
)]
#[inline]
pub(crate) fn crba_backward_step(
    parents: &[Option<usize>],
    composite_i: &SpatialInertia,
    s: &[Motion],
    i: usize,
    mass: &mut [f64],
) {
    let n = parents.len();
    let column = composite_i.apply(&s[i]);
    let mut k = Some(i);
    while let Some(j) = k {
        let m = s[j].dot(&column);
        mass[j + i * n] = m;
        mass[i + j * n] = m;
        k = parents[j];
    }
}

/// [`crba_unchecked`] on a slice, into the column-major `n x n` slice `mass` (not
/// [`Data::mass_matrix`]). Writes only the entries of pairs on one root-to-leaf path; the
/// others (structural zeros of a tree) keep their values.
#[allow(
    clippy::indexing_slicing,
    reason = "hot loop; every buffer has model.dof() entries (validated by the checked entry point)"
)]
pub(crate) fn crba_slices(model: &Model, data: &mut Data, q: &[f64], mass: &mut [f64]) {
    placement_pass(model, data, q);
    let n = model.dof();
    data.composite[..n].copy_from_slice(&data.body_inertia[..n]);
    for i in (0..n).rev() {
        crba_backward_step(&model.parents, &data.composite[i], &data.s, i, mass);
        if let Some(p) = model.parents[i] {
            let c = data.composite[i];
            data.composite[p] += c;
        }
    }
}

/// `M(q)` into [`Data::mass_matrix`] (both triangles), without checking sizes.
/// O(n d) for tree depth `d`.
///
/// # Panics
/// If `q` or `data` does not have `model.dof()` entries.
pub fn crba_unchecked(model: &Model, data: &mut Data, q: &DVector<f64>) {
    ensure_square(&mut data.mass, model.dof());
    let mut mass = core::mem::replace(&mut data.mass, DMatrix::zeros(0, 0));
    crba_slices(model, data, q.as_slice(), mass.as_mut_slice());
    data.mass = mass;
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
