//! The plain C structs of the ABI, one per precision (cbindgen reads them as written; the
//! shared code reaches them through the [`Real`] trait).

use satrise_core::nalgebra::RealField;

/// The largest number of joints of a controller (`n` lies in `1..=SATRISE_MAX_DOF`).
pub const SATRISE_MAX_DOF: usize = 7;

/// Number of conditions in a report: the five inequalities of (25) and (26).
pub const SATRISE_CHECKS: usize = 5;

/// Size of [`SatriseF64`] in 8-byte words (an upper bound of the Rust controller's size,
/// checked at compile time; part of the ABI).
pub const SATRISE_F64_WORDS: usize = 320;

/// Size of [`SatriseF32`] in 8-byte words (as [`SATRISE_F64_WORDS`]).
pub const SATRISE_F32_WORDS: usize = 192;

/// The law of `h` (15): the value of a `law` argument.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SatriseLaw {
    /// The proof-consistent law (the default of the Rust crate).
    Derived = 0,
    /// The law as printed in the paper's eq. (15).
    AsPrinted = 1,
}

/// The controller's mode, as returned by `satrise_f64_mode`.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SatriseMode {
    /// Initialised or reset: the output is zero torque.
    Idle = 0,
    /// At least one successful update since the last reset.
    Running = 1,
    /// An update was refused; the output is zero torque until `reset`.
    Faulted = 2,
    /// The handle is NULL or holds no controller of this precision.
    Invalid = 3,
}

/// An `f64` controller: opaque storage the caller may own (a global, a member, the stack;
/// initialise it with `satrise_f64_init`) or the library allocates (`satrise_f64_create`).
/// 8-byte aligned. Holds no pointers and owns no resources: it may be copied bytewise.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct SatriseF64 {
    opaque: [u64; SATRISE_F64_WORDS],
}

impl SatriseF64 {
    /// Zeroed storage, holding no controller (calls on it return
    /// `SATRISE_STATUS_NOT_INITIALIZED` until `satrise_f64_init`).
    pub const fn empty() -> Self {
        Self {
            opaque: [0; SATRISE_F64_WORDS],
        }
    }
}

impl Default for SatriseF64 {
    fn default() -> Self {
        Self::empty()
    }
}

impl SatriseF32 {
    /// Zeroed storage, holding no controller (calls on it return
    /// `SATRISE_STATUS_NOT_INITIALIZED` until `satrise_f32_init`).
    pub const fn empty() -> Self {
        Self {
            opaque: [0; SATRISE_F32_WORDS],
        }
    }
}

impl Default for SatriseF32 {
    fn default() -> Self {
        Self::empty()
    }
}

/// An `f32` controller (see [`SatriseF64`]).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct SatriseF32 {
    opaque: [u64; SATRISE_F32_WORDS],
}

/// Gains of an `f64` controller (eqs. 7-9, 14-15): only the first `n` entries of `gamma1`
/// are read. Every gain must be finite and `> 0`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SatriseGainsF64 {
    /// Number of joints, `1..=SATRISE_MAX_DOF`.
    pub n: usize,
    /// alpha1 (1/s): weight of `Tanh(e1)` in `e2` (7).
    pub alpha1: f64,
    /// alpha2 (1/s): weight of `Tanh(e2)` in `r` (8).
    pub alpha2: f64,
    /// alpha3 (1/s): weight of `e2` in `r` (8).
    pub alpha3: f64,
    /// The torque bound of each joint (N m or N): `|u_i| <= gamma1[i]` (14).
    pub gamma1: [f64; SATRISE_MAX_DOF],
    /// gamma2 (1/s): damping of the filter state (9).
    pub gamma2: f64,
    /// beta: weight of `sgn(e2)` (15).
    pub beta: f64,
}

/// Gains of an `f32` controller (see [`SatriseGainsF64`]).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SatriseGainsF32 {
    /// Number of joints, `1..=SATRISE_MAX_DOF`.
    pub n: usize,
    /// alpha1 (1/s).
    pub alpha1: f32,
    /// alpha2 (1/s).
    pub alpha2: f32,
    /// alpha3 (1/s).
    pub alpha3: f32,
    /// The torque bound of each joint.
    pub gamma1: [f32; SATRISE_MAX_DOF],
    /// gamma2 (1/s).
    pub gamma2: f32,
    /// beta.
    pub beta: f32,
}

/// Plant and trajectory bounds of the conditions (2), (22).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SatriseBoundsF64 {
    /// Lower bound on the eigenvalues of `M(q)` (> 0).
    pub m_lower: f64,
    /// `zeta_Nd1 >= ||Nd||` (>= 0).
    pub zeta_nd1: f64,
    /// `zeta_Nd2 >= ||Nd'||` (>= 0).
    pub zeta_nd2: f64,
}

/// Bounds in `f32` (see [`SatriseBoundsF64`]).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SatriseBoundsF32 {
    /// Lower bound on the eigenvalues of `M(q)` (> 0).
    pub m_lower: f32,
    /// `zeta_Nd1 >= ||Nd||` (>= 0).
    pub zeta_nd1: f32,
    /// `zeta_Nd2 >= ||Nd'||` (>= 0).
    pub zeta_nd2: f32,
}

/// One inequality `lhs > rhs` of a report.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SatriseCheckF64 {
    /// Which condition.
    pub condition: crate::SatriseCondition,
    /// Left-hand side.
    pub lhs: f64,
    /// Right-hand side.
    pub rhs: f64,
    /// Whether `lhs > rhs`.
    pub holds: bool,
}

/// One inequality in `f32` (see [`SatriseCheckF64`]).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SatriseCheckF32 {
    /// Which condition.
    pub condition: crate::SatriseCondition,
    /// Left-hand side.
    pub lhs: f32,
    /// Right-hand side.
    pub rhs: f32,
    /// Whether `lhs > rhs`.
    pub holds: bool,
}

/// The Routh-Hurwitz test of the linearisation at the origin for the worst joint (not implied
/// by (23)-(26); exact for one joint of constant inertia under the derived law, an
/// indication otherwise).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SatriseHurwitzCheckF64 {
    /// The joint tested (its index in `gamma1`).
    pub joint: usize,
    /// That joint's gamma1.
    pub gamma1: f64,
    /// `(b1, b2, b3, b4)` of `p^4 + b1 p^3 + b2 p^2 + b3 p + b4`.
    pub coefficients: [f64; 4],
    /// `SATRISE_CONDITION_HURWITZ_GAMMA1` and `SATRISE_CONDITION_HURWITZ_ROUTH`.
    pub checks: [SatriseCheckF64; 2],
    /// Whether both hold (every eigenvalue has a negative real part).
    pub holds: bool,
    /// The smallest `lhs / rhs - 1` of the two: positive when the test passes.
    pub relative_margin: f64,
}

/// The conditions (23)-(26) evaluated for gains and bounds.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SatriseConditionReportF64 {
    /// The five inequalities of (25) and (26), in the paper's order.
    pub checks: [SatriseCheckF64; SATRISE_CHECKS],
    /// lambda of (24): positive when (25) holds.
    pub lambda: f64,
    /// gamma_a of (23).
    pub gamma_a: f64,
    /// gamma_b of (23).
    pub gamma_b: f64,
    /// The smallest gamma1.
    pub gamma1_min: f64,
    /// The largest gamma1.
    pub gamma1_max: f64,
    /// Whether gamma1 is one number (the case the paper's proof covers).
    pub uniform_gamma1: bool,
    /// Whether every condition holds and lambda > 0.
    pub all_hold: bool,
    /// The Routh-Hurwitz test for the worst joint.
    pub hurwitz: SatriseHurwitzCheckF64,
    /// `all_hold` and `hurwitz.holds`.
    pub all_hold_and_hurwitz: bool,
}

/// The Routh-Hurwitz test of the linearisation at the origin for the worst joint (not implied
/// by (23)-(26); exact for one joint of constant inertia under the derived law, an
/// indication otherwise).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SatriseHurwitzCheckF32 {
    /// The joint tested (its index in `gamma1`).
    pub joint: usize,
    /// That joint's gamma1.
    pub gamma1: f32,
    /// `(b1, b2, b3, b4)` of `p^4 + b1 p^3 + b2 p^2 + b3 p + b4`.
    pub coefficients: [f32; 4],
    /// `SATRISE_CONDITION_HURWITZ_GAMMA1` and `SATRISE_CONDITION_HURWITZ_ROUTH`.
    pub checks: [SatriseCheckF32; 2],
    /// Whether both hold (every eigenvalue has a negative real part).
    pub holds: bool,
    /// The smallest `lhs / rhs - 1` of the two: positive when the test passes.
    pub relative_margin: f32,
}

/// A report in `f32` (see [`SatriseConditionReportF64`]).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SatriseConditionReportF32 {
    /// The five inequalities of (25) and (26), in the paper's order.
    pub checks: [SatriseCheckF32; SATRISE_CHECKS],
    /// lambda of (24).
    pub lambda: f32,
    /// gamma_a of (23).
    pub gamma_a: f32,
    /// gamma_b of (23).
    pub gamma_b: f32,
    /// The smallest gamma1.
    pub gamma1_min: f32,
    /// The largest gamma1.
    pub gamma1_max: f32,
    /// Whether gamma1 is one number.
    pub uniform_gamma1: bool,
    /// Whether every condition holds and lambda > 0.
    pub all_hold: bool,
    /// The Routh-Hurwitz test for the worst joint.
    pub hurwitz: SatriseHurwitzCheckF32,
    /// `all_hold` and `hurwitz.holds`.
    pub all_hold_and_hurwitz: bool,
}

/// What the designer is given besides the torque limits. A zero-initialised spec with its
/// bounds set is the default: every gain and zeta chosen, margin 1.5, split 1/2.
///
/// A field equal to `0` means "choose" (gains, zeta) or "default" (margin, split); any other
/// value is fixed and validated (a negative or NaN value is an error).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SatriseDesignSpecF64 {
    /// Plant and trajectory bounds.
    pub bounds: SatriseBoundsF64,
    /// The free constant zeta of (24), or 0.
    pub zeta: f64,
    /// Safety factor `> 1`, or 0 for 1.5.
    pub margin: f64,
    /// The split of (23) in (0, 1), or 0 for 1/2.
    pub gamma_a_fraction: f64,
    /// Fixed alpha1, or 0.
    pub alpha1: f64,
    /// Fixed alpha2, or 0.
    pub alpha2: f64,
    /// Fixed alpha3, or 0.
    pub alpha3: f64,
    /// Fixed gamma2, or 0.
    pub gamma2: f64,
    /// Fixed beta, or 0.
    pub beta: f64,
}

/// A design spec in `f32` (see [`SatriseDesignSpecF64`]).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SatriseDesignSpecF32 {
    /// Plant and trajectory bounds.
    pub bounds: SatriseBoundsF32,
    /// The free constant zeta of (24), or 0.
    pub zeta: f32,
    /// Safety factor `> 1`, or 0 for 1.5.
    pub margin: f32,
    /// The split of (23) in (0, 1), or 0 for 1/2.
    pub gamma_a_fraction: f32,
    /// Fixed alpha1, or 0.
    pub alpha1: f32,
    /// Fixed alpha2, or 0.
    pub alpha2: f32,
    /// Fixed alpha3, or 0.
    pub alpha3: f32,
    /// Fixed gamma2, or 0.
    pub gamma2: f32,
    /// Fixed beta, or 0.
    pub beta: f32,
}

/// The designer's result.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SatriseDesignF64 {
    /// Gains satisfying (25) and (26).
    pub gains: SatriseGainsF64,
    /// The zeta used.
    pub zeta: f64,
    /// The conditions for `gains` and `zeta` (all hold).
    pub report: SatriseConditionReportF64,
}

/// The designer's result in `f32`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SatriseDesignF32 {
    /// Gains satisfying (25) and (26).
    pub gains: SatriseGainsF32,
    /// The zeta used.
    pub zeta: f32,
    /// The conditions for `gains` and `zeta` (all hold).
    pub report: SatriseConditionReportF32,
}

/// `(condition, lhs, rhs, holds)` of one check.
pub(crate) type CheckTuple<T> = (crate::SatriseCondition, T, T, bool);

/// `(joint, gamma1, coefficients, checks, holds, relative_margin)` of a Hurwitz check.
pub(crate) type HurwitzTuple<T> = (usize, T, [T; 4], [CheckTuple<T>; 2], bool, T);

/// The scalar types of the ABI and their C structs.
pub(crate) trait Real: RealField + Copy {
    /// The controller storage.
    type Storage;
    /// The gains struct.
    type CGains: Copy;
    /// The bounds struct.
    type CBounds: Copy;
    /// The design spec struct.
    type CSpec: Copy;
    /// The report struct.
    type CReport: Copy;
    /// The design struct.
    type CDesign: Copy;
    /// Tag at the start of an initialised storage of this precision.
    const MAGIC: u64;
    /// Zeroed storage (no controller).
    #[cfg(feature = "alloc")]
    fn empty_storage() -> Self::Storage;
    /// `(n, alpha1, alpha2, alpha3, gamma1, gamma2, beta)`.
    fn gains_fields(g: &Self::CGains) -> (usize, [Self; 3], [Self; SATRISE_MAX_DOF], [Self; 2]);
    /// Builds the C gains.
    fn make_gains(
        n: usize,
        alphas: [Self; 3],
        gamma1: [Self; SATRISE_MAX_DOF],
        gamma2: Self,
        beta: Self,
    ) -> Self::CGains;
    /// `(m_lower, zeta_nd1, zeta_nd2)`.
    fn bounds_fields(b: &Self::CBounds) -> [Self; 3];
    /// `(bounds, [zeta, margin, fraction, alpha1, alpha2, alpha3, gamma2, beta])`.
    fn spec_fields(s: &Self::CSpec) -> (Self::CBounds, [Self; 8]);
    /// Builds a C report.
    fn make_report(
        checks: [CheckTuple<Self>; SATRISE_CHECKS],
        scalars: [Self; 5],
        flags: [bool; 3],
        hurwitz: HurwitzTuple<Self>,
    ) -> Self::CReport;
    /// Builds a C design.
    fn make_design(gains: Self::CGains, zeta: Self, report: Self::CReport) -> Self::CDesign;
}

macro_rules! impl_real {
    ($t:ty, $storage:ty, $gains:ident, $bounds:ident, $spec:ident, $check:ident,
     $report:ident, $hurwitz:ident, $design:ident, $magic:expr) => {
        impl Real for $t {
            type Storage = $storage;
            type CGains = $gains;
            type CBounds = $bounds;
            type CSpec = $spec;
            type CReport = $report;
            type CDesign = $design;
            const MAGIC: u64 = $magic;
            #[cfg(feature = "alloc")]
            fn empty_storage() -> $storage {
                <$storage>::empty()
            }
            fn gains_fields(g: &$gains) -> (usize, [$t; 3], [$t; SATRISE_MAX_DOF], [$t; 2]) {
                (
                    g.n,
                    [g.alpha1, g.alpha2, g.alpha3],
                    g.gamma1,
                    [g.gamma2, g.beta],
                )
            }
            fn make_gains(
                n: usize,
                [alpha1, alpha2, alpha3]: [$t; 3],
                gamma1: [$t; SATRISE_MAX_DOF],
                gamma2: $t,
                beta: $t,
            ) -> $gains {
                $gains {
                    n,
                    alpha1,
                    alpha2,
                    alpha3,
                    gamma1,
                    gamma2,
                    beta,
                }
            }
            fn bounds_fields(b: &$bounds) -> [$t; 3] {
                [b.m_lower, b.zeta_nd1, b.zeta_nd2]
            }
            fn spec_fields(s: &$spec) -> ($bounds, [$t; 8]) {
                (
                    s.bounds,
                    [
                        s.zeta,
                        s.margin,
                        s.gamma_a_fraction,
                        s.alpha1,
                        s.alpha2,
                        s.alpha3,
                        s.gamma2,
                        s.beta,
                    ],
                )
            }
            fn make_report(
                checks: [CheckTuple<$t>; SATRISE_CHECKS],
                [lambda, gamma_a, gamma_b, gamma1_min, gamma1_max]: [$t; 5],
                [uniform_gamma1, all_hold, all_hold_and_hurwitz]: [bool; 3],
                (joint, gamma1, coefficients, h_checks, holds, relative_margin): HurwitzTuple<$t>,
            ) -> $report {
                let check = |(condition, lhs, rhs, holds): CheckTuple<$t>| $check {
                    condition,
                    lhs,
                    rhs,
                    holds,
                };
                $report {
                    checks: checks.map(check),
                    lambda,
                    gamma_a,
                    gamma_b,
                    gamma1_min,
                    gamma1_max,
                    uniform_gamma1,
                    all_hold,
                    hurwitz: $hurwitz {
                        joint,
                        gamma1,
                        coefficients,
                        checks: h_checks.map(check),
                        holds,
                        relative_margin,
                    },
                    all_hold_and_hurwitz,
                }
            }
            fn make_design(gains: $gains, zeta: $t, report: $report) -> $design {
                $design {
                    gains,
                    zeta,
                    report,
                }
            }
        }
    };
}

impl_real!(
    f64,
    SatriseF64,
    SatriseGainsF64,
    SatriseBoundsF64,
    SatriseDesignSpecF64,
    SatriseCheckF64,
    SatriseConditionReportF64,
    SatriseHurwitzCheckF64,
    SatriseDesignF64,
    0x5341_5452_4953_4564 // "SATRISEd"
);
impl_real!(
    f32,
    SatriseF32,
    SatriseGainsF32,
    SatriseBoundsF32,
    SatriseDesignSpecF32,
    SatriseCheckF32,
    SatriseConditionReportF32,
    SatriseHurwitzCheckF32,
    SatriseDesignF32,
    0x5341_5452_4953_4566 // "SATRISEf"
);
