//! Scenario files (TOML): every option of a run, with errors that name the key.
//!
//! The default scenario of `satrise run` is `scenarios/default.toml`, embedded as
//! [`DEFAULT_SCENARIO`].

use std::collections::BTreeMap;
use std::path::Path;

use nalgebra::{DVector, Dyn};
use satrise_core::{
    AntiWindup, ComputedTorque, DSatRise, GainError, Gains, Law, PdFeedforward, PdGains, Rise,
    RiseGains, SaturatedPd,
};
use serde::Deserialize;

use crate::any_plant::{AnyPlant, ScaledModel};
use crate::controllers::AnyController;
use crate::disturbance::{DisturbanceTerm, JointDisturbance};
use crate::measurement::{Sensor, SensorConfig, SensorError, VelocitySource};
use crate::metrics::MetricsOptions;
use crate::plant::Plant;
use crate::plants::{Link, NLinkArm, NLinkError, Pendulum, TwoLinkArm};
use crate::rapier_plant::RapierPlant;
use crate::robot::{ModelOptions, RobotError, UrdfPlant};
use crate::simulate::{
    Budget, ControlMode, RunControl, RunReport, SimError, SimOptions, SimResult, Simulation,
    Storage,
};
use crate::sink::{MemorySink, Sink};
use crate::trajectory::{JointSpec, JointTrajectory, PointToPoint, SmoothSine};

/// The embedded default scenario (TOML).
pub const DEFAULT_SCENARIO: &str = include_str!("../scenarios/default.toml");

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
}

/// A whole scenario.
#[derive(Debug, Clone, PartialEq, Deserialize)]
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
}

/// A plant, by kind.
#[derive(Debug, Clone, PartialEq, Deserialize)]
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
        fd: Option<[f64; 2]>,
        /// Coulomb friction level, N m.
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
    },
}

/// One link of an n-link arm.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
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
#[derive(Debug, Clone, PartialEq, Deserialize)]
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
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum PerJoint {
    /// The same for every joint.
    One(f64),
    /// One per joint.
    Each(Vec<f64>),
}

/// A controller, chosen by `kind` (default `satrise`). Each kind reads its own keys; a key
/// another kind uses is an error naming it.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerSpec {
    /// "satrise" (default), "rise", "pd_feedforward", "saturated_pd" or "computed_torque".
    #[serde(default)]
    pub kind: ControllerKind,
    /// satrise: "derived" (default) or "as_printed".
    pub law: Option<LawSpec>,
    /// satrise, rise: alpha1.
    pub alpha1: Option<f64>,
    /// satrise, rise: alpha2.
    pub alpha2: Option<f64>,
    /// satrise: alpha3.
    pub alpha3: Option<f64>,
    /// satrise: the torque bound, one number or one per joint.
    pub gamma1: Option<PerJoint>,
    /// satrise: gamma2.
    pub gamma2: Option<f64>,
    /// satrise, rise: beta.
    pub beta: Option<f64>,
    /// rise: ks.
    pub ks: Option<f64>,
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
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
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

impl ControllerSpec {
    /// Builds the controller for `n` joints.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] naming a missing or unused key, or [`ScenarioError::Gains`].
    #[allow(clippy::too_many_lines)]
    pub fn build(&self, n: usize) -> Result<AnyController, ScenarioError> {
        use ControllerKind as K;
        let kind = self.kind;
        let keys: [(&str, bool, &[K]); 14] = [
            ("law", self.law.is_some(), &[K::Satrise]),
            ("alpha1", self.alpha1.is_some(), &[K::Satrise, K::Rise]),
            ("alpha2", self.alpha2.is_some(), &[K::Satrise, K::Rise]),
            ("alpha3", self.alpha3.is_some(), &[K::Satrise]),
            ("gamma1", self.gamma1.is_some(), &[K::Satrise]),
            ("gamma2", self.gamma2.is_some(), &[K::Satrise]),
            ("beta", self.beta.is_some(), &[K::Satrise, K::Rise]),
            ("ks", self.ks.is_some(), &[K::Rise]),
            ("anti_windup", self.anti_windup.is_some(), &[K::Rise]),
            (
                "kp",
                self.kp.is_some(),
                &[K::PdFeedforward, K::SaturatedPd, K::ComputedTorque],
            ),
            (
                "kd",
                self.kd.is_some(),
                &[K::PdFeedforward, K::SaturatedPd, K::ComputedTorque],
            ),
            ("s_p", self.s_p.is_some(), &[K::SaturatedPd]),
            ("s_d", self.s_d.is_some(), &[K::SaturatedPd]),
            (
                "limit",
                self.limit.is_some(),
                &[K::Rise, K::PdFeedforward, K::SaturatedPd, K::ComputedTorque],
            ),
        ];
        for (key, present, kinds) in keys {
            if present && !kinds.contains(&kind) {
                return Err(invalid(
                    &format!("controller.{key}"),
                    format!("is not used by kind = {}", kind.name()),
                ));
            }
        }
        let need = |v: Option<f64>, key: &str| {
            v.ok_or_else(|| {
                invalid(
                    &format!("controller.{key}"),
                    format!("is required for kind = {}", kind.name()),
                )
            })
        };
        let need_vec = |v: &Option<PerJoint>, key: &str| match v {
            Some(v) => per_joint(&format!("controller.{key}"), v, n),
            None => Err(invalid(
                &format!("controller.{key}"),
                format!("is required for kind = {}", kind.name()),
            )),
        };
        let gains_err = ScenarioError::Gains;
        Ok(match kind {
            K::Satrise => {
                let gamma1 = need_vec(&self.gamma1, "gamma1")?;
                let gains = Gains::<f64, Dyn>::new(
                    need(self.alpha1, "alpha1")?,
                    need(self.alpha2, "alpha2")?,
                    need(self.alpha3, "alpha3")?,
                    gamma1,
                    need(self.gamma2, "gamma2")?,
                    need(self.beta, "beta")?,
                )
                .map_err(gains_err)?;
                let law = match self.law.unwrap_or_default() {
                    LawSpec::Derived => Law::Derived,
                    LawSpec::AsPrinted => Law::AsPrinted,
                };
                AnyController::SatRise(DSatRise::new(gains, law))
            }
            K::Rise => {
                let gains = RiseGains::new(
                    need(self.ks, "ks")?,
                    need(self.alpha1, "alpha1")?,
                    need(self.alpha2, "alpha2")?,
                    need(self.beta, "beta")?,
                )
                .map_err(gains_err)?;
                let limit = self
                    .limit
                    .as_ref()
                    .map(|l| per_joint("controller.limit", l, n))
                    .transpose()?;
                let aw = if self.anti_windup.unwrap_or(false) {
                    AntiWindup::ConditionalIntegration
                } else {
                    AntiWindup::None
                };
                AnyController::Rise(Rise::new(gains, Dyn(n), limit, aw).map_err(gains_err)?)
            }
            K::PdFeedforward | K::SaturatedPd | K::ComputedTorque => {
                let pd = PdGains::new(need_vec(&self.kp, "kp")?, need_vec(&self.kd, "kd")?)
                    .map_err(gains_err)?;
                let limit = need_vec(&self.limit, "limit")?;
                match kind {
                    K::PdFeedforward => AnyController::PdFeedforward(
                        PdFeedforward::new(pd, limit).map_err(gains_err)?,
                    ),
                    K::SaturatedPd => AnyController::SaturatedPd(
                        SaturatedPd::new(
                            pd,
                            need_vec(&self.s_p, "s_p")?,
                            need_vec(&self.s_d, "s_d")?,
                            limit,
                        )
                        .map_err(gains_err)?,
                    ),
                    _ => AnyController::ComputedTorque(
                        ComputedTorque::new(pd, limit).map_err(gains_err)?,
                    ),
                }
            }
        })
    }
}

/// The law's name in scenario files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LawSpec {
    /// [`Law::Derived`].
    #[default]
    Derived,
    /// [`Law::AsPrinted`].
    AsPrinted,
}

/// Per-joint desired trajectories.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrajectorySpec {
    /// One per joint.
    pub joints: Vec<JointTrajectorySpec>,
}

/// One joint's trajectory.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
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
}

/// Per-joint disturbances.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DisturbanceSpec {
    /// One list of terms per joint (summed).
    #[serde(default)]
    pub joints: Vec<Vec<TermSpec>>,
}

/// One smooth disturbance term, N m.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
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
#[derive(Debug, Clone, PartialEq, Deserialize)]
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
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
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
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ModeSpec {
    /// Sampled with zero-order hold.
    #[default]
    Sampled,
    /// Controller integrated with the plant.
    Continuous,
}

/// Measurement effects.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorSpec {
    /// rad.
    #[serde(default)]
    pub q_noise_std: f64,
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
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum VelocitySpec {
    /// Measured (true plus noise).
    #[default]
    Measured,
    /// Backward difference of the measured position.
    Difference,
}

/// Metric windows.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MetricsSpec {
    /// Start of the tracking window, s (default: the last third).
    pub window_start: Option<f64>,
    /// Near-saturation threshold (default 0.95).
    pub saturation_threshold: Option<f64>,
}

/// Everything a run needs, built from a [`Scenario`].
#[derive(Debug)]
pub struct Built {
    /// The true plant.
    pub plant: AnyPlant,
    /// The controller's model.
    pub model: ScaledModel<AnyPlant>,
    /// The controller.
    pub controller: AnyController,
    /// The trajectory.
    pub trajectory: JointTrajectory,
    /// The disturbance.
    pub disturbance: JointDisturbance,
    /// The sensor, if any.
    pub sensor: Option<Sensor>,
    /// The run options.
    pub options: SimOptions,
    /// The rapier engine as the true plant, when `simulation.engine = "rapier"`.
    pub external: Option<RapierPlant>,
}

fn pendulum(
    length: f64,
    mass: f64,
    viscous: f64,
    coulomb: f64,
    gravity: Option<f64>,
) -> Result<Pendulum, ScenarioError> {
    if !(length.is_finite() && length > 0.0 && mass.is_finite() && mass > 0.0) {
        return Err(invalid("plant", "pendulum needs length > 0 and mass > 0"));
    }
    let mut p = Pendulum::uniform_rod(length, mass);
    p.viscous = viscous;
    p.coulomb = coulomb;
    if let Some(g) = gravity {
        if !g.is_finite() {
            return Err(invalid("plant.gravity", "must be finite"));
        }
        p.gravity = g;
    }
    Ok(p)
}

fn invalid(key: &str, message: impl Into<String>) -> ScenarioError {
    ScenarioError::Invalid {
        key: key.into(),
        message: message.into(),
    }
}

fn per_joint(key: &str, v: &PerJoint, n: usize) -> Result<DVector<f64>, ScenarioError> {
    match v {
        PerJoint::One(x) => Ok(DVector::from_element(n, *x)),
        PerJoint::Each(xs) if xs.len() == n => Ok(DVector::from_column_slice(xs)),
        PerJoint::Each(xs) => Err(invalid(
            key,
            format!("has {} entries, the plant has {n} joints", xs.len()),
        )),
    }
}

fn vector(key: &str, v: Option<&Vec<f64>>, n: usize) -> Result<DVector<f64>, ScenarioError> {
    match v {
        None => Ok(DVector::zeros(n)),
        Some(xs) if xs.len() == n => Ok(DVector::from_column_slice(xs)),
        Some(xs) => Err(invalid(
            key,
            format!("has {} entries, the plant has {n} joints", xs.len()),
        )),
    }
}

impl PlantSpec {
    /// The URDF text and loader options of a generated robot: a `two_link` arm with
    /// `urdf = true` or a `synthetic_arm`; `None` for other kinds.
    pub fn urdf_text(&self) -> Option<(String, ModelOptions)> {
        match self {
            Self::TwoLink {
                p1,
                p2,
                p3,
                fd,
                fs,
                friction_sharpness,
                urdf: true,
            } => {
                let d = TwoLinkArm::default();
                let arm = TwoLinkArm {
                    p1: p1.unwrap_or(d.p1),
                    p2: p2.unwrap_or(d.p2),
                    p3: p3.unwrap_or(d.p3),
                    fd: fd.unwrap_or(d.fd),
                    fs: fs.unwrap_or(d.fs),
                    friction_sharpness: friction_sharpness.unwrap_or(d.friction_sharpness),
                };
                let options = ModelOptions {
                    friction_sharpness: arm.friction_sharpness,
                    ..ModelOptions::default()
                };
                crate::robot::synthetic::two_link_urdf(&arm).map(|x| (x, options))
            }
            Self::SyntheticArm { dof } => Some((
                crate::robot::synthetic::serial_arm_urdf(*dof),
                ModelOptions::default(),
            )),
            _ => None,
        }
    }

    /// Builds the plant; relative paths are resolved against `base`.
    ///
    /// # Errors
    /// [`ScenarioError::Robot`] or [`ScenarioError::NLink`] when the plant is rejected.
    pub fn build(&self, base: &Path) -> Result<AnyPlant, ScenarioError> {
        Ok(match self {
            Self::TwoLink {
                p1,
                p2,
                p3,
                fd,
                fs,
                friction_sharpness,
                urdf,
            } => {
                let d = TwoLinkArm::default();
                let arm = TwoLinkArm {
                    p1: p1.unwrap_or(d.p1),
                    p2: p2.unwrap_or(d.p2),
                    p3: p3.unwrap_or(d.p3),
                    fd: fd.unwrap_or(d.fd),
                    fs: fs.unwrap_or(d.fs),
                    friction_sharpness: friction_sharpness.unwrap_or(d.friction_sharpness),
                };
                let ok = [arm.p1, arm.p2, arm.p3]
                    .iter()
                    .all(|p| p.is_finite() && *p > 0.0)
                    && arm.p1 * arm.p2 - (arm.p2 + arm.p3).powi(2) > 0.0
                    && arm
                        .fd
                        .iter()
                        .chain(arm.fs.iter())
                        .all(|x| x.is_finite() && *x >= 0.0);
                if !ok {
                    return Err(invalid(
                        "plant",
                        "two_link needs p1, p2, p3 > 0 with p1 p2 > (p2 + p3)^2 (M positive definite) and friction >= 0",
                    ));
                }
                if *urdf {
                    let (xml, options) = self.urdf_text().ok_or_else(|| {
                        invalid(
                            "plant",
                            "these two_link parameters admit no URDF arm (p1 - p2 - m2 l1^2 <= 0)",
                        )
                    })?;
                    AnyPlant::Urdf(
                        UrdfPlant::from_urdf_str(&xml, &options).map_err(ScenarioError::Robot)?,
                    )
                } else {
                    AnyPlant::TwoLink(arm)
                }
            }
            Self::Pendulum {
                length,
                mass,
                viscous,
                coulomb,
                gravity,
            } => AnyPlant::Pendulum(pendulum(*length, *mass, *viscous, *coulomb, *gravity)?),
            Self::NLink { links, gravity } => {
                let links = links
                    .iter()
                    .map(|l| {
                        Link::uniform_rod(l.length, l.mass).with_friction(l.viscous, l.coulomb)
                    })
                    .collect();
                AnyPlant::NLink(
                    NLinkArm::new(links, gravity.unwrap_or(9.81)).map_err(ScenarioError::NLink)?,
                )
            }
            Self::SyntheticArm { dof } => {
                if *dof == 0 || *dof > 64 {
                    return Err(invalid("plant.dof", "must lie in 1..=64"));
                }
                let xml = crate::robot::synthetic::serial_arm_urdf(*dof);
                AnyPlant::Urdf(
                    UrdfPlant::from_urdf_str(&xml, &ModelOptions::default())
                        .map_err(ScenarioError::Robot)?,
                )
            }
            Self::Urdf {
                path,
                actuated,
                locked,
            } => {
                let full = base.join(path);
                let options = ModelOptions {
                    actuated: actuated.clone(),
                    locked: locked.iter().map(|(k, v)| (k.clone(), *v)).collect(),
                    ..ModelOptions::default()
                };
                AnyPlant::Urdf(
                    UrdfPlant::from_urdf_file(&full, &options).map_err(ScenarioError::Robot)?,
                )
            }
        })
    }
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

    /// Builds plant, model, controller, trajectory, disturbance, sensor and options; relative
    /// paths (URDF) are resolved against `base`.
    ///
    /// # Errors
    /// [`ScenarioError`] naming the offending key.
    #[allow(clippy::too_many_lines)]
    pub fn build(&self, base: &Path) -> Result<Built, ScenarioError> {
        self.build_with(base, &self.controller)
    }

    /// [`Scenario::build`] with another controller in place of `controller`.
    ///
    /// # Errors
    /// [`ScenarioError`] naming the offending key.
    #[allow(clippy::too_many_lines)]
    pub fn build_with(
        &self,
        base: &Path,
        controller: &ControllerSpec,
    ) -> Result<Built, ScenarioError> {
        let plant = self.plant.build(base)?;
        let n = plant.dof();
        let model_inner = match &self.model.plant {
            Some(spec) => spec.build(base)?,
            None => plant.clone(),
        };
        if model_inner.dof() != n {
            return Err(invalid(
                "model.plant",
                format!("has {} joints, the plant has {n}", model_inner.dof()),
            ));
        }
        let scale = self.model.inertia_scale;
        if !(scale.is_finite() && scale > 0.0) {
            return Err(invalid("model.inertia_scale", "must be finite and > 0"));
        }
        let controller = controller.build(n)?;
        if self.trajectory.joints.len() != n {
            return Err(invalid(
                "trajectory.joints",
                format!(
                    "has {} entries, the plant has {n} joints",
                    self.trajectory.joints.len()
                ),
            ));
        }
        let joints = self
            .trajectory
            .joints
            .iter()
            .map(|j| match *j {
                JointTrajectorySpec::Sine {
                    offset,
                    amplitude,
                    omega,
                    phase,
                    start_rate,
                } => JointSpec::Sine(SmoothSine {
                    offset,
                    amplitude,
                    omega,
                    phase,
                    start_rate,
                }),
                JointTrajectorySpec::PointToPoint {
                    start,
                    end,
                    t0,
                    duration,
                } => JointSpec::PointToPoint(PointToPoint {
                    start,
                    end,
                    t0,
                    duration,
                }),
                JointTrajectorySpec::Constant { value } => JointSpec::Constant(value),
            })
            .collect();
        let dist = if self.disturbance.joints.is_empty() {
            JointDisturbance::zero(n)
        } else if self.disturbance.joints.len() == n {
            JointDisturbance::new(
                self.disturbance
                    .joints
                    .iter()
                    .map(|terms| {
                        terms
                            .iter()
                            .map(|t| match *t {
                                TermSpec::Constant { amplitude } => {
                                    DisturbanceTerm::Constant { amplitude }
                                }
                                TermSpec::Sine {
                                    amplitude,
                                    omega,
                                    phase,
                                } => DisturbanceTerm::Sine {
                                    amplitude,
                                    omega,
                                    phase,
                                },
                                TermSpec::Gaussian {
                                    amplitude,
                                    center,
                                    width,
                                } => DisturbanceTerm::Gaussian {
                                    amplitude,
                                    center,
                                    width,
                                },
                                TermSpec::Bump {
                                    amplitude,
                                    center,
                                    half_width,
                                } => DisturbanceTerm::Bump {
                                    amplitude,
                                    center,
                                    half_width,
                                },
                            })
                            .collect()
                    })
                    .collect(),
            )
        } else {
            return Err(invalid(
                "disturbance.joints",
                format!(
                    "has {} entries, the plant has {n} joints",
                    self.disturbance.joints.len()
                ),
            ));
        };
        let s = &self.simulation;
        let mode = match s.mode {
            ModeSpec::Sampled => ControlMode::Sampled {
                period: s.period,
                substeps: s.substeps,
                delay: s.delay,
            },
            ModeSpec::Continuous => ControlMode::Continuous { step: s.period },
        };
        let actuator_limit = s
            .actuator_limit
            .as_ref()
            .map(|l| per_joint("simulation.actuator_limit", l, n))
            .transpose()?;
        let options = SimOptions {
            duration: s.duration,
            mode,
            q0: vector("simulation.q0", s.q0.as_ref(), n)?,
            qdot0: vector("simulation.qdot0", s.qdot0.as_ref(), n)?,
            actuator_limit,
            decimation: s.decimation,
            metrics: MetricsOptions {
                window_start: self.metrics.window_start,
                saturation_threshold: self.metrics.saturation_threshold.unwrap_or(0.95),
            },
            monitor: s.monitor,
        };
        let sensor = self
            .sensor
            .map(|sp| {
                let velocity = match sp.velocity {
                    VelocitySpec::Measured => VelocitySource::Measured,
                    VelocitySpec::Difference => VelocitySource::BackwardDifference {
                        cutoff_hz: sp.cutoff_hz,
                    },
                };
                let cfg = SensorConfig {
                    q_noise_std: sp.q_noise_std,
                    qdot_noise_std: sp.qdot_noise_std,
                    counts_per_rev: sp.counts_per_rev,
                    velocity,
                    seed: sp.seed,
                };
                Sensor::new(n, cfg).map_err(ScenarioError::Sensor)
            })
            .transpose()?;
        let external = match (self.simulation.engine, &self.plant) {
            (EngineSpec::Rk4, _) => None,
            (
                EngineSpec::Rapier,
                PlantSpec::Urdf {
                    path,
                    actuated,
                    locked,
                },
            ) => {
                let options = ModelOptions {
                    actuated: actuated.clone(),
                    locked: locked.iter().map(|(k, v)| (k.clone(), *v)).collect(),
                    ..ModelOptions::default()
                };
                Some(
                    RapierPlant::from_urdf_file(base.join(path), &options)
                        .map_err(|e| invalid("simulation.engine", e.to_string()))?,
                )
            }
            (EngineSpec::Rapier, spec) if spec.urdf_text().is_some() => {
                let (xml, options) = spec.urdf_text().unwrap_or_default();
                Some(
                    RapierPlant::from_urdf_str(&xml, &options)
                        .map_err(|e| invalid("simulation.engine", e.to_string()))?,
                )
            }
            (EngineSpec::Rapier, _) => {
                return Err(invalid(
                    "simulation.engine",
                    "rapier needs a urdf or synthetic_arm plant",
                ));
            }
        };
        // The work budget does not depend on where the log goes; its storage half is checked
        // when the run starts, against the sink it is given.
        if options.duration.is_finite()
            && options.duration > 0.0
            && s.period.is_finite()
            && s.period > 0.0
            && s.substeps > 0
        {
            Budget::default()
                .plan(&options, n, Storage::None)
                .map_err(ScenarioError::Simulation)?;
        }
        Ok(Built {
            external,
            model: ScaledModel {
                inner: model_inner,
                inertia_scale: scale,
            },
            plant,
            controller,
            trajectory: JointTrajectory::new(joints),
            disturbance: dist,
            sensor,
            options,
        })
    }
}

impl Built {
    /// Runs the built scenario, keeping every logged sample in memory.
    ///
    /// # Errors
    /// [`ScenarioError::Simulation`] when the run fails.
    pub fn run(&mut self, progress: &mut dyn FnMut(f64)) -> Result<SimResult, ScenarioError> {
        let mut sink = MemorySink::default();
        let report = self.run_into(&mut sink, &mut RunControl::new(progress))?;
        Ok(SimResult::from_parts(report, sink))
    }

    /// Runs the built scenario with its logged samples going to `sink`, watched and
    /// cancellable through `control`: on fixed-size vectors (`Const<N>`, no heap in the
    /// loop) for n = 1..=7 joints, on runtime-sized ones otherwise. Both paths give the same
    /// log bit for bit (tested).
    ///
    /// # Errors
    /// [`ScenarioError::Simulation`] when the run fails, is over budget or is cancelled.
    pub fn run_into(
        &mut self,
        sink: &mut dyn Sink,
        control: &mut RunControl<'_>,
    ) -> Result<RunReport, ScenarioError> {
        use crate::plant::Plant as _;
        match self.plant.dof() {
            1 => self.run_fixed::<1>(sink, control),
            2 => self.run_fixed::<2>(sink, control),
            3 => self.run_fixed::<3>(sink, control),
            4 => self.run_fixed::<4>(sink, control),
            5 => self.run_fixed::<5>(sink, control),
            6 => self.run_fixed::<6>(sink, control),
            7 => self.run_fixed::<7>(sink, control),
            _ => self.run_into_dyn(sink, control),
        }
    }

    /// [`Built::run_into`] on runtime-sized vectors whatever the number of joints (the
    /// reference the fixed-size path is checked against).
    ///
    /// # Errors
    /// As [`Built::run_into`].
    pub fn run_into_dyn(
        &mut self,
        sink: &mut dyn Sink,
        control: &mut RunControl<'_>,
    ) -> Result<RunReport, ScenarioError> {
        use crate::plant::Plant as _;
        self.run_at(nalgebra::Dyn(self.plant.dof()), sink, control)
    }

    fn run_fixed<const N: usize>(
        &mut self,
        sink: &mut dyn Sink,
        control: &mut RunControl<'_>,
    ) -> Result<RunReport, ScenarioError> {
        self.run_at(nalgebra::Const::<N>, sink, control)
    }

    /// The run at dimension `d`, with a fresh copy of the controller at `d` (`self.controller`
    /// stays as built: every run starts from the same one).
    fn run_at<D: nalgebra::Dim>(
        &mut self,
        d: D,
        sink: &mut dyn Sink,
        control: &mut RunControl<'_>,
    ) -> Result<RunReport, ScenarioError>
    where
        nalgebra::DefaultAllocator:
            nalgebra::allocator::Allocator<D> + nalgebra::allocator::Allocator<D, D>,
        AnyPlant: crate::dim_plant::DimPlant<D>,
        ScaledModel<AnyPlant>: crate::dim_plant::DimPlant<D>,
    {
        let mut controller = self.controller.to_dim(d).map_err(ScenarioError::Gains)?;
        let sim = Simulation {
            plant: &self.plant,
            model: &self.model,
            trajectory: &self.trajectory,
            disturbance: &self.disturbance,
        };
        let external = self
            .external
            .as_mut()
            .map(|e| e as &mut dyn crate::external::ExternalPlant);
        sim.run_dim(
            d,
            external,
            &mut controller,
            self.sensor.as_mut(),
            &self.options,
            sink,
            control,
        )
        .map_err(ScenarioError::Simulation)
    }
}
