//! `satrise tune` on saturated RISE rejects candidates whose gains fail (23)-(26) or the
//! Hurwitz test ([`satrise_sim::admissible`]): with bounds wide enough that CMA-ES proposes
//! such gains, some are rejected and the tuned gains pass; inadmissible starting gains are
//! an error naming the controller and what fails.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::float_cmp)]

use std::path::Path;

use satrise_sim::admissible::{SAFETY, check, scenario_bounds};
use satrise_sim::scenario::{DEFAULT_SCENARIO, Scenario, set_dotted};
use satrise_sim::tune::{TuneParam, TuneSpec, tune};
use toml::Value;

fn short_default() -> Value {
    let text = DEFAULT_SCENARIO.replace("duration = 20.0", "duration = 2.0");
    assert_ne!(text, DEFAULT_SCENARIO);
    Value::Table(text.parse::<toml::Table>().unwrap())
}

fn verdict(value: &Value) -> satrise_sim::admissible::Admissibility {
    let scenario: Scenario = value.clone().try_into().unwrap();
    let built = scenario.build(Path::new(".")).unwrap();
    let bounds = scenario_bounds(&built, SAFETY).unwrap();
    check(built.controller.satrise().unwrap().gains(), &bounds)
}

#[test]
fn the_default_gains_fail_the_hurwitz_test_and_broken_ones_fail_more() {
    let v = short_default();
    // Joint 1 (gamma1 = 8): K (alpha1 + gamma2)(gamma1 - alpha1) = 696 * 46 * 2 < (gamma1 +
    // gamma2)^2 (alpha1 gamma2 + 1) = 48^2 * 241; (23)-(26) hold.
    let a = verdict(&v);
    assert!(!a.holds());
    assert_eq!(a.failures(), "the linearisation of joint 1 is not Hurwitz");
    assert!(a.report.unwrap().all_hold());
    // Admissible gains: alpha3 large and gamma2 small enough for joint 1's Routh test.
    let mut good = v.clone();
    for (key, x) in [
        ("controller.alpha1", 1.0),
        ("controller.alpha3", 100.0),
        ("controller.gamma2", 4.0),
    ] {
        set_dotted(&mut good, key, Some(Value::Float(x))).unwrap();
    }
    let g = verdict(&good);
    assert!(g.holds(), "{}", g.failures());
    assert_eq!(g.violation, 0.0);
    for (key, x, what) in [
        ("controller.beta", 0.5, "Beta"),
        ("controller.alpha1", 0.4, "Alpha1"),
        ("controller.gamma2", 0.1, "no zeta"),
        ("controller.alpha1", 40.0, "Hurwitz"),
    ] {
        let mut w = good.clone();
        set_dotted(&mut w, key, Some(Value::Float(x))).unwrap();
        let a = verdict(&w);
        assert!(!a.holds(), "{key} = {x}");
        assert!(a.violation > 0.0, "{key} = {x}: {}", a.violation);
        assert!(a.failures().contains(what), "{key} = {x}: {}", a.failures());
    }
}

#[test]
fn rejected_candidates_never_win() {
    let v = short_default();
    let spec = TuneSpec {
        params: vec![
            TuneParam::parse("controller.alpha1=0.6:60").unwrap(),
            TuneParam::parse("controller.alpha3=4:400").unwrap(),
            TuneParam::parse("controller.gamma2=4:400").unwrap(),
            TuneParam::parse("controller.beta=2.6:260").unwrap(),
        ],
        budget: 25,
        weight: 1e-6,
        seed: 3,
    };
    let r = tune(&v, &spec, Path::new(".")).unwrap();
    assert!(!r.initial_admissible);
    assert!(r.rejected > 0, "no candidate was rejected: {r:?}");
    assert!(r.cost < satrise_sim::tune::FAILED_COST);
    let a = verdict(&r.scenario);
    assert!(a.holds(), "tuned gains {:?}: {}", r.best, a.failures());
}

#[test]
fn no_admissible_candidate_is_an_error() {
    // beta alone cannot mend joint 1's Hurwitz test.
    let v = short_default();
    let spec = TuneSpec {
        params: vec![TuneParam::parse("controller.beta=0.1:100").unwrap()],
        budget: 5,
        weight: 1e-6,
        seed: 1,
    };
    let e = tune(&v, &spec, Path::new(".")).unwrap_err().to_string();
    assert!(
        e.contains("controller") && e.contains("no candidate") && e.contains("Hurwitz"),
        "{e}"
    );
}
