//! Scenario files (TOML): every option of a run, with errors that name the key.
//!
//! The default scenario of `satrise run` is `scenarios/default.toml`, embedded as
//! [`DEFAULT_SCENARIO`]. What a file declares is in `spec` (serde structs, re-exported
//! here); how it becomes a runnable [`Built`] (plants, controller, trajectory, disturbance,
//! sensor, options, every check naming its key) is in `build`.

mod build;
mod overrides;
mod reference;
mod spec;
mod uncertainty;
mod validate;

pub use build::Built;
pub use overrides::set_dotted;
pub use spec::*;
pub use uncertainty::*;

use crate::measurement::SensorError;
use crate::plants::NLinkError;
use crate::robot::RobotError;
use crate::simulate::SimError;
use satrise_core::GainError;

/// The embedded default scenario (TOML).
pub const DEFAULT_SCENARIO: &str = include_str!("../../scenarios/default.toml");

/// Why a scenario could not be read, built or run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("cannot read scenario {path}: {message}")]
    Io {
        /// The path.
        path: String,
        /// The OS error.
        message: String,
    },
    /// Not valid TOML, an unknown key or a value of the wrong type (the message names the key
    /// and line).
    #[error("invalid scenario: {0}")]
    Parse(String),
    /// A value is out of range or inconsistent with another.
    #[error("invalid scenario: {key}: {message}")]
    Invalid {
        /// The offending key, e.g. `simulation.q0`.
        key: String,
        /// What is wrong.
        message: String,
    },
    /// The controller gains were rejected.
    #[error("invalid scenario: controller: {0}")]
    Gains(GainError),
    /// The URDF robot could not be loaded.
    #[error("invalid scenario: plant: {0}")]
    Robot(RobotError),
    /// The n-link arm was rejected.
    #[error("invalid scenario: plant: {0}")]
    NLink(NLinkError),
    /// The sensor configuration was rejected.
    #[error("invalid scenario: sensor: {0}")]
    Sensor(SensorError),
    /// The run itself failed.
    #[error(transparent)]
    Simulation(SimError),
    /// The run finished but one of its metrics overflowed although every input was finite
    /// (a start far from the trajectory, `simulation.q0 = [1e200, -1e200]`, squares the error
    /// to infinity).
    #[error(
        "the run's metric {metric} overflowed although every input was finite (inputs out of range, e.g. simulation.q0 or qdot0 far from the trajectory)"
    )]
    Overflow {
        /// The metric, e.g. `rms_e1`.
        metric: &'static str,
    },
}
