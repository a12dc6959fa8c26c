//! The large-offset scenario: SatRISE never exceeds its bound by construction, while the
//! clamped baselines' own commands exceed the limit (their clamp is active); every baseline
//! tracks the default scenario when the torque limits are generous. (The saturated PD is
//! bounded by its own tanh levels, `s_p + s_d <= limit`, so its clamp stays inactive by design.)
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::Path;

use satrise_sim::compare::compare;
use satrise_sim::scenario::{PerJoint, Scenario};

fn scenario(file: &str) -> Scenario {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    Scenario::from_file(&dir.join(file)).unwrap()
}

#[test]
fn large_offset_satrise_stays_within_its_bound_and_baselines_clamp() {
    let s = scenario("large_offset_tight_limits.toml");
    let rows = compare(&s, Path::new(".")).unwrap();
    assert_eq!(rows.len(), 6);
    let sat = &rows[0];
    assert_eq!(sat.name, "satrise");
    let m = &sat.result.metrics;
    assert_eq!(m.bound_violations, 0);
    for ((u, c), l) in m.max_u.iter().zip(&m.max_u_commanded).zip(&m.limit) {
        assert!(u <= l && c <= l, "SatRISE above its bound: {u} / {c} > {l}");
    }
    for r in rows.iter().skip(1).filter(|r| r.name != "saturated_pd") {
        let m = &r.result.metrics;
        let exceeded = m.max_u_commanded.iter().zip(&m.limit).any(|(c, l)| c > l);
        assert!(exceeded, "{}: the clamp never acted", r.name);
        assert!(m.bound_violations > 0, "{}", r.name);
        assert!(
            m.max_u.iter().zip(&m.limit).all(|(u, l)| u <= l),
            "{}: applied above the clamp",
            r.name
        );
    }
}

#[test]
fn every_baseline_tracks_the_default_scenario_with_generous_limits() {
    let mut s = Scenario::default_scenario().unwrap();
    s.simulation.monitor = false;
    for b in &mut s.baselines {
        b.limit = Some(PerJoint::One(500.0));
        if b.s_p.is_some() {
            b.s_p = Some(PerJoint::One(200.0));
            b.s_d = Some(PerJoint::One(100.0));
        }
    }
    let rows = compare(&s, Path::new(".")).unwrap();
    for r in rows.iter().skip(1) {
        let m = &r.result.metrics;
        eprintln!(
            "{}: max |e1| over the last third {:.3e} rad",
            r.name, m.max_e1
        );
        assert!(m.max_e1 < 2e-2, "{} does not track: {}", r.name, m.max_e1);
    }
}
