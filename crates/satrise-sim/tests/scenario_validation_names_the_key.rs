//! Values the runtime objects would take silently (negative friction, zero widths, a metric
//! window outside the run, options continuous mode ignores) are refused when the scenario is
//! built, by one validation pass, with the key in the message.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::Path;

use satrise_sim::scenario::{Scenario, ScenarioError};

fn with(edit: &str, from: &str, to: &str) -> Scenario {
    let base = satrise_sim::scenario::DEFAULT_SCENARIO;
    assert!(
        base.contains(from),
        "{edit}: {from:?} not in the default scenario"
    );
    Scenario::from_toml(&base.replacen(from, to, 1)).unwrap()
}

#[test]
fn silently_accepted_values_are_errors_naming_their_key() {
    let cases: &[(&str, &str, &str, &str)] = &[
        (
            "negative friction sharpness",
            "kind = \"two_link\" ",
            "kind = \"two_link\"\nfriction_sharpness = -1.0\n",
            "plant.friction_sharpness",
        ),
        (
            "negative friction sharpness on the URDF two-link arm",
            "kind = \"two_link\" ",
            "kind = \"two_link\"\nurdf = true\nfriction_sharpness = -1.0\n",
            "plant.friction_sharpness: must be finite and >= 0",
        ),
        (
            "negative viscous friction",
            "kind = \"two_link\" ",
            "kind = \"two_link\"\nfd = [-50.0, 1.1]\n",
            "plant.fd[0]",
        ),
        (
            "NaN trajectory amplitude",
            "amplitude = 0.7,",
            "amplitude = nan,",
            "trajectory.joints[0].amplitude",
        ),
        (
            "point-to-point of zero duration",
            "{ kind = \"sine\", amplitude = 0.7, omega = 1.0, start_rate = 0.3 }",
            "{ kind = \"point_to_point\", start = 0.0, end = 1.0, duration = 0.0 }",
            "trajectory.joints[0].duration",
        ),
        (
            "gaussian of zero width",
            "{ kind = \"constant\", amplitude = 0.3 }",
            "{ kind = \"gaussian\", amplitude = 1.0, center = 2.0, width = 0.0 }",
            "disturbance.joints[0][1].width",
        ),
        (
            "bump of negative half width",
            "{ kind = \"constant\", amplitude = 0.3 }",
            "{ kind = \"bump\", amplitude = 1.0, center = 2.0, half_width = -1.0 }",
            "disturbance.joints[0][1].half_width",
        ),
        (
            "metric window after the run",
            "[simulation]",
            "[metrics]\nwindow_start = 50.0\n\n[simulation]",
            "metrics.window_start",
        ),
        (
            "metric window NaN",
            "[simulation]",
            "[metrics]\nwindow_start = nan\n\n[simulation]",
            "metrics.window_start",
        ),
        (
            "saturation threshold negative",
            "[simulation]",
            "[metrics]\nsaturation_threshold = -1.0\n\n[simulation]",
            "metrics.saturation_threshold",
        ),
        (
            "substeps in continuous mode",
            "mode = \"sampled\" ",
            "mode = \"continuous\"\n", // decimation = 1 is in the default scenario
            "simulation.substeps",
        ),
        (
            "delay in continuous mode",
            "mode = \"sampled\" ",
            "mode = \"continuous\"\ndelay = true\n",
            "simulation.delay",
        ),
    ];
    for (what, from, to, key) in cases {
        let mut s = with(what, from, to);
        if key.ends_with("substeps") {
            s.simulation.substeps = 4;
        }
        match s.build(Path::new(".")) {
            Err(e @ ScenarioError::Invalid { .. }) => {
                assert!(e.to_string().contains(key), "{what}: {e}");
            }
            Err(e) => panic!("{what}: expected Invalid naming {key}, got {e}"),
            Ok(_) => panic!("{what}: accepted"),
        }
    }
}

#[test]
fn every_shipped_scenario_passes_the_validation() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) == Some("toml") {
            let s = Scenario::from_file(&path).unwrap();
            s.validate()
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        }
    }
}
