//! `satrise gains` refuses bad numbers by flag name: `--safety` NaN, 0 or -1 (it was raised
//! to 1.0 silently), and a negative `--m-lower` (clap called `-0.1` an unexpected argument
//! `-0`).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::process::Command;

fn gains(extra: &[&str]) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_satrise"))
        .arg("gains")
        .args(extra)
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

const BOUNDS: [&str; 6] = ["--m-lower", "0.1", "--zeta-nd1", "1", "--zeta-nd2", "1"];

#[test]
fn safety_must_be_finite_and_at_least_one() {
    let scenario = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/crates/satrise-sim/scenarios/default.toml"
    );
    for bad in ["nan", "0", "-1", "inf", "0.5"] {
        let (ok, stderr) = gains(&["--scenario", scenario, "--safety", bad]);
        assert!(!ok, "--safety {bad} accepted");
        assert!(
            stderr.contains("--safety must be finite and >= 1"),
            "--safety {bad}: {stderr}"
        );
    }
}

#[test]
fn negative_numbers_are_values_rejected_by_name() {
    let cases: [(&[&str], &str); 4] = [
        (
            &[
                "--gamma1",
                "30",
                "--m-lower",
                "-0.1",
                "--zeta-nd1",
                "1",
                "--zeta-nd2",
                "1",
            ],
            "m_lower",
        ),
        (
            &[
                "--gamma1",
                "30",
                "--m-lower",
                "0.1",
                "--zeta-nd1",
                "-1",
                "--zeta-nd2",
                "1",
            ],
            "zeta_Nd1",
        ),
        (
            &[
                "--gamma1",
                "-30",
                "--m-lower",
                "0.1",
                "--zeta-nd1",
                "1",
                "--zeta-nd2",
                "1",
            ],
            "gamma1",
        ),
        (
            &[
                "--gamma1",
                "30",
                "--margin",
                "-2",
                "--m-lower",
                "0.1",
                "--zeta-nd1",
                "1",
                "--zeta-nd2",
                "1",
            ],
            "margin",
        ),
    ];
    for (args, name) in cases {
        let (ok, stderr) = gains(args);
        assert!(!ok, "{args:?} accepted");
        assert!(
            !stderr.contains("unexpected argument"),
            "{args:?}: {stderr}"
        );
        assert!(stderr.contains(name), "{args:?}: {stderr}");
    }
    let (ok, stderr) = gains(&[&["--gamma1", "30"][..], &BOUNDS[..]].concat());
    assert!(ok, "{stderr}");
}
