//! # satrise-core: saturated RISE control with an a-priori torque bound
//!
//! A `no_std`, allocation-free, panic-free implementation of the continuous saturated RISE
//! controller for uncertain Euler-Lagrange systems
//!
//! ```text
//! M(q) q'' + Vm(q, q') q' + G(q) + F(q') + d(t) = u                    (1)
//! ```
//!
//! whose torque is bounded by construction, `|u_i| <= gamma1_i` (14), and which tracks a
//! desired trajectory asymptotically without acceleration measurements.
//!
//! ## What it guarantees
//! - **The bound, always.** For every input, valid or not, finite or not, in `f32` and `f64`,
//!   the torque returned satisfies `|u_i| <= gamma1_i` exactly in floating point. The state
//!   is kept as `w = Tanh(v)`, `s = Tanh(ef)`, clamped into `[-1, 1]` after every update, and
//!   `u = gamma1 w`; no `Cosh` is ever formed, so nothing overflows (the literal integration
//!   of `v' = Cosh^2(v) h` overflows at `|v| ~ 355`). The clamp also acts as anti-windup.
//! - **Typed errors, no state lost.** A NaN/inf input, a wrong size (`Dyn` only), a bad `dt`
//!   or an `M` that is not symmetric positive definite returns an [`Error`] naming the input;
//!   the state is unchanged, the controller latches [`Mode::Faulted`] and its safe output is
//!   zero torque until [`SatRise::reset`].
//! - **No allocation, no panic.** Fixed sizes (`Const<N>`) never allocate; the crate denies
//!   `unwrap`, `expect`, `panic!` and unchecked indexing in its own code.
//! - **Asymptotic tracking** (the paper's theorem, semi-global) when its assumptions and the
//!   sufficient conditions (25)-(26) hold, for the continuous-time law. The sampled update is
//!   forward Euler on `(w, s)`: it converges to the continuous law as `dt -> 0`, and the
//!   theorem says nothing about a finite sample period.
//!
//! ## Assumptions of the theorem (the paper's 1-4)
//! 1. `M(q)` is symmetric positive definite with `m_lower |y|^2 <= y' M y <= m_upper(q) |y|^2`.
//! 2. The disturbance `d` and its first two derivatives are bounded.
//! 3. The desired trajectory has bounded derivatives up to the 4th.
//! 4. `M(q)` (and hence `Mdot`) is known; `Vm`, `G`, `F`, `d` need not be.
//!
//! ## The printed law and the derived law
//! The paper's printed eq. (15) contradicts its own proof (its `alpha1` term lacks `M` and has
//! the wrong sign). [`Law::Derived`] (the default) redoes the step (10) -> (17):
//!
//! ```text
//! h = M (a2 Tanh(e2) + a3 e2 + a1 Sech2(e1) e2 + g2 e2) - Mdot e2 + beta sgn(e2)
//! ```
//!
//! [`Law::AsPrinted`] implements (15) as printed, to reproduce the paper.
//! [`Authors2014`] (module [`authors`]) is a third law with its own parameters and state
//! form: the one of the authors' own Simulink simulation (per-joint `gamma2`, an integrator
//! gain `ks`, `v` and `ef` integrated without limits and saturated after the integrators).
//! With per-joint `gamma1` the derived law uses `G1^-1 M G1` in place of `M` (see [`Law`]);
//! the paper's proof covers one scalar `gamma1`.
//!
//! ## Out of scope
//! Estimating `M` (bring your model), trajectory generation, and the simulator (see the
//! `satrise-sim` crate). `sgn(0) = 0` throughout.
//!
//! ## Example
//! ```
//! use satrise_core::{Gains, Law, Mode, Sample, SatRise, nalgebra::{Matrix2, U2, Vector2}};
//!
//! let gains = Gains::<f32, U2>::uniform(2.0, 1.0, 20.0, 15.0, 20.0, 1.0)?;
//! let mut ctrl = SatRise::new(gains, Law::Derived);
//! let q = Vector2::new(0.3, -0.1);
//! let zero = Vector2::zeros();
//! let m = Matrix2::new(3.9, 0.4, 0.4, 0.2);
//! let sample = Sample { q: &q, q_dot: &zero, qd: &zero, qd_dot: &zero, m: &m, m_dot: &Matrix2::zeros() };
//! let out = ctrl.update(&sample, 1e-3)?;
//! assert!(out.u.iter().all(|u| u.abs() <= 15.0));
//!
//! let bad = Vector2::new(f32::NAN, 0.0);
//! let err = ctrl.update(&Sample { q: &bad, ..sample }, 1e-3).unwrap_err();
//! assert_eq!(err.to_string(), "input q contains a non-finite value (NaN or infinity)");
//! assert_eq!(ctrl.mode(), Mode::Faulted);
//! assert_eq!(ctrl.torque(), &Vector2::zeros());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![no_std]
#![cfg_attr(docsrs, feature(doc_cfg))]
#![cfg_attr(test, allow(clippy::float_cmp, clippy::unwrap_used))]

#[cfg(feature = "std")]
extern crate std;

pub use nalgebra;

pub mod authors;
#[cfg(doc)]
mod auto_traits;
pub mod baselines;
pub mod conditions;
pub mod controller;
pub mod design;
pub mod error;
pub mod gains;
pub mod hurwitz;
pub mod law;
mod lifecycle;
pub mod math;
pub mod ripple;
pub mod spd;

pub use authors::{Authors2014, Authors2014Gains, Authors2014Signals};
pub use baselines::{
    AntiWindup, BaselineSample, ComputedTorque, ComputedTorqueSignals, PdFeedforward, PdGains,
    PdSignals, Rise, RiseGains, RiseSignals, SaturatedPd,
};
pub use conditions::{Bounds, Check, ConditionReport, check_conditions};
pub use controller::{Mode, SatRise};
pub use design::{Design, DesignSpec, design_gains};
pub use error::{Condition, Error, GainError, Input, Param, Signal};
pub use gains::Gains;
pub use hurwitz::{HurwitzCheck, hurwitz_check, linearisation};
pub use law::{Law, Sample, Signals, State};
pub use ripple::{beta_for_ripple, torque_ripple, torque_variation_rate};

/// A controller with `N` joints fixed at compile time (no allocation).
pub type SSatRise<T, const N: usize> = SatRise<T, nalgebra::Const<N>>;

/// A controller whose number of joints is chosen at run time (feature `alloc`).
#[cfg(feature = "alloc")]
#[cfg_attr(docsrs, doc(cfg(feature = "alloc")))]
pub type DSatRise<T> = SatRise<T, nalgebra::Dyn>;
