//! One interface for every controller the simulator, the CLI and Python run: saturated RISE
//! and the baselines a user would pick instead, switchable by name in a scenario.

use nalgebra::{DMatrix, DVector, Dyn};
use satrise_core::{
    BaselineSample, ComputedTorque, DSatRise, Error, Mode, PdFeedforward, Rise, Sample, SaturatedPd,
};

/// Everything a controller may read at one sample (all vectors length n). The simulator fills
/// the model terms a controller [`Needs`] from the controller's model.
#[derive(Debug, Clone, Copy)]
pub struct ControlInput<'a> {
    /// Measured positions.
    pub q: &'a DVector<f64>,
    /// Measured velocities.
    pub q_dot: &'a DVector<f64>,
    /// Desired positions.
    pub qd: &'a DVector<f64>,
    /// Desired velocities.
    pub qd_dot: &'a DVector<f64>,
    /// Desired accelerations.
    pub qd_ddot: &'a DVector<f64>,
    /// Model inertia `M(q)`.
    pub m: &'a DMatrix<f64>,
    /// Model `Mdot(q, q')`.
    pub m_dot: &'a DMatrix<f64>,
    /// Model `Vm(q, q') q' + G(q) + F(q')`.
    pub bias: &'a DVector<f64>,
    /// Model `G(q)`.
    pub gravity: &'a DVector<f64>,
    /// Model inverse dynamics along the desired trajectory.
    pub feedforward: &'a DVector<f64>,
}

/// Which model terms a controller reads (the simulator computes only those).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[allow(clippy::struct_excessive_bools)]
pub struct Needs {
    /// `M` and `Mdot`.
    pub inertia: bool,
    /// `Vm q' + G + F`.
    pub bias: bool,
    /// `G`.
    pub gravity: bool,
    /// Inverse dynamics along the desired trajectory.
    pub feedforward: bool,
}

/// Any controller.
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)]
pub enum AnyController {
    /// Saturated RISE (the paper's controller).
    SatRise(DSatRise<f64>),
    /// The unsaturated RISE of Xian et al. 2004, with optional clamp and anti-windup.
    Rise(Rise<f64, Dyn>),
    /// PD plus model feedforward, clamped.
    PdFeedforward(PdFeedforward<f64, Dyn>),
    /// Saturated PD with model gravity.
    SaturatedPd(SaturatedPd<f64, Dyn>),
    /// Computed torque with the model, clamped.
    ComputedTorque(ComputedTorque<f64, Dyn>),
}

impl AnyController {
    /// The controller's name as used in scenarios and tables.
    pub fn name(&self) -> &'static str {
        match self {
            Self::SatRise(_) => "satrise",
            Self::Rise(r) => match r.limit() {
                None => "rise",
                Some(_) => match r.anti_windup() {
                    satrise_core::AntiWindup::None => "rise_clamped",
                    satrise_core::AntiWindup::ConditionalIntegration => "rise_anti_windup",
                },
            },
            Self::PdFeedforward(_) => "pd_feedforward",
            Self::SaturatedPd(_) => "saturated_pd",
            Self::ComputedTorque(_) => "computed_torque",
        }
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        match self {
            Self::SatRise(c) => c.dof(),
            Self::Rise(c) => c.dof(),
            Self::PdFeedforward(c) => c.dof(),
            Self::SaturatedPd(c) => c.dof(),
            Self::ComputedTorque(c) => c.dof(),
        }
    }

    /// The model terms it reads.
    pub fn needs(&self) -> Needs {
        match self {
            Self::SatRise(_) => Needs {
                inertia: true,
                ..Needs::default()
            },
            Self::Rise(_) => Needs::default(),
            Self::PdFeedforward(_) => Needs {
                feedforward: true,
                ..Needs::default()
            },
            Self::SaturatedPd(_) => Needs {
                gravity: true,
                ..Needs::default()
            },
            Self::ComputedTorque(_) => Needs {
                inertia: true,
                bias: true,
                ..Needs::default()
            },
        }
    }

    /// Back to the initial state.
    pub fn reset(&mut self) {
        match self {
            Self::SatRise(c) => c.reset(),
            Self::Rise(c) => c.reset(),
            Self::PdFeedforward(c) => c.reset(),
            Self::SaturatedPd(c) => c.reset(),
            Self::ComputedTorque(c) => c.reset(),
        }
    }

    /// The current mode.
    pub fn mode(&self) -> Mode {
        match self {
            Self::SatRise(c) => c.mode(),
            Self::Rise(c) => c.mode(),
            Self::PdFeedforward(c) => c.mode(),
            Self::SaturatedPd(c) => c.mode(),
            Self::ComputedTorque(c) => c.mode(),
        }
    }

    /// The torque bound the controller guarantees or enforces: gamma1 for SatRISE, the output
    /// clamp for the baselines (`None` for an unclamped RISE).
    pub fn bound(&self) -> Option<&DVector<f64>> {
        match self {
            Self::SatRise(c) => Some(c.gains().gamma1()),
            Self::Rise(c) => c.limit(),
            Self::PdFeedforward(c) => Some(c.limit()),
            Self::SaturatedPd(c) => Some(c.limit()),
            Self::ComputedTorque(c) => Some(c.limit()),
        }
    }

    /// One sampled update; writes the commanded (before any clamp) and output torques.
    ///
    /// # Errors
    /// The controller's typed [`Error`]; it then latches `Faulted`.
    pub fn update(
        &mut self,
        input: &ControlInput<'_>,
        dt: f64,
        commanded: &mut DVector<f64>,
        output: &mut DVector<f64>,
    ) -> Result<(), Error> {
        let base = BaselineSample {
            q: input.q,
            q_dot: input.q_dot,
            qd: input.qd,
            qd_dot: input.qd_dot,
            qd_ddot: input.qd_ddot,
            m: input.m,
            bias: input.bias,
            gravity: input.gravity,
            feedforward: input.feedforward,
        };
        let (c, u) = match self {
            Self::SatRise(ctrl) => {
                let s = Sample {
                    q: input.q,
                    q_dot: input.q_dot,
                    qd: input.qd,
                    qd_dot: input.qd_dot,
                    m: input.m,
                    m_dot: input.m_dot,
                };
                let sig = ctrl.update(&s, dt)?;
                (&sig.u, &sig.u)
            }
            Self::Rise(ctrl) => {
                let sig = ctrl.update(&base, dt)?;
                (&sig.u_commanded, &sig.u)
            }
            Self::PdFeedforward(ctrl) => {
                let sig = ctrl.update(&base, dt)?;
                (&sig.u_commanded, &sig.u)
            }
            Self::SaturatedPd(ctrl) => {
                let sig = ctrl.update(&base, dt)?;
                (&sig.u_commanded, &sig.u)
            }
            Self::ComputedTorque(ctrl) => {
                let sig = ctrl.update(&base, dt)?;
                (&sig.u_commanded, &sig.u)
            }
        };
        commanded.copy_from(c);
        output.copy_from(u);
        Ok(())
    }

    /// The saturated RISE controller, if this is one (continuous mode and the Lyapunov
    /// monitor need it).
    pub fn satrise(&self) -> Option<&DSatRise<f64>> {
        match self {
            Self::SatRise(c) => Some(c),
            _ => None,
        }
    }

    /// Mutable access to the saturated RISE controller, if this is one.
    pub fn satrise_mut(&mut self) -> Option<&mut DSatRise<f64>> {
        match self {
            Self::SatRise(c) => Some(c),
            _ => None,
        }
    }
}
