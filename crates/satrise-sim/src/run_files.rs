//! What `satrise run` writes beside the log: `metrics.json`, the run's metrics and the
//! Lyapunov monitor's verdicts as JSON.
//!
//! The keys are those of the Python `SimResult.metrics` and `SimResult.monitor` dicts (the
//! monitor's series stay in `monitor.csv`/`monitor.npy`); a number that is not finite is
//! written as `null`, as JSON has no NaN.

use serde_json::{Value, json};

use crate::metrics::Metrics;
use crate::monitor::MonitorReport;
use crate::simulate::SimResult;

/// The run's metrics, and the monitor's verdicts when it ran, as one JSON object:
/// `{"scenario": name, "dof": n, "metrics": {...}, "monitor": {...} | null}`.
///
/// # Example
/// ```
/// use satrise_sim::scenario::Scenario;
/// let text = satrise_sim::scenario::DEFAULT_SCENARIO.replace("duration = 20.0", "duration = 0.2");
/// let r = Scenario::from_toml(&text)?.build(std::path::Path::new("."))?.run(&mut |_| {})?;
/// let json = satrise_sim::run_files::metrics_json("default", &r);
/// assert_eq!(json["metrics"]["bound_violations"], 0);
/// assert_eq!(json["monitor"]["conditions"]["all_hold"], true);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn metrics_json(scenario: &str, r: &SimResult) -> Value {
    json!({
        "scenario": scenario,
        "dof": r.log.dof,
        "metrics": metrics(&r.metrics),
        "monitor": r.monitor.as_ref().map(monitor),
    })
}

fn metrics(m: &Metrics) -> Value {
    json!({
        "window_start": m.window_start,
        "rms_e1": m.rms_e1,
        "max_e1": m.max_e1,
        "max_e1_overall": m.max_e1_overall,
        "saturation_share": m.saturation_share,
        "saturation_threshold": m.saturation_threshold,
        "last_saturated": m.last_saturated,
        "control_energy": m.control_energy,
        "bound_violations": m.bound_violations,
        "samples": m.samples,
        "smoothness_cutoff": m.smoothness_cutoff,
        "rms_e1_joint": m.rms_e1_joint,
        "max_e1_joint": m.max_e1_joint,
        "max_u": m.max_u,
        "max_u_commanded": m.max_u_commanded,
        "limit": m.limit,
        "torque_variation": m.torque_variation,
        "torque_rate_rms": m.torque_rate_rms,
        "torque_high_share": m.torque_high_share,
    })
}

fn monitor(r: &MonitorReport) -> Value {
    let conditions = r.conditions.as_ref().map(|c| {
        let checks: Vec<Value> = c
            .checks
            .iter()
            .map(|ch| {
                json!({
                    "condition": ch.condition.text(),
                    "lhs": ch.lhs,
                    "rhs": ch.rhs,
                    "holds": ch.holds(),
                })
            })
            .collect();
        json!({
            "all_hold": c.all_hold(),
            "hurwitz": c.hurwitz.holds(),
            "lambda": c.lambda,
            "gamma_a": c.gamma_a,
            "gamma_b": c.gamma_b,
            "uniform_gamma1": c.uniform_gamma1,
            "checks": checks,
        })
    });
    json!({
        "tolerance": r.tolerance,
        "p_min": r.p_min.0,
        "p_min_t": r.p_min.1,
        "p_nonnegative": r.p_nonnegative,
        "v_increase_max": r.v_increase_max.0,
        "v_increase_max_t": r.v_increase_max.1,
        "v_increases": r.v_increases,
        "first_v_increase": r.first_v_increase,
        "v_non_increasing": r.v_non_increasing,
        "v_increases_clamped": r.v_increases_clamped,
        "clamped_samples": r.clamped_samples,
        "m_upper": r.m_upper,
        "origin_rate": r.origin_rate,
        "m_lower": r.measured_bounds.m_lower,
        "zeta_nd1": r.measured_bounds.zeta_nd1,
        "zeta_nd2": r.measured_bounds.zeta_nd2,
        "zeta": r.zeta,
        "conditions": conditions,
        "consistent": r.consistent(),
        "certificate": r.certificate.as_ref().map(certificate),
    })
}

/// The certificate's verdict (`crate::monitor::CertificateVerdict`): `null` in `monitor`
/// when no joint has a certificate (or satrise was built without the `sdp` feature).
fn certificate(c: &crate::monitor::CertificateVerdict) -> Value {
    let joints: Vec<Value> = c
        .joints
        .iter()
        .map(|j| {
            j.as_ref().map_or(Value::Null, |j| {
                json!({
                    "x": j.x.row_iter().map(|r| r.iter().copied().collect::<Vec<f64>>()).collect::<Vec<_>>(),
                    "inertia": j.inertia,
                    "scale": j.scale,
                    "level": j.level,
                })
            })
        })
        .collect();
    json!({
        "formed": c.all_joints(),
        "joints": joints,
        "exact": c.exact,
        "p_kappa_nonnegative": c.p_kappa_nonnegative,
        "p_kappa_min": c.p_kappa_min.0,
        "p_kappa_min_t": c.p_kappa_min.1,
        "v_increase_max": c.v_increase_max.0,
        "v_increase_max_t": c.v_increase_max.1,
        "v_increases": c.v_increases,
        "v_increases_clamped": c.v_increases_clamped,
        "first_v_increase": c.first_v_increase,
        "v_non_increasing": c.v_non_increasing,
        "level": c.level,
        "inside_from": c.inside_from,
    })
}
