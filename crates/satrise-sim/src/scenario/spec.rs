//! What a scenario file declares: the serde structs of every section, and parsing.

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::{DEFAULT_SCENARIO, ScenarioError};

/// A whole scenario.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// The true plant.
    pub plant: PlantSpec,
    /// The controller's model (default: the plant itself, exactly).
    #[serde(default)]
    pub model: ModelSpec,
    /// The controller.
    pub controller: ControllerSpec,
    /// The desired trajectory.
    pub trajectory: TrajectorySpec,
    /// The disturbance (default: none).
    #[serde(default)]
    pub disturbance: DisturbanceSpec,
    /// The run.
    pub simulation: SimulationSpec,
    /// Measurement effects (default: perfect sensing).
    #[serde(default)]
    pub sensor: Option<SensorSpec>,
    /// Metric windows.
    #[serde(default)]
    pub metrics: MetricsSpec,
    /// The controllers `satrise compare` runs beside `controller` (ignored by `run`).
    #[serde(default)]
    pub baselines: Vec<ControllerSpec>,
    /// Payloads attached to links of a URDF plant or model (see [`super::PayloadSpec`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub payloads: Vec<super::PayloadSpec>,
    /// The uncertainty set of `satrise robustness` (ignored by `run`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub uncertainty: Option<super::UncertaintySpec>,
}

/// One number per joint of the two-link arm under `key`; serde's own errors ("invalid
/// length 1, expected an array of length 2 in `plant`") do not name the key.
fn pair<'de, D: serde::Deserializer<'de>>(d: D, key: &str) -> Result<Option<[f64; 2]>, D::Error> {
    use serde::de::Error as _;
    let v = Vec::<f64>::deserialize(d).map_err(|e| D::Error::custom(format!("{key}: {e}")))?;
    match v.as_slice() {
        [a, b] => Ok(Some([*a, *b])),
        _ => Err(D::Error::custom(format!(
            "{key}: has {} entries, the two-link arm has 2 joints",
            v.len()
        ))),
    }
}

fn plant_fd<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<[f64; 2]>, D::Error> {
    pair(d, "plant.fd")
}

fn plant_fs<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<[f64; 2]>, D::Error> {
    pair(d, "plant.fs")
}

/// A plant, by kind.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum PlantSpec {
    /// The two-link arm; every parameter defaults to the literature's value.
    TwoLink {
        /// kg m^2.
        p1: Option<f64>,
        /// kg m^2.
        p2: Option<f64>,
        /// kg m^2.
        p3: Option<f64>,
        /// Viscous friction, N m s.
        #[serde(default, deserialize_with = "plant_fd")]
        fd: Option<[f64; 2]>,
        /// Coulomb friction level, N m.
        #[serde(default, deserialize_with = "plant_fs")]
        fs: Option<[f64; 2]>,
        /// k of `tanh(k q')`, s/rad.
        friction_sharpness: Option<f64>,
        /// Build the same arm as a URDF robot (our RNEA/CRBA dynamics; required for
        /// `simulation.engine = "rapier"`), see [`crate::robot::synthetic::two_link_urdf`].
        #[serde(default)]
        urdf: bool,
    },
    /// A pendulum (uniform rod).
    Pendulum {
        /// Length, m.
        length: f64,
        /// Mass, kg.
        mass: f64,
        /// Viscous friction, N m s.
        #[serde(default)]
        viscous: f64,
        /// Coulomb friction level, N m.
        #[serde(default)]
        coulomb: f64,
        /// Gravity, m/s^2 (default 9.81; 0 for a rotary joint on a vertical axis).
        gravity: Option<f64>,
    },
    /// An n-link planar arm in a vertical plane (uniform rods).
    NLink {
        /// The links, base first.
        links: Vec<LinkSpec>,
        /// Gravity, m/s^2 (default 9.81).
        gravity: Option<f64>,
    },
    /// The synthetic serial arm of [`crate::robot::synthetic::serial_arm_urdf`] (URDF text
    /// generated in code, so it needs no file).
    SyntheticArm {
        /// Number of revolute joints.
        dof: usize,
    },
    /// A robot from a URDF file.
    Urdf {
        /// Path of the URDF file.
        path: String,
        /// Actuated joints (default: all movable joints not locked).
        actuated: Option<Vec<String>>,
        /// Locked joints and their values.
        #[serde(default)]
        locked: BTreeMap<String, f64>,
        /// Order of the joints (and of every logged vector): `"urdf"` (default, the file's
        /// depth-first order) or `"pinocchio"` (Pinocchio's `model.names` order).
        #[serde(default)]
        joint_order: JointOrderSpec,
        /// Load links whose rotational inertia is not positive semidefinite (as Pinocchio
        /// does), with a warning, instead of failing (default false).
        #[serde(default)]
        accept_indefinite_inertia: bool,
    },
}

/// `plant.joint_order` of a URDF plant (see [`crate::robot::JointOrder`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum JointOrderSpec {
    /// The file's depth-first order.
    #[default]
    Urdf,
    /// Pinocchio's order (children sorted by joint name).
    Pinocchio,
}

impl From<JointOrderSpec> for crate::robot::JointOrder {
    fn from(o: JointOrderSpec) -> Self {
        match o {
            JointOrderSpec::Urdf => crate::robot::JointOrder::Urdf,
            JointOrderSpec::Pinocchio => crate::robot::JointOrder::Pinocchio,
        }
    }
}

/// One link of an n-link arm.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct LinkSpec {
    /// m.
    pub length: f64,
    /// kg.
    pub mass: f64,
    /// N m s.
    #[serde(default)]
    pub viscous: f64,
    /// N m.
    #[serde(default)]
    pub coulomb: f64,
}

/// The controller's model.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ModelSpec {
    /// A different plant as the model (default: the true plant).
    pub plant: Option<PlantSpec>,
    /// Factor on the model's `M` and `Mdot` (default 1).
    #[serde(default = "one")]
    pub inertia_scale: f64,
}

impl Default for ModelSpec {
    fn default() -> Self {
        Self {
            plant: None,
            inertia_scale: 1.0,
        }
    }
}

fn one() -> f64 {
    1.0
}

/// One number for all joints or one per joint.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(untagged)]
pub enum PerJoint {
    /// The same for every joint.
    One(f64),
    /// One per joint.
    Each(Vec<f64>),
}

/// A controller, chosen by `kind` (default `satrise`). Each kind reads its own keys; a key
/// another kind uses is an error naming it.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerSpec {
    /// "satrise" (default), "rise", "pd_feedforward", "saturated_pd" or "computed_torque".
    #[serde(default)]
    pub kind: ControllerKind,
    /// satrise: "derived" (default), "as_printed" or "authors_2014".
    pub law: Option<LawSpec>,
    /// satrise, rise: alpha1.
    pub alpha1: Option<f64>,
    /// satrise, rise: alpha2.
    pub alpha2: Option<f64>,
    /// satrise: alpha3, one number or one per joint (`A3 = diag(alpha3_i)`).
    pub alpha3: Option<PerJoint>,
    /// satrise: the torque bound, one number or one per joint.
    pub gamma1: Option<PerJoint>,
    /// satrise: gamma2 (one number; one per joint with `law = "authors_2014"` only).
    pub gamma2: Option<PerJoint>,
    /// satrise, rise: beta.
    pub beta: Option<f64>,
    /// rise: ks; satrise with `law = "authors_2014"`: the gain of both integrators.
    pub ks: Option<f64>,
    /// satrise with `law = "authors_2014"`: the level of the Saturate block after the `v`
    /// integrator (default 3, the authors' model).
    pub v_limit: Option<f64>,
    /// satrise with `law = "authors_2014"`: the level of the Saturate block after the `ef`
    /// integrator (default 2, the authors' model).
    pub ef_limit: Option<f64>,
    /// rise: conditional integration when clamped (default false).
    pub anti_windup: Option<bool>,
    /// pd_feedforward, saturated_pd, computed_torque: proportional gain(s).
    pub kp: Option<PerJoint>,
    /// pd_feedforward, saturated_pd, computed_torque: derivative gain(s).
    pub kd: Option<PerJoint>,
    /// saturated_pd: level(s) of the proportional tanh.
    pub s_p: Option<PerJoint>,
    /// saturated_pd: level(s) of the derivative tanh.
    pub s_d: Option<PerJoint>,
    /// Baselines: the output clamp (required except for rise, where it is optional).
    pub limit: Option<PerJoint>,
}

/// The controller kinds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ControllerKind {
    /// Saturated RISE.
    #[default]
    Satrise,
    /// RISE (Xian et al. 2004).
    Rise,
    /// PD plus feedforward.
    PdFeedforward,
    /// Saturated PD plus gravity.
    SaturatedPd,
    /// Computed torque.
    ComputedTorque,
}

impl ControllerKind {
    /// The name used in scenario files.
    pub fn name(self) -> &'static str {
        match self {
            Self::Satrise => "satrise",
            Self::Rise => "rise",
            Self::PdFeedforward => "pd_feedforward",
            Self::SaturatedPd => "saturated_pd",
            Self::ComputedTorque => "computed_torque",
        }
    }
}

/// The law's name in scenario files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LawSpec {
    /// [`satrise_core::Law::Derived`].
    #[default]
    Derived,
    /// [`satrise_core::Law::AsPrinted`].
    AsPrinted,
    /// [`satrise_core::Authors2014`]: the law of the authors' Simulink model.
    #[serde(rename = "authors_2014")]
    Authors2014,
}

/// Per-joint desired trajectories.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TrajectorySpec {
    /// One per joint.
    pub joints: Vec<JointTrajectorySpec>,
}

/// One joint's trajectory.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum JointTrajectorySpec {
    /// `offset + amplitude sin(omega t + phase) (1 - exp(-start_rate t^3))`.
    Sine {
        /// rad.
        #[serde(default)]
        offset: f64,
        /// rad.
        amplitude: f64,
        /// rad/s.
        omega: f64,
        /// rad.
        #[serde(default)]
        phase: f64,
        /// c of the smooth start, 1/s^3 (absent: no smooth start).
        start_rate: Option<f64>,
        /// What the start factor multiplies: "oscillation" (default, `qd(0) = offset`) or
        /// "whole" (offset too, `qd(0) = 0`: the authors' TAC 2014 simulation).
        #[serde(default, skip_serializing_if = "is_default")]
        start_on: StartOn,
        /// Unit of offset and amplitude: "rad" (default) or "degrees".
        #[serde(default, skip_serializing_if = "is_default")]
        units: AngleUnit,
        /// The value of pi of the degree conversion (default the exact one; the authors'
        /// model uses 3.1415). Only with `units = "degrees"`.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        pi: Option<f64>,
    },
    /// A C4 rest-to-rest move.
    PointToPoint {
        /// rad.
        start: f64,
        /// rad.
        end: f64,
        /// Start time, s.
        #[serde(default)]
        t0: f64,
        /// s.
        duration: f64,
    },
    /// A constant position.
    Constant {
        /// rad.
        value: f64,
    },
    /// A sum of constants and sinusoids, the start factor on the oscillation or on the whole
    /// reference ([`crate::trajectory_sum`]).
    Sum {
        /// The terms, summed.
        terms: Vec<SumTermSpec>,
        /// c of the smooth start, 1/s^3 (absent: no smooth start).
        start_rate: Option<f64>,
        /// What the start factor multiplies: "oscillation" (default: the sine terms) or
        /// "whole" (the constants too, `qd(0) = 0`).
        #[serde(default, skip_serializing_if = "is_default")]
        start_on: StartOn,
        /// Unit of the terms' constants and amplitudes: "rad" (default) or "degrees".
        #[serde(default, skip_serializing_if = "is_default")]
        units: AngleUnit,
        /// The value of pi of the degree conversion (only with `units = "degrees"`).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        pi: Option<f64>,
    },
    /// A sampled reference, interpolated by a natural cubic spline ([`crate::sampled`]): either
    /// `times` and `values`, or a `file` (`.csv` or `.npy`, times in column 0).
    Sampled {
        /// Sample times, s, strictly increasing, covering `[0, simulation.duration]`.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        times: Option<Vec<f64>>,
        /// Sample values, in `units`.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        values: Option<Vec<f64>>,
        /// A `.csv` or `.npy` table (relative to the scenario file), instead of `times` and
        /// `values`.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        file: Option<String>,
        /// The file's column of this joint's values (default 1; column 0 holds the times).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        column: Option<usize>,
        /// Unit of the values: "rad" (default) or "degrees".
        #[serde(default, skip_serializing_if = "is_default")]
        units: AngleUnit,
        /// The value of pi of the degree conversion (only with `units = "degrees"`).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        pi: Option<f64>,
    },
}

/// One term of a `kind = "sum"` trajectory, in the trajectory's unit.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum SumTermSpec {
    /// A constant.
    Constant {
        /// rad or degrees.
        value: f64,
    },
    /// `amplitude sin(omega t + phase)`.
    Sine {
        /// rad or degrees.
        amplitude: f64,
        /// rad/s.
        omega: f64,
        /// rad.
        #[serde(default)]
        phase: f64,
    },
}

/// What a sine trajectory's start factor multiplies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StartOn {
    /// The oscillation only: `offset + A sin(.) s(t)`.
    #[default]
    Oscillation,
    /// The whole reference: `(offset + A sin(.)) s(t)`.
    Whole,
}

/// Whether `x` is its type's default (serialization leaves defaults out).
fn is_default<T: Default + PartialEq>(x: &T) -> bool {
    *x == T::default()
}

/// The unit of a trajectory's angles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum AngleUnit {
    /// Radians (or metres for a prismatic joint).
    #[default]
    Rad,
    /// Degrees, converted with `pi / 180`.
    Degrees,
}

/// `value` as one of `names` under `key` (serde's message inside a tagged trajectory entry
/// names the value but not the key).
fn named<'de, D: serde::Deserializer<'de>, T: Copy>(
    d: D,
    key: &str,
    names: &[(&str, T)],
) -> Result<T, D::Error> {
    use serde::de::Error as _;
    let s = String::deserialize(d).map_err(|e| D::Error::custom(format!("{key}: {e}")))?;
    names
        .iter()
        .find(|(n, _)| *n == s)
        .map(|(_, v)| *v)
        .ok_or_else(|| {
            let expected: Vec<String> = names.iter().map(|(n, _)| format!("\"{n}\"")).collect();
            D::Error::custom(format!(
                "{key}: unknown value \"{s}\", expected {}",
                expected.join(" or ")
            ))
        })
}

impl<'de> Deserialize<'de> for StartOn {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        named(
            d,
            "trajectory start_on",
            &[("oscillation", Self::Oscillation), ("whole", Self::Whole)],
        )
    }
}

impl<'de> Deserialize<'de> for AngleUnit {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        named(
            d,
            "trajectory units",
            &[("rad", Self::Rad), ("degrees", Self::Degrees)],
        )
    }
}

/// Per-joint disturbances.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DisturbanceSpec {
    /// One list of terms per joint (summed).
    #[serde(default)]
    pub joints: Vec<Vec<TermSpec>>,
}

/// One smooth disturbance term, N m.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum TermSpec {
    /// A bias.
    Constant {
        /// N m.
        amplitude: f64,
    },
    /// `amplitude sin(omega t + phase)`.
    Sine {
        /// N m.
        amplitude: f64,
        /// rad/s.
        omega: f64,
        /// rad.
        #[serde(default)]
        phase: f64,
    },
    /// `amplitude exp(-((t - center)/width)^2)`.
    Gaussian {
        /// N m.
        amplitude: f64,
        /// s.
        center: f64,
        /// s.
        width: f64,
    },
    /// A compactly supported smooth bump.
    Bump {
        /// N m.
        amplitude: f64,
        /// s.
        center: f64,
        /// s.
        half_width: f64,
    },
}

/// The run.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    /// s.
    pub duration: f64,
    /// "sampled" (default) or "continuous".
    #[serde(default)]
    pub mode: ModeSpec,
    /// Control period (sampled) or RK4 step (continuous), s.
    pub period: f64,
    /// Plant RK4 steps per control period.
    #[serde(default = "one_usize")]
    pub substeps: usize,
    /// One-sample computation delay.
    #[serde(default)]
    pub delay: bool,
    /// Initial positions (default zeros).
    pub q0: Option<Vec<f64>>,
    /// Initial velocities (default zeros).
    pub qdot0: Option<Vec<f64>>,
    /// Actuator clamp per joint (default none).
    pub actuator_limit: Option<PerJoint>,
    /// Log every n-th sample.
    #[serde(default = "one_usize")]
    pub decimation: usize,
    /// Run the Lyapunov monitor (default true; off with the rapier engine).
    #[serde(default = "yes")]
    pub monitor: bool,
    /// The true plant's integrator: "rk4" (default) or "rapier" (URDF plants only: the robot
    /// in the rapier physics engine, f32, its own integrator; `substeps` engine steps per
    /// control period).
    #[serde(default)]
    pub engine: EngineSpec,
}

/// The true plant's integrator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EngineSpec {
    /// Our RK4 on our own rigid-body dynamics.
    #[default]
    Rk4,
    /// The rapier physics engine.
    Rapier,
}

fn one_usize() -> usize {
    1
}

fn yes() -> bool {
    true
}

/// The control mode's name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ModeSpec {
    /// Sampled with zero-order hold.
    #[default]
    Sampled,
    /// Controller integrated with the plant.
    Continuous,
}

/// Measurement effects.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SensorSpec {
    /// rad.
    #[serde(default)]
    pub q_noise_std: f64,
    /// The position noise by its signal-to-noise ratio, dB, instead of `q_noise_std`
    /// ([`crate::snr`]: against `q_signal_power`, or the desired trajectory's mean square).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub q_noise_snr_db: Option<f64>,
    /// The signal power `q_noise_snr_db` is relative to, rad^2 (default: measured on `qd`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub q_signal_power: Option<f64>,
    /// rad/s.
    #[serde(default)]
    pub qdot_noise_std: f64,
    /// Encoder counts per revolution.
    pub counts_per_rev: Option<f64>,
    /// "measured" (default) or "difference".
    #[serde(default)]
    pub velocity: VelocitySpec,
    /// Low-pass cutoff of the difference velocity, Hz.
    pub cutoff_hz: Option<f64>,
    /// Noise seed.
    #[serde(default)]
    pub seed: u64,
}

/// Velocity source's name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum VelocitySpec {
    /// Measured (true plus noise).
    #[default]
    Measured,
    /// Backward difference of the measured position.
    Difference,
}

/// Metric windows.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MetricsSpec {
    /// Start of the tracking window, s (default: the last third).
    pub window_start: Option<f64>,
    /// Near-saturation threshold (default 0.95).
    pub saturation_threshold: Option<f64>,
}

impl Scenario {
    /// Parses TOML.
    ///
    /// # Errors
    /// [`ScenarioError::Parse`] naming the key and line of the first problem.
    pub fn from_toml(text: &str) -> Result<Self, ScenarioError> {
        toml::from_str(text).map_err(|e| ScenarioError::Parse(e.to_string()))
    }

    /// Reads and parses a TOML file.
    ///
    /// # Errors
    /// [`ScenarioError::Io`] or [`ScenarioError::Parse`].
    pub fn from_file(path: &Path) -> Result<Self, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Self::from_toml(&text)
    }

    /// The embedded default scenario.
    ///
    /// # Errors
    /// Never in practice (the embedded file is tested).
    pub fn default_scenario() -> Result<Self, ScenarioError> {
        Self::from_toml(DEFAULT_SCENARIO)
    }

    /// The same scenario with its relative paths (URDF files of the plant and the model, the
    /// files of sampled trajectories) joined to `base`, so that it runs the same from any directory: what `satrise run`
    /// writes as `scenario.toml`.
    ///
    /// # Example
    /// ```
    /// use satrise_sim::scenario::Scenario;
    /// let s = Scenario::default_scenario()?;
    /// let again = Scenario::from_toml(&s.resolved(std::path::Path::new("/tmp")).to_toml()?)?;
    /// assert_eq!(again, s);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn resolved(&self, base: &Path) -> Self {
        let resolve = |p: &mut PlantSpec| {
            if let PlantSpec::Urdf { path, .. } = p {
                *path = base.join(&*path).display().to_string();
            }
        };
        let mut s = self.clone();
        resolve(&mut s.plant);
        if let Some(p) = s.model.plant.as_mut() {
            resolve(p);
        }
        for j in &mut s.trajectory.joints {
            if let JointTrajectorySpec::Sampled {
                file: Some(file), ..
            } = j
            {
                *file = base.join(&*file).display().to_string();
            }
        }
        s
    }

    /// The scenario as TOML, every default written out; [`Scenario::from_toml`] reads it
    /// back to an equal scenario.
    ///
    /// # Errors
    /// [`ScenarioError::Parse`] if a value has no TOML form.
    pub fn to_toml(&self) -> Result<String, ScenarioError> {
        toml::to_string(self).map_err(|e| ScenarioError::Parse(e.to_string()))
    }
}
