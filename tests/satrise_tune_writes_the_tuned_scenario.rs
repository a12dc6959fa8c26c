//! `satrise tune` as a user runs it: prints the initial and tuned cost and the values, writes
//! `tuned.toml` that runs; bad `--param` text exits 1 naming it.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::process::Command;

#[test]
fn tune_prints_the_costs_and_writes_a_scenario_that_runs() {
    let dir = std::env::temp_dir().join(format!("satrise-tune-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scenario = dir.join("short.toml");
    // SatRISE gains that pass (23)-(26) and the Hurwitz test (the default's fail it on joint
    // 1, and tuning beta alone cannot mend that).
    let text = satrise::sim::scenario::DEFAULT_SCENARIO
        .replace("duration = 20.0", "duration = 3.0")
        .replace("alpha1 = 6.0", "alpha1 = 1.0")
        .replace("alpha3 = 40.0", "alpha3 = 100.0")
        .replace("gamma2 = 40.0", "gamma2 = 5.0");
    std::fs::write(&scenario, text).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_satrise"))
        .args([
            "tune",
            "--param",
            "controller.beta=1:60",
            "--budget",
            "8",
            "--out",
        ])
        .arg(dir.join("o"))
        .arg(&scenario)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("initial cost") && stdout.contains("controller.beta = "),
        "{stdout}"
    );
    let tuned = satrise::sim::scenario::Scenario::from_file(&dir.join("o").join("tuned.toml"));
    let mut built = tuned.unwrap().build(&dir).unwrap();
    assert!(built.run(&mut |_| {}).is_ok());
    let bad = Command::new(env!("CARGO_BIN_EXE_satrise"))
        .args(["tune", "--param", "controller.beta=9:1", "--out"])
        .arg(dir.join("o2"))
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("controller.beta=9:1"));
    let _ = std::fs::remove_dir_all(&dir);
}
