//! `simulate`, `sweep` and the CLI entry point. Every run happens with the GIL released.

use std::sync::atomic::{AtomicBool, Ordering};

use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rayon::prelude::*;
use satrise_sim::log::SIGNALS;
use satrise_sim::metrics::Metrics;
use satrise_sim::monitor::MonitorReport;
use satrise_sim::scenario::{Built, ScenarioError};
use satrise_sim::simulate::{Budget, RunControl, RunReport, SimResult as RustResult, Storage};
use satrise_sim::sink::{MemorySink, NullSink};

use crate::convert;
use crate::errors;
use crate::gains::ConditionReport;
use crate::interrupt::{Progress, Shared, run_interruptible};
use crate::scenario::{self, Source};

/// The outcome of `simulate`: every logged signal as an array of shape (samples, n), the
/// sample times `t` (samples,), the `metrics` and the Lyapunov `monitor` report.
#[pyclass(module = "satrise._satrise", name = "SimResult", frozen)]
#[derive(Debug, Clone)]
pub struct SimResult {
    inner: RustResult,
    duration: f64,
}

impl SimResult {
    /// Wraps a finished run of `duration` seconds.
    pub fn new(inner: RustResult, duration: f64) -> Self {
        Self { inner, duration }
    }
}

fn metrics_dict<'py>(py: Python<'py>, m: &Metrics) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("window_start", m.window_start)?;
    d.set_item("rms_e1", m.rms_e1)?;
    d.set_item("max_e1", m.max_e1)?;
    d.set_item("max_e1_overall", m.max_e1_overall)?;
    d.set_item("saturation_share", m.saturation_share)?;
    d.set_item("saturation_threshold", m.saturation_threshold)?;
    d.set_item("last_saturated", m.last_saturated)?;
    d.set_item("control_energy", m.control_energy)?;
    d.set_item("bound_violations", m.bound_violations)?;
    d.set_item("samples", m.samples)?;
    d.set_item("smoothness_cutoff", m.smoothness_cutoff)?;
    for (name, v) in per_joint_metrics(m) {
        d.set_item(name, convert::slice_array(py, v))?;
    }
    Ok(d)
}

/// The per-joint metrics' names, in the order of [`per_joint_metrics`].
const PER_JOINT_METRICS: [&str; 8] = [
    "rms_e1_joint",
    "max_e1_joint",
    "max_u",
    "max_u_commanded",
    "limit",
    "torque_variation",
    "torque_rate_rms",
    "torque_high_share",
];

fn per_joint_metrics(m: &Metrics) -> [(&'static str, &[f64]); 8] {
    let values: [&[f64]; 8] = [
        &m.rms_e1_joint,
        &m.max_e1_joint,
        &m.max_u,
        &m.max_u_commanded,
        &m.limit,
        &m.torque_variation,
        &m.torque_rate_rms,
        &m.torque_high_share,
    ];
    let mut out = [("", &[][..]); 8];
    for ((o, name), v) in out.iter_mut().zip(PER_JOINT_METRICS).zip(values) {
        *o = (name, v);
    }
    out
}

fn monitor_dict<'py>(py: Python<'py>, r: &MonitorReport) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("t", convert::slice_array(py, &r.t))?;
    d.set_item("v_l", convert::slice_array(py, &r.v_l))?;
    d.set_item("p", convert::slice_array(py, &r.p))?;
    d.set_item("nd_norm", convert::slice_array(py, &r.nd_norm))?;
    d.set_item("nd_dot_norm", convert::slice_array(py, &r.nd_dot_norm))?;
    d.set_item("tolerance", r.tolerance)?;
    d.set_item("p_min", r.p_min.0)?;
    d.set_item("p_min_t", r.p_min.1)?;
    d.set_item("p_nonnegative", r.p_nonnegative)?;
    d.set_item("v_increase_max", r.v_increase_max.0)?;
    d.set_item("v_increase_max_t", r.v_increase_max.1)?;
    d.set_item("v_increases", r.v_increases)?;
    d.set_item("first_v_increase", r.first_v_increase)?;
    d.set_item("v_non_increasing", r.v_non_increasing)?;
    d.set_item("v_increases_clamped", r.v_increases_clamped)?;
    d.set_item("clamped_samples", r.clamped_samples)?;
    d.set_item("m_upper", r.m_upper)?;
    d.set_item("origin_rate", r.origin_rate)?;
    d.set_item("m_lower", r.measured_bounds.m_lower)?;
    d.set_item("zeta_nd1", r.measured_bounds.zeta_nd1)?;
    d.set_item("zeta_nd2", r.measured_bounds.zeta_nd2)?;
    d.set_item("zeta", r.zeta)?;
    d.set_item(
        "conditions",
        r.conditions.map(|inner| ConditionReport { inner }),
    )?;
    d.set_item("consistent", r.consistent())?;
    // The certificate's series (empty without one) and verdict (None without one), as in
    // metrics.json and monitor.csv.
    d.set_item("v_c", convert::slice_array(py, &r.v_c))?;
    d.set_item("p_kappa", convert::slice_array(py, &r.p_kappa))?;
    d.set_item(
        "certificate",
        r.certificate
            .as_ref()
            .map(|c| certificate_dict(py, c))
            .transpose()?,
    )?;
    Ok(d)
}

/// The certificate's verdict: the keys of `metrics.json`'s `monitor.certificate`.
fn certificate_dict<'py>(
    py: Python<'py>,
    c: &satrise_sim::monitor::CertificateVerdict,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let joints = PyList::empty(py);
    for j in &c.joints {
        match j {
            Some(j) => {
                let jd = PyDict::new(py);
                let x: Vec<Vec<f64>> =
                    j.x.row_iter()
                        .map(|r| r.iter().copied().collect())
                        .collect();
                jd.set_item("x", x)?;
                jd.set_item("inertia", j.inertia)?;
                jd.set_item("scale", j.scale)?;
                jd.set_item("level", j.level)?;
                joints.append(jd)?;
            }
            None => joints.append(py.None())?,
        }
    }
    d.set_item("formed", c.all_joints())?;
    d.set_item("joints", joints)?;
    d.set_item("exact", c.exact)?;
    d.set_item("p_kappa_nonnegative", c.p_kappa_nonnegative)?;
    d.set_item("p_kappa_min", c.p_kappa_min.0)?;
    d.set_item("p_kappa_min_t", c.p_kappa_min.1)?;
    d.set_item("v_increase_max", c.v_increase_max.0)?;
    d.set_item("v_increase_max_t", c.v_increase_max.1)?;
    d.set_item("v_increases", c.v_increases)?;
    d.set_item("v_increases_clamped", c.v_increases_clamped)?;
    d.set_item("first_v_increase", c.first_v_increase)?;
    d.set_item("v_non_increasing", c.v_non_increasing)?;
    d.set_item("level", c.level)?;
    d.set_item("inside_from", c.inside_from)?;
    Ok(d)
}

impl SimResult {
    fn signal<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let log = &self.inner.log;
        convert::flat_to_array2(py, log.signal(name).unwrap_or(&[]), log.dof)
    }
}

#[pymethods]
impl SimResult {
    /// Sample times (s), shape (samples,).
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        convert::slice_array(py, &self.inner.log.t)
    }
    /// Number of joints.
    #[getter]
    fn dof(&self) -> usize {
        self.inner.log.dof
    }
    /// True positions q (rad), shape (samples, n).
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.signal(py, "q")
    }
    /// True velocities (rad/s), shape (samples, n).
    #[getter]
    fn qdot<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.signal(py, "qdot")
    }
    /// Desired positions, shape (samples, n).
    #[getter]
    fn qd<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.signal(py, "qd")
    }
    /// Desired velocities, shape (samples, n).
    #[getter]
    fn qd_dot<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.signal(py, "qd_dot")
    }
    /// Tracking error e1 = qd - q (6), shape (samples, n).
    #[getter]
    fn e1<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.signal(py, "e1")
    }
    /// Filtered error e2 (7), shape (samples, n).
    #[getter]
    fn e2<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.signal(py, "e2")
    }
    /// Applied torque (N m), shape (samples, n).
    #[getter]
    fn u<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.signal(py, "u")
    }
    /// Commanded torque (N m), shape (samples, n).
    #[getter]
    fn u_commanded<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.signal(py, "u_commanded")
    }
    /// Controller state w = Tanh(v), shape (samples, n).
    #[getter]
    fn w<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.signal(py, "w")
    }
    /// Controller state s = Tanh(ef), shape (samples, n).
    #[getter]
    fn s<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.signal(py, "s")
    }
    /// Every logged signal by name (q, qdot, qd, qd_dot, e1, e2, u, u_commanded, w, s).
    #[getter]
    fn signals<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for name in SIGNALS {
            d.set_item(name, self.signal(py, name)?)?;
        }
        Ok(d)
    }
    /// The torque bound gamma1 (N m) per joint, shape (n,).
    #[getter]
    fn limit<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        convert::slice_array(py, &self.inner.metrics.limit)
    }
    /// Tracking and torque metrics: rms_e1, max_e1, max_e1_overall, window_start,
    /// saturation_share, last_saturated (None if never), control_energy, bound_violations,
    /// samples, and per joint rms_e1_joint, max_e1_joint, max_u, max_u_commanded, limit.
    #[getter]
    fn metrics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        metrics_dict(py, &self.inner.metrics)
    }
    /// The Lyapunov monitor's report (None when disabled): arrays t, v_l (V_L, eq. 31),
    /// p (P, eq. 29), nd_norm, nd_dot_norm; p_min, p_nonnegative, v_increases,
    /// v_non_increasing, v_increases_clamped, clamped_samples, the measured bounds m_lower,
    /// zeta_nd1, zeta_nd2, m_upper (largest eigenvalue of M seen), origin_rate (see
    /// `lyapunov_origin_rate`), zeta, the `conditions` (a ConditionReport or None),
    /// `consistent`, and the certificate's arrays v_c (V_c) and p_kappa (P_kappa), empty
    /// without one, and `certificate` (a dict of its verdict, with `level` c* and
    /// `inside_from` the certified-sublevel entry time, or None without one).
    #[getter]
    fn monitor<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        self.inner
            .monitor
            .as_ref()
            .map(|r| monitor_dict(py, r))
            .transpose()
    }
    /// The simulated duration (s).
    #[getter]
    fn duration(&self) -> f64 {
        self.duration
    }
    /// The log as CSV, exactly as `satrise run` writes `log.csv`.
    ///
    /// Returns
    /// -------
    /// str
    ///     The CSV text, header first.
    fn to_csv(&self) -> String {
        self.inner.log.to_csv()
    }
    /// The summary table `satrise run` prints.
    ///
    /// Parameters
    /// ----------
    /// name : str, default "python"
    ///     The run's name in the table.
    ///
    /// Returns
    /// -------
    /// str
    ///     The table.
    #[pyo3(signature = (name="python"))]
    fn summary(&self, name: &str) -> String {
        satrise_sim::cli::summary(name, &self.inner)
    }
    /// The log as a pandas DataFrame, one column per column of `log.csv` (`t`, `q_0`, ...).
    ///
    /// Returns
    /// -------
    /// pandas.DataFrame
    ///     One row per logged sample.
    ///
    /// Raises
    /// ------
    /// ImportError
    ///     pandas is missing (it names the extra `satrise[pandas]`).
    fn to_pandas<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        display(slf.as_any(), "sim_result_frame")
    }
    /// The metrics as an HTML table (Jupyter).
    fn _repr_html_<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        display(slf.as_any(), "sim_result_html")
    }
    /// The metrics as a Markdown table.
    fn _repr_markdown_<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        display(slf.as_any(), "sim_result_markdown")
    }
    fn __len__(&self) -> usize {
        self.inner.log.len()
    }
    fn __repr__(&self) -> String {
        let m = &self.inner.metrics;
        format!(
            "SimResult(samples={}, dof={}, duration={:?}, rms_e1={:.3e}, max_e1_overall={:.3e}, max_u={:?}, limit={:?}, saturation_share={:.4})",
            self.inner.log.len(),
            self.inner.log.dof,
            self.duration,
            m.rms_e1,
            m.max_e1_overall,
            m.max_u,
            m.limit,
            m.saturation_share
        )
    }
}

/// `satrise._display.<function>(obj)`: the tables and frames are pure Python.
fn display<'py>(obj: &Bound<'py, PyAny>, function: &str) -> PyResult<Bound<'py, PyAny>> {
    obj.py()
        .import("satrise._display")?
        .getattr(function)?
        .call1((obj,))
}

/// Runs one built scenario for `simulate`: memory sink, cancellable, progress in samples.
fn run_one(built: &mut Built, shared: &Shared) -> Result<RustResult, ScenarioError> {
    let samples = samples_of(built) as f64;
    let mut progress = |f: f64| {
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        shared.done.store((f * samples) as u64, Ordering::Relaxed);
    };
    let mut sink = MemorySink::default();
    let mut control = RunControl {
        cancel: Some(&shared.cancel),
        ..RunControl::new(&mut progress)
    };
    let report = built.run_into(&mut sink, &mut control)?;
    Ok(RustResult::from_parts(report, sink))
}

/// The number of sample steps of a built run (0 if its options are invalid: the run then
/// says why).
fn samples_of(built: &Built) -> u64 {
    use satrise_sim::plant::Plant as _;
    Budget::default()
        .plan(&built.options, built.plant.dof(), Storage::None)
        .map_or(0, |p| p.samples as u64)
}

/// Runs a scenario with dotted-key overrides; the run releases the GIL.
///
/// `satrise.simulate` wraps this function and adds `gains=`.
///
/// Parameters
/// ----------
/// scenario : dict, str, os.PathLike or None
///     A dict with the TOML file's structure, a path to a TOML file, or None for the
///     default scenario.
/// progress : None, True, callable or tqdm bar, optional
///     True for a line on stderr, a callable `progress(done, total)` or a tqdm bar
///     (`update(n)`), in samples.
/// **overrides
///     Dotted keys, `**{"controller.beta": 3.0}` or `controller__beta=3.0`; an override
///     of None removes the key.
///
/// Returns
/// -------
/// SimResult
///
/// Raises
/// ------
/// ScenarioError
///     A scenario that cannot be built or is over budget (`UrdfError` for a URDF).
/// SimulationError
///     A run that fails (with `.t` and `.signal`).
/// KeyboardInterrupt
///     On Ctrl-C, within a fraction of a second.
///
/// Examples
/// --------
/// >>> r = satrise._satrise.simulate(None, **{"simulation.duration": 0.5})
/// >>> r.u.shape
/// (501, 2)
#[pyfunction]
#[allow(clippy::missing_errors_doc)] // numpydoc: the Raises section
#[pyo3(signature = (scenario=None, *, progress=None, **overrides))]
pub fn simulate(
    py: Python<'_>,
    scenario: Option<&Bound<'_, PyAny>>,
    progress: Option<&Bound<'_, PyAny>>,
    overrides: Option<&Bound<'_, PyDict>>,
) -> PyResult<SimResult> {
    let progress = Progress::from_arg(progress, "simulate")?;
    let mut src = scenario::source(py, scenario)?;
    src.apply(py, overrides)?;
    let mut built = src.build(py)?;
    scenario::check_budget(py, &built, Storage::Memory)?;
    let duration = built.options.duration;
    let total = samples_of(&built);
    let result = run_interruptible(py, &progress, total, |shared| {
        let r = run_one(&mut built, shared);
        shared.done.store(total, Ordering::Relaxed);
        r
    })?;
    match result {
        Ok(inner) => Ok(SimResult { inner, duration }),
        Err(e) => Err(errors::scenario(py, &e)),
    }
}

/// The grid's runs: `(values per key, source)` in `itertools.product` order (last key
/// fastest).
type GridRuns<'py> = (Vec<String>, Vec<Vec<Bound<'py, PyAny>>>, Vec<Source>);

fn grid_sources<'py>(
    py: Python<'py>,
    base: &Source,
    grid: &Bound<'py, PyDict>,
) -> PyResult<GridRuns<'py>> {
    let mut keys = Vec::new();
    let mut axes: Vec<Vec<Bound<'py, PyAny>>> = Vec::new();
    for (k, v) in grid.iter() {
        let key: String = k.extract().map_err(|_| {
            errors::new_err(py, errors::Kind::Scenario, "grid keys must be strings")
        })?;
        let values: Vec<Bound<'py, PyAny>> = if v.hasattr("tolist")? && v.hasattr("dtype")? {
            v.call_method0("tolist")?
                .try_iter()?
                .collect::<PyResult<_>>()?
        } else if v.is_instance_of::<PyList>() || v.is_instance_of::<pyo3::types::PyTuple>() {
            v.try_iter()?.collect::<PyResult<_>>()?
        } else {
            return Err(errors::input(
                py,
                format!(
                    "grid[{key:?}] must be a list of values, got {}",
                    convert::type_name(&v)
                ),
            ));
        };
        if values.is_empty() {
            return Err(errors::input(py, format!("grid[{key:?}] is empty")));
        }
        keys.push(key);
        axes.push(values);
    }
    let total: usize = axes.iter().map(Vec::len).product();
    let mut rows: Vec<Vec<Bound<'py, PyAny>>> = Vec::with_capacity(total);
    let mut sources = Vec::with_capacity(total);
    for idx in 0..total {
        let mut rest = idx;
        let mut row = vec![None; axes.len()];
        for (a, axis) in axes.iter().enumerate().rev() {
            let len = axis.len().max(1);
            if let (Some(slot), Some(v)) = (row.get_mut(a), axis.get(rest % len)) {
                *slot = Some(v.clone());
            }
            rest /= len;
        }
        let row: Vec<Bound<'py, PyAny>> = row.into_iter().flatten().collect();
        let mut src = base.clone();
        for (key, v) in keys.iter().zip(row.iter()) {
            let new = scenario::to_toml(py, v, key)?;
            scenario::set_dotted(py, &mut src.value, key, new)?;
        }
        rows.push(row);
        sources.push(src);
    }
    Ok((keys, rows, sources))
}

/// Runs many scenarios in parallel (rayon, GIL released) and returns a table: a dict of
/// NumPy columns, one row per run, in input order. Either `scenarios`, a list of scenarios
/// (dicts, TOML paths or None), or a `base` scenario with a `grid` of dotted keys to lists
/// of values (every combination, last key fastest; each key becomes a column). Columns:
/// `index`, the grid keys, `error` (None, or the message of a failed run, whose metrics are
/// NaN), the scalar metrics, per-joint metrics as `name_i`, and the monitor's `p_min`,
/// `v_increases`, `origin_rate`, `p_nonnegative`, `v_non_increasing`, `consistent`. A grid
/// key whose values do not form a regular array becomes a 1-D object column. Each run equals a
/// sequential `simulate` of the same scenario exactly.
///
/// # Errors
/// `InputError` for bad arguments, `ScenarioError`/`UrdfError` (naming the run) for a
/// scenario that cannot be built; failed runs are reported in the `error` column.
#[pyfunction]
#[pyo3(signature = (scenarios=None, *, base=None, grid=None, progress=None, logs=false))]
pub fn sweep<'py>(
    py: Python<'py>,
    scenarios: Option<&Bound<'py, PyAny>>,
    base: Option<&Bound<'py, PyAny>>,
    grid: Option<&Bound<'py, PyDict>>,
    progress: Option<&Bound<'py, PyAny>>,
    logs: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let (keys, rows, sources) = match (scenarios.filter(|s| !s.is_none()), grid) {
        (Some(_), Some(_)) => {
            return Err(errors::input(
                py,
                "pass either scenarios=[...] or base=... with grid={...}, not both",
            ));
        }
        (Some(list), None) => {
            if !(list.is_instance_of::<PyList>() || list.is_instance_of::<pyo3::types::PyTuple>()) {
                return Err(errors::input(
                    py,
                    format!("scenarios must be a list, got {}", convert::type_name(list)),
                ));
            }
            let mut sources = Vec::new();
            for item in list.try_iter()? {
                let item = item?;
                sources.push(scenario::source(py, Some(&item))?);
            }
            (Vec::new(), Vec::new(), sources)
        }
        (None, Some(grid)) => {
            let base = scenario::source(py, base)?;
            grid_sources(py, &base, grid)?
        }
        (None, None) => {
            return Err(errors::input(
                py,
                "sweep needs scenarios=[...] or base=... with grid={...}",
            ));
        }
    };
    // Build every run first, so that a bad scenario raises before anything runs.
    let mut built = sources
        .iter()
        .enumerate()
        .map(|(i, s)| {
            s.build(py).map_err(|e| {
                let msg = format!("run {i}: {}", e.value(py));
                let kind = if e.is_instance_of::<pyo3::exceptions::PyValueError>(py) {
                    errors::Kind::Scenario
                } else {
                    errors::Kind::Urdf
                };
                errors::new_err(py, kind, msg)
            })
        })
        .collect::<PyResult<Vec<Built>>>()?;
    if logs {
        for b in &built {
            scenario::check_budget(py, b, Storage::Memory)?;
        }
    }
    let total = built.len();
    let progress = Progress::from_arg(progress, "sweep")?;
    let results: Vec<Result<SweepRun, ScenarioError>> =
        run_interruptible(py, &progress, total as u64, |shared| {
            built
                .par_iter_mut()
                .map(|b| {
                    let r = sweep_run(b, &shared.cancel, logs);
                    shared.done.fetch_add(1, Ordering::Relaxed);
                    r
                })
                .collect()
        })?;
    let duration: Vec<f64> = built.iter().map(|b| b.options.duration).collect();
    table(py, &keys, &rows, &results, logs.then_some(&duration[..]))
}

/// One run of a sweep: its metrics and monitor, and its full result only when asked for.
struct SweepRun {
    report: RunReport,
    result: Option<RustResult>,
}

fn sweep_run(b: &mut Built, cancel: &AtomicBool, logs: bool) -> Result<SweepRun, ScenarioError> {
    let mut quiet = |_| {};
    let mut control = RunControl {
        cancel: Some(cancel),
        ..RunControl::new(&mut quiet)
    };
    if logs {
        let mut sink = MemorySink::default();
        let report = b.run_into(&mut sink, &mut control)?;
        let result = RustResult::from_parts(report.clone(), sink);
        Ok(SweepRun {
            report,
            result: Some(result),
        })
    } else {
        let report = b.run_into(&mut NullSink, &mut control)?;
        Ok(SweepRun {
            report,
            result: None,
        })
    }
}

/// The monitor's columns (NaN or false for runs that failed or had no monitor).
fn monitor_columns(
    py: Python<'_>,
    out: &Bound<'_, PyDict>,
    results: &[Result<SweepRun, ScenarioError>],
) -> PyResult<()> {
    let mon = |f: &dyn Fn(&MonitorReport) -> f64| -> Vec<f64> {
        results
            .iter()
            .map(|r| {
                r.as_ref()
                    .ok()
                    .and_then(|r| r.report.monitor.as_ref())
                    .map_or(f64::NAN, f)
            })
            .collect()
    };
    out.set_item("p_min", PyArray1::from_vec(py, mon(&|m| m.p_min.0)))?;
    out.set_item(
        "v_increases",
        PyArray1::from_vec(py, mon(&|m| m.v_increases as f64)),
    )?;
    out.set_item(
        "origin_rate",
        PyArray1::from_vec(py, mon(&|m| m.origin_rate)),
    )?;
    let flag = |f: &dyn Fn(&MonitorReport) -> bool| -> Vec<bool> {
        results
            .iter()
            .map(|r| {
                r.as_ref()
                    .ok()
                    .and_then(|r| r.report.monitor.as_ref())
                    .is_some_and(f)
            })
            .collect()
    };
    out.set_item(
        "p_nonnegative",
        PyArray1::from_vec(py, flag(&|m| m.p_nonnegative)),
    )?;
    out.set_item(
        "v_non_increasing",
        PyArray1::from_vec(py, flag(&|m| m.v_non_increasing)),
    )?;
    out.set_item(
        "consistent",
        PyArray1::from_vec(py, flag(&MonitorReport::consistent)),
    )?;
    Ok(())
}

/// A grid key's column: `numpy.asarray(values)`, or a 1-D object array of the values when
/// they do not form a regular array (lists of different shapes, say).
fn key_column<'py>(
    np: &Bound<'py, PyModule>,
    values: &Bound<'py, PyList>,
) -> PyResult<Bound<'py, PyAny>> {
    if let Ok(a) = np.call_method1("asarray", (values,)) {
        return Ok(a);
    }
    let col = np.call_method1("empty", (values.len(), "object"))?;
    for (i, v) in values.iter().enumerate() {
        col.set_item(i, v)?;
    }
    Ok(col)
}

/// A metric of one run.
type Column = dyn Fn(&Metrics) -> f64;

fn table<'py>(
    py: Python<'py>,
    keys: &[String],
    rows: &[Vec<Bound<'py, PyAny>>],
    results: &[Result<SweepRun, ScenarioError>],
    logs: Option<&[f64]>,
) -> PyResult<Bound<'py, PyDict>> {
    let np = py.import("numpy")?;
    let out = PyDict::new(py);
    let n_runs = results.len();
    out.set_item(
        "index",
        PyArray1::from_vec(
            py,
            (0..n_runs)
                .map(|i| i64::try_from(i).unwrap_or(i64::MAX))
                .collect::<Vec<i64>>(),
        ),
    )?;
    for (k, key) in keys.iter().enumerate() {
        let col = PyList::new(py, rows.iter().filter_map(|r| r.get(k)))?;
        out.set_item(key, key_column(&np, &col)?)?;
    }
    let errors_col = PyList::new(
        py,
        results
            .iter()
            .map(|r| r.as_ref().err().map(ToString::to_string)),
    )?;
    out.set_item("error", np.call_method1("array", (errors_col, "object"))?)?;
    let ok = |f: &dyn Fn(&Metrics) -> f64| -> Vec<f64> {
        results
            .iter()
            .map(|r| r.as_ref().map_or(f64::NAN, |r| f(&r.report.metrics)))
            .collect()
    };
    let scalar: [(&str, &Column); 10] = [
        ("rms_e1", &|m| m.rms_e1),
        ("max_e1", &|m| m.max_e1),
        ("max_e1_overall", &|m| m.max_e1_overall),
        ("window_start", &|m| m.window_start),
        ("saturation_share", &|m| m.saturation_share),
        ("last_saturated", &|m| m.last_saturated.unwrap_or(f64::NAN)),
        ("control_energy", &|m| m.control_energy),
        ("bound_violations", &|m| m.bound_violations as f64),
        ("samples", &|m| m.samples as f64),
        ("smoothness_cutoff", &|m| m.smoothness_cutoff),
    ];
    for (name, f) in scalar {
        out.set_item(name, PyArray1::from_vec(py, ok(f)))?;
    }
    let dof = results
        .iter()
        .filter_map(|r| r.as_ref().ok().map(|r| r.report.metrics.limit.len()))
        .max()
        .unwrap_or(0);
    for j in 0..dof {
        for (k, name) in PER_JOINT_METRICS.iter().enumerate() {
            let col = ok(&|m| {
                per_joint_metrics(m)
                    .get(k)
                    .and_then(|(_, v)| v.get(j))
                    .copied()
                    .unwrap_or(f64::NAN)
            });
            out.set_item(format!("{name}_{j}"), PyArray1::from_vec(py, col))?;
        }
    }
    monitor_columns(py, &out, results)?;
    if let Some(durations) = logs {
        let col = np.call_method1("empty", (results.len(), "object"))?;
        for (i, (r, d)) in results.iter().zip(durations).enumerate() {
            if let Ok(SweepRun {
                result: Some(inner),
                ..
            }) = r
            {
                col.set_item(
                    i,
                    SimResult {
                        inner: inner.clone(),
                        duration: *d,
                    },
                )?;
            }
        }
        out.set_item("result", col)?;
    }
    Ok(out)
}

/// `satrise ARGS...`: the Rust CLI's `main_with`, run with the GIL released and stopped by
/// Ctrl-C (`KeyboardInterrupt`). Returns the exit code and what it wrote to stdout and
/// stderr.
///
/// # Errors
/// `KeyboardInterrupt`.
#[pyfunction]
pub fn cli_main(py: Python<'_>, args: Vec<String>) -> PyResult<(i32, String, String)> {
    run_interruptible(py, &Progress::Off, 0, |shared| {
        let mut out = Vec::new();
        let mut err = Vec::new();
        let code =
            satrise_sim::cli::main_with_cancel(args, &mut out, &mut err, Some(&shared.cancel));
        (
            code,
            String::from_utf8_lossy(&out).into_owned(),
            String::from_utf8_lossy(&err).into_owned(),
        )
    })
}
