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
    let data_ok = data.nv == n
        && data.placements.len() == n
        && data.mass.shape() == (n, n)
        && data.coriolis.shape() == (n, n)
        && data.mass_dot.shape() == (n, n)
        && data.cholesky.shape() == (n, n);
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
