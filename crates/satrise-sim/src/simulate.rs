//! The closed loop: a plant, the controller's (possibly different) model, a desired
//! trajectory, a disturbance and a sensor, run in sampled or continuous mode.

use std::sync::atomic::{AtomicBool, Ordering};

use nalgebra::{DMatrix, DVector, Dyn};
use satrise_core::{Sample, State};

use crate::controllers::{AnyController, ControlInput, Needs};

use crate::disturbance::{Disturbance, DisturbanceSample};
use crate::external::ExternalPlant;
use crate::log::{Log, LogRow};
use crate::measurement::Sensor;
use crate::metrics::{Metrics, MetricsAccumulator, MetricsOptions};
use crate::monitor::{LyapunovMonitor, MonitorReport, Truth};
use crate::plant::Plant;
use crate::sink::{MemorySink, Sink};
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
    /// The run would exceed its work or storage budget ([`Budget`]); checked before anything
    /// runs.
    #[error(
        "{keys}: the run needs {needed:.3e} {unit}, over the budget of {limit:.3e} {unit} ({hint})"
    )]
    OverBudget {
        /// The scenario keys that set the size, e.g. `"simulation.duration, simulation.period"`.
        keys: &'static str,
        /// What the run needs.
        needed: f64,
        /// The budget.
        limit: f64,
        /// The unit of `needed` and `limit`.
        unit: &'static str,
        /// What to change.
        hint: &'static str,
    },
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
    /// The run was cancelled through [`RunControl::cancel`].
    #[error("cancelled at t = {t:.6} s")]
    Cancelled {
        /// Simulated time reached, s.
        t: f64,
    },
    /// The sink could not store or write a sample.
    #[error("cannot write the run's output: {0}")]
    Output(String),
}

/// The outcome of a run whose samples went to a [`Sink`]: what is kept whatever the sink.
#[derive(Debug, Clone)]
pub struct RunReport {
    /// Tracking and torque metrics (over every sample).
    pub metrics: Metrics,
    /// The Lyapunov monitor's report (when enabled); its series are empty (they went to the
    /// sink).
    pub monitor: Option<MonitorReport>,
}

/// The outcome of a run.
#[derive(Debug, Clone)]
pub struct SimResult {
    /// Logged signals.
    pub log: Log,
    /// Tracking and torque metrics.
    pub metrics: Metrics,
    /// The Lyapunov monitor's report (when enabled), with its series at the logged samples.
    pub monitor: Option<MonitorReport>,
}

impl SimResult {
    /// Joins a [`RunReport`] with the [`MemorySink`] that received its samples.
    pub fn from_parts(report: RunReport, sink: MemorySink) -> Self {
        let MemorySink { log, monitor } = sink;
        let monitor = report.monitor.map(|mut r| {
            monitor.into_report(&mut r);
            r
        });
        Self {
            log,
            metrics: report.metrics,
            monitor,
        }
    }
}

/// Where the logged samples of a run are kept, for [`Budget::plan`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Storage {
    /// In memory ([`MemorySink`]).
    Memory,
    /// Streamed to files ([`crate::sink::CsvSink`]).
    File,
    /// Not kept ([`crate::sink::NullSink`]).
    None,
}

/// Limits checked before a run starts, so that a mistyped duration or step is a clear error
/// instead of an allocation failure, a wrapped sample count or a run that never ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    /// Plant steps times joints (`samples x substeps x dof`): the work of a run. Default
    /// `1e10`, about an hour of one core on the two-link arm.
    pub max_work: f64,
    /// Bytes of a log kept in memory (8 bytes a number). Default 4 GiB.
    pub max_memory_bytes: f64,
    /// Estimated bytes of a log streamed to files (24 bytes a number). Default 64 GB.
    pub max_file_bytes: f64,
}

impl Default for Budget {
    fn default() -> Self {
        Self {
            max_work: 1e10,
            max_memory_bytes: 4.0 * 1024.0 * 1024.0 * 1024.0,
            max_file_bytes: 64e9,
        }
    }
}

/// The sizes of a run that passed its [`Budget`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plan {
    /// Control period (sampled) or RK4 step (continuous), s.
    pub dt: f64,
    /// Plant steps per sample.
    pub substeps: usize,
    /// Samples after the initial one: the run visits `t_k = k dt` for `k = 0..=samples`.
    pub samples: usize,
    /// Logged samples.
    pub logged: usize,
}

impl Budget {
    /// Checks `options` (already validated: finite positive times, `substeps >= 1`) for `dof`
    /// joints against the budget, with arithmetic that cannot wrap.
    ///
    /// # Errors
    /// [`SimError::OverBudget`] naming the scenario keys that set the exceeded size.
    pub fn plan(
        &self,
        options: &SimOptions,
        dof: usize,
        storage: Storage,
    ) -> Result<Plan, SimError> {
        let (dt, substeps) = match options.mode {
            ControlMode::Sampled {
                period, substeps, ..
            } => (period, substeps),
            ControlMode::Continuous { step } => (step, 1),
        };
        let samples = (options.duration / dt).round().max(1.0);
        let work = samples * substeps as f64 * dof.max(1) as f64;
        if work.is_nan() || work > self.max_work {
            return Err(SimError::OverBudget {
                keys: "simulation.duration, simulation.period, simulation.substeps",
                needed: work,
                limit: self.max_work,
                unit: "joint-steps",
                hint: "shorten the run or lengthen the period",
            });
        }
        // work <= max_work bounds samples, so the casts below are exact.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let samples = samples as usize;
        let logged = samples / options.decimation.max(1) + 1;
        let numbers = (1 + 10 * dof + if options.monitor { 5 } else { 0 }) as f64;
        let (bytes, limit, unit) = match storage {
            Storage::Memory => (
                logged as f64 * numbers * 8.0,
                self.max_memory_bytes,
                "bytes of memory",
            ),
            Storage::File => (
                logged as f64 * numbers * 24.0,
                self.max_file_bytes,
                "bytes of files",
            ),
            Storage::None => (0.0, f64::INFINITY, "bytes"),
        };
        if bytes.is_nan() || bytes > limit {
            return Err(SimError::OverBudget {
                keys: "simulation.duration, simulation.period, simulation.decimation",
                needed: bytes,
                limit,
                unit,
                hint: "raise simulation.decimation, or stream the log to a file (satrise run)",
            });
        }
        Ok(Plan {
            dt,
            substeps,
            samples,
            logged,
        })
    }
}

/// How a caller watches and stops a run.
pub struct RunControl<'a> {
    /// Checked at every sample; when set, the run stops with [`SimError::Cancelled`].
    pub cancel: Option<&'a AtomicBool>,
    /// Called with the fraction done (0 to 1) about a hundred times, and at the end.
    pub progress: &'a mut dyn FnMut(f64),
    /// The budget checked before the run.
    pub budget: Budget,
}

impl<'a> RunControl<'a> {
    /// A run reporting to `progress`, without cancellation, with the default budget.
    pub fn new(progress: &'a mut dyn FnMut(f64)) -> Self {
        Self {
            cancel: None,
            progress,
            budget: Budget::default(),
        }
    }

    fn cancelled(&self) -> bool {
        self.cancel.is_some_and(|c| c.load(Ordering::Relaxed))
    }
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
    /// `d(d_t)`: the disturbance is a function of time only, so RK4 stages 2 and 3 (both at
    /// `t + h/2`), and a step's last stage and the next step's first where their times are
    /// equal, evaluate it once.
    d: DVector<f64>,
    d_t: f64,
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
            d: v(),
            d_t: f64::NAN,
            reference: TrajectorySample::new(n),
            state: State { w: v(), s: v() },
            deriv: State { w: v(), s: v() },
        }
    }
}

/// RK4 stage buffers of the packed state.
struct Stages {
    k1: DVector<f64>,
    k2: DVector<f64>,
    k3: DVector<f64>,
    k4: DVector<f64>,
    xs: DVector<f64>,
}

impl Stages {
    fn new(dim: usize) -> Self {
        let v = || DVector::zeros(dim);
        Self {
            k1: v(),
            k2: v(),
            k3: v(),
            k4: v(),
            xs: v(),
        }
    }
}

/// The loop's state between samples: the packed ODE state, the evaluation points, the RK4
/// stages and the torques held for a one-sample delay.
struct LoopState<Wp, Wm> {
    /// `[q; q']` (sampled, external) or `[q; q'; w; s]` (continuous).
    x: DVector<f64>,
    /// The sample point: measurement, model terms, controller output.
    p: Point<Wp, Wm>,
    /// The RK4 stages' point.
    stage: Point<Wp, Wm>,
    rk: Stages,
    held: DVector<f64>,
    held_cmd: DVector<f64>,
    out: DVector<f64>,
    cmd: DVector<f64>,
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

fn output_error(e: &std::io::Error) -> SimError {
    SimError::Output(e.to_string())
}

/// What stays fixed through one run.
struct RunSetup<'r> {
    plan: Plan,
    /// Plant step `dt / substeps`.
    h: f64,
    delay: bool,
    continuous: bool,
    limit: Option<&'r DVector<f64>>,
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
        // Bitwise time equality: the same time always gives the same d(t).
        #[allow(clippy::float_cmp)]
        if p.d_t != t {
            self.disturbance.value(t, &mut p.dist, &mut p.d);
            p.d_t = t;
        }
        p.net.zip_zip_apply(&p.tau, &p.d, |n, tau, d| *n = tau - d);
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

    /// One classical RK4 step of size `h` from `(t0, x)`, with `k1 = f(t0, x)` already in
    /// `lp.rk.k1`: stages at `t0 + h/2` (twice, sharing one `d(t)`) and `t0 + h` (the same
    /// arithmetic as [`crate::integrator::Rk4`], so results are bit-identical to it).
    fn rk4_from_k1(
        &self,
        controller: &mut AnyController,
        lp: &mut LoopState<P::Workspace, Mo::Workspace>,
        setup: &RunSetup<'_>,
        t0: f64,
    ) -> Result<(), SimError> {
        let (h, c, lim) = (setup.h, setup.continuous, setup.limit);
        let half = 0.5 * h;
        let rk = &mut lp.rk;
        rk.xs.copy_from(&lp.x);
        rk.xs.axpy(half, &rk.k1, 1.0);
        self.rhs(
            controller,
            &mut lp.stage,
            c,
            lim,
            t0 + half,
            &rk.xs,
            &mut rk.k2,
        )?;
        rk.xs.copy_from(&lp.x);
        rk.xs.axpy(half, &rk.k2, 1.0);
        self.rhs(
            controller,
            &mut lp.stage,
            c,
            lim,
            t0 + half,
            &rk.xs,
            &mut rk.k3,
        )?;
        rk.xs.copy_from(&lp.x);
        rk.xs.axpy(h, &rk.k3, 1.0);
        self.rhs(
            controller,
            &mut lp.stage,
            c,
            lim,
            t0 + h,
            &rk.xs,
            &mut rk.k4,
        )?;
        // x += h/6 (k1 + 2 k2 + 2 k3 + k4), accumulated in k1.
        rk.k1.axpy(2.0, &rk.k2, 1.0);
        rk.k1.axpy(2.0, &rk.k3, 1.0);
        rk.k1 += &rk.k4;
        lp.x.axpy(h / 6.0, &rk.k1, 1.0);
        Ok(())
    }

    /// The controller at sample `k` (time `t`): measure, evaluate the model terms, update,
    /// and put the commanded and applied (held, clamped) torques into `lp.p`.
    fn control_sample(
        &self,
        controller: &mut AnyController,
        sensor: Option<&mut Sensor>,
        lp: &mut LoopState<P::Workspace, Mo::Workspace>,
        setup: &RunSetup<'_>,
        t: f64,
    ) -> Result<(), SimError> {
        let n = lp.p.q.len();
        let p = &mut lp.p;
        if setup.continuous {
            self.model_terms(
                p,
                t,
                None,
                Needs {
                    inertia: true,
                    ..Needs::default()
                },
            );
            if let Some(sat) = controller.satrise_mut() {
                let sample = Sample {
                    q: &p.q_meas,
                    q_dot: &p.qdot_meas,
                    qd: &p.reference.q,
                    qd_dot: &p.reference.qd,
                    m: &p.m,
                    m_dot: &p.m_dot,
                };
                p.state.w.copy_from(&lp.x.rows(2 * n, n));
                p.state.s.copy_from(&lp.x.rows(3 * n, n));
                sat.set_state(&p.state)
                    .map_err(|source| SimError::Controller { t, source })?;
                let sig = sat
                    .derivative(&p.state, &sample, &mut p.deriv)
                    .map_err(|source| SimError::Controller { t, source })?;
                p.commanded.copy_from(&sig.u);
                p.tau.copy_from(&sig.u);
            }
        } else {
            let needs = controller.needs();
            self.model_terms(p, t, sensor, needs);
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
                .update(&input, setup.plan.dt, &mut lp.cmd, &mut lp.out)
                .map_err(|source| SimError::Controller { t, source })?;
            if setup.delay {
                p.commanded.copy_from(&lp.held_cmd);
                p.tau.copy_from(&lp.held);
                lp.held_cmd.copy_from(&lp.cmd);
                lp.held.copy_from(&lp.out);
            } else {
                p.commanded.copy_from(&lp.cmd);
                p.tau.copy_from(&lp.out);
            }
        }
        clamp_torque(&mut p.tau, setup.limit);
        Ok(())
    }

    /// Advances the plant (and, continuous, the controller state) from sample `t = t_k` to
    /// the next in `substeps` RK4 steps, or through the external engine. With `k1_ready`,
    /// the first step's `k1` is already in `lp.rk.k1`.
    fn advance<'e>(
        &self,
        external: Option<&mut (dyn ExternalPlant + 'e)>,
        controller: &mut AnyController,
        lp: &mut LoopState<P::Workspace, Mo::Workspace>,
        setup: &RunSetup<'_>,
        t: f64,
        mut k1_ready: bool,
    ) -> Result<(), SimError> {
        let n = lp.p.q.len();
        let h = setup.h;
        lp.stage.tau.copy_from(&lp.p.tau);
        if let Some(engine) = external {
            for j in 0..setup.plan.substeps {
                #[allow(clippy::cast_precision_loss)]
                let tj = t + j as f64 * h;
                let st = &mut lp.stage;
                self.disturbance.value(tj, &mut st.dist, &mut st.net);
                st.net.zip_apply(&st.tau, |n, tau| *n = tau - *n);
                engine.step(&st.net, h).map_err(|_| SimError::Diverged {
                    t: tj,
                    signal: "external plant state",
                })?;
            }
            engine.state(&mut lp.stage.q, &mut lp.stage.qdot);
            lp.x.rows_mut(0, n).copy_from(&lp.stage.q);
            lp.x.rows_mut(n, n).copy_from(&lp.stage.qdot);
            return Ok(());
        }
        for j in 0..setup.plan.substeps {
            #[allow(clippy::cast_precision_loss)]
            let tj = t + j as f64 * h;
            if !k1_ready {
                let (c, lim) = (setup.continuous, setup.limit);
                self.rhs(controller, &mut lp.stage, c, lim, tj, &lp.x, &mut lp.rk.k1)?;
            }
            k1_ready = false;
            self.rk4_from_k1(controller, lp, setup, tj)?;
        }
        if setup.continuous {
            lp.x.rows_mut(2 * n, 2 * n)
                .apply(|v| *v = v.clamp(-1.0, 1.0));
        }
        Ok(())
    }

    /// Runs the closed loop with `controller` (reset first) and an optional `sensor`
    /// (sampled mode only), keeping every logged sample in memory. Calls `progress(fraction)`
    /// about a hundred times.
    ///
    /// Sampled mode, at each sample `t_k = k T`: measure, evaluate `M`, `Mdot` of the
    /// controller's model at the measurement, update the controller, hold its torque (or the
    /// previous one, with `delay`) through the actuator clamp over `substeps` RK4 steps.
    ///
    /// # Errors
    /// [`SimError::Invalid`] for inconsistent sizes or options, [`SimError::OverBudget`] for
    /// a run over the default [`Budget`], [`SimError::Diverged`] when the plant state becomes
    /// non-finite (naming the time and signal), [`SimError::Controller`] when the controller
    /// refuses a sample.
    pub fn run(
        &self,
        controller: &mut AnyController,
        sensor: Option<&mut Sensor>,
        options: &SimOptions,
        progress: &mut dyn FnMut(f64),
    ) -> Result<SimResult, SimError> {
        let mut sink = MemorySink::default();
        let report = self.run_into(
            None,
            controller,
            sensor,
            options,
            &mut sink,
            &mut RunControl::new(progress),
        )?;
        Ok(SimResult::from_parts(report, sink))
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
        let mut sink = MemorySink::default();
        let report = self.run_into(
            Some(external),
            controller,
            sensor,
            options,
            &mut sink,
            &mut RunControl::new(progress),
        )?;
        Ok(SimResult::from_parts(report, sink))
    }

    /// The general run: the true plant is ours (RK4) or `external`; every logged sample goes
    /// to `sink`; `control` reports progress, cancels, and sets the [`Budget`] checked
    /// (against the sink's [`Sink::storage`]) before anything runs. The sink is finished
    /// also when the run fails, so a file keeps what was simulated.
    ///
    /// # Errors
    /// As [`Simulation::run`] and [`Simulation::run_external`], [`SimError::Cancelled`] when
    /// `control.cancel` is set, [`SimError::Output`] when the sink fails.
    pub fn run_into(
        &self,
        mut external: Option<&mut dyn ExternalPlant>,
        controller: &mut AnyController,
        mut sensor: Option<&mut Sensor>,
        options: &SimOptions,
        sink: &mut dyn Sink,
        control: &mut RunControl<'_>,
    ) -> Result<RunReport, SimError> {
        let n = self.plant.dof();
        if let Some(engine) = external.as_deref() {
            check_len("external plant", engine.dof(), n)?;
            if matches!(options.mode, ControlMode::Continuous { .. }) {
                return Err(SimError::Invalid(
                    "an external physics engine needs the sampled mode".into(),
                ));
            }
        }
        self.validate(controller, sensor.as_deref(), options)?;
        let monitor_on = options.monitor && external.is_none() && controller.satrise().is_some();
        let plan = control.budget.plan(
            &SimOptions {
                monitor: monitor_on,
                ..options.clone()
            },
            n,
            sink.storage(),
        )?;
        let continuous = matches!(options.mode, ControlMode::Continuous { .. });
        #[allow(clippy::cast_precision_loss)]
        let setup = RunSetup {
            plan,
            h: plan.dt / plan.substeps as f64,
            delay: matches!(options.mode, ControlMode::Sampled { delay: true, .. }),
            continuous,
            limit: options.actuator_limit.as_ref(),
        };
        controller.reset();
        if let Some(s) = sensor.as_deref_mut() {
            s.reset();
        }
        if let Some(engine) = external.as_deref_mut() {
            engine
                .reset(&options.q0, &options.qdot0)
                .map_err(|e| SimError::Invalid(format!("external plant: {e}")))?;
        }
        let limits = controller
            .bound()
            .cloned()
            .or_else(|| options.actuator_limit.clone())
            .unwrap_or_else(|| DVector::from_element(n, f64::INFINITY));
        let mut metrics = Metrics::new(limits, options.metrics.clone(), options.duration);
        let mut monitor = match (monitor_on, controller.satrise()) {
            (true, Some(c)) => Some(LyapunovMonitor::new(self.plant, c.gains())),
            _ => None,
        };
        let dim = if continuous { 4 * n } else { 2 * n };
        let mut lp = LoopState {
            x: DVector::zeros(dim),
            p: Point::new(n, self.plant.workspace(), self.model.workspace()),
            stage: Point::new(n, self.plant.workspace(), self.model.workspace()),
            rk: Stages::new(dim),
            held: DVector::zeros(n),
            held_cmd: DVector::zeros(n),
            out: DVector::zeros(n),
            cmd: DVector::zeros(n),
        };
        lp.x.rows_mut(0, n).copy_from(&options.q0);
        lp.x.rows_mut(n, n).copy_from(&options.qdot0);
        sink.begin(n, monitor.is_some(), plan.logged)
            .map_err(|e| output_error(&e))?;
        let looped = self.sample_loop(
            external,
            controller,
            sensor,
            &mut lp,
            &setup,
            options.decimation,
            &mut metrics,
            monitor.as_mut(),
            sink,
            control,
        );
        let finished = sink.finish().map_err(|e| output_error(&e));
        looped?;
        finished?;
        (control.progress)(1.0);
        Ok(RunReport {
            metrics: metrics.finish(),
            monitor: monitor.map(LyapunovMonitor::finish),
        })
    }

    /// The samples `k = 0..=samples`: control, observe (monitor, metrics, sink), advance.
    #[allow(clippy::too_many_arguments)]
    fn sample_loop(
        &self,
        mut external: Option<&mut dyn ExternalPlant>,
        controller: &mut AnyController,
        mut sensor: Option<&mut Sensor>,
        lp: &mut LoopState<P::Workspace, Mo::Workspace>,
        setup: &RunSetup<'_>,
        decimation: usize,
        metrics: &mut MetricsAccumulator,
        mut monitor: Option<&mut LyapunovMonitor<P::Workspace>>,
        sink: &mut dyn Sink,
        control: &mut RunControl<'_>,
    ) -> Result<(), SimError> {
        let n = lp.p.q.len();
        let samples = setup.plan.samples;
        let progress_every = (samples / 100).max(1);
        // Our RK4 in sampled mode: the first stage of the step after a sample is the plant's
        // acceleration under the torque just computed, which is also what the monitor needs.
        let shared_k1 = external.is_none() && !setup.continuous;
        let zero = DVector::zeros(n);
        let zero_state = State::<f64, Dyn> {
            w: DVector::zeros(n),
            s: DVector::zeros(n),
        };
        for k in 0..=samples {
            #[allow(clippy::cast_precision_loss)]
            let t = k as f64 * setup.plan.dt;
            if control.cancelled() {
                return Err(SimError::Cancelled { t });
            }
            lp.p.q.copy_from(&lp.x.rows(0, n));
            lp.p.qdot.copy_from(&lp.x.rows(n, n));
            if !finite(&lp.p.q) {
                return Err(SimError::Diverged { t, signal: "q" });
            }
            if !finite(&lp.p.qdot) {
                return Err(SimError::Diverged { t, signal: "q'" });
            }
            self.control_sample(controller, sensor.as_deref_mut(), lp, setup, t)?;
            let k1_ready = shared_k1 && (k < samples || monitor.is_some());
            if k1_ready {
                lp.stage.tau.copy_from(&lp.p.tau);
                self.rhs(
                    controller,
                    &mut lp.stage,
                    false,
                    setup.limit,
                    t,
                    &lp.x,
                    &mut lp.rk.k1,
                )?;
            }
            let mon_row = match monitor.as_deref_mut() {
                Some(mon) => {
                    let qddot = if k1_ready {
                        &lp.stage.qddot
                    } else {
                        self.acceleration(&mut lp.p, t)?;
                        &lp.p.qddot
                    };
                    let state = controller.satrise().map_or(&zero_state, |c| c.state());
                    let truth = Truth {
                        plant: self.plant,
                        trajectory: self.trajectory,
                        disturbance: self.disturbance,
                        reference: Some(&lp.p.reference),
                    };
                    Some(mon.observe(&truth, t, &lp.p.q, &lp.p.qdot, qddot, state))
                }
                None => None,
            };
            let p = &mut lp.p;
            p.e1.copy_from(&p.reference.q);
            p.e1 -= &p.q;
            metrics.observe(t, &p.e1, &p.commanded, &p.tau);
            if k % decimation == 0 {
                let (e2, state) = match controller.satrise() {
                    Some(c) => (&c.signals().e2, c.state()),
                    None => (&zero, &zero_state),
                };
                let row = LogRow {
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
                };
                sink.sample(&row, mon_row.as_ref())
                    .map_err(|e| output_error(&e))?;
            }
            if k == samples {
                break;
            }
            if k % progress_every == 0 {
                #[allow(clippy::cast_precision_loss)]
                (control.progress)(k as f64 / samples as f64);
            }
            self.advance(external.as_deref_mut(), controller, lp, setup, t, k1_ready)?;
        }
        Ok(())
    }
}
