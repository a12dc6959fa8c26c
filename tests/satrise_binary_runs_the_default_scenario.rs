//! The `satrise` binary itself: `satrise run` with no scenario exits 0, prints the summary and
//! writes the log and the plots; a missing scenario file exits non-zero with a clear message.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::process::Command;

#[test]
fn satrise_run_without_arguments_writes_log_and_plots() {
    let out_dir = std::env::temp_dir().join(format!("satrise-bin-{}", std::process::id()));
    let out = Command::new(env!("CARGO_BIN_EXE_satrise"))
        .args(["run", "--out"])
        .arg(&out_dir)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("bound violations"), "{stdout}");
    for f in [
        "log.csv",
        "tracking.svg",
        "error.svg",
        "torque.svg",
        "lyapunov.svg",
    ] {
        assert!(out_dir.join(f).metadata().unwrap().len() > 100, "{f}");
    }
    let missing = Command::new(env!("CARGO_BIN_EXE_satrise"))
        .args(["run", "/nonexistent.toml"])
        .output()
        .unwrap();
    assert!(!missing.status.success());
    assert!(
        String::from_utf8_lossy(&missing.stderr).contains("cannot read scenario /nonexistent.toml")
    );
}

#[test]
fn the_facade_reexports_the_simulator() {
    let s = satrise::sim::scenario::Scenario::default_scenario().unwrap();
    let mut built = s.build(std::path::Path::new(".")).unwrap();
    let r = built.run(&mut |_| {}).unwrap();
    assert_eq!(r.metrics.bound_violations, 0);
    assert!(r.metrics.rms_e1 < 1e-3);
}
