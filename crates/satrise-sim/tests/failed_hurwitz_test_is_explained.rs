//! What `satrise run` (and `satrise gains --check`) print when a joint fails the Routh-Hurwitz
//! test is true and explained: the shipped default scenario's own gains fail it on joint 1
//! while the run tracks well, so the summary says that the test is of the linearisation with
//! the `beta sgn(e2)` term dropped, that the tracking seen comes from the sampled `beta sgn(e2)`
//! term's limit cycle, and points to `satrise gains` for gains that pass.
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

fn assert_explained(out: &str) {
    assert!(out.contains("Hurwitz: NO"), "{out}");
    for phrase in [
        "linearisation with beta sgn(e2) dropped",
        "not asymptotically stable",
        "sampled beta sgn(e2) term's limit cycle",
        "`satrise gains` designs gains that pass",
    ] {
        assert!(out.contains(phrase), "{phrase:?} missing in:\n{out}");
    }
}

#[test]
fn run_of_the_default_scenario_explains_its_failed_hurwitz_test() {
    let (code, default, _) = cli(&["run", "--print-default"]);
    assert_eq!(code, 0);
    // The default scenario as shipped, shortened to 0.5 s (the gains are what matter here).
    let short = default.replacen("duration = 20.0", "duration = 0.5", 1);
    assert_ne!(
        short, default,
        "the default scenario's duration line changed"
    );
    let dir = std::env::temp_dir().join(format!("satrise-hurwitz-text-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("short.toml");
    std::fs::write(&file, short).unwrap();
    let (code, out, err) = cli(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        dir.join("out").to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("worst joint 1"), "{out}");
    assert_explained(&out);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn gains_check_explains_a_failed_hurwitz_test_and_a_passing_one_says_nothing_more() {
    let base = "gains --check --gamma1 30,8 --m-lower 0.14 --zeta-nd1 130 --zeta-nd2 1450 \
                --alpha2 1 --gamma2 40 --beta 2";
    let args = format!("{base} --alpha1 6 --alpha3 40");
    let (code, out, _) = cli(&args.split_whitespace().collect::<Vec<_>>());
    assert_ne!(code, 0);
    assert_explained(&out);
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
    assert!(out.contains("Hurwitz: yes"), "{out}");
    assert!(!out.contains("limit cycle;"), "{out}");
}
