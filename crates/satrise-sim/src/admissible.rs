//! Whether saturated RISE gains are admissible on a scenario: the paper's conditions
//! (23)-(26) for the scenario's estimated bounds, at some zeta, and the Routh-Hurwitz test
//! of the linearisation ([`satrise_core::hurwitz`]). `satrise gains --scenario` estimates
//! the same bounds; `satrise tune` rejects candidates that fail ([`crate::tune`]).

use nalgebra::{DVector, Dim};
use satrise_core::{Bounds, ConditionReport, Gains, check_conditions};

use crate::scenario::Built;

/// The safety factor on the estimated bounds that `satrise gains --scenario` uses by
/// default: `m_lower / 1.2`, `zeta_Nd1 * 1.2`, `zeta_Nd2 * 1.2`.
pub const SAFETY: f64 = 1.2;

/// Bounds from a built scenario: `m_lower` over the box spanned by `q0 +- 1` rad and the
/// desired trajectory's samples (+- 0.1 rad), `zeta_Nd1/2` along the trajectory and the
/// disturbance over the run; `m_lower` divided by `safety`, the zetas multiplied by it.
/// `None` when `M(q)` cannot be sampled over that region.
pub fn scenario_bounds(built: &Built, safety: f64) -> Option<Bounds<f64>> {
    use crate::bounds::{estimate_m_lower, estimate_nd_bounds};
    use crate::plant::Plant as _;
    use crate::trajectory::{Trajectory as _, TrajectorySample};
    let n = built.plant.dof();
    let mut lower = &built.options.q0 - DVector::from_element(n, 1.0);
    let mut upper = &built.options.q0 + DVector::from_element(n, 1.0);
    let mut sample = TrajectorySample::new(n);
    let duration = built.options.duration;
    for k in 0..=1000 {
        built
            .trajectory
            .eval(duration * f64::from(k) / 1000.0, &mut sample);
        lower.zip_apply(&sample.q, |l, q| *l = l.min(q - 0.1));
        upper.zip_apply(&sample.q, |u, q| *u = u.max(q + 0.1));
    }
    let m_lower = estimate_m_lower(&built.plant, &lower, &upper, 2000, 1)?;
    let (z1, z2) = estimate_nd_bounds(
        &built.plant,
        &built.trajectory,
        &built.disturbance,
        duration,
        1e-3,
    );
    let s = safety.max(1.0);
    Some(Bounds {
        m_lower: m_lower / s,
        zeta_nd1: z1 * s,
        zeta_nd2: z2 * s,
    })
}

/// The zeta of (24) at which `gains` are checked: (25) needs `1 / gamma2_i < zeta^2 <
/// 4 (alpha3_i - 1/2) / gamma1_i^2` on every joint; this is the geometric mean of that
/// interval's ends (as `satrise gains --check` picks it), or `None` when the interval is
/// empty (then no zeta satisfies both alpha3's and gamma2's conditions).
pub fn zeta_for<D: Dim>(gains: &Gains<f64, D>) -> Option<f64>
where
    nalgebra::DefaultAllocator: nalgebra::allocator::Allocator<D>,
{
    let upper = alpha3_upper(gains);
    let lower = 1.0 / gains.gamma2_min();
    (upper > lower && upper.is_finite()).then(|| (upper * lower).sqrt().sqrt())
}

/// `min_i 4 (alpha3_i - 1/2) / gamma1_i^2`, the upper end of (25)'s interval for zeta^2.
fn alpha3_upper<D: Dim>(gains: &Gains<f64, D>) -> f64
where
    nalgebra::DefaultAllocator: nalgebra::allocator::Allocator<D>,
{
    gains
        .alpha3()
        .iter()
        .zip(gains.gamma1().iter())
        .map(|(&a3, &g1)| 4.0 * (a3 - 0.5) / (g1 * g1))
        .fold(f64::INFINITY, f64::min)
}

/// The verdict on one set of gains.
#[derive(Debug, Clone, PartialEq)]
pub struct Admissibility {
    /// The zeta checked ([`zeta_for`]), `None` if none can satisfy (25).
    pub zeta: Option<f64>,
    /// The conditions at that zeta (`None` without a zeta or for invalid bounds).
    pub report: Option<ConditionReport<f64>>,
    /// How far from admissible, 0 when admissible: the sum of each failed inequality's
    /// relative shortfall `(rhs - lhs) / max(|rhs|, 1)` (the Hurwitz test's as
    /// `-relative_margin`), or the relative shortfall of `4 (alpha3_i - 1/2) gamma2 /
    /// gamma1_i^2 > 1` on the worst joint when there is no zeta. Graded so that an optimiser penalised by it
    /// is led back towards admissible gains.
    pub violation: f64,
}

impl Admissibility {
    /// Whether (23)-(26) hold at [`Admissibility::zeta`] and the linearisation is Hurwitz.
    pub fn holds(&self) -> bool {
        self.report
            .as_ref()
            .is_some_and(ConditionReport::all_hold_and_hurwitz)
    }

    /// What fails, in words (empty when admissible).
    pub fn failures(&self) -> String {
        let Some(r) = &self.report else {
            return if self.zeta.is_none() {
                "no zeta satisfies (25): (alpha3_i - 1/2) gamma2 <= gamma1_i^2 / 4 on a joint"
                    .to_string()
            } else {
                "the bounds are invalid".to_string()
            };
        };
        let mut out: Vec<String> = r
            .checks
            .iter()
            .filter(|c| !c.holds())
            .map(|c| format!("{:?} ({} <= {})", c.condition, c.lhs, c.rhs))
            .collect();
        if r.lambda.is_nan() || r.lambda <= 0.0 {
            out.push(format!("lambda = {} <= 0", r.lambda));
        }
        if !r.is_hurwitz() {
            out.push(format!(
                "the linearisation of joint {} is not Hurwitz",
                r.hurwitz.joint
            ));
        }
        out.join("; ")
    }
}

/// Checks `gains` against (23)-(26) for `bounds` and the Hurwitz test (see the module docs).
pub fn check<D: Dim>(gains: &Gains<f64, D>, bounds: &Bounds<f64>) -> Admissibility
where
    nalgebra::DefaultAllocator: nalgebra::allocator::Allocator<D>,
{
    let shortfall = |lhs: f64, rhs: f64| ((rhs - lhs) / rhs.abs().max(1.0)).max(0.0);
    let Some(zeta) = zeta_for(gains) else {
        // (25)'s interval is empty: 4 (alpha3_i - 1/2) gamma2_j / gamma1_i^2 <= 1 for some
        // joints i, j (gamma2_min binds).
        let lhs = alpha3_upper(gains) * gains.gamma2_min();
        let rhs = 1.0;
        return Admissibility {
            zeta: None,
            report: None,
            violation: shortfall(lhs, rhs).max(f64::EPSILON),
        };
    };
    let Ok(report) = check_conditions(gains, bounds, zeta, 0.5) else {
        return Admissibility {
            zeta: Some(zeta),
            report: None,
            violation: 1.0,
        };
    };
    let mut violation: f64 = report.checks.iter().map(|c| shortfall(c.lhs, c.rhs)).sum();
    violation += (-report.hurwitz.relative_margin()).max(0.0);
    if !report.all_hold_and_hurwitz() {
        // A boundary case (an inequality met with equality) is still a failure.
        violation = violation.max(f64::EPSILON);
    }
    Admissibility {
        zeta: Some(zeta),
        report: Some(report),
        violation: if violation.is_finite() {
            violation
        } else {
            1e6
        },
    }
}
