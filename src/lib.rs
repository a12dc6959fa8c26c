//! # satrise: saturated RISE control for robots
//!
//! The one-line way in: `cargo add satrise`. Re-exports the `no_std` controller core as
//! [`core`] (and at the top level) and, behind the default `sim` feature, the simulator as
//! [`sim`]. Firmware that must stay `no_std` depends on `satrise-core` directly.

pub use satrise_core as core;
pub use satrise_core::*;

#[cfg(feature = "sim")]
pub use satrise_sim as sim;

/// The README's Rust example, compiled and run as a doc test so it cannot rot.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
