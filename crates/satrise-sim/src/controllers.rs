//! One interface for every controller the simulator, the CLI and Python run: saturated RISE
//! and the baselines a user would pick instead, switchable by name in a scenario.

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, Dyn, OMatrix, OVector};
use satrise_core::{
    Authors2014, Authors2014Gains, BaselineSample, ComputedTorque, Error, GainError, Gains, Mode,
    PdFeedforward, PdGains, Rise, Sample, SatRise, SaturatedPd, State,
};

/// Everything a controller may read at one sample (all vectors length n). The simulator fills
/// the model terms a controller [`Needs`] from the controller's model. `D` is the loop's
/// dimension: `Const<N>` on the fixed-size path, `Dyn` otherwise.
#[derive(Debug, Clone, Copy)]
pub struct ControlInput<'a, D: Dim = Dyn>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// Measured positions.
    pub q: &'a OVector<f64, D>,
    /// Measured velocities.
    pub q_dot: &'a OVector<f64, D>,
    /// Desired positions.
    pub qd: &'a OVector<f64, D>,
    /// Desired velocities.
    pub qd_dot: &'a OVector<f64, D>,
    /// Desired accelerations.
    pub qd_ddot: &'a OVector<f64, D>,
    /// Model inertia `M(q)`.
    pub m: &'a OMatrix<f64, D, D>,
    /// Model `Mdot(q, q')`.
    pub m_dot: &'a OMatrix<f64, D, D>,
    /// Model `Vm(q, q') q' + G(q) + F(q')`.
    pub bias: &'a OVector<f64, D>,
    /// Model `G(q)`.
    pub gravity: &'a OVector<f64, D>,
    /// Model inverse dynamics along the desired trajectory.
    pub feedforward: &'a OVector<f64, D>,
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

/// Any controller, at the loop's dimension `D` (`Dyn` by default; [`AnyController::to_dim`]
/// makes the fixed-size twin the simulator runs for n = 1..=7).
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)]
pub enum AnyController<D: Dim = Dyn>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// Saturated RISE (the paper's controller).
    SatRise(SatRise<f64, D>),
    /// The unsaturated RISE of Xian et al. 2004, with optional clamp and anti-windup.
    Rise(Rise<f64, D>),
    /// PD plus model feedforward, clamped.
    PdFeedforward(PdFeedforward<f64, D>),
    /// Saturated PD with model gravity.
    SaturatedPd(SaturatedPd<f64, D>),
    /// Computed torque with the model, clamped.
    ComputedTorque(ComputedTorque<f64, D>),
    /// The law of the authors' own Simulink simulation (TAC 2014), see
    /// [`satrise_core::authors`].
    Authors2014(Authors2014<f64, D>),
}

/// `(e2, w, s)` as logged, see [`AnyController::logged_state`].
pub type Logged<'a, D> = (
    &'a OVector<f64, D>,
    &'a OVector<f64, D>,
    &'a OVector<f64, D>,
);

/// `v` at dimension `d` (the lengths agree: `d` was read off the same controller).
fn resized<D: Dim, E: Dim>(v: &OVector<f64, E>, d: D) -> OVector<f64, D>
where
    DefaultAllocator: Allocator<D> + Allocator<E>,
{
    OVector::<f64, D>::from_iterator_generic(d, nalgebra::U1, v.iter().copied())
}

fn pd_gains<D: Dim, E: Dim>(g: &PdGains<f64, E>, d: D) -> Result<PdGains<f64, D>, GainError>
where
    DefaultAllocator: Allocator<D> + Allocator<E>,
{
    PdGains::new(resized(g.kp(), d), resized(g.kd(), d))
}

impl<D: Dim> AnyController<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// The same controller, freshly reset, at dimension `d` (which must have this
    /// controller's number of joints): how the simulator runs a scenario's controller on
    /// fixed-size vectors.
    ///
    /// # Errors
    /// [`GainError::DimensionMismatch`] when `d` has another number of joints.
    pub fn to_dim<E: Dim>(&self, d: E) -> Result<AnyController<E>, GainError>
    where
        DefaultAllocator: Allocator<E> + Allocator<E, E>,
    {
        if d.value() != self.dof() {
            return Err(GainError::DimensionMismatch {
                param: satrise_core::Param::Dof,
                expected: self.dof(),
                got: d.value(),
            });
        }
        Ok(match self {
            Self::SatRise(c) => {
                let g = c.gains();
                let gains = Gains::new(
                    g.alpha1(),
                    g.alpha2(),
                    g.alpha3_min(),
                    resized(g.gamma1(), d),
                    g.gamma2_min(),
                    g.beta(),
                )?
                .with_alpha3(resized(g.alpha3(), d))?
                .with_gamma2(resized(g.gamma2(), d))?;
                AnyController::SatRise(SatRise::new(gains, c.law()))
            }
            Self::Rise(c) => AnyController::Rise(Rise::new(
                *c.gains(),
                d,
                c.limit().map(|l| resized(l, d)),
                c.anti_windup(),
            )?),
            Self::PdFeedforward(c) => AnyController::PdFeedforward(PdFeedforward::new(
                pd_gains(c.gains(), d)?,
                resized(c.limit(), d),
            )?),
            Self::SaturatedPd(c) => AnyController::SaturatedPd(SaturatedPd::new(
                pd_gains(c.gains(), d)?,
                resized(c.s_p(), d),
                resized(c.s_d(), d),
                resized(c.limit(), d),
            )?),
            Self::ComputedTorque(c) => AnyController::ComputedTorque(ComputedTorque::new(
                pd_gains(c.gains(), d)?,
                resized(c.limit(), d),
            )?),
            Self::Authors2014(c) => {
                let g = c.gains();
                AnyController::Authors2014(Authors2014::new(Authors2014Gains::new(
                    g.alpha1(),
                    g.alpha2(),
                    g.alpha3(),
                    g.beta(),
                    g.ks(),
                    resized(g.gamma1(), d),
                    resized(g.gamma2(), d),
                    g.v_limit(),
                    g.ef_limit(),
                )?))
            }
        })
    }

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
            Self::Authors2014(_) => "satrise_authors_2014",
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
            Self::Authors2014(c) => c.dof(),
        }
    }

    /// The model terms it reads.
    pub fn needs(&self) -> Needs {
        match self {
            Self::SatRise(_) | Self::Authors2014(_) => Needs {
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
            Self::Authors2014(c) => c.reset(),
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
            Self::Authors2014(c) => c.mode(),
        }
    }

    /// The torque bound the controller guarantees or enforces: gamma1 for SatRISE, the output
    /// clamp for the baselines (`None` for an unclamped RISE).
    pub fn bound(&self) -> Option<&OVector<f64, D>> {
        match self {
            Self::SatRise(c) => Some(c.gains().gamma1()),
            Self::Rise(c) => c.limit(),
            Self::PdFeedforward(c) => Some(c.limit()),
            Self::SaturatedPd(c) => Some(c.limit()),
            Self::ComputedTorque(c) => Some(c.limit()),
            // |u_i| <= gamma1_i Tanh(v_limit) < gamma1_i.
            Self::Authors2014(c) => Some(c.gains().gamma1()),
        }
    }

    /// One sampled update; writes the commanded (before any clamp) and output torques.
    ///
    /// # Errors
    /// The controller's typed [`Error`]; it then latches `Faulted`.
    pub fn update(
        &mut self,
        input: &ControlInput<'_, D>,
        dt: f64,
        commanded: &mut OVector<f64, D>,
        output: &mut OVector<f64, D>,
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
            Self::Authors2014(ctrl) => {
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
        };
        commanded.copy_from(c);
        output.copy_from(u);
        Ok(())
    }

    /// The saturated RISE controller, if this is one (continuous mode and the Lyapunov
    /// monitor need it).
    pub fn satrise(&self) -> Option<&SatRise<f64, D>> {
        match self {
            Self::SatRise(c) => Some(c),
            _ => None,
        }
    }

    /// Mutable access to the saturated RISE controller, if this is one.
    pub fn satrise_mut(&mut self) -> Option<&mut SatRise<f64, D>> {
        match self {
            Self::SatRise(c) => Some(c),
            _ => None,
        }
    }

    /// Whether continuous mode can integrate this controller's state with the plant
    /// (saturated RISE and the authors' law).
    pub fn integrates_continuously(&self) -> bool {
        matches!(self, Self::SatRise(_) | Self::Authors2014(_))
    }

    /// Whether its continuous state is kept in `[-1, 1]` after each step (saturated RISE's
    /// `(w, s)`); the authors' integrators of `v`, `ef` are not limited.
    pub fn clamps_continuous_state(&self) -> bool {
        matches!(self, Self::SatRise(_))
    }

    /// The continuous right-hand side of the controller state at `state` into `out`; returns
    /// the torque. `None` for a controller without a continuous form.
    ///
    /// # Errors
    /// The controller's typed [`Error`].
    pub fn continuous_derivative(
        &mut self,
        state: &State<f64, D>,
        sample: &Sample<'_, f64, D>,
        out: &mut State<f64, D>,
    ) -> Option<Result<&OVector<f64, D>, Error>> {
        match self {
            Self::SatRise(c) => Some(c.derivative(state, sample, out).map(|s| &s.u)),
            Self::Authors2014(c) => Some(c.derivative(state, sample, out).map(|s| &s.u)),
            _ => None,
        }
    }

    /// Replaces the continuous controller state (no-op for controllers without one).
    ///
    /// # Errors
    /// The controller's typed [`Error`].
    pub fn set_continuous_state(&mut self, state: &State<f64, D>) -> Result<(), Error> {
        match self {
            Self::SatRise(c) => c.set_state(state),
            Self::Authors2014(c) => c.set_state(state),
            _ => Ok(()),
        }
    }

    /// What the log's `e2`, `w`, `s` columns hold: saturated RISE's `e2` and state
    /// `(w, s) = (Tanh(v), Tanh(ef))`; for the authors' law `e2` and
    /// `(Tanh(sat(v)), Tanh(sat(ef)))`, the same quantities. `None` for the baselines.
    pub fn logged_state(&self) -> Option<Logged<'_, D>> {
        match self {
            Self::SatRise(c) => Some((&c.signals().e2, &c.state().w, &c.state().s)),
            Self::Authors2014(c) => {
                let s = c.signals();
                Some((&s.e2, &s.tanh_v, &s.tanh_ef))
            }
            _ => None,
        }
    }
}
