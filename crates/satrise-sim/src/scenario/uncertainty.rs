//! Scenario keys for payloads (`[[payloads]]`) and for an uncertainty set (`[uncertainty]`),
//! and how payloads are applied to the plant and the controller's model.
//!
//! ```toml
//! [[payloads]]            # a rigid body attached to a URDF link
//! link = "panda_hand"
//! mass = 2.0              # kg
//! com = [0, 0, 0.05]      # m, in the link frame (default: the link origin)
//! inertia = [0, 0, 0, 0, 0, 0]  # ixx ixy ixz iyy iyz izz about the com (default: point mass)
//! on = "plant"            # "plant" (default: the robot picked it up, the model does not
//!                         # know), "model" or "both"
//!
//! [uncertainty]           # the set `satrise robustness` runs the controller over
//! payload = { link = "panda_hand", mass = [0.0, 2.0], com = [0, 0, 0.05] }
//! inertia_scale = [0.8, 1.2]                      # factor on every body of the plant
//! link_inertia_scale = { panda_link5 = [0.9, 1.5] } # factor on the body holding the link
//! sampling = "grid"       # or "random" (uniform, `seed`)
//! points = 5              # per range on the grid; in all when random
//! seed = 0
//! tolerance = 1e-3        # rad: max over joints of the per-joint RMS e1 that passes
//! max_bound_share = 0.01  # largest share of time near the torque bound that passes
//! ```

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::ScenarioError;
use crate::any_plant::AnyPlant;
use crate::robot::{Payload, PayloadError, UrdfPlant};

/// Which dynamics a payload is added to.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PayloadTarget {
    /// The true plant only (the controller's model does not know it).
    #[default]
    Plant,
    /// The controller's model only.
    Model,
    /// Both.
    Both,
}

/// `[[payloads]]`: a rigid body attached to a URDF link.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PayloadSpec {
    /// The URDF link.
    pub link: String,
    /// kg.
    pub mass: f64,
    /// Centre of mass in the link frame, m.
    #[serde(default)]
    pub com: [f64; 3],
    /// `[ixx, ixy, ixz, iyy, iyz, izz]` about the centre of mass, kg m^2 (default: a point
    /// mass).
    #[serde(default)]
    pub inertia: [f64; 6],
    /// "plant" (default), "model" or "both".
    #[serde(default)]
    pub on: PayloadTarget,
}

impl PayloadSpec {
    /// The payload.
    pub fn payload(&self) -> Payload {
        Payload::rigid_body(self.link.clone(), self.mass, self.com, self.inertia)
    }
}

/// The payload range of an uncertainty set.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PayloadRangeSpec {
    /// The URDF link.
    pub link: String,
    /// `[lower, upper]`, kg.
    pub mass: [f64; 2],
    /// Centre of mass in the link frame, m.
    #[serde(default)]
    pub com: [f64; 3],
    /// Rotational inertia about the centre of mass at the upper mass, kg m^2; lighter samples
    /// get it scaled by `mass / upper` (the same shape, less dense).
    #[serde(default)]
    pub inertia: [f64; 6],
}

/// How the set is sampled.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SamplingSpec {
    /// Every combination of `points` evenly spaced values per range, ends included.
    #[default]
    Grid,
    /// `points` samples, each range uniform, from `seed`.
    Random,
}

fn five() -> usize {
    5
}

fn share() -> f64 {
    0.01
}

/// `[uncertainty]`: the set `satrise robustness` runs the designed controller over.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct UncertaintySpec {
    /// A payload of uncertain mass on the plant.
    pub payload: Option<PayloadRangeSpec>,
    /// `[lower, upper]` factor on the inertia of every body of the plant.
    pub inertia_scale: Option<[f64; 2]>,
    /// `[lower, upper]` factor on the inertia of the body holding each named link.
    #[serde(default)]
    pub link_inertia_scale: BTreeMap<String, [f64; 2]>,
    /// "grid" (default) or "random".
    #[serde(default)]
    pub sampling: SamplingSpec,
    /// Values per range (grid) or samples (random); default 5.
    #[serde(default = "five")]
    pub points: usize,
    /// Seed of random sampling.
    #[serde(default)]
    pub seed: u64,
    /// A case passes when the largest per-joint RMS e1 (rad) is at most this.
    pub tolerance: f64,
    /// ... and the share of time near the torque bound (`metrics.saturation_threshold`) is
    /// at most this (default 0.01).
    #[serde(default = "share")]
    pub max_bound_share: f64,
}

fn invalid(key: &str, message: impl Into<String>) -> ScenarioError {
    ScenarioError::Invalid {
        key: key.to_owned(),
        message: message.into(),
    }
}

/// Adds the payloads to `plant` or `model` (each a URDF robot), naming `payloads[k]`.
///
/// # Errors
/// [`ScenarioError::Invalid`] with key `payloads[k]` (or `payloads[k].link`) when the plant
/// is not a URDF robot or the payload is refused.
pub fn apply_payloads(
    payloads: &[PayloadSpec],
    plant: &mut AnyPlant,
    model: &mut AnyPlant,
) -> Result<(), ScenarioError> {
    for (k, p) in payloads.iter().enumerate() {
        let key = format!("payloads[{k}]");
        let (on_plant, on_model) = match p.on {
            PayloadTarget::Plant => (true, false),
            PayloadTarget::Model => (false, true),
            PayloadTarget::Both => (true, true),
        };
        if on_plant {
            add_payloads(plant, &[p.payload()], &key)?;
        }
        if on_model {
            add_payloads(model, &[p.payload()], &key)?;
        }
    }
    Ok(())
}

/// The payload key a [`PayloadError`] is about.
fn field(e: &PayloadError) -> &'static str {
    match e {
        PayloadError::Mass { .. } => "mass",
        PayloadError::Com { .. } => "com",
        PayloadError::Inertia { .. } => "inertia",
        _ => "link",
    }
}

/// `plant` with `payloads` merged in.
pub(crate) fn add_payloads(
    plant: &mut AnyPlant,
    payloads: &[Payload],
    key: &str,
) -> Result<(), ScenarioError> {
    let AnyPlant::Urdf(robot) = plant else {
        return Err(invalid(
            key,
            "payloads need a URDF robot (kind = \"urdf\", \"synthetic_arm\" or two_link with urdf = true)",
        ));
    };
    let m = robot
        .model()
        .with_payloads(payloads)
        .map_err(|e| invalid(&format!("{key}.{}", field(&e)), e.to_string()))?;
    *robot = UrdfPlant::new(m);
    Ok(())
}

/// `plant` with its bodies' inertias scaled (`"*"`: every body).
pub(crate) fn scale_inertias(
    plant: &mut AnyPlant,
    scales: &[(String, f64)],
    key: &str,
) -> Result<(), ScenarioError> {
    let AnyPlant::Urdf(robot) = plant else {
        return Err(invalid(key, "inertia scales need a URDF robot plant"));
    };
    let m = robot
        .model()
        .with_inertia_scales(scales)
        .map_err(|e| invalid(key, e.to_string()))?;
    *robot = UrdfPlant::new(m);
    Ok(())
}
