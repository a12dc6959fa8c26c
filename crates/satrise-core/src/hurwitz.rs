//! Local stability of the closed loop: the Routh-Hurwitz test of its linearisation at the
//! origin, which (23)-(26) do not imply.
//!
//! Take one joint of constant inertia `m` with `Vm = 0`, `G = 0`, `F = 0`, the `derived` law
//! (15) with the model known, and drop the `beta sgn(e2)` term and `Nd` (22). In
//! `z = (e1, e2, s, r)`, `s = Tanh(ef)`, the errors (7)-(9) and `M r = S + R - u - M g1 e2`
//! (10) linearise at `z = 0` to `z' = A z` with
//!
//! ```text
//!     [ -a1      1       -1        0      ]
//! A = [  0    -(a2+a3)    0        1      ]     k1 = a1^3 - 2 a1 - g2
//!     [  1      -g1      -g2       0      ]     k2 = 1 - a1^2 - (a1 + a2 + a3)(a2 + a3)
//!     [  k1      k2       k3    -(g1 - c4) ]     k3 = a1^2 - 1 + a1 g2 + g2^2,  c4 = a1 + a2 + a3
//! ```
//!
//! (the inertia cancels: `A` is the same for every `m`). Its characteristic polynomial is
//!
//! ```text
//! p^4 + (g1 + g2) p^3 + K p^2 + K (a1 + g2) p + K (a1 g2 + 1),   K = g1 (a1 + a2 + a3 + g2)
//! ```
//!
//! and, every coefficient being positive, the Routh-Hurwitz criterion reduces to two
//! inequalities: `g1 > a1`, and `K (a1 + g2)(g1 - a1) > (g1 + g2)^2 (a1 g2 + 1)`. When either
//! fails, `A` has an eigenvalue with a non-negative real part and the origin of the loop with
//! the switching term dropped is not asymptotically stable; gains satisfying (25)-(26) can fail
//! them (for example `(a1, a2, a3, g1, g2) = (3, 0.1, 1, 1, 1)`).
//!
//! For a plant with several joints, a configuration-dependent `M`, or per-joint `gamma1`, the
//! test is applied joint by joint with that joint's `gamma1` and `alpha3`: an indication there,
//! not a proof.

use nalgebra::{Matrix4, RealField};

use crate::conditions::Check;
use crate::error::Condition;

/// The linearisation `A` at the origin of one joint's error system in `z = (e1, e2, s, r)`
/// (see the [module docs](self)): `z' = A z` for the `derived` law (15) with `beta sgn(e2)`
/// and `Nd` (22) dropped. It does not depend on the joint's inertia.
///
/// # Example
/// ```
/// use satrise_core::hurwitz::linearisation;
/// let a = linearisation(3.0_f64, 0.1, 1.0, 1.0, 1.0);
/// // trace(A) = -(g1 + g2)
/// assert!((a.trace() + 2.0).abs() < 1e-12);
/// ```
pub fn linearisation<T: RealField + Copy>(
    alpha1: T,
    alpha2: T,
    alpha3: T,
    gamma1: T,
    gamma2: T,
) -> Matrix4<T> {
    let (a1, a2, a3, g1, g2) = (alpha1, alpha2, alpha3, gamma1, gamma2);
    let (zero, one) = (T::zero(), T::one());
    let two = one + one;
    let c4 = a1 + a2 + a3;
    let k1 = a1 * a1 * a1 - two * a1 - g2;
    let k2 = one - a1 * a1 - c4 * (a2 + a3);
    let k3 = a1 * a1 - one + a1 * g2 + g2 * g2;
    #[rustfmt::skip]
    let a = Matrix4::new(
        -a1,  one,         -one, zero,
        zero, -(a2 + a3),  zero, one,
        one,  -g1,         -g2,  zero,
        k1,   k2,          k3,   c4 - g1,
    );
    a
}

/// The Routh-Hurwitz test of one joint's linearisation (see the [module docs](self)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HurwitzCheck<T> {
    /// The joint tested (its index in `gamma1`).
    pub joint: usize,
    /// That joint's `gamma1`.
    pub gamma1: T,
    /// `(b1, b2, b3, b4)` of the characteristic polynomial `p^4 + b1 p^3 + b2 p^2 + b3 p + b4`.
    pub coefficients: [T; 4],
    /// [`Condition::HurwitzGamma1`] (`gamma1 > alpha1`, i.e. `b1 b2 > b3`) and
    /// [`Condition::HurwitzRouth`] (`b1 b2 b3 > b3^2 + b1^2 b4`, divided by `K`).
    pub checks: [Check<T>; 2],
}

impl<T: RealField + Copy> HurwitzCheck<T> {
    /// Whether both inequalities hold, i.e. every eigenvalue of [`linearisation`] has a
    /// negative real part.
    pub fn holds(&self) -> bool {
        self.checks.iter().all(Check::holds)
    }

    /// The smallest of `lhs / rhs - 1` over the two inequalities: positive when the test
    /// passes, a scale-free measure of how well.
    pub fn relative_margin(&self) -> T {
        self.checks
            .iter()
            .map(|c| c.lhs / c.rhs - T::one())
            .fold(T::max_value().unwrap_or_else(T::one), T::min)
    }
}

/// The Routh-Hurwitz test of the [`linearisation`] for one joint with torque bound `gamma1`
/// (index `joint`), for positive gains (as [`crate::Gains`] guarantees).
///
/// # Example
/// ```
/// use satrise_core::hurwitz::hurwitz_check;
/// // Satisfies (25) with zeta^2 = 1.5, yet the linearisation is not Hurwitz.
/// assert!(!hurwitz_check(0, 3.0_f64, 0.1, 1.0, 1.0, 1.0).holds());
/// assert!(hurwitz_check(0, 2.0_f64, 1.0, 12.0, 20.0, 12.0).holds());
/// ```
pub fn hurwitz_check<T: RealField + Copy>(
    joint: usize,
    alpha1: T,
    alpha2: T,
    alpha3: T,
    gamma1: T,
    gamma2: T,
) -> HurwitzCheck<T> {
    let (a1, a2, a3, g1, g2) = (alpha1, alpha2, alpha3, gamma1, gamma2);
    let one = T::one();
    let k = g1 * (a1 + a2 + a3 + g2);
    let b1 = g1 + g2;
    HurwitzCheck {
        joint,
        gamma1: g1,
        coefficients: [b1, k, k * (a1 + g2), k * (a1 * g2 + one)],
        checks: [
            Check {
                condition: Condition::HurwitzGamma1,
                lhs: g1,
                rhs: a1,
            },
            Check {
                condition: Condition::HurwitzRouth,
                lhs: k * (a1 + g2) * (g1 - a1),
                rhs: b1 * b1 * (a1 * g2 + one),
            },
        ],
    }
}
