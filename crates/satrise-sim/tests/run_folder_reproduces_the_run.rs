//! `satrise run` writes `metrics.json` (the metrics and the monitor's verdicts) and the
//! resolved `scenario.toml`; running that scenario.toml again, from its folder, gives the same
//! metrics bit for bit, URDF paths included.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing
)]

use std::path::{Path, PathBuf};

use satrise_sim::cli::main_with;
use satrise_sim::scenario::Scenario;
use serde_json::Value;

fn cli(args: &[&str]) -> (i32, String, String) {
    let mut out = Vec::new();
    let mut err = Vec::new();
    let code = main_with(args.iter().map(ToString::to_string), &mut out, &mut err);
    (
        code,
        String::from_utf8(out).unwrap(),
        String::from_utf8(err).unwrap(),
    )
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("satrise-folder-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(scenario: &Path, out: &Path) -> Value {
    let (code, stdout, err) = cli(&[
        "run",
        scenario.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "stderr: {err}");
    assert!(stdout.contains("metrics.json"), "{stdout}");
    assert!(stdout.contains("scenario.toml"), "{stdout}");
    serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap()
}

#[test]
fn rerunning_the_written_scenario_gives_identical_metrics() {
    let dir = tmp("default");
    let short = dir.join("short.toml");
    let text = satrise_sim::scenario::DEFAULT_SCENARIO.replace("duration = 20.0", "duration = 1.0");
    std::fs::write(&short, text).unwrap();
    let first = run(&short, &dir.join("a"));
    let second = run(&dir.join("a").join("scenario.toml"), &dir.join("b"));
    assert_eq!(first["metrics"], second["metrics"]);
    assert_eq!(first["monitor"], second["monitor"]);
    assert_eq!(first["dof"], 2);
    let m = &first["metrics"];
    assert_eq!(m["bound_violations"], 0);
    assert_eq!(m["samples"], 1001);
    assert_eq!(m["limit"], serde_json::json!([30.0, 8.0]));
    assert!(m["rms_e1"].as_f64().unwrap() > 0.0);
    assert_eq!(m["torque_variation"].as_array().unwrap().len(), 2);
    let mon = &first["monitor"];
    assert_eq!(mon["conditions"]["checks"].as_array().unwrap().len(), 5);
    assert!(mon["p_nonnegative"].is_boolean());
    // The written scenario is the parsed one, every default spelled out.
    let written = std::fs::read_to_string(dir.join("a").join("scenario.toml")).unwrap();
    assert!(written.contains("decimation = 1"), "{written}");
    assert_eq!(
        Scenario::from_toml(&written).unwrap(),
        Scenario::from_file(&short).unwrap()
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_relative_urdf_path_is_resolved_in_the_written_scenario() {
    let dir = tmp("urdf");
    let robot = dir.join("robots");
    std::fs::create_dir_all(&robot).unwrap();
    std::fs::write(
        robot.join("arm.urdf"),
        satrise_sim::robot::synthetic::serial_arm_urdf(2),
    )
    .unwrap();
    let text = satrise_sim::scenario::DEFAULT_SCENARIO
        .replace("duration = 20.0", "duration = 0.3")
        .replace(
            "kind = \"two_link\"",
            "kind = \"urdf\"\npath = \"robots/arm.urdf\"",
        );
    let scenario = dir.join("arm.toml");
    std::fs::write(&scenario, text).unwrap();
    let first = run(&scenario, &dir.join("a"));
    let written = std::fs::read_to_string(dir.join("a").join("scenario.toml")).unwrap();
    let absolute = std::path::absolute(robot.join("arm.urdf")).unwrap();
    assert!(
        written.contains(&absolute.display().to_string()),
        "{written}"
    );
    let second = run(&dir.join("a").join("scenario.toml"), &dir.join("b"));
    assert_eq!(first["metrics"], second["metrics"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn every_shipped_scenario_round_trips_through_toml() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut n = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let s = Scenario::from_file(&path).unwrap();
        let text = s.to_toml().unwrap();
        assert_eq!(Scenario::from_toml(&text).unwrap(), s, "{}", path.display());
        n += 1;
    }
    assert!(n >= 7, "{n} scenarios");
}
