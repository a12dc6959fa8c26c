//! For n = 1..=7 joints a scenario runs on fixed-size vectors (`Const<N>`); the runtime-sized
//! (`Dyn`) path is the reference. Both give the same log, bit for bit, on every shipped
//! scenario and on random ones (every plant kind, controller, mode, sensor and delay), and the
//! same metrics and monitor verdicts.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::Path;

use proptest::prelude::*;
use satrise_sim::scenario::{Built, Scenario};
use satrise_sim::simulate::{RunControl, SimResult};
use satrise_sim::sink::MemorySink;

fn run(built: &mut Built, fixed: bool) -> Result<SimResult, String> {
    let mut sink = MemorySink::default();
    let mut quiet = |_| {};
    let mut control = RunControl::new(&mut quiet);
    let report = if fixed {
        built.run_into(&mut sink, &mut control)
    } else {
        built.run_into_dyn(&mut sink, &mut control)
    }
    .map_err(|e| e.to_string())?;
    Ok(SimResult::from_parts(report, sink))
}

/// Checks both paths agree; returns whether the run succeeded.
fn assert_same(scenario: &Scenario, base: &Path, what: &str) -> bool {
    let fixed = run(&mut scenario.build(base).unwrap(), true);
    let dynamic = run(&mut scenario.build(base).unwrap(), false);
    match (fixed, dynamic) {
        (Ok(a), Ok(b)) => {
            assert_eq!(a.log, b.log, "{what}: logs differ");
            assert_eq!(a.metrics, b.metrics, "{what}: metrics differ");
            // Compared through Debug (shortest round-trip floats): the certificate verdict holds
            // NaN for quantities it does not define, and NaN != NaN under PartialEq.
            assert_eq!(
                format!("{:?}", a.monitor),
                format!("{:?}", b.monitor),
                "{what}: monitor differs"
            );
            true
        }
        (Err(a), Err(b)) => {
            assert_eq!(a, b, "{what}: errors differ");
            false
        }
        (a, b) => panic!("{what}: fixed {:?} against dyn {:?}", a.err(), b.err()),
    }
}

#[test]
fn every_shipped_scenario_gives_the_same_log_on_both_paths() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut seen = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            continue;
        }
        let mut s = Scenario::from_file(&path).unwrap();
        // A few seconds cover the transient, the saturation and the switching.
        s.simulation.duration = s.simulation.duration.min(3.0);
        // A metric window set for the full run (tac2014_*.toml: from 20 s) inside the cut one.
        if let Some(w) = s.metrics.window_start.as_mut() {
            *w = w.min(0.5 * s.simulation.duration);
        }
        assert!(assert_same(&s, &dir, &path.display().to_string()));
        for spec in s.baselines.clone() {
            let mut b = s.clone();
            b.controller = spec;
            assert!(assert_same(
                &b,
                &dir,
                &format!("{} with a baseline", path.display())
            ));
        }
        seen += 1;
    }
    assert!(seen >= 7, "found {seen} scenarios");
}

/// A random scenario: a plant of 1 to 9 joints (two-link, pendulum, n-link, synthetic URDF
/// arm), random gains, offsets and limits, sampled or continuous, with or without sensor and
/// delay.
fn scenario(
    kind: u8,
    dof: usize,
    gains: (f64, f64, f64, f64, f64),
    q0: f64,
    mode: u8,
    sensor: bool,
    decimation: usize,
) -> String {
    let (a1, a3, g1, g2, beta) = gains;
    let (plant, n) = match kind {
        0 => ("kind = \"two_link\"".to_string(), 2),
        1 => (
            "kind = \"pendulum\"\nlength = 0.5\nmass = 1.2\nviscous = 0.3".to_string(),
            1,
        ),
        2 => {
            let links: Vec<String> = (0..dof)
                .map(|i| {
                    format!(
                        "{{ length = 0.4, mass = {:.2}, viscous = 0.2 }}",
                        1.5 - 0.1 * i as f64
                    )
                })
                .collect();
            (
                format!("kind = \"n_link\"\nlinks = [{}]", links.join(", ")),
                dof,
            )
        }
        _ => (format!("kind = \"synthetic_arm\"\ndof = {dof}"), dof),
    };
    let joints: Vec<String> = (0..n)
        .map(|i| {
            format!(
                "{{ kind = \"sine\", amplitude = 0.3, omega = {:.2}, start_rate = 0.5 }}",
                0.8 + 0.1 * i as f64
            )
        })
        .collect();
    let dist: Vec<String> = (0..n)
        .map(|i| {
            format!(
                "[{{ kind = \"sine\", amplitude = 0.2, omega = {:.1} }}]",
                1.0 + i as f64
            )
        })
        .collect();
    let gamma1: Vec<String> = (0..n)
        .map(|i| format!("{:.1}", g1 * (1.0 + 0.2 * i as f64)))
        .collect();
    let q0s: Vec<String> = (0..n)
        .map(|i| format!("{:.3}", q0 * if i % 2 == 0 { 1.0 } else { -1.0 }))
        .collect();
    let (mode_line, sensor_block) = match mode {
        0 => (
            "mode = \"sampled\"",
            if sensor {
                "\n[sensor]\nq_noise_std = 1e-4\ncounts_per_rev = 4096\nvelocity = \"difference\"\ncutoff_hz = 200\nseed = 3\n"
            } else {
                ""
            },
        ),
        1 => ("mode = \"sampled\"\ndelay = true\nsubsteps = 2", ""),
        _ => ("mode = \"continuous\"", ""),
    };
    format!(
        "[plant]\n{plant}\n\n[controller]\nalpha1 = {a1}\nalpha2 = 1.0\nalpha3 = {a3}\ngamma1 = [{}]\ngamma2 = {g2}\nbeta = {beta}\n\n\
         [trajectory]\njoints = [{}]\n\n[disturbance]\njoints = [{}]\n\n\
         [simulation]\nduration = 0.3\nperiod = 0.001\n{mode_line}\nq0 = [{}]\ndecimation = {decimation}\n{sensor_block}",
        gamma1.join(", "),
        joints.join(", "),
        dist.join(", "),
        q0s.join(", "),
    )
}

#[test]
fn the_random_scenarios_run() {
    // Every plant kind, mode and sensor choice of the generator builds and runs (so the
    // property below compares logs, not errors).
    for (kind, dof) in [
        (0, 2),
        (1, 1),
        (2, 3),
        (2, 7),
        (2, 9),
        (3, 4),
        (3, 7),
        (3, 8),
    ] {
        for mode in 0..3 {
            let text = scenario(
                kind,
                dof,
                (2.0, 20.0, 20.0, 10.0, 2.0),
                0.3,
                mode,
                mode == 0,
                2,
            );
            let s = Scenario::from_toml(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
            assert!(assert_same(&s, Path::new("."), &text), "{text}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]
    #[test]
    fn random_scenarios_give_the_same_log_on_both_paths(
        kind in 0u8..4,
        dof in 1usize..10,
        a1 in 0.5f64..8.0,
        a3 in 1.0f64..50.0,
        g1 in 2.0f64..40.0,
        g2 in 1.0f64..50.0,
        beta in 0.1f64..30.0,
        q0 in -0.8f64..0.8,
        mode in 0u8..3,
        sensor in any::<bool>(),
        decimation in 1usize..5,
    ) {
        let text = scenario(kind, dof, (a1, a3, g1, g2, beta), q0, mode, sensor, decimation);
        let s = Scenario::from_toml(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert_same(&s, Path::new("."), &text);
    }
}
