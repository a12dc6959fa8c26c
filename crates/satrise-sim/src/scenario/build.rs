//! How a scenario becomes a run: plants, the controller's model, the controller, the
//! trajectory, the disturbance, the sensor and the options, each check naming its key; and
//! [`Built::run_into`], which picks the fixed-size or the runtime-sized loop.

use std::path::Path;

use nalgebra::{DVector, Dyn};
use satrise_core::{
    AntiWindup, Authors2014, Authors2014Gains, ComputedTorque, DSatRise, Gains, Law, PdFeedforward,
    PdGains, Rise, RiseGains, SaturatedPd,
};

use super::ScenarioError;
use super::spec::{
    AngleUnit, ControllerKind, ControllerSpec, EngineSpec, JointTrajectorySpec, LawSpec, ModeSpec,
    PerJoint, PlantSpec, Scenario, StartOn, TermSpec, VelocitySpec,
};
use crate::any_plant::{AnyPlant, ScaledModel};
use crate::controllers::AnyController;
use crate::disturbance::{DisturbanceTerm, JointDisturbance};
use crate::measurement::{Sensor, SensorConfig, VelocitySource};
use crate::metrics::MetricsOptions;
use crate::plant::Plant;
use crate::plants::{Link, NLinkArm, Pendulum, TwoLinkArm};
use crate::rapier_plant::RapierPlant;
use crate::robot::{ModelOptions, UrdfPlant};
use crate::simulate::{
    Budget, ControlMode, RunControl, RunReport, SimOptions, SimResult, Simulation, Storage,
};
use crate::sink::{MemorySink, Sink};
use crate::trajectory::{JointSpec, JointTrajectory, PointToPoint, SmoothSine};
use crate::whole_start::WholeStartSine;

impl ControllerSpec {
    /// Builds the controller for `n` joints.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] naming a missing or unused key, or [`ScenarioError::Gains`].
    #[allow(clippy::too_many_lines)]
    pub fn build(&self, n: usize) -> Result<AnyController, ScenarioError> {
        use ControllerKind as K;
        let kind = self.kind;
        let keys: [(&str, bool, &[K]); 16] = [
            ("law", self.law.is_some(), &[K::Satrise]),
            ("alpha1", self.alpha1.is_some(), &[K::Satrise, K::Rise]),
            ("alpha2", self.alpha2.is_some(), &[K::Satrise, K::Rise]),
            ("alpha3", self.alpha3.is_some(), &[K::Satrise]),
            ("gamma1", self.gamma1.is_some(), &[K::Satrise]),
            ("gamma2", self.gamma2.is_some(), &[K::Satrise]),
            ("beta", self.beta.is_some(), &[K::Satrise, K::Rise]),
            ("ks", self.ks.is_some(), &[K::Rise, K::Satrise]),
            ("v_limit", self.v_limit.is_some(), &[K::Satrise]),
            ("ef_limit", self.ef_limit.is_some(), &[K::Satrise]),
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
            K::Satrise if self.law == Some(LawSpec::Authors2014) => {
                let positive = |v: Option<f64>, key: &str, default: f64| {
                    let x = v.unwrap_or(default);
                    if x.is_finite() && x > 0.0 {
                        Ok(x)
                    } else {
                        Err(invalid(
                            &format!("controller.{key}"),
                            "must be finite and > 0",
                        ))
                    }
                };
                // The authors' model has one alpha3 (their blocks multiply M_hat e2 by it).
                let alpha3 = match &self.alpha3 {
                    None => None,
                    Some(PerJoint::One(x)) => Some(*x),
                    Some(PerJoint::Each(_)) => {
                        return Err(invalid(
                            "controller.alpha3",
                            "must be one number for law = \"authors_2014\" (the authors' model has one alpha3)",
                        ));
                    }
                };
                let gains = Authors2014Gains::<f64, Dyn>::new(
                    need(self.alpha1, "alpha1")?,
                    need(self.alpha2, "alpha2")?,
                    need(alpha3, "alpha3")?,
                    need(self.beta, "beta")?,
                    need(self.ks, "ks")?,
                    need_vec(&self.gamma1, "gamma1")?,
                    need_vec(&self.gamma2, "gamma2")?,
                    positive(self.v_limit, "v_limit", 3.0)?,
                    positive(self.ef_limit, "ef_limit", 2.0)?,
                )
                .map_err(gains_err)?;
                AnyController::Authors2014(Authors2014::new(gains))
            }
            K::Satrise => {
                for (key, present) in [
                    ("ks", self.ks.is_some()),
                    ("v_limit", self.v_limit.is_some()),
                    ("ef_limit", self.ef_limit.is_some()),
                ] {
                    if present {
                        return Err(invalid(
                            &format!("controller.{key}"),
                            "is used only by law = \"authors_2014\"",
                        ));
                    }
                }
                let gamma1 = need_vec(&self.gamma1, "gamma1")?;
                let alpha3 = need_vec(&self.alpha3, "alpha3")?;
                // gamma2 one number or one per joint, `G2 = diag(gamma2_i)` (docs/reproduction.md,
                // "A per-joint gamma2").
                let gamma2 = need_vec(&self.gamma2, "gamma2")?;
                let gains = Gains::<f64, Dyn>::new(
                    need(self.alpha1, "alpha1")?,
                    need(self.alpha2, "alpha2")?,
                    alpha3.iter().copied().fold(f64::INFINITY, f64::min),
                    gamma1,
                    gamma2.iter().copied().fold(f64::INFINITY, f64::min),
                    need(self.beta, "beta")?,
                )
                .and_then(|g| g.with_alpha3(alpha3))
                .and_then(|g| g.with_gamma2(gamma2))
                .map_err(gains_err)?;
                let law = match self.law.unwrap_or_default() {
                    LawSpec::Derived => Law::Derived,
                    // Authors2014 is built by the arm above (its own controller) and never
                    // reaches this one.
                    LawSpec::AsPrinted | LawSpec::Authors2014 => Law::AsPrinted,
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
    /// The two-link arm a `two_link` spec declares (the defaults where a key is missing);
    /// `None` for other kinds.
    fn two_link_arm(&self) -> Option<TwoLinkArm> {
        let Self::TwoLink {
            p1,
            p2,
            p3,
            fd,
            fs,
            friction_sharpness,
            ..
        } = self
        else {
            return None;
        };
        let d = TwoLinkArm::default();
        Some(TwoLinkArm {
            p1: p1.unwrap_or(d.p1),
            p2: p2.unwrap_or(d.p2),
            p3: p3.unwrap_or(d.p3),
            fd: fd.unwrap_or(d.fd),
            fs: fs.unwrap_or(d.fs),
            friction_sharpness: friction_sharpness.unwrap_or(d.friction_sharpness),
        })
    }

    /// The URDF text and loader options of a generated robot: a `two_link` arm with
    /// `urdf = true` or a `synthetic_arm`; `None` for other kinds.
    pub fn urdf_text(&self) -> Option<(String, ModelOptions)> {
        match self {
            Self::TwoLink { urdf: true, .. } => {
                let arm = self.two_link_arm()?;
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
            Self::TwoLink { urdf, .. } => {
                let arm = self
                    .two_link_arm()
                    .ok_or_else(|| invalid("plant", "is not a two_link arm"))?;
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
                joint_order,
                accept_indefinite_inertia,
            } => {
                let full = base.join(path);
                let options = ModelOptions {
                    actuated: actuated.clone(),
                    locked: locked.iter().map(|(k, v)| (k.clone(), *v)).collect(),
                    joint_order: (*joint_order).into(),
                    accept_indefinite_inertia: *accept_indefinite_inertia,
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
        self.validate()?;
        let mut plant = self.plant.build(base)?;
        let n = plant.dof();
        let mut model_inner = match &self.model.plant {
            Some(spec) => spec.build(base)?,
            None => plant.clone(),
        };
        super::uncertainty::apply_payloads(&self.payloads, &mut plant, &mut model_inner)?;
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
            .enumerate()
            .map(|(i, j)| -> Result<JointSpec, ScenarioError> {
                Ok(match *j {
                    JointTrajectorySpec::Sine {
                        offset,
                        amplitude,
                        omega,
                        phase,
                        start_rate,
                        start_on,
                        units,
                        pi,
                    } if start_on == StartOn::Whole || units == AngleUnit::Degrees => {
                        let k = match units {
                            AngleUnit::Rad => 1.0,
                            AngleUnit::Degrees => pi.unwrap_or(std::f64::consts::PI) / 180.0,
                        };
                        match start_on {
                            StartOn::Whole => JointSpec::WholeStart(WholeStartSine {
                                offset,
                                amplitude,
                                omega,
                                phase,
                                start_rate,
                                scale: k,
                            }),
                            StartOn::Oscillation => JointSpec::Sine(SmoothSine {
                                offset: k * offset,
                                amplitude: k * amplitude,
                                omega,
                                phase,
                                start_rate,
                            }),
                        }
                    }
                    JointTrajectorySpec::Sine {
                        offset,
                        amplitude,
                        omega,
                        phase,
                        start_rate,
                        ..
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
                    JointTrajectorySpec::Sum { .. } | JointTrajectorySpec::Sampled { .. } => {
                        super::reference::build_joint(i, j, base, self.simulation.duration)?
                    }
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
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
                ..MetricsOptions::default()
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
                let q_noise_std = crate::snr::q_noise_std(
                    &sp,
                    &JointTrajectory::new(joints.clone()),
                    s.duration,
                    s.period,
                )?;
                let cfg = SensorConfig {
                    q_noise_std,
                    qdot_noise_std: sp.qdot_noise_std,
                    counts_per_rev: sp.counts_per_rev,
                    velocity,
                    seed: sp.seed,
                };
                Sensor::new(n, cfg).map_err(ScenarioError::Sensor)
            })
            .transpose()?;
        if self.simulation.engine == EngineSpec::Rapier
            && self
                .payloads
                .iter()
                .any(|p| p.on != super::PayloadTarget::Model)
        {
            return Err(invalid(
                "payloads",
                "a payload on the plant needs simulation.engine = \"rk4\" (the rapier plant is built from the URDF alone)",
            ));
        }
        let external = match (self.simulation.engine, &self.plant) {
            (EngineSpec::Rk4, _) => None,
            (
                EngineSpec::Rapier,
                PlantSpec::Urdf {
                    path,
                    actuated,
                    locked,
                    joint_order,
                    accept_indefinite_inertia,
                },
            ) => {
                let options = ModelOptions {
                    actuated: actuated.clone(),
                    locked: locked.iter().map(|(k, v)| (k.clone(), *v)).collect(),
                    joint_order: (*joint_order).into(),
                    accept_indefinite_inertia: *accept_indefinite_inertia,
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
    /// What the URDF loader accepted but a user should know (e.g. an indefinite link inertia
    /// loaded with `plant.accept_indefinite_inertia = true`), for the plant and, prefixed
    /// `model:`, for the controller's model where it is a different robot.
    pub fn warnings(&self) -> Vec<String> {
        let of = |p: &AnyPlant| match p {
            AnyPlant::Urdf(u) => u.model().warnings().to_vec(),
            _ => Vec::new(),
        };
        let mut w = of(&self.plant);
        let model = of(&self.model.inner);
        if model != w {
            w.extend(model.into_iter().map(|m| format!("model: {m}")));
        }
        w
    }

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
    /// [`ScenarioError::Simulation`] when the run fails, is over budget or is cancelled;
    /// [`ScenarioError::Overflow`] when a metric overflowed.
    pub fn run_into(
        &mut self,
        sink: &mut dyn Sink,
        control: &mut RunControl<'_>,
    ) -> Result<RunReport, ScenarioError> {
        use crate::plant::Plant as _;
        let report = match self.plant.dof() {
            1 => self.run_fixed::<1>(sink, control),
            2 => self.run_fixed::<2>(sink, control),
            3 => self.run_fixed::<3>(sink, control),
            4 => self.run_fixed::<4>(sink, control),
            5 => self.run_fixed::<5>(sink, control),
            6 => self.run_fixed::<6>(sink, control),
            7 => self.run_fixed::<7>(sink, control),
            _ => self.run_into_dyn(sink, control),
        }?;
        match report.metrics.first_non_finite() {
            Some(metric) => Err(ScenarioError::Overflow { metric }),
            None => Ok(report),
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
