//! Baseline controllers a user would pick instead of saturated RISE, for comparisons: the
//! original (unsaturated) RISE with an optional clamp and anti-windup, PD plus feedforward,
//! saturated PD plus gravity, and computed torque, each with a clamped output.
//!
//! They share one input, [`BaselineSample`], read only the fields their law uses, and follow
//! the conventions of [`SatRise`](crate::SatRise): `no_std`, allocation-free after
//! construction for `Const<N>`, gains validated at construction ([`GainError`](crate::GainError)),
//! typed [`Error`](crate::Error)s naming the input, and the [`Mode`](crate::Mode) state
//! machine with a latched fault and zero torque until `reset()`. Each output struct exposes
//! the commanded (unclamped) torque `u_commanded`, the applied torque `u` and every term.

pub mod computed_torque;
pub mod pd;
pub mod rise;
mod sample;

pub use computed_torque::{ComputedTorque, ComputedTorqueSignals};
pub use pd::{PdFeedforward, PdGains, PdSignals, SaturatedPd};
pub use rise::{AntiWindup, Rise, RiseGains, RiseSignals};
pub use sample::BaselineSample;
