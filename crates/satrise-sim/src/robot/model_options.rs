//! Options for building a [`Model`](super::Model) from a URDF.

use nalgebra::Vector3;

/// Default gravity (m/s^2), along `-z` of the root link.
pub const DEFAULT_GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

/// Default friction sharpness `k` (s/rad): `tanh(k q')` reaches 0.76 of the Coulomb level at
/// `|q'| = 0.01` rad/s and 0.9999 at 0.05 rad/s.
pub const DEFAULT_FRICTION_SHARPNESS: f64 = 100.0;

/// How to reduce and configure a URDF model (like Pinocchio's `buildReducedModel`).
///
/// - `actuated: None` keeps every movable joint not listed in `locked` as actuated.
/// - `actuated: Some(names)` keeps exactly those; every other movable joint is locked, at its
///   value in `locked` if listed there, else at `0`.
///
/// Locked joints become fixed with `jMc(value)` folded into their transform (their mass is
/// merged into the parent body).
#[derive(Clone, Debug, PartialEq)]
pub struct ModelOptions {
    /// Actuated joint names (see the type docs), or `None` for all not locked.
    pub actuated: Option<Vec<String>>,
    /// Locked joints and their values (rad or m).
    pub locked: Vec<(String, f64)>,
    /// Gravity in the root link frame (m/s^2).
    pub gravity: Vector3<f64>,
    /// Friction sharpness `k` (s/rad) of `F(q') = fd q' + fs tanh(k q')`.
    pub friction_sharpness: f64,
}

impl Default for ModelOptions {
    fn default() -> Self {
        Self {
            actuated: None,
            locked: Vec::new(),
            gravity: Vector3::from(DEFAULT_GRAVITY),
            friction_sharpness: DEFAULT_FRICTION_SHARPNESS,
        }
    }
}

impl ModelOptions {
    /// Options that lock the named joints at the given values, everything else actuated.
    pub fn locking<S: Into<String>>(locked: impl IntoIterator<Item = (S, f64)>) -> Self {
        Self {
            locked: locked.into_iter().map(|(n, v)| (n.into(), v)).collect(),
            ..Self::default()
        }
    }

    /// Options that actuate exactly the named joints, locking all others at `0`.
    pub fn actuating<S: Into<String>>(actuated: impl IntoIterator<Item = S>) -> Self {
        Self {
            actuated: Some(actuated.into_iter().map(Into::into).collect()),
            ..Self::default()
        }
    }
}
