//! `satrise.tune`: `satrise_sim::tune` from Python (GIL released, Ctrl-C and progress as
//! `simulate`).

use std::sync::atomic::Ordering;

use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors;
use crate::interrupt::{Progress, run_interruptible};
use crate::scenario;

/// Tune gains on a scenario by CMA-ES with a fixed budget of simulations.
///
/// Saturated RISE candidates whose gains fail the conditions (23)-(26) or the Hurwitz test
/// are rejected unsimulated, so the tuned gains pass them (see `satrise tune`).
///
/// Parameters
/// ----------
/// scenario : dict, str, os.PathLike or None
///     The scenario (as for `simulate`; None is the default scenario).
/// params : dict
///     Dotted scenario keys mapped to `(lower, upper)` search bounds, both > 0, e.g.
///     ``{"controller.beta": (1, 60)}``; searched in log space from the scenario's value.
/// budget : int
///     Simulations allowed, the scenario's own values included (at least 3).
/// weight : float
///     Weight (rad s) of the smoothness term of the cost
///     ``rms_e1 + weight * mean_i(torque_variation_i / limit_i)``.
/// seed : int
///     The optimiser's seed: the same seed gives the same tuning.
/// progress : True, callable or tqdm-like, optional
///     As for `simulate`, counting simulations.
/// **overrides
///     Dotted-key overrides of the scenario, as for `simulate`.
///
/// Returns
/// -------
/// dict
///     ``best`` (key -> value), ``cost``, ``initial_cost``, ``evaluations``, ``rejected``
///     (candidates refused unsimulated), ``initial_admissible`` and ``scenario_toml`` (the
///     tuned scenario as TOML text).
///
/// Raises
/// ------
/// ScenarioError
///     A bad key, bound, budget or weight (naming it), a scenario that does not run, or
///     no admissible saturated RISE gains found (naming ``controller``).
/// KeyboardInterrupt
///     On Ctrl-C (no further simulation starts).
///
/// Examples
/// --------
/// >>> r = satrise.tune(params={"controller.beta": (1, 60)}, budget=5,
/// ...                  **{"simulation.duration": 1.0, "controller.alpha1": 1.0,
/// ...                     "controller.alpha3": 100.0, "controller.gamma2": 5.0})
/// >>> r.get("evaluations") <= 5
/// True
#[pyfunction]
#[allow(clippy::missing_errors_doc)] // numpydoc: the Raises section
#[pyo3(signature = (scenario=None, *, params, budget=60, weight=1e-6, seed=1, progress=None, **overrides))]
#[allow(clippy::too_many_arguments)]
pub fn tune<'py>(
    py: Python<'py>,
    scenario: Option<&Bound<'py, PyAny>>,
    params: &Bound<'py, PyDict>,
    budget: usize,
    weight: f64,
    seed: u64,
    progress: Option<&Bound<'py, PyAny>>,
    overrides: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let mut src = scenario::source(py, scenario)?;
    src.apply(py, overrides)?;
    let mut list = Vec::new();
    for (k, v) in params.iter() {
        let key: String = k.extract().map_err(|_| {
            errors::new_err(py, errors::Kind::Scenario, "params: keys must be strings")
        })?;
        let (lower, upper): (f64, f64) = v.extract().map_err(|_| {
            errors::new_err(
                py,
                errors::Kind::Scenario,
                format!("params[{key:?}]: expected a (lower, upper) pair of numbers"),
            )
        })?;
        let p = satrise_sim::tune::TuneParam::parse(&format!("{key}={lower}:{upper}"))
            .map_err(|e| errors::new_err(py, errors::Kind::Scenario, e))?;
        list.push(p);
    }
    let spec = satrise_sim::tune::TuneSpec {
        params: list,
        budget,
        weight,
        seed,
    };
    let progress = Progress::from_arg(progress, "tune")?;
    let (value, base) = (src.value, src.base);
    let result = run_interruptible(py, &progress, budget as u64, |shared| {
        satrise_sim::tune::tune_with(&value, &spec, &base, Some(&shared.cancel), &|done| {
            shared.done.store(done as u64, Ordering::Relaxed);
        })
    })?
    .map_err(|e| errors::scenario(py, &e))?;
    let out = PyDict::new(py);
    let best = PyDict::new(py);
    for (k, x) in &result.best {
        best.set_item(k, x)?;
    }
    out.set_item("best", best)?;
    out.set_item("cost", result.cost)?;
    out.set_item("initial_cost", result.initial_cost)?;
    out.set_item("evaluations", result.evaluations)?;
    out.set_item("rejected", result.rejected)?;
    out.set_item("initial_admissible", result.initial_admissible)?;
    let text = toml::to_string(&result.scenario)
        .map_err(|e| errors::new_err(py, errors::Kind::Scenario, e.to_string()))?;
    out.set_item("scenario_toml", text)?;
    Ok(out)
}
