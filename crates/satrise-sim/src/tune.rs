//! `satrise tune`: a controller's gains tuned on a scenario by CMA-ES with a fixed budget of
//! simulations, minimising a stated cost.
//!
//! The cost of a run is `J = rms_e1 + weight * mean_i(torque_variation_i / limit_i)`: the
//! tracking error over the metrics window (rad) plus a weight (rad s) times the torque's total
//! variation per second relative to each joint's limit ([`crate::smoothness`]). A run that
//! fails (diverges, or the controller refuses a sample) costs [`FAILED_COST`].
//!
//! The parameters are dotted scenario keys of what a run uses (`controller.beta`,
//! `controller.kp.0` for the first joint's `kp`, `disturbance...`), each searched between
//! positive bounds in log space (the optimiser sees `ln x`, clamped into `[ln lower, ln
//! upper]`), from the scenario's own values. A run uses `[controller]` only, so keys under
//! `baselines` are refused (they would not change the cost): `satrise compare --tune` tunes
//! each baseline in the controller's place ([`crate::compare_tune`]). CMA-ES is the `cmaes`
//! crate's; its population is evaluated in parallel (rayon) and a fixed seed makes a
//! tuning reproducible run for run.
//!
//! When the controller is saturated RISE, every candidate's gains must pass the paper's
//! conditions (23)-(26) for the scenario's estimated bounds and the Hurwitz test
//! ([`crate::admissible`], with the bounds of `satrise gains --scenario` at its default
//! safety factor, estimated once from the scenario as given). A candidate that fails is
//! rejected, not repaired: it is not simulated and costs [`FAILED_COST`] times `1 +` its
//! graded violation, so CMA-ES (which ranks candidates) is led back towards admissible
//! gains, and the best point, whose cost is below [`FAILED_COST`], is always admissible.
//! Repairing (moving a candidate onto the admissible set, e.g. raising beta to meet (26))
//! would run gains the optimiser did not propose and distort its search distribution. The
//! scenario's own gains are simulated for the initial cost whether admissible or not (the
//! default scenario's are not: joint 1's linearisation, gamma1 = 8, fails the Hurwitz
//! test). When they are not, the search starts instead from the gain designer's
//! ([`satrise_core::design_gains`] for the same bounds, as `satrise gains --scenario`) for
//! the tuned keys among `controller.alpha1`, `alpha2`, `alpha3`, `gamma2` and `beta`, clamped
//! into their bounds, if that point is admissible: it is simulated (one more run of the
//! budget) and is the fallback. A tuning that finds no admissible point is an error. The budget counts candidates,
//! rejected ones included (they cost no simulation), so that the generations run do not
//! depend on which are rejected.

use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use cmaes::{CMAESOptions, DVector};
use toml::Value;

use satrise_core::Bounds;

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
    /// Whether the scenario's own values are admissible (saturated RISE gains that pass
    /// (23)-(26) and the Hurwitz test; always true for other controllers). If not, the best
    /// values may cost more than the initial ones.
    pub initial_admissible: bool,
    /// Simulations run.
    pub evaluations: usize,
    /// The scenario with the best values written in (TOML value).
    pub scenario: Value,
    /// Candidates rejected without a simulation because their saturated RISE gains fail
    /// (23)-(26) or the Hurwitz test (always 0 for other controllers).
    pub rejected: usize,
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

/// What one candidate came to.
enum Outcome {
    /// Simulated, with this cost.
    Ran(f64),
    /// Saturated RISE gains that fail (23)-(26) or the Hurwitz test, by this much.
    Rejected(f64),
}

impl Outcome {
    /// The cost the optimiser sees.
    fn cost(&self) -> f64 {
        match self {
            Self::Ran(j) => *j,
            Self::Rejected(v) => FAILED_COST * (1.0 + v.clamp(f64::EPSILON, 1e6)),
        }
    }
}

/// Runs the scenario `value` with the parameters set to `x` and returns its cost; with
/// `bounds` (a saturated RISE controller), gains that fail [`crate::admissible::check`]
/// are rejected before any simulation.
fn evaluate(
    value: &Value,
    params: &[TuneParam],
    x: &[f64],
    weight: f64,
    base: &Path,
    bounds: Option<&Bounds<f64>>,
) -> Outcome {
    let mut v = value.clone();
    for (p, &xi) in params.iter().zip(x) {
        if set_dotted(&mut v, &p.key, Some(Value::Float(xi))).is_err() {
            return Outcome::Ran(FAILED_COST);
        }
    }
    let Ok(scenario) = v.try_into::<Scenario>() else {
        return Outcome::Ran(FAILED_COST);
    };
    let Ok(mut built) = scenario.build(base) else {
        return Outcome::Ran(FAILED_COST);
    };
    if let (Some(b), Some(c)) = (bounds, built.controller.satrise()) {
        let verdict = crate::admissible::check(c.gains(), b);
        if !verdict.holds() {
            return Outcome::Rejected(verdict.violation);
        }
    }
    built.options.monitor = false;
    Outcome::Ran(match built.run(&mut |_| {}) {
        Ok(r) => cost(&r.metrics, weight),
        Err(_) => FAILED_COST,
    })
}

/// What the scenario's saturated RISE gains are checked against.
struct Gate {
    /// The bounds of (23)-(26).
    bounds: Bounds<f64>,
    /// Whether the scenario's own gains pass.
    initial_holds: bool,
    /// The designer's gains for these bounds and the scenario's gamma1, by key
    /// (`controller.alpha1`...), if it can design them.
    designed: Vec<(&'static str, f64)>,
}

/// The gate for a saturated RISE controller (`None` for other controllers).
fn gate(value: &Value, base: &Path) -> Result<Option<Gate>, ScenarioError> {
    let scenario: Scenario =
        value
            .clone()
            .try_into()
            .map_err(|e: toml::de::Error| ScenarioError::Invalid {
                key: "tune".into(),
                message: format!("the scenario does not parse: {}", e.message()),
            })?;
    let built = scenario.build(base)?;
    let Some(c) = built.controller.satrise() else {
        return Ok(None);
    };
    let bounds =
        crate::admissible::scenario_bounds(&built, crate::admissible::SAFETY).ok_or_else(|| {
            ScenarioError::Invalid {
                key: "tune".into(),
                message: "cannot sample M(q) over the scenario's region to check (23)-(26)".into(),
            }
        })?;
    let initial_holds = crate::admissible::check(c.gains(), &bounds).holds();
    let designed = if initial_holds {
        Vec::new()
    } else {
        // One shared alpha3: the tuner's `controller.alpha3` key is a scalar.
        satrise_core::design_gains(
            c.gains().gamma1().clone(),
            &satrise_core::DesignSpec {
                per_joint_alpha3: false,
                ..satrise_core::DesignSpec::new(bounds)
            },
        )
        .map(|d| {
            let g = &d.gains;
            vec![
                ("controller.alpha1", g.alpha1()),
                ("controller.alpha2", g.alpha2()),
                ("controller.alpha3", g.alpha3_max()),
                ("controller.gamma2", g.gamma2_max()),
                ("controller.beta", g.beta()),
            ]
        })
        .unwrap_or_default()
    };
    Ok(Some(Gate {
        bounds,
        initial_holds,
        designed,
    }))
}

/// The designer's gains for the tuned keys (the others at `initial`), clamped into their
/// bounds, if that point differs from `initial` and passes the gate.
fn designed_start(
    value: &Value,
    params: &[TuneParam],
    initial: &[f64],
    base: &Path,
    g: &Gate,
) -> Option<Vec<f64>> {
    let x: Vec<f64> = params
        .iter()
        .zip(initial)
        .map(|(p, &x0)| {
            let key = p.key.replace("__", ".");
            g.designed
                .iter()
                .find(|(k, _)| *k == key)
                .map_or(x0, |(_, d)| d.clamp(p.lower, p.upper))
        })
        .collect();
    (x != initial && passes(value, params, &x, base, g)).then_some(x)
}

/// Whether the scenario `value` with the parameters at `x` passes the gate.
fn passes(value: &Value, params: &[TuneParam], x: &[f64], base: &Path, g: &Gate) -> bool {
    let mut v = value.clone();
    for (p, &xi) in params.iter().zip(x) {
        if set_dotted(&mut v, &p.key, Some(Value::Float(xi))).is_err() {
            return false;
        }
    }
    v.try_into::<Scenario>()
        .ok()
        .and_then(|s| s.build(base).ok())
        .is_some_and(|b| {
            b.controller
                .satrise()
                .is_some_and(|c| crate::admissible::check(c.gains(), &g.bounds).holds())
        })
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
/// bounds.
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
        let normal = p.key.replace("__", ".");
        if normal == "baselines" || normal.starts_with("baselines.") {
            return Err(invalid(
                &p.key,
                "a run uses [controller] only, so the baselines' keys do not change the cost; \
                 `satrise compare --tune` tunes each baseline in the controller's place"
                    .into(),
            ));
        }
        let x = get_dotted(value, &p.key).ok_or_else(|| {
            invalid(
                &p.key,
                "has no numeric value in the scenario to start the tuning from".into(),
            )
        })?;
        start.push(x.clamp(p.lower, p.upper));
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
#[allow(clippy::too_many_lines)] // the steps of one tuning, in order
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
    let initial = starting_point(value, spec)?;
    let start: Vec<f64> = initial.iter().map(|x| x.ln()).collect();
    let (lo, hi): (Vec<f64>, Vec<f64>) = spec
        .params
        .iter()
        .map(|p| (p.lower.ln(), p.upper.ln()))
        .unzip();
    // exp(ln x) may round just outside [lower, upper]: clamped again.
    let to_x = |y: &DVector<f64>| -> Vec<f64> {
        y.iter()
            .zip(lo.iter().zip(&hi))
            .zip(&spec.params)
            .map(|((v, (l, h)), p)| v.clamp(*l, *h).exp().clamp(p.lower, p.upper))
            .collect()
    };
    let mut start_value = value.clone();
    for (p, &x) in spec.params.iter().zip(&initial) {
        set_dotted(&mut start_value, &p.key, Some(Value::Float(x)))
            .map_err(|m| invalid(&p.key, m))?;
    }
    let gate = gate(&start_value, base)?;
    let bounds = gate.as_ref().map(|g| &g.bounds);
    let initial_admissible = gate.as_ref().is_none_or(|g| g.initial_holds);
    // The scenario's own values run whether admissible or not: their cost is the reference.
    let initial_cost = evaluate(value, &spec.params, &initial, spec.weight, base, None).cost();
    progress(1);
    let mut start = start;
    let mut allowed = spec.budget - 1;
    let mut fallback = (
        initial.clone(),
        if initial_admissible {
            initial_cost
        } else {
            FAILED_COST
        },
    );
    if let Some(g) = gate
        .as_ref()
        .filter(|g| !g.initial_holds && !g.designed.is_empty())
    {
        if let Some(x) = designed_start(value, &spec.params, &initial, base, g) {
            let j = evaluate(value, &spec.params, &x, spec.weight, base, bounds).cost();
            progress(2);
            allowed = allowed.saturating_sub(1).max(1);
            start = x.iter().map(|v| v.ln()).collect();
            fallback = (x, j);
        }
    }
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
    #[allow(
        clippy::cast_precision_loss,
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss
    )]
    let default_lambda = 4 + (3.0 * (spec.params.len() as f64).ln()).floor() as usize;
    let lambda = default_lambda.min(allowed).max(2);
    let generations = (allowed / lambda).max(1);
    let runs = AtomicUsize::new(0);
    let finished = AtomicUsize::new(spec.budget - allowed);
    let rejected = AtomicUsize::new(0);
    let objective = |y: &DVector<f64>| {
        if cancelled() || runs.fetch_add(1, Ordering::Relaxed) >= allowed {
            return FAILED_COST;
        }
        let outcome = evaluate(value, &spec.params, &to_x(y), spec.weight, base, bounds);
        if matches!(outcome, Outcome::Rejected(_)) {
            rejected.fetch_add(1, Ordering::Relaxed);
        }
        progress(finished.fetch_add(1, Ordering::Relaxed) + 1);
        outcome.cost()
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
    let mut best = fallback;
    if let Some(b) = done.overall_best {
        if b.value < best.1 {
            best = (to_x(&b.point), b.value);
        }
    }
    if best.1 >= FAILED_COST {
        return Err(invalid(
            "controller",
            format!(
                "no candidate within the budget of {} passed (23)-(26) and the Hurwitz test, \
                 and the scenario's own saturated RISE gains do not (see `satrise gains \
                 --scenario`); widen the keys' bounds, tune more gains or raise the budget",
                spec.budget
            ),
        ));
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
        initial_admissible,
        evaluations: runs.load(Ordering::Relaxed).min(allowed) + spec.budget - allowed,
        scenario,
        rejected: rejected.load(Ordering::Relaxed),
    })
}
