//! Closed-loop simulation of Euler-Lagrange plants under saturated RISE control.
//!
//! Building blocks (all `f64`, nalgebra `DVector`/`DMatrix`, allocation-free per step):
//!
//! * [`plant`]: the [`plant::Plant`] trait for the paper's plant (1);
//!   [`plants`]: analytic plants (two-link direct-drive arm, pendulum, n-link vertical arm).
//! * [`integrator`]: fixed-step RK4 and semi-implicit Euler, and [`integrator::PlantRhs`].
//! * [`trajectory`]: C4 desired trajectories with exact derivatives up to the 4th
//!   (Assumption 3); [`disturbance`]: smooth disturbances with exact `d'`, `d''`
//!   (Assumption 2).
//! * [`measurement`]: seeded noise, encoder quantisation, velocity estimation.
//! * [`plot`]: a dependency-free SVG line-plot writer.
//! * [`linalg`]: an in-place Cholesky solve used by the plants' forward dynamics.
//! * [`monitor`]: `V_L` (31) and `P` (29) along a run; [`lyapunov`]: whether `V_L` can
//!   decrease near the origin at all for given gains; `certificate` (feature `sdp`): a
//!   Lyapunov certificate per joint by semidefinite programming, with its decay rate.
//! * [`simulate`]: the closed loop's API (options, errors, the work and storage [`Budget`],
//!   [`simulate::RunControl`] for progress and cancellation); the loop itself is generic over
//!   the dimension and runs on fixed-size vectors for n = 1..=7 (see [`dim_plant`]), with
//!   every logged sample going to a [`sink::Sink`] (memory, streamed CSV, none).
//!
//! [`Budget`]: simulate::Budget

pub mod admissible;
pub mod any_plant;
pub mod assumptions;
pub mod bounds;
#[cfg(feature = "sdp")]
pub mod certificate;
pub mod cli;
pub mod compare;
pub mod compare_tune;
pub mod controllers;
pub mod dim_plant;
pub mod disturbance;
mod engine;
pub mod external;
pub mod forward_failure;
pub mod inertia_range;
pub mod integrator;
pub mod linalg;
pub mod log;
pub mod lyapunov;
pub mod measurement;
pub mod metrics;
pub mod monitor;
pub mod npy;
pub mod plant;
pub mod plants;
pub mod plot;
pub mod rapier_plant;
pub mod robot;
pub mod robustness;
pub mod run_files;
pub mod sampled;
pub mod scenario;
pub mod simulate;
pub mod sink;
pub mod smoothness;
pub mod snr;
pub mod sublevel;
pub mod trajectory;
pub mod trajectory_sum;
pub mod tune;
pub mod whole_start;
