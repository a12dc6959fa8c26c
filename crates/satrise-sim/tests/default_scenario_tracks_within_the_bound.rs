//! The embedded default scenario: the bound holds at every sample, RMS e1 over the last third
//! is below 1e-3 rad, the torque saturates during the transient; sampled and continuous modes
//! agree as the period shrinks; a too-small beta is reported as violating (26).
#![allow(
    clippy::needless_range_loop,
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::float_cmp,
    clippy::indexing_slicing
)]

use std::path::Path;

use satrise_core::Condition;
use satrise_sim::scenario::{ModeSpec, Scenario};
use satrise_sim::simulate::SimResult;

fn run(s: &Scenario) -> SimResult {
    s.build(Path::new(".")).unwrap().run(&mut |_| {}).unwrap()
}

#[test]
fn default_scenario_tracks_saturates_and_never_exceeds_the_bound() {
    let s = Scenario::default_scenario().unwrap();
    let r = run(&s);
    let m = &r.metrics;
    assert_eq!(m.bound_violations, 0);
    let gamma1 = [30.0, 8.0];
    for k in 0..r.log.len() {
        for i in 0..2 {
            assert!(
                r.log.u[k * 2 + i].abs() <= gamma1[i],
                "sample {k}: |u_{i}| above the bound"
            );
        }
    }
    assert!(m.rms_e1 < 1e-3, "RMS e1 over the last third = {}", m.rms_e1);
    assert!(m.saturation_share > 0.0, "no saturation");
    let last = m.last_saturated.expect("saturation in the transient");
    assert!(last < 2.0, "saturation must be a transient, last at {last}");
    assert_eq!(
        m.max_u,
        vec![30.0, 8.0],
        "the bound is reached, not exceeded"
    );
}

#[test]
fn sampled_mode_converges_to_continuous_mode_as_the_period_shrinks() {
    let mut s = Scenario::default_scenario().unwrap();
    s.simulation.duration = 2.0;
    s.simulation.monitor = false;
    let mut c = s.clone();
    c.simulation.mode = ModeSpec::Continuous;
    c.simulation.period = 1e-4;
    let reference = run(&c);
    let mut errors = vec![];
    for (period, substeps) in [(4e-3, 40), (2e-3, 20), (1e-3, 10), (5e-4, 5)] {
        let mut p = s.clone();
        p.simulation.period = period;
        p.simulation.substeps = substeps;
        let r = run(&p);
        // Compare q at the common times t = 0, 0.1, ..., 2.0.
        let mut err: f64 = 0.0;
        for j in 0..=20 {
            let t = f64::from(j) * 0.1;
            let k = (t / period).round() as usize;
            let kr = (t / 1e-4).round() as usize;
            for i in 0..2 {
                err = err.max((r.log.q[k * 2 + i] - reference.log.q[kr * 2 + i]).abs());
            }
        }
        errors.push(err);
    }
    eprintln!("max |q_sampled - q_continuous| for T = 4, 2, 1, 0.5 ms: {errors:?}");
    for w in errors.windows(2) {
        assert!(w[1] < 0.8 * w[0], "no convergence: {errors:?}");
    }
}

#[test]
fn monitor_reports_a_too_small_beta_as_violating_26() {
    let mut s = Scenario::default_scenario().unwrap();
    s.simulation.duration = 5.0;
    let good = run(&s).monitor.unwrap();
    let beta_ok = good.conditions.unwrap();
    assert!(
        beta_ok.get(Condition::Beta).unwrap().holds(),
        "default gains satisfy (26)"
    );
    assert!(
        good.p_nonnegative,
        "P >= 0 with (26) satisfied, min P = {:?}",
        good.p_min
    );
    s.controller.beta = Some(0.5);
    let bad = run(&s).monitor.unwrap();
    let c = bad.conditions.unwrap();
    assert!(!c.get(Condition::Beta).unwrap().holds());
    assert!(!c.all_hold());
    assert!(!bad.consistent());
}
