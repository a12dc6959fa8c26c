//! The closed loop: a plant, the controller's (possibly different) model, a desired
//! trajectory, a disturbance and a sensor, run in sampled or continuous mode.

use nalgebra::{DMatrix, DVector, Dyn};
use satrise_core::{Sample, State};

use crate::controllers::{AnyController, ControlInput, Needs};

use crate::disturbance::{Disturbance, DisturbanceSample};
use crate::external::ExternalPlant;
use crate::integrator::Rk4;
use crate::log::{Log, LogRow};
use crate::measurement::Sensor;
use crate::metrics::{Metrics, MetricsOptions};
use crate::monitor::{LyapunovMonitor, MonitorReport, Truth};
use crate::plant::Plant;
use crate::trajectory::{Trajectory, TrajectorySample};

/// How the controller is run against the plant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ControlMode {
    /// As on a real robot: the controller runs every `period` seconds on the measured state,
    /// its torque is held (zero-order hold) over `substeps` RK4 steps of the plant, and with
    /// `delay` the torque computed at one sample is applied from the next one.
    Sampled {
        /// Control period `T` in s.
        period: f64,
        /// Plant RK4 steps per control period (>= 1).
        substeps: usize,
        /// One-sample computation delay.
        delay: bool,
    },
    /// As in the papers' Simulink-style studies: the controller state `(w, s)` is integrated
    /// with the plant in one RK4 of step `step`, on the true state (no sensor).
    Continuous {
        /// RK4 step in s.
        step: f64,
    },
}

/// Options of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct SimOptions {
    /// Simulated time in s.
    pub duration: f64,
    /// Sampled or continuous.
    pub mode: ControlMode,
    /// Initial positions (length n).
    pub q0: DVector<f64>,
    /// Initial velocities (length n).
    pub qdot0: DVector<f64>,
    /// Actuator clamp applied by the plant to whatever the controller commands (`None`: no
    /// clamp). SatRISE never needs it; the baselines do.
    pub actuator_limit: Option<DVector<f64>>,
    /// Log every `decimation`-th sample (>= 1). Metrics and the monitor use every sample.
    pub decimation: usize,
    /// Metric windows and thresholds.
    pub metrics: MetricsOptions,
    /// Run the Lyapunov monitor.
    pub monitor: bool,
}

/// Why a run failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// An option or buffer is inconsistent (sizes, non-positive times).
    #[error("invalid simulation setup: {0}")]
    Invalid(String),
    /// The plant state became non-finite.
    #[error("simulation diverged at t = {t:.6} s: {signal} is not finite")]
    Diverged {
        /// Time in s.
        t: f64,
        /// The signal: "q", "q'" or "M(q)".
        signal: &'static str,
    },
    /// The controller refused a sample (it is then faulted).
    #[error("controller error at t = {t:.6} s: {source}")]
    Controller {
        /// Time in s.
        t: f64,
        /// The core's error.
        source: satrise_core::Error,
    },
}

/// The outcome of a run.
#[derive(Debug, Clone)]
pub struct SimResult {
    /// Logged signals.
    pub log: Log,
    /// Tracking and torque metrics.
    pub metrics: Metrics,
    /// The Lyapunov monitor's report (when enabled).
    pub monitor: Option<MonitorReport>,
}

/// Buffers of one evaluation point (a sample or an RK4 stage). Allocated once per run.
struct Point<Wp, Wm> {
    plant_ws: Wp,
    model_ws: Wm,
    m: DMatrix<f64>,
    m_dot: DMatrix<f64>,
    q: DVector<f64>,
    qdot: DVector<f64>,
    q_meas: DVector<f64>,
    qdot_meas: DVector<f64>,
    commanded: DVector<f64>,
    bias: DVector<f64>,
    gravity: DVector<f64>,
    feedforward: DVector<f64>,
    e1: DVector<f64>,
    tau: DVector<f64>,
    net: DVector<f64>,
    qddot: DVector<f64>,
    dist: DisturbanceSample,
    reference: TrajectorySample,
    state: State<f64, Dyn>,
    deriv: State<f64, Dyn>,
}

impl<Wp, Wm> Point<Wp, Wm> {
    fn new(n: usize, plant_ws: Wp, model_ws: Wm) -> Self {
        let v = || DVector::zeros(n);
        Self {
            plant_ws,
            model_ws,
            m: DMatrix::zeros(n, n),
            m_dot: DMatrix::zeros(n, n),
            q: v(),
            qdot: v(),
            q_meas: v(),
            qdot_meas: v(),
            commanded: v(),
            bias: v(),
            gravity: v(),
            feedforward: v(),
            e1: v(),
            tau: v(),
            net: v(),
            qddot: v(),
            dist: DisturbanceSample::new(n),
            reference: TrajectorySample::new(n),
            state: State { w: v(), s: v() },
            deriv: State { w: v(), s: v() },
        }
    }
}

/// The closed loop of one plant, one controller model and one controller.
pub struct Simulation<'a, P: Plant, Mo: Plant> {
    /// The true plant.
    pub plant: &'a P,
    /// The controller's model (`M`, `Mdot`); pass the plant itself for no mismatch.
    pub model: &'a Mo,
    /// The desired trajectory.
    pub trajectory: &'a dyn Trajectory,
    /// The disturbance `d(t)` of (1).
    pub disturbance: &'a dyn Disturbance,
}

fn check_len(what: &str, got: usize, n: usize) -> Result<(), SimError> {
    if got == n {
        Ok(())
    } else {
        Err(SimError::Invalid(format!(
            "{what} has length {got}, expected {n}"
        )))
    }
}

fn finite(v: &DVector<f64>) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn clamp_torque(tau: &mut DVector<f64>, limit: Option<&DVector<f64>>) {
    if let Some(lim) = limit {
        tau.zip_apply(lim, |t, l| *t = t.clamp(-l, l));
    }
}

impl<P: Plant, Mo: Plant> Simulation<'_, P, Mo> {
    fn validate(
        &self,
        controller: &AnyController,
        sensor: Option<&Sensor>,
        options: &SimOptions,
    ) -> Result<(), SimError> {
        let n = self.plant.dof();
        check_len("controller model", self.model.dof(), n)?;
        check_len("controller", controller.dof(), n)?;
        check_len("trajectory", self.trajectory.dof(), n)?;
        check_len("disturbance", self.disturbance.dof(), n)?;
        check_len("q0", options.q0.len(), n)?;
        check_len("qdot0", options.qdot0.len(), n)?;
        if let Some(l) = &options.actuator_limit {
            check_len("actuator_limit", l.len(), n)?;
            if l.iter().any(|x| !(x.is_finite() && *x > 0.0)) {
                return Err(SimError::Invalid(
                    "actuator_limit must be finite and > 0".into(),
                ));
            }
        }
        if let Some(s) = sensor {
            check_len("sensor", s.dof(), n)?;
        }
        if !(options.duration.is_finite() && options.duration > 0.0) {
            return Err(SimError::Invalid("duration must be finite and > 0".into()));
        }
        if options.decimation == 0 {
            return Err(SimError::Invalid("decimation must be >= 1".into()));
        }
        if !finite(&options.q0) || !finite(&options.qdot0) {
            return Err(SimError::Invalid("q0 and qdot0 must be finite".into()));
        }
        let (dt, substeps) = match options.mode {
            ControlMode::Sampled {
                period, substeps, ..
            } => (period, substeps),
            ControlMode::Continuous { step } => (step, 1),
        };
        if !(dt.is_finite() && dt > 0.0 && dt <= options.duration) || substeps == 0 {
            return Err(SimError::Invalid(
                "period/step must be finite, > 0 and <= duration, and substeps >= 1".into(),
            ));
        }
        if matches!(options.mode, ControlMode::Continuous { .. }) && controller.satrise().is_none()
        {
            return Err(SimError::Invalid(format!(
                "continuous mode integrates the saturated RISE state; use the sampled mode for {}",
                controller.name()
            )));
        }
        if matches!(options.mode, ControlMode::Continuous { .. }) && sensor.is_some() {
            return Err(SimError::Invalid(
                "measurement effects need the sampled mode (continuous mode uses the true state)"
                    .into(),
            ));
        }
        Ok(())
    }

    /// Measures point `p` (state `p.q`, `p.qdot` at time `t`, through `sensor` if given) and
    /// writes the reference and the model terms the controller needs into `p`.
    fn model_terms(
        &self,
        p: &mut Point<P::Workspace, Mo::Workspace>,
        t: f64,
        sensor: Option<&mut Sensor>,
        needs: Needs,
    ) {
        self.trajectory.eval(t, &mut p.reference);
        if let Some(s) = sensor {
            s.measure(t, &p.q, &p.qdot, &mut p.q_meas, &mut p.qdot_meas);
        } else {
            p.q_meas.copy_from(&p.q);
            p.qdot_meas.copy_from(&p.qdot);
        }
        if needs.inertia {
            self.model.mass_matrix(&mut p.model_ws, &p.q_meas, &mut p.m);
            self.model
                .mass_matrix_dot(&mut p.model_ws, &p.q_meas, &p.qdot_meas, &mut p.m_dot);
        }
        if needs.bias {
            p.net.fill(0.0);
            self.model.inverse_dynamics(
                &mut p.model_ws,
                &p.q_meas,
                &p.qdot_meas,
                &p.net,
                &mut p.bias,
            );
        }
        if needs.gravity {
            self.model
                .gravity(&mut p.model_ws, &p.q_meas, &mut p.gravity);
        }
        if needs.feedforward {
            self.model.inverse_dynamics(
                &mut p.model_ws,
                &p.reference.q,
                &p.reference.qd,
                &p.reference.qdd,
                &mut p.feedforward,
            );
        }
    }

    /// Plant acceleration at point `p` under the applied torque `p.tau` and `d(t)`.
    fn acceleration(
        &self,
        p: &mut Point<P::Workspace, Mo::Workspace>,
        t: f64,
    ) -> Result<(), SimError> {
        self.disturbance.value(t, &mut p.dist, &mut p.net);
        p.net.zip_apply(&p.tau, |n, tau| *n = tau - *n);
        if self
            .plant
            .forward_dynamics(&mut p.plant_ws, &p.q, &p.qdot, &p.net, &mut p.qddot)
        {
            Ok(())
        } else {
            Err(SimError::Diverged { t, signal: "M(q)" })
        }
    }

    /// Right-hand side of the ODE at an RK4 stage. Sampled: `x = [q; q']` with the held
    /// torque in `p.tau`. Continuous: `z = [q; q'; w; s]` with the controller evaluated here.
    #[allow(clippy::too_many_arguments)]
    fn rhs(
        &self,
        controller: &mut AnyController,
        p: &mut Point<P::Workspace, Mo::Workspace>,
        continuous: bool,
        limit: Option<&DVector<f64>>,
        t: f64,
        x: &DVector<f64>,
        dx: &mut DVector<f64>,
    ) -> Result<(), SimError> {
        let n = p.q.len();
        p.q.copy_from(&x.rows(0, n));
        p.qdot.copy_from(&x.rows(n, n));
        if !finite(&p.q) {
            return Err(SimError::Diverged { t, signal: "q" });
        }
        if !finite(&p.qdot) {
            return Err(SimError::Diverged { t, signal: "q'" });
        }
        if let (true, Some(controller)) = (continuous, controller.satrise_mut()) {
            self.model_terms(
                p,
                t,
                None,
                Needs {
                    inertia: true,
                    ..Needs::default()
                },
            );
            p.state.w.copy_from(&x.rows(2 * n, n));
            p.state.s.copy_from(&x.rows(3 * n, n));
            let sample = Sample {
                q: &p.q_meas,
                q_dot: &p.qdot_meas,
                qd: &p.reference.q,
                qd_dot: &p.reference.qd,
                m: &p.m,
                m_dot: &p.m_dot,
            };
            let sig = controller
                .derivative(&p.state, &sample, &mut p.deriv)
                .map_err(|source| SimError::Controller { t, source })?;
            p.tau.copy_from(&sig.u);
            clamp_torque(&mut p.tau, limit);
            dx.rows_mut(2 * n, n).copy_from(&p.deriv.w);
            dx.rows_mut(3 * n, n).copy_from(&p.deriv.s);
        }
        self.acceleration(p, t)?;
        dx.rows_mut(0, n).copy_from(&p.qdot);
        dx.rows_mut(n, n).copy_from(&p.qddot);
        Ok(())
    }

    /// Runs the closed loop with `controller` (reset first) and an optional `sensor`
    /// (sampled mode only). Calls `progress(fraction)` about a hundred times.
    ///
    /// Sampled mode, at each sample `t_k = k T`: measure, evaluate `M`, `Mdot` of the
    /// controller's model at the measurement, update the controller, hold its torque (or the
    /// previous one, with `delay`) through the actuator clamp over `substeps` RK4 steps.
    ///
    /// # Errors
    /// [`SimError::Invalid`] for inconsistent sizes or options, [`SimError::Diverged`] when
    /// the plant state becomes non-finite (naming the time and signal),
    /// [`SimError::Controller`] when the controller refuses a sample.
    pub fn run(
        &self,
        controller: &mut AnyController,
        sensor: Option<&mut Sensor>,
        options: &SimOptions,
        progress: &mut dyn FnMut(f64),
    ) -> Result<SimResult, SimError> {
        self.run_impl(None, controller, sensor, options, progress)
    }

    /// [`Simulation::run`] against an independent physics engine: `external` is the true
    /// plant, stepped `substeps` times per control period with the held torque minus the
    /// disturbance `d(t)` at each engine step's start; `self.plant` only supplies sizes.
    /// Sampled mode only; the Lyapunov monitor is off (it needs the truth's `q''`).
    ///
    /// # Errors
    /// As [`Simulation::run`], and [`SimError::Invalid`] for continuous mode or an engine
    /// whose dof differs, [`SimError::Diverged`] when the engine refuses a step.
    pub fn run_external(
        &self,
        external: &mut dyn ExternalPlant,
        controller: &mut AnyController,
        sensor: Option<&mut Sensor>,
        options: &SimOptions,
        progress: &mut dyn FnMut(f64),
    ) -> Result<SimResult, SimError> {
        check_len("external plant", external.dof(), self.plant.dof())?;
        if matches!(options.mode, ControlMode::Continuous { .. }) {
            return Err(SimError::Invalid(
                "an external physics engine needs the sampled mode".into(),
            ));
        }
        let options = SimOptions {
            monitor: false,
            ..options.clone()
        };
        self.run_impl(Some(external), controller, sensor, &options, progress)
    }

    #[allow(clippy::too_many_lines)]
    fn run_impl(
        &self,
        mut external: Option<&mut dyn ExternalPlant>,
        controller: &mut AnyController,
        mut sensor: Option<&mut Sensor>,
        options: &SimOptions,
        progress: &mut dyn FnMut(f64),
    ) -> Result<SimResult, SimError> {
        self.validate(controller, sensor.as_deref(), options)?;
        let n = self.plant.dof();
        let (dt, substeps, delay) = match options.mode {
            ControlMode::Sampled {
                period,
                substeps,
                delay,
            } => (period, substeps, delay),
            ControlMode::Continuous { step } => (step, 1, false),
        };
        let continuous = matches!(options.mode, ControlMode::Continuous { .. });
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let samples = (options.duration / dt).round().max(1.0) as usize;
        controller.reset();
        if let Some(s) = sensor.as_deref_mut() {
            s.reset();
        }
        let limit = options.actuator_limit.as_ref();
        let mut p = Point::new(n, self.plant.workspace(), self.model.workspace());
        let mut stage = Point::new(n, self.plant.workspace(), self.model.workspace());
        let needs = controller.needs();
        let limits = controller
            .bound()
            .cloned()
            .or_else(|| options.actuator_limit.clone())
            .unwrap_or_else(|| DVector::from_element(n, f64::INFINITY));
        let mut log = Log::new(n, samples / options.decimation + 1);
        let mut metrics = Metrics::new(limits, options.metrics.clone(), options.duration);
        let mut monitor = match (options.monitor, controller.satrise()) {
            (true, Some(c)) => Some(LyapunovMonitor::new(self.plant, c.gains())),
            _ => None,
        };
        let dim = if continuous { 4 * n } else { 2 * n };
        let mut x = DVector::zeros(dim);
        x.rows_mut(0, n).copy_from(&options.q0);
        x.rows_mut(n, n).copy_from(&options.qdot0);
        let mut rk4 = Rk4::new(dim);
        if let Some(engine) = external.as_deref_mut() {
            engine
                .reset(&options.q0, &options.qdot0)
                .map_err(|e| SimError::Invalid(format!("external plant: {e}")))?;
        }
        let mut held = DVector::zeros(n);
        let mut held_cmd = DVector::zeros(n);
        let mut out = DVector::zeros(n);
        let mut cmd = DVector::zeros(n);
        let zero_state = State::<f64, Dyn> {
            w: DVector::zeros(n),
            s: DVector::zeros(n),
        };
        let zero = DVector::zeros(n);
        let progress_every = (samples / 100).max(1);
        #[allow(clippy::cast_precision_loss)]
        let h = dt / substeps as f64;

        for k in 0..=samples {
            #[allow(clippy::cast_precision_loss)]
            let t = k as f64 * dt;
            p.q.copy_from(&x.rows(0, n));
            p.qdot.copy_from(&x.rows(n, n));
            if !finite(&p.q) {
                return Err(SimError::Diverged { t, signal: "q" });
            }
            if !finite(&p.qdot) {
                return Err(SimError::Diverged { t, signal: "q'" });
            }
            let step_needs = if continuous {
                Needs {
                    inertia: true,
                    ..Needs::default()
                }
            } else {
                needs
            };
            self.model_terms(&mut p, t, sensor.as_deref_mut(), step_needs);
            if let (true, Some(sat)) = (continuous, controller.satrise_mut()) {
                let sample = Sample {
                    q: &p.q_meas,
                    q_dot: &p.qdot_meas,
                    qd: &p.reference.q,
                    qd_dot: &p.reference.qd,
                    m: &p.m,
                    m_dot: &p.m_dot,
                };
                p.state.w.copy_from(&x.rows(2 * n, n));
                p.state.s.copy_from(&x.rows(3 * n, n));
                sat.set_state(&p.state)
                    .map_err(|source| SimError::Controller { t, source })?;
                let sig = sat
                    .derivative(&p.state, &sample, &mut p.deriv)
                    .map_err(|source| SimError::Controller { t, source })?;
                p.commanded.copy_from(&sig.u);
                p.tau.copy_from(&sig.u);
            } else {
                let input = ControlInput {
                    q: &p.q_meas,
                    q_dot: &p.qdot_meas,
                    qd: &p.reference.q,
                    qd_dot: &p.reference.qd,
                    qd_ddot: &p.reference.qdd,
                    m: &p.m,
                    m_dot: &p.m_dot,
                    bias: &p.bias,
                    gravity: &p.gravity,
                    feedforward: &p.feedforward,
                };
                controller
                    .update(&input, dt, &mut cmd, &mut out)
                    .map_err(|source| SimError::Controller { t, source })?;
                if delay {
                    p.commanded.copy_from(&held_cmd);
                    p.tau.copy_from(&held);
                    held_cmd.copy_from(&cmd);
                    held.copy_from(&out);
                } else {
                    p.commanded.copy_from(&cmd);
                    p.tau.copy_from(&out);
                }
            }
            clamp_torque(&mut p.tau, limit);
            let (e2, state) = match controller.satrise() {
                Some(c) => (&c.signals().e2, c.state()),
                None => (&zero, &zero_state),
            };
            if let Some(mon) = monitor.as_mut() {
                self.acceleration(&mut p, t)?;
                let truth = Truth {
                    plant: self.plant,
                    trajectory: self.trajectory,
                    disturbance: self.disturbance,
                };
                mon.observe(&truth, t, &p.q, &p.qdot, &p.qddot, state);
            }
            p.e1.copy_from(&p.reference.q);
            p.e1 -= &p.q;
            metrics.observe(t, &p.e1, &p.commanded, &p.tau);
            if k % options.decimation == 0 {
                log.push(LogRow {
                    t,
                    q: &p.q,
                    qdot: &p.qdot,
                    qd: &p.reference.q,
                    qd_dot: &p.reference.qd,
                    e1: &p.e1,
                    e2,
                    u: &p.tau,
                    u_commanded: &p.commanded,
                    state,
                });
            }
            if k == samples {
                break;
            }
            if k % progress_every == 0 {
                #[allow(clippy::cast_precision_loss)]
                progress(k as f64 / samples as f64);
            }
            stage.tau.copy_from(&p.tau);
            for j in 0..substeps {
                #[allow(clippy::cast_precision_loss)]
                let tj = t + j as f64 * h;
                if let Some(engine) = external.as_deref_mut() {
                    self.disturbance.value(tj, &mut stage.dist, &mut stage.net);
                    stage.net.zip_apply(&stage.tau, |n, tau| *n = tau - *n);
                    engine.step(&stage.net, h).map_err(|_| SimError::Diverged {
                        t: tj,
                        signal: "external plant state",
                    })?;
                    continue;
                }
                rk4.step(
                    |ts, xs, dx| self.rhs(controller, &mut stage, continuous, limit, ts, xs, dx),
                    tj,
                    h,
                    &mut x,
                )?;
            }
            if let Some(engine) = external.as_deref() {
                engine.state(&mut stage.q, &mut stage.qdot);
                x.rows_mut(0, n).copy_from(&stage.q);
                x.rows_mut(n, n).copy_from(&stage.qdot);
            }
            if continuous {
                x.rows_mut(2 * n, 2 * n).apply(|v| *v = v.clamp(-1.0, 1.0));
            }
        }
        progress(1.0);
        Ok(SimResult {
            log,
            metrics: metrics.finish(),
            monitor: monitor.map(LyapunovMonitor::finish),
        })
    }
}
