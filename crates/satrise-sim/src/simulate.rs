//! The closed loop: a plant, the controller's (possibly different) model, a desired
//! trajectory, a disturbance and a sensor, run in sampled or continuous mode.

use std::sync::atomic::{AtomicBool, Ordering};

use nalgebra::allocator::Allocator;
use nalgebra::{DVector, DefaultAllocator, Dim, Dyn};

use crate::controllers::AnyController;
use crate::dim_plant::DimPlant;
use crate::disturbance::Disturbance;
use crate::external::ExternalPlant;
use crate::log::Log;
use crate::measurement::Sensor;
use crate::metrics::{Metrics, MetricsOptions};
use crate::monitor::MonitorReport;
use crate::plant::Plant;
use crate::sink::{MemorySink, Sink};
use crate::trajectory::Trajectory;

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
    /// The plant state became non-finite, or `M(q)` stopped being positive definite.
    #[error("simulation diverged at t = {t:.6} s: {signal} {problem}")]
    Diverged {
        /// Time in s.
        t: f64,
        /// The signal: "q", "q'", or the term of the forward dynamics that failed
        /// ([`crate::forward_failure::ForwardFailure::signal`]: "M(q)", "d(t)", "q''", ...).
        signal: &'static str,
        /// What is wrong with it: "is not finite" or "is not positive definite"
        /// ([`crate::forward_failure::ForwardFailure::problem`]).
        problem: &'static str,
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

    pub(crate) fn cancelled(&self) -> bool {
        self.cancel.is_some_and(|c| c.load(Ordering::Relaxed))
    }
}

/// The closed loop of one plant, one controller model and one controller.
pub struct Simulation<'a, P, Mo, Di: ?Sized = dyn Disturbance> {
    /// The true plant.
    pub plant: &'a P,
    /// The controller's model (`M`, `Mdot`); pass the plant itself for no mismatch.
    pub model: &'a Mo,
    /// The desired trajectory.
    pub trajectory: &'a dyn Trajectory,
    /// The disturbance `d(t)` of (1) (a concrete type keeps its per-stage call static).
    pub disturbance: &'a Di,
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

impl<'a, P: Plant, Mo: Plant, Di: Disturbance + ?Sized> Simulation<'a, P, Mo, Di> {
    fn validate<D: Dim>(
        &self,
        controller: &AnyController<D>,
        sensor: Option<&Sensor>,
        options: &SimOptions,
    ) -> Result<(), SimError>
    where
        DefaultAllocator: Allocator<D> + Allocator<D, D>,
    {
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
        if matches!(options.mode, ControlMode::Continuous { .. })
            && !controller.integrates_continuously()
        {
            return Err(SimError::Invalid(format!(
                "continuous mode integrates the saturated RISE state (or the authors' law's); use the sampled mode for {}",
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

    /// The general run on runtime-sized vectors: see [`Simulation::run_dim`].
    ///
    /// # Errors
    /// As [`Simulation::run_dim`].
    pub fn run_into(
        &self,
        external: Option<&mut (dyn ExternalPlant + 'a)>,
        controller: &mut AnyController,
        sensor: Option<&mut Sensor>,
        options: &SimOptions,
        sink: &mut dyn Sink,
        control: &mut RunControl<'_>,
    ) -> Result<RunReport, SimError> {
        self.run_dim(
            Dyn(self.plant.dof()),
            external,
            controller,
            sensor,
            options,
            sink,
            control,
        )
    }

    /// The general run at dimension `d` (`Const<N>` for the fixed-size path, whose plant and
    /// model implement [`DimPlant`] there, or `Dyn`): the true plant is ours (RK4) or
    /// `external`; every logged sample goes to `sink`; `control` reports progress, cancels,
    /// and sets the [`Budget`] checked (against the sink's [`Sink::storage`]) before
    /// anything runs. The sink is finished also when the run fails, so a file keeps what was
    /// simulated.
    ///
    /// # Errors
    /// As [`Simulation::run`] and [`Simulation::run_external`], [`SimError::Cancelled`] when
    /// `control.cancel` is set, [`SimError::Output`] when the sink fails,
    /// [`SimError::Invalid`] when `d` is not the plant's number of joints.
    #[allow(clippy::too_many_arguments)]
    pub fn run_dim<D: Dim>(
        &self,
        d: D,
        external: Option<&mut (dyn ExternalPlant + 'a)>,
        controller: &mut AnyController<D>,
        sensor: Option<&mut Sensor>,
        options: &SimOptions,
        sink: &mut dyn Sink,
        control: &mut RunControl<'_>,
    ) -> Result<RunReport, SimError>
    where
        DefaultAllocator: Allocator<D> + Allocator<D, D>,
        P: DimPlant<D>,
        Mo: DimPlant<D>,
    {
        let n = self.plant.dof();
        check_len("the loop's dimension", d.value(), n)?;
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
        crate::engine::run(
            self, d, external, controller, sensor, options, plan, monitor_on, sink, control,
        )
    }
}
