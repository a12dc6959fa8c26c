//! `satrise robustness`: the designed controller run over a scenario's uncertainty set
//! (`[uncertainty]`, see [`crate::scenario::UncertaintySpec`]) in satrise's own simulator,
//! with the controller's model kept as the scenario declares it. Reports every case, the
//! worst one, the tolerated range (the largest payload, the range of inertia scales, for
//! which every case passes; per link for per-link scales), which of the paper's assumptions
//! each case breaks (Assumption 4 where the model's `M` differs from the plant's), a CSV
//! table and an SVG plot; and [`design`], which picks the controller's model (nominal, upper
//! or scaled) and gains (the scenario's, or designed for the bounds over the whole set) so
//! that the whole set passes.
//!
//! A case passes when the largest per-joint RMS of `e1` (over the metric window) is at most
//! `uncertainty.tolerance` and the share of time near the torque bound
//! (`metrics.saturation_threshold`, default 95 %) is at most `uncertainty.max_bound_share`.

use std::fmt::Write as _;
use std::path::Path;
use std::sync::atomic::AtomicBool;

use crate::any_plant::AnyPlant;
use crate::assumptions::{AssumptionFailure, failing_assumptions, inertia_mismatch};
use crate::plot::Figure;
use crate::robot::Payload;
use crate::scenario::{
    ControllerKind, LawSpec, PayloadSpec, PayloadTarget, PerJoint, SamplingSpec, Scenario,
    ScenarioError, UncertaintySpec, add_payloads, scale_inertias,
};
use crate::simulate::{RunControl, SimError};
use crate::sink::MemorySink;
use nalgebra::Dyn;
use satrise_core::{Bounds, DesignSpec, Gains, design_gains};

/// At most this many cases in a set.
pub const MAX_CASES: usize = 10_000;

/// One member of the uncertainty set.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// Payload mass on `uncertainty.payload.link` (kg), when the set has a payload range.
    pub payload_mass: Option<f64>,
    /// Factor on every body's inertia, when the set has `inertia_scale`.
    pub inertia_scale: Option<f64>,
    /// Factor on the body holding each link of `link_inertia_scale`.
    pub link_scales: Vec<(String, f64)>,
}

/// The outcome of one case.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseResult {
    /// The case.
    pub case: Case,
    /// RMS of the norm of `e1` (rad).
    pub rms_e1: f64,
    /// RMS of each `e1_i` (rad).
    pub rms_e1_joint: Vec<f64>,
    /// Largest per-joint RMS `e1_i` (rad): what the tolerance is compared with.
    pub worst_joint_rms: f64,
    /// Share of samples near the torque bound.
    pub bound_share: f64,
    /// Largest `max |u_i| / gamma1_i`.
    pub max_torque_ratio: f64,
    /// Whether the case passes.
    pub passed: bool,
    /// Why the run failed (diverged, ...), if it did.
    pub error: Option<String>,
    /// The paper's assumptions this case breaks by construction
    /// ([`crate::assumptions::failing_assumptions`] of the case's plant and the controller's
    /// model): Assumption 4 whenever the model's `M` differs from the plant's.
    pub assumptions: Vec<AssumptionFailure>,
    /// The largest relative difference of the model's `M` from the plant's
    /// ([`crate::assumptions::inertia_mismatch`]; `None`: different numbers of joints).
    pub inertia_mismatch: Option<f64>,
}

/// The robustness report.
#[derive(Debug, Clone, PartialEq)]
pub struct RobustnessReport {
    /// Tolerance on the largest per-joint RMS e1 (rad).
    pub tolerance: f64,
    /// Largest share of time near the bound that passes.
    pub max_bound_share: f64,
    /// Threshold (share of gamma1) for "near the bound".
    pub saturation_threshold: f64,
    /// Every case, in the set's order.
    pub cases: Vec<CaseResult>,
    /// Index of the worst case (largest per-joint RMS e1; failed runs first).
    pub worst: usize,
    /// Largest payload mass such that every case with at most that mass passes (`None`: no
    /// payload range, or the lightest fails).
    pub tolerated_payload: Option<f64>,
    /// Range of `inertia_scale` around the one nearest 1 over which every case passes
    /// (`None`: no such range in the set, or that case fails).
    pub tolerated_scale: Option<[f64; 2]>,
    /// For each link of `link_inertia_scale`, the range of its scale around the value
    /// nearest 1 over which every case passes (`None`: that case fails).
    pub tolerated_link_scales: Vec<(String, Option<[f64; 2]>)>,
}

impl RobustnessReport {
    /// Whether every case passes.
    pub fn all_pass(&self) -> bool {
        self.cases.iter().all(|c| c.passed)
    }

    /// The worst case.
    pub fn worst_case(&self) -> Option<&CaseResult> {
        self.cases.get(self.worst)
    }
}

fn invalid(key: &str, message: impl Into<String>) -> ScenarioError {
    ScenarioError::Invalid {
        key: key.to_owned(),
        message: message.into(),
    }
}

fn check_range(key: &str, r: [f64; 2], positive: bool) -> Result<(), ScenarioError> {
    let [lo, hi] = r;
    let ok_lo = if positive { lo > 0.0 } else { lo >= 0.0 };
    if !(lo.is_finite() && hi.is_finite() && ok_lo && lo <= hi) {
        return Err(invalid(
            key,
            format!(
                "[{lo}, {hi}] must be finite with {} lower <= upper",
                if positive { "0 <" } else { "0 <=" }
            ),
        ));
    }
    Ok(())
}

/// Checks the uncertainty set's keys.
///
/// # Errors
/// [`ScenarioError::Invalid`] naming the key.
pub fn validate(u: &UncertaintySpec) -> Result<(), ScenarioError> {
    if let Some(p) = &u.payload {
        check_range("uncertainty.payload.mass", p.mass, false)?;
        Payload::rigid_body(p.link.clone(), p.mass[1], p.com, p.inertia)
            .check()
            .map_err(|e| invalid("uncertainty.payload", e.to_string()))?;
    }
    if let Some(r) = u.inertia_scale {
        check_range("uncertainty.inertia_scale", r, true)?;
    }
    for (link, r) in &u.link_inertia_scale {
        check_range(&format!("uncertainty.link_inertia_scale.{link}"), *r, true)?;
    }
    if u.points == 0 {
        return Err(invalid("uncertainty.points", "must be >= 1"));
    }
    if !(u.tolerance.is_finite() && u.tolerance > 0.0) {
        return Err(invalid(
            "uncertainty.tolerance",
            "must be finite and > 0 (rad)",
        ));
    }
    if !(0.0..=1.0).contains(&u.max_bound_share) {
        return Err(invalid("uncertainty.max_bound_share", "must lie in [0, 1]"));
    }
    let axes = usize::from(u.payload.is_some())
        + usize::from(u.inertia_scale.is_some())
        + u.link_inertia_scale.len();
    if axes == 0 {
        return Err(invalid(
            "uncertainty",
            "declares no range (payload, inertia_scale or link_inertia_scale)",
        ));
    }
    let count = match u.sampling {
        SamplingSpec::Random => Some(u.points),
        SamplingSpec::Grid => u32::try_from(axes)
            .ok()
            .and_then(|a| u.points.checked_pow(a)),
    };
    match count {
        Some(c) if c <= MAX_CASES => Ok(()),
        _ => Err(invalid(
            "uncertainty.points",
            format!("the set would have more than {MAX_CASES} cases"),
        )),
    }
}

/// SplitMix64: a small, reproducible generator for random sampling.
struct SplitMix(u64);

impl SplitMix {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The cases of the set: the grid's combinations (payload fastest) or the random samples.
///
/// # Errors
/// As [`validate`].
pub fn cases(u: &UncertaintySpec) -> Result<Vec<Case>, ScenarioError> {
    validate(u)?;
    let mut ranges: Vec<[f64; 2]> = Vec::new();
    if let Some(p) = &u.payload {
        ranges.push(p.mass);
    }
    if let Some(r) = u.inertia_scale {
        ranges.push(r);
    }
    ranges.extend(u.link_inertia_scale.values().copied());
    let points: Vec<Vec<f64>> = match u.sampling {
        SamplingSpec::Grid => {
            let per: Vec<Vec<f64>> = ranges
                .iter()
                .map(|&[lo, hi]| {
                    if u.points == 1 || hi <= lo {
                        vec![hi]
                    } else {
                        let step = (hi - lo) / (u.points - 1) as f64;
                        (0..u.points)
                            .map(|k| {
                                if k + 1 == u.points {
                                    hi
                                } else {
                                    lo + step * k as f64
                                }
                            })
                            .collect()
                    }
                })
                .collect();
            // Case k's value on each axis: k's digits in the axes' bases, the first axis
            // (the payload) fastest.
            let total: usize = per.iter().map(Vec::len).product();
            (0..total)
                .map(|k| {
                    let mut rest = k;
                    per.iter()
                        .map(|axis| {
                            let len = axis.len().max(1);
                            let v = axis.get(rest % len).copied().unwrap_or(f64::NAN);
                            rest /= len;
                            v
                        })
                        .collect()
                })
                .collect()
        }
        SamplingSpec::Random => {
            let mut rng = SplitMix(u.seed);
            (0..u.points)
                .map(|_| {
                    ranges
                        .iter()
                        .map(|&[lo, hi]| lo + (hi - lo) * rng.uniform())
                        .collect()
                })
                .collect()
        }
    };
    Ok(points
        .into_iter()
        .map(|v| {
            let mut it = v.into_iter();
            let payload_mass = u.payload.as_ref().and_then(|_| it.next());
            let inertia_scale = u.inertia_scale.and_then(|_| it.next());
            let link_scales = u
                .link_inertia_scale
                .keys()
                .zip(it)
                .map(|(k, x)| (k.clone(), x))
                .collect();
            Case {
                payload_mass,
                inertia_scale,
                link_scales,
            }
        })
        .collect())
}

/// Applies a case to a plant: the payload and the inertia scales (scales first, so that the
/// payload is not scaled).
///
/// # Errors
/// [`ScenarioError::Invalid`] naming the `uncertainty` key the plant refuses.
pub fn apply_case(
    u: &UncertaintySpec,
    case: &Case,
    plant: &mut AnyPlant,
) -> Result<(), ScenarioError> {
    let mut scales: Vec<(String, f64)> = case.link_scales.clone();
    if let Some(s) = case.inertia_scale {
        scales.push(("*".into(), s));
    }
    if !scales.is_empty() {
        scale_inertias(plant, &scales, "uncertainty.link_inertia_scale")?;
    }
    if let (Some(p), Some(m)) = (&u.payload, case.payload_mass) {
        add_payloads(plant, &[range_payload(p, m)], "uncertainty.payload")?;
    }
    Ok(())
}

fn range_payload(p: &crate::scenario::PayloadRangeSpec, mass: f64) -> Payload {
    let share = if p.mass[1] > 0.0 {
        mass / p.mass[1]
    } else {
        0.0
    };
    Payload::rigid_body(p.link.clone(), mass, p.com, p.inertia.map(|x| x * share))
}

fn uncertainty(scenario: &Scenario) -> Result<&UncertaintySpec, ScenarioError> {
    scenario.uncertainty.as_ref().ok_or_else(|| {
        invalid(
            "uncertainty",
            "is missing: robustness needs an [uncertainty] table",
        )
    })
}

/// Runs the scenario's controller over its uncertainty set, in order, calling
/// `progress(fraction)`; stops with [`SimError::Cancelled`] when `cancel` is set.
///
/// # Errors
/// [`ScenarioError`] naming the key when the scenario or the set is invalid (checked before
/// any run), or the cancellation. A case whose run fails (diverges) is a failed case, not an
/// error.
pub fn robustness(
    scenario: &Scenario,
    base: &Path,
    cancel: Option<&AtomicBool>,
    progress: &mut dyn FnMut(f64),
) -> Result<RobustnessReport, ScenarioError> {
    let results = robustness_cases(scenario, base, None, cancel, progress)?;
    report_of(scenario, base, results)
}

/// Runs the cases of the set with the given indices (into [`cases`]; `None`: every case),
/// in that order, as [`robustness`] runs them: the pieces of a distributed run (Python's
/// `satrise.robustness(..., client=...)`), put together by [`report_of`].
///
/// # Errors
/// As [`robustness`]; [`ScenarioError::Invalid`] with key `cases` for an index past the set.
pub fn robustness_cases(
    scenario: &Scenario,
    base: &Path,
    indices: Option<&[usize]>,
    cancel: Option<&AtomicBool>,
    progress: &mut dyn FnMut(f64),
) -> Result<Vec<CaseResult>, ScenarioError> {
    let u = uncertainty(scenario)?;
    let all = cases(u)?;
    let set: Vec<Case> = match indices {
        None => all,
        Some(ix) => ix
            .iter()
            .map(|&i| {
                all.get(i).cloned().ok_or_else(|| {
                    invalid(
                        "cases",
                        format!("index {i} is past the set's {} cases", all.len()),
                    )
                })
            })
            .collect::<Result<_, _>>()?,
    };
    let probe = scenario.build(base)?;
    if probe.external.is_some() {
        return Err(invalid(
            "simulation.engine",
            "robustness runs satrise's own simulator: use engine = \"rk4\"",
        ));
    }
    // Every case's plant is checked before the first run.
    let mut plants = Vec::with_capacity(set.len());
    for case in &set {
        let mut p = probe.plant.clone();
        apply_case(u, case, &mut p)?;
        plants.push(p);
    }
    let total = set.len().max(1);
    let mut out = Vec::with_capacity(set.len());
    for (k, (case, plant)) in set.into_iter().zip(plants).enumerate() {
        let mut built = scenario.build(base)?;
        built.plant = plant;
        // The monitor compares model and plant; it is off for the set's runs. What the
        // theorem needs and a case breaks is reported instead (Assumption 4, issue #15).
        built.options.monitor = false;
        let assumptions = failing_assumptions(&built);
        let mismatch = inertia_mismatch(&built);
        let mut sink = MemorySink::default();
        let mut case_progress = |f: f64| progress((k as f64 + f) / total as f64);
        let run = built.run_into(
            &mut sink,
            &mut RunControl {
                cancel,
                ..RunControl::new(&mut case_progress)
            },
        );
        let result = match run {
            Ok(r) => {
                let m = &r.metrics;
                let worst = m.rms_e1_joint.iter().copied().fold(0.0, f64::max);
                let ratio = m
                    .max_u
                    .iter()
                    .zip(&m.limit)
                    .map(|(u, l)| u / l)
                    .fold(0.0, f64::max);
                CaseResult {
                    case,
                    rms_e1: m.rms_e1,
                    rms_e1_joint: m.rms_e1_joint.clone(),
                    worst_joint_rms: worst,
                    bound_share: m.saturation_share,
                    max_torque_ratio: ratio,
                    passed: worst <= u.tolerance && m.saturation_share <= u.max_bound_share,
                    error: None,
                    assumptions,
                    inertia_mismatch: mismatch,
                }
            }
            Err(ScenarioError::Simulation(SimError::Cancelled { t })) => {
                return Err(ScenarioError::Simulation(SimError::Cancelled { t }));
            }
            Err(e) => CaseResult {
                case,
                rms_e1: f64::NAN,
                rms_e1_joint: Vec::new(),
                worst_joint_rms: f64::INFINITY,
                bound_share: f64::NAN,
                max_torque_ratio: f64::NAN,
                passed: false,
                error: Some(e.to_string()),
                assumptions,
                inertia_mismatch: mismatch,
            },
        };
        out.push(result);
    }
    progress(1.0);
    Ok(out)
}

/// The assumptions a case breaks and the model's inertia mismatch there.
pub type CaseAssumptions = (Vec<AssumptionFailure>, Option<f64>);

/// For each case of the set, in order: the assumptions it breaks and the model's inertia
/// mismatch, as [`robustness_cases`] records them (without running anything).
///
/// # Errors
/// As [`robustness`].
pub fn case_assumptions(
    scenario: &Scenario,
    base: &Path,
) -> Result<Vec<CaseAssumptions>, ScenarioError> {
    let u = uncertainty(scenario)?;
    let mut out = Vec::new();
    for case in cases(u)? {
        let mut built = scenario.build(base)?;
        apply_case(u, &case, &mut built.plant)?;
        out.push((failing_assumptions(&built), inertia_mismatch(&built)));
    }
    Ok(out)
}

/// The report of the whole set from its cases' results, in the set's order (as
/// [`robustness_cases`] with every index returns them).
///
/// # Errors
/// As [`validate`], or when the scenario cannot be built.
pub fn report_of(
    scenario: &Scenario,
    base: &Path,
    results: Vec<CaseResult>,
) -> Result<RobustnessReport, ScenarioError> {
    let u = uncertainty(scenario)?;
    validate(u)?;
    let threshold = scenario.build(base)?.options.metrics.saturation_threshold;
    Ok(report(u, threshold, results))
}

fn report(u: &UncertaintySpec, threshold: f64, cases: Vec<CaseResult>) -> RobustnessReport {
    let worst = cases
        .iter()
        .enumerate()
        .fold(None::<(usize, f64)>, |acc, (i, c)| {
            let w = if c.worst_joint_rms.is_nan() {
                f64::INFINITY
            } else {
                c.worst_joint_rms
            };
            match acc {
                Some((_, best)) if best >= w => acc,
                _ => Some((i, w)),
            }
        })
        .map_or(0, |(i, _)| i);
    let tolerated_payload = u.payload.as_ref().and_then(|_| {
        let mut values: Vec<f64> = cases.iter().filter_map(|c| c.case.payload_mass).collect();
        values.sort_by(f64::total_cmp);
        values.dedup();
        let passes = |v: f64| {
            cases
                .iter()
                .filter(|c| c.case.payload_mass == Some(v))
                .all(|c| c.passed)
        };
        values.iter().take_while(|v| passes(**v)).last().copied()
    });
    let tolerated_scale = u
        .inertia_scale
        .and_then(|_| tolerated_range(&cases, |c| c.inertia_scale));
    let tolerated_link_scales = u
        .link_inertia_scale
        .keys()
        .map(|link| {
            let range = tolerated_range(&cases, |c| {
                c.link_scales
                    .iter()
                    .find(|(l, _)| l == link)
                    .map(|(_, s)| *s)
            });
            (link.clone(), range)
        })
        .collect();
    RobustnessReport {
        tolerance: u.tolerance,
        max_bound_share: u.max_bound_share,
        saturation_threshold: threshold,
        cases,
        worst,
        tolerated_payload,
        tolerated_scale,
        tolerated_link_scales,
    }
}

/// The range of the factor `value` around its value nearest 1 over which every case passes
/// (every case sharing a value must pass), `None` when the case nearest 1 fails.
fn tolerated_range(cases: &[CaseResult], value: impl Fn(&Case) -> Option<f64>) -> Option<[f64; 2]> {
    let mut values: Vec<f64> = cases.iter().filter_map(|c| value(&c.case)).collect();
    values.sort_by(f64::total_cmp);
    values.dedup();
    let passes = |v: f64| {
        cases
            .iter()
            .filter(|c| value(&c.case) == Some(v))
            .all(|c| c.passed)
    };
    let start = (0..values.len()).min_by(|&a, &b| {
        let d = |i: usize| values.get(i).map_or(f64::INFINITY, |v| (v - 1.0).abs());
        d(a).total_cmp(&d(b))
    })?;
    if !passes(*values.get(start)?) {
        return None;
    }
    let (mut lo, mut hi) = (start, start);
    while lo > 0 && values.get(lo - 1).is_some_and(|v| passes(*v)) {
        lo -= 1;
    }
    while values.get(hi + 1).is_some_and(|v| passes(*v)) {
        hi += 1;
    }
    Some([*values.get(lo)?, *values.get(hi)?])
}

fn case_label(c: &Case) -> String {
    let mut parts = Vec::new();
    if let Some(m) = c.payload_mass {
        parts.push(format!("payload {m:.3} kg"));
    }
    if let Some(s) = c.inertia_scale {
        parts.push(format!("inertia x{s:.3}"));
    }
    for (l, s) in &c.link_scales {
        parts.push(format!("{l} x{s:.3}"));
    }
    parts.join(", ")
}

/// The report as text: the verdict, the worst case and the tolerated range.
pub fn summary(r: &RobustnessReport) -> String {
    let mut s = String::new();
    let passed = r.cases.iter().filter(|c| c.passed).count();
    let _ = writeln!(
        s,
        "robustness: {passed} of {} cases pass (largest per-joint RMS e1 <= {:e} rad and time near the torque bound (>= {}%) <= {}%)",
        r.cases.len(),
        r.tolerance,
        100.0 * r.saturation_threshold,
        100.0 * r.max_bound_share
    );
    if let Some(w) = r.worst_case() {
        let _ = writeln!(
            s,
            "worst case: {}: largest per-joint RMS e1 {:.3e} rad, RMS ||e1|| {:.3e} rad, time near the bound {:.2}%, max |u_i|/gamma1_i {:.3}{}",
            case_label(&w.case),
            w.worst_joint_rms,
            w.rms_e1,
            100.0 * w.bound_share,
            w.max_torque_ratio,
            w.error
                .as_ref()
                .map_or(String::new(), |e| format!(" ({e})"))
        );
    }
    if r.cases.iter().any(|c| c.case.payload_mass.is_some()) {
        let _ = writeln!(
            s,
            "tolerated payload: {}",
            r.tolerated_payload
                .map_or("none (the lightest case fails)".into(), |m| format!(
                    "up to {m:.3} kg"
                ))
        );
    }
    if r.cases.iter().any(|c| c.case.inertia_scale.is_some()) {
        let _ = writeln!(
            s,
            "tolerated inertia scale: {}",
            r.tolerated_scale
                .map_or("none".into(), |[a, b]| format!("{a:.3} to {b:.3}"))
        );
    }
    for (link, range) in &r.tolerated_link_scales {
        let _ = writeln!(
            s,
            "tolerated inertia scale of {link}: {}",
            range.map_or("none".into(), |[a, b]| format!("{a:.3} to {b:.3}"))
        );
    }
    let _ = write!(s, "{}", assumption_line(r));
    let _ = writeln!(s, "verdict: {}", if r.all_pass() { "PASS" } else { "FAIL" });
    s
}

/// The line saying which of the paper's assumptions the set's cases break (empty when none
/// does): each case whose model differs from its plant breaks Assumption 4, so the
/// conditions (23)-(26) guarantee nothing there and the runs are the verdict.
fn assumption_line(r: &RobustnessReport) -> String {
    let mut numbers: Vec<(u8, &'static str)> = r
        .cases
        .iter()
        .flat_map(|c| c.assumptions.iter().map(|a| (a.number, a.statement)))
        .collect();
    numbers.sort_unstable();
    numbers.dedup();
    let mut s = String::new();
    for (number, statement) in numbers {
        let failing: Vec<&CaseResult> = r
            .cases
            .iter()
            .filter(|c| c.assumptions.iter().any(|a| a.number == number))
            .collect();
        let worst = failing
            .iter()
            .filter_map(|c| c.inertia_mismatch)
            .fold(0.0_f64, f64::max);
        let extent = if number == 4 && worst > 0.0 {
            format!(
                " (the model's M differs from the plant's by up to {:.1}%)",
                100.0 * worst
            )
        } else {
            String::new()
        };
        let _ = writeln!(
            s,
            "Assumption {number} ({statement}) does not hold in {} of {} cases{extent}: the conditions (23)-(26) guarantee nothing there, the runs are the verdict",
            failing.len(),
            r.cases.len()
        );
    }
    s
}

/// The table as CSV, one row per case.
pub fn table_csv(r: &RobustnessReport) -> String {
    let mut s = String::from("case,payload_mass,inertia_scale");
    let links: Vec<String> = r
        .cases
        .first()
        .map(|c| c.case.link_scales.iter().map(|(l, _)| l.clone()).collect())
        .unwrap_or_default();
    let n = r
        .cases
        .iter()
        .map(|c| c.rms_e1_joint.len())
        .max()
        .unwrap_or(0);
    for l in &links {
        let _ = write!(s, ",scale_{l}");
    }
    s.push_str(",rms_norm_e1,worst_joint_rms_e1");
    for j in 0..n {
        let _ = write!(s, ",rms_e1_{j}");
    }
    s.push_str(",bound_share,max_torque_ratio,passed,error,failing_assumptions\n");
    let opt = |x: Option<f64>| x.map_or(String::new(), |v| v.to_string());
    for (k, c) in r.cases.iter().enumerate() {
        let _ = write!(
            s,
            "{k},{},{}",
            opt(c.case.payload_mass),
            opt(c.case.inertia_scale)
        );
        for (_, v) in &c.case.link_scales {
            let _ = write!(s, ",{v}");
        }
        let _ = write!(s, ",{},{}", c.rms_e1, c.worst_joint_rms);
        for j in 0..n {
            let _ = write!(s, ",{}", opt(c.rms_e1_joint.get(j).copied()));
        }
        let failing: Vec<String> = c.assumptions.iter().map(ToString::to_string).collect();
        let _ = writeln!(
            s,
            ",{},{},{},\"{}\",\"{}\"",
            c.bound_share,
            c.max_torque_ratio,
            c.passed,
            c.error.as_deref().unwrap_or("").replace('"', "'"),
            failing.join("; ").replace('"', "'")
        );
    }
    s
}

/// The plot: largest per-joint RMS e1 and time near the bound against the first uncertain
/// parameter (payload mass, else the inertia scale, else the first link's scale), the
/// thresholds dashed; cases sharing that value are drawn as the worst of them.
///
/// # Errors
/// When the file cannot be written.
pub fn write_plot(r: &RobustnessReport, path: &Path) -> std::io::Result<()> {
    let (label, x): (String, Vec<f64>) = match r.cases.first().map(|c| &c.case) {
        Some(c) if c.payload_mass.is_some() => (
            "payload mass (kg)".into(),
            r.cases
                .iter()
                .map(|c| c.case.payload_mass.unwrap_or(f64::NAN))
                .collect(),
        ),
        Some(c) if c.inertia_scale.is_some() => (
            "inertia scale".into(),
            r.cases
                .iter()
                .map(|c| c.case.inertia_scale.unwrap_or(f64::NAN))
                .collect(),
        ),
        Some(c) if !c.link_scales.is_empty() => (
            format!(
                "inertia scale of {}",
                c.link_scales.first().map_or("", |l| l.0.as_str())
            ),
            r.cases
                .iter()
                .map(|c| c.case.link_scales.first().map_or(f64::NAN, |l| l.1))
                .collect(),
        ),
        _ => ("case".into(), Vec::new()),
    };
    let mut points: Vec<(f64, f64, f64)> = Vec::new();
    for (xi, c) in x.iter().zip(&r.cases) {
        let (e, b) = (c.worst_joint_rms, c.bound_share);
        match points.iter_mut().find(|p| p.0.total_cmp(xi).is_eq()) {
            Some(p) => {
                p.1 = p.1.max(e);
                p.2 = p.2.max(b);
            }
            None => points.push((*xi, e, b)),
        }
    }
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    let xs: Vec<f64> = points.iter().map(|p| p.0).collect();
    let es: Vec<f64> = points.iter().map(|p| p.1).collect();
    let bs: Vec<f64> = points.iter().map(|p| 100.0 * p.2).collect();
    Figure::new("Robustness over the uncertainty set")
        .xlabel(label)
        .subplot("largest per-joint RMS e1 (rad)")
        .line("worst case at this value", &xs, &es)
        .hline("tolerance", r.tolerance)
        .subplot("time near the torque bound (%)")
        .line("worst case at this value", &xs, &bs)
        .hline("largest share that passes", 100.0 * r.max_bound_share)
        .write_svg(path)
}

/// What [`design`] chose.
#[derive(Debug, Clone)]
pub struct Design {
    /// The candidates tried, in order, with their reports: a description and the report.
    pub tried: Vec<(String, RobustnessReport)>,
    /// The scenario with the chosen model and gains (`None`: no candidate passes).
    pub scenario: Option<Scenario>,
    /// The chosen candidate's description.
    pub chosen: Option<String>,
    /// Why no candidate passes, when none does.
    pub impossible: Option<String>,
    /// The bounds (2), (22) over the whole set ([`set_bounds`]), when they could be estimated.
    pub set_bounds: Option<Bounds<f64>>,
    /// The gains designed for [`Design::set_bounds`] and the scenario's torque limits
    /// (`None`: see [`Design::gains_error`]).
    pub set_gains: Option<Gains<f64, Dyn>>,
    /// Why no gains were designed for the set, when none were.
    pub gains_error: Option<String>,
}

/// The model candidates: nominal, upper (the heaviest payload and the largest inertia scale
/// of the set in the model), and the nominal model's `M` scaled by 1.5, 2, 3 and 4.
fn candidates(scenario: &Scenario) -> Vec<(String, Scenario)> {
    let mut out = vec![("nominal model".to_string(), scenario.clone())];
    if let Some(u) = &scenario.uncertainty {
        let mut upper = scenario.clone();
        if let Some(p) = &u.payload {
            upper.payloads.push(PayloadSpec {
                link: p.link.clone(),
                mass: p.mass[1],
                com: p.com,
                inertia: p.inertia,
                on: PayloadTarget::Model,
            });
        }
        if let Some([_, hi]) = u.inertia_scale {
            upper.model.inertia_scale *= hi;
        }
        out.push((
            "upper model (heaviest payload, largest scale)".to_string(),
            upper,
        ));
    }
    for s in [1.5, 2.0, 3.0, 4.0] {
        let mut c = scenario.clone();
        c.model.inertia_scale *= s;
        out.push((format!("model M scaled by {s}"), c));
    }
    out
}

/// The bounds (2), (22) over the whole uncertainty set: the smallest `m_lower` and the
/// largest `zeta_Nd1`, `zeta_Nd2` of [`crate::admissible::scenario_bounds`] over the set's
/// plants (each case applied to the plant), so that the bounds of `Nd` and `Nd'` cover the
/// worst case of the set; `safety` as there.
///
/// # Errors
/// As [`robustness`]; [`ScenarioError::Invalid`] with key `uncertainty` when `M(q)` of a
/// case cannot be sampled.
pub fn set_bounds(
    scenario: &Scenario,
    base: &Path,
    safety: f64,
) -> Result<Bounds<f64>, ScenarioError> {
    let u = uncertainty(scenario)?;
    let mut out: Option<Bounds<f64>> = None;
    for (k, case) in cases(u)?.iter().enumerate() {
        let mut built = scenario.build(base)?;
        apply_case(u, case, &mut built.plant)?;
        let b = crate::admissible::scenario_bounds(&built, safety).ok_or_else(|| {
            invalid(
                "uncertainty",
                format!("cannot sample M(q) of case {k} ({})", case_label(case)),
            )
        })?;
        out = Some(match out {
            None => b,
            Some(o) => Bounds {
                m_lower: o.m_lower.min(b.m_lower),
                zeta_nd1: o.zeta_nd1.max(b.zeta_nd1),
                zeta_nd2: o.zeta_nd2.max(b.zeta_nd2),
            },
        });
    }
    out.ok_or_else(|| invalid("uncertainty", "the set has no case"))
}

/// The gains designed for a set, or why there are none.
type SetGains = Result<Gains<f64, Dyn>, String>;

/// Gains for the set: the project's designer ([`satrise_core::design_gains`], default
/// [`DesignSpec`]) for [`set_bounds`] (safety [`crate::admissible::SAFETY`]) and the
/// scenario's torque limits `gamma1`. `Err` says why there are none (not a saturated RISE
/// controller of the derived or printed law, or the designer's [`satrise_core::GainError`]).
fn design_set_gains(
    scenario: &Scenario,
    base: &Path,
) -> Result<(Bounds<f64>, SetGains), ScenarioError> {
    let bounds = set_bounds(scenario, base, crate::admissible::SAFETY)?;
    if !designable(scenario) {
        return Ok((
            bounds,
            Err(
                "the designer designs gains of a satrise controller of the derived or printed law"
                    .into(),
            ),
        ));
    }
    let built = scenario.build(base)?;
    let Some(gamma1) = built
        .controller
        .satrise()
        .map(|c| c.gains().gamma1().clone())
    else {
        return Ok((
            bounds,
            Err("the controller is not a satrise controller".into()),
        ));
    };
    let gains = design_gains(gamma1, &DesignSpec::new(bounds))
        .map(|d| d.gains)
        .map_err(|e| e.to_string());
    Ok((bounds, gains))
}

/// Whether the designer designs the scenario's controller: saturated RISE of the derived or
/// printed law (the authors' 2014 law has other gains).
fn designable(scenario: &Scenario) -> bool {
    let c = &scenario.controller;
    c.kind == ControllerKind::Satrise && c.law != Some(LawSpec::Authors2014)
}

/// `scenario` with the controller's gains set to `g` (alpha3 and gamma2 one number when every
/// joint has the same).
#[allow(clippy::float_cmp)] // exactly equal: one value broadcast
fn with_gains(scenario: &Scenario, g: &Gains<f64, Dyn>) -> Scenario {
    let mut s = scenario.clone();
    let c = &mut s.controller;
    c.alpha1 = Some(g.alpha1());
    c.alpha2 = Some(g.alpha2());
    c.alpha3 = Some(if g.alpha3_min() == g.alpha3_max() {
        PerJoint::One(g.alpha3_min())
    } else {
        PerJoint::Each(g.alpha3().as_slice().to_vec())
    });
    c.gamma1 = Some(PerJoint::Each(g.gamma1().as_slice().to_vec()));
    c.gamma2 = Some(if g.gamma2_min() == g.gamma2_max() {
        PerJoint::One(g.gamma2_min())
    } else {
        PerJoint::Each(g.gamma2().as_slice().to_vec())
    });
    c.beta = Some(g.beta());
    s
}

/// Picks the controller's model and gains so that the whole uncertainty set passes,
/// verified by [`robustness`]: each model of nominal, upper and scaled (1.5, 2, 3, 4), in
/// that order, with the scenario's gains; then each again with the gains designed for the
/// whole set ([`set_bounds`]: the bounds of `Nd`, `Nd'` cover the worst case of the set;
/// the torque limits gamma1 kept); the first pair that passes. When none does, says why
/// ([`Design::impossible`]): some case needs more than its torque bound along the desired
/// trajectory, or the designer finds no gains for the set's bounds within the torque limits.
///
/// # Errors
/// As [`robustness`].
pub fn design(
    scenario: &Scenario,
    base: &Path,
    cancel: Option<&AtomicBool>,
    progress: &mut dyn FnMut(f64),
) -> Result<Design, ScenarioError> {
    let list = candidates(scenario);
    let (bounds, gains) = design_set_gains(scenario, base)?;
    let (set_gains, gains_error) = match gains {
        Ok(g) => (Some(g), None),
        Err(e) => (None, Some(e)),
    };
    // Every model with the scenario's gains first (no new gains when a model suffices),
    // then every model with the gains designed for the set.
    let mut pairs: Vec<(String, Scenario)> = Vec::new();
    if let Some(g) = &set_gains {
        for (name, candidate) in &list {
            pairs.push((
                format!("{name}, gains designed for the set"),
                with_gains(candidate, g),
            ));
        }
    }
    pairs.splice(0..0, list);
    let total = pairs.len();
    let mut tried = Vec::new();
    for (k, (name, candidate)) in pairs.into_iter().enumerate() {
        let mut p = |f: f64| progress((k as f64 + f) / total as f64);
        let r = robustness(&candidate, base, cancel, &mut p)?;
        let pass = r.all_pass();
        tried.push((name.clone(), r));
        if pass {
            progress(1.0);
            return Ok(Design {
                tried,
                scenario: Some(candidate),
                chosen: Some(name),
                impossible: None,
                set_bounds: Some(bounds),
                set_gains,
                gains_error,
            });
        }
    }
    let need = required_torque_ratio(scenario, base)?;
    let impossible = Some(match &gains_error {
        _ if need > 1.0 => format!(
            "impossible with these torque limits: a case of the set needs {:.0}% of gamma1 along the desired trajectory",
            100.0 * need
        ),
        Some(e) if designable(scenario) => format!(
            "impossible with these torque limits: the designer finds no gains for the set's bounds (m_lower = {:.4}, zeta_Nd1 = {:.3}, zeta_Nd2 = {:.3}): {e}; no candidate model passes with the scenario's gains",
            bounds.m_lower, bounds.zeta_nd1, bounds.zeta_nd2
        ),
        _ => format!(
            "no candidate model passes, although the set needs at most {:.0}% of gamma1 along the desired trajectory, with the scenario's gains nor with gains designed for the set: try a looser tolerance",
            100.0 * need
        ),
    });
    Ok(Design {
        tried,
        scenario: None,
        chosen: None,
        impossible,
        set_bounds: Some(bounds),
        set_gains,
        gains_error,
    })
}

/// The largest `|tau_i| / gamma1_i` over the set's plants and 1,000 points of the desired
/// trajectory, `tau` the inverse dynamics.
fn required_torque_ratio(scenario: &Scenario, base: &Path) -> Result<f64, ScenarioError> {
    use crate::plant::Plant as _;
    use crate::trajectory::{Trajectory as _, TrajectorySample};
    let u = uncertainty(scenario)?;
    let built = scenario.build(base)?;
    let limit = built
        .controller
        .satrise()
        .map(|c| c.gains().gamma1().clone())
        .ok_or_else(|| invalid("controller.kind", "the designer needs a satrise controller"))?;
    let n = built.plant.dof();
    let mut sample = TrajectorySample::new(n);
    let mut worst = 0.0f64;
    for case in cases(u)? {
        let mut plant = built.plant.clone();
        apply_case(u, &case, &mut plant)?;
        let mut ws = plant.workspace();
        let mut tau = nalgebra::DVector::zeros(n);
        for k in 0..=1000 {
            let t = built.options.duration * f64::from(k) / 1000.0;
            built.trajectory.eval(t, &mut sample);
            plant.inverse_dynamics(&mut ws, &sample.q, &sample.qd, &sample.qdd, &mut tau);
            for (x, l) in tau.iter().zip(limit.iter()) {
                worst = worst.max(x.abs() / l);
            }
        }
    }
    Ok(worst)
}

/// The scenario file at `path` without needing a `[controller]` table: a placeholder
/// satrise controller stands in when there is none (for `satrise gains --effort-limits`,
/// which takes gamma1 from the URDF and designs the gains itself).
///
/// # Errors
/// [`ScenarioError::Io`] or [`ScenarioError::Parse`].
pub fn without_controller(path: &Path) -> Result<Scenario, ScenarioError> {
    let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    let mut table: toml::Table = text
        .parse()
        .map_err(|e: toml::de::Error| ScenarioError::Parse(e.to_string()))?;
    if !table.contains_key("controller") {
        let placeholder: toml::Table =
            "alpha1 = 1.0\nalpha2 = 1.0\nalpha3 = 1.0\ngamma1 = 1.0\ngamma2 = 1.0\nbeta = 1.0\n"
                .parse()
                .map_err(|e: toml::de::Error| ScenarioError::Parse(e.to_string()))?;
        table.insert("controller".into(), toml::Value::Table(placeholder));
    }
    toml::Value::Table(table)
        .try_into()
        .map_err(|e: toml::de::Error| ScenarioError::Parse(e.to_string()))
}
