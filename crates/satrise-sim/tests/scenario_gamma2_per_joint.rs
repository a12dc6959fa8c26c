//! A scenario's `gamma2` is one number or one per joint for the derived and printed laws
//! (`G2 = diag(gamma2_i)`; docs/reproduction.md, "A per-joint gamma2"); a wrong length or a
//! bad entry is an error naming `controller.gamma2` / gamma2.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::Path;

use satrise_sim::scenario::{DEFAULT_SCENARIO, Scenario};

fn with_gamma2(value: &str) -> String {
    DEFAULT_SCENARIO.replacen("gamma2 = 40.0", &format!("gamma2 = {value}"), 1)
}

fn csv(toml: &str) -> String {
    let s = Scenario::from_toml(&toml.replace("duration = 20.0", "duration = 0.05")).unwrap();
    s.build(Path::new("."))
        .unwrap()
        .run(&mut |_| {})
        .unwrap()
        .log
        .to_csv()
}

#[test]
fn gamma2_one_number_or_one_per_joint_for_both_laws() {
    assert!(with_gamma2("[40.0, 3.0]").contains("gamma2 = [40.0, 3.0]"));
    for law in ["derived", "as_printed"] {
        let t = |g2: &str| {
            with_gamma2(g2).replacen("law = \"derived\"", &format!("law = \"{law}\""), 1)
        };
        assert!(t("40.0").contains(&format!("law = \"{law}\"")));
        let one = csv(&t("40.0"));
        assert_eq!(
            one,
            csv(&t("[40.0, 40.0]")),
            "{law}: a broadcast gamma2 is the scalar one exactly"
        );
        assert_ne!(one, csv(&t("[40.0, 3.0]")), "{law}");
    }
    // The default scenario itself is untouched by the edit above.
    assert_eq!(csv(DEFAULT_SCENARIO), csv(&with_gamma2("40.0")));
}

#[test]
fn bad_gamma2_lists_name_the_key() {
    for (value, needle) in [
        ("[40.0, 3.0, 1.0]", "controller.gamma2"),
        ("[40.0]", "controller.gamma2"),
        ("[40.0, -3.0]", "gamma2"),
        ("[40.0, 0.0]", "gamma2"),
        ("[40.0, nan]", "gamma2"),
    ] {
        let err = Scenario::from_toml(&with_gamma2(value))
            .and_then(|s| s.build(Path::new(".")).map(|_| ()))
            .unwrap_err()
            .to_string();
        assert!(err.contains(needle), "{value}: {err}");
    }
}

fn cli(args: &[&str]) -> (i32, String, String) {
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let code =
        satrise_sim::cli::main_with(args.iter().map(ToString::to_string), &mut out, &mut err);
    (
        code,
        String::from_utf8(out).unwrap(),
        String::from_utf8(err).unwrap(),
    )
}

#[test]
fn gains_check_takes_gamma2_per_joint() {
    // zeta = 0.28: 1/zeta^2 = 12.76, so gamma2 = (15, 13) holds (25) and (15, 12) fails on
    // joint 2 only.
    let base = [
        "gains",
        "--check",
        "--gamma1",
        "30,8",
        "--alpha1",
        "0.8",
        "--alpha2",
        "0.1",
        "--alpha3",
        "20,3",
        "--beta",
        "2",
        "--m-lower",
        "0.1",
        "--zeta-nd1",
        "1",
        "--zeta-nd2",
        "1",
        "--zeta",
        "0.28",
    ];
    let (code, out, err) = cli(&[&base[..], &["--gamma2", "15,13"]].concat());
    assert_eq!(code, 0, "{out}{err}");
    let (code, out, err) = cli(&[&base[..], &["--gamma2", "15,12"]].concat());
    assert_ne!(code, 0, "{out}{err}");
    assert!(out.contains("gamma2"), "{out}{err}");
    let (code, out, err) = cli(&[&base[..], &["--gamma2", "15,13,1"]].concat());
    assert_ne!(code, 0);
    assert!(format!("{out}{err}").contains("gamma2"), "{out}{err}");
    // The designer takes one fixed gamma2 (or chooses one), not a list.
    let design = [
        "gains",
        "--gamma1",
        "30,8",
        "--m-lower",
        "0.1",
        "--zeta-nd1",
        "1",
        "--zeta-nd2",
        "1",
    ];
    let (code, out, err) = cli(&[&design[..], &["--gamma2", "15,13"]].concat());
    assert_ne!(code, 0);
    assert!(format!("{out}{err}").contains("--gamma2"), "{out}{err}");
    let (code, out, err) = cli(&[&design[..], &["--gamma2", "40"]].concat());
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("gamma2 = 40\n"), "{out}");
}

#[cfg(feature = "sdp")]
#[test]
fn certificates_use_each_joints_gamma2() {
    use satrise_core::Gains;
    use satrise_core::nalgebra::DVector;
    use satrise_sim::certificate::{certify, certify_gains};
    let g = Gains::new(
        2.0,
        1.0,
        40.0,
        DVector::from_vec(vec![30.0, 8.0]),
        40.0,
        1.0,
    )
    .unwrap()
    .with_gamma2(DVector::from_vec(vec![40.0, 12.0]))
    .unwrap();
    let each = certify_gains(&g);
    for (i, (&g1, &g2)) in g.gamma1().iter().zip(g.gamma2().iter()).enumerate() {
        let own = certify(2.0, 1.0, 40.0, g1, g2);
        match (&each[i], &own) {
            (Ok(a), Ok(b)) => assert_eq!(a.x, b.x, "joint {i}"),
            (a, b) => assert_eq!(a.is_ok(), b.is_ok(), "joint {i}: {a:?} vs {b:?}"),
        }
    }
}
