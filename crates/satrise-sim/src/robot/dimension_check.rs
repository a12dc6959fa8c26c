//! Size checks shared by the checked algorithm entry points.

use nalgebra::DVector;

use super::data::Data;
use super::error::RobotError;
use super::model::Model;

/// Checks that `data` was built for `model` and each `(name, vector)` has `model.dof()` rows.
///
/// # Errors
/// [`RobotError::DimensionMismatch`] naming the first argument of the wrong size.
pub(crate) fn check(
    model: &Model,
    data: &Data,
    vectors: &[(&'static str, &DVector<f64>)],
) -> Result<(), RobotError> {
    let n = model.dof();
    // The dense matrices are `0 x 0` until first used (see `Data`).
    let square = |m: &nalgebra::DMatrix<f64>| m.shape() == (n, n) || m.is_empty();
    let data_ok = data.nv == n
        && data.placements.len() == n
        && square(&data.mass)
        && square(&data.coriolis)
        && square(&data.mass_dot)
        && square(&data.cholesky);
    if !data_ok {
        return Err(RobotError::DimensionMismatch {
            what: "data",
            expected: n,
            got: data.nv,
        });
    }
    for (what, v) in vectors {
        if v.len() != n {
            return Err(RobotError::DimensionMismatch {
                what,
                expected: n,
                got: v.len(),
            });
        }
    }
    Ok(())
}
