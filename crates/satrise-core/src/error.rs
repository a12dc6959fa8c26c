//! Typed errors of the core. Small `Copy` enums, `core::error::Error`, no allocation.

use core::fmt;

/// The inputs of one controller update, named in errors.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Input {
    /// Measured joint positions `q`.
    Q,
    /// Measured joint velocities `q'`.
    QDot,
    /// Desired joint positions `qd`.
    Qd,
    /// Desired joint velocities `qd'`.
    QdDot,
    /// Inertia matrix `M(q)`.
    M,
    /// Its time derivative `Mdot(q, q')`.
    MDot,
    /// The sample period `dt`.
    Dt,
    /// A controller state `(w, s)` supplied by the caller.
    State,
    /// Desired joint accelerations `qd''` (baselines).
    QdDDot,
    /// The model's bias torque `n(q, q') = Vm q' + G + F` (baselines).
    Bias,
    /// The model's gravity torque `G(q)` (baselines).
    Gravity,
    /// The caller's feedforward torque (baselines).
    Feedforward,
}

impl Input {
    /// The symbol used in the paper and in messages.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Q => "q",
            Self::QDot => "q'",
            Self::Qd => "qd",
            Self::QdDot => "qd'",
            Self::M => "M",
            Self::MDot => "Mdot",
            Self::Dt => "dt",
            Self::State => "state",
            Self::QdDDot => "qd''",
            Self::Bias => "n",
            Self::Gravity => "G",
            Self::Feedforward => "feedforward",
        }
    }
}

/// Intermediate signals that can overflow even when every input is finite.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Signal {
    /// The filtered error `e2` (eq. 7).
    E2,
    /// The right-hand side `h` of `w' = h` (eq. 15).
    H,
    /// The right-hand side of `s' = -g1 e2 + Tanh(e1) - g2 s` (eq. 9).
    SDot,
    /// A baseline's commanded torque, before its clamp.
    Torque,
    /// The integral of the RISE baseline.
    Integral,
}

impl Signal {
    /// The symbol used in messages.
    pub const fn name(self) -> &'static str {
        match self {
            Self::E2 => "e2",
            Self::H => "h",
            Self::SDot => "s'",
            Self::Torque => "u",
            Self::Integral => "integral",
        }
    }
}

/// Why a controller update (or right-hand-side evaluation) was refused.
///
/// On any error the controller's integrator state `(w, s)` is unchanged.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Error {
    /// An input contains NaN or an infinity.
    NonFinite {
        /// Which input.
        input: Input,
    },
    /// A runtime-sized input has the wrong length (only with `nalgebra::Dyn`).
    DimensionMismatch {
        /// Which input.
        input: Input,
        /// The controller's number of joints (rows; matrices are square).
        expected: usize,
        /// The number of rows (or columns) that came.
        got: usize,
    },
    /// `dt` is zero or negative (it must be finite and positive).
    NonPositiveTimeStep,
    /// `M` is not symmetric (relative tolerance `sqrt(eps)` of its largest entry).
    NotSymmetric,
    /// `M` is symmetric but not positive definite (its Cholesky factorisation failed).
    NotPositiveDefinite,
    /// Every input was finite but an intermediate signal overflowed to a non-finite value:
    /// the inputs are outside the range the arithmetic can represent.
    Overflow {
        /// The signal that overflowed.
        signal: Signal,
    },
    /// The controller is latched in `Faulted` after an earlier error; call `reset()`.
    Faulted,
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NonFinite { input } => {
                write!(
                    f,
                    "input {} contains a non-finite value (NaN or infinity)",
                    input.name()
                )
            }
            Self::DimensionMismatch {
                input,
                expected,
                got,
            } => write!(
                f,
                "input {} has dimension {got}, expected {expected}",
                input.name()
            ),
            Self::NonPositiveTimeStep => f.write_str("dt must be finite and > 0"),
            Self::NotSymmetric => f.write_str("M is not symmetric"),
            Self::NotPositiveDefinite => f.write_str("M is not positive definite"),
            Self::Overflow { signal } => write!(
                f,
                "signal {} overflowed although every input was finite (inputs out of range)",
                signal.name()
            ),
            Self::Faulted => f.write_str("controller is faulted; call reset()"),
        }
    }
}

impl core::error::Error for Error {}

/// The gains and design parameters, named in [`GainError`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Param {
    /// alpha1 (eq. 7).
    Alpha1,
    /// alpha2 (eq. 8).
    Alpha2,
    /// alpha3 (eq. 8).
    Alpha3,
    /// gamma1, the torque bound (eqs. 9, 14).
    Gamma1,
    /// gamma2 (eq. 9).
    Gamma2,
    /// beta (eq. 15).
    Beta,
    /// The lower inertia bound `m_lower` (eq. 2).
    MLower,
    /// The free design constant zeta (eq. 24).
    Zeta,
    /// The bound zeta_Nd1 on `||Nd||` (eq. 22).
    ZetaNd1,
    /// The bound zeta_Nd2 on `||Nd'||` (eq. 22).
    ZetaNd2,
    /// The share of `m_lower * gamma1` assigned to gamma_a in (23), in (0, 1).
    GammaAFraction,
    /// The designer's safety margin (> 1).
    Margin,
    /// ks, the RISE baseline's feedback gain.
    Ks,
    /// The proportional gains `Kp` of the PD and computed-torque baselines.
    Kp,
    /// The derivative gains `Kd` of the PD and computed-torque baselines.
    Kd,
    /// The proportional saturation levels `s_p` of the saturated PD baseline.
    SatP,
    /// The derivative saturation levels `s_d` of the saturated PD baseline.
    SatD,
    /// A baseline's per-joint torque limit (its output clamp).
    Limit,
    /// The number of joints of a baseline (at least 1).
    Dof,
    /// The designer's torque-ripple budget (N m peak to peak, [`crate::ripple`]).
    RippleBudget,
    /// The control period `T` of the ripple budget (s).
    Period,
}

impl Param {
    /// The symbol used in the paper and in messages.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Alpha1 => "alpha1",
            Self::Alpha2 => "alpha2",
            Self::Alpha3 => "alpha3",
            Self::Gamma1 => "gamma1",
            Self::Gamma2 => "gamma2",
            Self::Beta => "beta",
            Self::MLower => "m_lower",
            Self::Zeta => "zeta",
            Self::ZetaNd1 => "zeta_Nd1",
            Self::ZetaNd2 => "zeta_Nd2",
            Self::GammaAFraction => "gamma_a_fraction",
            Self::Margin => "margin",
            Self::Ks => "ks",
            Self::Kp => "Kp",
            Self::Kd => "Kd",
            Self::SatP => "s_p",
            Self::SatD => "s_d",
            Self::Limit => "limit",
            Self::Dof => "dof",
            Self::RippleBudget => "ripple_budget",
            Self::Period => "period",
        }
    }
}

/// The sufficient conditions of the paper, named in reports and [`GainError::Infeasible`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Condition {
    /// `alpha1 > 1/2` (25).
    Alpha1,
    /// `alpha2 > 0` (25).
    Alpha2,
    /// `alpha3 > 1/2 + gamma1^2 zeta^2 / 4` (25).
    Alpha3,
    /// `gamma2 > 1 / zeta^2` (25).
    Gamma2,
    /// `beta gamma1 > zeta_Nd1 + zeta_Nd2 / alpha3` (26).
    Beta,
    /// `gamma1 > alpha1`: the first Routh-Hurwitz inequality of the linearisation at the
    /// origin ([`crate::hurwitz`]); not one of the paper's conditions.
    HurwitzGamma1,
    /// `K (alpha1 + gamma2)(gamma1 - alpha1) > (gamma1 + gamma2)^2 (alpha1 gamma2 + 1)`,
    /// `K = gamma1 (alpha1 + alpha2 + alpha3 + gamma2)`: the second Routh-Hurwitz inequality
    /// ([`crate::hurwitz`]); not one of the paper's conditions.
    HurwitzRouth,
}

impl Condition {
    /// The inequality as text.
    pub const fn text(self) -> &'static str {
        match self {
            Self::Alpha1 => "alpha1 > 1/2 (25)",
            Self::Alpha2 => "alpha2 > 0 (25)",
            Self::Alpha3 => "alpha3 > 1/2 + gamma1^2 zeta^2/4 (25)",
            Self::Gamma2 => "gamma2 > 1/zeta^2 (25)",
            Self::Beta => "beta gamma1 > zeta_Nd1 + zeta_Nd2/alpha3 (26)",
            Self::HurwitzGamma1 => "gamma1 > alpha1 (Routh-Hurwitz)",
            Self::HurwitzRouth => "K(a1+g2)(g1-a1) > (g1+g2)^2(a1 g2+1) (R-H)",
        }
    }
}

/// Why gains or design inputs were rejected.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum GainError {
    /// A value is NaN or infinite.
    NonFinite {
        /// Which parameter.
        param: Param,
    },
    /// A value is zero or negative (or, for [`Param::Margin`], not above 1; for
    /// [`Param::GammaAFraction`], outside (0, 1)).
    OutOfRange {
        /// Which parameter.
        param: Param,
    },
    /// A runtime-sized vector has the wrong length.
    DimensionMismatch {
        /// Which parameter.
        param: Param,
        /// The number of joints expected.
        expected: usize,
        /// The length that came.
        got: usize,
    },
    /// No gains satisfy the conditions with the values the caller fixed.
    Infeasible {
        /// The condition that cannot hold.
        condition: Condition,
    },
    /// No gains make joint `joint`'s linearisation Hurwitz ([`crate::hurwitz`]) for its
    /// torque bound `gamma1` with the values the caller fixed: `condition` cannot hold.
    NotHurwitz {
        /// The joint (its index in `gamma1`).
        joint: usize,
        /// The Routh-Hurwitz inequality that cannot hold.
        condition: Condition,
    },
    /// The torque-ripple budget cannot be met at the given period: (26) needs a beta whose
    /// ripple `gamma1_max beta T` ([`crate::ripple`]) exceeds it.
    RippleBudget,
}

impl fmt::Display for GainError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NonFinite { param } => write!(f, "{} must be finite", param.name()),
            Self::OutOfRange { param } => match param {
                Param::Margin => f.write_str("margin must be > 1"),
                Param::GammaAFraction => f.write_str("gamma_a_fraction must lie in (0, 1)"),
                _ => write!(f, "{} must be > 0", param.name()),
            },
            Self::DimensionMismatch {
                param,
                expected,
                got,
            } => write!(f, "{} has length {got}, expected {expected}", param.name()),
            Self::Infeasible { condition } => write!(
                f,
                "no gains satisfy {} with the values fixed by the caller",
                condition.text()
            ),
            Self::NotHurwitz { joint, condition } => match condition {
                Condition::HurwitzGamma1 => write!(
                    f,
                    "no gains make the linearisation of joint {joint} Hurwitz: it needs \
                     gamma1 > alpha1 > 1/2, so that joint's gamma1 must exceed 1/2 and any \
                     fixed alpha1 must be below it"
                ),
                _ => write!(
                    f,
                    "no gains make the linearisation of joint {joint} Hurwitz with the values \
                     fixed by the caller: {} fails; leave alpha2 or alpha3 free (raising \
                     them raises K)",
                    condition.text()
                ),
            },
            Self::RippleBudget => f.write_str(
                "the torque-ripple budget cannot be met at this period: beta from (26) \
                 gives a ripple gamma1_max beta T above it (raise the budget, shorten the \
                 period, or lower the bounds zeta_Nd1, zeta_Nd2)",
            ),
        }
    }
}

impl core::error::Error for GainError {}
