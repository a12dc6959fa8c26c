//! `satrise compare`: every controller of a scenario on the same plant, trajectory,
//! disturbance and torque limits, with a table of measured metrics and an overlay plot.

use std::fmt::Write as _;
use std::path::Path;
use std::sync::atomic::AtomicBool;

use crate::plot::Figure;
use crate::scenario::{Built, Scenario, ScenarioError};
use crate::simulate::{RunControl, SimResult};
use crate::sink::MemorySink;

/// The measured outcome of one controller.
#[derive(Debug, Clone)]
pub struct CompareRow {
    /// The controller's name.
    pub name: String,
    /// The run (log, metrics; monitor for SatRISE).
    pub result: SimResult,
    /// Max over joints of how far `e1_i` passes zero against its initial sign (rad).
    pub overshoot: f64,
    /// First time after which `max_i |e1_i|` stays below the settling band (s), if ever.
    pub settling_time: Option<f64>,
}

/// The settling band: 2 % of the largest initial error, at least 1e-3 rad.
pub fn settling_band(initial_error: f64) -> f64 {
    (0.02 * initial_error).max(1e-3)
}

fn overshoot_and_settling(r: &SimResult) -> (f64, Option<f64>) {
    let log = &r.log;
    let n = log.dof;
    let e0: Vec<f64> = log.e1.iter().take(n).copied().collect();
    let band = settling_band(e0.iter().fold(0.0_f64, |a, e| a.max(e.abs())));
    let mut overshoot = 0.0_f64;
    let mut settled: Option<f64> = None;
    for (k, t) in log.t.iter().enumerate() {
        let row = log.e1.iter().skip(k * n).take(n);
        let mut worst = 0.0_f64;
        for (e, e_init) in row.zip(e0.iter()) {
            if *e_init != 0.0 {
                overshoot = overshoot.max(-e_init.signum() * e);
            }
            worst = worst.max(e.abs());
        }
        if worst > band {
            settled = None;
        } else if settled.is_none() {
            settled = Some(*t);
        }
    }
    (overshoot, settled)
}

/// Runs `scenario.controller` and every entry of `scenario.baselines`.
///
/// # Errors
/// The first [`ScenarioError`] (a failed run of one controller is an error too: the
/// comparison would be incomplete).
pub fn compare(scenario: &Scenario, base: &Path) -> Result<Vec<CompareRow>, ScenarioError> {
    run_all(build_all(scenario, base)?)
}

/// Builds `scenario.controller` and every entry of `scenario.baselines` on the scenario's
/// plant, trajectory, disturbance and limits, in that order (nothing runs yet).
///
/// # Errors
/// The first [`ScenarioError`].
pub fn build_all(scenario: &Scenario, base: &Path) -> Result<Vec<Built>, ScenarioError> {
    let main = scenario.build_with(base, &scenario.controller)?;
    std::iter::once(Ok(main))
        .chain(scenario.baselines.iter().enumerate().map(|(i, spec)| {
            scenario
                .build_with(base, spec)
                .map_err(|e| baseline_error(e, i))
        }))
        .collect()
}

/// An error of `baselines[i]` under its own key: the controller's builder names
/// `controller.<key>`, and its gain errors name no table at all.
fn baseline_error(e: ScenarioError, i: usize) -> ScenarioError {
    let table = format!("baselines[{i}]");
    match e {
        ScenarioError::Invalid { key, message } => ScenarioError::Invalid {
            key: key
                .strip_prefix("controller")
                .map_or(key.clone(), |rest| format!("{table}{rest}")),
            message,
        },
        ScenarioError::Gains(g) => ScenarioError::Invalid {
            key: table,
            message: g.to_string(),
        },
        other => other,
    }
}

/// Runs each of `builds` (from [`build_all`]) and measures it.
///
/// # Errors
/// The first run that fails.
pub fn run_all(builds: Vec<Built>) -> Result<Vec<CompareRow>, ScenarioError> {
    run_all_with(builds, None, &mut |_| {})
}

/// [`run_all`] that stops when `cancel` is set and calls `progress(runs_done)` after each
/// run.
///
/// # Errors
/// The first run that fails ([`crate::simulate::SimError::Cancelled`] when cancelled).
pub fn run_all_with(
    builds: Vec<Built>,
    cancel: Option<&AtomicBool>,
    progress: &mut dyn FnMut(usize),
) -> Result<Vec<CompareRow>, ScenarioError> {
    builds
        .into_iter()
        .enumerate()
        .map(|(i, mut built)| {
            let name = built.controller.name().to_string();
            let mut sink = MemorySink::default();
            let mut quiet = |_| {};
            let mut control = RunControl {
                cancel,
                ..RunControl::new(&mut quiet)
            };
            let report = built.run_into(&mut sink, &mut control)?;
            let result = SimResult::from_parts(report, sink);
            progress(i + 1);
            let (overshoot, settling_time) = overshoot_and_settling(&result);
            Ok(CompareRow {
                name,
                result,
                overshoot,
                settling_time,
            })
        })
        .collect()
}

fn ratio(max: &[f64], limit: &[f64]) -> f64 {
    max.iter()
        .zip(limit.iter())
        .map(|(m, l)| m / l)
        .fold(0.0, f64::max)
}

/// The comparison as a Markdown table (numbers as measured; the best value of each column
/// where "best" is unambiguous is marked in the last line).
pub fn table(rows: &[CompareRow]) -> String {
    let mut s = String::new();
    let window = rows.first().map_or(0.0, |r| r.result.metrics.window_start);
    let cutoff = rows
        .first()
        .map_or(0.0, |r| r.result.metrics.smoothness_cutoff);
    // Per-joint values joined, e.g. `412 / 35.1`.
    let joined = |v: &[f64], pct: bool| {
        v.iter()
            .map(|x| {
                if pct {
                    format!("{:.2}%", 100.0 * x)
                } else {
                    format!("{x:.3}")
                }
            })
            .collect::<Vec<_>>()
            .join(" / ")
    };
    let _ = writeln!(
        s,
        "| controller | RMS e1 after {window:.1} s (rad) | max e1 after {window:.1} s (rad) | overshoot (rad) | settling (s) | max cmd / limit | max applied / limit | time near limit | energy (N^2 m^2 s) | torque variation (N m/s) | RMS du/dt (N m/s) | power above {cutoff:.0} Hz | bound violations |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for r in rows {
        let m = &r.result.metrics;
        let settle = r
            .settling_time
            .map_or_else(|| "never".to_string(), |t| format!("{t:.3}"));
        let _ = writeln!(
            s,
            "| {} | {:.3e} | {:.3e} | {:.3e} | {} | {:.3} | {:.3} | {:.2}% | {:.1} | {} | {} | {} | {} |",
            r.name,
            m.rms_e1,
            m.max_e1,
            r.overshoot,
            settle,
            ratio(&m.max_u_commanded, &m.limit),
            ratio(&m.max_u, &m.limit),
            100.0 * m.saturation_share,
            m.control_energy,
            joined(&m.torque_variation, false),
            joined(&m.torque_rate_rms, false),
            joined(&m.torque_high_share, true),
            m.bound_violations
        );
    }
    let best = |f: &dyn Fn(&CompareRow) -> f64| {
        let min = rows.iter().map(f).fold(f64::INFINITY, f64::min);
        let names: Vec<&str> = rows
            .iter()
            .filter(|r| f(r).total_cmp(&min).is_eq())
            .map(|r| r.name.as_str())
            .collect();
        match names.len() {
            0 => "none".to_string(),
            k if k == rows.len() && k > 1 => "all equal".to_string(),
            _ => names.join(" and "),
        }
    };
    let _ = writeln!(
        s,
        "\nLowest RMS e1: {}; lowest max e1: {}; least overshoot: {}; fastest settling: {}; least energy: {}; smoothest torque (total variation over joints): {}.",
        best(&|r| r.result.metrics.rms_e1),
        best(&|r| r.result.metrics.max_e1),
        best(&|r| r.overshoot),
        best(&|r| r.settling_time.unwrap_or(f64::INFINITY)),
        best(&|r| r.result.metrics.control_energy),
        best(&|r| r.result.metrics.torque_variation.iter().sum()),
    );
    s
}

/// A series peaking above this many times the median peak of its panel is clipped there.
const CLIP_RATIO: f64 = 10.0;

/// An overlay plot: `e1`, `|e1|` (log) and `u` of every controller, per joint, with the
/// limit; a diverging controller's curves are clipped (legend: `(clipped)`).
///
/// # Errors
/// The I/O error of writing the file.
pub fn write_overlay(rows: &[CompareRow], path: &Path) -> std::io::Result<()> {
    let n = rows.first().map_or(0, |r| r.result.log.dof);
    let mut fig = Figure::new("Comparison: tracking error and torque").xlabel("t (s)");
    // Joints from 1 as in the paper; a diverging controller is clipped, not allowed to set
    // the axis (it would flatten every other curve).
    for i in 0..n {
        fig = fig.subplot(format!("e1_{} (rad)", i + 1));
        for r in rows {
            let log = &r.result.log;
            fig = fig.line(r.name.clone(), &log.t, &log.joint(&log.e1, i));
        }
        fig = fig.clip_outliers(CLIP_RATIO);
    }
    for i in 0..n {
        fig = fig.log_subplot(format!("|e1_{}| (rad, log)", i + 1));
        for r in rows {
            let log = &r.result.log;
            let abs: Vec<f64> = log.joint(&log.e1, i).iter().map(|e| e.abs()).collect();
            fig = fig.line(r.name.clone(), &log.t, &abs);
        }
    }
    for i in 0..n {
        fig = fig.subplot(format!("u_{} (N m)", i + 1));
        for r in rows {
            let log = &r.result.log;
            fig = fig.line(r.name.clone(), &log.t, &log.joint(&log.u, i));
        }
        if let Some(l) = rows.first().and_then(|r| r.result.metrics.limit.get(i)) {
            fig = fig.symmetric_bound(format!("limit_{}", i + 1), *l);
        }
        fig = fig.clip_outliers(CLIP_RATIO);
    }
    fig.write_svg(path)
}

/// The comparison as CSV (`compare.csv`): one row per controller with the table's numbers
/// unrounded (Rust's shortest round-trip form); per-joint columns `name_j` for joint `j`;
/// an empty `settling_time` when the run never settles.
pub fn csv(rows: &[CompareRow]) -> String {
    let n = rows.first().map_or(0, |r| r.result.metrics.limit.len());
    let mut s = String::from(
        "controller,rms_e1,max_e1,overshoot,settling_time,max_cmd_over_limit,max_applied_over_limit,saturation_share,control_energy",
    );
    for name in ["torque_variation", "torque_rate_rms", "torque_high_share"] {
        for j in 0..n {
            let _ = write!(s, ",{name}_{j}");
        }
    }
    s.push_str(",bound_violations\n");
    for r in rows {
        let m = &r.result.metrics;
        let settle = r.settling_time.map_or_else(String::new, |t| t.to_string());
        let _ = write!(
            s,
            "{},{},{},{},{},{},{},{},{}",
            r.name,
            m.rms_e1,
            m.max_e1,
            r.overshoot,
            settle,
            ratio(&m.max_u_commanded, &m.limit),
            ratio(&m.max_u, &m.limit),
            m.saturation_share,
            m.control_energy
        );
        for v in [
            &m.torque_variation,
            &m.torque_rate_rms,
            &m.torque_high_share,
        ] {
            for j in 0..n {
                let x = v.get(j).map_or_else(String::new, ToString::to_string);
                let _ = write!(s, ",{x}");
            }
        }
        let _ = writeln!(s, ",{}", m.bound_violations);
    }
    s
}
