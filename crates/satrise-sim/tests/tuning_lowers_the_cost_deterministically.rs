//! `satrise_sim::tune`: CMA-ES with a small fixed budget lowers the cost of the default
//! scenario from its own gains, gives the same result for the same seed, never runs more
//! simulations than the budget, and names bad inputs.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::float_cmp)]

use std::path::Path;

use satrise_sim::scenario::DEFAULT_SCENARIO;
use satrise_sim::tune::{TuneParam, TuneSpec, tune};

/// The default scenario, shortened, with saturated RISE gains that pass (23)-(26) and the
/// Hurwitz test (the default's fail it on joint 1, and tuning rejects such candidates, so
/// the tuned cost could not be compared with theirs): alpha1 = 1, alpha3 = 100, gamma2 = 5.
fn short_default() -> toml::Value {
    let text = DEFAULT_SCENARIO.replace("duration = 20.0", "duration = 4.0");
    assert_ne!(text, DEFAULT_SCENARIO);
    let mut v = toml::Value::Table(text.parse::<toml::Table>().unwrap());
    for (key, x) in [
        ("controller.alpha1", 1.0),
        ("controller.alpha3", 100.0),
        ("controller.gamma2", 5.0),
    ] {
        satrise_sim::scenario::set_dotted(&mut v, key, Some(toml::Value::Float(x))).unwrap();
    }
    v
}

fn spec(seed: u64) -> TuneSpec {
    TuneSpec {
        params: vec![
            TuneParam::parse("controller.beta=1:60").unwrap(),
            TuneParam::parse("controller.gamma2=5:200").unwrap(),
        ],
        budget: 13,
        weight: 1e-6,
        seed,
    }
}

#[test]
fn a_small_budget_lowers_the_cost_and_a_seed_repeats_it() {
    let value = short_default();
    let a = tune(&value, &spec(7), Path::new(".")).unwrap();
    assert!(a.initial_admissible);
    assert!(a.evaluations <= 13, "{}", a.evaluations);
    assert!(a.cost < a.initial_cost, "{} vs {}", a.cost, a.initial_cost);
    assert_eq!(a.best.len(), 2);
    for ((key, x), (lo, hi)) in a.best.iter().zip([(1.0, 60.0), (5.0, 200.0)]) {
        assert!((lo..=hi).contains(x), "{key} = {x}");
    }
    // The tuned scenario holds the tuned values.
    assert_eq!(
        a.scenario["controller"]["beta"].as_float(),
        Some(a.best[0].1)
    );
    let b = tune(&value, &spec(7), Path::new(".")).unwrap();
    assert_eq!(a, b, "same seed, same tuning");
}

#[test]
fn bad_inputs_are_named() {
    let value = short_default();
    for bad in [
        "controller.beta",
        "controller.beta=0:5",
        "controller.beta=5:1",
        "=1:2",
        "x=a:b",
    ] {
        let err = TuneParam::parse(bad).unwrap_err();
        assert!(err.contains(bad), "{err}");
    }
    let mut s = spec(1);
    s.budget = 2;
    assert!(
        tune(&value, &s, Path::new("."))
            .unwrap_err()
            .to_string()
            .contains("tune.budget")
    );
    let mut s = spec(1);
    s.params = vec![TuneParam::parse("controller.nonexistent=1:2").unwrap()];
    let e = tune(&value, &s, Path::new(".")).unwrap_err().to_string();
    assert!(e.contains("controller.nonexistent"), "{e}");
    let mut s = spec(1);
    s.weight = f64::NAN;
    assert!(
        tune(&value, &s, Path::new("."))
            .unwrap_err()
            .to_string()
            .contains("tune.weight")
    );
}
