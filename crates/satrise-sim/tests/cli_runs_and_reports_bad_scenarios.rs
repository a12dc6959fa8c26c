//! `satrise run` with no arguments exits 0 and writes its files; a broken TOML and an unknown
//! key each give a clear error and a non-zero exit.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use satrise_sim::cli::main_with;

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

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("satrise-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn run_without_arguments_writes_log_and_plots() {
    let dir = tmp("default");
    let (code, out, err) = cli(&["run", "--out", dir.to_str().unwrap()]);
    assert_eq!(code, 0, "stderr: {err}");
    assert!(out.contains("bound violations"), "{out}");
    for f in [
        "log.csv",
        "monitor.csv",
        "tracking.svg",
        "error.svg",
        "torque.svg",
        "lyapunov.svg",
    ] {
        let p = dir.join(f);
        let text = std::fs::read_to_string(&p).unwrap();
        assert!(text.len() > 100, "{f} is empty");
    }
    let csv = std::fs::read_to_string(dir.join("log.csv")).unwrap();
    assert!(csv.starts_with("t,q_0,q_1,qdot_0"));
    assert_eq!(csv.lines().count(), 20_002, "header + 20,001 samples");
    let mon = std::fs::read_to_string(dir.join("monitor.csv")).unwrap();
    assert!(mon.starts_with("t,v_l,p,nd_norm,nd_dot_norm,v_c,p_kappa\n"));
    assert!(mon.lines().count() > 1_000, "the monitor's series");
}

#[test]
fn broken_toml_is_a_clear_error() {
    let dir = tmp("broken");
    let p = dir.join("broken.toml");
    std::fs::write(&p, "[plant\nkind = 'two_link'").unwrap();
    let (code, _, err) = cli(&["run", p.to_str().unwrap(), "--out", dir.to_str().unwrap()]);
    assert_ne!(code, 0);
    assert!(err.contains("invalid scenario"), "{err}");
    assert!(err.contains("line 1"), "{err}");
}

#[test]
fn unknown_key_is_named() {
    let dir = tmp("unknown");
    let p = dir.join("unknown.toml");
    let text = satrise_sim::scenario::DEFAULT_SCENARIO
        .replace("[controller]", "[controller]\ngamma3 = 1.0");
    std::fs::write(&p, text).unwrap();
    let (code, _, err) = cli(&["run", p.to_str().unwrap(), "--out", dir.to_str().unwrap()]);
    assert_ne!(code, 0);
    assert!(err.contains("unknown field `gamma3`"), "{err}");
}

#[test]
fn invalid_values_name_the_key() {
    let dir = tmp("invalid");
    let p = dir.join("invalid.toml");
    let text = satrise_sim::scenario::DEFAULT_SCENARIO.replace("q0 = [0.5, -0.5]", "q0 = [0.5]");
    std::fs::write(&p, text).unwrap();
    let (code, _, err) = cli(&["run", p.to_str().unwrap(), "--out", dir.to_str().unwrap()]);
    assert_ne!(code, 0);
    assert!(err.contains("simulation.q0"), "{err}");
    let light = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/lyapunov_light_joint.toml"
    );
    let text = std::fs::read_to_string(light)
        .unwrap()
        .replace("gravity = 0.0", "gravity = nan");
    std::fs::write(&p, text).unwrap();
    let (code, _, err) = cli(&["run", p.to_str().unwrap(), "--out", dir.to_str().unwrap()]);
    assert_ne!(code, 0);
    assert!(err.contains("plant.gravity"), "{err}");
    let (code, _, err) = cli(&["run", "/nonexistent/s.toml"]);
    assert_ne!(code, 0);
    assert!(
        err.contains("cannot read scenario /nonexistent/s.toml"),
        "{err}"
    );
}

#[test]
fn gains_subcommand_designs_and_checks() {
    let (code, out, err) = cli(&[
        "gains",
        "--gamma1",
        "30,8",
        "--m-lower",
        "0.14",
        "--zeta-nd1",
        "130",
        "--zeta-nd2",
        "1450",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("alpha3 ="), "{out}");
    let (code, out, _) = cli(&[
        "gains",
        "--check",
        "--gamma1",
        "30,8",
        "--m-lower",
        "0.14",
        "--zeta-nd1",
        "130",
        "--zeta-nd2",
        "1450",
        "--alpha1",
        "6",
        "--alpha2",
        "1",
        "--alpha3",
        "40",
        "--gamma2",
        "40",
        "--beta",
        "2",
    ]);
    assert_ne!(code, 0);
    assert!(out.contains("FAILS"), "{out}");
    assert!(
        out.contains("V_L'/V_L near e = 0 on a constant-inertia joint of m_lower = 0.1400: +"),
        "{out}"
    );
    assert!(out.contains("V_L can rise near the origin"), "{out}");
}

#[test]
fn gains_check_reports_the_light_joint_as_locally_decreasing() {
    let args = "gains --check --gamma1 15 --m-lower 0.01 --zeta-nd1 0.05 --zeta-nd2 0.11 \
                --alpha1 2 --alpha2 0.01 --alpha3 8 --gamma2 8.5 --beta 0.02";
    let (code, out, err) = cli(&args.split_whitespace().collect::<Vec<_>>());
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("all conditions hold: yes"), "{out}");
    assert!(
        out.contains("V_L decreases near the origin on a joint of this inertia"),
        "{out}"
    );
}

#[test]
fn gains_subcommand_estimates_bounds_from_a_scenario() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/default.toml");
    let (code, out, err) = cli(&["gains", "--scenario", path]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("estimated from"), "{out}");
    assert!(!out.contains("FAILS"), "{out}");
    let (code, _, err) = cli(&["gains", "--gamma1", "30,8"]);
    assert_ne!(code, 0);
    assert!(err.contains("--m-lower is required"), "{err}");
}

#[test]
fn gains_take_the_urdf_effort_limits_as_torque_bounds() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/synthetic_arm_7dof.toml"
    );
    let (code, out, err) = cli(&["gains", "--scenario", path, "--effort-limits"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("gamma1 = [90.0, 80.0, 70.0, 60.0, 50.0, 40.0, 30.0]"),
        "{out}"
    );
    let two_link = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/default.toml");
    let (code, _, err) = cli(&["gains", "--scenario", two_link, "--effort-limits"]);
    assert_ne!(code, 0);
    assert!(err.contains("--effort-limits needs a URDF plant"), "{err}");
}
