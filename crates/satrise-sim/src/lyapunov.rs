//! `V_L'` near the origin: whether the paper's Lyapunov function (31) can decrease at all for
//! given gains, on the simplest instance of the plant (1).
//!
//! Take one joint of constant inertia `m` with `Vm = 0`, `G = 0`, `F = 0`, under the
//! `derived` law with the model known. Then `Nd` and `beta` cancel out of `V_L'` exactly
//! ((34)-(35): the `P'` of (29) removes them), so `V_L'` is a function of `z = (e1, e2, s, r)`
//! alone, the same for every trajectory and disturbance. Near `z = 0`,
//!
//! ```text
//! V_L  = 1/2 z' D z + O(|z|^4),   D = diag(1, 2, 1, m)          (P left out: its part cancels)
//! V_L' = z' Q z + O(|z|^3)
//! Q    = [ -a1            1/2              0            c1/2      ]
//!        [  1/2     -(2 a2 + 2 a3)     -g1/2            c2/2      ]
//!        [  0           -g1/2            -g2            c3/2      ]
//!        [  c1/2         c2/2            c3/2     -m (g1 - c4)    ]
//! c1 = m (a1^3 - 2 a1 - g2)          c2 = m (1 - a1^2 - (a1 + a2 + a3)(a2 + a3)) + 2
//! c3 = m (a1^2 - 1 + a1 g2 + g2^2)   c4 = a1 + a2 + a3
//! ```
//!
//! where the `c`s are the linear part of `N~` (18). The largest `V_L'/V_L` over directions is
//! `2 mu`, `mu` the largest eigenvalue of `D^-1/2 Q D^-1/2` ([`origin_rate`]). If it is
//! positive, `V_L` increases at states arbitrarily close to the origin: then no bound `rho` of
//! (20) makes the right side of (38) negative near the origin, the domain `D` of (30) contains
//! no neighbourhood of it, and the theorem says nothing about that plant.
//!
//! It is positive for every gain set satisfying (25) once `m > 0.1564` (SI units; (25) adds
//! `1/2` to `gamma1^2 zeta^2 / 4`, so the conditions are not invariant to the choice of
//! units). That supremum comes from the full `Q`, maximised over the gains by the test
//! `tests/inertia_supremum_of_a_decreasing_v_l.rs`; it is approached at the boundary of (25)
//! (`a1 -> 1/2`, `a2 -> 0`, `4 g2 (a3 - 1/2) -> g1^2`, `g1 = 3.82`, `g2 = 1.94`) and not
//! attained. A weaker bound, `0.619`, follows by hand from the 2x2 minor on `(s, r)`, which
//! must be `>= 0`:
//! `4 g2 m (g1 - c4) >= c3^2`. Now (25) gives `g2 > 1/zeta^2 > g1^2 / (4 (a3 - 1/2))`, and with
//! `d = g1 - c4 > 0`, `g1 > d + 1 + (a3 - 1/2)`, so `g2 > d + 1` by AM-GM; and
//! `c3 / m > g2^2 + g2/2 - 3/4` since `a1 > 1/2`. The minor then needs
//! `m < 4 g2 (g2 - 1) / (g2^2 + g2/2 - 3/4)^2`, whose maximum over `g2 > 1` is `0.619`
//! (at `g2 = 1.34`). The crate's tests check this against the [`crate::monitor`] on simulated
//! runs; `docs/lyapunov.md` has the numbers.
//!
//! For a general plant (configuration-dependent `M`, `Vm`, `G`, `F`) `N~` has more terms, so
//! [`origin_rate`] at the extreme eigenvalues of `M` is an indication there, not a proof.

use nalgebra::{Dyn, Matrix4, SymmetricEigen};
use satrise_core::Gains;

/// The largest `V_L' / V_L` over directions at the origin, for one joint of constant inertia
/// `inertia` (kg m^2) with no Coriolis, gravity or friction, under the `derived` law with gains
/// `alpha1`, `alpha2`, `alpha3`, `gamma1`, `gamma2` (see the [module docs](self)).
///
/// Negative: `V_L` decreases near the origin at least that fast (per second, relative).
/// Positive: `V_L` increases at states arbitrarily close to the origin, whatever `beta`,
/// trajectory or disturbance. Non-finite or non-positive inputs give `NaN`.
///
/// # Example
/// ```
/// use satrise_sim::lyapunov::origin_rate;
///
/// // Gains satisfying (25) on a 1 kg m^2 joint: V_L can rise near the origin.
/// assert!(origin_rate(1.0, 0.1, 7.0, 100.0, 450.0, 1.0) > 0.0);
/// // On a 0.01 kg m^2 joint these gains, which also satisfy (25), make V_L decrease.
/// assert!(origin_rate(2.0, 0.01, 8.0, 15.0, 8.5, 0.01) < 0.0);
/// ```
#[must_use]
pub fn origin_rate(
    alpha1: f64,
    alpha2: f64,
    alpha3: f64,
    gamma1: f64,
    gamma2: f64,
    inertia: f64,
) -> f64 {
    let (a1, a2, a3, g1, g2, m) = (alpha1, alpha2, alpha3, gamma1, gamma2, inertia);
    let all = [a1, a2, a3, g1, g2, m];
    if !all.iter().all(|v| v.is_finite() && *v > 0.0) {
        return f64::NAN;
    }
    let c1 = m * (a1 * a1 * a1 - 2.0 * a1 - g2);
    let c2 = m * (1.0 - a1 * a1 - (a1 + a2 + a3) * (a2 + a3)) + 2.0;
    let c3 = m * (a1 * a1 - 1.0 + a1 * g2 + g2 * g2);
    let c4 = a1 + a2 + a3;
    #[rustfmt::skip]
    let q = Matrix4::new(
        -a1,       0.5,                 0.0,      0.5 * c1,
        0.5,       -2.0 * (a2 + a3),    -0.5 * g1, 0.5 * c2,
        0.0,       -0.5 * g1,           -g2,      0.5 * c3,
        0.5 * c1,  0.5 * c2,            0.5 * c3, -m * (g1 - c4),
    );
    // D^-1/2 Q D^-1/2 with D = diag(1, 2, 1, m).
    let scale = [1.0, core::f64::consts::FRAC_1_SQRT_2, 1.0, 1.0 / m.sqrt()];
    let scaled = Matrix4::from_fn(|i, j| {
        let (si, sj) = (
            scale.get(i).copied().unwrap_or(1.0),
            scale.get(j).copied().unwrap_or(1.0),
        );
        q.get((i, j)).copied().unwrap_or(0.0) * si * sj
    });
    2.0 * SymmetricEigen::new(scaled).eigenvalues.max()
}

/// [`origin_rate`] for `gains` at `inertia`, the largest over the joints' `gamma1` (the
/// worst joint). `NaN` for a non-positive or non-finite `inertia`.
///
/// # Example
/// ```
/// use nalgebra::DVector;
/// use satrise_core::Gains;
/// use satrise_sim::lyapunov::{origin_rate, origin_rate_of};
///
/// let g = Gains::new(2.0, 0.01, 8.0, DVector::from_vec(vec![15.0, 12.0]), 8.5, 0.02).unwrap();
/// let worst = origin_rate_of(&g, 0.01);
/// assert_eq!(worst, origin_rate(2.0, 0.01, 8.0, 15.0, 8.5, 0.01).max(origin_rate(2.0, 0.01, 8.0, 12.0, 8.5, 0.01)));
/// ```
#[must_use]
pub fn origin_rate_of(gains: &Gains<f64, Dyn>, inertia: f64) -> f64 {
    gains
        .gamma1()
        .iter()
        .zip(gains.alpha3().iter())
        .zip(gains.gamma2().iter())
        .map(|((&g1, &a3), &g2)| origin_rate(gains.alpha1(), gains.alpha2(), a3, g1, g2, inertia))
        .fold(f64::NAN, f64::max)
}
