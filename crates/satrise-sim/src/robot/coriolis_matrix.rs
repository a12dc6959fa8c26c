//! The Christoffel-consistent Coriolis matrix `C(q, q')` and `Mdot(q, q') = C + C^T`.
//!
//! World-frame algorithm of Echeandia & Wensing (2021), as in Pinocchio's
//! `computeCoriolisMatrix`: with `J_i` the body Jacobian, `Jdot_i` its derivative (columns
//! `v_j x S_j`) and `B_i = (v_i x* I_i - I_i v_i x + (I_i v_i) xbar*) / 2`,
//! `C = sum_i J_i^T (I_i Jdot_i + B_i J_i)`. Because `B_i + B_i^T = d/dt I_i`,
//! `C + C^T = Mdot` exactly, so `Mdot - 2C` is skew-symmetric, and `B_i v_i = v_i x* I_i v_i`
//! makes `C q'` the RNEA velocity product.

use nalgebra::{DMatrix, DVector, Vector6};

use super::crba::crba_backward_step;
use super::data::{Data, ensure_square};
use super::dimension_check::check;
use super::error::RobotError;
use super::forward_kinematics::{motion_pass, placement_pass};
use super::model::Model;
use super::spatial::Motion;

/// `C(q, q')` into [`Data::coriolis_matrix`] and, as a by-product, `M(q)` into
/// [`Data::mass_matrix`], without checking sizes. O(n d) for tree depth `d`.
///
/// # Panics
/// If a vector or `data` does not have `model.dof()` entries.
pub fn coriolis_matrix_unchecked(
    model: &Model,
    data: &mut Data,
    q: &DVector<f64>,
    qdot: &DVector<f64>,
) {
    ensure_square(&mut data.mass, model.dof());
    let mut mass = core::mem::replace(&mut data.mass, DMatrix::zeros(0, 0));
    coriolis_matrix_slices(
        model,
        data,
        q.as_slice(),
        qdot.as_slice(),
        mass.as_mut_slice(),
    );
    data.mass = mass;
}

/// [`coriolis_matrix_unchecked`] on slices, with `M` into the column-major `n x n` slice
/// `mass` (only the entries of pairs on one root-to-leaf path are written).
#[allow(
    clippy::indexing_slicing,
    reason = "hot loop; every buffer has model.dof() entries (validated by the checked entry point)"
)]
fn coriolis_matrix_slices(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qdot: &[f64],
    mass: &mut [f64],
) {
    let n = model.dof();
    ensure_square(&mut data.coriolis, n);
    placement_pass(model, data, q);
    motion_pass(model, data, qdot, None, &Motion::zero());
    for i in 0..n {
        data.composite[i] = data.body_inertia[i];
        data.composite_b[i] = data.body_inertia[i].coriolis_split(&data.v[i]);
    }
    for i in (0..n).rev() {
        crba_backward_step(&model.parents, &data.composite[i], &data.s, i, mass);
        let ic = data.composite[i];
        let bc = data.composite_b[i];
        let s = data.s[i].to_vector();
        // I_c S_i, (I_c Sdot_i + B_c S_i), B_c^T S_i.
        let ics: Vector6<f64> = ic.apply(&data.s[i]).to_vector();
        let f: Vector6<f64> = ic.apply(&data.sdot[i]).to_vector() + bc * s;
        let b: Vector6<f64> = bc.tr_mul(&s);
        data.coriolis[(i, i)] = s.dot(&f);
        let mut k = model.parents[i];
        while let Some(j) = k {
            let sj = data.s[j].to_vector();
            data.coriolis[(j, i)] = sj.dot(&f);
            data.coriolis[(i, j)] = data.sdot[j].to_vector().dot(&ics) + sj.dot(&b);
            k = model.parents[j];
        }
        if let Some(p) = model.parents[i] {
            data.composite[p] += ic;
            data.composite_b[p] += bc;
        }
    }
    // Entries of pairs not on one root-to-leaf path are structurally zero: never written,
    // they keep the zeros of the first allocation.
}

/// `C(q, q')` into [`Data::coriolis_matrix`] and `M(q)` into [`Data::mass_matrix`].
///
/// # Errors
/// [`RobotError::DimensionMismatch`] if a vector or `data` does not match the model.
pub fn coriolis_matrix(
    model: &Model,
    data: &mut Data,
    q: &DVector<f64>,
    qdot: &DVector<f64>,
) -> Result<(), RobotError> {
    check(model, data, &[("q", q), ("qdot", qdot)])?;
    coriolis_matrix_unchecked(model, data, q, qdot);
    Ok(())
}

/// `Mdot(q, q') = C + C^T` into [`Data::mass_matrix_dot`] (also leaves `C` and `M` in `data`),
/// without checking sizes.
///
/// # Panics
/// If a vector or `data` does not have `model.dof()` entries.
pub fn mass_matrix_dot_unchecked(
    model: &Model,
    data: &mut Data,
    q: &DVector<f64>,
    qdot: &DVector<f64>,
) {
    ensure_square(&mut data.mass_dot, model.dof());
    let mut mass_dot = core::mem::replace(&mut data.mass_dot, DMatrix::zeros(0, 0));
    mass_matrix_dot_slices(
        model,
        data,
        q.as_slice(),
        qdot.as_slice(),
        mass_dot.as_mut_slice(),
    );
    data.mass_dot = mass_dot;
}

/// [`mass_matrix_dot_unchecked`] on slices, into the column-major `n x n` slice `out` (not
/// [`Data::mass_matrix_dot`]; every entry is written).
#[allow(
    clippy::indexing_slicing,
    reason = "i, j < model.dof(); matrices are dof x dof"
)]
pub(crate) fn mass_matrix_dot_slices(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qdot: &[f64],
    out: &mut [f64],
) {
    ensure_square(&mut data.mass, model.dof());
    let mut mass = core::mem::replace(&mut data.mass, DMatrix::zeros(0, 0));
    mass_matrix_and_dot_slices(model, data, [q, qdot], mass.as_mut_slice(), out);
    data.mass = mass;
}

/// `M(q)` into `mass` (only the entries of pairs on one root-to-leaf path are written: the
/// same numbers as [`crba`](super::crba), from the same composite inertias) and
/// `Mdot(q, q')` into `out` (every entry), column-major `n x n` slices, in one pass.
#[allow(
    clippy::indexing_slicing,
    reason = "i, j < model.dof(); matrices are dof x dof"
)]
pub(crate) fn mass_matrix_and_dot_slices(
    model: &Model,
    data: &mut Data,
    [q, qdot]: [&[f64]; 2],
    mass: &mut [f64],
    out: &mut [f64],
) {
    coriolis_matrix_slices(model, data, q, qdot, mass);
    let n = model.dof();
    for j in 0..n {
        for i in 0..n {
            out[i + j * n] = data.coriolis[(i, j)] + data.coriolis[(j, i)];
        }
    }
}

/// `Mdot(q, q') = sum_k dM/dq_k q'_k = C + C^T` into [`Data::mass_matrix_dot`].
///
/// # Errors
/// [`RobotError::DimensionMismatch`] if a vector or `data` does not match the model.
pub fn mass_matrix_dot(
    model: &Model,
    data: &mut Data,
    q: &DVector<f64>,
    qdot: &DVector<f64>,
) -> Result<(), RobotError> {
    check(model, data, &[("q", q), ("qdot", qdot)])?;
    mass_matrix_dot_unchecked(model, data, q, qdot);
    Ok(())
}
