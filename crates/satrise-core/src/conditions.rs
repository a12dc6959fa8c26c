//! The paper's sufficient gain conditions (23)-(26) and lambda (24), beside the
//! Routh-Hurwitz test of the loop's linearisation ([`crate::hurwitz`]), which they do not
//! imply.

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, RealField};

use crate::error::{Condition, GainError, Param};
use crate::gains::{Gains, check_gain};
use crate::hurwitz::{HurwitzCheck, hurwitz_check};

/// Bounds on the plant and the desired trajectory that the conditions need.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds<T> {
    /// `m_lower`: a lower bound on the eigenvalues of `M(q)` over the region of operation (2).
    pub m_lower: T,
    /// `zeta_Nd1 >= ||Nd||` along the trajectory and disturbance (22).
    pub zeta_nd1: T,
    /// `zeta_Nd2 >= ||Nd'||` (22).
    pub zeta_nd2: T,
}

impl<T: RealField + Copy> Bounds<T> {
    /// Validated bounds: `m_lower > 0`, `zeta_Nd1, zeta_Nd2 >= 0`, all finite.
    ///
    /// # Errors
    /// [`GainError::NonFinite`] or [`GainError::OutOfRange`] naming the bound.
    pub fn validate(&self) -> Result<(), GainError> {
        for (v, p, strict) in [
            (self.m_lower, Param::MLower, true),
            (self.zeta_nd1, Param::ZetaNd1, false),
            (self.zeta_nd2, Param::ZetaNd2, false),
        ] {
            if !v.is_finite() {
                return Err(GainError::NonFinite { param: p });
            }
            if v < T::zero() || (strict && v == T::zero()) {
                return Err(GainError::OutOfRange { param: p });
            }
        }
        Ok(())
    }
}

/// One strict inequality `lhs > rhs`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Check<T> {
    /// Which condition.
    pub condition: Condition,
    /// Left-hand side.
    pub lhs: T,
    /// Right-hand side.
    pub rhs: T,
}

impl<T: RealField + Copy> Check<T> {
    /// Whether `lhs > rhs` holds.
    pub fn holds(&self) -> bool {
        self.lhs > self.rhs
    }
    /// `lhs - rhs`: how much the condition holds by (negative when violated).
    pub fn margin(&self) -> T {
        self.lhs - self.rhs
    }
}

/// The outcome of [`check_conditions`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConditionReport<T> {
    /// The five inequalities of (25) and (26), in the paper's order.
    pub checks: [Check<T>; 5],
    /// lambda of (24): positive when (25) holds.
    pub lambda: T,
    /// gamma_a of (23).
    pub gamma_a: T,
    /// gamma_b of (23): the region of attraction (40) grows with it.
    pub gamma_b: T,
    /// The smallest gamma1 (used where a larger gamma1 helps: (23) and (26)).
    pub gamma1_min: T,
    /// The largest gamma1 (used where a larger gamma1 hurts: (25)).
    pub gamma1_max: T,
    /// Whether gamma1 is one number. The paper's proof covers only that case; with per-joint
    /// bounds the report uses the conservative extremes above and is a heuristic check.
    pub uniform_gamma1: bool,
    /// The Routh-Hurwitz test of the linearisation at the origin ([`crate::hurwitz`]) for the
    /// worst joint (the smallest [`HurwitzCheck::relative_margin`]; the first joint on a tie).
    /// Not implied by (23)-(26). Exact for one joint of constant inertia under the `derived`
    /// law; for general plants an indication.
    pub hurwitz: HurwitzCheck<T>,
}

impl<T: RealField + Copy> ConditionReport<T> {
    /// Whether (25) and (26) all hold (then lambda > 0 too). The paper's conditions only:
    /// see [`ConditionReport::all_hold_and_hurwitz`].
    pub fn all_hold(&self) -> bool {
        self.checks.iter().all(Check::holds) && self.lambda > T::zero()
    }

    /// Whether every joint's linearisation passes the Routh-Hurwitz test.
    pub fn is_hurwitz(&self) -> bool {
        self.hurwitz.holds()
    }

    /// Whether (25)-(26) hold and every joint's linearisation is Hurwitz.
    pub fn all_hold_and_hurwitz(&self) -> bool {
        self.all_hold() && self.is_hurwitz()
    }

    /// The check of one condition.
    pub fn get(&self, condition: Condition) -> Option<&Check<T>> {
        self.checks.iter().find(|c| c.condition == condition)
    }
}

/// Evaluates (23)-(26) for `gains`, the plant/trajectory `bounds`, the free constant
/// `zeta > 0` of (24), and the split of (23): `gamma_a = gamma_a_fraction * m_lower *
/// gamma1`, `gamma_b = m_lower * gamma1 - gamma_a`.
///
/// # Errors
/// [`GainError`] for a non-finite or out-of-range `zeta`, `gamma_a_fraction` (must lie in
/// (0, 1)) or bound.
///
/// # Example
/// ```
/// use satrise_core::{Bounds, Gains, check_conditions, nalgebra::U2};
/// let gains = Gains::<f64, U2>::uniform(2.0, 1.0, 12.0, 20.0, 12.0, 2.0).unwrap();
/// let b = Bounds { m_lower: 0.1, zeta_nd1: 10.0, zeta_nd2: 50.0 };
/// let report = check_conditions(&gains, &b, (2.0_f64 / 20.0).sqrt(), 0.5).unwrap();
/// assert!(report.all_hold());
/// assert!(report.lambda > 0.0);
/// assert!(report.is_hurwitz());
///
/// // (25)-(26) hold, but the linearisation is not Hurwitz (gamma1 < alpha1).
/// let bad = Gains::<f64, U2>::uniform(3.0, 0.1, 1.0, 1.0, 1.0, 20.0).unwrap();
/// let report = check_conditions(&bad, &Bounds { m_lower: 1.0, zeta_nd1: 1.0, zeta_nd2: 1.0 }, 1.5_f64.sqrt(), 0.5).unwrap();
/// assert!(report.all_hold() && !report.is_hurwitz());
/// ```
pub fn check_conditions<T: RealField + Copy, D: Dim>(
    gains: &Gains<T, D>,
    bounds: &Bounds<T>,
    zeta: T,
    gamma_a_fraction: T,
) -> Result<ConditionReport<T>, GainError>
where
    DefaultAllocator: Allocator<D>,
{
    bounds.validate()?;
    let zeta = check_gain(zeta, Param::Zeta)?;
    let frac = check_gain(gamma_a_fraction, Param::GammaAFraction)?;
    if frac >= T::one() {
        return Err(GainError::OutOfRange {
            param: Param::GammaAFraction,
        });
    }
    let half = T::one() / (T::one() + T::one());
    let four = (T::one() + T::one()) * (T::one() + T::one());
    let g_min = gains.gamma1_min();
    let g_max = gains.gamma1_max();
    let total = bounds.m_lower * g_min;
    let gamma_a = frac * total;
    let gamma_b = total - gamma_a;
    let z2 = zeta * zeta;
    // Per joint (docs/lyapunov.md, "Per-joint conditions"): (25) is
    // `alpha3_i > 1/2 + gamma1_i^2 zeta^2 / 4` and (26) `beta gamma1_i > zeta_Nd1 +
    // zeta_Nd2 / alpha3_i` for every joint; each check reports the joint with the smallest
    // margin. With one alpha3 that is the joint of gamma1_max for (25) and of gamma1_min for
    // (26), the paper's conservative extremes.
    let mut a3_check: Option<Check<T>> = None;
    let mut beta_check: Option<Check<T>> = None;
    for (&a3, &g1) in gains.alpha3().iter().zip(gains.gamma1().iter()) {
        let a = Check {
            condition: Condition::Alpha3,
            lhs: a3,
            rhs: half + g1 * g1 * z2 / four,
        };
        if a3_check.is_none_or(|c| a.margin() < c.margin()) {
            a3_check = Some(a);
        }
        let b = Check {
            condition: Condition::Beta,
            lhs: gains.beta() * g1,
            rhs: bounds.zeta_nd1 + bounds.zeta_nd2 / a3,
        };
        if beta_check.is_none_or(|c| b.margin() < c.margin()) {
            beta_check = Some(b);
        }
    }
    let a3_check = a3_check.unwrap_or(Check {
        condition: Condition::Alpha3,
        lhs: gains.alpha3_min(),
        rhs: half + g_max * g_max * z2 / four,
    });
    let beta_check = beta_check.unwrap_or(Check {
        condition: Condition::Beta,
        lhs: gains.beta() * g_min,
        rhs: bounds.zeta_nd1 + bounds.zeta_nd2 / gains.alpha3_min(),
    });
    let checks = [
        Check {
            condition: Condition::Alpha1,
            lhs: gains.alpha1(),
            rhs: half,
        },
        Check {
            condition: Condition::Alpha2,
            lhs: gains.alpha2(),
            rhs: T::zero(),
        },
        a3_check,
        // (25) per joint, `gamma2_i > 1/zeta^2` (docs/reproduction.md, "A per-joint
        // gamma2"): the smallest gamma2 binds.
        Check {
            condition: Condition::Gamma2,
            lhs: gains.gamma2_min(),
            rhs: T::one() / z2,
        },
        beta_check,
    ];
    let two = T::one() + T::one();
    let lambda = (gains.alpha1() - half)
        .min(two * gains.alpha2() + gains.alpha3_min())
        .min(a3_check.margin())
        .min(gains.gamma2_min() - T::one() / z2)
        .min(gamma_a);
    Ok(ConditionReport {
        checks,
        lambda,
        gamma_a,
        gamma_b,
        gamma1_min: g_min,
        gamma1_max: g_max,
        uniform_gamma1: gains.is_uniform(),
        hurwitz: worst_hurwitz(gains),
    })
}

/// The Routh-Hurwitz test of the joint with the smallest relative margin.
fn worst_hurwitz<T: RealField + Copy, D: Dim>(gains: &Gains<T, D>) -> HurwitzCheck<T>
where
    DefaultAllocator: Allocator<D>,
{
    let test = |joint, a3, g1, g2| hurwitz_check(joint, gains.alpha1(), gains.alpha2(), a3, g1, g2);
    let mut worst = test(
        0,
        gains.alpha3_min(),
        gains.gamma1_min(),
        gains.gamma2_min(),
    );
    let mut first = true;
    for (joint, ((&a3, &g1), &g2)) in gains
        .alpha3()
        .iter()
        .zip(gains.gamma1().iter())
        .zip(gains.gamma2().iter())
        .enumerate()
    {
        let h = test(joint, a3, g1, g2);
        if first || h.relative_margin() < worst.relative_margin() {
            worst = h;
            first = false;
        }
    }
    worst
}
