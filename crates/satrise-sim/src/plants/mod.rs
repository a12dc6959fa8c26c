//! Analytic plants.

mod friction;
mod n_link;
mod pendulum;
mod two_link;

pub use friction::{DEFAULT_FRICTION_SHARPNESS, smooth_friction};
pub use n_link::{Link, NLinkArm, NLinkError, NLinkWorkspace};
pub use pendulum::Pendulum;
pub use two_link::TwoLinkArm;
