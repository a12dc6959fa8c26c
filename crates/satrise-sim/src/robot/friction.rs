//! Smooth joint friction from URDF `<dynamics damping friction>`.

use nalgebra::DVector;

use super::error::RobotError;
use super::model::Model;

/// `F(q')_i = damping_i q'_i + friction_i tanh(k q'_i)` with `k` =
/// [`Model::friction_sharpness`] (default 100 s/rad), into `out`, without checking sizes.
///
/// # Panics
/// Never; entries beyond the shortest of the inputs are left untouched.
pub fn friction_unchecked(model: &Model, qdot: &DVector<f64>, out: &mut DVector<f64>) {
    friction_slices(model, qdot.as_slice(), out.as_mut_slice());
}

/// [`friction_unchecked`] on slices (the fixed-size simulation path passes its vectors'
/// slices; entries beyond the shortest input are left untouched).
#[inline]
pub(crate) fn friction_slices(model: &Model, qdot: &[f64], out: &mut [f64]) {
    let k = model.friction_sharpness;
    for (((o, v), d), c) in out
        .iter_mut()
        .zip(qdot.iter())
        .zip(&model.damping)
        .zip(&model.coulomb)
    {
        *o = d * v + c * (k * v).tanh();
    }
}

/// `out += F(q')` (the same terms as [`friction_slices`]; `o + F` equals `F + o` exactly).
#[inline]
pub(crate) fn friction_add(model: &Model, qdot: &[f64], out: &mut [f64]) {
    let k = model.friction_sharpness;
    for (((o, v), d), c) in out
        .iter_mut()
        .zip(qdot.iter())
        .zip(&model.damping)
        .zip(&model.coulomb)
    {
        *o += d * v + c * (k * v).tanh();
    }
}

/// `F(q')_i = damping_i q'_i + friction_i tanh(k q'_i)` (N m or N) into `out`.
///
/// # Errors
/// [`RobotError::DimensionMismatch`] if `qdot` or `out` does not have `model.dof()` rows.
pub fn friction(
    model: &Model,
    qdot: &DVector<f64>,
    out: &mut DVector<f64>,
) -> Result<(), RobotError> {
    let n = model.dof();
    for (what, len) in [("qdot", qdot.len()), ("out", out.len())] {
        if len != n {
            return Err(RobotError::DimensionMismatch {
                what,
                expected: n,
                got: len,
            });
        }
    }
    friction_unchecked(model, qdot, out);
    Ok(())
}
