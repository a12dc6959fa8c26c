//! The torque ripple of sampled saturated RISE: the limit cycle that the integrated
//! `beta sgn(e2)` term of (15) leaves in discrete time.
//!
//! With the update `w_{k+1} = w_k + T h_k` and `u = G1 w` (14), the sign term moves `w_i` by
//! `beta T sgn(e2_i)` every sample. Once the error is small, the smooth part of `T h` is
//! small beside it and `e2_i` changes sign every sample: a period-2 limit cycle in which
//! `u_i` steps by `gamma1_i beta T` each sample. Hence, per joint,
//!
//! - peak-to-peak ripple `gamma1_i beta T` (N m), and
//! - total variation of the torque per second `gamma1_i beta` (N m/s), independent of `T`.
//!
//! Checked against runs of the default scenario over a grid of beta and period
//! (`tests/ripple_estimate_matches_runs.rs` in satrise-sim: the RMS per-sample torque step
//! within 5 % of the estimate, for T = 0.5 to 2 ms and beta = 5 to 50). The estimate ignores
//! the smooth part of `h`, so it is a lower bound on the largest step; it does not apply to
//! the continuous-time controller (no limit cycle there) nor to transients at the bound.

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OVector, RealField};

use crate::gains::Gains;

/// The peak-to-peak torque ripple per joint, `gamma1_i beta T` (N m), at control period
/// `period` (s).
pub fn torque_ripple<T: RealField + Copy, D: Dim>(gains: &Gains<T, D>, period: T) -> OVector<T, D>
where
    DefaultAllocator: Allocator<D>,
{
    gains.gamma1().map(|g| g * gains.beta() * period)
}

/// The total variation of the torque per second per joint in the limit cycle,
/// `gamma1_i beta` (N m/s).
pub fn torque_variation_rate<T: RealField + Copy, D: Dim>(gains: &Gains<T, D>) -> OVector<T, D>
where
    DefaultAllocator: Allocator<D>,
{
    gains.gamma1().map(|g| g * gains.beta())
}

/// The largest beta whose ripple stays within `budget` (N m, peak to peak, on the joint with
/// the largest `gamma1`) at period `period`: `budget / (gamma1_max T)`.
pub fn beta_for_ripple<T: RealField + Copy>(gamma1_max: T, budget: T, period: T) -> T {
    budget / (gamma1_max * period)
}
