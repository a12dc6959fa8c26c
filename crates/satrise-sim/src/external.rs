//! Plants that integrate themselves (an independent physics engine such as rapier), driven by
//! joint torques and read back as `q`, `q'`. The simulator runs its sampled mode against them
//! (zero-order hold over `substeps` engine steps); continuous mode needs a [`crate::plant::Plant`].

use nalgebra::DVector;

/// Why an external plant refused a call.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ExternalPlantError {
    /// A vector had the wrong length.
    #[error("{what} has length {got}, expected {expected}")]
    DimensionMismatch {
        /// Which argument.
        what: &'static str,
        /// The plant's dof.
        expected: usize,
        /// What came.
        got: usize,
    },
    /// A value was not finite or out of range (the message says which).
    #[error("invalid input: {0}")]
    Invalid(String),
    /// The engine's state became non-finite.
    #[error("engine state is not finite")]
    Diverged,
}

/// A plant stepped by its own integrator.
pub trait ExternalPlant: Send {
    /// Number of actuated joints `n`.
    fn dof(&self) -> usize;

    /// Puts the plant at `q0`, `qdot0` (length n) at rest otherwise.
    ///
    /// # Errors
    /// [`ExternalPlantError`] for wrong lengths or non-finite values.
    fn reset(&mut self, q0: &DVector<f64>, qdot0: &DVector<f64>) -> Result<(), ExternalPlantError>;

    /// Advances by `dt` seconds with the joint torques `tau` (length n, N m) held.
    ///
    /// # Errors
    /// [`ExternalPlantError`] for wrong lengths, non-finite input or a diverged engine.
    fn step(&mut self, tau: &DVector<f64>, dt: f64) -> Result<(), ExternalPlantError>;

    /// Writes the current `q`, `q'` (length n).
    fn state(&self, q: &mut DVector<f64>, qdot: &mut DVector<f64>);
}
