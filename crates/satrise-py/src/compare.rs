//! `compare`: the scenario's controller and its `[[baselines]]` on the same plant,
//! trajectory, disturbance and torque limits, as `satrise compare` runs them.

use std::path::PathBuf;
use std::sync::atomic::Ordering;

use pyo3::prelude::*;
use pyo3::types::PyDict;
use satrise_sim::compare::{self, CompareRow};

use crate::errors;
use crate::interrupt::{Progress, run_interruptible};
use crate::scenario;
use crate::simulate::SimResult;

/// The outcome of `compare`: one row per controller, in the scenario's order (its own
/// controller first, then each `[[baselines]]` entry).
#[pyclass(module = "satrise._satrise", name = "Comparison", frozen)]
#[derive(Debug)]
pub struct Comparison {
    rows: Vec<CompareRow>,
    duration: f64,
    /// With `tune=`: the tunings, and the tuned scenario as TOML text.
    tuned: Option<(satrise_sim::compare_tune::TunedScenario, String)>,
}

impl Comparison {
    fn find(&self, name: &str) -> Option<&CompareRow> {
        self.rows.iter().find(|r| r.name == name)
    }
}

#[pymethods]
impl Comparison {
    /// The controllers' names, e.g. `["satrise", "rise_clamped", ...]`.
    #[getter]
    fn names(&self) -> Vec<String> {
        self.rows.iter().map(|r| r.name.clone()).collect()
    }

    /// One dict per controller: `name`, `overshoot` (rad), `settling_time` (s, or None if
    /// never), and the run's scalar metrics (`rms_e1`, `max_e1`, `saturation_share`,
    /// `control_energy`, `bound_violations`, ...), as in the table.
    #[getter]
    fn rows<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.rows
            .iter()
            .map(|r| {
                let d = PyDict::new(py);
                let m = &r.result.metrics;
                d.set_item("name", &r.name)?;
                d.set_item("overshoot", r.overshoot)?;
                d.set_item("settling_time", r.settling_time)?;
                d.set_item("rms_e1", m.rms_e1)?;
                d.set_item("max_e1", m.max_e1)?;
                d.set_item("max_e1_overall", m.max_e1_overall)?;
                d.set_item("window_start", m.window_start)?;
                d.set_item("saturation_share", m.saturation_share)?;
                d.set_item("control_energy", m.control_energy)?;
                d.set_item("bound_violations", m.bound_violations)?;
                d.set_item("max_u", m.max_u.clone())?;
                d.set_item("max_u_commanded", m.max_u_commanded.clone())?;
                d.set_item("limit", m.limit.clone())?;
                Ok(d)
            })
            .collect()
    }

    /// With `compare(..., tune=BUDGET)`: one dict per controller, in the order of `names`,
    /// with `name`, `table` (`controller` or `baselines.I`), `kind`, `best` (dotted key ->
    /// tuned value), `initial_cost`, `cost`, `evaluations` and `rejected`; None otherwise.
    #[getter]
    fn tuned<'py>(&self, py: Python<'py>) -> PyResult<Option<Vec<Bound<'py, PyDict>>>> {
        let Some((t, _)) = &self.tuned else {
            return Ok(None);
        };
        t.tuned
            .iter()
            .zip(&self.rows)
            .map(|(c, row)| {
                let d = PyDict::new(py);
                d.set_item("name", &row.name)?;
                d.set_item("table", &c.table)?;
                d.set_item("kind", &c.kind)?;
                let best = PyDict::new(py);
                for (k, x) in &c.result.best {
                    best.set_item(k, x)?;
                }
                d.set_item("best", best)?;
                d.set_item("initial_cost", c.result.initial_cost)?;
                d.set_item("cost", c.result.cost)?;
                d.set_item("evaluations", c.result.evaluations)?;
                d.set_item("rejected", c.result.rejected)?;
                Ok(d)
            })
            .collect::<PyResult<Vec<_>>>()
            .map(Some)
    }

    /// With `tune=`: the scenario with every tuned gain written in, as TOML text (what
    /// `satrise compare --tune` writes to `tuned.toml`); None otherwise.
    #[getter]
    fn tuned_toml(&self) -> Option<String> {
        self.tuned.as_ref().map(|(_, text)| text.clone())
    }

    /// The run of controller `name` (see `names`).
    ///
    /// # Errors
    /// `KeyError` for an unknown name.
    fn __getitem__(&self, name: &str) -> PyResult<SimResult> {
        self.find(name)
            .map(|r| SimResult::new(r.result.clone(), self.duration))
            .ok_or_else(|| {
                let names: Vec<String> = self.names().iter().map(|n| format!("'{n}'")).collect();
                pyo3::exceptions::PyKeyError::new_err(format!(
                    "no controller '{name}' in this comparison; names: [{}]",
                    names.join(", ")
                ))
            })
    }

    fn __len__(&self) -> usize {
        self.rows.len()
    }

    fn __contains__(&self, name: &str) -> bool {
        self.find(name).is_some()
    }

    /// The Markdown table `satrise compare` prints.
    ///
    /// Returns
    /// -------
    /// str
    ///     One row per controller.
    fn table(&self) -> String {
        compare::table(&self.rows)
    }

    /// Writes the overlay plot of `satrise compare` (e1 and u of every controller) as SVG.
    ///
    /// Parameters
    /// ----------
    /// path : str or os.PathLike
    ///     The file to write.
    ///
    /// Raises
    /// ------
    /// OSError
    ///     The file cannot be written.
    fn write_svg(&self, path: PathBuf) -> PyResult<()> {
        compare::write_overlay(&self.rows, &path).map_err(|e| {
            pyo3::exceptions::PyOSError::new_err(format!("cannot write {}: {e}", path.display()))
        })
    }

    /// The names, then the metrics table of `table()`.
    fn __repr__(&self) -> String {
        let names: Vec<String> = self.names().iter().map(|n| format!("'{n}'")).collect();
        format!(
            "Comparison(names=[{}], duration={:?})\n{}",
            names.join(", "),
            self.duration,
            self.table()
        )
    }

    /// The metrics table (Markdown) of `table()`, for notebooks.
    fn _repr_markdown_(&self) -> String {
        self.table()
    }
}

/// Runs the scenario's controller and every `[[baselines]]` entry on the same plant,
/// trajectory, disturbance and limits (what `satrise compare` does); the runs release the
/// GIL and stop on Ctrl-C.
///
/// Parameters
/// ----------
/// scenario : dict, str, os.PathLike or None
///     As `simulate` takes it (None: the default scenario).
/// progress : None, True, callable or tqdm bar, optional
///     As in `simulate`, in runs (and, with `tune`, first in tuning simulations).
/// tune : int, optional
///     Tune every controller first (as `satrise compare --tune`): CMA-ES with this budget
///     of simulations per controller, the same cost and seed for all, each gain between a
///     tenth and ten times its value; see `Comparison.tuned`.
/// weight : float
///     With `tune`: the smoothness weight of the cost (as for `tune`).
/// seed : int
///     With `tune`: the optimiser's seed.
/// **overrides
///     Dotted-key overrides, as in `simulate`.
///
/// Returns
/// -------
/// Comparison
///     Each controller's `SimResult` by name, and the metrics `table()`.
///
/// Raises
/// ------
/// ScenarioError
///     A scenario that cannot be built (`UrdfError` for a URDF).
/// SimulationError
///     A run that fails.
/// KeyboardInterrupt
///     On Ctrl-C.
///
/// Examples
/// --------
/// >>> cmp = satrise.compare(**{"simulation.duration": 0.5})
/// >>> "satrise" in cmp, len(cmp)
/// (True, 6)
#[pyfunction]
#[allow(clippy::missing_errors_doc)] // numpydoc: the Raises section
#[pyo3(name = "compare", signature = (scenario=None, *, progress=None, tune=None, weight=1e-6, seed=1, **overrides))]
#[allow(clippy::too_many_arguments)]
pub fn compare_controllers(
    py: Python<'_>,
    scenario: Option<&Bound<'_, PyAny>>,
    progress: Option<&Bound<'_, PyAny>>,
    tune: Option<usize>,
    weight: f64,
    seed: u64,
    overrides: Option<&Bound<'_, PyDict>>,
) -> PyResult<Comparison> {
    let mut src = scenario::source(py, scenario)?;
    src.apply(py, overrides)?;
    let mut builds = src.build_comparison(py)?;
    let duration = builds.first().map_or(0.0, |b| b.options.duration);
    let progress = Progress::from_arg(progress, "compare")?;
    let mut tuned = None;
    if let Some(budget) = tune {
        let spec = satrise_sim::compare_tune::CompareTuneSpec {
            budget,
            weight,
            seed,
        };
        let total = satrise_sim::compare_tune::total_budget(&src.value, &spec)
            .map_err(|e| errors::scenario(py, &e))?;
        let (value, base) = (&src.value, &src.base);
        let t = run_interruptible(py, &progress, total as u64, |shared| {
            satrise_sim::compare_tune::tune_all(value, &spec, base, Some(&shared.cancel), &|d| {
                shared.done.store(d as u64, Ordering::Relaxed);
            })
        })?
        .map_err(|e| errors::scenario(py, &e))?;
        let text = toml::to_string(&t.scenario)
            .map_err(|e| errors::new_err(py, errors::Kind::Scenario, e.to_string()))?;
        let tuned_src = scenario::Source {
            value: t.scenario.clone(),
            base: src.base.clone(),
        };
        builds = tuned_src.build_comparison(py)?;
        tuned = Some((t, text));
    }
    let total = builds.len() as u64;
    let rows = run_interruptible(py, &progress, total, |shared| {
        compare::run_all_with(builds, Some(&shared.cancel), &mut |done| {
            shared.done.store(done as u64, Ordering::Relaxed);
        })
    })?
    .map_err(|e| errors::scenario(py, &e))?;
    Ok(Comparison {
        rows,
        duration,
        tuned,
    })
}
