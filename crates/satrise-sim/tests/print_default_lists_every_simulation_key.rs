//! `satrise run --print-default` shows every `[simulation]` key a user is likely to change,
//! `decimation` included, and the printed text is the scenario `satrise run` runs.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use satrise_sim::cli::main_with;
use satrise_sim::scenario::Scenario;

#[test]
fn print_default_shows_decimation_and_parses_to_the_default() {
    let mut out = Vec::new();
    let mut err = Vec::new();
    let code = main_with(
        ["run", "--print-default"].map(ToString::to_string),
        &mut out,
        &mut err,
    );
    assert_eq!(code, 0);
    let text = String::from_utf8(out).unwrap();
    let simulation = text
        .split("[simulation]")
        .nth(1)
        .expect("a [simulation] table");
    for key in [
        "duration",
        "mode",
        "period",
        "substeps",
        "decimation",
        "q0",
        "qdot0",
    ] {
        assert!(
            simulation
                .lines()
                .any(|l| l.trim_start().starts_with(&format!("{key} "))),
            "{key} missing from --print-default:\n{simulation}"
        );
    }
    let printed = Scenario::from_toml(&text).unwrap();
    assert_eq!(printed.simulation.decimation, 1);
}
