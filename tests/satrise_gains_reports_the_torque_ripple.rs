//! `satrise gains` reports the sampled limit cycle's torque ripple (gamma1_i beta T) and
//! designs within a ripple budget, or exits 1 saying the budget cannot be met.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::process::Command;

fn gains(extra: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_satrise"))
        .args([
            "gains",
            "--gamma1",
            "30,8",
            "--m-lower",
            "0.1",
            "--zeta-nd1",
            "10",
        ])
        .args(["--zeta-nd2", "50"])
        .args(extra)
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn beta_of(stdout: &str) -> f64 {
    stdout
        .lines()
        .find_map(|l| l.strip_prefix("beta = "))
        .unwrap()
        .parse()
        .unwrap()
}

#[test]
fn ripple_is_reported_and_a_budget_lowers_beta() {
    let (ok, free, _) = gains(&["--period", "0.002"]);
    assert!(ok);
    assert!(
        free.contains("sampled at T = 0.002 s: torque ripple"),
        "{free}"
    );
    let beta = beta_of(&free);
    // 90 % of the free design's ripple on joint 0 (gamma1 = 30).
    let budget = 0.9 * 30.0 * beta * 0.002;
    let (ok, tight, err) = gains(&["--period", "0.002", "--ripple-budget", &budget.to_string()]);
    assert!(ok, "{err}");
    let lowered = beta_of(&tight);
    assert!(lowered < beta && 30.0 * lowered * 0.002 <= budget * (1.0 + 1e-12));
    let (ok, _, err) = gains(&["--ripple-budget", "1e-6"]);
    assert!(!ok);
    assert!(err.contains("torque-ripple budget cannot be met"), "{err}");
    let (ok, _, err) = gains(&["--period", "nan"]);
    assert!(!ok && err.contains("--period"), "{err}");
}
