//! `satrise.simulate(plant=..., reference=..., gains=...)`: the simulator's closed loop
//! around a model written in Python (the user's own robot), returning the same `SimResult`.
//!
//! The plant is three Python callables, `mass_matrix(q) -> (n, n)`,
//! `mass_matrix_dot(q, qdot) -> (n, n)` and `forward_dynamics(q, qdot, tau) -> (n,)`; it is
//! both the true plant (RK4-integrated through `forward_dynamics`) and the controller's model
//! (`M`, `Mdot` at the measured state). The reference is a callable `reference(t)` returning
//! rows `qd, qd_dot[, qd_ddot, ...]` (shape `(m, n)`, `m >= 2`) or a table `(t, qd[, qd_dot])`
//! interpolated linearly (the velocities by central differences when not given).
//!
//! The run happens on a worker thread with the GIL released (as every run: Ctrl-C stops it);
//! each callback attaches to the interpreter. The first exception a callback raises (or the
//! first wrong shape it returns) is kept, every later callback is skipped (NaN), the loop
//! stops at that sample (the controller or the integrator refuses the NaN), and the kept
//! exception is raised, with the callback's traceback. The Lyapunov monitor is off (it needs
//! the inverse dynamics along `qd` and their rates, which three callables do not give).

use std::sync::atomic::Ordering;
use std::sync::{Arc, Mutex, PoisonError};

use nalgebra::{DMatrix, DVector};
use numpy::{PyArray1, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use satrise_core::SatRise;
use satrise_sim::controllers::AnyController;
use satrise_sim::disturbance::JointDisturbance;
use satrise_sim::metrics::MetricsOptions;
use satrise_sim::plant::Plant;
use satrise_sim::scenario::ScenarioError;
use satrise_sim::simulate::{
    Budget, ControlMode, RunControl, SimOptions, SimResult as RustResult, Simulation, Storage,
};
use satrise_sim::sink::MemorySink;
use satrise_sim::trajectory::{Trajectory, TrajectorySample};

use crate::convert;
use crate::errors;
use crate::gains::Gains;
use crate::interrupt::{Progress, run_interruptible};
use crate::simulate::SimResult;

/// The first error a callback raised, shared by the plant and the reference.
type Failure = Arc<Mutex<Option<PyErr>>>;

fn failed(f: &Failure) -> bool {
    f.lock().unwrap_or_else(PoisonError::into_inner).is_some()
}

fn keep(f: &Failure, e: PyErr) {
    let mut slot = f.lock().unwrap_or_else(PoisonError::into_inner);
    if slot.is_none() {
        *slot = Some(e);
    }
}

/// `obj` as a float64 array of exactly `shape`, or a `ShapeError`/`InputError` naming `what`.
fn array_of_shape(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    what: &str,
    shape: &[usize],
) -> PyResult<Vec<f64>> {
    let arr: PyReadonlyArrayDyn<'_, f64> = convert::float_array(py, obj, what)?;
    if arr.shape() != shape {
        return Err(errors::shape(
            py,
            format!(
                "{what} must have shape {}, got {}",
                convert::shape_text(shape),
                convert::shape_text(arr.shape())
            ),
        ));
    }
    // Logical (row-major) order, whatever the strides.
    Ok(arr.as_array().iter().copied().collect())
}

/// A plant given as three Python callables.
pub struct PyPlant {
    n: usize,
    mass_matrix: Py<PyAny>,
    mass_matrix_dot: Py<PyAny>,
    forward_dynamics: Py<PyAny>,
    failure: Failure,
}

impl PyPlant {
    /// Calls `f(args...)` and expects an `(n, n)` matrix into `out` (NaN after a failure).
    fn matrix_call(
        &self,
        which: &str,
        f: &Py<PyAny>,
        args: &[&DVector<f64>],
        out: &mut DMatrix<f64>,
    ) {
        out.fill(f64::NAN);
        if failed(&self.failure) {
            return;
        }
        let n = self.n;
        let got = Python::attach(|py| -> PyResult<Vec<f64>> {
            let r = match args {
                [q] => f
                    .bind(py)
                    .call1((PyArray1::from_slice(py, q.as_slice()),))?,
                [q, v] => f.bind(py).call1((
                    PyArray1::from_slice(py, q.as_slice()),
                    PyArray1::from_slice(py, v.as_slice()),
                ))?,
                _ => return Ok(Vec::new()),
            };
            array_of_shape(py, &r, which, &[n, n])
        });
        match got {
            Ok(row_major) if row_major.len() == n * n => {
                out.copy_from(&DMatrix::from_row_slice(n, n, &row_major));
            }
            Ok(_) => {}
            Err(e) => keep(&self.failure, e),
        }
    }

    /// `forward_dynamics(q, qdot, tau)` into `out`; false after a failure.
    fn acceleration(
        &self,
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        tau: &DVector<f64>,
        out: &mut DVector<f64>,
    ) -> bool {
        out.fill(f64::NAN);
        if failed(&self.failure) {
            return false;
        }
        let n = self.n;
        let got = Python::attach(|py| -> PyResult<Vec<f64>> {
            let r = self.forward_dynamics.bind(py).call1((
                PyArray1::from_slice(py, q.as_slice()),
                PyArray1::from_slice(py, qdot.as_slice()),
                PyArray1::from_slice(py, tau.as_slice()),
            ))?;
            array_of_shape(py, &r, "plant.forward_dynamics(q, qdot, tau)", &[n])
        });
        match got {
            Ok(v) if v.len() == n => {
                out.copy_from_slice(&v);
                out.iter().all(|x| x.is_finite())
            }
            Ok(_) => false,
            Err(e) => {
                keep(&self.failure, e);
                false
            }
        }
    }

    /// The bias `h(q, qdot) = -M(q) forward_dynamics(q, qdot, 0)` (`Vm q' + G + F`).
    fn bias(&self, q: &DVector<f64>, qdot: &DVector<f64>, out: &mut DVector<f64>) {
        let mut m = DMatrix::zeros(self.n, self.n);
        self.matrix_call("plant.mass_matrix(q)", &self.mass_matrix, &[q], &mut m);
        let mut a = DVector::zeros(self.n);
        self.acceleration(q, qdot, &DVector::zeros(self.n), &mut a);
        out.copy_from(&(-(m * a)));
    }
}

impl Plant for PyPlant {
    type Workspace = ();

    fn dof(&self) -> usize {
        self.n
    }

    fn workspace(&self) {}

    fn mass_matrix(&self, (): &mut (), q: &DVector<f64>, out: &mut DMatrix<f64>) {
        self.matrix_call("plant.mass_matrix(q)", &self.mass_matrix, &[q], out);
    }

    fn mass_matrix_dot(
        &self,
        (): &mut (),
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        out: &mut DMatrix<f64>,
    ) {
        self.matrix_call(
            "plant.mass_matrix_dot(q, qdot)",
            &self.mass_matrix_dot,
            &[q, qdot],
            out,
        );
    }

    // The split of h(q, q') into Vm q' + F and G is only needed on the (cold) path that
    // explains a failed forward step: G(q) = h(q, 0), Vm q' + F = h(q, q') - h(q, 0).
    fn coriolis_product(
        &self,
        (): &mut (),
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        out: &mut DVector<f64>,
    ) {
        let mut g = DVector::zeros(self.n);
        self.bias(q, &DVector::zeros(self.n), &mut g);
        self.bias(q, qdot, out);
        *out -= g;
    }

    fn gravity(&self, (): &mut (), q: &DVector<f64>, out: &mut DVector<f64>) {
        self.bias(q, &DVector::zeros(self.n), out);
    }

    fn friction(&self, _qdot: &DVector<f64>, out: &mut DVector<f64>) {
        out.fill(0.0);
    }

    fn inverse_dynamics(
        &self,
        (): &mut (),
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        qddot: &DVector<f64>,
        out: &mut DVector<f64>,
    ) {
        let mut m = DMatrix::zeros(self.n, self.n);
        self.matrix_call("plant.mass_matrix(q)", &self.mass_matrix, &[q], &mut m);
        self.bias(q, qdot, out);
        *out += m * qddot;
    }

    fn forward_dynamics(
        &self,
        (): &mut (),
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        tau: &DVector<f64>,
        out: &mut DVector<f64>,
    ) -> bool {
        self.acceleration(q, qdot, tau, out)
    }

    fn energy(&self, (): &mut (), _q: &DVector<f64>, _qdot: &DVector<f64>) -> f64 {
        f64::NAN
    }
}

/// The desired trajectory: a callable or a table.
enum Reference {
    /// `reference(t)` returning rows `qd, qd_dot[, qd_ddot, qd''', qd'''']`.
    Callable { f: Py<PyAny>, failure: Failure },
    /// Samples `t` (increasing) with `qd` and `qd_dot` per sample (row-major, `n` a row),
    /// interpolated linearly, held beyond the ends.
    Table {
        t: Vec<f64>,
        qd: Vec<f64>,
        qd_dot: Vec<f64>,
    },
}

struct PyReference {
    n: usize,
    kind: Reference,
}

impl Trajectory for PyReference {
    fn dof(&self) -> usize {
        self.n
    }

    fn eval(&self, t: f64, out: &mut TrajectorySample) {
        let n = self.n;
        for v in [&mut out.qdd, &mut out.q3, &mut out.q4] {
            v.fill(0.0);
        }
        match &self.kind {
            Reference::Table { t: ts, qd, qd_dot } => {
                // The interval [t_i, t_i+1] holding t (the ends held).
                let i = ts
                    .partition_point(|&x| x <= t)
                    .clamp(1, ts.len().saturating_sub(1).max(1))
                    - 1;
                let (Some(&t0), Some(&t1)) = (ts.get(i), ts.get(i + 1)) else {
                    return;
                };
                let w = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
                let lerp = |v: &[f64], target: &mut DVector<f64>| {
                    let mut rows = v.chunks_exact(n).skip(i);
                    if let (Some(lo), Some(hi)) = (rows.next(), rows.next()) {
                        for ((x, a), b) in target.iter_mut().zip(lo).zip(hi) {
                            *x = (1.0 - w).mul_add(*a, w * b);
                        }
                    }
                };
                lerp(qd, &mut out.q);
                lerp(qd_dot, &mut out.qd);
            }
            Reference::Callable { f, failure } => {
                out.q.fill(f64::NAN);
                out.qd.fill(f64::NAN);
                if failed(failure) {
                    return;
                }
                let got = Python::attach(|py| -> PyResult<(usize, Vec<f64>)> {
                    let r = f.bind(py).call1((t,))?;
                    let arr: PyReadonlyArrayDyn<'_, f64> =
                        convert::float_array(py, &r, "reference(t)")?;
                    match arr.shape() {
                        [m, cols] if (2..=5).contains(m) && *cols == n => {
                            Ok((*m, arr.as_array().iter().copied().collect()))
                        }
                        other => Err(errors::shape(
                            py,
                            format!(
                                "reference(t) must return shape (m, {n}) with 2 <= m <= 5 \
                                 (rows qd, qd_dot, optionally qd_ddot, qd''', qd''''), got {}",
                                convert::shape_text(other)
                            ),
                        )),
                    }
                });
                match got {
                    Ok((m, rows)) => {
                        let targets = [
                            &mut out.q,
                            &mut out.qd,
                            &mut out.qdd,
                            &mut out.q3,
                            &mut out.q4,
                        ];
                        for (v, row) in targets.into_iter().zip(rows.chunks_exact(n)).take(m) {
                            v.copy_from_slice(row);
                        }
                    }
                    Err(e) => keep(failure, e),
                }
            }
        }
    }
}

/// A callable argument, or an `InputError` naming it.
fn callable(py: Python<'_>, obj: &Bound<'_, PyAny>, name: &str, what: &str) -> PyResult<Py<PyAny>> {
    if obj.is_callable() {
        Ok(obj.clone().unbind())
    } else {
        Err(errors::input(
            py,
            format!(
                "{name} must be a callable {what}, got {}",
                convert::type_name(obj)
            ),
        ))
    }
}

/// A table `(t, qd[, qd_dot])` as the interpolated reference.
fn table(
    py: Python<'_>,
    items: &[Bound<'_, PyAny>],
    n: usize,
    duration: f64,
) -> PyResult<Reference> {
    let [t_obj, qd_obj, rest @ ..] = items else {
        return Err(errors::input(
            py,
            "reference must be (t, qd) or (t, qd, qd_dot)",
        ));
    };
    let t_arr: PyReadonlyArrayDyn<'_, f64> = convert::float_array(py, t_obj, "reference t")?;
    let k = match t_arr.shape() {
        [k] if *k >= 2 => *k,
        other => {
            return Err(errors::shape(
                py,
                format!(
                    "reference t must have shape (k,) with k >= 2, got {}",
                    convert::shape_text(other)
                ),
            ));
        }
    };
    let t: Vec<f64> = t_arr.as_array().iter().copied().collect();
    if !t.iter().all(|x| x.is_finite()) || t.windows(2).any(|w| matches!(w, [a, b] if b <= a)) {
        return Err(errors::input(
            py,
            "reference t must be finite and strictly increasing",
        ));
    }
    let qd = array_of_shape(py, qd_obj, "reference qd", &[k, n])?;
    let qd_dot = if let Some(v) = rest.first() {
        array_of_shape(py, v, "reference qd_dot", &[k, n])?
    } else {
        // Central differences inside, one-sided at the ends (numpy.gradient's first order).
        let rows: Vec<&[f64]> = qd.chunks_exact(n).collect();
        let mut d = Vec::with_capacity(k * n);
        for i in 0..k {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(k - 1));
            if let (Some(ra), Some(rb), Some(ta), Some(tb)) =
                (rows.get(a), rows.get(b), t.get(a), t.get(b))
            {
                d.extend(ra.iter().zip(rb.iter()).map(|(x, y)| (y - x) / (tb - ta)));
            }
        }
        d
    };
    if !qd.iter().chain(&qd_dot).all(|x| x.is_finite()) {
        return Err(convert::non_finite(py, "reference qd/qd_dot"));
    }
    let (first, last) = (
        t.first().copied().unwrap_or(0.0),
        t.last().copied().unwrap_or(0.0),
    );
    if first > 0.0 || last < duration {
        return Err(errors::input(
            py,
            format!(
                "reference t covers [{first}, {last}] s; it must cover the run, [0, {duration}] s"
            ),
        ));
    }
    Ok(Reference::Table { t, qd, qd_dot })
}

/// The closed loop around a plant given as Python callables (see `satrise.simulate`).
///
/// `satrise.simulate(plant=..., reference=..., gains=...)` wraps this function.
///
/// Parameters
/// ----------
/// mass_matrix, mass_matrix_dot, forward_dynamics : callable
///     ``M(q) -> (n, n)``, ``Mdot(q, qdot) -> (n, n)`` and
///     ``forward_dynamics(q, qdot, tau) -> qddot (n,)``.
/// reference : callable or tuple
///     ``reference(t) -> (m, n)`` rows ``qd, qd_dot[, qd_ddot, ...]`` (``2 <= m <= 5``),
///     or a table ``(t, qd)`` / ``(t, qd, qd_dot)`` with ``t`` of shape (k,) covering the run.
/// gains : Gains
///     The controller's gains; ``gains.dof`` is the number of joints.
/// duration, period : float
///     Simulated time and control period (s).
/// substeps : int
///     RK4 steps of the plant per control period.
/// q0, qdot0 : array_like, optional
///     Initial state (zeros by default).
/// law : str
///     ``"derived"`` or ``"as_printed"``.
/// decimation : int
///     Log every n-th sample.
/// progress : None, True, callable or tqdm bar, optional
///     As for ``simulate``.
///
/// Returns
/// -------
/// SimResult
///     Without a monitor report (``monitor`` is None).
///
/// Raises
/// ------
/// InputError, ShapeError
///     Bad arguments, or a callback returning a wrong shape (raised when it happens).
/// SimulationError
///     A run that fails.
/// Exception
///     Whatever a callback raised, with its traceback.
/// KeyboardInterrupt
///     On Ctrl-C.
///
/// Examples
/// --------
/// >>> arm = satrise.TwoLinkArm()
/// >>> g = satrise.Gains(6.0, 1.0, 40.0, [30.0, 8.0], 40.0, 26.0)
/// >>> r = satrise._satrise.simulate_model(arm.mass_matrix, arm.mass_matrix_dot,
/// ...     arm.forward_dynamics, lambda t: np.zeros((2, 2)), g, duration=0.1)
/// >>> r.u.shape
/// (101, 2)
#[pyfunction]
#[allow(
    clippy::missing_errors_doc, // numpydoc: the Raises section
    clippy::too_many_arguments,
    clippy::too_many_lines
)]
#[pyo3(signature = (mass_matrix, mass_matrix_dot, forward_dynamics, reference, gains, *, duration=20.0, period=0.001, substeps=1, q0=None, qdot0=None, law="derived", decimation=1, progress=None))]
pub fn simulate_model(
    py: Python<'_>,
    mass_matrix: &Bound<'_, PyAny>,
    mass_matrix_dot: &Bound<'_, PyAny>,
    forward_dynamics: &Bound<'_, PyAny>,
    reference: &Bound<'_, PyAny>,
    gains: PyRef<'_, Gains>,
    duration: f64,
    period: f64,
    substeps: usize,
    q0: Option<&Bound<'_, PyAny>>,
    qdot0: Option<&Bound<'_, PyAny>>,
    law: &str,
    decimation: usize,
    progress: Option<&Bound<'_, PyAny>>,
) -> PyResult<SimResult> {
    let n = gains.inner.dof();
    let failure: Failure = Arc::default();
    let plant = PyPlant {
        n,
        mass_matrix: callable(py, mass_matrix, "plant.mass_matrix", "M(q) -> (n, n)")?,
        mass_matrix_dot: callable(
            py,
            mass_matrix_dot,
            "plant.mass_matrix_dot",
            "Mdot(q, qdot) -> (n, n)",
        )?,
        forward_dynamics: callable(
            py,
            forward_dynamics,
            "plant.forward_dynamics",
            "forward_dynamics(q, qdot, tau) -> qddot",
        )?,
        failure: failure.clone(),
    };
    let duration = convert::finite_scalar(py, duration, "simulation.duration")?;
    let items = if reference.is_callable() || reference.hasattr("dtype")? {
        None
    } else {
        reference
            .extract::<Vec<Bound<'_, PyAny>>>()
            .ok()
            .filter(|items| (2..=3).contains(&items.len()))
    };
    let kind = if reference.is_callable() {
        Reference::Callable {
            f: reference.clone().unbind(),
            failure: failure.clone(),
        }
    } else if let Some(items) = items {
        table(py, &items, n, duration)?
    } else {
        return Err(errors::input(
            py,
            format!(
                "reference must be a callable reference(t) -> (m, n) or a tuple (t, qd) or \
                 (t, qd, qd_dot), got {}",
                convert::type_name(reference)
            ),
        ));
    };
    let trajectory = PyReference { n, kind };
    let q0 = match q0 {
        Some(v) => convert::vector(py, v, "simulation.q0", n, true)?,
        None => DVector::zeros(n),
    };
    let qdot0 = match qdot0 {
        Some(v) => convert::vector(py, v, "simulation.qdot0", n, true)?,
        None => DVector::zeros(n),
    };
    let law = crate::controller::parse_law(py, law)?;
    let mut controller = AnyController::SatRise(SatRise::new(gains.inner.clone(), law));
    let options = SimOptions {
        duration,
        mode: ControlMode::Sampled {
            period,
            substeps,
            delay: false,
        },
        q0,
        qdot0,
        actuator_limit: None,
        decimation,
        metrics: MetricsOptions::default(),
        monitor: false,
    };
    let disturbance = JointDisturbance::new(vec![Vec::new(); n]);
    let progress = Progress::from_arg(progress, "simulate")?;
    let total = Budget::default()
        .plan(&options, n, Storage::None)
        .map_or(0, |p| p.samples as u64);
    let outcome = run_interruptible(py, &progress, total, |shared| {
        #[allow(clippy::cast_precision_loss)]
        let samples = total as f64;
        let mut report = |f: f64| {
            #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
            shared.done.store((f * samples) as u64, Ordering::Relaxed);
        };
        let sim: Simulation<'_, PyPlant, PyPlant, JointDisturbance> = Simulation {
            plant: &plant,
            model: &plant,
            trajectory: &trajectory,
            disturbance: &disturbance,
        };
        let mut sink = MemorySink::default();
        let mut control = RunControl {
            cancel: Some(&shared.cancel),
            ..RunControl::new(&mut report)
        };
        let r = sim.run_into(
            None,
            &mut controller,
            None,
            &options,
            &mut sink,
            &mut control,
        );
        shared.done.store(total, Ordering::Relaxed);
        r.map(|report| RustResult::from_parts(report, sink))
    })?;
    // A callback's own exception explains the failure better than what followed from it.
    if let Some(e) = failure
        .lock()
        .unwrap_or_else(PoisonError::into_inner)
        .take()
    {
        return Err(e);
    }
    let inner = outcome.map_err(|e| errors::sim(py, &e))?;
    if let Some(metric) = inner.metrics.first_non_finite() {
        return Err(errors::scenario(py, &ScenarioError::Overflow { metric }));
    }
    Ok(SimResult::new(inner, duration))
}
