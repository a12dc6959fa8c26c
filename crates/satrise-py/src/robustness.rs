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
    let links = PyDict::new(py);
    for (l, range) in &r.tolerated_link_scales {
        links.set_item(l, range.map(|[a, b]| (a, b)))?;
    }
    d.set_item("tolerated_link_scales", links)?;
    let cases = PyList::empty(py);
    for c in &r.cases {
        cases.append(case_dict(py, c)?)?;
    }
    d.set_item("cases", cases)?;
    d.set_item("summary", rb::summary(r))?;
    d.set_item("csv", rb::table_csv(r))?;
    Ok(d)
}

fn case_dict<'py>(py: Python<'py>, c: &rb::CaseResult) -> PyResult<Bound<'py, PyDict>> {
    {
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
        let failing: Vec<String> = c.assumptions.iter().map(ToString::to_string).collect();
        row.set_item("failing_assumptions", failing)?;
        row.set_item("inertia_mismatch", c.inertia_mismatch)?;
        Ok(row)
    }
}

/// One key of a case's dict, the error naming it.
fn field<'py, T>(row: &Bound<'py, PyAny>, key: &str) -> Result<T, String>
where
    T: pyo3::conversion::FromPyObjectOwned<'py>,
{
    let v = row.get_item(key).map_err(|e| format!("{key}: {e}"))?;
    v.extract::<T>().map_err(|e| {
        let e: PyErr = e.into();
        format!("{key}: {e}")
    })
}

/// A case's result back from its dict (`case_dict`), the case itself taken from the set.
fn case_from_dict(
    row: &Bound<'_, PyAny>,
    case: rb::Case,
    assumptions: Vec<satrise_sim::assumptions::AssumptionFailure>,
    inertia_mismatch: Option<f64>,
) -> Result<rb::CaseResult, String> {
    Ok(rb::CaseResult {
        case,
        rms_e1: field(row, "rms_e1")?,
        rms_e1_joint: field(row, "rms_e1_joint")?,
        worst_joint_rms: field(row, "worst_joint_rms")?,
        bound_share: field(row, "bound_share")?,
        max_torque_ratio: field(row, "max_torque_ratio")?,
        passed: field(row, "passed")?,
        error: field(row, "error")?,
        assumptions,
        inertia_mismatch,
    })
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
///     Choose the controller's model (nominal, upper or scaled M) and gains (the
///     scenario's, or designed for the bounds over the whole set) so that the whole set
///     passes, verified by the robustness run.
/// progress : None, bool, callable or tqdm-like
///     As in :func:`simulate`.
/// cases : sequence of int, optional
///     Run only these cases of the set (indices in the set's order) and return
///     ``{"count": cases in the set, "cases": [their dicts, each with its "index"]}``: one
///     piece of a distributed run, put together by :func:`robustness_report`.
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
///     ``failing_assumptions`` (text of each assumption of the paper the case breaks),
///     ``inertia_mismatch``), ``tolerated_link_scales`` (link -> (lower, upper) or None),
///     ``summary`` (text) and ``csv`` (the table). With ``design=True`` also ``chosen``
///     (the model and gains chosen, or None), ``designed_toml`` (the scenario with them, or
///     None), ``impossible`` (why nothing passes, or None), ``tried`` (name and number
///     of passing cases of each candidate), ``set_bounds`` (``m_lower``, ``zeta_nd1``,
///     ``zeta_nd2`` over the set), ``set_gains`` (the gains designed for them, or None)
///     and ``gains_error`` (why none, or None); the report is the chosen candidate's (the
///     last tried when none passes).
///
/// Raises
/// ------
/// ScenarioError
///     A scenario or an uncertainty set that cannot be built (the message names the key;
///     ``cases`` for an index past the set).
/// InputError
///     ``cases`` with ``design=True``.
/// KeyboardInterrupt
///     On Ctrl-C.
#[pyfunction]
#[allow(clippy::missing_errors_doc)] // numpydoc: the Raises section
#[pyo3(signature = (scenario=None, *, design=false, progress=None, cases=None, **overrides))]
pub fn robustness<'py>(
    py: Python<'py>,
    scenario: Option<&Bound<'py, PyAny>>,
    design: bool,
    progress: Option<&Bound<'py, PyAny>>,
    cases: Option<Vec<usize>>,
    overrides: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let mut src = scenario::source(py, scenario)?;
    src.apply(py, overrides)?;
    let s = src.scenario(py)?;
    let set_size = s
        .uncertainty
        .as_ref()
        .map(rb::cases)
        .transpose()
        .map_err(|e| errors::scenario(py, &e))?
        .map_or(0, |c| c.len());
    if let Some(indices) = cases {
        if design {
            return Err(errors::input(
                py,
                "cases: the designer runs the whole set; give cases or design=True, not both",
            ));
        }
        return some_cases(py, &s, &src.base, &indices, set_size, progress);
    }
    let cases = set_size;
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
            let bounds = d.set_bounds.map(|b| {
                let b_dict = PyDict::new(py);
                let _ = b_dict.set_item("m_lower", b.m_lower);
                let _ = b_dict.set_item("zeta_nd1", b.zeta_nd1);
                let _ = b_dict.set_item("zeta_nd2", b.zeta_nd2);
                b_dict
            });
            dict.set_item("set_bounds", bounds)?;
            let gains = match &d.set_gains {
                Some(g) => {
                    let g_dict = PyDict::new(py);
                    g_dict.set_item("alpha1", g.alpha1())?;
                    g_dict.set_item("alpha2", g.alpha2())?;
                    g_dict.set_item("alpha3", g.alpha3().as_slice().to_vec())?;
                    g_dict.set_item("gamma1", g.gamma1().as_slice().to_vec())?;
                    // One number when every joint shares it (the designer's choice), as
                    // `Gains.gamma2` reads.
                    #[allow(clippy::float_cmp)] // exactly equal: one value broadcast
                    if g.gamma2_min() == g.gamma2_max() {
                        g_dict.set_item("gamma2", g.gamma2_min())?;
                    } else {
                        g_dict.set_item("gamma2", g.gamma2().as_slice().to_vec())?;
                    }
                    g_dict.set_item("beta", g.beta())?;
                    Some(g_dict)
                }
                None => None,
            };
            dict.set_item("set_gains", gains)?;
            dict.set_item("gains_error", d.gains_error.clone())?;
            Ok(dict)
        }
    }
}

/// `robustness(..., cases=[...])`: the given cases only, as one piece of a distributed run.
fn some_cases<'py>(
    py: Python<'py>,
    s: &satrise_sim::scenario::Scenario,
    base: &std::path::Path,
    indices: &[usize],
    set_size: usize,
    progress: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let progress = Progress::from_arg(progress, "robustness")?;
    #[allow(clippy::cast_sign_loss, clippy::cast_possible_truncation)]
    let total = (indices.len().max(1) as f64 * UNITS) as u64;
    let results = run_interruptible(py, &progress, total, |shared| {
        #[allow(clippy::cast_sign_loss, clippy::cast_possible_truncation)]
        let mut report = |f: f64| {
            shared
                .done
                .store((f * total as f64) as u64, Ordering::Relaxed);
        };
        rb::robustness_cases(s, base, Some(indices), Some(&shared.cancel), &mut report)
    })?
    .map_err(|e| errors::scenario(py, &e))?;
    let d = PyDict::new(py);
    d.set_item("count", set_size)?;
    let rows = PyList::empty(py);
    for (i, c) in indices.iter().zip(&results) {
        let row = case_dict(py, c)?;
        row.set_item("index", i)?;
        rows.append(row)?;
    }
    d.set_item("cases", rows)?;
    Ok(d)
}

/// The robustness report of the whole ``[uncertainty]`` set from its cases' results, as
/// :func:`robustness` returns it: the pieces of a distributed run (``robustness(...,
/// cases=[...])`` on each worker) put together, without running anything.
///
/// Parameters
/// ----------
/// scenario : str, os.PathLike, dict or None
///     The scenario the cases were run from.
/// cases : sequence of dict
///     One result per case of the set, in the set's order: the ``cases`` entries of
///     :func:`robustness` (``rms_e1``, ``rms_e1_joint``, ``worst_joint_rms``,
///     ``bound_share``, ``max_torque_ratio``, ``passed``, ``error``).
/// **overrides
///     Dotted scenario keys, as given to the runs.
///
/// Returns
/// -------
/// dict
///     As :func:`robustness` without ``design``.
///
/// Raises
/// ------
/// ScenarioError
///     A scenario or an uncertainty set that cannot be built (the message names the key).
/// InputError
///     ``cases`` of another length than the set, or an entry missing a key or of a wrong
///     type (the message names it).
#[pyfunction]
#[allow(clippy::missing_errors_doc)] // numpydoc: the Raises section
#[pyo3(signature = (scenario, cases, **overrides))]
pub fn robustness_report<'py>(
    py: Python<'py>,
    scenario: Option<&Bound<'py, PyAny>>,
    cases: &Bound<'py, PyAny>,
    overrides: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let mut src = scenario::source(py, scenario)?;
    src.apply(py, overrides)?;
    let s = src.scenario(py)?;
    let set = s
        .uncertainty
        .as_ref()
        .map(rb::cases)
        .transpose()
        .map_err(|e| errors::scenario(py, &e))?
        .unwrap_or_default();
    let rows: Vec<Bound<'py, PyAny>> = cases
        .try_iter()
        .and_then(Iterator::collect::<PyResult<_>>)
        .map_err(|_| errors::input(py, "cases must be a sequence of dicts"))?;
    if rows.len() != set.len() {
        return Err(errors::input(
            py,
            format!(
                "cases has {} entries, the set has {} cases",
                rows.len(),
                set.len()
            ),
        ));
    }
    let flags = rb::case_assumptions(&s, &src.base).map_err(|e| errors::scenario(py, &e))?;
    let mut results = Vec::with_capacity(rows.len());
    for (k, ((row, case), (assumptions, mismatch))) in rows.iter().zip(set).zip(flags).enumerate() {
        let r = case_from_dict(row, case, assumptions, mismatch)
            .map_err(|e| errors::input(py, format!("cases[{k}].{e}")))?;
        results.push(r);
    }
    let report = rb::report_of(&s, &src.base, results).map_err(|e| errors::scenario(py, &e))?;
    report_dict(py, &report)
}
