//! A scenario's `alpha3` is one number or one per joint; a wrong length or a bad entry is an
//! error naming `controller.alpha3` / alpha3.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::Path;

use satrise_sim::scenario::{DEFAULT_SCENARIO, Scenario};

fn with_alpha3(value: &str) -> String {
    DEFAULT_SCENARIO.replacen("alpha3 = 40.0", &format!("alpha3 = {value}"), 1)
}

#[test]
fn alpha3_one_number_or_one_per_joint() {
    assert!(with_alpha3("[40.0, 3.0]").contains("alpha3 = [40.0, 3.0]"));
    let short = |t: String| t.replace("duration = 20.0", "duration = 0.05");
    let one = Scenario::from_toml(&short(with_alpha3("40.0"))).unwrap();
    let each = Scenario::from_toml(&short(with_alpha3("[40.0, 40.0]"))).unwrap();
    let a = one.build(Path::new(".")).unwrap().run(&mut |_| {}).unwrap();
    let b = each
        .build(Path::new("."))
        .unwrap()
        .run(&mut |_| {})
        .unwrap();
    assert_eq!(
        a.log.to_csv(),
        b.log.to_csv(),
        "a broadcast alpha3 is the scalar one exactly"
    );
    let per = Scenario::from_toml(&short(with_alpha3("[40.0, 3.0]"))).unwrap();
    let c = per.build(Path::new(".")).unwrap().run(&mut |_| {}).unwrap();
    assert_ne!(a.log.to_csv(), c.log.to_csv());
}

#[test]
fn bad_alpha3_lists_name_the_key() {
    for (value, needle) in [
        ("[40.0, 3.0, 1.0]", "controller.alpha3"),
        ("[40.0, -3.0]", "alpha3"),
        ("[40.0, nan]", "alpha3"),
    ] {
        let err = Scenario::from_toml(&with_alpha3(value))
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
fn gains_check_takes_alpha3_per_joint() {
    let base = [
        "gains",
        "--check",
        "--gamma1",
        "30,8",
        "--alpha1",
        "0.8",
        "--alpha2",
        "0.1",
        "--gamma2",
        "15",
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
    let (code, out, err) = cli(&[&base[..], &["--alpha3", "20,3"]].concat());
    assert_eq!(code, 0, "{out}{err}");
    let (code, out, err) = cli(&[&base[..], &["--alpha3", "20,3,1"]].concat());
    assert_ne!(code, 0);
    assert!(format!("{out}{err}").contains("alpha3"), "{out}{err}");
    // The designer takes one fixed alpha3 or chooses one per joint.
    let (code, out, err) = cli(&[
        "gains",
        "--gamma1",
        "30,8",
        "--m-lower",
        "0.1",
        "--zeta-nd1",
        "1",
        "--zeta-nd2",
        "1",
        "--alpha3",
        "20,3",
    ]);
    assert_ne!(code, 0);
    assert!(format!("{out}{err}").contains("--alpha3"), "{out}{err}");
    let (code, out, _) = cli(&[
        "gains",
        "--gamma1",
        "30,8",
        "--m-lower",
        "0.1",
        "--zeta-nd1",
        "1",
        "--zeta-nd2",
        "1",
    ]);
    assert_eq!(code, 0);
    assert!(
        out.contains("alpha3 = ["),
        "per joint, as a scenario list: {out}"
    );
}
