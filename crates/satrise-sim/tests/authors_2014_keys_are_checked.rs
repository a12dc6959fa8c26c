//! The keys of the authors' TAC 2014 study (`law = "authors_2014"`, per-joint `gamma2`, `ks`,
//! `v_limit`, `ef_limit`; `start_on`, `units`, `pi` of a sine trajectory): every bad value is
//! a typed error naming its key, the shipped study runs, and the default scenario is untouched.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::Path;

use satrise_sim::scenario::{Scenario, ScenarioError};

const AUTHORS: &str = include_str!("../scenarios/tac2014_authors.toml");

fn built(text: &str) -> Result<satrise_sim::scenario::Built, ScenarioError> {
    Scenario::from_toml(text)?.build(Path::new("."))
}

fn edited(from: &str, to: &str) -> String {
    assert!(
        AUTHORS.contains(from),
        "{from:?} not in tac2014_authors.toml"
    );
    AUTHORS.replacen(from, to, 1)
}

#[test]
fn bad_values_of_the_new_keys_name_the_key() {
    let cases: &[(&str, &str, &str)] = &[
        ("ks = 0.1 ", "ks = -0.1 ", "ks"),
        ("ks = 0.1 ", "ks = nan ", "ks"),
        ("gamma2 = [20.0, 15.0]", "gamma2 = [20.0, -15.0]", "gamma2"),
        (
            "gamma2 = [20.0, 15.0]",
            "gamma2 = [20.0]",
            "controller.gamma2",
        ),
        ("v_limit = 3.0", "v_limit = 0.0", "controller.v_limit"),
        ("ef_limit = 2.0", "ef_limit = inf", "controller.ef_limit"),
        ("ks = 0.1 ", "#", "controller.ks: is required"),
        ("pi = 3.1415 }", "pi = -1.0 }", "trajectory.joints[0].pi"),
        (
            "units = \"degrees\", pi = 3.1415 }",
            "pi = 3.1415 }",
            "trajectory.joints[0].pi: is used only with units = \"degrees\"",
        ),
        (
            "start_on = \"whole\"",
            "start_on = \"all\"",
            "start_on: unknown value \"all\"",
        ),
        (
            "units = \"degrees\"",
            "units = \"grad\"",
            "units: unknown value",
        ),
        ("law = \"authors_2014\"", "law = \"authors\"", "law"),
        (
            "alpha3 = 10.0",
            "alpha3 = [10.0, 5.0]",
            "controller.alpha3: must be one number for law = \"authors_2014\"",
        ),
    ];
    for (from, to, key) in cases {
        let err = built(&edited(from, to)).expect_err(to).to_string();
        assert!(err.contains(key), "{to}: {err} does not name {key}");
    }
}

#[test]
fn the_authors_keys_are_refused_by_the_other_laws() {
    let text = edited("law = \"authors_2014\"", "law = \"derived\"");
    let err = built(&text).unwrap_err().to_string();
    assert!(
        err.contains("controller.ks: is used only by law = \"authors_2014\""),
        "{err}"
    );
    let text = text
        .lines()
        .filter(|l| !(l.starts_with("ks =") || l.contains("_limit =")))
        .collect::<Vec<_>>()
        .join("\n");
    // gamma2 per joint is the derived law's too (docs/reproduction.md, "A per-joint gamma2").
    assert!(text.contains("gamma2 = [20.0, 15.0]"));
    assert!(built(&text).is_ok());
    let text = text.replace("gamma2 = [20.0, 15.0]", "gamma2 = 20.0");
    assert!(built(&text).is_ok());
}

#[test]
fn the_authors_study_runs_within_gamma1_tanh_3_and_flags_assumption_4() {
    let mut b = built(AUTHORS).unwrap();
    assert_eq!(b.controller.name(), "satrise_authors_2014");
    let failing = satrise_sim::assumptions::failing_assumptions(&b);
    assert_eq!(failing.len(), 1);
    assert_eq!(failing[0].number, 4);
    let r = b.run(&mut |_| {}).unwrap();
    assert_eq!(r.metrics.samples, 3501);
    let bound = [30.0 * 3.0_f64.tanh(), 10.0 * 3.0_f64.tanh()];
    for (u, b) in r.metrics.max_u.iter().zip(bound) {
        assert!(*u <= b, "{u} > {b}");
    }
    // The start factor multiplies the offset too: qd(0) = 0, so e1(0) = -q(0).
    let e1 = &r.log.e1;
    assert!((e1[0] + 100.0_f64.to_radians()).abs() < 1e-15, "{}", e1[0]);
}

#[test]
fn the_default_scenario_has_no_failing_assumption() {
    let b = Scenario::default_scenario()
        .unwrap()
        .build(Path::new("."))
        .unwrap();
    assert!(satrise_sim::assumptions::failing_assumptions(&b).is_empty());
}
