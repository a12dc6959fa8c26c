//! The closed loop itself, generic over the dimension `D`: `Const<N>` for n = 1..=7 (every
//! vector on the stack, loops unrolled), `Dyn` otherwise. [`crate::simulate`] holds the
//! public API (options, errors, budget, sinks) and calls [`run`].
//!
//! One state (`LoopState`) and small methods of `Engine` (the run's borrowed pieces) over it:
//! - `control_sample`: measure, evaluate the model terms, update the controller, hold its
//!   torque;
//! - `observe`: the monitor, the metrics and the sink see the sample;
//! - `advance`: the plant (and, continuous, the controller state) to the next sample, by
//!   RK4 (`rk4_step` over `rhs`) or through an external engine.
//!
//! On the fixed-size path nothing per RK4 stage allocates, copies a state vector or calls
//! through `&dyn` (the plant and the disturbance are static types; `d(t)` is evaluated once
//! per distinct stage time).

use nalgebra::allocator::Allocator;
use nalgebra::{DVector, DefaultAllocator, Dim, Dyn, OMatrix, OVector, U1};
use satrise_core::{Gains, Sample, State};

use crate::controllers::{AnyController, ControlInput, Needs};
use crate::dim_plant::DimPlant;
use crate::disturbance::{Disturbance, DisturbanceSample};
use crate::external::ExternalPlant;
use crate::forward_failure::NOT_FINITE;
use crate::log::LogRow;
use crate::measurement::Sensor;
use crate::metrics::{Metrics, MetricsAccumulator};
use crate::monitor::{LyapunovMonitor, Truth};
use crate::plant::Plant;
use crate::simulate::{ControlMode, Plan, RunControl, RunReport, SimError, SimOptions, Simulation};
use crate::sink::Sink;
use crate::trajectory::TrajectorySample;

type V<D> = OVector<f64, D>;
type Mx<D> = OMatrix<f64, D, D>;

fn zeros<D: Dim>(d: D) -> V<D>
where
    DefaultAllocator: Allocator<D>,
{
    V::<D>::zeros_generic(d, U1)
}

/// `dst = src`, element by element (the lengths agree by construction; a mismatch copies
/// the common part instead of panicking).
fn copy_into(dst: &mut [f64], src: &[f64]) {
    for (d, s) in dst.iter_mut().zip(src) {
        *d = *s;
    }
}

fn finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn clamp_torque<D: Dim>(tau: &mut V<D>, limit: Option<&DVector<f64>>)
where
    DefaultAllocator: Allocator<D>,
{
    if let Some(lim) = limit {
        for (t, l) in tau.iter_mut().zip(lim.iter()) {
            *t = t.clamp(-*l, *l);
        }
    }
}

fn output_error(e: &std::io::Error) -> SimError {
    SimError::Output(e.to_string())
}

/// The ODE state: the plant's `q`, `q'` and, in continuous mode, the controller's `w`, `s`.
struct X<D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    q: V<D>,
    qdot: V<D>,
    w: V<D>,
    s: V<D>,
}

impl<D: Dim> X<D>
where
    DefaultAllocator: Allocator<D>,
{
    fn zeros(d: D) -> Self {
        Self {
            q: zeros(d),
            qdot: zeros(d),
            w: zeros(d),
            s: zeros(d),
        }
    }

    /// `self = x + a k` (the controller state only when `full`).
    fn set_axpy(&mut self, x: &Self, a: f64, k: &Self, full: bool) {
        self.q.copy_from(&x.q);
        self.q.axpy(a, &k.q, 1.0);
        self.qdot.copy_from(&x.qdot);
        self.qdot.axpy(a, &k.qdot, 1.0);
        if full {
            self.w.copy_from(&x.w);
            self.w.axpy(a, &k.w, 1.0);
            self.s.copy_from(&x.s);
            self.s.axpy(a, &k.s, 1.0);
        }
    }

    /// `self += a k` (the controller state only when `full`).
    fn axpy(&mut self, a: f64, k: &Self, full: bool) {
        self.q.axpy(a, &k.q, 1.0);
        self.qdot.axpy(a, &k.qdot, 1.0);
        if full {
            self.w.axpy(a, &k.w, 1.0);
            self.s.axpy(a, &k.s, 1.0);
        }
    }
}

/// Buffers of one evaluation point (the sample, or the RK4 stages). Allocated once per run.
struct Point<D: Dim, Wp, Wm>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    plant_ws: Wp,
    model_ws: Wm,
    m: Mx<D>,
    m_dot: Mx<D>,
    q_meas: V<D>,
    qdot_meas: V<D>,
    commanded: V<D>,
    tau: V<D>,
    net: V<D>,
    bias: V<D>,
    gravity: V<D>,
    feedforward: V<D>,
    e1: V<D>,
    /// `d(d_t)`: the disturbance depends on time only, so RK4 stages 2 and 3 (both at
    /// `t + h/2`), and a step's last stage and the next step's first where their times are
    /// equal, evaluate it once.
    d: V<D>,
    d_t: f64,
    d_dyn: DVector<f64>,
    dist: DisturbanceSample,
    /// The trajectory at the point's time (runtime-sized, as [`crate::trajectory::Trajectory`]
    /// writes it), and its first three entries at `D`.
    reference: TrajectorySample,
    qd: V<D>,
    qd_dot: V<D>,
    qd_ddot: V<D>,
    state: State<f64, D>,
    deriv: State<f64, D>,
}

impl<D: Dim, Wp, Wm> Point<D, Wp, Wm>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    fn new(d: D, plant_ws: Wp, model_ws: Wm) -> Self {
        let n = d.value();
        let mx = || Mx::<D>::zeros_generic(d, d);
        Self {
            plant_ws,
            model_ws,
            m: mx(),
            m_dot: mx(),
            q_meas: zeros(d),
            qdot_meas: zeros(d),
            commanded: zeros(d),
            tau: zeros(d),
            net: zeros(d),
            bias: zeros(d),
            gravity: zeros(d),
            feedforward: zeros(d),
            e1: zeros(d),
            d: zeros(d),
            d_t: f64::NAN,
            d_dyn: DVector::zeros(n),
            dist: DisturbanceSample::new(n),
            reference: TrajectorySample::new(n),
            qd: zeros(d),
            qd_dot: zeros(d),
            qd_ddot: zeros(d),
            state: State {
                w: zeros(d),
                s: zeros(d),
            },
            deriv: State {
                w: zeros(d),
                s: zeros(d),
            },
        }
    }
}

/// Runtime-sized copies for the parts that take `DVector`s: the sensor, the monitor, an
/// external engine (once per sample, never per stage).
struct DynScratch {
    q: DVector<f64>,
    qdot: DVector<f64>,
    a: DVector<f64>,
    b: DVector<f64>,
    state: State<f64, Dyn>,
}

impl DynScratch {
    fn new(n: usize) -> Self {
        let v = || DVector::zeros(n);
        Self {
            q: v(),
            qdot: v(),
            a: v(),
            b: v(),
            state: State { w: v(), s: v() },
        }
    }
}

/// RK4 stage buffers.
struct Stages<D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    k1: X<D>,
    k2: X<D>,
    k3: X<D>,
    k4: X<D>,
    xs: X<D>,
}

/// The loop's state between samples.
struct LoopState<D: Dim, Wp, Wm>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    x: X<D>,
    /// The sample point: measurement, model terms, controller output.
    p: Point<D, Wp, Wm>,
    /// The RK4 stages' point.
    stage: Point<D, Wp, Wm>,
    rk: Stages<D>,
    held: V<D>,
    held_cmd: V<D>,
    out: V<D>,
    cmd: V<D>,
    /// `q''` at the sample for the monitor, when no RK4 stage provides it.
    qddot: V<D>,
    /// Zeros: the logged `e2`, `w`, `s` of a controller without them.
    zero: V<D>,
    scratch: DynScratch,
}

/// What stays fixed through one run.
struct Setup<'r> {
    plan: Plan,
    /// Plant step `dt / substeps`.
    h: f64,
    delay: bool,
    continuous: bool,
    limit: Option<&'r DVector<f64>>,
    decimation: usize,
}

/// The pieces of a run, borrowed for its length.
struct Engine<'s, 'r, D: Dim, P, Mo, Di: ?Sized>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    sim: &'s Simulation<'r, P, Mo, Di>,
    controller: &'s mut AnyController<D>,
    sensor: Option<&'s mut Sensor>,
    external: Option<&'s mut (dyn ExternalPlant + 'r)>,
}

/// The Dyn copy of the controller's gains, for the monitor (which works on `DVector`s).
fn dyn_gains<D: Dim>(g: &Gains<f64, D>) -> Result<Gains<f64, Dyn>, SimError>
where
    DefaultAllocator: Allocator<D>,
{
    Gains::<f64, Dyn>::new(
        g.alpha1(),
        g.alpha2(),
        g.alpha3_min(),
        DVector::from_iterator(g.gamma1().len(), g.gamma1().iter().copied()),
        g.gamma2_min(),
        g.beta(),
    )
    .and_then(|d| {
        d.with_gamma2(DVector::from_iterator(
            g.gamma2().len(),
            g.gamma2().iter().copied(),
        ))
    })
    .and_then(|d| {
        d.with_alpha3(DVector::from_iterator(
            g.alpha3().len(),
            g.alpha3().iter().copied(),
        ))
    })
    .map_err(|e| SimError::Invalid(format!("controller gains: {e}")))
}

/// Runs the loop; see [`Simulation::run_dim`].
#[allow(clippy::too_many_arguments, clippy::too_many_lines)]
pub(crate) fn run<'r, D, P, Mo, Di>(
    sim: &Simulation<'r, P, Mo, Di>,
    d: D,
    external: Option<&mut (dyn ExternalPlant + 'r)>,
    controller: &mut AnyController<D>,
    sensor: Option<&mut Sensor>,
    options: &SimOptions,
    plan: Plan,
    monitor_on: bool,
    sink: &mut dyn Sink,
    control: &mut RunControl<'_>,
) -> Result<RunReport, SimError>
where
    D: Dim,
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
    P: DimPlant<D> + Plant,
    Mo: DimPlant<D>,
    Di: Disturbance + ?Sized,
{
    let n = d.value();
    let continuous = matches!(options.mode, ControlMode::Continuous { .. });
    #[allow(clippy::cast_precision_loss)]
    let setup = Setup {
        plan,
        h: plan.dt / plan.substeps as f64,
        delay: matches!(options.mode, ControlMode::Sampled { delay: true, .. }),
        continuous,
        limit: options.actuator_limit.as_ref(),
        decimation: options.decimation.max(1),
    };
    let mut engine = Engine {
        sim,
        controller,
        sensor,
        external,
    };
    engine.controller.reset();
    if let Some(s) = engine.sensor.as_deref_mut() {
        s.reset();
    }
    if let Some(ext) = engine.external.as_deref_mut() {
        ext.reset(&options.q0, &options.qdot0)
            .map_err(|e| SimError::Invalid(format!("external plant: {e}")))?;
    }
    let limits = match engine.controller.bound() {
        Some(b) => DVector::from_iterator(n, b.iter().copied()),
        None => options
            .actuator_limit
            .clone()
            .unwrap_or_else(|| DVector::from_element(n, f64::INFINITY)),
    };
    let mut metrics = Metrics::new(limits, options.metrics.clone(), options.duration);
    let mut monitor = match (monitor_on, engine.controller.satrise()) {
        (true, Some(c)) => Some(LyapunovMonitor::new(sim.plant, &dyn_gains(c.gains())?)),
        _ => None,
    };
    let point = || Point::new(d, sim.plant.dim_workspace(), sim.model.dim_workspace());
    let mut lp = LoopState {
        x: X::zeros(d),
        p: point(),
        stage: point(),
        rk: Stages {
            k1: X::zeros(d),
            k2: X::zeros(d),
            k3: X::zeros(d),
            k4: X::zeros(d),
            xs: X::zeros(d),
        },
        held: zeros(d),
        held_cmd: zeros(d),
        out: zeros(d),
        cmd: zeros(d),
        qddot: zeros(d),
        zero: zeros(d),
        scratch: DynScratch::new(n),
    };
    copy_into(lp.x.q.as_mut_slice(), options.q0.as_slice());
    copy_into(lp.x.qdot.as_mut_slice(), options.qdot0.as_slice());
    sink.begin(n, monitor.is_some(), plan.logged)
        .map_err(|e| output_error(&e))?;
    let looped = engine.sample_loop(
        &mut lp,
        &setup,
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

/// Writes the trajectory at `t` into `p` (and its first three entries at `D`).
fn reference_at<D: Dim, Wp, Wm>(
    traj: &dyn crate::trajectory::Trajectory,
    p: &mut Point<D, Wp, Wm>,
    t: f64,
) where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    traj.eval(t, &mut p.reference);
    copy_into(p.qd.as_mut_slice(), p.reference.q.as_slice());
    copy_into(p.qd_dot.as_mut_slice(), p.reference.qd.as_slice());
    copy_into(p.qd_ddot.as_mut_slice(), p.reference.qdd.as_slice());
}

/// The loop's functions, over the run's borrowed pieces (`self`) and its state (`lp`).
impl<'r, D, P, Mo, Di> Engine<'_, 'r, D, P, Mo, Di>
where
    D: Dim,
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
    P: DimPlant<D> + Plant,
    Mo: DimPlant<D>,
    Di: Disturbance + ?Sized,
{
    /// The samples `k = 0..=samples`: control, observe, advance.
    fn sample_loop(
        &mut self,
        lp: &mut LoopState<D, P::DimWorkspace, Mo::DimWorkspace>,
        setup: &Setup<'_>,
        metrics: &mut MetricsAccumulator,
        mut monitor: Option<&mut LyapunovMonitor<<P as Plant>::Workspace>>,
        sink: &mut dyn Sink,
        control: &mut RunControl<'_>,
    ) -> Result<(), SimError> {
        let samples = setup.plan.samples;
        let progress_every = (samples / 100).max(1);
        // Our RK4 in sampled mode: the first stage of the step after a sample is the plant's
        // acceleration under the torque just computed, which is also what the monitor needs.
        let shared_k1 = self.external.is_none() && !setup.continuous;
        for k in 0..=samples {
            #[allow(clippy::cast_precision_loss)]
            let t = k as f64 * setup.plan.dt;
            if control.cancelled() {
                return Err(SimError::Cancelled { t });
            }
            if !finite(lp.x.q.as_slice()) {
                return Err(SimError::Diverged {
                    t,
                    signal: "q",
                    problem: NOT_FINITE,
                });
            }
            if !finite(lp.x.qdot.as_slice()) {
                return Err(SimError::Diverged {
                    t,
                    signal: "q'",
                    problem: NOT_FINITE,
                });
            }
            self.control_sample(lp, setup, t)?;
            let k1_ready = shared_k1 && (k < samples || monitor.is_some());
            if k1_ready {
                lp.stage.tau.copy_from(&lp.p.tau);
                let (x, k1) = (&lp.x, &mut lp.rk.k1);
                self.rhs(&mut lp.stage, setup, t, x, k1)?;
            }
            self.observe(
                lp,
                setup,
                t,
                k,
                k1_ready,
                metrics,
                monitor.as_deref_mut(),
                sink,
            )?;
            if k == samples {
                break;
            }
            if k % progress_every == 0 {
                #[allow(clippy::cast_precision_loss)]
                (control.progress)(k as f64 / samples as f64);
            }
            self.advance(lp, setup, t, k1_ready)?;
        }
        Ok(())
    }

    /// Measures the state `(q, qdot)` at `t` into `p.q_meas`, `p.qdot_meas` (through the
    /// sensor, if any) and writes the reference and the model terms the controller needs.
    #[allow(clippy::too_many_arguments)]
    fn model_terms(
        sim: &Simulation<'r, P, Mo, Di>,
        p: &mut Point<D, P::DimWorkspace, Mo::DimWorkspace>,
        scratch: &mut DynScratch,
        q: &V<D>,
        qdot: &V<D>,
        t: f64,
        sensor: Option<&mut Sensor>,
        needs: Needs,
    ) {
        reference_at(sim.trajectory, p, t);
        if let Some(s) = sensor {
            copy_into(scratch.q.as_mut_slice(), q.as_slice());
            copy_into(scratch.qdot.as_mut_slice(), qdot.as_slice());
            s.measure(t, &scratch.q, &scratch.qdot, &mut scratch.a, &mut scratch.b);
            copy_into(p.q_meas.as_mut_slice(), scratch.a.as_slice());
            copy_into(p.qdot_meas.as_mut_slice(), scratch.b.as_slice());
        } else {
            p.q_meas.copy_from(q);
            p.qdot_meas.copy_from(qdot);
        }
        let model = sim.model;
        if needs.inertia {
            model.dim_mass_matrix_and_dot(
                &mut p.model_ws,
                &p.q_meas,
                &p.qdot_meas,
                &mut p.m,
                &mut p.m_dot,
            );
        }
        if needs.bias {
            p.net.fill(0.0);
            model.dim_inverse_dynamics(
                &mut p.model_ws,
                &p.q_meas,
                &p.qdot_meas,
                &p.net,
                &mut p.bias,
            );
        }
        if needs.gravity {
            model.dim_gravity(&mut p.model_ws, &p.q_meas, &mut p.gravity);
        }
        if needs.feedforward {
            model.dim_inverse_dynamics(
                &mut p.model_ws,
                &p.qd,
                &p.qd_dot,
                &p.qd_ddot,
                &mut p.feedforward,
            );
        }
    }

    /// The plant's acceleration at `(q, qdot)` under `p.tau` and `d(t)`, into `qddot`.
    fn acceleration(
        sim: &Simulation<'r, P, Mo, Di>,
        p: &mut Point<D, P::DimWorkspace, Mo::DimWorkspace>,
        t: f64,
        q: &V<D>,
        qdot: &V<D>,
        qddot: &mut V<D>,
    ) -> Result<(), SimError> {
        // Bitwise time equality: the same time always gives the same d(t).
        #[allow(clippy::float_cmp)]
        if p.d_t != t {
            sim.disturbance.value(t, &mut p.dist, &mut p.d_dyn);
            copy_into(p.d.as_mut_slice(), p.d_dyn.as_slice());
            p.d_t = t;
        }
        p.net.zip_zip_apply(&p.tau, &p.d, |n, tau, d| *n = tau - d);
        if sim
            .plant
            .dim_forward_dynamics(&mut p.plant_ws, q, qdot, &p.net, qddot)
        {
            Ok(())
        } else {
            let why =
                crate::forward_failure::diagnose(sim.plant, &mut p.plant_ws, q, qdot, &p.tau, &p.d);
            Err(SimError::Diverged {
                t,
                signal: why.signal(),
                problem: why.problem(),
            })
        }
    }

    /// The ODE's right-hand side at a stage `(t, x)` into `dx`. Sampled: the held torque in
    /// `p.tau`. Continuous: the controller is evaluated here and `dx` holds `(w', s')` too.
    fn rhs(
        &mut self,
        p: &mut Point<D, P::DimWorkspace, Mo::DimWorkspace>,
        setup: &Setup<'_>,
        t: f64,
        x: &X<D>,
        dx: &mut X<D>,
    ) -> Result<(), SimError> {
        if !finite(x.q.as_slice()) {
            return Err(SimError::Diverged {
                t,
                signal: "q",
                problem: NOT_FINITE,
            });
        }
        if !finite(x.qdot.as_slice()) {
            return Err(SimError::Diverged {
                t,
                signal: "q'",
                problem: NOT_FINITE,
            });
        }
        if setup.continuous && self.controller.integrates_continuously() {
            Self::model_terms_no_sensor(self.sim, p, &x.q, &x.qdot, t);
            p.state.w.copy_from(&x.w);
            p.state.s.copy_from(&x.s);
            let sample = Sample {
                q: &p.q_meas,
                q_dot: &p.qdot_meas,
                qd: &p.qd,
                qd_dot: &p.qd_dot,
                m: &p.m,
                m_dot: &p.m_dot,
            };
            if let Some(u) = self
                .controller
                .continuous_derivative(&p.state, &sample, &mut p.deriv)
            {
                let u = u.map_err(|source| SimError::Controller { t, source })?;
                p.tau.copy_from(u);
            }
            clamp_torque(&mut p.tau, setup.limit);
            dx.w.copy_from(&p.deriv.w);
            dx.s.copy_from(&p.deriv.s);
        }
        Self::acceleration(self.sim, p, t, &x.q, &x.qdot, &mut dx.qdot)?;
        dx.q.copy_from(&x.qdot);
        Ok(())
    }

    /// [`model_terms`] for continuous mode's stages: the true state, `M` and `Mdot` only.
    fn model_terms_no_sensor(
        sim: &Simulation<'r, P, Mo, Di>,
        p: &mut Point<D, P::DimWorkspace, Mo::DimWorkspace>,
        q: &V<D>,
        qdot: &V<D>,
        t: f64,
    ) {
        reference_at(sim.trajectory, p, t);
        p.q_meas.copy_from(q);
        p.qdot_meas.copy_from(qdot);
        sim.model.dim_mass_matrix_and_dot(
            &mut p.model_ws,
            &p.q_meas,
            &p.qdot_meas,
            &mut p.m,
            &mut p.m_dot,
        );
    }

    /// One classical RK4 step of size `h` from `(t0, x)` with `k1 = f(t0, x)` already in
    /// `lp.rk.k1`: stages at `t0 + h/2` (twice, sharing one `d(t)`) and `t0 + h`; the same
    /// arithmetic as [`crate::integrator::Rk4`], so results are bit-identical to it.
    fn rk4_step(
        &mut self,
        lp: &mut LoopState<D, P::DimWorkspace, Mo::DimWorkspace>,
        setup: &Setup<'_>,
        t0: f64,
    ) -> Result<(), SimError> {
        let h = setup.h;
        let half = 0.5 * h;
        let full = setup.continuous;
        let rk = &mut lp.rk;
        let stage = &mut lp.stage;
        rk.xs.set_axpy(&lp.x, half, &rk.k1, full);
        self.rhs(stage, setup, t0 + half, &rk.xs, &mut rk.k2)?;
        rk.xs.set_axpy(&lp.x, half, &rk.k2, full);
        self.rhs(stage, setup, t0 + half, &rk.xs, &mut rk.k3)?;
        rk.xs.set_axpy(&lp.x, h, &rk.k3, full);
        self.rhs(stage, setup, t0 + h, &rk.xs, &mut rk.k4)?;
        // x += h/6 (k1 + 2 k2 + 2 k3 + k4), accumulated in k1.
        rk.k1.axpy(2.0, &rk.k2, full);
        rk.k1.axpy(2.0, &rk.k3, full);
        rk.k1.axpy(1.0, &rk.k4, full);
        lp.x.axpy(h / 6.0, &rk.k1, full);
        Ok(())
    }

    /// The controller at time `t`: measure, evaluate the model terms, update, and put the
    /// commanded and applied (held, clamped) torques into `lp.p`.
    fn control_sample(
        &mut self,
        lp: &mut LoopState<D, P::DimWorkspace, Mo::DimWorkspace>,
        setup: &Setup<'_>,
        t: f64,
    ) -> Result<(), SimError> {
        let p = &mut lp.p;
        if setup.continuous {
            Self::model_terms_no_sensor(self.sim, p, &lp.x.q, &lp.x.qdot, t);
            if self.controller.integrates_continuously() {
                let sample = Sample {
                    q: &p.q_meas,
                    q_dot: &p.qdot_meas,
                    qd: &p.qd,
                    qd_dot: &p.qd_dot,
                    m: &p.m,
                    m_dot: &p.m_dot,
                };
                p.state.w.copy_from(&lp.x.w);
                p.state.s.copy_from(&lp.x.s);
                self.controller
                    .set_continuous_state(&p.state)
                    .map_err(|source| SimError::Controller { t, source })?;
                if let Some(u) =
                    self.controller
                        .continuous_derivative(&p.state, &sample, &mut p.deriv)
                {
                    let u = u.map_err(|source| SimError::Controller { t, source })?;
                    p.commanded.copy_from(u);
                    p.tau.copy_from(u);
                }
            }
        } else {
            let needs = self.controller.needs();
            Self::model_terms(
                self.sim,
                p,
                &mut lp.scratch,
                &lp.x.q,
                &lp.x.qdot,
                t,
                self.sensor.as_deref_mut(),
                needs,
            );
            let input = ControlInput {
                q: &p.q_meas,
                q_dot: &p.qdot_meas,
                qd: &p.qd,
                qd_dot: &p.qd_dot,
                qd_ddot: &p.qd_ddot,
                m: &p.m,
                m_dot: &p.m_dot,
                bias: &p.bias,
                gravity: &p.gravity,
                feedforward: &p.feedforward,
            };
            self.controller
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

    /// The sample seen by the monitor (with `q''` from the step's first stage when
    /// `k1_ready`), the metrics and, every `decimation`-th sample, the sink.
    #[allow(clippy::too_many_arguments)]
    fn observe(
        &mut self,
        lp: &mut LoopState<D, P::DimWorkspace, Mo::DimWorkspace>,
        setup: &Setup<'_>,
        t: f64,
        k: usize,
        k1_ready: bool,
        metrics: &mut MetricsAccumulator,
        monitor: Option<&mut LyapunovMonitor<<P as Plant>::Workspace>>,
        sink: &mut dyn Sink,
    ) -> Result<(), SimError> {
        let sim = self.sim;
        let mon_row = match monitor {
            Some(mon) => {
                let qddot = if k1_ready {
                    &lp.rk.k1.qdot
                } else {
                    Self::acceleration(sim, &mut lp.p, t, &lp.x.q, &lp.x.qdot, &mut lp.qddot)?;
                    &lp.qddot
                };
                let s = &mut lp.scratch;
                copy_into(s.q.as_mut_slice(), lp.x.q.as_slice());
                copy_into(s.qdot.as_mut_slice(), lp.x.qdot.as_slice());
                copy_into(s.a.as_mut_slice(), qddot.as_slice());
                if let Some(c) = self.controller.satrise() {
                    copy_into(s.state.w.as_mut_slice(), c.state().w.as_slice());
                    copy_into(s.state.s.as_mut_slice(), c.state().s.as_slice());
                }
                let truth = Truth {
                    plant: sim.plant,
                    trajectory: sim.trajectory,
                    disturbance: sim.disturbance,
                    reference: Some(&lp.p.reference),
                };
                Some(mon.observe(&truth, t, &s.q, &s.qdot, &s.a, &s.state))
            }
            None => None,
        };
        let p = &mut lp.p;
        p.e1.copy_from(&p.qd);
        p.e1 -= &lp.x.q;
        metrics.observe(t, p.e1.as_slice(), p.commanded.as_slice(), p.tau.as_slice());
        if k % setup.decimation == 0 {
            let zero = lp.zero.as_slice();
            let (e2, w, s): (&[f64], &[f64], &[f64]) = match self.controller.logged_state() {
                Some((e2, w, s)) => (e2.as_slice(), w.as_slice(), s.as_slice()),
                None => (zero, zero, zero),
            };
            let row = LogRow {
                t,
                q: lp.x.q.as_slice(),
                qdot: lp.x.qdot.as_slice(),
                qd: p.reference.q.as_slice(),
                qd_dot: p.reference.qd.as_slice(),
                e1: p.e1.as_slice(),
                e2,
                u: p.tau.as_slice(),
                u_commanded: p.commanded.as_slice(),
                w,
                s,
            };
            sink.sample(&row, mon_row.as_ref())
                .map_err(|e| output_error(&e))?;
        }
        Ok(())
    }

    /// Advances from sample `t` to the next in `substeps` RK4 steps (or through the external
    /// engine). With `k1_ready`, the first step's `k1` is already in `lp.rk.k1`.
    fn advance(
        &mut self,
        lp: &mut LoopState<D, P::DimWorkspace, Mo::DimWorkspace>,
        setup: &Setup<'_>,
        t: f64,
        mut k1_ready: bool,
    ) -> Result<(), SimError> {
        let h = setup.h;
        lp.stage.tau.copy_from(&lp.p.tau);
        if let Some(engine) = self.external.as_deref_mut() {
            let s = &mut lp.scratch;
            for j in 0..setup.plan.substeps {
                #[allow(clippy::cast_precision_loss)]
                let tj = t + j as f64 * h;
                let st = &mut lp.stage;
                self.sim.disturbance.value(tj, &mut st.dist, &mut s.a);
                for ((o, tau), d) in s.b.iter_mut().zip(st.tau.iter()).zip(s.a.iter()) {
                    *o = tau - d;
                }
                engine.step(&s.b, h).map_err(|_| SimError::Diverged {
                    t: tj,
                    signal: "external plant state",
                    problem: NOT_FINITE,
                })?;
            }
            engine.state(&mut s.q, &mut s.qdot);
            copy_into(lp.x.q.as_mut_slice(), s.q.as_slice());
            copy_into(lp.x.qdot.as_mut_slice(), s.qdot.as_slice());
            return Ok(());
        }
        for j in 0..setup.plan.substeps {
            #[allow(clippy::cast_precision_loss)]
            let tj = t + j as f64 * h;
            if !k1_ready {
                let (x, k1) = (&lp.x, &mut lp.rk.k1);
                self.rhs(&mut lp.stage, setup, tj, x, k1)?;
            }
            k1_ready = false;
            self.rk4_step(lp, setup, tj)?;
        }
        if setup.continuous && self.controller.clamps_continuous_state() {
            lp.x.w.apply(|v| *v = v.clamp(-1.0, 1.0));
            lp.x.s.apply(|v| *v = v.clamp(-1.0, 1.0));
        }
        Ok(())
    }
}
