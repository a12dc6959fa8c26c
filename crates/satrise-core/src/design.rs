//! A gain designer: from torque limits and bounds to gains that satisfy (25)-(26) and make
//! every joint's linearisation Hurwitz ([`crate::hurwitz`]).

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OVector, RealField};

use crate::conditions::{Bounds, ConditionReport, check_conditions};
use crate::error::{Condition, GainError, Param};
use crate::gains::{Gains, check_gain, check_gains};

/// What the designer is given besides the torque limits. Any gain left `None` is chosen;
/// a gain fixed by the caller is kept and checked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DesignSpec<T> {
    /// Plant and trajectory bounds (2), (22).
    pub bounds: Bounds<T>,
    /// The free constant zeta of (24); `None` lets the designer choose it.
    pub zeta: Option<T>,
    /// Safety factor `> 1`: every chosen gain exceeds its condition's right-hand side by this
    /// factor (default 1.5).
    pub margin: T,
    /// The split of (23), `gamma_a = fraction * m_lower * gamma1` (default 1/2).
    pub gamma_a_fraction: T,
    /// Fixed alpha1, or `None` (chosen as `max(2, margin / 2)`: a convergence rate, free;
    /// lowered to `sqrt(gamma1_min / 2)` when that is not below `gamma1_min / margin`, since
    /// the linearisation is Hurwitz only if `gamma1 > alpha1`).
    pub alpha1: Option<T>,
    /// Fixed alpha2, or `None` (chosen as 1; when alpha3 is fixed or shared, raised until every
    /// joint's linearisation passes the second Routh-Hurwitz inequality with the margin).
    pub alpha2: Option<T>,
    /// Fixed alpha3 (the same on every joint), or `None` (chosen for each joint from its own
    /// gamma1 by (25) per joint, then raised for that joint's Routh-Hurwitz test).
    pub alpha3: Option<T>,
    /// Fixed gamma2, or `None` (chosen from (25)).
    pub gamma2: Option<T>,
    /// Fixed beta, or `None` (chosen from (26)).
    pub beta: Option<T>,
    /// A torque-ripple budget `(budget, period)`: at most `budget` N m peak to peak on every
    /// joint at control period `period` s ([`crate::ripple`]). beta is then chosen as large
    /// as the margin asks but no larger than the budget allows (still above (26)'s
    /// right-hand side), or [`GainError::RippleBudget`] when (26) alone exceeds the budget.
    pub ripple: Option<(T, T)>,
    /// Whether a free alpha3 may differ between joints (default `true`); `false` chooses one
    /// alpha3 for every joint, from `gamma1_max` (the paper's shared `a3`; the C ABI's gains
    /// struct holds one alpha3).
    pub per_joint_alpha3: bool,
}

impl<T: RealField + Copy> DesignSpec<T> {
    /// A spec that lets the designer choose every gain and zeta, with margin 1.5.
    pub fn new(bounds: Bounds<T>) -> Self {
        let one = T::one();
        let half = one / (one + one);
        Self {
            bounds,
            zeta: None,
            margin: one + half,
            gamma_a_fraction: half,
            alpha1: None,
            alpha2: None,
            alpha3: None,
            gamma2: None,
            beta: None,
            ripple: None,
            per_joint_alpha3: true,
        }
    }
}

/// The designer's result.
#[derive(Debug, Clone, PartialEq)]
pub struct Design<T: RealField + Copy, D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    /// Gains satisfying (25) and (26) whose linearisation is Hurwitz on every joint.
    pub gains: Gains<T, D>,
    /// The zeta used.
    pub zeta: T,
    /// The conditions evaluated for `gains` and `zeta` (all hold).
    pub report: ConditionReport<T>,
}

/// alpha1 for the first Routh-Hurwitz inequality `gamma1_i > alpha1` on every joint: the
/// caller's, or `max(2, margin / 2)` when `margin` times it is below the smallest `gamma1`, else
/// `sqrt(gamma1_min / 2)` (between 1/2 and `gamma1_min` when `gamma1_min > 1/2`).
fn hurwitz_alpha1<T: RealField + Copy, D: Dim>(
    gamma1: &OVector<T, D>,
    fixed: Option<T>,
    margin: T,
) -> Result<T, GainError>
where
    DefaultAllocator: Allocator<D>,
{
    let one = T::one();
    let half = one / (one + one);
    let mut joint = 0;
    let mut g_min = T::zero();
    for (i, &x) in gamma1.iter().enumerate() {
        if i == 0 || x < g_min {
            joint = i;
            g_min = x;
        }
    }
    let err = GainError::NotHurwitz {
        joint,
        condition: Condition::HurwitzGamma1,
    };
    let a1 = match fixed {
        Some(a1) => a1,
        None if g_min <= half => return Err(err),
        None => {
            let default = (one + one).max(margin * half);
            if default * margin < g_min {
                default
            } else {
                (half * g_min).sqrt()
            }
        }
    };
    if a1 >= g_min { Err(err) } else { Ok(a1) }
}

/// The smallest `alpha2 + alpha3_i` for which the second Routh-Hurwitz inequality
/// `K (a1 + g2)(g1 - a1) > (g1 + g2)^2 (a1 g2 + 1)`, `K = g1 (a1 + a2 + a3 + g2)`, holds on
/// joint `i` (`gamma1_i > alpha1` given), one entry per joint.
fn hurwitz_sums<T: RealField + Copy, D: Dim>(gamma1: &OVector<T, D>, a1: T, g2: T) -> OVector<T, D>
where
    DefaultAllocator: Allocator<D>,
{
    let one = T::one();
    gamma1.map(|g1| {
        let k_min = (g1 + g2) * (g1 + g2) * (a1 * g2 + one) / ((a1 + g2) * (g1 - a1));
        (k_min / g1 - a1 - g2).max(T::zero())
    })
}

/// Raises alpha2 or alpha3 (see [`design_gains`]) until every joint's linearisation passes the
/// second Routh-Hurwitz inequality with the margin; `fixed` says which the caller fixed.
fn raise_for_hurwitz<T: RealField + Copy, D: Dim>(
    gamma1: &OVector<T, D>,
    a1: T,
    g2: T,
    spec: &DesignSpec<T>,
    fixed: (Option<T>, Option<T>),
    a2: &mut T,
    a3: &mut OVector<T, D>,
) -> Result<(), GainError>
where
    DefaultAllocator: Allocator<D>,
{
    let margin = spec.margin;
    let need = hurwitz_sums(gamma1, a1, g2);
    match fixed {
        // alpha3 free per joint: each joint's alpha3 raised as that joint needs (raising the
        // shared alpha2 instead would take every other joint further from a certificate,
        // which needs gamma1_i > alpha1 + alpha2 + alpha3_i).
        (_, None) if spec.per_joint_alpha3 => {
            a3.zip_apply(&need, |x, n| *x = x.max(margin * n - *a2));
        }
        // alpha2 free: raised (it is shared) until every joint has the margin.
        (None, _) => {
            for (&n, &x) in need.iter().zip(a3.iter()) {
                *a2 = a2.max(margin * n - x);
            }
        }
        // alpha2 fixed, one shared alpha3: raised as the neediest joint needs.
        (Some(_), None) => {
            let shared = need
                .iter()
                .zip(a3.iter())
                .fold(T::zero(), |s, (&n, &x)| s.max(x.max(margin * n - *a2)));
            a3.fill(shared);
        }
        (Some(_), Some(_)) => {
            for (joint, (&n, &x)) in need.iter().zip(a3.iter()).enumerate() {
                if *a2 + x <= n {
                    return Err(GainError::NotHurwitz {
                        joint,
                        condition: Condition::HurwitzRouth,
                    });
                }
            }
        }
    }
    Ok(())
}

fn opt<T: RealField + Copy>(v: Option<T>, param: Param) -> Result<Option<T>, GainError> {
    v.map(|x| check_gain(x, param)).transpose()
}

/// Designs gains for the torque limits `gamma1` (one per joint, `|u_i| <= gamma1_i`).
///
/// With zeta free, it takes `zeta = sqrt(2 / gamma1_max)`, which minimises the sum of the
/// smallest admissible `alpha3` and `gamma2` (both then near `margin * gamma1_max / 2`).
/// With `alpha3` (or `gamma2`) fixed, zeta is chosen so that the fixed gain satisfies its
/// condition with the margin; with both fixed, zeta is the geometric mean of the admissible
/// interval `(1/gamma2, 4 (alpha3 - 1/2) / gamma1^2)`.
///
/// (23)-(26) do not make the loop locally stable, so the designer also makes every joint's
/// linearisation Hurwitz ([`crate::hurwitz`]): `alpha1 < gamma1_i` for every joint, and
/// `alpha2 + alpha3` at least `margin` times the smallest sum for which the second Routh-Hurwitz
/// inequality holds on each joint (`K` grows with it, the right side does not). It raises
/// each joint's own `alpha3` when alpha3 is free and per joint, else `alpha2` when free, else
/// the shared `alpha3`.
///
/// A free `alpha3` is per joint (docs/lyapunov.md, "Per-joint conditions"):
/// `alpha3_i = margin (1/2 + gamma1_i^2 zeta^2 / 4)`, so that a light joint keeps a small
/// `alpha3_i` (a certificate needs `gamma1_i > alpha1 + alpha2 + alpha3_i`, see
/// `satrise_sim::certificate`), and beta satisfies (26) on every joint.
///
/// # Errors
/// [`GainError::NonFinite`], [`GainError::OutOfRange`] or [`GainError::DimensionMismatch`]
/// for bad inputs; [`GainError::Infeasible`] naming the condition that no gains can satisfy
/// with the values the caller fixed (for example `alpha3 <= 1/2`, or a fixed `alpha3` and
/// `gamma2` with `4 gamma2 (alpha3 - 1/2) <= gamma1_max^2`); [`GainError::NotHurwitz`]
/// naming the joint and the Routh-Hurwitz inequality when no gains make its linearisation
/// Hurwitz (a `gamma1 <= 1/2`, a fixed `alpha1 >= gamma1`, or fixed `alpha2` and `alpha3`
/// too small).
///
/// # Example
/// ```
/// use satrise_core::{Bounds, DesignSpec, design_gains, nalgebra::Vector2};
/// let spec = DesignSpec::new(Bounds { m_lower: 0.15, zeta_nd1: 20.0, zeta_nd2: 60.0 });
/// let d = design_gains(Vector2::new(60.0, 15.0), &spec).unwrap();
/// assert!(d.report.all_hold() && d.report.is_hurwitz());
///
/// // A torque bound of 0.4 admits no alpha1 with gamma1 > alpha1 > 1/2.
/// let err = design_gains(Vector2::new(60.0, 0.4), &spec).unwrap_err();
/// assert!(err.to_string().contains("joint 1"));
/// ```
pub fn design_gains<T: RealField + Copy, D: Dim>(
    gamma1: OVector<T, D>,
    spec: &DesignSpec<T>,
) -> Result<Design<T, D>, GainError>
where
    DefaultAllocator: Allocator<D>,
{
    spec.bounds.validate()?;
    check_gains(&gamma1, gamma1.len(), Param::Gamma1)?;
    let margin = check_gain(spec.margin, Param::Margin)?;
    if margin <= T::one() {
        return Err(GainError::OutOfRange {
            param: Param::Margin,
        });
    }
    let frac = check_gain(spec.gamma_a_fraction, Param::GammaAFraction)?;
    if frac >= T::one() {
        return Err(GainError::OutOfRange {
            param: Param::GammaAFraction,
        });
    }
    let fixed_a1 = opt(spec.alpha1, Param::Alpha1)?;
    let fixed_a2 = opt(spec.alpha2, Param::Alpha2)?;
    let fixed_a3 = opt(spec.alpha3, Param::Alpha3)?;
    let fixed_g2 = opt(spec.gamma2, Param::Gamma2)?;
    let fixed_beta = opt(spec.beta, Param::Beta)?;
    let fixed_zeta = opt(spec.zeta, Param::Zeta)?;

    let one = T::one();
    let two = one + one;
    let half = one / two;
    let four = two * two;
    let g_max = gamma1.iter().copied().fold(T::zero(), T::max);
    let g_min = gamma1.iter().copied().fold(g_max, T::min);
    let infeasible = |condition| GainError::Infeasible { condition };

    // zeta^2 from what is fixed.
    let zeta2 = match (fixed_zeta, fixed_a3, fixed_g2) {
        (Some(z), _, _) => z * z,
        (None, Some(a3), Some(g2)) => {
            let upper = four * (a3 - half) / (g_max * g_max);
            let lower = one / g2;
            if a3 <= half || upper <= lower {
                return Err(infeasible(Condition::Alpha3));
            }
            (upper * lower).sqrt()
        }
        (None, Some(a3), None) => {
            if a3 <= half * margin {
                return Err(infeasible(Condition::Alpha3));
            }
            // a3 = margin (1/2 + g^2 z^2 / 4)  =>  z^2 = 4 (a3 / margin - 1/2) / g^2.
            four * (a3 / margin - half) / (g_max * g_max)
        }
        (None, None, Some(g2)) => margin / g2,
        (None, None, None) => two / g_max,
    };
    let zeta = zeta2.sqrt();
    if !(zeta.is_finite() && zeta > T::zero()) {
        return Err(GainError::NonFinite { param: Param::Zeta });
    }
    let a1 = hurwitz_alpha1(&gamma1, fixed_a1, margin)?;
    let mut a2 = fixed_a2.unwrap_or(one);
    // (25) per joint (docs/lyapunov.md, "Per-joint conditions"): a free alpha3 is chosen for
    // each joint from its own gamma1_i; a fixed one is the same on every joint.
    let mut a3 = match fixed_a3 {
        Some(a3) => gamma1.map(|_| a3),
        None if spec.per_joint_alpha3 => gamma1.map(|g1| margin * (half + g1 * g1 * zeta2 / four)),
        None => gamma1.map(|_| margin * (half + g_max * g_max * zeta2 / four)),
    };
    let g2 = fixed_g2.unwrap_or_else(|| margin / zeta2);
    raise_for_hurwitz(
        &gamma1,
        a1,
        g2,
        spec,
        (fixed_a2, fixed_a3),
        &mut a2,
        &mut a3,
    )?;
    // (26) per joint: beta gamma1_i > zeta_Nd1 + zeta_Nd2 / alpha3_i; beta from the joint
    // that needs the largest (with one alpha3, the joint of gamma1_min).
    let mut beta_rhs =
        spec.bounds.zeta_nd1 + spec.bounds.zeta_nd2 / a3.iter().copied().fold(g_max, T::min);
    let mut beta_g1 = g_min;
    for (first, (&x, &g)) in a3
        .iter()
        .zip(gamma1.iter())
        .enumerate()
        .map(|(i, p)| (i == 0, p))
    {
        let rhs = spec.bounds.zeta_nd1 + spec.bounds.zeta_nd2 / x;
        if first || rhs / g > beta_rhs / beta_g1 {
            beta_rhs = rhs;
            beta_g1 = g;
        }
    }
    let beta = choose_beta(spec, &gamma1, beta_rhs, beta_g1, fixed_beta)?;
    let gains = Gains::new(a1, a2, a1, gamma1, g2, beta)?.with_alpha3(a3)?;
    let report = check_conditions(&gains, &spec.bounds, zeta, frac)?;
    if let Some(c) = report.checks.iter().find(|c| !c.holds()) {
        return Err(infeasible(c.condition));
    }
    if let Some(c) = report.hurwitz.checks.iter().find(|c| !c.holds()) {
        return Err(GainError::NotHurwitz {
            joint: report.hurwitz.joint,
            condition: c.condition,
        });
    }
    Ok(Design {
        gains,
        zeta,
        report,
    })
}

/// beta from (26) with the margin (or the caller's), lowered to the torque-ripple budget's
/// largest beta when one is given ([`crate::ripple`]); [`GainError::RippleBudget`] when that
/// is not above (26)'s right-hand side `beta_rhs / g_min` (or below a fixed beta).
fn choose_beta<T: RealField + Copy, D: Dim>(
    spec: &DesignSpec<T>,
    gamma1: &OVector<T, D>,
    beta_rhs: T,
    g_min: T,
    fixed_beta: Option<T>,
) -> Result<T, GainError>
where
    DefaultAllocator: Allocator<D>,
{
    let margin = spec.margin;
    let beta = fixed_beta.unwrap_or_else(|| {
        if beta_rhs > T::zero() {
            margin * beta_rhs / g_min
        } else {
            T::one()
        }
    });
    let Some((budget, period)) = spec.ripple else {
        return Ok(beta);
    };
    let budget = check_gain(budget, Param::RippleBudget)?;
    let period = check_gain(period, Param::Period)?;
    let g_max = gamma1.iter().fold(T::zero(), |m, &g| m.max(g));
    let beta_max = crate::ripple::beta_for_ripple(g_max, budget, period);
    if beta <= beta_max {
        Ok(beta)
    } else if fixed_beta.is_some() || beta_max * g_min <= beta_rhs {
        // (26) is strict: beta must stay above its right-hand side.
        Err(GainError::RippleBudget)
    } else {
        Ok(beta_max)
    }
}
