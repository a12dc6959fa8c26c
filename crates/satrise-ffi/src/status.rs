//! Status codes, the codes that name an argument, parameter, condition or signal, and the
//! error detail with its message: everything a C caller gets back from a failed call.

use core::ffi::{CStr, c_char};
use core::fmt::{self, Write as _};

use satrise_core::{Condition, Error, GainError, Input, Param, Signal};

/// Capacity in bytes of [`SatriseErrorDetail::message`], including the terminating NUL.
pub const SATRISE_MESSAGE_CAPACITY: usize = 256;

/// The result of every fallible call. `SATRISE_STATUS_OK` (0) is success; every other value
/// is an error, and [`SatriseErrorDetail`] (where the call takes one) says more.
///
/// Returned by the library only: a caller never passes one in (functions that take a
/// status, such as `satrise_status_message`, take an `int32_t`).
#[repr(i32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SatriseStatus {
    /// Success.
    Ok = 0,
    /// A pointer argument is NULL (`which`: the [`SatriseArg`]).
    NullPointer = 1,
    /// An update's `n` differs from the controller's number of joints (`which`:
    /// [`SatriseArg::N`], `expected`: the controller's, `got`: `n`).
    Dimension = 2,
    /// An input contains NaN or an infinity (`which`: the [`SatriseArg`]).
    NonFinite = 3,
    /// `dt` is zero or negative.
    NonPositiveDt = 4,
    /// `M` is not symmetric (relative tolerance `sqrt(eps)` of its largest entry).
    NotSymmetric = 5,
    /// `M` is symmetric but not positive definite.
    NotPositiveDefinite = 6,
    /// Every input was finite but an intermediate signal overflowed (`which`: the
    /// [`SatriseSignal`]).
    Overflow = 7,
    /// The controller is latched in Faulted after an earlier error; call `reset`.
    Faulted = 8,
    /// A gain or design parameter is NaN or infinite (`which`: the [`SatriseParam`]).
    GainNonFinite = 9,
    /// A gain or design parameter is out of range, e.g. `<= 0` (`which`: the
    /// [`SatriseParam`]).
    GainOutOfRange = 10,
    /// The number of joints of gains or of a `gamma1` array is outside `1..=SATRISE_MAX_DOF`
    /// (`which`: the [`SatriseParam`], `expected`: `SATRISE_MAX_DOF`, `got`: the value).
    GainDimension = 11,
    /// No gains satisfy a condition with the values the caller fixed (`which`: the
    /// [`SatriseCondition`]).
    Infeasible = 12,
    /// The `law` argument is neither `SATRISE_LAW_DERIVED` nor `SATRISE_LAW_AS_PRINTED`
    /// (`got`: the value).
    BadLaw = 13,
    /// The controller storage holds no controller of this precision: zeroed (e.g. a static
    /// or `SatriseF64 c = {0};`), deinitialised, a failed `init`, or the other precision.
    /// Storage that was never written at all holds whatever bytes it held: initialise every
    /// storage before use (the tag check is a safety net, not a guarantee).
    NotInitialized = 14,
    /// A Rust panic was caught at the boundary (a bug in satrise: please report it). The
    /// controller, if any, is latched Faulted.
    Panic = 15,
    /// An error this version of the C ABI has no code for.
    Unknown = 16,
    /// The controller storage is not 8-byte aligned.
    Misaligned = 17,
    /// No gains make a joint's linearisation Hurwitz with the values the designer was given
    /// (`which`: the [`SatriseCondition`] that cannot hold, `joint`: the joint).
    NotHurwitz = 18,
}

/// Which argument of a call an error is about (`SatriseErrorDetail::which` for
/// `NULL_POINTER`, `DIMENSION` and `NON_FINITE`).
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SatriseArg {
    /// The controller handle.
    Controller = 0,
    /// Measured positions `q`.
    Q = 1,
    /// Measured velocities `q'`.
    QDot = 2,
    /// Desired positions `qd`.
    Qd = 3,
    /// Desired velocities `qd'`.
    QdDot = 4,
    /// The inertia matrix `M`.
    M = 5,
    /// Its derivative `Mdot`.
    MDot = 6,
    /// The sample period `dt`.
    Dt = 7,
    /// The output torque `u`.
    Torque = 8,
    /// The number of joints `n` of an update.
    N = 9,
    /// The gains.
    Gains = 10,
    /// The bounds of the conditions check.
    Bounds = 11,
    /// The design spec.
    Spec = 12,
    /// The `gamma1` array of the designer.
    Gamma1 = 13,
    /// The output struct (report, design or handle out-pointer).
    Out = 14,
    /// Not an argument (the error is not about one).
    None = 15,
    /// The per-joint `alpha3` array of `satrise_f64_init_alpha3` / `satrise_f32_init_alpha3`.
    Alpha3 = 16,
}

/// A gain or design parameter (`SatriseErrorDetail::which` for the `GAIN_*` codes).
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SatriseParam {
    /// alpha1 (eq. 7).
    Alpha1 = 0,
    /// alpha2 (eq. 8).
    Alpha2 = 1,
    /// alpha3 (eq. 8).
    Alpha3 = 2,
    /// gamma1, the torque bound (eqs. 9, 14).
    Gamma1 = 3,
    /// gamma2 (eq. 9).
    Gamma2 = 4,
    /// beta (eq. 15).
    Beta = 5,
    /// The lower inertia bound `m_lower` (eq. 2).
    MLower = 6,
    /// The free design constant zeta (eq. 24).
    Zeta = 7,
    /// The bound zeta_Nd1 (eq. 22).
    ZetaNd1 = 8,
    /// The bound zeta_Nd2 (eq. 22).
    ZetaNd2 = 9,
    /// The split of (23), in (0, 1).
    GammaAFraction = 10,
    /// The designer's safety margin (> 1).
    Margin = 11,
    /// The number of joints.
    Dof = 12,
    /// A parameter this version of the C ABI has no code for.
    Other = 13,
}

/// A sufficient condition of the paper (`which` for `SATRISE_STATUS_INFEASIBLE`, and
/// `SatriseCheckF64::condition`).
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SatriseCondition {
    /// `alpha1 > 1/2` (25).
    Alpha1 = 0,
    /// `alpha2 > 0` (25).
    Alpha2 = 1,
    /// `alpha3 > 1/2 + gamma1^2 zeta^2 / 4` (25).
    Alpha3 = 2,
    /// `gamma2 > 1 / zeta^2` (25).
    Gamma2 = 3,
    /// `beta gamma1 > zeta_Nd1 + zeta_Nd2 / alpha3` (26).
    Beta = 4,
    /// `gamma1 > alpha1`: the first Routh-Hurwitz inequality of the linearisation at the
    /// origin (not one of the paper's conditions).
    HurwitzGamma1 = 5,
    /// `K (alpha1 + gamma2)(gamma1 - alpha1) > (gamma1 + gamma2)^2 (alpha1 gamma2 + 1)`,
    /// `K = gamma1 (alpha1 + alpha2 + alpha3 + gamma2)`: the second Routh-Hurwitz inequality.
    HurwitzRouth = 6,
    /// A condition this version of the C ABI has no code for.
    Other = 7,
}

/// An intermediate signal (`which` for `SATRISE_STATUS_OVERFLOW`).
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SatriseSignal {
    /// The filtered error `e2` (eq. 7).
    E2 = 0,
    /// The right-hand side `h` of `w' = h` (eq. 15).
    H = 1,
    /// The right-hand side of `s'` (eq. 9).
    SDot = 2,
    /// A signal this version of the C ABI has no code for.
    Other = 3,
}

/// Everything known about an error, written by the calls that take a
/// `SatriseErrorDetail *err` (which may be NULL) and by `satrise_f64_fault`.
///
/// `which` is a [`SatriseArg`], [`SatriseParam`], [`SatriseCondition`] or [`SatriseSignal`]
/// value, as the status's documentation says (`SATRISE_ARG_NONE` otherwise); `expected` and
/// `got` are set for the dimension codes (zero otherwise), `joint` for `NOT_HURWITZ`. `message` is the human-readable
/// text, NUL-terminated ASCII, for example `input q contains a non-finite value (NaN or
/// infinity)`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct SatriseErrorDetail {
    /// The status (`SATRISE_STATUS_OK` when there is no error).
    pub status: SatriseStatus,
    /// What the error names; see above.
    pub which: u32,
    /// The expected dimension, for the dimension codes.
    pub expected: usize,
    /// The dimension (or `law` value) that came.
    pub got: usize,
    /// The joint (index into `gamma1`) of `SATRISE_STATUS_NOT_HURWITZ`, else 0.
    pub joint: usize,
    /// The message, NUL-terminated.
    pub message: [c_char; SATRISE_MESSAGE_CAPACITY],
}

/// Why a call failed, inside the crate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum FfiError {
    /// A NULL pointer argument.
    Null(SatriseArg),
    /// The core refused an update.
    Core(Error),
    /// An update's `n` differs from the controller's number of joints.
    WrongDof { expected: usize, got: usize },
    /// The core refused gains or design inputs.
    Gain(GainError),
    /// A number of joints outside `1..=SATRISE_MAX_DOF`.
    GainDof { param: SatriseParam, got: usize },
    /// A `law` value that is not one.
    BadLaw(u32),
    /// Storage that holds no controller of this precision.
    NotInitialized,
    /// A caught panic (only `std` can catch one).
    #[cfg_attr(not(feature = "std"), allow(dead_code))]
    Panic,
    /// Controller storage that is not 8-byte aligned.
    Misaligned,
}

const fn arg(input: Input) -> SatriseArg {
    match input {
        Input::Q => SatriseArg::Q,
        Input::QDot => SatriseArg::QDot,
        Input::Qd => SatriseArg::Qd,
        Input::QdDot => SatriseArg::QdDot,
        Input::M => SatriseArg::M,
        Input::MDot => SatriseArg::MDot,
        Input::Dt => SatriseArg::Dt,
        _ => SatriseArg::None,
    }
}

const fn param(p: Param) -> SatriseParam {
    match p {
        Param::Alpha1 => SatriseParam::Alpha1,
        Param::Alpha2 => SatriseParam::Alpha2,
        Param::Alpha3 => SatriseParam::Alpha3,
        Param::Gamma1 => SatriseParam::Gamma1,
        Param::Gamma2 => SatriseParam::Gamma2,
        Param::Beta => SatriseParam::Beta,
        Param::MLower => SatriseParam::MLower,
        Param::Zeta => SatriseParam::Zeta,
        Param::ZetaNd1 => SatriseParam::ZetaNd1,
        Param::ZetaNd2 => SatriseParam::ZetaNd2,
        Param::GammaAFraction => SatriseParam::GammaAFraction,
        Param::Margin => SatriseParam::Margin,
        Param::Dof => SatriseParam::Dof,
        _ => SatriseParam::Other,
    }
}

/// The C code of a core condition.
pub(crate) const fn condition(c: Condition) -> SatriseCondition {
    match c {
        Condition::Alpha1 => SatriseCondition::Alpha1,
        Condition::Alpha2 => SatriseCondition::Alpha2,
        Condition::Alpha3 => SatriseCondition::Alpha3,
        Condition::Gamma2 => SatriseCondition::Gamma2,
        Condition::Beta => SatriseCondition::Beta,
        Condition::HurwitzGamma1 => SatriseCondition::HurwitzGamma1,
        Condition::HurwitzRouth => SatriseCondition::HurwitzRouth,
        _ => SatriseCondition::Other,
    }
}

const fn signal(s: Signal) -> SatriseSignal {
    match s {
        Signal::E2 => SatriseSignal::E2,
        Signal::H => SatriseSignal::H,
        Signal::SDot => SatriseSignal::SDot,
        _ => SatriseSignal::Other,
    }
}

impl FfiError {
    /// The status code.
    pub(crate) const fn status(&self) -> SatriseStatus {
        match self {
            Self::Null(_) => SatriseStatus::NullPointer,
            Self::WrongDof { .. } => SatriseStatus::Dimension,
            Self::Core(e) => match e {
                Error::NonFinite { .. } => SatriseStatus::NonFinite,
                Error::DimensionMismatch { .. } => SatriseStatus::Dimension,
                Error::NonPositiveTimeStep => SatriseStatus::NonPositiveDt,
                Error::NotSymmetric => SatriseStatus::NotSymmetric,
                Error::NotPositiveDefinite => SatriseStatus::NotPositiveDefinite,
                Error::Overflow { .. } => SatriseStatus::Overflow,
                Error::Faulted => SatriseStatus::Faulted,
                _ => SatriseStatus::Unknown,
            },
            Self::Gain(e) => match e {
                GainError::NonFinite { .. } => SatriseStatus::GainNonFinite,
                GainError::OutOfRange { .. } => SatriseStatus::GainOutOfRange,
                GainError::DimensionMismatch { .. } => SatriseStatus::GainDimension,
                GainError::Infeasible { .. } => SatriseStatus::Infeasible,
                GainError::NotHurwitz { .. } => SatriseStatus::NotHurwitz,
                _ => SatriseStatus::Unknown,
            },
            Self::GainDof { .. } => SatriseStatus::GainDimension,
            Self::BadLaw(_) => SatriseStatus::BadLaw,
            Self::NotInitialized => SatriseStatus::NotInitialized,
            Self::Panic => SatriseStatus::Panic,
            Self::Misaligned => SatriseStatus::Misaligned,
        }
    }

    /// The joint of the detail.
    const fn joint(&self) -> usize {
        match *self {
            Self::Gain(GainError::NotHurwitz { joint, .. }) => joint,
            _ => 0,
        }
    }

    /// `(which, expected, got)` of the detail.
    const fn fields(&self) -> (u32, usize, usize) {
        let none = SatriseArg::None as u32;
        match *self {
            Self::Null(a) => (a as u32, 0, 0),
            Self::WrongDof { expected, got } => (SatriseArg::N as u32, expected, got),
            Self::Core(e) => match e {
                Error::NonFinite { input } => (arg(input) as u32, 0, 0),
                Error::DimensionMismatch {
                    input,
                    expected,
                    got,
                } => (arg(input) as u32, expected, got),
                Error::NonPositiveTimeStep => (SatriseArg::Dt as u32, 0, 0),
                Error::NotSymmetric | Error::NotPositiveDefinite => (SatriseArg::M as u32, 0, 0),
                Error::Overflow { signal: s } => (signal(s) as u32, 0, 0),
                _ => (none, 0, 0),
            },
            Self::Gain(e) => match e {
                GainError::NonFinite { param: p } | GainError::OutOfRange { param: p } => {
                    (param(p) as u32, 0, 0)
                }
                GainError::DimensionMismatch {
                    param: p,
                    expected,
                    got,
                } => (param(p) as u32, expected, got),
                GainError::Infeasible { condition: c }
                | GainError::NotHurwitz { condition: c, .. } => (condition(c) as u32, 0, 0),
                _ => (none, 0, 0),
            },
            Self::GainDof { param: p, got } => (p as u32, crate::SATRISE_MAX_DOF, got),
            Self::BadLaw(law) => (none, 0, law as usize),
            Self::NotInitialized | Self::Panic => (none, 0, 0),
            Self::Misaligned => (SatriseArg::Controller as u32, 0, 0),
        }
    }

    /// The detail of this error.
    pub(crate) fn detail(&self) -> SatriseErrorDetail {
        let (which, expected, got) = self.fields();
        let mut detail = SatriseErrorDetail {
            status: self.status(),
            which,
            expected,
            got,
            joint: self.joint(),
            message: [0; SATRISE_MESSAGE_CAPACITY],
        };
        let mut w = MessageWriter {
            buf: &mut detail.message,
            len: 0,
        };
        // The writer never fails: it truncates.
        let _ = write!(w, "{self}");
        detail
    }
}

impl fmt::Display for FfiError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Null(a) => write!(f, "pointer argument {} is NULL", arg_name(*a)),
            Self::WrongDof { expected, got } => write!(
                f,
                "n = {got} but the controller has {expected} joints (arrays of n, matrices of n*n)"
            ),
            Self::Core(e) => write!(f, "{e}"),
            Self::Gain(e) => write!(f, "{e}"),
            Self::GainDof { got, .. } => write!(
                f,
                "number of joints {got} is outside 1..={}",
                crate::SATRISE_MAX_DOF
            ),
            Self::BadLaw(law) => write!(
                f,
                "law {law} is not SATRISE_LAW_DERIVED (0) or SATRISE_LAW_AS_PRINTED (1)"
            ),
            Self::NotInitialized => f.write_str(
                "controller storage is not initialised (or was destroyed, or is the other precision)",
            ),
            Self::Panic => f.write_str("a panic was caught at the C boundary (a satrise bug)"),
            Self::Misaligned => f.write_str("controller storage is not 8-byte aligned"),
        }
    }
}

const fn arg_name(a: SatriseArg) -> &'static str {
    match a {
        SatriseArg::Controller => "ctrl",
        SatriseArg::Q => "q",
        SatriseArg::QDot => "q_dot",
        SatriseArg::Qd => "qd",
        SatriseArg::QdDot => "qd_dot",
        SatriseArg::M => "m",
        SatriseArg::MDot => "m_dot",
        SatriseArg::Dt => "dt",
        SatriseArg::Torque => "u",
        SatriseArg::N => "n",
        SatriseArg::Gains => "gains",
        SatriseArg::Bounds => "bounds",
        SatriseArg::Spec => "spec",
        SatriseArg::Gamma1 => "gamma1",
        SatriseArg::Out => "out",
        SatriseArg::None => "(none)",
        SatriseArg::Alpha3 => "alpha3",
    }
}

/// Writes into a fixed byte buffer, truncating, always leaving a terminating NUL.
struct MessageWriter<'a> {
    buf: &'a mut [c_char; SATRISE_MESSAGE_CAPACITY],
    len: usize,
}

impl fmt::Write for MessageWriter<'_> {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        for &b in s.as_bytes() {
            if self.len + 1 >= SATRISE_MESSAGE_CAPACITY {
                break;
            }
            if let Some(slot) = self.buf.get_mut(self.len) {
                // ASCII bytes fit in c_char whether it is signed or not.
                *slot = c_char::from_ne_bytes([if b.is_ascii() { b } else { b'?' }]);
                self.len += 1;
            }
        }
        Ok(())
    }
}

/// The fixed text of a status code (`None` for a value that is not one).
pub(crate) fn status_text(status: i32) -> &'static CStr {
    match status {
        0 => c"ok",
        1 => c"a pointer argument is NULL",
        2 => c"n differs from the controller's number of joints",
        3 => c"an input contains a non-finite value (NaN or infinity)",
        4 => c"dt must be finite and > 0",
        5 => c"M is not symmetric",
        6 => c"M is not positive definite",
        7 => c"an intermediate signal overflowed although every input was finite",
        8 => c"controller is faulted; call reset",
        9 => c"a gain or design parameter is not finite",
        10 => c"a gain or design parameter is out of range",
        11 => c"number of joints outside 1..=SATRISE_MAX_DOF",
        12 => c"no gains satisfy the conditions with the values fixed by the caller",
        13 => c"law is not SATRISE_LAW_DERIVED or SATRISE_LAW_AS_PRINTED",
        14 => c"controller storage is not initialised",
        15 => c"a panic was caught at the C boundary",
        16 => c"an error without a code in this version",
        17 => c"controller storage is not 8-byte aligned",
        18 => c"no gains make a joint's linearisation Hurwitz with the values fixed",
        _ => c"not a satrise status code",
    }
}

/// Writes `detail` through `err` when it is not NULL.
///
/// # Safety
/// `err` is NULL or valid for a write of one [`SatriseErrorDetail`] (alignment not needed).
pub(crate) unsafe fn write_detail(err: *mut SatriseErrorDetail, e: &FfiError) {
    if !err.is_null() {
        // SAFETY: non-NULL and, by the caller's contract, valid for one write.
        unsafe { err.write_unaligned(e.detail()) };
    }
}

/// The detail of "no error".
pub(crate) fn ok_detail() -> SatriseErrorDetail {
    SatriseErrorDetail {
        status: SatriseStatus::Ok,
        which: SatriseArg::None as u32,
        expected: 0,
        got: 0,
        joint: 0,
        message: [0; SATRISE_MESSAGE_CAPACITY],
    }
}
