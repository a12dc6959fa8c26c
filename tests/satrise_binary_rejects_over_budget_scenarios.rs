//! The `satrise` binary on a scenario far over the work budget (a duration of 1e10 s, or 1e300 s
//! with 2^63-1 substeps) exits 1 at once with the budget error: no allocation failure (abort),
//! no wrapped sample count, no run that never ends.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::process::Command;

#[test]
fn the_cli_exits_1_on_an_over_budget_scenario() {
    let dir = std::env::temp_dir().join(format!("satrise-budget-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = satrise::sim::scenario::DEFAULT_SCENARIO
        .replace("duration = 20.0", "duration = 1e300")
        .replace("substeps = 1 ", "substeps = 9223372036854775807 ");
    for (name, toml) in [
        (
            "duration",
            satrise::sim::scenario::DEFAULT_SCENARIO.replace("duration = 20.0", "duration = 1e10"),
        ),
        ("both", text),
    ] {
        let p = dir.join(format!("{name}.toml"));
        std::fs::write(&p, toml).unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_satrise"))
            .args(["run", p.to_str().unwrap(), "--out", dir.to_str().unwrap()])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{name}: {err}");
        assert!(err.contains("over the budget"), "{name}: {err}");
    }
}
