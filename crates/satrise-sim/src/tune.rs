//! `satrise tune`: a controller's gains tuned on a scenario by CMA-ES with a fixed budget of
//! simulations, minimising a stated cost.
//!
//! The cost of a run is `J = rms_e1 + weight * mean_i(torque_variation_i / limit_i)`: the
//! tracking error over the metrics window (rad) plus a weight (rad s) times the torque's total
//! variation per second relative to each joint's limit ([`crate::smoothness`]). A run that
//! fails (diverges, or the controller refuses a sample) costs [`FAILED_COST`].
//!
//! The parameters are dotted scenario keys (`controller.beta`, `baselines.0.kp`...), each
//! searched between positive bounds in log space (the optimiser sees `ln x`, clamped into
//! `[ln lower, ln upper]`), from the scenario's own values. CMA-ES is the `cmaes` crate's;
//! its population is evaluated in parallel (rayon) and a fixed seed makes a tuning
//! reproducible run for run.

use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use cmaes::{CMAESOptions, DVector};
use toml::Value;

use crate::metrics::Metrics;
use crate::scenario::{Scenario, ScenarioError, set_dotted};

/// The cost given to a run that fails.
pub const FAILED_COST: f64 = 1e9;

/// One tuned parameter: a dotted scenario key and its search interval (both bounds > 0).
#[derive(Debug, Clone, PartialEq)]
pub struct TuneParam {
    /// The dotted key, e.g. `controller.beta`.
    pub key: String,
    /// Lower bound.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
}

impl TuneParam {
    /// Parses `key=lower:upper`.
    ///
    /// # Errors
    /// A message naming the text when it is not of that form or the bounds are not
    /// `0 < lower < upper`, finite.
    pub fn parse(text: &str) -> Result<Self, String> {
        let bad = || format!("--param {text:?}: expected key=lower:upper with 0 < lower < upper");
        let (key, range) = text.split_once('=').ok_or_else(bad)?;
        let (lo, hi) = range.split_once(':').ok_or_else(bad)?;
        let lower: f64 = lo.trim().parse().map_err(|_| bad())?;
        let upper: f64 = hi.trim().parse().map_err(|_| bad())?;
        if key.trim().is_empty() || !(lower > 0.0 && upper > lower && upper.is_finite()) {
            return Err(bad());
        }
        Ok(Self {
            key: key.trim().to_string(),
            lower,
            upper,
        })
    }
}

/// What to tune and how hard.
#[derive(Debug, Clone, PartialEq)]
pub struct TuneSpec {
    /// The parameters (at least one).
    pub params: Vec<TuneParam>,
    /// Simulations allowed, the initial point's included (at least 3).
    pub budget: usize,
    /// The weight of the torque smoothness term, rad s.
    pub weight: f64,
    /// The optimiser's seed.
    pub seed: u64,
}

/// The outcome of a tuning.
#[derive(Debug, Clone, PartialEq)]
pub struct TuneResult {
    /// The best parameter values, in the order of [`TuneSpec::params`].
    pub best: Vec<(String, f64)>,
    /// The best cost.
    pub cost: f64,
    /// The cost of the scenario's own values.
    pub initial_cost: f64,
    /// Simulations run.
    pub evaluations: usize,
    /// The scenario with the best values written in (TOML value).
    pub scenario: Value,
}

/// The cost `J` of a run's metrics (see the module docs).
pub fn cost(m: &Metrics, weight: f64) -> f64 {
    let n = m.limit.len().max(1);
    #[allow(clippy::cast_precision_loss)]
    let smooth = m
        .torque_variation
        .iter()
        .zip(&m.limit)
        .map(|(tv, l)| tv / l.max(f64::MIN_POSITIVE))
        .sum::<f64>()
        / n as f64;
    let j = m.rms_e1 + weight * smooth;
    if j.is_finite() { j } else { FAILED_COST }
}

/// Runs the scenario `value` with the parameters set to `x` and returns its cost.
fn evaluate(value: &Value, params: &[TuneParam], x: &[f64], weight: f64, base: &Path) -> f64 {
    let mut v = value.clone();
    for (p, &xi) in params.iter().zip(x) {
        if set_dotted(&mut v, &p.key, Some(Value::Float(xi))).is_err() {
            return FAILED_COST;
        }
    }
    let Ok(scenario) = v.try_into::<Scenario>() else {
        return FAILED_COST;
    };
    let Ok(mut built) = scenario.build(base) else {
        return FAILED_COST;
    };
    built.options.monitor = false;
    match built.run(&mut |_| {}) {
        Ok(r) => cost(&r.metrics, weight),
        Err(_) => FAILED_COST,
    }
}

/// The value of a dotted key (a number) in `value`, if any.
fn get_dotted(value: &Value, key: &str) -> Option<f64> {
    let mut cur = value;
    for part in key.replace("__", ".").split('.') {
        cur = match cur {
            Value::Table(t) => t.get(part)?,
            Value::Array(a) => a.get(part.parse::<usize>().ok()?)?,
            _ => return None,
        };
    }
    cur.as_float()
        .or_else(|| cur.as_integer().map(|i| i as f64))
}

/// The checked spec's starting point: each parameter's scenario value, clamped into its
/// bounds, in log space.
fn starting_point(value: &Value, spec: &TuneSpec) -> Result<Vec<f64>, ScenarioError> {
    let invalid = |key: &str, message: String| ScenarioError::Invalid {
        key: key.to_string(),
        message,
    };
    if spec.params.is_empty() {
        return Err(invalid(
            "tune.params",
            "give at least one key=lower:upper".into(),
        ));
    }
    if spec.budget < 3 {
        return Err(invalid(
            "tune.budget",
            "must be at least 3 simulations".into(),
        ));
    }
    if !(spec.weight >= 0.0 && spec.weight.is_finite()) {
        return Err(invalid("tune.weight", "must be finite and >= 0".into()));
    }
    let mut start = Vec::with_capacity(spec.params.len());
    for p in &spec.params {
        let x = get_dotted(value, &p.key).ok_or_else(|| {
            invalid(
                &p.key,
                "has no numeric value in the scenario to start the tuning from".into(),
            )
        })?;
        start.push(x.clamp(p.lower, p.upper).ln());
    }
    Ok(start)
}

/// Tunes `spec.params` of the scenario `value` (its files resolved against `base`).
///
/// # Errors
/// [`ScenarioError::Invalid`] naming the key for an empty parameter list, a budget below 3,
/// a negative or non-finite weight, a key without a numeric value in the scenario (it is the
/// starting point, clamped into the bounds), or a scenario that does not run with its own
/// values.
pub fn tune(value: &Value, spec: &TuneSpec, base: &Path) -> Result<TuneResult, ScenarioError> {
    tune_with(value, spec, base, None, &|_| {})
}

/// [`tune`] that stops when `cancel` is set (no further simulation starts; the result is
/// then [`crate::simulate::SimError::Cancelled`] at `t = 0`) and reports the number of simulations done
/// to `progress` after each one (from the worker threads).
///
/// # Errors
/// As [`tune`], and the cancellation.
pub fn tune_with(
    value: &Value,
    spec: &TuneSpec,
    base: &Path,
    cancel: Option<&AtomicBool>,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<TuneResult, ScenarioError> {
    let cancelled = || cancel.is_some_and(|c| c.load(Ordering::Relaxed));
    let invalid = |key: &str, message: String| ScenarioError::Invalid {
        key: key.to_string(),
        message,
    };
    let start = starting_point(value, spec)?;
    let (lo, hi): (Vec<f64>, Vec<f64>) = spec
        .params
        .iter()
        .map(|p| (p.lower.ln(), p.upper.ln()))
        .unzip();
    let to_x = |y: &DVector<f64>| -> Vec<f64> {
        y.iter()
            .zip(lo.iter().zip(&hi))
            .map(|(v, (l, h))| v.clamp(*l, *h).exp())
            .collect()
    };
    let initial: Vec<f64> = start.iter().map(|v| v.exp()).collect();
    let initial_cost = evaluate(value, &spec.params, &initial, spec.weight, base);
    progress(1);
    if initial_cost >= FAILED_COST {
        return Err(invalid(
            "tune",
            "the scenario does not run with its own values".into(),
        ));
    }
    // A step of a quarter of the widest log-interval.
    let sigma = lo
        .iter()
        .zip(&hi)
        .map(|(l, h)| h - l)
        .fold(0.0_f64, f64::max)
        / 4.0;
    // Whole generations within the budget (so that which candidates run does not depend on
    // the parallel schedule): CMA-ES's default population 4 + 3 ln n, smaller if the budget
    // is; the counter is a guard only.
    let allowed = spec.budget - 1;
    #[allow(
        clippy::cast_precision_loss,
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss
    )]
    let default_lambda = 4 + (3.0 * (spec.params.len() as f64).ln()).floor() as usize;
    let lambda = default_lambda.min(allowed).max(2);
    let generations = (allowed / lambda).max(1);
    let runs = AtomicUsize::new(0);
    let finished = AtomicUsize::new(1);
    let objective = |y: &DVector<f64>| {
        if cancelled() || runs.fetch_add(1, Ordering::Relaxed) >= allowed {
            return FAILED_COST;
        }
        let j = evaluate(value, &spec.params, &to_x(y), spec.weight, base);
        progress(finished.fetch_add(1, Ordering::Relaxed) + 1);
        j
    };
    let mut cma = CMAESOptions::new(start.clone(), sigma.max(1e-3))
        .population_size(lambda)
        .max_function_evals(generations * lambda)
        .seed(spec.seed)
        .build(objective)
        .map_err(|e| invalid("tune", format!("{e:?}")))?;
    let done = cma.run_parallel();
    if cancelled() {
        return Err(ScenarioError::Simulation(
            crate::simulate::SimError::Cancelled { t: 0.0 },
        ));
    }
    let mut best = (initial, initial_cost);
    if let Some(b) = done.overall_best {
        if b.value < best.1 {
            best = (to_x(&b.point), b.value);
        }
    }
    let mut scenario = value.clone();
    for (p, &x) in spec.params.iter().zip(&best.0) {
        set_dotted(&mut scenario, &p.key, Some(Value::Float(x))).map_err(|m| invalid(&p.key, m))?;
    }
    Ok(TuneResult {
        best: spec
            .params
            .iter()
            .map(|p| p.key.clone())
            .zip(best.0.iter().copied())
            .collect(),
        cost: best.1,
        initial_cost,
        evaluations: runs.load(Ordering::Relaxed).min(allowed) + 1,
        scenario,
    })
}
