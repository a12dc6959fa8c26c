//! `robustness`: the scenario's controller over its `[uncertainty]` set, as
//! `satrise robustness` runs it, and the designer option choosing the controller's model.

use std::sync::atomic::Ordering;

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use satrise_sim::robustness::{self as rb, RobustnessReport};

use crate::errors;
use crate::interrupt::{Progress, run_interruptible};
use crate::scenario;

/// Units of progress per case.
const UNITS: f64 = 1000.0;

fn report_dict<'py>(py: Python<'py>, r: &RobustnessReport) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("passed", r.all_pass())?;
    d.set_item("tolerance", r.tolerance)?;
    d.set_item("max_bound_share", r.max_bound_share)?;
    d.set_item("saturation_threshold", r.saturation_threshold)?;
    d.set_item("worst", r.worst)?;
    d.set_item("tolerated_payload", r.tolerated_payload)?;
    d.set_item("tolerated_scale", r.tolerated_scale.map(|[a, b]| (a, b)))?;
    let cases = PyList::empty(py);
    for c in &r.cases {
        let row = PyDict::new(py);
        row.set_item("payload_mass", c.case.payload_mass)?;
        row.set_item("inertia_scale", c.case.inertia_scale)?;
        let links = PyDict::new(py);
        for (l, s) in &c.case.link_scales {
            links.set_item(l, s)?;
        }
        row.set_item("link_scales", links)?;
        row.set_item("rms_e1", c.rms_e1)?;
        row.set_item("rms_e1_joint", c.rms_e1_joint.clone())?;
        row.set_item("worst_joint_rms", c.worst_joint_rms)?;
        row.set_item("bound_share", c.bound_share)?;
        row.set_item("max_torque_ratio", c.max_torque_ratio)?;
        row.set_item("passed", c.passed)?;
        row.set_item("error", c.error.clone())?;
        cases.append(row)?;
    }
    d.set_item("cases", cases)?;
    d.set_item("summary", rb::summary(r))?;
    d.set_item("csv", rb::table_csv(r))?;
    Ok(d)
}

/// Run the scenario's controller over its ``[uncertainty]`` set (payload and inertia-scale
/// ranges of the plant, gridded or sampled) in satrise's own simulator, as
/// ``satrise robustness`` does.
///
/// Parameters
/// ----------
/// scenario : str, os.PathLike, dict or None
///     A scenario file, TOML text or dict with an ``[uncertainty]`` table.
/// design : bool
///     Choose the controller's model (nominal, upper or scaled M) so that the whole set
///     passes, verified by the robustness run.
/// progress : None, bool, callable or tqdm-like
///     As in :func:`simulate`.
/// **overrides
///     Dotted scenario keys, e.g. ``**{"uncertainty.points": 3}``.
///
/// Returns
/// -------
/// dict
///     ``passed``, ``tolerance``, ``max_bound_share``, ``saturation_threshold``, ``worst``
///     (index of the worst case), ``tolerated_payload`` (kg or None), ``tolerated_scale``
///     ((lower, upper) or None), ``cases`` (one dict per case: ``payload_mass``,
///     ``inertia_scale``, ``link_scales``, ``rms_e1``, ``rms_e1_joint``,
///     ``worst_joint_rms``, ``bound_share``, ``max_torque_ratio``, ``passed``, ``error``),
///     ``summary`` (text) and ``csv`` (the table). With ``design=True`` also ``chosen``
///     (the model chosen, or None), ``designed_toml`` (the scenario with that model, or
///     None), ``impossible`` (why nothing passes, or None) and ``tried`` (name and number
///     of passing cases of each candidate); the report is the chosen candidate's (the last
///     tried when none passes).
///
/// Raises
/// ------
/// ScenarioError
///     A scenario or an uncertainty set that cannot be built (the message names the key).
/// KeyboardInterrupt
///     On Ctrl-C.
#[pyfunction]
#[allow(clippy::missing_errors_doc)] // numpydoc: the Raises section
#[pyo3(signature = (scenario=None, *, design=false, progress=None, **overrides))]
pub fn robustness<'py>(
    py: Python<'py>,
    scenario: Option<&Bound<'py, PyAny>>,
    design: bool,
    progress: Option<&Bound<'py, PyAny>>,
    overrides: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let mut src = scenario::source(py, scenario)?;
    src.apply(py, overrides)?;
    let s = src.scenario(py)?;
    let cases = s
        .uncertainty
        .as_ref()
        .map(rb::cases)
        .transpose()
        .map_err(|e| errors::scenario(py, &e))?
        .map_or(0, |c| c.len());
    let progress = Progress::from_arg(progress, "robustness")?;
    #[allow(clippy::cast_sign_loss, clippy::cast_possible_truncation)]
    let total = (cases.max(1) as f64 * UNITS) as u64;
    let base = src.base.clone();
    let out = run_interruptible(py, &progress, total, |shared| {
        #[allow(clippy::cast_sign_loss, clippy::cast_possible_truncation)]
        let mut report = |f: f64| {
            shared
                .done
                .store((f * total as f64) as u64, Ordering::Relaxed);
        };
        if design {
            rb::design(&s, &base, Some(&shared.cancel), &mut report).map(Err)
        } else {
            rb::robustness(&s, &base, Some(&shared.cancel), &mut report).map(Ok)
        }
    })?
    .map_err(|e| errors::scenario(py, &e))?;
    match out {
        Ok(r) => report_dict(py, &r),
        Err(d) => {
            let last = d.tried.last().map(|(_, r)| r.clone());
            let dict = match &last {
                Some(r) => report_dict(py, r)?,
                None => PyDict::new(py),
            };
            dict.set_item("chosen", d.chosen.clone())?;
            let toml = d
                .scenario
                .as_ref()
                .map(satrise_sim::scenario::Scenario::to_toml)
                .transpose()
                .map_err(|e| errors::scenario(py, &e))?;
            dict.set_item("designed_toml", toml)?;
            dict.set_item("impossible", d.impossible.clone())?;
            let tried: Vec<(String, usize)> = d
                .tried
                .iter()
                .map(|(n, r)| (n.clone(), r.cases.iter().filter(|c| c.passed).count()))
                .collect();
            dict.set_item("tried", tried)?;
            Ok(dict)
        }
    }
}
