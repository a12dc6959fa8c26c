//! A run too long or too fine to do (a mistyped duration, period or substeps) is a typed error
//! naming the keys and the budget, before anything runs: never an allocation failure, a
//! wrapped sample count or a run that never ends (the CLI's exit code is tested in the root
//! crate's `tests/satrise_binary_rejects_over_budget_scenarios.rs`).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::Path;
use std::time::{Duration, Instant};

use satrise_sim::scenario::{Scenario, ScenarioError};
use satrise_sim::simulate::{Budget, SimError, Storage};

fn default() -> Scenario {
    Scenario::default_scenario().unwrap()
}

fn over_budget(s: &Scenario) -> SimError {
    match s.build(Path::new(".")) {
        Err(ScenarioError::Simulation(e @ SimError::OverBudget { .. })) => e,
        Err(e) => panic!("expected OverBudget, got {e}"),
        Ok(_) => panic!("expected OverBudget, the scenario built"),
    }
}

#[test]
fn huge_durations_and_substeps_are_over_the_work_budget() {
    let started = Instant::now();
    for duration in [1e10, 1e300, f64::MAX] {
        let mut s = default();
        s.simulation.duration = duration;
        let e = over_budget(&s);
        let SimError::OverBudget {
            keys,
            needed,
            limit,
            ..
        } = &e
        else {
            unreachable!()
        };
        assert!(keys.contains("simulation.duration") && keys.contains("simulation.period"));
        assert!(*needed > *limit && (*limit - 1e10).abs() < 1.0, "{e}");
        assert!(e.to_string().contains("budget"), "{e}");
    }
    for substeps in [usize::MAX, 1 << 40] {
        let mut s = default();
        s.simulation.substeps = substeps;
        let e = over_budget(&s);
        assert!(e.to_string().contains("simulation.substeps"), "{e}");
    }
    // A short run stays within budget.
    assert!(default().build(Path::new(".")).is_ok());
    assert!(
        started.elapsed() < Duration::from_secs(10),
        "checked before running"
    );
}

#[test]
fn the_storage_budget_depends_on_the_sink() {
    let mut s = default();
    s.simulation.duration = 1e6; // 1e9 samples at 1 kHz: 2e9 joint-steps, within the work budget
    let built = s.build(Path::new(".")).unwrap();
    let budget = Budget::default();
    let memory = budget.plan(&built.options, 2, Storage::Memory).unwrap_err();
    assert!(
        memory.to_string().contains("simulation.decimation")
            && memory.to_string().contains("memory"),
        "{memory}"
    );
    let file = budget.plan(&built.options, 2, Storage::File).unwrap_err();
    assert!(file.to_string().contains("files"), "{file}");
    let none = budget.plan(&built.options, 2, Storage::None).unwrap();
    assert_eq!(none.samples, 1_000_000_000);
    // Decimation brings the memory log within budget.
    let mut opts = built.options.clone();
    opts.decimation = 1000;
    let p = budget.plan(&opts, 2, Storage::Memory).unwrap();
    assert_eq!(p.logged, 1_000_001);
}
