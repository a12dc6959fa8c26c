//! A gain designer: from torque limits and bounds to gains that satisfy (25)-(26).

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
    /// Fixed alpha1, or `None` (chosen as `max(2, margin / 2)`: a convergence rate, free).
    pub alpha1: Option<T>,
    /// Fixed alpha2, or `None` (chosen as 1: free).
    pub alpha2: Option<T>,
    /// Fixed alpha3, or `None` (chosen from (25)).
    pub alpha3: Option<T>,
    /// Fixed gamma2, or `None` (chosen from (25)).
    pub gamma2: Option<T>,
    /// Fixed beta, or `None` (chosen from (26)).
    pub beta: Option<T>,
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
        }
    }
}

/// The designer's result.
#[derive(Debug, Clone, PartialEq)]
pub struct Design<T: RealField + Copy, D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    /// Gains satisfying (25) and (26).
    pub gains: Gains<T, D>,
    /// The zeta used.
    pub zeta: T,
    /// The conditions evaluated for `gains` and `zeta` (all hold).
    pub report: ConditionReport<T>,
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
/// # Errors
/// [`GainError::NonFinite`], [`GainError::OutOfRange`] or [`GainError::DimensionMismatch`]
/// for bad inputs; [`GainError::Infeasible`] naming the condition that no gains can satisfy
/// with the values the caller fixed (for example `alpha3 <= 1/2`, or a fixed `alpha3` and
/// `gamma2` with `4 gamma2 (alpha3 - 1/2) <= gamma1_max^2`).
///
/// # Example
/// ```
/// use satrise_core::{Bounds, DesignSpec, design_gains, nalgebra::Vector2};
/// let spec = DesignSpec::new(Bounds { m_lower: 0.15, zeta_nd1: 20.0, zeta_nd2: 60.0 });
/// let d = design_gains(Vector2::new(60.0, 15.0), &spec).unwrap();
/// assert!(d.report.all_hold());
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
    let a1 = fixed_a1.unwrap_or_else(|| (two).max(margin * half));
    let a2 = fixed_a2.unwrap_or(one);
    let a3 = fixed_a3.unwrap_or_else(|| margin * (half + g_max * g_max * zeta2 / four));
    let g2 = fixed_g2.unwrap_or_else(|| margin / zeta2);
    let beta_rhs = spec.bounds.zeta_nd1 + spec.bounds.zeta_nd2 / a3;
    let beta = fixed_beta.unwrap_or_else(|| {
        if beta_rhs > T::zero() {
            margin * beta_rhs / g_min
        } else {
            one
        }
    });
    let gains = Gains::new(a1, a2, a3, gamma1, g2, beta)?;
    let report = check_conditions(&gains, &spec.bounds, zeta, frac)?;
    if let Some(c) = report.checks.iter().find(|c| !c.holds()) {
        return Err(infeasible(c.condition));
    }
    Ok(Design {
        gains,
        zeta,
        report,
    })
}
