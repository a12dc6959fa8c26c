//! Smooth joint friction shared by the analytic plants.
//!
//! The paper's plant (1) needs `F(q')` to be differentiable (its bounds use `F`, `F'` and `F''`
//! along the trajectory), so Coulomb friction is modelled with `tanh` instead of `sgn`
//! (see `shared/design/equations.md`, "Plant (1)").

/// Default sharpness `k` of the smooth Coulomb term `fs tanh(k q')`, in s/rad.
///
/// `tanh(10 q')` reaches 0.76 at 0.1 rad/s and 0.96 at 0.2 rad/s, close to `sgn(q')` at the
/// speeds of a tracking task, while the linearised friction stiffness `fd + fs k` stays small
/// enough for fixed-step RK4 at 1 ms: for the two-link arm the largest eigenvalue of
/// `M^-1 diag(fd + fs k)` is about 175 1/s at `k = 10` (`h lambda = 0.18`) but about
/// 1700 1/s at `k = 100` (`h lambda = 1.7`, close to RK4's stability limit 2.78).
pub const DEFAULT_FRICTION_SHARPNESS: f64 = 10.0;

/// One joint's friction torque `fd q' + fs tanh(k q')` in N m.
///
/// * `viscous` `fd` in N m s/rad, `coulomb` `fs` in N m, `sharpness` `k` in s/rad,
///   `qdot` in rad/s.
///
/// # Example
/// ```
/// use satrise_sim::plants::smooth_friction;
/// assert_eq!(smooth_friction(5.3, 8.45, 10.0, 0.0), 0.0);
/// assert!((smooth_friction(0.0, 2.0, 10.0, 10.0) - 2.0).abs() < 1e-12);
/// ```
#[inline]
pub fn smooth_friction(viscous: f64, coulomb: f64, sharpness: f64, qdot: f64) -> f64 {
    viscous * qdot + coulomb * satrise_core::math::tanh(sharpness * qdot)
}
