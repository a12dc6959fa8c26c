//! Forward kinematics: world placements, joint motion subspaces, body twists and
//! accelerations (the forward passes every other algorithm shares).

use nalgebra::{DVector, Vector3};

use super::data::Data;
use super::dimension_check::check;
use super::error::RobotError;
use super::model::{JointKind, Model};
use super::spatial::{Motion, Se3, SpatialInertia};

/// Placement pass (slices of `model.dof()` entries): `oMi`, world `S_i` and world body inertias for configuration `q`.
#[allow(
    clippy::indexing_slicing,
    clippy::needless_range_loop,
    reason = "hot loop over bodies; every buffer has model.dof() entries (validated by the checked entry points)"
)]
#[inline]
pub(crate) fn placement_pass(model: &Model, data: &mut Data, q: &[f64]) {
    for i in 0..model.dof() {
        let kind = &model.kinds[i];
        // The joint's motion `kind.transform(q)`, with the Rodrigues constants of `data` when
        // they are this joint's (a `Data` may be used with another model of the same size).
        let joint = match (kind, data.rodrigues.get(i)) {
            (JointKind::Revolute { axis }, Some(Some((a, k, k2)))) if a == axis => {
                Se3::rotation_from_skew(k, k2, q[i])
            }
            _ => kind.transform(q[i]),
        };
        let local = model.placements[i].compose(&joint);
        let o = match model.parents[i] {
            Some(p) => data.placements[p].compose(&local),
            None => local,
        };
        let axis = o.rotation * kind.axis();
        data.s[i] = match kind {
            JointKind::Revolute { .. } => Motion::new(o.translation.cross(&axis), axis),
            JointKind::Prismatic { .. } => Motion::new(axis, Vector3::zeros()),
        };
        data.body_inertia[i] = SpatialInertia::from_body(&model.inertias[i], &o);
        data.placements[i] = o;
    }
}

/// Motion pass (after [`placement_pass`]): twists `v_i`, `Sdot_i = v_i x S_i`, accelerations
/// `a_i` with base acceleration `a0` and optional `qddot`, and body forces
/// `f_i = I_i a_i + v_i x* I_i v_i`.
#[allow(
    clippy::indexing_slicing,
    clippy::needless_range_loop,
    reason = "hot loop over bodies; every buffer has model.dof() entries (validated by the checked entry points)"
)]
#[inline]
pub(crate) fn motion_pass(
    model: &Model,
    data: &mut Data,
    qdot: &[f64],
    qddot: Option<&[f64]>,
    a0: &Motion,
) {
    for i in 0..model.dof() {
        let (vp, ap) = match model.parents[i] {
            Some(p) => (data.v[p], data.a[p]),
            None => (Motion::zero(), *a0),
        };
        let s = data.s[i];
        let v = vp + s * qdot[i];
        let sdot = v.cross(&s);
        let mut a = ap + sdot * qdot[i];
        if let Some(qdd) = qddot {
            a = a + s * qdd[i];
        }
        let inertia = &data.body_inertia[i];
        let h = inertia.apply(&v);
        data.f[i] = inertia.apply(&a) + v.cross_force(&h);
        data.v[i] = v;
        data.sdot[i] = sdot;
        data.a[i] = a;
    }
}

/// The base acceleration that makes gravity appear in RNEA: `a0 = (-g, 0)`.
pub(crate) fn gravity_acceleration(model: &Model) -> Motion {
    Motion::new(-model.gravity, Vector3::zeros())
}

/// Computes the world placement `oMi` of every body frame into `data` (see
/// [`Data::placements`]), without checking sizes.
///
/// # Panics
/// If `q` or `data` do not have `model.dof()` entries.
pub fn forward_kinematics_unchecked(model: &Model, data: &mut Data, q: &DVector<f64>) {
    placement_pass(model, data, q.as_slice());
}

/// Computes the world placement `oMi` of every body frame into `data` (see
/// [`Data::placements`]).
///
/// # Errors
/// [`RobotError::DimensionMismatch`] if `q` or `data` do not match the model.
pub fn forward_kinematics(
    model: &Model,
    data: &mut Data,
    q: &DVector<f64>,
) -> Result<(), RobotError> {
    check(model, data, &[("q", q)])?;
    forward_kinematics_unchecked(model, data, q);
    Ok(())
}
