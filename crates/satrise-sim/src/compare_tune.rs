//! `satrise compare --tune BUDGET`: before comparing, every controller of the scenario
//! (its `[controller]` and each `[[baselines]]` entry) is tuned by [`crate::tune`] with the
//! same budget of simulations, the same cost and the same seed, in its own thread (each
//! tuning's population in parallel too).
//!
//! Each controller is tuned in the controller's place on a copy of the scenario without
//! baselines, over its gains ([`default_params`]), each searched in log space between a
//! tenth and ten times the scenario's value; torque limits, `gamma1`, `law` and
//! `anti_windup` are not tuned. Saturated RISE candidates must pass (23)-(26) and the
//! Hurwitz test ([`crate::tune`]'s module docs).

use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use toml::{Table, Value};

use crate::scenario::{ScenarioError, set_dotted};
use crate::tune::{TuneParam, TuneResult, TuneSpec, tune_with};

/// How hard each controller is tuned (the same for all).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CompareTuneSpec {
    /// Simulations per controller, its own gains' run included (at least 3).
    pub budget: usize,
    /// The smoothness weight of the cost ([`crate::tune::cost`]), rad s.
    pub weight: f64,
    /// The optimiser's seed.
    pub seed: u64,
}

/// One controller's tuning.
#[derive(Debug, Clone, PartialEq)]
pub struct TunedController {
    /// Where it sits in the scenario: `controller` or `baselines.I`.
    pub table: String,
    /// Its kind (`satrise`, `rise`, ...).
    pub kind: String,
    /// The tuning; `best` names the keys where they sit (`baselines.2.kp.0`...), and
    /// `scenario` is the single-controller scenario it was tuned on.
    pub result: TuneResult,
}

/// Every controller tuned, and the scenario with all tuned gains written in.
#[derive(Debug, Clone, PartialEq)]
pub struct TunedScenario {
    /// In the scenario's order: `controller`, then each baseline.
    pub tuned: Vec<TunedController>,
    /// The scenario (TOML value) with every tuned gain written in.
    pub scenario: Value,
}

/// The gain keys tuned for each controller kind.
pub fn gain_keys(kind: &str) -> &'static [&'static str] {
    match kind {
        "satrise" => &["alpha1", "alpha2", "alpha3", "gamma2", "beta"],
        "rise" => &["ks", "alpha1", "alpha2", "beta"],
        "pd_feedforward" | "computed_torque" => &["kp", "kd"],
        "saturated_pd" => &["kp", "kd", "s_p", "s_d"],
        _ => &[],
    }
}

/// The parameters tuned for the controller table `entry` (its keys prefixed by `prefix`,
/// e.g. `controller`): each of [`gain_keys`] the entry sets to a positive number, or each
/// positive element of a per-joint list (`controller.kp.0`, `controller.kp.1`), searched
/// between a tenth and ten times its value.
pub fn default_params(entry: &Table, prefix: &str) -> Vec<TuneParam> {
    let kind = entry
        .get("kind")
        .and_then(Value::as_str)
        .unwrap_or("satrise");
    let num = |v: &Value| v.as_float().or_else(|| v.as_integer().map(|i| i as f64));
    let param = |key: String, x: f64| TuneParam {
        key,
        lower: x / 10.0,
        upper: x * 10.0,
    };
    let usable = |x: f64| x > 0.0 && (x * 10.0).is_finite();
    let mut out = Vec::new();
    for name in gain_keys(kind) {
        match entry.get(*name) {
            Some(Value::Array(a)) => {
                for (j, v) in a.iter().enumerate() {
                    if let Some(x) = num(v).filter(|x| usable(*x)) {
                        out.push(param(format!("{prefix}.{name}.{j}"), x));
                    }
                }
            }
            Some(v) => {
                if let Some(x) = num(v).filter(|x| usable(*x)) {
                    out.push(param(format!("{prefix}.{name}"), x));
                }
            }
            None => {}
        }
    }
    out
}

/// `key` (naming `controller...`) moved to `table` (`baselines.I`).
fn relocate(key: &str, table: &str) -> String {
    key.strip_prefix("controller")
        .map_or_else(|| key.to_string(), |rest| format!("{table}{rest}"))
}

fn relocate_error(e: ScenarioError, table: &str) -> ScenarioError {
    match e {
        ScenarioError::Invalid { key, message } => ScenarioError::Invalid {
            key: relocate(&key, table),
            message,
        },
        ScenarioError::Gains(g) => ScenarioError::Invalid {
            key: table.to_string(),
            message: g.to_string(),
        },
        other => other,
    }
}

/// One controller to tune: where it sits, its kind, the single-controller scenario, and
/// its parameters.
struct Job {
    table: String,
    kind: String,
    value: Value,
    params: Vec<TuneParam>,
}

fn jobs(value: &Value) -> Result<Vec<Job>, ScenarioError> {
    let invalid = |key: &str, message: &str| ScenarioError::Invalid {
        key: key.to_string(),
        message: message.to_string(),
    };
    let Value::Table(top) = value else {
        return Err(invalid("scenario", "is not a table"));
    };
    let controller = top
        .get("controller")
        .and_then(Value::as_table)
        .ok_or_else(|| invalid("controller", "is missing or not a table"))?;
    let mut entries = vec![("controller".to_string(), controller.clone())];
    match top.get("baselines") {
        None => {}
        Some(Value::Array(a)) => {
            for (i, b) in a.iter().enumerate() {
                let t = b
                    .as_table()
                    .ok_or_else(|| invalid(&format!("baselines.{i}"), "is not a table"))?;
                entries.push((format!("baselines.{i}"), t.clone()));
            }
        }
        Some(_) => return Err(invalid("baselines", "is not an array of tables")),
    }
    let mut out = Vec::with_capacity(entries.len());
    for (table, entry) in entries {
        let kind = entry
            .get("kind")
            .and_then(Value::as_str)
            .unwrap_or("satrise")
            .to_string();
        let params = default_params(&entry, "controller");
        if params.is_empty() {
            return Err(invalid(
                &table,
                &format!("has no positive gain to tune (kind {kind:?})"),
            ));
        }
        let mut single = top.clone();
        single.remove("baselines");
        single.insert("controller".into(), Value::Table(entry));
        out.push(Job {
            table,
            kind,
            value: Value::Table(single),
            params,
        });
    }
    Ok(out)
}

/// The number of simulations [`tune_all`] runs at most: the budget times the controllers.
///
/// # Errors
/// As [`tune_all`], for a scenario whose controllers cannot be listed.
pub fn total_budget(value: &Value, spec: &CompareTuneSpec) -> Result<usize, ScenarioError> {
    Ok(jobs(value)?.len().saturating_mul(spec.budget))
}

/// Tunes every controller of the scenario `value` (files resolved against `base`), each in
/// its own thread; stops when `cancel` is set; `progress` gets the simulations done over all
/// controllers after each one.
///
/// # Errors
/// [`ScenarioError::Invalid`] naming the table (`baselines.I`) or key of a controller that
/// cannot be tuned (see [`crate::tune::tune_with`]; a controller with no positive gain),
/// the first error in the scenario's order; [`crate::simulate::SimError::Cancelled`] when
/// cancelled.
pub fn tune_all(
    value: &Value,
    spec: &CompareTuneSpec,
    base: &Path,
    cancel: Option<&AtomicBool>,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<TunedScenario, ScenarioError> {
    let jobs = jobs(value)?;
    let done: Vec<AtomicUsize> = jobs.iter().map(|_| AtomicUsize::new(0)).collect();
    // Set on Ctrl-C or when one tuning fails: the others start no further simulation.
    let stop = AtomicBool::new(false);
    let results: Vec<Result<TuneResult, ScenarioError>> = std::thread::scope(|scope| {
        let handles: Vec<_> = jobs
            .iter()
            .zip(&done)
            .map(|(job, counter)| {
                let (stop, done) = (&stop, &done);
                let report = move |k: usize| {
                    counter.store(k, Ordering::Relaxed);
                    if cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
                        stop.store(true, Ordering::Relaxed);
                    }
                    progress(done.iter().map(|d| d.load(Ordering::Relaxed)).sum());
                };
                let work = move || {
                    let tune_spec = TuneSpec {
                        params: job.params.clone(),
                        budget: spec.budget,
                        weight: spec.weight,
                        seed: spec.seed,
                    };
                    if cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
                        stop.store(true, Ordering::Relaxed);
                    }
                    let r = tune_with(&job.value, &tune_spec, base, Some(stop), &report);
                    if r.is_err() {
                        stop.store(true, Ordering::Relaxed);
                    }
                    r
                };
                std::thread::Builder::new()
                    .name(format!("tune {}", job.table))
                    .spawn_scoped(scope, work)
            })
            .collect();
        handles
            .into_iter()
            .map(|h| match h {
                Ok(h) => h.join().unwrap_or_else(|_| {
                    Err(ScenarioError::Invalid {
                        key: "tune".into(),
                        message: "a tuning thread panicked".into(),
                    })
                }),
                Err(e) => Err(ScenarioError::Invalid {
                    key: "tune".into(),
                    message: format!("cannot start a tuning thread: {e}"),
                }),
            })
            .collect()
    });
    let cancelled = |e: &ScenarioError| {
        matches!(
            e,
            ScenarioError::Simulation(crate::simulate::SimError::Cancelled { .. })
        )
    };
    // The first real error in the scenario's order; a tuning stopped because another failed
    // reports that one's error, not its own cancellation.
    let first_error = jobs.iter().zip(&results).find_map(|(job, r)| match r {
        Err(e) if !cancelled(e) => Some(relocate_error(e.clone(), &job.table)),
        _ => None,
    });
    if let Some(e) = first_error {
        return Err(e);
    }
    let mut scenario = value.clone();
    let mut tuned = Vec::with_capacity(jobs.len());
    for (job, r) in jobs.into_iter().zip(results) {
        let mut result = r?;
        let entry =
            result
                .scenario
                .get("controller")
                .cloned()
                .ok_or_else(|| ScenarioError::Invalid {
                    key: job.table.clone(),
                    message: "the tuned scenario lost its controller".into(),
                })?;
        set_dotted(&mut scenario, &job.table, Some(entry)).map_err(|m| ScenarioError::Invalid {
            key: job.table.clone(),
            message: m,
        })?;
        for (key, _) in &mut result.best {
            *key = relocate(key, &job.table);
        }
        tuned.push(TunedController {
            table: job.table,
            kind: job.kind,
            result,
        });
    }
    Ok(TunedScenario { tuned, scenario })
}

/// The tuned gains as a Markdown section: how they were tuned, then one row per
/// controller (`names` are the comparison's controller names, in the same order).
pub fn tuned_table(t: &TunedScenario, spec: &CompareTuneSpec, names: &[String]) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Tuned gains: every controller tuned by CMA-ES with a budget of {} simulations, cost \
         rms_e1 + {} * mean_i(torque variation_i / limit_i), seed {}; each gain searched in \
         log space between a tenth and ten times the scenario's value; saturated RISE \
         candidates failing (23)-(26) or the Hurwitz test rejected.\n",
        spec.budget, spec.weight, spec.seed
    );
    let _ = writeln!(
        s,
        "| controller | initial cost | tuned cost | simulations | rejected | tuned gains |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|");
    for (i, c) in t.tuned.iter().enumerate() {
        let name = names.get(i).map_or(c.kind.as_str(), String::as_str);
        let gains: Vec<String> = c
            .result
            .best
            .iter()
            .map(|(k, x)| format!("{k} = {x:.4}"))
            .collect();
        let _ = writeln!(
            s,
            "| {name} | {:.4e} | {:.4e} | {} | {} | {} |",
            c.result.initial_cost,
            c.result.cost,
            c.result.evaluations,
            c.result.rejected,
            gains.join(", ")
        );
    }
    s
}
